"""The elastic catenary of one cable in NumPy, and its inverse solve with SciPy.

Irvine's elastic catenary (Irvine 1981; docs/catenary.md#end-point) written directly, for
``tests/test_oracles.py`` and ``benches/bench_python.py``: nothing here calls cdpr_fast. In the
vertical plane of the cable, with ``(fx, fz)`` the force of the platform on the cable at B
(``fx > 0``), ``fa = fz - w L0`` the vertical force at A and ``tau_B = |(fx, fz)|``,
``tau_A = |(fx, fa)|``, the end point of B relative to A is::

    x_B = fx L0/EA + (fx/w) [asinh(fz/fx) - asinh(fa/fx)]
    z_B = fz L0/EA - w L0^2/(2 EA) + (tau_B - tau_A)/w

:func:`endpoint_direct` evaluates these as written (they cancel on light taut cables, which is
what makes them an independent check of the core's stable forms), :func:`elastic_catenary` in
the stable forms of docs/catenary.md#stable-evaluation with the analytic flexibility, and
:func:`solve_root` inverts the direct forms with ``scipy.optimize.root``. :func:`random_cases`
draws the random single-cable cases shared by the MoorPy comparison, the oracle tests and the
bench.
"""

from __future__ import annotations

import math
from typing import TypeVar

import numpy as np
import numpy.typing as npt
from scipy.optimize import root

FloatArray = npt.NDArray[np.float64]
Real = TypeVar("Real", float, FloatArray)

SCIPY_XTOL = 1e-12
"""``xtol`` of ``scipy.optimize.root(method="hybr")`` (relative step); its default is 1.5e-8."""

MAX_EA_OVER_WL = 2e6
"""Default cap on EA / (w L0) of :func:`random_cases` [-].

MoorPy evaluates the end-point equations in their direct form (like :func:`endpoint_direct`),
which cancels on light taut cables: its attainable relative force accuracy in f64 is about
``eps * EA / (w L0)`` (measured: the worst case sits at 0.2-0.8 times that estimate). The cap
keeps MoorPy's own error <= ~4e-10. Real CDPRs sit well inside (R8: 3e4, CoGiRo: 1.3e5); the
lighter/stiffer corner cannot be checked against MoorPy at 1e-8 at all (MoorPy is the
inaccurate one there) and needs an extended-precision reference instead."""

TAUT_FRACTION = 0.5
"""Share of taut cases (L0 below the chord) in :func:`random_cases` [-]."""


def straight_cable_start(
    x: float, z: float, l0: float, weight: float, ea: float
) -> tuple[float, float]:
    """Start of an inverse solve: the straight elastic cable along the chord.

    The tension of a massless spring of unstrained length ``l0`` stretched over the chord, but at
    least the cable's weight ``w L0``, along the chord, plus half the weight vertically (the
    force at B of a cable hanging symmetrically about its mid-point): the straight elastic cable
    of docs/catenary.md#starting-force.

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

    Returns
    -------
    tuple of float
        ``(Fx, Fz)``, the force of the platform on the cable at B [N].
    """
    chord = math.hypot(x, z)
    tau0 = max(ea * (chord / l0 - 1.0), weight * l0)
    return tau0 * x / chord, tau0 * z / chord + 0.5 * weight * l0


def endpoint_direct(fx: Real, fz: Real, l0: Real, weight: Real, ea: Real) -> tuple[Real, Real]:
    """End point of B for the force at B, Irvine's equations as written (direct form).

    The difference of the ``asinh`` terms and ``(tau_B - tau_A)/w`` are formed directly, so the
    result loses about ``eps * tau / (w L0)`` of the chord on light taut cables (the core's
    stable forms do not); accurate to ~1e-12 of the chord on the cases of
    :func:`random_cases`. Python floats are evaluated with :mod:`math` (a
    residual of :func:`solve_root` costs a few hundred ns, not the microseconds of NumPy
    scalars), anything else with NumPy.

    Parameters
    ----------
    fx, fz : float or numpy.ndarray
        Force of the platform on the cable at B, horizontal (> 0) and vertical [N].
    l0 : float or numpy.ndarray
        Unstrained length [m].
    weight : float or numpy.ndarray
        Weight per unstrained length (> 0) [N/m].
    ea : float or numpy.ndarray
        Axial rigidity [N].

    Returns
    -------
    x, z : float or numpy.ndarray
        Position of B relative to A in the cable plane [m].
    """
    if isinstance(fx, float) and isinstance(fz, float):
        asinh, hypot = math.asinh, math.hypot
    else:
        asinh, hypot = np.arcsinh, np.hypot
    fa = fz - weight * l0
    x = fx * l0 / ea + fx / weight * (asinh(fz / fx) - asinh(fa / fx))
    z = fz * l0 / ea - weight * l0 * l0 / (2.0 * ea) + (hypot(fx, fz) - hypot(fx, fa)) / weight
    return x, z


