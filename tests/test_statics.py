"""Robot statics checks (docs/statics.md, docs/references.md#robot-checks) via the Python API."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from cdpr_fast import statics as S
from cdpr_fast.errors import InfeasiblePoseError, InvalidInputError, InvalidInputWarning
from cdpr_fast.pose import Pose
from cdpr_fast.robot import Cable, Platform, Robot
from scipy.optimize import minimize

NAMES = ("r8", "cogiro", "fc8", "camera4")
G = 9.81


def equilibrium_residual(robot: Robot, st: S.StaticsResult) -> np.ndarray:
    """Wrench balance recomputed here from the reported forces (independent of the core)."""
    weight = np.array([0.0, 0.0, -(robot.platform.mass + st.added_mass) * robot.gravity])
    f = st.forces.sum(axis=0) + weight + st.wrench[:3]
    if robot.platform.kind == "point":
        return f
    levers = st.pose.transform(robot.attachments) - st.pose.position
    c = st.pose.matrix @ robot.platform.center_of_mass
    m = np.cross(levers, st.forces).sum(axis=0) + np.cross(c, weight) + st.wrench[3:]
    return np.concatenate([f, m])


def point_robot(exits, mass=2.0, ea=1e5, rho=0.0) -> Robot:
    cables = tuple(
        Cable(name=f"c{i}", exit_point=a, axial_stiffness=ea, linear_density=rho)
        for i, a in enumerate(exits)
    )
    return Robot(name="hand", platform=Platform(kind="point", mass=mass), cables=cables)


# --- inverse problem -------------------------------------------------------------------------


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("model", ["catenary", "spring"])
def test_inverse_solution_is_in_equilibrium(name, model, robots):
    robot = robots[name]
    st = S.inverse_statics(robot, robot.home_pose, model=model)
    assert st.success
    res = equilibrium_residual(robot, st)
    assert np.linalg.norm(res) <= 1e-9 * robot.platform.mass * G
    assert (st.tensions >= robot.tension_min * (1 - 1e-12)).all()
    assert (st.tensions_exit <= robot.tension_max * (1 + 1e-12)).all()


@pytest.mark.parametrize("name", NAMES)
def test_forward_with_inverse_lengths_returns_the_nominal_pose(name, robots):
    robot = robots[name]
    home = robot.home_pose
    st = S.inverse_statics(robot, home)
    rot = [0.01, -0.01, 0.005] if robot.platform.kind == "rigid" else [0, 0, 0]
    start = Pose(position=home.position + np.array([0.02, -0.01, 0.03]), rotation=rot)
    fw = S.forward_statics(robot, st.unstrained_lengths, initial_pose=start)
    dp, dr = fw.pose.error(home)
    assert np.linalg.norm(dp) <= 1e-9 and np.linalg.norm(dr) <= 1e-9
    assert fw.stable
    np.testing.assert_allclose(fw.tensions, st.tensions, rtol=1e-8)


def test_spring_inverse_matches_scipy_slsqp_with_active_bounds(robots):
    """The tension QP against an independent SLSQP solve of the same straight-cable problem."""
    robot = robots["r8"].with_cable_properties(tension_min=15.0)
    pose = Pose(position=[0.5, -0.3, 1.4])
    st = S.inverse_statics(robot, pose, model="spring")
    b = pose.transform(robot.attachments)
    e = b - robot.exit_points
    e /= np.linalg.norm(e, axis=1)[:, None]
    lever = b - pose.position
    w = np.vstack([-e.T, np.cross(lever, -e).T])
    wext = np.array([0, 0, -robot.platform.mass * G, 0, 0, 0])
    ref = minimize(
        lambda t: t @ t,
        np.full(8, 30.0),
        jac=lambda t: 2 * t,
        method="SLSQP",
        constraints=[{"type": "eq", "fun": lambda t: w @ t + wext, "jac": lambda t: w}],
        bounds=[(15.0, 1e4)] * 8,
        options={"ftol": 1e-12, "maxiter": 1000},
    )
    assert ref.success
    # SLSQP stops at ftol on the objective: ~1e-7 relative in the tensions.
    np.testing.assert_allclose(st.tensions, ref.x, rtol=1e-6)
    assert st.at_min.sum() == 2 and "at tension_min" in st.message


def test_catenary_tensions_on_the_lower_bound_of_a_fully_constrained_robot(robots):
    robot = robots["fc8"]
    tmin = robot.tension_min.max() * 3
    stiff = robot.with_cable_properties(tension_min=tmin)
    st = S.inverse_statics(stiff, stiff.home_pose)
    assert st.at_min.any()
    np.testing.assert_allclose(st.tensions[st.at_min], tmin, rtol=1e-9)
    assert np.linalg.norm(equilibrium_residual(stiff, st)) <= 1e-9 * stiff.platform.mass * G


def test_infeasible_pose_names_cables_and_bounds(robots):
    robot = robots["r8"]
    with pytest.raises(InfeasiblePoseError, match="tension_min") as ei:
        S.inverse_statics(robot, [0.0, 0.0, 1.0, 0.0, 0.0, 0.1])
    assert "'c" in str(ei.value)  # cable names, not indices
    # In a batch: status and NaN, the feasible poses kept.
    poses = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, 0, 0.1], [0.3, 0.2, 1.2, 0, 0, 0]], float)
    with pytest.warns(Warning, match="1 of 3"):
        b = S.inverse_statics_batch(robot, poses)
    np.testing.assert_array_equal(b.status, [0, 4, 0])
    assert np.isnan(b.tensions[1]).all() and np.isfinite(b.tensions[[0, 2]]).all()
    assert "tension_min" in b.messages[1]


def test_batch_equals_single_calls_and_is_thread_independent(robots):
    robot = robots["cogiro"]
    rng = np.random.default_rng(0)
    poses = np.column_stack(
        [
            rng.uniform(-3, 3, 40),
            rng.uniform(-2, 2, 40),
            rng.uniform(1, 3, 40),
            rng.uniform(-0.02, 0.02, (40, 3)),
        ]
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        b1 = S.inverse_statics_batch(robot, poses, parallel=False)
        b2 = S.inverse_statics_batch(robot, poses, threads=3)
    np.testing.assert_array_equal(b1.tensions, b2.tensions)
    np.testing.assert_array_equal(b1.status, b2.status)
    k = int(np.flatnonzero(b1.success)[0])
    one = S.inverse_statics(robot, poses[k])
    np.testing.assert_array_equal(one.tensions, b1.tensions[k])


# --- hand-checkable spring cases ---------------------------------------------------------------


def test_one_vertical_cable_holds_the_weight():
    robot = point_robot([[0.0, 0.0, 3.0]], mass=2.0)
    st = S.inverse_statics(robot, [0.0, 0.0, 1.0], model="spring")
    assert st.tensions[0] == pytest.approx(2 * G, rel=1e-14)
    assert st.unstrained_lengths[0] == pytest.approx(2.0 / (1 + 2 * G / 1e5), rel=1e-14)
    k = S.stiffness_matrix(robot, st, model="spring")
    np.testing.assert_allclose(k, np.diag([0, 0, 1e5 / st.unstrained_lengths[0]]), atol=1e-9)
    kg = S.stiffness_matrix(robot, st, model="spring-geometric")
    assert kg[0, 0] == pytest.approx(2 * G / 2.0, rel=1e-12)  # pendulum: τ/l


def test_two_cable_v_and_four_cable_square():
    # V: exit points at (±1, 0, 3), mass at (0, 0, 2): 45° cables, τ = m g / (2 sin 45°).
    robot = point_robot([[-1.0, 0.0, 3.0], [1.0, 0.0, 3.0], [0.0, 0.5, 5.0]][:2], mass=3.0)
    # Two cables cannot hold a point mass in 3-D unless the load lies in their plane: it does.
    st = S.inverse_statics(robot, [0.0, 0.0, 2.0], model="spring")
    np.testing.assert_allclose(st.tensions, 3 * G / (2 * np.sin(np.pi / 4)), rtol=1e-12)
    # Square: 4 cables from (±1, ±1, 3) to (0, 0, 1).
    exits = [[1, 1, 3], [-1, 1, 3], [-1, -1, 3], [1, -1, 3]]
    robot = point_robot(np.array(exits, float), mass=4.0)
    st = S.inverse_statics(robot, [0.0, 0.0, 1.0], model="spring")
    sin_a = 2 / np.sqrt(6)
    np.testing.assert_allclose(st.tensions, 4 * G / (4 * sin_a), rtol=1e-12)
    k = S.stiffness_matrix(robot, st, model="spring")
    ea_l0 = 1e5 / st.unstrained_lengths[0]
    # Σ e eᵀ of the four chords: diag(4/6, 4/6, 16/6).
    np.testing.assert_allclose(k, ea_l0 * np.diag([4 / 6, 4 / 6, 16 / 6]), rtol=1e-12, atol=1e-9)


# --- stiffness -------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["r8", "cogiro", "fc8", "camera4"])
def test_catenary_stiffness_symmetric_and_equal_to_forward_differences(name, robots, home_statics):
    robot = robots[name]
    st = home_statics[name]
    k = S.stiffness_matrix(robot, st)
    assert np.abs(k - k.T).max() <= 1e-9 * np.abs(k).max()
    assert np.linalg.eigvalsh(k).min() > 0
    # Central differences of the forward problem under small wrenches (4th order).
    dof = robot.dof
    weight = robot.platform.mass * G
    compliance = np.zeros((dof, dof))
    for j in range(dof):
        h = 1e-3 * weight * (1.0 if j < 3 else 0.3)
        ws = np.zeros((4, 6))
        ws[:, j] = np.array([-2, -1, 1, 2]) * h
        b = S.forward_statics_batch(
            robot,
            st.unstrained_lengths,
            wrenches=ws[:, :dof] if dof == 3 else ws,
            initial_pose=robot.home_pose,
        )
        x = np.array(
            [
                np.concatenate(Pose(position=p[:3], rotation=p[3:]).error(robot.home_pose))
                for p in b.poses
            ]
        )[:, :dof]
        compliance[:, j] = (x[0] - 8 * x[1] + 8 * x[2] - x[3]) / (12 * h)
    # Truncation (h/W)^4 and the forward solves' 1e-12 W residual over the step: < 1e-7.
    np.testing.assert_allclose(
        compliance, np.linalg.inv(k), rtol=0, atol=1e-7 * np.abs(np.linalg.inv(k)).max()
    )


def test_light_cables_tend_to_spring_geometric(robots):
    robot = robots["r8"].with_cable_properties(linear_density=1e-8)
    st = S.inverse_statics(robot, [0.2, -0.1, 1.1, 0.0, 0.03, 0.0])
    kc = S.stiffness_matrix(robot, st)
    kg = S.stiffness_matrix(robot, st, model="spring-geometric")
    np.testing.assert_allclose(kc, kg, rtol=0, atol=1e-6 * np.abs(kg).max())
    sp = S.inverse_statics(robot, st.pose, model="spring")
    np.testing.assert_allclose(st.tensions, sp.tensions, rtol=1e-6)


def test_sag_softens_the_heavy_robot(robots, home_statics):
    robot = robots["fc8"]
    st = home_statics["fc8"]
    kc = S.stiffness_matrix(robot, st)
    ks = S.stiffness_matrix(robot, st, model="spring")
    assert np.linalg.eigvalsh(kc).min() < 0.9 * np.linalg.eigvalsh(ks).min()


# --- pose error ------------------------------------------------------------------------------


def test_pose_error_catenary_stiffens_with_load_spring_does_not(robots):
    robot = robots["r8"]
    loads = [0.0, 2.0, 4.0, 6.0, 8.0]
    cat = S.pose_error(robot, robot.home_pose, loads)
    spr = S.pose_error(robot, robot.home_pose, loads, model="spring", commanded="spring")
    assert cat.success.all() and spr.success.all()
    np.testing.assert_allclose(cat.position_error[0], 0, atol=1e-10)
    dz_cat = np.diff(cat.position_error[:, 2])
    dz_spr = np.diff(spr.position_error[:, 2])
    assert (dz_cat < 0).all() and (dz_spr < 0).all()  # the platform sinks
    # Catenary: each 2 kg sinks it less than the previous 2 kg (stiffening), clearly.
    assert (np.diff(np.abs(dz_cat)) < 0).all()
    assert abs(dz_cat[-1]) < 0.8 * abs(dz_cat[0])
    # Spring: nearly linear (geometric nonlinearity only).
    assert abs(dz_spr[-1]) == pytest.approx(abs(dz_spr[0]), rel=0.05)


def test_pose_error_uncompensated_chord_lengths_drop_the_platform(robots):
    robot = robots["cogiro"]
    pe = S.pose_error(robot, robot.home_pose, [0.0], commanded="chord")
    assert pe.position_error[0, 2] < -1e-3  # the cables stretch and sag: mm-level drop
    wr = S.pose_error(robot, robot.home_pose, [[50.0, 0, 0, 0, 0, 0]])
    assert wr.position_error[0, 0] > 0  # pushed along +x


# --- bad input -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"pose": [0, 0, np.nan, 0, 0, 0]}, "pose"),
        ({"pose": [0, 0]}, "pose"),
        ({"pose": "here"}, "pose"),
        ({"model": "rope"}, "model"),
        ({"wrench": [1, 2]}, "wrench"),
        ({"wrench": [0, 0, np.inf, 0, 0, 0]}, "wrench"),
        ({"added_mass": -1.0}, "added_mass"),
    ],
)
def test_inverse_bad_input(kwargs, field, robots):
    robot = robots["r8"]
    args = {"pose": robot.home_pose, **kwargs}
    with pytest.raises(InvalidInputError, match=field):
        S.inverse_statics(robot, args.pop("pose"), **args)


def test_forward_and_stiffness_bad_input(robots, home_statics):
    robot = robots["r8"]
    st = home_statics["r8"]
    with pytest.raises(InvalidInputError, match="unstrained_lengths"):
        S.forward_statics(robot, [1.0, 2.0])
    with pytest.raises(InvalidInputError, match=r"unstrained_lengths\[3\]"):
        S.forward_statics(robot, np.where(np.arange(8) == 3, -1.0, 2.5))
    with pytest.raises(InvalidInputError, match="another robot"):
        S.stiffness_matrix(robots["cogiro"], st)
    with pytest.raises(InvalidInputError, match="model"):
        S.stiffness_matrix(robot, st, model="beam")
    sp = S.inverse_statics(robot, robot.home_pose, model="spring")
    with pytest.raises(InvalidInputError, match="catenary statics"):
        S.stiffness_matrix(robot, sp, model="catenary")
    with pytest.raises(InvalidInputError, match="point platform"):
        S.inverse_statics(robots["camera4"], [0, 0, 5, 0.1, 0, 0])
    with pytest.raises(InvalidInputError, match="robot"):
        S.inverse_statics("r8.toml", [0, 0, 1])  # type: ignore[arg-type]
    with pytest.warns(InvalidInputWarning):
        b = S.inverse_statics_batch(robot, [[0, 0, 1, 0, 0, 0], [np.nan, 0, 1, 0, 0, 0]])
    assert b.status[0] == 0 and b.status[1] == 1


def test_forward_spring_from_slack_straight_cables(robots, home_statics):
    """Catenary-commanded lengths exceed the chords: every straight cable starts slack and the
    spring model's platform must sink until they tighten (Levenberg–Marquardt start)."""
    robot = robots["r8"]
    st = home_statics["r8"]
    chords = np.linalg.norm(
        robot.home_pose.transform(robot.attachments) - robot.exit_points, axis=1
    )
    assert (st.unstrained_lengths > chords).all()
    fw = S.forward_statics(robot, st.unstrained_lengths, model="spring")
    assert fw.success and fw.stable and not fw.slack.any()
    assert -3e-3 < fw.pose.position[2] - robot.home_pose.position[2] < -2e-3
    weight = robot.platform.mass * G
    assert np.linalg.norm(equilibrium_residual(robot, fw)) <= 1e-9 * weight
