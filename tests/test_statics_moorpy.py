"""Whole-robot cross-check of forward statics against MoorPy (docs/references.md#peer-cross-checks).

CoGiRo (``examples/cogiro.toml``) is rebuilt as a MoorPy 1.3.0 mooring system and both libraries
solve the same forward problem: unstrained lengths fixed at the chords of the home pose
``(0, 0, 2)``, ``L0_i = |A_i - (p + b_i)|``, platform free under its weight (and, in two more
cases, an added mass or an external wrench). MoorPy is a black box here, called through the
harness tests/oracles/moorpy_harness.py, the only place that knows its conventions (see its
docstring): no buoyancy and no seabed contact, ``f6Ext`` as cdpr_fast's ``wrench``, MoorPy's
``(roll, pitch, yaw)`` as SciPy's extrinsic ``"xyz"`` Euler angles (checked here against
MoorPy's own function before use), ``solveEquilibrium(tol=MOORPY_EQ_TOL)`` with 1e-11 and
every line required to end on a converged fully suspended catenary.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest
from cdpr_fast import statics as S
from cdpr_fast.robot import Robot
from moorpy.helpers import rotationMatrix as moorpy_rotation_matrix
from oracles.moorpy_harness import (
    MOORPY_DEPTH,
    MOORPY_EQ_TOL,
    MoorPyEquilibrium,
    build_moorpy_system,
    chord_lengths,
    lines_are_catenaries,
    moorpy_angles,
    moorpy_equilibrium,
    moorpy_rotation_vector,
)
from scipy.spatial.transform import Rotation

RTOL = 1e-7
"""Required agreement (docs/references.md#peer-cross-checks). Tensions: relative to each tension.
Position: relative to the
displacement of the platform from the home pose (~1.4e-2 m here), not to its absolute position
(~2 m, which would make 1e-7 relative a 0.2 µm bound) nor an absolute 1e-7 m (looser still):
the displacement is what both solvers compute. Rotation: relative to the equilibrium rotation
angle (~1.2e-3 rad). Measured: ~1e-13 m, ~1e-13 rad and ~3e-11 relative in tension."""

RESIDUAL_RTOL = 1e-9
"""MoorPy's net force/moment on the body, at its own solution and at cdpr_fast's, relative to the
total weight (force) and to weight times max|b_i| (moment). Measured ~3e-11."""


@dataclass(frozen=True)
class LoadCase:
    """A load on top of the platform weight: an added mass at the COM and/or a wrench."""

    name: str
    added_mass: float = 0.0
    wrench: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


CASES = [
    LoadCase("weight"),
    LoadCase("added_20kg", added_mass=20.0),
    LoadCase("lateral_wrench", wrench=(40.0, -25.0, 10.0, 8.0, -5.0, 3.0)),
]


def weight_scales(robot: Robot, case: LoadCase) -> tuple[float, float]:
    """Force [N] and moment [N m] scales: total weight, and weight times the largest ``|b_i|``."""
    cable_mass = float(np.sum(robot.linear_density * chord_lengths(robot)))
    weight = (robot.platform.mass + case.added_mass + cable_mass) * robot.gravity
    return weight, weight * float(np.max(np.linalg.norm(robot.attachments, axis=1)))


@pytest.fixture(scope="module")
def robot(cogiro: Robot) -> Robot:
    """Return CoGiRo (the conftest fixture), the robot of every test here."""
    return cogiro


@pytest.fixture(scope="module", params=CASES, ids=[c.name for c in CASES])
def solved(request: pytest.FixtureRequest, robot: Robot) -> dict[str, Any]:
    """Return both solutions of one load case (MoorPy solved once per case)."""
    case: LoadCase = request.param
    l0 = chord_lengths(robot)
    mp = moorpy_equilibrium(robot, l0, added_mass=case.added_mass, wrench=case.wrench)
    cdpr = S.forward_statics(
        robot,
        l0,
        model="catenary",
        wrench=np.array(case.wrench),
        added_mass=case.added_mass,
        initial_pose=robot.home_pose,
    )
    return {"case": case, "l0": l0, "moorpy": mp, "cdpr": cdpr}


def test_moorpy_euler_convention_is_extrinsic_xyz() -> None:
    """MoorPy's ``rotationMatrix(roll, pitch, yaw)`` is SciPy's extrinsic "xyz" (large angles)."""
    rng = np.random.default_rng(3)
    for angles in rng.uniform(-1.2, 1.2, size=(20, 3)):
        ours = Rotation.from_euler("xyz", angles).as_matrix()
        np.testing.assert_allclose(moorpy_rotation_matrix(*angles), ours, rtol=0, atol=1e-15)
        back = moorpy_angles(moorpy_rotation_vector(angles))
        np.testing.assert_allclose(back, angles, rtol=0, atol=1e-14)


def test_moorpy_model_is_the_cdpr_model(robot: Robot) -> None:
    """The MoorPy lines carry w = rho g (no buoyancy), EA and L0 as given, and no seabed."""
    l0 = chord_lengths(robot)
    case = CASES[0]
    system, body = build_moorpy_system(robot, l0, added_mass=case.added_mass, wrench=case.wrench)
    assert len(system.lineList) == robot.m and body.type == 0 and body.nDOF == 6
    for i, line in enumerate(system.lineList):
        assert line.w == pytest.approx(robot.weight_per_length[i], rel=1e-15)
        assert line.EA == robot.axial_stiffness[i]
        assert line.L == l0[i]
        assert line.cb < -0.5 * MOORPY_DEPTH  # seabed out of reach: fully suspended
        np.testing.assert_allclose(line.rA, robot.exit_points[i], rtol=0, atol=0)
        np.testing.assert_allclose(
            line.rB, robot.home_pose.transform(robot.attachments)[i], rtol=0, atol=1e-15
        )


def test_moorpy_converged(robot: Robot, solved: dict[str, Any]) -> None:
    """MoorPy's solution is a real equilibrium: every line a catenary, net load ~0."""
    mp: MoorPyEquilibrium = solved["moorpy"]
    assert mp.profile_types == (1,) * robot.m
    force_scale, moment_scale = weight_scales(robot, solved["case"])
    assert np.max(np.abs(mp.net_force[:3])) <= RESIDUAL_RTOL * force_scale, mp.net_force
    assert np.max(np.abs(mp.net_force[3:])) <= RESIDUAL_RTOL * moment_scale, mp.net_force


def test_forward_statics_matches_moorpy(robot: Robot, solved: dict[str, Any]) -> None:
    """Pose and tensions (platform and exit ends) agree with MoorPy to 1e-7 relative."""
    mp: MoorPyEquilibrium = solved["moorpy"]
    res = solved["cdpr"]
    assert res.success and res.stable, res.message
    assert not res.slack.any()
    home = robot.home_pose.position
    displacement = float(np.linalg.norm(mp.position - home))
    angle = float(np.linalg.norm(mp.rotation))
    assert displacement > 1e-3 and angle > 1e-4  # the load really moves the platform
    dp = float(np.linalg.norm(res.pose.position - mp.position))
    dr = float(np.linalg.norm(res.pose.rotation - mp.rotation))
    assert dp <= RTOL * displacement, (dp, displacement)
    assert dr <= RTOL * angle, (dr, angle)
    np.testing.assert_allclose(res.tensions, mp.tensions, rtol=RTOL, atol=0)
    np.testing.assert_allclose(res.tensions_exit, mp.tensions_exit, rtol=RTOL, atol=0)
    # Cable forces on the platform, vectors, relative to each tension (tangent, not chord).
    err = np.linalg.norm(res.forces - mp.forces, axis=1) / mp.tensions
    assert err.max() <= RTOL, err
    np.testing.assert_array_equal(res.unstrained_lengths, solved["l0"])


def test_moorpy_residual_at_cdpr_equilibrium(robot: Robot, solved: dict[str, Any]) -> None:
    """MoorPy's own force balance, evaluated at cdpr_fast's pose, vanishes.

    Independent of MoorPy's equilibrium iteration and its stopping rule: only its catenary
    solves (``Tol`` = 1e-13 m) and its force summation are used.
    """
    res = solved["cdpr"]
    case: LoadCase = solved["case"]
    system, _ = build_moorpy_system(
        robot, solved["l0"], added_mass=case.added_mass, wrench=case.wrench
    )
    x = np.concatenate([res.pose.position, moorpy_angles(res.pose.rotation)])
    net = np.asarray(system.mooringEq(x, tol=0.01 * MOORPY_EQ_TOL))
    lines_are_catenaries(system, 0.01 * MOORPY_EQ_TOL)
    force_scale, moment_scale = weight_scales(robot, case)
    assert np.max(np.abs(net[:3])) <= RESIDUAL_RTOL * force_scale, net
    assert np.max(np.abs(net[3:])) <= RESIDUAL_RTOL * moment_scale, net
    assert math.isfinite(res.residual)
