"""Tests written from surviving mutants (mutmut on the physics modules; .ci/mutation_python.py).

Each test pins a behaviour that a surviving mutant changed without any test noticing. The
truths are independent of the code under test: NumPy's ``slogdet`` and SciPy's generalised
eigensolver on the package's matrices, the closed forms of a spring chain (the
Wittrick–Williams count of a condensed two-mass model), the catenary tension identity
``T_upper − T_lower = w h``, the balance of the cable forces with the weight, the first-order
response ``K⁻¹ f`` to a small force, and single-pose calls that a batch or a sweep must equal.
Argument checks that a mutant loosened are pinned by the error type and the field it names.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import scipy.linalg
from cdpr_fast import Pose, Robot
from cdpr_fast import dynamics as D
from cdpr_fast import statics as S
from cdpr_fast import workspace as W
from cdpr_fast.errors import (
    STATUS_DEGENERATE,
    STATUS_INFEASIBLE,
    STATUS_NOT_CONVERGED,
    InfeasiblePoseError,
    InvalidInputError,
)
from cdpr_fast.pose import rotation_matrix, rotation_vector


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


# -- workspace sweeps: the frequency columns and the first-DSM-frequency search --------------

R8_POSES = np.array(
    [
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        [-0.3, 0.1, 0.8, 0.0, 0.0, 0.0],
        [-1.6, -1.0, 0.6, 0.0, 0.0, 0.0],  # infeasible (c2 at tension_min)
    ]
)
"""Two feasible poses of R8 and one outside its workspace."""


def _quiet_sweep(robot, poses, quantities):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the summary warning of the infeasible pose
        return W.sweep(robot, poses, quantities=quantities, progress=False)


def _first_eigenfrequency(k, m):
    """Lowest ``sqrt(λ)/2π`` [Hz] of ``K φ = λ M φ`` (SciPy's generalised eigensolver)."""
    return float(np.sqrt(scipy.linalg.eigh(0.5 * (k + k.T), m, eigvals_only=True)[0]) / (2 * np.pi))


def test_sweep_frequency_columns_are_the_single_pose_ones():
    """Every frequency column of a sweep, in Hz, against the single-pose API and SciPy: the
    spring and sag-static frequencies are the generalised eigenvalues of the spring and
    catenary stiffness with the platform mass, the clamped-cable count is the ``J0`` of the
    pose's own DSM at the sag-static frequency (docs/workspace.md#the-sweep), and the group
    statuses are 0 where computed, the platform one matching the frequency one where no DSM
    was built."""
    robot = Robot.example("r8")
    q = ("statics", "pose_error", "frequency", "platform_frequency")
    res = _quiet_sweep(robot, R8_POSES, q)
    d = res.data
    np.testing.assert_array_equal(res.status, [0, 0, STATUS_INFEASIBLE])
    for k in (0, 1):
        st = S.inverse_statics(robot, R8_POSES[k])
        sp = S.inverse_statics(robot, R8_POSES[k], model="spring")
        m = D.mass_matrix(robot, st)
        f_spring = _first_eigenfrequency(S.stiffness_matrix(robot, sp, model="spring"), m)
        f_sag = _first_eigenfrequency(S.stiffness_matrix(robot, st), m)
        # Two symmetric 6×6 eigensolvers on the same matrices: rounding (measured 6e-15).
        assert d["first_frequency_spring"][k] == pytest.approx(f_spring, rel=1e-13)
        assert d["first_frequency_sag_static"][k] == pytest.approx(f_sag, rel=1e-13)
        j0, _ = D.dsm_core(robot, st).counts(np.array([2 * np.pi * f_sag]))
        assert d["clamped_cable_modes_below_sag_static"][k] == j0[0]  # 8 and 6
    assert np.isnan(d["first_frequency_spring"][2]) and np.isnan(d["first_frequency_sag_static"][2])
    for key in ("frequency_status", "pose_error_status", "platform_frequency_status"):
        assert d[key].dtype == np.int32, key
        np.testing.assert_array_equal(d[key][:2], 0, err_msg=key)
    np.testing.assert_array_equal(d["platform_frequency_status"], d["frequency_status"])


class _SpringChain:
    """A platform of mass ``M`` on a spring ``k1``, optionally carrying a "cable": a mass ``m2``
    on a spring ``k2``, as the stand-in of a sweep's DSM for :func:`W._first_dsm_frequency`.

    Condensed on the platform, ``K_R(ω) = k1 − M ω² + k2 m2 ω² / (m2 ω² − k2)``, with the pole
    of the clamped "cable" at ``sqrt(k2/m2)``; the Wittrick–Williams count is ``J0 + s{K_R}``,
    ``J0`` the clamped frequencies below ω (Wittrick and Williams, 1971). One entry per pose.
    """

    def __init__(self, k1, mass, k2, m2):
        self.k1, self.mass, self.k2, self.m2 = (np.asarray(v, float) for v in (k1, mass, k2, m2))

    def _kr(self, items, w):
        k1, mass, k2, m2 = (v[items] for v in (self.k1, self.mass, self.k2, self.m2))
        with np.errstate(divide="ignore", invalid="ignore"):
            cable = np.where(m2 > 0, k2 * m2 * w**2 / (m2 * w**2 - k2), 0.0)
        return k1 - mass * w**2 + cable

    def counts(self, items, w):
        j0 = (self.m2[items] > 0) & (self.m2[items] * w**2 > self.k2[items])
        return j0.astype(np.int64), (self._kr(items, w) < 0).astype(np.int64)

    def eigenvalues(self, items, w, index):
        assert np.all(index == 0)  # the first mode: no negative eigenvalue below it
        return self._kr(items, w)


def test_first_dsm_frequency_brackets_from_below_the_start():
    """The first natural frequency found from a start below it (the start doubled until the
    count reaches 1, docs/workspace.md#the-sweep), against the closed forms: SciPy's 2×2
    eigenproblem of the chain whose doublings jump over the band between the "cable" pole and
    the second mode, and ``sqrt(k/M)`` of a lone oscillator, which has no second mode. A
    negative stiffness is an unstable equilibrium (count 1 at zero frequency), a mode beyond
    ``2⁶⁰`` starts is not converged, a pose not searched stays NaN with status 0."""
    core = _SpringChain(
        k1=[1.0, 4.0, -1.0, 1.0, 9.0], mass=[1.0] * 5, k2=[0.04, 0, 0, 0, 0], m2=[0.01, 0, 0, 0, 0]
    )
    start = np.array([0.3, 0.1, 1.0, 1e-20, 1.0])  # 0.3 → 0.6 → 1.2 (mode 0.993, pole 2.0)
    ok = np.array([True, True, True, True, False])
    omega, status = W._first_dsm_frequency(core, start, ok)
    chain = np.sqrt(scipy.linalg.eigh([[1.04, -0.04], [-0.04, 0.04]], np.diag([1.0, 0.01]))[0])
    assert chain[0] < 1.2 < 2.0 < chain[1] < 2.4  # the doublings 1.2, 2.4 skip (2.0, ω₂)
    # Bisected to RTOL_FREQUENCY = 1e-9 (measured 1.6e-10 and 2.5e-10).
    assert omega[0] == pytest.approx(chain[0], rel=1e-9)
    assert omega[1] == pytest.approx(2.0, rel=1e-9)
    assert np.isnan(omega[2:]).all()
    np.testing.assert_array_equal(status, [0, 0, STATUS_DEGENERATE, STATUS_NOT_CONVERGED, 0])


def test_a_failed_search_fails_the_pose_frequencies_and_keeps_the_statics(monkeypatch):
    """Where the first-DSM-frequency search or the platform-mode search fails, the pose takes
    its status and a message and loses all its frequencies, keeping its statics; a pose that
    failed before keeps its own status (docs/workspace.md#the-sweep)."""
    robot = Robot.example("r8")
    q = ("statics", "frequency", "platform_frequency")
    clean = _quiet_sweep(robot, R8_POSES, q)
    search = W._first_dsm_frequency
    platform = W.first_platform_modes

    def failing_search(core, omega_sag, ok):
        omega, status = search(core, omega_sag, ok)
        omega[:2], status[:2] = np.nan, [STATUS_DEGENERATE, STATUS_NOT_CONVERGED]
        return omega, status

    monkeypatch.setattr(W, "_first_dsm_frequency", failing_search)
    res = _quiet_sweep(robot, R8_POSES, q)
    np.testing.assert_array_equal(
        res.status, [STATUS_DEGENERATE, STATUS_NOT_CONVERGED, STATUS_INFEASIBLE]
    )
    assert res.messages[0].startswith("natural frequencies: unstable equilibrium")
    assert res.messages[1] == (
        f"natural frequencies: no mode found below {2**60} x the sag-static frequency"
    )
    assert res.messages[2] == clean.messages[2]
    np.testing.assert_array_equal(res.data["frequency_status"][:2], res.status[:2])
    for key in (
        "first_frequency_dsm",
        "first_frequency_spring",
        "first_frequency_sag_static",
        "clamped_cable_modes_below_sag_static",
    ):
        assert np.isnan(res.data[key][:2]).all(), key
    np.testing.assert_array_equal(res.data["tensions"], clean.data["tensions"])

    def failing_platform(core, omega_start, ok, **kw):
        omega, near, status, messages = platform(core, omega_start, ok, **kw)
        status, messages = status.copy(), list(messages)
        status[[0, 2]] = STATUS_NOT_CONVERGED
        messages[0] = messages[2] = "platform modes: no platform mode found"
        return omega, near, status, messages

    monkeypatch.setattr(W, "_first_dsm_frequency", search)
    monkeypatch.setattr(W, "first_platform_modes", failing_platform)
    res = _quiet_sweep(robot, R8_POSES, q)
    np.testing.assert_array_equal(res.status, [STATUS_NOT_CONVERGED, 0, STATUS_INFEASIBLE])
    assert res.messages == ["platform modes: no platform mode found", "", clean.messages[2]]


@pytest.mark.parametrize("load", [25.0, [10.0, 0.0, -30.0, 0.0, 2.0, 0.0]])
def test_sweep_pose_error_is_under_the_load_given(load):
    """The pose error of a sweep is that of :func:`S.pose_error` under the load given (a mass
    or a wrench), at every pose, chunk by chunk; ``progress`` hears of every chunk, and the
    result keeps the load and the grid's axes."""
    robot = Robot.example("r8")
    g = W.grid(robot, x=(-0.3, 0.3, 3), y=0.1, z=(0.9, 1.1, 2))
    calls = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = W.sweep(
            robot,
            g,
            quantities=("statics", "pose_error"),
            load=load,
            chunk=4,
            progress=lambda done, total: calls.append((done, total)),
        )
    assert calls == [(1, 2), (2, 2)]
    assert res.grid_shape == (3, 1, 2) and res.axes.keys() == {"x", "y", "z"}
    for key, v in g.axes.items():
        np.testing.assert_array_equal(res.axes[key], v)
    assert res.success.all()
    mass, wrench = (load, np.zeros(6)) if np.ndim(load) == 0 else (0.0, np.asarray(load))
    assert res.load["added_mass"] == mass
    np.testing.assert_array_equal(res.load["wrench"], wrench)
    for k, pose in enumerate(np.asarray(g)):
        pe = S.pose_error(robot, pose, [load])
        # The same forward solve from the same start: rounding of the norm (measured 2e-16).
        assert res.data["pose_error_catenary"][k] == pytest.approx(
            np.linalg.norm(pe.position_error[0]), rel=1e-13
        )


# -- statics: load cases given as masses only, loads as an array, bad loads named ------------


def test_forward_statics_batch_of_masses_alone_is_one_forward_statics_per_mass(cogiro_home):
    """Without wrenches, the added masses alone make the load cases (one solve each, from the
    same start), and with neither there is one case: the platform weight."""
    robot, st = cogiro_home
    l0 = st.unstrained_lengths
    masses = np.array([0.0, 15.0, 40.0])
    b = S.forward_statics_batch(robot, l0, added_masses=masses, initial_pose=st.pose)
    assert b.poses.shape == (3, 6) and np.all(b.status == 0)
    for k, mass in enumerate(masses):
        one = S.forward_statics(robot, l0, added_mass=mass, initial_pose=st.pose)
        # The same deterministic Newton solve from the same start: bit for bit (measured).
        np.testing.assert_array_equal(b.poses[k], one.pose.as_array())
    assert b.poses[2, 2] < b.poses[1, 2] < b.poses[0, 2]  # heavier sits lower
    alone = S.forward_statics_batch(robot, l0, initial_pose=st.pose)
    assert alone.poses.shape == (1, 6)
    np.testing.assert_array_equal(alone.poses[0], b.poses[0])


def test_pose_error_takes_the_loads_as_an_array(cogiro_home):
    """An array of masses is the same loads as the list of them."""
    robot, st = cogiro_home
    from_list = S.pose_error(robot, st.pose, [25.0, 40.0])
    from_array = S.pose_error(robot, st.pose, np.array([25.0, 40.0]))
    np.testing.assert_array_equal(from_array.position_error, from_list.position_error)
    np.testing.assert_array_equal(from_array.added_mass, [25.0, 40.0])
    # The heavier load moves the platform further down.
    assert from_list.position_error[1, 2] < from_list.position_error[0, 2] < 0


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"loads": 5.0}, "loads"),
        ({"loads": "25"}, "loads"),
        ({"loads": np.array(5.0)}, "loads"),
        ({"loads": []}, "loads"),
        ({"loads": [10.0, -5.0]}, "loads[1]"),
        ({"loads": [np.nan]}, "loads[0]"),
        ({"loads": [10.0, [1.0, 2.0]]}, "loads[1]"),
        ({"loads": [10.0, "heavy"]}, "loads[1]"),
        ({"loads": [10.0], "model": "chord"}, "model"),
        ({"loads": [10.0], "commanded": "exact"}, "commanded"),
    ],
)
def test_pose_error_bad_input_is_named(cogiro_home, kwargs, field):
    """A bad load or model is an InvalidInputError naming it (the load by its index)."""
    robot, st = cogiro_home
    with pytest.raises(InvalidInputError) as info:
        S.pose_error(robot, st.pose, **kwargs)
    assert info.value.field == field


