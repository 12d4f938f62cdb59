"""The elastic catenary (Irvine) model of one heavy, extensible cable.

Conventions (see ``docs/conventions.md``): a cable runs from its exit point A to its platform
attachment B. In the cable's vertical plane, B sits at ``(x, z)`` relative to A, ``x >= 0``
horizontal and ``z`` up. ``(fx, fz)`` is the force applied **by the platform on the cable at B**,
i.e. the tension vector at B; the cable pulls the platform with the opposite force. ``weight`` is
the weight per *unstrained* metre ``w = rho g`` [N/m] (not the mass per metre), ``ea`` the axial
rigidity EA [N] and ``l0`` the unstrained length [m]. The vertical force at A is
``fz - weight * l0``.

All functions broadcast their array arguments like numpy ufuncs and run in the Rust core
(rayon-parallel, GIL released). A call whose inputs are all scalars raises a typed exception on
bad input or failure; a call with arrays returns NaN and a non-zero ``status`` for the failed
items and emits one warning (:class:`~cdpr_fast.errors.InvalidInputWarning` or
:class:`~cdpr_fast.errors.ConvergenceWarning`) for the whole call.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from .errors import (
    MAX_ITERATIONS,
    STATUS_INVALID_INPUT,
    STATUS_MESSAGES,
    STATUS_OK,
    ConvergenceWarning,
    InvalidInputError,
    InvalidInputWarning,
    check_int,
    check_threads,
)

__all__ = [
    "CableState",
    "CableStiffness",
    "SolveResult",
    "endpoint",
    "flexibility",
    "profile",
    "profile_between",
    "solve",
    "state",
    "stiffness",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int32]

MAX_BATCH_ITEMS = 100_000_000
"""Most cables one catenary batch call may broadcast to (checked before the arrays are built)."""

MAX_PROFILE_POINTS = 10_000_000
"""Default limit of :func:`profile` on the points of one call (160 MB of coordinates)."""


def as_float_array(name: str, value: ArrayLike) -> FloatArray:
    """Convert ``value`` to a float64 array, naming ``name`` if that is impossible.

    Parameters
    ----------
    name : str
        Argument name used in the error message.
    value : array_like
        Numbers.

    Returns
    -------
    numpy.ndarray
        float64 array (no copy when ``value`` already is one).

    Raises
    ------
    InvalidInputError
        If ``value`` is not numeric (strings, objects, complex numbers, booleans).
    """
    try:
        arr = np.asarray(value)
        if arr.dtype.kind not in "iuf":
            raise TypeError(f"dtype {arr.dtype}")
        return np.asarray(arr, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError.of(name, f"expected real numbers, got {value!r} ({exc})") from None


def _broadcast(
    scalars: dict[str, ArrayLike], vectors: dict[str, ArrayLike] | None = None
) -> tuple[tuple[int, ...], dict[str, FloatArray]]:
    """Broadcast named arguments; vectors have a trailing axis of length 3.

    Returns the batch shape and each argument as a C-contiguous 1-D (scalars) or ``(n, 3)``
    (vectors) float64 array.
    """
    arrays = {k: as_float_array(k, v) for k, v in scalars.items()}
    vecs = {k: as_float_array(k, v) for k, v in (vectors or {}).items()}
    for k, v in vecs.items():
        if v.ndim == 0 or v.shape[-1] != 3:
            raise InvalidInputError.of(k, f"expected shape (..., 3), got {v.shape}")
    try:
        shape = np.broadcast_shapes(
            *(a.shape for a in arrays.values()), *(v.shape[:-1] for v in vecs.values())
        )
    except ValueError as exc:
        names = ", ".join([*arrays, *vecs])
        raise InvalidInputError(f"{names}: shapes do not broadcast ({exc})") from None
    size = math.prod(shape)
    if size > MAX_BATCH_ITEMS:
        names = ", ".join([*arrays, *vecs])
        raise InvalidInputError.of(
            names.split(", ")[0],
            f"the arguments {names} broadcast to shape {shape}, {size} cables, more than "
            f"MAX_BATCH_ITEMS = {MAX_BATCH_ITEMS}: split the batch",
            float(size),
        )
    # C-contiguous and aligned (arrays from zero-copy deserialisation may be misaligned).
    out = {
        k: np.require(np.broadcast_to(a, shape).reshape(-1), np.float64, ["C", "A"])
        for k, a in arrays.items()
    }
    for k, v in vecs.items():
        out[k] = np.require(np.broadcast_to(v, (*shape, 3)).reshape(-1), np.float64, ["C", "A"])
    return shape, out


def check_tolerance(name: str, value: float) -> float:
    """A relative tolerance: a real number in ``[1e-16, 0.1]``, or an error naming ``name``."""
    v = as_float_array(name, value)
    if v.ndim != 0 or not (1e-16 <= float(v) <= 0.1):
        raise InvalidInputError.of(name, f"expected a number in [1e-16, 0.1], got {value!r}")
    return float(v)


def report_failures(status: IntArray, what: str, *, stacklevel: int = 3) -> None:
    """Emit one warning summarising the failed items of a batch (nothing if all succeeded).

    Parameters
    ----------
    status : numpy.ndarray of int
        Status codes (see :data:`cdpr_fast.errors.STATUS_MESSAGES`).
    what : str
        Name of the batch operation, for the message.
    stacklevel : int, optional
        Passed to :func:`warnings.warn`.
    """
    failed = status != STATUS_OK
    if not failed.any():
        return
    codes, counts = np.unique(status[failed], return_counts=True)
    summary = ", ".join(
        f"{n} {STATUS_MESSAGES.get(int(c), f'status {int(c)}')}"
        for c, n in zip(codes, counts, strict=True)
    )
    first = int(np.flatnonzero(failed.reshape(-1))[0])
    category = InvalidInputWarning if (status == STATUS_INVALID_INPUT).any() else ConvergenceWarning
    warnings.warn(
        f"{what}: {int(failed.sum())} of {status.size} items failed ({summary}); "
        f"their outputs are NaN (first failed flat index: {first})",
        category,
        stacklevel=stacklevel,
    )


@dataclass(frozen=True)
class SolveResult:
    """Solution of the inverse single-cable problem, broadcast to the input shape.

    Attributes
    ----------
    fx, fz : numpy.ndarray
        Force of the platform on the cable at B, horizontal and vertical [N].
    tension_platform : numpy.ndarray
        Tension at the platform (B) [N].
    tension_exit : numpy.ndarray
        Tension at the exit point (A) [N].
    residual : numpy.ndarray
        Final end-point error relative to the chord [-].
    iterations : numpy.ndarray of int
        Newton iterations (0 for the closed-form vertical case).
    status : numpy.ndarray of int
        0 on success, else a code of :data:`cdpr_fast.errors.STATUS_MESSAGES`.
    """

    fx: FloatArray
    fz: FloatArray
    tension_platform: FloatArray
    tension_exit: FloatArray
    residual: FloatArray
    iterations: IntArray
    status: IntArray

    @property
    def success(self) -> NDArray[np.bool_]:
        """Boolean array, True where the item converged."""
        return np.asarray(self.status == STATUS_OK)


def _is_scalar(*values: ArrayLike) -> bool:
    return all(np.ndim(v) == 0 for v in values)


def solve(
    x: ArrayLike,
    z: ArrayLike,
    l0: ArrayLike,
    weight: ArrayLike,
    ea: ArrayLike,
    *,
    parallel: bool = True,
    threads: int | None = None,
    max_iter: int = 60,
    rtol_position: float = 1e-12,
    rtol_force: float = 1e-11,
) -> SolveResult:
    """Inverse problem: the end force that puts B at ``(x, z)`` for unstrained length ``l0``.

    Newton iteration on the elastic-catenary end-point equations with the analytic flexibility,
    a backtracking line search keeping ``fx > 0`` and convergence on both the end-point error
    (``rtol_position`` of the chord) and the force step (``rtol_force`` of ``max(w l0, tau)``).
    Never falls back to a straight spring.

    Parameters
    ----------
    x : array_like
        Horizontal span from A to B [m], ``>= 0``.
    z : array_like
        Vertical span from A to B [m] (negative when B is below A).
    l0 : array_like
        Unstrained length [m], ``> 0``.
    weight : array_like
        Weight per unstrained length ``rho g`` [N/m], ``>= 0``.
    ea : array_like
        Axial rigidity [N], ``> 0``.
    parallel : bool, optional
        Use all cores for batches (results are identical either way).
    threads : int, optional
        Number of worker threads (default: the global pool, one per core).
    max_iter : int, optional
        Maximum Newton iterations.
    rtol_position, rtol_force : float, optional
        Convergence tolerances (see above).

    Returns
    -------
    SolveResult
        Arrays of the broadcast input shape (0-d for scalar inputs).

    Raises
    ------
    InvalidInputError
        Scalar call with a bad argument (named in the message and in ``err.field``).
    ConvergenceError, SlackCableError, DegenerateConfigurationError
        Scalar call that cannot be solved. Batch calls report these per item in ``status``.
    """
    max_iter = check_int("max_iter", max_iter, maximum=MAX_ITERATIONS)
    threads = check_threads(threads)
    rtol_position = check_tolerance("rtol_position", rtol_position)
    rtol_force = check_tolerance("rtol_force", rtol_force)
    if _is_scalar(x, z, l0, weight, ea) and threads is None:
        names = ("x", "z", "l0", "weight", "ea")
        args = [
            float(as_float_array(k, v)) for k, v in zip(names, (x, z, l0, weight, ea), strict=True)
        ]
        fx, fz, tb, ta, it, res = _core.catenary_solve(
            args[0],
            args[1],
            args[2],
            args[3],
            args[4],
            max_iter=max_iter,
            rtol_position=rtol_position,
            rtol_force=rtol_force,
        )
        f = np.float64
        return SolveResult(
            fx=np.asarray(f(fx)),
            fz=np.asarray(f(fz)),
            tension_platform=np.asarray(f(tb)),
            tension_exit=np.asarray(f(ta)),
            residual=np.asarray(f(res)),
            iterations=np.asarray(it, dtype=np.int32),
            status=np.asarray(STATUS_OK, dtype=np.int32),
        )
    shape, a = _broadcast({"x": x, "z": z, "l0": l0, "weight": weight, "ea": ea})
    out = _core.catenary_solve_batch(
        a["x"],
        a["z"],
        a["l0"],
        a["weight"],
        a["ea"],
        parallel=parallel,
        threads=threads,
        max_iter=max_iter,
        rtol_position=rtol_position,
        rtol_force=rtol_force,
    )
    result = SolveResult(**{k: v.reshape(shape) for k, v in out.items()})
    report_failures(result.status, "catenary.solve")
    return result


@dataclass(frozen=True)
class CableState:
    """Everything the forward model gives for an end force, broadcast to the input shape.

    Attributes
    ----------
    endpoint : numpy.ndarray, shape (..., 2)
        ``(x_B, z_B)`` relative to A [m].
    flexibility : numpy.ndarray, shape (..., 2, 2)
        ``C = d(x_B, z_B)/d(fx, fz)`` [m/N], symmetric positive definite.
    dendpoint_dl0 : numpy.ndarray, shape (..., 2)
        ``d(x_B, z_B)/d l0`` [-].
    tension_platform, tension_exit : numpy.ndarray
        Tensions at B and at A [N].
    strained_length : numpy.ndarray
        Stretched arc length [m].
    status : numpy.ndarray of int
        0 where the inputs were valid.
    """

    endpoint: FloatArray
    flexibility: FloatArray
    dendpoint_dl0: FloatArray
    tension_platform: FloatArray
    tension_exit: FloatArray
    strained_length: FloatArray
    status: IntArray


def state(
    fx: ArrayLike,
    fz: ArrayLike,
    l0: ArrayLike,
    weight: ArrayLike,
    ea: ArrayLike,
    *,
    parallel: bool = True,
) -> CableState:
    """Forward model for given end forces: end point, flexibility, tensions, stretched length.

    Parameters
    ----------
    fx : array_like
        Horizontal force of the platform on the cable at B [N], ``>= 0`` (0 only for a vertical
        cable, taut along its whole length).
    fz : array_like
        Vertical force of the platform on the cable at B [N].
    l0, weight, ea : array_like
        Unstrained length [m], weight per unstrained length [N/m], axial rigidity [N].
    parallel : bool, optional
        Use all cores for batches.

    Returns
    -------
    CableState

    Raises
    ------
    InvalidInputError
        Scalar call with a bad argument.
    """
    shape, a = _broadcast({"fx": fx, "fz": fz, "l0": l0, "weight": weight, "ea": ea})
    out = _core.catenary_state_batch(
        a["fx"], a["fz"], a["l0"], a["weight"], a["ea"], parallel=parallel
    )
    if shape == () and out["status"][0] != STATUS_OK:
        _core.catenary_check_state(*(float(a[k][0]) for k in ("fx", "fz", "l0", "weight", "ea")))
    st = CableState(
        endpoint=out["endpoint"].reshape(*shape, 2),
        flexibility=out["flexibility"].reshape(*shape, 2, 2),
        dendpoint_dl0=out["dendpoint_dl0"].reshape(*shape, 2),
        tension_platform=out["tension_platform"].reshape(shape),
        tension_exit=out["tension_exit"].reshape(shape),
        strained_length=out["strained_length"].reshape(shape),
        status=out["status"].reshape(shape),
    )
    report_failures(st.status, "catenary.state")
    return st


def endpoint(
    fx: ArrayLike, fz: ArrayLike, l0: ArrayLike, weight: ArrayLike, ea: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """End point ``(x_B, z_B)`` [m] of B relative to A for the end force ``(fx, fz)`` [N].

    Parameters
    ----------
    fx, fz, l0, weight, ea : array_like
        As in :func:`state`.

    Returns
    -------
    x, z : numpy.ndarray
        Horizontal and vertical span [m], of the broadcast input shape.

    Raises
    ------
    InvalidInputError
        Scalar call with a bad argument.
    """
    e = state(fx, fz, l0, weight, ea).endpoint
    return e[..., 0], e[..., 1]


def flexibility(
    fx: ArrayLike, fz: ArrayLike, l0: ArrayLike, weight: ArrayLike, ea: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Analytic flexibility ``C = d(x_B, z_B)/d(fx, fz)`` and ``d(x_B, z_B)/d l0``.

    Parameters
    ----------
    fx, fz, l0, weight, ea : array_like
        As in :func:`state`.

    Returns
    -------
    C : numpy.ndarray, shape (..., 2, 2)
        Flexibility [m/N]; its inverse is the in-plane stiffness.
    dl0 : numpy.ndarray, shape (..., 2)
        Sensitivity of the end point to the unstrained length [-].

    Raises
    ------
    InvalidInputError
        Scalar call with a bad argument.
    """
    st = state(fx, fz, l0, weight, ea)
    return st.flexibility, st.dendpoint_dl0


