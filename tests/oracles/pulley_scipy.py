"""One cable over a swivelling exit pulley, in NumPy, with its solves in SciPy.

A reference for a model the core does not compute yet: the cable comes from the winch along the
swivel axis, wraps over a pulley that swivels freely about that axis, and leaves it tangentially
at a departure point A towards its attachment B on the platform, either straight (a massless
spring) or hanging as Irvine's elastic catenary (Irvine 1981; the end-point equations of
:mod:`.catenary_scipy`). The straight cable's pulley kinematics are the textbook closed form
(Pott 2018, Cable-Driven Parallel Robots, Springer). Nothing here imports cdpr_fast.

Geometry
--------
Per cable: the exit point D [m], the swivel axis ``a`` (normalised here) -- the direction in
which the cable runs as it arrives at D from the winch --, and the pulley radius ``r >= 0`` [m],
to the cable's centre line. D is where the incoming cable first touches the pulley. The pulley
swivels about the line (D, a) and its plane contains that line. With the reference direction
``e_ref`` = the unit projection of world x on the plane perpendicular to ``a`` (of world y
instead when ``|a . e_x| > REF_SWITCH``) and ``e_perp = a x e_ref``, the swivel angle ``psi``
[rad] gives the unit vector, perpendicular to ``a``, from D towards the pulley's centre::

    n(psi) = cos(psi) e_ref + sin(psi) e_perp,         C = D + r n

The cable wraps over the wrap angle ``beta`` [rad] (``beta >= 0``; the cable turns from ``a``
towards ``n``) and leaves at::

    A = C - r n cos(beta) + r a sin(beta),             t = a cos(beta) + n sin(beta)

(at ``beta = 0``: ``A = D``, ``t = a``; ``t = dA/dbeta / r``, so ``t`` is the unit tangent of the
wrap at A, in the pulley plane, perpendicular to ``A - C``). "The platform side" is the side of
``n``: the solutions are the branch with ``beta >= 0`` that starts from the straight cable's.

Straight cable (closed form)
----------------------------
``n`` is the unit projection of ``B - D`` on the plane perpendicular to ``a`` (``psi = 0`` if B
is on the swivel axis, where ``psi`` is arbitrary); in the pulley plane, with coordinates
``(u, v)`` along ``(a, n)`` from C, ``B - C = (b_u, b_v) = ((B - D) . a, |proj| - r)``. The free
length is the tangent length ``l_f = sqrt(|B - C|^2 - r^2)``, and ``B - C = R(beta) (l_f, -r)``
(``R`` the rotation of the plane), so::

    beta = atan2(b_v, b_u) + atan2(r, l_f)   (mod 2 pi)

B inside the pulley's circle (``|B - C| <= r``) has no tangent and is rejected. As a massless
spring of axial rigidity EA at tension ``tau`` throughout (frictionless pulley), the unstrained
length is ``(l_f + r beta) / (1 + tau/EA)``, and the force on the platform is ``-tau t``.

Catenary cable
--------------
From A the free span hangs as an elastic catenary in the vertical plane through A that contains
``t``. In that plane ``x`` runs horizontally along ``u = t_h / |t_h|`` (``t_h`` the horizontal
part of ``t``) and ``z`` up; ``(fx, fz)`` (``fx > 0``) is the force of the platform on the cable
at B, ``fa = fz - w L0_free`` the vertical force at A, as in :mod:`.catenary_scipy`. The
cable's direction at A, pointing along the cable towards B, is ``(fx, fa) / tau_A``: the
support pulls the cable at A with ``-(fx, fa)`` (checked numerically by
``tests/test_pulley_oracle.py``: the first element of a solved cable points along ``(fx, fa)``).
The force of the cable on the platform is ``-(fx u + fz e_z)``. The unknowns ``(psi, beta, fx,
fz, L0_free)`` meet:

- the end point: Irvine's ``(x_B, z_B)(fx, fz, L0_free)`` equals ``((B - A) . u, (B - A)_z)``
  (the stable forms of docs/catenary.md#stable-evaluation; see :func:`catenary_endpoint`);
- (i) B in the cable's plane: ``det[B - A, t, e_z] / |t_h| = 0`` (the lateral offset of B from
  the plane, in m). Together with ``x_B > 0`` (which the end point imposes) this is: the
  horizontal projections of ``B - A`` and ``t`` point the same way;
- (ii) the tangent at A has ``t``'s slope: ``atan2(fa, fx) = atan2(t_z, |t_h|)``. With (i) the
  cable's unit tangent at A is then ``t`` itself;
- inverse: ``|(fx, fz)| = tau_B`` given; forward: ``L0_total`` given (below).

Degenerate case: a vertical ``t`` (``|t_h| = 0``) leaves the cable's plane undefined and needs
``fx = 0`` (a vertical cable), which Irvine's equations in this form exclude; a start with
``|t_h| < VERTICAL_TANGENT_TOL`` is rejected with ``ValueError``, and a trial iterate with
``|t_h| = 0`` or ``fx <= 0`` gets an infinite residual.

Pulley and lengths
------------------
The pulley is massless and frictionless: the tension is ``tau_A`` on the whole wrap and on the
incoming cable. The wrapped part (stretched length ``r beta``) has the unstrained length
``r beta / (1 + tau_A/EA)``; its weight is carried by the pulley and otherwise neglected (no
tension change along the wrap, no moment about the swivel axis: both are of order ``w r``). The
unstrained length the winch commands, counted from D, is
``L0_total = r beta / (1 + tau_A/EA) + L0_free``.

A consequence: with weight and a pulley together the model is not conservative (cable material
moving between the weightless wrap and the heavy free span), so ``dF/dB`` at fixed ``L0_total``
is not exactly symmetric; ``tests/test_pulley_oracle.py`` measures ~7e-6 of its largest entry
for a CoGiRo-sized cable over a 0.5 m pulley with a horizontal axis, growing like ``r^2``. With
``r = 0`` (fixed exit) or ``w = 0`` (spring over the pulley) it is symmetric.

Solves
------
Each solve is one ``scipy.optimize.root(method="hybr")`` over the five unknowns of a cable,
from the straight cable's kinematics and the fixed-exit catenary at its departure point, and is
accepted by its residual (``RESIDUAL_TOL``), not by hybr's flag. The inverse solve finds the
taut branch: at a given tension at B a second, longer and deeper-hanging cable exists, which is
not sought. For a vertical swivel axis the pulley plane is vertical, so it is the catenary's
plane and ``psi`` is the straight cable's whatever the sag; a tilted axis makes the catenary
leave the pulley plane (B is then out of it).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.optimize import root

from .catenary_scipy import straight_cable_start

FloatArray = npt.NDArray[np.float64]

XTOL = 1e-13
"""``xtol`` of ``scipy.optimize.root(method="hybr")`` (relative step); its default is 1.5e-8."""

REF_SWITCH = 0.9
"""``|a . e_x|`` above which ``e_ref`` is built from world y instead of world x [-]."""

VERTICAL_TANGENT_TOL = 1e-6
"""Smallest ``|t_h|`` (horizontal part of the unit tangent at A) accepted at a start [-]."""

RESIDUAL_TOL = 1e-12
"""Largest accepted residual of a solve, relative to the chord |B - D| [-].

