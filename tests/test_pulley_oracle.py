"""The swivelling-pulley oracle (tests/oracles/pulley_scipy.py) against its own limits.

The core has no pulley model yet; these tests hold the oracle to what it must reduce to (a fixed
exit point as r -> 0, the closed-form straight cable as w -> 0 and EA -> inf), to the conditions
that define its solutions, and to the consistency of its inverse and forward solves, so that it
can serve as the reference of the core's implementation. Every tolerance is within ~10x of the
value measured when it was set (quoted next to it).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from oracles import catenary_scipy as CS
from oracles import pulley_scipy as P

E_Z = np.array([0.0, 0.0, 1.0])

COGIRO = P.COGIRO_LIKE
R8 = P.R8_LIKE

VERTICAL = (0.0, 0.0, -1.0)
"""Swivel axis of a cable arriving vertically downwards at D."""

TILTED = (-0.6, 0.0, -0.8)
"""Swivel axis of a cable arriving downwards and inwards (towards -x) at D."""

HORIZONTAL = (1.0, 0.0, 0.0)
"""Swivel axis of a cable arriving horizontally along +x at D."""

SPANS = {
    "below-shallow": ((7.5, 5.5, 5.5), (0.5, 0.3, 4.0)),
    "below-steep": ((7.5, 5.5, 5.5), (6.0, 4.0, 0.5)),
    "above-shallow": ((0.0, 0.0, 0.0), (6.0, 3.0, 1.5)),
    "above-steep": ((0.0, 0.0, 0.0), (1.0, -0.5, 6.0)),
}
"""Exit point D and attachment B [m]: B below and above D, steep and shallow chords."""

AXES = {
    "vertical": VERTICAL,
    "tilted": TILTED,
    "horizontal": HORIZONTAL,
    "oblique": (0.3, -0.5, 0.8),
}
"""Swivel axes of the spans' cases."""

W, EA = COGIRO["weight"], COGIRO["ea"]


def _cogiro(axis, tension, radius=None):
    case = dict(COGIRO, radius=COGIRO["radius"] if radius is None else radius)
    return _solve(case, axis, tension)


def _solve(case, axis, tension):
    return P.cable_inverse(
        case["exit_point"],
        axis,
        case["radius"],
        case["attachment"],
        case["weight"],
        case["ea"],
        tension,
    )


def _conditions(sol, attachment, weight):
    """Conditions (i) and (ii) at a solution [rad], computed from its fields."""
    t = sol.tangent
    rel = np.asarray(attachment) - sol.departure
    cross = rel[0] * t[1] - rel[1] * t[0]
    dot = rel[0] * t[0] + rel[1] * t[1]
    plane = math.atan2(abs(cross), dot)  # angle between the horizontal projections of B - A, t
    fa = sol.fz - weight * sol.free_l0
    slope = math.atan2(fa, sol.fx) - math.atan2(t[2], math.hypot(t[0], t[1]))
    return plane, abs(slope)


def _geometry_errors(sol, exit_point, axis, radius, centre=None):
    """|t| - 1, t . (A - C), |A - C| - r, A off the pulley plane [-, m, m, m]."""
    centre = sol.centre if centre is None else centre
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    n = (centre - np.asarray(exit_point)) / radius
    normal = np.cross(a, n)
    arm = sol.departure - centre
    return (
        abs(np.linalg.norm(sol.tangent) - 1.0),
        abs(sol.tangent @ arm),
        abs(np.linalg.norm(arm) - radius),
        abs((sol.departure - np.asarray(exit_point)) @ normal),
    )


# --- sign convention of the catenary ---------------------------------------------------------


