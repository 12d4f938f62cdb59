"""Plots (Agg) and the HTML report: each plot draws and returns its Axes; the report's page
stands alone (its figures embedded as PNG data URIs), beside its report.json."""

from __future__ import annotations

import base64
import json
import re
import warnings
from html.parser import HTMLParser
from pathlib import Path
from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
from cdpr_fast import dynamics as D
from cdpr_fast import plotting as P
from cdpr_fast import statics as S
from cdpr_fast.analysis import PoseAnalysis
from cdpr_fast.errors import InvalidInputError
from cdpr_fast.report import PAGE, write_report
from matplotlib.axes import Axes

NAMES = ("r8", "cogiro", "fc8", "camera4")


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.mark.parametrize("name", NAMES)
def test_plot_robot_draws_cables_chords_and_platform(name, home_statics, robots):
    robot = robots[name]
    ax = P.plot_robot(robot, home_statics[name], n=21)
    assert isinstance(ax, Axes) and ax.name == "3d"
    lines = ax.get_lines()
    solid = [ln for ln in lines if ln.get_linestyle() == "-" and len(ln.get_xdata()) == 21]
    dashed = [ln for ln in lines if ln.get_linestyle() == "--" and ln.get_gid() != "footprint"]
    assert len(solid) == robot.m and len(dashed) == robot.m
    # Each profile runs from the exit point to the attachment.
    b = home_statics[name].pose.transform(robot.attachments)
    for i, ln in enumerate(solid):
        xyz = np.array(ln.get_data_3d()).T
        np.testing.assert_allclose(xyz[0], robot.exit_points[i], atol=1e-12)
        np.testing.assert_allclose(xyz[-1], b[i], atol=1e-9)
    # The frame's footprint: the hull of the exit points on the floor (z = 0, or the lowest
    # point drawn when lower), dashed.
    floor = min(0.0, *(float(np.min(ln.get_data_3d()[2])) for ln in solid))
    (foot,) = [ln for ln in lines if ln.get_gid() == "footprint"]
    ring = np.array(foot.get_data_3d()).T
    assert foot.get_linestyle() == "--" and np.all(ring[:, 2] == floor)
    np.testing.assert_allclose(ring[0], ring[-1])  # closed
    hull_xy = {tuple(p) for p in np.round(ring[:, :2], 12)}
    assert hull_xy <= {tuple(p) for p in np.round(robot.exit_points[:, :2], 12)}
    corners = robot.exit_points[:, :2]
    for k in (0, 1):  # the extreme exit points are on it
        assert ring[:, k].min() == corners[:, k].min() and ring[:, k].max() == corners[:, k].max()
    # Equal aspect: the box's sides in proportion to the data's ranges.
    limits = np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()])
    spans = limits[:, 1] - limits[:, 0]
    box = np.asarray(ax.get_box_aspect(), dtype=float)
    np.testing.assert_allclose(box / box.max(), spans / spans.max(), rtol=1e-9)
    lo = np.minimum(robot.exit_points.min(axis=0), b.min(axis=0))
    hi = np.maximum(robot.exit_points.max(axis=0), b.max(axis=0))
    assert np.all(limits[:, 0] < lo) and np.all(limits[:, 1] > hi)  # markers not clipped
    ax.figure.canvas.draw()


