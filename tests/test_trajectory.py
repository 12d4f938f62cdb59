"""Trajectories: inverse statics along a path (lengths, tensions, pose error), path helpers."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from cdpr_fast import path as P
from cdpr_fast import statics as S
from cdpr_fast.errors import ConvergenceWarning, InvalidInputError
from scipy.spatial.transform import Rotation


@pytest.mark.parametrize(
    ("name", "start", "end", "n"),
    [
        ("r8", [-0.6, -0.4, 0.8, 0, 0, 0], [0.6, 0.5, 1.6, 0, 0, 0.05], 600),
        ("r8", [-0.6, -0.4, 0.8, 0, 0, 0], [0.6, 0.5, 1.6, 0, 0, 0.05], 1000),
        ("cogiro", [-4.0, -3.0, 1.2, 0, 0, 0], [6.5, 4.5, 2.8, 0.02, 0, 0.03], 600),
    ],
)
def test_trajectory_equals_cold_solves_and_reports_infeasible_poses(robots, name, start, end, n):
    """The path leaves the workspace: those poses have a status, the rest equal cold solves."""
    robot = robots[name]
    poses = P.line(start, end, n=n)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        tr = S.trajectory(robot, poses)
        cold = S.inverse_statics_batch(robot, poses)
        spring = S.inverse_statics_batch(robot, poses, model="spring")
    assert (~tr.success).any() and tr.success.sum() > 100, "the path must leave the workspace"
    assert np.isnan(tr.unstrained_lengths[~tr.success]).all()
    # A pose fails only where the cold solve fails (a failed warm start is retried cold)...
    assert not (cold.success & ~tr.success).any()
    np.testing.assert_array_equal(tr.status[~tr.success], cold.status[~tr.success])
    # ...and on the boundary a warm start may find a solution the cold iteration misses (R8 at
    # 1000 poses: pose 770, where the cold SQP stops at an infeasible linearisation). Such a
    # solution is checked independently: the forward problem with its lengths returns the pose.
    extra = np.flatnonzero(tr.success & ~cold.success)
    assert extra.size <= 2
    for k in extra:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            fw = S.forward_statics(robot, tr.unstrained_lengths[k], initial_pose=poses[k])
        np.testing.assert_allclose(fw.pose.position, poses[k, :3], atol=1e-9)
        assert (tr.tensions[k] >= min(c.tension_min for c in robot.cables) * (1 - 1e-12)).all()
    ok = cold.success
    # Warm starts end at the same KKT point as cold solves, within the SQP's stopping rule (a
    # last step below 1e-10 of the tension scale): measured 6e-11 relative on R8, 1e-13 on CoGiRo
    # (warm starts extrapolated from the two poses before).
    np.testing.assert_allclose(tr.unstrained_lengths[ok], cold.unstrained_lengths[ok], rtol=1e-9)
    np.testing.assert_allclose(tr.tensions[ok], cold.tensions[ok], rtol=1e-9)
    np.testing.assert_allclose(tr.tensions_exit[ok], cold.tensions_exit[ok], rtol=1e-9)
    # Without warm starts the trajectory is the batch, bit for bit.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        plain = S.trajectory(robot, poses, warm_start=False)
    np.testing.assert_array_equal(plain.status, cold.status)
    np.testing.assert_array_equal(plain.unstrained_lengths[ok], cold.unstrained_lengths[ok])
    ok = tr.success & spring.success
    np.testing.assert_allclose(
        tr.length_difference[ok],
        tr.unstrained_lengths[ok] - spring.unstrained_lengths[ok],
        rtol=0,
        atol=1e-15,
    )


def test_trajectory_pose_error_equals_pose_error(r8):
    poses = P.line([-0.3, -0.2, 1.0, 0, 0, 0], [0.3, 0.2, 1.2, 0, 0, 0], n=5)
    tr = S.trajectory(r8, poses, load=2.0)
    assert tr.success.all() and tr.pose_error_status is not None
    for k in (0, 2, 4):
        pe = S.pose_error(r8, poses[k], [2.0])
        np.testing.assert_allclose(tr.position_error[k], pe.position_error[0], atol=1e-12)
        np.testing.assert_allclose(tr.rotation_error[k], pe.rotation_error[0], atol=1e-12)


def test_waypoints_are_linear_in_position_and_geodesic_in_rotation():
    a = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
    b = [1.0, 2.0, 1.5, 0.3, -0.2, 0.1]
    c = [2.0, 0.0, 1.0, 0.0, 0.0, 0.0]
    poses = P.waypoints([a, b, c], n=21)
    np.testing.assert_allclose(poses[[0, 10, 20]], [a, b, c], atol=1e-15)
    np.testing.assert_allclose(poses[5, :3], 0.5 * (np.array(a[:3]) + b[:3]), atol=1e-15)
    # Geodesic: the relative rotation between steps is the same rotation each step.
    r = Rotation.from_rotvec(poses[:11, 3:])
    steps = (r[1:] * r[:-1].inv()).as_rotvec()
    np.testing.assert_allclose(steps, np.broadcast_to(steps[0], steps.shape), atol=1e-14)
    np.testing.assert_allclose(np.linalg.norm(steps[0]) * 10, np.linalg.norm(b[3:]), rtol=1e-12)


def test_read_csv_with_units_times_and_errors(tmp_path):
    f = tmp_path / "path.csv"
    f.write_text("t [s],x [m],y [m],z [m],rz [rad]\n0,0,0,1,0\n0.5,0.1,0,1,0.01\n")
    poses, times = P.read_csv(f)
    np.testing.assert_array_equal(times, [0.0, 0.5])
    np.testing.assert_array_equal(poses[1], [0.1, 0, 1, 0, 0, 0.01])
    bad = tmp_path / "bad.csv"
    bad.write_text("x,y,z\n0,0,1\n0,zero,1\n")
    with pytest.raises(InvalidInputError, match=r"line 3, column 'y'"):
        P.read_csv(bad)
    back = tmp_path / "back.csv"
    back.write_text("t,x,y,z\n1,0,0,1\n0,0,0,1\n")
    with pytest.raises(InvalidInputError, match="increase"):
        P.read_csv(back)
    with pytest.raises(InvalidInputError, match="path"):
        P.read_csv(tmp_path / "missing.csv")


def test_trajectory_csv_has_units_and_refuses_to_overwrite(r8, tmp_path):
    poses = P.line([-0.2, 0, 1.0, 0, 0, 0], [0.2, 0, 1.0, 0, 0, 0], n=4)
    tr = S.trajectory(r8, poses, times=[0.0, 0.1, 0.2, 0.3])
    out = tr.save(tmp_path / "lengths.csv")
    lines = out.read_text().splitlines()
    assert lines[0].startswith("t [s],x [m]") and "L0_c1 [m]" in lines[0]
    assert len(lines) == 5
    row = [float(v) for v in lines[1].split(",")]
    assert row[lines[0].split(",").index("L0_c1 [m]")] == tr.unstrained_lengths[0, 0]
    with pytest.raises(InvalidInputError, match="exists"):
        tr.save(out)
