"""Modal quantities of the natural modes (docs/dynamics.md#modal-quantities): participation
factors and effective masses against the platform mass, platform-mode selection, mode matching
by MAC and direction labels."""

from __future__ import annotations

import dataclasses
import json
import warnings
from pathlib import Path

import numpy as np
import pytest
from cdpr_fast import dynamics as D
from cdpr_fast import statics as S
from cdpr_fast.cli import main
from cdpr_fast.errors import ConvergenceError, InvalidInputError, ModelValidityWarning
from cdpr_fast.pose import Pose

NAMES = ("r8", "cogiro", "fc8", "camera4")
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
STATIC_METHODS = ("spring", "spring-geometric", "sag-static")


def _axial_limit(robot, st):
    """20 % of the lowest first axial cable frequency [Hz]: the top of the DSM's validity."""
    wax = D.dsm_core(robot, st).cable_parameters()["axial_frequency"]
    return D.AXIAL_WARNING_RATIO * float(np.min(wax)) / (2 * np.pi)


# --- effective masses ------------------------------------------------------------------------


@pytest.mark.parametrize("method", STATIC_METHODS)
@pytest.mark.parametrize("name", NAMES)
def test_static_modes_capture_exactly_the_platform_mass_and_inertia(
    name, method, robots, home_statics
):
    robot, st = robots[name], home_statics[name]
    md = D.natural_frequencies(robot, st, method=method)
    mass = D.mass_matrix(robot, st)
    assert md.frequencies.size == robot.dof
    np.testing.assert_array_equal(md.platform_share, 1.0)
    np.testing.assert_array_equal(md.mass_matrix, mass)
    assert md.participation.shape == md.effective_mass.shape == (robot.dof, robot.dof)
    # Σ_k Γ_kᵀ Γ_k = M_p: the dof modes of a static model are complete.
    total = md.effective_mass_matrix()
    assert np.linalg.norm(total - mass) <= 1e-10 * np.linalg.norm(mass)
    np.testing.assert_allclose(md.effective_mass_sum(), np.diag(mass), rtol=1e-10)
    np.testing.assert_allclose(md.effective_mass_fraction(), 1.0, rtol=1e-10)
    np.testing.assert_allclose(md.participation**2, md.effective_mass, rtol=0, atol=0)
    # Γ_kj = φ_kᵀ M e_j with φ of unit modal mass.
    np.testing.assert_allclose(md.participation, md.mode_shapes @ mass, rtol=1e-12, atol=1e-14)
    assert md.residual_share <= 1e-9
    # a partial band captures part of the mass
    part = md.effective_mass_sum(float(md.frequencies[0]))
    assert np.all(part <= np.diag(mass) * (1 + 1e-12)) and np.any(part < 0.99 * np.diag(mass))


@pytest.mark.parametrize(
    ("name", "tol"),
    # Measured fractions of the platform mass captured by the DSM modes below 20 % of the
    # lowest axial cable frequency (the DSM's validity limit): R8 (214 modes to 30.5 Hz)
    # 0.9964, 0.9960, 0.9976 in x, y, z; CoGiRo (144 modes to 36.7 Hz) 0.9995, 0.9992, 0.9989.
    # The tolerance is about 2.5 times the measured shortfall (the tail of the modal sum
    # decays slowly, like 1/f: 1000 modes reach 0.9994 on R8, 0.9998 on CoGiRo).
    [("r8", 0.01), ("cogiro", 0.003)],
)
def test_dsm_effective_masses_tend_to_the_platform_mass(name, tol, robots, home_statics):
    robot, st = robots[name], home_statics[name]
    top = _axial_limit(robot, st)
    md = D.natural_frequencies(robot, st, fmax=top)
    mass = np.diag(md.mass_matrix)
    frac = md.effective_mass_fraction()
    assert np.all(frac[:3] >= 1 - tol), frac
    # the captured mass never exceeds the platform's, and grows with the band
    total = md.effective_mass_matrix()
    assert np.linalg.eigvalsh(md.mass_matrix - total).min() >= -1e-9 * mass.max()
    half = md.effective_mass_fraction(top / 4)
    assert np.all(half <= frac + 1e-12) and np.any(half < frac - 0.05)
    np.testing.assert_allclose(md.effective_mass_sum(), frac * mass, rtol=1e-12)
    # the completeness bound: what the modes above could still hold
    assert 0 <= md.residual_share <= 3 * tol
    # a platform share is the platform's part of the modal mass: |Lᵀψ|² = φᵀMφ · share
    psi = md.mode_shapes * np.sqrt(md.platform_share)[:, None]
    np.testing.assert_allclose(
        np.einsum("ki,ij,kj->k", psi, md.mass_matrix, psi), md.platform_share, atol=1e-12
    )