@pytest.mark.parametrize("name", ["cogiro", "fc8"])
def test_plot_robot_sag_scale_exaggerates_the_offset_from_each_chord(name, home_statics, robots):
    robot, st = robots[name], home_statics[name]
    true = np.array(
        [ln.get_data_3d() for ln in P.plot_robot(robot, st, n=31).get_lines()[: 2 * robot.m : 2]]
    ).transpose(0, 2, 1)
    ax = P.plot_robot(robot, st, n=31, sag_scale=7.0)
    drawn = np.array([ln.get_data_3d() for ln in ax.get_lines()[: 2 * robot.m : 2]])
    drawn = drawn.transpose(0, 2, 1)
    a, b = true[:, :1], true[:, -1:]
    e = (b - a) / np.linalg.norm(b - a, axis=-1, keepdims=True)

    def offset(p):
        d = p - a
        return d - np.sum(d * e, axis=-1, keepdims=True) * e

    np.testing.assert_allclose(drawn[:, [0, -1]], true[:, [0, -1]], atol=1e-12)  # ends stay
    np.testing.assert_allclose(offset(drawn), 7.0 * offset(true), atol=1e-9)
    assert "sag drawn × 7" in ax.get_title()
    assert "sag" not in P.plot_robot(robot, st).get_title()  # 1: true scale, not stated
    # "auto": the largest sag drawn as at least SAG_SCALE_FRACTION of the robot's size.
    k = P.visible_sag_scale(robot, st)
    sag = float(PoseAnalysis.solve(robot, robot.home_pose).sag.max())
    pts = np.concatenate([robot.exit_points, st.pose.transform(robot.attachments)])
    size = float(np.ptp(pts, axis=0).max())
    assert k >= 1 and (k == 1 or k * sag <= P.SAG_SCALE_FRACTION * size * (1 + 1e-9))
    if k > 1:
        assert 2.5 * k * sag > P.SAG_SCALE_FRACTION * size  # rounded down to 1, 2 or 5 × 10^n
    mantissa = k / 10 ** np.floor(np.log10(k))
    assert min(abs(mantissa - m) for m in (1, 2, 5)) < 1e-9
    assert f"× {k:g}" in P.plot_robot(robot, st, sag_scale="auto").get_title() or k == 1
    for bad in (0.0, -1.0, np.inf, "big", True):
        with pytest.raises(InvalidInputError, match="sag_scale"):
            P.plot_robot(robot, st, sag_scale=bad)  # type: ignore[arg-type]


def test_plot_robot_spring_statics_draws_straight_cables(home_statics, robots):
    robot = robots["r8"]
    st = S.inverse_statics(robot, robot.home_pose, model="spring")
    fig = plt.figure()
    ax3 = fig.add_subplot(projection="3d")
    assert P.plot_robot(robot, st, ax3, annotate=True) is ax3
    dashed = [ln for ln in ax3.get_lines() if ln.get_linestyle() == "--"]
    assert [ln.get_gid() for ln in dashed] == ["footprint"]  # no chords


def test_plot_robot_rejects_2d_axes(home_statics, robots):
    _, ax = plt.subplots()
    with pytest.raises(InvalidInputError, match="3D"):
        P.plot_robot(robots["r8"], home_statics["r8"], ax)


@pytest.mark.parametrize("component", ["z", "norm", "x", "rotation", "ry"])
def test_plot_pose_error_list_and_dict(component, robots):
    robot = robots["cogiro"]
    loads = [0.0, 10.0, 20.0]
    res = [
        S.pose_error(robot, robot.home_pose, loads, model=m, commanded=m)
        for m in ("catenary", "spring")
    ]
    ax = P.plot_pose_error(res, component=component)
    assert isinstance(ax, Axes) and len(ax.get_lines()) >= 2
    np.testing.assert_allclose(ax.get_lines()[0].get_xdata(), loads)
    if component == "z":
        np.testing.assert_allclose(ax.get_lines()[0].get_ydata(), 1e3 * res[0].position_error[:, 2])
    _, ax2 = plt.subplots()
    assert P.plot_pose_error({"a": res[0], "b": res[1]}, ax2, component=component) is ax2
    ax2.figure.canvas.draw()


def test_plot_pose_error_wrench_loads_and_bad_component(robots):
    robot = robots["r8"]
    res = S.pose_error(robot, robot.home_pose, [[0, 0, -f, 0, 0, 0] for f in (0.0, 5.0, 10.0)])
    ax = P.plot_pose_error([res])
    np.testing.assert_allclose(ax.get_lines()[0].get_xdata(), [0.0, 5.0, 10.0])
    assert "force" in ax.get_xlabel()
    with pytest.raises(InvalidInputError, match="component"):
        P.plot_pose_error([res], component="w")  # type: ignore[arg-type]


