"""The independent reference implementations of tests/oracles/ checked against the core.

The benchmark (benches/bench_python.py) times cdpr_fast against these oracles and reports
their disagreement; here each is held to a stated tolerance on a few cases, so that a wrong
oracle fails a test instead of skewing a benchmark table. Every tolerance is within ~10x of the
agreement measured when it was set (quoted next to it). The MoorPy harness
(tests/oracles/moorpy_harness.py) is checked against the core by tests/test_catenary_moorpy.py
and tests/test_statics_moorpy.py.
"""

from __future__ import annotations

import cdpr_fast.catenary as cat
import numpy as np
import pytest
from cdpr_fast import dynamics as D
from cdpr_fast import statics as S
from oracles import catenary_scipy as CS
from oracles import dsm_numpy as DN
from oracles import statics_slsqp as SS
from oracles.catenary_scipy import random_cases

G = 9.81
KEYS = ("x", "z", "l0", "weight", "ea")

# --- catenary_scipy --------------------------------------------------------------------------

N_CABLES = 60
CABLE_SEED = 7


@pytest.fixture(scope="module")
def cables() -> dict[str, np.ndarray]:
    """Random cables of the MoorPy comparison's domain, with the core's inverse solution."""
    cases = random_cases(N_CABLES, CABLE_SEED)
    res = cat.solve(*(cases[k] for k in KEYS))
    assert np.all(np.asarray(res.success))
    return {**cases, "fx": np.asarray(res.fx), "fz": np.asarray(res.fz)}


def test_scipy_root_solve_matches_core_solve(cables):
    sol = np.array([CS.solve_root(*(float(cables[k][i]) for k in KEYS)) for i in range(N_CABLES)])
    ok = np.isfinite(sol).all(axis=1)
    # hybr from the straight-cable start stalls on some cases (measured 11 of 60): most converge.
    assert ok.sum() >= 40, ok.sum()
    tension = np.hypot(cables["fx"], cables["fz"])
    err = np.maximum(np.abs(sol[:, 0] - cables["fx"]), np.abs(sol[:, 1] - cables["fz"]))
    # Measured 1.9e-10: hybr finds the root of the rounded direct formulas, which cancel on
    # light taut cables (the core's stable forms do not).
    assert (err[ok] / tension[ok]).max() <= 2e-9


def test_scipy_root_solve_matches_core_on_a_heavy_cable():
    case = {"x": 8.0, "z": -3.0, "l0": 9.0, "weight": 0.5 * G, "ea": 1e5}
    res = cat.solve(**case)
    fx, fz = CS.solve_root(**case)
    tension = float(res.tension_platform)
    # Measured 2.1e-16: no cancellation in the direct formulas for a heavy sagging cable.
    assert abs(fx - float(res.fx)) <= 2e-15 * tension
    assert abs(fz - float(res.fz)) <= 2e-15 * tension


def test_direct_endpoint_reaches_the_span_at_the_core_forces(cables):
    args = (cables["fx"], cables["fz"], cables["l0"], cables["weight"], cables["ea"])
    x, z = CS.endpoint_direct(*args)
    chord = np.hypot(cables["x"], cables["z"])
    err = np.maximum(np.abs(x - cables["x"]), np.abs(z - cables["z"])) / chord
    # Measured 2.2e-13 of the chord: the direct form's cancellation on light taut cables.
    assert err.max() <= 2e-12
    # The math (scalar) branch evaluates the same formulas: measured 1.8e-13 of the chord apart
    # (math.asinh and np.arcsinh round differently, the difference then cancels).
    scalar = np.array([CS.endpoint_direct(*(float(a[i]) for a in args)) for i in range(N_CABLES)])
    assert (np.abs(scalar[:, 0] - x) / chord).max() <= 2e-12
    assert (np.abs(scalar[:, 1] - z) / chord).max() <= 2e-12


