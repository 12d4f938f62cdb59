"""Physics and API checks of cdpr_fast.catenary (docs/catenary.md, docs/references.md)."""

from __future__ import annotations

import warnings

import cdpr_fast.catenary as cat
import mpmath
import numpy as np
import pytest
from cdpr_fast.errors import (
    STATUS_INVALID_INPUT,
    STATUS_OK,
    ConvergenceError,
    DegenerateConfigurationError,
    InvalidInputError,
    InvalidInputWarning,
    SlackCableError,
)
from hypothesis import assume, given, settings
from hypothesis import strategies as st

G = 9.81


def random_cases(n: int, seed: int) -> dict[str, np.ndarray]:
    """Random CDPR-range cables and end forces.

    Spans 0.2–50 m, w 1e-4–50 N/m, EA 1e3–1e8 N, sag ratios w l0/τ 1e-6–0.3, rising and
    falling cables and 10 % near-vertical ones; strains kept in 1e-6–5 % (real cables).
    """
    rng = np.random.default_rng(seed)
    out: dict[str, list[float]] = {k: [] for k in ("fx", "fz", "l0", "w", "ea")}
    while len(out["fx"]) < n:
        l0 = 10 ** rng.uniform(np.log10(0.2), np.log10(50))
        w = 10 ** rng.uniform(-4, np.log10(50))
        ea = 10 ** rng.uniform(3, 8)
        sag = 10 ** rng.uniform(-6, np.log10(0.3))
        tau = w * l0 / sag
        if rng.uniform() < 0.1:
            ang = rng.choice([-1, 1]) * rng.uniform(1.55, 1.5707)
        else:
            ang = rng.uniform(-1.45, 1.45)
        fx, fz = tau * np.cos(ang), tau * np.sin(ang) + 0.5 * w * l0
        strain = max(np.hypot(fx, fz), np.hypot(fx, fz - w * l0)) / ea
        if not 1e-6 <= strain < 0.05:
            continue
        for k, v in zip(("fx", "fz", "l0", "w", "ea"), (fx, fz, l0, w, ea), strict=True):
            out[k].append(v)
    return {k: np.array(v) for k, v in out.items()}


def endpoint_mp(fx, fz, l0, w, ea):
    """Irvine's direct formulas (docs/catenary.md#end-point) in 60-digit arithmetic."""
    fa = fz - w * l0
    tb = mpmath.sqrt(fx**2 + fz**2)
    ta = mpmath.sqrt(fx**2 + fa**2)
    x = fx * l0 / ea + fx / w * (mpmath.asinh(fz / fx) - mpmath.asinh(fa / fx))
    z = fz * l0 / ea - w * l0**2 / (2 * ea) + (tb - ta) / w
    return x, z


# --- reference values (docs/references.md#single-cable-reference-table) ------------------

REFERENCE = [
    # fx, fz, l0, rho, ea, x_B, z_B, c_xx, c_xz, c_zz (as printed there)
    (100, -30, 10, 0.5, 1e5, 8.76758929, -4.70843271, 0.0198283342, 0.0353384817, 0.0679475588),
    (100, 20, 10, 0.5, 1e5, 9.90300729, -0.43952894, 0.0021730988, 0.0041345730, 0.0969569741),
    (5, -200, 3, 0.1, 2e5, 0.07450562, -3.00209859, 0.0148919608, 0.0003692207, 2.41635884e-5),
    (500, -500, 4, 1e-6, 2e5, 2.83842707, -2.83842718, 0.0028484272, 0.0028284271, 0.0028484270),
]


@pytest.mark.parametrize("case", REFERENCE)
def test_reference_endpoint_and_flexibility(case):
    fx, fz, l0, rho, ea, xb, zb, cxx, cxz, czz = case
    x, z = cat.endpoint(fx, fz, l0, rho * G, ea)
    # The table prints 8 decimals for lengths, 10 significant digits for flexibilities.
    assert abs(x - xb) <= 5.1e-9 and abs(z - zb) <= 5.1e-9
    c, _ = cat.flexibility(fx, fz, l0, rho * G, ea)
    np.testing.assert_allclose(c, [[cxx, cxz], [cxz, czz]], rtol=2.5e-8, atol=0)


