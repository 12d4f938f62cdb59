"""Cable mode shapes from the DSM's closed form (docs/dynamics.md#cable-mode-shapes).

Checks: (a) the force each shape needs at B is the DSM's ``K_B(ω) δB``; the sampled shapes solve
the cable equations; (b) Irvine's closed-form clamped modes; (c) lumped-mass FE chains of the
same cables, with the convergence measured; and ``plotting.plot_mode``.
"""

from __future__ import annotations

import dataclasses
import warnings

import cdpr_fast.catenary as cat
import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
import scipy.optimize
from cdpr_fast import cable_modes as CM
from cdpr_fast import dynamics as D
from cdpr_fast import plotting as P
from cdpr_fast import statics as S
from cdpr_fast.errors import InvalidInputError
from matplotlib.axes import Axes

NAMES = ("r8", "cogiro", "fc8", "camera4")
N_MODES = 40


@pytest.fixture(scope="module")
def modes(robots, home_statics):
    """The 40 lowest DSM modes of each example robot at its home pose."""
    out = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # near-pole and axial-inertia warnings of some modes
        for name in NAMES:
            out[name] = D.natural_frequencies(robots[name], home_statics[name], n_modes=N_MODES)
    return out


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _params(robot, st):
    """Chord-frame parameters of the DSM (docs/dynamics.md#chord-frame-parameters)."""
    p = D.dsm_core(robot, st).cable_parameters()
    frame = np.asarray(p["frame"]).reshape(robot.m, 3, 3)
    ec = frame[:, :, 0]
    q = robot.weight_per_length * np.hypot(ec[:, 0], ec[:, 1])
    return {
        "frame": frame,
        "l": np.asarray(p["chord"]),
        "T": np.asarray(p["tension"]),
        "Le": np.asarray(p["effective_length"]),
        "lambda2": np.asarray(p["lambda2"]),
        "q": q,
        "EA": robot.axial_stiffness,
        "rho": robot.linear_density,
    }


def _local(frame, vectors):
    """World vectors (m, ..., 3) in each cable's chord frame (e_c, e_n, e_v)."""
    return np.einsum("mji,m...j->m...i", frame, vectors)


def _pure(modes, k):
    return not np.any(modes.mode_shapes[k])


# -- (a) the end force and the cable equations ------------------------------------------------


@pytest.mark.parametrize("name", NAMES)
def test_end_force_of_each_shape_is_the_dsm_times_the_attachment_motion(
    name, robots, home_statics, modes
):
    robot, st, md = robots[name], home_statics[name], modes[name]
    core = D.dsm_core(robot, st)
    checked = 0
    for k in range(md.frequencies.size):
        if _pure(md, k):
            continue
        sh = CM.cable_shapes(robot, st, md, k, n=11)
        omega = 2 * np.pi * md.frequencies[k]
        kb = core.cable_blocks(np.array([omega])).reshape(robot.m, 3, 3)
        expect = np.einsum("mij,mj->mi", kb, md.cable_displacements[k])
        assert np.abs(sh.end_force - expect).max() <= 1e-9 * np.abs(expect).max()
        db = md.cable_displacements[k]
        assert np.abs(sh.displacement[:, 0]).max() <= 1e-12 * np.abs(sh.displacement).max()
        assert np.abs(sh.displacement[:, -1] - db).max() <= 1e-12 * np.abs(db).max()
        assert not sh.clamped.any()
        checked += 1
    assert checked >= 20
    # Any frequency and attachment motion, through cable_deflection.
    rng = np.random.default_rng(7)
    for omega in rng.uniform(0.1, 2 * np.pi * md.frequencies[-1], 5):
        db = rng.normal(size=(robot.m, 3))
        sh = CM.cable_deflection(robot, st, omega, db, n=5)
        kb = core.cable_blocks(np.array([omega])).reshape(robot.m, 3, 3)
        expect = np.einsum("mij,mj->mi", kb, db)
        assert np.abs(sh.end_force - expect).max() <= 1e-9 * np.abs(expect).max()