def test_stable_catenary_and_flexibility_match_core_state(cables):
    args = (cables["fx"], cables["fz"], cables["l0"], cables["weight"], cables["ea"])
    ref = cat.state(*args)
    got = CS.elastic_catenary(*args)
    chord = np.hypot(cables["x"], cables["z"])
    endpoint = np.asarray(ref.endpoint)
    # Measured 3.9e-16 of the chord: stable forms on both sides, a few ulps apart.
    assert (np.abs(got["x"] - endpoint[:, 0]) / chord).max() <= 4e-15
    assert (np.abs(got["z"] - endpoint[:, 1]) / chord).max() <= 4e-15
    flex = np.asarray(ref.flexibility)
    scale = np.abs(flex).max(axis=(1, 2))
    for key, (i, j) in {"cxx": (0, 0), "cxz": (0, 1), "czz": (1, 1)}.items():
        # Measured 7.8e-16 of max|C| per cable.
        assert (np.abs(got[key] - flex[:, i, j]) / scale).max() <= 8e-15, key
    dl0 = np.asarray(ref.dendpoint_dl0)
    dl0_scale = np.hypot(dl0[:, 0], dl0[:, 1])
    # Measured 2.2e-16 of |dB/dL0|.
    assert (np.abs(got["dx_dl0"] - dl0[:, 0]) / dl0_scale).max() <= 2e-15
    assert (np.abs(got["dz_dl0"] - dl0[:, 1]) / dl0_scale).max() <= 2e-15
    # Measured 2.2e-16 (one ulp).
    np.testing.assert_allclose(got["tau_b"], ref.tension_platform, rtol=2e-15, atol=0)
    np.testing.assert_allclose(got["tau_a"], ref.tension_exit, rtol=2e-15, atol=0)


# --- statics_slsqp ---------------------------------------------------------------------------

