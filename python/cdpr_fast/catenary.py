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

A scalar call whose arguments are plain numbers (``float``, ``int``, ``numpy.float64``; points as
lists, tuples or float64 arrays of three of them) takes a fast path: no array conversion, one
call of the core, the result built directly. It gives the same numbers, bit for bit, and the same
errors as the general path, which takes every other argument (``tests/test_catenary_scalar.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, NamedTuple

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
    collect_warnings,
)
from .errors import warn as _warn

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

_F64 = np.dtype(np.float64)
_INT64_MIN, _INT64_END = -(2**63), 2**63
"""The Python ints numpy converts to int64 (and so to float64 exactly as ``float`` does)."""

# Scalar entry points of the binding the fast paths use when it has them (the same numbers as
# one item of the batch functions, raising the error the ``catenary_check_*`` functions raise):
# ``catenary_state(fx, fz, l0, weight, ea)`` -> the 11 floats endpoint (2), flexibility (4, row
# major), dendpoint_dl0 (2), tension_platform, tension_exit, strained_length;
# ``catenary_spatial(exit_point, attachment, l0, weight, ea)`` -> the 12 floats stiffness (9, row
# major) and force (3). Without them the fast paths call the batch functions on one item.
_core_state: Any = getattr(_core, "catenary_state", None)
_core_spatial: Any = getattr(_core, "catenary_spatial", None)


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
    if type(value) is float:
        return np.array(value)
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


def _plain_float(value: Any) -> float | None:
    """``value`` as a float if it is a plain number the general path converts alike, else None.

    ``float`` and ``numpy.float64`` as they are, ``int`` within int64 (numpy's conversion, like
    ``float``, rounds to nearest); anything else (booleans, numpy ints, 0-d arrays, strings, ...)
    is left to :func:`as_float_array` and its errors.
    """
    t = type(value)
    if t is float or t is np.float64 or (t is int and _INT64_MIN <= value < _INT64_END):
        return float(value)
    return None


def _plain_floats(*values: Any) -> list[float] | None:
    """All ``values`` as floats if each is a plain number (see :func:`_plain_float`), else None."""
    out = []
    for v in values:
        f = _plain_float(v)
        if f is None:
            return None
        out.append(f)
    return out


def _plain5(a: Any, b: Any, c: Any, d: Any, e: Any) -> list[float] | None:
    """The five numbers of a scalar cable call as floats if all are plain, else None."""
    if type(a) is float and type(b) is float and type(c) is float and type(d) is float:
        if type(e) is float:
            return [a, b, c, d, e]
    return _plain_floats(a, b, c, d, e)


def _plain_point(value: Any) -> list[float] | None:
    """A point of three plain numbers (list, tuple or float64 array of shape (3,)), or None."""
    t = type(value)
    if t is list or t is tuple:
        if len(value) != 3:
            return None
        x, y, z = value
        if type(x) is float and type(y) is float and type(z) is float:
            return value if t is list else [x, y, z]  # read, never kept or changed
        return _plain_floats(x, y, z)
    if t is np.ndarray and value.dtype is _F64 and value.shape == (3,):
        point: list[float] = value.tolist()
        return point
    return None


_new = object.__new__
"""How the scalar fast paths create their frozen result dataclasses, then setting the fields in
the instance's ``__dict__``: the generated ``__init__`` sets each through ``object.__setattr__``,
half a microsecond for seven (the classes have no ``__post_init__`` and no defaults)."""
_array = np.array
_INT32 = np.dtype(np.int32)


def check_tolerance(name: str, value: float) -> float:
    """A relative tolerance: a real number in ``[1e-16, 0.1]``, or an error naming ``name``."""
    if type(value) is float and 1e-16 <= value <= 0.1:
        return value
    v = as_float_array(name, value)
    if v.ndim != 0 or not (1e-16 <= float(v) <= 0.1):
        raise InvalidInputError.of(name, f"expected a number in [1e-16, 0.1], got {value!r}")
    return float(v)


