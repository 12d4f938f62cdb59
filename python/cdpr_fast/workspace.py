"""Workspace sweeps: statics, stiffness, pose error and first natural frequency over many poses.

:func:`sweep` evaluates, at every pose, in one rayon-parallel Rust batch (per-pose status, NaN
for failed poses, never an exception halfway): wrench feasibility (the inverse statics of both
models), tensions, unstrained lengths and their difference to the straight-cable model, the
largest Irvine parameter λ², the smallest eigenvalues of the translational and rotational
blocks of the Cartesian stiffness (catenary and spring), the pose error under a working load
(lengths held at each model's inverse solution), the first natural frequency (DSM by
Wittrick–Williams, spring and sag-static by eigenvalues) and the number of clamped-cable modes
below the first platform (sag-static) frequency. It runs locally, or on a Dask cluster with
``client=`` (chunks of poses per task, the robot sent once; identical results).

The first DSM frequency of every pose of a chunk is found by the package's one
Wittrick–Williams search, :func:`cdpr_fast.dynamics.wittrick_williams_roots`, driving the
batched counts of the chunk's DSMs (kept on the Rust side by the sweep), vectorised over poses;
the first platform mode by :func:`cdpr_fast.sweep_modes.first_platform_modes`.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from .catenary import report_failures
from .dynamics import wittrick_williams_roots
from .errors import (
    STATUS_DEGENERATE,
    STATUS_NOT_CONVERGED,
    STATUS_OK,
    CdprError,
    ClusterError,
    InvalidInputError,
    check_int,
    check_threads,
)
from .files import path_argument, write_whole
from .pose import Pose, real_array
from .robot import Robot
from .statics import core_robot, load_of, poses_array
from .sweep_modes import first_platform_modes

__all__ = ["PoseGrid", "SweepResult", "grid", "sweep"]

FloatArray = NDArray[np.float64]
QUANTITIES = ("statics", "stiffness", "pose_error", "frequency", "platform_frequency")
PER_CABLE = ("tensions", "tensions_spring", "unstrained_lengths", "length_difference")
RTOL_FREQUENCY = 1e-9
"""Relative tolerance of the first DSM frequency of each pose (bisection width)."""
MAX_DOUBLINGS = 60
"""Doublings of the sag-static frequency tried to bracket the first DSM mode (2⁶⁰: no mode)."""


_invalid = InvalidInputError.of


class PoseGrid(np.ndarray):
    """Poses ``(N, 6)`` of a regular grid, remembering its axes.

    Attributes
    ----------
    grid_shape : tuple of int
        ``(nx, ny, nz)``; the poses are in C order over it.
    axes : dict of str to numpy.ndarray
        The coordinates along ``x``, ``y``, ``z`` [m].
    """

    grid_shape: tuple[int, ...]
    axes: dict[str, FloatArray]

    def __array_finalize__(self, obj: Any) -> None:
        self.grid_shape = getattr(obj, "grid_shape", ())
        self.axes = getattr(obj, "axes", {})


MAX_POSES = 10_000_000
"""Default limit on the number of poses :func:`grid` makes (its ``max_poses=`` raises it).

