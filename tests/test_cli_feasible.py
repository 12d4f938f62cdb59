"""``cdpr-fast feasible``: the JSON equals the API's answers (docs/feasible-workspace.md)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from cdpr_fast import Robot
from cdpr_fast import feasible as fz
from cdpr_fast.cli import main


def run_json(args: list[str], capsys: pytest.CaptureFixture[str]) -> dict:
    code = main([*args, "--json"])
    out = capsys.readouterr()
    assert code == 0, out.err
    return json.loads(out.out)


def test_feasible_json_matches_the_api(capsys: pytest.CaptureFixture[str]) -> None:
    robot = Robot.example("cogiro")
    d = run_json(["feasible", "cogiro", "--box", "50", "10", "--rays", "6"], capsys)
    pose = robot.home_pose.as_array()[None, :]
    half = np.array([50.0, 50.0, 50.0, 10.0, 10.0, 10.0])
    wrenches = fz.wrench_set(robot, box=(-half, half))
    np.testing.assert_array_equal(d["wrenches"], wrenches)
    assert len(d["wrenches"]) == 64
    for model in ("catenary", "spring"):
        got = d["models"][model]
        res = fz.feasibility(robot, pose, wrenches, model=model)
        assert got["feasible"] is bool(res.feasible[0]) is True
        margin = fz.capacity_margin(robot, pose, model=model)[0]
        np.testing.assert_array_equal(got["margin"], margin)  # the same call: bit for bit
        assert got["margin_axes"][:2] == ["+fx", "-fx"] and len(got["margin_axes"]) == 12
        b = fz.boundary(robot, robot.home_pose, n_rays=6, model=model)
        np.testing.assert_array_equal(got["boundary"]["radius"], b.radius)
        assert got["boundary"]["volume"] == pytest.approx(b.volume, rel=1e-15)


def test_feasible_table_and_an_infeasible_pose(capsys: pytest.CaptureFixture[str]) -> None:
    # R8's exit points are at z = 3 m: above them no distribution of tensions holds the weight.
    assert main(["feasible", "r8", "--pose", "0", "0", "3.5"]) == 0
    out = capsys.readouterr().out
    assert "catenary: infeasible: " in out and "spring: infeasible: " in out
    assert "capacity margin" in out and "+fz" in out


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--box", "-1", "0"], "box"),
        (["--box", "nan", "0"], "box"),
        (["--rays", "-3"], "rays"),
        (["--rays", "100000"], "rays"),
    ],
)
def test_feasible_bad_options_are_one_line_errors(
    capsys: pytest.CaptureFixture[str], args: list[str], needle: str
) -> None:
    assert main(["feasible", "cogiro", *args]) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
