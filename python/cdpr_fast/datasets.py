"""The results as xarray datasets, and their files: netCDF ``.nc``, CSV ``.csv``, JSON ``.json``.

Every result class — :class:`~cdpr_fast.statics.StaticsResult`,
:class:`~cdpr_fast.statics.StaticsBatch`, :class:`~cdpr_fast.statics.PoseErrorResult`,
:class:`~cdpr_fast.dynamics.Modes`, :class:`~cdpr_fast.dynamics.FrequencyResponse` and
:class:`~cdpr_fast.workspace.SweepResult` — has ``to_xarray()``, ``save(path, *,
overwrite=False)`` and the classmethods ``from_xarray(dataset)`` and ``load(path)``, built on
this module (docs/results.md):

- the layout of each result's dataset: named dimensions (``pose``, ``load``, ``cable``, ``mode``,
  ``frequency``, ``component``, ``axis``), coordinates (cable names, frequencies [Hz], the
  components ``x y z rx ry rz``, three for a point platform), ``units`` and ``long_name`` on
  every variable, statuses as int32 with CF ``flag_values``/``flag_meanings``, and as dataset
  attributes the robot (its TOML text) and the package version;
- :func:`write` and :func:`read`, which put a dataset in a file by its extension and back, the
  file written whole or not at all; :func:`stack`, several results side by side along a new
  dimension (what the command line's ``--out`` writes).

xarray is optional: it is imported by the functions that need it, and
:class:`MissingDependencyError` says how to install it when it is missing.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, BinaryIO

import numpy as np
from numpy.typing import NDArray

from ._core import __version__
from .errors import STATUS_MESSAGES, CdprError, InvalidConfigError, InvalidInputError
from .files import path_argument, write_whole
from .pose import Pose
from .robot import Robot

if TYPE_CHECKING:  # for the annotations only (these modules import this one)
    from .dynamics import FrequencyResponse, FrfPeak, Modes
    from .statics import PoseErrorResult, StaticsBatch, StaticsResult
    from .workspace import SweepResult

__all__ = [
    "AXES",
    "COMPLEX_DIM",
    "COMPONENTS",
    "FILE_FORMAT",
    "FORMATS",
    "SWEEP_QUANTITIES",
    "TABLE_DIMS",
    "DetachedCore",
    "MissingDependencyError",
    "check_output",
    "element_unit",
    "frequency_response_dataset",
    "frequency_response_fields",
    "modes_dataset",
    "modes_fields",
    "pose_error_dataset",
    "pose_error_fields",
    "read",
    "require_xarray",
    "robot_of",
    "stack",
    "statics_batch_dataset",
    "statics_batch_fields",
    "statics_result_dataset",
    "statics_result_fields",
    "stiffness_dataset",
    "sweep_dataset",
    "sweep_units",
    "with_frf_peaks",
    "with_pose",
    "write",
]

Dataset = Any
"""An ``xarray.Dataset`` (xarray is optional, so it is not imported for the annotations)."""

FORMATS = (".nc", ".csv", ".json")
"""File formats of :func:`write` and :func:`read`, by extension."""
COMPONENTS = ("x", "y", "z", "rx", "ry", "rz")
"""Labels of the ``component`` dimension (the first three for a point platform)."""
AXES = ("x", "y", "z")
"""Labels of the ``axis`` dimension (a world-frame 3-vector)."""
TABLE_DIMS = ("model", "modes", "design", "pose", "load", "mode", "frequency", "x", "y", "z")
"""Dimensions that number the rows of a CSV file (those a dataset has, in this order)."""
COMPLEX_DIM = "complex_part"
"""Trailing dimension (``real``, ``imag``) of a complex variable in a file."""
FILE_FORMAT = 1
"""Version of the layout of the files (attribute ``cdpr_fast_file_format``)."""

_BOOLEAN_FLAGS = "false true"
_STATUS_FLAGS = " ".join(STATUS_MESSAGES[k].replace(" ", "_") for k in sorted(STATUS_MESSAGES))
_SUFFIXES = ", ".join(FORMATS[:-1]) + " or " + FORMATS[-1]
_NEARBY_DTYPE = np.dtype(
    [("number", np.int64), ("frequency", np.float64), ("platform_share", np.float64)]
)  # dynamics.NEARBY_DTYPE (dynamics imports this module, not the other way round)

_invalid = InvalidInputError.of


class MissingDependencyError(CdprError, ImportError):
    """An optional dependency of the function called (xarray) is not installed."""


def require_xarray() -> Any:
    """The ``xarray`` module, or a :class:`MissingDependencyError` saying how to install it."""
    try:
        import xarray
    except ImportError:
        raise MissingDependencyError(
            "result datasets and files need the optional dependency xarray: "
            "pip install 'cdpr_fast[xarray]' (or pip install xarray)"
        ) from None
    return xarray


class DetachedCore:
    """The ``core`` of a :class:`~cdpr_fast.statics.StaticsResult` read from a file.

    A file holds the numbers of a solution, not its solved Rust state, so a loaded result
    cannot give the stiffness, the mass matrix or anything of the dynamics: any use of its
    ``core`` raises an :class:`~cdpr_fast.errors.InvalidInputError` (``field`` ``"statics"``)
    saying so and how to solve it again.

    Parameters
    ----------
    source : str
        Where the result was read from (for the message).
    """

    __slots__ = ("source",)

    def __init__(self, source: str) -> None:
        self.source = source

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):  # Python's and tools' own lookups (copy, pickle, IPython)
            raise AttributeError(name)
        raise self.error()

    def error(self) -> InvalidInputError:
        """The error of any use: it holds no solved state (``field`` ``"statics"``)."""
        return _invalid(
            "statics",
            f"this StaticsResult was read from {self.source} and holds no solved state (the "
            "Rust core): solve it again for the stiffness, the mass matrix or the dynamics, "
            "e.g. inverse_statics(result.robot, result.pose, model=result.model, "
            "wrench=result.wrench, added_mass=result.added_mass)",
        )

    def __repr__(self) -> str:
        return f"DetachedCore({self.source!r})"


# -- units -----------------------------------------------------------------------------------


def _vector_units(dof: int, translation: str, rotation: str) -> str:
    """Units of a variable along ``component``: one unit, or one per block of components."""
    if dof == 3:
        return translation
    return f"{translation} (x y z); {rotation} (rx ry rz)"


def _matrix_units(dof: int, tt: str, tr: str, rt: str, rr: str) -> str:
    """Units of a variable along ``component`` (rows) and ``component_j`` (columns)."""
    if dof == 3:
        return tt
    rows = ("rows x y z", "rows rx ry rz")
    cols = ("columns x y z", "columns rx ry rz")
    blocks = ((tt, 0, 0), (tr, 0, 1), (rt, 1, 0), (rr, 1, 1))
    return "; ".join(f"{u} ({rows[i]}, {cols[j]})" for u, i, j in blocks)


_BLOCK = re.compile(r"^(?P<unit>.*) \((?P<labels>[^()]*)\)$")


def element_unit(units: str, row: str | None, column: str | None = None) -> str:
    """The unit of one element of a variable whose ``units`` may hold blocks.

    ``row`` is the element's ``component`` label, ``column`` its ``component_j`` label (None
    when the variable has no such dimension).
    """
    blocks = units.split("; ")
    if len(blocks) == 1 or row is None:
        return units
    for block in blocks:
        m = _BLOCK.match(block)
        if not m:
            return units
        parts = [p.strip().split() for p in m.group("labels").split(",")]
        if parts and parts[0][:1] == ["rows"]:
            rows, cols = parts[0][1:], parts[1][1:] if len(parts) > 1 else []
            if row in rows and (column is None or column in cols):
                return m.group("unit")
        elif row in parts[0]:
            return m.group("unit")
    return units


# -- building datasets -------------------------------------------------------------------------


def _var(dims: Sequence[str], data: Any, units: str, long_name: str, **attrs: Any) -> Any:
    return (tuple(dims), np.asarray(data), {"units": units, "long_name": long_name, **attrs})


def _status(dims: Sequence[str], data: Any, long_name: str) -> Any:
    values = np.asarray(data)
    if values.dtype.kind == "f":
        if not (np.isfinite(values).all() and (values == np.round(values)).all()):
            raise _invalid("status", f"{long_name}: expected integer status codes, got {values}")
    return _var(
        dims,
        values.astype(np.int32),
        "1",
        long_name + " (0 ok; see cdpr_fast.errors.STATUS_MESSAGES)",
        flag_values=np.array(sorted(STATUS_MESSAGES), dtype=np.int32),
        flag_meanings=_STATUS_FLAGS,
    )


def _text(dims: Sequence[str], values: Any, long_name: str) -> Any:
    return _var(dims, np.array(values, dtype=str), "1", long_name)


def _flag(dims: Sequence[str], values: Any, long_name: str) -> Any:
    return _var(dims, np.asarray(values, dtype=bool), "1", long_name)


def _int(dims: Sequence[str], values: Any, long_name: str) -> Any:
    return _var(dims, np.asarray(values).astype(np.int32), "1", long_name)


def _base_attrs(result: str, robot: Robot | None) -> dict[str, Any]:
    title = f"cdpr_fast {result}" + (f" of robot {robot.name}" if robot is not None else "")
    attrs: dict[str, Any] = {
        "title": title,
        "cdpr_fast_result": result,
        "cdpr_fast_version": __version__,
        "cdpr_fast_file_format": FILE_FORMAT,
    }
    if robot is not None:
        attrs["robot"] = robot.to_toml_string()
    return attrs


def _cable_names(robot: Robot | None, m: int) -> list[str]:
    if robot is not None and robot.m == m:
        return list(robot.cable_names)
    return [f"c{i + 1}" for i in range(m)]


def _coords(
    *,
    cables: Sequence[str] | None = None,
    dof: int | None = None,
    axis: bool = False,
    matrix: bool = False,
) -> dict[str, Any]:
    coords: dict[str, Any] = {}
    if cables is not None:
        coords["cable"] = _text(("cable",), list(cables), "cable name")
    if dof is not None:
        coords["component"] = _text(
            ("component",),
            list(COMPONENTS[:dof]),
            "platform degree of freedom: translation along, rotation about the world axis",
        )
        if matrix:
            coords["component_j"] = _text(
                ("component_j",),
                list(COMPONENTS[:dof]),
                "column of a matrix: the degree of freedom of the motion (stiffness, mass) or "
                "of the wrench applied (receptance)",
            )
    if axis:
        coords["axis"] = _text(("axis",), list(AXES), "world axis")
    return coords


def _index(dim: str, n: int, long_name: str, start: int = 0) -> dict[str, Any]:
    return {dim: _int((dim,), np.arange(start, start + n), long_name)}


def _pose6(pose: Pose) -> NDArray[np.float64]:
    return np.concatenate([pose.position, pose.rotation])


def _pose_units(dof: int) -> str:
    return _vector_units(dof, "m", "rad")


def _wrench_units(dof: int) -> str:
    return _vector_units(dof, "N", "N m")


def _dataset(variables: Mapping[str, Any], coords: Mapping[str, Any], attrs: Any) -> Dataset:
    xr = require_xarray()
    return xr.Dataset(dict(variables), coords=dict(coords), attrs=dict(attrs))


# -- statics ---------------------------------------------------------------------------------


def statics_result_dataset(result: StaticsResult) -> Dataset:
    """The dataset of a :class:`~cdpr_fast.statics.StaticsResult` (its ``to_xarray()``)."""
    robot = result.robot
    dof = robot.dof
    m = int(np.asarray(result.tensions).size)
    c, ca = ("cable",), ("cable", "axis")
    v = {
        "pose": _var(
            ("component",),
            _pose6(result.pose)[:dof],
            _pose_units(dof),
            "platform pose: position of the reference point, rotation vector",
        ),
        "tensions": _var(c, result.tensions, "N", "cable tension at the platform attachment B"),
        "tensions_exit": _var(c, result.tensions_exit, "N", "cable tension at the exit point A"),
        "forces": _var(ca, result.forces, "N", "force of the cable on the platform, world axes"),
        "unstrained_lengths": _var(c, result.unstrained_lengths, "m", "unstrained cable length"),
        "fx": _var(c, result.fx, "N", "horizontal force of the platform on the cable at B"),
        "fz": _var(c, result.fz, "N", "vertical force of the platform on the cable at B"),
        "at_min": _flag(c, result.at_min, "cable on tension_min"),
        "at_max": _flag(c, result.at_max, "cable on tension_max"),
        "slack": _flag(c, result.slack, "straight cable gone slack (forward spring model)"),
        "residual": _var(
            (),
            result.residual,
            "N",
            "equilibrium residual: norm of the force and of the moment over the length scale",
        ),
        "success": _flag((), result.success, "a converged, admissible solution"),
        "message": _text((), result.message, "what happened"),
        "nit": _int((), result.nit, "outer iterations"),
        "model": _text((), result.model, "cable model (catenary or spring)"),
        "stable": _flag((), result.stable, "stiffness positive definite (stable equilibrium)"),
        "wrench": _var(
            ("component",),
            np.asarray(result.wrench)[:dof],
            _wrench_units(dof),
            "external wrench on top of the weight: force, moment about the reference point",
        ),
        "added_mass": _var((), result.added_mass, "kg", "mass added at the centre of mass"),
    }
    coords = _coords(cables=_cable_names(robot, m), dof=dof, axis=True)
    return _dataset(v, coords, _base_attrs("StaticsResult", robot))


def statics_result_fields(dataset: Dataset, source: str = "the dataset") -> dict[str, Any]:
    """The fields of a :class:`~cdpr_fast.statics.StaticsResult` from its dataset.

    ``core`` is a :class:`DetachedCore`; ``robot`` is rebuilt from the ``robot`` attribute.
    """
    r = _Reader(dataset, "StaticsResult", ("cable", "component", "axis"), source)
    robot = r.robot(required=True)
    assert robot is not None
    return {
        "pose": r.pose("pose"),
        "tensions": r.floats("tensions", ("cable",)),
        "tensions_exit": r.floats("tensions_exit", ("cable",)),
        "forces": r.floats("forces", ("cable", "axis")),
        "unstrained_lengths": r.floats("unstrained_lengths", ("cable",)),
        "residual": r.scalar("residual", float),
        "success": r.scalar("success", bool),
        "message": r.scalar("message", str),
        "nit": r.scalar("nit", int),
        "model": r.scalar("model", str),
        "fx": r.floats("fx", ("cable",)),
        "fz": r.floats("fz", ("cable",)),
        "at_min": r.flags("at_min", ("cable",)),
        "at_max": r.flags("at_max", ("cable",)),
        "slack": r.flags("slack", ("cable",)),
        "stable": r.scalar("stable", bool),
        "wrench": r.six("wrench", ()),
        "added_mass": r.scalar("added_mass", float),
        "robot": robot,
        "core": DetachedCore(source),
    }


def statics_batch_dataset(batch: StaticsBatch) -> Dataset:
    """The dataset of a :class:`~cdpr_fast.statics.StaticsBatch` (its ``to_xarray()``).

    The batch dimension is ``pose`` (inverse statics) or ``load`` (load cases of the forward
    problem), as the batch's ``items`` says.
    """
    robot = batch.robot
    dof = robot.dof if robot is not None else 6
    item = batch.items
    n, m = np.asarray(batch.tensions).shape
    c, ca = (item, "cable"), (item, "cable", "axis")
    what = "equilibrium pose of the load case" if item == "load" else "platform pose"
    v = {
        "poses": _var(
            (item, "component"),
            np.asarray(batch.poses)[:, :dof],
            _pose_units(dof),
            f"{what}: position of the reference point, rotation vector",
        ),
        "tensions": _var(c, batch.tensions, "N", "cable tension at the platform attachment B"),
        "tensions_exit": _var(c, batch.tensions_exit, "N", "cable tension at the exit point A"),
        "forces": _var(ca, batch.forces, "N", "force of the cable on the platform, world axes"),
        "unstrained_lengths": _var(c, batch.unstrained_lengths, "m", "unstrained cable length"),
        "fx": _var(c, batch.fx, "N", "horizontal force of the platform on the cable at B"),
        "fz": _var(c, batch.fz, "N", "vertical force of the platform on the cable at B"),
        "residual": _var((item,), batch.residual, "N", "equilibrium residual"),
        "nit": _int((item,), batch.nit, "outer iterations"),
        "stable": _flag((item,), batch.stable, "stiffness positive definite"),
        "at_min": _flag(c, batch.at_min, "cable on tension_min"),
        "at_max": _flag(c, batch.at_max, "cable on tension_max"),
        "slack": _flag(c, batch.slack, "straight cable gone slack (forward spring model)"),
        "status": _status((item,), batch.status, "status of the item"),
        "messages": _text((item,), list(batch.messages), "error message of the item"),
        "model": _text((), batch.model, "cable model (catenary or spring)"),
    }
    coords = {
        **_index(item, n, "load case" if item == "load" else "pose number"),
        **_coords(cables=_cable_names(robot, m), dof=dof, axis=True),
    }
    return _dataset(v, coords, _base_attrs("StaticsBatch", robot))


def statics_batch_fields(dataset: Dataset, source: str = "the dataset") -> dict[str, Any]:
    """The fields of a :class:`~cdpr_fast.statics.StaticsBatch` from its dataset."""
    item = "load" if "load" in dataset.dims else "pose"
    r = _Reader(dataset, "StaticsBatch", (item, "cable", "component", "axis"), source)
    ic = (item, "cable")
    return {
        "poses": r.six("poses", (item,)),
        "tensions": r.floats("tensions", ic),
        "tensions_exit": r.floats("tensions_exit", ic),
        "forces": r.floats("forces", (item, "cable", "axis")),
        "unstrained_lengths": r.floats("unstrained_lengths", ic),
        "fx": r.floats("fx", ic),
        "fz": r.floats("fz", ic),
        "residual": r.floats("residual", (item,)),
        "nit": r.ints("nit", (item,)),
        "stable": r.flags("stable", (item,)),
        "at_min": r.flags("at_min", ic),
        "at_max": r.flags("at_max", ic),
        "slack": r.flags("slack", ic),
        "status": r.ints("status", (item,)),
        "messages": r.texts("messages", (item,)),
        "model": r.scalar("model", str),
        "robot": r.robot(),
        "items": item,
    }


def pose_error_dataset(result: PoseErrorResult) -> Dataset:
    """The dataset of a :class:`~cdpr_fast.statics.PoseErrorResult` (its ``to_xarray()``).

    A point platform has no ``rotation_error`` variable (its rotation error is zero wherever
    the load case was solved).
    """
    robot = result.robot
    dof = robot.dof if robot is not None else 6
    n, m = np.asarray(result.tensions).shape
    kinds = ["mass" if np.ndim(load) == 0 else "wrench" for load in result.loads]
    v = {
        "load_kind": _text(("load",), kinds, "the load as given: an added mass or a wrench"),
        "added_mass": _var(("load",), result.added_mass, "kg", "mass added at the centre of mass"),
        "wrench": _var(
            ("load", "component"),
            np.asarray(result.wrench)[:, :dof],
            _wrench_units(dof),
            "external wrench: force, moment about the reference point",
        ),
        "position_error": _var(
            ("load", "axis"), result.position_error, "m", "position error p(load) - p_d"
        ),
        "poses": _var(
            ("load", "component"),
            np.asarray(result.poses)[:, :dof],
            _pose_units(dof),
            "equilibrium pose under the load",
        ),
        "tensions": _var(("load", "cable"), result.tensions, "N", "cable tension at B"),
        "unstrained_lengths": _var(
            ("cable",), result.unstrained_lengths, "m", "unstrained lengths held"
        ),
        "status": _status(("load",), result.status, "status of the load case"),
        "model": _text((), result.model, "cable model of the forward problem"),
        "commanded": _text((), result.commanded, "model whose unstrained lengths are held"),
    }
    if dof == 6:
        v["rotation_error"] = _var(
            ("load", "axis"), result.rotation_error, "rad", "rotation vector of R(load) R_d^T"
        )
    coords = {
        **_index("load", n, "load case"),
        **_coords(cables=_cable_names(robot, m), dof=dof, axis=True),
    }
    return _dataset(v, coords, _base_attrs("PoseErrorResult", robot))


def pose_error_fields(dataset: Dataset, source: str = "the dataset") -> dict[str, Any]:
    """The fields of a :class:`~cdpr_fast.statics.PoseErrorResult` from its dataset.

    ``loads`` is rebuilt as a float (an added mass) or the wrench (as many numbers as the
    platform has degrees of freedom) per load case.
    """
    r = _Reader(dataset, "PoseErrorResult", ("load", "cable", "component", "axis"), source)
    masses = r.floats("added_mass", ("load",))
    wrench = r.six("wrench", ("load",))
    kinds = r.texts("load_kind", ("load",))
    dof = r.dof()
    loads: list[Any] = [
        float(masses[i]) if kind == "mass" else wrench[i, :dof].copy()
        for i, kind in enumerate(kinds)
    ]
    position = r.floats("position_error", ("load", "axis"))
    if "rotation_error" in r.ds.variables:
        rotation = r.floats("rotation_error", ("load", "axis"))
    else:  # a point platform: zero where solved, NaN where the position error is
        rotation = np.where(np.isnan(position), np.nan, 0.0)
    return {
        "loads": loads,
        "added_mass": masses,
        "wrench": wrench,
        "position_error": position,
        "rotation_error": rotation,
        "poses": r.six("poses", ("load",)),
        "tensions": r.floats("tensions", ("load", "cable")),
        "unstrained_lengths": r.floats("unstrained_lengths", ("cable",)),
        "status": r.ints("status", ("load",)),
        "model": r.scalar("model", str),
        "commanded": r.scalar("commanded", str),
        "robot": r.robot(),
    }


def stiffness_dataset(robot: Robot, pose: Pose, matrices: Mapping[str, Any]) -> Dataset:
    """Cartesian stiffness matrices of several models at one pose, along ``model``.

    Parameters
    ----------
    robot : Robot
    pose : Pose
    matrices : mapping of str to array, shape (dof, dof)
        The stiffness of each model (e.g. :func:`~cdpr_fast.statics.stiffness_matrix`).

    Returns
    -------
    xarray.Dataset
        ``stiffness`` (model, component, component_j) and ``pose`` (component); attribute
        ``cdpr_fast_result`` is ``"stiffness"``.
    """
    dof = robot.dof
    names = list(matrices)
    v = {
        "stiffness": _var(
            ("model", "component", "component_j"),
            np.stack([np.asarray(matrices[k], dtype=np.float64) for k in names]),
            _matrix_units(dof, "N/m", "N/rad", "N m/m", "N m/rad"),
            "Cartesian stiffness of the platform, -d(wrench)/d(motion)",
        ),
        "pose": _var(("component",), _pose6(pose)[:dof], _pose_units(dof), "platform pose"),
    }
    coords = {
        "model": _text(("model",), names, "stiffness model"),
        **_coords(dof=dof, matrix=True),
    }
    return _dataset(v, coords, _base_attrs("stiffness", robot))


def with_pose(dataset: Dataset, robot: Robot, pose: Pose) -> Dataset:
    """``dataset`` with a ``pose`` variable: the platform pose its results were computed at."""
    dof = robot.dof
    value = _var(("component",), _pose6(pose)[:dof], _pose_units(dof), "platform pose")
    out = dataset.assign(pose=value)
    if "component" not in dataset.coords:
        out = out.assign_coords(_coords(dof=dof))
    return out


# -- dynamics --------------------------------------------------------------------------------


def modes_dataset(modes: Modes) -> Dataset:
    """The dataset of a :class:`~cdpr_fast.dynamics.Modes` (its ``to_xarray()``).

    The nearby cable modes of a platform-mode selection are flattened along ``nearby``: entry
    ``e`` belongs to the mode at position ``nearby_mode[e]`` (1-based) of the list.
    """
    robot = modes.robot
    shapes = np.asarray(modes.mode_shapes, dtype=np.float64)
    k = int(np.asarray(modes.frequencies).size)
    dof = int(shapes.shape[1]) if shapes.ndim == 2 else (robot.dof if robot else 6)
    shapes = shapes.reshape(k, dof)
    cables = np.asarray(modes.cable_displacements, dtype=np.float64)
    m = int(cables.shape[1]) if cables.ndim == 3 else (robot.m if robot else 0)
    md, mc = ("mode",), ("mode", "component")
    selection = modes.platform_threshold is not None
    v = {
        "frequencies": _var(md, modes.frequencies, "Hz", "natural frequency"),
        "multiplicity": _int(md, modes.multiplicity, "modes sharing the frequency"),
        "mode_shapes": _var(
            mc,
            shapes,
            _pose_units(dof),
            "platform motion of the mode, unit platform modal mass",
        ),
        "cable_displacements": _var(
            ("mode", "cable", "axis"),
            cables.reshape(k, m, 3),
            "m",
            "motion of each cable's attachment point in the mode, world axes",
        ),
        "labels": _text(md, list(modes.labels), "platform or cable: where most kinetic energy is"),
        "cable_energy_share": _var(
            md,
            modes.cable_energy_share,
            "1",
            "kinetic energy share of the cables (NaN for methods without cable modes)",
        ),
        "method": _text((), modes.method, "method of the natural frequencies"),
        "counts_at_fmax": _int(
            (),
            -1 if modes.counts_at_fmax is None else modes.counts_at_fmax,
            "Wittrick-Williams count at the top of the band (-1: not counted)",
        ),
        "platform_share": _var(
            md, modes.platform_share, "1", "kinetic energy share of the platform"
        ),
        "participation": _var(
            mc,
            np.asarray(modes.participation).reshape(k, dof),
            _vector_units(dof, "kg^0.5", "kg^0.5 m"),
            "modal participation factor",
        ),
        "effective_mass": _var(
            mc,
            np.asarray(modes.effective_mass).reshape(k, dof),
            _vector_units(dof, "kg", "kg m^2"),
            "effective modal mass",
        ),
        "mass_matrix": _var(
            ("component", "component_j"),
            np.asarray(modes.mass_matrix).reshape(dof, dof),
            _matrix_units(dof, "kg", "kg m", "kg m", "kg m^2"),
            "platform mass matrix about the reference point",
        ),
        "direction": _text(
            md, list(modes.direction), "dominant direction of the platform motion, platform frame"
        ),
        "mode_numbers": _int(
            md,
            modes.mode_numbers,
            "position of the mode (1-based) in the list of all the model's natural frequencies",
        ),
        "residual_share": _var(
            (),
            modes.residual_share,
            "1",
            "completeness bound: largest platform share of a mode above those searched",
        ),
        "search_top": _var((), modes.search_top, "Hz", "frequency of the last mode searched"),
        "platform_threshold": _var(
            (),
            np.nan if modes.platform_threshold is None else modes.platform_threshold,
            "1",
            "platform share above which a mode is a platform mode (NaN: a plain list)",
        ),
        "cable_band": _var(
            (),
            np.nan if modes.cable_band is None else modes.cable_band,
            "1",
            "relative band of the nearby cable modes (NaN: a plain list)",
        ),
        "ill_conditioned": _flag(
            md,
            modes.ill_conditioned,
            "shape and label ill-conditioned (next to a cable's clamped frequency)",
        ),
    }
    if selection:
        near = list(modes.nearby_cable_modes)
        owner = np.concatenate(
            [np.full(len(rec), i + 1) for i, rec in enumerate(near)] or [np.zeros(0, np.int32)]
        )
        flat = np.concatenate(near) if near else np.zeros(0, _NEARBY_DTYPE)
        v["nearby_mode"] = _int(
            ("nearby",),
            owner,
            "position (1-based, along mode) of the platform mode the entry is near",
        )
        v["nearby_number"] = _int(("nearby",), flat["number"], "mode number of the cable mode")
        v["nearby_frequency"] = _var(("nearby",), flat["frequency"], "Hz", "its frequency")
        v["nearby_platform_share"] = _var(
            ("nearby",), flat["platform_share"], "1", "its platform share"
        )
    coords = {
        **_index("mode", k, "position of the mode in this list (1-based)", start=1),
        **_coords(cables=_cable_names(robot, m), dof=dof, axis=True, matrix=True),
    }
    return _dataset(v, coords, _base_attrs("Modes", robot))


def modes_fields(dataset: Dataset, source: str = "the dataset") -> dict[str, Any]:
    """The fields of a :class:`~cdpr_fast.dynamics.Modes` from its dataset."""
    dims = ("mode", "cable", "component", "component_j", "axis", "nearby")
    r = _Reader(dataset, "Modes", dims, source)
    md, mc = ("mode",), ("mode", "component")
    counts = r.scalar("counts_at_fmax", int)
    threshold = r.scalar("platform_threshold", float)
    band = r.scalar("cable_band", float)
    nearby: tuple[NDArray[Any], ...] = ()
    k = int(r.ds.sizes["mode"])
    if not math.isnan(threshold):
        owner = r.ints("nearby_mode", ("nearby",))
        number = r.ints("nearby_number", ("nearby",))
        freq = r.floats("nearby_frequency", ("nearby",))
        share = r.floats("nearby_platform_share", ("nearby",))
        recs = []
        for i in range(k):
            j = np.flatnonzero(owner == i + 1)
            rec = np.zeros(j.size, dtype=_NEARBY_DTYPE)
            rec["number"], rec["frequency"], rec["platform_share"] = number[j], freq[j], share[j]
            recs.append(rec)
        nearby = tuple(recs)
    return {
        "frequencies": r.floats("frequencies", md),
        "multiplicity": r.ints("multiplicity", md).astype(np.int64),
        "mode_shapes": r.floats("mode_shapes", mc),
        "cable_displacements": r.floats("cable_displacements", ("mode", "cable", "axis")),
        "labels": r.texts("labels", md),
        "cable_energy_share": r.floats("cable_energy_share", md),
        "method": r.scalar("method", str),
        "counts_at_fmax": None if counts < 0 else counts,
        "platform_share": r.floats("platform_share", md),
        "participation": r.floats("participation", mc),
        "effective_mass": r.floats("effective_mass", mc),
        "mass_matrix": r.floats("mass_matrix", ("component", "component_j")),
        "direction": r.texts("direction", md),
        "mode_numbers": r.ints("mode_numbers", md).astype(np.int64),
        "nearby_cable_modes": nearby,
        "residual_share": r.scalar("residual_share", float),
        "search_top": r.scalar("search_top", float),
        "platform_threshold": None if math.isnan(threshold) else threshold,
        "cable_band": None if math.isnan(band) else band,
        "ill_conditioned": r.flags("ill_conditioned", md),
        "robot": r.robot(),
    }


def frequency_response_dataset(frf: FrequencyResponse) -> Dataset:
    """The dataset of a :class:`~cdpr_fast.dynamics.FrequencyResponse` (its ``to_xarray()``).

    ``receptance`` and ``accelerance`` are complex (a file holds their real and imaginary
    parts along :data:`COMPLEX_DIM`); rows (``component``) are the response, columns
    (``component_j``) the harmonic wrench.
    """
    robot = frf.robot
    h = np.asarray(frf.receptance)
    n, dof = int(h.shape[0]), int(h.shape[1])
    dims = ("frequency", "component", "component_j")
    v = {
        "receptance": _var(
            dims,
            h,
            _matrix_units(dof, "m/N", "m/(N m)", "rad/N", "rad/(N m)"),
            "receptance H = K_R^-1: displacement per unit harmonic force",
        ),
        "accelerance": _var(
            dims,
            frf.accelerance,
            _matrix_units(dof, "m/(s^2 N)", "m/(s^2 N m)", "rad/(s^2 N)", "rad/(s^2 N m)"),
            "accelerance -omega^2 H",
        ),
        "damping": _var((), frf.damping, "1", "loss factor of the cables"),
    }
    coords = {
        "frequency": _var(
            ("frequency",), np.asarray(frf.frequencies).reshape(n), "Hz", "frequency"
        ),
        **_coords(dof=dof, matrix=True),
    }
    return _dataset(v, coords, _base_attrs("FrequencyResponse", robot))


def frequency_response_fields(dataset: Dataset, source: str = "the dataset") -> dict[str, Any]:
    """The fields of a :class:`~cdpr_fast.dynamics.FrequencyResponse` from its dataset."""
    dims = ("frequency", "component", "component_j", "peak")
    r = _Reader(dataset, "FrequencyResponse", dims, source)
    d3 = ("frequency", "component", "component_j")
    return {
        "frequencies": r.floats("frequency", ("frequency",)),
        "receptance": r.complexes("receptance", d3),
        "accelerance": r.complexes("accelerance", d3),
        "damping": r.scalar("damping", float),
        "robot": r.robot(),
    }


def with_frf_peaks(
    dataset: Dataset, peaks: Sequence[FrfPeak | Mapping[str, Any]], dof: int
) -> Dataset:
    """``dataset`` (of a FrequencyResponse) with the peaks of ``|H_jj|`` along ``peak``.

    Parameters
    ----------
    dataset : xarray.Dataset
    peaks : sequence of FrfPeak or of their ``as_dict()``
        From :func:`~cdpr_fast.dynamics.frf_peaks`.
    dof : int
        The degree of freedom j of the peaks.
    """
    rows = [p if isinstance(p, Mapping) else p.as_dict() for p in peaks]
    name = COMPONENTS[dof]
    unit = "m/N" if dof < 3 else "rad/(N m)"
    pk = ("peak",)

    def col(key: str) -> list[Any]:
        return [p[key] for p in rows]

    v = {
        "peak_dof": _text((), name, "degree of freedom j of the peaks of |H_jj|"),
        "peak_frequency": _var(
            pk, np.array(col("frequency"), float), "Hz", "frequency of the peak of |H_jj|"
        ),
        "peak_magnitude": _var(pk, np.array(col("magnitude"), float), unit, "|H_jj| at the peak"),
        "peak_phase": _var(pk, np.array(col("phase"), float), "rad", "phase of H_jj at the peak"),
        "peak_mode_index": _int(
            pk,
            np.array([-1 if i is None else i for i in col("mode_index")], dtype=np.int64),
            "index (0-based) of the DSM mode the peak is tied to among those below the top "
            "of the band (-1: untied)",
        ),
        "peak_mode_frequency": _var(
            pk, np.array(col("mode_frequency"), float), "Hz", "its natural frequency"
        ),
        "peak_label": _text(
            pk, [lab or "" for lab in col("label")], "its label (platform or cable; empty: untied)"
        ),
        "peak_direction": _text(pk, [d or "" for d in col("direction")], "its direction"),
    }
    return dataset.assign(v)


# -- workspace -------------------------------------------------------------------------------

SWEEP_QUANTITIES: dict[str, tuple[str, str, str]] = {
    "tensions": ("statics", "N", "cable tension at the platform attachment (catenary)"),
    "tensions_spring": ("statics", "N", "cable tension (straight spring cables)"),
    "unstrained_lengths": ("statics", "m", "unstrained cable length (catenary)"),
    "length_difference": ("statics", "m", "unstrained length, catenary minus spring"),
    "max_lambda2": ("statics", "1", "largest Irvine parameter lambda^2 of the cables"),
    "min_translational_stiffness": (
        "stiffness",
        "N/m",
        "smallest eigenvalue of the translational block of the catenary stiffness",
    ),
    "min_translational_stiffness_spring": (
        "stiffness",
        "N/m",
        "smallest eigenvalue of the translational block of the spring stiffness",
    ),
    "min_rotational_stiffness": (
        "stiffness",
        "N m/rad",
        "smallest eigenvalue of the rotational block of the catenary stiffness",
    ),
    "min_rotational_stiffness_spring": (
        "stiffness",
        "N m/rad",
        "smallest eigenvalue of the rotational block of the spring stiffness",
    ),
    "pose_error_catenary": (
        "pose_error",
        "m",
        "norm of the position error under the load, catenary lengths held",
    ),
    "pose_error_spring": (
        "pose_error",
        "m",
        "norm of the position error under the load, spring lengths held",
    ),
    "rotation_error_catenary": (
        "pose_error",
        "rad",
        "norm of the rotation error under the load, catenary lengths held",
    ),
    "rotation_error_spring": (
        "pose_error",
        "rad",
        "norm of the rotation error under the load, spring lengths held",
    ),
    "pose_error_status": ("pose_error", "1", "status of the pose error"),
    "first_frequency_dsm": ("frequency", "Hz", "first natural frequency, DSM"),
    "first_frequency_spring": ("frequency", "Hz", "first natural frequency, spring stiffness"),
    "first_frequency_sag_static": (
        "frequency",
        "Hz",
        "first natural frequency, sag-static stiffness",
    ),
    "clamped_cable_modes_below_sag_static": (
        "frequency",
        "1",
        "clamped-cable natural frequencies below the first sag-static frequency",
    ),
    "frequency_status": ("frequency", "1", "status of the natural frequencies"),
    "first_platform_frequency_dsm": (
        "platform_frequency",
        "Hz",
        "first natural frequency with a platform share above the threshold, DSM",
    ),
    "cable_modes_near_first_platform_mode": (
        "platform_frequency",
        "1",
        "cable modes within the cable band of the first platform mode, DSM",
    ),
    "platform_frequency_status": ("platform_frequency", "1", "status of the platform frequency"),
}
"""Quantity group, unit and long name of each :attr:`SweepResult.data` key."""


def sweep_units(key: str) -> str:
    """The unit of the :attr:`~cdpr_fast.workspace.SweepResult.data` quantity ``key``.

    ``"unknown"`` for a key that :func:`~cdpr_fast.workspace.sweep` does not make.
    """
    return SWEEP_QUANTITIES[key][1] if key in SWEEP_QUANTITIES else "unknown"


def sweep_dataset(result: SweepResult) -> Dataset:
    """The dataset of a :class:`~cdpr_fast.workspace.SweepResult` (its ``to_xarray()``).

    Only the quantities the sweep was asked for are written (every key of ``data`` for a
    result that does not say, e.g. one built by hand).
    """
    robot = result.robot
    n = int(np.asarray(result.poses).shape[0])
    dof = robot.dof if robot is not None else 6
    coords: dict[str, Any]
    if result.grid_shape:
        dims: tuple[str, ...] = ("x", "y", "z")
        shape = tuple(result.grid_shape)
        coords = {
            k: _var(
                (k,), result.axes[k], "m", f"grid coordinate {k} of the platform reference point"
            )
            for k in dims
        }
    else:
        dims, shape = ("pose",), (n,)
        coords = _index("pose", n, "pose number")
    coords.update(_coords(cables=list(result.cable_names), dof=dof))
    asked = result.quantities
    v: dict[str, Any] = {}
    for key, value in result.data.items():
        group = SWEEP_QUANTITIES.get(key, ("", "", ""))[0]
        if asked is not None and group and group != "statics" and group not in asked:
            continue
        arr = np.asarray(value)
        vd = (*dims, "cable") if arr.ndim == 2 else dims
        arr = arr.reshape(*shape, *arr.shape[1:])
        if key.endswith("_status"):
            v[key] = _status(vd, arr, SWEEP_QUANTITIES.get(key, ("", "", key))[2])
        else:
            long_name = SWEEP_QUANTITIES.get(key, ("", "", key))[2]
            v[key] = _var(vd, arr, sweep_units(key), long_name)
    v["status"] = _status(dims, np.asarray(result.status).reshape(shape), "status of the pose")
    v["messages"] = _text(
        dims, np.array(result.messages, dtype=str).reshape(shape), "error message of the pose"
    )
    v["poses"] = _var(
        (*dims, "component"),
        np.asarray(result.poses)[:, :dof].reshape(*shape, dof),
        _pose_units(dof),
        "platform pose: position of the reference point, rotation vector",
    )
    attrs = _base_attrs("SweepResult", robot)
    attrs["load_wrench"] = np.asarray(result.load.get("wrench", np.zeros(6)), dtype=np.float64)
    attrs["load_wrench_units"] = _wrench_units(6)
    attrs["load_added_mass"] = float(result.load.get("added_mass", 0.0))
    attrs["load_added_mass_units"] = "kg"
    if asked is not None:
        attrs["quantities"] = " ".join(asked)
    return _dataset(v, coords, attrs)


# -- several results side by side ------------------------------------------------------------


def _filler(dtype: np.dtype[Any]) -> Any:
    return {"f": np.nan, "c": np.nan, "b": False, "U": "", "S": b"", "O": ""}.get(dtype.kind, -1)


def stack(members: Mapping[str, Dataset], dim: str) -> Dataset:
    """Datasets of results of one type side by side along a new dimension ``dim``.

    Parameters
    ----------
    members : mapping of str to xarray.Dataset
        Each from a ``to_xarray()`` of the same result type, keyed by the labels of ``dim``
        (e.g. ``{"catenary": ..., "spring": ...}`` along ``"model"``).
    dim : str
        The new dimension (a :data:`TABLE_DIMS` name, so CSV files number their rows by it).

    Returns
    -------
    xarray.Dataset
        A member's 0-d variable named ``dim`` becomes the coordinate. Dimensions of different
        sizes (``mode``: 6 spring modes, 12 DSM modes) are padded to the largest (NaN, -1,
        False or ""), with a variable ``<dimension>_count`` (``dim``) holding each member's
        size; a variable missing from a member is padding there.
        ``cls.from_xarray(dataset.sel({dim: key}))`` gives a member back.

    Raises
    ------
    InvalidInputError
        No members, members of different result types, a 0-d ``dim`` variable that differs
        from its key, or ``dim`` already a dimension.
    """
    xr = require_xarray()
    keys = list(members)
    if not keys:
        raise _invalid("members", "expected at least one dataset")
    parts = [members[k] for k in keys]
    kinds = {p.attrs.get("cdpr_fast_result") for p in parts}
    if len(kinds) != 1:
        raise _invalid("members", f"expected results of one type, got {sorted(map(str, kinds))}")
    clean = []
    for key, p in zip(keys, parts, strict=True):
        if dim in p.dims:
            raise _invalid("dim", f"{dim!r} is already a dimension of the member {key!r}")
        if dim in p.variables:
            if p[dim].ndim != 0 or str(p[dim].values) != key:
                raise _invalid("members", f"member {key!r} has {dim} = {p[dim].values!r}")
            p = p.drop_vars(dim)
        clean.append(p)
    sizes: dict[str, int] = {}
    for p in clean:
        for d, size in p.sizes.items():
            sizes[str(d)] = max(sizes.get(str(d), 0), int(size))
    padded_dims = [d for d in sizes if any(int(p.sizes.get(d, 0)) != sizes[d] for p in clean)]
    for d in padded_dims:
        for p in clean:
            if d in p.indexes and not _counts(np.asarray(p.indexes[d])):
                raise _invalid("members", f"cannot pad {d!r}: its coordinates are not 1, 2, ...")
    starts = {  # where the padded index coordinates count from (0 or 1)
        d: next((int(p.indexes[d][0]) for p in clean if d in p.indexes and p.sizes[d]), 1)
        for d in padded_dims
    }
    names = list(dict.fromkeys(n for p in clean for n in p.data_vars))
    templates = {n: next(p[n] for p in clean if n in p.data_vars) for n in names}
    out = []
    for p in clean:
        variables = {}
        for n in names:
            t = templates[n]
            shape = tuple(sizes[d] for d in t.dims)
            data = np.full(shape, _filler(t.dtype), dtype=t.dtype)
            if n in p.data_vars:
                src = p[n].values
                data[tuple(slice(0, s) for s in src.shape)] = src
            variables[n] = (t.dims, data, dict(t.attrs))
        for d in padded_dims:
            variables[f"{d}_count"] = _int(
                (), int(p.sizes.get(d, 0)), f"entries of {d} held (the rest is padding)"
            )
        coords = {}
        for c in p.coords:
            cv = p[c]
            if cv.dims == (c,) and c in padded_dims:
                index = np.arange(starts[c], starts[c] + sizes[c]).astype(cv.dtype)
                coords[c] = (cv.dims, index, dict(cv.attrs))
            else:
                coords[c] = (cv.dims, cv.values, dict(cv.attrs))
        for d in padded_dims:  # a dimension a member lacks but another has a coordinate for
            if d not in coords:
                first = next((q[d] for q in clean if d in q.coords), None)
                if first is not None:
                    index = np.arange(starts[d], starts[d] + sizes[d]).astype(first.dtype)
                    coords[d] = ((d,), index, dict(first.attrs))
        out.append(xr.Dataset(variables, coords=coords, attrs=dict(p.attrs)))
    ds = xr.concat(
        out,
        dim=dim,
        data_vars="all",
        coords="minimal",
        compat="equals",
        join="exact",
        combine_attrs="override",
    )
    return ds.assign_coords({dim: _text((dim,), keys, f"the results side by side ({dim})")})


def _counts(values: NDArray[Any]) -> bool:
    """Integers counting up by one (0, 1, ... or 1, 2, ...): padding extends them."""
    if values.dtype.kind not in "iu":
        return False
    return values.size == 0 or bool(
        np.array_equal(values, np.arange(values[0], values[0] + values.size))
    )


# -- reading datasets back -------------------------------------------------------------------


class _Reader:
    """The checked variables of a result's dataset, with errors naming where it came from."""

    def __init__(self, ds: Dataset, result: str, dims: Sequence[str], source: str) -> None:
        self.result, self.source = result, source
        self.field = "dataset" if source == "the dataset" else "path"
        xr = require_xarray()
        if not isinstance(ds, xr.Dataset):
            raise _invalid("dataset", f"expected an xarray.Dataset, got {type(ds).__name__}")
        kind = ds.attrs.get("cdpr_fast_result")
        if kind != result:
            what = f"a {kind}" if isinstance(kind, str) else "no cdpr_fast result"
            raise self.error(f"it holds {what}, not a {result}")
        extra = [str(d) for d in ds.dims if d not in dims]
        if extra:
            d = extra[0]
            labels = ", ".join(map(str, ds[d].values)) if d in ds.coords else ""
            raise self.error(
                f"it holds {ds.sizes[d]} results along {d!r} ({labels}): select one, e.g. "
                f"{result}.from_xarray(cdpr_fast.datasets.read(path).sel({d}=...))"
            )
        for name in [n for n in ds.data_vars if str(n).endswith("_count")]:
            d = str(name)[: -len("_count")]
            if d in ds.dims and ds[name].ndim == 0:
                ds = ds.isel({d: slice(0, int(ds[name].values))}).drop_vars(name)
        self.ds = ds

    def error(self, reason: str) -> InvalidInputError:
        return _invalid(self.field, f"{self.source}: not a {self.result} ({reason})")

    def values(self, name: str, dims: Sequence[str] | None, kinds: str) -> NDArray[Any]:
        if name not in self.ds.variables:
            raise self.error(f"no variable {name!r}")
        var = self.ds[name]
        if dims is not None and tuple(var.dims) != tuple(dims):
            raise self.error(f"{name}: expected dimensions {tuple(dims)}, got {var.dims}")
        arr = np.asarray(var.values)
        if arr.dtype.kind not in kinds:
            raise self.error(f"{name}: unexpected type {arr.dtype}")
        return arr

    def floats(self, name: str, dims: Sequence[str]) -> NDArray[np.float64]:
        return np.array(self.values(name, dims, "iuf"), dtype=np.float64)

    def complexes(self, name: str, dims: Sequence[str]) -> NDArray[np.complex128]:
        return np.array(self.values(name, dims, "iufc"), dtype=np.complex128)

    def ints(self, name: str, dims: Sequence[str]) -> NDArray[np.int32]:
        return np.array(self.values(name, dims, "iu"), dtype=np.int32)

    def flags(self, name: str, dims: Sequence[str]) -> NDArray[np.bool_]:
        return np.array(self.values(name, dims, "b"), dtype=bool)

    def texts(self, name: str, dims: Sequence[str]) -> list[str]:
        return [str(s) for s in self.values(name, dims, "UO").reshape(-1)]

    def scalar(self, name: str, kind: Callable[[Any], Any]) -> Any:
        kinds = {float: "iuf", int: "iu", bool: "b", str: "UO"}[kind]  # type: ignore[index]
        return kind(self.values(name, (), kinds)[()])

    def dof(self) -> int:
        return int(self.ds.sizes["component"]) if "component" in self.ds.dims else 6

    def six(self, name: str, dims: Sequence[str]) -> NDArray[np.float64]:
        """A variable along ``component``, padded with zeros to 6 (a point platform has 3)."""
        arr = self.floats(name, (*dims, "component"))
        if arr.shape[-1] == 6:
            return arr
        if arr.shape[-1] != 3:
            raise self.error(f"{name}: expected 3 or 6 components, got {arr.shape[-1]}")
        # A point platform: zero rotation (moment), NaN where the item failed (NaN position).
        failed = np.isnan(arr).any(axis=-1, keepdims=True)
        return np.concatenate([arr, np.where(failed, np.nan, np.zeros(arr.shape))], axis=-1)

    def pose(self, name: str) -> Pose:
        p = self.six(name, ())
        return Pose(position=p[:3], rotation=p[3:])

    def robot(self, *, required: bool = False) -> Robot | None:
        return robot_of(self.ds, self.source, required=required, result=self.result)