def test_cable_leaves_the_exit_point_along_fx_fa():
    # A solved fixed-exit cable, and its first element [0, s] from A: a catenary of length s
    # whose far end carries (fx, fa + w s), the force of the rest of the cable on it. The
    # element points along (fx, fa), fa = fz - w L0: the support pulls the cable at A with
    # -(fx, fa), and (fx, fz) is the force of the platform on the cable at B.
    x, z, l0, w, ea = 8.0, -3.0, 9.0, 5.0, 1e5
    fx, fz = CS.solve_root(x, z, l0, w, ea)
    fa = fz - w * l0
    assert fa < 0.0 < fz  # B pulled up, the cable leaves A downwards: a real distinction
    s = 1e-6 * l0
    xs, zs = CS.endpoint_direct(fx, fa + w * s, s, w, ea)
    angle = math.atan2(zs, xs) - math.atan2(fa, fx)
    # Measured 3.1e-7 rad: the element's own curvature (of order w s / (2 tau_A) = 4.6e-7),
    # against 1.66 rad for (fx, -fa).
    assert abs(angle) <= 1e-6
    # The rest of the cable, [s, L0], with the same force (fx, fz) at B, closes the span.
    xr, zr = CS.endpoint_direct(fx, fz, l0 - s, w, ea)
    # Measured 9.9e-16 m: the direct formulas' rounding.
    assert math.hypot(xs + xr - x, zs + zr - z) <= 1e-14


def test_catenary_endpoint_stable_form_matches_catenary_scipy():
    cases = CS.random_cases(40, 3)
    err = 0.0
    for i in range(40):
        x, z, l0, w, ea = (float(cases[k][i]) for k in ("x", "z", "l0", "weight", "ea"))
        fx, fz = CS.solve_root(x, z, l0, w, ea)
        if not math.isfinite(fx):
            continue
        xb, zb, _, _ = P.catenary_endpoint(fx, fz, l0, w, ea)
        err = max(err, math.hypot(xb - x, zb - z) / math.hypot(x, z))
    # Measured 5.0e-14 of the chord: catenary_scipy's direct forms cancel on light taut cables.
    assert err <= 5e-13


# --- straight cable --------------------------------------------------------------------------

STRAIGHT_CASES = [(span, axis, radius) for span in SPANS for axis in AXES for radius in (0.05, 0.5)]


@pytest.mark.parametrize(("span", "axis", "radius"), STRAIGHT_CASES)
def test_straight_kinematics_is_tangent(span, axis, radius):
    d, b = SPANS[span]
    k = P.straight_kinematics(d, AXES[axis], radius, b)
    g = P.pulley_geometry(d, AXES[axis], radius, k.psi, k.beta)
    chord = np.linalg.norm(np.subtract(b, d))
    # Measured 4.4e-16 of the chord: B = A + l_f t, the cable leaves along the tangent.
    assert np.abs(k.departure + k.free_length * k.tangent - b).max() <= 4e-15 * chord
    # Measured 7.2e-16 m (rounding of points ~10 m from the origin): |t| = 1, t . (A - C) = 0,
    # |A - C| = r, A in the pulley plane.
    assert max(_geometry_errors(k, d, AXES[axis], radius, g["centre"])) <= 5e-15
    # B in the pulley plane (the plane of a and n), and on the side of n.
    a = np.asarray(AXES[axis]) / np.linalg.norm(AXES[axis])
    rel = np.subtract(b, d)
    assert abs(rel @ np.cross(a, g["n"])) <= 2e-15 * chord  # measured 2.4e-16
    assert rel @ g["n"] > 0.0
    assert 0.0 <= k.beta < 2.0 * math.pi


