"""Design studies (cdpr_fast.design): a design sweep equals the per-design sweeps run directly,
Dask equals local, and a Pareto set is non-dominated and holds the extremes of a sweep; study
files are read as written, round-trip, and every bad entry is an error naming it; a study equals
the sweep run directly; constraints take designs out of the Pareto set."""

from __future__ import annotations

import copy
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
import tomli_w
from cdpr_fast import Robot
from cdpr_fast import design as De
from cdpr_fast import feasible as F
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
    assert ds.sizes == {"design": 6, "pose": poses.shape[0], "component": 6}
    np.testing.assert_array_equal(ds.poses.values, poses)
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


def test_frame_height_and_attachment_layout(cogiro):
    """``exit_height`` lifts every exit point after the scale; ``attachment_scale`` scales the
    attachment points about their centroid in the platform frame, exit points untouched."""
    r = De.design_robot(cogiro, exit_scale=0.8, exit_height=-0.25, attachment_scale=1.5)
    centre = cogiro.exit_points.mean(axis=0)
    expected = centre + 0.8 * (cogiro.exit_points - centre) + np.array([0.0, 0.0, -0.25])
    np.testing.assert_allclose(r.exit_points, expected, rtol=0, atol=1e-15)
    b0 = np.array([c.attachment for c in cogiro.cables])
    b1 = np.array([c.attachment for c in r.cables])
    mid = b0.mean(axis=0)
    np.testing.assert_allclose(b1, mid + 1.5 * (b0 - mid), rtol=0, atol=1e-15)
    # A larger attachment layout changes the statics (a check that it reaches the model).
    home = np.r_[cogiro.home_pose.position, 0.0, 0.0, 0.0]
    from cdpr_fast import statics as S

    t0 = S.inverse_statics(De.design_robot(cogiro, attachment_scale=1.0), home).tensions
    t1 = S.inverse_statics(De.design_robot(cogiro, attachment_scale=1.5), home).tensions
    assert np.max(np.abs(t1 - t0)) > 1e-3 * np.max(t0)
    for key, bad in (
        ("attachment_scale", 0.0),
        ("attachment_scale", np.nan),
        ("exit_height", np.inf),
    ):
        with pytest.raises(InvalidInputError, match=key):
            De.design_robot(cogiro, **{key: bad})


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
            # A second study on the same client: the same robot scattered again must not
            # release the first one's data under it (it did with content-hashed keys).
            again = De.sweep_designs(cogiro, designs[:2], poses, client=client)
    for key in ds.data_vars:
        np.testing.assert_array_equal(remote[key].values, ds[key].values, err_msg=key)
    for key in ("worst_platform_frequency", "status"):
        np.testing.assert_array_equal(again[key].values, ds[key].values[:2], err_msg=key)


def test_failed_design_has_a_status(cogiro, poses):
    res = De.evaluate(cogiro, {"tension_max": 0.5}, poses[:2])
    assert res.status.startswith("InvalidConfigError") and np.isnan(res.objectives["cable_mass"])


# -- study files ------------------------------------------------------------------------------

STUDY = Path(__file__).resolve().parents[1] / "examples" / "studies" / "cogiro_design.toml"

MINIMAL = {
    "robot": "cogiro",
    "poses": {"x": [-1.0, 1.0, 2], "y": 0.0, "z": 2.0},
    "parameters": {"diameter": [0.004, 0.006]},
}


def _spec_text(**changes):
    """MINIMAL with ``changes`` (``"poses.x": None`` removes a key) as TOML text."""
    data = copy.deepcopy(MINIMAL)
    for dotted, value in changes.items():
        *tables, key = dotted.split(".")
        d = data
        for t in tables:
            d = d.setdefault(t, {})
        if value is None:
            d.pop(key, None)
        else:
            d[key] = value
    return tomli_w.dumps(data)


@pytest.fixture(scope="module")
def study():
    spec = De.load_spec(STUDY)
    return spec, De.run_spec(spec)


