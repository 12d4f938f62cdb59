"""The ``cdpr-fast trajectory`` subcommand: lengths along a CSV path into a CSV file."""

from __future__ import annotations


def test_cli_trajectory_writes_lengths_csv(tmp_path, capsys):
    from cdpr_fast.cli import main

    path = tmp_path / "path.csv"
    path.write_text("x,y,z,t\n0,0,1,0\n0.2,0.1,1.1,0.5\n5,5,9,1.0\n")
    out = tmp_path / "lengths.csv"
    robot = str(__import__("pathlib").Path(__file__).parents[1] / "examples" / "r8.toml")
    code = main(["trajectory", robot, str(path), "--out", str(out)])
    assert code == 0
    captured = capsys.readouterr()
    assert "2 of 3 poses solved" in captured.out and "first failed pose 2" in captured.out
    assert "1 of 3 items failed" in captured.err  # the warning, one line on stderr
    lines = out.read_text().splitlines()
    assert lines[0].startswith("t [s],x [m]") and len(lines) == 4
    assert lines[3].split(",")[-1] == "4"  # the infeasible pose's status
    assert main(["trajectory", robot, str(path), "--out", str(out)]) == 2  # exists
    assert "exists" in capsys.readouterr().err
