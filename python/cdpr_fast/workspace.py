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
Wittrick–Williams search, :func:`cdpr_fast.dynamics.wittrick_williams_bisect`, driving the
batched counts of the chunk's DSMs (kept on the Rust side by the sweep), vectorised over poses.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from .catenary import as_float_array, report_failures
from .dynamics import wittrick_williams_bisect
from .errors import STATUS_DEGENERATE, STATUS_NOT_CONVERGED, STATUS_OK, InvalidInputError
from .pose import Pose
from .robot import Robot
from .statics import core_robot, load_of, poses_array

__all__ = ["PoseGrid", "SweepResult", "grid", "sweep"]

FloatArray = NDArray[np.float64]
QUANTITIES = ("statics", "stiffness", "pose_error", "frequency")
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


def _axis(name: str, spec: float | tuple[float, float, int]) -> FloatArray:
    if np.ndim(spec) == 0:
        v = float(as_float_array(name, spec))
        if not np.isfinite(v):
            raise _invalid(name, f"must be finite, got {spec!r}")
        return np.array([v])
    try:
        lo, hi, n = spec  # type: ignore[misc]
    except (TypeError, ValueError):
        raise _invalid(name, f"expected a value or (lo, hi, n), got {spec!r}") from None
    if not (isinstance(n, (int, np.integer)) and n >= 1):
        raise _invalid(name, f"the number of points must be a positive integer, got {n!r}")
    lo_f, hi_f = float(lo), float(hi)
    if not (np.isfinite(lo_f) and np.isfinite(hi_f)):
        raise _invalid(name, f"bounds must be finite, got {spec!r}")
    return np.linspace(lo_f, hi_f, int(n))


