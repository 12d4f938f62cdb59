"""Reliability: no panic or abort on absurd sizes, statuses that tell the truth, Ctrl-C, threads.

Each test here reproduces a defect found by a hostile-user review and fails on the code before
its fix: a Rust panic or an allocation abort reaching Python, a sweep that called a failed pose
a success, warnings lost under threads, a batch that ignored Ctrl-C until it finished.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
import warnings

import cdpr_fast as cf
import numpy as np
import pytest
from cdpr_fast import catenary, dynamics, workspace
from cdpr_fast import statics as S
from cdpr_fast.errors import (
    STATUS_OK,
    ConvergenceWarning,
    InvalidInputError,
    InvalidInputWarning,
)


def ring_robot(m: int = 100) -> cf.Robot:
    """A rigid platform on ``m`` cables from a ring of exit points: a long batch per pose."""
    angles = np.linspace(0.0, 2 * np.pi, m, endpoint=False)
    cables = "\n".join(
        f'[[cables]]\nname = "c{i}"\n'
        f"exit_point = [{3 * np.cos(a):.6f}, {3 * np.sin(a):.6f}, 3.0]\n"
        f"attachment = [{0.2 * np.cos(a):.6f}, {0.2 * np.sin(a):.6f}, 0.1]\n"
        for i, a in enumerate(angles)
    )
    text = f"""name = "ring{m}"
