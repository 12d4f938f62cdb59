"""Robot dynamics against truths computed here, not through the package's assembly.

Closed forms of a point mass on one vertical string (Irvine 1981, ch. 3: the taut string with
an end mass; its damped form with ``EA, T → EA(1 + iη), T(1 + iη)``), a rigid body with an
offset centre of mass on massless cables, the platform mass matrix from the kinetic energy of
point masses, and a whole-robot lumped-mass FE model assembled in tests/oracles/fe_numpy.py
(docs/dynamics.md#fe-chain) whose dense eigenvalues, Wittrick–Williams counts
(docs/dynamics.md#wittrick-williams), energy shares and mode shapes
(docs/dynamics.md#mode-shapes-and-labels) the DSM must reproduce.
"""

from __future__ import annotations

import cdpr_fast.catenary as cat
import numpy as np
import pytest
import scipy.linalg
import scipy.optimize
from cdpr_fast import dynamics as D
from cdpr_fast import statics as S
from cdpr_fast.robot import Cable, Platform, Robot
from oracles.fe_numpy import (
    cross_matrix,
    lever_geometric_stiffness,
    point_mass_matrix,
    rigid_mass_matrix,
    whole_robot_fe,
)
from scipy.spatial.transform import Rotation

RTOL_SEARCH = 1e-10
"""The default bisection tolerance of natural_frequencies: frequencies are bracketed to it."""


def rotation(pose) -> np.ndarray:
    """The pose's rotation matrix by SciPy (not the package's Rodrigues formula)."""
    return Rotation.from_rotvec(np.array(pose.rotation, dtype=float)).as_matrix()


# --- a point mass on one vertical string ------------------------------------------------------

HANG = 8.0
"""Chord of the vertical string [m] (exit point at z = 10 m, mass at z = 2 m)."""
EA = 1e5
"""Axial stiffness of the string [N]."""
MASS = 5.0
"""The point mass [kg]."""


def hanging(rho: float) -> tuple[Robot, S.StaticsResult]:
    """A point mass under one vertical cable: no sag (q = 0, λ = 0), a taut string."""
    cable = Cable(name="c", exit_point=[0.0, 0.0, 10.0], axial_stiffness=EA, linear_density=rho)
    robot = Robot(
        name="hanging",
        platform=Platform(kind="point", mass=MASS),
        cables=(cable,),
        home_pose=[0.0, 0.0, 10.0 - HANG],
    )
    return robot, S.inverse_statics(robot, robot.home_pose)


def string_length(robot: Robot) -> float:
    """Unstrained length of the vertical string: ``l = L0 + (M g L0 + w L0²/2)/EA`` (each
    element stretched by the weight below it), solved for L0."""
    w, g = float(robot.weight_per_length[0]), float(robot.gravity)
    a, b, c = 0.5 * w / EA, 1.0 + MASS * g / EA, -HANG
    return float((-b + np.sqrt(b * b - 4 * a * c)) / (2 * a)) if a > 0 else -c / b


def string_tension(robot: Robot) -> float:
    """Mid-arc tension of the vertical string: the mass's weight plus half the cable's."""
    return MASS * float(robot.gravity) + 0.5 * float(robot.weight_per_length[0]) * string_length(
        robot
    )


def lateral_roots(robot: Robot, n: int) -> np.ndarray:
    """First n roots ω [rad/s] of ``(T/l) ω̄ cot ω̄ = M ω²``, i.e. ``cot ω̄ = (M/ρl) ω̄``.

    The end-mass string's transverse equation (Irvine 1981, §3.2); one root in each
    ``(kπ, kπ + π/2)``.
    """
    rho = float(robot.linear_density[0])
    t = string_tension(robot)
    ratio = MASS / (rho * HANG)
    roots = []
    for k in range(n):
        a, b = k * np.pi + 1e-12, k * np.pi + 0.5 * np.pi - 1e-12
        wb = scipy.optimize.brentq(lambda x: np.cos(x) - ratio * x * np.sin(x), a, b, xtol=1e-15)
        roots.append(wb)
    return np.array(roots) * np.sqrt(t / rho) / HANG