def test_point_platform_takes_forces_as_three_or_six_numbers():
    """A point platform's wrench is 3 forces or 6 numbers with a zero moment, the same load; a
    small force moves it by ``K⁻¹ f`` (``K`` the stiffness of :func:`S.stiffness_matrix`); a
    moment, in any component of any row, is refused naming the row."""
    robot = Robot.example("camera4")
    st = S.inverse_statics(robot, robot.home_pose.position)
    l0 = st.unstrained_lengths
    f = np.array([0.05, -0.03, -0.1])
    three = S.forward_statics_batch(robot, l0, wrenches=[[0.0] * 3, f], initial_pose=st.pose)
    six = S.forward_statics_batch(
        robot, l0, wrenches=[[0.0] * 6, [*f, 0.0, 0.0, 0.0]], initial_pose=st.pose
    )
    np.testing.assert_array_equal(six.poses, three.poses)
    moved = three.poses[1, :3] - three.poses[0, :3]
    linear = np.linalg.solve(S.stiffness_matrix(robot, st), f)
    # First order in the load: the second-order term (measured 1.4e-3 relative, 10x the load
    # gives 1.3e-2).
    np.testing.assert_allclose(moved, linear, rtol=0, atol=5e-3 * np.abs(linear).max())
    for component in (3, 5):
        bad = np.zeros((2, 6))
        bad[1, component] = 1.0
        with pytest.raises(InvalidInputError, match="no moment") as info:
            S.forward_statics_batch(robot, l0, wrenches=bad, initial_pose=st.pose)
        assert info.value.field == "wrenches[1]"