@pytest.mark.parametrize(("span", "axis"), [(s, a) for s in SPANS for a in AXES])
def test_straight_path_is_stationary_over_the_pulley(span, axis):
    # The path D -> A(psi, beta) -> B, r beta + |B - A|, is stationary in beta only where the
    # chord B - A is tangent, and in psi only where B - A lies in the pulley plane. At the
    # closed form it is flat to second order in beta (A slides along the tangent line) and a
    # minimum in psi: d2/dpsi2 = rho^2/l_f + rho sin(beta), rho = r (1 - cos(beta)) the
    # distance of A from the swivel axis (a maximum if n pointed away from B).
    d, b = SPANS[span]
    r = 0.5
    k = P.straight_kinematics(d, AXES[axis], r, b)

    def path(psi, beta):
        g = P.pulley_geometry(d, AXES[axis], r, psi, beta)
        return r * beta + float(np.linalg.norm(np.subtract(b, g["departure"])))

    h = 1e-4
    grad_psi = (path(k.psi + h, k.beta) - path(k.psi - h, k.beta)) / (2 * h)
    grad_beta = (path(k.psi, k.beta + h) - path(k.psi, k.beta - h)) / (2 * h)
    p0 = path(k.psi, k.beta)
    hess_psi = (path(k.psi + h, k.beta) - 2 * p0 + path(k.psi - h, k.beta)) / (h * h)
    rho = r * (1.0 - math.cos(k.beta))
    expected = rho * rho / k.free_length + rho * math.sin(k.beta)
    # Measured 8.4e-10 m/rad (central differences' h^2 error): a wrong psi or beta would
    # leave a gradient of order r = 0.5 m/rad.
    assert max(abs(grad_psi), abs(grad_beta)) <= 5e-9
    # Measured 6.1e-6 relative (rounding of the second difference, ~eps |path| / h^2 / 0.02).
    assert hess_psi == pytest.approx(expected, rel=1e-5)
    assert p0 == pytest.approx(k.free_length + r * k.beta, rel=1e-15)


def test_straight_inverse_lengths_and_force():
    d, b, r = COGIRO["exit_point"], COGIRO["attachment"], COGIRO["radius"]
    tau = 200.0
    s = P.straight_inverse(d, VERTICAL, r, b, EA, tau)
    k = P.straight_kinematics(d, VERTICAL, r, b)
    assert s.total_l0 * (1.0 + tau / EA) == pytest.approx(k.free_length + r * k.beta, rel=1e-15)
    assert np.allclose(s.force_platform, -tau * k.tangent, rtol=0.0, atol=1e-13 * tau)
    assert s.tension_departure == s.tension_platform == tau


def test_degenerate_cases_are_rejected():
    d = (0.0, 0.0, 0.0)
    # B inside the pulley's circle: no tangent.
    with pytest.raises(ValueError, match="inside"):
        P.straight_kinematics(d, VERTICAL, 0.5, (0.5, 0.0, -0.4))
    # B straight below a vertical axis: the cable leaves vertically, its plane is undefined.
    with pytest.raises(ValueError, match="vertical"):
        P.cable_inverse(d, VERTICAL, 0.05, (0.0, 0.0, -3.0), W, EA, 100.0)


# --- catenary over the pulley: limits --------------------------------------------------------

LIMIT_CASES = [(span, axis) for span in SPANS for axis in AXES]


@pytest.mark.parametrize(("span", "axis"), LIMIT_CASES)
@pytest.mark.parametrize("tension", [50.0, 500.0])
def test_vanishing_radius_is_the_fixed_exit_catenary(span, axis, tension):
    d, b = SPANS[span]
    sol = P.cable_inverse(d, AXES[axis], 1e-9, b, W, EA, tension)
    ref = P.fixed_exit_inverse(d, b, W, EA, tension)
    # The reference's forces are catenary_scipy's for its length (its direct forms).
    rel = np.subtract(b, d)
    fx, fz = CS.solve_root(math.hypot(rel[0], rel[1]), float(rel[2]), ref.l0, W, EA)
    # Measured 9.2e-13: the direct forms' rounding, amplified by EA/l on the steep stiff spans.
    assert math.hypot(fx - ref.fx, fz - ref.fz) <= 5e-12 * tension
    # Measured 3.1e-10 (force), 2.8e-11 (tension at A), 4.6e-10 (length), 1.8e-9 m (A): the
    # pulley of 1 nm itself (A - D ~ r beta, the path longer by ~r (beta - sin beta)).
    assert np.abs(sol.force_platform - ref.force_platform).max() <= 1e-9 * tension
    assert abs(sol.tension_departure - ref.tension_exit) <= 1e-10 * tension
    assert abs(sol.total_l0 - ref.l0) <= 1e-9 * ref.l0
    assert np.abs(sol.departure - np.asarray(d)).max() <= 1e-8
    # The pulley's tangent is the fixed-exit cable's direction at D, (fx u + fa e_z) / tau_A.
    u = np.array([rel[0], rel[1], 0.0]) / math.hypot(rel[0], rel[1])
    t_ref = (ref.fx * u + (ref.fz - W * ref.l0) * E_Z) / ref.tension_exit
    assert np.abs(sol.tangent - t_ref).max() <= 1e-9  # measured 3.2e-10


