"""Measured FRFs, modal identification and model updating (cdpr_fast.identification).

The truths are the model's own: a massless-cable robot's DSM is ``K(η) − ω² M_p`` exactly, so
its complex eigenvalues ``λ = ω_n²(1 + iη_n)`` are the exact modes of its FRF; on sagging
CoGiRo the undamped DSM frequencies and the perturbation damping of ``modal_damping``.
Synthetic measurements are the model's predictions at known parameters with seeded noise.
"""

from __future__ import annotations

import math
import re
import warnings
from pathlib import Path

import numpy as np
import pytest
from cdpr_fast import Robot
from cdpr_fast import dynamics as D
from cdpr_fast import identification as I
from cdpr_fast import statics as S
from cdpr_fast.errors import InvalidInputError

ETA = 0.01
EA_FACTOR = 1.3  # the "real" robot's EA against the file's
ETA_TRUE = 0.02


@pytest.fixture(scope="module")
def cogiro() -> Robot:
    return Robot.example("cogiro")


def _poses(robot: Robot) -> list[np.ndarray]:
    home = np.r_[robot.home_pose.position, 0.0, 0.0, 0.0]
    steps = ([0, 0, 0], [1.0, 0, 0], [0, 1.0, 0], [-1.0, -0.5, 0.5])
    return [home + np.r_[s, 0.0, 0.0, 0.0] for s in steps]


@pytest.fixture(scope="module")
def truth_modes(cogiro):
    """10 platform modes of the "real" CoGiRo (EA × 1.3, η = 0.02) at 4 poses."""
    truth = cogiro.with_cable_properties(axial_stiffness=cogiro.axial_stiffness[0] * EA_FACTOR)
    rows = []
    for p in _poses(cogiro):
        st = S.inverse_statics(truth, p)
        md = D.natural_frequencies(truth, st, platform_modes=3)
        zeta = I.modal_damping(truth, st, md, ETA_TRUE)
        rows += list(zip([p] * 3, md.frequencies, md.mode_numbers, zeta, strict=True))
    return rows[:10]


def _measurements(rows, seed, *, numbered=False, f_noise=0.01, z_noise=0.05):
    rng = np.random.default_rng(seed)
    return [
        I.ModeMeasurement(
            p,
            f * (1 + f_noise * rng.standard_normal()),
            damping_ratio=z * (1 + z_noise * rng.standard_normal()),
            mode_number=int(n) if numbered else None,
            sigma_frequency=f_noise,
            sigma_damping=z_noise,
        )
        for p, f, n, z in rows
    ]


# -- FRF identification --------------------------------------------------------------------


def test_identify_modes_recovers_the_exact_modes_of_a_massless_robot():
    """R8 with massless cables, off-centre: every one of its 6 modes to 0.1 % (f and ζ).

    The FRF is the exact modal sum of the complex eigenvalues, which the local fits (with the
    other peaks' poles held) reproduce to rounding: 0.1 % leaves room for the grid.
    """
    r = Robot.example("r8").with_cable_properties(linear_density=0.0)
    pose = np.r_[r.home_pose.position, 0, 0, 0] + [0.1, -0.05, 0.05, 0.02, 0.01, 0.03]
    st = S.inverse_statics(r, pose)
    k = D.dynamic_stiffness(r, st, np.array([0.0]), damping=ETA)[0]
    lam = np.linalg.eigvals(np.linalg.solve(D.mass_matrix(r, st), k))
    lam = lam[np.argsort(lam.real)]
    f_true = np.sqrt(lam.real) / (2 * np.pi)
    zeta_true = lam.imag / lam.real / 2
    frf = D.frequency_response(
        r, st, np.linspace(0.5 * f_true[0], 1.3 * f_true[-1], 4000), damping=ETA
    )
    outputs = [I.MeasuredFrf.from_model(frf, o, "z") for o in I.DOF_LABELS]
    ids = I.identify_modes(outputs)
    assert len(ids) == 6
    np.testing.assert_allclose([m.frequency for m in ids], f_true, rtol=1e-3)
    np.testing.assert_allclose([m.damping_ratio for m in ids], zeta_true, rtol=1e-3)
    # the identified shapes are the model's: MAC 1 with the real part of the eigenvectors
    pairs = I.pair_modes(ids, f_true)
    assert [(p.identified, p.model) for p in pairs] == [(i, i) for i in range(6)]


