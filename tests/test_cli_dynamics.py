"""The cdpr-fast subcommands modes, frf, workspace and report: each on each example robot (exit
code 0, JSON parses, values equal the API's), one-line errors with exit code 2, warnings, and the
progress bar."""

from __future__ import annotations

import html
import io
import json
import subprocess
import sys
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from cdpr_fast import dynamics as D
from cdpr_fast.cli import MODE_METHODS, default_frf_band, default_workspace_box, main, progress_bar

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
ROBOT_FILES = sorted(EXAMPLES.glob("*.toml"))
R8 = str(EXAMPLES / "r8.toml")


def run_json(args, capsys):
    code = main([*args, "--json"])
    out = capsys.readouterr()
    assert code == 0, out.err
    return json.loads(out.out), out.err


def real_workspace():
    """The workspace module (the real one: sweeps run in the Rust core)."""
    from cdpr_fast import workspace as ws

    return ws


@pytest.mark.parametrize("path", ROBOT_FILES, ids=lambda p: p.stem)
def test_modes_json_matches_the_api(path, capsys, robots, home_statics):
    data, _ = run_json(["modes", str(path)], capsys)
    robot, st = robots[path.stem], home_statics[path.stem]
    assert list(data["methods"]) == list(MODE_METHODS)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for method in MODE_METHODS:
            md = D.natural_frequencies(robot, st, method=method, n_modes=12)
            got = data["methods"][method]
            np.testing.assert_allclose(got["frequencies"], md.frequencies, rtol=1e-15)
            assert len(got["labels"]) == md.frequencies.size
            assert got["labels"][: len(md.labels)] == md.labels
    assert len(data["methods"]["dsm"]["frequencies"]) == 12


def test_modes_options_and_table(capsys, r8, home_statics):
    data, _ = run_json(["modes", R8, "--fmax", "2.0"], capsys)
    for md in data["methods"].values():
        assert all(f <= 2.0 for f in md["frequencies"])
    robot, st = r8, home_statics["r8"]
    n_below = D.natural_frequencies(robot, st, fmax=2.0).frequencies.size
    assert len(data["methods"]["dsm"]["frequencies"]) == n_below
    data, _ = run_json(["modes", R8, "--n-modes", "3"], capsys)
    assert [len(m["frequencies"]) for m in data["methods"].values()] == [3, 3, 3, 3]
    assert main(["modes", R8, "--n-modes", "90"]) == 0  # #83 is the first platform mode
    out = capsys.readouterr().out
    assert "spring-geom." in out and "DSM mode" in out and "first platform mode" in out


@pytest.mark.parametrize("path", ROBOT_FILES, ids=lambda p: p.stem)
def test_frf_json_matches_the_api(path, capsys, robots, home_statics):
    args = ["frf", str(path), "--fmin", "0.2", "--fmax", "6", "--n", "300"]
    data, _ = run_json(args, capsys)
    robot, st = robots[path.stem], home_statics[path.stem]
    f = np.linspace(0.2, 6.0, 300)
    h = D.frequency_response(robot, st, f).receptance[:, 2, 2]
    np.testing.assert_allclose(data["frequencies"], f, rtol=1e-14)
    np.testing.assert_allclose(data["receptance"]["real"], h.real, rtol=1e-15)
    np.testing.assert_allclose(data["receptance"]["imag"], h.imag, rtol=1e-15)
    np.testing.assert_allclose(data["magnitude"], np.abs(h), rtol=1e-15)
    mag = np.abs(h)
    for fp in data["peak_frequencies"]:
        i = int(np.argmin(np.abs(f - fp)))
        assert mag[i] >= mag[i - 1] and mag[i] >= mag[i + 1]  # a local maximum
    assert data["peak_frequencies"]  # every example has a resonance in 0.2-6 Hz


def test_frf_default_band_dof_and_table(capsys, r8, home_statics):
    data, err = run_json(["frf", R8, "--dof", "5", "--n", "500"], capsys)
    robot, st = r8, home_statics["r8"]
    lo, hi = default_frf_band(robot, st)
    assert data["frequencies"][0] == lo and data["frequencies"][-1] == pytest.approx(hi)
    assert data["dof"] == 5 and err == ""  # the default band stays clear of axial modes
    assert main(["frf", str(EXAMPLES / "camera4.toml"), "--fmax", "3"]) == 0
    out = capsys.readouterr().out
    assert "Camera4" in out and "|H_zz|" in out and "frequency [Hz]" in out