@pytest.mark.parametrize(("span", "axis"), LIMIT_CASES)
@pytest.mark.parametrize("radius", [0.05, 0.5])
def test_massless_stiff_limit_is_the_straight_cable(span, axis, radius):
    d, b = SPANS[span]
    tension = 100.0
    sol = P.cable_inverse(d, AXES[axis], radius, b, 1e-9, 1e12, tension)
    k = P.straight_kinematics(d, AXES[axis], radius, b)
    # Measured 6.9e-11 rad (psi), 4.3e-11 rad (beta), 5.7e-11 m (A), 1.0e-10 (free length),
    # 4.9e-11 (force): the sag (w l / tau ~ 1e-10) and the strain (tau / EA = 1e-10) left.
    dpsi = abs(sol.psi - k.psi)
    assert min(dpsi, abs(dpsi - 2 * math.pi)) <= 5e-10
    assert abs(sol.beta - k.beta) <= 5e-10
    assert np.abs(sol.departure - k.departure).max() <= 5e-10
    assert abs(sol.free_l0 - k.free_length) <= 1e-9 * k.free_length
    s = P.straight_inverse(d, AXES[axis], radius, b, 1e12, tension)
    assert np.abs(sol.force_platform - s.force_platform).max() <= 5e-10 * tension


# --- catenary over the pulley: conditions at the solutions -----------------------------------

ROBOT_CASES = [
    (name, axis, tension)
    for name in ("cogiro", "r8")
    for axis in AXES
    for tension in (50.0, 100.0, 200.0, 500.0)
]


def _robot_solution(name, axis, tension):
    case = COGIRO if name == "cogiro" else R8
    return case, _solve(case, AXES[axis], tension)


def _span_solution(span, axis):
    d, b = SPANS[span]
    case = {"exit_point": d, "attachment": b, "radius": 0.5, "weight": 5.0, "ea": EA}
    return case, _solve(case, AXES[axis], 50.0)


SOLUTIONS = [("robot", c) for c in ROBOT_CASES] + [("span", c) for c in LIMIT_CASES]
"""CoGiRo- and R8-like cables over 50-500 N, and the spans with a heavy cable (5 N/m at 50 N)
over a large pulley (0.5 m)."""


@pytest.mark.parametrize(("kind", "args"), SOLUTIONS)
def test_solution_meets_its_conditions(kind, args):
    case, sol = _robot_solution(*args) if kind == "robot" else _span_solution(*args)
    d, b, r = case["exit_point"], case["attachment"], case["radius"]
    plane, slope = _conditions(sol, b, case["weight"])
    # Measured 7.7e-16 rad (plane) and 3.3e-16 rad (slope): hybr at xtol 1e-13.
    assert plane <= 5e-15
    assert slope <= 5e-15
    # The cable's own direction at A, (fx u + fa e_z) / tau_A, is the pulley's tangent.
    t_h = np.array([sol.tangent[0], sol.tangent[1], 0.0])
    u = t_h / np.linalg.norm(t_h)
    fa = sol.fz - case["weight"] * sol.free_l0
    along = (sol.fx * u + fa * E_Z) / sol.tension_departure
    # Measured 3.3e-16.
    assert np.abs(along - sol.tangent).max() <= 2e-15
    # Measured 8.3e-16 m: |t| = 1, t . (A - C) = 0, |A - C| = r, A in the pulley plane.
    assert max(_geometry_errors(sol, d, AXES[args[1]], r)) <= 5e-15
    # The end point, the tension and the length bookkeeping.
    rel = np.asarray(b) - sol.departure
    xb, zb, _, tau_a = P.catenary_endpoint(sol.fx, sol.fz, sol.free_l0, case["weight"], EA)
    # Measured 5.4e-15 m.
    assert math.hypot(xb - math.hypot(rel[0], rel[1]), zb - rel[2]) <= 3e-14
    assert sol.tension_departure == tau_a
    assert sol.wrapped_l0 == pytest.approx(r * sol.beta / (1.0 + tau_a / EA), rel=1e-15)
    assert sol.total_l0 == sol.free_l0 + sol.wrapped_l0
    assert 0.0 < sol.beta < math.pi


