"""Robot descriptions: cables, platform and the TOML robot file (docs/conventions.md).

A robot is described once, validated on construction and then frozen:

* :class:`Cable`: exit point ``A`` (world frame), attachment ``b`` (platform frame), axial
  rigidity ``EA`` [N], mass per unstrained length ``ρ`` [kg/m] and tension bounds [N].
* :class:`Platform`: a rigid body (6 DOF: mass, centre of mass, inertia about the COM) or a point
  mass (3 DOF: mass only).
* :class:`Robot`: a name, the platform, the cables, gravity ``g`` [m/s²] along −z and an
  optional home pose.

Robot files are TOML (read with :meth:`Robot.from_toml`, written with :meth:`Robot.to_toml`)::

    name = "R8"
    gravity = 9.81                      # optional, m/s², along -z
    home_pose = [0, 0, 1, 0, 0, 0]      # optional, [x, y, z] m and rotation vector [rad]
    [platform]
    kind = "rigid"                      # "rigid" (6 DOF) or "point" (3 DOF point mass)
    mass = 10.0                         # kg
    center_of_mass = [0.0, 0.0, 0.0]    # m, platform frame (rigid only; default zeros)
    inertia = [[0.15, 0, 0], [0, 0.15, 0], [0, 0, 0.15]]  # kg m², about the COM (rigid only)
    [cable_defaults]                    # any cable field except name; a cable's own value wins
    axial_stiffness = 1.0e5             # EA, N (or youngs_modulus [Pa] with diameter or area)
    linear_density = 0.1                # kg per unstrained metre
    tension_min = 1.0                   # N (default 1.0)
    tension_max = 1.0e4                 # N (default inf)
    [[cables]]
    name = "c1"                         # optional, default "c<k>" (k = 1, 2, ... by position)
    exit_point = [-2.0, -1.8, 3.0]      # m, world frame
    attachment = [-0.15, -0.15, 0.15]   # m, platform frame (omit for a point platform)

The file format is also a JSON Schema shipped in the package (:func:`json_schema`,
docs/robot-file.md#json-schema), for editors. Unknown keys are errors. Every error in a
description is an :class:`~cdpr_fast.errors.InvalidConfigError` whose message names the file,
the table and the field, e.g.
``r8.toml: cables[3].exit_point: expected 3 numbers, got [1.0, 2.0]`` (cable indices start at 0,
in file order). Booleans are not numbers (``mass = true`` is refused). An argument
of the wrong kind (a path that is not a ``str`` or ``os.PathLike``, TOML text that is neither
``str`` nor UTF-8 ``bytes``) is an :class:`~cdpr_fast.errors.InvalidInputError` naming it.
"""

from __future__ import annotations

import dataclasses
import difflib
import json
import math
import os
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, field
from functools import cached_property
from importlib import resources
from pathlib import Path
from typing import Any, BinaryIO, Literal, TypeVar

import numpy as np
import tomli_w
from numpy.typing import NDArray

from .errors import InvalidConfigError, InvalidInputError
from .files import path_argument, write_whole
from .pose import Pose

__all__ = [
    "DEFAULT_GRAVITY",
    "SCHEMA_RESOURCE",
    "Cable",
    "Platform",
    "PlatformKind",
    "Robot",
    "json_schema",
]

FloatArray = NDArray[np.float64]
PlatformKind = Literal["rigid", "point"]

DEFAULT_GRAVITY = 9.81
"""Default gravitational acceleration [m/s²], along −z."""

DEFAULT_TENSION_MIN = 1.0
"""Default lower tension bound of a cable [N]."""

SYMMETRY_RTOL = 1e-9
"""Relative tolerance of the checks of a platform inertia ``I``, relative to ``max|I|``.

``max|I − Iᵀ|`` must not exceed it (then ``I`` is symmetrised) and the smallest eigenvalue must
exceed it: a rigid platform's inertia is symmetric positive definite.
"""


SCHEMA_RESOURCE = "robot.schema.json"
"""File name of the robot file's JSON Schema in the package (``cdpr_fast/robot.schema.json``)."""


def json_schema() -> dict[str, Any]:
    """The JSON Schema (draft-07) of the robot file, as shipped in the package.

    The schema checks the structure the loader checks (tables, required and unknown keys, types,
    shapes, signs, the platform kind and the axial stiffness specification); the loader's checks
    across values that JSON Schema cannot express are listed in
    docs/robot-file.md#what-the-schema-cannot-check.

    Returns
    -------
    dict
        The parsed schema; its file is ``importlib.resources.files("cdpr_fast") /
        "robot.schema.json"``.
    """
    text = resources.files(__package__ or "cdpr_fast").joinpath(SCHEMA_RESOURCE).read_text("utf-8")
    schema: dict[str, Any] = json.loads(text)
    return schema


# ---------------------------------------------------------------------------------------------
# Field validation, done by the dataclasses only. Validators raise _FieldProblem(field, detail);
# the dataclasses turn it into "Cable 'c1': exit_point: ...", or, while the file loader builds
# them, let it through for the loader to name the file, table and field:
# "r8.toml: cables[0].exit_point: ...".
# ---------------------------------------------------------------------------------------------


class _FieldProblem(Exception):
    """A field value is invalid (internal; never escapes this module).

    ``cable`` is the index of the cable in a robot whose field ``field`` is at fault (None for a
    field of the object being validated); ``also`` names other fields of the same object whose
    values the problem involves (e.g. ``tension_min`` for ``tension_max <= tension_min``).
    """

    def __init__(
        self, field: str, detail: str, *, cable: int | None = None, also: tuple[str, ...] = ()
    ) -> None:
        super().__init__(f"{field}: {detail}")
        self.field = field
        self.detail = detail
        self.cable = cable
        self.also = also

    @property
    def path(self) -> str:
        """The field as named in messages, e.g. ``cables[3].name``."""
        return self.field if self.cable is None else f"cables[{self.cable}].{self.field}"


def _show(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, (bool, np.bool_)
    )