def test_identify_modes_recovers_cogiro_platform_modes_from_its_own_frf(cogiro):
    """Sagging CoGiRo at home: its first two platform modes (5.98, 9.14 Hz) from H_yy.

    Frequencies to 0.1 % of the undamped DSM; damping ratios to 1 % of modal_damping, whose
    first-order perturbation is off by O(η) relative (η = 0.01) and whose neighbouring cable
    modes with small residues sit in the fitting windows.
    """
    st = S.inverse_statics(cogiro, cogiro.home_pose)
    md = D.natural_frequencies(cogiro, st, platform_modes=2)
    zeta = I.modal_damping(cogiro, st, md, ETA)
    frf = D.frequency_response(cogiro, st, np.linspace(3.0, 12.0, 5000), damping=ETA)
    ids = I.identify_modes(I.MeasuredFrf.from_model(frf, "y"), prominence=0.2)
    pairs = I.pair_modes(ids, md.frequencies, rtol=0.01)
    assert sorted(p.model for p in pairs) == [0, 1]
    for p in pairs:
        assert abs(ids[p.identified].frequency / md.frequencies[p.model] - 1) < 1e-3
        assert abs(ids[p.identified].damping_ratio / zeta[p.model] - 1) < 1e-2


def test_identify_modes_accepts_mobility_and_accelerance(cogiro):
    st = S.inverse_statics(cogiro, cogiro.home_pose)
    frf = D.frequency_response(cogiro, st, np.linspace(5.5, 6.5, 800), damping=ETA)
    found = [
        I.identify_modes(I.MeasuredFrf.from_model(frf, "y", kind=kind), prominence=0.2)
        for kind in ("receptance", "mobility", "accelerance")
    ]
    f = [[m.frequency for m in modes] for modes in found]
    assert len(f[0]) == 1
    # the conversion divides by iω or −ω², exact up to rounding: the same fit
    np.testing.assert_allclose(f[1], f[0], rtol=1e-9)
    np.testing.assert_allclose(f[2], f[0], rtol=1e-9)


def test_pair_modes_uses_the_mac_when_shapes_are_measured():
    ident = [
        I.IdentifiedMode(
            10.0,
            0.01,
            0.005,
            10.0,
            0.005,
            np.ones(2, complex),
            np.array([1.0, 0.0]),
            ("x", "y"),
            0.0,
        ),
    ]
    # two model modes equally close in frequency; only the second has the shape along x
    shapes = np.zeros((2, 6))
    shapes[0, 1] = 1.0
    shapes[1, 0] = 1.0
    pairs = I.pair_modes(ident, [9.9, 10.1], shapes)
    assert [(p.model, p.mac) for p in pairs] == [(1, 1.0)]
    assert I.pair_modes([10.0], [20.0]) == []  # beyond rtol: unpaired


# -- reading FRFs --------------------------------------------------------------------------


def _sample_frf() -> I.MeasuredFrf:
    f = np.linspace(1.0, 3.0, 11)
    h = 1.0 / (4.0 * (1 + 0.02j) - f**2)
    return I.MeasuredFrf(f, h, "z", "z", "receptance")


def test_csv_round_trip_and_magnitude_phase_columns(tmp_path):
    frf = _sample_frf()
    path = frf.to_csv(tmp_path / "h.csv")
    back = I.read_frf(path)
    assert (back.output, back.input, back.kind) == ("z", "z", "receptance")
    np.testing.assert_array_equal(back.values, frf.values)
    rows = ["# output = x", "# kind = accelerance", "frequency,magnitude,phase_deg"]
    rows += [
        f"{float(f)!r},{float(abs(h))!r},{float(math.degrees(np.angle(h)))!r}"
        for f, h in zip(frf.frequencies, frf.values, strict=True)
    ]
    (tmp_path / "m.csv").write_text("\n".join(rows) + "\n")
    polar = I.read_frf(tmp_path / "m.csv", input="y")
    assert (polar.output, polar.input, polar.kind) == ("x", "y", "accelerance")
    np.testing.assert_allclose(polar.values, frf.values, rtol=1e-12)
    w = 2 * np.pi * frf.frequencies
    np.testing.assert_allclose(polar.receptance(), frf.values / -(w**2), rtol=1e-12)