def _plane_normals(sol, axis, exit_point, radius):
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    n = (sol.centre - np.asarray(exit_point)) / radius
    pulley = np.cross(a, n)
    catenary = np.cross(sol.tangent, E_Z)
    return pulley / np.linalg.norm(pulley), catenary / np.linalg.norm(catenary)


@pytest.mark.parametrize("span", SPANS)
def test_vertical_axis_keeps_the_cable_in_the_pulley_plane(span):
    case, sol = _span_solution(span, "vertical")
    d, b, r = case["exit_point"], case["attachment"], case["radius"]
    pulley, catenary = _plane_normals(sol, VERTICAL, d, r)
    # Measured 4.4e-16: a vertical pulley plane is the catenary's plane.
    assert np.linalg.norm(np.cross(pulley, catenary)) <= 4e-15
    # So B is in the pulley plane, which the straight cable's swivel angle already puts it in,
    # however deep the sag.
    k = P.straight_kinematics(d, VERTICAL, r, b)
    # Measured 0 rad (psi stays at its start).
    assert abs(sol.psi - k.psi) <= 1e-15
    assert abs(sol.beta - k.beta) > 1e-3  # the sag does change the wrap: measured >= 0.013


@pytest.mark.parametrize("axis", ["tilted", "horizontal", "oblique"])
@pytest.mark.parametrize("span", SPANS)
def test_tilted_axis_leaves_the_pulley_plane(span, axis):
    case, sol = _span_solution(span, axis)
    d, b, r = case["exit_point"], case["attachment"], case["radius"]
    pulley, catenary = _plane_normals(sol, AXES[axis], d, r)
    angle = math.asin(min(1.0, float(np.linalg.norm(np.cross(pulley, catenary)))))
    # Measured >= 0.29 rad: the planes differ, B is not in the pulley plane (measured >= 0.25 m
    # off it: the heavy cable hangs out of it)...
    assert angle > 0.05
    assert abs((np.asarray(b) - np.asarray(d)) @ pulley) > 0.05
    # ...and the swivel angle is not the straight cable's (measured >= 0.041 rad off), while
    # (i) and (ii) hold (as above).
    k = P.straight_kinematics(d, AXES[axis], r, b)
    assert abs(sol.psi - k.psi) > 0.01
    plane, slope = _conditions(sol, b, case["weight"])
    assert max(plane, slope) <= 5e-15


# --- forward solve ---------------------------------------------------------------------------


@pytest.mark.parametrize(("kind", "args"), SOLUTIONS)
def test_forward_solve_inverts_the_inverse(kind, args):
    case, inv = _robot_solution(*args) if kind == "robot" else _span_solution(*args)
    fwd = P.cable_forward(
        case["exit_point"],
        AXES[args[1]],
        case["radius"],
        case["attachment"],
        case["weight"],
        case["ea"],
        inv.total_l0,
    )
    tension = inv.tension_platform
    # Measured 2.3e-14 rad (psi), 1.1e-14 rad (beta), 1.8e-13 (force) and 3.1e-13 (tension)
    # relative: the length's rounding times the cable's axial gain EA/l.
    assert abs(fwd.psi - inv.psi) <= 2e-13
    assert abs(fwd.beta - inv.beta) <= 1e-13
    assert np.abs(fwd.force_platform - inv.force_platform).max() <= 1e-12 * tension
    assert abs(fwd.tension_platform - tension) <= 2e-12 * tension
    assert abs(fwd.total_l0 - inv.total_l0) <= 2e-15 * inv.total_l0  # measured 2.2e-16


# --- work: is the cable's force on the platform conservative? --------------------------------