def test_wrench_rows_are_checked_row_by_row_and_one_wrench_takes_any_shape(cogiro_home):
    """A non-finite wrench is named by its row; one wrench may come in any shape holding its
    6 numbers (the same load)."""
    robot, st = cogiro_home
    bad = np.zeros((3, 6))
    bad[2, 4] = np.nan
    with pytest.raises(InvalidInputError, match="finite") as info:
        S.forward_statics_batch(robot, st.unstrained_lengths, wrenches=bad)
    assert info.value.field == "wrenches[2]"
    w = np.array([10.0, -5.0, 3.0, 0.5, 0.2, -0.1])
    flat = S.inverse_statics(robot, st.pose, wrench=w)
    square = S.inverse_statics(robot, st.pose, wrench=w.reshape(2, 3))
    np.testing.assert_array_equal(square.tensions, flat.tensions)


@pytest.mark.parametrize("load", [{"added_mass": 60.0}, {"wrench": [0.0, 0.0, -600.0]}])
def test_infeasible_reasons_solve_again_under_the_same_load(load):
    """The tension a pose needs beyond ``tension_max`` (the reason appended to the error) is
    the exit-point tension of the same pose under the same load without the upper bounds
    (docs/statics.md#why-a-pose-is-infeasible): an added mass or a wrench that overloads the
    camera's cables is part of it."""
    cam = Robot.example("camera4")  # tension_max 3000 N; the pose needs 434 N unloaded
    with pytest.raises(InfeasiblePoseError) as info:
        S.inverse_statics(cam, [0.0, 0.0, 14.0], **load)
    needed = float(str(info.value).split("exit points), ")[1].split(" N")[0])
    free = S.inverse_statics(
        cam.with_cable_properties(tension_max=np.inf), [0.0, 0.0, 14.0], **load
    )
    # Printed to 6 significant digits (3090.09 N and 3141.53 N).
    assert needed == pytest.approx(free.tensions_exit.max(), rel=1e-5)
    assert needed > 3000.0


