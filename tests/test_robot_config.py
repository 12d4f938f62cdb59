"""Tests of cdpr_fast.robot: dataclasses, the TOML robot file, round trips and bad input."""

from __future__ import annotations

import copy
import dataclasses
import math
import pickle
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from cdpr_fast.errors import InvalidConfigError, InvalidInputError
from cdpr_fast.pose import Pose
from cdpr_fast.robot import Cable, Platform, Robot
from hypothesis import given, settings
from hypothesis import strategies as st

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
EXAMPLE_FILES = sorted(EXAMPLES.glob("*.toml"))


# -- a tiny TOML writer for test inputs (it must also write the wrong things: bools, ints) ----


def toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    raise TypeError(type(v))


def to_toml_text(data: dict[str, Any]) -> str:
    cables = data.get("cables")
    array_of_tables = (
        isinstance(cables, list) and bool(cables) and all(isinstance(c, dict) for c in cables)
    )
    lines = [
        f"{k} = {toml_value(v)}"
        for k, v in data.items()
        if not isinstance(v, dict) and not (k == "cables" and array_of_tables)
    ]
    for key, table in data.items():
        if isinstance(table, dict):
            lines.append(f"[{key}]")
            lines += [f"{k} = {toml_value(v)}" for k, v in table.items()]
    if array_of_tables:
        assert isinstance(cables, list)
        for cable in cables:
            lines.append("[[cables]]")
            lines += [f"{k} = {toml_value(v)}" for k, v in cable.items()]
    return "\n".join(lines) + "\n"


def base() -> dict[str, Any]:
    """A valid rigid 4-cable description (plain data, as tomllib returns it)."""
    h = 0.1
    return {
        "name": "T4",
        "gravity": 9.81,
        "platform": {
            "kind": "rigid",
            "mass": 2.0,
            "center_of_mass": [0.0, 0.0, 0.01],
            "inertia": [[0.02, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.03]],
        },
        "cable_defaults": {
            "axial_stiffness": 1.0e5,
            "linear_density": 0.1,
            "tension_min": 1.0,
            "tension_max": 1.0e4,
        },
        "cables": [
            {"name": "a", "exit_point": [-2.0, -2.0, 3.0], "attachment": [-h, -h, h]},
            {"name": "b", "exit_point": [2.0, -2.0, 3.0], "attachment": [h, -h, h]},
            {"name": "c", "exit_point": [2.0, 2.0, 3.0], "attachment": [h, h, h]},
            {"name": "d", "exit_point": [-2.0, 2.0, 3.0], "attachment": [-h, h, h]},
        ],
    }


def point_base() -> dict[str, Any]:
    d = base()
    d["platform"] = {"kind": "point", "mass": 3.0}
    for c in d["cables"]:
        del c["attachment"]
    return d


def load(tmp_path: Path, data: dict[str, Any], name: str = "r8.toml") -> Robot:
    path = tmp_path / name
    path.write_text(to_toml_text(data), encoding="utf-8")
    return Robot.from_toml(path)


def expect_error(tmp_path: Path, data: dict[str, Any], message: str) -> InvalidConfigError:
    """Both the file and the dict path must fail with ``message`` after the source name."""
    with pytest.raises(InvalidConfigError) as info:
        load(tmp_path, data)
    text = str(info.value)
    assert text.startswith(str(tmp_path / "r8.toml") + ": "), text
    assert message in text, text
    with pytest.raises(InvalidConfigError) as info2:
        Robot.from_dict(data, source="r8.toml")
    assert str(info2.value) == "r8.toml: " + text.split(": ", 1)[1], (text, str(info2.value))
    return info.value


# -- the examples ----------------------------------------------------------------------------


def test_examples_exist() -> None:
    names = {p.name for p in EXAMPLE_FILES}
    assert {"r8.toml", "cogiro.toml", "fc8.toml", "camera4.toml"} <= names


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=lambda p: p.name)
def test_example_loads_and_round_trips(path: Path, tmp_path: Path) -> None:
    robot = Robot.from_toml(path)
    assert robot.m == len(robot.cables) >= 1
    assert robot.exit_points.shape == (robot.m, 3)
    assert robot.attachments.shape == (robot.m, 3)
    for arr in (robot.axial_stiffness, robot.linear_density, robot.tension_min, robot.tension_max):
        assert arr.shape == (robot.m,)
        assert not arr.flags.writeable
    assert robot.home_pose is not None
    out = tmp_path / "out.toml"
    robot.to_toml(out)
    again = Robot.from_toml(out)
    assert again == robot
    assert hash(again) == hash(robot)
    for f in dataclasses.fields(Robot):
        a, b = getattr(robot, f.name), getattr(again, f.name)
        assert type(a) is type(b)
    for c1, c2 in zip(robot.cables, again.cables, strict=True):
        for f in dataclasses.fields(Cable):
            assert np.array_equal(getattr(c1, f.name), getattr(c2, f.name))
    assert Robot.from_dict(robot.to_dict()) == robot
    # Writing is deterministic.
    assert again.to_toml_string() == robot.to_toml_string()


