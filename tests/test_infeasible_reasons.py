"""Infeasible poses explained in the user's terms (docs/statics.md#why-a-pose-is-infeasible)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from cdpr_fast.errors import ConvergenceWarning, InfeasiblePoseError
from cdpr_fast.robot import Robot
from cdpr_fast.statics import (
    KNEE_MARGIN,
    inextensible_knee,
    inverse_statics,
    inverse_statics_batch,
)


def _error(robot: Robot, pose: list[float]) -> InfeasiblePoseError:
    with pytest.raises(InfeasiblePoseError) as info:
        inverse_statics(robot, pose)
    return info.value


def test_above_the_exit_points_says_so_and_keeps_the_core_message() -> None:
    r8 = Robot.example("r8")  # exit points at z = 3 m
    err = _error(r8, [0.0, 0.0, 3.5, 0.0, 0.0, 0.0])
    text = str(err)
    # The sag-aware QP decides (straight cables fail first; docs/statics.md#tension-distribution)
    # and names the binding cables; the explanation is appended, the core's fields kept.
    assert text.startswith("infeasible: no tension distribution within the bounds: cable 'c")
    assert "every attachment is at or above its exit point" in text
    assert err.cables and all(f"'{r8.cable_names[i]}'" in text for i in err.cables)


def test_outside_the_footprint_names_the_position() -> None:
    err = _error(Robot.example("r8"), [5.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    assert "the position (5, 0, 1) m is outside the exit points' footprint" in str(err)
    # inside the footprint and below the exit points, neither reason is given
    inside = _error(Robot.example("r8"), [1.9, 1.7, 2.8, 0.0, 0.0, 0.0])
    assert "footprint" not in str(inside) and "at or above" not in str(inside)


def test_tension_max_at_the_winch_end() -> None:
    cam = Robot.example("camera4")  # tension_max 3000 N
    err = _error(cam, [0.0, 0.0, 14.9])
    text = str(err)
    assert "reaching tension_max = 3000 N" in text  # the core's part
    needed = float(text.split("exit points), ")[1].split(" N")[0])
    assert needed > 3000.0
    # the number is the tension at the exit point of the same pose without upper bounds
    free = inverse_statics(cam.with_cable_properties(tension_max=np.inf), [0.0, 0.0, 14.9])
    assert needed == pytest.approx(free.tensions_exit.max(), rel=1e-5)  # printed to 6 digits


def test_sagging_cable_lowest_tension() -> None:
    err = _error(Robot.example("camera4"), [14.0, 9.0, 1.0])
    assert "sagging cables cannot go below" in str(err)


@pytest.mark.parametrize("name", ["r8", "camera4", "cogiro"])
def test_knee_bounds_the_core_tensions(name: str) -> None:
    # The core keeps every catenary tension at B >= 1.05 × its own knee: the knee computed
    # here (the core's own function) must not exceed the solved tensions.
    robot = Robot.example(name)
    assert robot.home_pose is not None
    res = inverse_statics(robot, robot.home_pose)
    a = robot.exit_points
    b = np.array([res.pose.transform(p) for p in robot.attachments]).reshape(-1, 3)
    span = np.hypot(*(a[:, :2] - b[:, :2]).T)
    knee = KNEE_MARGIN * inextensible_knee(span, a[:, 2] - b[:, 2], robot.weight_per_length)
    assert np.all(res.tensions >= np.minimum(knee, res.tensions.max()) * (1 - 1e-12))
    # and a cable at its lower bound sits on max(tension_min, knee) (the core's rule)
    low = res.at_min
    bound = np.maximum(robot.tension_min, knee)
    # Same function as the solver's, so only the solve's round-off remains (measured 0).
    np.testing.assert_allclose(res.tensions[low], bound[low], rtol=1e-12)


def test_knee_closed_form_limits() -> None:
    # A level span: the least tension at the ends of y = a cosh(s/a) through (±x/2, 0) is
    # w × x / 2 × min_u cosh(u)/u = w x / 2 × 1.5088 (at u = 1.1997, the classical result).
    assert inextensible_knee(10.0, 0.0, 2.0) == pytest.approx(2.0 * 5.0 * 1.50888, rel=1e-4)
    assert inextensible_knee(10.0, 3.0, 0.0) == 0.0


def test_batch_messages_and_warning_name_the_pose() -> None:
    r8 = Robot.example("r8")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        b = inverse_statics_batch(r8, [[0, 0, 1, 0, 0, 0], [0, 0, 3.5, 0, 0, 0]])
    assert b.messages[0] == ""
    assert "every attachment is at or above its exit point" in b.messages[1]
    (w,) = [x for x in caught if issubclass(x.category, ConvergenceWarning)]
    assert "first failed pose at (x, y, z) = (0, 0, 3.5) m, flat index 1" in str(w.message)
