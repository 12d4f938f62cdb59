"""MoorPy (a mooring-line library) as an independent peer of cdpr_fast: one harness for all uses.

MoorPy 1.3.0 (a test extra) is called as a black box; this module is the only place that knows
its conventions (all read from its 1.3.0 sources, none copied). It serves
``tests/test_catenary_moorpy.py`` and ``tests/test_statics_moorpy.py`` (cdpr_fast against
MoorPy) and ``benches/bench_python.py`` (the timings).

Single cable: :func:`moorpy_solve`
----------------------------------
* Called through ``moorpy.Catenary.catenary`` (re-exported as ``moorpy.catenary``; it is *not*
  in ``moorpy.helpers`` in 1.3.0): ``catenary(XF, ZF, L, EA, W, CB=-depth, Tol=tol,
  MaxIter=100, HF0=.., VF0=..)`` with ``XF = x_B >= 0``, ``ZF = z_B`` (up positive, either
  sign), ``L = L0``, ``W = w`` [N/m]. Note the argument order: EA comes *before* W.
* No seabed: ``CB < 0`` means "the seabed is ``-CB`` metres below end A". With the default
  ``CB = 0`` end A sits on the seabed, a B below A is "below the seabed" and MoorPy 1.3.0 calls
  ``breakpoint()`` before raising. We pass a seabed far below anything the cable can reach, and
  turn any ``breakpoint()`` into an exception (:func:`no_breakpoints`) instead of a hang.
* Outputs ``(fAH, fAV, fBH, fBV, info)`` are the forces the line exerts on its two ends
  (horizontal positive from A to B, vertical positive up), for both orientations (MoorPy
  internally swaps the ends when B is below A and swaps back). Hence, in cdpr_fast's convention
  (the force of the platform on the cable at B, docs/conventions.md#sign-of-the-cable-forces)::

      Fx = -fBH,   Fz = -fBV,   and also  fAH = Fx,  fAV = F_a = Fz - w L0.

* ``info["ProfileType"]``: 1 is the fully suspended catenary; -1 is a straight massless spring
  and -2 a bilinear seabed shape, returned *silently* as a "last resort" when its three Newton
  attempts fail. Only type 1 with a converged final Newton run (``info["catenary"]``) and an
  end-point residual below ``Tol`` is accepted; anything else counts as "MoorPy did not
  converge".
* MoorPy's default ``Tol = 1e-6`` is an *absolute end-point residual in metres*, not a relative
  force tolerance; it leaves the forces ~3e-7 relative off on the reference inverse case and up
  to ~1e-3 on :func:`.catenary_scipy.random_cases`. The default here is
  ``MOORPY_TOL_PER_M * max(L0, 1 m)``.
* Other approximations of MoorPy avoided here: near-vertical lines (x_B/|z_B| < 1e-4) get
  ProfileType 6, a closed-form vertical line; ``XF`` and ``|ZF|`` below ``Tol`` are clamped or
  snapped to zero (harmless with the tiny ``Tol`` used).
* MoorPy's cold start fails on the near-taut 360 m cable of
  docs/references.md#near-taut-mooring-case and returns the straight-spring fallback (2.7 %
  off). When the cold start is rejected, the harness retries once from
  :func:`.catenary_scipy.straight_cable_start`, passed as ``HF0, VF0`` (MoorPy's own Line class
  warm-starts the same way). Those are MoorPy's forces in MoorPy's frame, with the upper end as
  its "fairlead": ``(Fx, Fz)`` if B is above A, else ``(Fx, w L0 - Fz)``.

Whole robot: :func:`moorpy_equilibrium`
---------------------------------------
The robot is rebuilt as a MoorPy mooring system (:func:`build_moorpy_system`) and MoorPy solves
the forward statics problem for given unstrained lengths:

* ``System(depth=1e4, rho=0, g=robot.gravity)``: the seabed 10 km below the water line, far out
  of reach (no contact, ``cb < 0`` for every line: fully suspended catenaries). ``rho = 0``
  removes all buoyancy: MoorPy's ``Line.staticSolve`` recomputes the line weight on every call as
  ``(m - pi/4 d_vol^2 rho) g`` (the line type's ``w`` entry is never read there), blended with
  the dry weight ``m g`` for lines above the water line, which these are. With ``rho = 0`` both
  are ``m g = w`` [N/m, per unstrained metre], cdpr_fast's convention
  (docs/conventions.md#weight-per-unstrained-length-vs-mass-per-length).
* One line type per cable, passed as a dict ``{"m": linear_density [kg/m], "d_vol": 0, "w": w,
  "EA": EA}`` straight into ``System.lineTypes`` (``System.setLineType`` without a nominal
  diameter fails in 1.3.0 on an unbound ``d_nom``).
* ``addBody(0, [p, rotation], m=platform.mass (+ added mass), v=0, rCG=center_of_mass,
  f6Ext=wrench)`` at the home pose: a free 6-DOF body whose weight acts at its centre of gravity
  and with no volume (so no buoyancy, no metacentre, no waterplane stiffness). ``f6Ext`` is a
  force and a moment about the body reference point in world axes: the meaning of cdpr_fast's
  ``wrench``.
* Fixed points (type 1) at the exit points A_i; body points at the attachments b_i (body
  frame); lines from A_i (end A) to B_i (end B) with unstretched length L0_i.
* MoorPy's body orientation ``r6[3:] = (roll, pitch, yaw)`` gives
  ``R = Rz(yaw) Ry(pitch) Rx(roll)`` (``moorpy.helpers.rotationMatrix``), i.e. SciPy's
  extrinsic ``Rotation.from_euler("xyz", r6[3:])`` (:func:`moorpy_rotation_vector`,
  :func:`moorpy_angles`; tests/test_statics_moorpy.py checks this against MoorPy's own
  function).
* ``solveEquilibrium(tol=MOORPY_EQ_TOL)``: MoorPy's Newton iteration (``helpers.dsolve2``) stops
  when every component of the *next* step is below ``tol`` [m] for positions and
  ``tol / max|b_i|`` [rad] for angles, and returns the iterate *before* that step. Its catenary
  solves use ``Tol = 0.01 tol`` [m] (absolute end-point residual). Measured on CoGiRo:
  ``tol = 1e-10`` stops ~3e-11 rad short (its un-applied last step), which leaves the tensions
  ~1e-8 relative off; ``tol = 1e-11`` takes one more step and agrees to ~1e-13 rad and ~2e-11 in
  tension; ``tol = 1e-12`` is 10-40 times slower (catenary Tol 1e-14 m at the f64 floor of 10 m
  lines); ``tol = 1e-13`` makes every line fall back *silently* to MoorPy's straight-spring
  profile (ProfileType -1, tensions ~3 % off) while ``solveEquilibrium`` still returns True. The
  harness therefore uses 1e-11 and rejects any line whose final profile is not the fully
  suspended catenary (ProfileType 1) with a converged catenary Newton run
  (:func:`lines_are_catenaries`).
* MoorPy's line end tensions ``TA`` (exit point) and ``TB`` (platform) and end force ``fB``
  (force of the line on the body point) map to cdpr_fast's ``tensions_exit``, ``tensions`` and
  ``forces``.
"""

