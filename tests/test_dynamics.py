"""Dynamic stiffness and natural frequencies (docs/dynamics.md, docs/references.md#dsm-checks)."""

from __future__ import annotations

import itertools

import cdpr_fast.catenary as cat
import numpy as np
import pytest
import scipy.linalg
from cdpr_fast import dynamics as D
from cdpr_fast import statics as S
from cdpr_fast.errors import InvalidInputError, ModelValidityWarning
from cdpr_fast.robot import Cable, Platform, Robot
from oracles.dsm_numpy import NumpyDsm

NAMES = ("r8", "cogiro", "fc8", "camera4")


# --- the cable DSM ---------------------------------------------------------------------------


@pytest.mark.parametrize("name", NAMES)
def test_robot_dsm_is_symmetric_and_zero_frequency_is_the_static_stiffness(
    name, robots, home_statics
):
    robot, st = robots[name], home_statics[name]
    k = D.dynamic_stiffness(robot, st, [0.0, 3.0, 17.0])
    assert np.abs(k.imag).max() == 0.0
    for kk in k.real:
        assert np.abs(kk - kk.T).max() <= 1e-9 * np.abs(kk).max()
    # ω → 0: the static catenary stiffness, to the shallow-sag approximation of the DSM
    # (Irvine's parabolic profile, L_e): 1 % here (λ² up to 1e4 on fc8).
    ks = S.stiffness_matrix(robot, st)
    assert np.abs(k[0].real - ks).max() <= 1e-2 * np.abs(ks).max()


def test_cable_blocks_tend_to_the_catenary_stiffness_at_zero_frequency(robots, home_statics):
    robot, st = robots["cogiro"], home_statics["cogiro"]
    core = D.dsm_core(robot, st)
    blocks = core.cable_blocks(np.array([0.0])).reshape(robot.m, 3, 3)
    b_world = st.pose.transform(robot.attachments)
    k, _ = cat.stiffness(
        robot.exit_points,
        b_world,
        st.unstrained_lengths,
        robot.weight_per_length,
        robot.axial_stiffness,
    )
    for i in range(robot.m):
        assert np.abs(blocks[i] - k[i]).max() <= 2e-3 * np.abs(k[i]).max()


def test_massless_cables_give_the_spring_geometric_frequencies(robots):
    robot = robots["r8"].with_cable_properties(linear_density=1e-9)
    st = S.inverse_statics(robot, robot.home_pose)
    dsm = D.natural_frequencies(robot, st, n_modes=6)
    sg = D.natural_frequencies(robot, st, method="spring-geometric")
    # The DSM's axial stiffness is EA/L_e (L_e ≈ the strained chord), the spring's EA/L0: they
    # differ by the cable strain (τ/EA ≤ 3e-4 here), the frequencies by half of it.
    strain = float((st.tensions / robot.axial_stiffness).max())
    np.testing.assert_allclose(dsm.frequencies, sg.frequencies, rtol=strain)
    assert all(label == "platform" for label in dsm.labels)


def test_wittrick_williams_count_is_monotone_and_matches_the_modes(robots, home_statics):
    robot, st = robots["cogiro"], home_statics["cogiro"]
    core = D.dsm_core(robot, st)
    w = np.linspace(0, 2 * np.pi * 12, 4001)
    j0, s = core.counts(w)
    j = j0 + s
    assert j[0] == 0 and (np.diff(j) >= 0).all()
    # The count itself against one that shares none of its code: the negative eigenvalues of
    # the NumPy oracle's K_R(ω) plus its closed-form clamped-cable counts (integers: exactly).
    # The modes it brackets are checked against a dense FE model's eigenvalues in
    # tests/test_dynamics_truths.py.
    ref = NumpyDsm(robot, st)
    np.testing.assert_array_equal(j, np.add(*ref.counts(w)))


