"""Tests written from surviving mutants (mutmut on statics.py, dynamics.py; .ci/mutation_python.py).

Each test pins a behaviour that a surviving mutant changed without any test noticing: the
damping arguments of ``log_determinant``, the added masses and start pose of
``forward_statics_batch``, and the column names (with units) of a trajectory's table. The
truths are computed here from independent calls: NumPy's ``slogdet`` of the dynamic stiffness
matrix, one ``forward_statics`` per load case, and the columns written out by hand.
"""

from __future__ import annotations

import numpy as np
import pytest
from cdpr_fast import Robot
from cdpr_fast import dynamics as D
from cdpr_fast import statics as S


@pytest.fixture(scope="module")
def cogiro_home():
    robot = Robot.example("cogiro")
    pose = np.r_[robot.home_pose.position, 0.0, 0.0, 0.0]
    return robot, S.inverse_statics(robot, pose)


@pytest.mark.parametrize(
    ("damping", "viscous", "damp_tension"),
    [(0.0, 0.0, True), (0.03, 0.0, True), (0.03, 0.0, False), (0.0, 2.0, True)],
)
def test_log_determinant_is_numpys_slogdet_of_the_dynamic_stiffness(
    cogiro_home, damping, viscous, damp_tension
):
    """Every damping argument reaches the determinant (NumPy's slogdet of the same matrix)."""
    robot, st = cogiro_home
    omega = np.array([3.0, 17.0, 41.0])
    kw = {"damping": damping, "viscous": viscous, "damp_tension": damp_tension}
    logabs, phase = D.log_determinant(robot, st, omega, **kw)
    k = D.dynamic_stiffness(robot, st, omega, **kw)
    sign, ref = np.linalg.slogdet(k)
    # Two LU factorisations of the same 6×6 (entries 1e3–1e6): rounding (measured 0 in the
    # log, 1.6e-15 rad in the phase).
    np.testing.assert_allclose(logabs, ref, rtol=0, atol=1e-13)
    dphi = np.angle(np.exp(1j * (phase - np.angle(sign))))
    np.testing.assert_allclose(dphi, 0.0, rtol=0, atol=1e-14)


def test_log_determinant_damping_defaults_and_effects(cogiro_home):
    """``damp_tension`` defaults to True; a loss factor, tension damping and viscous damping
    each change the determinant (the damped DSM is complex)."""
    robot, st = cogiro_home
    omega = np.array([5.0, 23.0])
    default = D.log_determinant(robot, st, omega, damping=0.05)
    with_t = D.log_determinant(robot, st, omega, damping=0.05, damp_tension=True)
    without_t = D.log_determinant(robot, st, omega, damping=0.05, damp_tension=False)
    plain = D.log_determinant(robot, st, omega)
    np.testing.assert_array_equal(default[0], with_t[0])
    np.testing.assert_array_equal(default[1], with_t[1])
    for other in (without_t, plain, D.log_determinant(robot, st, omega, viscous=2.0)):
        assert np.max(np.abs(other[1] - default[1])) > 1e-6
    # Undamped, det K_R is real: its phase is 0 or π.
    np.testing.assert_allclose(np.abs(np.sin(plain[1])), 0.0, atol=1e-12)


def test_forward_statics_batch_is_one_forward_statics_per_case(cogiro_home):
    """Added masses, wrenches and the start pose reach every case of the batch."""
    robot, st = cogiro_home
    l0 = st.unstrained_lengths
    masses = np.array([0.0, 15.0, 40.0])
    wrenches = np.array(
        [[0.0] * 6, [20.0, -10.0, 0.0, 0.0, 0.0, 2.0], [0.0, 0.0, -50.0, 1.0, 0.0, 0.0]]
    )
    start = np.r_[robot.home_pose.position + np.array([0.05, -0.05, -0.02]), 0.0, 0.0, 0.01]
    b = S.forward_statics_batch(
        robot, l0, wrenches=wrenches, added_masses=masses, initial_pose=start
    )
    assert np.all(b.status == 0)
    for k in range(3):
        one = S.forward_statics(
            robot, l0, wrench=wrenches[k], added_mass=masses[k], initial_pose=start
        )
        # The same deterministic Newton solve from the same start: bit for bit (measured).
        np.testing.assert_array_equal(b.poses[k], one.pose.as_array())
        np.testing.assert_array_equal(b.tensions[k], one.tensions)
    # The loads matter: the heavier case sits lower.
    assert b.poses[2, 2] < b.poses[1, 2] < b.poses[0, 2]