class CableStiffness(NamedTuple):
    """World-frame stiffness and force of cables solved between two points.

    Attributes
    ----------
    stiffness : numpy.ndarray, shape (..., 3, 3)
        Restoring stiffness at B [N/m]: ``d(force on cable at B) = K dB``.
    force : numpy.ndarray, shape (..., 3)
        Force of the platform on the cable at B [N]; the cable pulls the platform with
        ``-force``.
    """

    stiffness: FloatArray
    force: FloatArray


def stiffness(
    exit_point: ArrayLike,
    attachment: ArrayLike,
    l0: ArrayLike,
    weight: ArrayLike,
    ea: ArrayLike,
    *,
    parallel: bool = True,
) -> CableStiffness:
    """Solve cables between exit points and attachments; return their 3×3 stiffness and force.

    The in-plane stiffness is the inverse of the analytic flexibility; out of the cable plane
    the restoring stiffness is ``fx / x_B`` (isotropic for a vertical cable).

    Parameters
    ----------
    exit_point : array_like, shape (..., 3)
        Exit points A, world frame, z up [m].
    attachment : array_like, shape (..., 3)
        Attachment points B, world frame [m].
    l0, weight, ea : array_like
        Unstrained length [m], weight per unstrained length [N/m], axial rigidity [N].
    parallel : bool, optional
        Use all cores for batches.

    Returns
    -------
    CableStiffness
        ``(stiffness, force)`` of shapes ``(..., 3, 3)`` and ``(..., 3)``.

    Raises
    ------
    InvalidInputError, ConvergenceError, SlackCableError
        Scalar call (one cable) that fails. Batches return NaN for failed items and warn.
    """
    shape, a = _broadcast(
        {"l0": l0, "weight": weight, "ea": ea},
        {"exit_point": exit_point, "attachment": attachment},
    )
    out = _core.catenary_spatial_batch(
        a["exit_point"], a["attachment"], a["l0"], a["weight"], a["ea"], parallel=parallel
    )
    status = out["status"].reshape(shape)
    if shape == () and status != STATUS_OK:
        _core.catenary_check_spatial(
            a["exit_point"],
            a["attachment"],
            float(a["l0"][0]),
            float(a["weight"][0]),
            float(a["ea"][0]),
        )
    report_failures(status, "catenary.stiffness")
    return CableStiffness(
        stiffness=out["stiffness"].reshape(*shape, 3, 3), force=out["force"].reshape(*shape, 3)
    )