@pytest.mark.parametrize("name", ["r8", "cogiro"])
@pytest.mark.filterwarnings("ignore::cdpr_fast.errors.ModelValidityWarning")
def test_first_ten_modes_agree_with_the_fe_model_of_the_whole_robot(name, robots, home_statics):
    robot, st = robots[name], home_statics[name]
    dsm = D.natural_frequencies(robot, st, n_modes=10)
    fe = D.natural_frequencies(robot, st, method="fe", n_modes=10, elements=60)
    np.testing.assert_allclose(fe.frequencies, dsm.frequencies, rtol=5e-3)
    # and the same number of modes in a band crossing many cable poles: none lost or doubled
    top = float(dsm.frequencies[-1]) * 1.5
    n_dsm = D.natural_frequencies(robot, st, fmax=top).frequencies.size
    n_fe = D.natural_frequencies(robot, st, method="fe", fmax=top, elements=60).frequencies.size
    assert n_fe == n_dsm


def test_fe_chain_converges_to_the_dsm_as_elements_grow(robots, home_statics):
    robot, st = robots["cogiro"], home_statics["cogiro"]
    omega = np.array([2 * np.pi * 3.0])
    exact = D.dsm_core(robot, st).cable_blocks(omega).reshape(robot.m, 3, 3)
    errors = []
    for n in (5, 10, 20, 40, 80):
        fe = D.dsm_core(robot, st, elements=n).cable_blocks(omega, fe=True).reshape(robot.m, 3, 3)
        errors.append(np.abs(fe - exact).max() / np.abs(exact).max())
    assert all(b < a for a, b in itertools.pairwise(errors))
    # What remains is the DSM's neglect of axial inertia, ~(ω/ω_ax)², and its shallow-sag
    # approximation; both well below 1 % at 3 Hz on CoGiRo (first axial mode ~170 Hz).
    assert errors[-1] <= 5e-3


def test_fe_model_against_a_dense_eigensolution_of_one_clamped_chain(robots, home_statics):
    """The FE search (counts) against scipy's eigh of the same chain, assembled here."""
    robot, st = robots["camera4"], home_statics["camera4"]
    n_el = 12
    core = D.dsm_core(robot, st, elements=n_el)
    # Cable-only clamped modes: counts of the chain alone are the jumps of J0 (FE) when the
    # platform is heavy. Compare the count at many ω with eigh of an independently built chain.
    i = 0
    b = st.pose.transform(robot.attachments)[i]
    pts = cat.profile_between(
        robot.exit_points[i],
        b,
        st.unstrained_lengths[i],
        robot.weight_per_length[i],
        robot.axial_stiffness[i],
        n=n_el + 1,
    )
    l0e = st.unstrained_lengths[i] / n_el
    ea, rho, w = robot.axial_stiffness[i], robot.linear_density[i], robot.weight_per_length[i]
    fx, fz = st.fx[i], st.fz[i]
    fa = fz - w * st.unstrained_lengths[i]
    dofs = 3 * (n_el - 1)
    k = np.zeros((dofs, dofs))
    for e in range(n_el):
        d = pts[e + 1] - pts[e]
        le = np.linalg.norm(d)
        nvec = d / le
        te = np.hypot(fx, fa + w * l0e * (e + 0.5))
        ke = ea / l0e * np.outer(nvec, nvec) + te / le * (np.eye(3) - np.outer(nvec, nvec))
        for a_node, b_node in ((e, e), (e + 1, e + 1), (e, e + 1), (e + 1, e)):
            sign = 1.0 if a_node == b_node else -1.0
            ia, ib = a_node - 1, b_node - 1  # node 0 (A) and node n (B) clamped
            if 0 <= ia < n_el - 1 and 0 <= ib < n_el - 1:
                k[3 * ia : 3 * ia + 3, 3 * ib : 3 * ib + 3] += sign * ke
    mass = np.eye(dofs) * rho * l0e
    lam = scipy.linalg.eigh(k, mass, eigvals_only=True)
    omegas = np.sqrt(lam[:10])
    probe = np.sort(np.concatenate([omegas * (1 - 1e-6), omegas * (1 + 1e-6)]))
    # J0 of cable i alone: the FE counts minus those of the other cables are not exposed, so
    # use a robot whose other cables are identical by symmetry: J0_total = 4 × J0_i.
    j0, _ = core.counts(probe, fe=True)
    expect = np.searchsorted(omegas, probe)  # eigenvalues below each probe
    np.testing.assert_array_equal(j0, 4 * expect)