from __future__ import annotations

import contextlib
import math
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import moorpy
import numpy as np
import numpy.typing as npt
from moorpy.Catenary import catenary as moorpy_catenary
from moorpy.helpers import CatenaryError
from scipy.spatial.transform import Rotation

from .catenary_scipy import straight_cable_start

if TYPE_CHECKING:
    from cdpr_fast.robot import Robot

FloatArray = npt.NDArray[np.float64]

MOORPY_TOL_PER_M = 1e-13
"""Default MoorPy ``Tol`` (absolute end-point residual [m]) per metre of L0 [m/m].

The force error MoorPy's ``Tol`` allows is about ``|K_B| * Tol`` (``K_B`` = MoorPy's
``stiffnessB``, ~EA/L0 for a taut cable). With ``Tol = 1e-13 max(L0, 1 m)``, against a
40-digit mpmath solution of the same equations, 2000 cases of
:func:`.catenary_scipy.random_cases` gave MoorPy force errors <= 3.5e-10 relative (median
2e-13) with no failure to converge. A tighter Tol (1e-14 L0) is below the rounding floor of
MoorPy's direct formulas and made 5 % of the cases fall back."""

MOORPY_EQ_TOL = 1e-11
"""``tol`` of MoorPy's ``solveEquilibrium`` [m] (module docstring: why 1e-11)."""

MOORPY_DEPTH = 1e4
"""Water depth of the MoorPy system [m]: the seabed is far below any cable."""

MOORPY_MAX_ITER = 200
"""``maxIter`` of MoorPy's ``solveEquilibrium``."""