@pytest.mark.parametrize("name", NAMES)
def test_plot_frequencies_and_mode_labels(name, home_statics, robots):
    robot, st = robots[name], home_statics[name]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        modes = {
            m: D.natural_frequencies(robot, st, method=m, n_modes=12)
            for m in ("spring", "spring-geometric", "sag-static", "dsm")
        }
    for md in modes.values():
        labels = md.labels
        assert len(labels) == md.frequencies.size
        assert set(labels) <= {"platform", "cable"}
    ax = P.plot_frequencies(modes)
    assert isinstance(ax, Axes)
    assert [t.get_text() for t in ax.get_xticklabels()] == list(modes)
    # Every frequency is drawn once (platform and cable bars together).
    drawn = sum(len(c.get_segments()) for c in ax.collections)
    assert drawn == sum(md.frequencies.size for md in modes.values())
    ax.figure.canvas.draw()
    assert isinstance(P.plot_frequencies(list(modes.values())), Axes)


def test_plot_frf_marks_modes(home_statics, robots):
    robot, st = robots["cogiro"], home_statics["cogiro"]
    frf = D.frequency_response(robot, st, np.linspace(0.5, 10.0, 300))
    modes = D.natural_frequencies(robot, st, fmax=10.0)
    ax = P.plot_frf(frf, modes=modes)
    assert isinstance(ax, Axes) and ax.get_yscale() == "log"
    np.testing.assert_allclose(ax.get_lines()[0].get_ydata(), np.abs(frf.receptance[:, 2, 2]))
    marks = ax.collections[0].get_segments()
    np.testing.assert_allclose([m[0, 0] for m in marks], modes.frequencies)
    _, ax2 = plt.subplots()
    assert P.plot_frf(frf, ax2, dof=4, modes=[1.0, 5.0, 50.0]) is ax2
    assert "rad" in ax2.get_ylabel()
    assert len(ax2.collections[0].get_segments()) == 2
    with pytest.raises(InvalidInputError, match="dof"):
        P.plot_frf(frf, dof=6)


def test_plot_frf_styles_modes_phase_peaks_and_legend_off_the_data(home_statics, robots):
    robot, st = robots["cogiro"], home_statics["cogiro"]
    frf = D.frequency_response(robot, st, np.linspace(0.5, 10.0, 600))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", D.ModelValidityWarning)
        modes = D.natural_frequencies(robot, st, fmax=10.0)
    peaks = D.frf_peaks(frf, modes, dof=2)
    fig, (ax, ax_ph) = plt.subplots(2, 1, sharex=True, layout="constrained")
    assert P.plot_frf(frf, (ax, ax_ph), dof=2, modes=modes, peaks=peaks) is ax
    # Platform modes: solid blue, wider; cable modes: thin dashed red; one collection each axes.
    marks = ax.collections[0]
    np.testing.assert_allclose([m[0, 0] for m in marks.get_segments()], modes.frequencies)
    plat = np.asarray(modes.labels) == "platform"
    assert plat.any() and (~plat).any()
    styles = marks.get_linestyles()
    widths = marks.get_linewidths()
    colors = marks.get_colors()
    for k, p in enumerate(plat):
        dashed = styles[k][1] is not None  # (offset, dash pattern); None: solid
        assert dashed != p
        assert widths[k] == (1.0 if p else 0.5)
        expected = matplotlib.colors.to_rgba(P.PLATFORM_COLOR if p else P.CABLE_COLOR, 0.75)
        np.testing.assert_allclose(colors[k], expected)
    # The phase on the second axes, with the same marks.
    np.testing.assert_allclose(ax_ph.get_lines()[0].get_ydata(), frf.phase(2))
    assert len(ax_ph.collections[0].get_segments()) == modes.frequencies.size
    assert "rad" in ax_ph.get_ylabel() and ax_ph.get_xlabel().startswith("frequency")
    # Peak markers where the peaks are.
    drawn = np.concatenate([ln.get_xdata() for ln in ax.get_lines()[1:]])
    np.testing.assert_allclose(np.sort(drawn), sorted(p.frequency for p in peaks))
    # The legend stands outside the axes: it overlaps neither the curve's axes nor the phase.
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    leg = ax.get_legend().get_window_extent(renderer)
    for a in (ax, ax_ph):
        box = a.get_window_extent(renderer)
        assert leg.y0 >= box.y1 - 0.5 or leg.y1 <= box.y0 + 0.5
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "platform mode" in labels and "cable mode" in labels
    # An array of two axes (plt.subplots) works too; three do not.
    _, axs = plt.subplots(2, 1)
    assert P.plot_frf(frf, axs, modes=modes) is axs[0]
    _, axs3 = plt.subplots(3, 1)
    with pytest.raises(InvalidInputError, match="ax"):
        P.plot_frf(frf, axs3)