def test_repeated_frequencies_of_a_symmetric_robot_come_with_their_multiplicity():
    # A point mass under four identical cables from the corners of a square.
    cables = tuple(
        Cable(
            name=f"c{i}",
            exit_point=[10 * np.cos(a), 10 * np.sin(a), 15.0],
            axial_stiffness=2e5,
            linear_density=0.05,
        )
        for i, a in enumerate(np.pi / 4 + np.arange(4) * np.pi / 2)
    )
    square = Robot(
        name="square",
        platform=Platform(kind="point", mass=8.0),
        cables=cables,
        home_pose=[0.0, 0.0, 8.0],
    )
    st = S.inverse_statics(square, square.home_pose)
    sg = D.natural_frequencies(square, st, method="spring-geometric")
    # bounce, then the lateral pair
    np.testing.assert_array_equal(sg.multiplicity, [1, 2, 2])
    modes = D.natural_frequencies(square, st, n_modes=12)
    assert (modes.multiplicity >= 2).any()
    assert len(modes.labels) == modes.frequencies.size == 12
    # a group's frequencies coincide to the search tolerance, and its neighbours do not: each
    # frequency of multiplicity 2 has exactly one partner (another mode, not itself) within
    # 1e-9 (bisection to 1e-10; measured 0 for the lateral pair, ~1e-11 for cable pairs) and
    # none within 1e-9 of the next distinct frequency
    f = modes.frequencies
    for k in np.flatnonzero(modes.multiplicity == 2):
        others = np.delete(f, k)
        close = np.abs(others - f[k]) <= 1e-9 * f[k]
        assert close.sum() == 1, (k, f)
    # the count jumps by the multiplicity across each repeated frequency
    core = D.dsm_core(square, st)
    f2 = float(modes.frequencies[np.flatnonzero(modes.multiplicity == 2)[0]])
    j0a, sa = core.counts(np.array([2 * np.pi * f2 * (1 - 1e-7)]))
    j0b, sb = core.counts(np.array([2 * np.pi * f2 * (1 + 1e-7)]))
    assert int(j0b[0] + sb[0]) - int(j0a[0] + sa[0]) >= 2


def test_frf_peaks_sit_on_the_natural_frequencies(robots, home_statics):
    robot, st = robots["cogiro"], home_statics["cogiro"]
    modes = D.natural_frequencies(robot, st, fmax=8.0)
    platform = modes.frequencies[np.asarray(modes.labels) == "platform"]
    assert platform.size >= 1
    f = np.linspace(0.5, 8.0, 20001)
    frf = D.frequency_response(robot, st, f, damping=1e-3)
    mag = np.abs(frf.receptance[:, 2, 2]) + np.abs(frf.receptance[:, 0, 0])
    peaks = f[1:-1][(mag[1:-1] > mag[:-2]) & (mag[1:-1] > mag[2:])]
    for fn in platform:
        assert np.min(np.abs(peaks - fn)) <= 2e-3 * fn


def test_receptance_of_massless_cables_is_the_spring_mass_inverse(robots):
    """ρ → 0, undamped: ``H = (K − ω² M)⁻¹`` with K from the static spring-geometric model and
    M from the mass matrix, and the accelerance ``−ω² H`` tends to ``M⁻¹`` far above the
    modes (the platform's inertia alone: Newton's law)."""
    robot = robots["r8"].with_cable_properties(linear_density=1e-9)
    st = S.inverse_statics(robot, robot.home_pose)
    k = S.stiffness_matrix(robot, st)
    m = D.mass_matrix(robot, st)
    f = np.array([0.3, 1.0, 5.0, 11.0])
    frf = D.frequency_response(robot, st, f, damping=0.0)
    w2 = (2 * np.pi * f) ** 2
    # Compared as stiffness (H⁻¹), so that closeness to a mode does not amplify the
    # difference: the catenary stiffness of w ~ 1e-8 N/m cables is the spring-geometric one
    # with EA/L0 where the DSM has EA/L_e, a difference of the strain (2e-4).
    strain = float((st.tensions / robot.axial_stiffness).max())
    dyn = k[None] - w2[:, None, None] * m[None]
    err = np.abs(np.linalg.inv(frf.receptance) - dyn).max() / np.abs(k).max()
    assert err <= 3 * strain, (err, strain)
    high = D.frequency_response(robot, st, [2000.0], damping=0.0)
    # ω² M dominates K by (2000 / 16)² ~ 1.6e4: measured 1.7e-4 relative to |M⁻¹|.
    inv_m = np.linalg.inv(m)
    assert np.abs(high.accelerance[0].real - inv_m).max() <= 1e-3 * np.abs(inv_m).max()