# --- single cable ----------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class MoorPySolution:
    """One MoorPy inverse solve, mapped to cdpr_fast's convention.

    Attributes
    ----------
    fx, fz : float
        Force of the platform on the cable at B [N] (NaN if not converged).
    fx_a, fz_a : float
        Force of the line on end A as returned by MoorPy [N]; should equal ``(fx, fz - w L0)``.
    stiffness_b : numpy.ndarray or None
        MoorPy's 2x2 ``stiffnessB`` [N/m] of the accepted solve.
    profile_types : tuple of int
        ``info["ProfileType"]`` of every attempt, in order (-99: ``CatenaryError``, -98: not an
        integer).
    converged : bool
        True if an attempt returned a converged fully suspended profile (type 1).
    """

    fx: float
    fz: float
    fx_a: float
    fz_a: float
    stiffness_b: FloatArray | None
    profile_types: tuple[int, ...]
    converged: bool


def _refuse_breakpoint(*args: Any, **kwargs: Any) -> None:
    raise RuntimeError("MoorPy reached a breakpoint(): the harness passed inputs it cannot take")


@contextlib.contextmanager
def no_breakpoints() -> Iterator[None]:
    """Turn MoorPy's ``breakpoint()`` calls on bad input into a ``RuntimeError``, not a hang."""
    saved = sys.breakpointhook
    sys.breakpointhook = _refuse_breakpoint
    try:
        yield
    finally:
        sys.breakpointhook = saved


def moorpy_solve(
    x: float,
    z: float,
    l0: float,
    weight: float,
    ea: float,
    *,
    tol: float | None = None,
) -> MoorPySolution:
    """Inverse solve of one fully suspended elastic catenary with MoorPy.

    Parameters
    ----------
    x, z : float
        Position of B relative to A in the cable plane [m]; ``x > 0``, z up positive.
    l0 : float
        Unstrained length [m].
    weight : float
        Weight per unstrained length [N/m].
    ea : float
        Axial rigidity [N].
    tol : float, optional
        MoorPy's ``Tol``, an absolute end-point residual [m]. Default
        ``MOORPY_TOL_PER_M * max(l0, 1 m)``.

    Returns
    -------
    MoorPySolution
        Forces in cdpr_fast's convention; ``converged`` is False (and the forces NaN) if every
        attempt ended in a fallback profile, a non-converged Newton run or a ``CatenaryError``.
    """
    if tol is None:
        tol = MOORPY_TOL_PER_M * max(l0, 1.0)
    # Seabed far out of reach (the cable hangs at most ~L0 below A): no contact, profile type 1.
    depth = 1e3 * (l0 + math.hypot(x, z)) + 1e3
    fx0, fz0 = straight_cable_start(x, z, l0, weight, ea)
    # MoorPy's (HF0, VF0) are the tension components at its "fairlead", the upper end.
    warm = (fx0, fz0) if z >= 0.0 else (fx0, weight * l0 - fz0)
    profiles: list[int] = []
    for hf0, vf0 in ((0.0, 0.0), warm):
        try:
            with no_breakpoints():
                fah, fav, fbh, fbv, info = moorpy_catenary(
                    float(x), float(z), float(l0), float(ea), float(weight),
                    CB=-depth, Tol=tol, MaxIter=100, HF0=hf0, VF0=vf0,
                )  # fmt: skip
        except CatenaryError:
            profiles.append(-99)
            continue
        profile = info["ProfileType"]
        profiles.append(int(profile) if isinstance(profile, int | np.integer) else -98)
        newton = info.get("catenary", {})
        if (
            profile == 1
            and newton.get("success", False)
            and float(np.max(np.abs(newton["err"]))) < tol
        ):
            return MoorPySolution(
                fx=-float(fbh),
                fz=-float(fbv),
                fx_a=float(fah),
                fz_a=float(fav),
                stiffness_b=np.array(info["stiffnessB"], dtype=float),
                profile_types=tuple(profiles),
                converged=True,
            )
    nan = float("nan")
    return MoorPySolution(
        fx=nan, fz=nan, fx_a=nan, fz_a=nan, stiffness_b=None,
        profile_types=tuple(profiles), converged=False,
    )  # fmt: skip


# --- whole robot -----------------------------------------------------------------------------


class MoorPyFallbackError(AssertionError):
    """A MoorPy line ended on a fallback profile or a non-converged catenary solve."""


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
    """Chords ``|A_i - (p + R b_i)|`` at the robot's home pose.

    Parameters
    ----------
    robot : cdpr_fast.robot.Robot
        A robot with a home pose.

    Returns
    -------
    numpy.ndarray, shape (m,)
        Chord lengths [m].
    """
    if robot.home_pose is None:
        raise ValueError(f"{robot.name} has no home pose")
    b_world = robot.home_pose.transform(robot.attachments)
    return np.asarray(np.linalg.norm(robot.exit_points - b_world, axis=1))


