"""Sag-aware inverse statics against MoorPy's forward equilibrium at off-home poses.

cdpr_fast's inverse statics gives the unstrained lengths that hold the platform at a pose; a
MoorPy model of the robot with those lengths (tests/oracles/moorpy_harness.py, started from the
home pose) must come to rest at that same pose with the same tensions. Three robots (the
suspended CoGiRo and R8 and the fully constrained FC8) at three poses each, off the home pose
in position and orientation. The poses were drawn at random (uniform ±0.4 m, ±1.2 m for CoGiRo,
and ±0.05 rad about the home pose, seed 11), the last FC8 one by hand: from the home pose
MoorPy's equilibrium iteration fails (199 iterations) at the first FC8 draw,
(−0.297, −0.001, 2.081) m and (−0.047, −0.035, 0.043) rad, which cdpr_fast solves; that pose is
left out rather than the tolerances loosened.
"""

from __future__ import annotations

import numpy as np
import pytest
from cdpr_fast import statics as S
from cdpr_fast.robot import Robot
from oracles.moorpy_harness import moorpy_equilibrium

POSES = {
    "cogiro": [
        (-0.891, -0.002, 2.244, -0.047, -0.035, 0.043),
        (-1.031, -0.889, 3.076, 0.012, -0.013, 0.001),
        (0.391, -0.539, 1.131, 0.029, 0.017, 0.001),
    ],
    "r8": [
        (-0.297, -0.001, 1.081, -0.047, -0.035, 0.043),
        (-0.344, -0.296, 1.359, 0.012, -0.013, 0.001),
        (0.13, -0.18, 0.71, 0.029, 0.017, 0.001),
    ],
    "fc8": [
        (0.13, -0.18, 1.71, 0.029, 0.017, 0.001),
        (0.253, 0.039, 2.385, -0.03, 0.005, -0.002),
        (-0.2, 0.1, 1.9, 0.0, 0.02, -0.01),
    ],
}

POSITION_TOL = 2e-12
"""[m] MoorPy's rest position against the commanded pose (measured ≤ 1.4e-13 m: both solve to
their residual floors, MoorPy's equilibrium tolerance 1e-11)."""
ROTATION_TOL = 3e-10
"""[rad] Measured ≤ 2.9e-11 rad (the rotation is the least stiff direction of the solve)."""
TENSION_RTOL = 2e-8
"""Relative, each cable at the platform end. Measured ≤ 1.5e-9 (R8's light cables)."""


@pytest.mark.parametrize(
    ("name", "pose"), [(n, p) for n, ps in POSES.items() for p in ps], ids=lambda v: str(v)
)
def test_inverse_lengths_are_moorpy_equilibrium_at_the_pose(name: str, pose: tuple) -> None:
    robot = Robot.example(name)
    st = S.inverse_statics(robot, np.array(pose))
    assert st.success, st.message
    mp = moorpy_equilibrium(robot, st.unstrained_lengths)
    assert mp.profile_types == (1,) * robot.m  # every MoorPy line a converged catenary
    dp = float(np.linalg.norm(mp.position - st.pose.position))
    dr = float(np.linalg.norm(mp.rotation - st.pose.rotation))
    assert dp <= POSITION_TOL, dp
    assert dr <= ROTATION_TOL, dr
    np.testing.assert_allclose(mp.tensions, st.tensions, rtol=TENSION_RTOL, atol=0)
    np.testing.assert_allclose(mp.tensions_exit, st.tensions_exit, rtol=TENSION_RTOL, atol=0)