def test_straight_cables_have_no_knee_in_the_reasons():
    """The least tension of a sagging cable (the knee) is a reason only for the catenary model:
    a straight massless cable holds any tension down to 0."""
    cam = Robot.example("camera4")
    pose = [14.0, 10.0, 1.0]
    reasons = {}
    for model in ("spring", "catenary"):
        with pytest.raises(InfeasiblePoseError) as info:
            S.inverse_statics(cam, pose, model=model)
        reasons[model] = str(info.value)
    assert "sagging cables cannot go below" in reasons["catenary"]
    assert "sagging cables" not in reasons["spring"]


def test_trajectory_of_the_spring_model_commands_the_spring_lengths():
    """``model="spring"``: the commanded lengths are those of the straight-spring inverse
    statics of each pose, so their difference from the spring lengths is zero."""
    robot = Robot.example("r8")
    path = np.linspace([-0.5, -0.3, 0.9, 0.0, 0.0, 0.0], [0.5, 0.3, 1.3, 0.0, 0.0, 0.02], 12)
    tr = S.trajectory(robot, path, model="spring")
    cold = S.inverse_statics_batch(robot, path, model="spring")
    assert tr.model == "spring" and np.all(tr.status == 0)
    # One QP per pose, warm start or not: the same solve (measured bit for bit).
    np.testing.assert_array_equal(tr.unstrained_lengths, cold.unstrained_lengths)
    np.testing.assert_array_equal(tr.tensions, cold.tensions)
    np.testing.assert_array_equal(tr.length_difference, 0.0)