def test_spring_models_have_only_platform_modes(robots, home_statics):
    robot, st = robots["r8"], home_statics["r8"]
    for method in ("spring", "spring-geometric", "sag-static"):
        m = D.natural_frequencies(robot, st, method=method)
        assert m.frequencies.size == robot.dof and (np.diff(m.frequencies) >= 0).all()
    # the sag-static model is softer than the spring model, the DSM adds cable modes below
    spring = D.natural_frequencies(robot, st, method="spring").frequencies
    sag = D.natural_frequencies(robot, st, method="sag-static").frequencies
    assert sag[-1] < spring[-1]
    dsm = D.natural_frequencies(robot, st, fmax=float(sag[0]))
    assert dsm.frequencies.size > 1 and "cable" in dsm.labels


def test_axial_inertia_warning(robots, home_statics):
    robot, st = robots["cogiro"], home_statics["cogiro"]
    with pytest.warns(ModelValidityWarning, match="axial"):
        D.frequency_response(robot, st, [1.0, 60.0])


# --- bad input -------------------------------------------------------------------------------


def test_bad_input(robots, home_statics):
    robot, st = robots["r8"], home_statics["r8"]
    with pytest.raises(InvalidInputError, match="omega"):
        D.dynamic_stiffness(robot, st, [-1.0])
    with pytest.raises(InvalidInputError, match="omega"):
        D.dynamic_stiffness(robot, st, [np.nan])
    with pytest.raises(InvalidInputError, match="empty"):
        D.frequency_response(robot, st, [])
    with pytest.raises(InvalidInputError, match="another robot"):
        D.natural_frequencies(robots["cogiro"], st)
    with pytest.raises(InvalidInputError, match="method"):
        D.natural_frequencies(robot, st, method="modal")
    with pytest.raises(InvalidInputError, match="fmax"):
        D.natural_frequencies(robot, st, fmax=-3.0)
    with pytest.raises(InvalidInputError, match="n_modes"):
        D.natural_frequencies(robot, st, n_modes=0)
    with pytest.raises(InvalidInputError, match="damping"):
        D.frequency_response(robot, st, [1.0], damping=-0.1)
    spring = S.inverse_statics(robot, robot.home_pose, model="spring")
    with pytest.raises(InvalidInputError, match="catenary statics"):
        D.dynamic_stiffness(robot, spring, [1.0])
    assert D.natural_frequencies(robot, spring, method="spring").frequencies.size == 6
    with pytest.raises(InvalidInputError, match="elements"):
        D.natural_frequencies(robot, st, method="fe", elements=0)
    empty = D.natural_frequencies(robot, st, fmax=1e-3)
    assert empty.frequencies.size == 0


def test_log_determinant_dips_at_the_natural_frequencies(robots, home_statics):
    robot, st = robots["cogiro"], home_statics["cogiro"]
    f = D.natural_frequencies(robot, st, n_modes=3).frequencies
    w = 2 * np.pi * np.array([f[0] * (1 - 1e-3), f[0], f[0] * (1 + 1e-3)])
    logabs, phase = D.log_determinant(robot, st, w)
    assert logabs[1] < logabs[0] - 3 and logabs[1] < logabs[2] - 3
    k = D.dynamic_stiffness(robot, st, w[:1])[0]
    sign, ref = np.linalg.slogdet(k)
    assert logabs[0] == pytest.approx(ref, rel=1e-10)
    # A real determinant: phase 0 when positive, ±π when negative (−π and π are one angle),
    # its sign from numpy's LU here, not from the core.
    assert sign in (-1.0, 1.0)
    assert abs(abs(phase[0]) - (0.0 if sign > 0 else np.pi)) < 1e-12