@pytest.mark.parametrize(("name", "k"), [("cogiro", 17), ("cogiro", 0), ("r8", 3), ("fc8", 2)])
def test_sampled_shapes_solve_the_cable_equations(name, k, robots, home_statics, modes):
    """Finite differences and quadrature of the returned shape, nothing of the closed form."""
    robot, st, md = robots[name], home_statics[name], modes[name]
    n = 4001
    sh = CM.cable_shapes(robot, st, md, k, n=n)
    c = _params(robot, st)
    omega = 2 * np.pi * md.frequencies[k]
    x = sh.arc
    dx = x[:, 1] - x[:, 0]
    u, w, v = sh.along_chord, sh.in_plane, sh.out_of_plane
    loc = _local(c["frame"], sh.displacement)
    np.testing.assert_allclose(loc, np.stack([u, w, v], axis=-1), atol=1e-14)
    # Static points on the theory's parabola z₀ = −(q/2T) x (l − x) in the chord plane.
    rel = _local(c["frame"], sh.points - robot.exit_points[:, None, :])
    z0 = -(c["q"] / (2 * c["T"]))[:, None] * x * (c["l"][:, None] - x)
    np.testing.assert_allclose(rel[..., 0], x, atol=1e-9)
    np.testing.assert_allclose(rel[..., 1], z0, atol=1e-9)
    np.testing.assert_allclose(rel[..., 2], 0.0, atol=1e-9)
    np.testing.assert_allclose(sh.points[:, -1], st.pose.transform(robot.attachments), atol=1e-9)
    T, rho, q, h = c["T"][:, None], c["rho"][:, None], c["q"][:, None], sh.dynamic_tension
    # T w'' + h z₀'' + ρ ω² w = 0 (z₀'' = q/T) and T v'' + ρ ω² v = 0.
    d2 = lambda f: (f[:, 2:] - 2 * f[:, 1:-1] + f[:, :-2]) / dx[:, None] ** 2  # noqa: E731
    res_w = T * d2(w) + h[:, None] * q / T + rho * omega**2 * w[:, 1:-1]
    scale_w = np.abs(T * d2(w)).max() + np.abs(rho * omega**2 * w).max()
    assert np.abs(res_w).max() <= 1e-5 * scale_w
    res_v = T * d2(v) + rho * omega**2 * v[:, 1:-1]
    assert np.abs(res_v).max() <= 1e-5 * (np.abs(T * d2(v)).max() + 1e-300)
    # Elastic compatibility h L_e/EA = u_B + ∫ z₀' w' dx, and the chord strain
    # u' + z₀' w' = (h/EA)(1 + 3 z₀'²/2) everywhere.
    z0p, wp, up = (np.stack([np.gradient(f[i], x[i]) for i in range(robot.m)]) for f in (z0, w, u))
    integral = np.trapezoid(z0p * wp, x, axis=1)
    ea, le = c["EA"], c["Le"]
    compat = h * le / ea - (u[:, -1] + integral)
    assert np.abs(compat).max() <= 1e-5 * np.abs(u).max()
    strain = (h / ea)[:, None] * (1 + 1.5 * z0p**2) - z0p * wp
    assert np.abs((up - strain)[:, 1:-1]).max() <= 1e-5 * np.abs(strain).max()
    # The end force from the sampled shape: (h, T w'(l) + h z₀'(l), T v'(l)), one-sided slopes.
    slope = lambda f: (3 * f[:, -1] - 4 * f[:, -2] + f[:, -3]) / (2 * dx)  # noqa: E731
    force = np.stack(
        [h, c["T"] * slope(w) + h * c["q"] * c["l"] / (2 * c["T"]), c["T"] * slope(v)], axis=1
    )
    kb = D.dsm_core(robot, st).cable_blocks(np.array([omega])).reshape(robot.m, 3, 3)
    expect = _local(c["frame"], np.einsum("mij,mj->mi", kb, md.cable_displacements[k]))
    assert np.abs(force - expect).max() <= 1e-5 * np.abs(expect).max()