def test_r8_values(r8: Robot) -> None:
    assert (r8.name, r8.m, r8.dof, r8.gravity) == ("R8", 8, 6, 9.81)
    expected_a = [
        (-2.0, -1.8, 3.0), (-1.8, -2.0, 3.0), (1.8, -2.0, 3.0), (2.0, -1.8, 3.0),
        (2.0, 1.8, 3.0), (1.8, 2.0, 3.0), (-1.8, 2.0, 3.0), (-2.0, 1.8, 3.0),
    ]  # fmt: skip
    h = 0.15
    expected_b = [
        (-h, -h, h), (-h, -h, -h), (h, -h, -h), (h, -h, h),
        (h, h, h), (h, h, -h), (-h, h, -h), (-h, h, h),
    ]  # fmt: skip
    assert np.array_equal(r8.exit_points, expected_a)
    assert np.array_equal(r8.attachments, expected_b)
    assert np.all(r8.axial_stiffness == 1e5)
    assert np.all(r8.linear_density == 0.1)
    np.testing.assert_allclose(r8.weight_per_length, 0.1 * 9.81, rtol=1e-15)
    assert np.all(r8.tension_min == 1.0) and np.all(r8.tension_max == 1e4)
    assert r8.platform.mass == 10.0
    assert r8.platform.inertia is not None
    assert np.array_equal(r8.platform.inertia, 0.15 * np.eye(3))
    assert r8.home_pose == Pose([0.0, 0.0, 1.0])
    assert r8.cable_names == tuple(f"c{i}" for i in range(1, 9))


def test_cogiro_values(cogiro: Robot) -> None:
    cg = cogiro
    assert cg.m == 8
    np.testing.assert_allclose(cg.axial_stiffness, 100e9 * 8.2051e-6, rtol=1e-15)
    assert np.all(cg.linear_density == 0.064)
    assert np.all(cg.tension_min == 100.0) and np.all(cg.tension_max == 5000.0)
    assert cg.platform.mass == 91.058
    assert np.array_equal(cg.platform.center_of_mass, [-0.034, -0.013, 0.264])
    assert cg.platform.inertia is not None
    assert cg.platform.inertia[0, 2] == 3.012
    assert np.array_equal(cg.exit_points[0], [-7.1775, -5.4361, 5.3911])
    assert np.array_equal(cg.attachments[6], [0.5021, 0.2750, -0.0007])
    assert cg.home_pose == Pose([0.0, 0.0, 2.0])
    extent = cg.exit_points.max(axis=0) - cg.exit_points.min(axis=0)
    assert 14.5 < extent[0] < 15.2 and 10.5 < extent[1] < 11.2


