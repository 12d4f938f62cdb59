"""Where the robot can go: the sag-aware wrench-feasible workspace (docs/feasible-workspace.md).

A pose is *feasible* for a set of external wrenches when, for every wrench of the set, a
tension distribution within the bounds holds the platform in equilibrium (Bosscher, Riechel and
Ebert-Uphoff 2006; Gouttefarde, Daney and Merlet 2011): here each wrench is checked by the
inverse statics of the chosen model (:func:`cdpr_fast.statics.inverse_statics`), so with the
catenary model the cables' sag, their curved force sets and the tension growing towards the
winch are included. The weight of the platform is always applied; the set holds the *extra*
wrenches (force [N], moment about the reference point [N m], world frame).

* :func:`wrench_set`: the weight alone, a box of wrenches (its ``2^dof`` vertices) or a list.
* :func:`feasibility`: many poses against a set, in one batch of the core (per-item status).
* :func:`capacity_margin`: the largest extra force and moment along each axis, by bisection.
* :func:`boundary`: the boundary along rays from a feasible pose, by bisection to a stated
  tolerance, and the volume it encloses.
* :func:`box_check`: how often points on the edges and faces of a wrench box fail when all its
  vertices pass (vertices are exact for straight cables only).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from .errors import STATUS_OK, InfeasiblePoseError, InvalidInputError, check_int, check_threads
from .pose import Pose
from .robot import Robot
from .statics import core_robot, pose_array, poses_array

__all__ = [
    "BoundaryResult",
    "BoxCheck",
    "FeasibilityResult",
    "boundary",
    "box_check",
    "box_vertices",
    "capacity_margin",
    "feasibility",
    "ray_directions",
    "wrench_set",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

DEFAULT_TOLERANCE = 1e-3
"""Default width [m] of the bisection bracket of a boundary point (:func:`boundary`)."""
DEFAULT_SAMPLES = 16
"""Equally spaced samples along each ray before the bisection (:func:`boundary`)."""
MARGIN_RTOL = 1e-3
"""Relative width of the bisection bracket of a capacity margin (:func:`capacity_margin`)."""

_invalid = InvalidInputError.of


def _model(model: str) -> str:
    if model not in ("catenary", "spring"):
        raise _invalid("model", f"expected 'catenary' or 'spring', got {model!r}")
    return model


def box_vertices(lower: ArrayLike, upper: ArrayLike) -> FloatArray:
    """The ``2^d`` vertices of the box ``lower <= w <= upper``.

    Parameters
    ----------
    lower, upper : array_like, shape (d,)
        Bounds of each wrench component (force [N], moment [N m]); ``lower <= upper``.

    Returns
    -------
    numpy.ndarray, shape (2^d, d)
        Vertex ``k`` takes ``upper[i]`` where bit ``d − 1 − i`` of ``k`` is set.

    Raises
    ------
    InvalidInputError
        Non-finite bounds, different lengths or ``lower > upper``.
    """
    lo = np.asarray(lower, dtype=np.float64).reshape(-1)
    hi = np.asarray(upper, dtype=np.float64).reshape(-1)
    if lo.shape != hi.shape:
        raise _invalid("upper", f"expected {lo.size} numbers as lower, got {hi.size}")
    if not (np.isfinite(lo).all() and np.isfinite(hi).all()):
        raise _invalid("lower", "the bounds of a wrench box must be finite")
    if (lo > hi).any():
        i = int(np.flatnonzero(lo > hi)[0])
        raise _invalid("upper", f"upper[{i}] = {hi[i]} < lower[{i}] = {lo[i]}", float(hi[i]))
    corners = np.array(list(itertools.product((0, 1), repeat=lo.size)), dtype=bool)
    return np.where(corners, hi, lo)


def wrench_set(
    robot: Robot,
    wrenches: ArrayLike | None = None,
    *,
    box: tuple[ArrayLike, ArrayLike] | None = None,
) -> FloatArray:
    """The extra wrenches a pose must withstand, on top of the platform weight.

    Parameters
    ----------
    robot : Robot
    wrenches : array_like, shape (k, 6) or (k, 3), optional
        A list of wrenches (forces only for a point platform).
    box : (lower, upper), optional
        A box of wrenches, each bound of shape (6,) (rigid) or (3,) (point); the set is its
        ``2^6`` (or ``2^3``) vertices.

    Returns
    -------
    numpy.ndarray, shape (k, 6)
        ``[[0, 0, 0, 0, 0, 0]]`` (the weight alone) when neither is given.

    Raises
    ------
    InvalidInputError
        Both given, or a wrench of the wrong size or not finite.
    """
    if wrenches is not None and box is not None:
        raise _invalid("box", "give either wrenches or a box, not both")
    point = robot.platform.kind == "point"
    if box is not None:
        lower, upper = box
        rows = box_vertices(lower, upper)
    elif wrenches is not None:
        rows = np.atleast_2d(np.asarray(wrenches, dtype=np.float64))
    else:
        return np.zeros((1, 6))
    if point and rows.shape[1] == 3:
        rows = np.concatenate([rows, np.zeros_like(rows)], axis=1)
    if rows.shape[1] != 6:
        raise _invalid(
            "wrenches", f"expected wrenches of {3 if point else 6} numbers, got {rows.shape[1]}"
        )
    if not np.isfinite(rows).all():
        raise _invalid("wrenches", "must be finite")
    if point and (rows[:, 3:] != 0).any():
        raise _invalid("wrenches", "a point platform takes no moment")
    return np.ascontiguousarray(rows)


@dataclass(frozen=True)
class FeasibilityResult:
    """Wrench feasibility of poses against a set of extra wrenches.

    Attributes
    ----------
    poses : numpy.ndarray, shape (n, 6)
    wrenches : numpy.ndarray, shape (k, 6)
        The set (on top of the weight).
    feasible : numpy.ndarray of bool, shape (n,)
        Every wrench of the set has a tension distribution within the bounds.
    wrench_feasible : numpy.ndarray of bool, shape (n, k)
        Per wrench.
    status : numpy.ndarray of int, shape (n, k)
        The inverse statics' status per pose and wrench (0: solved).
    messages : list of str
        Per pose: the first failed wrench and why ("" when feasible).
    model : str
    """

    poses: FloatArray
    wrenches: FloatArray
    feasible: BoolArray
    wrench_feasible: BoolArray
    status: NDArray[np.int32]
    messages: list[str]
    model: str


def _solve(
    robot: Robot,
    poses: FloatArray,
    wrenches: FloatArray,
    model: str,
    parallel: bool,
    threads: int | None,
) -> dict[str, object]:
    """One core batch over every (pose, wrench) pair: poses repeated, wrenches tiled."""
    n, k = poses.shape[0], wrenches.shape[0]
    p = np.ascontiguousarray(np.repeat(poses, k, axis=0))
    w = np.ascontiguousarray(np.tile(wrenches, (n, 1)))
    return dict(
        _core.inverse_statics(
            core_robot(robot),
            p,
            w,
            np.zeros(n * k),
            model=model,
            parallel=parallel,
            threads=check_threads(threads),
        )
    )


def feasibility(
    robot: Robot,
    poses: Sequence[Pose] | ArrayLike,
    wrenches: ArrayLike | None = None,
    *,
    model: str = "catenary",
    parallel: bool = True,
    threads: int | None = None,
) -> FeasibilityResult:
    """Whether each pose is feasible for every wrench of a set (sag-aware with ``"catenary"``).

    Parameters
    ----------
    robot : Robot
    poses : sequence of Pose or array_like, shape (n, 6)
    wrenches : array_like, shape (k, 6), optional
        The extra wrenches (:func:`wrench_set`); default: the weight alone.
    model : {"catenary", "spring"}, optional
    parallel, threads
        As in :func:`cdpr_fast.statics.inverse_statics_batch`.

    Returns
    -------
    FeasibilityResult
        ``feasible[i]`` is True exactly when :func:`cdpr_fast.statics.inverse_statics` succeeds
        at ``poses[i]`` for every wrench (docs/feasible-workspace.md#what-is-checked).
    """
    _model(model)
    p = poses_array(robot, poses)
    w = wrench_set(robot, wrenches)
    out = _solve(robot, p, w, model, parallel, threads)
    n, k = p.shape[0], w.shape[0]
    status = np.asarray(out["status"], dtype=np.int32).reshape(n, k)
    ok = status == STATUS_OK
    messages = list(out["messages"])  # type: ignore[call-overload]
    first: list[str] = []
    for i in range(n):
        bad = np.flatnonzero(~ok[i])
        if bad.size == 0:
            first.append("")
            continue
        j = int(bad[0])
        first.append(f"wrench {w[j].tolist()} (#{j}): {messages[i * k + j]}")
    return FeasibilityResult(
        poses=p,
        wrenches=w,
        feasible=ok.all(axis=1),
        wrench_feasible=ok,
        status=status,
        messages=first,
        model=model,
    )


def capacity_margin(
    robot: Robot,
    poses: Sequence[Pose] | ArrayLike,
    *,
    model: str = "catenary",
    max_force: float | None = None,
    max_moment: float | None = None,
    rtol: float = MARGIN_RTOL,
    parallel: bool = True,
    threads: int | None = None,
) -> FloatArray:
    """The largest extra wrench along each axis that a pose withstands (its capacity margin).

    For each pose and each direction ``±e_j`` (``j`` over force x, y, z and, for a rigid
    platform, moment x, y, z), the largest ``t >= 0`` such that the extra wrench ``t e_j`` (on
    top of the weight) has a tension distribution within the bounds, found by bisection on
    ``[0, t_max]`` to a bracket of ``rtol × t_max``; the reported value is the feasible end of
    the bracket (docs/feasible-workspace.md#capacity-margin).

    Parameters
    ----------
    robot : Robot
    poses : sequence of Pose or array_like, shape (n, 6)
    model : {"catenary", "spring"}, optional
    max_force : float, optional
        ``t_max`` of the forces [N]; default 10 × the platform weight.
    max_moment : float, optional
        ``t_max`` of the moments [N m]; default ``max_force`` × the robot's length scale.
    rtol : float, optional
        Relative bracket width (default 1e-3).

    Returns
    -------
    numpy.ndarray, shape (n, 2 dof)
        Columns ``+Fx, −Fx, +Fy, −Fy, +Fz, −Fz[, +Mx, −Mx, +My, −My, +Mz, −Mz]`` [N, N m];
        NaN where the pose is infeasible under its weight alone, ``t_max`` where no failure was
        found up to it.
    """
    _model(model)
    p = poses_array(robot, poses)
    dof = robot.dof
    f_max = float(max_force) if max_force is not None else 10.0 * robot.weight
    m_max = (
        float(max_moment)
        if max_moment is not None
        else f_max * float(core_robot(robot).length_scale)
    )
    directions = np.zeros((2 * dof, 6))
    scale = np.zeros(2 * dof)
    for j in range(dof):
        directions[2 * j, j], directions[2 * j + 1, j] = 1.0, -1.0
        scale[2 * j : 2 * j + 2] = f_max if j < 3 else m_max
    base = feasibility(robot, p, None, model=model, parallel=parallel, threads=threads).feasible
    n = p.shape[0]
    lo = np.zeros((n, 2 * dof))
    hi = np.tile(scale, (n, 1))
    top = _pairs_ok(robot, p, directions, hi, model, parallel, threads)
    lo[top] = hi[top]
    steps = math.ceil(math.log2(1.0 / rtol))
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        ok = _pairs_ok(robot, p, directions, mid, model, parallel, threads)
        lo = np.where(ok, mid, lo)
        hi = np.where(ok, hi, mid)
    lo[top] = np.tile(scale, (n, 1))[top]
    lo[~base] = np.nan
    return lo


def _pairs_ok(
    robot: Robot,
    poses: FloatArray,
    directions: FloatArray,
    magnitude: FloatArray,
    model: str,
    parallel: bool,
    threads: int | None,
) -> BoolArray:
    """Feasible at pose ``i`` under the extra wrench ``magnitude[i, j] × directions[j]``."""
    n, d = magnitude.shape
    p = np.ascontiguousarray(np.repeat(poses, d, axis=0))
    w = np.ascontiguousarray((magnitude[:, :, None] * directions[None, :, :]).reshape(n * d, 6))
    out = _core.inverse_statics(
        core_robot(robot),
        p,
        w,
        np.zeros(n * d),
        model=model,
        parallel=parallel,
        threads=check_threads(threads),
    )
    return np.asarray(out["status"] == STATUS_OK).reshape(n, d)


def ray_directions(n: int) -> FloatArray:
    """``n`` unit vectors spread evenly over the sphere (a Fibonacci lattice).

    Parameters
    ----------
    n : int
        Number of rays, >= 1.

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        Each of equal solid angle ``4π/n`` (to the lattice's uniformity).
    """
    n = check_int("n_rays", n)
    k = np.arange(n, dtype=np.float64) + 0.5
    z = 1.0 - 2.0 * k / n
    phi = math.pi * (3.0 - math.sqrt(5.0)) * k
    r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


@dataclass(frozen=True)
class BoundaryResult:
    """The boundary of the feasible workspace along rays from a feasible pose.

    Attributes
    ----------
    center : numpy.ndarray, shape (6,)
        The start pose (its orientation is kept along every ray).
    directions : numpy.ndarray, shape (n, 3)
        Unit ray directions.
    radius : numpy.ndarray, shape (n,)
        Distance to the boundary [m]: the last feasible distance found; the first infeasible
        one is within ``tolerance`` beyond it. ``max_distance`` where no infeasible pose was
        found on the ray (``open`` True).
    open : numpy.ndarray of bool, shape (n,)
    tolerance : float
        Bracket width [m] of every boundary point.
    max_distance : float
        Length of the rays [m].
    samples : int
        Equally spaced samples per ray before the bisection.
    volume : float
        Volume estimate [m³]: ``(4π/n) Σ radius³/3`` (exact for a workspace star-shaped about
        the centre in the limit of many rays).
    model : str
    """

    center: FloatArray
    directions: FloatArray
    radius: FloatArray
    open: BoolArray
    tolerance: float
    max_distance: float
    samples: int
    volume: float
    model: str

    @property
    def points(self) -> FloatArray:
        """Boundary points, world frame, shape (n, 3) [m]."""
        return self.center[:3] + self.radius[:, None] * self.directions


def boundary(
    robot: Robot,
    center: Pose | ArrayLike | None = None,
    *,
    n_rays: int = 200,
    directions: ArrayLike | None = None,
    wrenches: ArrayLike | None = None,
    model: str = "catenary",
    tolerance: float = DEFAULT_TOLERANCE,
    max_distance: float | None = None,
    samples: int = DEFAULT_SAMPLES,
    parallel: bool = True,
    threads: int | None = None,
) -> BoundaryResult:
    """The feasible workspace's boundary along rays from a feasible pose, by bisection.

    Along each ray the pose moves (orientation kept) at ``samples`` equal steps up to
    ``max_distance``; between the last feasible and the first infeasible sample, bisection
    narrows the crossing to ``tolerance``. A boundary closer to the centre than one sample
    step that the samples step over is missed (docs/feasible-workspace.md#boundary-by-rays).

    Parameters
    ----------
    robot : Robot
    center : Pose or array_like, optional
        A feasible pose (default: the robot's ``home_pose``).
    n_rays : int, optional
        Rays spread over the sphere (:func:`ray_directions`), unless ``directions`` is given.
    directions : array_like, shape (n, 3), optional
        Ray directions (normalised here).
    wrenches : array_like, shape (k, 6), optional
        The wrench set (:func:`wrench_set`); default the weight alone.
    model : {"catenary", "spring"}, optional
    tolerance : float, optional
        Bracket width [m] (default 1 mm).
    max_distance : float, optional
        Ray length [m]; default the diagonal of the exit points' bounding box.
    samples : int, optional
        Samples per ray before the bisection (default 16).

    Returns
    -------
    BoundaryResult

    Raises
    ------
    InfeasiblePoseError
        If ``center`` is not feasible for the set.
    InvalidInputError
        Bad arguments.
    """
    _model(model)
    if center is None:
        if robot.home_pose is None:
            raise _invalid("center", f"robot {robot.name!r} has no home_pose: give a center")
        center = robot.home_pose
    c = pose_array(robot, center, "center")
    w = wrench_set(robot, wrenches)
    if directions is None:
        d = ray_directions(n_rays)
    else:
        d = np.atleast_2d(np.asarray(directions, dtype=np.float64))
        if d.shape[1] != 3 or not np.isfinite(d).all() or (np.linalg.norm(d, axis=1) == 0).any():
            raise _invalid("directions", "expected non-zero finite vectors of 3 numbers")
        d = d / np.linalg.norm(d, axis=1, keepdims=True)
    if not (math.isfinite(tolerance) and tolerance > 0):
        raise _invalid("tolerance", f"must be > 0 m, got {tolerance}", float(tolerance))
    samples = check_int("samples", samples)
    if max_distance is None:
        box = robot.exit_points.max(axis=0) - robot.exit_points.min(axis=0)
        max_distance = float(np.linalg.norm(box))
    if not (math.isfinite(max_distance) and max_distance > 0):
        raise _invalid("max_distance", f"must be > 0 m, got {max_distance}", float(max_distance))
    start = feasibility(robot, c[None, :], w, model=model, parallel=parallel, threads=threads)
    if not start.feasible[0]:
        raise InfeasiblePoseError(f"center {c.tolist()} is not feasible: {start.messages[0]}")
    n = d.shape[0]

    def ok(dist: FloatArray, rays: NDArray[np.intp]) -> BoolArray:
        poses = np.tile(c, (dist.size, 1))
        poses[:, :3] += dist[:, None] * d[rays]
        res = feasibility(robot, poses, w, model=model, parallel=parallel, threads=threads)
        return res.feasible

    step = max_distance / samples
    every = np.arange(n)
    grid = step * np.arange(1, samples + 1)
    feas = ok(np.repeat(grid[None, :], n, axis=0).reshape(-1), np.repeat(every, samples))
    failed = ~feas.reshape(n, samples)
    first_bad = np.where(failed.any(axis=1), failed.argmax(axis=1), samples)
    is_open = first_bad == samples
    lo = step * first_bad.astype(np.float64)  # last feasible sample (0: the centre)
    hi = lo + step
    lo[is_open] = max_distance
    hi[is_open] = max_distance
    rays = np.flatnonzero(~is_open)
    width = step
    while rays.size and width > tolerance:  # every bracket has the same width
        mid = 0.5 * (lo[rays] + hi[rays])
        good = ok(mid, rays)
        lo[rays] = np.where(good, mid, lo[rays])
        hi[rays] = np.where(good, hi[rays], mid)
        width *= 0.5
    volume = float(4.0 * math.pi / n * np.sum(lo**3) / 3.0)
    return BoundaryResult(
        center=c,
        directions=d,
        radius=lo,
        open=is_open,
        tolerance=float(tolerance),
        max_distance=float(max_distance),
        samples=samples,
        volume=volume,
        model=model,
    )


@dataclass(frozen=True)
class BoxCheck:
    """Points on the edges and faces of a wrench box, at poses whose box vertices all pass.

    Attributes
    ----------
    poses : numpy.ndarray, shape (n, 6)
    vertices_pass : numpy.ndarray of bool, shape (n,)
        Every vertex of the box is feasible.
    failing_points : numpy.ndarray of int, shape (n,)
        Edge midpoints and face centres that fail (0 where ``vertices_pass`` is False).
    n_points : int
        Edge midpoints and face centres checked per pose (``d 2^(d−1) + C(d, 2) 2^(d−2)``).
    model : str
    """

    poses: FloatArray
    vertices_pass: BoolArray
    failing_points: NDArray[np.int64]
    n_points: int
    model: str

    @property
    def pose_failure_rate(self) -> float:
        """Share of the poses whose vertices all pass where some edge or face point fails."""
        n = int(self.vertices_pass.sum())
        return float((self.failing_points[self.vertices_pass] > 0).sum() / n) if n else math.nan

    @property
    def point_failure_rate(self) -> float:
        """Share of the edge and face points that fail, over poses whose vertices all pass."""
        n = int(self.vertices_pass.sum())
        if not n:
            return math.nan
        return float(self.failing_points[self.vertices_pass].sum() / (n * self.n_points))


def _edge_and_face_points(lower: FloatArray, upper: FloatArray) -> FloatArray:
    """Edge midpoints and 2-face centres of a box (the points between its vertices)."""
    d = lower.size
    mid = 0.5 * (lower + upper)
    out = []
    for free in itertools.chain(
        itertools.combinations(range(d), 1), itertools.combinations(range(d), 2)
    ):
        fixed = [i for i in range(d) if i not in free]
        for corner in itertools.product((0, 1), repeat=len(fixed)):
            w = mid.copy()
            for i, bit in zip(fixed, corner, strict=True):
                w[i] = upper[i] if bit else lower[i]
            out.append(w)
    return np.array(out)


def box_check(
    robot: Robot,
    poses: Sequence[Pose] | ArrayLike,
    lower: ArrayLike,
    upper: ArrayLike,
    *,
    model: str = "catenary",
    parallel: bool = True,
    threads: int | None = None,
) -> BoxCheck:
    """Do the vertices of a wrench box suffice? Check its edge midpoints and face centres.

    For straight massless cables the wrenches a pose can hold form a convex set (a zonotope's
    section), so if every vertex of a box is feasible the whole box is; for sagging cables the
    force of each cable moves on a curve and this can fail (docs/feasible-workspace.md#boxes).

    Parameters
    ----------
    robot : Robot
    poses : sequence of Pose or array_like, shape (n, 6)
    lower, upper : array_like, shape (dof,)
        The box (force [N], moment [N m]; 3 forces for a point platform).
    model : {"catenary", "spring"}, optional

    Returns
    -------
    BoxCheck
    """
    _model(model)
    p = poses_array(robot, poses)
    lo = np.asarray(lower, dtype=np.float64).reshape(-1)
    hi = np.asarray(upper, dtype=np.float64).reshape(-1)
    vertices = wrench_set(robot, box=(lo, hi))
    between = wrench_set(robot, _edge_and_face_points(lo, hi))
    vert = feasibility(robot, p, vertices, model=model, parallel=parallel, threads=threads)
    failing = np.zeros(p.shape[0], dtype=np.int64)
    passing = np.flatnonzero(vert.feasible)
    if passing.size:
        res = feasibility(
            robot, p[passing], between, model=model, parallel=parallel, threads=threads
        )
        failing[passing] = (~res.wrench_feasible).sum(axis=1)
    return BoxCheck(
        poses=p,
        vertices_pass=vert.feasible,
        failing_points=failing,
        n_points=between.shape[0],
        model=model,
    )
