"""The cdpr-fast command line on hostile use: Ctrl-C, a closed pipe, empty results, non-finite or
huge sizes (refused before anything is solved or allocated) and negative numbers as values."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import pytest
from cdpr_fast import analysis, cli
from cdpr_fast import report as R
from cdpr_fast.cli import EXIT_INTERRUPTED, main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
R8 = str(EXAMPLES / "r8.toml")
CAMERA4 = str(EXAMPLES / "camera4.toml")


def _interrupt(*args, **kwargs):
    raise KeyboardInterrupt


# -- Ctrl-C -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("command", "target"),
    [("statics", "statics_data"), ("frf", "frf_data"), ("workspace", "workspace_data")],
)
def test_ctrl_c_is_one_line_and_exit_code_130(command, target, monkeypatch, capsys):
    monkeypatch.setattr(cli, target, _interrupt)
    assert main([command, R8, "--json"]) == EXIT_INTERRUPTED == 130
    out = capsys.readouterr()
    assert out.err == "cdpr-fast: interrupted\n" and out.out == ""


def test_ctrl_c_in_a_report_leaves_no_output(monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(R, "plot_frf", _interrupt)
    out_dir = tmp_path / "report"
    assert main(["report", CAMERA4, "--out", str(out_dir), "--no-workspace"]) == 130
    assert capsys.readouterr().err == "cdpr-fast: interrupted\n"
    assert list(tmp_path.iterdir()) == []


def test_report_lists_only_its_own_files(tmp_path, capsys):
    out_dir = tmp_path / "report"
    out_dir.mkdir()
    (out_dir / "notes.txt").write_text("mine")
    assert main(["report", CAMERA4, "--out", str(out_dir), "--no-workspace", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert "notes.txt" not in data["files"] and "report.html" in data["files"]
    assert (out_dir / "notes.txt").read_text() == "mine"


# -- empty results ----------------------------------------------------------------------------


def test_modes_with_no_mode_below_fmax(capsys):
    assert main(["modes", R8, "--fmax", "0.5"]) == 0
    out = capsys.readouterr()
    assert out.err == ""
    assert "no natural frequency of any method lies below --fmax 0.5 Hz" in out.out
    assert main(["modes", R8, "--fmax", "0.5", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    for md in data["methods"].values():
        assert md["frequencies"] == [] and md["labels"] == [] and md["multiplicity"] == []


def test_frf_with_no_peak_in_the_band(capsys):
    args = ["frf", R8, "--fmin", "0.1", "--fmax", "0.2", "--n", "200"]
    assert main(args) == 0
    out = capsys.readouterr()
    assert "no peak of |H_zz| lies in the band" in out.out and out.err == ""
    assert main([*args, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["peak_frequencies"] == [] and data["peak_magnitudes"] == []
    assert len(data["frequencies"]) == 200


# -- sizes and values from the command line ---------------------------------------------------


@pytest.mark.parametrize(
    ("args", "needles"),
    [
        (["workspace", R8, "--x", "nan", "1", "5"], ["--x", "nan"]),
        (["workspace", R8, "--x", "0", "1", "inf"], ["--x", "inf"]),
        (["workspace", R8, "--x", "0", "1", "1e12"], ["--x", "1e+12", "--max-poses"]),
        (["workspace", R8, "--x", "0", "1", "2.5"], ["--x", "2.5"]),
        (["workspace", R8, "--x", "-1e300", "1e300", "3"], ["--x", "-1e+300"]),
        (["workspace", R8, "--y", "-inf"], ["--y", "-inf"]),
        (["workspace", R8, "--n", "100000000"], ["--n", "100000000", "--max-poses"]),
        (["workspace", R8, "--n", "2000"], ["--n", "2000 × 2000", "1000000"]),
        (["workspace", R8, "--x", "0", "1", "2000", "--y", "0", "1", "600"], ["2000 × 600"]),
        (["workspace", R8, "--n", "20", "--max-poses", "100"], ["--n", "400", "100"]),
        (["workspace", R8, "--max-poses", "0"], ["--max-poses", "0"]),
        (["frf", R8, "--fmax", "1e300"], ["--fmax", "1e+300"]),
        (["frf", R8, "--fmin", "nan"], ["--fmin", "nan"]),
        (["frf", R8, "--n", "50000000"], ["--n", "50000000", "--max-frequencies"]),
        (["frf", R8, "--n", "2000", "--max-frequencies", "1000"], ["--n", "2000"]),
        (["modes", R8, "--n-modes", "100000000"], ["n_modes", "100000000", "--max-modes"]),
        (["modes", R8, "--fmax", "1e300"], ["fmax", "1e+300"]),
        (["modes", R8, "--fmax", "inf"], ["fmax", "inf"]),
        (
            ["report", R8, "--out", "OUT", "--workspace-shape", "100000", "100000"],
            ["--workspace-shape", "10000000000", "--max-poses"],
        ),
        (["report", R8, "--out", "OUT", "--n-modes", "100000"], ["--n-modes", "100000"]),
    ],
)
def test_bad_sizes_are_refused_before_any_work(args, needles, tmp_path, monkeypatch, capsys):
    def never(*a, **k):
        raise AssertionError("computed or allocated before the options were checked")

    monkeypatch.setattr(analysis.PoseAnalysis, "solve", classmethod(never))
    monkeypatch.setattr(analysis.workspace, "grid", never)
    monkeypatch.setattr(analysis.workspace, "sweep", never)
    out_dir = tmp_path / "out"
    assert main([str(out_dir) if a == "OUT" else a for a in args]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"cdpr-fast {args[0]}: error: ") and err.count("\n") == 1
    for needle in needles:
        assert needle in err
    assert not out_dir.exists()


def test_too_many_modes_below_fmax(capsys):
    assert main(["modes", R8, "--fmax", "1e5"]) == 2  # ~7e5 modes: refused after one count
    err = capsys.readouterr().err
    assert "fmax" in err and "10000" in err and err.count("\n") == 1


def test_raised_limits_are_honoured(capsys):
    assert main(["frf", R8, "--n", "5", "--max-frequencies", "5", "--json"]) == 0
    assert len(json.loads(capsys.readouterr().out)["frequencies"]) == 5
    args = ["workspace", R8, "--n", "2", "--max-poses", "4", "--quantities", "statics"]
    assert main([*args, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["n_poses"] == 4


def test_negative_numbers_in_any_spelling_are_values(capsys):
    assert main(["statics", R8, "--pose", "-1e-1", "0", "1.2", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["pose"][:3] == [-0.1, 0.0, 1.2]
    args = ["workspace", R8, "--x", "-4e-1", "4E-1", "3", "--y", "-1.", "--z", "1.2"]
    assert main([*args, "--quantities", "statics", "--json"]) == 0
    poses = json.loads(capsys.readouterr().out)["poses"]
    assert sorted({p[0] for p in poses}) == [-0.4, 0.0, 0.4] and {p[1] for p in poses} == {-1.0}


def test_an_unknown_option_is_still_an_argument_error(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["statics", R8, "--pose", "0", "0", "1", "-x"])
    assert exc.value.code == 2 and "-x" in capsys.readouterr().err


# -- a closed pipe ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "args",
    [
        ["frf", R8, "--n", "5000", "--json"],  # ~300 kB: far beyond the pipe's buffer
        ["workspace", R8, "--n", "20", "--quantities", "statics", "--json"],  # ~400 kB
    ],
)
def test_closed_pipe_exits_quietly(args):
    with subprocess.Popen(
        [sys.executable, "-m", "cdpr_fast", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE
    ) as proc:
        assert proc.stdout is not None and proc.stderr is not None
        first = proc.stdout.readline()  # like `| head -1`
        proc.stdout.close()
        err = proc.stderr.read().decode()
        code = proc.wait(timeout=120)
    assert code == 0 and first == b"{\n"
    assert "Traceback" not in err and "BrokenPipe" not in err and "Exception ignored" not in err
