"""The cdpr-fast command line: each subcommand on each example robot, JSON, errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from cdpr_fast import statics as S
from cdpr_fast.cli import main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
ROBOT_FILES = sorted(EXAMPLES.glob("*.toml"))
COMMANDS = ["statics", "stiffness"]


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("path", ROBOT_FILES, ids=lambda p: p.stem)
def test_subcommand_json_matches_the_api(command, path, capsys, robots, home_statics):
    assert main([command, str(path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    robot, st = robots[path.stem], home_statics[path.stem]
    if command == "statics":
        np.testing.assert_allclose(data["catenary"]["tensions"], st.tensions, rtol=1e-15)
        np.testing.assert_allclose(
            data["spring"]["unstrained_lengths"],
            S.inverse_statics(robot, robot.home_pose, model="spring").unstrained_lengths,
            rtol=1e-15,
        )
    else:
        np.testing.assert_allclose(data["catenary"]["matrix"], S.stiffness_matrix(robot, st))


@pytest.mark.parametrize("command", COMMANDS)
def test_table_output_and_pose_option(command, capsys):
    assert main([command, str(EXAMPLES / "r8.toml"), "--pose", "0.1", "0", "1.2"]) == 0
    out = capsys.readouterr().out
    assert "R8" in out and "0.1" in out


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["statics", "missing.toml"], "not found"),
        (["statics", str(EXAMPLES / "r8.toml"), "--pose", "1", "2"], "--pose"),
        (
            ["statics", str(EXAMPLES / "r8.toml"), "--pose", "0", "0", "1", "0", "0", "0.1"],
            "infeasible",
        ),
        (["stiffness", str(EXAMPLES / "r8.toml"), "--pose", "nan", "0", "1"], "position"),
    ],
)
def test_errors_are_one_line_and_exit_code_2(args, needle, capsys):
    assert main(args) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1


def test_console_script_runs():
    out = subprocess.run(
        [sys.executable, "-m", "cdpr_fast", "statics", str(EXAMPLES / "camera4.toml")],
        capture_output=True,
        text=True,
        check=True,
    )
    assert "τ_B cat" in out.stdout
