"""Synthetic measurements of a "real" CoGiRo whose cables are stiffer than its robot file says.

Run: ``python examples/cogiro_measurements/make_measurements.py [OUT_DIR]`` (default: this
script's folder). It writes ``measurements.toml`` (the manifest of ``cdpr-fast fit``,
docs/identification.md#measurement-files) and ``h_zz.csv``, the FRF it names, made by the model
itself with the cables' EA multiplied by :data:`EA_FACTOR` and a loss factor
:data:`LOSS_FACTOR`, plus seeded noise. Fitting them back::

    cdpr-fast fit cogiro examples/cogiro_measurements/measurements.toml --out fitted.toml

should give EA close to ``EA_FACTOR`` times the file's 820510 N and η close to 0.02.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from cdpr_fast import Robot
from cdpr_fast import dynamics as D
from cdpr_fast import identification as I
from cdpr_fast import statics as S

EA_FACTOR = 1.2
"""The "real" cables' EA over the robot file's."""

LOSS_FACTOR = 0.02
"""The "real" cables' loss factor."""

FREQUENCY_NOISE = 0.002
"""Relative standard deviation of the measured natural frequencies."""

DAMPING_NOISE = 0.05
"""Relative standard deviation of the measured damping ratios."""

FRF_NOISE = 0.01
"""Standard deviation of ln |H| and of the phase [rad] of the measured FRF."""

SEED = 14


def make_measurements(out_dir: str | Path, *, seed: int = SEED) -> Path:
    """Write ``measurements.toml`` and ``h_zz.csv`` into ``out_dir``; return the manifest.

    The manifest holds the 3 lowest platform modes (frequency [Hz], damping ratio) at home and
    at (1, 0.5, 2) m, the driving-point receptance H_zz [m/N] at home over ±6 % of the first
    platform mode (80 points), and the platform's displacement [m, rad] under 50 kg added at
    home, the lengths held. Every value is the model's for the robot file's CoGiRo with EA ×
    :data:`EA_FACTOR` and the loss factor :data:`LOSS_FACTOR`, with seeded Gaussian noise.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        An existing directory; the two files in it are replaced.
    seed : int, optional
        Of the noise.

    Returns
    -------
    pathlib.Path
        The manifest.
    """
    out = Path(out_dir)
    base = Robot.example("cogiro")
    truth = base.with_cable_properties(axial_stiffness=base.axial_stiffness[0] * EA_FACTOR)
    rng = np.random.default_rng(seed)
    home = [0.0, 0.0, 2.0]
    lines = [
        "# Synthetic measurements of CoGiRo, EA x 1.2 and loss factor 0.02 (made by",
        "# make_measurements.py beside this file; docs/identification.md#measurement-files).",
    ]
    for pose in (home, [1.0, 0.5, 2.0]):
        st = S.inverse_statics(truth, pose)
        md = D.natural_frequencies(truth, st, platform_modes=3)
        zeta = I.modal_damping(truth, st, md, LOSS_FACTOR)
        f = md.frequencies * (1 + FREQUENCY_NOISE * rng.standard_normal(md.frequencies.size))
        z = zeta * (1 + DAMPING_NOISE * rng.standard_normal(zeta.size))
        lines += [
            "",
            "[[measurement]]",
            'kind = "modes"',
            f"pose = {pose}",
            f"frequencies = [{', '.join(f'{v:.5f}' for v in f)}]  # Hz",
            f"damping_ratios = [{', '.join(f'{v:.5f}' for v in z)}]",
            f"sigma_frequency = {FREQUENCY_NOISE}",
            f"sigma_damping = {DAMPING_NOISE}",
        ]
    st = S.inverse_statics(truth, home)
    f1 = D.natural_frequencies(truth, st, platform_modes=1).frequencies[0]
    grid = np.linspace(0.94 * f1, 1.06 * f1, 80)
    frf = D.frequency_response(truth, st, grid, damping=LOSS_FACTOR)
    h = I.MeasuredFrf.from_model(frf, "z")
    noise = FRF_NOISE * (rng.standard_normal(grid.size) + 1j * rng.standard_normal(grid.size))
    I.MeasuredFrf(grid, h.values * np.exp(noise), "z", "z").to_csv(out / "h_zz.csv", overwrite=True)
    lines += [
        "",
        "[[measurement]]",
        'kind = "frf"',
        f"pose = {home}",
        'file = "h_zz.csv"',
        'output = "z"',
        'input = "z"',
        f"sigma = {FRF_NOISE}",
    ]
    pe = S.pose_error(truth, home, [50.0])
    d = np.r_[pe.position_error[0], pe.rotation_error[0]]
    d = d + 2e-6 * rng.standard_normal(6)
    lines += [
        "",
        "[[measurement]]",
        'kind = "pose_error"',
        f"pose = {home}",
        "load = 50.0  # kg added at the centre of mass",
        f"displacement = [{', '.join(f'{v:.4e}' for v in d)}]  # m, rad",
        "sigma = 2e-6  # m, rad",
    ]
    manifest = out / "measurements.toml"
    manifest.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return manifest


if __name__ == "__main__":
    target = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent
    print(make_measurements(target))