def asinh_difference(a: FloatArray, delta: FloatArray) -> FloatArray:
    """``asinh(a) - asinh(a - delta)`` without cancellation, ``delta > 0``.

    With ``b = a - delta``: ``asinh(delta (|a| + |b|) / (|a| sqrt(1 + b^2) + |b| sqrt(1 + a^2)))``
    when ``a`` and ``b`` have the same sign, the direct difference otherwise
    (docs/catenary.md#stable-evaluation).

    Parameters
    ----------
    a, delta : numpy.ndarray
        Dimensionless (``fz / fx`` and ``w L0 / fx`` for a cable).

    Returns
    -------
    numpy.ndarray
    """
    b = a - delta
    aa, bb = np.abs(a), np.abs(b)
    same_sign = delta * (aa + bb) / (aa * np.sqrt(1.0 + b * b) + bb * np.sqrt(1.0 + a * a))
    return np.where(a * b > 0.0, np.arcsinh(same_sign), np.arcsinh(a) - np.arcsinh(b))


def elastic_catenary(
    fx: FloatArray, fz: FloatArray, l0: FloatArray, w: FloatArray, ea: FloatArray
) -> dict[str, FloatArray]:
    """End point of B, its flexibility and length sensitivity for the force at B.

    The stable forms of docs/catenary.md#stable-evaluation (``(tau_B - tau_A)/w`` as
    ``L0 (fz + fa)/(tau_B + tau_A)``, the ``asinh`` difference by :func:`asinh_difference`) and
    the analytic flexibility ``C = d(x_B, z_B)/d(fx, fz)`` and ``d(x_B, z_B)/dL0`` of
    docs/catenary.md#flexibility-and-length-sensitivity. Vectorised over cables; none of the
    core's special cases (vertical cable, negligible vertical forces).

    Parameters
    ----------
    fx, fz : numpy.ndarray
        Force of the platform on the cable at B, horizontal (> 0) and vertical [N].
    l0 : numpy.ndarray
        Unstrained length [m].
    w : numpy.ndarray
        Weight per unstrained length (> 0) [N/m].
    ea : numpy.ndarray
        Axial rigidity [N].

    Returns
    -------
    dict of str to numpy.ndarray
        ``x, z``: B relative to A in the cable plane [m]; ``cxx, cxz, czz``: the flexibility
        [m/N]; ``dx_dl0, dz_dl0``: the sensitivity to L0 [-]; ``tau_b, tau_a``: the tensions at
        B and A [N].
    """
    fa = fz - w * l0
    tau_b, tau_a = np.hypot(fx, fz), np.hypot(fx, fa)
    p = asinh_difference(fz / fx, w * l0 / fx) / w
    g_same = l0 * fx**2 * (fz + fa) / (tau_a * tau_b * (fz * tau_a + fa * tau_b))
    g_direct = (fz / tau_b - fa / tau_a) / w
    g = np.where(fz * fa > 0.0, g_same, g_direct)
    sens = (1.0 + tau_a / ea) / tau_a
    return {
        "x": fx * l0 / ea + fx * p,
        "z": fz * l0 / ea - w * l0**2 / (2.0 * ea) + l0 * (fz + fa) / (tau_b + tau_a),
        "cxx": l0 / ea + p - g,
        "cxz": -fx * l0 * (fz + fa) / (tau_a * tau_b * (tau_a + tau_b)),
        "czz": l0 / ea + g,
        "dx_dl0": sens * fx,
        "dz_dl0": sens * fa,
        "tau_b": tau_b,
        "tau_a": tau_a,
    }