def robot_of(
    dataset: Dataset,
    source: str = "the dataset",
    *,
    required: bool = False,
    result: str = "cdpr_fast result",
) -> Robot | None:
    """The robot of a result's dataset, from its ``robot`` attribute (None if it has none).

    Raises
    ------
    InvalidInputError
        ``required`` and the attribute is missing, or its text is not a valid robot
        (``field`` is ``"path"``, or ``"dataset"`` when ``source`` is ``"the dataset"``).
    """
    field = "dataset" if source == "the dataset" else "path"
    text = dataset.attrs.get("robot")
    if text is None:
        if required:
            raise _invalid(field, f"{source}: not a {result} (no robot attribute)")
        return None
    try:
        robot = Robot.from_toml_string(str(text), source=f"{source}, attribute robot")
    except (InvalidConfigError, InvalidInputError) as exc:
        raise _invalid(field, f"{source}: its robot attribute is not a robot ({exc})") from None
    names = [str(c) for c in np.asarray(dataset["cable"].values)] if "cable" in dataset else None
    if names is not None and names != list(robot.cable_names):
        raise _invalid(field, f"{source}: cable names {names} are not the robot's")
    return robot


# -- files -----------------------------------------------------------------------------------


def check_output(
    path: object, *, overwrite: bool = False, formats: Sequence[str] = FORMATS
) -> Path:
    """The path of a file about to be written, checked before any work.

    Parameters
    ----------
    path : str or os.PathLike
        Ends in one of ``formats``; its directory must exist.
    overwrite : bool, optional
        Allow replacing an existing file.
    formats : sequence of str, optional
        The accepted extensions.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    InvalidInputError
        Not a path, another extension, a missing directory, or an existing file without
        ``overwrite`` (``field`` ``"path"``; ``"overwrite"`` when it is not a bool).
    """
    p = Path(path_argument("path", path))
    if not isinstance(overwrite, (bool, np.bool_)):
        raise _invalid("overwrite", f"expected True or False, got {overwrite!r}")
    if p.suffix.lower() not in formats:
        names = ", ".join(formats[:-1]) + " or " + formats[-1] if len(formats) > 1 else formats[0]
        raise _invalid("path", f"expected a file name ending in {names}, got {p.name!r}")
    if not p.parent.is_dir():
        raise _invalid("path", f"{p}: directory {str(p.parent)!r} does not exist")
    if not overwrite and os.path.lexists(p):
        raise _invalid("path", f"{p}: the file exists (pass overwrite=True to replace it)")
    return p