def test_reference_inverse_and_near_taut_case():
    r = cat.solve(8.0, -3.0, 9.0, 0.5 * G, 1e5)
    # printed to 8 decimals
    np.testing.assert_allclose([r.fx, r.fz], [32.68390866, 8.37962968], rtol=0, atol=5.1e-9)
    assert r.success and r.iterations <= 8
    # A mooring library pins its straight-spring fallback (2.7 % off) on this case.
    xu, zu = 246.22420940032947, 263.55766330843164
    r = cat.solve(xu, -zu, 360.63566262396927, 3.08735, 7e8)
    # printed to 6 decimals
    np.testing.assert_allclose(r.fx, 58377.241423, rtol=0, atol=5.1e-7)
    np.testing.assert_allclose(-r.fz, 61931.004443, rtol=0, atol=5.1e-7)  # lower end (B)
    fz_a = r.fz - 3.08735 * 360.63566262396927
    np.testing.assert_allclose(-fz_a, 63044.412956, rtol=0, atol=5.1e-7)


# --- against high-precision direct formulas -----------------------------------------------


def test_stable_forms_match_direct_formulas_in_high_precision():
    c = random_cases(300, seed=1)
    x, z = cat.endpoint(c["fx"], c["fz"], c["l0"], c["w"], c["ea"])
    with mpmath.workdps(60):
        for i in range(300):
            args = [mpmath.mpf(float(c[k][i])) for k in ("fx", "fz", "l0", "w", "ea")]
            xm, zm = endpoint_mp(*args)
            # f64 evaluation of sums of terms of size ~l0: a few ulps of l0.
            tol = 8 * np.finfo(float).eps * (c["l0"][i] + abs(float(xm)) + abs(float(zm)))
            assert abs(x[i] - float(xm)) <= tol
            assert abs(z[i] - float(zm)) <= tol


def test_flexibility_matches_high_precision_central_differences():
    """Every entry of C and dB/dL0 to 1e-7 relative (far better in practice)."""
    c = random_cases(200, seed=2)
    cf, dl = cat.flexibility(c["fx"], c["fz"], c["l0"], c["w"], c["ea"])
    worst = 0.0
    with mpmath.workdps(60):
        for i in range(200):
            fx, fz, l0, w, ea = (mpmath.mpf(float(c[k][i])) for k in ("fx", "fz", "l0", "w", "ea"))
            h = mpmath.mpf(10) ** -20 * mpmath.sqrt(fx**2 + fz**2)
            dfx = [
                (a - b) / (2 * h)
                for a, b in zip(
                    endpoint_mp(fx + h, fz, l0, w, ea),
                    endpoint_mp(fx - h, fz, l0, w, ea),
                    strict=True,
                )
            ]
            dfz = [
                (a - b) / (2 * h)
                for a, b in zip(
                    endpoint_mp(fx, fz + h, l0, w, ea),
                    endpoint_mp(fx, fz - h, l0, w, ea),
                    strict=True,
                )
            ]
            hl = mpmath.mpf(10) ** -20 * l0
            dl0 = [
                (a - b) / (2 * hl)
                for a, b in zip(
                    endpoint_mp(fx, fz, l0 + hl, w, ea),
                    endpoint_mp(fx, fz, l0 - hl, w, ea),
                    strict=True,
                )
            ]
            fd = np.array([[float(dfx[0]), float(dfz[0])], [float(dfx[1]), float(dfz[1])]])
            err = np.abs(fd - cf[i]) / np.abs(fd)
            worst = max(worst, float(err.max()))
            np.testing.assert_allclose(dl[i], [float(v) for v in dl0], rtol=1e-7, atol=0)
    assert worst <= 1e-7, worst
    np.testing.assert_array_equal(cf[:, 0, 1], cf[:, 1, 0])


# --- round trip, limits --------------------------------------------------------------------


def test_round_trip_force_endpoint_force():
    c = random_cases(20_000, seed=3)
    x, z = cat.endpoint(c["fx"], c["fz"], c["l0"], c["w"], c["ea"])
    r = cat.solve(x, z, c["l0"], c["w"], c["ea"])
    assert r.success.all()
    tau = np.maximum(np.hypot(c["fx"], c["fz"]), c["w"] * c["l0"])
    err = np.hypot(r.fx - c["fx"], r.fz - c["fz"]) / tau
    # Conditioning: a position known to ~eps·l gives forces to ~eps·EA/τ relative.
    strain = np.maximum(r.tension_platform, r.tension_exit) / c["ea"]
    tol = np.maximum(1e-10, 64 * np.finfo(float).eps / strain)
    assert (err <= tol).all(), err.max()
    assert (err[strain > 1e-4] <= 1e-10).all()
    assert r.iterations.max() <= 20


