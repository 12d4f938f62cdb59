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