def _number(name: str, value: object, *, allow_inf: bool = False) -> float:
    if not _is_number(value):
        raise _FieldProblem(name, f"expected a number, got {_show(value)}")
    try:
        x = float(value)  # type: ignore[arg-type]
    except OverflowError:
        raise _FieldProblem(name, f"number too large: {_show(value)}") from None
    if math.isnan(x) or (math.isinf(x) and not allow_inf):
        raise _FieldProblem(name, f"expected a finite number, got {x}")
    return x + 0.0  # -0.0 -> 0.0


def _positive(name: str, value: object) -> float:
    x = _number(name, value)
    if not x > 0.0:
        raise _FieldProblem(name, f"must be > 0, got {x}")
    return x


def _nonnegative(name: str, value: object) -> float:
    x = _number(name, value)
    if x < 0.0:
        raise _FieldProblem(name, f"must be >= 0, got {x}")
    return x


def _upper_bound(name: str, value: object) -> float:
    x = _number(name, value, allow_inf=True)
    if not x > 0.0:
        raise _FieldProblem(name, f"must be > 0 (inf allowed), got {x}")
    return x


def _as_list(value: object) -> list[Any] | None:
    if isinstance(value, np.ndarray):
        return list(value.tolist()) if value.ndim >= 1 else None
    if isinstance(value, (list, tuple)):
        return list(value)
    return None


def _readonly(values: list[float] | list[list[float]]) -> FloatArray:
    arr = np.array(values, dtype=np.float64) + 0.0
    arr.setflags(write=False)
    return arr


def _vector(name: str, value: object, n: int = 3) -> FloatArray:
    items = _as_list(value)
    if items is None or len(items) != n or not all(_is_number(v) for v in items):
        shown = items if items is not None else value
        raise _FieldProblem(name, f"expected {n} numbers, got {_show(shown)}")
    try:
        floats = [float(v) for v in items]
    except OverflowError:
        raise _FieldProblem(name, f"number too large in {_show(items)}") from None
    if not all(math.isfinite(v) for v in floats):
        raise _FieldProblem(name, f"expected finite numbers, got {floats}")
    return _readonly(floats)


def _matrix3(name: str, value: object) -> FloatArray:
    rows = _as_list(value)
    parsed = [_as_list(r) for r in rows] if rows is not None and len(rows) == 3 else None
    if parsed is None or not all(
        r is not None and len(r) == 3 and all(_is_number(v) for v in r) for r in parsed
    ):
        shown = rows if rows is not None else value
        raise _FieldProblem(name, f"expected a 3×3 array of numbers (3 rows of 3), got {shown!r}")
    try:
        floats = [[float(v) for v in r] for r in parsed if r is not None]
    except OverflowError:
        raise _FieldProblem(name, f"number too large in {_show(rows)}") from None
    if not all(math.isfinite(v) for r in floats for v in r):
        raise _FieldProblem(name, f"expected finite numbers, got {floats}")
    return _readonly(floats)


def _text(name: str, value: object) -> str:
    if not isinstance(value, str):
        raise _FieldProblem(name, f"expected a string, got {_show(value)}")
    if not value.strip():
        raise _FieldProblem(name, "must not be empty")
    return value


_LOADING: ContextVar[bool] = ContextVar("_LOADING", default=False)
"""True while the file loader builds the dataclasses (it names the location of a problem)."""


@contextmanager
def _config_errors(owner: str) -> Iterator[None]:
    """Turn a _FieldProblem raised by a dataclass validator into an InvalidConfigError.

    While the file loader builds the dataclasses, the problem goes through unchanged: the loader
    knows which file, table and key the value came from.
    """
    try:
        yield
    except _FieldProblem as problem:
        if _LOADING.get():
            raise
        raise InvalidConfigError(f"{owner}: {problem.path}: {problem.detail}") from None


def _arrays_equal(a: object, b: object) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (
            isinstance(a, np.ndarray) and isinstance(b, np.ndarray) and bool(np.array_equal(a, b))
        )
    return bool(a == b)


_R = TypeVar("_R", bound="_Record")


class _Record:
    """Field-by-field equality (arrays by value), hashing and validated copies.

    Shared by the frozen description dataclasses.
    """

    def __eq__(self, other: object) -> bool:
        if type(other) is not type(self):
            return NotImplemented
        return all(
            _arrays_equal(getattr(self, f.name), getattr(other, f.name))
            for f in dataclasses.fields(self)  # type: ignore[arg-type]
        )

    def __hash__(self) -> int:
        parts: list[object] = []
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            v = getattr(self, f.name)
            parts.append((v.shape, v.tobytes()) if isinstance(v, np.ndarray) else v)
        return hash((type(self).__name__, *parts))

    def replace(self: _R, **changes: Any) -> _R:
        """Return a copy with some fields changed (validated again).

        Parameters
        ----------
        **changes
            New field values, by field name.

        Returns
        -------
        The same type, validated.
        """
        return dataclasses.replace(self, **changes)  # type: ignore[type-var]


# ---------------------------------------------------------------------------------------------
# Cable
# ---------------------------------------------------------------------------------------------


def _zeros3() -> FloatArray:
    return _readonly([0.0, 0.0, 0.0])


def _check_tension_bounds(tension_min: float, tension_max: float) -> None:
    if not tension_max > tension_min:
        raise _FieldProblem(
            "tension_max",
            f"must be > tension_min = {tension_min}, got {tension_max}",
            also=("tension_min",),
        )


_CABLE_CHECKS: dict[str, Callable[[str, object], object]] = {
    "name": _text,
    "exit_point": _vector,
    "attachment": _vector,
    "axial_stiffness": _positive,
    "linear_density": _nonnegative,
    "tension_min": _nonnegative,
    "tension_max": _upper_bound,
}
"""The check of each :class:`Cable` field."""