@pytest.mark.parametrize("name", ["fc8", "camera4"])
def test_plot_tensions_bars_against_bounds(name, home_statics, robots):
    robot, st = robots[name], home_statics[name]
    ax = P.plot_tensions(robot, st)
    bars = ax.patches
    assert len(bars) == 2 * robot.m
    np.testing.assert_allclose([b.get_height() for b in bars[: robot.m]], st.tensions)
    np.testing.assert_allclose([b.get_height() for b in bars[robot.m :]], st.tensions_exit)
    lows = ax.collections[0].get_segments()
    np.testing.assert_allclose([s[0, 1] for s in lows], robot.tension_min)
    if np.all(np.isfinite(robot.tension_max)):
        highs = ax.collections[1].get_segments()
        np.testing.assert_allclose([s[0, 1] for s in highs], robot.tension_max)
    assert ax.get_ylabel() == "tension [N]"
    # The bounds span more than a decade over the tensions: a log axis (else linear from 0).
    assert ax.get_yscale() == "log"
    assert P.plot_tensions(robot, st, scale="linear").get_ylim()[0] == 0.0
    assert [t.get_text() for t in ax.get_xticklabels()] == list(robot.cable_names)
    ax.figure.canvas.draw()
    leg = ax.get_legend().get_window_extent()
    assert leg.y0 >= ax.get_window_extent().y1 - 0.5  # above the bars, off the data
    spring = S.inverse_statics(robot, robot.home_pose, model="spring")
    assert isinstance(P.plot_tensions(robot, spring), Axes)
    with pytest.raises(InvalidInputError, match="statics"):
        P.plot_tensions(robot, None)  # type: ignore[arg-type]
    with pytest.raises(InvalidInputError, match="scale"):
        P.plot_tensions(robot, st, scale="symlog")  # type: ignore[arg-type]


def _stub_sweep(shuffle: bool):
    xs, ys, zs = np.linspace(-1, 1, 4), np.linspace(-2, 0, 3), np.array([0.5, 1.0])
    gx, gy, gz = np.meshgrid(xs, ys, zs, indexing="ij")
    pos = np.stack([gx.ravel(), gy.ravel(), gz.ravel()], axis=1)
    if shuffle:
        pos = pos[np.random.default_rng(1).permutation(len(pos))]
    poses = np.concatenate([pos, np.zeros_like(pos)], axis=1)
    value = 10 * pos[:, 0] + pos[:, 1] + 100 * pos[:, 2]
    value[0] = np.nan
    per_cable = np.stack([value, -value], axis=1)
    data = {"first_frequency_dsm": value, "tensions": per_cable}
    return SimpleNamespace(poses=poses, status=np.zeros(len(pos), int), data=data), xs, ys, zs