def test_massless_limit_is_the_straight_spring():
    a = np.array([0.0, 0.0, 3.0])
    b = np.array([1.2, -0.5, 1.0])
    ea, l0 = 1e5, 2.3
    k, f = cat.stiffness(a, b, l0, 0.0, ea)
    d = b - a
    ell = np.linalg.norm(d)
    e = d / ell
    tau = ea * (ell / l0 - 1)
    expect = ea / l0 * np.outer(e, e) + tau / ell * (np.eye(3) - np.outer(e, e))
    np.testing.assert_allclose(k, expect, rtol=1e-12, atol=1e-12 * ea / l0)
    np.testing.assert_allclose(f, tau * e, rtol=1e-12)
    # And a very light cable is within O(w l0/τ) of it.
    k2, _ = cat.stiffness(a, b, l0, 1e-9, ea)
    np.testing.assert_allclose(k2, expect, rtol=1e-8, atol=1e-8 * ea / l0)


def test_vertical_cable():
    a = np.array([0.3, 0.2, 3.0])
    b = np.array([0.3, 0.2, 1.0])
    w, ea, l0 = 2.0, 1e4, 1.99
    k, f = cat.stiffness(a, b, l0, w, ea)
    tau_b = ea * (2.0 / l0 - 1) - 0.5 * w * l0
    np.testing.assert_allclose(f, [0, 0, -tau_b], rtol=1e-12, atol=1e-12)
    assert k[0, 0] == pytest.approx(k[1, 1], rel=1e-14)
    tau_a = tau_b + w * l0
    p = np.log(tau_a / tau_b) / w
    assert k[0, 0] == pytest.approx(1 / (l0 / ea + p), rel=1e-12)
    assert k[2, 2] == pytest.approx(ea / l0, rel=1e-12)
    # Almost vertical: continuous.
    k3, _ = cat.stiffness(a, b + np.array([1e-9, 0, 0]), l0, w, ea)
    np.testing.assert_allclose(k3, k, rtol=1e-6, atol=1e-6 * k[2, 2])


def test_inextensible_and_parabolic_limits():
    w, l0 = 2.0, 10.0
    for h in (1.0, 10.0, 100.0, 1e4):
        span = 2 * h / w * np.arcsinh(w * l0 / (2 * h))
        r = cat.solve(span, 0.0, l0, w, 1e30)
        assert float(r.fx) == pytest.approx(h, rel=1e-8)
        mid = cat.profile(r.fx, r.fz, l0, w, 1e30, n=3)[1]
        sag = h / w * (np.cosh(w * span / (2 * h)) - 1)
        assert -mid[1] == pytest.approx(sag, rel=1e-8)
        if h >= 100:  # shallow: d = w l²/(8H) to O((d/l)²)
            assert -mid[1] == pytest.approx(w * span**2 / (8 * h), rel=3 * (sag / span) ** 2)


def test_cable_longer_than_chord_is_tensioned_by_its_weight():
    r = cat.solve([8.0, 8.0, 0.5, 10.0], [-3.0, 3.0, -6.0, 0.0], 12.0, 1.0, 1e6)
    assert r.success.all() and (r.fx > 0).all() and (r.tension_platform > 0).all()
    x, _ = cat.endpoint(r.fx, r.fz, 12.0, 1.0, 1e6)
    np.testing.assert_allclose(x, [8.0, 8.0, 0.5, 10.0], atol=1e-11)


def test_profile_ends_at_endpoint_and_strained_length():
    fx, fz, l0, w, ea = 40.0, -5.0, 9.0, 4.9, 1e4
    pts = cat.profile(fx, fz, l0, w, ea, n=2001)
    x, z = cat.endpoint(fx, fz, l0, w, ea)
    np.testing.assert_allclose(pts[0], [0, 0], atol=0)
    np.testing.assert_allclose(pts[-1], [x, z], rtol=1e-15)
    arc = np.sum(np.hypot(*np.diff(pts, axis=0).T))
    s = cat.state(fx, fz, l0, w, ea).strained_length
    assert arc == pytest.approx(s, rel=1e-6)  # polyline of 2000 chords: O(1/n²)
    assert s > l0