def profile(
    fx: ArrayLike,
    fz: ArrayLike,
    l0: ArrayLike,
    weight: ArrayLike,
    ea: ArrayLike,
    *,
    n: int = 51,
    max_points: int = MAX_PROFILE_POINTS,
) -> FloatArray:
    """Points along cables with end forces ``(fx, fz)``, in the cable plane (for plots).

    Parameters
    ----------
    fx, fz, l0, weight, ea : array_like
        As in :func:`state`.
    n : int, optional
        Number of points, evenly spaced in unstrained arc length from A (first) to B (last).
    max_points : int, optional
        Most points in all (cables × ``n``), checked before anything is allocated (default
        :data:`MAX_PROFILE_POINTS`).

    Returns
    -------
    numpy.ndarray, shape (..., n, 2)
        ``(x, z)`` of each point relative to A [m].

    Raises
    ------
    InvalidInputError
        Scalar call with a bad argument, ``n < 2``, or more than ``max_points`` points.
    """
    max_points = check_int("max_points", max_points)
    n = check_int("n", n, minimum=2)
    if n > max_points:
        raise InvalidInputError.of("n", f"{n} points exceed max_points = {max_points}", float(n))
    shape, a = _broadcast({"fx": fx, "fz": fz, "l0": l0, "weight": weight, "ea": ea})
    cables = int(np.prod(shape, dtype=np.int64))
    if cables * n > max_points:
        raise InvalidInputError.of(
            "n", f"{cables} cables x {n} points exceed max_points = {max_points}", float(n)
        )
    pts, status = _core.catenary_profile_batch(
        a["fx"], a["fz"], a["l0"], a["weight"], a["ea"], int(n)
    )
    status = status.reshape(shape)
    if shape == () and status != STATUS_OK:
        _core.catenary_check_state(*(float(a[k][0]) for k in ("fx", "fz", "l0", "weight", "ea")))
    report_failures(status, "catenary.profile")
    return pts.reshape(*shape, int(n), 2)