def write(dataset: Dataset, path: object, *, overwrite: bool = False) -> Path:
    """Write a result's dataset to a file, its format by the extension.

    ``.nc``: netCDF-3 (through xarray's scipy engine); ``.csv``: one row per entry of the
    dataset's :data:`TABLE_DIMS` (pose, load, mode, frequency, ...), one column per quantity ×
    cable/component, the unit in each header (``tensions_c1 [N]``), after a first line ``# ``
    holding the attributes and the variables that are not per row as JSON; ``.json``: the
    layout of ``xarray.Dataset.to_dict`` with a ``dtype`` per variable, NaN as ``null``.
    Booleans are int8 with ``flag_values`` 0, 1 and ``flag_meanings`` ``"false true"``,
    complex numbers a trailing :data:`COMPLEX_DIM` dimension (``real``, ``imag``); :func:`read`
    undoes both.

    Parameters
    ----------
    dataset : xarray.Dataset
        From a result's ``to_xarray()`` (or :func:`stack`).
    path : str or os.PathLike
        Ending in ``.nc``, ``.csv`` or ``.json``; its directory must exist.
    overwrite : bool, optional
        Replace an existing file (default: refuse it).

    Returns
    -------
    pathlib.Path
        ``path``, written whole or not at all (a temporary sibling renamed onto it).

    Raises
    ------
    InvalidInputError
        As :func:`check_output`, or the file cannot be written (``field`` ``"path"``).
    MissingDependencyError
        xarray is not installed.
    """
    p = check_output(path, overwrite=overwrite)
    xr = require_xarray()
    if not isinstance(dataset, xr.Dataset):
        raise _invalid("dataset", f"expected an xarray.Dataset, got {type(dataset).__name__}")
    encoded = _encode(dataset)
    writers: dict[str, Callable[[Dataset, BinaryIO], None]] = {
        ".nc": _write_netcdf,
        ".csv": _write_csv,
        ".json": _write_json,
    }
    writer = writers[p.suffix.lower()]
    write_whole(p, lambda f: writer(encoded, f), overwrite=bool(overwrite))
    return p