def test_netcdf_files(tmp_path, cogiro):
    xr = pytest.importorskip("xarray")
    frf = _sample_frf()
    ds = xr.Dataset(
        {"re": ("frequency", frf.values.real), "im": ("frequency", frf.values.imag)},
        coords={"frequency": frf.frequencies},
        attrs={"output": "z", "input": "x"},
    )
    ds.to_netcdf(tmp_path / "h.nc", engine="scipy")
    back = I.read_frf(tmp_path / "h.nc")
    assert (back.output, back.input) == ("z", "x")
    np.testing.assert_allclose(back.values, frf.values, rtol=1e-15)
    st = S.inverse_statics(cogiro, cogiro.home_pose)
    model = D.frequency_response(cogiro, st, [1.0, 2.0, 3.0])
    model.save(tmp_path / "model.nc")
    entry = I.read_frf(tmp_path / "model.nc", variable="receptance", output="y", input="rx")
    np.testing.assert_allclose(entry.values, model.receptance[:, 1, 3], rtol=1e-15)


def test_read_frf_names_the_problem(tmp_path):
    (tmp_path / "bad.csv").write_text("frequency,foo\n1,2\n2,3\n3,4\n")
    with pytest.raises(InvalidInputError, match="re and im") as info:
        I.read_frf(tmp_path / "bad.csv")
    assert info.value.field == "path"
    with pytest.raises(InvalidInputError, match="ascending"):
        I.MeasuredFrf([1.0, 3.0, 2.0], [1, 1, 1])
    with pytest.raises(InvalidInputError, match="kind"):
        I.MeasuredFrf([1.0, 2.0, 3.0], [1, 1, 1], kind="velocity")  # type: ignore[arg-type]
    with pytest.raises(InvalidInputError, match=r"\.csv or \.nc"):
        (tmp_path / "h.txt").write_text("x")
        I.read_frf(tmp_path / "h.txt")


# -- model updating ------------------------------------------------------------------------


def test_fit_recovers_ea_and_loss_factor_from_ten_noisy_frequencies(cogiro, truth_modes):
    """1 % frequency noise, 5 % damping noise, modes paired by the fit: EA within 1 %, η 10 %.

    The expected error is about the standard error, 0.2 % for EA and 2.2 % for η here, so
    the bounds hold at 5 and 4.5 standard errors.
    """
    res = I.fit(cogiro, _measurements(truth_modes, seed=3), starts=3, seed=0)
    ea_true = cogiro.axial_stiffness[0] * EA_FACTOR
    assert res.names == ("axial_stiffness", "loss_factor")
    assert abs(res.values[0] / ea_true - 1) < 0.01
    assert abs(res.loss_factor / ETA_TRUE - 1) < 0.10
    assert res.mode_numbers == tuple(int(n) for _, _, n, _ in truth_modes)
    np.testing.assert_allclose(res.robot.axial_stiffness, res.values[0])
    assert res.residuals.size == 20 and np.all(np.isfinite(res.standard_errors))