def test_quasi_static_shapes_at_zero_frequency_and_for_massless_cables(robots, home_statics):
    """ω̄ = 0: v = ξ v_B, w = ξ w_B + (h q/2T²) x (l − x) (the static sag change)."""
    robot, st = robots["cogiro"], home_statics["cogiro"]
    light = robot.with_cable_properties(linear_density=1e-12)
    db = np.random.default_rng(3).normal(scale=1e-3, size=(robot.m, 3))
    n = 201
    xi = np.linspace(0, 1, n)[None, :]
    for r, s, omega in (
        (robot, st, 0.0),
        (light, S.inverse_statics(light, light.home_pose), 40.0),
    ):
        c = _params(r, s)
        sh = CM.cable_deflection(r, s, omega, db, n=n)
        loc = _local(c["frame"], db)
        x = sh.arc
        np.testing.assert_allclose(sh.out_of_plane, xi * loc[:, 2:3], rtol=0, atol=1e-12)
        sag = (sh.dynamic_tension * c["q"] / (2 * c["T"] ** 2))[:, None] * x * (c["l"][:, None] - x)
        np.testing.assert_allclose(sh.in_plane, xi * loc[:, 1:2] + sag, rtol=0, atol=1e-9)
        kb = D.dsm_core(r, s).cable_blocks(np.array([omega])).reshape(r.m, 3, 3)
        expect = np.einsum("mij,mj->mi", kb, db)
        assert np.abs(sh.end_force - expect).max() <= 1e-9 * np.abs(expect).max()
        assert np.isfinite(sh.displacement).all()


def test_entire_functions_are_continuous_across_the_series_switch():
    t = np.array([1e-8, 1e-3, 0.3, 1.0 - 1e-12, 1.0, 1.0 + 1e-12, 2.0])
    for f, closed in (
        (CM._h3, lambda s: (s - np.sin(s)) / s**3),
        (CM._f3, lambda s: (np.sin(s) - s * np.cos(s)) / s**3),
    ):
        got = f(t)
        # the closed forms lose ~eps/t² to cancellation: compare where that is small
        ok = t >= 0.3
        np.testing.assert_allclose(got[ok], closed(t[ok]), rtol=1e-14)
        assert abs(got[3] - got[5]) <= 1e-11
    np.testing.assert_allclose(CM._h3(t[:2]), 1 / 6 - t[:2] ** 2 / 120, rtol=1e-14)
    np.testing.assert_allclose(CM._f3(t[:2]), 1 / 3 - t[:2] ** 2 / 30, rtol=1e-14)


# -- (b) Irvine's clamped cable -----------------------------------------------------------------


def _fit(shape, basis):
    """Residual of the least-squares fit ``shape ≈ a · basis``, relative to ``|shape|``."""
    a = shape @ basis / (basis @ basis)
    return np.abs(shape - a * basis).max() / np.abs(shape).max()


def _irvine_symmetric_roots(lambda2, top):
    """Roots ω̄ < ``top`` of tan(ω̄/2) = ω̄/2 − (4/λ²)(ω̄/2)³ (Irvine & Caughey 1974), by brentq
    on ``sin β − (β − 4β³/λ²) cos β`` (β = ω̄/2, no poles) over a fine grid."""

    def g(x):
        b = x / 2
        return np.sin(b) - (b - 4 * b**3 / lambda2) * np.cos(b)

    grid = np.linspace(1e-3, top, 20001)
    val = g(grid)
    return np.array(
        [
            scipy.optimize.brentq(g, grid[j], grid[j + 1], xtol=1e-15, rtol=1e-15)
            for j in np.flatnonzero(np.sign(val[:-1]) != np.sign(val[1:]))
        ]
    )


FIT_TOL = 1e-8
"""Shape fits to the closed forms: the mode's frequency is bisected to rtol = 1e-10, so its
shape ``sin(ω̄ξ)`` departs from ``sin(nπξ)`` by up to ~nπ·1e-10 (measured ≤ 6e-10 up to n = 5)."""


