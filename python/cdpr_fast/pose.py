"""Platform poses: a position and a rotation vector (physics.md §1).

A pose ``X = (p, φ)`` places the platform frame in the world frame: ``p`` [m] is the position of
the platform reference point and ``φ`` [rad] a rotation vector (axis times angle), so that
``R = exp([φ]×)`` and a platform point ``b`` sits at ``B = p + R b``.

Small pose increments ``δX = (δp, δθ)`` use a rotation vector ``δθ`` about the **world** axes:
``R_new = exp([δθ]×) R``. The pose error of ``X`` against a nominal ``X_d`` is the position
difference and the rotation vector of ``R R_dᵀ``, which makes :meth:`Pose.error` the inverse of
:meth:`Pose.compose_increment`.

The exponential map (Rodrigues) and the log map are implemented here in numpy, accurate to
rounding for all angles: no cancellation near 0 (``sin θ/θ`` and ``(1 − cos θ)/θ²`` are formed
without differences) and none near π (the log map goes through the quaternion with Shepperd's
pivoting). SciPy is used only by the :class:`scipy.spatial.transform.Rotation` converters.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InvalidInputError

if TYPE_CHECKING:
    from scipy.spatial.transform import Rotation

__all__ = ["Pose", "rotation_matrix", "rotation_vector", "skew"]

FloatArray = NDArray[np.float64]

ORTHONORMAL_TOL = 1e-9
"""Tolerance on ``max|RᵀR − I|`` and ``|det R − 1|`` accepted by :meth:`Pose.from_matrix`."""


_input_error = InvalidInputError.of


def _real_array(name: str, value: object, shape: tuple[int, ...]) -> FloatArray:
    """Return ``value`` as a new read-only, finite float64 array of ``shape``.

    Booleans, strings, complex numbers and objects are rejected; ``-0.0`` becomes ``0.0`` so
    that equal poses hash equally.
    """
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError) as exc:  # ragged nested sequences
        raise _input_error(name, f"expected real numbers of shape {shape}, got {value!r}") from exc
    if arr.dtype.kind not in "iuf":
        raise _input_error(name, f"expected real numbers of shape {shape}, got {value!r}")
    if arr.shape != shape:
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
    v : array_like, shape (3,)
        Vector.

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        Skew-symmetric matrix.
    """
    x, y, z = np.asarray(v, dtype=np.float64)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def _exp(phi: FloatArray) -> FloatArray:
    x, y, z = (float(c) for c in phi)
    theta = math.hypot(x, y, z)
    if theta == 0.0:
        return np.eye(3)
    if theta < 1e-4:  # Taylor series (next terms ~θ⁶/5040 < 1e-27); also safe for subnormal θ
        t2 = theta * theta
        a = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0)
        b = 0.5 - t2 / 24.0 * (1.0 - t2 / 30.0)
    else:
        a = math.sin(theta) / theta  # no cancellation: sin θ/θ is accurate for every θ > 0
        half = 0.5 * theta
        sinc_half = math.sin(half) / half
        b = 0.5 * sinc_half * sinc_half  # (1 − cos θ)/θ² = ½ (sin(θ/2)/(θ/2))²
    k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + a * k + b * (k @ k)


def _log(r: FloatArray) -> FloatArray:
    # Quaternion (w, x, y, z) by Shepperd's method: pivot on the largest of (trace, diagonal) so
    # that the square root never sees cancellation, then angle = 2 atan2(|v|, w) with w >= 0.
    r00, r01, r02 = float(r[0, 0]), float(r[0, 1]), float(r[0, 2])
    r10, r11, r12 = float(r[1, 0]), float(r[1, 1]), float(r[1, 2])
    r20, r21, r22 = float(r[2, 0]), float(r[2, 1]), float(r[2, 2])
    trace = r00 + r11 + r22
    pivot = max(trace, r00, r11, r22)
    if pivot == trace:
        w = 0.5 * math.sqrt(max(1.0 + trace, 0.0))
        s = 0.25 / w
        qx, qy, qz = (r21 - r12) * s, (r02 - r20) * s, (r10 - r01) * s
    elif pivot == r00:
        qx = 0.5 * math.sqrt(max(1.0 + r00 - r11 - r22, 0.0))
        s = 0.25 / qx
        w, qy, qz = (r21 - r12) * s, (r01 + r10) * s, (r02 + r20) * s
    elif pivot == r11:
        qy = 0.5 * math.sqrt(max(1.0 - r00 + r11 - r22, 0.0))
        s = 0.25 / qy
        w, qx, qz = (r02 - r20) * s, (r01 + r10) * s, (r12 + r21) * s
    else:
        qz = 0.5 * math.sqrt(max(1.0 - r00 - r11 + r22, 0.0))
        s = 0.25 / qz
        w, qx, qy = (r10 - r01) * s, (r02 + r20) * s, (r12 + r21) * s
    if w < 0.0:
        w, qx, qy, qz = -w, -qx, -qy, -qz
    n = math.hypot(qx, qy, qz)
    if n == 0.0:
        return np.zeros(3)
    if n < 1e-6 * w:  # series of 2 atan(n/w)/n (next term ~(n/w)⁴/5 < 1e-24)
        ratio2 = (n / w) ** 2
        scale = 2.0 / w * (1.0 - ratio2 / 3.0)
    else:
        scale = 2.0 * math.atan2(n, w) / n
    return np.array([qx * scale + 0.0, qy * scale + 0.0, qz * scale + 0.0])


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
    return _exp(_real_array("rotation", rotation, (3,)))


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
        If ``matrix`` is not a finite real 3×3 array.
    """
    return _log(_real_array("matrix", matrix, (3, 3)))


def _check_rotation_matrix(name: str, value: ArrayLike) -> FloatArray:
    r = _real_array(name, value, (3, 3))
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

    Notes
    -----
    Both arrays are stored as read-only float64 copies. Poses compare equal when both arrays are
    equal element by element, and are hashable.
    """

    position: FloatArray = field(default_factory=_zeros3)
    rotation: FloatArray = field(default_factory=_zeros3)

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", _real_array("position", self.position, (3,)))
        object.__setattr__(self, "rotation", _real_array("rotation", self.rotation, (3,)))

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
        p = _zeros3() if position is None else _real_array("position", position, (3,))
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
        x = _real_array("pose", values, (6,))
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
        p = _zeros3() if position is None else _real_array("position", position, (3,))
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
        b = np.asarray(points)
        if b.ndim not in (1, 2) or b.shape[-1] != 3:
            raise _input_error("points", f"expected shape (3,) or (n, 3), got {b.shape}")
        b = _real_array("points", b, b.shape)
        return self.position + b @ self.matrix.T

    # -- increments and errors --------------------------------------------------------------

    def error(self, nominal: Pose) -> tuple[FloatArray, FloatArray]:
        """Pose error of this pose against a nominal one (physics.md §1).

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
        step = _real_array("dp", dp, (3,))
        rot = _real_array("dtheta", dtheta, (3,))
        return Pose(position=self.position + step, rotation=_log(_exp(rot) @ self.matrix))

    def __reduce__(self) -> tuple[Any, ...]:
        # Pickle only the fields, not the cached matrix.
        return (Pose, (self.position, self.rotation))