def test_standard_errors_are_consistent_with_the_noise(cogiro, truth_modes):
    """Coverage over 10 seeds of z = (EA_hat − EA)/SE and the same for η.

    For a calibrated SE z is about standard normal: P(|z| <= 1) = 0.68, P(|z| <= 2.5) = 0.988.
    Passes when >= 4 of 10 lie within 1 SE (false failure 1 %), >= 9 within 2.5 SE (0.7 %) and
    the mean of z² is in [0.2, 3] (χ²₁₀/10: 0.4 % and 0.1 %), which fails an SE too small or
    too large by a factor of about 2.
    """
    ea_true = cogiro.axial_stiffness[0] * EA_FACTOR
    z = []
    for seed in range(10):
        res = I.fit(cogiro, _measurements(truth_modes, seed=100 + seed, numbered=True), starts=1)
        truth = np.array([ea_true, ETA_TRUE])
        z.append((res.values - truth) / res.standard_errors)
    z = np.abs(np.array(z))
    for col in z.T:
        assert np.sum(col <= 1.0) >= 4, col
        assert np.sum(col <= 2.5) >= 9, col
        assert 0.2 <= np.mean(col**2) <= 3.0, col


def test_fit_to_pose_errors_under_loads(cogiro):
    """EA from the platform's deflections under 3 loads at 2 poses, 2 µm noise: within 1 %."""
    truth = cogiro.with_cable_properties(axial_stiffness=cogiro.axial_stiffness[0] * 0.7)
    rng = np.random.default_rng(7)
    meas = []
    for p in _poses(cogiro)[:2]:
        loads = [20.0, [0, 0, 0, 0, 0, 50.0], [100.0, 0, 0, 0, 0, 0]]
        pe = S.pose_error(truth, p, loads)
        for i, load in enumerate(loads):
            d = np.r_[pe.position_error[i], pe.rotation_error[i]]
            meas.append(
                I.PoseErrorMeasurement(p, load, d + 2e-6 * rng.standard_normal(6), sigma=2e-6)
            )
    res = I.fit(cogiro, meas, loss_factor=False, starts=1)
    assert res.names == ("axial_stiffness",)
    assert abs(res.factors[0] / 0.7 - 1) < 0.01
    assert res.standard_errors[0] > 0


def test_fit_to_an_frf(cogiro):
    """EA and η from the model's own H_yy around its first platform mode (1 % noise): 1 %."""
    truth = cogiro.with_cable_properties(axial_stiffness=cogiro.axial_stiffness[0] * 1.1)
    pose = _poses(cogiro)[0]
    st = S.inverse_statics(truth, pose)
    f1 = D.natural_frequencies(truth, st, platform_modes=1).frequencies[0]
    frf = D.frequency_response(truth, st, np.linspace(0.95 * f1, 1.05 * f1, 60), damping=ETA_TRUE)
    h = I.MeasuredFrf.from_model(frf, "y")
    rng = np.random.default_rng(11)
    noisy = I.MeasuredFrf(
        h.frequencies, h.values * np.exp(0.01 * rng.standard_normal(60)), "y", "y"
    )
    res = I.fit(
        cogiro,
        [I.FrfMeasurement(pose, noisy, sigma=0.01)],
        starts=2,
        bounds={"axial_stiffness": (0.9, 1.3)},
    )
    assert abs(res.factors[0] / 1.1 - 1) < 0.01
    assert abs(res.loss_factor / ETA_TRUE - 1) < 0.01


PER_CABLE_FACTORS = np.array([1.3, 1.1, 0.9, 1.2, 1.0, 1.25, 0.95, 1.15])
"""The "real" CoGiRo's EA factor of each cable c1..c8."""


