"""Whole-robot cross-check of forward statics against MoorPy (physics.md §6 item 6, issue 3).

CoGiRo (``examples/cogiro.toml``) is rebuilt as a MoorPy 1.3.0 mooring system and both libraries
solve the same forward problem: unstrained lengths fixed at the chords of the home pose
``(0, 0, 2)``, ``L0_i = |A_i - (p + b_i)|``, platform free under its weight (and, in two more
cases, an added mass or an external wrench). MoorPy is a black box here; the harness below is
the only place that knows its conventions (all read from its 1.3.0 sources, none copied):

* ``System(depth=1e4, rho=0, g=robot.gravity)``: the seabed 10 km below the water line, far out of
  reach (no contact, ``cb < 0`` for every line: fully suspended catenaries). ``rho = 0`` removes
  all buoyancy: MoorPy's ``Line.staticSolve`` recomputes the line weight on every call as
  ``(m - pi/4 d_vol^2 rho) g`` (the line type's ``w`` entry is never read there), blended with the
  dry weight ``m g`` for lines above the water line, which these are. With ``rho = 0`` both are
  ``m g = w`` [N/m, per unstrained metre], the cdpr_fast convention (physics.md §1).
* One line type per cable, passed as a dict ``{"m": linear_density [kg/m], "d_vol": 0, "w": w,
  "EA": EA}`` straight into ``System.lineTypes`` (``System.setLineType`` without a nominal diameter
  fails in 1.3.0 on an unbound ``d_nom``).
* ``addBody(0, [p, 0, 0, 0], m=platform.mass (+ added mass), v=0, rCG=center_of_mass,
  f6Ext=wrench)``: a free 6-DOF body whose weight acts at its centre of gravity and with no volume
  (so no buoyancy, no metacentre, no waterplane stiffness). ``f6Ext`` is a force and a moment
  about the body reference point in world axes: the meaning of cdpr_fast's ``wrench``.
* Fixed points (type 1) at the exit points A_i; body points at the attachments b_i (body frame);
  lines from A_i (end A) to B_i (end B) with unstretched length L0_i.
* MoorPy's body orientation ``r6[3:] = (roll, pitch, yaw)`` gives
  ``R = Rz(yaw) Ry(pitch) Rx(roll)`` (``moorpy.helpers.rotationMatrix``), i.e. SciPy's extrinsic
  ``Rotation.from_euler("xyz", r6[3:])``; the test checks this mapping against MoorPy's own
  function before using it, then compares rotation vectors (no small-angle shortcut).
* ``solveEquilibrium(tol=MOORPY_TOL)``: MoorPy's Newton iteration (``helpers.dsolve2``) stops
  when every component of the *next* step is below ``tol`` [m] for positions and
  ``tol / max|b_i|`` [rad] for angles, and returns the iterate *before* that step. Its catenary
  solves use ``Tol = 0.01 tol`` [m] (absolute end-point residual). Measured on these cases:
  ``tol = 1e-10`` stops ~3e-11 rad short (its un-applied last step), which leaves the tensions
  ~1e-8 relative off; ``tol = 1e-11`` takes one more step and agrees to ~1e-13 rad and ~2e-11 in
  tension; ``tol = 1e-12`` is 10-40 times slower (catenary Tol 1e-14 m at the f64 floor of 10 m
  lines); ``tol = 1e-13`` makes every line fall back *silently* to MoorPy's straight-spring
  profile (ProfileType -1, tensions ~3 % off) while ``solveEquilibrium`` still returns True. The
  harness therefore uses 1e-11 and rejects any line whose final profile is not the fully
  suspended catenary (ProfileType 1) with a converged catenary Newton run.
* MoorPy's line end tensions ``TA`` (exit point) and ``TB`` (platform) and end force ``fB``
  (force of the line on the body point) map to cdpr_fast's ``tensions_exit``, ``tensions`` and
  ``forces``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pytest

moorpy = pytest.importorskip("moorpy")
from cdpr_fast import statics as S  # noqa: E402
from cdpr_fast.robot import Robot  # noqa: E402
from moorpy.helpers import rotationMatrix as moorpy_rotation_matrix  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402

FloatArray = npt.NDArray[np.float64]

COGIRO = Path(__file__).resolve().parents[1] / "examples" / "cogiro.toml"

MOORPY_TOL = 1e-11
"""``tol`` of MoorPy's ``solveEquilibrium`` [m] (module docstring: why 1e-11)."""