def test_platform_share_is_one_minus_the_cable_share(home_statics, robots):
    robot, st = robots["cogiro"], home_statics["cogiro"]
    md = D.natural_frequencies(robot, st, n_modes=60)
    np.testing.assert_allclose(md.platform_share, 1 - md.cable_energy_share, atol=1e-15)
    assert np.all((md.platform_share >= 0) & (md.platform_share <= 1))
    at_rest = ~np.any(md.mode_shapes != 0, axis=1)
    assert np.all(md.platform_share[at_rest] == 0)
    assert [d == "" for d in md.direction] == list(at_rest)
    np.testing.assert_array_equal(md.mode_numbers, np.arange(1, 61))
    assert md.nearby_cable_modes == () and md.platform_threshold is None


# --- platform modes --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "threshold"),
    [("r8", 0.5), ("cogiro", 0.5), ("fc8", 0.5), ("fc8", 0.2), ("camera4", 0.5)],
)
def test_platform_modes_are_those_of_a_long_search(name, threshold, robots, home_statics):
    robot, st = robots[name], home_statics[name]
    with warnings.catch_warnings():
        # fc8's platform motions lie beyond the DSM's validity band: the search says so
        warnings.simplefilter("ignore" if name == "fc8" else "error", ModelValidityWarning)
        md = D.natural_frequencies(robot, st, platform_modes=6, platform_threshold=threshold)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)  # the reference goes further
        long = D.natural_frequencies(robot, st, n_modes=int(md.mode_numbers.max(initial=0)) + 80)
    k = md.frequencies.size
    assert k <= 6 and md.platform_threshold == threshold and md.cable_band == D.CABLE_BAND
    assert np.all(md.platform_share > threshold)
    assert np.all(np.diff(md.frequencies) >= 0) and np.all(np.diff(md.mode_numbers) > 0)
    # each is the mode of the same number in the long search (10 × the search rtol)
    i = md.mode_numbers - 1
    np.testing.assert_allclose(md.frequencies, long.frequencies[i], rtol=1e-9)
    np.testing.assert_allclose(md.platform_share, long.platform_share[i], atol=1e-6)
    np.testing.assert_allclose(md.effective_mass, long.effective_mass[i], rtol=1e-5, atol=1e-9)
    assert md.direction == [long.direction[j] for j in i]
    # none skipped: they are the first platform modes of the long search
    first = np.flatnonzero(long.platform_share > threshold)[:6]
    np.testing.assert_array_equal(i, first[:k])
    if k < 6:  # fewer exist: the completeness bound shows none above
        assert md.residual_share <= threshold
        assert not np.any(long.platform_share[long.frequencies > md.search_top] > threshold)
    # the cable modes around each: every mode of the band whose platform share is at most the
    # threshold
    assert len(md.nearby_cable_modes) == k
    f = long.frequencies
    for fp, rec in zip(md.frequencies, md.nearby_cable_modes, strict=True):
        assert rec.dtype == D.NEARBY_DTYPE
        band = np.flatnonzero(
            (np.abs(f - fp) <= D.CABLE_BAND * fp) & (long.platform_share <= threshold)
        )
        np.testing.assert_array_equal(rec["number"], band + 1)
        np.testing.assert_allclose(rec["frequency"], f[band], rtol=1e-9)
        np.testing.assert_allclose(rec["platform_share"], long.platform_share[band], atol=1e-6)


def test_platform_modes_of_r8_and_cogiro(robots, home_statics):
    r8 = D.natural_frequencies(robots["r8"], home_statics["r8"], platform_modes=6)
    # R8: 82 cable modes below its first platform mode, 4 platform modes in all at 0.5
    assert r8.mode_numbers[0] == 83 and r8.frequencies.size == 4
    cogiro = D.natural_frequencies(robots["cogiro"], home_statics["cogiro"], platform_modes=2)
    np.testing.assert_array_equal(cogiro.mode_numbers, [18, 36])
    assert abs(cogiro.frequencies[0] - 5.977) < 1e-3