@pytest.mark.parametrize("shuffle", [False, True])
def test_plot_workspace_slice_maps_values_to_their_cells(shuffle):
    sw, xs, ys, zs = _stub_sweep(shuffle)
    ax = P.plot_workspace_slice(sw, "first_frequency_dsm", axis="z", index=1)
    assert isinstance(ax, Axes)
    mesh = ax.collections[0]
    arr = np.ma.filled(mesh.get_array(), np.nan).reshape(ys.size, xs.size)
    expected = 10 * xs[None, :] + ys[:, None] + 100 * zs[1]
    first = sw.poses[0, :3]
    if first[2] == zs[1]:  # the NaN pose lies on this slice
        expected[np.flatnonzero(ys == first[1])[0], np.flatnonzero(xs == first[0])[0]] = np.nan
    np.testing.assert_allclose(arr, expected)
    assert "Hz" in ax.figure.axes[-1].get_ylabel()  # the colorbar
    ax2 = P.plot_workspace_slice(sw, "tensions", axis="x", index=-1, component=1)
    assert ax2.get_xlabel().startswith("y") and ax2.get_ylabel().startswith("z")
    # Scaled values in another unit (a pose error in mm), and no colour bar on request.
    fig, ax3 = plt.subplots()
    P.plot_workspace_slice(sw, "first_frequency_dsm", ax3, index=1, scale=1e3, unit="mHz")
    scaled = np.ma.filled(ax3.collections[0].get_array(), np.nan).reshape(ys.size, xs.size)
    np.testing.assert_allclose(scaled, 1e3 * arr)
    assert fig.axes[-1].get_ylabel() == "first_frequency_dsm [mHz]"
    fig4, ax4 = plt.subplots()
    P.plot_workspace_slice(sw, "first_frequency_dsm", ax4, colorbar=False)
    assert fig4.axes == [ax4]


def test_plot_workspace_slice_bad_input():
    sw, *_ = _stub_sweep(False)
    with pytest.raises(InvalidInputError, match="quantity"):
        P.plot_workspace_slice(sw, "nope")
    with pytest.raises(InvalidInputError, match="component"):
        P.plot_workspace_slice(sw, "tensions")
    with pytest.raises(InvalidInputError, match="index"):
        P.plot_workspace_slice(sw, "first_frequency_dsm", index=2)
    with pytest.raises(InvalidInputError, match="axis"):
        P.plot_workspace_slice(sw, "first_frequency_dsm", axis="w")  # type: ignore[arg-type]
    with pytest.raises(InvalidInputError, match="scale"):
        P.plot_workspace_slice(sw, "first_frequency_dsm", scale=0.0)


def real_workspace():
    """The workspace module (the real one: sweeps run in the Rust core)."""
    from cdpr_fast import workspace as ws

    return ws


def test_plot_workspace_slice_of_a_real_sweep(robots):
    ws = real_workspace()
    robot = robots["r8"]
    poses = ws.grid(robot, x=(-0.5, 0.5, 3), y=(-0.5, 0.5, 4), z=1.0)
    res = ws.sweep(robot, poses, parallel=False)
    for q in ("first_frequency_dsm", "pose_error_catenary"):
        ax = P.plot_workspace_slice(res, q)
        arr = ax.collections[0].get_array()
        assert arr.size == 12


# -- the report --------------------------------------------------------------------------------

PNG = b"\x89PNG\r\n\x1a\n"
DATA_PNG = "data:image/png;base64,"


class _Refs(HTMLParser):
    """Every ``src``/``href`` of a page, its ``id``s, its figures and its ``<pre>`` blocks."""

    def __init__(self) -> None:
        super().__init__()
        self.refs: list[str] = []
        self.ids: set[str] = set()
        self.figures: dict[str, str] = {}  # figure id -> its image's src
        self._figure: str | None = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.refs += [v for k, v in attrs if k in ("src", "href") and v is not None]
        if a.get("id"):
            self.ids.add(a["id"])
        if tag == "figure":
            self._figure = a.get("id")
        if tag == "img" and self._figure is not None:
            self.figures[self._figure] = a.get("src") or ""


def _check_page(page: Path) -> dict[str, bytes]:
    """The page stands alone: returns its figures (id -> PNG bytes) after checking that every
    image is an embedded PNG, every link an anchor of the page or report.json beside it, and
    nothing else is loaded (no script, stylesheet or external link)."""
    text = page.read_text(encoding="utf-8")
    parser = _Refs()
    parser.feed(text)
    for ref in parser.refs:
        if ref.startswith(DATA_PNG):
            assert base64.b64decode(ref[len(DATA_PNG) :], validate=True)[:8] == PNG
        elif ref.startswith("#"):
            assert ref[1:] in parser.ids, ref
        else:  # the one file link: the numbers beside the page, not needed to read it
            assert ref == "report.json" and (page.parent / ref).is_file(), ref
    assert "<link" not in text and "<script" not in text and "@import" not in text
    assert "url(" not in text
    # No web address outside the echoed robot file.
    assert "http" not in re.sub(r"<pre><code>.*?</code></pre>", "", text, flags=re.S)
    assert all(src.startswith(DATA_PNG) for src in parser.figures.values())
    return {k: base64.b64decode(v[len(DATA_PNG) :]) for k, v in parser.figures.items()}