@dataclass(frozen=True, kw_only=True, eq=False)
class Cable(_Record):
    """One cable: geometry, elasticity, weight and tension bounds.

    Parameters
    ----------
    name : str
        Unique name of the cable within its robot.
    exit_point : array_like, shape (3,)
        Exit point ``A`` (pulley), world frame [m].
    attachment : array_like, shape (3,), optional
        Attachment point ``b`` on the platform, platform frame [m]. Default zeros; must be zero
        for a point-mass platform.
    axial_stiffness : float
        Axial rigidity ``EA`` [N], > 0. (A robot file may give ``youngs_modulus`` [Pa] with
        ``diameter`` [m] or ``area`` [m²] instead.)
    linear_density : float
        Mass per *unstrained* length ``ρ`` [kg/m], >= 0 (0: massless cable).
    tension_min : float, optional
        Lowest admissible tension [N], >= 0. Default 1.0.
    tension_max : float, optional
        Highest admissible tension [N], > ``tension_min``; may be ``inf`` (the default).

    Raises
    ------
    InvalidConfigError
        If a field is missing its shape, is not finite (``tension_max`` may be inf) or is
        non-physical. Booleans are not numbers.

    Notes
    -----
    Vectors are stored as read-only float64 arrays, scalars as Python floats. Cables compare
    equal field by field and are hashable.
    """

    name: str
    exit_point: FloatArray
    attachment: FloatArray = field(default_factory=_zeros3)
    axial_stiffness: float
    linear_density: float
    tension_min: float = DEFAULT_TENSION_MIN
    tension_max: float = math.inf

    def __post_init__(self) -> None:
        owner = f"Cable {self.name!r}" if isinstance(self.name, str) else "Cable"
        with _config_errors(owner):
            for f in dataclasses.fields(self):
                value = _CABLE_CHECKS[f.name](f.name, getattr(self, f.name))
                object.__setattr__(self, f.name, value)
            _check_tension_bounds(self.tension_min, self.tension_max)


# ---------------------------------------------------------------------------------------------
# Platform
# ---------------------------------------------------------------------------------------------


def _check_platform(
    kind: object, mass: object, center_of_mass: object, inertia: object
) -> tuple[PlatformKind, float, FloatArray, FloatArray | None]:
    if kind not in ("rigid", "point"):
        raise _FieldProblem("kind", f"expected 'rigid' or 'point', got {_show(kind)}")
    m = _positive("mass", mass)
    com = _vector("center_of_mass", center_of_mass)
    if kind == "point":
        if np.any(com != 0.0):
            raise _FieldProblem(
                "center_of_mass", f"must be omitted (or zero) for a point platform, got {com}"
            )
        if inertia is not None:
            raise _FieldProblem("inertia", "not allowed for a point platform (a point mass)")
        return "point", m, com, None
    if inertia is None:
        raise _FieldProblem("inertia", "required for a rigid platform")
    inertia_matrix = _matrix3("inertia", inertia)
    scale = float(np.max(np.abs(inertia_matrix)))
    asym = float(np.max(np.abs(inertia_matrix - inertia_matrix.T)))
    if asym > SYMMETRY_RTOL * scale:
        raise _FieldProblem(
            "inertia", f"not symmetric: max|I − Iᵀ| = {asym:.3g}, got {inertia_matrix.tolist()}"
        )
    sym = _readonly((0.5 * (inertia_matrix + inertia_matrix.T)).tolist())
    eig = np.linalg.eigvalsh(sym)
    smallest = float(eig[0]) + 0.0
    if smallest < -SYMMETRY_RTOL * scale:
        raise _FieldProblem(
            "inertia",
            f"not positive semidefinite: smallest eigenvalue {smallest:.6g} < 0 "
            f"(eigenvalues {eig.tolist()}), got {sym.tolist()}",
        )
    if not smallest > SYMMETRY_RTOL * scale:
        raise _FieldProblem(
            "inertia",
            f"singular (not positive definite): smallest eigenvalue {smallest:.6g} "
            f"<= {SYMMETRY_RTOL:g} × max|I| (eigenvalues {eig.tolist()}), got {sym.tolist()}; a "
            "rigid platform needs every principal moment of inertia > 0 (for a body without "
            'rotational inertia use kind = "point")',
        )
    return "rigid", m, com, sym


@dataclass(frozen=True, kw_only=True, eq=False)
class Platform(_Record):
    """The moving platform: a rigid body (6 DOF) or a point mass (3 DOF).

    Parameters
    ----------
    kind : {"rigid", "point"}
        ``"rigid"``: a rigid body with pose (position, rotation), 6 DOF. ``"point"``: a point mass
        at the reference point, 3 DOF (cables attach at the point).
    mass : float
        Mass ``m_p`` [kg], > 0.
    center_of_mass : array_like, shape (3,), optional
        Centre of mass ``c_p``, platform frame [m] (rigid only). Default zeros.
    inertia : array_like, shape (3, 3)
        Inertia tensor about the centre of mass, platform frame axes [kg m²]; symmetric (to a
        relative 1e-9, then symmetrised) and positive definite (smallest eigenvalue > 1e-9 ×
        ``max|I|``: a zero or singular inertia is rejected, as the dynamics need the inverse of
        the platform mass matrix). Required for a rigid platform, must be omitted (None) for a
        point platform (a point mass has no rotational inertia).

    Raises
    ------
    InvalidConfigError
        If a field has the wrong type or shape, is not finite or is non-physical (e.g. an
        inertia that is not symmetric positive definite: the message gives its smallest
        eigenvalue). Booleans are not numbers.
    """

    kind: PlatformKind
    mass: float
    center_of_mass: FloatArray = field(default_factory=_zeros3)
    inertia: FloatArray | None = None

    def __post_init__(self) -> None:
        with _config_errors("Platform"):
            values = _check_platform(self.kind, self.mass, self.center_of_mass, self.inertia)
        for name, value in zip(("kind", "mass", "center_of_mass", "inertia"), values, strict=True):
            object.__setattr__(self, name, value)

    @property
    def dof(self) -> int:
        """Degrees of freedom: 6 (rigid) or 3 (point)."""
        return 6 if self.kind == "rigid" else 3