def read(path: object) -> Dataset:
    """Read a file written by :func:`write` (or a result's ``save``) as a dataset.

    Parameters
    ----------
    path : str or os.PathLike
        A ``.nc``, ``.csv`` or ``.json`` file.

    Returns
    -------
    xarray.Dataset
        As the ``to_xarray()`` it was written from: booleans, complex numbers and strings
        restored; integers are int32.

    Raises
    ------
    InvalidInputError
        Another extension, a missing or unreadable file, or one that is not a cdpr_fast
        result file (``field`` ``"path"``; the message names the file).
    MissingDependencyError
        xarray is not installed.
    """
    p = Path(path_argument("path", path))
    suffix = p.suffix.lower()
    if suffix not in FORMATS:
        raise _invalid("path", f"expected a file name ending in {_SUFFIXES}, got {p.name!r}")
    xr = require_xarray()
    try:
        raw = p.read_bytes()
    except FileNotFoundError:
        raise _invalid("path", f"{p}: file not found") from None
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise _invalid("path", f"{p}: cannot read the file ({reason})") from None
    try:
        if suffix == ".nc":
            if raw[:3] != b"CDF":
                raise ValueError("not a netCDF-3 file")
            ds = xr.load_dataset(io.BytesIO(raw), engine="scipy")
            empty = str(ds.attrs.pop(_EMPTY_DIMS, "")).split()
            ds = ds.isel({d: slice(0, 0) for d in empty})
        elif suffix == ".csv":
            ds = _read_csv(xr, raw.decode("utf-8"))
        else:
            ds = _read_json(xr, raw.decode("utf-8"))
        ds = _decode(xr, ds)
    except MemoryError:
        raise
    except Exception as exc:  # truncated or foreign files fail in many ways
        reason = str(exc.args[0]) if isinstance(exc, KeyError) and exc.args else str(exc)
        raise _invalid(
            "path", f"{p}: not a cdpr_fast result file ({type(exc).__name__}: {reason})"
        ) from None
    if not isinstance(ds.attrs.get("cdpr_fast_result"), str):
        raise _invalid("path", f"{p}: not a cdpr_fast result file (no cdpr_fast_result attribute)")
    return ds