def report_failures(
    status: IntArray, what: str, *, poses: ArrayLike | None = None, stacklevel: int = 3
) -> None:
    """Emit one warning summarising the failed items of a batch (nothing if all succeeded).

    Parameters
    ----------
    status : numpy.ndarray of int
        Status codes (see :data:`cdpr_fast.errors.STATUS_MESSAGES`).
    what : str
        Name of the batch operation, for the message.
    poses : array_like, shape (n, 3) or (n, 6), optional
        The items' poses when the items are poses (``status`` of shape (n,)): the warning then
        names the first failed one by its position ``(x, y, z) [m]`` as well as its index.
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
    where = f"first failed flat index: {first}"
    if poses is not None:
        rows = np.asarray(poses, dtype=np.float64).reshape(status.size, -1)
        xyz = ", ".join(f"{v:.6g}" for v in rows[first, :3])
        where = f"first failed pose at (x, y, z) = ({xyz}) m, flat index {first}"
    category = InvalidInputWarning if (status == STATUS_INVALID_INPUT).any() else ConvergenceWarning
    _warn(
        f"{what}: {int(failed.sum())} of {status.size} items failed ({summary}); "
        f"their outputs are NaN ({where})",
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


def _solve_result(
    fx: float, fz: float, tb: float, ta: float, iterations: int, residual: float
) -> SolveResult:
    """The :class:`SolveResult` of a scalar solve (0-d arrays) from the core's numbers."""
    r = _new(SolveResult)
    d = r.__dict__
    d["fx"] = _array(fx)
    d["fz"] = _array(fz)
    d["tension_platform"] = _array(tb)
    d["tension_exit"] = _array(ta)
    d["residual"] = _array(residual)
    d["iterations"] = _array(iterations, _INT32)
    d["status"] = _array(STATUS_OK, _INT32)
    return r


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
    # The checks in the order of the general path, which plain valid values skip.
    if type(max_iter) is not int or not 1 <= max_iter <= MAX_ITERATIONS:
        max_iter = check_int("max_iter", max_iter, maximum=MAX_ITERATIONS)
    if threads is not None:
        threads = check_threads(threads)
    if type(rtol_position) is not float or not 1e-16 <= rtol_position <= 0.1:
        rtol_position = check_tolerance("rtol_position", rtol_position)
    if type(rtol_force) is not float or not 1e-16 <= rtol_force <= 0.1:
        rtol_force = check_tolerance("rtol_force", rtol_force)
    if threads is None:
        if (
            type(x) is float
            and type(z) is float
            and type(l0) is float
            and type(weight) is float
            and type(ea) is float
        ):
            one = _core.catenary_solve(x, z, l0, weight, ea, max_iter, rtol_position, rtol_force)
            return _solve_result(*one)
        args = _plain_floats(x, z, l0, weight, ea)
        if args is None and _is_scalar(x, z, l0, weight, ea):
            names = ("x", "z", "l0", "weight", "ea")
            values = (x, z, l0, weight, ea)
            args = [float(as_float_array(k, v)) for k, v in zip(names, values, strict=True)]
        if args is not None:
            one = _core.catenary_solve(
                args[0], args[1], args[2], args[3], args[4], max_iter, rtol_position, rtol_force
            )
            return _solve_result(*one)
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
    args = _plain5(fx, fz, l0, weight, ea)
    if args is not None:
        if _core_state is not None:
            v = _array(_core_state(*args))
            return _cable_state(
                v[0:2], v[2:6].reshape(2, 2), v[6:8], v[8, ...], v[9, ...], v[10, ...]
            )
        one = _state_batch_one(args)
        if one is not None:
            return _cable_state(*one)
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