def test_study_file_is_read_as_written(study):
    spec, _ = study
    assert spec.name == "CoGiRo: cable diameter and material"
    assert spec.robot == "cogiro" and spec.base == Robot.example("cogiro")
    assert spec.objectives == ("worst_platform_frequency", "cable_mass")
    assert [str(c) for c in spec.constraints] == [
        "feasible_fraction >= 0.9",
        "peak_tension_ratio <= 1.0",
        "worst_pose_error <= 0.004",
    ]
    assert spec.constraints[2] == De.Constraint(
        objective="worst_pose_error", operator="<=", bound=0.004
    )
    assert spec.levels == {"diameter": (0.003, 0.004, 0.006), "material": ("steel", "dyneema")}
    assert spec.bounds == {} and spec.load == 20.0 and spec.chosen is None
    assert spec.poses == De.PoseSet(
        x=(-6.0, 6.0, 4), y=(-4.0, 4.0, 3), z=(1.5, 2.5, 2), keep="feasible"
    )
    assert spec.out == STUDY.parent / "cogiro_design.nc"  # relative to the study file


def test_study_file_round_trips(study, tmp_path):
    spec, _ = study
    text = spec.to_toml_string()
    again = De.parse_spec(text, base_dir=tmp_path)  # paths were written absolute
    assert again == spec
    ranged = De.parse_spec(
        _spec_text(
            **{
                "parameters.exit_scale": {"min": 0.9, "max": 1.1},
                "parameters.material": "dyneema",
                "search": {"population": 4, "generations": 1, "seed": 3},
                "load": [0.0, 0.0, -50.0, 0.0, 0.0, 0.0],
                "chosen": 1,
                "out": "x.json",
            }
        ),
        base_dir=tmp_path,
    )
    assert ranged.bounds == {"exit_scale": (0.9, 1.1)} and ranged.levels["material"] == ("dyneema",)
    assert ranged.search == De.SearchOptions(population=4, generations=1, seed=3)
    assert ranged.load == (0.0, 0.0, -50.0, 0.0, 0.0, 0.0) and ranged.out == tmp_path / "x.json"
    assert De.parse_spec(ranged.to_toml_string()) == ranged


def test_study_csv_poses_and_a_robot_file_beside_it(tmp_path):
    (tmp_path / "robot.toml").write_text(Robot.example("r8").to_toml_string(), encoding="utf-8")
    (tmp_path / "p.csv").write_text("x,y,z\n0,0,1\n0.1,0,1\n", encoding="utf-8")
    text = _spec_text(robot="robot.toml", poses={"csv": "p.csv"})
    spec = De.parse_spec(text, base_dir=tmp_path)
    assert spec.robot == str(tmp_path / "robot.toml") and spec.base.name == "R8"
    np.testing.assert_array_equal(spec.poses.poses(spec.base)[:, :3], [[0, 0, 1], [0.1, 0, 1]])