def test_trajectory_of_a_point_platform_refuses_any_rotation():
    """A point platform has no orientation: a path with a rotation in any component is refused
    (``field`` ``"poses"``), one without is solved."""
    cam = Robot.example("camera4")
    assert np.all(S.trajectory(cam, [[0.0, 0.0, 8.0], [1.0, 0.0, 8.0]]).status == 0)
    for component in (3, 5):
        path = np.zeros((2, 6))
        path[:, 2] = 8.0
        path[1, component] = 0.1
        with pytest.raises(InvalidInputError, match="no orientation") as info:
            S.trajectory(cam, path)
        assert info.value.field == "poses"


# -- statics: every field of a single result ------------------------------------------------


def test_single_result_fields_obey_the_cable_and_platform_balance():
    """The fields of one solution against mechanics: ``(fx, fz)`` is the force of the platform
    on each cable in its vertical plane, so its norm is the tension at B and the cables' forces
    on the platform have ``−fz`` up and ``|fx|`` across; those forces carry the weight; the
    residual is that of a converged solve; a cable capped by ``tension_max`` is flagged and
    sits on the cap at its exit point."""
    robot = Robot.example("r8")
    pose = [0.5, 0.3, 1.2, 0.0, 0.0, 0.0]
    st = S.inverse_statics(robot, pose)
    # Rounding of two norms of the same components (measured 2.2e-16).
    np.testing.assert_allclose(np.hypot(st.fx, st.fz), st.tensions, rtol=1e-14)
    np.testing.assert_allclose(st.forces[:, 2], -st.fz, rtol=1e-14)
    np.testing.assert_allclose(np.hypot(*st.forces[:, :2].T), np.abs(st.fx), rtol=1e-14)
    weight = robot.platform.mass * robot.gravity
    # The solve stops at a residual of 1e-12 of the weight (measured 1.3e-13 N here).
    np.testing.assert_allclose(
        st.forces.sum(axis=0), [0.0, 0.0, weight], rtol=0, atol=1e-12 * weight
    )
    assert isinstance(st.residual, float) and 0 <= st.residual < 1e-12 * weight
    assert isinstance(st.nit, int) and st.nit >= 1
    assert not st.at_max.any()
    cap = 0.99 * st.tensions_exit.max()
    capped = S.inverse_statics(robot.with_cable_properties(tension_max=cap), pose)
    np.testing.assert_array_equal(capped.at_max, st.tensions_exit > cap)  # the one over, c5
    # The active bound of the QP, to rounding (measured 0).
    np.testing.assert_allclose(capped.tensions_exit[capped.at_max], cap, rtol=1e-12)