def straight_cable_structure(robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    pose = robot.home_pose
    assert pose is not None
    b_world = pose.transform(robot.attachments)
    d = robot.exit_points - b_world
    e = d / np.linalg.norm(d, axis=1)[:, None]
    if robot.dof == 3:
        return e.T, np.array([0.0, 0.0, -robot.weight])
    r = b_world - pose.position
    w = np.vstack([e.T, np.cross(r, e).T])
    com = pose.matrix @ robot.platform.center_of_mass
    f = np.array([0.0, 0.0, -robot.weight])
    return w, np.concatenate([f, np.cross(com, f)])


def test_fc8_is_fully_constrained_at_home(fc8: Robot) -> None:
    """Straight-cable check: rank 6, a positive null vector, positive tensions for the weight."""
    from scipy.optimize import linprog

    assert (fc8.m, fc8.dof) == (8, 6)
    assert np.sum(fc8.exit_points[:, 2] > 2.0) == 4  # 4 upper, 4 lower exit points
    w, wrench = straight_cable_structure(fc8)
    assert np.linalg.svd(w, compute_uv=False)[-1] > 0.1
    # Wrench closure: a null vector with all tensions >= 1 (scaled) exists.
    res = linprog(np.ones(8), A_eq=w, b_eq=np.zeros(6), bounds=[(1.0, None)] * 8)
    assert res.status == 0
    res = linprog(
        np.ones(8),
        A_eq=w,
        b_eq=-wrench,
        bounds=list(zip(fc8.tension_min, fc8.tension_max, strict=True)),
    )
    assert res.status == 0


def test_camera4_is_a_point_robot(camera4: Robot) -> None:
    cam = camera4
    assert (cam.m, cam.dof, cam.platform.kind) == (4, 3, "point")
    assert cam.platform.inertia is None
    assert np.array_equal(cam.attachments, np.zeros((4, 3)))
    w, force = straight_cable_structure(cam)
    tensions = np.linalg.lstsq(w, -force, rcond=None)[0]
    assert np.all(tensions > 0)
    assert "attachment" not in cam.to_toml_string()


# -- defaults, precedence, EA from E and the section -------------------------------------------


def test_defaults_of_optional_fields(tmp_path: Path) -> None:
    d = base()
    del d["gravity"]
    del d["cable_defaults"]["tension_min"]
    del d["cable_defaults"]["tension_max"]
    del d["platform"]["center_of_mass"]
    for c in d["cables"]:
        del c["name"]
    robot = load(tmp_path, d)
    assert robot.gravity == 9.81
    assert robot.cable_names == ("c1", "c2", "c3", "c4")
    assert np.all(robot.tension_min == 1.0)
    assert np.all(np.isinf(robot.tension_max))
    assert np.array_equal(robot.platform.center_of_mass, np.zeros(3))
    assert robot.home_pose is None
    assert Robot.from_toml_string(robot.to_toml_string()) == robot
    assert "tension_max = inf" in robot.to_toml_string()


def test_cable_value_wins_over_defaults(tmp_path: Path) -> None:
    d = base()
    d["cables"][1]["linear_density"] = 0.5
    d["cables"][2]["tension_max"] = 500.0
    d["cables"][3]["axial_stiffness"] = 2.0e5
    d["cable_defaults"]["attachment"] = [0.0, 0.0, 0.0]  # overridden by every cable
    robot = load(tmp_path, d)
    assert robot.linear_density.tolist() == [0.1, 0.5, 0.1, 0.1]
    assert robot.tension_max.tolist() == [1e4, 1e4, 500.0, 1e4]
    assert robot.axial_stiffness.tolist() == [1e5, 1e5, 1e5, 2e5]
    assert robot.attachments[2].tolist() == [0.1, 0.1, 0.1]
    # Round trip keeps the per-cable values (and factors out the shared ones).
    text = robot.to_toml_string()
    assert Robot.from_toml_string(text) == robot
    assert "[cable_defaults]" in text and "tension_min = 1.0" in text


def test_defaults_can_hold_any_cable_field(tmp_path: Path) -> None:
    d = base()
    d["cable_defaults"]["attachment"] = [0.0, 0.0, 0.05]
    del d["cables"][0]["attachment"]
    robot = load(tmp_path, d)
    assert robot.attachments[0].tolist() == [0.0, 0.0, 0.05]


def test_axial_stiffness_from_youngs_modulus(tmp_path: Path) -> None:
    d = base()
    d["cable_defaults"] = {"youngs_modulus": 2.0e11, "diameter": 0.004, "linear_density": 0.1}
    d["cables"][1]["area"] = 1.0e-5  # replaces the default diameter
    d["cables"][2]["axial_stiffness"] = 3.0e5  # replaces the default E and diameter
    d["cables"][3]["youngs_modulus"] = 1.0e11  # with the default diameter
    robot = load(tmp_path, d)
    disc = math.pi * 0.004**2 / 4
    np.testing.assert_allclose(
        robot.axial_stiffness, [2e11 * disc, 2e11 * 1e-5, 3e5, 1e11 * disc], rtol=1e-15
    )
    assert Robot.from_toml_string(robot.to_toml_string()) == robot


def test_point_platform_file(tmp_path: Path) -> None:
    d = point_base()
    d["home_pose"] = [0.0, 0.0, 1.0]
    robot = load(tmp_path, d)
    assert robot.dof == 3 and robot.platform.dof == 3
    assert robot.home_pose == Pose([0.0, 0.0, 1.0])
    d["cables"][0]["attachment"] = [0.0, 0.0, 0.0]  # explicit zero is accepted
    assert load(tmp_path, d) == robot
    assert Robot.from_toml_string(robot.to_toml_string()) == robot


def test_strings_with_special_characters_round_trip() -> None:
    d = base()
    d["name"] = 'quote " backslash \\ tab \t newline \n unicode ü ∞ \x7f'
    d["cables"][0]["name"] = "c[0].x = 1 # not a comment"
    robot = Robot.from_dict(d)
    assert Robot.from_toml_string(robot.to_toml_string()) == robot


finite = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)
positive = st.floats(1e-300, 1e300, allow_nan=False, allow_infinity=False)
vec3 = st.lists(finite, min_size=3, max_size=3)


