"""Frequency responses: the phase of the receptance and the FRF peaks tied to the natural
frequencies behind them (dynamics.FrequencyResponse.phase, dynamics.frf_peaks).

Checks against the physics, computed from the FRF itself: every platform mode of the DSM in the
band shows as a peak of a direct receptance within its half-power band, tied to that mode; the
phase of a direct receptance stays in [−π, 0] (passive damping) and passes through −π/2 at each
isolated, lightly damped platform resonance."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from cdpr_fast import analysis as A
from cdpr_fast import dynamics as D
from cdpr_fast.errors import InvalidInputError

ETA = 0.01
N_FREQUENCIES = 6000


def _band_modes_and_frf(robot, st, eta=ETA, n=N_FREQUENCIES):
    lo, hi = A.default_frf_band(robot, st)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", D.ModelValidityWarning)  # modes next to cable poles
        modes = D.natural_frequencies(robot, st, fmax=hi)
    frf = D.frequency_response(robot, st, np.linspace(lo, hi, n), damping=eta)
    return modes, frf


def _dominant_dof(modes, mass, i):
    """The DOF holding most of mode i's platform kinetic energy, φ_j² M_jj."""
    return int(np.argmax(modes.mode_shapes[i] ** 2 * np.diag(mass)))


def _residues(modes, j):
    """Modal residues of the direct receptance H_jj: φ_j² × platform share."""
    share = np.nan_to_num(modes.cable_energy_share, nan=0.0)
    return modes.mode_shapes[:, j] ** 2 * (1.0 - share)


@pytest.mark.parametrize("name", ["r8", "cogiro"])
def test_each_platform_mode_is_a_peak_tied_to_it(name, robots, home_statics):
    robot, st = robots[name], home_statics[name]
    modes, frf = _band_modes_and_frf(robot, st)
    mass = D.mass_matrix(robot, st)
    df = frf.frequencies[1] - frf.frequencies[0]
    platform = np.flatnonzero(np.asarray(modes.labels) == "platform")
    assert platform.size >= 3  # R8: 4 in its band, CoGiRo: 3
    for i in platform:
        fi = modes.frequencies[i]
        j = _dominant_dof(modes, mass, i)
        peaks = D.frf_peaks(frf, modes, dof=j)
        near = [p for p in peaks if abs(p.frequency - fi) <= 0.5 * ETA * fi + df]
        assert near, f"no peak of H_{j}{j} within the half-power band of {fi:.4g} Hz"
        tied = [p for p in near if p.mode_index == i]
        assert len(tied) == 1, (fi, near)
        pk = tied[0]
        assert pk.label == "platform" and pk.mode_frequency == fi
        # The peak is a local maximum of the FRF itself.
        k = int(np.argmin(np.abs(frf.frequencies - pk.frequency)))
        mag = frf.magnitude(j)
        assert mag[k] == pk.magnitude and mag[k] >= mag[k - 1] and mag[k] >= mag[k + 1]


@pytest.mark.parametrize("name", ["r8", "cogiro"])
def test_phase_passes_minus_half_pi_at_isolated_platform_peaks(name, robots, home_statics):
    robot, st = robots[name], home_statics[name]
    modes, frf = _band_modes_and_frf(robot, st)
    mass = D.mass_matrix(robot, st)
    f = frf.frequencies
    checked = 0
    for i in np.flatnonzero(np.asarray(modes.labels) == "platform"):
        fi = modes.frequencies[i]
        j = _dominant_dof(modes, mass, i)
        res = _residues(modes, j)
        others = np.abs(modes.frequencies - fi) <= 5 * ETA * fi
        others[i] = False
        if np.any(res[others] >= 0.1 * res[i]):
            continue  # not isolated: a neighbour of comparable strength shifts the phase
        ph = frf.phase(j)
        window = np.flatnonzero(np.abs(f - fi) <= ETA * fi)
        above = ph[window] + np.pi / 2
        # In phase below the resonance, in opposition above, −π/2 in between.
        assert above[0] > 0 > above[-1], (fi, ph[window[[0, -1]]])
        k = window[:-1][np.diff(np.sign(above)) != 0]
        assert k.size >= 1
        cross = f[k] - above[k - window[0]] * (f[k + 1] - f[k]) / (
            above[k + 1 - window[0]] - above[k - window[0]]
        )
        assert np.min(np.abs(cross - fi)) <= 0.5 * ETA * fi
        checked += 1
    assert checked >= 2