def test_forward_result_is_a_solution_of_its_model_and_robot(cogiro_home):
    """A forward solution says which model solved it, belongs to its robot, keeps its solved
    state (its stiffness is that of the inverse solution it reproduces) and says it found a
    (stable) equilibrium."""
    robot, st = cogiro_home
    fw = S.forward_statics(robot, st.unstrained_lengths, initial_pose=st.pose)
    assert fw.model == "catenary" and fw.robot is robot
    assert fw.message == "equilibrium found" and fw.stable
    k_inverse = S.stiffness_matrix(robot, st)
    # The same equilibrium from the lengths back (the pose bit for bit): rounding of the
    # stiffness evaluation (measured 1.5e-13 of the largest entry, 4e5 N/m).
    np.testing.assert_allclose(
        S.stiffness_matrix(robot, fw), k_inverse, rtol=0, atol=1e-12 * np.abs(k_inverse).max()
    )
    assert S.forward_statics(robot, st.unstrained_lengths, model="spring").model == "spring"


def test_a_straight_cable_longer_than_its_chord_goes_slack():
    """Spring model: a cable whose unstrained length exceeds its chord carries no force and is
    named as slack in the message."""
    robot = Robot.example("r8")
    sp = S.inverse_statics(robot, robot.home_pose, model="spring")
    l0 = sp.unstrained_lengths.copy()
    l0[2] += 0.05
    fw = S.forward_statics(robot, l0, model="spring")
    np.testing.assert_array_equal(fw.slack, np.arange(robot.m) == 2)
    assert fw.tensions[2] == 0.0
    assert fw.message.endswith(f"; slack cables: ['{robot.cable_names[2]}']")


@pytest.mark.parametrize("bad", [0.0, -1.0, np.nan])
def test_forward_statics_refuses_a_length_not_positive_and_finite(cogiro_home, bad):
    """Unstrained lengths are finite and > 0; the bad one is named by its index."""
    robot, st = cogiro_home
    l0 = st.unstrained_lengths.copy()
    l0[3] = bad
    with pytest.raises(InvalidInputError, match="finite and > 0") as info:
        S.forward_statics(robot, l0)
    assert info.value.field == "unstrained_lengths[3]"
    with pytest.raises(InvalidInputError) as info:
        S.forward_statics(robot, st.unstrained_lengths, initial_pose=[1.0, 2.0])
    assert info.value.field == "initial_pose"


def test_exit_points_in_a_box_are_a_solid_hull_not_a_footprint():
    """Exit points spread in 3-D (FC8, a 4 m cube) bound the platform by their convex hull:
    above them, over their footprint, it is outside (docs/statics.md#why-a-pose-is-infeasible)."""
    fc8 = Robot.example("fc8")
    above, centre = S.infeasibility_reasons(
        fc8, [[0.0, 0.0, 4.5, 0.0, 0.0, 0.0], [0.0, 0.0, 2.0, 0.0, 0.0, 0.0]], ["", ""]
    )
    assert "the position (0, 0, 4.5) m is outside the convex hull of the exit points" in above
    assert centre == []