@st.composite
def robots(draw: st.DrawFn) -> Robot:
    kind = draw(st.sampled_from(["rigid", "point"]))
    m = draw(st.integers(1, 6))
    cables = []
    for i in range(m):
        t_min = draw(st.floats(0.0, 1e5))
        cables.append(
            Cable(
                name=f"cable {i}",
                exit_point=draw(vec3),
                attachment=draw(vec3) if kind == "rigid" else [0.0, 0.0, 0.0],
                axial_stiffness=draw(positive),
                linear_density=draw(st.floats(0.0, 1e3)),
                tension_min=t_min,
                tension_max=draw(st.one_of(st.just(math.inf), st.floats(t_min + 1.0, 1e7))),
            )
        )
    if kind == "rigid":
        a = np.array(draw(st.lists(finite, min_size=9, max_size=9))).reshape(3, 3) * 1e-3
        inertia = a @ a.T  # positive semidefinite; made definite (a rigid body's inertia is)
        inertia += (1e-3 + 1e-6 * float(np.abs(inertia).max())) * np.eye(3)
        platform = Platform(
            kind="rigid", mass=draw(positive), center_of_mass=draw(vec3), inertia=inertia
        )
        home = draw(st.one_of(st.none(), st.lists(finite, min_size=6, max_size=6)))
    else:
        platform = Platform(kind="point", mass=draw(positive))
        home = draw(st.one_of(st.none(), vec3))
    return Robot(
        name=draw(st.text(min_size=1).filter(str.strip)),
        platform=platform,
        cables=cables,
        gravity=draw(st.floats(0.0, 100.0)),
        home_pose=home,
    )


@settings(max_examples=150, deadline=None)
@given(robots())
def test_round_trip_is_exact(robot: Robot) -> None:
    text = robot.to_toml_string()
    again = Robot.from_toml_string(text)
    assert again == robot
    assert Robot.from_dict(robot.to_dict()) == robot
    assert again.to_toml_string() == text


# -- dataclasses -----------------------------------------------------------------------------


def make_cable(**changes: Any) -> Cable:
    kw: dict[str, Any] = {
        "name": "c1",
        "exit_point": [1.0, 2.0, 3.0],
        "attachment": [0.1, 0.0, 0.0],
        "axial_stiffness": 1e5,
        "linear_density": 0.1,
    }
    kw.update(changes)
    return Cable(**kw)


def test_cable_dataclass() -> None:
    c = make_cable()
    assert c.tension_min == 1.0 and c.tension_max == math.inf
    assert c.exit_point.dtype == np.float64 and not c.exit_point.flags.writeable
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.name = "x"  # type: ignore[misc]
    with pytest.raises(TypeError):
        Cable("c1", [1.0, 2.0, 3.0], [0.0, 0.0, 0.0], 1e5, 0.1)  # type: ignore[misc]
    assert c == make_cable() and hash(c) == hash(make_cable())
    assert c != make_cable(linear_density=0.2)
    assert c.replace(linear_density=0.2).linear_density == 0.2
    assert make_cable(attachment=[0.0, 0.0, 0.0]) == Cable(
        name="c1", exit_point=[1.0, 2.0, 3.0], axial_stiffness=1e5, linear_density=0.1
    )
    assert pickle.loads(pickle.dumps(c)) == c


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"exit_point": [1.0, 2.0]}, "exit_point: expected 3 numbers, got [1.0, 2.0]"),
        ({"exit_point": [1.0, math.nan, 2.0]}, "exit_point: expected finite numbers"),
        ({"exit_point": "abc"}, "exit_point: expected 3 numbers"),
        ({"attachment": [True, 0.0, 0.0]}, "attachment: expected 3 numbers"),
        ({"axial_stiffness": 0.0}, "axial_stiffness: must be > 0"),
        ({"axial_stiffness": -1.0}, "axial_stiffness: must be > 0"),
        ({"axial_stiffness": math.inf}, "axial_stiffness: expected a finite number"),
        ({"axial_stiffness": True}, "axial_stiffness: expected a number, got True"),
        ({"linear_density": -0.1}, "linear_density: must be >= 0"),
        ({"linear_density": "0.1"}, "linear_density: expected a number"),
        ({"tension_min": -1.0}, "tension_min: must be >= 0"),
        ({"tension_max": 1.0}, "tension_max: must be > tension_min"),
        ({"tension_max": math.nan}, "tension_max: expected a finite number"),
        ({"name": ""}, "name: must not be empty"),
        ({"name": 3}, "name: expected a string"),
    ],
)
def test_cable_validation(changes: dict[str, Any], message: str) -> None:
    with pytest.raises(InvalidConfigError) as info:
        make_cable(**changes)
    assert message in str(info.value)
    assert str(info.value).startswith("Cable")