@pytest.mark.parametrize("name", ["cogiro", "r8"])
def test_frf_peaks_are_tied_to_their_modes(name, capsys, robots, home_statics):
    path = str(EXAMPLES / f"{name}.toml")
    data, err = run_json(["frf", path, "--n", "3000"], capsys)
    assert err == ""
    robot, st = robots[name], home_statics[name]
    f = np.asarray(data["frequencies"])
    frf = D.frequency_response(robot, st, f)
    np.testing.assert_allclose(data["phase"], frf.phase(2), rtol=1e-15)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        modes = D.natural_frequencies(robot, st, fmax=float(f[-1]))
    peaks = data["peaks"]
    assert [pk["frequency"] for pk in peaks] == data["peak_frequencies"]
    assert [pk["magnitude"] for pk in peaks] == data["peak_magnitudes"]
    for pk, ref in zip(peaks, D.frf_peaks(frf, modes, dof=2), strict=True):
        assert pk["mode_index"] == ref.mode_index is not None
        assert pk["mode_frequency"] == modes.frequencies[pk["mode_index"]]
        assert pk["label"] == modes.labels[pk["mode_index"]]
        assert -np.pi <= pk["phase"] <= 0.0
    assert main(["frf", path, "--n", "3000"]) == 0
    out = capsys.readouterr().out
    assert "DSM mode #" in out and "phase [rad]" in out and "mode [Hz]" in out
    n_plat = sum(pk["label"] == "platform" for pk in peaks)
    assert f"{n_plat} of {len(peaks)} peaks are platform modes" in out
    rows = out.splitlines()[3 : 3 + len(peaks)]
    for row, pk in zip(rows, peaks, strict=True):
        cells = row.split()
        assert cells[4] == str(pk["mode_index"] + 1) and cells[6] == pk["label"]


def test_frf_warning_is_one_line(capsys):
    # A band reaching 36 % of FC8's first axial cable frequency: the DSM warns, the CLI prints
    # the warning as one line and still succeeds.
    assert main(["frf", str(EXAMPLES / "fc8.toml"), "--fmax", "20", "--n", "100"]) == 0
    err = capsys.readouterr().err
    assert err.startswith("cdpr-fast frf: warning:") and err.count("\n") == 1
    assert "axial" in err


def _workspace_checks(robot, data, ws):
    bx, by = default_workspace_box(robot)
    poses = ws.grid(robot, x=(*bx, 3), y=(*by, 3), z=float(robot.home_pose.position[2]))
    res = ws.sweep(robot, poses, progress=False)
    np.testing.assert_allclose(data["poses"], np.asarray(res.poses))
    np.testing.assert_array_equal(data["status"], res.status)
    assert data["n_poses"] == 9
    for name, values in res.data.items():
        got = np.array(data["data"][name], dtype=float)  # JSON null -> NaN
        # JSON has neither NaN nor inf: both are null (no platform mode is inf; the status
        # columns tell it from a failure).
        v = np.asarray(values, dtype=float)
        v = np.where(np.isinf(v), np.nan, v)
        np.testing.assert_allclose(got, v, rtol=1e-15)
        if v.ndim == 1 and np.isfinite(v).any():
            assert data["summary"][name]["max"] == pytest.approx(np.nanmax(v), rel=1e-15)


@pytest.mark.parametrize("path", ROBOT_FILES, ids=lambda p: p.stem)
def test_workspace_json_matches_the_api(path, capsys, robots):
    ws = real_workspace()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        data, _ = run_json(["workspace", str(path), "--n", "3"], capsys)
        _workspace_checks(robots[path.stem], data, ws)


def test_workspace_grid_options_and_table(capsys):
    args = ["workspace", R8, "--x", "-0.4", "0.4", "3", "--y", "0.1", "--z", "0.8", "1.2", "2"]
    data, _ = run_json([*args, "--load", "2"], capsys)
    poses = np.array(data["poses"])
    assert poses.shape == (6, 6)
    assert set(poses[:, 0]) == {-0.4, 0.0, 0.4} and set(poses[:, 1]) == {0.1}
    assert set(poses[:, 2]) == {0.8, 1.2}
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "R8: workspace sweep of 6 poses" in out and "first_frequency_dsm" in out