Every residual is a length (the end-point errors and the lateral offset in m, the slope and the
tension errors times the chord). At ``xtol = 1e-13`` hybr sometimes reports "not making good
progress" with the residual already at the rounding level (~1e-15 of the chord); a solve is
accepted if, and only if, its residual meets this bound, whatever hybr reports."""

E_Z = np.array([0.0, 0.0, 1.0])
"""World up."""


@dataclass(frozen=True, kw_only=True)
class PulleyKinematics:
    """Straight cable over the pulley (:func:`straight_kinematics`).

    Attributes
    ----------
    psi : float
        Swivel angle [rad], in (-pi, pi].
    beta : float
        Wrap angle [rad], in [0, 2 pi).
    departure : numpy.ndarray, shape (3,)
        Departure point A [m].
    tangent : numpy.ndarray, shape (3,)
        Unit tangent at A, from A towards B [-].
    free_length : float
        Length of the straight span from A to B [m].
    """

    psi: float
    beta: float
    departure: FloatArray
    tangent: FloatArray
    free_length: float


@dataclass(frozen=True, kw_only=True)
class PulleyCable:
    """A cable over the pulley in equilibrium (:func:`cable_inverse`, :func:`cable_forward`,
    :func:`straight_inverse`).

    Attributes
    ----------
    psi, beta : float
        Swivel and wrap angles [rad].
    departure : numpy.ndarray, shape (3,)
        Departure point A [m].
    tangent : numpy.ndarray, shape (3,)
        Unit tangent of the pulley at A, from A towards B [-].
    centre : numpy.ndarray, shape (3,)
        Pulley centre C [m].
    fx, fz : float
        Force of the platform on the cable at B in the cable's vertical plane, horizontal along
        ``t_h`` (> 0) and vertical [N].
    force_platform : numpy.ndarray, shape (3,)
        Force of the cable on the platform at B, world frame [N].
    tension_platform, tension_departure : float
        Tensions at B and at A [N] (equal for the straight cable).
    free_l0, wrapped_l0, total_l0 : float
        Unstrained lengths of the free span A-B, of the wrap D-A, and their sum [m].
    nfev : int
        Residual evaluations of the solve (0 for closed forms).
    """

    psi: float
    beta: float
    departure: FloatArray
    tangent: FloatArray
    centre: FloatArray
    fx: float
    fz: float
    force_platform: FloatArray
    tension_platform: float
    tension_departure: float
    free_l0: float
    wrapped_l0: float
    total_l0: float
    nfev: int


@dataclass(frozen=True, kw_only=True)
class FixedExitCable:
    """A catenary cable leaving a fixed exit point (:func:`fixed_exit_inverse`).

    Attributes
    ----------
    fx, fz : float
        Force of the platform on the cable at B in the cable's vertical plane [N].
    force_platform : numpy.ndarray, shape (3,)
        Force of the cable on the platform at B, world frame [N].
    tension_platform, tension_exit : float
        Tensions at B and at the exit point [N].
    l0 : float
        Unstrained length [m].
    """

    fx: float
    fz: float
    force_platform: FloatArray
    tension_platform: float
    tension_exit: float
    l0: float


def pulley_frame(axis: npt.ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Unit swivel axis and the reference directions of ``psi``.

    Parameters
    ----------
    axis : array_like, shape (3,)
        Swivel axis (any non-zero length) [-].

    Returns
    -------
    a, e_ref, e_perp : numpy.ndarray, shape (3,)
        Unit axis; unit projection of world x (world y if ``|a . e_x| > REF_SWITCH``) on the
        plane perpendicular to ``a``; ``a x e_ref``.
    """
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    world = np.array([1.0, 0.0, 0.0]) if abs(a[0]) <= REF_SWITCH else np.array([0.0, 1.0, 0.0])
    e_ref = world - (world @ a) * a
    e_ref /= np.linalg.norm(e_ref)
    return a, e_ref, np.cross(a, e_ref)