def test_platform_dataclass() -> None:
    p = Platform(kind="rigid", mass=1.0, inertia=np.eye(3))
    assert p.dof == 6 and np.array_equal(p.center_of_mass, np.zeros(3))
    assert p.inertia is not None and not p.inertia.flags.writeable
    q = Platform(kind="point", mass=1.0)
    assert q.dof == 3 and q.inertia is None
    # Asymmetry at rounding level is accepted and symmetrised.
    a = np.array([[1.0, 0.1, 0.0], [0.1 + 1e-14, 1.0, 0.0], [0.0, 0.0, 1.0]])
    s = Platform(kind="rigid", mass=1.0, inertia=a).inertia
    assert s is not None and np.array_equal(s, s.T)
    assert p.replace(mass=2.0).mass == 2.0


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"kind": "rigd", "mass": 1.0, "inertia": np.eye(3)}, "kind: expected 'rigid' or 'point'"),
        ({"kind": "rigid", "mass": -1.0, "inertia": np.eye(3)}, "mass: must be > 0"),
        ({"kind": "rigid", "mass": 0.0, "inertia": np.eye(3)}, "mass: must be > 0"),
        ({"kind": "rigid", "mass": math.nan, "inertia": np.eye(3)}, "mass: expected a finite"),
        ({"kind": "rigid", "mass": 1.0}, "inertia: required for a rigid platform"),
        ({"kind": "rigid", "mass": 1.0, "inertia": np.eye(2)}, "inertia: expected a 3×3"),
        ({"kind": "rigid", "mass": 1.0, "inertia": np.triu(np.ones((3, 3)))}, "not symmetric"),
        ({"kind": "rigid", "mass": 1.0, "inertia": np.diag([1.0, -1.0, 1.0])}, "semidefinite"),
        ({"kind": "rigid", "mass": 1.0, "inertia": np.zeros((3, 3))}, "inertia: singular"),
        ({"kind": "rigid", "mass": 1.0, "inertia": np.diag([1.0, 1.0, 0.0])}, "eigenvalue 0"),
        ({"kind": "point", "mass": 1.0, "inertia": np.eye(3)}, "inertia: not allowed"),
        ({"kind": "point", "mass": 1.0, "center_of_mass": [0, 0, 1]}, "center_of_mass: must be"),
    ],
)
def test_platform_validation(kwargs: dict[str, Any], message: str) -> None:
    with pytest.raises(InvalidConfigError, match=r"^Platform: ") as info:
        Platform(**kwargs)
    assert message in str(info.value)


def test_robot_dataclass() -> None:
    cables = [make_cable(name=f"c{i}", linear_density=0.1 * i) for i in range(1, 4)]
    robot = Robot(
        name="R",
        platform=Platform(kind="rigid", mass=1.0, inertia=np.eye(3)),
        cables=cables,
        gravity=9.0,
        home_pose=[0.0, 0.0, 1.0, 0.0, 0.0, 0.1],
    )
    assert isinstance(robot.cables, tuple)
    assert robot.m == 3 and robot.dof == 6
    assert robot.home_pose == Pose([0.0, 0.0, 1.0], [0.0, 0.0, 0.1])
    np.testing.assert_allclose(robot.weight_per_length, [0.9, 1.8, 2.7], rtol=1e-15)
    assert robot.weight == 9.0
    assert not robot.weight_per_length.flags.writeable
    assert robot.cable_index("c2") == 1
    with pytest.raises(InvalidInputError, match="no cable named 'zz'"):
        robot.cable_index("zz")
    light = robot.with_cable_properties(linear_density=0.0, axial_stiffness=2e5)
    assert np.all(light.linear_density == 0.0) and np.all(light.axial_stiffness == 2e5)
    assert light.cable_names == robot.cable_names
    with pytest.raises(InvalidInputError, match="not a settable cable field"):
        robot.with_cable_properties(name="x")
    with pytest.raises(InvalidInputError, match="linear_densty"):
        robot.with_cable_properties(linear_densty=0.0)
    assert robot.with_cables(robot.cables[:2]).m == 2
    assert robot.replace(gravity=0.0).gravity == 0.0
    with pytest.raises(InvalidConfigError, match="gravity: must be >= 0"):
        robot.replace(gravity=-9.81)
    assert copy.deepcopy(robot) == robot
    assert pickle.loads(pickle.dumps(robot)) == robot
    assert len({robot, copy.deepcopy(robot)}) == 1
    assert robot != robot.replace(name="S")


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"cables": []}, "cables: at least one cable is required"),
        ({"cables": [make_cable(), make_cable()]}, "cables[1].name: duplicate cable name 'c1'"),
        ({"cables": ["not a cable"]}, "cables[0]: expected a Cable"),
        ({"cables": make_cable()}, "cables: expected a sequence of Cable"),
        ({"platform": {"kind": "rigid"}}, "platform: expected a Platform"),
        ({"gravity": math.inf}, "gravity: expected a finite number"),
        ({"name": ""}, "name: must not be empty"),
        ({"home_pose": [0.0, 0.0, 1.0]}, "home_pose: expected 6 numbers"),
        ({"home_pose": [0.0] * 5 + [math.nan]}, "home_pose: expected finite numbers"),
    ],
)
def test_robot_validation(changes: dict[str, Any], message: str) -> None:
    kw: dict[str, Any] = {
        "name": "R",
        "platform": Platform(kind="rigid", mass=1.0, inertia=np.eye(3)),
        "cables": [make_cable()],
    }
    kw.update(changes)
    with pytest.raises(InvalidConfigError) as info:
        Robot(**kw)
    assert message in str(info.value)