# ---------------------------------------------------------------------------------------------
# Robot
# ---------------------------------------------------------------------------------------------


def _check_home_pose(kind: PlatformKind, value: object) -> Pose | None:
    if value is None:
        return None
    if isinstance(value, Pose):
        pose = value
    else:
        items = _as_list(value)
        sizes = (3, 6) if kind == "point" else (6,)
        if items is None or len(items) not in sizes:
            expected = "3 or 6" if kind == "point" else "6"
            raise _FieldProblem(
                "home_pose",
                f"expected {expected} numbers [x, y, z, rx, ry, rz], got {_show(value)}",
            )
        vec = _vector("home_pose", items, len(items))
        pose = Pose(position=vec[:3], rotation=vec[3:] if len(vec) == 6 else _zeros3())
    if kind == "point" and np.any(pose.rotation != 0.0):
        raise _FieldProblem(
            "home_pose", f"rotation must be zero for a point platform, got {pose.rotation}"
        )
    return pose


def _check_robot_cables(platform: Platform, cables: object) -> tuple[Cable, ...]:
    if isinstance(cables, Cable) or not isinstance(cables, Iterable):
        raise _FieldProblem("cables", f"expected a sequence of Cable, got {_show(cables)}")
    result = tuple(cables)
    if not result:
        raise _FieldProblem("cables", "at least one cable is required")
    seen: dict[str, int] = {}
    for i, cable in enumerate(result):
        if not isinstance(cable, Cable):
            raise _FieldProblem(f"cables[{i}]", f"expected a Cable, got {_show(cable)}")
        if cable.name in seen:
            raise _FieldProblem(
                "name",
                f"duplicate cable name {cable.name!r} (also cables[{seen[cable.name]}])",
                cable=i,
            )
        seen[cable.name] = i
        if platform.kind == "point" and np.any(cable.attachment != 0.0):
            raise _FieldProblem(
                "attachment",
                f"must be omitted (or zero) for a point platform, got {cable.attachment.tolist()}",
                cable=i,
            )
    return result


def _cable_array(cables: tuple[Cable, ...], attr: str) -> FloatArray:
    arr = np.array([getattr(c, attr) for c in cables], dtype=np.float64)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, kw_only=True, eq=False)