def _encode(ds: Dataset) -> Dataset:
    """Booleans as int8 flags, complex numbers along ``complex_part``, int64 as int32."""
    xr = require_xarray()
    any_complex = False

    def encoded(var: Any) -> Any:
        nonlocal any_complex
        data, attrs, dims = np.asarray(var.values), dict(var.attrs), tuple(var.dims)
        if data.dtype.kind == "b":
            attrs.update(flag_values=np.array([0, 1], np.int8), flag_meanings=_BOOLEAN_FLAGS)
            return dims, data.astype(np.int8), attrs
        if data.dtype.kind == "c":
            any_complex = True
            return (*dims, COMPLEX_DIM), np.stack([data.real, data.imag], axis=-1), attrs
        if data.dtype.kind in "iu" and data.dtype != np.int32 and data.dtype.itemsize >= 4:
            info = np.iinfo(np.int32)
            if data.size and (data.min() < info.min or data.max() > info.max):
                raise _invalid("dataset", f"{var.name}: integers beyond the int32 range")
            return dims, data.astype(np.int32), attrs
        if data.dtype.kind == "O":
            return dims, np.array(data.tolist(), dtype=str).reshape(data.shape), attrs
        return dims, data, attrs

    data_vars = {n: encoded(v) for n, v in ds.data_vars.items()}
    coords = {n: encoded(v) for n, v in ds.coords.items()}
    if any_complex:
        coords[COMPLEX_DIM] = _text((COMPLEX_DIM,), ["real", "imag"], "part of a complex number")
    return xr.Dataset(data_vars, coords=coords, attrs=dict(ds.attrs))