def test_profile_between_runs_from_a_to_b():
    a = np.array([[-2.0, -1.8, 3.0], [2.0, 1.8, 3.0]])
    b = np.array([[-0.15, -0.15, 1.15], [0.15, 0.15, 1.15]])
    pts = cat.profile_between(a, b, 2.5, 0.1 * G, 1e5, n=21)
    assert pts.shape == (2, 21, 3)
    np.testing.assert_allclose(pts[:, 0], a, atol=1e-14)
    np.testing.assert_allclose(pts[:, -1], b, atol=1e-12)


# --- batch behaviour -------------------------------------------------------------------------


def test_batch_results_do_not_depend_on_threads():
    c = random_cases(3000, seed=4)
    x, z = cat.endpoint(c["fx"], c["fz"], c["l0"], c["w"], c["ea"])
    r1 = cat.solve(x, z, c["l0"], c["w"], c["ea"], parallel=False)
    r2 = cat.solve(x, z, c["l0"], c["w"], c["ea"], parallel=True)
    r3 = cat.solve(x, z, c["l0"], c["w"], c["ea"], threads=3)
    for r in (r2, r3):
        np.testing.assert_array_equal(r.fx, r1.fx)
        np.testing.assert_array_equal(r.fz, r1.fz)
        np.testing.assert_array_equal(r.iterations, r1.iterations)


def test_batch_keeps_good_items_and_warns_once():
    x = np.array([8.0, np.nan, 8.0, 8.0, 8.0])
    l0 = np.array([9.0, 9.0, -1.0, 9.0, 9.0])
    z = np.array([-3.0, -3.0, -3.0, -3.0, np.inf])
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        r = cat.solve(x, z, l0, 0.5 * G, 1e5)
    assert len(rec) == 1 and issubclass(rec[0].category, InvalidInputWarning)
    assert "3 of 5" in str(rec[0].message)
    np.testing.assert_array_equal(r.status, [STATUS_OK, STATUS_INVALID_INPUT, 1, STATUS_OK, 1])
    assert np.isnan(r.fx[1]) and np.isnan(r.fx[2])
    np.testing.assert_allclose(r.fx[[0, 3]], 32.68390866, rtol=0, atol=5.1e-9)


def test_broadcasting_shapes():
    r = cat.solve(np.linspace(1, 5, 4)[:, None], [-1.0, -2.0, -3.0], 6.0, 1.0, 1e5)
    assert r.fx.shape == (4, 3)
    c, d = cat.flexibility(np.full((2, 5), 10.0), -3.0, 4.0, 1.0, 1e5)
    assert c.shape == (2, 5, 2, 2) and d.shape == (2, 5, 2)
    k, f = cat.stiffness(np.zeros((7, 3)), [1.0, 0.5, -2.0], np.full(7, 2.0), 0.5, 1e5)
    assert k.shape == (7, 3, 3) and f.shape == (7, 3)
    assert cat.profile(10.0, -3.0, [4.0, 5.0], 1.0, 1e5, n=5).shape == (2, 5, 2)


# --- bad input -----------------------------------------------------------------------------

GOOD_SOLVE = {"x": 8.0, "z": -3.0, "l0": 9.0, "weight": 4.9, "ea": 1e5}
GOOD_STATE = {"fx": 30.0, "fz": 8.0, "l0": 9.0, "weight": 4.9, "ea": 1e5}
BAD = {
    "x": [np.nan, np.inf, -1.0, "a"],
    "z": [np.nan, -np.inf, "a"],
    "fx": [np.nan, np.inf, -1.0, "a"],
    "fz": [np.nan, np.inf, "a"],
    "l0": [np.nan, np.inf, 0.0, -1.0, "a"],
    "weight": [np.nan, np.inf, -0.1, "a"],
    "ea": [np.nan, np.inf, 0.0, -1e5, "a", 1j],
}


