"""Cross-check of the inverse elastic-catenary solve against MoorPy (physics.md §6, item 6).

MoorPy (a mooring-line library, test extra only) is called as a black box through
``moorpy.Catenary.catenary`` (re-exported as ``moorpy.catenary``; it is *not* in
``moorpy.helpers`` in 1.3.0). The harness below is the only place that knows its conventions:

* Call: ``catenary(XF, ZF, L, EA, W, CB=-depth, Tol=tol, MaxIter=100, HF0=.., VF0=..)`` with
  ``XF = x_B >= 0``, ``ZF = z_B`` (up positive, either sign), ``L = L0``, ``W = w`` [N/m]. Note
  the argument order: EA comes *before* W.
* No seabed: ``CB < 0`` means "the seabed is ``-CB`` metres below end A". With the default
  ``CB = 0`` end A sits on the seabed, a B below A is "below the seabed" and MoorPy 1.3.0 calls
  ``breakpoint()`` before raising. We pass a seabed far below anything the cable can reach.
* Outputs ``(fAH, fAV, fBH, fBV, info)`` are the forces the line exerts on its two ends
  (horizontal positive from A to B, vertical positive up), for both orientations (MoorPy
  internally swaps the ends when B is below A and swaps back). Hence, in our convention
  (physics.md §1, force of the platform on the cable at B)::

      Fx = -fBH,   Fz = -fBV,   and also  fAH = Fx,  fAV = F_a = Fz - w L0.

* ``info["ProfileType"]``: 1 is the fully suspended catenary; -1 is a straight massless spring
  and -2 a bilinear seabed shape, returned *silently* as a "last resort" when its three Newton
  attempts fail. Only type 1 with a converged final Newton run (``info["catenary"]``) and an
  end-point residual below ``Tol`` is accepted; anything else counts as "MoorPy did not converge".
* MoorPy's default ``Tol = 1e-6`` is an *absolute end-point residual in metres*, not a relative
  force tolerance; it leaves the forces ~3e-7 relative off on the reference inverse case and up
  to ~1e-3 on the random cases below.
* Other approximations of MoorPy avoided here: near-vertical lines (x_B/|z_B| < 1e-4) get
  ProfileType 6, a closed-form vertical line; ``XF`` and ``|ZF|`` below ``Tol`` are clamped or
  snapped to zero (harmless with the tiny ``Tol`` used).
* MoorPy's cold start fails on the near-taut case of physics.md §6 and returns the
  straight-spring fallback (2.7 % off). When the cold start is rejected, the harness retries once
  from the straight elastic cable of physics.md §2.7, passed as ``HF0, VF0`` (MoorPy's own Line
  class warm-starts the same way). Those are MoorPy's forces in MoorPy's frame, with the upper end
  as its "fairlead": ``(Fx, Fz)`` if B is above A, else ``(Fx, w L0 - Fz)``.
"""

from __future__ import annotations

import contextlib
import math
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
import pytest

moorpy = pytest.importorskip("moorpy")
from moorpy.Catenary import catenary as moorpy_catenary  # noqa: E402
from moorpy.helpers import CatenaryError  # noqa: E402

FloatArray = npt.NDArray[np.float64]

G = 9.81
"""Gravity [m/s^2], as in physics.md §1."""

SEED = 20240611
N_CASES = 200
MIN_COMPARED = 100
MAX_SKIPPED_FRACTION = 0.05
TAUT_FRACTION = 0.5

# Agreement required between cdpr_fast and MoorPy, per force component, relative to the tension
# at B. MoorPy's Tol is an absolute end-point residual [m]; the force error it allows is about
# |K_B| * Tol (K_B = MoorPy's stiffnessB, ~EA/L0 for a taut cable). We pass
# Tol = MOORPY_TOL_PER_M * max(L0, 1 m) = 1e-13 L0: against a 40-digit mpmath solution of the
# same equations, 2000 cases of this distribution gave MoorPy force errors <= 3.5e-10 relative
# (median 2e-13), 30x inside RTOL, with no failure to converge. A tighter Tol (1e-14 L0) is
# below the rounding floor of MoorPy's direct formulas and made 5 % of the cases fall back.
RTOL = 1e-8
MOORPY_TOL_PER_M = 1e-13