def test_inverse_statics_batch_is_one_inverse_statics_per_pose_under_the_load():
    """The batch's wrench and added mass reach every pose (one solve each), its result knows
    its model and robot, and its infeasibility reasons are solved under the same load and
    model (the camera overloaded past ``tension_max``; straight cables have no knee)."""
    robot = Robot.example("r8")
    poses = np.array([[0.0, 0.0, 1.0, 0.0, 0.0, 0.0], [0.2, -0.1, 1.1, 0.0, 0.0, 0.02]])
    wrench = np.array([5.0, -3.0, -10.0, 0.2, 0.0, 0.1])
    for model in ("catenary", "spring"):
        b = S.inverse_statics_batch(robot, poses, model=model, wrench=wrench, added_mass=2.0)
        assert b.model == model and b.robot is robot
        for k, pose in enumerate(poses):
            one = S.inverse_statics(robot, pose, model=model, wrench=wrench, added_mass=2.0)
            # The same solve: bit for bit (measured).
            np.testing.assert_array_equal(b.tensions[k], one.tensions)
    cam = Robot.example("camera4")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the summary warning of the failed poses
        heavy = S.inverse_statics_batch(cam, [[0.0, 0.0, 14.0]], added_mass=60.0)
        pushed = S.inverse_statics_batch(cam, [[0.0, 0.0, 14.0]], wrench=[0.0, 0.0, -600.0])
        spring = S.inverse_statics_batch(cam, [[14.0, 10.0, 1.0]], model="spring")
    # 3090.09 N and 3141.53 N, as the single-pose solves (exit-point tension without bounds).
    assert "it needs, at the winch ends (exit points), 3090.09 N" in heavy.messages[0]
    assert "it needs, at the winch ends (exit points), 3141.53 N" in pushed.messages[0]
    assert spring.status[0] == STATUS_INFEASIBLE and "sagging" not in spring.messages[0]


def test_infeasibility_reasons_default_to_the_catenary_model():
    """Called alone, the reasons are those of the catenary model (the knee of a sagging cable
    at ``tension_min``, as :func:`S.inverse_statics` appends them), for poses given as
    integers too; the spring model has no knee."""
    cam = Robot.example("camera4")
    with pytest.raises(InfeasiblePoseError) as info:
        S.inverse_statics(cam, [14.0, 9.0, 1.0])
    core_message, appended = str(info.value).split("; why: ")
    (default,) = S.infeasibility_reasons(cam, [[14, 9, 1, 0, 0, 0]], [core_message])
    assert default == [appended]
    assert appended.startswith("sagging cables cannot go below")
    assert S.infeasibility_reasons(cam, [[14, 9, 1, 0, 0, 0]], [core_message], model="spring") == [
        []
    ]


def test_inextensible_knee_obeys_the_catenary_tension_identity():
    """Along a catenary the tension grows with height, ``T_upper − T_lower = w Δy`` (Irvine,
    *Cable Structures*, 1981, §2.2): over the same family of catenaries through both ends, the
    least tension at B with B the upper end exceeds the one with B the lower end by ``w h``.
    Vertical limits: 0 hanging from A, ``w |rise|`` standing on it; the result broadcasts."""
    span = np.array([[5.0], [10.0]])
    rise = np.array([0.5, 1.0, 3.0])
    w = 2.0
    upper = S.inextensible_knee(span, -rise, w)  # A below B: B is the upper end
    lower = S.inextensible_knee(span, rise, w)
    assert upper.shape == lower.shape == (2, 3)
    # Two minimisations of the same family: rounding (measured 1.0e-13 N on 15 N).
    np.testing.assert_allclose(upper - lower, np.broadcast_to(w * rise, (2, 3)), rtol=0, atol=1e-12)
    assert S.inextensible_knee(0.0, 2.0, 3.0) == 0.0
    assert S.inextensible_knee(0.0, -2.0, 3.0) == pytest.approx(6.0, rel=1e-15)


def test_poses_as_pose_objects_or_positions_are_the_same_poses():
    """A batch of :class:`Pose` objects, one Pose, or ``(n, 3)`` positions (zero rotation) are
    the same poses as their ``(n, 6)`` array; a Pose of a point platform with a rotation is
    named by its index."""
    robot = Robot.example("r8")
    rows = np.array([[0.0, 0.0, 1.0, 0.0, 0.0, 0.0], [0.2, -0.1, 1.1, 0.0, 0.0, 0.0]])
    ref = S.inverse_statics_batch(robot, rows)
    assert ref.items == "pose"
    objects = [Pose(position=r[:3], rotation=r[3:]) for r in rows]
    for given in (objects, rows[:, :3]):
        np.testing.assert_array_equal(S.inverse_statics_batch(robot, given).tensions, ref.tensions)
    one = S.inverse_statics_batch(robot, objects[1])
    np.testing.assert_array_equal(one.tensions, ref.tensions[1:])
    cam = Robot.example("camera4")
    tilted = [Pose(position=[0.0, 0.0, 8.0]), Pose(position=[0.0, 0.0, 8.0], rotation=[0, 0, 0.1])]
    with pytest.raises(InvalidInputError, match="no orientation") as info:
        S.inverse_statics_batch(cam, tilted)
    assert info.value.field == "poses[1]"