@pytest.mark.parametrize(("field", "value"), [(k, v) for k in GOOD_SOLVE for v in BAD[k]], ids=str)
def test_solve_bad_scalar_input_names_the_argument(field, value):
    args = {**GOOD_SOLVE, field: value}
    with pytest.raises(InvalidInputError, match=field) as ei:
        cat.solve(**args)
    assert ei.value.field == field


@pytest.mark.parametrize(("field", "value"), [(k, v) for k in GOOD_STATE for v in BAD[k]], ids=str)
def test_state_bad_scalar_input_names_the_argument(field, value):
    args = {**GOOD_STATE, field: value}
    for fn in (cat.endpoint, cat.flexibility, cat.state):
        with pytest.raises(InvalidInputError, match=field) as ei:
            fn(**args)
        assert ei.value.field == field


def test_other_scalar_failures_raise_typed_errors():
    with pytest.raises(InvalidInputError, match="coincident"):
        cat.solve(0.0, 0.0, 1.0, 1.0, 1e5)
    with pytest.raises(InvalidInputError, match="coincident"):
        cat.stiffness([1.0, 2.0, 3.0], [1.0, 2.0, 3.0], 1.0, 1.0, 1e5)
    with pytest.raises(SlackCableError):
        cat.solve(3.0, -4.0, 5.0, 0.0, 1e5)  # weightless and not shorter than the chord
    with pytest.raises(DegenerateConfigurationError):
        cat.solve(0.0, -2.0, 3.0, 1.0, 1e5)  # vertical and folded
    with pytest.raises(ConvergenceError) as ei:
        cat.solve(8.0, -3.0, 9.0, 4.9, 1e5, max_iter=1)
    assert ei.value.iterations == 1 and ei.value.residual > 0
    with pytest.raises(InvalidInputError, match="fx"):
        cat.endpoint(0.0, 1.0, 1.0, 2.0, 1e5)  # vertical with a slack point
    with pytest.raises(InvalidInputError, match="shape"):
        cat.stiffness([1.0, 2.0], [0.0, 0.0, 0.0], 1.0, 1.0, 1e5)
    with pytest.raises(InvalidInputError, match="broadcast"):
        cat.solve([1.0, 2.0], [1.0, 2.0, 3.0], 1.0, 1.0, 1e5)
    with pytest.raises(InvalidInputError, match="n"):
        cat.profile(1.0, 1.0, 1.0, 1.0, 1e5, n=1)


# --- property tests ------------------------------------------------------------------------

forces = st.tuples(
    st.floats(1e-2, 1e4),  # tension at B [N]
    st.floats(-1.5, 1.5),  # direction at B [rad]
    st.floats(0.2, 50.0),  # l0 [m]
    st.floats(0.0, 50.0),  # w [N/m]
    st.floats(1e3, 1e8),  # EA [N]
)


@settings(max_examples=300, deadline=None)
@given(forces)
def test_property_round_trip_and_positive_definite_flexibility(case):
    tau, ang, l0, w, ea = case
    fx, fz = tau * np.cos(ang), tau * np.sin(ang)
    assume(max(tau, np.hypot(fx, fz - w * l0)) / ea <= 0.05)  # the elastic range of cables
    x, z = cat.endpoint(fx, fz, l0, w, ea)
    c, _ = cat.flexibility(fx, fz, l0, w, ea)
    assert np.all(np.linalg.eigvalsh(c) > 0)
    r = cat.solve(x, z, l0, w, ea)
    strain = max(float(r.tension_platform), float(r.tension_exit)) / ea
    tol = max(1e-9, 64 * np.finfo(float).eps / strain)
    assert np.hypot(r.fx - fx, r.fz - fz) <= tol * max(tau, w * l0)


@settings(max_examples=200, deadline=None)
@given(st.floats(0.3, 20), st.floats(-1.4, 1.4), st.floats(1e-3, 20), st.floats(1e3, 1e7))
def test_property_longer_cable_pulls_less_horizontally(span, ang, w, ea):
    # The horizontal force falls monotonically with l0 (the tension at B need not: a heavy,
    # steep cable that gets longer hangs deeper and B carries more of its weight).
    x, z = span * np.cos(ang), span * np.sin(ang)
    r = cat.solve(x, z, [0.99 * span, 1.0 * span, 1.05 * span], w, ea)
    assert r.success.all()
    assert r.fx[0] > r.fx[1] > r.fx[2]