def pulley_geometry(
    exit_point: npt.ArrayLike, axis: npt.ArrayLike, radius: float, psi: float, beta: float
) -> dict[str, FloatArray]:
    """Centre, departure point and tangent of the pulley at ``(psi, beta)``.

    Parameters
    ----------
    exit_point : array_like, shape (3,)
        D [m].
    axis : array_like, shape (3,)
        Swivel axis [-].
    radius : float
        Pulley radius to the cable's centre line [m].
    psi, beta : float
        Swivel and wrap angles [rad].

    Returns
    -------
    dict of str to numpy.ndarray, each shape (3,)
        ``n`` (unit, D towards C), ``centre`` C [m], ``departure`` A [m], ``tangent`` t [-].
    """
    d = np.asarray(exit_point, dtype=float)
    a, e_ref, e_perp = pulley_frame(axis)
    n = math.cos(psi) * e_ref + math.sin(psi) * e_perp
    c = d + radius * n
    cb, sb = math.cos(beta), math.sin(beta)
    return {
        "n": n,
        "centre": c,
        "departure": c - radius * cb * n + radius * sb * a,
        "tangent": cb * a + sb * n,
    }


def straight_kinematics(
    exit_point: npt.ArrayLike, axis: npt.ArrayLike, radius: float, attachment: npt.ArrayLike
) -> PulleyKinematics:
    """Closed-form kinematics of a straight cable over the pulley (Pott 2018).

    Parameters
    ----------
    exit_point : array_like, shape (3,)
        D [m].
    axis : array_like, shape (3,)
        Swivel axis [-].
    radius : float
        Pulley radius (>= 0) [m].
    attachment : array_like, shape (3,)
        B [m].

    Returns
    -------
    PulleyKinematics

    Raises
    ------
    ValueError
        If B is inside or on the pulley's circle (no tangent from B).
    """
    d = np.asarray(exit_point, dtype=float)
    b = np.asarray(attachment, dtype=float)
    a, e_ref, e_perp = pulley_frame(axis)
    rel = b - d
    b_u = float(rel @ a)
    proj = rel - b_u * a
    p_norm = float(np.linalg.norm(proj))
    psi = math.atan2(float(proj @ e_perp), float(proj @ e_ref)) if p_norm > 0.0 else 0.0
    b_v = p_norm - radius
    lf_sq = b_u * b_u + b_v * b_v - radius * radius
    if lf_sq <= 0.0:
        raise ValueError("the attachment is inside the pulley's circle: no tangent")
    free_length = math.sqrt(lf_sq)
    beta = (math.atan2(b_v, b_u) + math.atan2(radius, free_length)) % (2.0 * math.pi)
    g = pulley_geometry(d, a, radius, psi, beta)
    return PulleyKinematics(
        psi=psi,
        beta=beta,
        departure=g["departure"],
        tangent=g["tangent"],
        free_length=free_length,
    )


