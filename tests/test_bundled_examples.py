"""The example robots ship inside the package and load by name from any directory."""

from __future__ import annotations

import json
import subprocess
import sys
from importlib import resources
from pathlib import Path

import cdpr_fast
import pytest
import tomllib
from cdpr_fast import InvalidConfigError, InvalidInputError, Robot, examples
from cdpr_fast.cli import main

ROOT = Path(__file__).resolve().parents[1]
TOP = ROOT / "examples"
BUNDLED = ROOT / "python" / "cdpr_fast" / "examples"
"""maturin packages everything under python-source = "python" (pyproject.toml)."""


def test_names_are_the_top_level_robot_files() -> None:
    assert examples.names() == sorted(p.stem for p in TOP.glob("*.toml"))
    assert examples.names() == ["camera4", "cogiro", "fc8", "r8"]


@pytest.mark.parametrize("name", ["camera4", "cogiro", "fc8", "r8"])
def test_bundled_file_is_identical_to_the_top_level_one(name: str) -> None:
    assert (BUNDLED / f"{name}.toml").read_bytes() == (TOP / f"{name}.toml").read_bytes()
    # importlib.resources finds it inside the imported package (not through the repository)
    found = resources.files("cdpr_fast.examples").joinpath(f"{name}.toml")
    assert Path(str(found)).resolve().parent == Path(cdpr_fast.__file__).resolve().parent / (
        "examples"
    )
    assert found.read_text(encoding="utf-8") == (TOP / f"{name}.toml").read_text(encoding="utf-8")


@pytest.mark.parametrize("name", ["camera4", "cogiro", "fc8", "r8"])
def test_example_equals_the_file(name: str) -> None:
    assert Robot.example(name) == Robot.from_toml(TOP / f"{name}.toml")
    assert Robot.example(name.upper()) == Robot.example(f"{name}.toml")


def test_unknown_example_lists_the_bundled_ones() -> None:
    with pytest.raises(InvalidInputError, match="bundled: camera4, cogiro, fc8, r8") as err:
        Robot.example("cogiro2")
    assert err.value.field == "name"


def test_load_prefers_an_existing_file(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert Robot.load("r8") == Robot.example("r8")
    Path("r8").write_text(Robot.example("cogiro").to_toml_string(), encoding="utf-8")
    assert Robot.load("r8").name == "CoGiRo"
    with pytest.raises(InvalidConfigError, match="or a bundled robot: camera4"):
        Robot.load("missing.toml")


def test_cli_takes_a_bundled_name_outside_the_repository(tmp_path) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "cdpr_fast", "statics", "cogiro", "--json"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        check=False,
        env={"PYTHONPATH": str(Path(cdpr_fast.__file__).resolve().parents[1])},
    )
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert data["robot"] == "CoGiRo"


def test_cli_lists_the_examples(capsys) -> None:
    assert main(["examples", "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)["examples"]
    assert [e["name"] for e in listed] == examples.names()
    cogiro = next(e for e in listed if e["name"] == "cogiro")
    assert cogiro == {
        "name": "cogiro",
        "robot": "CoGiRo",
        "cables": 8,
        "platform": "rigid",
        "mass": tomllib.loads((TOP / "cogiro.toml").read_text())["platform"]["mass"],
    }