# MoorPy evaluates the end-point equations in their direct form (difference of asinh/sqrt), which
# cancels on light taut cables: its attainable relative force accuracy in f64 is about
# eps * EA / (w L0) (measured: the worst case sits at 0.2-0.8 times that estimate). The random
# domain therefore keeps EA <= MAX_EA_OVER_WL * w * L0, i.e. MoorPy's own error <= ~4e-10. Real
# CDPRs sit well inside (R8: 3e4, CoGiRo: 1.3e5). The lighter/stiffer corner cannot be checked
# against MoorPy at 1e-8 at all (MoorPy is the inaccurate one there); it needs an
# extended-precision reference instead.
MAX_EA_OVER_WL = 2e6

# Reference values of physics.md §6, item 5.
REF_INVERSE = {"x": 8.0, "z": -3.0, "l0": 9.0, "weight": 0.5 * G, "ea": 1e5}
REF_INVERSE_F = (32.68390866, 8.37962968)
REF_INVERSE_ATOL = 6e-9  # the reference is printed to 8 decimals (rounding <= 5e-9 N)
REF_TAUT = {
    "x": 246.22420940032947,
    "z": 263.55766330843164,
    "l0": 360.63566262396927,
    "weight": 3.08735,
    "ea": 7e8,
}
REF_TAUT_FX = 58377.241423
REF_TAUT_FZ_UPPER = 63044.412956
REF_TAUT_FZ_LOWER = 61931.004443


@dataclass(frozen=True, kw_only=True)
class MoorPySolution:
    """One MoorPy inverse solve, mapped to the cdpr_fast convention (physics.md §1).

    Attributes
    ----------
    fx, fz : float
        Force of the platform on the cable at B [N] (NaN if not converged).
    fx_a, fz_a : float
        Force of the line on end A as returned by MoorPy [N]; should equal ``(fx, fz - w L0)``.
    stiffness_b : numpy.ndarray or None
        MoorPy's 2x2 ``stiffnessB`` [N/m] of the accepted solve.
    profile_types : tuple of int
        ``info["ProfileType"]`` of every attempt, in order.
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
def _no_breakpoints() -> Iterator[None]:
    """Turn MoorPy's ``breakpoint()`` calls on bad input into an exception instead of a hang."""
    saved = sys.breakpointhook
    sys.breakpointhook = _refuse_breakpoint
    try:
        yield
    finally:
        sys.breakpointhook = saved


def straight_cable_start(
    x: float, z: float, l0: float, weight: float, ea: float
) -> tuple[float, float]:
    """Straight elastic cable start of physics.md §2.7, as ``(Fx, Fz)`` at B [N]."""
    chord = math.hypot(x, z)
    tau0 = max(ea * (chord / l0 - 1.0), weight * l0)
    return tau0 * x / chord, tau0 * z / chord + 0.5 * weight * l0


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
        Forces in the cdpr_fast convention; ``converged`` is False (and the forces NaN) if every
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
            with _no_breakpoints():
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