BAD_SPECS = [
    ({"colour": "red"}, "colour"),
    ({"robot": None}, "robot"),
    ({"robot": "no_such_robot"}, "robot"),
    ({"name": 3}, "name"),
    ({"poses": None}, "poses"),
    ({"poses.w": 1.0}, "poses.w"),
    ({"poses.x": [1.0, 2.0]}, "poses.x"),
    ({"poses.x": [1.0, 2.0, 0]}, "poses.x"),
    ({"poses.x": "wide"}, "poses.x"),
    ({"poses.x": None}, "poses.x"),
    ({"poses.x": [1e7, 2e7, 2]}, "poses.x"),
    ({"poses.keep": "some"}, "poses.keep"),
    ({"poses.csv": "p.csv"}, "poses.x"),
    ({"poses.rotation": [0.0, 0.0]}, "poses.rotation"),
    ({"parameters.colour": ["red"]}, "parameters.colour"),
    ({"parameters.diameter": [-0.004]}, "parameters.diameter"),
    ({"parameters.diameter": ["thick"]}, "parameters.diameter"),
    ({"parameters.diameter": []}, "parameters.diameter"),
    ({"parameters.material": ["wood"]}, "parameters.material"),
    ({"parameters.diameter": {"min": 0.003}}, "parameters.diameter"),
    ({"parameters.diameter": {"min": 0.01, "max": 0.003}}, "parameters.diameter"),
    ({"parameters.diameter": {"min": 0.003, "max": 0.01, "step": 1}}, "parameters.diameter.step"),
    ({"parameters.material": {"min": 1.0, "max": 2.0}}, "parameters.material"),
    ({"parameters": "diameter"}, "parameters"),
    ({"search": {"population": 4}}, "search"),
    (
        {"parameters.diameter": {"min": 0.003, "max": 0.01}, "search": {"population": 1}},
        "search.population",
    ),
    (
        {"parameters.diameter": {"min": 0.003, "max": 0.01}, "search": {"colour": 1}},
        "search.colour",
    ),
    (
        {"parameters.diameter": {"min": 0.003, "max": 0.01}, "search": {"method": "grid"}},
        "search.method",
    ),
    (
        {"parameters.diameter": {"min": 0.003, "max": 0.01}, "search": {"samples": 0}},
        "search.samples",
    ),
    ({"parameters.exit_scale": {"min": -1.0, "max": 1.1}}, "parameters.exit_scale.min"),
    ({"objectives": ["speed"]}, "objectives"),
    ({"objectives": []}, "objectives"),
    ({"objectives": ["cable_mass", "cable_mass"]}, "objectives"),
    ({"objectives": "cable_mass"}, "objectives"),
    ({"constraints": ["cable_mass < 3"]}, "constraints[0]"),
    ({"constraints": ["speed <= 3"]}, "constraints[0]"),
    ({"constraints": ["cable_mass <= heavy"]}, "constraints[0]"),
    ({"constraints": "cable_mass <= 3"}, "constraints"),
    ({"load": "heavy"}, "load"),
    ({"load": [1.0, 2.0]}, "load"),
    ({"load": -1.0}, "load"),
    ({"chosen": -1}, "chosen"),
    ({"chosen": 1.5}, "chosen"),
    ({"out": "results.txt"}, "out"),
]


@pytest.mark.parametrize(("changes", "field"), BAD_SPECS, ids=[f for _, f in BAD_SPECS])
def test_every_bad_entry_is_an_error_naming_it(changes, field, tmp_path):
    text = _spec_text(**changes)
    assert "[" in text  # a valid TOML document
    with pytest.raises(InvalidInputError) as info:
        spec = De.parse_spec(text, base_dir=tmp_path, source="study.toml")
        spec.poses.poses(spec.base)  # the grid is checked when the poses are made
    assert info.value.field == field
    assert str(info.value).startswith(f"study.toml: {field}: ") or field in str(info.value)


def test_unreadable_study_files(tmp_path):
    with pytest.raises(InvalidInputError, match="not found") as info:
        De.load_spec(tmp_path / "missing.toml")
    assert info.value.field == "path"
    bad = tmp_path / "bad.toml"
    bad.write_text("robot = \n", encoding="utf-8")
    with pytest.raises(InvalidInputError, match="not valid TOML") as info:
        De.load_spec(bad)
    assert info.value.field == "path"


def test_chosen_beyond_the_designs_and_no_feasible_pose(tmp_path):
    spec = De.parse_spec(_spec_text(chosen=2, **{"poses.x": 0.0}), base_dir=tmp_path)
    with pytest.raises(InvalidInputError) as info:
        De.run_spec(spec)
    assert info.value.field == "chosen"
    far = De.parse_spec(
        _spec_text(**{"poses.x": 40.0, "poses.keep": "feasible"}), base_dir=tmp_path
    )
    with pytest.raises(InvalidInputError) as info:
        far.poses.poses(far.base)
    assert info.value.field == "poses.keep"


def test_study_equals_sweep_designs_on_the_feasible_grid(study):
    _, ds = study
    base = Robot.example("cogiro")
    g = np.asarray(W.grid(base, x=(-6, 6, 4), y=(-4, 4, 3), z=(1.5, 2.5, 2)))
    ok = F.feasibility(base, g).feasible
    assert 0 < ok.sum() < g.shape[0]  # the grid reaches beyond the feasible workspace
    designs = De.full_factorial(
        {"diameter": [0.003, 0.004, 0.006], "material": ["steel", "dyneema"]}
    )
    direct = De.sweep_designs(base, designs, g[ok], load=20.0)
    assert ds.sizes["design"] == 6 and ds.sizes["pose"] == ok.sum()
    np.testing.assert_array_equal(ds.poses.values, g[ok])
    for key in direct.data_vars:
        np.testing.assert_array_equal(ds[key].values, direct[key].values, err_msg=key)