def test_point_robot_validation() -> None:
    point = Platform(kind="point", mass=1.0)
    with pytest.raises(InvalidConfigError, match=r"cables\[0\].attachment: must be omitted"):
        Robot(name="P", platform=point, cables=[make_cable()])
    ok = Robot(name="P", platform=point, cables=[make_cable(attachment=[0, 0, 0])])
    with pytest.raises(InvalidConfigError, match="home_pose: rotation must be zero"):
        ok.replace(home_pose=Pose([0.0, 0.0, 1.0], [0.1, 0.0, 0.0]))


# -- bad robot files -------------------------------------------------------------------------


def test_issue_example_message(tmp_path: Path) -> None:
    d = base()
    d["cables"][3]["exit_point"] = [1.0, 2.0]
    err = expect_error(tmp_path, d, "cables[3].exit_point: expected 3 numbers, got [1.0, 2.0]")
    assert str(err).endswith("r8.toml: cables[3].exit_point: expected 3 numbers, got [1.0, 2.0]")


def _del(path: tuple[Any, ...]) -> Any:
    def mutate(d: dict[str, Any]) -> None:
        target: Any = d
        for key in path[:-1]:
            target = target[key]
        del target[path[-1]]

    return mutate


def _set(path: tuple[Any, ...], value: Any) -> Any:
    def mutate(d: dict[str, Any]) -> None:
        target: Any = d
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = value

    return mutate


