"""The headline results the README and docs state, pinned to the digits they print.

docs/dynamics.md#the-flagship-result (CoGiRo: 17 cable-dominated modes, then the first
platform-dominated mode at 5.98 Hz; R8: 82 cable modes, then 12.85 Hz) and the README's and
docs/examples.md#r8's "R8 is about 5 times softer than the spring model says". A change of
the physics that breaks the story fails here even when every model still agrees with itself.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from cdpr_fast import dynamics as D
from cdpr_fast import statics as S


def test_cogiro_17_cable_modes_then_its_first_platform_mode_at_5_98_hz(robots, home_statics):
    robot, st = robots["cogiro"], home_statics["cogiro"]
    modes = D.natural_frequencies(robot, st, n_modes=18)
    assert list(modes.labels) == ["cable"] * 17 + ["platform"]
    # "5.98 Hz": the printed digits, ±0.005 (measured 5.977).
    assert modes.frequencies[17] == pytest.approx(5.98, abs=5e-3)
    # "the cables' own first modes (≈ 3.7–4.4 Hz)" below it
    assert 3.65 <= modes.frequencies[0] and modes.frequencies[16] <= 4.45
    # and the static models' first platform mode (4.2 Hz) lies among those cable modes
    spring = D.natural_frequencies(robot, st, method="sag-static").frequencies
    assert modes.frequencies[0] < spring[0] < modes.frequencies[16]


def test_r8_82_cable_modes_then_its_first_platform_mode_at_12_85_hz(robots, home_statics):
    robot, st = robots["r8"], home_statics["r8"]
    modes = D.natural_frequencies(robot, st, n_modes=83)
    assert list(modes.labels) == ["cable"] * 82 + ["platform"]
    # "12.85 Hz" (docs/dynamics.md#the-flagship-result), ±0.005 (measured 12.852).
    assert modes.frequencies[82] == pytest.approx(12.85, abs=5e-3)


def test_r8_is_about_five_times_softer_than_the_spring_model(robots, home_statics):
    """README: "the sag makes the robot 5× softer than the spring model says".

    Read as the stiffness along the platform's translations and tilts: the generalised
    eigenvalues of ``(K_spring, K_catenary)`` (how many times stiffer the spring model is along
    each eigen-direction) and the diagonal ratios. Yaw is the exception: the spring model has
    no geometric stiffness, which dominates R8's yaw, so the catenary model is the stiffer one
    about z (ratio 0.63).
    """
    robot, st = robots["r8"], home_statics["r8"]
    k_cat = S.stiffness_matrix(robot, st)
    sp = S.inverse_statics(robot, robot.home_pose, model="spring")
    k_spring = S.stiffness_matrix(robot, sp, model="spring")
    ratio = np.sort(scipy.linalg.eigvalsh(k_spring, k_cat))
    # "5×", one significant digit: each of the five non-yaw ratios rounds to 5 or 6
    # (measured 4.93, 4.94, 5.59, 6.13, 6.20), their geometric mean to 5 (5.5).
    assert ratio[0] == pytest.approx(0.632, abs=5e-3)
    assert np.all((ratio[1:] > 4.5) & (ratio[1:] < 6.5)), ratio
    assert 4.5 < float(np.exp(np.log(ratio[1:]).mean())) < 6.0
    diag = np.diag(k_spring) / np.diag(k_cat)
    # surge, sway, heave, roll, pitch: measured 5.73, 5.58, 5.59, 4.96, 4.95
    assert np.all((diag[:5] > 4.5) & (diag[:5] < 6.0)), diag