def test_fit_recovers_per_cable_ea_from_modes_at_six_poses(cogiro):
    """One EA per cable from 32 platform modes at 6 poses (0.1 % noise): each within 3 %.

    Off-centre poses load the cables unequally, so each cable's EA moves the modes of each
    pose differently and the 8 factors are identifiable. Measured: errors up to 1.4 %,
    standard errors 0.4–1.1 %; 3 % is about 2 x the largest error and 3 x its SE.
    """
    truth = cogiro.with_cables(
        [
            c.replace(axial_stiffness=c.axial_stiffness * k)
            for c, k in zip(cogiro.cables, PER_CABLE_FACTORS, strict=True)
        ]
    )
    home = np.r_[cogiro.home_pose.position, 0.0, 0.0, 0.0]
    steps = ([0, 0, 0], [1, 0, 0], [0, 1, 0], [-1, -0.5, 0.5], [1, -1, 0], [-1, 1, -0.5])
    rng = np.random.default_rng(0)
    meas = []
    for s in steps:
        p = home + np.r_[s, 0.0, 0.0, 0.0]
        md = D.natural_frequencies(truth, S.inverse_statics(truth, p), platform_modes=6)
        meas += [
            I.ModeMeasurement(
                p,
                f * (1 + 1e-3 * rng.standard_normal()),
                mode_number=int(n),
                sigma_frequency=1e-3,
            )
            for f, n in zip(md.frequencies, md.mode_numbers, strict=True)
        ]
    assert len(meas) >= 30
    res = I.fit(cogiro, meas, axial_stiffness="per_cable", loss_factor=False, starts=1)
    assert res.names == tuple(f"axial_stiffness[{c}]" for c in cogiro.cable_names)
    np.testing.assert_allclose(res.factors, PER_CABLE_FACTORS, rtol=0.03)
    np.testing.assert_allclose(res.robot.axial_stiffness, res.values, rtol=1e-12)
    se = res.standard_errors / res.values
    assert np.all((se > 1e-4) & (se < 0.03)), se


def test_fit_recovers_linear_density_with_ea_from_cable_and_platform_modes(cogiro):
    """ρ × 1.2 and EA × 1.1 from the 4 lowest (cable) and 3 platform modes at 3 poses.

    The cable modes fix ρ (their frequencies go as √(T/ρ) with T set by the weight), the
    platform modes then EA. 0.2 % noise; measured errors 0.18 % (EA) and 0.09 % (ρ), standard
    errors 0.09 % and 0.06 %: 1 % is 5 x the larger error.
    """
    truth = cogiro.with_cable_properties(
        axial_stiffness=cogiro.axial_stiffness[0] * 1.1,
        linear_density=cogiro.linear_density[0] * 1.2,
    )
    rng = np.random.default_rng(1)
    meas = []
    for p in (_poses(cogiro)[0], _poses(cogiro)[1], _poses(cogiro)[3]):
        st = S.inverse_statics(truth, p)
        plat = D.natural_frequencies(truth, st, platform_modes=3)
        low = D.natural_frequencies(truth, st, n_modes=4)
        rows = [
            *zip(plat.frequencies, plat.mode_numbers, strict=True),
            *zip(low.frequencies, range(1, 5), strict=True),
        ]
        meas += [
            I.ModeMeasurement(
                p, f * (1 + 2e-3 * rng.standard_normal()), mode_number=int(n), sigma_frequency=2e-3
            )
            for f, n in rows
        ]
    res = I.fit(cogiro, meas, loss_factor=False, linear_density=True, starts=1)
    assert res.names == ("axial_stiffness", "linear_density")
    np.testing.assert_allclose(res.factors, [1.1, 1.2], rtol=0.01)
    np.testing.assert_allclose(res.robot.linear_density, res.values[1], rtol=1e-12)
    assert np.all(res.standard_errors / res.values < 0.01)


def test_write_robot_reads_back_as_the_fitted_robot(cogiro, truth_modes, tmp_path):
    res = I.fit(cogiro, _measurements(truth_modes[:3], seed=1, numbered=True), starts=1)
    path = I.write_robot(res, tmp_path / "fitted.toml")
    text = path.read_text()
    assert "loss_factor =" in text and "±" in text
    assert Robot.from_toml(path) == res.robot
    with pytest.raises(InvalidInputError, match="exists"):
        I.write_robot(res, path)


def test_fit_refuses_bad_arguments(cogiro, truth_modes):
    meas = _measurements(truth_modes[:2], seed=0, numbered=True)
    with pytest.raises(InvalidInputError, match="nothing to fit"):
        I.fit(cogiro, meas, axial_stiffness=None, loss_factor=False)
    with pytest.raises(InvalidInputError, match="bounds"):
        I.fit(cogiro, meas, bounds={"axial_stiffness": (2.0, 3.0)})
    with pytest.raises(InvalidInputError, match="measurements"):
        I.fit(cogiro, [])
    with pytest.raises(InvalidInputError, match="mode_number"):
        I.ModeMeasurement(cogiro.home_pose, 5.0, mode_number=0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InvalidInputError, match="frequency"):
            I.ModeMeasurement(cogiro.home_pose, -1.0)


