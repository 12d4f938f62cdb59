"""Design studies (cdpr_fast.design): a design sweep equals the per-design sweeps run directly,
Dask equals local, and a Pareto set is non-dominated and holds the extremes of a sweep."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from cdpr_fast import Robot
from cdpr_fast import design as De
from cdpr_fast import workspace as W
from cdpr_fast.errors import InvalidInputError

DIAMETERS = [0.004, 0.006, 0.008]


@pytest.fixture(scope="module")
def cogiro() -> Robot:
    return Robot.example("cogiro")


@pytest.fixture(scope="module")
def poses(cogiro):
    return np.asarray(W.grid(cogiro, x=(-2, 2, 3), y=(-2, 2, 3), z=(1.5, 2.5, 2))).reshape(-1, 6)


@pytest.fixture(scope="module")
def local(cogiro, poses):
    designs = De.full_factorial({"diameter": DIAMETERS, "material": ["steel", "dyneema"]})
    return designs, De.sweep_designs(cogiro, designs, poses)


def test_design_sweep_equals_direct_sweeps(cogiro, poses, local):
    designs, ds = local
    assert ds.sizes == {"design": 6, "pose": poses.shape[0]}
    for i, d in enumerate(designs):
        robot = De.design_robot(cogiro, **d)
        direct = W.sweep(robot, poses, quantities=("statics", "pose_error", "platform_frequency"))
        np.testing.assert_array_equal(
            ds.first_platform_frequency_dsm[i], direct.data["first_platform_frequency_dsm"]
        )
        np.testing.assert_array_equal(ds.pose_error_catenary[i], direct.data["pose_error_catenary"])
        ok = direct.status == 0
        f = direct.data["first_platform_frequency_dsm"][ok]
        assert float(ds.worst_platform_frequency[i]) == np.min(f)
        assert float(ds.median_platform_frequency[i]) == np.median(f)
        assert float(ds.worst_pose_error[i]) == np.max(direct.data["pose_error_catenary"][ok])
        lengths = direct.data["unstrained_lengths"][ok]
        mass = np.sum(robot.linear_density * lengths.max(axis=0))
        assert float(ds.cable_mass[i]) == pytest.approx(mass, rel=1e-15)
        assert ds.status.values[i] == "ok"


def test_design_robot_applies_the_parameters(cogiro):
    r = De.design_robot(cogiro, diameter=0.01, material="dyneema", exit_scale=0.5, tension_max=3e3)
    area = np.pi * 0.01**2 / 4
    np.testing.assert_allclose(r.axial_stiffness, De.MATERIALS["dyneema"][0] * area)
    np.testing.assert_allclose(r.linear_density, De.MATERIALS["dyneema"][1] * area)
    centre = cogiro.exit_points.mean(axis=0)
    np.testing.assert_allclose(r.exit_points - centre, 0.5 * (cogiro.exit_points - centre))
    assert np.all(r.tension_max == 3e3)
    with pytest.raises(InvalidInputError, match="unknown design parameter"):
        De.design_robot(cogiro, colour="red")
    with pytest.raises(InvalidInputError, match="material"):
        De.design_robot(cogiro, material="wood")


def test_pareto_set_is_non_dominated_and_holds_the_extremes(local):
    """Over the 6 designs: frequency up and mass down conflict (thicker = stiffer, heavier)."""
    _, ds = local
    keys = ["worst_platform_frequency", "cable_mass"]
    values = np.stack([ds[k].values for k in keys], axis=1)
    mask = De.pareto_mask(values, ["max", "min"])
    assert mask[np.argmax(values[:, 0])] and mask[np.argmin(values[:, 1])]
    front = values[mask]
    for a in front:  # no member of the set dominates another
        better = (front[:, 0] >= a[0]) & (front[:, 1] <= a[1])
        strictly = (front[:, 0] > a[0]) | (front[:, 1] < a[1])
        assert not np.any(better & strictly)
    for i in np.flatnonzero(~mask):  # every other design is dominated by one of the set
        v = values[i]
        assert np.any((front[:, 0] >= v[0]) & (front[:, 1] <= v[1]))
    assert De.pareto_mask([[1.0, 1.0], [2.0, 2.0], [np.nan, 0.0]], ["min", "min"]).tolist() == [
        True,
        False,
        False,
    ]


def test_nsga2_search_returns_a_non_dominated_set(cogiro, poses):
    import pymoo  # noqa: F401  (a test dependency: its absence fails, never skips)

    designs, mask = De.optimize(
        cogiro, {"diameter": (0.003, 0.01)}, poses[:4], population=6, generations=2, seed=1
    )
    assert len(designs) == 12 and mask.any()
    values = np.array(
        [[d.objectives["worst_platform_frequency"], d.objectives["cable_mass"]] for d in designs]
    )
    np.testing.assert_array_equal(mask, De.pareto_mask(values, ["max", "min"]))
    assert mask[np.argmin(values[:, 1])] and mask[np.argmax(values[:, 0])]


def test_dask_equals_local(cogiro, poses, local):
    import distributed

    designs, ds = local
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with (
            distributed.LocalCluster(
                n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
            ) as cluster,
            distributed.Client(cluster) as client,
        ):
            remote = De.sweep_designs(cogiro, designs, poses, client=client)
    for key in ds.data_vars:
        np.testing.assert_array_equal(remote[key].values, ds[key].values, err_msg=key)


def test_failed_design_has_a_status(cogiro, poses):
    res = De.evaluate(cogiro, {"tension_max": 0.5}, poses[:2])
    assert res.status.startswith("InvalidConfigError") and np.isnan(res.objectives["cable_mass"])