def test_pendulum_on_a_massless_string():
    """ρ → 0: a pendulum, ω² = T/(M l) = g/l, and a spring, ω² = EA/(M l)."""
    robot, st = hanging(1e-9)
    f = D.natural_frequencies(robot, st, n_modes=3).frequencies
    pend = np.sqrt(robot.gravity / HANG) / (2 * np.pi)
    # The DSM's axial stiffness is EA/L_e, L_e = l here (no sag); the physical EA/L0 differs
    # by the strain (5e-4). The cable's own mass (1e-8 kg) and the bisection (1e-10) are
    # what remains: measured 1.4e-10.
    axial = np.sqrt(EA / (HANG * MASS)) / (2 * np.pi)
    np.testing.assert_allclose(f, [pend, pend, axial], rtol=1e-9)


@pytest.fixture(scope="module")
def heavy():
    """The vertical string with 0.1 kg/m: a cable mass of 0.16 times the point mass (heavier
    cables put the axial mode above 20 % of the cable's first axial frequency, where the
    package warns that the theory's neglected axial inertia matters)."""
    return hanging(0.1)


def test_end_mass_on_a_taut_string_frequencies(heavy):
    robot, st = heavy
    # The statics of the hanging string itself (a quadratic): the solver's convergence,
    # measured 2.8e-13.
    assert st.unstrained_lengths[0] == pytest.approx(string_length(robot), rel=1e-11)
    n = 6
    omega = lateral_roots(robot, n)
    axial = np.sqrt(EA / (HANG * MASS))  # no axial inertia in the theory: one axial mode
    expect = np.sort(np.concatenate([omega, omega, [axial]])) / (2 * np.pi)
    modes = D.natural_frequencies(robot, st, fmax=float(expect[-1]) * 1.001)
    # Bisected to 1e-10 (brentq to 1e-15); the tension is the theory's mid-arc one.
    # Measured 4.4e-11.
    np.testing.assert_allclose(modes.frequencies, expect, rtol=5e-10)


def test_end_mass_on_a_taut_string_counts(heavy):
    """J(ω) = 2 × (lateral roots below ω) + (1 if above the axial one), at every ω of a grid."""
    robot, st = heavy
    omega_lat = lateral_roots(robot, 12)
    axial = np.sqrt(EA / (HANG * MASS))
    w = np.linspace(0.01, 0.98 * omega_lat[-1], 3001)
    j0, s = D.dsm_core(robot, st).counts(w)
    expect = 2 * np.searchsorted(omega_lat, w) + (w > axial)
    np.testing.assert_array_equal(j0 + s, expect)


def test_end_mass_on_a_taut_string_energy_shares(heavy):
    """The cables' kinetic energy per unit platform energy is closed form for the string.

    ``v(x) = v_B sin(ω̄ x/l)/sin ω̄``, so ``∫ρ v² dx / (M v_B²) = (ρl/M)(½ − sin 2ω̄/(4ω̄))/sin²ω̄``.
    """
    robot, st = heavy
    omega = lateral_roots(robot, 4)
    modes = D.natural_frequencies(robot, st, n_modes=9)
    lateral = np.flatnonzero(np.abs(np.asarray(modes.mode_shapes)[:, 2]) < 1e-6)
    f_lat = modes.frequencies[lateral]
    wb = omega * HANG * np.sqrt(robot.linear_density[0] / string_tension(robot))
    e_c = (robot.linear_density[0] * HANG / MASS) * (0.5 - np.sin(2 * wb) / (4 * wb))
    e_c /= np.sin(wb) ** 2
    share = e_c / (1 + e_c)
    # Each lateral root is a pair (x, y); compare pair by pair.
    np.testing.assert_allclose(f_lat[: 2 * omega.size : 2], omega / (2 * np.pi), rtol=5e-10)
    got = np.asarray(modes.cable_energy_share)[lateral][: 2 * omega.size]
    # The package differentiates the DSM in ω² by a central difference (relative error
    # ≤ (step/distance)² ~ 1e-12 away from poles, plus rounding over the step); measured
    # 2.6e-9.
    np.testing.assert_allclose(got, np.repeat(share, 2), rtol=3e-8, atol=0)
    # Labels are the share on either side of one half (measured 0.05, 0.97, 0.99, 0.996).
    assert [lab for lab in np.asarray(modes.labels)[lateral][: 2 * omega.size]] == [
        "cable" if s > 0.5 else "platform" for s in np.repeat(share, 2)
    ]
    axial = np.flatnonzero(np.abs(np.asarray(modes.mode_shapes)[:, 2]) > 0.1)
    assert modes.cable_energy_share[axial] == pytest.approx(0.0, abs=1e-9)  # no axial inertia


