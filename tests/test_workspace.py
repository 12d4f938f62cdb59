"""Workspace sweeps: batch semantics, parallel determinism, Dask, file round trips."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from cdpr_fast import dynamics as D
from cdpr_fast import statics as S
from cdpr_fast import workspace as W
from cdpr_fast.errors import STATUS_INFEASIBLE, InvalidInputError
from cdpr_fast.robot import Robot


@pytest.fixture(scope="module")
def r8_sweep(r8: Robot) -> tuple[W.PoseGrid, W.SweepResult]:
    g = W.grid(r8, x=(-1.6, 1.6, 9), y=(-1.0, 1.0, 5), z=(0.6, 1.8, 3))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return g, W.sweep(r8, g, progress=False)


def test_sweep_matches_the_single_pose_api(r8_sweep, r8):
    _, res = r8_sweep
    assert res.grid_shape == (9, 5, 3) and res.poses.shape == (135, 6)
    k = int(np.flatnonzero(res.success)[0])
    st = S.inverse_statics(r8, res.poses[k])
    np.testing.assert_allclose(res.data["tensions"][k], st.tensions, rtol=1e-12)
    sp = S.inverse_statics(r8, res.poses[k], model="spring")
    np.testing.assert_allclose(
        res.data["length_difference"][k],
        st.unstrained_lengths - sp.unstrained_lengths,
        rtol=1e-9,
        atol=1e-15,
    )
    f = D.natural_frequencies(r8, st, n_modes=1).frequencies[0]
    assert res.data["first_frequency_dsm"][k] == pytest.approx(f, rel=1e-8)
    kc = S.stiffness_matrix(r8, st)
    assert res.data["min_translational_stiffness"][k] == pytest.approx(
        np.linalg.eigvalsh(kc[:3, :3]).min(), rel=1e-10
    )
    pe = S.pose_error(r8, res.poses[k], [0.1 * r8.platform.mass])
    # The same forward solve from the same start: measured 2e-16 (rounding of the norm).
    assert res.data["pose_error_catenary"][k] == pytest.approx(
        np.linalg.norm(pe.position_error[0]), rel=1e-14
    )


def test_infeasible_poses_are_marked_and_the_rest_kept(r8_sweep, r8):
    _, res = r8_sweep
    assert res.success.any() and not res.success.all()
    bad = ~res.success
    assert (res.status[bad] == STATUS_INFEASIBLE).all()
    assert np.isnan(res.data["first_frequency_dsm"][bad]).all()
    assert np.isfinite(res.data["first_frequency_dsm"][~bad]).all()
    assert all(res.messages[i] for i in np.flatnonzero(bad))
    assert res.on_grid("tensions").shape == (9, 5, 3, r8.m)


def test_parallel_equals_sequential_bit_for_bit(r8_sweep, r8):
    g, res = r8_sweep
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        seq = W.sweep(r8, g, progress=False, parallel=False)
        three = W.sweep(r8, g, progress=False, threads=3, chunk=17)
    for other in (seq, three):
        np.testing.assert_array_equal(other.status, res.status)
        for key, v in res.data.items():
            np.testing.assert_array_equal(other.data[key], v, err_msg=key)


def test_npz_and_netcdf_round_trip(r8_sweep, tmp_path):
    _, res = r8_sweep
    back = W.SweepResult.load_file(res.save(tmp_path / "r8.npz"))
    np.testing.assert_array_equal(back.status, res.status)
    assert back.grid_shape == res.grid_shape and back.cable_names == res.cable_names
    for key, v in res.data.items():
        np.testing.assert_array_equal(back.data[key], v)
    import xarray  # noqa: F401  (a test dependency: missing, the run fails)

    ds = res.to_xarray()
    assert ds["tensions"].dims == ("x", "y", "z", "cable")
    back = W.SweepResult.load_file(res.save(tmp_path / "r8.nc"))
    np.testing.assert_array_equal(back.status, res.status)
    for key, v in res.data.items():
        np.testing.assert_array_equal(back.data[key], v)
    # Both formats keep the per-pose messages and integer statuses.
    for path in (tmp_path / "r8.npz", tmp_path / "r8.nc"):
        back = W.SweepResult.load_file(path)
        assert back.messages == res.messages, path.suffix
        assert back.status.dtype == np.int32 and back.poses.shape == res.poses.shape
        assert back.on_grid("tensions").shape == res.on_grid("tensions").shape


def test_dask_local_cluster_equals_local_run(r8_sweep, r8):
    import distributed  # a test dependency (pyproject.toml [test]): missing, the run fails

    g, res = r8_sweep
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with (
            distributed.LocalCluster(
                n_workers=2,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address=None,
            ) as cluster,
            distributed.Client(cluster) as client,
        ):
            remote = W.sweep(r8, g, client=client, chunk=40, progress=False)
    np.testing.assert_array_equal(remote.status, res.status)
    for key, v in res.data.items():
        np.testing.assert_array_equal(remote.data[key], v, err_msg=key)


def test_bad_input(r8):
    with pytest.raises(InvalidInputError, match="quantities"):
        W.sweep(r8, [[0, 0, 1, 0, 0, 0]], quantities=["magic"])
    with pytest.raises(InvalidInputError, match="x"):
        W.grid(r8, x=(0, 1, 0), y=0.0, z=1.0)
    with pytest.raises(InvalidInputError, match=r"^x: .*max_poses"):
        W.grid(r8, x=(0, 1, 10**9), y=0.0, z=1.0)  # refused before allocating
    with pytest.raises(InvalidInputError, match=r"^y: .*finite"):
        W.grid(r8, x=0.0, y=(0.0, np.nan, 3), z=1.0)
    with pytest.raises(InvalidInputError, match="load"):
        W.sweep(r8, [[0, 0, 1, 0, 0, 0]], load=-1.0)
    with pytest.raises(InvalidInputError, match="poses"):
        W.sweep(r8, [[0, 0, 1]][0])
    with pytest.warns(Warning):
        res = W.sweep(r8, [[0, 0, 1, 0, 0, 0], [0, 0, np.nan, 0, 0, 0]], progress=False)
    assert res.status.tolist()[0] == 0 and res.status[1] != 0


@pytest.mark.parametrize(
    ("name", "box"),
    [
        ("r8", {"x": (-1.2, 1.2, 3), "y": (-0.8, 0.8, 2), "z": (0.6, 1.8, 2)}),
        ("cogiro", {"x": (-4.0, 4.0, 3), "y": (-3.0, 3.0, 2), "z": (1.0, 4.0, 2)}),
    ],
)
def test_first_platform_frequency_is_the_first_platform_mode(robots, name, box):
    """Every pose's sweep value is the first mode of ``platform_modes=1`` (docs/workspace.md)."""
    robot = robots[name]
    g = W.grid(robot, **box)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = W.sweep(robot, g, quantities=("statics", "platform_frequency"))
    fp = res.data["first_platform_frequency_dsm"]
    near = res.data["cable_modes_near_first_platform_mode"]
    assert res.success.any()
    assert "first_frequency_dsm" not in res.data  # not asked for
    checked = 0
    for k in np.flatnonzero(res.success):
        st = S.inverse_statics(robot, res.poses[k])
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            md = D.natural_frequencies(robot, st, platform_modes=1)
        if md.frequencies.size == 0:  # the completeness bound: no platform mode at all
            assert fp[k] == np.inf and near[k] == 0
            continue
        # Both converge to rtol 1e-9 (sweep) and 1e-10 (natural_frequencies): 2e-9 covers both.
        assert fp[k] == pytest.approx(md.frequencies[0], rel=2e-9)
        assert near[k] == md.nearby_cable_modes[0].size
        checked += 1
    assert checked >= 4
    assert (res.data["platform_frequency_status"][res.success] == 0).all()
    for key in [k for k in res.data if k.endswith("_status")]:
        assert res.data[key].dtype == np.int32, key  # status codes, integers in memory too
    assert np.isnan(fp[~res.success]).all() and np.isnan(near[~res.success]).all()


def test_platform_frequency_does_not_depend_on_threads(r8):
    g = W.grid(r8, x=(-1.2, 1.2, 4), y=0.3, z=(0.6, 1.8, 3))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        a = W.sweep(r8, g, quantities=("platform_frequency",), threads=1)
        b = W.sweep(r8, g, quantities=("platform_frequency",), parallel=True, chunk=5)
    for key in ("first_platform_frequency_dsm", "cable_modes_near_first_platform_mode"):
        np.testing.assert_array_equal(a.data[key], b.data[key])


def test_a_robot_without_platform_modes_gives_inf(fc8):
    """FC8: no mode has half its energy in the platform (docs/dynamics.md#the-flagship-result)."""
    g = W.grid(fc8, x=(-0.05, 0.05, 2), y=0.0, z=2.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = W.sweep(fc8, g, quantities=("platform_frequency",))
    assert res.success.all()
    assert (res.data["first_platform_frequency_dsm"] == np.inf).all()
    assert (res.data["cable_modes_near_first_platform_mode"] == 0).all()