def test_trajectory_table_columns_and_units():
    """The CSV header of a trajectory, column by column (the file format controllers read)."""
    robot = Robot.example("r8")
    poses = np.array([[0.0, 0.0, 1.0, 0.0, 0.0, 0.0], [0.1, 0.0, 1.0, 0.0, 0.0, 0.02]])
    tr = S.trajectory(robot, poses, times=[0.0, 0.5], load=2.0)
    header, rows = tr.table()
    names = robot.cable_names
    expected = ["t [s]", "x [m]", "y [m]", "z [m]", "rx [rad]", "ry [rad]", "rz [rad]"]
    expected += [f"L0_{n} [m]" for n in names]
    expected += [f"dL0_spring_{n} [m]" for n in names]
    expected += [f"tension_{n} [N]" for n in names]
    expected += [f"tension_exit_{n} [N]" for n in names]
    expected += [f"position_error_{c} [m]" for c in "xyz"]
    expected += [f"rotation_error_{c} [rad]" for c in "xyz"]
    expected += ["status"]
    assert header == expected
    assert rows.shape == (2, len(expected))
    np.testing.assert_array_equal(rows[:, 1:7], poses)
    np.testing.assert_array_equal(rows[:, 7 : 7 + len(names)], tr.unstrained_lengths)
    np.testing.assert_array_equal(rows[:, -7:-4], tr.position_error)
    np.testing.assert_array_equal(rows[:, -4:-1], tr.rotation_error)
    # Without a load there is no pose error, and no such columns.
    header2, _ = S.trajectory(robot, poses).table()
    assert not any(h.startswith(("position_error", "rotation_error")) for h in header2)
    assert header2[0] == "x [m]" and header2[-1] == "status"


def test_pose_error_result_carries_its_inputs_and_the_forward_solutions(cogiro_home):
    """Every field of the result: the loads as given, split into added masses and wrenches, the
    forward solutions' poses and tensions (one ``forward_statics`` per load, lengths held),
    the models and the robot."""
    robot, st = cogiro_home
    pose = st.pose
    loads = [25.0, [10.0, 0.0, -30.0, 0.0, 2.0, 0.0]]
    res = S.pose_error(robot, pose, loads, commanded="spring")
    assert res.loads == loads
    np.testing.assert_array_equal(res.added_mass, [25.0, 0.0])
    np.testing.assert_array_equal(res.wrench, [[0.0] * 6, [10.0, 0.0, -30.0, 0.0, 2.0, 0.0]])
    assert (res.model, res.commanded) == ("catenary", "spring")
    assert res.robot is robot
    l0 = S.inverse_statics(robot, pose, model="spring").unstrained_lengths
    np.testing.assert_array_equal(res.unstrained_lengths, l0)  # held for every load
    for k, (mass, wrench) in enumerate(zip(res.added_mass, res.wrench, strict=True)):
        one = S.forward_statics(robot, l0, wrench=wrench, added_mass=mass, initial_pose=pose)
        # The same deterministic solve from the same start: bit for bit (measured).
        np.testing.assert_array_equal(res.poses[k], one.pose.as_array())
        np.testing.assert_array_equal(res.tensions[k], one.tensions)
        np.testing.assert_array_equal(res.position_error[k], one.pose.position - pose.position)