def _cable_state(
    e: FloatArray, c: FloatArray, dl0: FloatArray, tb: FloatArray, ta: FloatArray, s: FloatArray
) -> CableState:
    """The :class:`CableState` of a scalar :func:`state` from its arrays."""
    st = _new(CableState)
    d = st.__dict__
    d["endpoint"] = e
    d["flexibility"] = c
    d["dendpoint_dl0"] = dl0
    d["tension_platform"] = tb
    d["tension_exit"] = ta
    d["strained_length"] = s
    d["status"] = _array(STATUS_OK, _INT32)
    return st


def _state_batch_one(args: list[float]) -> tuple[FloatArray, ...] | None:
    """A scalar :func:`state` through the batch function (without ``_core.catenary_state``).

    Its six arrays; raises the scalar call's error on bad values (None if the batch failed
    where the check did not, for the general path to report).
    """
    v = _array(args)  # one array, five columns of one item
    out = _core.catenary_state_batch(v[0:1], v[1:2], v[2:3], v[3:4], v[4:5], parallel=False)
    if out["status"][0] != STATUS_OK:
        _core.catenary_check_state(*args)
        return None
    return (
        out["endpoint"],
        out["flexibility"].reshape(2, 2),
        out["dendpoint_dl0"],
        out["tension_platform"].reshape(()),
        out["tension_exit"].reshape(()),
        out["strained_length"].reshape(()),
    )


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
    args = _plain5(fx, fz, l0, weight, ea)
    if args is not None:
        if _core_state is not None:
            v = _core_state(*args)
            return _array(v[0]), _array(v[1])
        one = _state_batch_one(args)
        if one is not None:
            return one[0][..., 0], one[0][..., 1]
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
    args = _plain5(fx, fz, l0, weight, ea)
    if args is not None:
        if _core_state is not None:
            v = _array(_core_state(*args)[2:8])
            return v[0:4].reshape(2, 2), v[4:6]
        one = _state_batch_one(args)
        if one is not None:
            return one[1], one[2]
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
    one = _spatial_one(exit_point, attachment, l0, weight, ea)
    if one is not None:
        return CableStiffness(one[0], one[1])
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


def _spatial_one(
    exit_point: ArrayLike, attachment: ArrayLike, l0: ArrayLike, weight: ArrayLike, ea: ArrayLike
) -> tuple[FloatArray, FloatArray] | None:
    """The fast path of a scalar :func:`stiffness`: ``(stiffness, force)``, or None.

    None unless the points are three plain numbers each and the cable's are plain; raises the
    scalar call's error on bad values.
    """
    a, b = _plain_point(exit_point), _plain_point(attachment)
    if a is None or b is None:
        return None
    if type(l0) is float and type(weight) is float and type(ea) is float:
        cable = [l0, weight, ea]
    else:
        plain = _plain_floats(l0, weight, ea)
        if plain is None:
            return None
        cable = plain
    if _core_spatial is not None:
        v = _array(_core_spatial(a, b, *cable))
        return v[0:9].reshape(3, 3), v[9:12]
    v = _array(cable)
    out = _core.catenary_spatial_batch(_array(a), _array(b), v[0:1], v[1:2], v[2:3], parallel=False)
    if out["status"][0] != STATUS_OK:
        _core.catenary_check_spatial(a, b, *cable)
        return None  # the check found nothing: the general path reports what the batch did
    return out["stiffness"].reshape(3, 3), out["force"]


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
    with collect_warnings() as caught:  # failed cables are NaN below, reported by the solve
        pts = profile(
            np.where(np.isnan(fx), 0.0, fx), np.where(np.isnan(fz), -1.0, fz), l0, weight, ea, n=n
        )
    for w in caught:
        if not isinstance(w, InvalidInputWarning):
            _warn(str(w), type(w))
    world = a_pt[..., None, :] + pts[..., 0:1] * u[..., None, :]
    world[..., 2] += pts[..., 1]
    world[np.isnan(fx)] = np.nan
    return world