def straight_inverse(
    exit_point: npt.ArrayLike,
    axis: npt.ArrayLike,
    radius: float,
    attachment: npt.ArrayLike,
    ea: float,
    tension: float,
) -> PulleyCable:
    """Straight massless elastic cable over the pulley at a given tension (closed form).

    Parameters
    ----------
    exit_point : array_like, shape (3,)
        D [m].
    axis : array_like, shape (3,)
        Swivel axis [-].
    radius : float
        Pulley radius [m].
    attachment : array_like, shape (3,)
        B [m].
    ea : float
        Axial rigidity [N].
    tension : float
        Tension (the same at B, at A and on the wrap) [N].

    Returns
    -------
    PulleyCable
        ``free_l0 = l_f / (1 + tau/EA)``, ``wrapped_l0 = r beta / (1 + tau/EA)``, force on the
        platform ``-tau t``.
    """
    k = straight_kinematics(exit_point, axis, radius, attachment)
    g = pulley_geometry(exit_point, axis, radius, k.psi, k.beta)
    t = k.tangent
    stretch = 1.0 + tension / ea
    free_l0, wrapped_l0 = k.free_length / stretch, radius * k.beta / stretch
    return PulleyCable(
        psi=k.psi,
        beta=k.beta,
        departure=k.departure,
        tangent=t,
        centre=g["centre"],
        fx=tension * math.hypot(t[0], t[1]),
        fz=tension * float(t[2]),
        force_platform=-tension * t,
        tension_platform=tension,
        tension_departure=tension,
        free_l0=free_l0,
        wrapped_l0=wrapped_l0,
        total_l0=free_l0 + wrapped_l0,
        nfev=0,
    )


