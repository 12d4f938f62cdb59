"""The JSON Schema of the robot file (docs/robot-file.md#json-schema) against the loader.

Every bundled robot validates; every broken variant built here from a bundled file is rejected
by the loader (checked first, so a variant the loader accepts fails the test) and by the schema.
The loader's checks the schema cannot express are listed, and each is shown to be the loader's
alone, so the list in the docs stays true.
"""

from __future__ import annotations

import copy
import json
import math
from collections.abc import Callable
from importlib import resources
from typing import Any

import pytest
from cdpr_fast.errors import InvalidConfigError
from cdpr_fast.examples import names, text
from cdpr_fast.robot import Robot, json_schema

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

jsonschema = pytest.importorskip("jsonschema")

Data = dict[str, Any]


@pytest.fixture(scope="module")
def validator() -> Any:
    schema = json_schema()
    jsonschema.Draft7Validator.check_schema(schema)
    return jsonschema.Draft7Validator(schema)


def bundled(name: str) -> Data:
    data: Data = tomllib.loads(text(name))
    return data


def test_schema_is_the_packaged_file() -> None:
    raw = resources.files("cdpr_fast").joinpath("robot.schema.json").read_text("utf-8")
    assert json.loads(raw) == json_schema()
    assert json_schema()["$schema"] == "http://json-schema.org/draft-07/schema#"


@pytest.mark.parametrize("name", names())
def test_every_bundled_robot_validates(validator: Any, name: str) -> None:
    data = bundled(name)
    assert list(validator.iter_errors(data)) == []
    # and what the package writes validates too
    written = tomllib.loads(Robot.from_dict(data).to_toml_string())
    assert list(validator.iter_errors(written)) == []


def _set(path: str, value: Any) -> Callable[[Data], None]:
    def edit(d: Data) -> None:
        *parents, last = path.split(".")
        node: Any = d
        for key in parents:
            node = node[int(key)] if key.isdigit() else node[key]
        if isinstance(node, list):
            node[int(last)] = value
        else:
            node[last] = value

    return edit


def _drop(path: str) -> Callable[[Data], None]:
    def edit(d: Data) -> None:
        *parents, last = path.split(".")
        node: Any = d
        for key in parents:
            node = node[int(key)] if key.isdigit() else node[key]
        del node[last]

    return edit


def _drop_everywhere(key: str) -> Callable[[Data], None]:
    def edit(d: Data) -> None:
        d.get("cable_defaults", {}).pop(key, None)
        for cable in d["cables"]:
            cable.pop(key, None)

    return edit


def _both(path: str, **values: Any) -> Callable[[Data], None]:
    def edit(d: Data) -> None:
        _, index = path.split(".")
        d["cables"][int(index)].update(values)

    return edit


def _ea_nowhere(d: Data) -> None:
    for table in (d.get("cable_defaults", {}), *d["cables"]):
        for key in ("axial_stiffness", "youngs_modulus", "diameter", "area"):
            table.pop(key, None)


