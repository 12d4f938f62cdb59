"""Platform poses: a position and a rotation vector (docs/conventions.md).

A pose ``X = (p, φ)`` places the platform frame in the world frame: ``p`` [m] is the position of
the platform reference point and ``φ`` [rad] a rotation vector (axis times angle), so that
``R = exp([φ]×)`` and a platform point ``b`` sits at ``B = p + R b``.

Small pose increments ``δX = (δp, δθ)`` use a rotation vector ``δθ`` about the **world** axes:
``R_new = exp([δθ]×) R``. The pose error of ``X`` against a nominal ``X_d`` is the position
difference and the rotation vector of ``R R_dᵀ``, which makes :meth:`Pose.error` the inverse of
:meth:`Pose.compose_increment` (``docs/conventions.md#poses-and-the-rotation-vector``).

The exponential map (Rodrigues) and the log map are SciPy's
(:class:`scipy.spatial.transform.Rotation`: ``from_rotvec``/``as_matrix`` and
``from_matrix``/``as_rotvec``), which go through the unit quaternion and are accurate to rounding
for all angles: no cancellation near 0 (series of ``sin(θ/2)/θ`` and of ``atan``) and none near π
(the matrix-to-quaternion step pivots on the largest of the trace and the diagonal).
:func:`skew` is the one cross-product matrix of the package.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InvalidInputError

if TYPE_CHECKING:
    from scipy.spatial.transform import Rotation

__all__ = ["Pose", "real_array", "rotation_matrix", "rotation_vector", "skew"]

FloatArray = NDArray[np.float64]

ORTHONORMAL_TOL = 1e-9
"""Tolerance on ``max|RᵀR − I|`` and ``|det R − 1|`` accepted by :meth:`Pose.from_matrix`."""


_input_error = InvalidInputError.of


def _bool_entry(value: object, depth: int = 0) -> object | None:
    """A boolean found in ``value`` (a scalar or nested lists and tuples), else None.

    ``numpy.asarray([True, 0, 1])`` is an *integer* array: a boolean mixed with numbers is only
    seen in the Python sequence it came from. (A boolean numpy array has dtype kind ``"b"``.)
    """
    if isinstance(value, (bool, np.bool_)):
        return value
    if isinstance(value, np.ndarray):
        return value.reshape(-1)[0] if value.dtype.kind == "b" and value.size else None
    if isinstance(value, (list, tuple)) and depth < 3:
        for item in value:
            found = _bool_entry(item, depth + 1)
            if found is not None:
                return found
    return None


def real_array(name: str, value: object, shape: tuple[int, ...] | None) -> FloatArray:
    """Return ``value`` as a new read-only, finite float64 array of ``shape`` (None: any).

    Booleans (also mixed with numbers in a list), strings, complex numbers and objects are
    rejected; ``-0.0`` becomes ``0.0`` so that equal poses hash equally.
    """
    expected = "real numbers" if shape is None else f"real numbers of shape {shape}"
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError) as exc:  # ragged nested sequences
        raise _input_error(name, f"expected {expected}, got {value!r}") from exc
    if arr.dtype.kind not in "iuf":
        raise _input_error(name, f"expected {expected}, got {value!r}")
    flag = _bool_entry(value)
    if flag is not None:
        raise _input_error(
            name, f"expected {expected}, got the boolean {flag!r} in {value!r} (not a number)"
        )
    if shape is not None and arr.shape != shape:
        raise _input_error(name, f"expected shape {shape}, got {arr.shape}")
    out = np.array(arr, dtype=np.float64) + 0.0
    bad = ~np.isfinite(out)
    if bad.any():
        first = float(out.reshape(-1)[np.flatnonzero(bad.reshape(-1))[0]])
        raise _input_error(name, f"expected finite numbers, got {out.tolist()}", first)
    out.setflags(write=False)
    return out


def skew(v: ArrayLike) -> FloatArray:
    """Cross-product matrix ``[v]×`` with ``[v]× x = v × x``.

    Parameters
    ----------
    v : array_like, shape (3,) or (..., 3)
        Vector, or a stack of vectors.

    Returns
    -------
    numpy.ndarray, shape (3, 3) or (..., 3, 3)
        Skew-symmetric matrix of each vector (NaN entries stay NaN).

    Raises
    ------
    InvalidInputError
        If ``v`` is not real numbers (booleans, strings, complex) or its last axis is not 3.
    """
    try:
        raw = np.asarray(v)
    except (TypeError, ValueError) as exc:  # ragged nested sequences
        raise _input_error("v", f"expected real numbers, got {v!r}") from exc
    if raw.dtype.kind not in "iuf" or _bool_entry(v) is not None:
        raise _input_error("v", f"expected real numbers, got {v!r}")
    a = np.asarray(raw, dtype=np.float64)
    if a.shape[-1:] != (3,):
        raise _input_error("v", f"expected shape (3,) or (..., 3), got {a.shape}")
    x, y, z = a[..., 0], a[..., 1], a[..., 2]
    out = np.zeros((*a.shape, 3))
    out[..., 0, 1], out[..., 0, 2] = -z, y
    out[..., 1, 0], out[..., 1, 2] = z, -x
    out[..., 2, 0], out[..., 2, 1] = -y, x
    return out


def _exp(phi: FloatArray) -> FloatArray:
    """Rotation matrix of a checked rotation vector (a new, writable array)."""
    from scipy.spatial.transform import Rotation as _Rotation

    return np.asarray(_Rotation.from_rotvec(np.array(phi)).as_matrix(), dtype=np.float64)


def _log(r: FloatArray) -> FloatArray:
    """Principal rotation vector (angle in [0, π]) of a checked 3×3 array, ``-0.0`` -> ``0.0``."""
    from scipy.spatial.transform import Rotation as _Rotation

    try:
        rotation = _Rotation.from_matrix(np.array(r))
    except ValueError as exc:  # SciPy refuses a non-positive determinant
        det = float(np.linalg.det(r))
        raise _input_error(
            "matrix", f"not a proper rotation: det = {det:.12g} (expected +1)", det
        ) from exc
    return np.asarray(rotation.as_rotvec(), dtype=np.float64) + 0.0


def rotation_matrix(rotation: ArrayLike) -> FloatArray:
    """Rotation matrix of a rotation vector (Rodrigues' formula, the exponential map).

    Parameters
    ----------
    rotation : array_like, shape (3,)
        Rotation vector φ = angle × unit axis [rad]; any length.

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        ``R = I + (sin θ/θ) [φ]× + ((1 − cos θ)/θ²) [φ]×²``, θ = |φ|, accurate to rounding for
        all θ including θ → 0.

    Raises
    ------
    InvalidInputError
        If ``rotation`` is not 3 finite real numbers.
    """
    return _exp(real_array("rotation", rotation, (3,)))


def rotation_vector(matrix: ArrayLike) -> FloatArray:
    """Rotation vector of a rotation matrix (the log map), angle in [0, π].

    Parameters
    ----------
    matrix : array_like, shape (3, 3)
        Rotation matrix. Orthonormality is not checked here (see :meth:`Pose.from_matrix`); a
        slightly non-orthonormal matrix gives the rotation vector of its nearest quaternion.

    Returns
    -------
    numpy.ndarray, shape (3,)
        Rotation vector φ [rad] with ``|φ| <= π``; accurate near 0 and near π (at exactly π the
        sign of the axis is arbitrary).

    Raises
    ------
    InvalidInputError
        If ``matrix`` is not a finite real 3×3 array, or its determinant is not positive.
    """
    return _log(real_array("matrix", matrix, (3, 3)))


def _check_rotation_matrix(name: str, value: ArrayLike) -> FloatArray:
    r = real_array(name, value, (3, 3))
    ortho = float(np.max(np.abs(r.T @ r - np.eye(3))))
    if ortho > ORTHONORMAL_TOL:
        raise _input_error(
            name, f"not orthonormal: max|RᵀR − I| = {ortho:.3g} > {ORTHONORMAL_TOL:g}", ortho
        )
    det = float(np.linalg.det(r))
    if abs(det - 1.0) > ORTHONORMAL_TOL:
        raise _input_error(name, f"not a proper rotation: det = {det:.12g} (expected +1)", det)
    return r


def _zeros3() -> FloatArray:
    z = np.zeros(3)
    z.setflags(write=False)
    return z


@dataclass(frozen=True, eq=False)
class Pose:
    """Pose of the platform frame in the world frame.

    Parameters
    ----------
    position : array_like, shape (3,), optional
        Position ``p`` of the platform reference point, world frame [m]. Default zeros.
    rotation : array_like, shape (3,), optional
        Rotation vector φ (axis × angle) of the platform frame, world frame [rad]. Default zeros.
        Stored as given (not wrapped to ``|φ| <= π``).

    Raises
    ------
    InvalidInputError
        If a field is not 3 finite real numbers (the message and ``field`` attribute name it).
        Booleans are not numbers, also inside a list (``[True, 0, 1]``).

    Notes
    -----
    Both arrays are stored as read-only float64 copies. Poses compare equal when both arrays are
    equal element by element, and are hashable.
    """

    position: FloatArray = field(default_factory=_zeros3)
    rotation: FloatArray = field(default_factory=_zeros3)

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", real_array("position", self.position, (3,)))
        object.__setattr__(self, "rotation", real_array("rotation", self.rotation, (3,)))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Pose):
            return NotImplemented
        return bool(
            np.array_equal(self.position, other.position)
            and np.array_equal(self.rotation, other.rotation)
        )

    def __hash__(self) -> int:
        return hash((self.position.tobytes(), self.rotation.tobytes()))

    # -- constructors -----------------------------------------------------------------------

    @classmethod
    def from_matrix(cls, matrix: ArrayLike, position: ArrayLike | None = None) -> Pose:
        """Pose from a rotation matrix and a position.

        Parameters
        ----------
        matrix : array_like, shape (3, 3)
            Rotation matrix of the platform frame; must be orthonormal with determinant +1 to
            within :data:`ORTHONORMAL_TOL` (1e-9).
        position : array_like, shape (3,), optional
            Position [m]. Default zeros.

        Returns
        -------
        Pose
            The pose, with the rotation vector of ``matrix`` (angle in [0, π]).

        Raises
        ------
        InvalidInputError
            If ``matrix`` is not a finite 3×3 proper rotation, or ``position`` is invalid.
        """
        r = _check_rotation_matrix("matrix", matrix)
        p = _zeros3() if position is None else real_array("position", position, (3,))
        return cls(position=p, rotation=_log(r))

    @classmethod
    def from_array(cls, values: ArrayLike) -> Pose:
        """Pose from ``[x, y, z, rx, ry, rz]`` (position [m], rotation vector [rad]).

        Parameters
        ----------
        values : array_like, shape (6,)
            Position followed by rotation vector.

        Returns
        -------
        Pose

        Raises
        ------
        InvalidInputError
            If ``values`` is not 6 finite real numbers.
        """
        x = real_array("pose", values, (6,))
        return cls(position=x[:3], rotation=x[3:])

    @classmethod
    def from_rotation(cls, rotation: Rotation, position: ArrayLike | None = None) -> Pose:
        """Pose from a single :class:`scipy.spatial.transform.Rotation` and a position.

        Parameters
        ----------
        rotation : scipy.spatial.transform.Rotation
            A single rotation (not a stack).
        position : array_like, shape (3,), optional
            Position [m]. Default zeros.

        Returns
        -------
        Pose

        Raises
        ------
        InvalidInputError
            If ``rotation`` is not a single SciPy ``Rotation`` or ``position`` is invalid.
        """
        from scipy.spatial.transform import Rotation as _Rotation

        if not isinstance(rotation, _Rotation):
            raise _input_error(
                "rotation", f"expected a scipy Rotation, got {type(rotation).__name__}"
            )
        if not rotation.single:
            raise _input_error("rotation", f"expected a single rotation, got {len(rotation)}")
        p = _zeros3() if position is None else real_array("position", position, (3,))
        return cls(position=p, rotation=rotation.as_rotvec())

    # -- conversions ------------------------------------------------------------------------

    @cached_property
    def matrix(self) -> FloatArray:
        """Rotation matrix ``R`` (3, 3) of the platform frame (read-only)."""
        r = _exp(self.rotation)
        r.setflags(write=False)
        return r

    @property
    def homogeneous(self) -> FloatArray:
        """Homogeneous transform (4, 4): ``[[R, p], [0, 1]]`` (a new array)."""
        t = np.eye(4)
        t[:3, :3] = self.matrix
        t[:3, 3] = self.position
        return t

    def to_rotation(self) -> Rotation:
        """Return the rotation as a :class:`scipy.spatial.transform.Rotation`.

        Returns
        -------
        scipy.spatial.transform.Rotation
        """
        from scipy.spatial.transform import Rotation as _Rotation

        return _Rotation.from_rotvec(np.array(self.rotation))  # SciPy rejects read-only input

    def as_array(self) -> FloatArray:
        """Return ``[x, y, z, rx, ry, rz]`` as a new (6,) float64 array."""
        return np.concatenate([self.position, self.rotation])

    def transform(self, points: ArrayLike) -> FloatArray:
        """World coordinates ``p + R b`` of platform-frame points.

        Parameters
        ----------
        points : array_like, shape (3,) or (n, 3)
            Points ``b`` in the platform frame [m].

        Returns
        -------
        numpy.ndarray, shape like ``points``
            Points in the world frame [m].

        Raises
        ------
        InvalidInputError
            If ``points`` is not finite real numbers with a last axis of length 3.
        """
        b = real_array("points", points, None)
        if b.ndim not in (1, 2) or b.shape[-1] != 3:
            raise _input_error("points", f"expected shape (3,) or (n, 3), got {b.shape}")
        return self.position + b @ self.matrix.T

    # -- increments and errors --------------------------------------------------------------

    def error(self, nominal: Pose) -> tuple[FloatArray, FloatArray]:
        """Pose error of this pose against a nominal one (docs/conventions.md#pose-error).

        Parameters
        ----------
        nominal : Pose
            Nominal (desired) pose ``X_d``.

        Returns
        -------
        dp : numpy.ndarray, shape (3,)
            Position difference ``p − p_d`` [m].
        dtheta : numpy.ndarray, shape (3,)
            Rotation vector of ``R R_dᵀ`` [rad], world axes, ``|dtheta| <= π``.

        Raises
        ------
        InvalidInputError
            If ``nominal`` is not a :class:`Pose`.

        Notes
        -----
        ``self.compose_increment(dp, dtheta)`` undoes it:
        ``nominal.compose_increment(*self.error(nominal))`` equals ``self`` up to rounding (and
        to the wrapping of the rotation vector to ``|φ| <= π``).
        """
        if not isinstance(nominal, Pose):
            raise _input_error("nominal", f"expected a Pose, got {type(nominal).__name__}")
        dp = self.position - nominal.position
        return dp + 0.0, _log(self.matrix @ nominal.matrix.T)

    def compose_increment(self, dp: ArrayLike, dtheta: ArrayLike) -> Pose:
        """Apply a pose increment with the rotation increment about the world axes.

        Parameters
        ----------
        dp : array_like, shape (3,)
            Position increment [m].
        dtheta : array_like, shape (3,)
            Rotation-vector increment [rad], world axes (need not be small).

        Returns
        -------
        Pose
            ``(p + dp, log(exp([dtheta]×) R))``; the new rotation vector has ``|φ| <= π``.

        Raises
        ------
        InvalidInputError
            If ``dp`` or ``dtheta`` is not 3 finite real numbers.
        """
        step = real_array("dp", dp, (3,))
        rot = real_array("dtheta", dtheta, (3,))
        return Pose(position=self.position + step, rotation=_log(_exp(rot) @ self.matrix))

    def __reduce__(self) -> tuple[Any, ...]:
        # Pickle only the fields, not the cached matrix.
        return (Pose, (self.position, self.rotation))