MOORPY_DEPTH = 1e4
"""Water depth of the MoorPy system [m]: the seabed is far below any cable."""

MOORPY_MAX_ITER = 200

RTOL = 1e-7
"""Required agreement (issue 3). Tensions: relative to each tension. Position: relative to the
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


@dataclass(frozen=True, kw_only=True)
class MoorPyEquilibrium:
    """MoorPy's equilibrium of the platform, in cdpr_fast's conventions.

    Attributes
    ----------
    position : numpy.ndarray, shape (3,)
        Body reference point [m].
    rotation : numpy.ndarray, shape (3,)
        Rotation vector of the body [rad], from MoorPy's Euler angles.
    tensions, tensions_exit : numpy.ndarray, shape (m,)
        Line tensions at the platform (end B) and at the exit points (end A) [N].
    forces : numpy.ndarray, shape (m, 3)
        Forces of the lines on the platform, world frame [N].
    net_force : numpy.ndarray, shape (6,)
        MoorPy's net force and moment on the body at this solution [N, N m].
    profile_types : tuple of int
        Final ``ProfileType`` of each line.
    iterations : int
        Equilibrium iterations (function evaluations of MoorPy's Newton loop).
    """

    position: FloatArray
    rotation: FloatArray
    tensions: FloatArray
    tensions_exit: FloatArray
    forces: FloatArray
    net_force: FloatArray
    profile_types: tuple[int, ...]
    iterations: int


def chord_lengths(robot: Robot) -> FloatArray:
    """Chords ``|A_i - (p + R b_i)|`` at the robot's home pose [m]."""
    assert robot.home_pose is not None
    b_world = robot.home_pose.transform(robot.attachments)
    return np.asarray(np.linalg.norm(robot.exit_points - b_world, axis=1))


def build_moorpy_system(robot: Robot, l0: FloatArray, case: LoadCase) -> tuple[Any, Any]:
    """The robot as a MoorPy system (module docstring), body at the home pose.

    Parameters
    ----------
    robot : Robot
        A rigid-platform robot with a home pose.
    l0 : numpy.ndarray, shape (m,)
        Unstrained cable lengths [m].
    case : LoadCase
        Added mass and external wrench.

    Returns
    -------
    system : moorpy.System
    body : moorpy.body.Body
    """
    assert robot.home_pose is not None
    system = moorpy.System(depth=MOORPY_DEPTH, rho=0.0, g=float(robot.gravity))
    r6 = np.concatenate([robot.home_pose.position, robot.home_pose.rotation])
    body = system.addBody(
        0,
        r6,
        m=float(robot.platform.mass + case.added_mass),
        v=0.0,
        rCG=np.array(robot.platform.center_of_mass, dtype=float),
        f6Ext=np.array(case.wrench, dtype=float),
    )
    for i in range(robot.m):
        name = f"cable{i}"
        system.lineTypes[name] = {
            "name": name,
            "m": float(robot.linear_density[i]),
            "d_vol": 0.0,
            "w": float(robot.weight_per_length[i]),
            "EA": float(robot.axial_stiffness[i]),
        }
        point_a = system.addPoint(1, np.array(robot.exit_points[i], dtype=float))
        point_b = system.addPoint(1, np.array(robot.attachments[i], dtype=float), body=body.number)
        system.addLine(float(l0[i]), name, pointA=point_a.number, pointB=point_b.number)
    system.initialize()
    return system, body


def moorpy_rotation_vector(euler: FloatArray) -> FloatArray:
    """Rotation vector of MoorPy's body angles ``(roll, pitch, yaw)``."""
    return np.asarray(Rotation.from_euler("xyz", np.asarray(euler, dtype=float)).as_rotvec())


def moorpy_angles(rotation: FloatArray) -> FloatArray:
    """MoorPy's body angles ``(roll, pitch, yaw)`` of a rotation vector."""
    return np.asarray(Rotation.from_rotvec(np.array(rotation, dtype=float)).as_euler("xyz"))


def _lines_are_catenaries(system: Any, tol: float) -> tuple[int, ...]:
    """Final profile type of every line; asserts each is a converged suspended catenary."""
    types = tuple(int(line.info["ProfileType"]) for line in system.lineList)
    for k, line in enumerate(system.lineList):
        newton = line.info.get("catenary", {})
        assert types[k] == 1, f"line {k}: MoorPy ProfileType {types[k]} (fallback), not 1"
        assert newton.get("success", False), f"line {k}: MoorPy catenary Newton not converged"
        assert float(np.max(np.abs(newton["err"]))) < tol, f"line {k}: {newton['err']}"
    return types


def moorpy_equilibrium(robot: Robot, l0: FloatArray, case: LoadCase) -> MoorPyEquilibrium:
    """Solve the forward problem with MoorPy and map the result to cdpr_fast's conventions.

    Raises ``moorpy.helpers.SolveError`` if MoorPy's equilibrium iteration fails, and an
    ``AssertionError`` if any line ended on a fallback profile.
    """
    system, body = build_moorpy_system(robot, l0, case)
    system.solveEquilibrium(tol=MOORPY_TOL, maxIter=MOORPY_MAX_ITER)
    profile_types = _lines_are_catenaries(system, 0.01 * MOORPY_TOL)
    return MoorPyEquilibrium(
        position=np.array(body.r6[:3]),
        rotation=moorpy_rotation_vector(body.r6[3:]),
        tensions=np.array([line.TB for line in system.lineList]),
        tensions_exit=np.array([line.TA for line in system.lineList]),
        forces=np.array([line.fB for line in system.lineList]),
        net_force=np.array(body.getForces(all_DOFs=True)),
        profile_types=profile_types,
        iterations=len(system.Xs),
    )


def weight_scales(robot: Robot, case: LoadCase) -> tuple[float, float]:
    """Force [N] and moment [N m] scales: total weight, and weight times the largest ``|b_i|``."""
    cable_mass = float(np.sum(robot.linear_density * chord_lengths(robot)))
    weight = (robot.platform.mass + case.added_mass + cable_mass) * robot.gravity
    return weight, weight * float(np.max(np.linalg.norm(robot.attachments, axis=1)))


@pytest.fixture(scope="module")
def robot() -> Robot:
    """Return CoGiRo from the examples."""
    return Robot.from_toml(COGIRO)


@pytest.fixture(scope="module", params=CASES, ids=[c.name for c in CASES])
def solved(request: pytest.FixtureRequest, robot: Robot) -> dict[str, Any]:
    """Return both solutions of one load case (MoorPy solved once per case)."""
    case: LoadCase = request.param
    l0 = chord_lengths(robot)
    mp = moorpy_equilibrium(robot, l0, case)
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
    system, body = build_moorpy_system(robot, l0, CASES[0])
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
    system, _ = build_moorpy_system(robot, solved["l0"], case)
    x = np.concatenate([res.pose.position, moorpy_angles(res.pose.rotation)])
    net = np.asarray(system.mooringEq(x, tol=0.01 * MOORPY_TOL))
    _lines_are_catenaries(system, 0.01 * MOORPY_TOL)
    force_scale, moment_scale = weight_scales(robot, case)
    assert np.max(np.abs(net[:3])) <= RESIDUAL_RTOL * force_scale, net
    assert np.max(np.abs(net[3:])) <= RESIDUAL_RTOL * moment_scale, net
    assert math.isfinite(res.residual)