def grid(
    robot: Robot,
    *,
    x: float | tuple[float, float, int],
    y: float | tuple[float, float, int],
    z: float | tuple[float, float, int],
    rotation: ArrayLike = (0.0, 0.0, 0.0),
) -> PoseGrid:
    """A box (or slice, with a fixed coordinate) of poses with one orientation.

    Parameters
    ----------
    robot : Robot
        The robot (a point platform needs zero rotation).
    x, y, z : float or (lo, hi, n)
        A fixed coordinate [m] or ``n`` evenly spaced values from ``lo`` to ``hi``.
    rotation : array_like, shape (3,), optional
        Rotation vector of every pose [rad].

    Returns
    -------
    PoseGrid
        ``(nx·ny·nz, 6)`` poses in C order over ``(x, y, z)``.
    """
    axes = {k: _axis(k, v) for k, v in (("x", x), ("y", y), ("z", z))}
    rot = as_float_array("rotation", rotation).reshape(-1)
    if rot.size != 3 or not np.isfinite(rot).all():
        raise _invalid("rotation", f"expected 3 finite numbers, got {rot.tolist()}")
    if robot.platform.kind == "point" and np.any(rot != 0):
        raise _invalid("rotation", "a point platform has no orientation")
    gx, gy, gz = np.meshgrid(axes["x"], axes["y"], axes["z"], indexing="ij")
    n = gx.size
    poses = np.column_stack([gx.ravel(), gy.ravel(), gz.ravel(), np.tile(rot, (n, 1))])
    out = poses.view(PoseGrid)
    out.grid_shape = gx.shape
    out.axes = axes
    return out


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
        ``_spring`` / ``_sag_static`` [Hz], ``cable_modes_below_first_platform_mode``.
    grid_shape : tuple of int
        The grid's ``(nx, ny, nz)`` when the poses came from :func:`grid`, else ``()``.
    axes : dict
        The grid axes [m].
    cable_names : tuple of str
    load : dict
        ``{"wrench": (6,), "added_mass": float}`` of the pose-error load.
    """

    poses: FloatArray
    status: NDArray[np.int32]
    messages: list[str]
    data: dict[str, FloatArray]
    grid_shape: tuple[int, ...] = ()
    axes: dict[str, FloatArray] = field(default_factory=dict)
    cable_names: tuple[str, ...] = ()
    load: dict[str, Any] = field(default_factory=dict)

    @property
    def success(self) -> NDArray[np.bool_]:
        """True where the pose was solved."""
        return np.asarray(self.status == STATUS_OK)

    def on_grid(self, name: str) -> FloatArray:
        """Quantity ``name`` reshaped to the grid, ``grid_shape (+ (m,))``."""
        if not self.grid_shape:
            raise _invalid("grid_shape", "this sweep was not built from a grid")
        v = self.data[name]
        return v.reshape(*self.grid_shape, *v.shape[1:])

    def to_xarray(self) -> Any:
        """The result as an ``xarray.Dataset`` (needs the optional ``xarray`` extra)."""
        import xarray as xr

        if self.grid_shape:
            coords: dict[str, Any] = dict(self.axes)
            dims: tuple[str, ...] = ("x", "y", "z")
            shape = self.grid_shape
        else:
            coords = {"pose": np.arange(self.poses.shape[0])}
            dims = ("pose",)
            shape = (self.poses.shape[0],)
        coords["cable"] = list(self.cable_names)
        coords["component"] = ["x", "y", "z", "rx", "ry", "rz"]
        variables: dict[str, Any] = {}
        for k, v in self.data.items():
            if v.ndim == 2:
                variables[k] = ((*dims, "cable"), v.reshape(*shape, v.shape[1]))
            else:
                variables[k] = (dims, v.reshape(shape))
        variables["status"] = (dims, self.status.reshape(shape))
        variables["poses"] = ((*dims, "component"), self.poses.reshape(*shape, 6))
        ds = xr.Dataset(variables, coords=coords)
        ds.attrs["load_wrench"] = np.asarray(self.load.get("wrench", np.zeros(6)))
        ds.attrs["load_added_mass"] = float(self.load.get("added_mass", 0.0))
        return ds

    def save(self, path: str | Path) -> Path:
        """Save as ``.npz`` (numpy) or ``.nc`` (netCDF, needs xarray); returns the path."""
        p = Path(path)
        if p.suffix == ".nc":
            self.to_xarray().to_netcdf(p, engine="scipy")
            return p
        if p.suffix != ".npz":
            raise _invalid("path", f"expected a .npz or .nc file name, got {p.name!r}")
        arrays: dict[str, Any] = {f"data_{k}": v for k, v in self.data.items()}
        arrays.update({f"axis_{k}": v for k, v in self.axes.items()})
        np.savez(
            p,
            poses=self.poses,
            status=self.status,
            messages=np.array(self.messages, dtype=str),
            grid_shape=np.array(self.grid_shape, dtype=np.int64),
            cable_names=np.array(self.cable_names, dtype=str),
            load_wrench=np.asarray(self.load.get("wrench", np.zeros(6))),
            load_added_mass=np.array(float(self.load.get("added_mass", 0.0))),
            **arrays,
        )
        return p

    @classmethod
    def load_file(cls, path: str | Path) -> SweepResult:
        """Read a result written by :meth:`save` (``.npz`` or ``.nc``)."""
        p = Path(path)
        if p.suffix == ".nc":
            import xarray as xr

            ds = xr.load_dataset(p, engine="scipy")
            gridded = "x" in ds.dims
            shape = tuple(int(ds.sizes[d]) for d in ("x", "y", "z")) if gridded else ()
            n = int(np.prod(shape)) if gridded else int(ds.sizes["pose"])
            data = {}
            for k, v in ds.data_vars.items():
                if k in ("status", "poses"):
                    continue
                arr = np.asarray(v.values)
                data[str(k)] = arr.reshape(n, -1) if "cable" in v.dims else arr.reshape(n)
            return cls(
                poses=np.asarray(ds["poses"].values).reshape(n, 6),
                status=np.asarray(ds["status"].values).reshape(n).astype(np.int32),
                messages=[""] * n,
                data=data,
                grid_shape=shape,
                axes={d: np.asarray(ds[d].values) for d in ("x", "y", "z")} if gridded else {},
                cable_names=tuple(str(c) for c in ds["cable"].values),
                load={
                    "wrench": np.asarray(ds.attrs["load_wrench"]).reshape(6),
                    "added_mass": float(ds.attrs["load_added_mass"]),
                },
            )
        with np.load(p) as z:
            data = {k[5:]: z[k] for k in z.files if k.startswith("data_")}
            axes = {k[5:]: z[k] for k in z.files if k.startswith("axis_")}
            return cls(
                poses=z["poses"],
                status=z["status"],
                messages=[str(s) for s in z["messages"]],
                data=data,
                grid_shape=tuple(int(v) for v in z["grid_shape"]),
                axes=axes,
                cable_names=tuple(str(s) for s in z["cable_names"]),
                load={"wrench": z["load_wrench"], "added_mass": float(z["load_added_mass"])},
            )


def _first_dsm_frequency(core: Any, omega_sag: FloatArray, ok: NDArray[np.bool_]) -> Any:
    """First natural frequency of the DSM [rad/s] of each pose ``ok``, and its status.

    Bracketed from the sag-static frequency (doubled until the count reaches 1), then bisected
    to :data:`RTOL_FREQUENCY`; a pose whose count at zero frequency is not zero is an unstable
    equilibrium (status degenerate), one never reaching a mode is not converged.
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
    lo, hi = wittrick_williams_bisect(
        lambda w, e: count(w, good[e]),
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
    core = _core.workspace_sweep(
        core_robot(robot),
        np.require(poses, np.float64, ["C", "A"]),
        np.require(wrench, np.float64, ["C", "A"]),
        added_mass,
        parallel=parallel,
        threads=threads,
        **flags,
    )
    out = dict(core.columns())
    freq_status = out.pop("frequency_status")
    omega_dsm = np.full(poses.shape[0], np.nan)
    omega_spring = out.pop("first_omega_spring")
    omega_sag = out.pop("first_omega_sag_static")
    cable_modes = out.pop("cable_modes_below_sag_static")
    if flags["frequency"]:
        ok = (out["status"] == STATUS_OK) & (freq_status == STATUS_OK)
        omega_dsm, search_status = _first_dsm_frequency(core, omega_sag, ok)
        failed = search_status != STATUS_OK
        # A failed search fails the pose's frequencies as a whole, as any frequency failure.
        freq_status = np.where(failed, search_status, freq_status)
        for v in (omega_spring, omega_sag, cable_modes):
            v[failed] = np.nan
    hz = 0.5 / np.pi
    out["first_frequency_dsm"] = omega_dsm * hz
    out["first_frequency_spring"] = omega_spring * hz
    out["first_frequency_sag_static"] = omega_sag * hz
    out["cable_modes_below_first_platform_mode"] = cable_modes
    out["pose_error_status"] = out["pose_error_status"].astype(np.float64)
    out["frequency_status"] = freq_status.astype(np.float64)
    return out


def sweep(
    robot: Robot,
    poses: Sequence[Pose] | ArrayLike,
    *,
    quantities: Sequence[str] = QUANTITIES,
    load: float | ArrayLike | None = None,
    parallel: bool = True,
    progress: Callable[[int, int], None] | None = None,
    threads: int | None = None,
    chunk: int = 2048,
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
        Poses per Rust call (Ctrl-C is checked between chunks) or per Dask task.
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
    if not isinstance(chunk, (int, np.integer)) or chunk < 1:
        raise _invalid("chunk", f"expected a positive integer, got {chunk!r}")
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
    flags = {q: q in quantities for q in ("stiffness", "pose_error", "frequency")}
    n = p.shape[0]
    bounds = [(a, min(a + chunk, n)) for a in range(0, n, chunk)] or [(0, 0)]
    parts: list[dict[str, Any]] = []
    if client is not None:
        robot_future = client.scatter(robot, broadcast=True)
        futures = [
            client.submit(
                _run_chunk, robot_future, p[a:b], wrench, added, flags, False, 1, pure=False
            )
            for a, b in bounds
        ]
        for i, fut in enumerate(futures):
            parts.append(fut.result())
            if report is not None:
                report(i + 1, len(futures))
    else:
        for i, (a, b) in enumerate(bounds):
            parts.append(_run_chunk(robot, p[a:b], wrench, added, flags, parallel, threads))
            if report is not None:
                report(i + 1, len(bounds))
    m = robot.m
    data: dict[str, FloatArray] = {}
    for key in parts[0]:
        if key in ("status", "messages"):
            continue
        col = np.concatenate([d[key] for d in parts])
        data[key] = col.reshape(n, m) if key in PER_CABLE else col
    status = np.concatenate([d["status"] for d in parts]).astype(np.int32)
    messages = [msg for d in parts for msg in d["messages"]]
    report_failures(status, "workspace.sweep")
    return SweepResult(
        poses=p,
        status=status,
        messages=messages,
        data=data,
        grid_shape=tuple(shape),
        axes=dict(axes),
        cable_names=robot.cable_names,
        load={"wrench": wrench, "added_mass": added},
    )