class Robot(_Record):
    """A cable-driven parallel robot: platform, cables and gravity.

    Parameters
    ----------
    name : str
        Name of the robot.
    platform : Platform
        The moving platform.
    cables : sequence of Cable
        At least one cable, unique names; stored as a tuple. For a point platform every
        attachment must be zero.
    gravity : float, optional
        Gravitational acceleration [m/s²], >= 0, along −z. Default 9.81.
    home_pose : Pose or array_like of shape (6,), optional
        A reference pose ``[x, y, z, rx, ry, rz]`` (m, rad), e.g. the centre of the workspace;
        3 numbers are accepted for a point platform, whose rotation must be zero. Default None.

    Raises
    ------
    InvalidConfigError
        If a field is invalid (the message names it).

    Notes
    -----
    Per-cable data are available as read-only arrays (:attr:`exit_points`,
    :attr:`axial_stiffness`, ...). Robots compare equal field by field and are hashable.
    """

    name: str
    platform: Platform
    cables: tuple[Cable, ...]
    gravity: float = DEFAULT_GRAVITY
    home_pose: Pose | None = None

    def __post_init__(self) -> None:
        owner = f"Robot {self.name!r}" if isinstance(self.name, str) else "Robot"
        with _config_errors(owner):
            _text("name", self.name)
            if not isinstance(self.platform, Platform):
                raise _FieldProblem("platform", f"expected a Platform, got {_show(self.platform)}")
            object.__setattr__(self, "cables", _check_robot_cables(self.platform, self.cables))
            gravity = _nonnegative("gravity", self.gravity)
            object.__setattr__(self, "gravity", gravity)
            home = _check_home_pose(self.platform.kind, self.home_pose)
            object.__setattr__(self, "home_pose", home)

    def __getstate__(self) -> dict[str, Any]:
        # Pickle and deepcopy only the fields: derived arrays are recomputed lazily, and private
        # caches (e.g. a native core robot stored under a "_" key) may not be picklable.
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    # -- derived data ------------------------------------------------------------------------

    @property
    def m(self) -> int:
        """Number of cables."""
        return len(self.cables)

    @property
    def dof(self) -> int:
        """Degrees of freedom of the platform: 6 (rigid) or 3 (point)."""
        return self.platform.dof

    @cached_property
    def cable_names(self) -> tuple[str, ...]:
        """Cable names, in order."""
        return tuple(c.name for c in self.cables)

    @cached_property
    def exit_points(self) -> FloatArray:
        """Exit points ``A_i``, world frame, shape (m, 3) [m]."""
        return _cable_array(self.cables, "exit_point")

    @cached_property
    def attachments(self) -> FloatArray:
        """Attachment points ``b_i``, platform frame, shape (m, 3) [m]."""
        return _cable_array(self.cables, "attachment")

    @cached_property
    def axial_stiffness(self) -> FloatArray:
        """Axial rigidities ``EA_i``, shape (m,) [N]."""
        return _cable_array(self.cables, "axial_stiffness")

    @cached_property
    def linear_density(self) -> FloatArray:
        """Masses per unstrained length ``ρ_i``, shape (m,) [kg/m]."""
        return _cable_array(self.cables, "linear_density")

    @cached_property
    def weight_per_length(self) -> FloatArray:
        """Weights per unstrained length ``w_i = ρ_i g``, shape (m,) [N/m]."""
        w = self.linear_density * self.gravity
        w.setflags(write=False)
        return w

    @cached_property
    def tension_min(self) -> FloatArray:
        """Lower tension bounds, shape (m,) [N]."""
        return _cable_array(self.cables, "tension_min")

    @cached_property
    def tension_max(self) -> FloatArray:
        """Upper tension bounds, shape (m,) [N] (may be inf)."""
        return _cable_array(self.cables, "tension_max")

    @property
    def weight(self) -> float:
        """Platform weight ``m_p g`` [N]."""
        return self.platform.mass * self.gravity

    def cable_index(self, name: str) -> int:
        """Position of the cable called ``name``.

        Parameters
        ----------
        name : str
            Cable name.

        Returns
        -------
        int

        Raises
        ------
        InvalidInputError
            If no cable has that name.
        """
        try:
            return self.cable_names.index(name)
        except ValueError:
            err = InvalidInputError(
                f"name: no cable named {name!r} in robot {self.name!r} "
                f"(cables: {', '.join(self.cable_names)})"
            )
            err.field = "name"
            raise err from None

    # -- modified copies ---------------------------------------------------------------------

    def with_cables(self, cables: Iterable[Cable]) -> Robot:
        """Return a copy with another set of cables.

        Parameters
        ----------
        cables : iterable of Cable
            The new cables.

        Returns
        -------
        Robot
        """
        return dataclasses.replace(self, cables=tuple(cables))

    def with_cable_properties(self, **changes: Any) -> Robot:
        """Return a copy with the same change applied to every cable.

        Parameters
        ----------
        **changes
            Cable field values, e.g. ``linear_density=0.0`` (massless cables) or
            ``axial_stiffness=2e5``. ``name`` cannot be changed this way.

        Returns
        -------
        Robot

        Raises
        ------
        InvalidInputError
            If a keyword is not a cable field (or is ``name``).
        """
        allowed = [f.name for f in dataclasses.fields(Cable) if f.name != "name"]
        for key in changes:
            if key not in allowed:
                err = InvalidInputError(
                    f"{key}: not a settable cable field (expected one of {', '.join(allowed)})"
                )
                err.field = key
                raise err
        return self.with_cables(c.replace(**changes) for c in self.cables)

    # -- robot files -------------------------------------------------------------------------

    @classmethod
    def from_toml(cls, path: str | os.PathLike[str]) -> Robot:
        """Read a robot file (TOML; format in the module docstring).

        Parameters
        ----------
        path : str or os.PathLike
            Path of the file; it is named in every error message. (TOML text is read by
            :meth:`from_toml_string`.)

        Returns
        -------
        Robot

        Raises
        ------
        InvalidInputError
            If ``path`` is not a path (a ``str`` or ``os.PathLike``; ``field`` is ``"path"``).
        InvalidConfigError
            If the file does not exist or cannot be read, is not UTF-8 or valid TOML, or
            describes an invalid robot. The message names the file, the table and the field.
        """
        source = path_argument("path", path, "Robot.from_toml_string")
        try:
            raw = Path(source).read_bytes()
        except FileNotFoundError:
            hint = "; to parse TOML text, use Robot.from_toml_string" if "=" in source else ""
            raise InvalidConfigError(
                f"{source}: robot file not found (path: expected an existing robot file, "
                f"looked for {Path(source).absolute()}{hint})"
            ) from None
        except OSError as exc:
            reason = exc.strerror or str(exc)
            raise InvalidConfigError(f"{source}: cannot read robot file ({reason})") from None
        return cls.from_toml_string(raw, source=source)

    @classmethod
    def from_caspr(
        cls,
        bodies_xml: str | os.PathLike[str],
        cables_xml: str | os.PathLike[str] | None = None,
        *,
        cable: Mapping[str, Any],
        cable_set: str | None = None,
    ) -> Robot:
        """Import a CASPR model: a single-body spatial or point-mass robot (docs/caspr.md).

        Parameters
        ----------
        bodies_xml : str or os.PathLike
            CASPR's ``<Name>_bodies.xml``, or a CASPR model folder (then ``cables_xml`` is
            omitted and the folder's ``*_bodies.xml`` and ``*_cables.xml`` are read).
        cables_xml : str or os.PathLike, optional
            CASPR's ``<Name>_cables.xml``.
        cable : mapping
            The cable material, required (CASPR's cables are ideal: no mass, no stiffness):
            ``linear_density`` [kg/m] and ``axial_stiffness`` [N], or ``youngs_modulus`` [Pa]
            with ``diameter`` [m] or ``area`` [m²] (or with each cable's CASPR
            ``<diameter>``). Recorded in the robot (``cable_defaults`` of :meth:`to_toml`).
        cable_set : str, optional
            The cable set to read (default: the file's ``default_cable_set``).

        Returns
        -------
        Robot
            Named after the files (``CoGiRo_bodies.xml`` → ``"CoGiRo"``), with the joint's
            ``q_initial`` as home pose, CASPR's ``force_min``/``force_max`` as tension bounds,
            gravity 9.81 m/s².

        Raises
        ------
        InvalidConfigError
            A missing or malformed file, or an element that cannot be represented (several
            links, another joint, an actuated joint, a cable type other than ideal, a pulley),
            naming the element.
        InvalidInputError
            A missing or unknown material key (``field`` ``cable.<key>``).
        """
        from .caspr import model_files, read_model

        if cables_xml is None:
            bodies_xml, cables_xml, _ = model_files(bodies_xml)
        data = read_model(bodies_xml, cables_xml, cable=cable, cable_set=cable_set)
        return cls.from_dict(data, source=f"{Path(cables_xml).name} (CASPR, cable=)")

    @classmethod
    def example(cls, name: str) -> Robot:
        """One of the robots bundled with the package (``cdpr_fast.examples``).

        Parameters
        ----------
        name : str
            ``"cogiro"``, ``"r8"``, ``"fc8"`` or ``"camera4"`` (see
            :func:`cdpr_fast.examples.names`); case-insensitive.

        Returns
        -------
        Robot
            The robot of the bundled file, read from the installed package (works from any
            directory).

        Raises
        ------
        InvalidInputError
            If no bundled robot has that name (the message lists them).
        """
        from .examples import text

        key = name.lower().removesuffix(".toml") if isinstance(name, str) else name
        return cls.from_toml_string(text(name), source=f"cdpr_fast.examples/{key}.toml")

    @classmethod
    def load(cls, robot: str | os.PathLike[str]) -> Robot:
        """A robot file, or a bundled robot by name when no such file exists.

        Parameters
        ----------
        robot : str or os.PathLike
            Path of a TOML robot file; a name of :func:`cdpr_fast.examples.names` (e.g.
            ``"cogiro"``) is the bundled robot unless a file of that name exists.

        Returns
        -------
        Robot

        Raises
        ------
        InvalidInputError, InvalidConfigError
            As :meth:`from_toml` (the not-found message lists the bundled names).
        """
        from .examples import names

        source = path_argument("robot", robot, "Robot.from_toml_string")
        if not Path(source).exists() and source.lower().removesuffix(".toml") in names():
            return cls.example(source)
        try:
            return cls.from_toml(source)
        except InvalidConfigError as exc:
            if Path(source).exists():
                raise
            raise InvalidConfigError(f"{exc} (or a bundled robot: {', '.join(names())})") from None

    @classmethod
    def from_toml_string(cls, text: str | bytes, *, source: str = "<string>") -> Robot:
        """Parse a robot description from TOML text.

        Parameters
        ----------
        text : str or bytes
            TOML document. ``bytes`` (and ``bytearray``) are decoded as UTF-8, the encoding
            TOML prescribes (e.g. the content of a robot file read in binary mode).
        source : str, optional
            Name used in error messages (e.g. a file name).

        Returns
        -------
        Robot

        Raises
        ------
        InvalidInputError
            If ``text`` is neither ``str`` nor ``bytes`` (``field`` is ``"text"``), or
            ``source`` is not a ``str``.
        InvalidConfigError
            If the bytes are not UTF-8, the text is not valid TOML or it describes an invalid
            robot.
        """
        if not isinstance(source, str):
            raise InvalidInputError.of(
                "source", f"expected a str (a name for messages), got {_type_name(source)}"
            )
        if isinstance(text, (bytes, bytearray)):
            try:
                text = bytes(text).decode("utf-8")
            except UnicodeDecodeError as exc:
                raise InvalidConfigError(f"{source}: not UTF-8 text ({exc})") from None
        elif not isinstance(text, str):
            hint = " (to read a file, use Robot.from_toml)" if isinstance(text, os.PathLike) else ""
            raise InvalidInputError.of(
                "text", f"expected TOML text (str, or UTF-8 bytes), got {_type_name(text)}{hint}"
            )
        tomllib = _tomllib()
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise InvalidConfigError(f"{source}: malformed TOML: {exc}") from None
        return cls.from_dict(data, source=source)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "<dict>") -> Robot:
        """Build a robot from a mapping with the structure of a robot file.

        Parameters
        ----------
        data : mapping
            As returned by ``tomllib.load`` on a robot file (or by :meth:`to_dict`). Sequences
            may be lists, tuples or numpy arrays.
        source : str, optional
            Name used in error messages.

        Returns
        -------
        Robot

        Raises
        ------
        InvalidConfigError
            If the description is incomplete, has unknown keys, wrong types or shapes,
            non-finite or non-physical values. The message names ``source``, the table and the
            field.
        """
        return _Loader(source).robot(data)

    def to_dict(self) -> dict[str, Any]:
        """Robot description as plain Python data (the structure of a robot file).

        Cable fields shared by all cables (``axial_stiffness``, ``linear_density``,
        ``tension_min``, ``tension_max``) go into ``cable_defaults``. ``from_dict(to_dict())``
        reproduces the robot exactly.

        Returns
        -------
        dict
            Nested dicts, lists, strings and floats only.
        """
        out: dict[str, Any] = {"name": self.name, "gravity": float(self.gravity)}
        if self.home_pose is not None:
            out["home_pose"] = self.home_pose.as_array().tolist()
        plat = self.platform
        platform: dict[str, Any] = {"kind": plat.kind, "mass": float(plat.mass)}
        if plat.kind == "rigid":
            platform["center_of_mass"] = plat.center_of_mass.tolist()
            assert plat.inertia is not None
            platform["inertia"] = plat.inertia.tolist()
        out["platform"] = platform
        defaults: dict[str, float] = {}
        for key in _SHAREABLE:
            values = {float(getattr(c, key)) for c in self.cables}
            if len(values) == 1:
                defaults[key] = values.pop()
        if defaults:
            out["cable_defaults"] = defaults
        cables = []
        for c in self.cables:
            entry: dict[str, Any] = {"name": c.name, "exit_point": c.exit_point.tolist()}
            if plat.kind == "rigid":
                entry["attachment"] = c.attachment.tolist()
            for key in _SHAREABLE:
                if key not in defaults:
                    entry[key] = float(getattr(c, key))
            cables.append(entry)
        out["cables"] = cables
        return out

    def to_toml_string(self) -> str:
        """Robot description as TOML text, with unit comments.

        Returns
        -------
        str
            A document that :meth:`from_toml_string` reads back to an equal robot (floats are
            written with ``repr``, which round-trips exactly).
        """
        return _write_toml(self.to_dict())

    def to_toml(self, path: str | os.PathLike[str]) -> None:
        """Write the robot file (UTF-8 TOML, with unit comments).

        Parameters
        ----------
        path : str or os.PathLike
            Destination; overwritten if it exists. ``Robot.from_toml(path)`` returns a robot
            equal to this one. The file is written whole or not at all (through a temporary
            file in the same directory, then renamed).

        Raises
        ------
        InvalidInputError
            If ``path`` is not a path, its directory does not exist or the file cannot be
            written (``field`` is ``"path"``).
        """
        target = Path(path_argument("path", path, "Robot.to_toml_string"))
        payload = self.to_toml_string().encode("utf-8")

        def write(f: BinaryIO) -> None:
            f.write(payload)

        write_whole(target, write)