``10⁷`` poses take 480 MB as ``(N, 6)`` float64, before any result of :func:`sweep`.
"""
MAX_COORDINATE = 1e6
"""Largest ``|value|`` [m] of a grid coordinate (1000 km, beyond any cable robot)."""


def _shown(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _coordinate(name: str, value: object, what: str) -> float:
    """A finite grid coordinate [m] (``what`` says which, e.g. "the lower bound")."""
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, (bool, np.bool_)):
        raise _invalid(name, f"{what} must be a number, got {value!r} (a boolean)")
    if not isinstance(value, (int, float, np.integer, np.floating)):
        raise _invalid(name, f"{what} must be a real number, got {_shown(value)}")
    try:
        v = float(value)
    except OverflowError:
        v = math.inf if value > 0 else -math.inf
        raise _invalid(
            name, f"{what} {_shown(value)} m is beyond ±{MAX_COORDINATE:g} m", v
        ) from None
    if not np.isfinite(v):
        raise _invalid(name, f"{what} must be finite, got {v!r}", v)
    if abs(v) > MAX_COORDINATE:
        raise _invalid(name, f"{what} {v!r} m is beyond ±{MAX_COORDINATE:g} m (MAX_COORDINATE)", v)
    return v + 0.0


def _axis_spec(name: str, spec: object, max_poses: int) -> tuple[float, float, int]:
    """Check one axis of :func:`grid`, allocating nothing: ``(lo, hi, n)``."""
    if np.ndim(spec) == 0:  # type: ignore[arg-type]
        v = _coordinate(name, spec, "the value")
        return v, v, 1
    lo: object
    hi: object
    n: object
    try:
        lo, hi, n = spec  # type: ignore[misc]
    except (TypeError, ValueError):
        raise _invalid(name, f"expected a value or (lo, hi, n), got {spec!r}") from None
    if isinstance(n, (bool, np.bool_)) or not isinstance(n, (int, np.integer)) or n < 1:
        raise _invalid(name, f"the number of points must be a positive integer, got {_shown(n)}")
    if n > max_poses:
        raise _invalid(
            name,
            f"{_shown(int(n))} points exceed max_poses = {max_poses} (pass a larger max_poses= to "
            "grid to allow more poses)",
        )
    return (
        _coordinate(name, lo, "the lower bound"),
        _coordinate(name, hi, "the upper bound"),
        int(n),
    )


def grid(
    robot: Robot,
    *,
    x: float | tuple[float, float, int],
    y: float | tuple[float, float, int],
    z: float | tuple[float, float, int],
    rotation: ArrayLike = (0.0, 0.0, 0.0),
    max_poses: int = MAX_POSES,
) -> PoseGrid:
    """A box (or slice, with a fixed coordinate) of poses with one orientation.

    Parameters
    ----------
    robot : Robot
        The robot (a point platform needs zero rotation).
    x, y, z : float or (lo, hi, n)
        A fixed coordinate [m] or ``n`` evenly spaced values from ``lo`` to ``hi``. Values are
        finite real numbers (not booleans) within ±:data:`MAX_COORDINATE` (1e6 m); ``n`` is a
        positive integer.
    rotation : array_like, shape (3,), optional
        Rotation vector of every pose [rad].
    max_poses : int, optional
        Largest number of poses ``nx·ny·nz`` allowed, checked before anything is allocated.
        Default :data:`MAX_POSES` (10⁷).

    Returns
    -------
    PoseGrid
        ``(nx·ny·nz, 6)`` poses in C order over ``(x, y, z)``.

    Raises
    ------
    InvalidInputError
        If an axis is not a finite value or ``(lo, hi, n)`` as above, the grid would have more
        than ``max_poses`` poses (the error names the axis), or ``rotation`` is not 3 finite
        real numbers (zero for a point platform).
    """
    if not isinstance(robot, Robot):
        raise _invalid("robot", f"expected a Robot, got {type(robot).__name__}")
    limit = check_int("max_poses", max_poses)
    specs = {k: _axis_spec(k, v, limit) for k, v in (("x", x), ("y", y), ("z", z))}
    shape = tuple(n for _, _, n in specs.values())
    total = shape[0] * shape[1] * shape[2]
    if total > limit:
        widest = max(specs, key=lambda k: specs[k][2])
        raise _invalid(
            widest,
            f"{specs[widest][2]} points make {shape[0]} × {shape[1]} × {shape[2]} = {total} "
            f"poses (x × y × z), more than max_poses = {limit} (pass a larger max_poses= to "
            "grid to allow more poses)",
        )
    rot = real_array("rotation", rotation, None).reshape(-1)
    if rot.size != 3:
        raise _invalid("rotation", f"expected 3 finite numbers, got {rot.tolist()}")
    if robot.platform.kind == "point" and np.any(rot != 0):
        raise _invalid("rotation", "a point platform has no orientation")
    axes = {k: np.linspace(lo, hi, n) for k, (lo, hi, n) in specs.items()}
    poses = np.empty((total, 6))
    view = poses.reshape(*shape, 6)
    view[..., 0] = axes["x"][:, None, None]
    view[..., 1] = axes["y"][None, :, None]
    view[..., 2] = axes["z"][None, None, :]
    view[..., 3:] = rot
    out = poses.view(PoseGrid)
    out.grid_shape = shape
    out.axes = axes
    return out


SWEEP_FILE_SUFFIXES = (".npz", ".nc")
"""The formats of :meth:`SweepResult.save` and :meth:`SweepResult.load_file` of their own: numpy
``.npz`` and netCDF-3 ``.nc`` (both also take ``.json``, and ``load_file`` the CSV table of
:func:`cdpr_fast.datasets.write`; docs/results.md#files)."""


def _sweep_path(path: object, hint: str = "") -> Path:
    """A :meth:`SweepResult.save` / :meth:`SweepResult.load_file` path, checked."""
    p = Path(path_argument("path", path))
    if p.suffix not in SWEEP_FILE_SUFFIXES:
        raise _invalid("path", f"expected a .npz or .nc file name{hint}, got {p.name!r}")
    return p


def _not_a_sweep(path: Path, reason: str) -> InvalidInputError:
    return _invalid("path", f"{path}: not a sweep result written by SweepResult.save ({reason})")


def _sweep_fields_npz(z: Any) -> dict[str, Any]:
    """The fields of a :class:`SweepResult` from an open ``.npz`` archive, unchecked."""
    missing = [k for k in _NPZ_KEYS if k not in z.files]
    if missing:
        raise KeyError(f"no {', '.join(repr(k) for k in missing)} entries")
    return {
        "poses": z["poses"],
        "status": z["status"],
        "messages": z["messages"].tolist(),
        "data": {k[5:]: _status_column(k[5:], z[k]) for k in z.files if k.startswith("data_")},
        "grid_shape": z["grid_shape"].tolist(),
        "axes": {k[5:]: z[k] for k in z.files if k.startswith("axis_")},
        "cable_names": z["cable_names"].tolist(),
        "wrench": z["load_wrench"],
        "added_mass": z["load_added_mass"],
    }


_NPZ_KEYS = (
    "poses",
    "status",
    "messages",
    "grid_shape",
    "cable_names",
    "load_wrench",
    "load_added_mass",
)


def _status_column(key: str, arr: NDArray[Any]) -> NDArray[Any]:
    """A ``*_status`` column as int32 (a file of an older version may hold whole floats)."""
    if not key.endswith("_status") or arr.dtype.kind in "iu":
        return arr.astype(np.int32) if key.endswith("_status") else arr
    if arr.dtype.kind == "f" and np.all(np.isfinite(arr)) and np.all(arr == np.round(arr)):
        return arr.astype(np.int32)
    raise KeyError(f"{key!r}: expected integer status codes, got {arr.dtype}")


def _sweep_fields_nc(ds: Any) -> dict[str, Any]:
    """The fields of a :class:`SweepResult` from an ``xarray.Dataset``, unchecked."""
    from .datasets import robot_of

    missing = [k for k in ("poses", "status", "cable") if k not in ds.variables]
    missing += [k for k in ("load_wrench", "load_added_mass") if k not in ds.attrs]
    if missing:
        raise KeyError(f"no {', '.join(repr(k) for k in missing)} variables or attributes")
    gridded = "x" in ds.dims
    shape = [int(ds.sizes[d]) for d in ("x", "y", "z")] if gridded else []
    n = int(np.prod(shape)) if gridded else int(ds.sizes["pose"])
    data = {}
    for k, v in ds.data_vars.items():
        if k in ("status", "poses", "messages"):
            continue
        arr = _status_column(str(k), np.asarray(v.values))
        data[str(k)] = arr.reshape(n, -1) if "cable" in v.dims else arr.reshape(n)
    poses = np.asarray(ds["poses"].values).reshape(n, -1)
    if poses.shape[1] == 3:  # a point platform: no rotation components in the file
        poses = np.concatenate([poses, np.zeros_like(poses)], axis=1)
    messages = (
        [str(s) for s in np.asarray(ds["messages"].values).reshape(n)]
        if "messages" in ds.variables
        else [""] * n  # written before messages were kept
    )
    return {
        "poses": poses,
        "status": np.asarray(ds["status"].values).reshape(n),
        "messages": messages,
        "data": data,
        "grid_shape": shape,
        "axes": {d: np.asarray(ds[d].values) for d in ("x", "y", "z")} if gridded else {},
        "cable_names": [str(c) for c in np.asarray(ds["cable"].values).reshape(-1)],
        "wrench": np.asarray(ds.attrs["load_wrench"]),
        "added_mass": ds.attrs["load_added_mass"],
        "robot": robot_of(ds),
    }


def _sweep_dataset_fields(ds: Any, source: str) -> dict[str, Any]:
    """The keyword arguments of :class:`SweepResult` from a dataset of its ``to_xarray``."""
    field_name = "dataset" if source == "the dataset" else "path"
    kind = ds.attrs.get("cdpr_fast_result") if hasattr(ds, "attrs") else None
    if kind != "SweepResult":
        what = f"a {kind}" if isinstance(kind, str) else "no cdpr_fast result"
        raise _invalid(field_name, f"{source}: not a sweep result (it holds {what})")
    try:
        fields = _sweep_fields_nc(ds)
    except MemoryError:
        raise
    except Exception as exc:
        reason = str(exc.args[0]) if isinstance(exc, KeyError) else str(exc)
        raise _invalid(
            field_name, f"{source}: not a sweep result ({type(exc).__name__}: {reason})"
        ) from None
    try:
        return _checked_sweep_fields(Path(source), fields)
    except InvalidInputError as exc:
        if field_name == "path":
            raise
        raise _invalid(field_name, str(exc).removeprefix("path: ")) from None


def _checked_sweep_fields(path: Path, f: dict[str, Any]) -> dict[str, Any]:
    """The keyword arguments of :class:`SweepResult` from a file's fields, checked."""
    poses = np.asarray(f["poses"])
    if poses.dtype.kind != "f" or poses.ndim != 2 or poses.shape[1] != 6:
        raise _not_a_sweep(path, f"poses: expected (N, 6) floats, got {poses.dtype} {poses.shape}")
    n = poses.shape[0]
    status = np.asarray(f["status"])
    if status.dtype.kind not in "iu" or status.shape != (n,):
        raise _not_a_sweep(
            path, f"status: expected {n} integers, got {status.dtype} {status.shape}"
        )
    info = np.iinfo(np.int32)
    if n and (int(status.min()) < info.min or int(status.max()) > info.max):
        raise _not_a_sweep(path, "status: codes out of range")
    messages = f["messages"]
    if not (isinstance(messages, list) and all(isinstance(m, str) for m in messages)):
        raise _not_a_sweep(path, "messages: expected strings")
    if len(messages) != n:
        raise _not_a_sweep(path, f"messages: expected {n}, got {len(messages)}")
    names = f["cable_names"]
    if not (isinstance(names, list) and names and all(isinstance(c, str) for c in names)):
        raise _not_a_sweep(path, "cable_names: expected strings")
    data: dict[str, NDArray[Any]] = {}
    for key, value in f["data"].items():
        arr = np.asarray(value)
        shapes = ((n,), (n, len(names)))
        if arr.dtype.kind not in "iuf" or arr.shape not in shapes:
            raise _not_a_sweep(
                path, f"{key}: expected numbers of shape {shapes}, got {arr.dtype} {arr.shape}"
            )
        data[key] = arr
    shape = f["grid_shape"]
    if not (
        isinstance(shape, list)
        and len(shape) in (0, 3)
        and all(isinstance(k, int) and k >= 1 for k in shape)
        and (not shape or math.prod(shape) == n)
    ):
        raise _not_a_sweep(path, f"grid_shape: {shape} does not hold the {n} poses")
    axes = {k: np.asarray(v) for k, v in f["axes"].items()}
    expected_axes = {"x": shape[0], "y": shape[1], "z": shape[2]} if shape else {}
    if {k: v.shape for k, v in axes.items()} != {k: (m,) for k, m in expected_axes.items()} or any(
        v.dtype.kind != "f" for v in axes.values()
    ):
        raise _not_a_sweep(path, f"axes: expected x, y, z of {shape} points")
    wrench = np.asarray(f["wrench"])
    added = np.asarray(f["added_mass"])
    if wrench.dtype.kind not in "iuf" or wrench.size != 6 or added.dtype.kind not in "iuf":
        raise _not_a_sweep(path, "load: expected a 6-wrench and an added mass")
    if added.size != 1:
        raise _not_a_sweep(path, "load: expected one added mass")
    return {
        "poses": poses,
        "status": status.astype(np.int32),
        "messages": messages,
        "data": data,
        "grid_shape": tuple(shape),
        "axes": axes,
        "cable_names": tuple(names),
        "load": {"wrench": wrench.reshape(6).astype(np.float64), "added_mass": float(added)},
        "robot": f.get("robot"),
    }


@dataclass(frozen=True)
class SweepResult:
    """Per-pose results of :func:`sweep`.

    Attributes
    ----------
    poses : numpy.ndarray, shape (N, 6)
    status : numpy.ndarray of int, shape (N,)
        0 where every requested quantity was computed (see
        :data:`cdpr_fast.errors.STATUS_MESSAGES`); NaN everywhere else.
    messages : list of str
        Per-pose error message ("" on success).
    data : dict of str to numpy.ndarray
        ``(N,)`` quantities and ``(N, m)`` per-cable ones: ``tensions``, ``tensions_spring``
        [N], ``unstrained_lengths``, ``length_difference`` (catenary − spring) [m],
        ``max_lambda2``, ``min_translational_stiffness[_spring]`` [N/m],
        ``min_rotational_stiffness[_spring]`` [N m/rad], ``pose_error_catenary`` /
        ``pose_error_spring`` [m], ``rotation_error_*`` [rad], ``first_frequency_dsm`` /
        ``_spring`` / ``_sag_static`` [Hz], ``clamped_cable_modes_below_sag_static``.
    grid_shape : tuple of int
        The grid's ``(nx, ny, nz)`` when the poses came from :func:`grid`, else ``()``.
    axes : dict
        The grid axes [m].
    cable_names : tuple of str
    load : dict
        ``{"wrench": (6,), "added_mass": float}`` of the pose-error load.
    quantities : tuple of str or None
        The quantity groups asked of :func:`sweep` (None: not known, e.g. a result built by
        hand or read from a file); :meth:`to_xarray` writes only their quantities.
    robot : Robot or None
        The robot swept (its TOML text goes into :meth:`to_xarray`).
    """

    poses: FloatArray
    status: NDArray[np.int32]
    messages: list[str]
    data: dict[str, NDArray[Any]]
    grid_shape: tuple[int, ...] = ()
    axes: dict[str, FloatArray] = field(default_factory=dict)
    cable_names: tuple[str, ...] = ()
    load: dict[str, Any] = field(default_factory=dict)
    quantities: tuple[str, ...] | None = None
    robot: Robot | None = field(default=None, repr=False, compare=False)

    @property
    def success(self) -> NDArray[np.bool_]:
        """True where the pose was solved."""
        return np.asarray(self.status == STATUS_OK)

    def on_grid(self, name: str) -> NDArray[Any]:
        """Quantity ``name`` reshaped to the grid, ``grid_shape (+ (m,))``.

        Parameters
        ----------
        name : str
            A key of :attr:`data`, or ``"status"`` or ``"poses"`` (shape ``grid_shape + (6,)``).

        Returns
        -------
        numpy.ndarray
            A view of the data, ``grid_shape`` or ``grid_shape + (m,)``.

        Raises
        ------
        InvalidInputError
            If the sweep was not built from a :func:`grid` (``field`` is ``"grid_shape"``) or
            ``name`` is not a quantity of this result (the message lists them).
        """
        if not self.grid_shape:
            raise _invalid("grid_shape", "this sweep was not built from a grid")
        arrays: dict[str, NDArray[Any]] = {**self.data, "status": self.status, "poses": self.poses}
        if not isinstance(name, str) or name not in arrays:
            raise _invalid(
                "name", f"unknown quantity {name!r}; expected one of: {', '.join(arrays)}"
            )
        v = arrays[name]
        return v.reshape(*self.grid_shape, *v.shape[1:])

    def to_xarray(self) -> Any:
        """The result as an ``xarray.Dataset`` (needs the optional ``xarray`` extra).

        Returns
        -------
        xarray.Dataset
            One variable per quantity of :attr:`data` that the sweep was asked for (all of
            them when :attr:`quantities` is None), and ``status``, ``messages`` (strings) and
            ``poses``, each with ``units`` and ``long_name``; dimensions ``x, y, z`` (a grid)
            or ``pose``, ``cable`` and ``component`` (3 for a point platform); statuses int32;
            the load in the attributes ``load_wrench`` and ``load_added_mass``, the robot's
            TOML text (when known) and the package version as attributes (docs/results.md).
        """
        from .datasets import sweep_dataset

        return sweep_dataset(self)

    def save(self, path: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
        """Save as ``.npz`` (numpy), ``.nc`` (netCDF-3) or ``.json`` (both need xarray).

        ``.nc`` and ``.json`` hold :meth:`to_xarray` (docs/results.md). A sweep's CSV table
        is written by ``cdpr_fast.datasets.write(result.to_xarray(), "sweep.csv")`` (or
        ``cdpr-fast workspace --out sweep.csv``); this method refuses ``.csv``.

        Parameters
        ----------
        path : str or os.PathLike
            File name ending in ``.npz``, ``.nc`` or ``.json``; its directory must exist.
        overwrite : bool, optional
            Replace an existing file. Default False: an existing file is refused.

        Returns
        -------
        pathlib.Path
            ``path``. The file is written whole or not at all: into a temporary file in the
            same directory, then renamed onto ``path``.

        Raises
        ------
        InvalidInputError
            If ``path`` is not a ``.npz``, ``.nc`` or ``.json`` path, its directory does not
            exist, the file exists (without ``overwrite=True``) or cannot be written (``field``
            is ``"path"``).
        """
        p = Path(path_argument("path", path))
        if p.suffix in (".nc", ".json"):
            from .datasets import write as write_dataset

            if not isinstance(overwrite, (bool, np.bool_)):
                raise _invalid("overwrite", f"expected True or False, got {overwrite!r}")
            return write_dataset(self.to_xarray(), p, overwrite=bool(overwrite))
        p = _sweep_path(
            p, " (or .json; the CSV table: cdpr_fast.datasets.write(result.to_xarray(), path))"
        )
        if not isinstance(overwrite, (bool, np.bool_)):
            raise _invalid("overwrite", f"expected True or False, got {overwrite!r}")
        arrays: dict[str, Any] = {f"data_{k}": v for k, v in self.data.items()}
        arrays.update({f"axis_{k}": v for k, v in self.axes.items()})
        arrays.update(
            poses=self.poses,
            status=self.status,
            messages=np.array(self.messages, dtype=str),
            grid_shape=np.array(self.grid_shape, dtype=np.int64),
            cable_names=np.array(self.cable_names, dtype=str),
            load_wrench=np.asarray(self.load.get("wrench", np.zeros(6))),
            load_added_mass=np.array(float(self.load.get("added_mass", 0.0))),
        )

        def write(f: BinaryIO) -> None:
            np.savez(f, **arrays)

        write_whole(p, write, overwrite=bool(overwrite))
        return p

    @classmethod
    def from_xarray(cls, dataset: Any) -> SweepResult:
        """The result held by a dataset of :meth:`to_xarray`.

        Parameters
        ----------
        dataset : xarray.Dataset

        Returns
        -------
        SweepResult
            Plain data; ``quantities`` None; ``robot`` from the ``robot`` attribute (None
            without one); ``status`` int32 and the ``*_status`` quantities float64, as
            :func:`sweep` gives them.

        Raises
        ------
        InvalidInputError
            Not the dataset of a sweep (``field`` ``"dataset"``).
        """
        return cls(**_sweep_dataset_fields(dataset, "the dataset"))

    @classmethod
    def load_file(cls, path: str | os.PathLike[str]) -> SweepResult:
        """Read a result written by :meth:`save` or :func:`cdpr_fast.datasets.write`.

        (A sweep result's ``load`` is its pose-error load, so the reader is ``load_file``, the
        name every result class uses.)

        Parameters
        ----------
        path : str or os.PathLike
            A ``.npz`` or ``.nc`` file written by :meth:`save`, or a ``.csv`` or ``.json``
            file of :func:`cdpr_fast.datasets.write`.

        Returns
        -------
        SweepResult
            Equal to the one saved: ``status`` int32, ``messages`` kept (a ``.nc`` file written
            before messages were saved gives empty ones); ``robot`` from the file's ``robot``
            attribute (None for ``.npz``); ``quantities`` None.

        Raises
        ------
        InvalidInputError
            If ``path`` is not a ``.npz``, ``.nc``, ``.csv`` or ``.json`` path, does not exist
            or cannot be read, or the file is not a sweep result (not a ``.npz``/netCDF-3 file,
            truncated, or without the entries of a sweep, or inconsistent ones); the message
            names the file and ``field`` is ``"path"``.
        """
        p = Path(path_argument("path", path))
        if p.suffix in (".csv", ".json"):
            from .datasets import read

            return cls(**_sweep_dataset_fields(read(p), str(p)))
        p = _sweep_path(p, " (or .csv, .json)")
        netcdf = p.suffix == ".nc"
        if netcdf:
            from .datasets import require_xarray

            require_xarray()  # the optional extra: an ImportError before reading
        try:
            f = open(p, "rb")  # closed by the with below
        except FileNotFoundError:
            raise _invalid("path", f"{p}: file not found") from None
        except OSError as exc:
            reason = exc.strerror or str(exc)
            raise _invalid("path", f"{p}: cannot read the file ({reason})") from None
        with f:
            magic = f.read(4)
            f.seek(0)
            if netcdf and magic[:3] != b"CDF":
                raise _not_a_sweep(p, "not a netCDF-3 file")
            if not netcdf and magic[:2] != b"PK":
                raise _not_a_sweep(p, "not a .npz (zip) archive")
            try:
                if netcdf:
                    import xarray as xr

                    fields = _sweep_fields_nc(xr.load_dataset(f, engine="scipy"))
                else:
                    with np.load(f, allow_pickle=False) as z:
                        fields = _sweep_fields_npz(z)
            except MemoryError:
                raise
            except Exception as exc:  # truncated or foreign files fail in many ways
                reason = str(exc.args[0]) if isinstance(exc, KeyError) else str(exc)
                raise _not_a_sweep(p, f"{type(exc).__name__}: {reason}") from None
        return cls(**_checked_sweep_fields(p, fields))


def _first_dsm_frequency(core: Any, omega_sag: FloatArray, ok: NDArray[np.bool_]) -> Any:
    """First natural frequency of the DSM [rad/s] of each pose ``ok``, and its status.

    Bracketed from the sag-static frequency (doubled until the count reaches 1), then
    narrowed to :data:`RTOL_FREQUENCY` (:func:`~cdpr_fast.dynamics.wittrick_williams_roots`);
    a pose whose count at zero frequency is not zero is an unstable equilibrium (status
    degenerate), one never reaching a mode is not converged.
    """
    n = omega_sag.size
    omega = np.full(n, np.nan)
    status = np.zeros(n, np.int32)
    items = np.flatnonzero(ok).astype(np.int64)

    def count(w: FloatArray, entries: NDArray[np.intp]) -> NDArray[np.int64]:
        j0, s = core.counts(items[entries], np.ascontiguousarray(w))
        return np.asarray(j0 + s)

    every = np.arange(items.size)
    unstable = count(np.zeros(items.size), every) != 0
    status[items[unstable]] = STATUS_DEGENERATE
    hi = omega_sag[items].copy()
    below = count(hi, every) < 1
    for _ in range(MAX_DOUBLINGS):
        below &= ~unstable
        if not below.any():
            break
        idx = np.flatnonzero(below)
        hi[idx] *= 2.0
        below[idx] = count(hi[idx], idx) < 1
    lost = below & ~unstable
    status[items[lost]] = STATUS_NOT_CONVERGED
    good = np.flatnonzero(~(unstable | lost))

    def counts(w: FloatArray, e: NDArray[np.intp]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        j0, s = core.counts(items[good[e]], np.ascontiguousarray(w))
        return np.asarray(j0), np.asarray(j0 + s)

    def eigenvalue(w: FloatArray, e: NDArray[np.intp], index: NDArray[np.int64]) -> FloatArray:
        return np.asarray(core.eigenvalues(items[good[e]], np.ascontiguousarray(w), index))

    lo, hi = wittrick_williams_roots(
        counts,
        eigenvalue,
        np.ones(good.size, np.int64),
        np.zeros(good.size),
        hi[good],
        rtol=RTOL_FREQUENCY,
    )
    omega[items[good]] = 0.5 * (lo + hi)
    return omega, status


def _run_chunk(
    robot: Robot,
    poses: FloatArray,
    wrench: FloatArray,
    added_mass: float,
    flags: dict[str, bool],
    parallel: bool,
    threads: int | None,
) -> dict[str, Any]:
    """Sweep one chunk of poses (locally or on a Dask worker): plain arrays, frequencies in Hz."""
    platform = flags["platform_frequency"]
    core = _core.workspace_sweep(
        core_robot(robot),
        np.require(poses, np.float64, ["C", "A"]),
        np.require(wrench, np.float64, ["C", "A"]),
        added_mass,
        parallel=parallel,
        threads=threads,
        stiffness=flags["stiffness"],
        pose_error=flags["pose_error"],
        frequency=flags["frequency"] or platform,
    )
    out = dict(core.columns())
    freq_status = out.pop("frequency_status")
    omega_dsm = np.full(poses.shape[0], np.nan)
    omega_spring = out.pop("first_omega_spring")
    omega_sag = out.pop("first_omega_sag_static")
    cable_modes = out.pop("cable_modes_below_sag_static")
    if flags["frequency"]:
        # The core kept a DSM exactly where it computed the sag-static frequency.
        ok = np.isfinite(omega_sag)
        omega_dsm, search_status = _first_dsm_frequency(core, omega_sag, ok)
        failed = search_status != STATUS_OK
        # A failed search fails the pose's frequencies as a whole, as any frequency failure.
        freq_status = np.where(failed, search_status, freq_status)
        for v in (omega_spring, omega_sag, cable_modes):
            v[failed] = np.nan
        status, messages = out["status"], out["messages"]
        for k in np.flatnonzero(failed & (status == STATUS_OK)):
            status[k] = search_status[k]
            messages[k] = "natural frequencies: " + (
                "unstable equilibrium: the robot DSM is indefinite at zero frequency"
                if search_status[k] == STATUS_DEGENERATE
                else f"no mode found below {2**MAX_DOUBLINGS} x the sag-static frequency"
            )
    hz = 0.5 / np.pi
    if platform:
        ok = np.isfinite(omega_sag)
        omega_p, near, p_status, p_messages = first_platform_modes(
            core, omega_sag, ok, rtol=RTOL_FREQUENCY
        )
        status, messages = out["status"], out["messages"]
        for k in np.flatnonzero((p_status != STATUS_OK) & (status == STATUS_OK)):
            status[k] = p_status[k]
            messages[k] = p_messages[k]
        out["first_platform_frequency_dsm"] = omega_p * hz
        out["cable_modes_near_first_platform_mode"] = near
        # Where no DSM was built, the frequencies' status says why (as frequency_status).
        out["platform_frequency_status"] = np.where(ok, p_status, freq_status).astype(np.int32)
    if flags["frequency"]:
        out["first_frequency_dsm"] = omega_dsm * hz
        out["first_frequency_spring"] = omega_spring * hz
        out["first_frequency_sag_static"] = omega_sag * hz
        out["clamped_cable_modes_below_sag_static"] = cable_modes
        out["frequency_status"] = np.asarray(freq_status).astype(np.int32)
    out["pose_error_status"] = np.asarray(out["pose_error_status"]).astype(np.int32)
    return out


DASK_RETRIES = 2
"""Times a Dask task of a sweep is retried when its worker is lost."""


def _run_on_cluster(
    client: Any,
    robot: Robot,
    poses: FloatArray,
    bounds: list[tuple[int, int]],
    wrench: FloatArray,
    added: float,
    flags: dict[str, bool],
    report: Callable[[int, int], None] | None,
) -> list[dict[str, Any]]:
    """The chunks of a sweep as Dask tasks, the robot scattered once under a key of its own."""
    if not (
        callable(getattr(client, "submit", None)) and callable(getattr(client, "scatter", None))
    ):
        raise _invalid("client", f"expected a distributed.Client, got {type(client).__name__}")
    # hash=False: a fresh key per sweep, so back-to-back sweeps of one robot never share (and
    # release under each other) the scattered data.
    robot_future = client.scatter(robot, broadcast=True, hash=False)
    futures = [
        client.submit(
            _run_chunk,
            robot_future,
            poses[a:b],
            wrench,
            added,
            flags,
            False,
            1,
            pure=False,
            retries=DASK_RETRIES,
        )
        for a, b in bounds
    ]
    parts = []
    try:
        for i, fut in enumerate(futures):
            try:
                parts.append(fut.result())
            except CdprError:
                raise
            except Exception as exc:
                raise ClusterError(
                    f"the Dask cluster could not finish chunk {i + 1} of {len(futures)} "
                    f"(poses {bounds[i][0]}..{bounds[i][1] - 1}): {type(exc).__name__}: {exc}"
                ) from exc
            if report is not None:
                report(i + 1, len(futures))
    finally:
        client.cancel([*futures, robot_future])
    return parts


def sweep(
    robot: Robot,
    poses: Sequence[Pose] | ArrayLike,
    *,
    quantities: Sequence[str] = QUANTITIES,
    load: float | ArrayLike | None = None,
    parallel: bool = True,
    progress: Callable[[int, int], None] | None = None,
    threads: int | None = None,
    chunk: int = 4096,
    client: Any = None,
) -> SweepResult:
    """Evaluate the statics and dynamics quantities at many poses.

    Parameters
    ----------
    robot : Robot
    poses : PoseGrid, sequence of Pose or array_like, shape (N, 6)
        E.g. from :func:`grid`.
    quantities : sequence of str, optional
        Any of ``"statics"`` (always computed), ``"stiffness"``, ``"pose_error"``,
        ``"frequency"``.
    load : float or array_like, optional
        The working load of the pose error: an added mass at the centre of mass [kg] or a
        wrench (6 numbers). Default: 10 % of the platform mass.
    parallel : bool, optional
        Use all cores (results are identical either way).
    progress : callable, optional
        ``progress(done, total)``, called after each chunk with the numbers of chunks done and
        in all (the library draws nothing; the command line draws a bar from it). ``None``
        (or ``False``) reports nothing.
    threads : int, optional
        Worker threads (default: one per core).
    chunk : int, optional
        Poses per Rust call (Ctrl-C is checked between chunks) or per Dask task; the
        platform-frequency search walks all the poses of a chunk at once, so larger chunks
        make fewer, larger batches (R8's 4000-pose grid: 8.1 s in one chunk, 9.8 s in two).
    client : distributed.Client, optional
        Run the chunks on this Dask cluster; the robot is sent to the workers once.

    Returns
    -------
    SweepResult
        Failed poses have NaN and a non-zero status; one warning summarises them.
    """
    bad = [q for q in quantities if q not in QUANTITIES]
    if bad:
        raise _invalid("quantities", f"unknown {bad}; expected some of {list(QUANTITIES)}")
    chunk = check_int("chunk", chunk)
    threads = check_threads(threads)
    if progress is not None and progress is not False and not callable(progress):
        raise _invalid("progress", f"expected a callable(done, total) or None, got {progress!r}")
    report = progress if callable(progress) else None
    core_robot(robot)
    shape = getattr(poses, "grid_shape", ())
    axes = getattr(poses, "axes", {})
    p = poses_array(robot, np.asarray(poses) if isinstance(poses, PoseGrid) else poses)
    if load is None:
        added, wrench = 0.1 * robot.platform.mass, np.zeros(6)
    else:
        added, wrench = load_of(robot, load, "load")
    flags = {q: q in quantities for q in QUANTITIES[1:]}
    n = p.shape[0]
    bounds = [(a, min(a + chunk, n)) for a in range(0, n, chunk)] or [(0, 0)]
    parts: list[dict[str, Any]] = []
    if client is not None:
        parts = _run_on_cluster(client, robot, p, bounds, wrench, added, flags, report)
    else:
        for i, (a, b) in enumerate(bounds):
            parts.append(_run_chunk(robot, p[a:b], wrench, added, flags, parallel, threads))
            if report is not None:
                report(i + 1, len(bounds))
    m = robot.m
    data: dict[str, NDArray[Any]] = {}
    for key in parts[0]:
        if key in ("status", "messages"):
            continue
        col = np.concatenate([d[key] for d in parts])
        data[key] = col.reshape(n, m) if key in PER_CABLE else col
    status = np.concatenate([d["status"] for d in parts]).astype(np.int32)
    messages = [msg for d in parts for msg in d["messages"]]
    report_failures(status, "workspace.sweep", poses=p)
    return SweepResult(
        poses=p,
        status=status,
        messages=messages,
        data=data,
        grid_shape=tuple(shape),
        axes=dict(axes),
        cable_names=robot.cable_names,
        load={"wrench": wrench, "added_mass": added},
        quantities=tuple(q for q in QUANTITIES if q in quantities or q == "statics"),
        robot=robot,
    )