@pytest.mark.parametrize("name", ["r8", "cogiro", "fc8", "camera4"])
def test_direct_phase_of_passive_cables_lies_in_minus_pi_zero(name, robots, home_statics):
    robot, st = robots[name], home_statics[name]
    f = np.linspace(0.0, 8.0, 801)
    frf = D.frequency_response(robot, st, f, damping=0.02)
    for j in range(robot.dof):
        ph = frf.phase(j)
        np.testing.assert_array_equal(ph, np.angle(frf.receptance[:, j, j]))
        assert np.all(ph <= 0.0) and np.all(ph >= -np.pi)
        # Quasi-static at 0 Hz: H = K⁻¹ with K ≈ K₀(1 + iη) lags by about η.
        assert -2 * 0.02 <= ph[0] <= 0.0
        np.testing.assert_array_equal(frf.magnitude(j), np.abs(frf.receptance[:, j, j]))


def test_phase_of_a_cross_receptance_and_unwrap(robots, home_statics):
    robot, st = robots["cogiro"], home_statics["cogiro"]
    frf = D.frequency_response(robot, st, np.linspace(0.1, 17.0, 3000))
    wrapped = frf.phase(0, 4)
    np.testing.assert_array_equal(wrapped, np.angle(frf.receptance[:, 0, 4]))
    assert np.all(np.abs(wrapped) <= np.pi)
    unwrapped = frf.phase(0, 4, unwrap=True)
    assert np.all(np.abs(np.diff(unwrapped)) <= np.pi)
    np.testing.assert_allclose(np.exp(1j * unwrapped), np.exp(1j * wrapped), atol=1e-12)
    for bad in (6, -1, 1.5, True):
        with pytest.raises(InvalidInputError, match="dof"):
            frf.phase(bad)
    with pytest.raises(InvalidInputError, match="force_dof"):
        frf.magnitude(0, 6)


@pytest.mark.parametrize("name", ["r8", "cogiro"])
def test_every_peak_is_tied_to_a_mode_that_moves_the_platform(name, robots, home_statics):
    robot, st = robots[name], home_statics[name]
    modes, frf = _band_modes_and_frf(robot, st, n=4000)
    for j in range(robot.dof):
        peaks = D.frf_peaks(frf, modes, dof=j)
        assert peaks and [p.frequency for p in peaks] == sorted(p.frequency for p in peaks)
        for p in peaks:
            assert p.mode_index is not None, p  # every mode of the band is known
            i = p.mode_index
            assert p.label == modes.labels[i] and p.mode_frequency == modes.frequencies[i]
            # A cable mode with the platform at rest is an anti-resonance, never a peak.
            assert np.any(modes.mode_shapes[i] != 0.0)
            assert abs(p.frequency - p.mode_frequency) <= ETA * p.mode_frequency + 0.01
            assert -np.pi <= p.phase <= 0.0


def test_frf_peaks_options_and_errors(robots, home_statics):
    robot, st = robots["cogiro"], home_statics["cogiro"]
    modes, frf = _band_modes_and_frf(robot, st, n=2000)
    from scipy.signal import find_peaks

    mag = frf.magnitude(2)
    expected, _ = find_peaks(np.log10(mag), prominence=D.FRF_PEAK_PROMINENCE)
    untied = D.frf_peaks(frf, dof=2)
    np.testing.assert_array_equal([p.frequency for p in untied], frf.frequencies[expected])
    assert all(p.mode_index is None and p.label is None for p in untied)
    assert all(np.isnan(p.mode_frequency) and p.direction is None for p in untied)
    tied = D.frf_peaks(frf, modes, dof=2)
    assert [p.frequency for p in tied] == [p.frequency for p in untied]
    strong = D.frf_peaks(frf, modes, dof=2, prominence=0.5)
    assert 0 < len(strong) < len(tied)
    assert {p.frequency for p in strong} <= {p.frequency for p in tied}
    d = tied[0].as_dict()
    assert set(d) == {
        "frequency",
        "magnitude",
        "phase",
        "mode_index",
        "mode_frequency",
        "label",
        "direction",
    }
    direction = getattr(modes, "direction", None)
    if direction is not None:  # modes that carry a direction pass it on
        for p in tied:
            assert p.direction == (direction[p.mode_index] or None)
    for kwargs, field in (
        ({"prominence": 0.0}, "prominence"),
        ({"prominence": np.nan}, "prominence"),
        ({"rtol": -1.0}, "rtol"),
        ({"dof": 6}, "dof"),
    ):
        with pytest.raises(InvalidInputError, match=field):
            D.frf_peaks(frf, modes, **kwargs)
    point = robots["camera4"]
    other = D.natural_frequencies(point, home_statics["camera4"], n_modes=3)
    with pytest.raises(InvalidInputError, match="modes"):
        D.frf_peaks(frf, other, dof=2)
