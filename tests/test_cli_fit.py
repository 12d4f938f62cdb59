"""``cdpr-fast fit``: the example measurements of a CoGiRo with EA x 1.2, fitted back."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from cdpr_fast import Robot
from cdpr_fast.cli import main

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "cogiro_measurements"
EA_TRUE = 1.2 * 820510.0  # examples/cogiro_measurements/make_measurements.py: EA_FACTOR
ETA_TRUE = 0.02


def test_fit_of_the_example_writes_the_robot_with_the_true_ea(tmp_path, capsys):
    """The 8 measurements (6 modes, an FRF, a pose error) give EA and η back.

    Measured: EA 984559 N against 984612 N (5e-5 relative, standard error 5e-5), η 0.01995
    (0.25 %, standard error 0.2 %). 5e-4 on EA and 2 % on η are about 10 x those errors.
    """
    out = tmp_path / "fitted.toml"
    code = main(["fit", "cogiro", str(EXAMPLE / "measurements.toml"), "--out", str(out)])
    text = capsys.readouterr().out
    assert code == 0
    fitted = Robot.from_toml(out)
    np.testing.assert_allclose(fitted.axial_stiffness, EA_TRUE, rtol=5e-4)
    head = out.read_text().splitlines()[:4]
    eta = float(next(line for line in head if "loss_factor =" in line).split("=")[1].split()[0])
    assert abs(eta / ETA_TRUE - 1) < 0.02
    assert "parameter  unit" in text and "std. error" in text
    assert "rms [σ]" in text and "log_magnitude" in text and f"wrote {out}" in text
    # the rest of the robot file is the base robot's
    base = Robot.example("cogiro")
    assert fitted.with_cable_properties(axial_stiffness=base.axial_stiffness[0]) == base


def test_fit_of_an_frf_file_at_a_pose(tmp_path, capsys):
    """The FRF file alone, at --pose, EA only: within 5e-4 (measured 5.5e-5, SE 5e-5)."""
    out = tmp_path / "fitted.toml"
    args = ["fit", "cogiro", str(EXAMPLE / "h_zz.csv"), "--pose", "0", "0", "2"]
    args += ["--parameters", "ea", "--loss-factor", "0.02", "--starts", "1", "--out", str(out)]
    assert main(args) == 0
    assert "1 FRF" in capsys.readouterr().out
    np.testing.assert_allclose(Robot.from_toml(out).axial_stiffness, EA_TRUE, rtol=5e-4)


@pytest.mark.parametrize(
    ("edit", "extra", "needle"),
    [
        (("sigma_damping = 0.05", "sigma_damping = 0.05\nsigma = 1"), [], "measurement[0].sigma"),
        (('kind = "frf"', 'kind = "FRF"'), [], "measurement[2].kind"),
        (('file = "h_zz.csv"', 'file = "h_xx.csv"'), [], "measurement[2].file"),
        (None, ["--parameters", "ea,stiffness"], "--parameters"),
        (None, ["--per-cable", "--parameters", "loss_factor"], "--per-cable"),
        (None, ["--out", "fitted.json"], "--out"),
    ],
)
def test_bad_input_exits_2_naming_the_field(tmp_path, capsys, edit, extra, needle):
    shutil.copy(EXAMPLE / "h_zz.csv", tmp_path / "h_zz.csv")
    text = (EXAMPLE / "measurements.toml").read_text()
    if edit is not None:
        assert edit[0] in text
        text = text.replace(edit[0], edit[1], 1)
    (tmp_path / "m.toml").write_text(text)
    assert main(["fit", "cogiro", str(tmp_path / "m.toml"), *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith("cdpr-fast fit: error:") and needle in err and err.count("\n") == 1


def test_an_existing_out_is_refused_before_the_fit(tmp_path, capsys):
    out = tmp_path / "fitted.toml"
    out.write_text("keep")
    assert main(["fit", "cogiro", str(EXAMPLE / "measurements.toml"), "--out", str(out)]) == 2
    assert "--overwrite" in capsys.readouterr().err
    assert out.read_text() == "keep"