def test_platform_modes_of_the_static_methods(robots, home_statics):
    robot, st = robots["fc8"], home_statics["fc8"]
    full = D.natural_frequencies(robot, st, method="spring")
    three = D.natural_frequencies(robot, st, method="spring", platform_modes=3)
    np.testing.assert_array_equal(three.frequencies, full.frequencies[:3])
    np.testing.assert_array_equal(three.mode_numbers, [1, 2, 3])
    assert all(rec.size == 0 for rec in three.nearby_cable_modes)
    many = D.natural_frequencies(robot, st, method="spring", platform_modes=10)
    assert many.frequencies.size == robot.dof  # all of them: a static model has dof modes


def test_platform_mode_search_limits(robots, home_statics):
    robot, st = robots["r8"], home_statics["r8"]
    with pytest.raises(ConvergenceError, match="max_modes"):
        D.natural_frequencies(robot, st, platform_modes=1, max_modes=50)  # first is #83
    ok = D.natural_frequencies(robot, st, platform_modes=1, max_modes=100)
    assert ok.mode_numbers.tolist() == [83]
    with pytest.raises(InvalidInputError, match="platform_modes"):
        D.natural_frequencies(robot, st, platform_modes=3, n_modes=10)
    with pytest.raises(InvalidInputError, match="platform_modes"):
        D.natural_frequencies(robot, st, platform_modes=0)
    for bad in (1.0, -0.1, float("nan")):
        with pytest.raises(InvalidInputError, match="platform_threshold"):
            D.natural_frequencies(robot, st, platform_modes=1, platform_threshold=bad)
        with pytest.raises(InvalidInputError, match="cable_band"):
            D.natural_frequencies(robot, st, platform_modes=1, cable_band=bad)


# --- MAC ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", NAMES)
def test_mac_of_a_model_with_itself_is_the_identity(name, robots, home_statics):
    robot, st = robots[name], home_statics[name]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)  # fc8's modes pass its validity
        dsm = D.natural_frequencies(robot, st, platform_modes=3, platform_threshold=0.2)
    for md in (D.natural_frequencies(robot, st, method="spring"), dsm):
        mac = D.mac_matrix(md, md)
        np.testing.assert_allclose(np.diag(mac), 1.0, rtol=1e-12)
        pairs = D.match_modes(md, md, threshold=0.2)
        assert [(p.index_a, p.index_b) for p in pairs] == [
            (i, i) for i in range(md.frequencies.size)
        ]
        assert all(abs(p.mac - 1) < 1e-12 and p.frequency_a == p.frequency_b for p in pairs)
    # static modes are M-orthogonal: the MAC matrix is the identity
    sp = D.natural_frequencies(robot, st, method="spring")
    np.testing.assert_allclose(D.mac_matrix(sp, sp), np.eye(robot.dof), atol=1e-12)