@pytest.mark.parametrize("path", ROBOT_FILES, ids=lambda p: p.stem)
def test_report_on_each_robot(path, tmp_path, capsys, home_statics):
    out_dir = tmp_path / path.stem
    data, _ = run_json(
        ["report", str(path), "--out", str(out_dir), "--workspace-shape", "3", "2"], capsys
    )
    index = Path(data["index"])
    assert index == out_dir / "report.html" and index.is_file()
    assert data["files"] == ["report.html", "report.json"]  # the figures are in the page
    page = index.read_text()
    assert '<figure id="workspace_frequency"' in page
    # The command and the robot file that produced it are echoed on the page.
    assert f"cdpr-fast report {path} --out {out_dir} --workspace-shape 3 2" in page
    assert html.escape(path.read_text(encoding="utf-8")) in page
    saved = json.loads((out_dir / "report.json").read_text())
    st = home_statics[path.stem]
    np.testing.assert_allclose(
        saved["statics"]["catenary"]["unstrained_lengths"], st.unstrained_lengths, rtol=1e-15
    )


def test_report_text_and_no_workspace(tmp_path, capsys):
    args = ["report", str(EXAMPLES / "camera4.toml"), "--out", str(tmp_path), "--no-workspace"]
    assert main([*args, "--loads", "1", "3", "--n-modes", "5"]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"Camera4: wrote {tmp_path / 'report.html'} (2 files)")
    assert (tmp_path / "report.html").is_file()
    assert not list(tmp_path.glob("workspace*.png"))


BAD_POSE_INFEASIBLE = ["--pose", "0", "0", "1", "0", "0", "0.1"]


@pytest.mark.parametrize("command", ["modes", "frf", "workspace", "report"])
@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["missing.toml"], "not found"),
        ([R8, "--pose", "1", "2"], "--pose"),
        ([R8, "--pose", "nan", "0", "1"], "position"),
    ],
)
def test_errors_are_one_line_and_exit_code_2(command, args, needle, tmp_path, capsys):
    extra = ["--out", str(tmp_path)] if command == "report" else []
    assert main([command, *args, *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"cdpr-fast {command}: error:")
    assert needle in err and err.count("\n") == 1


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["modes", R8, *BAD_POSE_INFEASIBLE], "infeasible"),
        (["frf", R8, *BAD_POSE_INFEASIBLE], "infeasible"),
        (["modes", R8, "--n-modes", "0"], "n_modes"),
        (["modes", R8, "--fmax", "-1"], "fmax"),
        (["frf", R8, "--dof", "6"], "--dof"),
        (["frf", str(EXAMPLES / "camera4.toml"), "--dof", "3"], "--dof"),
        (["frf", R8, "--fmin", "5", "--fmax", "2"], "fmin"),
        (["frf", R8, "--n", "2"], "--n"),
        (["workspace", R8, "--x", "1", "2"], "--x"),
        (["workspace", R8, "--load", "1", "2"], "--load"),
        (["report", R8, "--out", "OUT", "--loads", "-1"], "loads"),
    ],
)
def test_bad_options_are_one_line_and_exit_code_2(args, needle, tmp_path, capsys):
    args = [str(tmp_path / "o") if a == "OUT" else a for a in args]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1


@pytest.mark.parametrize(
    "args", [["frf", R8, "--pose", "x"], ["modes", R8, "--n-modes"], ["report", R8]]
)
def test_argument_errors_are_one_line(args, capsys):
    with pytest.raises(SystemExit) as exc:
        main(args)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "error:" in err


def test_progress_bar_only_when_enabled():
    quiet = io.StringIO()  # not a terminal
    with progress_bar("job", stream=quiet) as bar:
        assert bar is None  # what the library functions get: silent
    assert quiet.getvalue() == ""
    loud = io.StringIO()
    with progress_bar("job", stream=loud, enabled=True) as bar:
        assert bar is not None
        bar(1, 4)
        bar(2, 4)
    text = loud.getvalue()
    assert text.startswith("\rjob") and "2/4" in text and "50%" in text
    assert text.endswith("\n")


def test_console_script_runs_a_new_subcommand():
    out = subprocess.run(
        [sys.executable, "-m", "cdpr_fast", "modes", str(EXAMPLES / "camera4.toml")],
        capture_output=True,
        text=True,
        check=True,
    )
    assert "sag-static" in out.stdout and out.stderr == ""