def solve_root(
    x: float, z: float, l0: float, weight: float, ea: float, *, xtol: float = SCIPY_XTOL
) -> tuple[float, float]:
    """Inverse solve of one cable with ``scipy.optimize.root`` on the direct end-point equations.

    MINPACK's ``hybr`` (Powell's hybrid method, finite-difference Jacobian) on the residual
    ``endpoint_direct(fx, fz, ...) - (x, z)`` [m] from :func:`straight_cable_start`; a trial
    ``fx <= 0`` gets an infinite residual. No globalisation beyond hybr's own trust region: from
    this start hybr stalls ("not making good progress") on about a tenth of the random cases of
    :func:`random_cases`, which are then reported as failures.

    Parameters
    ----------
    x, z : float
        Position of B relative to A in the cable plane [m]; ``x > 0``, z up positive.
    l0 : float
        Unstrained length [m].
    weight : float
        Weight per unstrained length (> 0) [N/m].
    ea : float
        Axial rigidity [N].
    xtol : float, optional
        hybr's relative step tolerance.

    Returns
    -------
    tuple of float
        ``(Fx, Fz)`` at B [N], NaN if SciPy reports failure.
    """
    x, z, l0, weight, ea = float(x), float(z), float(l0), float(weight), float(ea)

    def residual(f: FloatArray) -> list[float]:
        fx, fz = float(f[0]), float(f[1])
        if fx <= 0.0:
            return [math.inf, math.inf]
        xb, zb = endpoint_direct(fx, fz, l0, weight, ea)
        return [xb - x, zb - z]

    start = straight_cable_start(x, z, l0, weight, ea)
    sol = root(residual, start, method="hybr", options={"xtol": xtol})
    if not sol.success:
        return math.nan, math.nan
    return float(sol.x[0]), float(sol.x[1])


def random_cases(
    n: int, seed: int, ea_over_wl_max: float = MAX_EA_OVER_WL
) -> dict[str, FloatArray]:
    """Random fully suspended single-cable cases over CDPR ranges.

    Chord 0.5-50 m at an elevation of B over A uniform in [-80, 80] deg (B above and below A;
    the near-vertical range, where MoorPy switches to its vertical-line approximation, is left
    out), w 1e-3-50 N/m; a share ``TAUT_FRACTION`` taut (L0 = chord / (1 + e), strain e
    1e-6-1e-2), the rest sagging (L0 = chord (1 + s), slack ratio s 1e-4-0.2); EA 1e3-1e8 N,
    capped at ``ea_over_wl_max * w * L0`` (see ``MAX_EA_OVER_WL``). All log-uniform except the
    angle.

    Parameters
    ----------
    n : int
        Number of cases.
    seed : int
        Seed of ``numpy.random.default_rng``.
    ea_over_wl_max : float, optional
        Cap on EA / (w L0) [-]; ``inf`` draws EA over its whole range.

    Returns
    -------
    dict of str to numpy.ndarray
        Arrays of shape (n,): ``x``, ``z`` [m], ``l0`` [m], ``weight`` [N/m], ``ea`` [N].
    """
    rng = np.random.default_rng(seed)

    def log_uniform(lo: float | FloatArray, hi: float | FloatArray) -> FloatArray:
        return np.exp(rng.uniform(np.log(lo), np.log(hi), n))

    chord = log_uniform(0.5, 50.0)
    elevation = np.radians(rng.uniform(-80.0, 80.0, n))
    weight = log_uniform(1e-3, 50.0)
    taut = rng.random(n) < TAUT_FRACTION
    strain = log_uniform(1e-6, 1e-2)
    slack = log_uniform(1e-4, 0.2)
    l0 = np.where(taut, chord / (1.0 + strain), chord * (1.0 + slack))
    ea_hi = np.clip(ea_over_wl_max * weight * l0, 1e3 * (1.0 + 1e-12), 1e8)
    ea = log_uniform(1e3, ea_hi)
    return {
        "x": chord * np.cos(elevation),
        "z": chord * np.sin(elevation),
        "l0": l0,
        "weight": weight,
        "ea": ea,
    }