def catenary_endpoint(
    fx: float, fz: float, l0: float, weight: float, ea: float
) -> tuple[float, float, float, float]:
    """Irvine's end point of B relative to A in the stable forms, for Python floats.

    The same equations as :func:`.catenary_scipy.endpoint_direct`, with
    ``asinh(fz/fx) - asinh(fa/fx)`` as one ``asinh`` when both arguments have the same sign and
    ``(tau_B - tau_A)/w`` as ``L0 (fz + fa)/(tau_B + tau_A)`` (docs/catenary.md#stable-evaluation),
    so that they stay accurate as ``w -> 0``.

    Parameters
    ----------
    fx, fz : float
        Force of the platform on the cable at B, horizontal (> 0) and vertical [N].
    l0 : float
        Unstrained length [m].
    weight : float
        Weight per unstrained length (> 0) [N/m].
    ea : float
        Axial rigidity [N].

    Returns
    -------
    x, z, tau_b, tau_a : float
        B relative to A in the cable plane [m]; tensions at B and A [N].
    """
    fa = fz - weight * l0
    tau_b, tau_a = math.hypot(fx, fz), math.hypot(fx, fa)
    sa, sb = fz / fx, fa / fx
    if sa * sb > 0.0:
        aa, bb = abs(sa), abs(sb)
        delta = weight * l0 / fx
        p = math.asinh(
            delta * (aa + bb) / (aa * math.sqrt(1.0 + sb * sb) + bb * math.sqrt(1.0 + sa * sa))
        )
    else:
        p = math.asinh(sa) - math.asinh(sb)
    x = fx * l0 / ea + fx / weight * p
    z = fz * l0 / ea - weight * l0 * l0 / (2.0 * ea) + l0 * (fz + fa) / (tau_b + tau_a)
    return x, z, tau_b, tau_a


def _root(
    residual: Callable[[FloatArray], list[float]],
    start: list[float],
    xtol: float,
    chord: float,
    what: str,
) -> tuple[FloatArray, int]:
    """``scipy.optimize.root(method="hybr")``, accepted by the residual (``RESIDUAL_TOL``)."""
    sol = root(residual, start, method="hybr", options={"xtol": xtol})
    worst = float(np.max(np.abs(residual(sol.x))))
    if not worst <= RESIDUAL_TOL * chord:
        raise RuntimeError(f"{what} failed: residual {worst:.3g} m ({sol.message})")
    return sol.x, int(sol.nfev)


def _plane(rel: FloatArray) -> tuple[float, float, FloatArray]:
    """Horizontal distance, height and horizontal unit vector of ``rel`` (shape (3,))."""
    x = math.hypot(float(rel[0]), float(rel[1]))
    return x, float(rel[2]), np.array([rel[0] / x, rel[1] / x, 0.0])