def build_moorpy_system(
    robot: Robot,
    l0: FloatArray,
    *,
    added_mass: float = 0.0,
    wrench: npt.ArrayLike | None = None,
) -> tuple[Any, Any]:
    """The robot as a MoorPy system (module docstring), body at the home pose, initialised.

    Parameters
    ----------
    robot : cdpr_fast.robot.Robot
        A rigid-platform robot with a home pose.
    l0 : numpy.ndarray, shape (m,)
        Unstrained cable lengths [m].
    added_mass : float, optional
        Mass added at the centre of mass [kg].
    wrench : array_like, shape (6,), optional
        External force [N] and moment about the reference point [N m], world frame.

    Returns
    -------
    system : moorpy.System
    body : moorpy.body.Body
    """
    if robot.home_pose is None:
        raise ValueError(f"{robot.name} has no home pose")
    f6 = np.zeros(6) if wrench is None else np.array(wrench, dtype=float)
    system = moorpy.System(depth=MOORPY_DEPTH, rho=0.0, g=float(robot.gravity))
    r6 = np.concatenate([robot.home_pose.position, robot.home_pose.rotation])
    body = system.addBody(
        0,
        r6,
        m=float(robot.platform.mass + added_mass),
        v=0.0,
        rCG=np.array(robot.platform.center_of_mass, dtype=float),
        f6Ext=f6,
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
    with no_breakpoints():
        system.initialize()
    return system, body


def moorpy_rotation_vector(euler: FloatArray) -> FloatArray:
    """Rotation vector [rad] of MoorPy's body angles ``(roll, pitch, yaw)`` [rad]."""
    return np.asarray(Rotation.from_euler("xyz", np.asarray(euler, dtype=float)).as_rotvec())


def moorpy_angles(rotation: FloatArray) -> FloatArray:
    """MoorPy's body angles ``(roll, pitch, yaw)`` [rad] of a rotation vector [rad]."""
    return np.asarray(Rotation.from_rotvec(np.array(rotation, dtype=float)).as_euler("xyz"))


def lines_are_catenaries(system: Any, tol: float) -> tuple[int, ...]:
    """Final profile type of every line, each checked to be a converged suspended catenary.

    Parameters
    ----------
    system : moorpy.System
        A system after a solve.
    tol : float
        Largest accepted end-point residual of each line's catenary Newton run [m].

    Returns
    -------
    tuple of int
        ``ProfileType`` of each line (all 1).

    Raises
    ------
    MoorPyFallbackError
        A line ended on a fallback profile, or its catenary solve did not converge to ``tol``.
    """
    types = tuple(int(line.info["ProfileType"]) for line in system.lineList)
    for k, line in enumerate(system.lineList):
        newton = line.info.get("catenary", {})
        if types[k] != 1:
            raise MoorPyFallbackError(f"line {k}: MoorPy ProfileType {types[k]} (fallback), not 1")
        if not newton.get("success", False):
            raise MoorPyFallbackError(f"line {k}: MoorPy catenary Newton not converged")
        if not float(np.max(np.abs(newton["err"]))) < tol:
            raise MoorPyFallbackError(f"line {k}: {newton['err']}")
    return types


def moorpy_equilibrium(
    robot: Robot,
    l0: FloatArray,
    *,
    added_mass: float = 0.0,
    wrench: npt.ArrayLike | None = None,
) -> MoorPyEquilibrium:
    """Solve the forward statics problem with MoorPy, mapped to cdpr_fast's conventions.

    Parameters
    ----------
    robot : cdpr_fast.robot.Robot
        A rigid-platform robot with a home pose (MoorPy's start).
    l0 : numpy.ndarray, shape (m,)
        Unstrained cable lengths [m].
    added_mass : float, optional
        Mass added at the centre of mass [kg].
    wrench : array_like, shape (6,), optional
        External force [N] and moment about the reference point [N m], world frame.

    Returns
    -------
    MoorPyEquilibrium

    Raises
    ------
    moorpy.helpers.SolveError
        MoorPy's equilibrium iteration failed (and MoorPy's other errors).
    MoorPyFallbackError
        A line ended on a fallback profile (:func:`lines_are_catenaries`).
    """
    system, body = build_moorpy_system(robot, l0, added_mass=added_mass, wrench=wrench)
    with no_breakpoints():
        system.solveEquilibrium(tol=MOORPY_EQ_TOL, maxIter=MOORPY_MAX_ITER)
    profile_types = lines_are_catenaries(system, 0.01 * MOORPY_EQ_TOL)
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