# (bundled robot, what is broken, the edit)
BROKEN: list[tuple[str, str, Callable[[Data], None]]] = [
    ("r8", "missing name", _drop("name")),
    ("r8", "blank name", _set("name", "  ")),
    ("r8", "name not a string", _set("name", 8)),
    ("r8", "missing platform", _drop("platform")),
    ("r8", "missing cables", _drop("cables")),
    ("r8", "cables is a table", _set("cables", {"name": "c1"})),
    ("r8", "no cables", _set("cables", [])),
    ("r8", "unknown top-level key", _set("gravityy", 9.81)),
    ("r8", "unknown platform key", _set("platform.inertia_tensor", 1.0)),
    ("r8", "unknown cable key", _set("cables.0.pulley", 0.05)),
    ("r8", "unknown cable_defaults key", _set("cable_defaults.stiffness", 1.0)),
    ("r8", "name in cable_defaults", _set("cable_defaults.name", "c")),
    ("r8", "negative gravity", _set("gravity", -9.81)),
    ("r8", "gravity a string", _set("gravity", "9.81")),
    ("r8", "home_pose of 5 numbers", _set("home_pose", [0.0, 0.0, 1.0, 0.0, 0.0])),
    ("r8", "home_pose of 3 numbers (rigid)", _set("home_pose", [0.0, 0.0, 1.0])),
    ("r8", "home_pose with a string", _set("home_pose", [0, 0, "1", 0, 0, 0])),
    ("r8", "missing platform kind", _drop("platform.kind")),
    ("r8", "unknown platform kind", _set("platform.kind", "flexible")),
    ("r8", "missing mass", _drop("platform.mass")),
    ("r8", "negative mass", _set("platform.mass", -10.0)),
    ("r8", "zero mass", _set("platform.mass", 0.0)),
    ("r8", "mass a string", _set("platform.mass", "10")),
    ("r8", "mass a boolean", _set("platform.mass", True)),
    ("r8", "centre of mass of 2 numbers", _set("platform.center_of_mass", [0.0, 0.0])),
    ("r8", "rigid without inertia", _drop("platform.inertia")),
    ("r8", "inertia 2 x 3", _set("platform.inertia", [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])),
    ("r8", "inertia flat", _set("platform.inertia", [1.0, 1.0, 1.0])),
    ("r8", "exit point of 2 numbers", _set("cables.0.exit_point", [1.0, 2.0])),
    ("r8", "exit point with a boolean", _set("cables.0.exit_point", [1.0, 2.0, True])),
    ("r8", "cable without exit point", _drop("cables.3.exit_point")),
    ("r8", "rigid cable without attachment", _drop("cables.2.attachment")),
    ("r8", "attachment a number", _set("cables.2.attachment", 0.1)),
    ("r8", "cable name empty", _set("cables.1.name", "")),
    ("r8", "cable not a table", _set("cables.1", [1.0, 2.0, 3.0])),
    ("r8", "no linear density", _drop_everywhere("linear_density")),
    ("r8", "negative linear density", _set("cable_defaults.linear_density", -0.1)),
    ("r8", "negative linear density of one cable", _set("cables.4.linear_density", -0.1)),
    ("r8", "zero axial stiffness", _set("cables.0.axial_stiffness", 0.0)),
    ("r8", "no axial stiffness", _ea_nowhere),
    ("r8", "negative tension_min", _set("cable_defaults.tension_min", -1.0)),
    ("r8", "zero tension_max", _set("cables.5.tension_max", 0.0)),
    ("r8", "tension_max a string", _set("cables.5.tension_max", "inf")),
    ("r8", "axial stiffness and youngs_modulus", _set("cable_defaults.youngs_modulus", 2e11)),
    ("r8", "youngs_modulus without a section", _set("cables.0.youngs_modulus", 2e11)),
    ("r8", "a section without youngs_modulus", _set("cables.0.diameter", 0.004)),
    ("cogiro", "diameter and area", _set("cable_defaults.diameter", 0.004)),
    ("cogiro", "axial_stiffness and area", _set("cable_defaults.axial_stiffness", 8e5)),
    ("cogiro", "negative area", _set("cable_defaults.area", -8e-6)),
    ("cogiro", "zero youngs_modulus", _set("cable_defaults.youngs_modulus", 0.0)),
    (
        "cogiro",
        "a cable's own axial stiffness and area",
        _both("cables.2", axial_stiffness=8e5, area=8e-6),
    ),
    ("camera4", "point platform with inertia", _set("platform.inertia", [[1, 0, 0]] * 3)),
    ("camera4", "point platform with a centre of mass", _set("platform.center_of_mass", [0, 0, 1])),
    ("camera4", "point platform with an attachment", _set("cables.0.attachment", [0.1, 0, 0])),
    ("camera4", "point platform attachment default", _set("cable_defaults.attachment", [0, 0, 1])),
    ("camera4", "point home_pose rotated", _set("home_pose", [0.0, 0.0, 8.0, 0.0, 0.0, 0.1])),
    ("camera4", "point home_pose of 4 numbers", _set("home_pose", [0.0, 0.0, 8.0, 0.0])),
    ("fc8", "no exit point anywhere", _drop("cables.7.exit_point")),
]


@pytest.mark.parametrize(("name", "what", "edit"), BROKEN, ids=[b[1] for b in BROKEN])
def test_schema_rejects_what_the_loader_rejects(
    validator: Any, name: str, what: str, edit: Callable[[Data], None]
) -> None:
    data = copy.deepcopy(bundled(name))
    edit(data)
    with pytest.raises(InvalidConfigError):
        Robot.from_dict(data, source=what)
    assert list(validator.iter_errors(data)), f"the schema accepts: {what}"


def _swap_inertia_entry(d: Data) -> None:
    d["platform"]["inertia"][0][1] = 0.05  # [1][0] stays 0: not symmetric


def _duplicate_name(d: Data) -> None:
    d["cables"][1]["name"] = d["cables"][0]["name"]


# Checks across values (docs/robot-file.md#what-the-schema-cannot-check): the loader's alone.
LOADER_ONLY: list[tuple[str, str, Callable[[Data], None]]] = [
    ("r8", "tension_max <= tension_min", _set("cables.0.tension_max", 0.5)),
    ("r8", "duplicate cable names", _duplicate_name),
    ("r8", "inertia not symmetric", _swap_inertia_entry),
    ("r8", "inertia not positive definite", _set("platform.inertia.2", [0.0, 0.0, -0.15])),
    ("r8", "a non-finite mass", _set("platform.mass", math.inf)),
    ("r8", "a NaN exit point", _set("cables.0.exit_point", [math.nan, 0.0, 3.0])),
    ("r8", "an integer too large for a float", _set("platform.mass", 10**400)),
]


@pytest.mark.parametrize(("name", "what", "edit"), LOADER_ONLY, ids=[b[1] for b in LOADER_ONLY])
def test_loader_checks_the_schema_cannot_express(
    validator: Any, name: str, what: str, edit: Callable[[Data], None]
) -> None:
    data = copy.deepcopy(bundled(name))
    edit(data)
    with pytest.raises(InvalidConfigError):
        Robot.from_dict(data, source=what)
    assert list(validator.iter_errors(data)) == []


@pytest.mark.parametrize("name", names())
def test_written_file_round_trips_exactly(name: str) -> None:
    # to_toml_string writes each value with tomli_w: the round trip must stay exact
    robot = Robot.example(name)
    assert Robot.from_toml_string(robot.to_toml_string()) == robot
    odd = robot.replace(name='R "8"\t\\ \u00e9\x01', gravity=9.80665 + 1e-15)
    again = Robot.from_toml_string(odd.to_toml_string())
    assert again == odd
    assert again.name == odd.name and again.gravity == odd.gravity
