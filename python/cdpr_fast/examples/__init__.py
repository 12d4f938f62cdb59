"""The example robots bundled with the package (TOML robot files, docs/robot-file.md).

They ship inside the wheel, so ``Robot.example("cogiro")`` and ``cdpr-fast statics cogiro`` work
from any directory after ``pip install``. The files are read with :mod:`importlib.resources`;
the repository's top-level ``examples/`` directory holds identical copies for the README (a test
keeps them identical).

=========== ==================================================================
name        robot
=========== ==================================================================
``camera4`` a suspended point-mass camera under 4 cables
``cogiro``  CoGiRo, a large suspended robot with 8 cables (docs/examples.md#cogiro)
``fc8``     a fully constrained robot with 8 cables
``r8``      R8, a small suspended robot with 8 cables (docs/examples.md#r8)
=========== ==================================================================
"""

from __future__ import annotations

from importlib import resources

from ..errors import InvalidInputError

__all__ = ["names", "text"]

SUFFIX = ".toml"


def names() -> list[str]:
    """Names of the bundled robots, sorted (``"camera4"``, ``"cogiro"``, ...)."""
    root = resources.files(__name__)
    return sorted(
        entry.name[: -len(SUFFIX)]
        for entry in root.iterdir()
        if entry.name.endswith(SUFFIX) and entry.is_file()
    )


def text(name: str) -> str:
    """The TOML text of the bundled robot ``name``.

    Parameters
    ----------
    name : str
        One of :func:`names` (case-insensitive; a trailing ``.toml`` is accepted).

    Returns
    -------
    str

    Raises
    ------
    InvalidInputError
        If no bundled robot has that name (``field`` is ``"name"``; the message lists them).
    """
    if not isinstance(name, str):
        raise InvalidInputError.of("name", f"expected a str, got {type(name).__name__}")
    key = name.lower().removesuffix(SUFFIX)
    available = names()
    if key not in available:
        raise InvalidInputError.of(
            "name", f"no bundled robot named {name!r} (bundled: {', '.join(available)})"
        )
    return resources.files(__name__).joinpath(key + SUFFIX).read_text(encoding="utf-8")