def test_constraints_take_designs_out_of_the_pareto_set(study):
    _, ds = study
    keys = ["worst_platform_frequency", "cable_mass"]
    values = np.stack([ds[k].values for k in keys], axis=1)
    free = De.pareto_mask(values, ["max", "min"])
    meets = De.constraint_mask(ds, ["worst_pose_error <= 0.004", "feasible_fraction >= 0.9"])
    np.testing.assert_array_equal(meets, ds.worst_pose_error.values <= 0.004)
    np.testing.assert_array_equal(ds.meets_constraints.values, meets)
    bound = ds.pareto.values
    # The lightest design and the stiffest one are Pareto-optimal but break the pose-error bound.
    lightest, stiffest = np.argmin(values[:, 1]), np.argmax(values[:, 0])
    assert free[lightest] and free[stiffest]
    assert not meets[lightest] and not meets[stiffest]
    assert not bound[lightest] and not bound[stiffest]
    assert not np.any(bound & ~meets) and bound.any()
    np.testing.assert_array_equal(bound, De.pareto_mask(values, ["max", "min"], feasible=meets))
    # Among the designs meeting the constraints the set is that of their own objectives.
    np.testing.assert_array_equal(bound[meets], De.pareto_mask(values[meets], ["max", "min"]))
    # Ranking: the Pareto designs first, the failed/violating ones after those meeting all.
    rank = ds["rank"].values
    assert sorted(rank) == list(range(1, 7))
    assert rank[bound].max() < rank[meets & ~bound].min() <= rank[meets].max() < rank[~meets].min()


def test_the_chosen_design_follows_the_stated_rule(study):
    _, ds = study
    f = ds.worst_platform_frequency.values
    pareto = ds.pareto.values
    best = int(np.flatnonzero(pareto)[np.argmax(f[pareto])])
    assert ds.attrs["chosen_design"] == best and ds["rank"].values[best] == 1
    assert ds.attrs["chosen_rule"] == De.CHOSEN_RULE
    given = De.rank_designs(ds, ["cable_mass"], chosen=4)
    assert given.attrs["chosen_design"] == 4 and given.attrs["chosen_rule"] == "given by the user"
    # Ties in the first objective go to the next one, then to the lower design number.
    v = np.array([[1.0, 5.0], [2.0, 4.0], [2.0, 3.0], [2.0, 3.0]])
    assert De.choose_design(v, ["max", "min"], np.array([True, True, True, True])) == 2
    assert De.choose_design(v, ["max", "min"], np.zeros(4, dtype=bool)) == -1
    none = De.rank_designs(ds, ["cable_mass"], constraints=["cable_mass <= 0"])
    assert none.attrs["chosen_design"] == -1 and not none.pareto.values.any()


def test_constraint_objects():
    c = De.Constraint.parse(" peak_tension_ratio<=1 ")
    assert (c.objective, c.operator, c.bound) == ("peak_tension_ratio", "<=", 1.0)
    np.testing.assert_array_equal(c.holds([0.5, 1.0, 1.5, np.nan]), [True, True, False, False])
    np.testing.assert_array_equal(c.violation([0.5, 1.5, np.nan]), [-0.5, 0.5, np.inf])
    ge = De.Constraint(objective="feasible_fraction", operator=">=", bound=0.9)
    np.testing.assert_array_equal(ge.holds([0.95, 0.9, 0.5]), [True, True, False])
    assert De.Constraint.parse(str(ge)) == ge
    with pytest.raises(InvalidInputError, match="finite"):
        De.Constraint(objective="cable_mass", operator="<=", bound=math.inf)