_SHAREABLE = ("axial_stiffness", "linear_density", "tension_min", "tension_max")


def _type_name(value: object) -> str:
    return type(value).__name__


def _tomllib() -> Any:
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        try:
            import tomli as tomllib  # type: ignore[no-redef]
        except ModuleNotFoundError:
            raise ImportError(
                "reading robot files needs Python >= 3.11 (tomllib) or the 'tomli' package"
            ) from None
    return tomllib


# ---------------------------------------------------------------------------------------------
# Loader: mapping -> Robot. It maps the file's tables onto the dataclasses, which validate the
# values; it checks only what the file format adds (tables, unknown and missing keys,
# cable_defaults, EA from youngs_modulus and the section) and names the source, table and field
# of every problem.
# ---------------------------------------------------------------------------------------------

_TOP_KEYS = ("name", "gravity", "home_pose", "platform", "cable_defaults", "cables")
_PLATFORM_KEYS = ("kind", "mass", "center_of_mass", "inertia")
_SECTION_KEYS = ("youngs_modulus", "diameter", "area")
_CABLE_KEYS = (
    "name",
    "exit_point",
    "attachment",
    "axial_stiffness",
    *_SECTION_KEYS,
    "linear_density",
    "tension_min",
    "tension_max",
)
_CABLE_TABLE_FIELDS = ("exit_point", "attachment", "linear_density", "tension_min", "tension_max")
"""Cable fields taken as they are from a cable's table or from ``[cable_defaults]``."""

