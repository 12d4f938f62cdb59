"""``pose_error`` from ``forward_statics`` and SciPy rotations (docs/statics.md#pose-error).

The error of docs/conventions.md#pose-error is ``p(load) − p_d`` and the rotation vector of
``R(load) R_dᵀ``; here the held lengths come from the commanded model's own inverse solution
(or the chords), the loaded pose from ``forward_statics`` started at the nominal pose, and the
rotation vector from ``scipy.spatial.transform.Rotation`` (not the package's ``Pose`` algebra).
"""

from __future__ import annotations

import numpy as np
import pytest
from cdpr_fast import statics as S
from scipy.spatial.transform import Rotation

LOADS = [0.0, 2.5, [4.0, -3.0, 0.0, 0.6, -0.4, 0.3]]
"""The reference load, an added mass [kg] and a wrench with a moment (so the platform turns)."""

POSES = {
    "r8": [0.133, -0.179, 1.462, 0.063, 0.085, 0.033],
    "cogiro": [0.3, -0.5, 2.2, 0.04, -0.03, 0.1],
}
"""Rotated, off-centre poses inside each workspace."""


def expected(robot, pose, commanded, model):
    """Held lengths, then forward statics of each load; errors by SciPy."""
    pose = np.asarray(pose, dtype=float)
    if commanded == "chord":
        rot = Rotation.from_rotvec(pose[3:]).as_matrix()
        b = pose[:3] + robot.attachments @ rot.T
        l0 = np.linalg.norm(b - robot.exit_points, axis=1)
    else:
        l0 = S.inverse_statics(robot, pose, model=commanded).unstrained_lengths
    r_d = Rotation.from_rotvec(pose[3:])
    dp, dr = [], []
    for load in LOADS:
        kw = {"added_mass": load} if np.ndim(load) == 0 else {"wrench": np.asarray(load)}
        st = S.forward_statics(robot, l0, model=model, initial_pose=pose, **kw)
        assert st.success
        dp.append(st.pose.position - pose[:3])
        dr.append((Rotation.from_rotvec(np.array(st.pose.rotation)) * r_d.inv()).as_rotvec())
    return l0, np.array(dp), np.array(dr)


@pytest.mark.parametrize("name", ["r8", "cogiro"])
@pytest.mark.parametrize(
    ("commanded", "model"),
    [("catenary", "catenary"), ("spring", "catenary"), ("chord", "catenary"), ("spring", "spring")],
)
def test_pose_error_is_forward_statics_minus_the_nominal_pose(robots, name, commanded, model):
    robot, pose = robots[name], POSES[name]
    res = S.pose_error(robot, pose, LOADS, model=model, commanded=commanded)
    l0, dp, dr = expected(robot, pose, commanded, model)
    np.testing.assert_array_equal(res.unstrained_lengths, l0)  # the same solve, bit for bit
    # The same Newton solves from the same start (the same iterates): measured 0 m, and
    # ≤ 2.6e-17 rad between the package's rotation log and SciPy's.
    np.testing.assert_allclose(res.position_error, dp, rtol=0, atol=1e-15)
    np.testing.assert_allclose(res.rotation_error, dr, rtol=0, atol=1e-15)
    # The errors are not trivially zero: every loaded case moves and turns the platform by far
    # more than the tolerance (measured ≥ 2e-5 m and rad), so a sign or an ignored option
    # shows.
    assert np.abs(dp[1:]).max(axis=1).min() > 1e-5
    assert np.abs(dr[2]).max() > 1e-5


def test_commanded_model_changes_the_held_lengths_and_the_error(r8):
    """Holding the spring lengths on a sagging robot leaves an error at the reference load."""
    pose = POSES["r8"]
    cat = S.pose_error(r8, pose, [0.0], commanded="catenary")
    spring = S.pose_error(r8, pose, [0.0], commanded="spring")
    # Catenary lengths at the reference load reproduce the pose (Newton tolerance; measured
    # 3e-16 m).
    assert np.abs(cat.position_error).max() <= 1e-10
    # The spring lengths ignore the sag: the platform settles millimetres away (measured
    # 2.6 mm here).
    _, dp, _ = expected(r8, pose, "spring", "catenary")
    assert np.linalg.norm(dp[0]) > 1e-3
    np.testing.assert_allclose(spring.position_error[0], dp[0], rtol=0, atol=1e-15)
