"""Plots (Agg) and the HTML report: each plot draws and returns its Axes; the report's HTML
references only files it wrote."""

from __future__ import annotations

import json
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
from cdpr_fast.errors import InvalidInputError
from cdpr_fast.report import write_report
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
    dashed = [ln for ln in lines if ln.get_linestyle() == "--"]
    assert len(solid) == robot.m and len(dashed) == robot.m
    # Each profile runs from the exit point to the attachment.
    b = home_statics[name].pose.transform(robot.attachments)
    for i, ln in enumerate(solid):
        xyz = np.array(ln.get_data_3d()).T
        np.testing.assert_allclose(xyz[0], robot.exit_points[i], atol=1e-12)
        np.testing.assert_allclose(xyz[-1], b[i], atol=1e-9)
    ax.figure.canvas.draw()


def test_plot_robot_spring_statics_draws_straight_cables(home_statics, robots):
    robot = robots["r8"]
    st = S.inverse_statics(robot, robot.home_pose, model="spring")
    fig = plt.figure()
    ax3 = fig.add_subplot(projection="3d")
    assert P.plot_robot(robot, st, ax3, annotate=True) is ax3
    assert not [ln for ln in ax3.get_lines() if ln.get_linestyle() == "--"]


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
    assert [t.get_text() for t in ax.get_xticklabels()] == list(robot.cable_names)
    ax.figure.canvas.draw()
    leg = ax.get_legend().get_window_extent()
    assert leg.y0 >= ax.get_window_extent().y1 - 0.5  # above the bars, off the data
    spring = S.inverse_statics(robot, robot.home_pose, model="spring")
    assert isinstance(P.plot_tensions(robot, spring), Axes)
    with pytest.raises(InvalidInputError, match="statics"):
        P.plot_tensions(robot, None)  # type: ignore[arg-type]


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


class _Refs(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.refs: list[str] = []

    def handle_starttag(self, tag, attrs):
        self.refs += [v for k, v in attrs if k in ("src", "href") and v is not None]


def _check_page(index: Path) -> list[str]:
    text = index.read_text(encoding="utf-8")
    parser = _Refs()
    parser.feed(text)
    for ref in parser.refs:
        assert "://" not in ref and not ref.startswith("/"), ref
        assert (index.parent / ref).is_file(), ref
    assert "<link" not in text and "<script" not in text and "@import" not in text
    assert "http" not in text
    return parser.refs


@pytest.mark.parametrize("name", ["r8", "cogiro"])
def test_report_writes_html_and_figures(name, tmp_path, robots, home_statics):
    robot = robots[name]
    index = write_report(robot, tmp_path / "out", workspace_shape=(3, 3))
    assert index == tmp_path / "out" / "index.html" and index.is_file()
    refs = _check_page(index)
    pngs = {r for r in refs if r.endswith(".png")}
    assert {
        "robot.png",
        "pose_error.png",
        "frequencies.png",
        "frf.png",
        "workspace_frequency.png",
        "workspace_pose_error.png",
    } <= pngs
    for png in pngs:
        assert (index.parent / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    data = json.loads((index.parent / "report.json").read_text())
    st = home_statics[name]
    np.testing.assert_allclose(data["statics"]["catenary"]["tensions"], st.tensions, rtol=1e-15)
    assert len(data["workspace"]["status_frequency"]) == 9
    html = index.read_text()
    for section in ("Statics", "Cartesian stiffness", "Pose error", "Natural frequencies", "FRF"):
        assert section in html or section.lower() in html.lower()


def test_report_frf_peaks_tension_chart_and_maps(tmp_path, robots):
    robot = robots["cogiro"]
    index = write_report(robot, tmp_path / "out", workspace_shape=(3, 3))
    refs = _check_page(index)
    assert {"tensions.png", "frf.png", "workspace_frequency.png"} <= set(refs)
    data = json.loads((index.parent / "report.json").read_text())
    frf = data["frf"]
    assert frf["dof"] == 2 and frf["peaks"]
    band = data["dsm_band"]
    for pk in frf["peaks"]:
        assert pk["mode_index"] is not None
        assert pk["mode_frequency"] == band["frequencies"][pk["mode_index"]]
        assert pk["label"] == band["labels"][pk["mode_index"]]
    assert any(pk["label"] == "platform" for pk in frf["peaks"])
    text = index.read_text()
    assert "Frequency response" in text and "peak [Hz]" in text and "τ_min" in text
    # The cable-mode interference map once the sweep has that quantity.
    have_near = "cable_modes_near_first_platform_mode" in data["workspace"]["data"]
    assert ("workspace_cable_modes.png" in refs) == have_near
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
    index = write_report(
        robots["cogiro"], tmp_path, workspace_shape=(4, 3), progress=lambda *a: calls.append(a)
    )
    refs = _check_page(index)
    assert "workspace_frequency.png" in refs and "workspace_pose_error.png" in refs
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
    assert not (tmp_path / "index.html").exists()