# -- the measurement manifest --------------------------------------------------------------

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "cogiro_measurements"


def test_read_measurements_of_the_example_manifest():
    meas = I.read_measurements(EXAMPLE / "measurements.toml")
    kinds = [type(m).__name__ for m in meas]
    assert kinds == ["ModeMeasurement"] * 6 + ["FrfMeasurement", "PoseErrorMeasurement"]
    first = meas[0]
    assert isinstance(first, I.ModeMeasurement)
    assert first.damping_ratio is not None and first.sigma_frequency == 0.002
    frf = meas[6]
    assert isinstance(frf, I.FrfMeasurement)
    assert (frf.frf.output, frf.frf.input, frf.sigma) == ("z", "z", 0.01)
    assert frf.frf.frequencies.size == 80
    np.testing.assert_array_equal(frf.frf.values, I.read_frf(EXAMPLE / "h_zz.csv").values)


@pytest.mark.parametrize(
    ("text", "field", "needle"),
    [
        ('[[measurement]]\nkind = "mode"\npose = [0, 0, 2]', "measurement[0].kind", "modes"),
        (
            '[[measurement]]\nkind = "modes"\npose = [0, 0, 2]\nfrequencies = [5.0]\nfreq = 1',
            "measurement[0].freq",
            "unknown key",
        ),
        (
            '[[measurement]]\nkind = "modes"\npose = [0, 0, 2]',
            "measurement[0].frequencies",
            "required",
        ),
        (
            '[[measurement]]\nkind = "modes"\npose = [0, 0, 2]\nfrequencies = [5.0, -1.0]',
            "measurement[0].frequencies[1]",
            "-1.0",
        ),
        (
            '[[measurement]]\nkind = "modes"\npose = [0, 2]\nfrequencies = [5.0]',
            "measurement[0].pose",
            "3 or 6",
        ),
        (
            '[[measurement]]\nkind = "modes"\npose = [0, 0, 2]\nfrequencies = [5.0]\n'
            "damping_ratios = [0.01, 0.02]",
            "measurement[0].damping_ratios",
            "expected 1 number, got 2",
        ),
        (
            '[[measurement]]\nkind = "frf"\npose = [0, 0, 2]\nfile = "none.csv"\noutput = "z"',
            "measurement[0].file",
            "no such file",
        ),
        (
            '[[measurement]]\nkind = "frf"\npose = [0, 0, 2]\nfile = "h.csv"\noutput = "q"',
            "measurement[0].output",
            "x, y, z",
        ),
        (
            '[[measurement]]\nkind = "pose_error"\npose = [0, 0, 2]\nload = "heavy"\n'
            "displacement = [0, 0, 0]",
            "measurement[0].load",
            "heavy",
        ),
        ("[robot]\nname = 1", "robot", "unknown key"),
        ("", "measurement", "at least one"),
        ("[[measurement]\n", "path", "TOML"),
    ],
)
def test_read_measurements_names_the_bad_field(tmp_path, text, field, needle):
    path = tmp_path / "m.toml"
    path.write_text(text + "\n")
    with pytest.raises(InvalidInputError, match=re.escape(needle)) as info:
        I.read_measurements(path)
    assert info.value.field == field


def test_read_measurements_frf_band(tmp_path):
    _sample_frf().to_csv(tmp_path / "h.csv")
    (tmp_path / "m.toml").write_text(
        '[[measurement]]\nkind = "frf"\npose = [0, 0, 2, 0, 0, 0]\nfile = "h.csv"\n'
        'output = "z"\nfmin = 1.5\nfmax = 2.5\nsigma = 0.02\n'
    )
    (m,) = I.read_measurements(tmp_path / "m.toml")
    assert isinstance(m, I.FrfMeasurement)
    np.testing.assert_allclose(m.frf.frequencies, [1.6, 1.8, 2.0, 2.2, 2.4])
    assert (m.frf.input, m.sigma) == ("z", 0.02)