def test_pure_cable_modes_are_irvines_clamped_modes(robots, home_statics, modes):
    """Camera4: four identical cables, so its cable modes sit at their clamped frequencies.

    Out of plane ``sin(nπξ)``; in-plane antisymmetric ``sin(2nπξ)`` without dynamic tension;
    in-plane symmetric at a root of Irvine's equation with ``1 − tan(ω̄/2) sin ω̄ξ − cos ω̄ξ``.
    """
    robot, st, md = robots["camera4"], home_statics["camera4"], modes["camera4"]
    c = _params(robot, st)
    n = 2001
    xi = np.linspace(0, 1, n)
    kinds = set()
    for k in range(md.frequencies.size):
        if not _pure(md, k):
            continue
        sh = CM.cable_shapes(robot, st, md, k, n=n)
        assert sh.clamped.all()
        wbar = 2 * np.pi * md.frequencies[k] * c["l"] * np.sqrt(c["rho"] / c["T"])
        for i in range(robot.m):
            w, v, u = sh.in_plane[i], sh.out_of_plane[i], sh.along_chord[i]
            n_pi = round(wbar[i] / np.pi)
            assert np.abs(sh.displacement[i, [0, -1]]).max() <= 1e-8
            if abs(wbar[i] - n_pi * np.pi) <= 1e-8 * wbar[i]:
                assert np.abs(v).max() > 1e-3
                assert _fit(v, np.sin(n_pi * np.pi * xi)) <= FIT_TOL
                kinds.add("out")
                if n_pi % 2 == 0 and np.abs(w).max() > 1e-3:
                    assert _fit(w, np.sin(n_pi * np.pi * xi)) <= FIT_TOL
                    assert abs(sh.dynamic_tension[i]) <= 1e-9 * c["EA"][i] * np.abs(w).max()
                    kinds.add("antisymmetric")
                else:
                    assert np.abs(w).max() <= 1e-12
            else:
                roots = _irvine_symmetric_roots(c["lambda2"][i], 2 * wbar[i])
                root = roots[np.argmin(np.abs(roots - wbar[i]))]
                assert abs(wbar[i] - root) <= 1e-8 * root
                shape = 1 - np.tan(root / 2) * np.sin(root * xi) - np.cos(root * xi)
                assert _fit(w, shape) <= FIT_TOL
                assert np.abs(v).max() <= 1e-12
                # Irvine's compatibility with both ends fixed: h L_e/EA = −(q/T) ∫ w dx.
                x = sh.arc[i]
                h_irvine = -c["EA"][i] / c["Le"][i] * c["q"][i] / c["T"][i] * np.trapezoid(w, x)
                assert abs(sh.dynamic_tension[i] - h_irvine) <= 1e-5 * abs(h_irvine)
                kinds.add("symmetric")
            assert abs(u[0]) <= 1e-8 and abs(u[-1]) <= 1e-8  # the root is bisected to 1e-10
    assert kinds == {"out", "antisymmetric", "symmetric"}


@pytest.mark.parametrize("name", ["camera4", "r8"])
def test_pure_cable_modes_leave_the_platform_at_rest(name, robots, home_statics, modes):
    robot, st, md = robots[name], home_statics[name], modes[name]
    b = st.pose.transform(robot.attachments)
    lever = b - st.pose.position
    pure = [k for k in range(md.frequencies.size) if _pure(md, k)]
    assert len(pure) >= 5
    groups: dict[float, list[np.ndarray]] = {}
    for k in pure:
        sh = CM.cable_shapes(robot, st, md, k, n=101)
        assert sh.clamped.any()
        norm = np.linalg.norm(sh.displacement, axis=-1)
        assert abs(norm.max() - 1.0) <= 1e-12
        assert norm[:, -1].max() <= 1e-8
        assert not np.any(sh.displacement[~sh.clamped])
        f = sh.end_force
        wrench = np.concatenate([f.sum(axis=0), np.cross(lever, f).sum(axis=0)])
        assert np.abs(wrench[: robot.dof]).max() <= 1e-9 * np.abs(f).sum()
        groups.setdefault(float(md.frequencies[k]), []).append(sh.displacement.ravel())
    # Each mode of a group of equal frequencies gets its own shape.
    for shapes in groups.values():
        assert np.linalg.matrix_rank(np.array(shapes), tol=1e-6) == len(shapes)


def test_a_platform_at_rest_needs_a_clamped_cable(robots, home_statics, modes):
    robot, st, md = robots["cogiro"], home_statics["cogiro"], modes["cogiro"]
    shapes = md.mode_shapes.copy()
    shapes[17] = 0.0
    fake = dataclasses.replace(md, mode_shapes=shapes)
    with pytest.raises(InvalidInputError, match="clamped frequency"):
        CM.cable_shapes(robot, st, fake, 17)