_Locate = Callable[[_FieldProblem], tuple[str, str]]
"""Where a dataclass problem is in the file: ``(table.field, detail)``."""


class _Loader:
    def __init__(self, source: str) -> None:
        self.source = source

    def error(self, where: str, detail: str) -> InvalidConfigError:
        return InvalidConfigError(f"{self.source}: {where}: {detail}" if where else detail)

    @contextmanager
    def located(self, locate: _Locate) -> Iterator[None]:
        """Build dataclasses; name the file's table and field of a value they reject."""
        token = _LOADING.set(True)
        try:
            yield
        except _FieldProblem as problem:
            where, detail = locate(problem)
            raise self.error(where, detail) from None
        finally:
            _LOADING.reset(token)

    def table(self, value: object, where: str, allowed: Sequence[str]) -> Mapping[str, Any]:
        if not isinstance(value, Mapping):
            raise self.error(where, f"expected a table, got {_show(value)}")
        for key in value:
            if where == "cable_defaults" and key == "name":
                raise self.error(f"{where}.name", "not allowed here (cable names must be unique)")
            if not isinstance(key, str) or key not in allowed:
                close = difflib.get_close_matches(str(key), allowed, n=1)
                hint = (
                    f"did you mean {close[0]!r}?"
                    if close
                    else f"expected one of: {', '.join(allowed)}"
                )
                path = f"{where}.{key}" if where else str(key)
                raise self.error(path, f"unknown key ({hint})")
        return value

    def robot(self, data: object) -> Robot:
        if not isinstance(data, Mapping):
            raise InvalidConfigError(
                f"{self.source}: expected a table at the top level, got {_show(data)}"
            )
        top = self.table(data, "", _TOP_KEYS)
        for key in ("name", "platform", "cables"):
            if key not in top:
                raise self.error(key, "required field missing")
        platform = self.platform(top["platform"])
        defaults = self.table(
            top.get("cable_defaults", {}),
            "cable_defaults",
            [k for k in _CABLE_KEYS if k != "name"],
        )
        raw_cables = top["cables"]
        if isinstance(raw_cables, (str, bytes, Mapping)) or _as_list(raw_cables) is None:
            raise self.error(
                "cables", f"expected an array of tables ([[cables]]), got {_show(raw_cables)}"
            )
        built = [
            self.cable(i, entry, defaults, platform.kind)
            for i, entry in enumerate(_as_list(raw_cables) or [])
        ]
        tables = [table for _, table in built]

        def locate(problem: _FieldProblem) -> tuple[str, str]:
            if problem.cable is None:
                return problem.field, problem.detail
            return f"{tables[problem.cable](problem.field)}.{problem.field}", problem.detail

        with self.located(locate):
            return Robot(
                name=top["name"],
                platform=platform,
                cables=tuple(cable for cable, _ in built),
                gravity=top.get("gravity", DEFAULT_GRAVITY),
                home_pose=top.get("home_pose"),
            )

    def platform(self, value: object) -> Platform:
        table = self.table(value, "platform", _PLATFORM_KEYS)
        for key in ("kind", "mass"):
            if key not in table:
                raise self.error(f"platform.{key}", "required field missing")
        with self.located(lambda problem: (f"platform.{problem.field}", problem.detail)):
            return Platform(**{key: table[key] for key in _PLATFORM_KEYS if key in table})

    def cable(
        self, i: int, value: object, defaults: Mapping[str, Any], kind: PlatformKind
    ) -> tuple[Cable, Callable[[str], str]]:
        """The cable of entry ``i`` and, for each of its fields, the table it came from."""
        here = f"cables[{i}]"
        own = self.table(value, here, _CABLE_KEYS)

        def table_of(key: str) -> str:
            return "cable_defaults" if key not in own and key in defaults else here

        def origin(key: str) -> str:
            return table_of(key) if key in own or key in defaults else "the built-in default"

        merged = {**defaults, **own}
        if "exit_point" not in merged:
            raise self.error(f"{here}.exit_point", "required field missing")
        if "linear_density" not in merged:
            raise self.error(
                f"{here}.linear_density", "required field missing (here or in [cable_defaults])"
            )
        if kind == "rigid" and "attachment" not in merged:
            raise self.error(
                f"{here}.attachment",
                "required field missing for a rigid platform (here or in [cable_defaults])",
            )
        ea, ea_source = self.axial_stiffness(here, own, defaults)

        def locate(problem: _FieldProblem) -> tuple[str, str]:
            if problem.field == "axial_stiffness" and ea_source is not None:
                return (
                    f"{ea_source}.youngs_modulus",
                    f"axial stiffness youngs_modulus × area = {ea} is not a positive finite number",
                )
            keys = (problem.field, *problem.also)
            where = here if any(k in own for k in keys) else table_of(problem.field)
            detail = problem.detail
            if problem.also:  # a relation between fields: say where each value came from
                detail += f" ({', '.join(f'{k} from {origin(k)}' for k in keys)})"
            return f"{where}.{problem.field}", detail

        fields = {key: merged[key] for key in _CABLE_TABLE_FIELDS if key in merged}
        with self.located(locate):
            cable = Cable(name=own.get("name", f"c{i + 1}"), axial_stiffness=ea, **fields)
        return cable, table_of

    def axial_stiffness(
        self, here: str, own: Mapping[str, Any], defaults: Mapping[str, Any]
    ) -> tuple[Any, str | None]:
        """Resolve EA: a cable's own specification replaces the defaults' as a whole.

        Returns the value as given (``axial_stiffness``, checked by :class:`Cable`) with None,
        or ``youngs_modulus × area`` with the table of the section specification.
        """
        for where, level in ((here, own), ("cable_defaults", defaults)):
            if "axial_stiffness" in level and any(k in level for k in _SECTION_KEYS):
                other = next(k for k in _SECTION_KEYS if k in level)
                raise self.error(
                    f"{where}.{other}",
                    "conflicts with axial_stiffness (give either axial_stiffness or "
                    "youngs_modulus with diameter or area)",
                )
            if "diameter" in level and "area" in level:
                raise self.error(f"{where}.area", "conflicts with diameter (give one of them)")
        if "axial_stiffness" in own:
            return own["axial_stiffness"], None
        if any(k in own for k in _SECTION_KEYS):
            section = {k: v for k, v in defaults.items() if k in _SECTION_KEYS}
            if "diameter" in own or "area" in own:
                section.pop("diameter", None)
                section.pop("area", None)
            section.update({k: v for k, v in own.items() if k in _SECTION_KEYS})
            source = here
        elif "axial_stiffness" in defaults:
            return defaults["axial_stiffness"], None
        elif any(k in defaults for k in _SECTION_KEYS):
            section = {k: v for k, v in defaults.items() if k in _SECTION_KEYS}
            source = "cable_defaults"
        else:
            raise self.error(
                f"{here}.axial_stiffness",
                "required field missing (give axial_stiffness [N], or youngs_modulus [Pa] with "
                "diameter [m] or area [m²], here or in [cable_defaults])",
            )
        # The section keys are the file's own (no dataclass field holds them): checked here.
        checked: dict[str, float] = {}
        for key, v in section.items():
            where = here if key in own else "cable_defaults"
            try:
                checked[key] = _positive(key, v)
            except _FieldProblem as problem:
                raise self.error(f"{where}.{key}", problem.detail) from None
        if "youngs_modulus" not in checked:
            raise self.error(
                f"{source}.youngs_modulus", "required field missing (needed with diameter/area)"
            )
        if "area" in checked:
            area = checked["area"]
        elif "diameter" in checked:
            area = math.pi * checked["diameter"] ** 2 / 4.0
        else:
            raise self.error(
                f"{source}.area", "required field missing (youngs_modulus needs diameter or area)"
            )
        return checked["youngs_modulus"] * area, source


