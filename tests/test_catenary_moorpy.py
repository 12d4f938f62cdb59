"""Cross-check of the inverse elastic-catenary solve against MoorPy (docs/references.md).

MoorPy (a mooring-line library, test extra) is called as a black box through the harness
tests/oracles/moorpy_harness.py, the only place that knows its conventions (see its docstring):
no seabed, ``(Fx, Fz) = -(fBH, fBV)``, only a converged fully suspended profile (ProfileType 1)
accepted, a cold start then one retry from the straight elastic cable
(docs/catenary.md#starting-force), ``Tol = MOORPY_TOL_PER_M * max(L0, 1 m)``. The random cases
are ``oracles.catenary_scipy.random_cases`` (EA capped at ``MAX_EA_OVER_WL`` w L0, where MoorPy's
direct formulas stay accurate).
"""

from __future__ import annotations

import math

import cdpr_fast.catenary as cat
import numpy as np
import numpy.typing as npt
import pytest
from oracles.catenary_scipy import endpoint_direct, random_cases
from oracles.moorpy_harness import MoorPySolution, moorpy_solve

FloatArray = npt.NDArray[np.float64]

G = 9.81
"""Gravity [m/s^2], as in docs/conventions.md#frames."""

SEED = 20240611
N_CASES = 200
MIN_COMPARED = 100
MAX_SKIPPED_FRACTION = 0.05

# Agreement required between cdpr_fast and MoorPy, per force component, relative to the tension
# at B. The harness's Tol = MOORPY_TOL_PER_M * max(L0, 1 m) = 1e-13 L0 (an absolute end-point
# residual [m]) gave, against a 40-digit mpmath solution of the same equations on 2000 cases of
# this distribution, MoorPy force errors <= 3.5e-10 relative (median 2e-13), 30x inside RTOL,
# with no failure to converge (oracles.moorpy_harness.MOORPY_TOL_PER_M); the cap on EA/(w L0)
# keeps MoorPy's own cancellation error <= ~4e-10 (oracles.catenary_scipy.MAX_EA_OVER_WL).
RTOL = 1e-8

# Reference values of docs/references.md (inverse reference case, near-taut mooring case).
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


@pytest.mark.parametrize("above", [False, True], ids=["B_below_A", "B_above_A"])
def test_moorpy_reproduces_reference_inverse_case(above: bool) -> None:
    """The harness mapping reproduces docs/references.md#inverse-reference-case (and its mirror)."""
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
    """MoorPy converges on the random domain; its forces satisfy docs/catenary.md#end-point."""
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
    cases: dict[str, FloatArray], moorpy_solutions: list[MoorPySolution]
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


def test_scalar_solve_matches_moorpy_reference() -> None:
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