def test_input_checks(robots, home_statics, modes):
    robot, st, md = robots["cogiro"], home_statics["cogiro"], modes["cogiro"]
    for bad in (-1, N_MODES, 1.0, True):
        with pytest.raises(InvalidInputError, match="k"):
            CM.cable_shapes(robot, st, md, bad)
    with pytest.raises(InvalidInputError, match="n"):
        CM.cable_shapes(robot, st, md, 0, n=1)
    with pytest.raises(InvalidInputError, match="modes"):
        CM.cable_shapes(robot, st, md.frequencies, 0)  # type: ignore[arg-type]
    with pytest.raises(InvalidInputError, match="another robot"):
        CM.cable_shapes(robots["camera4"], home_statics["camera4"], md, 0)
    with pytest.raises(InvalidInputError, match="statics"):
        CM.cable_shapes(robot, home_statics["r8"], md, 0)
    with pytest.raises(InvalidInputError, match="omega"):
        CM.cable_deflection(robot, st, -1.0, np.zeros((robot.m, 3)))
    with pytest.raises(InvalidInputError, match="end_displacement"):
        CM.cable_deflection(robot, st, 1.0, np.zeros((robot.m, 2)))


# -- (c) lumped-mass FE chains ------------------------------------------------------------------


def _chain_response(pts, ea_over_len, tension, masses, omega, db):
    """Node displacements (n+1, 3) of a chain of straight elements between the nodes ``pts``,
    node 0 clamped and the last node moved by ``db`` at ω: the interior nodes solve
    ``(K − ω² M) x = 0``. Element e has the tangent stiffness
    ``(EA/l)_e n nᵀ + (T_e/l_e)(I − n nᵀ)``; ``masses`` (n+1, 3, 3) are the lumped node masses."""
    n_el = len(pts) - 1
    d = np.diff(pts, axis=0)
    le = np.linalg.norm(d, axis=1)
    nv = d / le[:, None]
    nn = np.einsum("ei,ej->eij", nv, nv)
    ke = ea_over_len[:, None, None] * nn + (tension / le)[:, None, None] * (np.eye(3) - nn)
    k = np.zeros((n_el + 1, 3, n_el + 1, 3))
    e = np.arange(n_el)
    k[e, :, e, :] += ke
    k[e + 1, :, e + 1, :] += ke
    k[e, :, e + 1, :] -= ke
    k[e + 1, :, e, :] -= ke
    k[np.arange(n_el + 1), :, np.arange(n_el + 1), :] -= omega**2 * masses
    dyn = k.reshape(3 * (n_el + 1), 3 * (n_el + 1))
    inner = slice(3, 3 * n_el)
    x = -np.linalg.solve(dyn[inner, inner], dyn[inner, 3 * n_el :] @ db)
    return np.concatenate([np.zeros(3), x, db]).reshape(-1, 3)


def _catenary_chain(robot, st, i, n_el, omega, db):
    """The chain of ``method="fe"`` (docs/dynamics.md#fe-chain): nodes on the exact static
    catenary at equal unstrained arcs, element tension of the catenary at mid-element, masses
    ``ρ l0_e`` (half at B) in every direction: axial inertia included."""
    a, b = robot.exit_points[i], st.pose.transform(robot.attachments)[i]
    l0, w = st.unstrained_lengths[i], robot.weight_per_length[i]
    ea, rho = robot.axial_stiffness[i], robot.linear_density[i]
    pts = cat.profile_between(a, b, l0, w, ea, n=n_el + 1)
    l0e = l0 / n_el
    fa = st.fz[i] - w * l0  # vertical force at A
    te = np.hypot(st.fx[i], fa + w * l0e * (np.arange(n_el) + 0.5))
    mass = np.full(n_el + 1, rho * l0e)
    mass[-1] *= 0.5
    masses = mass[:, None, None] * np.eye(3)
    return pts, _chain_response(pts, np.full(n_el, ea / l0e), te, masses, omega, db)


def _theory_chain(robot, st, c, i, n_el, omega, db):
    """A chain of the theory's own cable: nodes at equal chord steps on the parabola
    ``z₀ = −(q/2T) x (l − x)``, the chord component of every element's tension T (so the
    parabola is its exact equilibrium), masses ``ρ l/n`` moving normal to the chord only (no
    axial inertia)."""
    chord, t, q = c["l"][i], c["T"][i], c["q"][i]
    ec, en = c["frame"][i][:, 0], c["frame"][i][:, 1]
    x = np.linspace(0.0, chord, n_el + 1)
    pts = robot.exit_points[i] + np.outer(x, ec) - np.outer(q / (2 * t) * x * (chord - x), en)
    le = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    mass = np.full(n_el + 1, c["rho"][i] * chord / n_el)
    mass[-1] *= 0.5
    masses = mass[:, None, None] * (np.eye(3) - np.outer(ec, ec))
    return pts, _chain_response(pts, c["EA"][i] / le, t * le / (chord / n_el), masses, omega, db)


