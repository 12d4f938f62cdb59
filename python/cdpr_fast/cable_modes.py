"""Deflected shapes of the sagging cables in a natural mode, from the cable DSM's closed form.

The cable dynamic stiffness of :mod:`cdpr_fast.dynamics` (docs/dynamics.md#cable-dsm) solves the
linear theory of Irvine & Caughey (1974) / Starossek (1991) for prescribed end displacements;
this module evaluates that same solution *along* the cable (docs/dynamics.md#cable-mode-shapes).
In the chord frame ``(e_c, e_n, e_v)`` of a cable, with ``x ∈ [0, l]`` from A (clamped) to B,
``ζ = 2x/l − 1``, ``β = ω̄/2`` and the parabolic static profile ``z₀ = −(q l²/8T)(1 − ζ²)``
(measured along the upward normal ``e_n``, so ``z₀'' = q/T``):

- out of plane, ``T v'' = −ρ ω² v``: ``v = v_B sin(ω̄ x/l)/sin ω̄``;
- in plane, ``T w'' + h z₀'' = −ρ ω² w`` with the uniform dynamic tension ``h``: an antisymmetric
  part ``d sin(βζ)/β`` and a symmetric part ``b cos(βζ) − (q l²/T²) h (1 − cos βζ)/(4β²)``,
  with ``b`` and ``h`` fixed by ``w(l) = w_B`` and the elastic compatibility
  ``h L_e/EA = u_B + ∫ z₀' w' dx`` (a 2×2 system whose determinant is the DSM's ``Δ_s/ω̄³``);
- along the chord (no axial inertia, the strain is quasi-static):
  ``u(x) = (h/EA) ∫₀ˣ (1 + 3 z₀'²/2) dx − ∫₀ˣ z₀' w' dx``, which reaches ``u_B`` at B.

The force these shapes need at B, ``(h, T w'(l) + h z₀'(l), T v'(l))``, is the DSM's
``K_B(ω) δB`` (``tests/test_cable_modes.py`` checks it). Every function of ω̄ is evaluated in a
form free of removable singularities (``sin t/t``, ``(t − sin t)/t³`` by its series for small
``t``), so massless cables (``ω̄ = 0``) give the quasi-static shape.

At a cable's clamped frequency (``sin β = 0``, ``Δ_s = 0`` or ``sin ω̄ = 0``) the DSM has a pole
and the attachment does not move in a mode found there (``Modes`` gives the platform at rest):
the amplitude is not fixed by ``δB``. :func:`cable_shapes` then returns the combination of the
clamped modes of the cables sharing that frequency that exerts no net wrench on the platform
(the null space of their end wrenches, one basis vector per mode of the group), scaled so that
its largest displacement over the returned points is 1 m.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .catenary import as_float_array
from .dynamics import Modes, dsm_core
from .errors import InvalidInputError, ModelValidityWarning, check_int
from .errors import warn as _warn
from .robot import Robot
from .statics import StaticsResult

__all__ = [
    "CLAMPED_RTOL",
    "CableShapes",
    "cable_deflection",
    "cable_shapes",
]

FloatArray = NDArray[np.float64]

MAX_POINTS = 100_000
"""Most points per cable of one call."""
CLAMPED_RTOL = 1e-6
"""Relative distance in ω̄ within which a cable's clamped frequency is taken as the mode's own
(the DSM search brackets frequencies to ``rtol = 1e-10`` by default)."""
_SERIES = 1.0  # below this |t| the entire functions use their Taylor series

_invalid = InvalidInputError.of


@dataclass(frozen=True)
class CableShapes:
    """Deflected shape of every cable at one frequency (docs/dynamics.md#cable-mode-shapes).

    Attributes
    ----------
    frequency : float
        [Hz].
    arc : numpy.ndarray, shape (m, n)
        Chord coordinate ``x`` of each point, from 0 at A to the chord length ``l`` at B [m]
        (the abscissa of the theory; close to the arc length for a shallow cable).
    points : numpy.ndarray, shape (m, n, 3)
        Static positions of the points, world frame [m]: the theory's parabolic profile
        ``A + x e_c + z₀(x) e_n``, ``z₀ = −(q/2T) x (l − x)``.
    displacement : numpy.ndarray, shape (m, n, 3)
        Deflection of the points, world frame [m], ``u e_c + w e_n + v e_v``; zero at A and
        ``δB`` at B. For a mode, at the scale of its mass-normalised platform shape (or unit
        largest displacement for a pure cable mode, see :func:`cable_shapes`).
    along_chord : numpy.ndarray, shape (m, n)
        ``u``, the component along the chord ``e_c`` [m].
    in_plane : numpy.ndarray, shape (m, n)
        ``w``, the component normal to the chord in its vertical plane, along ``e_n`` (up) [m].
    out_of_plane : numpy.ndarray, shape (m, n)
        ``v``, the component along ``e_v = e_c × e_n`` [m].
    dynamic_tension : numpy.ndarray, shape (m,)
        Amplitude ``h`` of the (uniform) dynamic chord tension [N].
    end_force : numpy.ndarray, shape (m, 3)
        Force applied to each cable at B that the shape needs, world frame [N]: ``K_B(ω) δB``.
    clamped : numpy.ndarray of bool, shape (m,)
        The cables vibrating in a clamped mode whose amplitude the attachment motion does not
        fix (a pure cable mode); all False otherwise.
    """

    frequency: float
    arc: FloatArray
    points: FloatArray
    displacement: FloatArray
    along_chord: FloatArray
    in_plane: FloatArray
    out_of_plane: FloatArray
    dynamic_tension: FloatArray
    end_force: FloatArray
    clamped: NDArray[np.bool_]


# -- entire functions -----------------------------------------------------------------------


def _sinc(t: FloatArray) -> FloatArray:
    """``sin t / t`` (1 at 0)."""
    return np.sinc(np.asarray(t) / np.pi)


def _series(t: FloatArray, coef: list[float]) -> FloatArray:
    t2 = t * t
    out = np.zeros_like(t)
    for c in reversed(coef):
        out = out * t2 + c
    return out


def _fact(k: int) -> float:
    return float(np.prod(np.arange(1, k + 1, dtype=float)))


# (t − sin t)/t³ = Σ_{k≥1} (−1)^{k+1} t^{2k−2}/(2k+1)!
_H_COEF = [(-1.0) ** (k + 1) / _fact(2 * k + 1) for k in range(1, 13)]
# (sin t − t cos t)/t³ = Σ_{k≥1} (−1)^{k+1} 2k t^{2k−2}/(2k+1)!
_F_COEF = [(-1.0) ** (k + 1) * 2 * k / _fact(2 * k + 1) for k in range(1, 13)]


def _h3(t: FloatArray) -> FloatArray:
    """``(t − sin t)/t³`` (1/6 at 0), even in ``t``."""
    t = np.asarray(t, dtype=float)
    small = np.abs(t) < _SERIES
    safe = np.where(small, 1.0, t)
    return np.where(small, _series(t, _H_COEF), (safe - np.sin(safe)) / safe**3)


def _f3(t: FloatArray) -> FloatArray:
    """``(sin t − t cos t)/t³`` (1/3 at 0); ``Δ_s/ω̄³ = cos β + λ² f3(β)/4``, ``β = ω̄/2``."""
    t = np.asarray(t, dtype=float)
    small = np.abs(t) < _SERIES
    safe = np.where(small, 1.0, t)
    return np.where(small, _series(t, _F_COEF), (np.sin(safe) - safe * np.cos(safe)) / safe**3)


# -- cable parameters and shape coefficients ------------------------------------------------


@dataclass(frozen=True)
class _Cables:
    """Chord-frame parameters of the cables, as the DSM uses them (each shape (m,))."""

    a: FloatArray  # exit points A (m, 3) [m]
    frame: FloatArray  # (m, 3, 3), columns e_c, e_n, e_v
    chord: FloatArray  # chord length l [m]
    t: FloatArray  # chord tension T [N]
    q: FloatArray  # weight per length normal to the chord [N/m]
    ea: FloatArray  # [N]
    le: FloatArray  # effective length L_e [m]
    lambda2: FloatArray  # [-]
    rho: FloatArray  # [kg/m]

    @classmethod
    def of(cls, robot: Robot, statics: StaticsResult) -> _Cables:
        p = dsm_core(robot, statics).cable_parameters()
        frame = np.asarray(p["frame"], dtype=float).reshape(robot.m, 3, 3)
        ec = frame[:, :, 0]
        return cls(
            a=np.asarray(robot.exit_points, dtype=float),
            frame=frame,
            chord=np.asarray(p["chord"], dtype=float),
            t=np.asarray(p["tension"], dtype=float),
            q=np.asarray(robot.weight_per_length, dtype=float) * np.hypot(ec[:, 0], ec[:, 1]),
            ea=np.asarray(robot.axial_stiffness, dtype=float),
            le=np.asarray(p["effective_length"], dtype=float),
            lambda2=np.asarray(p["lambda2"], dtype=float),
            rho=np.asarray(robot.linear_density, dtype=float),
        )

    def take(self, idx: NDArray[np.intp]) -> _Cables:
        return _Cables(*(np.asarray(getattr(self, f))[idx] for f in self.__dataclass_fields__))

    def omega_bar(self, omega: float) -> FloatArray:
        return omega * self.chord * np.sqrt(self.rho / self.t)


@dataclass(frozen=True)
class _Coef:
    """Shape coefficients per cable, each shape (m,).

    ``w = b cos βζ − κ h g₂(ζ) + d sin(βζ)/β`` and ``v = e sin(ω̄ξ)/ω̄``, with ``κ = q l²/T²``
    and ``g₂ = (1 − cos βζ)/(4β²)``.
    """

    b: FloatArray  # [m]
    h: FloatArray  # [N]
    d: FloatArray  # [m]
    e: FloatArray  # [m]

    def scaled(self, s: FloatArray) -> _Coef:
        return _Coef(self.b * s, self.h * s, self.d * s, self.e * s)


def _forced(c: _Cables, omega: float, db_local: FloatArray) -> _Coef:
    """Coefficients of the shape with A clamped and B displaced by ``db_local`` (m, 3)."""
    ub, wb_, vb = db_local[:, 0], db_local[:, 1], db_local[:, 2]
    x = c.omega_bar(omega)
    beta = 0.5 * x
    ql_t = c.q * c.chord / c.t
    kappa = c.q * c.chord**2 / c.t**2
    axial = c.ea / c.le
    cb = np.cos(beta)
    s_b = _sinc(beta)
    g21 = _sinc(0.5 * beta) ** 2 / 8.0
    den = cb + c.lambda2 * _f3(beta) / 4.0  # Δ_s/ω̄³
    p = ub + 0.5 * ql_t * wb_
    with np.errstate(divide="ignore", invalid="ignore"):
        h = axial * (cb * p - 0.5 * ql_t * s_b * wb_) / den
        b = (0.5 * wb_ * (1.0 - 0.25 * c.lambda2 * _h3(beta)) + g21 * kappa * axial * p) / den
        d = 0.5 * wb_ / s_b
        e = vb / _sinc(x)
    return _Coef(b=b, h=h, d=d, e=e)


def _evaluate(
    c: _Cables, omega: float, k: _Coef, xi: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """The shape ``(u, w, v)`` and the end force at B, in the chord frame.

    ``u``, ``w``, ``v`` have shape (m, n) at the chord fractions ``xi`` (n,); the force at B
    ``(h, T w'(l) + h z₀'(l), T v'(l))`` has shape (m, 3).
    """
    x = c.omega_bar(omega)[:, None]
    beta = 0.5 * x
    zeta = 2.0 * xi[None, :] - 1.0
    ql2t = (0.5 * c.q * c.chord / c.t)[:, None]  # z₀'(l) = q l/(2T); z₀' = (q l/2T) ζ
    ht = (c.q * c.chord**2 / c.t**2 * k.h)[:, None]  # κ h [m]
    b, h, d, e = (a[:, None] for a in (k.b, k.h, k.d, k.e))
    bz = beta * zeta
    s_bz = _sinc(bz)
    w = b * np.cos(bz) - ht * zeta**2 * _sinc(0.5 * bz) ** 2 / 8.0 + d * zeta * s_bz
    v = e * xi[None, :] * _sinc(x * xi[None, :])
    s_b = _sinc(beta)
    h_b = _h3(beta)
    integral = (  # ∫_{-1}^{ζ} w dζ'
        b * (zeta * s_bz + s_b)
        - ht * (zeta**3 * _h3(bz) + h_b) / 4.0
        - d
        * 0.5
        * (1.0 - zeta**2)
        * _sinc(0.5 * beta * (1 + zeta))
        * _sinc(0.5 * beta * (1 - zeta))
    )
    chord, le = c.chord[:, None], c.le[:, None]
    strain = 0.5 * chord * (zeta + 1.0) + 0.5 * (le - chord) * (zeta**3 + 1.0)  # ∫₀ˣ (ds/dx)³
    u = h / c.ea[:, None] * strain + ql2t * (integral - zeta * w)
    beta1 = beta[:, 0]
    w_zeta_b = -k.b * beta1**2 * s_b[:, 0] - ht[:, 0] * s_b[:, 0] / 4.0 + k.d * np.cos(beta1)
    force = np.stack(
        [
            k.h,
            2.0 * c.t / c.chord * w_zeta_b + k.h * ql2t[:, 0],
            c.t / c.chord * k.e * np.cos(x[:, 0]),
        ],
        axis=1,
    )
    return u, w, v, force


def _shapes(c: _Cables, omega: float, k: _Coef, n: int, clamped: NDArray[np.bool_]) -> CableShapes:
    xi = np.linspace(0.0, 1.0, n)
    u, w, v, force = _evaluate(c, omega, k, xi)
    local = np.stack([u, w, v], axis=-1)
    arc = c.chord[:, None] * xi[None, :]
    z0 = -(c.q * c.chord**2 / (8.0 * c.t))[:, None] * (1.0 - (2.0 * xi[None, :] - 1.0) ** 2)
    ec, en = c.frame[:, :, 0], c.frame[:, :, 1]
    points = c.a[:, None, :] + arc[..., None] * ec[:, None, :] + z0[..., None] * en[:, None, :]
    return CableShapes(
        frequency=float(omega / (2 * np.pi)),
        arc=arc,
        points=points,
        displacement=np.einsum("mij,mnj->mni", c.frame, local),
        along_chord=u,
        in_plane=w,
        out_of_plane=v,
        dynamic_tension=k.h.copy(),
        end_force=np.einsum("mij,mj->mi", c.frame, force),
        clamped=clamped,
    )


# -- clamped modes --------------------------------------------------------------------------

_ANTI, _SYM, _OUT = 0, 1, 2


def _clamped_distance(c: _Cables, omega: float) -> FloatArray:
    """Relative distance in ω̄ of ω to each cable's nearest clamped frequencies, (m, 3).

    Columns: in-plane antisymmetric (``sin β = 0``), in-plane symmetric (``Δ_s = 0``, by one
    Newton step) and out of plane (``sin ω̄ = 0``).
    """
    x = c.omega_bar(omega)
    with np.errstate(divide="ignore", invalid="ignore"):
        anti = np.abs(x - 2 * np.pi * np.maximum(np.round(x / (2 * np.pi)), 1)) / x
        out = np.abs(x - np.pi * np.maximum(np.round(x / np.pi), 1)) / x

        def den(y: FloatArray) -> FloatArray:
            return np.cos(0.5 * y) + c.lambda2 * _f3(0.5 * y) / 4.0

        dx = 1e-6 * x
        slope = (den(x + dx) - den(x - dx)) / (2 * dx)
        sym = np.abs(den(x) / slope) / x
    dist = np.stack([anti, sym, out], axis=1)
    return np.where(np.isfinite(dist), dist, np.inf)


def _clamped_coef(c: _Cables, omega: float, kind: NDArray[np.intp]) -> _Coef:
    """Coefficients of the clamped mode ``kind`` of each cable of ``c`` (same shape)."""
    x = c.omega_bar(omega)
    beta = 0.5 * x
    zero = np.zeros_like(x)
    ql_t = c.q * c.chord / c.t
    # Symmetric: the null vector of the 2×2 system in (b/l, h/T) (its determinant Δ_s/ω̄³ ≈ 0).
    mat = np.empty((x.size, 2, 2))
    mat[:, 0, 0] = np.cos(beta)
    mat[:, 0, 1] = -ql_t * _sinc(0.5 * beta) ** 2 / 8.0
    mat[:, 1, 0] = ql_t * c.ea * c.chord / (c.t * c.le) * _sinc(beta)
    mat[:, 1, 1] = 1.0 - 0.25 * c.lambda2 * _h3(beta)
    null = np.linalg.svd(mat)[2][:, -1, :]
    sym, anti, out = kind == _SYM, kind == _ANTI, kind == _OUT
    return _Coef(
        b=np.where(sym, c.chord * null[:, 0], zero),
        h=np.where(sym, c.t * null[:, 1], zero),
        d=np.where(anti, beta, zero),  # w = sin βζ
        e=np.where(out, x, zero),  # v = sin ω̄ξ
    )


def _pure_cable_mode(
    robot: Robot, statics: StaticsResult, c: _Cables, omega: float, position: int, n: int
) -> tuple[_Coef, NDArray[np.bool_]]:
    """The ``position``-th combination of clamped cable modes at ω leaving the platform at rest.

    The combination exerts no net wrench on the platform; its largest displacement over ``n``
    points per cable is 1 m.
    """
    m = robot.m
    dist = _clamped_distance(c, omega)
    d_min = float(dist.min())
    if not d_min <= 1e-3:
        raise _invalid(
            "k",
            f"the mode has the platform at rest but no cable has a clamped frequency within "
            f"{100 * d_min:.3g} % of {omega / (2 * np.pi):.6g} Hz",
        )
    cable, kind = np.nonzero(dist <= max(CLAMPED_RTOL, 100.0 * d_min))
    sub = c.take(cable)
    coef = _clamped_coef(sub, omega, kind)
    u, w, v, force = _evaluate(sub, omega, coef, np.linspace(0.0, 1.0, n))
    amp = np.sqrt(u**2 + w**2 + v**2).max(axis=1)
    coef = coef.scaled(1.0 / amp)
    force = force / amp[:, None]
    # Wrench of each candidate's end force about the reference point, (dof, nc): Gᵢᵀ R_c F.
    f_world = np.einsum("cij,cj->ci", sub.frame, force)
    wrench = f_world.T
    if robot.dof == 6:
        lever = statics.pose.transform(robot.attachments)[cable] - statics.pose.position
        wrench = np.concatenate([wrench, np.cross(lever, f_world).T])
    _, sig, vt = np.linalg.svd(wrench, full_matrices=True)
    padded = np.zeros(cable.size)
    padded[: sig.size] = sig
    order = np.argsort(padded, kind="stable")
    if position >= cable.size:
        raise _invalid(
            "k",
            f"mode {position + 1} of a group of pure cable modes, but only {cable.size} clamped "
            "cable modes share its frequency",
        )
    scale = float(np.linalg.norm(wrench, axis=0).max())
    if padded[order[position]] > 1e-6 * scale:
        _warn(
            f"the clamped cable modes at {omega / (2 * np.pi):.6g} Hz leave a net wrench "
            f"{padded[order[position]] / scale:.2e} (relative) on the platform: the shape "
            "returned is the closest to a pure cable mode",
            ModelValidityWarning,
            stacklevel=3,
        )
    a = vt[order[position]]
    # Sum the candidates of each cable (a cable can have two clamped modes at one frequency).
    total = _Coef(*(np.zeros(m) for _ in range(4)))
    for f in ("b", "h", "d", "e"):
        np.add.at(getattr(total, f), cable, getattr(coef, f) * a)
    u, w, v, _ = _evaluate(c, omega, total, np.linspace(0.0, 1.0, n))
    disp = np.stack([u, w, v], axis=-1)
    big = np.unravel_index(np.argmax(np.abs(disp)), disp.shape)
    norm = float(np.sqrt((disp**2).sum(axis=-1)).max()) * np.sign(disp[big])
    clamped = np.zeros(m, dtype=bool)
    clamped[cable[np.abs(a) > 1e-12]] = True
    return total.scaled(np.full(m, 1.0 / norm)), clamped


# -- public functions -----------------------------------------------------------------------


def _check_n(n: object) -> int:
    return check_int("n", n, minimum=2, maximum=MAX_POINTS)


def cable_deflection(
    robot: Robot,
    statics: StaticsResult,
    omega: float,
    end_displacement: ArrayLike,
    *,
    n: int = 51,
) -> CableShapes:
    """Harmonic deflection of every cable at ω with A clamped and B moved by ``δB``.

    The closed-form solution behind the cable DSM (docs/dynamics.md#cable-mode-shapes): the
    out-of-plane string, the in-plane shape with its uniform dynamic tension, and the
    quasi-static motion along the chord.

    Parameters
    ----------
    robot : Robot
    statics : StaticsResult
        Catenary statics solution of ``robot`` (the equilibrium the motion is about).
    omega : float
        Circular frequency [rad/s], ``>= 0``.
    end_displacement : array_like, shape (m, 3)
        Amplitude of the motion ``δB`` of each cable's attachment point, world frame [m].
    n : int, optional
        Points per cable, from A (first) to B (last), ``>= 2``.

    Returns
    -------
    CableShapes
        ``clamped`` all False. At a cable's clamped frequency (a pole of its DSM) that cable's
        shape is unbounded (huge, infinite or NaN) unless its ``δB`` is zero there;
        :func:`cable_shapes` handles the pure cable modes found at those frequencies.

    Raises
    ------
    InvalidInputError
        Bad ``omega``, ``end_displacement`` or ``n``, or a statics result that is not a
        catenary solution of ``robot``.
    """
    n = _check_n(n)
    w = float(as_float_array("omega", omega))
    if not (np.isfinite(w) and w >= 0):
        raise _invalid("omega", f"expected a finite circular frequency >= 0, got {omega!r}")
    db = as_float_array("end_displacement", end_displacement)
    if db.shape != (robot.m, 3) or not np.isfinite(db).all():
        raise _invalid(
            "end_displacement", f"expected finite values of shape ({robot.m}, 3), got {db.shape}"
        )
    c = _Cables.of(robot, statics)
    local = np.einsum("mji,mj->mi", c.frame, db)  # R_cᵀ δB
    return _shapes(c, w, _forced(c, w, local), n, np.zeros(robot.m, dtype=bool))


def cable_shapes(
    robot: Robot, statics: StaticsResult, modes: Modes, k: int, *, n: int = 51
) -> CableShapes:
    """Deflected shape of every cable in natural mode ``k``.

    The attachment motion ``δB`` of each cable (``modes.cable_displacements[k]``, the scale of
    the mass-normalised platform shape) at the mode's frequency drives the closed-form solution
    of :func:`cable_deflection`. A mode with the platform at rest (``modes.mode_shapes[k]`` zero:
    a pure cable mode at the cables' clamped frequency, docs/dynamics.md#mode-shapes-and-labels)
    has an amplitude ``δB`` does not fix: it is returned as the combination of the clamped modes
    of the cables whose clamped frequency is the mode's (within :data:`CLAMPED_RTOL` in ω̄) that
    exerts no net wrench on the platform, the ``j``-th basis vector of that null space for the
    ``j``-th such mode of a group of equal frequencies, scaled so that the largest displacement
    over the returned points is 1 m (and positive in its largest component); ``clamped`` marks
    those cables.

    Parameters
    ----------
    robot : Robot
    statics : StaticsResult
        The catenary statics solution ``modes`` was computed at.
    modes : Modes
        Natural frequencies and shapes (:func:`cdpr_fast.dynamics.natural_frequencies`); the
        cable shapes follow the DSM theory (for a mode of another method, they are that theory's
        response to the mode's attachment motion at its frequency).
    k : int
        Index of the mode in ``modes.frequencies`` (0-based).
    n : int, optional
        Points per cable, from A (first) to B (last), ``>= 2``.

    Returns
    -------
    CableShapes

    Raises
    ------
    InvalidInputError
        Bad ``k`` or ``n``, ``modes`` of another robot, or a statics result that is not a
        catenary solution of ``robot``.
    """
    if not isinstance(modes, Modes):
        raise _invalid("modes", f"expected a Modes, got {type(modes).__name__}")
    count = int(modes.frequencies.size)
    if count == 0:
        raise _invalid("modes", "no modes")
    k = check_int("k", k, minimum=0, maximum=count - 1)
    n = _check_n(n)
    if modes.cable_displacements.shape[1:] != (robot.m, 3):
        raise _invalid("modes", "these modes belong to another robot")
    omega = 2 * np.pi * float(modes.frequencies[k])
    if np.any(modes.mode_shapes[k] != 0):
        return cable_deflection(robot, statics, omega, modes.cable_displacements[k], n=n)
    # A pure cable mode: its place among the pure cable modes of its group of equal frequencies.
    start = 0
    while start + max(int(modes.multiplicity[start]), 1) <= k:
        start += max(int(modes.multiplicity[start]), 1)
    position = int(sum(not np.any(modes.mode_shapes[j]) for j in range(start, k)))
    c = _Cables.of(robot, statics)
    coef, clamped = _pure_cable_mode(robot, statics, c, omega, position, n)
    return _shapes(c, omega, coef, n, clamped)