def test_nsga2_with_a_constraint_and_a_ranged_study(cogiro, poses, tmp_path):
    import pymoo  # noqa: F401

    cons = ["cable_mass <= 20"]
    designs, mask = De.optimize(
        cogiro,
        {"diameter": (0.003, 0.01)},
        poses[:4],
        fixed={"material": "steel"},
        constraints=cons,
        population=4,
        generations=2,
        seed=1,
    )
    mass = np.array([d.objectives["cable_mass"] for d in designs])
    assert (mass > 20).any() and (mass <= 20).any()  # the search met both sides of the bound
    assert mask.any() and not np.any(mask & (mass > 20))
    text = _spec_text(
        **{
            "parameters.diameter": {"min": 0.003, "max": 0.01},
            "parameters.material": "steel",
            "constraints": cons,
            "search": {"population": 4, "generations": 2, "seed": 1},
            "poses": {"csv": str(tmp_path / "p.csv")},
        }
    )
    np.savetxt(tmp_path / "p.csv", poses[:4], delimiter=",", header="x,y,z,rx,ry,rz", comments="")
    ds = De.run_spec(De.parse_spec(text, base_dir=tmp_path))
    np.testing.assert_array_equal(ds.cable_mass.values, mass)
    np.testing.assert_array_equal(ds.pareto.values, mask)
    assert list(ds.material.values) == ["steel"] * len(designs)


# -- plots ------------------------------------------------------------------------------------


def test_pareto_front_plot(study):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from cdpr_fast import plotting as P

    _, ds = study
    ax = P.plot_pareto_front(ds, "cable_mass", "worst_platform_frequency")
    try:
        assert ax.get_xlabel() == "cable_mass [kg]"
        assert ax.get_ylabel() == "worst_platform_frequency [Hz]"
        pareto, meets = ds.pareto.values, ds.meets_constraints.values
        front = next(line for line in ax.lines if line.get_label() == "Pareto set")
        np.testing.assert_array_equal(
            np.sort(front.get_xdata()), np.sort(ds.cable_mass.values[pareto])
        )
        by_label = {c.get_label(): c.get_offsets() for c in ax.collections}
        assert len(by_label["designs"]) == meets.sum()
        assert len(by_label["breaks a constraint"]) == (~meets).sum()
        chosen = ds.attrs["chosen_design"]
        star = by_label[f"chosen (design {chosen})"]
        np.testing.assert_array_equal(
            star, [[ds.cable_mass.values[chosen], ds.worst_platform_frequency.values[chosen]]]
        )
    finally:
        plt.close("all")
    with pytest.raises(InvalidInputError, match="speed"):
        P.plot_pareto_front(ds, "speed", "cable_mass")


def test_objectives_vs_parameter_plot(study):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from cdpr_fast import plotting as P

    _, ds = study
    axes = P.plot_objectives_vs_parameter(ds, "diameter")
    try:
        assert [a.get_ylabel() for a in axes] == [
            "worst_platform_frequency [Hz]",
            "cable_mass [kg]",
        ]
        assert {a.get_xlabel() for a in axes} == {"diameter [m]"}
        lines = {ln.get_label(): ln for ln in axes[1].lines}
        assert set(lines) == {"material = steel", "material = dyneema"}  # coloured by material
        steel = ds.material.values == "steel"
        np.testing.assert_array_equal(
            lines["material = steel"].get_xdata(), ds.diameter.values[steel]
        )
        np.testing.assert_array_equal(
            lines["material = steel"].get_ydata(), ds.cable_mass.values[steel]
        )
    finally:
        plt.close("all")
    with pytest.raises(InvalidInputError, match="numeric"):
        P.plot_objectives_vs_parameter(ds, "material")


# -- the report -------------------------------------------------------------------------------