@pytest.mark.parametrize(
    ("eta", "viscous", "damp_tension"),
    [(0.02, 0.0, True), (0.05, 0.0, False), (0.01, 0.3, True), (0.0, 0.2, True)],
)
def test_damped_string_is_the_complex_closed_form(heavy, eta, viscous, damp_tension):
    """``EA → EA(1 + iη)``, ``T → T(1 + iη)`` (damp_tension) and ``ρω² → ρω² − icω`` in ω̄.

    For the vertical string ``K_R = diag(K_t, K_t, K_a) − ω² M`` with
    ``K_t = (T*/l) ω̄ cot ω̄`` and ``K_a = EA*/l`` (docs/dynamics.md#damping).
    """
    robot, st = heavy
    rho = float(robot.linear_density[0])
    t = string_tension(robot) * (1 + 1j * eta if damp_tension else 1.0)
    omega = 2 * np.pi * np.array([0.05, 0.4, 1.1, 2.3, 3.7])
    wb = HANG * np.sqrt((rho * omega**2 - 1j * viscous * omega) / t)
    k_t = t / HANG * wb / np.tan(wb) - MASS * omega**2
    k_a = EA * (1 + 1j * eta) / HANG - MASS * omega**2
    k = D.dynamic_stiffness(
        robot, st, omega, damping=eta, viscous=viscous, damp_tension=damp_tension
    )
    expect = np.zeros_like(k)
    expect[:, 0, 0] = expect[:, 1, 1] = k_t
    expect[:, 2, 2] = k_a
    scale = np.abs(expect).max(axis=(1, 2))[:, None, None]
    # The same complex formulas (the package's by Taylor-series entire functions, these as
    # written, |ω̄| up to 8.1): rounding only, measured 4.6e-16.
    assert (np.abs(k - expect) / scale).max() <= 5e-15


def test_damping_vanishes_continuously(heavy, robots, home_statics):
    """η → 0: the damped DSM tends to the undamped one, the imaginary part linearly in η."""
    for robot, st in (heavy, (robots["cogiro"], home_statics["cogiro"])):
        omega = 2 * np.pi * np.array([0.3, 2.9, 5.1])
        k0 = D.dynamic_stiffness(robot, st, omega).real
        k1 = D.dynamic_stiffness(robot, st, omega, damping=1e-6)
        k2 = D.dynamic_stiffness(robot, st, omega, damping=2e-6)
        scale = np.abs(k0).max()
        # First order in η: the real part moves by O(η²) and rounding of the complex
        # evaluation (measured 2.6e-10 on the string, whose K_R nearly cancels at 5.1 Hz;
        # 1.1e-12 on CoGiRo), the imaginary part doubles with η (measured 2.3e-8, η² terms).
        assert np.abs(k1.real - k0).max() <= 2e-9 * scale
        assert np.abs(k2.imag - 2 * k1.imag).max() <= 2e-7 * np.abs(k1.imag).max()
        assert np.abs(k1.imag).max() > 1e-7 * scale  # and it is there (measured 1.5e-6)


def test_half_power_bandwidth_is_the_loss_factor():
    """A hysteretic single-DOF oscillator: ``|H|² = 1/((K − Mω²)² + η²K²)`` has its half-power
    points at ``ω² = ω_n² (1 ± η)``, so the bandwidth is ``f_n (√(1+η) − √(1−η)) ≈ η f_n``.

    The vertical motion of the hanging mass is that oscillator (``K_a = EA(1 + iη)/l``, no
    axial inertia), read off the FRF as a measurement would be.
    """
    robot, st = hanging(0.1)
    eta = 0.02
    f_n = np.sqrt(EA / (HANG * MASS)) / (2 * np.pi)
    f = np.linspace(0.97 * f_n, 1.03 * f_n, 60001)
    frf = D.frequency_response(robot, st, f, damping=eta)
    power = np.abs(frf.receptance[:, 2, 2]) ** 2
    half = 0.5 * power.max()
    above = np.flatnonzero(power >= half)
    lo_i, hi_i = above[0], above[-1]
    # linear interpolation of the crossings
    f_lo = np.interp(half, [power[lo_i - 1], power[lo_i]], [f[lo_i - 1], f[lo_i]])
    f_hi = np.interp(-half, [-power[hi_i], -power[hi_i + 1]], [f[hi_i], f[hi_i + 1]])
    band = f_hi - f_lo
    exact = f_n * (np.sqrt(1 + eta) - np.sqrt(1 - eta))
    # Grid step 1e-6 f_n and linear interpolation: measured 1.2e-9 relative.
    assert band == pytest.approx(exact, rel=1e-8)
    # The textbook first order: the exact band is η f_n (1 + η²/8 + ...), 5e-5 here.
    assert band == pytest.approx(eta * f_n, rel=eta**2)
    assert f[np.argmax(power)] == pytest.approx(f_n, rel=2e-6)