def _decode(xr: Any, ds: Dataset) -> Dataset:
    """Undo :func:`_encode`: booleans, complex numbers; strings as ``str`` arrays."""

    def decoded(var: Any) -> Any:
        data, attrs, dims = np.asarray(var.values), dict(var.attrs), tuple(var.dims)
        if attrs.get("flag_meanings") == _BOOLEAN_FLAGS and data.dtype.kind in "iu":
            attrs.pop("flag_meanings")
            attrs.pop("flag_values", None)
            return dims, data.astype(bool), attrs
        if dims and dims[-1] == COMPLEX_DIM and data.dtype.kind == "f":
            return dims[:-1], data[..., 0] + 1j * data[..., 1], attrs
        if data.dtype.kind in "OSU":
            text = [s.decode("utf-8") if isinstance(s, bytes) else str(s) for s in data.flat]
            return dims, np.array(text, dtype=str).reshape(data.shape), attrs
        if "flag_values" in attrs:
            attrs["flag_values"] = np.asarray(attrs["flag_values"], dtype=data.dtype)
        return dims, data, attrs

    data_vars = {n: decoded(v) for n, v in ds.data_vars.items()}
    coords = {n: decoded(v) for n, v in ds.coords.items() if n != COMPLEX_DIM}
    attrs = {k: (np.asarray(v) if isinstance(v, list) else v) for k, v in ds.attrs.items()}
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