BAD_FILES = [
    # missing required fields
    (_del(("name",)), "name: required field missing"),
    (_del(("platform",)), "platform: required field missing"),
    (_del(("cables",)), "cables: required field missing"),
    (_del(("platform", "mass")), "platform.mass: required field missing"),
    (_del(("platform", "kind")), "platform.kind: required field missing"),
    (_del(("platform", "inertia")), "platform.inertia: required for a rigid platform"),
    (_del(("cables", 2, "exit_point")), "cables[2].exit_point: required field missing"),
    (_del(("cables", 1, "attachment")), "cables[1].attachment: required field missing"),
    (_del(("cable_defaults", "linear_density")), "cables[0].linear_density: required field"),
    (_del(("cable_defaults", "axial_stiffness")), "cables[0].axial_stiffness: required field"),
    # unknown keys (typo protection)
    (_set(("nmae",), "x"), "nmae: unknown key (did you mean 'name'?)"),
    (_set(("platform", "inertia_matrix"), 1.0), "platform.inertia_matrix: unknown key"),
    (_set(("cable_defaults", "tension_mn"), 1.0), "cable_defaults.tension_mn: unknown key"),
    (_set(("cables", 1, "exit_pont"), [0.0, 0.0, 0.0]), "cables[1].exit_pont: unknown key"),
    (_set(("cable_defaults", "name"), "x"), "cable_defaults.name: not allowed"),
    # wrong types and shapes
    (_set(("name",), 5), "name: expected a string, got 5"),
    (_set(("platform",), 5), "platform: expected a table, got 5"),
    (_set(("cables",), 5), "cables: expected an array of tables"),
    (_set(("cables",), []), "cables: at least one cable is required"),
    (_set(("cables",), [1.0, 2.0]), "cables[0]: expected a table, got 1.0"),
    (_set(("platform", "mass"), True), "platform.mass: expected a number, got True"),
    (_set(("platform", "mass"), "10"), "platform.mass: expected a number, got '10'"),
    (_set(("platform", "kind"), "rigid body"), "platform.kind: expected 'rigid' or 'point'"),
    (_set(("platform", "center_of_mass"), [0.0, 0.0]), "platform.center_of_mass: expected 3"),
    (_set(("platform", "inertia"), [1.0, 2.0, 3.0]), "platform.inertia: expected a 3×3 array"),
    (_set(("platform", "inertia"), [[1.0, 0.0, 0.0]] * 2), "platform.inertia: expected a 3×3"),
    (_set(("cables", 0, "attachment"), [0.0, True, 0.0]), "cables[0].attachment: expected 3"),
    (_set(("cables", 0, "attachment"), [0.0, 0.0, 0.0, 1.0]), "cables[0].attachment: expected"),
    (_set(("cables", 1, "name"), 7), "cables[1].name: expected a string, got 7"),
    (_set(("cable_defaults", "linear_density"), False), "cable_defaults.linear_density: expected"),
    (_set(("home_pose",), [0.0, 0.0, 1.0]), "home_pose: expected 6 numbers"),
    (_set(("home_pose",), "home"), "home_pose: expected 6 numbers"),
    (_set(("gravity",), "9.81"), "gravity: expected a number"),
    # NaN and inf
    (_set(("platform", "mass"), math.nan), "platform.mass: expected a finite number, got nan"),
    (_set(("cables", 2, "exit_point"), [math.inf, 0.0, 0.0]), "cables[2].exit_point: expected fi"),
    (_set(("cable_defaults", "axial_stiffness"), math.inf), "cable_defaults.axial_stiffness: ex"),
    (_set(("home_pose",), [0.0, 0.0, math.nan, 0.0, 0.0, 0.0]), "home_pose: expected finite"),
    (_set(("gravity",), math.nan), "gravity: expected a finite number"),
    (_set(("cable_defaults", "tension_max"), math.nan), "cable_defaults.tension_max: expected"),
    # non-physical values
    (_set(("platform", "mass"), -10.0), "platform.mass: must be > 0, got -10.0"),
    (_set(("platform", "mass"), 0), "platform.mass: must be > 0, got 0.0"),
    (_set(("gravity",), -9.81), "gravity: must be >= 0, got -9.81"),
    (_set(("cable_defaults", "axial_stiffness"), 0.0), "cable_defaults.axial_stiffness: must be"),
    (_set(("cables", 3, "axial_stiffness"), -1.0), "cables[3].axial_stiffness: must be > 0"),
    (_set(("cables", 1, "linear_density"), -0.1), "cables[1].linear_density: must be >= 0"),
    (_set(("cable_defaults", "tension_min"), -1.0), "cable_defaults.tension_min: must be >= 0"),
    (_set(("cables", 2, "tension_max"), 0.5), "cables[2].tension_max: must be > tension_min"),
    (_set(("cables", 2, "tension_min"), 2e4), "cables[2].tension_max: must be > tension_min"),
    (_set(("cable_defaults", "tension_max"), 1.0), "cable_defaults.tension_max: must be > tens"),
    (
        _set(("platform", "inertia"), [[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
        "platform.inertia: not symmetric",
    ),
    (
        _set(("platform", "inertia"), [[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
        "platform.inertia: not positive semidefinite",
    ),
    (
        _set(("platform", "inertia"), [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]),
        "platform.inertia: singular (not positive definite): smallest eigenvalue 0",
    ),
    (_set(("cables", 3, "name"), "a"), "cables[3].name: duplicate cable name 'a' (also cables[0])"),
    # EA specifications
    (
        _set(("cable_defaults", "youngs_modulus"), 1e11),
        "cable_defaults.youngs_modulus: conflicts with axial_stiffness",
    ),
    (_set(("cables", 1, "diameter"), 0.004), "cables[1].youngs_modulus: required field missing"),
    (_set(("cables", 1, "youngs_modulus"), 1e11), "cables[1].area: required field missing"),
    (_set(("cables", 1, "diameter"), -0.004), "cables[1].diameter: must be > 0"),
    (_set(("cables", 1, "youngs_modulus"), True), "cables[1].youngs_modulus: expected a number"),
]


@pytest.mark.parametrize(("mutate", "message"), BAD_FILES, ids=[m for _, m in BAD_FILES])
def test_bad_file(tmp_path: Path, mutate: Any, message: str) -> None:
    d = base()
    d["home_pose"] = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
    mutate(d)
    expect_error(tmp_path, d, message)


def test_conflicting_ea_specifications(tmp_path: Path) -> None:
    d = base()
    d["cables"][0]["youngs_modulus"] = 1e11
    d["cables"][0]["axial_stiffness"] = 1e5
    d["cables"][0]["area"] = 1e-5
    expect_error(tmp_path, d, "cables[0].youngs_modulus: conflicts with axial_stiffness")
    d = base()
    d["cable_defaults"] = {"youngs_modulus": 1e11, "diameter": 0.004, "area": 1e-5}
    d["cable_defaults"]["linear_density"] = 0.1
    expect_error(tmp_path, d, "cable_defaults.area: conflicts with diameter")
    d = base()
    d["cable_defaults"] = {"youngs_modulus": 1e300, "area": 1e300, "linear_density": 0.1}
    expect_error(tmp_path, d, "cable_defaults.youngs_modulus: axial stiffness")


@pytest.mark.parametrize(
    ("mutate", "message"),
    [
        (_set(("cables", 0, "attachment"), [0.1, 0.0, 0.0]), "cables[0].attachment: must be"),
        (_set(("cable_defaults", "attachment"), [0.0, 0.0, 0.1]), "cable_defaults.attachment"),
        (_set(("platform", "inertia"), np.eye(3).tolist()), "platform.inertia: not allowed"),
        (_set(("platform", "center_of_mass"), [0.0, 0.0, 0.1]), "platform.center_of_mass"),
        (_set(("home_pose",), [0.0, 0.0, 1.0, 0.1, 0.0, 0.0]), "home_pose: rotation must be"),
        (_set(("home_pose",), [0.0, 0.0]), "home_pose: expected 3 or 6 numbers"),
    ],
)
def test_bad_point_robot_file(tmp_path: Path, mutate: Any, message: str) -> None:
    d = point_base()
    mutate(d)
    expect_error(tmp_path, d, message)


def test_malformed_toml(tmp_path: Path) -> None:
    path = tmp_path / "r8.toml"
    path.write_text('name = "R8"\n[platform\nkind = "rigid"\n', encoding="utf-8")
    with pytest.raises(InvalidConfigError, match=r"r8\.toml: malformed TOML: .*line 2"):
        Robot.from_toml(path)
    path.write_text('name = "R8"\nname = "again"\n', encoding="utf-8")
    with pytest.raises(InvalidConfigError, match=r"r8\.toml: malformed TOML"):
        Robot.from_toml(path)
    path.write_bytes(b'name = "\xff"\n')
    with pytest.raises(InvalidConfigError, match=r"r8\.toml: not UTF-8"):
        Robot.from_toml(path)
    with pytest.raises(InvalidConfigError, match="<string>: malformed TOML"):
        Robot.from_toml_string("= 1")


def test_missing_and_unreadable_files(tmp_path: Path) -> None:
    missing = tmp_path / "nope.toml"
    with pytest.raises(InvalidConfigError, match=r"nope\.toml: robot file not found"):
        Robot.from_toml(missing)
    with pytest.raises(InvalidConfigError, match="cannot read robot file"):
        Robot.from_toml(tmp_path)  # a directory
    with pytest.raises(InvalidConfigError, match="expected a table at the top level"):
        Robot.from_dict([1, 2, 3])  # type: ignore[arg-type]


def test_from_dict_accepts_numpy_arrays_and_tuples() -> None:
    d = base()
    d["cables"][0]["exit_point"] = np.array([-2.0, -2.0, 3.0])
    d["cables"][1]["exit_point"] = (2.0, -2.0, 3.0)
    d["platform"]["inertia"] = np.diag([0.02, 0.02, 0.03])
    robot = Robot.from_dict(d)
    assert Robot.from_dict(base()) == robot
    d["cables"][2]["exit_point"] = np.array([1, 2, 3], dtype=bool)
    with pytest.raises(InvalidConfigError, match=r"<dict>: cables\[2\].exit_point: expected 3"):
        Robot.from_dict(d)


def test_private_caches_are_not_copied() -> None:
    robot = Robot.from_toml(EXAMPLES / "r8.toml")
    _ = robot.exit_points
    robot.__dict__["_native"] = object()  # e.g. a cached, unpicklable core object
    for clone in (pickle.loads(pickle.dumps(robot)), copy.deepcopy(robot), copy.copy(robot)):
        assert clone == robot
        assert "_native" not in clone.__dict__
        assert np.array_equal(clone.exit_points, robot.exit_points)