@pytest.mark.parametrize("name", ["r8", "cogiro"])
def test_report_writes_one_page_and_its_numbers(name, tmp_path, robots, home_statics):
    robot = robots[name]
    page = write_report(robot, tmp_path / "out", workspace_shape=(3, 3))
    assert page == tmp_path / "out" / PAGE and page.is_file()
    # The page, the numbers and the manifest: no figure files beside them.
    assert sorted(p.name for p in page.parent.iterdir()) == [
        ".cdpr_fast_report.json",
        "report.html",
        "report.json",
    ]
    figures = _check_page(page)
    assert {
        "robot",
        "tensions",
        "pose_error",
        "frequencies",
        "frf",
        "workspace_frequency",
        "workspace_pose_error",
        "workspace_feasible",
    } <= set(figures)
    data = json.loads((page.parent / "report.json").read_text())
    st = home_statics[name]
    np.testing.assert_allclose(data["statics"]["catenary"]["tensions"], st.tensions, rtol=1e-15)
    assert len(data["workspace"]["status_frequency"]) == 9
    html = page.read_text()
    for section in ("Statics", "Cartesian stiffness", "Pose error", "Natural frequencies", "FRF"):
        assert section in html or section.lower() in html.lower()


def _text(html: str) -> str:
    """The page's text, tags removed and entities decoded."""
    from html import unescape

    return unescape(re.sub(r"<[^>]+>", "", html))


def test_report_echoes_its_input_and_states_its_assumptions(tmp_path, robots):
    robot = robots["camera4"]
    page = write_report(robot, tmp_path / "a", loads=[1.0], n_modes=3, workspace_shape=None)
    html = page.read_text()
    text = _text(html)
    # The robot file, collapsible: by default as the package writes it.
    body = re.search(r"<details><summary>[^<]*</summary><pre><code>(.*?)</code></pre>", html, re.S)
    assert body is not None
    from html import unescape

    assert unescape(body.group(1)) == robot.to_toml_string()
    # The call that wrote it, with its arguments.
    assert (
        f"write_report(<Robot 'Camera4'>, '{tmp_path / 'a'}', pose=None, loads=[1.0], "
        "n_modes=3, workspace_shape=None)" in text
    )
    # The assumptions, with this pose's numbers.
    data = json.loads((page.parent / "report.json").read_text())
    ax = data["assumptions"]["axial_inertia"]
    an = PoseAnalysis.solve(robot, robot.home_pose)
    assert ax["axial_frequency"] == pytest.approx(float(an.axial_frequencies.min()), rel=1e-12)
    assert ax["frequency"] >= data["frf"]["fmax"]
    assert ax["fraction"] == pytest.approx(ax["frequency"] / ax["axial_frequency"])
    assert data["command"].startswith("write_report(")
    for words in (
        "Assumptions",
        "Fixed exit points",
        "pulley kinematics",
        "shallow-sag",
        "Irvine–Caughey",
        "No axial inertia",
        f"{100 * ax['fraction']:.3g} % of the lowest first axial frequency",
        "1.05 ×",
        "frequencies in Hz",
        "SI",
    ):
        assert words in text, words
    assert ("No warnings." in text) == (not data["warnings"])
    # Given text and an argv (as the CLI passes them) are echoed as they are.
    toml = "# my robot file\n" + robot.to_toml_string()
    page = write_report(
        robot,
        tmp_path / "b",
        loads=[1.0],
        n_modes=3,
        workspace_shape=None,
        command=["cdpr-fast", "report", "my robot.toml", "--out", "b"],
        robot_toml=toml,
    )
    text = _text(page.read_text())
    assert "cdpr-fast report 'my robot.toml' --out b" in text and "# my robot file" in text
    for bad in ({"command": 3}, {"command": [b"x"]}, {"robot_toml": b"x"}):
        with pytest.raises(InvalidInputError, match=next(iter(bad))):
            write_report(robot, tmp_path / "c", workspace_shape=None, **bad)
    assert not (tmp_path / "c").exists()