# --- a point mass on taut massless strings ------------------------------------------------------


def test_point_mass_on_four_massless_strings():
    """``ω² = eig(Σ (EA/l) e eᵀ + (T/l)(I − e eᵀ)) / M``, tensions from the statics alone."""
    cables = tuple(
        Cable(
            name=f"c{i}",
            exit_point=[6 * np.cos(a), 4 * np.sin(a), 9.0],
            axial_stiffness=3e4,
            linear_density=1e-9,
        )
        for i, a in enumerate(np.pi / 5 + np.arange(4) * np.pi / 2)
    )
    robot = Robot(
        name="four",
        platform=Platform(kind="point", mass=3.0),
        cables=cables,
        home_pose=[0.4, -0.3, 5.0],
    )
    st = S.inverse_statics(robot, robot.home_pose)
    k = np.zeros((3, 3))
    for i in range(4):
        d = st.pose.position - robot.exit_points[i]
        chord = np.linalg.norm(d)
        e = d / chord
        k += robot.axial_stiffness[i] / chord * np.outer(e, e)
        k += st.tensions[i] / chord * (np.eye(3) - np.outer(e, e))
    expect = np.sqrt(np.linalg.eigvalsh(k) / 3.0) / (2 * np.pi)
    f = D.natural_frequencies(robot, st, n_modes=3).frequencies
    # No sag (w ~ 1e-8 N/m): L_e = l to 1e-18; the cables' 1e-9 kg/m and the bisection
    # remain: measured 1.1e-9.
    np.testing.assert_allclose(f, expect, rtol=1e-8)


# --- a rigid body with an offset centre of mass on massless cables ------------------------------

CLOUD_MASSES = np.array([2.0, 3.0, 1.5, 2.5, 1.0])
CLOUD_POINTS = np.array(
    [
        [0.10, -0.05, -0.20],
        [-0.12, 0.08, -0.15],
        [0.05, 0.14, 0.06],
        [-0.04, -0.11, -0.25],
        [0.0, 0.0, -0.3],
    ]
)
"""Point masses [kg] at platform-frame points [m]: a body whose centre of mass (0.0085, 0.0045,
−0.156) m (below the reference point: R8 cannot hold a top-heavy 10 kg body) is well off the
reference point, with a full (non-diagonal) inertia."""


def cloud_platform() -> Platform:
    """The cloud as a rigid platform: total mass, centre of mass, inertia about it."""
    m = CLOUD_MASSES.sum()
    c = CLOUD_MASSES @ CLOUD_POINTS / m
    d = CLOUD_POINTS - c
    inertia = sum(
        mk * (dk @ dk * np.eye(3) - np.outer(dk, dk))
        for mk, dk in zip(CLOUD_MASSES, d, strict=True)
    )
    return Platform(kind="rigid", mass=float(m), center_of_mass=c, inertia=inertia)


POSE = [0.133, -0.179, 1.462, 0.063, 0.085, 0.033]
"""A rotated pose of R8, off centre, inside its workspace."""


@pytest.mark.parametrize("added", [0.0, 1.7])
def test_mass_matrix_is_the_kinetic_energy_of_point_masses(r8, added):
    robot = Robot(name="cloud", platform=cloud_platform(), cables=r8.cables, home_pose=r8.home_pose)
    st = S.inverse_statics(robot, POSE, added_mass=added)
    rot = rotation(st.pose)
    com = CLOUD_MASSES @ CLOUD_POINTS / CLOUD_MASSES.sum()
    masses = np.append(CLOUD_MASSES, added)  # the added mass sits at the centre of mass
    points = np.vstack([CLOUD_POINTS, com]) @ rot.T
    expect = point_mass_matrix(masses, points)
    got = D.mass_matrix(robot, st)
    # Sums of a few products of O(1) numbers: measured 2.2e-16 kg m².
    np.testing.assert_allclose(got, expect, rtol=0, atol=1e-13)
    # The centre-of-mass term matters here: I_G alone misses m [c]×ᵀ[c]× (~0.3 kg m²).
    i_g = rot @ robot.platform.inertia @ rot.T
    assert np.abs(expect[3:, 3:] - i_g).max() > 0.1 * np.abs(i_g).max()