def fixed_exit_inverse(
    exit_point: npt.ArrayLike,
    attachment: npt.ArrayLike,
    weight: float,
    ea: float,
    tension_platform: float,
    *,
    xtol: float = XTOL,
) -> FixedExitCable:
    """Elastic catenary from a fixed exit point for a given tension at B (no pulley).

    ``scipy.optimize.root(method="hybr")`` over ``(fx, fz, L0)`` on the end point and
    ``|(fx, fz)| = tau_B``, from the straight cable along the chord: the taut branch (the other
    root at the same tension, a longer and deeper-hanging cable, is not sought).

    Parameters
    ----------
    exit_point, attachment : array_like, shape (3,)
        The exit point and B [m]; B not vertically above or below the exit point.
    weight : float
        Weight per unstrained length (> 0) [N/m].
    ea : float
        Axial rigidity [N].
    tension_platform : float
        Tension at B [N].
    xtol : float, optional
        hybr's relative step tolerance.

    Returns
    -------
    FixedExitCable

    Raises
    ------
    RuntimeError
        If SciPy reports failure.
    """
    rel = np.asarray(attachment, dtype=float) - np.asarray(exit_point, dtype=float)
    x, z, u = _plane(rel)
    chord = math.hypot(x, z)
    tau = float(tension_platform)

    def residual(v: FloatArray) -> list[float]:
        fx, fz, l0 = float(v[0]) * tau, float(v[1]) * tau, float(v[2]) * chord
        if fx <= 0.0 or l0 <= 0.0:
            return [math.inf] * 3
        xb, zb, tau_b, _ = catenary_endpoint(fx, fz, l0, weight, ea)
        return [xb - x, zb - z, chord * (tau_b / tau - 1.0)]

    l0_start = chord / (1.0 + tau / ea)
    start = [x / chord, z / chord + 0.5 * weight * l0_start / tau, l0_start / chord]
    v, _ = _root(residual, start, xtol, chord, "fixed-exit inverse solve")
    fx, fz, l0 = float(v[0]) * tau, float(v[1]) * tau, float(v[2]) * chord
    _, _, tau_b, tau_a = catenary_endpoint(fx, fz, l0, weight, ea)
    return FixedExitCable(
        fx=fx,
        fz=fz,
        force_platform=-(fx * u + fz * E_Z),
        tension_platform=tau_b,
        tension_exit=tau_a,
        l0=l0,
    )


def _fixed_exit_forward(
    x: float, z: float, l0: float, weight: float, ea: float, xtol: float
) -> tuple[float, float]:
    """``(fx, fz)`` of a fixed-exit catenary of given unstrained length (a start only)."""
    scale = max(ea * (math.hypot(x, z) / l0 - 1.0), weight * l0)

    def residual(v: FloatArray) -> list[float]:
        fx, fz = float(v[0]) * scale, float(v[1]) * scale
        if fx <= 0.0:
            return [math.inf] * 2
        xb, zb, _, _ = catenary_endpoint(fx, fz, l0, weight, ea)
        return [xb - x, zb - z]

    fx0, fz0 = straight_cable_start(x, z, l0, weight, ea)
    v, _ = _root(residual, [fx0 / scale, fz0 / scale], xtol, math.hypot(x, z), "forward start")
    return float(v[0]) * scale, float(v[1]) * scale