def test_design_report_page(study, tmp_path):
    import json

    from cdpr_fast import report

    _, ds = study
    page = report.design_report(ds, tmp_path / "rep", command="cdpr-fast design s.toml")
    text = page.read_text(encoding="utf-8")
    for name in ("pareto_front", "objectives_vs_parameter", "chosen_pose_error_catenary"):
        assert f'<figure id="{name}"' in text
    assert "cdpr-fast design s.toml" in text and "worst_platform_frequency [Hz]" in text
    numbers = json.loads((tmp_path / "rep" / "report.json").read_text(encoding="utf-8"))
    assert numbers["chosen_design"] == ds.attrs["chosen_design"]
    assert [d["rank"] for d in numbers["designs"]] == ds["rank"].values.tolist()
    assert report.report_files(tmp_path / "rep") == ["report.html", "report.json"]
    # No design meets the constraints: no chosen design, no maps, still a page.
    none = De.rank_designs(ds, ["cable_mass"], constraints=["cable_mass <= 0"])
    text = report.design_report(none, tmp_path / "none").read_text(encoding="utf-8")
    assert "No design is chosen" in text and "chosen_pose_error" not in text
    with pytest.raises(InvalidInputError, match="ranked design dataset") as info:
        report.design_report(ds.drop_vars("rank"), tmp_path / "bad")
    assert info.value.field == "dataset" and not (tmp_path / "bad").exists()


# -- the command line -------------------------------------------------------------------------


def test_cli_runs_the_example_study(study, tmp_path, capsys):
    from cdpr_fast import datasets
    from cdpr_fast.cli import main

    _, ds = study
    out = tmp_path / "study.nc"
    assert main(["design", str(STUDY), "--out", str(out), "--report", str(tmp_path / "rep")]) == 0
    text = capsys.readouterr().out
    header = text.splitlines()[1].split()
    for name in ("diameter [m]", "cable_mass [kg]", "worst_platform_frequency [Hz]"):
        assert name.split()[0] in header and name.split()[1] in header
    chosen = ds.attrs["chosen_design"]
    assert f"chosen design {chosen} (diameter = 0.006, material = dyneema)" in text
    assert f"wrote {out}" in text and (tmp_path / "rep" / "report.html").is_file()
    back = datasets.read(out)
    for key in ds.data_vars:
        np.testing.assert_array_equal(back[key].values, ds[key].values, err_msg=key)
    assert back.attrs["chosen_design"] == chosen
    # The table's rows follow the rank: the first row is the chosen design.
    first = text.splitlines()[3].split()
    assert first[:2] == ["1", str(chosen)] and first[-3:] == ["yes", "*", "ok"]
    # An existing file is refused before any work, and replaced with --overwrite.
    assert main(["design", str(STUDY), "--out", str(out)]) == 2
    assert "--overwrite" in capsys.readouterr().err