def endpoint_direct(
    fx: FloatArray, fz: FloatArray, l0: FloatArray, weight: FloatArray, ea: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """End point of B for the force at B, physics.md §2.2 (direct asinh form, w > 0).

    Used only to check the harness's sign mapping on the MoorPy output, inside the random domain
    where the direct form is accurate to ~1e-12 of the chord.
    """
    fa = fz - weight * l0
    tau_b = np.hypot(fx, fz)
    tau_a = np.hypot(fx, fa)
    x = fx * l0 / ea + fx / weight * (np.arcsinh(fz / fx) - np.arcsinh(fa / fx))
    z = fz * l0 / ea - weight * l0**2 / (2.0 * ea) + l0 * (fz + fa) / (tau_b + tau_a)
    return x, z


def random_cases(n: int, seed: int) -> dict[str, FloatArray]:
    """Random fully suspended single-cable cases over CDPR ranges.

    Chord 0.5-50 m at an elevation of B over A uniform in [-80, 80] deg (B above and below A;
    the near-vertical range, where MoorPy switches to its vertical-line approximation, is left
    out), w 1e-3-50 N/m; half taut (L0 = chord / (1 + e), strain e 1e-6-1e-2), half sagging
    (L0 = chord (1 + s), slack ratio s 1e-4-0.2); EA 1e3-1e8 N, capped at MAX_EA_OVER_WL w L0
    (see its comment). All log-uniform except the angle.

    Parameters
    ----------
    n : int
        Number of cases.
    seed : int
        Seed of ``numpy.random.default_rng``.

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
    ea_hi = np.clip(MAX_EA_OVER_WL * weight * l0, 1e3 * (1.0 + 1e-12), 1e8)
    ea = log_uniform(1e3, ea_hi)
    return {
        "x": chord * np.cos(elevation),
        "z": chord * np.sin(elevation),
        "l0": l0,
        "weight": weight,
        "ea": ea,
    }


@pytest.fixture(scope="module")
def cases() -> dict[str, FloatArray]:
    """Return the random cases shared by the tests of this module."""
    return random_cases(N_CASES, SEED)


@pytest.fixture(scope="module")
def moorpy_solutions(cases: dict[str, FloatArray]) -> list[MoorPySolution]:
    """Return MoorPy's solution of every random case (computed once)."""
    return [
        moorpy_solve(*(float(cases[k][i]) for k in ("x", "z", "l0", "weight", "ea")))
        for i in range(N_CASES)
    ]


@pytest.fixture(scope="module")
def cat() -> Any:
    """Import ``cdpr_fast.catenary``; the tests using it skip until the package is built."""
    return pytest.importorskip("cdpr_fast.catenary")


@pytest.mark.parametrize("above", [False, True], ids=["B_below_A", "B_above_A"])
def test_moorpy_reproduces_reference_inverse_case(above: bool) -> None:
    """The harness mapping reproduces physics.md §6 item 5 (and its mirror image)."""
    ref = dict(REF_INVERSE)
    fx_ref, fz_ref = REF_INVERSE_F
    wl = ref["weight"] * ref["l0"]
    if above:
        # The same cable seen from its other end: B' = A, so Fz' = -F_a = w L0 - Fz.
        ref["z"] = -ref["z"]
        fz_ref = wl - fz_ref
    sol = moorpy_solve(ref["x"], ref["z"], ref["l0"], ref["weight"], ref["ea"])
    assert sol.converged, sol.profile_types
    assert sol.profile_types[-1] == 1
    assert sol.fx == pytest.approx(fx_ref, abs=REF_INVERSE_ATOL)
    assert sol.fz == pytest.approx(fz_ref, abs=REF_INVERSE_ATOL)
    # End A: same horizontal force, vertical F_a = Fz - w L0.
    assert sol.fx_a == pytest.approx(sol.fx, rel=1e-14)
    assert sol.fz_a == pytest.approx(sol.fz - wl, abs=1e-12 * wl)


def test_moorpy_reproduces_near_taut_reference_rejecting_fallback() -> None:
    """The near-taut stress case: MoorPy's straight-spring fallback is rejected, not accepted.

    MoorPy 1.3.0's cold start fails here and returns ProfileType -1 (Fx = 56804.57 N, 2.7 % low);
    the harness rejects it and the warm-started retry gives the catenary solution.
    """
    sol = moorpy_solve(**REF_TAUT)
    assert sol.converged, sol.profile_types
    assert all(p == 1 or p < 0 for p in sol.profile_types)
    tension = math.hypot(REF_TAUT_FX, REF_TAUT_FZ_UPPER)
    # B (the upper end) is above A: Fz is the vertical force at the upper end, -F_a the lower.
    assert sol.fx == pytest.approx(REF_TAUT_FX, abs=RTOL * tension)
    assert sol.fz == pytest.approx(REF_TAUT_FZ_UPPER, abs=RTOL * tension)
    assert sol.fz_a == pytest.approx(REF_TAUT_FZ_LOWER, abs=RTOL * tension)


def test_moorpy_harness_mapping_on_random_cases(
    cases: dict[str, FloatArray], moorpy_solutions: list[MoorPySolution]
) -> None:
    """MoorPy converges on the random domain and its mapped forces satisfy physics.md §2.2."""
    ok = np.array([s.converged for s in moorpy_solutions])
    assert ok.sum() >= MIN_COMPARED
    assert (~ok).sum() <= MAX_SKIPPED_FRACTION * N_CASES
    fx = np.array([s.fx for s in moorpy_solutions])[ok]
    fz = np.array([s.fz for s in moorpy_solutions])[ok]
    sub = {k: v[ok] for k, v in cases.items()}
    x, z = endpoint_direct(fx, fz, sub["l0"], sub["weight"], sub["ea"])
    chord = np.hypot(sub["x"], sub["z"])
    assert np.all(fx > 0.0)
    np.testing.assert_array_less(np.abs(x - sub["x"]) / chord, 1e-9)
    np.testing.assert_array_less(np.abs(z - sub["z"]) / chord, 1e-9)
    assert np.any(sub["z"] > 0.0), "no case with B above A"
    assert np.any(sub["z"] < 0.0), "no case with B below A"
    assert np.any(sub["l0"] > chord), "no sagging case"
    assert np.any(sub["l0"] < chord), "no taut case"


def test_solve_matches_moorpy_on_random_cases(
    cat: Any, cases: dict[str, FloatArray], moorpy_solutions: list[MoorPySolution]
) -> None:
    """cdpr_fast.catenary.solve agrees with MoorPy to RTOL on every case MoorPy solves."""
    ok = np.array([s.converged for s in moorpy_solutions])
    skipped = int((~ok).sum())
    compared = int(ok.sum())
    assert compared >= MIN_COMPARED, f"only {compared} cases compared ({skipped} skipped)"
    assert skipped <= MAX_SKIPPED_FRACTION * N_CASES, f"MoorPy failed on {skipped}/{N_CASES}"

    sub = {k: v[ok] for k, v in cases.items()}
    res = cat.solve(sub["x"], sub["z"], sub["l0"], sub["weight"], sub["ea"])
    assert np.all(np.asarray(res.success)), np.flatnonzero(~np.asarray(res.success))
    assert np.all(np.asarray(res.status) == 0)

    fx_m = np.array([s.fx for s in moorpy_solutions])[ok]
    fz_m = np.array([s.fz for s in moorpy_solutions])[ok]
    tension = np.hypot(fx_m, fz_m)
    err = np.maximum(np.abs(np.asarray(res.fx) - fx_m), np.abs(np.asarray(res.fz) - fz_m))
    rel = err / tension
    worst = np.argsort(rel)[::-1][:5]
    detail = "; ".join(
        f"rel={rel[i]:.2e} x={sub['x'][i]:.6g} z={sub['z'][i]:.6g} l0={sub['l0'][i]:.6g} "
        f"w={sub['weight'][i]:.3g} ea={sub['ea'][i]:.3g} cdpr=({res.fx[i]:.10g}, {res.fz[i]:.10g}) "
        f"moorpy=({fx_m[i]:.10g}, {fz_m[i]:.10g})"
        for i in worst
    )
    assert rel.max() <= RTOL, f"{int((rel > RTOL).sum())}/{compared} above {RTOL}: {detail}"
    np.testing.assert_allclose(np.asarray(res.tension_platform), tension, rtol=RTOL)


def test_scalar_solve_matches_moorpy_reference(cat: Any) -> None:
    """A scalar call of cdpr_fast reproduces MoorPy on the reference inverse case."""
    sol = moorpy_solve(**REF_INVERSE)
    res = cat.solve(
        REF_INVERSE["x"], REF_INVERSE["z"], REF_INVERSE["l0"], REF_INVERSE["weight"],
        REF_INVERSE["ea"],
    )  # fmt: skip
    assert bool(np.all(res.success))
    tension = math.hypot(sol.fx, sol.fz)
    assert float(res.fx) == pytest.approx(sol.fx, abs=RTOL * tension)
    assert float(res.fz) == pytest.approx(sol.fz, abs=RTOL * tension)