def test_mac_is_scale_free_and_symmetric(robots, home_statics):
    robot, st = robots["cogiro"], home_statics["cogiro"]
    a = D.natural_frequencies(robot, st, method="spring")
    b = D.natural_frequencies(robot, st, n_modes=40)
    scaled = dataclasses.replace(b, mode_shapes=-3.0 * b.mode_shapes)
    np.testing.assert_allclose(D.mac_matrix(a, scaled), D.mac_matrix(a, b), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(D.mac_matrix(b, a), D.mac_matrix(a, b).T, rtol=1e-12, atol=1e-15)
    m = D.mac_matrix(a, b)
    assert np.all((m >= 0) & (m <= 1))
    assert np.all(m[:, ~np.any(b.mode_shapes != 0, axis=1)] == 0)  # the platform at rest


def test_cogiro_spring_heave_pairs_with_the_dsm_heave(robots, home_statics):
    robot, st = robots["cogiro"], home_statics["cogiro"]
    spring = D.natural_frequencies(robot, st, method="spring")
    assert spring.direction[0] == "heave"  # 4.23 Hz
    # CoGiRo's heave is shared with its cables' first modes (3.7-4.4 Hz): its most
    # platform-dominated DSM mode, #17 at 4.39 Hz, holds 35 % of its energy in the platform.
    dsm = D.natural_frequencies(robot, st, platform_modes=6, platform_threshold=0.3)
    pairs = {p.index_a: p for p in D.match_modes(spring, dsm, threshold=0.3)}
    heave = pairs[0]
    assert dsm.direction[heave.index_b] == "heave" and heave.direction == "heave"
    assert heave.mac > 0.99 and abs(heave.frequency_b - 4.39) < 0.01
    assert dsm.mode_numbers[heave.index_b] == 17
    # one to one
    assert len({p.index_b for p in pairs.values()}) == len(pairs)
    # at the default threshold the DSM has no heave platform mode: the spring heave is unpaired,
    # while the roll+sway mode pairs with the first DSM platform mode (5.98 Hz)
    default = D.natural_frequencies(robot, st, platform_modes=6)
    got = {p.index_a: p for p in D.match_modes(spring, default)}
    assert 0 not in got and abs(got[1].frequency_b - 5.977) < 1e-3 and got[1].mac > 0.99


def test_match_modes_input_checks(robots, home_statics):
    a = D.natural_frequencies(robots["r8"], home_statics["r8"], method="spring")
    b = D.natural_frequencies(robots["camera4"], home_statics["camera4"], method="spring")
    with pytest.raises(InvalidInputError, match="degrees"):
        D.match_modes(a, b)
    with pytest.raises(InvalidInputError, match="threshold"):
        D.match_modes(a, a, threshold=1.5)
    with pytest.raises(InvalidInputError):
        D.match_modes(a, "spring")  # type: ignore[arg-type]
    assert D.ModePair(0, 1, 1.0, 2.0, 0.9, "heave").as_dict()["index_b"] == 1


# --- directions --------------------------------------------------------------------------------


def test_direction_labels_of_r8(r8, home_statics):
    st = home_statics["r8"]
    md = D.natural_frequencies(r8, st, method="spring")
    # R8 is symmetric with its centre of mass at the reference point: the 15.8 Hz mode is a
    # pure heave, the 1.94 Hz mode a pure yaw, and the 8.39 Hz mode a sway with a little roll.
    assert md.direction == ["yaw", "sway", "surge", "heave", "pitch", "roll"]
    phi = md.mode_shapes
    assert np.allclose(phi[3, [0, 1, 3, 4, 5]], 0, atol=1e-9)  # pure z
    assert np.allclose(phi[0, :5], 0, atol=1e-9)  # pure rz
    # the sway mode: kinetic energy m y² against I_xx rx²: roll below 25 %
    m, ixx = 10.0, 0.15
    e_y, e_rx = m * phi[1, 1] ** 2, ixx * phi[1, 3] ** 2
    assert 0.1 < e_rx / (e_y + e_rx) < D.DIRECTION_SECOND_SHARE


def test_direction_labels_are_in_the_platform_frame(r8):
    # The same robot described with its platform turned by 90° about z: the attachments and the
    # inertia are given in the turned platform frame, so the world geometry is R8's at home.
    rz = Pose(position=[0.0, 0.0, 1.0], rotation=[0.0, 0.0, np.pi / 2])
    rot = rz.matrix
    cables = tuple(dataclasses.replace(c, attachment=rot.T @ c.attachment) for c in r8.cables)
    turned = dataclasses.replace(r8, name="R8 turned", cables=cables, home_pose=rz)
    a = D.natural_frequencies(r8, S.inverse_statics(r8, r8.home_pose), method="spring")
    b = D.natural_frequencies(turned, S.inverse_statics(turned, rz), method="spring")
    np.testing.assert_allclose(b.frequencies, a.frequencies, rtol=1e-9)
    # world y is the turned platform's x, world x its −y: surge and sway swap, so do roll and
    # pitch; heave and yaw stay
    assert a.direction == ["yaw", "sway", "surge", "heave", "pitch", "roll"]
    assert b.direction == ["yaw", "surge", "sway", "heave", "roll", "pitch"]


def test_combined_direction_label(robots, home_statics):
    # CoGiRo's second spring mode swings the platform sideways about a point above it: sway and
    # roll both carry more than 25 % of the kinetic energy about the centre of mass.
    robot, st = robots["cogiro"], home_statics["cogiro"]
    md = D.natural_frequencies(robot, st, method="spring")
    assert md.direction[1] == "roll+sway"
    mass = md.mass_matrix
    m = mass[0, 0]
    c = np.array([mass[5, 1], mass[3, 2], mass[4, 0]]) / m  # M_rt = m [c]×
    phi = md.mode_shapes[1]
    v = phi[:3] + np.cross(phi[3:], c)
    inertia = mass[3:, 3:] + m * _skew(c) @ _skew(c)  # about the centre of mass
    e = np.concatenate([m * v**2, np.diag(inertia) * phi[3:] ** 2])
    share = e / e.sum()
    assert share[3] > share[1] >= 0.25 and np.all(np.delete(share, [1, 3]) < 0.25)


def _skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


@pytest.mark.parametrize("name", ["r8", "camera4"])
def test_platform_shares_sum_to_the_degrees_of_freedom(name, robots, home_statics):
    # Σ_k platform_share_k = tr(M Σ ψψᵀ) → dof: a check of every share, those of the cable
    # modes next to a clamped frequency included (R8 and Camera4 have many above 90 Hz, whose
    # energy a careless finite difference across the pole gets wrong by orders of magnitude).
    robot, st = robots[name], home_statics[name]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)  # far past the axial limit
        md = D.natural_frequencies(robot, st, n_modes=1000)
    total = float(md.platform_share.sum())
    # measured: R8 5.9926 (to 146 Hz), Camera4 2.9984 (to 118 Hz)
    assert robot.dof - 0.02 <= total <= robot.dof + 1e-6
    assert np.all(md.effective_mass_fraction() <= 1 + 1e-6)
    assert md.residual_share <= 0.01