def profile_between(
    exit_point: ArrayLike,
    attachment: ArrayLike,
    l0: ArrayLike,
    weight: ArrayLike,
    ea: ArrayLike,
    *,
    n: int = 51,
) -> FloatArray:
    """World-frame points along cables solved between exit points and attachments.

    Parameters
    ----------
    exit_point, attachment : array_like, shape (..., 3)
        A and B, world frame [m].
    l0, weight, ea : array_like
        Unstrained length [m], weight per unstrained length [N/m], axial rigidity [N].
    n : int, optional
        Number of points from A (first) to B (last).

    Returns
    -------
    numpy.ndarray, shape (..., n, 3)
        World coordinates [m]; NaN rows for cables that could not be solved.
    """
    k = stiffness(exit_point, attachment, l0, weight, ea)
    a_pt = np.broadcast_to(as_float_array("exit_point", exit_point), k.force.shape)
    b_pt = np.broadcast_to(as_float_array("attachment", attachment), k.force.shape)
    d = b_pt - a_pt
    xh = np.hypot(d[..., 0], d[..., 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(
            (xh > 0)[..., None],
            np.stack([d[..., 0], d[..., 1], np.zeros_like(xh)], axis=-1) / xh[..., None],
            np.array([1.0, 0.0, 0.0]),
        )
    fx = np.einsum("...i,...i->...", k.force, u)
    fz = k.force[..., 2]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", InvalidInputWarning)
        pts = profile(
            np.where(np.isnan(fx), 0.0, fx), np.where(np.isnan(fz), -1.0, fz), l0, weight, ea, n=n
        )
    world = a_pt[..., None, :] + pts[..., 0:1] * u[..., None, :]
    world[..., 2] += pts[..., 1]
    world[np.isnan(fx)] = np.nan
    return world
