"""Shared fixtures: the example robots of ``examples/*.toml`` and their home-pose statics.

Robots are frozen and statics results are not modified by the code under test, so both are
built once per session. A test that needs a robot by name (parametrised over the examples) takes
``robots[name]`` and ``home_statics[name]``.
"""

from __future__ import annotations

import signal
from collections.abc import Iterator
from pathlib import Path

import pytest
from cdpr_fast import statics as S
from cdpr_fast.robot import Robot

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
"""The repository's example robot files."""


def _example(name: str) -> Robot:
    return Robot.from_toml(EXAMPLES / f"{name}.toml")


@pytest.fixture(scope="session")
def r8() -> Robot:
    """R8 (``examples/r8.toml``): small suspended robot, 8 cables, rigid 10 kg platform."""
    return _example("r8")


@pytest.fixture(scope="session")
def cogiro() -> Robot:
    """CoGiRo (``examples/cogiro.toml``): large suspended robot, 8 cables, rigid platform."""
    return _example("cogiro")


@pytest.fixture(scope="session")
def fc8() -> Robot:
    """FC8 (``examples/fc8.toml``): fully constrained, 8 cables, rigid 5 kg platform."""
    return _example("fc8")


@pytest.fixture(scope="session")
def camera4() -> Robot:
    """Camera4 (``examples/camera4.toml``): suspended point-mass camera under 4 cables."""
    return _example("camera4")


@pytest.fixture(scope="session")
def robots(r8: Robot, cogiro: Robot, fc8: Robot, camera4: Robot) -> dict[str, Robot]:
    """The four example robots by file stem: ``r8``, ``cogiro``, ``fc8``, ``camera4``."""
    return {"r8": r8, "cogiro": cogiro, "fc8": fc8, "camera4": camera4}


@pytest.fixture(scope="session")
def home_statics(robots: dict[str, Robot]) -> dict[str, S.StaticsResult]:
    """Catenary inverse statics of each example robot at its home pose, by file stem."""
    return {name: S.inverse_statics(robot, robot.home_pose) for name, robot in robots.items()}


@pytest.fixture
def default_sigint() -> Iterator[None]:
    """Python's own Ctrl-C handler for the test, whatever the test runner inherited.

    A test suite started in the background of a non-interactive shell inherits SIGINT
    ignored, and Python then installs no handler: a test that sends itself SIGINT would see
    nothing happen. The tests of Ctrl-C need the handler an interactive user has.
    """
    previous = signal.getsignal(signal.SIGINT)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous if previous is not None else signal.SIG_DFL)