_EMPTY_DIMS = "cdpr_fast_empty_dims"


def _write_netcdf(ds: Dataset, f: BinaryIO) -> None:
    # netCDF-3 takes a dimension of length 0 for its one unlimited dimension: a variable with a
    # second one, or with one that is not its first, cannot be written. Such dimensions are
    # written with one entry of padding, named in an attribute; read() drops it.
    empty = [str(d) for d, n in ds.sizes.items() if n == 0]
    if empty:
        xr = require_xarray()

        def padded(var: Any) -> Any:
            shape = tuple(1 if d in empty else int(ds.sizes[d]) for d in var.dims)
            return var.dims, np.full(shape, _filler(var.dtype), dtype=var.dtype), dict(var.attrs)

        def kept(var: Any) -> Any:
            return padded(var) if set(var.dims) & set(empty) else var

        ds = xr.Dataset(
            {n: kept(v) for n, v in ds.data_vars.items()},
            coords={n: kept(v) for n, v in ds.coords.items()},
            attrs={**ds.attrs, _EMPTY_DIMS: " ".join(empty)},
        )
    ds.to_netcdf(f, engine="scipy")


# JSON: the layout of xarray.Dataset.to_dict, with the dtype of each variable; non-finite floats
# as null (NaN), "inf", "-inf" (strict JSON has no NaN).


def _json_data(data: NDArray[Any]) -> Any:
    if data.dtype.kind == "f":
        obj = data.astype(object)
        obj[np.isnan(data)] = None
        obj[data == np.inf] = "inf"
        obj[data == -np.inf] = "-inf"
        return obj.tolist()
    return data.tolist()