# --- command line ------------------------------------------------------------------------------


def _cli(args, capsys):
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_cli_default_shows_the_platform_modes_and_the_pairs(capsys, robots, home_statics):
    path = str(EXAMPLES / "cogiro.toml")
    code, out, err = _cli(["modes", path], capsys)
    assert code == 0 and err == ""
    assert "first 6 platform modes of the DSM (platform share > 0.5)" in out
    assert "spring 5.881 Hz ↔ DSM 5.977 Hz (roll+sway), MAC 1.000" in out
    assert "4.233 Hz (heave)" in out  # the spring heave has no DSM platform mode
    assert "only 3 DSM modes" in out and "cable modes ±10%" in out
    code, out, _ = _cli(["modes", path, "--json"], capsys)
    data = json.loads(out)
    pm = data["platform_modes"]
    robot, st = robots["cogiro"], home_statics["cogiro"]
    dsm = D.natural_frequencies(robot, st, platform_modes=6)
    np.testing.assert_allclose(pm["dsm"]["frequencies"], dsm.frequencies, rtol=1e-15)
    assert pm["dsm"]["mode_numbers"] == dsm.mode_numbers.tolist()
    assert pm["dsm"]["direction"] == dsm.direction
    assert [r["number"] for r in pm["dsm"]["nearby_cable_modes"]] == [
        rec["number"].tolist() for rec in dsm.nearby_cable_modes
    ]
    spring = D.natural_frequencies(robot, st, method="spring")
    assert pm["pairs"]["spring"] == [p.as_dict() for p in D.match_modes(spring, dsm)]
    assert len(data["methods"]["dsm"]["frequencies"]) == 12  # the plain list is kept


def test_cli_platform_modes_option_and_plain_list(capsys):
    path = str(EXAMPLES / "r8.toml")
    code, out, _ = _cli(["modes", path, "--platform-modes", "2", "--json"], capsys)
    assert code == 0
    assert json.loads(out)["platform_modes"]["dsm"]["mode_numbers"] == [83, 100]
    code, out, _ = _cli(["modes", path, "--n-modes", "5"], capsys)
    assert code == 0 and "platform modes of the DSM" not in out and "DSM mode" in out
    code, out, _ = _cli(["modes", path, "--n-modes", "5", "--platform-modes", "1"], capsys)
    assert code == 0 and "DSM mode" in out and "first 1 platform mode of the DSM" in out
    code, _, err = _cli(["modes", path, "--platform-modes", "0"], capsys)
    assert code == 2 and "--platform-modes" in err