def test_report_warnings_are_listed(tmp_path, robots, monkeypatch):
    from cdpr_fast import report as R
    from cdpr_fast.errors import warn as cdpr_warn

    plot = R.plot_tensions

    def plot_and_warn(*args, **kwargs):
        # A warning of the package (they go through cdpr_fast.errors.warn, which the report
        # collects per thread without touching the global warning filters).
        cdpr_warn("something to know", UserWarning)
        return plot(*args, **kwargs)

    monkeypatch.setattr(R, "plot_tensions", plot_and_warn)
    page = write_report(robots["camera4"], tmp_path, loads=[1.0], n_modes=3, workspace_shape=None)
    text = _text(page.read_text())
    assert "something to know" in text and "No warnings." not in text


def test_report_figures_units_and_sag_scale(tmp_path, robots):
    robot = robots["cogiro"]
    page = write_report(robot, tmp_path / "out", workspace_shape=(3, 3))
    html = page.read_text()
    figures = _check_page(page)
    captions = dict(re.findall(r'<figure id="([^"]+)".*?<figcaption>(.*?)</figcaption>', html))
    assert set(captions) == set(figures)
    units = {
        "robot": "in m",
        "tensions": "[N]",
        "pose_error": "[mm]",
        "frequencies": "[Hz]",
        "frf": "[m/N]",
        "workspace_frequency": "[Hz]",
        "workspace_pose_error": "[mm]",
        "workspace_cable_modes": "[-]",
        "workspace_feasible": "[m]",
    }
    for fig_id, caption in captions.items():
        assert units[fig_id] in caption, fig_id
    data = json.loads((page.parent / "report.json").read_text())
    k = data["assumptions"]["sag_drawn_scale"]
    st = S.inverse_statics(robot, robot.home_pose)
    assert k == P.visible_sag_scale(robot, st, 0.05) > 1  # CoGiRo's sag is 0.2 % of a chord
    assert f"drawn {k:g} times its true size" in captions["robot"]
    assert "sag [mm]" in html and "ΔL0 [mm]" in html


def test_report_frf_peaks_tension_chart_and_maps(tmp_path, robots):
    robot = robots["cogiro"]
    page = write_report(robot, tmp_path / "out", workspace_shape=(3, 3))
    figures = _check_page(page)
    assert {"tensions", "frf", "workspace_frequency"} <= set(figures)
    data = json.loads((page.parent / "report.json").read_text())
    frf = data["frf"]
    assert frf["dof"] == 2 and frf["peaks"]
    band = data["dsm_band"]
    for pk in frf["peaks"]:
        assert pk["mode_index"] is not None
        assert pk["mode_frequency"] == band["frequencies"][pk["mode_index"]]
        assert pk["label"] == band["labels"][pk["mode_index"]]
    assert any(pk["label"] == "platform" for pk in frf["peaks"])
    text = page.read_text()
    assert "Frequency response" in text and "peak [Hz]" in text and "τ_min" in text
    # The cable-mode interference map once the sweep has that quantity.
    have_near = "cable_modes_near_first_platform_mode" in data["workspace"]["data"]
    assert ("workspace_cable_modes" in figures) == have_near
    # The mode table pairs the static models' modes with the DSM's platform modes by shape.
    pairs = data["mode_pairs"]
    sel = pairs["dsm"]
    assert 1 <= len(sel["frequencies"]) <= 6
    assert all(share > 0.5 for share in sel["platform_share"])
    assert "DSM vs spring [%]" in text and "cable modes ±10 % [Hz]" in text
    n_spring = len(data["modes"]["spring"]["frequencies"])
    for method, listed in pairs["pairs"].items():
        assert len({q["dsm_index"] for q in listed}) == len(listed)  # one to one
        assert len({q["index"] for q in listed}) == len(listed)
        for q in listed:
            assert q["dsm_frequency"] == sel["frequencies"][q["dsm_index"]]
            assert q["frequency"] == data["modes"][method]["frequencies"][q["index"]]
            assert q["mac"] >= 0.5
    for q in pairs["pairs"]["spring"]:  # each paired spring frequency is on the DSM row
        assert f"<td>{q['frequency']:.5g}</td>" in text
    unpaired = set(range(n_spring)) - {q["index"] for q in pairs["pairs"]["spring"]}
    for i in unpaired:  # named in the note below the table
        assert f"#{i + 1} {data['modes']['spring']['frequencies'][i]:.4g} Hz" in text