# Poses where no cable sits on a tension_min raised to the knee (KNEE_MARGIN): there SLSQP and
# the core solve the same problem.
SAME_PROBLEM_POSES = [
    ("r8", [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
    ("r8", [0.007, -0.127, 2.383, -0.015, -0.013, -0.008]),
    ("r8", [0.013, -0.528, 1.462, 0.033, -0.048, 0.006]),
    ("cogiro", [0.0, 0.0, 2.0, 0.0, 0.0, 0.0]),
    ("cogiro", [-0.655, -2.533, 2.964, -0.043, 0.036, 0.033]),
    ("cogiro", [2.324, -1.04, 3.598, -0.012, 0.021, -0.016]),
    # FC8, fully constrained: two cables on tension_min = 10 N at each pose (active bounds,
    # not raised to a knee); measured 1.1e-14 in the objective, 7.5e-14 in the tensions.
    ("fc8", [0.0, 0.0, 2.0, 0.0, 0.0, 0.0]),
    ("fc8", [0.3, -0.2, 1.8, 0.05, -0.03, 0.08]),
]

# R8 poses where the core raises a cable's tension_min (1 N) to 1.05 x its knee tension.
KNEE_POSES = [
    [0.031, -0.428, 1.274, -0.017, 0.049, -0.031],
    [0.483, 0.349, 1.182, -0.006, -0.024, -0.045],
]


def _knee_raised(robot, st) -> bool:
    return bool(np.any(st.at_min & (st.tensions > robot.tension_min * (1.0 + 1e-9))))


@pytest.mark.parametrize(("name", "pose"), SAME_PROBLEM_POSES)
def test_slsqp_statics_matches_inverse_statics(robots, name, pose):
    robot = robots[name]
    st = S.inverse_statics(robot, pose)
    assert not _knee_raised(robot, st)
    sol = SS.SlsqpInverse(robot, pose).solve()
    assert sol.solved, (sol.nit, sol.max_violation)
    # Measured 5.1e-15: both reach the same optimum of sum tau_B^2.
    objective = float(np.sum(sol.tensions**2))
    assert objective == pytest.approx(float(np.sum(st.tensions**2)), rel=5e-14)
    # Measured 3.3e-8: SLSQP stops on ftol (1e-11) of the objective, which is quadratic in the
    # tensions at the optimum, so the tensions are only as good as its square root.
    np.testing.assert_allclose(sol.tensions, st.tensions, rtol=3e-7, atol=0)
    np.testing.assert_allclose(sol.tensions_exit, st.tensions_exit, rtol=3e-7, atol=0)
    # Measured 2.4e-10 m, from the same tension error through dL0/dtau.
    np.testing.assert_allclose(sol.unstrained_lengths, st.unstrained_lengths, rtol=0, atol=3e-9)


@pytest.mark.parametrize("pose", KNEE_POSES)
def test_slsqp_statics_goes_below_the_raised_knee_bound(r8, pose):
    """Where the core's raised bound is active SLSQP (bound as given) finds a lower optimum."""
    st = S.inverse_statics(r8, pose)
    assert _knee_raised(r8, st)
    sol = SS.SlsqpInverse(r8, pose).solve()
    assert sol.solved, (sol.nit, sol.max_violation)
    # Measured 4.0e-4 and 3.7e-6 below the core's objective, with a lower lowest tension.
    assert float(np.sum(sol.tensions**2)) < float(np.sum(st.tensions**2))
    assert sol.tensions.min() < st.tensions.min()
    assert sol.tensions.min() >= r8.tension_min.min() * (1.0 - 1e-8)


# --- dsm_numpy -------------------------------------------------------------------------------

DSM_HZ = np.array([0.0, 0.37, 1.3, 2.9, 4.1, 6.6, 9.5, 15.0])
"""Frequencies [Hz] of the matrix and count checks (CoGiRo's 4.1 Hz sits 0.04 from a pole)."""


@pytest.mark.parametrize("name", ["r8", "cogiro"])
def test_numpy_dsm_matrix_equals_core_dynamic_stiffness(robots, home_statics, name):
    robot, st = robots[name], home_statics[name]
    omega = 2.0 * np.pi * DSM_HZ
    k = D.dynamic_stiffness(robot, st, omega)
    assert np.abs(k.imag).max() == 0.0
    ref = DN.NumpyDsm(robot, st)
    err = np.abs(ref.undamped(omega) - k.real).max(axis=(1, 2)) / np.abs(k.real).max(axis=(1, 2))
    # Measured 2.4e-13 (CoGiRo, 4.1 Hz, an omega_bar 0.04 from n pi; the NumPy formulas lose
    # ~eps/distance there), 1e-15 elsewhere.
    assert err.max() <= 2e-12, err
    # Same formulas, rounded in another order: measured 2.2e-16 kg m (entries up to 91 kg).
    np.testing.assert_allclose(ref.mass, D.mass_matrix(robot, st), rtol=0, atol=2e-15)
    params = D.dsm_core(robot, st).cable_parameters()
    for key in ("lambda2", "tension", "effective_length", "chord"):
        # Measured 6.7e-16 relative.
        np.testing.assert_allclose(getattr(ref, key), params[key], rtol=5e-15, atol=0)


@pytest.mark.parametrize("name", ["r8", "cogiro"])
def test_numpy_counts_equal_core_counts(robots, home_statics, name):
    robot, st = robots[name], home_statics[name]
    core = D.dsm_core(robot, st)
    ref = DN.NumpyDsm(robot, st)
    # Integers, so exactly: the listed frequencies and a dense grid crossing many cable poles
    # (measured: no mismatch at 4000 frequencies up to 20 Hz, J up to 132).
    for hz in (DSM_HZ, np.linspace(0.01, 20.0, 2000)):
        omega = 2.0 * np.pi * hz
        j0, sturm = core.counts(omega)
        j0_ref, sturm_ref = ref.counts(omega)
        np.testing.assert_array_equal(j0_ref, j0)
        np.testing.assert_array_equal(sturm_ref, sturm)


@pytest.mark.parametrize("name", ["r8", "cogiro"])
def test_numpy_wittrick_williams_search_equals_core_frequencies(robots, home_statics, name):
    robot, st = robots[name], home_statics[name]
    rtol = 1e-10
    f = D.natural_frequencies(robot, st, n_modes=12, rtol=rtol).frequencies
    f_ref = DN.NumpyDsm(robot, st).natural_frequencies(12, rtol)
    # Both bisect brackets to rtol, so their midpoints differ by at most ~rtol each way
    # (measured 6.4e-11).
    np.testing.assert_allclose(f_ref, f, rtol=2 * rtol, atol=0)