def _solve_pulley(
    exit_point: npt.ArrayLike,
    axis: npt.ArrayLike,
    radius: float,
    attachment: npt.ArrayLike,
    weight: float,
    ea: float,
    *,
    tension_platform: float | None,
    total_l0: float | None,
    xtol: float,
) -> PulleyCable:
    """Shared root solve of :func:`cable_inverse` and :func:`cable_forward`."""
    d = np.asarray(exit_point, dtype=float)
    b = np.asarray(attachment, dtype=float)
    a = pulley_frame(axis)[0]
    r = float(radius)
    chord = float(np.linalg.norm(b - d))

    kin = straight_kinematics(d, a, r, b)
    if math.hypot(kin.tangent[0], kin.tangent[1]) < VERTICAL_TANGENT_TOL:
        raise ValueError("vertical cable at the departure point: its plane is undefined")
    x0, z0, _ = _plane(b - kin.departure)
    if tension_platform is not None:
        tau_s = float(tension_platform)
        start = fixed_exit_inverse(kin.departure, b, weight, ea, tau_s, xtol=xtol)
        fx0, fz0, l0_0 = start.fx, start.fz, start.l0
    else:
        assert total_l0 is not None
        l0_0 = float(total_l0) - r * kin.beta
        fx0, fz0 = _fixed_exit_forward(x0, z0, l0_0, weight, ea, xtol)
        tau_s = math.hypot(fx0, fz0)
    length = math.nan if total_l0 is None else float(total_l0)

    def unpack(v: FloatArray) -> tuple[float, float, float, float, float]:
        return float(v[0]), float(v[1]), float(v[2]) * tau_s, float(v[3]) * tau_s, float(v[4])

    def residual(v: FloatArray) -> list[float]:
        psi, beta, fx, fz, l0 = unpack(v)
        l0 *= chord
        g = pulley_geometry(d, a, r, psi, beta)
        t = g["tangent"]
        t_h = math.hypot(float(t[0]), float(t[1]))
        if fx <= 0.0 or l0 <= 0.0 or t_h == 0.0:
            return [math.inf] * 5
        rel = b - g["departure"]
        u = np.array([t[0] / t_h, t[1] / t_h, 0.0])
        xb, zb, tau_b, tau_a = catenary_endpoint(fx, fz, l0, weight, ea)
        lateral = float(rel[0] * t[1] - rel[1] * t[0]) / t_h
        slope = math.atan2(fz - weight * l0, fx) - math.atan2(float(t[2]), t_h)
        if tension_platform is not None:
            last = chord * (tau_b / tau_s - 1.0)
        else:
            last = length - r * beta / (1.0 + tau_a / ea) - l0
        return [xb - float(rel @ u), zb - float(rel[2]), lateral, chord * slope, last]

    v0 = [kin.psi, kin.beta, fx0 / tau_s, fz0 / tau_s, l0_0 / chord]
    sol, nfev = _root(residual, v0, xtol, chord, "pulley catenary solve")
    psi, beta, fx, fz, l0 = unpack(sol)
    l0 *= chord
    if beta < 0.0:
        raise RuntimeError("pulley catenary solve reached a negative wrap angle")
    g = pulley_geometry(d, a, r, psi, beta)
    t = g["tangent"]
    t_h = math.hypot(float(t[0]), float(t[1]))
    u = np.array([t[0] / t_h, t[1] / t_h, 0.0])
    _, _, tau_b, tau_a = catenary_endpoint(fx, fz, l0, weight, ea)
    wrapped = r * beta / (1.0 + tau_a / ea)
    return PulleyCable(
        psi=psi,
        beta=beta,
        departure=g["departure"],
        tangent=t,
        centre=g["centre"],
        fx=fx,
        fz=fz,
        force_platform=-(fx * u + fz * E_Z),
        tension_platform=tau_b,
        tension_departure=tau_a,
        free_l0=l0,
        wrapped_l0=wrapped,
        total_l0=wrapped + l0,
        nfev=nfev,
    )


def cable_inverse(
    exit_point: npt.ArrayLike,
    axis: npt.ArrayLike,
    radius: float,
    attachment: npt.ArrayLike,
    weight: float,
    ea: float,
    tension_platform: float,
    *,
    xtol: float = XTOL,
) -> PulleyCable:
    """Catenary cable over the pulley for a given tension at B.

    ``scipy.optimize.root(method="hybr")`` over ``(psi, beta, fx, fz, L0_free)`` on the end
    point, conditions (i) and (ii) of the module docstring and ``|(fx, fz)| = tau_B``, from
    :func:`straight_kinematics` and :func:`fixed_exit_inverse` at its departure point (the taut
    branch).

    Parameters
    ----------
    exit_point : array_like, shape (3,)
        D [m].
    axis : array_like, shape (3,)
        Swivel axis [-].
    radius : float
        Pulley radius (>= 0) [m].
    attachment : array_like, shape (3,)
        B [m].
    weight : float
        Weight per unstrained length (> 0) [N/m].
    ea : float
        Axial rigidity [N].
    tension_platform : float
        Tension at B [N].
    xtol : float, optional
        hybr's relative step tolerance.

    Returns
    -------
    PulleyCable

    Raises
    ------
    ValueError
        If the straight cable's tangent at A is vertical, or B is inside the pulley's circle.
    RuntimeError
        If SciPy reports failure or the wrap angle comes out negative.
    """
    return _solve_pulley(
        exit_point,
        axis,
        radius,
        attachment,
        weight,
        ea,
        tension_platform=tension_platform,
        total_l0=None,
        xtol=xtol,
    )