def test_cli_writes_the_design_table_as_csv_and_json(study, tmp_path, capsys):
    import json

    import pandas as pd
    from cdpr_fast.cli import main

    _, ds = study
    assert main(["design", str(STUDY), "--out", str(tmp_path / "t.csv"), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["chosen_design"] == ds.attrs["chosen_design"]
    assert [d["pareto"] for d in data["designs"]] == ds.pareto.values.tolist()
    table = pd.read_csv(tmp_path / "t.csv", skiprows=1)
    assert len(table) == ds.sizes["design"]
    np.testing.assert_array_equal(table["cable_mass [kg]"], ds.cable_mass.values)
    np.testing.assert_array_equal(table["material [1]"], ds.material.values)
    assert table.columns[0] == "design [1]"


@pytest.mark.parametrize(
    ("changes", "field"),
    [({"parameters.diameter": [0.0]}, "parameters.diameter"), ({"poses.x": [1.0, 2.0]}, "poses.x")],
)
def test_cli_bad_study_exits_2_naming_the_field(changes, field, tmp_path, capsys):
    from cdpr_fast.cli import main

    spec = tmp_path / "bad.toml"
    spec.write_text(_spec_text(**changes), encoding="utf-8")
    assert main(["design", str(spec), "--out", str(tmp_path / "x.nc")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("cdpr-fast design: error: ")
    assert f"{field}: " in err and str(spec) in err
    assert not (tmp_path / "x.nc").exists()


def test_a_study_built_in_python_is_checked_like_a_file(cogiro):
    spec = De.DesignSpec(
        robot="cogiro",
        base=cogiro,
        poses=De.PoseSet(x=0.0, y=0.0, z=(1.5, 2.5, 2)),
        levels={"diameter": [0.004, 0.006]},
        constraints=["cable_mass <= 10"],
    )
    assert spec.levels == {"diameter": (0.004, 0.006)}
    assert spec.constraints == (De.Constraint.parse("cable_mass <= 10"),)
    assert De.parse_spec(spec.to_toml_string()) == spec
    with pytest.raises(InvalidInputError) as info:
        De.DesignSpec(robot="cogiro", base=cogiro, poses=spec.poses, levels={"diameter": 0.004})
    assert info.value.field == "parameters.diameter"
    with pytest.raises(InvalidInputError) as info:
        De.DesignSpec(robot="cogiro", base=cogiro, poses=De.PoseSet(x=0.0, y=0.0))
    assert info.value.field == "poses.z"


def test_sampled_designs_are_a_latin_hypercube():
    """Every one of the n equal strata of every range holds exactly one design; the seed
    repeats the sample; held parameters are merged into each design."""
    bounds = {"diameter": (0.003, 0.005), "exit_height": (-0.5, 0.25)}
    designs = De.sampled_designs(bounds, 8, seed=4, fixed={"material": "dyneema"})
    assert len(designs) == 8 and all(d["material"] == "dyneema" for d in designs)
    for key, (lo, hi) in bounds.items():
        v = np.array([d[key] for d in designs])
        assert np.all((v >= lo) & (v <= hi)), key
        strata = np.floor((v - lo) / (hi - lo) * 8).astype(int)
        assert sorted(strata) == list(range(8)), (key, strata)
    assert De.sampled_designs(bounds, 8, seed=4, fixed={"material": "dyneema"}) == designs
    assert De.sampled_designs(bounds, 8, seed=5) != [{k: d[k] for k in bounds} for d in designs]
    with pytest.raises(InvalidInputError, match="material"):
        De.sampled_designs({"material": (0.0, 1.0)}, 3)
    with pytest.raises(InvalidInputError, match="samples"):
        De.sampled_designs(bounds, 0)
    with pytest.raises(InvalidInputError, match="diameter"):
        De.sampled_designs({"diameter": (0.005, 0.003)}, 3)


def test_sampled_study_equals_the_sweep_of_its_sample(tmp_path):
    """A study with ranges and method "sample": the Latin hypercube per level, swept."""
    text = _spec_text(
        **{
            "parameters.diameter": {"min": 0.003, "max": 0.005},
            "parameters.exit_height": {"min": -0.3, "max": 0.0},
            "parameters.material": ["steel", "dyneema"],
            "search": {"method": "sample", "samples": 2, "seed": 7},
        }
    )
    spec = De.parse_spec(text, base_dir=tmp_path)
    assert spec.search.method == "sample" and De.parse_spec(spec.to_toml_string()) == spec
    ds = De.run_spec(spec)
    designs = De.sampled_designs(spec.bounds, 2, seed=7, fixed={"material": "steel"})
    designs += De.sampled_designs(spec.bounds, 2, seed=8, fixed={"material": "dyneema"})
    assert ds.sizes["design"] == 4
    np.testing.assert_array_equal(ds["diameter"].values, [d["diameter"] for d in designs])
    np.testing.assert_array_equal(ds["material"].values, [d["material"] for d in designs])
    direct = De.sweep_designs(spec.base, designs, spec.poses.poses(spec.base))
    for key in De.OBJECTIVES:
        np.testing.assert_array_equal(ds[key].values, direct[key].values, err_msg=key)


def test_feasible_volume_is_the_solved_positions_times_the_grid_cell(local, poses):
    """3×3×2 grid over 4 m × 4 m × 1 m: cells of 2 × 2 × 1 m³; a feasible subset keeps them;
    a flat or an irregular set of positions has no volume."""
    _, ds = local
    assert De.grid_cell_volume(poses) == pytest.approx(4.0, rel=1e-12)
    assert De.grid_cell_volume(poses[1:]) == pytest.approx(4.0, rel=1e-12)  # a subset
    for i in range(ds.sizes["design"]):
        ok = ds.pose_status.values[i] == 0
        assert float(ds.feasible_volume[i]) == pytest.approx(4.0 * ok.sum(), rel=1e-12)
    flat = poses[poses[:, 2] == poses[0, 2]]
    assert np.isnan(De.grid_cell_volume(flat))
    odd = poses.copy()
    odd[0, 0] += 0.3
    assert np.isnan(De.grid_cell_volume(odd))