@pytest.mark.parametrize(("name", "k"), [("cogiro", 0), ("r8", 3)])
def test_shapes_are_the_limit_of_a_chain_of_the_same_cable(name, k, robots, home_statics, modes):
    """The theory's own cable as a chain converges to the closed-form shape like n⁻².

    Measured (relative max error over all nodes and cables, n = 20, 40, 80, 160): CoGiRo mode 0
    4.7e-2, 1.05e-2, 2.5e-3, 5.8e-4; R8 mode 3 4.1e-2, 9.7e-3, 2.4e-3, 6.4e-4: ratios 4.4, 4.2,
    4.4 and 4.2, 4.0, 3.8 per doubling, the second order of lumped masses on straight elements.
    What remains (~3e-4 on R8, ~5e-4 on platform-dominated modes) is the shallow-cable terms
    the theory drops (the normal force T z₀' u' among them), O(z₀'²).
    """
    robot, st, md = robots[name], home_statics[name], modes[name]
    c = _params(robot, st)
    omega = 2 * np.pi * md.frequencies[k]
    counts = (20, 40, 80, 160)
    sh = CM.cable_shapes(robot, st, md, k, n=641)  # the nodes of every chain are points of it
    ref = np.abs(sh.displacement).max()
    errors = []
    for n_el in counts:
        err = 0.0
        for i in range(robot.m):
            pts, disp = _theory_chain(robot, st, c, i, n_el, omega, md.cable_displacements[k, i])
            theory = sh.displacement[i, :: 640 // n_el]
            np.testing.assert_allclose(pts, sh.points[i, :: 640 // n_el], atol=1e-9)
            err = max(err, float(np.abs(disp - theory).max()))
        errors.append(err / ref)
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert ((ratios > 3.5) & (ratios < 5.0)).all(), (errors, ratios)
    assert errors[-1] <= 1e-3


@pytest.mark.parametrize(("name", "k"), [("cogiro", 17), ("cogiro", 0), ("r8", 0)])
def test_shapes_agree_with_the_catenary_fe_chain_within_the_model_error(
    name, k, robots, home_statics, modes
):
    """The FE chain of the real cable: discretisation error ~n⁻², then the model's own error.

    Measured: the chain's own change per doubling (n = 20 … 320) falls 4.0–4.5 times per
    doubling (second order); its gap to the closed form tends to 1.0e-3 (CoGiRo mode 17,
    platform), 7.8e-3 (CoGiRo mode 0, cable) and 1.5e-2 (R8 mode 0, cable). That limit is the
    theory's error, not the shape's: it holds the chord tension uniform where the catenary's
    varies along an inclined cable by Δτ = 0.6 % (CoGiRo) and 9 % (R8), and it neglects the
    axial inertia (~(ω/ω_ax)² = 1e-3 at 6 Hz on CoGiRo) and the shallow-profile terms. The
    tolerance on that limit is 2 Δτ, the factor covering the resonant amplification of the
    cable-dominated mode (measured gap/Δτ: 0.16, 1.3, 0.17).
    """
    robot, st, md = robots[name], home_statics[name], modes[name]
    c = _params(robot, st)
    omega = 2 * np.pi * md.frequencies[k]
    sh = CM.cable_shapes(robot, st, md, k, n=8001)
    ref = np.abs(sh.displacement).max()
    counts = (20, 40, 80, 160, 320)
    chains = {}
    for n_el in counts:
        out = []
        for i in range(robot.m):
            pts, disp = _catenary_chain(robot, st, i, n_el, omega, md.cable_displacements[k, i])
            x = (pts - robot.exit_points[i]) @ c["frame"][i][:, 0]  # chord coordinate
            theory = np.stack([np.interp(x, sh.arc[i], sh.displacement[i, :, j]) for j in range(3)])
            out.append((disp, theory.T))
        chains[n_el] = out

    def gap(fe, n_el):
        return max(np.abs(f - th).max() for f, (_, th) in zip(fe, chains[n_el], strict=True)) / ref

    steps = [
        max(np.abs(chains[n][i][0] - chains[2 * n][i][0][::2]).max() for i in range(robot.m)) / ref
        for n in counts[:-1]
    ]
    ratios = np.array(steps[:-1]) / np.array(steps[1:])
    assert ((ratios > 3.5) & (ratios < 4.8)).all(), (steps, ratios)
    # Richardson: the chain's limit at the nodes of the 160-element chain.
    limit = [
        fine[::2] + (fine[::2] - coarse) / 3
        for (coarse, _), (fine, _) in zip(chains[160], chains[320], strict=True)
    ]
    gap_limit = gap(limit, 160)
    w, l0 = robot.weight_per_length, st.unstrained_lengths
    t_a, t_b = np.hypot(st.fx, st.fz - w * l0), np.hypot(st.fx, st.fz)
    d_tau = float(np.max(np.abs(t_a - t_b) / (0.5 * (t_a + t_b))))
    assert gap_limit <= 2 * d_tau, (gap_limit, d_tau)
    # What changes with n is the chain's discretisation error (4/3 of its change per doubling).
    for n_el, step in zip(counts[:-1], steps, strict=True):
        gap_n = gap([f for f, _ in chains[n_el]], n_el)
        assert abs(gap_n - gap_limit) <= 1.5 * (4 / 3) * step, (n_el, gap_n, gap_limit, step)


# -- plot_mode ----------------------------------------------------------------------------------


@pytest.mark.parametrize(("name", "k"), [("cogiro", 17), ("camera4", 15), ("r8", 5)])
def test_plot_mode_draws_the_deflected_robot_and_states_its_scale(
    name, k, robots, home_statics, modes
):
    robot, st, md = robots[name], home_statics[name], modes[name]
    ax = P.plot_mode(robot, md, k, statics=st, n=31)
    assert isinstance(ax, Axes) and ax.name == "3d"
    sh = CM.cable_shapes(robot, st, md, k, n=31)
    lines = [ln for ln in ax.get_lines() if len(ln.get_xdata()) == 31]
    assert len(lines) == 2 * robot.m  # undeformed and deflected cables
    deformed = np.array([np.array(ln.get_data_3d()).T for ln in lines[1::2]])
    undeformed = np.array([np.array(ln.get_data_3d()).T for ln in lines[::2]])
    np.testing.assert_allclose(undeformed, sh.points, atol=1e-12)
    scale = (deformed - sh.points)[np.abs(sh.displacement) > 1e-6] / sh.displacement[
        np.abs(sh.displacement) > 1e-6
    ]
    assert np.ptp(scale) <= 1e-9 * scale.mean()
    # The automatic scale: largest displacement drawn = MODE_SCALE_FRACTION of the robot's size.
    box = np.concatenate(
        [robot.exit_points, st.pose.transform(robot.attachments), sh.points.reshape(-1, 3)]
    )
    size = np.ptp(box, axis=0).max()
    peak = np.linalg.norm(sh.displacement, axis=-1).max()
    np.testing.assert_allclose(scale.mean() * peak, P.MODE_SCALE_FRACTION * size, rtol=1e-9)
    assert f"× {scale.mean():.3g}" in ax.get_title()
    assert f"{md.frequencies[k]:.4g} Hz" in ax.get_title()
    ax.figure.canvas.draw()


def test_plot_mode_with_a_given_scale_and_bad_arguments(robots, home_statics, modes):
    robot, st, md = robots["cogiro"], home_statics["cogiro"], modes["cogiro"]
    fig = plt.figure()
    ax3 = fig.add_subplot(projection="3d")
    assert P.plot_mode(robot, md, 0, statics=st, ax=ax3, scale=2.5) is ax3
    assert "× 2.5" in ax3.get_title()
    ax3.figure.canvas.draw()
    _, ax2 = plt.subplots()
    with pytest.raises(InvalidInputError, match="ax"):
        P.plot_mode(robot, md, 0, statics=st, ax=ax2)
    for bad in (0.0, -1.0, np.inf):
        with pytest.raises(InvalidInputError, match="scale"):
            P.plot_mode(robot, md, 0, statics=st, scale=bad)
    with pytest.raises(InvalidInputError, match="k"):
        P.plot_mode(robot, md, N_MODES, statics=st)