home_pose = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
[platform]
kind = "rigid"
mass = 20.0
center_of_mass = [0.0, 0.0, 0.0]
inertia = [[0.5, 0, 0], [0, 0.5, 0], [0, 0, 0.8]]
[cable_defaults]
linear_density = 0.1
axial_stiffness = 1e5
tension_min = 1.0
tension_max = 5000.0
"""
    return cf.Robot.from_toml_string(text + cables)


# -- sizes from user input: typed errors, never a panic or an abort ---------------------------


def test_huge_band_is_an_input_error_not_an_overflow_panic(r8, home_statics):
    st = home_statics["r8"]
    # Before: "attempt to add with overflow" (PanicException) in the mode count.
    with pytest.raises(InvalidInputError, match="max_modes") as ei:
        dynamics.natural_frequencies(r8, st, fmax=1e9)
    assert ei.value.field == "fmax"
    with pytest.raises(InvalidInputError, match="n_modes"):
        dynamics.natural_frequencies(r8, st, n_modes=10**7)


@pytest.mark.parametrize("n", [2**40, 2**62])
def test_huge_profile_is_an_input_error_not_an_abort(n):
    # Before: SIGABRT (2**40) and "capacity overflow" (2**62).
    with pytest.raises(InvalidInputError, match="max_points") as ei:
        catenary.profile(5.0, -5.0, 9.0, 4.9, 1e5, n=n)
    assert ei.value.field == "n"


def test_huge_frequency_and_element_counts_are_input_errors(r8, home_statics):
    st = home_statics["r8"]
    with pytest.raises(InvalidInputError, match="max_frequencies"):
        dynamics.frequency_response(r8, st, np.zeros(5_000_001))
    with pytest.raises(InvalidInputError, match="elements"):
        dynamics.natural_frequencies(r8, st, method="fe", elements=10**7)


def test_huge_broadcast_is_refused_before_allocating():
    # Before: numpy's _ArrayMemoryError (80 GB) from broadcasting (1e5, 1) against (1, 1e5).
    with pytest.raises(InvalidInputError, match="MAX_BATCH_ITEMS"):
        catenary.solve(np.ones((100_000, 1)), -np.ones((1, 100_000)), 9.0, 4.9, 1e5)


def test_core_refuses_outputs_it_cannot_allocate(r8, home_statics):
    """The private extension itself checks sizes: a direct call cannot abort the process."""
    pts = np.ones(1)
    with pytest.raises(InvalidInputError, match="more than"):
        cf._core.catenary_profile_batch(pts, -pts, 9 * pts, 4.9 * pts, 1e5 * pts, 2**62)
    core = dynamics.dsm_core(r8, home_statics["r8"])
    with pytest.raises(InvalidInputError, match="elements"):
        cf._core.DsmCore(home_statics["r8"].core, elements=2**62)
    assert core.counts(np.array([1.0]))[0].dtype == np.int64


def test_overflowing_outputs_are_not_a_success():
    # Before: strained_length = inf with status 0.
    with pytest.raises(InvalidInputError, match="overflows"):
        catenary.state(1e300, -5.0, 9.0, 4.9, 1e5)
    with pytest.warns(InvalidInputWarning):
        s = catenary.state([1e300, 100.0], -5.0, 9.0, 4.9, 1e5)
    assert list(s.status) == [1, 0]
    assert np.isnan(s.strained_length[0]) and np.isfinite(s.strained_length[1])


@pytest.mark.parametrize(
    ("call", "field"),
    [
        (lambda r: catenary.solve(8.0, -3.0, 9.0, 4.9, 1e5, max_iter=-1), "max_iter"),
        (lambda r: catenary.solve(8.0, -3.0, 9.0, 4.9, 1e5, max_iter=2.5), "max_iter"),
        (lambda r: catenary.solve(8.0, -3.0, 9.0, 4.9, 1e5, threads=-1), "threads"),
        (lambda r: catenary.solve([8.0], -3.0, 9.0, 4.9, 1e5, threads=5000), "threads"),
        (lambda r: catenary.solve(True, -3.0, 9.0, 4.9, 1e5), "x"),
        (lambda r: catenary.solve(8.0, -3.0, 9.0, 4.9, 1e5, rtol_force=float("nan")), "rtol_force"),
        (lambda r: S.inverse_statics(r, r.home_pose, added_mass=[1, 2]), "added_mass"),
        (lambda r: S.inverse_statics_batch(r, [r.home_pose], threads=0), "threads"),
        (lambda r: workspace.sweep(r, [r.home_pose], threads=10**6), "threads"),
        (lambda r: workspace.sweep(r, [r.home_pose], chunk=True), "chunk"),
        (lambda r: workspace.sweep(r, [r.home_pose], client="x"), "client"),
        (lambda r: workspace.sweep(r, [r.home_pose], progress="bar"), "progress"),
    ],
)
def test_bad_arguments_are_named_input_errors(r8, call, field):
    with pytest.raises(InvalidInputError) as ei:
        call(r8)
    assert ei.value.field == field


def test_misaligned_arrays_are_accepted_by_the_statics(r8):
    """Arrays from zero-copy deserialisation may be misaligned: same results, no TypeError."""
    raw = np.zeros(6 * 8 + 1, dtype=np.uint8)
    poses = np.frombuffer(raw.data, dtype=np.float64, count=6, offset=1)
    assert not poses.flags.aligned
    poses = poses.copy()  # the values, then a misaligned view holding them
    buf = np.zeros(6 * 8 + 1, dtype=np.uint8)
    mis = np.frombuffer(buf.data, dtype=np.float64, count=6, offset=1)
    mis.flags.writeable = False
    buf[1:].view(np.float64)[:] = np.asarray(r8.home_pose.as_array())
    assert not mis.flags.aligned
    a = S.inverse_statics(r8, mis)
    b = S.inverse_statics(r8, r8.home_pose)
    np.testing.assert_array_equal(a.tensions, b.tensions)
    batch = S.inverse_statics_batch(r8, mis[None, :])
    np.testing.assert_array_equal(batch.tensions[0], b.tensions)
    fwd = S.forward_statics(r8, b.unstrained_lengths, initial_pose=mis)
    assert fwd.success


# -- statuses that tell the truth ------------------------------------------------------------


def test_unstable_sweep_pose_is_not_reported_as_a_success(fc8):
    """Before: status 0, no message and NaN frequencies at a pose whose equilibrium is unstable."""
    pose = np.array([[-1.143, -0.857, 1.743, 0, 0, 0]])
    with pytest.raises(cf.ConvergenceError, match="unstable"):
        dynamics.natural_frequencies(fc8, S.inverse_statics(fc8, pose[0]))
    with pytest.warns(ConvergenceWarning, match="1 of 1"):
        res = workspace.sweep(fc8, pose)
    assert res.status[0] != STATUS_OK
    assert "unstable" in res.messages[0]
    assert res.data["frequency_status"][0] != STATUS_OK
    # What could be computed is kept: the statics of the pose.
    assert np.isfinite(res.data["tensions"][0]).all()
    assert np.isnan(res.data["first_frequency_dsm"][0])


PER_POSE_OPTIONAL = {
    # Quantities a point platform does not have (no rotation).
    "point": {
        "min_rotational_stiffness",
        "min_rotational_stiffness_spring",
        "rotation_error_catenary",
        "rotation_error_spring",
    },
    "rigid": set(),
}


@pytest.mark.parametrize("name", ["r8", "cogiro", "fc8", "camera4"])
def test_a_successful_sweep_pose_has_every_requested_quantity(robots, name):
    """No silent success: status 0 implies every requested output is finite."""
    robot = robots[name]
    home = robot.home_pose.position
    span = np.ptp(robot.exit_points[:, :2], axis=0)
    grid = workspace.grid(
        robot,
        x=(home[0] - 0.4 * span[0], home[0] + 0.4 * span[0], 6),
        y=(home[1] - 0.4 * span[1], home[1] + 0.4 * span[1], 6),
        z=(home[2] * 0.7, home[2] * 1.3, 3),
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        res = workspace.sweep(robot, grid)
    ok = res.status == STATUS_OK
    assert ok.any()
    skip = PER_POSE_OPTIONAL[robot.platform.kind]
    for key, values in res.data.items():
        if key in skip:
            continue
        v = values[ok]
        if key == "first_platform_frequency_dsm":
            # +inf is an answer: no mode can have a platform share above the threshold
            # (docs/workspace.md#the-platform-mode-search); never NaN at an ok pose.
            none = np.isposinf(v)
            assert (res.data["cable_modes_near_first_platform_mode"][ok][none] == 0).all()
            v = v[~none]
        bad = ~np.isfinite(v)
        assert not bad.any(), f"{name}: {key} not finite at {int(bad.sum())} 'ok' poses"
    failed = ~ok
    assert all(res.messages[k] for k in np.flatnonzero(failed)), "a failed pose without a message"


def test_massless_cables_have_exactly_dof_modes(r8):
    """Before: 'could not bracket 12 modes' although only 6 exist."""
    light = r8.with_cable_properties(linear_density=0.0)
    st = S.inverse_statics(light, light.home_pose)
    modes = dynamics.natural_frequencies(light, st, n_modes=12)
    assert modes.frequencies.size == light.dof
    spring_geo = dynamics.natural_frequencies(light, st, method="spring-geometric")
    # The massless DSM's axial stiffness is EA/l (strained chord), the spring-geometric model's
    # EA/L0: they differ by the strain tau/EA, so the frequencies by at most about that.
    strain = float(np.max(st.tensions / light.axial_stiffness))
    np.testing.assert_allclose(modes.frequencies, spring_geo.frequencies, rtol=2 * strain)


# -- warnings under threads ------------------------------------------------------------------


def test_warnings_from_threads_all_arrive(r8):
    """Before: pose_error used warnings.catch_warnings; from 8 threads 2-4 of 32 arrived."""
    st = S.inverse_statics(r8, r8.home_pose)
    # A load whose forward problem fails to converge (a huge moment) next to one that is fine:
    # a mixed list of a mass and a wrench.
    loads = [0.0, [0.0, 0.0, 0.0, 1e5, 0.0, 0.0]]
    barrier = threading.Barrier(8)

    def work() -> None:
        barrier.wait()
        for _ in range(4):
            res = S.pose_error(r8, st.pose, loads)
            assert res.status[1] != STATUS_OK

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        threads = [threading.Thread(target=work) for _ in range(8)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    ours = [w for w in caught if "pose_error" in str(w.message)]
    assert len(ours) == 32


# -- Ctrl-C ----------------------------------------------------------------------------------


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to self needs POSIX signals")
@pytest.mark.usefixtures("default_sigint")
def test_ctrl_c_stops_a_long_sweep_early():
    """A chunk of a 100-cable sweep takes seconds: Ctrl-C must not wait for it to finish."""
    robot = ring_robot()
    grid = workspace.grid(robot, x=(-0.5, 0.5, 10), y=(-0.5, 0.5, 10), z=(0.8, 1.6, 4))
    sent: list[float] = []

    def interrupt() -> None:
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(0.5, interrupt)
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        workspace.sweep(robot, grid)  # one chunk of 400 poses
    stopped = time.perf_counter()
    timer.join()
    assert sent, "the interrupt was not sent"
    # The whole sweep takes about 45 s (every pose infeasible, about 0.1 s each: the radial
    # cables' nearly dependent wrench rows send each QP to the QR solver); stopping within 1 s
    # of the signal shows it stopped inside the chunk (the measured latency is far below).
    assert stopped - sent[0] < 1.0, f"stopped {stopped - sent[0]:.2f} s after Ctrl-C"
    assert stopped - start < 2.0


# -- Dask ------------------------------------------------------------------------------------


def test_dask_back_to_back_sweeps_on_one_client(r8):
    """Before: 'FutureCancelledError ... lost dependencies' when sweeps reused the robot's key."""
    import distributed

    grid = workspace.grid(r8, x=(-0.5, 0.5, 4), y=(-0.5, 0.5, 3), z=1.0)
    local = workspace.sweep(r8, grid, quantities=("statics", "stiffness"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with (
            distributed.LocalCluster(
                n_workers=2,
                threads_per_worker=1,
                processes=False,
                dashboard_address=None,
            ) as cluster,
            distributed.Client(cluster) as client,
        ):
            for _ in range(20):
                remote = workspace.sweep(
                    r8, grid, quantities=("statics", "stiffness"), client=client, chunk=3
                )
                np.testing.assert_array_equal(remote.status, local.status)
                np.testing.assert_array_equal(remote.data["tensions"], local.data["tensions"])
            # Nothing of the sweeps is left on the cluster.
            assert not client.who_has()


def test_collected_warnings_stay_in_their_thread():
    """collect_warnings gathers only its own thread's warnings; others are emitted as usual."""
    from cdpr_fast.errors import collect_warnings, warn

    seen = threading.Event()
    done = threading.Event()

    def other() -> None:
        seen.wait()
        warn("from the other thread", ConvergenceWarning)
        done.set()

    t = threading.Thread(target=other)
    with warnings.catch_warnings(record=True) as outside:
        warnings.simplefilter("always")
        t.start()
        with collect_warnings() as mine:
            warn("from this thread", ConvergenceWarning)
            seen.set()
            done.wait(5)
        t.join()
    assert [str(w) for w in mine] == ["from this thread"]
    assert [str(w.message) for w in outside] == ["from the other thread"]