def test_cogiro_mass_matrix_from_its_datasheet(cogiro, home_statics):
    """CoGiRo's offset centre of mass (0.264 m up) and full inertia, by kinetic energy."""
    st = S.inverse_statics(cogiro, [0.3, -0.5, 2.2, 0.04, -0.03, 0.1])
    rot = rotation(st.pose)
    com = rot @ cogiro.platform.center_of_mass
    i_g = rot @ cogiro.platform.inertia @ rot.T
    expect = rigid_mass_matrix(cogiro.platform.mass, com, i_g)
    # Measured ≤ 7e-15 kg m² on entries up to 91 kg.
    np.testing.assert_allclose(D.mass_matrix(cogiro, st), expect, rtol=0, atol=1e-12)


def test_rigid_body_with_offset_com_on_massless_cables(r8):
    """``K φ = ω² M φ`` with K and M built here: ``Σ Gᵢᵀ kᵢ Gᵢ`` of the taut-string stiffness
    ``kᵢ = (EA/l) e eᵀ + (T/l)(I − e eᵀ)`` and the geometric stiffness of the forces at their
    levers, weight included (its lever the centre of mass)."""
    robot = Robot(
        name="cloud", platform=cloud_platform(), cables=r8.cables, home_pose=r8.home_pose
    ).with_cable_properties(linear_density=1e-9)
    st = S.inverse_statics(robot, POSE)
    rot = rotation(st.pose)
    levers = robot.attachments @ rot.T
    k = np.zeros((6, 6))
    for i in range(robot.m):
        d = st.pose.position + levers[i] - robot.exit_points[i]
        chord = np.linalg.norm(d)
        e = d / chord
        ki = robot.axial_stiffness[i] / chord * np.outer(e, e) + st.tensions[i] / chord * (
            np.eye(3) - np.outer(e, e)
        )
        g = np.hstack([np.eye(3), -cross_matrix(levers[i])])
        k += g.T @ ki @ g
        k[3:, 3:] += lever_geometric_stiffness(-st.tensions[i] * e, levers[i])
    com = rot @ robot.platform.center_of_mass
    k[3:, 3:] += lever_geometric_stiffness(
        np.array([0, 0, -robot.platform.mass * robot.gravity]), com
    )
    mass = point_mass_matrix(CLOUD_MASSES, CLOUD_POINTS @ rot.T)
    expect = np.sqrt(scipy.linalg.eigh(k, mass, eigvals_only=True)) / (2 * np.pi)
    f = D.natural_frequencies(robot, st, n_modes=6).frequencies
    # Straight massless cables (w ~ 1e-8 N/m, force along the chord to 1e-9); measured 2.1e-9.
    np.testing.assert_allclose(f, expect, rtol=1e-8)


# --- the whole robot as a dense FE model --------------------------------------------------------

FE_ELEMENTS = 30
"""Elements per cable of the dense model (702 DOF for 8 cables: eigh in ~0.1 s)."""

N_FE = 20
"""Modes compared: CoGiRo's first platform mode is the 18th."""

FE_ROBOTS = ["r8", "cogiro", "camera4"]
"""FC8 is left out: its λ² ~ 1e4 cables need far more than 30 elements (14 % at 30)."""


@pytest.fixture(scope="module")
def dense(robots, home_statics):
    out = {}
    for name in FE_ROBOTS:
        robot, st = robots[name], home_statics[name]
        fe = whole_robot_fe(robot, st, FE_ELEMENTS, cat.profile_between)
        f, vec = fe.eig()
        out[name] = (fe, f, vec)
    return out


@pytest.mark.parametrize("name", FE_ROBOTS)
def test_dense_fe_model_matches_the_package_fe_search(name, robots, home_statics, dense):
    """The same discrete model, assembled here and searched there by its counts."""
    robot, st = robots[name], home_statics[name]
    _, f, _ = dense[name]
    got = D.natural_frequencies(robot, st, method="fe", elements=FE_ELEMENTS, n_modes=N_FE)
    # Measured ≤ 2.5e-7 (CoGiRo's 20th mode); the rest ≤ 2e-9 (search at 1e-10).
    np.testing.assert_allclose(got.frequencies, f[:N_FE], rtol=2e-6)