def test_a_negative_added_mass_is_refused():
    """An added mass is finite and >= 0 kg."""
    robot = Robot.example("r8")
    for bad in (-1.0, np.inf):
        with pytest.raises(InvalidInputError, match="finite and >= 0") as info:
            S.inverse_statics(robot, robot.home_pose, added_mass=bad)
        assert info.value.field == "added_mass"


# -- pose: wrong shapes named, improper rotations refused ------------------------------------


def _rotation_identity():
    from scipy.spatial.transform import Rotation

    return Rotation.identity()


@pytest.mark.parametrize(
    ("call", "field"),
    [
        (lambda: rotation_matrix([1.0, 2.0]), "rotation"),
        (lambda: rotation_vector(np.eye(2)), "matrix"),
        (lambda: Pose(rotation=[0.1, 0.2, 0.3, 0.4]), "rotation"),
        (lambda: Pose.from_matrix(np.eye(3), position=[1.0, 2.0]), "position"),
        (lambda: Pose.from_rotation(_rotation_identity(), position=[1.0, 2.0]), "position"),
        (lambda: Pose().compose_increment([0.0, 0.0, 0.0], [0.1, 0.2]), "dtheta"),
        (lambda: Pose().compose_increment([0.1, 0.2], [0.0, 0.0, 0.0]), "dp"),
    ],
)
def test_pose_arrays_of_the_wrong_shape_are_named(call, field):
    """Each vector or matrix of a pose has its shape; a wrong one is an InvalidInputError naming
    the argument."""
    with pytest.raises(InvalidInputError, match="shape") as info:
        call()
    assert info.value.field == field


def test_a_reflection_is_not_a_rotation():
    """``-I`` is orthonormal with ``det = −1``: no rotation vector, the determinant reported."""
    with pytest.raises(InvalidInputError, match=r"det = -1 \(expected \+1\)") as info:
        rotation_vector(-np.eye(3))
    assert info.value.field == "matrix"


def test_forward_statics_takes_a_cable_shorter_than_a_metre():
    """Lengths need only be > 0: FC8 near its lower corner has a 0.905 m cable, and the forward
    solve of its inverse lengths returns to the pose."""
    fc8 = Robot.example("fc8")
    pose = [1.3, 1.3, 0.9, 0.0, 0.0, 0.0]
    st = S.inverse_statics(fc8, pose)
    assert st.unstrained_lengths.min() < 1.0
    fw = S.forward_statics(fc8, st.unstrained_lengths, initial_pose=pose)
    # Newton from the solution itself: measured 0 (8.8e-14 m at another pose).
    np.testing.assert_allclose(fw.pose.as_array(), st.pose.as_array(), rtol=0, atol=1e-12)


def test_trajectory_carries_its_wrench_and_added_mass():
    """The load carried along a path reaches every pose: the commanded lengths and tensions are
    those of :func:`S.inverse_statics_batch` under the same wrench and added mass, and the
    spring lengths those of the spring model under it."""
    robot = Robot.example("r8")
    path = np.linspace([-0.3, -0.2, 0.9, 0.0, 0.0, 0.0], [0.3, 0.2, 1.2, 0.0, 0.0, 0.01], 8)
    load = {"wrench": [5.0, -3.0, -10.0, 0.2, 0.0, 0.1], "added_mass": 2.0}
    tr = S.trajectory(robot, path, **load)
    cold = S.inverse_statics_batch(robot, path, **load)
    spring = S.inverse_statics_batch(robot, path, model="spring", **load)
    # Warm against cold starts of the same sequential QPs: the solve's tolerance (measured
    # 2.4e-15 and 3.3e-15 relative).
    np.testing.assert_allclose(tr.unstrained_lengths, cold.unstrained_lengths, rtol=3e-14)
    np.testing.assert_allclose(tr.tensions, cold.tensions, rtol=3e-14)
    np.testing.assert_array_equal(tr.unstrained_lengths_spring, spring.unstrained_lengths)
    unloaded = S.trajectory(robot, path)
    assert np.all(tr.tensions.sum(axis=1) > unloaded.tensions.sum(axis=1))  # 2 kg and 10 N down