def _stiffness_asymmetry(axis, radius, weight, tension, h):
    """max |K - K^T| / max |K| of K = dF/dB at fixed total L0 (central differences, step h)."""
    d, b, ea = COGIRO["exit_point"], np.asarray(COGIRO["attachment"]), COGIRO["ea"]
    total = P.cable_inverse(d, axis, radius, b, weight, ea, tension).total_l0
    jac = np.zeros((3, 3))
    for j in range(3):
        step = np.zeros(3)
        step[j] = h
        plus = P.cable_forward(d, axis, radius, b + step, weight, ea, total).force_platform
        minus = P.cable_forward(d, axis, radius, b - step, weight, ea, total).force_platform
        jac[:, j] = (plus - minus) / (2.0 * h)
    return float(np.abs(jac - jac.T).max() / np.abs(jac).max())


def test_fixed_exit_and_massless_cables_have_symmetric_stiffness():
    # Both derive from a potential (the fixed-exit catenary's elastic and gravity energy; the
    # massless spring's EA/(2 L0) (l_f + r beta - L0)^2, whose gradient is t since the path is
    # stationary in psi and beta), so dF/dB at fixed L0 is symmetric. Measured 7.6e-10 (h 1e-6,
    # the central differences' h^2 error and rounding) and 8.6e-11 (h 1e-4).
    assert _stiffness_asymmetry(HORIZONTAL, 1e-9, W, 200.0, 1e-6) <= 5e-9
    assert _stiffness_asymmetry(TILTED, 0.5, 1e-6, 200.0, 1e-4) <= 5e-10


def test_heavy_cable_over_a_pulley_is_not_conservative():
    # The model carries the wrap's weight on the pulley and ignores it otherwise (no tension
    # change along the wrap, no moment about the swivel axis), so with weight and a pulley
    # together the stiffness is not symmetric: measured 7.4e-6 of max |K| at r = 0.5 m, the
    # same at steps 1e-5 and 1e-6 (a property of the model, not of the differences), ~r^2
    # (8.6e-8 at r = 0.05 m). The core's pulley stiffness should show the same asymmetry.
    coarse = _stiffness_asymmetry(HORIZONTAL, 0.5, W, 200.0, 1e-5)
    fine = _stiffness_asymmetry(HORIZONTAL, 0.5, W, 200.0, 1e-6)
    assert 2e-6 <= fine <= 3e-5
    assert coarse == pytest.approx(fine, rel=0.05)  # measured 5e-4


# --- the pulley's effect on the commanded length ---------------------------------------------


@pytest.mark.parametrize(("name", "axis"), [(n, a) for n in ("cogiro", "r8") for a in AXES])
def test_pulley_effect_on_the_commanded_length(name, axis, capsys):
    case = COGIRO if name == "cogiro" else R8
    d, b, r = case["exit_point"], case["attachment"], case["radius"]
    rows = []
    for tension in (50.0, 100.0, 200.0, 500.0):
        e = P.pulley_effect(case, AXES[axis], tension)
        # The straight spring's effect, (l_f + r beta - |B - D|) / (1 + tau/EA).
        k = P.straight_kinematics(d, AXES[axis], r, b)
        chord = float(np.linalg.norm(np.subtract(b, d)))
        straight = (k.free_length + r * k.beta - chord) / (1.0 + tension / EA)
        rows.append((tension, e["delta_l0"], straight))
        # The sag turns the cable at A by ~w l / tau and so changes the wrap: measured
        # <= 0.028 r w l / tau (0.25 mm of 87.8 mm, CoGiRo-like, horizontal axis, 50 N).
        assert abs(e["delta_l0"] - straight) <= 0.1 * r * case["weight"] * chord / tension
        assert e["delta_l0"] > 0.0
    with capsys.disabled():
        print(f"\n{name} a={AXES[axis]}: L0(pulley) - L0(fixed exit) [mm] at tau_B [N]:")
        for tension, delta, straight in rows:
            print(f"  {tension:5.0f}: {1e3 * delta:8.4f} (straight cable {1e3 * straight:8.4f})")