def test_report_with_the_real_workspace(tmp_path, robots):
    real_workspace()
    calls = []
    page = write_report(
        robots["cogiro"], tmp_path, workspace_shape=(4, 3), progress=lambda *a: calls.append(a)
    )
    figures = _check_page(page)
    assert "workspace_frequency" in figures and "workspace_pose_error" in figures
    # Progress through the callback: steps done of their total, ending at the total.
    done = [d for d, _ in calls]
    assert calls[0][0] == 0 and done == sorted(done) and calls[-1][0] == calls[-1][1]


def test_report_bad_input(tmp_path, robots):
    robot = robots["r8"]
    with pytest.raises(InvalidInputError, match="loads"):
        write_report(robot, tmp_path, loads=[-1.0])
    with pytest.raises(InvalidInputError, match="n_modes"):
        write_report(robot, tmp_path, n_modes=0)
    with pytest.raises(InvalidInputError, match="workspace_shape"):
        write_report(robot, tmp_path, workspace_shape=(3,))  # type: ignore[arg-type]
    with pytest.raises(InvalidInputError, match="pose"):
        write_report(robot, tmp_path, pose=[0, 0, np.nan])
    assert not (tmp_path / PAGE).exists()


def test_feasibility_slice_classes_and_errors(r8):
    from cdpr_fast.errors import InvalidInputError
    from cdpr_fast.plotting import FEASIBILITY_CLASSES, plot_feasibility_slice
    from cdpr_fast.workspace import grid

    g = np.asarray(grid(r8, x=(-1.0, 1.0, 3), y=(-1.0, 1.0, 2), z=1.0))
    cat = np.array([True, True, False, True, True, False])
    spr = np.array([True, False, False, True, False, True])
    ax = plot_feasibility_slice(g, cat, spr)
    mesh = ax.collections[0]
    # Codes 2·catenary + spring, cell (ix, iy) drawn at row iy, column ix.
    codes = np.asarray(mesh.get_array()).reshape(2, 3)
    np.testing.assert_array_equal(codes.T.reshape(-1), 2 * cat + spr)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == [FEASIBILITY_CLASSES[k] for k in sorted(set(2 * cat + spr))]
    with pytest.raises(InvalidInputError):
        plot_feasibility_slice(g, cat[:3], spr)
    with pytest.raises(InvalidInputError):
        plot_feasibility_slice(np.vstack([g, g[:1]]), np.r_[cat, True], np.r_[spr, True])


def test_plot_measured_frf_draws_the_measurement_and_each_model():
    f = np.linspace(1.0, 3.0, 21)
    h = 1.0 / (4.0 * (1 + 0.02j) - f**2)
    _, (ax_m, ax_p) = plt.subplots(2)
    out = P.plot_measured_frf(
        f, h, {"before": 2 * h, "after": h}, (ax_m, ax_p), output="z", input="z", modes=[2.0, 9.0]
    )
    assert out is ax_m and ax_m.get_yscale() == "log"
    lines = ax_m.get_lines()
    assert [ln.get_label() for ln in lines] == ["measured |H_zz|", "before", "after"]
    np.testing.assert_allclose(lines[1].get_ydata(), 2 * np.abs(h))
    assert ax_m.get_ylabel() == "|H_zz| [m/N]" and ax_p.get_xlabel() == "frequency [Hz]"
    assert len(ax_m.collections[0].get_segments()) == 1  # 9 Hz lies outside the band
    assert P.frf_unit("rx", "z") == "rad/N" and P.frf_unit("x", "rz") == "m/(N m)"
    with pytest.raises(InvalidInputError, match="models"):
        P.plot_measured_frf(f, h, {"short": h[:3]})