@pytest.mark.parametrize("name", FE_ROBOTS)
def test_dense_fe_model_matches_the_dsm_and_its_counts(name, robots, home_statics, dense):
    robot, st = robots[name], home_statics[name]
    fe, f, _ = dense[name]
    dsm = D.natural_frequencies(robot, st, n_modes=N_FE)
    # 30 elements: the chain's n⁻² discretisation and the DSM's neglected axial inertia and
    # shallow sag; measured 5.9e-3 (R8), 1.6e-3 (CoGiRo), 4.6e-3 (Camera4).
    np.testing.assert_allclose(dsm.frequencies, f[:N_FE], rtol=1.5e-2)
    # Wittrick–Williams: between FE eigenvalues that stand clear of that discrepancy, the
    # DSM's count J(ω) equals the number of dense eigenvalues below ω.
    top = f[: N_FE + 1]
    gaps = np.flatnonzero(np.diff(top) > 4e-2 * top[1:])
    probe = 0.5 * (top[gaps] + top[gaps + 1])
    probe = np.concatenate([[0.5 * top[0]], probe])
    j0, s = D.dsm_core(robot, st).counts(2 * np.pi * probe)
    np.testing.assert_array_equal(j0 + s, fe.count_below(probe))
    assert probe.size >= 3


@pytest.mark.parametrize("name", FE_ROBOTS)
def test_dsm_energy_shares_and_shapes_match_the_dense_fe_nodes(name, robots, home_statics, dense):
    """The DSM's platform share against the FE nodes' kinetic energy; its shape against the
    eigenvector's platform part."""
    robot, st = robots[name], home_statics[name]
    fe, _, vec = dense[name]
    dsm = D.natural_frequencies(robot, st, n_modes=N_FE)
    share = fe.platform_share(vec[:, :N_FE])
    # Measured ≤ 3.2e-3 absolute (CoGiRo), from the same discretisation error as the frequencies.
    np.testing.assert_allclose(dsm.platform_share, share, rtol=0, atol=2e-2)
    plat = np.flatnonzero((share > 0.5) & (dsm.multiplicity == 1))
    assert plat.size >= (1 if name == "cogiro" else 0)  # CoGiRo's 18th; R8's is the 83rd
    for k in plat:
        q = vec[: fe.dof, k]
        phi = dsm.mode_shapes[k]
        mac = (q @ fe.platform_mass @ phi) ** 2 / (
            (q @ fe.platform_mass @ q) * (phi @ fe.platform_mass @ phi)
        )
        assert mac >= 0.99, (k, mac)  # measured ≥ 0.9999


def test_fe_method_energy_shares_match_the_dense_fe_nodes(robots, home_statics, dense):
    robot, st = robots["cogiro"], home_statics["cogiro"]
    fe, _, vec = dense["cogiro"]
    got = D.natural_frequencies(robot, st, method="fe", elements=FE_ELEMENTS, n_modes=N_FE)
    # Same discrete model on both sides: only the difference quotient's error remains.
    np.testing.assert_allclose(got.platform_share, fe.platform_share(vec[:, :N_FE]), atol=1e-2)


# --- mode shapes ---------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["r8", "cogiro", "fc8"])
def test_mode_shapes_have_unit_platform_mass_and_are_null_vectors(name, robots, home_statics):
    robot, st = robots[name], home_statics[name]
    modes = D.natural_frequencies(robot, st, n_modes=30)
    rot = rotation(st.pose)
    mass = rigid_mass_matrix(
        robot.platform.mass,
        rot @ robot.platform.center_of_mass,
        rot @ robot.platform.inertia @ rot.T,
    )
    phi = np.asarray(modes.mode_shapes)
    moving = np.flatnonzero(np.abs(phi).max(axis=1) > 0)
    assert moving.size >= 10
    norms = np.einsum("ki,ij,kj->k", phi[moving], mass, phi[moving])
    # φᵀ M φ = 1 (docs/dynamics.md#mode-shapes-and-labels): rounding, measured ≤ 4e-16.
    np.testing.assert_allclose(norms, 1.0, rtol=1e-12)
    k = D.dynamic_stiffness(robot, st, 2 * np.pi * modes.frequencies[moving]).real
    resid = np.linalg.norm(np.einsum("kij,kj->ki", k, phi[moving]), axis=1)
    scale = np.linalg.norm(k, ord=2, axis=(1, 2)) * np.linalg.norm(phi[moving], axis=1)
    # K_R(ω_n) φ ≈ 0: ω_n is bracketed to 1e-10, so what is left is K_R's smallest eigenvalue,
    # 1e-10 × its slope in ln ω, large for cable modes (energy up to ~1e4 times the
    # platform's); measured 7.8e-7 of |K_R| (R8), 5e-9 (CoGiRo), 1.4e-9 (FC8).
    assert (resid / scale).max() <= 5e-6, (resid / scale).max()