def cable_forward(
    exit_point: npt.ArrayLike,
    axis: npt.ArrayLike,
    radius: float,
    attachment: npt.ArrayLike,
    weight: float,
    ea: float,
    total_l0: float,
    *,
    xtol: float = XTOL,
) -> PulleyCable:
    """Catenary cable over the pulley for a given total unstrained length (counted from D).

    As :func:`cable_inverse` with ``r beta / (1 + tau_A/EA) + L0_free = L0_total`` in place of
    the tension, from :func:`straight_kinematics` and the fixed-exit catenary of length
    ``L0_total - r beta`` at its departure point.

    Parameters
    ----------
    exit_point : array_like, shape (3,)
        D [m].
    axis : array_like, shape (3,)
        Swivel axis [-].
    radius : float
        Pulley radius (>= 0) [m].
    attachment : array_like, shape (3,)
        B [m].
    weight : float
        Weight per unstrained length (> 0) [N/m].
    ea : float
        Axial rigidity [N].
    total_l0 : float
        Unstrained length from D to B [m].
    xtol : float, optional
        hybr's relative step tolerance.

    Returns
    -------
    PulleyCable

    Raises
    ------
    ValueError
        If the straight cable's tangent at A is vertical, or B is inside the pulley's circle.
    RuntimeError
        If SciPy reports failure or the wrap angle comes out negative.
    """
    return _solve_pulley(
        exit_point,
        axis,
        radius,
        attachment,
        weight,
        ea,
        tension_platform=None,
        total_l0=total_l0,
        xtol=xtol,
    )


COGIRO_LIKE: dict[str, Any] = {
    "exit_point": (7.5, 5.5, 5.5),
    "attachment": (0.5, 0.3, 2.0),
    "radius": 0.05,
    "weight": 0.981,
    "ea": 1e5,
}
"""A CoGiRo-sized cable (density 0.1 kg/m, EA 1e5 N, 5 cm pulley) [SI]."""

R8_LIKE: dict[str, Any] = {
    "exit_point": (2.0, 1.8, 3.0),
    "attachment": (0.15, 0.15, 1.15),
    "radius": 0.02,
    "weight": 0.981,
    "ea": 1e5,
}
"""An R8-sized cable (density 0.1 kg/m, EA 1e5 N, 2 cm pulley) [SI]."""


def pulley_effect(case: Mapping[str, Any], axis: npt.ArrayLike, tension: float) -> dict[str, float]:
    """Total unstrained length over the pulley minus that from a fixed exit at D.

    Parameters
    ----------
    case : dict
        ``exit_point``, ``attachment``, ``radius``, ``weight``, ``ea`` (as :data:`COGIRO_LIKE`).
    axis : array_like, shape (3,)
        Swivel axis [-].
    tension : float
        Tension at B [N].

    Returns
    -------
    dict of str to float
        ``delta_l0`` [m], ``psi``, ``beta`` [rad].
    """
    d, b = case["exit_point"], case["attachment"]
    w, ea, r = float(case["weight"]), float(case["ea"]), float(case["radius"])
    cable = cable_inverse(d, axis, r, b, w, ea, tension)
    fixed = fixed_exit_inverse(d, b, w, ea, tension)
    return {"delta_l0": cable.total_l0 - fixed.l0, "psi": cable.psi, "beta": cable.beta}


if __name__ == "__main__":
    for name, case in (("CoGiRo-like", COGIRO_LIKE), ("R8-like", R8_LIKE)):
        for axis in ((0.0, 0.0, -1.0), (-0.6, 0.0, -0.8)):
            for tension in (50.0, 100.0, 200.0, 500.0):
                e = pulley_effect(case, axis, tension)
                print(
                    f"{name:12s} a={axis} tau_B={tension:5.0f} N: "
                    f"L0_pulley - L0_fixed = {1e3 * e['delta_l0']:+.3f} mm, "
                    f"beta = {math.degrees(e['beta']):.2f} deg"
                )