def _json_attr(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return _json_data(value)
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None if math.isnan(value) else ("inf" if value > 0 else "-inf")
    return value


def _json_variable(var: Any) -> dict[str, Any]:
    data = np.asarray(var.values)
    return {
        "dims": list(var.dims),
        "dtype": "str" if data.dtype.kind in "OU" else str(data.dtype),
        "attrs": {k: _json_attr(v) for k, v in var.attrs.items()},
        "data": _json_data(data),
    }


def _json_document(ds: Dataset) -> dict[str, Any]:
    return {
        "attrs": {k: _json_attr(v) for k, v in ds.attrs.items()},
        "dims": {str(k): int(v) for k, v in ds.sizes.items()},
        "coords": {str(n): _json_variable(v) for n, v in ds.coords.items()},
        "data_vars": {str(n): _json_variable(v) for n, v in ds.data_vars.items()},
    }


def _write_json(ds: Dataset, f: BinaryIO) -> None:
    text = json.dumps(_json_document(ds), ensure_ascii=False, allow_nan=False)
    f.write(text.encode("utf-8") + b"\n")


def _from_json_data(data: Any, dtype: str, shape: tuple[int, ...]) -> NDArray[Any]:
    if dtype == "str":
        return np.array(data, dtype=str).reshape(shape)
    if np.dtype(dtype).kind == "f":
        obj = np.array(data, dtype=object).reshape(shape)
        to_float = np.frompyfunc(lambda v: math.nan if v is None else float(v), 1, 1)
        return np.asarray(to_float(obj), dtype=dtype).reshape(shape)
    return np.array(data, dtype=dtype).reshape(shape)


def _json_value(value: Any) -> Any:
    if isinstance(value, list):
        if all(isinstance(v, (int, float)) or v is None for v in value):
            return np.array([math.nan if v is None else v for v in value])
        return value
    return value


def _read_json(xr: Any, text: str) -> Dataset:
    doc = json.loads(text)
    sizes = {str(k): int(v) for k, v in doc["dims"].items()}

    def variable(spec: Mapping[str, Any]) -> Any:
        dims = tuple(spec["dims"])
        shape = tuple(sizes[d] for d in dims)
        attrs = {k: _json_value(v) for k, v in spec["attrs"].items()}
        return dims, _from_json_data(spec["data"], spec["dtype"], shape), attrs

    coords = {n: variable(s) for n, s in doc["coords"].items()}
    data_vars = {n: variable(s) for n, s in doc["data_vars"].items()}
    attrs = {k: _json_value(v) for k, v in doc["attrs"].items()}
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


# CSV: "# " and the JSON of what is not per row, then the table.

_CSV_MARK = "cdpr_fast_csv"


def _labels(ds: Dataset, dim: str) -> list[str]:
    if dim in ds.coords and ds[dim].ndim == 1:
        return [str(v) for v in np.asarray(ds[dim].values)]
    return [str(i) for i in range(int(ds.sizes[dim]))]


def _columns(ds: Dataset, name: str, dims: Sequence[str], units: str) -> list[str]:
    """Header names of a per-row variable: ``name_<label>... [unit]``, C order."""
    lists = [_labels(ds, d) for d in dims]
    out = []
    for combo in _product(lists):
        labels = dict(zip(dims, combo, strict=True))
        unit = element_unit(units, labels.get("component"), labels.get("component_j"))
        out.append("_".join([name, *combo]) + f" [{unit}]")
    return out


def _product(lists: Sequence[Sequence[str]]) -> Iterable[tuple[str, ...]]:
    if not lists:
        yield ()
        return
    for head in lists[0]:
        for tail in _product(lists[1:]):
            yield (head, *tail)


def _csv_cell(value: Any, kind: str) -> str:
    if kind == "f":
        return repr(float(value))
    if kind in "iu":
        return str(int(value))
    return str(value)


def _write_csv(ds: Dataset, f: BinaryIO) -> None:
    rows = [d for d in TABLE_DIMS if d in ds.dims]
    shape = tuple(int(ds.sizes[d]) for d in rows)
    n = math.prod(shape)
    table: list[tuple[list[str], NDArray[Any]]] = []
    columns: list[dict[str, Any]] = []
    rest: dict[str, Any] = {}
    everything = {**dict(ds.coords), **dict(ds.data_vars)}
    ordered = [*(d for d in rows if d in everything), *(k for k in everything if k not in rows)]
    for name in ordered:
        var = everything[name]
        dims = tuple(str(d) for d in var.dims)
        units = str(var.attrs.get("units", ""))
        if name in rows and n == 0:  # no rows to hold it
            rest[str(name)] = {**_json_variable(var), "coord": True}
            continue
        if name in rows:  # a row coordinate, broadcast over the other row dimensions
            k = rows.index(name)
            along = [1] * len(rows)
            along[k] = shape[k]
            data = np.broadcast_to(np.asarray(var.values).reshape(along), shape).reshape(n, 1)
            header = [f"{name} [{units}]"]
        elif set(rows) <= set(dims) and (rows or name not in ds.coords):
            others = [d for d in dims if d not in rows]
            width = math.prod(int(ds.sizes[d]) for d in others)
            data = np.asarray(var.transpose(*rows, *others).values).reshape(n, width)
            header = _columns(ds, str(name), others, units)
        else:  # not per row: in the metadata line
            rest[str(name)] = {**_json_variable(var), "coord": name in ds.coords}
            continue
        spec = _json_variable(var)
        del spec["data"]
        columns.append({"name": str(name), "coord": name in ds.coords, **spec})
        table.append((header, data))
    meta = {
        _CSV_MARK: FILE_FORMAT,
        "attrs": {k: _json_attr(v) for k, v in ds.attrs.items()},
        "dims": {str(k): int(v) for k, v in ds.sizes.items()},
        "rows": rows,
        "columns": columns,
        "variables": rest,
    }
    text = io.StringIO()
    text.write("# " + json.dumps(meta, ensure_ascii=False, allow_nan=False) + "\n")
    w = csv.writer(text, lineterminator="\n")
    w.writerow([h for header, _ in table for h in header])
    kinds = [data.dtype.kind for _, data in table]
    for i in range(n):
        w.writerow(
            [
                _csv_cell(v, kind)
                for (_, data), kind in zip(table, kinds, strict=True)
                for v in data[i]
            ]
        )
    f.write(text.getvalue().encode("utf-8"))


def _csv_block(block: list[list[str]], dtype: str) -> NDArray[Any]:
    if dtype == "str":
        return np.array(block, dtype=str)
    if np.dtype(dtype).kind == "f":
        return np.array([[float(c) for c in b] for b in block], dtype=dtype)
    return np.array([[int(c) for c in b] for b in block], dtype=dtype)


def _read_csv(xr: Any, text: str) -> Dataset:
    first, _, body = text.partition("\n")
    if not first.startswith("# "):
        raise ValueError("no '# ' metadata line")
    meta = json.loads(first[2:])
    if not isinstance(meta, dict) or meta.get(_CSV_MARK) != FILE_FORMAT:
        raise ValueError("not a cdpr_fast CSV file")
    sizes = {str(k): int(v) for k, v in meta["dims"].items()}
    rows = [str(d) for d in meta["rows"]]
    shape = tuple(sizes[d] for d in rows)
    n = math.prod(shape)
    lines = list(csv.reader(io.StringIO(body)))
    if len(lines) != n + 1:
        raise ValueError(f"expected a header and {n} rows, got {len(lines)} lines")
    header, cells = lines[0], lines[1:]
    coords: dict[str, Any] = {}
    data_vars: dict[str, Any] = {}
    for name, spec in meta["variables"].items():
        dims = tuple(spec["dims"])
        arr = _from_json_data(spec["data"], spec["dtype"], tuple(sizes[d] for d in dims))
        attrs = {k: _json_value(v) for k, v in spec["attrs"].items()}
        (coords if spec["coord"] else data_vars)[name] = (dims, arr, attrs)
    at = 0
    for col in meta["columns"]:
        name, dims = str(col["name"]), tuple(str(d) for d in col["dims"])
        others = [d for d in dims if d not in rows]
        width = 1 if name in rows else math.prod(sizes[d] for d in others)
        block = [r[at : at + width] for r in cells]
        if any(len(b) != width for b in block):
            raise ValueError(f"{name}: rows too short")
        at += width
        arr = _csv_block(block, col["dtype"]).reshape(n, width)
        if name in rows:  # a row coordinate: its values along its own dimension
            k = rows.index(name)
            arr = np.moveaxis(arr.reshape(shape), k, 0).reshape(shape[k], -1)[:, 0]
        else:
            order = (*rows, *others)
            arr = arr.reshape(tuple(sizes[d] for d in order))
            arr = np.transpose(arr, [order.index(d) for d in dims])
        attrs = {k: _json_value(v) for k, v in col["attrs"].items()}
        (coords if col["coord"] else data_vars)[name] = (dims, arr, attrs)
    if at != len(header):
        raise ValueError(f"expected {at} columns, the header has {len(header)}")
    attrs = {k: _json_value(v) for k, v in meta["attrs"].items()}
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)