# ---------------------------------------------------------------------------------------------
# TOML writer: the layout and unit comments here, each scalar (escaping, exact floats) by tomli_w.
# ---------------------------------------------------------------------------------------------

_COMMENTS = {
    ("", "gravity"): "m/s², along -z",
    ("", "home_pose"): "[x, y, z] m, rotation vector [rx, ry, rz] rad",
    ("platform", "kind"): '"rigid" (6 DOF) or "point" (3 DOF point mass)',
    ("platform", "mass"): "kg",
    ("platform", "center_of_mass"): "m, platform frame",
    ("platform", "inertia"): "kg m², about the centre of mass, platform axes",
    ("cables", "exit_point"): "m, world frame",
    ("cables", "attachment"): "m, platform frame",
    ("cables", "axial_stiffness"): "EA, N",
    ("cables", "linear_density"): "kg per unstrained metre",
    ("cables", "tension_min"): "N",
    ("cables", "tension_max"): "N",
}


def _toml_literal(value: object) -> str:
    """A TOML literal: scalars by ``tomli_w``, arrays laid out here.

    ``tomli_w`` escapes strings and writes floats exactly (and ``inf``); arrays are inline here,
    a matrix one row a line, where ``tomli_w`` would put every number on its own line.
    """
    if isinstance(value, list):
        if value and isinstance(value[0], list):
            return "[\n" + "".join(f"    {_toml_literal(row)},\n" for row in value) + "]"
        return "[" + ", ".join(_toml_literal(v) for v in value) + "]"
    return tomli_w.dumps({"v": value})[len("v = ") :].rstrip("\n")


def _toml_lines(table: Mapping[str, Any], section: str, *, comments: bool = True) -> list[str]:
    lines = []
    comment_section = "cables" if section == "cable_defaults" else section
    for key, value in table.items():
        first, *rest = f"{key} = {_toml_literal(value)}".split("\n")
        comment = _COMMENTS.get((comment_section, key)) if comments else None
        lines += [f"{first}  # {comment}" if comment else first, *rest]
    return lines


def _write_toml(data: Mapping[str, Any]) -> str:
    lines = ["# Robot description (cdpr_fast). Units: SI (m, kg, N, Pa, rad)."]
    lines += _toml_lines({k: v for k, v in data.items() if not isinstance(v, (dict, list))}, "")
    if "home_pose" in data:
        lines += _toml_lines({"home_pose": data["home_pose"]}, "")
    lines += ["", "[platform]", *_toml_lines(data["platform"], "platform")]
    if "cable_defaults" in data:
        lines += ["", "[cable_defaults]", *_toml_lines(data["cable_defaults"], "cable_defaults")]
    for i, cable in enumerate(data["cables"]):
        lines += ["", "[[cables]]", *_toml_lines(cable, "cables", comments=i == 0)]
    return "\n".join(lines) + "\n"
