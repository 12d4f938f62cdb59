"""Robot statics with sagging cables: inverse and forward problems, stiffness, pose error.

The model (see ``docs/statics.md``): each cable is an elastic catenary between its exit point A
(world frame) and its attachment B on the platform; the platform is held by the cable forces
along the catenary *tangents* at B, its weight at the centre of mass and an optional external
wrench (force, moment about the platform reference point, world frame). Every function offers
the sag-aware ``"catenary"`` model and the classic straight massless ``"spring"`` model side by
side. All numerics run in the Rust core.

Units: m, N, kg, rad. A pose is ``Pose(position, rotation_vector)`` or an array
``[x, y, z, rx, ry, rz]`` (``[x, y, z]`` for a point platform).
"""

from __future__ import annotations

import csv
import io
import os
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, BinaryIO, Literal, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

from . import _core
from .catenary import as_float_array, report_failures
from .errors import (
    STATUS_INFEASIBLE,
    STATUS_OK,
    InfeasiblePoseError,
    InvalidInputError,
    check_threads,
)
from .files import path_argument, write_whole
from .pose import Pose
from .robot import Robot

__all__ = [
    "PoseErrorResult",
    "StaticsBatch",
    "StaticsResult",
    "TrajectoryResult",
    "check_statics",
    "core_robot",
    "forward_statics",
    "forward_statics_batch",
    "inverse_statics",
    "inverse_statics_batch",
    "load_of",
    "pose_array",
    "pose_error",
    "poses_array",
    "stiffness_matrix",
    "trajectory",
]

FloatArray = NDArray[np.float64]
StaticsModel = Literal["catenary", "spring"]
StiffnessModel = Literal["catenary", "spring", "spring-geometric"]


_invalid = InvalidInputError.of


def core_robot(robot: Robot) -> Any:
    """The frozen Rust robot of ``robot``, built once and cached on it.

    Parameters
    ----------
    robot : Robot
        A validated robot description.

    Returns
    -------
    cdpr_fast._core.RobotCore
    """
    if not isinstance(robot, Robot):
        raise _invalid("robot", f"expected a cdpr_fast.robot.Robot, got {type(robot).__name__}")
    cached = robot.__dict__.get("_core_robot")
    if cached is None:
        p = robot.platform
        rigid = p.kind == "rigid"
        cached = _core.RobotCore(
            np.require(robot.exit_points, np.float64, ["C", "A"]),
            np.require(robot.attachments, np.float64, ["C", "A"]),
            np.require(robot.linear_density, np.float64, ["C", "A"]),
            np.require(robot.axial_stiffness, np.float64, ["C", "A"]),
            np.require(robot.tension_min, np.float64, ["C", "A"]),
            np.require(robot.tension_max, np.float64, ["C", "A"]),
            rigid=rigid,
            mass=float(p.mass),
            center_of_mass=[float(v) for v in p.center_of_mass],
            inertia=[
                [float(v) for v in row]
                for row in (np.zeros((3, 3)) if p.inertia is None else p.inertia)
            ],
            gravity=float(robot.gravity),
            cable_names=list(robot.cable_names),
        )
        robot.__dict__["_core_robot"] = cached
    return cached


def pose_array(robot: Robot, pose: Pose | ArrayLike, name: str = "pose") -> FloatArray:
    """A pose of ``robot`` as ``[x, y, z, rx, ry, rz]``, checked.

    Parameters
    ----------
    robot : Robot
    pose : Pose or array_like, shape (6,) or (3,)
        Position [m] and rotation vector [rad] (``[x, y, z]`` for a point platform).
    name : str, optional
        Argument name for error messages.

    Returns
    -------
    numpy.ndarray, shape (6,)

    Raises
    ------
    InvalidInputError
        Wrong length, non-finite values, or a rotation for a point platform.
    """
    if isinstance(pose, Pose):
        arr = np.concatenate([pose.position, pose.rotation])
    else:
        arr = as_float_array(name, pose).reshape(-1)
        if arr.size == 3:
            arr = np.concatenate([arr, np.zeros(3)])
        if arr.size != 6:
            raise _invalid(
                name, f"expected [x, y, z] or [x, y, z, rx, ry, rz], got {arr.size} numbers"
            )
    if not np.isfinite(arr).all():
        raise _invalid(name, f"must be finite, got {arr.tolist()}")
    if robot.platform.kind == "point" and np.any(arr[3:] != 0):
        raise _invalid(name, "a point platform has no orientation; rotation must be zero")
    return np.ascontiguousarray(arr, dtype=np.float64)


def poses_array(robot: Robot, poses: Sequence[Pose] | ArrayLike) -> FloatArray:
    """Poses of ``robot`` as ``(n, 6)`` rows ``[x, y, z, rx, ry, rz]``, checked.

    Parameters
    ----------
    robot : Robot
    poses : sequence of Pose or array_like, shape (n, 6) or (n, 3)

    Returns
    -------
    numpy.ndarray, shape (n, 6)
    """
    if isinstance(poses, Pose):
        poses = [poses]
    if isinstance(poses, (list, tuple)) and poses and isinstance(poses[0], Pose):
        return np.stack([pose_array(robot, p, f"poses[{i}]") for i, p in enumerate(poses)])
    arr = as_float_array("poses", cast(ArrayLike, poses))
    if arr.ndim != 2 or arr.shape[1] not in (3, 6):
        raise _invalid("poses", f"expected shape (n, 6) or (n, 3), got {arr.shape}")
    if arr.shape[1] == 3:
        arr = np.concatenate([arr, np.zeros((arr.shape[0], 3))], axis=1)
    if robot.platform.kind == "point" and np.any(arr[:, 3:] != 0):
        raise _invalid("poses", "a point platform has no orientation; rotation must be zero")
    return np.ascontiguousarray(arr, dtype=np.float64)


def _wrench_rows(robot: Robot, value: ArrayLike, name: str, *, rows: bool) -> FloatArray:
    """External wrenches as ``(n, 6)``: force [N], moment about the reference point [N m].

    ``rows``: ``value`` is ``(n, 6)`` (``(n, 3)`` forces for a point platform) and errors name
    the row (``name[i]``); else one wrench of any shape holding 6 (or 3) numbers.
    """
    arr = as_float_array(name, value)
    arr = arr.reshape(-1, arr.shape[-1] if arr.ndim else 1) if rows else arr.reshape(1, -1)
    point = robot.platform.kind == "point"
    if arr.shape[1] == 3 and point:
        arr = np.concatenate([arr, np.zeros_like(arr)], axis=1)
    if arr.shape[1] != 6:
        expect = "3 (force) or 6" if point else "6 (force, moment)"
        raise _invalid(name, f"expected {expect} numbers, got {arr.shape[1]}")
    for bad, why in (
        (~np.isfinite(arr).all(axis=1), "must be finite"),
        ((arr[:, 3:] != 0).any(axis=1) if point else None, "a point platform takes no moment"),
    ):
        if bad is not None and bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise _invalid(f"{name}[{i}]" if rows else name, f"{why}, got {arr[i].tolist()}")
    return np.require(arr, np.float64, ["C", "A"])


def _wrench_array(robot: Robot, wrench: ArrayLike | None, name: str = "wrench") -> FloatArray:
    """One external wrench as ``(6,)`` (zero for None); see :func:`_wrench_rows`."""
    if wrench is None:
        return np.zeros(6)
    return _wrench_rows(robot, wrench, name, rows=False)[0]


def load_of(robot: Robot, load: float | ArrayLike, name: str) -> tuple[float, FloatArray]:
    """``(added mass [kg], wrench (6,))`` of one load: a mass (a number) or a wrench."""
    if np.ndim(load) == 0:
        mass = float(as_float_array(name, load))
        if not (np.isfinite(mass) and mass >= 0):
            raise _invalid(name, f"an added mass must be finite and >= 0 kg, got {load!r}")
        return mass, np.zeros(6)
    return 0.0, _wrench_array(robot, load, name)


def _check_model(name: str, model: str, allowed: tuple[str, ...]) -> None:
    if model not in allowed:
        raise _invalid(name, f"expected one of {', '.join(map(repr, allowed))}, got {model!r}")


@dataclass(frozen=True)
class StaticsResult:
    """Static equilibrium of the platform and its cables.

    Attributes
    ----------
    pose : Pose
        Platform pose.
    tensions : numpy.ndarray, shape (m,)
        Cable tensions at the platform attachments [N].
    tensions_exit : numpy.ndarray, shape (m,)
        Cable tensions at the exit points [N].
    forces : numpy.ndarray, shape (m, 3)
        Forces of the cables **on the platform**, world frame [N] (along the catenary tangents).
    unstrained_lengths : numpy.ndarray, shape (m,)
        Unstrained cable lengths [m].
    residual : float
        Equilibrium residual: norm of (force [N], moment divided by the robot's length scale).
    success : bool
        True for a converged, admissible solution.
    message : str
        What happened.
    nit : int
        Outer iterations.
    model : str
        ``"catenary"`` or ``"spring"``.
    fx, fz : numpy.ndarray, shape (m,)
        Force of the platform on each cable at B in its vertical plane (horizontal, vertical)
        [N]; the inputs of the stiffness evaluation.
    at_min, at_max : numpy.ndarray of bool, shape (m,)
        Cables on ``tension_min`` / ``tension_max`` (inverse problem).
    slack : numpy.ndarray of bool, shape (m,)
        Straight cables that went slack (forward spring model).
    stable : bool
        Cartesian stiffness of the model positive definite (a stable equilibrium).
    wrench : numpy.ndarray, shape (6,)
        External wrench on top of the platform weight.
    added_mass : float
        Mass added at the centre of mass [kg].
    robot : Robot
        The robot solved.
    core : cdpr_fast._core.StaticsCore
        The solved state kept on the Rust side (opaque): the stiffness, the mass matrix and the
        dynamic stiffness start from it, so nothing is recomputed or rebuilt from the fields
        above (which are copies of it). A result read from a file (:meth:`load_file`) has a
        :class:`cdpr_fast.datasets.DetachedCore` instead, which refuses every use with an
        InvalidInputError: solve it again for those (docs/results.md#what-a-loaded-result-can-do).
    """

    pose: Pose
    tensions: FloatArray
    tensions_exit: FloatArray
    forces: FloatArray
    unstrained_lengths: FloatArray
    residual: float
    success: bool
    message: str
    nit: int
    model: str
    fx: FloatArray
    fz: FloatArray
    at_min: NDArray[np.bool_]
    at_max: NDArray[np.bool_]
    slack: NDArray[np.bool_]
    stable: bool
    wrench: FloatArray
    added_mass: float
    robot: Robot = field(repr=False, compare=False)
    core: Any = field(repr=False, compare=False)

    def to_xarray(self) -> Any:
        """The result as an ``xarray.Dataset`` (needs the optional xarray; docs/results.md).

        Returns
        -------
        xarray.Dataset
            One variable per field (``pose``, ``tensions``, ..., ``added_mass``), each with
            ``units`` and ``long_name``; dimensions ``cable``, ``component`` (``x y z rx ry
            rz``, ``x y z`` for a point platform) and ``axis``; the robot's TOML text
            (``robot``) and the package version (``cdpr_fast_version``) as attributes.
        """
        from .datasets import statics_result_dataset

        return statics_result_dataset(self)

    def save(self, path: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
        """Write :meth:`to_xarray` to a ``.nc``, ``.csv`` or ``.json`` file (docs/results.md).

        Parameters
        ----------
        path : str or os.PathLike
            The file; its extension picks the format, its directory must exist.
        overwrite : bool, optional
            Replace an existing file (default: refuse it).

        Returns
        -------
        pathlib.Path
            ``path``, written whole or not at all.

        Raises
        ------
        InvalidInputError
            Another extension, a missing directory, an existing file without ``overwrite``,
            or a failed write (``field`` ``"path"``).
        """
        from .datasets import write

        return write(self.to_xarray(), path, overwrite=overwrite)

    @classmethod
    def from_xarray(cls, dataset: Any) -> StaticsResult:
        """The result held by a dataset of :meth:`to_xarray` (plain data: no ``core``).

        Parameters
        ----------
        dataset : xarray.Dataset

        Returns
        -------
        StaticsResult
            Its ``robot`` rebuilt from the dataset's ``robot`` attribute; its ``core`` a
            :class:`cdpr_fast.datasets.DetachedCore`, so it cannot be passed to
            :func:`stiffness_matrix` or the dynamics unless solved again.

        Raises
        ------
        InvalidInputError
            Not the dataset of a StaticsResult (``field`` ``"dataset"``).
        """
        from .datasets import statics_result_fields

        return cls(**statics_result_fields(dataset))

    @classmethod
    def load_file(cls, path: str | os.PathLike[str]) -> StaticsResult:
        """Read a result written by :meth:`save` (plain data, as :meth:`from_xarray`).

        Parameters
        ----------
        path : str or os.PathLike
            A ``.nc``, ``.csv`` or ``.json`` file.

        Returns
        -------
        StaticsResult

        Raises
        ------
        InvalidInputError
            A missing or unreadable file, or not a StaticsResult (``field`` ``"path"``).
        """
        from .datasets import read, statics_result_fields

        return cls(**statics_result_fields(read(path), str(os.fspath(path))))


@dataclass(frozen=True)
class StaticsBatch:
    """Statics of many poses or load cases; NaN and a non-zero ``status`` where one failed.

    Attributes
    ----------
    poses : numpy.ndarray, shape (n, 6)
        Poses ``[x, y, z, rx, ry, rz]``.
    tensions, tensions_exit, unstrained_lengths, fx, fz : numpy.ndarray, shape (n, m)
        As in :class:`StaticsResult`.
    forces : numpy.ndarray, shape (n, m, 3)
        Cable forces on the platform [N].
    residual : numpy.ndarray, shape (n,)
    nit : numpy.ndarray of int, shape (n,)
    stable : numpy.ndarray of bool, shape (n,)
    at_min, at_max, slack : numpy.ndarray of bool, shape (n, m)
    status : numpy.ndarray of int, shape (n,)
        0 on success (see :data:`cdpr_fast.errors.STATUS_MESSAGES`).
    messages : list of str
        Per-item error message ("" on success).
    model : str
    robot : Robot or None
        The robot solved (its cable names and TOML text go into :meth:`to_xarray`).
    items : {"pose", "load"}
        What each item is: a pose (inverse statics) or a load case (forward statics); the
        name of the batch dimension of :meth:`to_xarray`.
    """

    poses: FloatArray
    tensions: FloatArray
    tensions_exit: FloatArray
    forces: FloatArray
    unstrained_lengths: FloatArray
    fx: FloatArray
    fz: FloatArray
    residual: FloatArray
    nit: NDArray[np.int32]
    stable: NDArray[np.bool_]
    at_min: NDArray[np.bool_]
    at_max: NDArray[np.bool_]
    slack: NDArray[np.bool_]
    status: NDArray[np.int32]
    messages: list[str]
    model: str
    robot: Robot | None = field(default=None, repr=False, compare=False)
    items: Literal["pose", "load"] = "pose"

    @property
    def success(self) -> NDArray[np.bool_]:
        """True where the item was solved."""
        return np.asarray(self.status == STATUS_OK)

    def to_xarray(self) -> Any:
        """The batch as an ``xarray.Dataset`` (needs the optional xarray; docs/results.md).

        Returns
        -------
        xarray.Dataset
            One variable per field, each with ``units`` and ``long_name``; dimensions
            :attr:`items` (``pose`` or ``load``), ``cable``, ``component``, ``axis``;
            ``status`` int32; the robot's TOML text (when known) and the package version as
            attributes.
        """
        from .datasets import statics_batch_dataset

        return statics_batch_dataset(self)

    def save(self, path: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
        """Write :meth:`to_xarray` to a ``.nc``, ``.csv`` or ``.json`` file (docs/results.md).

        Parameters
        ----------
        path : str or os.PathLike
            The file; its extension picks the format (CSV: one row per item).
        overwrite : bool, optional
            Replace an existing file (default: refuse it).

        Returns
        -------
        pathlib.Path
            ``path``, written whole or not at all.

        Raises
        ------
        InvalidInputError
            Another extension, a missing directory, an existing file without ``overwrite``,
            or a failed write (``field`` ``"path"``).
        """
        from .datasets import write

        return write(self.to_xarray(), path, overwrite=overwrite)

    @classmethod
    def from_xarray(cls, dataset: Any) -> StaticsBatch:
        """The batch held by a dataset of :meth:`to_xarray`.

        Parameters
        ----------
        dataset : xarray.Dataset

        Returns
        -------
        StaticsBatch
            ``status`` and ``nit`` int32; ``robot`` rebuilt from the ``robot`` attribute.

        Raises
        ------
        InvalidInputError
            Not the dataset of a StaticsBatch (``field`` ``"dataset"``).
        """
        from .datasets import statics_batch_fields

        return cls(**statics_batch_fields(dataset))

    @classmethod
    def load_file(cls, path: str | os.PathLike[str]) -> StaticsBatch:
        """Read a batch written by :meth:`save`.

        Parameters
        ----------
        path : str or os.PathLike
            A ``.nc``, ``.csv`` or ``.json`` file.

        Returns
        -------
        StaticsBatch

        Raises
        ------
        InvalidInputError
            A missing or unreadable file, or not a StaticsBatch (``field`` ``"path"``).
        """
        from .datasets import read, statics_batch_fields

        return cls(**statics_batch_fields(read(path), str(os.fspath(path))))


def _batch(
    out: dict[str, Any],
    model: str,
    robot: Robot | None = None,
    items: Literal["pose", "load"] = "pose",
) -> StaticsBatch:
    return StaticsBatch(
        poses=out["pose"],
        tensions=out["tensions"],
        tensions_exit=out["tensions_exit"],
        forces=out["forces"],
        unstrained_lengths=out["unstrained_lengths"],
        fx=out["fx"],
        fz=out["fz"],
        residual=out["residual"],
        nit=out["iterations"],
        stable=out["stable"],
        at_min=out["at_min"],
        at_max=out["at_max"],
        slack=out["slack"],
        status=out["status"],
        messages=list(out["messages"]),
        model=model,
        robot=robot,
        items=items,
    )


def _single(
    robot: Robot, core: Any, b: StaticsBatch, wrench: FloatArray, added_mass: float, message: str
) -> StaticsResult:
    """The :class:`StaticsResult` of the state ``core`` whose columns are ``b`` (one item)."""
    return StaticsResult(
        pose=Pose(position=b.poses[0, :3], rotation=b.poses[0, 3:]),
        tensions=b.tensions[0],
        tensions_exit=b.tensions_exit[0],
        forces=b.forces[0],
        unstrained_lengths=b.unstrained_lengths[0],
        residual=float(b.residual[0]),
        success=bool(b.status[0] == STATUS_OK),
        message=message,
        nit=int(b.nit[0]),
        model=b.model,
        fx=b.fx[0],
        fz=b.fz[0],
        at_min=b.at_min[0],
        at_max=b.at_max[0],
        slack=b.slack[0],
        stable=bool(b.stable[0]),
        wrench=wrench,
        added_mass=added_mass,
        robot=robot,
        core=core,
    )


def _mass(value: float) -> float:
    arr = as_float_array("added_mass", value)
    if arr.ndim != 0:
        raise _invalid("added_mass", f"expected one mass [kg], got shape {arr.shape}")
    v = float(arr)
    if not (np.isfinite(v) and v >= 0):
        raise _invalid("added_mass", f"must be finite and >= 0 kg, got {v}")
    return v


def inverse_statics(
    robot: Robot,
    pose: Pose | ArrayLike,
    *,
    model: StaticsModel = "catenary",
    wrench: ArrayLike | None = None,
    added_mass: float = 0.0,
) -> StaticsResult:
    """Tensions and unstrained lengths that hold the platform at ``pose``.

    Minimises ``Σ τ_B²`` (tensions at the attachments) subject to equilibrium with the platform
    weight and ``wrench``, ``tension_min <= τ_B`` and ``τ_A <= tension_max`` (tensions at the
    exit points); the bounds may be active. ``"spring"``: straight massless cables, one QP,
    ``L0 = l/(1 + τ/EA)``. ``"catenary"``: sequential QPs along each cable's exact catenary
    force curve, from the spring solution.

    Parameters
    ----------
    robot : Robot
    pose : Pose or array_like, shape (6,) or (3,)
        ``[x, y, z, rx, ry, rz]`` (m, rad).
    model : {"catenary", "spring"}, optional
    wrench : array_like, shape (6,), optional
        External wrench on top of the weight: force [N], moment about the reference point
        [N m], world frame.
    added_mass : float, optional
        Mass added at the centre of mass [kg].

    Returns
    -------
    StaticsResult

    Raises
    ------
    InfeasiblePoseError
        No tension distribution within the bounds; the message names the cables and bounds.
    InvalidInputError
        Bad pose, wrench or model.
    ConvergenceError, SlackCableError
        The sag-aware solve failed.
    """
    _check_model("model", model, ("catenary", "spring"))
    core = core_robot(robot)
    p = pose_array(robot, pose)
    w = _wrench_array(robot, wrench)
    am = _mass(added_mass)
    try:
        state = _core.inverse_statics_one(core, p, w, am, model=model)
    except InfeasiblePoseError as exc:
        reasons = infeasibility_reasons(
            robot, p, [str(exc)], wrenches=w, added_masses=am, model=model
        )[0]
        if not reasons:
            raise
        err = InfeasiblePoseError(explained(str(exc), reasons))
        err.__dict__.update(vars(exc))
        raise err from None
    b = _batch(state.columns(), model)
    msg = "solved"
    if b.at_min[0].any() or b.at_max[0].any():
        names = np.asarray(robot.cable_names)
        msg = (
            f"solved; at tension_min: {names[b.at_min[0]].tolist()}"
            f", at tension_max: {names[b.at_max[0]].tolist()}"
        )
    return _single(robot, state, b, w, am, msg)


def inverse_statics_batch(
    robot: Robot,
    poses: Sequence[Pose] | ArrayLike,
    *,
    model: StaticsModel = "catenary",
    wrench: ArrayLike | None = None,
    added_mass: float = 0.0,
    parallel: bool = True,
    threads: int | None = None,
) -> StaticsBatch:
    """:func:`inverse_statics` for many poses at once (rayon-parallel, GIL released).

    Parameters
    ----------
    robot : Robot
    poses : sequence of Pose or array_like, shape (n, 6)
    model, wrench, added_mass
        As in :func:`inverse_statics` (one wrench for all poses).
    parallel : bool, optional
        Use all cores (results are identical either way).
    threads : int, optional
        Worker threads (default: one per core).

    Returns
    -------
    StaticsBatch
        Infeasible or failed poses get NaN and a status; one warning summarises them.
    """
    _check_model("model", model, ("catenary", "spring"))
    core = core_robot(robot)
    p = poses_array(robot, poses)
    n = p.shape[0]
    w = np.ascontiguousarray(np.broadcast_to(_wrench_array(robot, wrench), (n, 6)))
    am = np.full(n, _mass(added_mass))
    out = _core.inverse_statics(
        core, p, w, am, model=model, parallel=parallel, threads=check_threads(threads)
    )
    infeasible = np.flatnonzero(out["status"] == STATUS_INFEASIBLE)
    if infeasible.size:
        messages = list(out["messages"])
        reasons = infeasibility_reasons(
            robot,
            p[infeasible],
            [messages[i] for i in infeasible],
            wrenches=w[infeasible],
            added_masses=am[infeasible],
            model=model,
        )
        for i, why in zip(infeasible, reasons, strict=True):
            messages[i] = explained(messages[i], why)
        out = {**out, "messages": messages}
    b = _batch(out, model, robot)
    report_failures(b.status, "inverse_statics_batch", poses=p)
    return b


def _lengths(robot: Robot, unstrained_lengths: ArrayLike) -> FloatArray:
    l0 = as_float_array("unstrained_lengths", unstrained_lengths).reshape(-1)
    if l0.size != robot.m:
        raise _invalid("unstrained_lengths", f"expected {robot.m} lengths, got {l0.size}")
    bad = ~(np.isfinite(l0) & (l0 > 0))
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise _invalid(f"unstrained_lengths[{i}]", f"must be finite and > 0, got {l0[i]}")
    return np.ascontiguousarray(l0)


def _initial(robot: Robot, initial_pose: Pose | ArrayLike | None) -> FloatArray:
    if initial_pose is None:
        if robot.home_pose is None:
            raise _invalid("initial_pose", "required: the robot has no home_pose")
        initial_pose = robot.home_pose
    return pose_array(robot, initial_pose, "initial_pose")


def forward_statics(
    robot: Robot,
    unstrained_lengths: ArrayLike,
    *,
    model: StaticsModel = "catenary",
    wrench: ArrayLike | None = None,
    added_mass: float = 0.0,
    initial_pose: Pose | ArrayLike | None = None,
) -> StaticsResult:
    """Equilibrium pose of the platform for given unstrained cable lengths.

    Newton iteration on the wrench balance with the Cartesian stiffness of the model as the
    exact Jacobian, rotations composed on SO(3), from ``initial_pose`` (Levenberg–Marquardt
    damped where the Newton step fails, e.g. when straight cables start slack). Several
    equilibria may exist: the one reached from ``initial_pose`` is returned with ``stable``
    telling whether its stiffness is positive definite. For ``"spring"``, straight cables whose
    unstrained length exceeds their chord carry no force and are flagged in ``slack``.

    Parameters
    ----------
    robot : Robot
    unstrained_lengths : array_like, shape (m,)
        Unstrained cable lengths [m].
    model : {"catenary", "spring"}, optional
    wrench : array_like, shape (6,), optional
        External wrench on top of the weight (see :func:`inverse_statics`).
    added_mass : float, optional
        Mass added at the centre of mass [kg].
    initial_pose : Pose or array_like, optional
        Start of the iteration (default: the robot's ``home_pose``).

    Returns
    -------
    StaticsResult

    Raises
    ------
    ConvergenceError
        No equilibrium found from ``initial_pose`` (with iterations and residual).
    InvalidInputError
        Bad lengths, wrench, pose or model.
    """
    _check_model("model", model, ("catenary", "spring"))
    core = core_robot(robot)
    l0 = _lengths(robot, unstrained_lengths)
    w = _wrench_array(robot, wrench)
    am = _mass(added_mass)
    state = _core.forward_statics_one(core, l0, w, am, _initial(robot, initial_pose), model=model)
    b = _batch(state.columns(), model)
    msg = "equilibrium found" + (
        "" if b.stable[0] else " (unstable: stiffness not positive definite)"
    )
    if b.slack[0].any():
        msg += f"; slack cables: {np.asarray(robot.cable_names)[b.slack[0]].tolist()}"
    return _single(robot, state, b, w, am, msg)


def forward_statics_batch(
    robot: Robot,
    unstrained_lengths: ArrayLike,
    *,
    wrenches: ArrayLike | None = None,
    added_masses: ArrayLike | None = None,
    model: StaticsModel = "catenary",
    initial_pose: Pose | ArrayLike | None = None,
    parallel: bool = True,
    threads: int | None = None,
) -> StaticsBatch:
    """:func:`forward_statics` for many load cases at once, each from ``initial_pose``.

    Parameters
    ----------
    robot : Robot
    unstrained_lengths : array_like, shape (m,)
    wrenches : array_like, shape (n, 6), optional
        External wrench of each load case (default zero).
    added_masses : array_like, shape (n,), optional
        Mass added at the centre of mass in each load case [kg] (default zero).
    model, initial_pose
        As in :func:`forward_statics`.
    parallel, threads
        As in :func:`inverse_statics_batch`.

    Returns
    -------
    StaticsBatch
    """
    b = _forward_batch(
        robot, unstrained_lengths, wrenches, added_masses, model, initial_pose, parallel, threads
    )
    report_failures(b.status, "forward_statics_batch")
    return b


def _forward_batch(
    robot: Robot,
    unstrained_lengths: ArrayLike,
    wrenches: ArrayLike | None,
    added_masses: ArrayLike | None,
    model: StaticsModel,
    initial_pose: Pose | ArrayLike | None,
    parallel: bool,
    threads: int | None,
) -> StaticsBatch:
    """:func:`forward_statics_batch` without its warning (the caller reports failures)."""
    _check_model("model", model, ("catenary", "spring"))
    core = core_robot(robot)
    l0 = _lengths(robot, unstrained_lengths)
    am = np.zeros(0) if added_masses is None else as_float_array("added_masses", added_masses)
    if wrenches is None:
        n = max(am.size, 1)
        w = np.zeros((n, 6))
    else:
        w = _wrench_rows(robot, wrenches, "wrenches", rows=True)
        n = w.shape[0]
    if am.size == 0:
        am = np.zeros(n)
    if am.shape != (n,):
        raise _invalid("added_masses", f"expected {n} masses, got shape {am.shape}")
    out = _core.forward_statics(
        core,
        l0,
        np.ascontiguousarray(w),
        np.ascontiguousarray(am),
        _initial(robot, initial_pose),
        model=model,
        parallel=parallel,
        threads=check_threads(threads),
    )
    return _batch(out, model, robot, "load")


def stiffness_matrix(
    robot: Robot, statics: StaticsResult, *, model: StiffnessModel = "catenary"
) -> FloatArray:
    """Cartesian stiffness of the platform at a statics solution.

    ``"catenary"``: ``Σ Gᵢᵀ Kᵢ Gᵢ`` with the 3×3 elastic-catenary cable stiffness plus the
    geometric term of the tangent forces and the weight. ``"spring"``: ``Jᵀ diag(EA/L0) J``
    (independent of the load). ``"spring-geometric"``: the massless limit of the catenary form,
    ``(EA/L0) e eᵀ + (τ/l)(I − e eᵀ)`` per cable with the geometric term.

    Parameters
    ----------
    robot : Robot
        The robot the statics result belongs to.
    statics : StaticsResult
        From :func:`inverse_statics` or :func:`forward_statics` (``"catenary"`` stiffness
        needs a catenary result).
    model : {"catenary", "spring", "spring-geometric"}, optional

    Returns
    -------
    numpy.ndarray, shape (6, 6) or (3, 3)
        Restoring stiffness ``-d(wrench)/d(δp, δθ)`` [N/m, N/rad, N m/m, N m/rad]; δθ a small
        rotation about world axes. Symmetric positive definite at a stable equilibrium.
    """
    _check_model("model", model, ("catenary", "spring", "spring-geometric"))
    check_statics(robot, statics)
    return np.asarray(statics.core.stiffness(model))


def check_statics(robot: Robot, statics: StaticsResult, *, catenary: bool = False) -> None:
    """Check that ``statics`` is a solution of ``robot`` (of the catenary model if asked).

    Raises
    ------
    InvalidInputError
        Naming ``statics``: not a :class:`StaticsResult`, of another robot, read from a file
        (no solved state to start from), not a solution, or not a catenary solution when
        ``catenary``.
    """
    from .datasets import DetachedCore

    if not isinstance(statics, StaticsResult):
        raise _invalid("statics", f"expected a StaticsResult, got {type(statics).__name__}")
    if statics.robot is not robot and statics.robot != robot:
        raise _invalid("statics", "this statics result belongs to another robot")
    if isinstance(statics.core, DetachedCore):
        raise statics.core.error()
    if not statics.success:
        raise _invalid("statics", "the statics result is not a solution")
    if catenary and statics.model != "catenary":
        raise _invalid("statics", "this needs a catenary statics result")


@dataclass(frozen=True)
class PoseErrorResult:
    """Pose error of the platform under a sequence of loads, lengths held.

    Attributes
    ----------
    loads : list
        The loads as given (added mass [kg] or wrench).
    added_mass : numpy.ndarray, shape (n,)
        Added mass of each load case [kg].
    wrench : numpy.ndarray, shape (n, 6)
        External wrench of each load case.
    position_error : numpy.ndarray, shape (n, 3)
        ``p(load) − p_d`` [m].
    rotation_error : numpy.ndarray, shape (n, 3)
        Rotation vector of ``R(load) R_dᵀ`` [rad].
    poses : numpy.ndarray, shape (n, 6)
        Equilibrium poses.
    tensions : numpy.ndarray, shape (n, m)
        Tensions at the platform [N].
    unstrained_lengths : numpy.ndarray, shape (m,)
        The lengths held (from the commanded model at the reference load).
    status : numpy.ndarray of int, shape (n,)
    model, commanded : str
    robot : Robot or None
        The robot (its cable names and TOML text go into :meth:`to_xarray`).
    """

    loads: list[Any]
    added_mass: FloatArray
    wrench: FloatArray
    position_error: FloatArray
    rotation_error: FloatArray
    poses: FloatArray
    tensions: FloatArray
    unstrained_lengths: FloatArray
    status: NDArray[np.int32]
    model: str
    commanded: str
    robot: Robot | None = field(default=None, repr=False, compare=False)

    @property
    def success(self) -> NDArray[np.bool_]:
        """True where the forward problem was solved."""
        return np.asarray(self.status == STATUS_OK)

    def to_xarray(self) -> Any:
        """The result as an ``xarray.Dataset`` (needs the optional xarray; docs/results.md).

        Returns
        -------
        xarray.Dataset
            One variable per field (``loads`` as ``load_kind``, ``added_mass`` and
            ``wrench``), each with ``units`` and ``long_name``; dimensions ``load``, ``cable``,
            ``component``, ``axis``; no ``rotation_error`` for a point platform; ``status``
            int32; the robot's TOML text (when known) and the package version as attributes.
        """
        from .datasets import pose_error_dataset

        return pose_error_dataset(self)

    def save(self, path: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
        """Write :meth:`to_xarray` to a ``.nc``, ``.csv`` or ``.json`` file (docs/results.md).

        Parameters
        ----------
        path : str or os.PathLike
            The file; its extension picks the format (CSV: one row per load case).
        overwrite : bool, optional
            Replace an existing file (default: refuse it).

        Returns
        -------
        pathlib.Path
            ``path``, written whole or not at all.

        Raises
        ------
        InvalidInputError
            Another extension, a missing directory, an existing file without ``overwrite``,
            or a failed write (``field`` ``"path"``).
        """
        from .datasets import write

        return write(self.to_xarray(), path, overwrite=overwrite)

    @classmethod
    def from_xarray(cls, dataset: Any) -> PoseErrorResult:
        """The result held by a dataset of :meth:`to_xarray`.

        Parameters
        ----------
        dataset : xarray.Dataset

        Returns
        -------
        PoseErrorResult
            ``loads`` rebuilt as floats (added masses) and wrench arrays; ``status`` int32.

        Raises
        ------
        InvalidInputError
            Not the dataset of a PoseErrorResult (``field`` ``"dataset"``).
        """
        from .datasets import pose_error_fields

        return cls(**pose_error_fields(dataset))

    @classmethod
    def load_file(cls, path: str | os.PathLike[str]) -> PoseErrorResult:
        """Read a result written by :meth:`save`.

        Parameters
        ----------
        path : str or os.PathLike
            A ``.nc``, ``.csv`` or ``.json`` file.

        Returns
        -------
        PoseErrorResult

        Raises
        ------
        InvalidInputError
            A missing or unreadable file, or not a PoseErrorResult (``field`` ``"path"``).
        """
        from .datasets import pose_error_fields, read

        return cls(**pose_error_fields(read(path), str(os.fspath(path))))


def _parse_loads(robot: Robot, loads: Sequence[float | ArrayLike]) -> tuple[FloatArray, FloatArray]:
    if isinstance(loads, np.ndarray):
        loads = list(loads) if loads.ndim else []
    if isinstance(loads, (str, bytes)) or not isinstance(loads, Sequence) or len(loads) == 0:
        raise _invalid(
            "loads", f"expected a non-empty sequence of masses [kg] or wrenches, got {loads!r}"
        )
    parsed = [load_of(robot, load, f"loads[{i}]") for i, load in enumerate(loads)]
    masses = [m for m, _ in parsed]
    wrenches = [w for _, w in parsed]
    return np.array(masses, dtype=np.float64), np.array(wrenches, dtype=np.float64).reshape(-1, 6)


def pose_error(
    robot: Robot,
    pose: Pose | ArrayLike,
    loads: Sequence[float | ArrayLike],
    *,
    model: StaticsModel = "catenary",
    commanded: Literal["catenary", "spring", "chord"] = "catenary",
) -> PoseErrorResult:
    """Static stiffness index: how far the platform moves as the load changes, lengths held.

    The unstrained lengths are those a controller commands for ``pose`` at the reference load
    (the platform weight alone): the sag-aware inverse solution (``"catenary"``), the straight
    spring one (``"spring"``), or the bare chord lengths (``"chord"``, an uncompensated
    geometric controller). For each load, the forward problem of ``model`` is solved from
    ``pose`` and the error ``X(load) − X_d`` reported. With sagging cables the error is not
    linear in the load: the robot stiffens as the tensions rise.

    Parameters
    ----------
    robot : Robot
    pose : Pose or array_like
        Nominal pose X_d.
    loads : sequence
        Each an added mass at the centre of mass [kg] (a number) or an external wrench
        (6 numbers: force [N], moment [N m]).
    model : {"catenary", "spring"}, optional
        Cable model of the forward problem.
    commanded : {"catenary", "spring", "chord"}, optional
        Which model's unstrained lengths are held.

    Returns
    -------
    PoseErrorResult
        Failed load cases have NaN errors and a non-zero status (one warning).
    """
    _check_model("model", model, ("catenary", "spring"))
    core_robot(robot)  # validates the robot before anything else
    _check_model("commanded", commanded, ("catenary", "spring", "chord"))
    p = pose_array(robot, pose)
    masses, wrenches = _parse_loads(robot, loads)
    if commanded == "chord":
        pz = Pose(position=p[:3], rotation=p[3:])
        b_world = pz.transform(robot.attachments)
        l0 = np.linalg.norm(b_world - robot.exit_points, axis=1)
    else:
        l0 = inverse_statics(robot, p, model=commanded).unstrained_lengths
    b = _forward_batch(robot, l0, wrenches, masses, model, p, True, None)
    nominal = Pose(position=p[:3], rotation=p[3:])
    n = masses.size
    dpos = np.full((n, 3), np.nan)
    drot = np.full((n, 3), np.nan)
    for k in np.flatnonzero(b.success):
        dp, dr = Pose(position=b.poses[k, :3], rotation=b.poses[k, 3:]).error(nominal)
        dpos[k], drot[k] = dp, dr
    report_failures(b.status, "pose_error")
    return PoseErrorResult(
        loads=list(loads),
        added_mass=masses,
        wrench=wrenches,
        position_error=dpos,
        rotation_error=drot,
        poses=b.poses,
        tensions=b.tensions,
        unstrained_lengths=l0,
        status=b.status,
        model=model,
        commanded=commanded,
        robot=robot,
    )


@dataclass(frozen=True)
class TrajectoryResult:
    """Inverse statics along a path: the lengths a controller commands, pose by pose.

    Attributes
    ----------
    poses : numpy.ndarray, shape (n, 6)
        The path ``[x, y, z, rx, ry, rz]`` [m, rad].
    times : numpy.ndarray, shape (n,) or None
        Times of the poses [s], when given.
    unstrained_lengths : numpy.ndarray, shape (n, m)
        Sag-compensated unstrained lengths of the cables [m] (the model's inverse statics).
    unstrained_lengths_spring : numpy.ndarray, shape (n, m)
        The straight-spring model's unstrained lengths [m].
    length_difference : numpy.ndarray, shape (n, m)
        ``unstrained_lengths − unstrained_lengths_spring`` [m]: what the sag compensation adds.
    tensions, tensions_exit : numpy.ndarray, shape (n, m)
        Tensions at the platform attachments and at the exit points [N].
    status : numpy.ndarray of int32, shape (n,)
        0 where the pose was solved (and, when asked, its pose error too).
    messages : list of str
        What failed at each pose ("" when nothing did).
    position_error, rotation_error : numpy.ndarray, shape (n, 3), or None
        With ``load``: the pose error under the load change, lengths held [m, rad].
    pose_error_status : numpy.ndarray of int32, shape (n,), or None
    model : str
    cable_names : tuple of str
    """

    poses: FloatArray
    times: FloatArray | None
    unstrained_lengths: FloatArray
    unstrained_lengths_spring: FloatArray
    length_difference: FloatArray
    tensions: FloatArray
    tensions_exit: FloatArray
    status: NDArray[np.int32]
    messages: list[str]
    position_error: FloatArray | None
    rotation_error: FloatArray | None
    pose_error_status: NDArray[np.int32] | None
    model: str
    cable_names: tuple[str, ...]

    @property
    def success(self) -> NDArray[np.bool_]:
        """True where the pose (and its pose error, when asked) was solved."""
        return np.asarray(self.status == STATUS_OK)

    def table(self) -> tuple[list[str], FloatArray]:
        """The result as a table: header (with units) and rows, one per pose.

        Columns: ``t [s]`` (when times were given), the pose, then per cable its unstrained
        length, its difference to the spring model and its tensions at both ends, the pose
        error when computed, and ``status``.
        """
        cols: list[tuple[str, FloatArray]] = []
        if self.times is not None:
            cols.append(("t [s]", self.times))
        for j, c in enumerate(("x", "y", "z", "rx", "ry", "rz")):
            cols.append((f"{c} [{'m' if j < 3 else 'rad'}]", self.poses[:, j]))
        for i, name in enumerate(self.cable_names):
            cols.append((f"L0_{name} [m]", self.unstrained_lengths[:, i]))
        for i, name in enumerate(self.cable_names):
            cols.append((f"dL0_spring_{name} [m]", self.length_difference[:, i]))
        for i, name in enumerate(self.cable_names):
            cols.append((f"tension_{name} [N]", self.tensions[:, i]))
        for i, name in enumerate(self.cable_names):
            cols.append((f"tension_exit_{name} [N]", self.tensions_exit[:, i]))
        if self.position_error is not None and self.rotation_error is not None:
            for j, c in enumerate(("x", "y", "z")):
                cols.append((f"position_error_{c} [m]", self.position_error[:, j]))
            for j, c in enumerate(("x", "y", "z")):
                cols.append((f"rotation_error_{c} [rad]", self.rotation_error[:, j]))
        cols.append(("status", self.status.astype(np.float64)))
        return [h for h, _ in cols], np.column_stack([v for _, v in cols])

    def save(self, path: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
        """Write the table as CSV (``.csv``): one row per pose, units in the header.

        Files are written whole or not at all; an existing file is refused unless
        ``overwrite``.
        """
        target = Path(path_argument("path", path))
        if target.suffix.lower() != ".csv":
            raise _invalid("path", f"{target}: expected a .csv file")
        header, rows = self.table()

        def write(f: BinaryIO) -> None:
            text = io.StringIO()
            w = csv.writer(text, lineterminator="\n")
            w.writerow(header)
            for k, row in enumerate(rows):
                cells = [repr(float(v)) for v in row[:-1]] + [str(int(self.status[k]))]
                w.writerow(cells)
            f.write(text.getvalue().encode("utf-8"))

        write_whole(target, write, overwrite=overwrite)
        return target


def trajectory(
    robot: Robot,
    poses: ArrayLike,
    *,
    times: ArrayLike | None = None,
    model: StaticsModel = "catenary",
    wrench: ArrayLike | None = None,
    added_mass: float = 0.0,
    load: float | ArrayLike | None = None,
    parallel: bool = True,
    threads: int | None = None,
    warm_start: bool = True,
) -> TrajectoryResult:
    """Inverse statics along an ordered path of poses: the lengths a controller commands.

    Each pose of the catenary model starts from the solution of the pose before it (a warm
    start, in segments of 64 poses solved in parallel; a pose after a failed one starts cold),
    and gets the solution :func:`inverse_statics_batch` gives, to the solve's tolerance
    (docs/statics.md#trajectories); results do not depend on the thread count. A pose that
    cannot be solved (outside the workspace) gets a status and NaN and the rest of the path is
    kept. The result adds the straight-spring lengths and
    their difference, the tensions at both ends and, with ``load``, the pose error under a
    load change at every pose (one batched forward solve per pose, lengths held).

    Parameters
    ----------
    robot : Robot
    poses : array_like, shape (n, 6) or (n, 3)
        The path, e.g. from :mod:`cdpr_fast.path` (``line``, ``waypoints``, ``read_csv``).
    times : array_like, shape (n,), optional
        Times of the poses [s], carried into the result.
    model : {"catenary", "spring"}, optional
        The model whose unstrained lengths are commanded.
    wrench, added_mass
        The load the platform carries along the path (as in :func:`inverse_statics`).
    load : float or array_like, optional
        A load change (added mass [kg] or wrench) under which the pose error is computed at
        every pose with the commanded lengths held (forward statics from the pose).
    parallel, threads
        As in :func:`inverse_statics_batch`.
    warm_start : bool, optional
        Start each pose from the previous solution (default); False solves every pose cold,
        as :func:`inverse_statics_batch`.

    Returns
    -------
    TrajectoryResult
        One warning summarises the failed poses.
    """
    from .path import as_path

    _check_model("model", model, ("catenary", "spring"))
    core = core_robot(robot)
    p = as_path(poses)
    if robot.platform.kind == "point" and np.any(p[:, 3:] != 0):
        raise _invalid("poses", "a point platform has no orientation; rotation must be zero")
    n = p.shape[0]
    t = None
    if times is not None:
        t = as_float_array("times", times).reshape(-1)
        if t.shape != (n,) or not np.isfinite(t).all() or np.any(np.diff(t) <= 0):
            raise _invalid("times", f"expected {n} finite, increasing times [s]")
    w = np.ascontiguousarray(np.broadcast_to(_wrench_array(robot, wrench), (n, 6)))
    am = np.full(n, _mass(added_mass))
    th = check_threads(threads)
    if not isinstance(warm_start, (bool, np.bool_)):
        raise _invalid("warm_start", f"expected True or False, got {warm_start!r}")
    cols = _core.inverse_statics(
        core, p, w, am, model=model, parallel=parallel, threads=th, warm=bool(warm_start)
    )
    spring = _core.inverse_statics(core, p, w, am, model="spring", parallel=parallel, threads=th)
    status = np.array(cols["status"], dtype=np.int32)
    messages = list(cols["messages"])
    pos_err = rot_err = pe_status = None
    if load is not None:
        extra_mass, extra_wrench = load_of(robot, load, "load")
        ok = np.flatnonzero(status == STATUS_OK)
        fwd = _core.forward_statics_each(
            core,
            np.ascontiguousarray(cols["unstrained_lengths"][ok]),
            np.ascontiguousarray(p[ok]),
            np.ascontiguousarray(w[0] + extra_wrench),
            float(am[0] + extra_mass),
            model=model,
            parallel=parallel,
            threads=th,
        )
        pos_err, rot_err = np.full((n, 3), np.nan), np.full((n, 3), np.nan)
        pe_status = np.zeros(n, np.int32)
        pe_status[ok] = fwd["status"]
        got = fwd["status"] == STATUS_OK
        reached = fwd["pose"][got]
        nominal = p[ok][got]
        pos_err[ok[got]] = reached[:, :3] - nominal[:, :3]
        r_err = Rotation.from_rotvec(reached[:, 3:]) * Rotation.from_rotvec(nominal[:, 3:]).inv()
        rot_err[ok[got]] = r_err.as_rotvec()
        for j, k in enumerate(ok):
            if not got[j]:
                status[k] = fwd["status"][j]
                messages[k] = "pose error under the load: " + fwd["messages"][j]
    l0 = cols["unstrained_lengths"]
    l0s = spring["unstrained_lengths"]
    result = TrajectoryResult(
        poses=p,
        times=t,
        unstrained_lengths=l0,
        unstrained_lengths_spring=l0s,
        length_difference=l0 - l0s,
        tensions=cols["tensions"],
        tensions_exit=cols["tensions_exit"],
        status=status,
        messages=messages,
        position_error=pos_err,
        rotation_error=rot_err,
        pose_error_status=pe_status,
        model=model,
        cable_names=robot.cable_names,
    )
    report_failures(status, "trajectory", poses=p)
    return result


# ---------------------------------------------------------------------------------------------
# Why a pose is infeasible, in the user's terms (appended to the core's message).
# ---------------------------------------------------------------------------------------------

SLAB_RATIO = 0.1
"""Exit points whose thinnest extent (smallest singular value of the centred points) is below
this fraction of their widest are taken as a layer (a suspended robot): the position is then
checked against their convex hull seen from above (in x, y), not the flat 3-D hull."""

KNEE_MARGIN = 1.05
"""Factor of the core on the lowest tension of a sagging cable (docs/statics.md#the-knee-margin)."""

_BOUND = re.compile(r"cable '([^']*)' (reaching|at) (tension_min|tension_max)")


def inextensible_knee(span: ArrayLike, rise: ArrayLike, weight_per_length: ArrayLike) -> FloatArray:
    """Least tension at the end ``B`` of an inextensible catenary through two points.

    Over all cable lengths, the tension at the end ``B`` of a cable whose other end ``A`` is
    ``rise`` above it and ``span`` away horizontally: the bound the sag-aware inverse statics
    raises ``tension_min`` to, times ``KNEE_MARGIN`` (docs/statics.md#the-knee-margin). The
    core's closed form (``τ_B = w a cosh(μ + u)`` along the catenaries ``y = a cosh((s −
    s0)/a)`` through both ends, minimised over ``u = span/(2a)``), the same function the solver
    uses.

    Parameters
    ----------
    span : array_like
        Horizontal distance between the ends [m], >= 0.
    rise : array_like
        Height of ``A`` above ``B`` [m] (negative: ``A`` below ``B``).
    weight_per_length : array_like
        Cable weight per length ``w = ρ g`` [N/m], >= 0.

    Returns
    -------
    numpy.ndarray
        The least tension at ``B`` [N], broadcast shape; 0 where ``w = 0`` or for a vertical
        cable hanging from ``A`` (``span = 0``, ``rise > 0``), ``w |rise|`` for a vertical one
        standing on ``A``.

    Raises
    ------
    InvalidInputError
        A negative or non-finite span or weight, or a non-finite rise.
    """
    x, h, w = np.broadcast_arrays(
        *(
            as_float_array(n, v)
            for n, v in (("span", span), ("rise", rise), ("weight_per_length", weight_per_length))
        )
    )
    out = _core.inextensible_knee(
        np.ascontiguousarray(x.reshape(-1)),
        np.ascontiguousarray(-h.reshape(-1)),
        np.ascontiguousarray(w.reshape(-1)),
    )
    return np.asarray(out).reshape(x.shape)


def _bound_cables(robot: Robot, message: str) -> dict[str, set[str]]:
    """Cables the core's message names at each bound (``"tension_min"``, ``"tension_max"``)."""
    found: dict[str, set[str]] = {"tension_min": set(), "tension_max": set()}
    for name, _, bound in _BOUND.findall(message):
        if name in robot.cable_names:
            found[bound].add(name)
    return found


def _outside_hull(exit_points: FloatArray, positions: FloatArray) -> list[str | None]:
    """For each position ``(n, 3)``, why it lies outside the exit points' hull, or None.

    The hull is the exit points' convex hull, or their footprint in x, y when they lie in a
    layer (:data:`SLAB_RATIO`); one triangulation serves every position.
    """
    from scipy.spatial import Delaunay, QhullError

    n = positions.shape[0]
    centred = exit_points - exit_points.mean(axis=0)
    sv = np.linalg.svd(centred, compute_uv=False)
    flat = sv.size < 3 or sv[-1] < SLAB_RATIO * sv[0]
    points, where = (exit_points[:, :2], positions[:, :2]) if flat else (exit_points, positions)
    try:
        inside = Delaunay(points).find_simplex(where) >= 0
    except (QhullError, ValueError):  # collinear or too few exit points: no hull to speak of
        return [None] * n
    out: list[str | None] = []
    for k in range(n):
        if inside[k]:
            out.append(None)
            continue
        xyz = ", ".join(f"{v:.6g}" for v in positions[k])
        out.append(
            f"the position ({xyz}) m is outside the exit points' footprint (their convex hull "
            "in x, y): every cable pulls towards its exit point, so they cannot balance the "
            "weight there"
            if flat
            else f"the position ({xyz}) m is outside the convex hull of the exit points"
        )
    return out


def infeasibility_reasons(
    robot: Robot,
    poses: ArrayLike,
    messages: Sequence[str],
    *,
    wrenches: ArrayLike | None = None,
    added_masses: ArrayLike | None = None,
    model: StaticsModel = "catenary",
) -> list[list[str]]:
    """Why each pose is infeasible, in the user's terms, where it can be known.

    Checked for each pose (docs/statics.md#why-a-pose-is-infeasible): the attachments of the
    cables the core names at a bound (or of all cables) at or above their exit points; the
    position outside the exit points' convex hull (seen from above for exit points in a layer,
    :data:`SLAB_RATIO`); the tensions at the exit points (winch ends) that the pose needs above
    ``tension_max``, from a second solve without upper bounds, or that it stays infeasible
    without them; the lowest tension of a sagging cable named at ``tension_min`` above its
    ``tension_min`` (:func:`inextensible_knee`).

    Parameters
    ----------
    robot : Robot
    poses : array_like, shape (n, 6)
        Checked poses ``[x, y, z, rx, ry, rz]`` (m, rad), each infeasible.
    messages : sequence of str, length n
        The core's message of each pose (it names the cables at a bound).
    wrenches : array_like, shape (n, 6), optional
        External wrench of each pose (default zero).
    added_masses : array_like, shape (n,), optional
        Added mass of each pose [kg] (default zero).
    model : {"catenary", "spring"}, optional
        The model of the failed solve.

    Returns
    -------
    list of list of str
        The reasons found for each pose (possibly none).
    """
    p = np.asarray(poses, dtype=np.float64).reshape(-1, 6)
    n = p.shape[0]
    w = np.zeros((n, 6)) if wrenches is None else np.asarray(wrenches, dtype=np.float64)
    w = np.ascontiguousarray(np.broadcast_to(w, (n, 6)))
    am = np.zeros(n) if added_masses is None else np.asarray(added_masses, dtype=np.float64)
    am = np.ascontiguousarray(np.broadcast_to(am, (n,)))
    names = list(robot.cable_names)
    a = robot.exit_points
    bounds = [_bound_cables(robot, msg) for msg in messages]
    # The second solve without upper bounds, only where the core's message names one: its
    # certificate of infeasibility (the bound it could not meet and the active ones) holds
    # without the upper bounds otherwise.
    upper = np.array(
        [
            bool(bd["tension_max"]) or "tension_max" in msg
            for bd, msg in zip(bounds, messages, strict=True)
        ],
        dtype=bool,
    ).reshape(n)
    status = np.full(n, -1, np.int32)
    tensions_exit = np.full((n, robot.m), np.nan)
    if upper.any():
        relaxed = robot.with_cable_properties(tension_max=np.inf)
        out = _core.inverse_statics(
            core_robot(relaxed),
            np.ascontiguousarray(p[upper]),
            np.ascontiguousarray(w[upper]),
            np.ascontiguousarray(am[upper]),
            model=model,
            parallel=True,
            threads=None,
        )
        status[upper] = out["status"]
        tensions_exit[upper] = out["tensions_exit"]
    # Everything per pose that is arithmetic, for all poses at once; the loop only words it.
    b = np.einsum("nij,mj->nmi", Rotation.from_rotvec(p[:, 3:]).as_matrix(), robot.attachments)
    b += p[:, None, :3]
    above = b[:, :, 2] >= a[None, :, 2]
    hull = _outside_hull(a, p[:, :3]) if n else []
    if model == "catenary" and n:
        span = np.hypot(a[None, :, 0] - b[:, :, 0], a[None, :, 1] - b[:, :, 1])
        knees = KNEE_MARGIN * inextensible_knee(
            span.ravel(),
            (a[None, :, 2] - b[:, :, 2]).ravel(),
            np.tile(robot.weight_per_length, n),
        ).reshape(n, robot.m)
    reasons: list[list[str]] = []
    for k in range(n):
        found: list[str] = []
        bound = bounds[k]
        named = bound["tension_min"] | bound["tension_max"]
        if above[k].all():
            found.append(
                "every attachment is at or above its exit point: no cable can pull the "
                "platform up against its weight"
            )
        else:
            for i in np.flatnonzero(above[k]):
                if names[i] in named:
                    found.append(
                        f"cable {names[i]!r} pulls down: its attachment (z = {b[k, i, 2]:.6g} m) "
                        f"is at or above its exit point (z = {a[i, 2]:.6g} m)"
                    )
        outside = hull[k]
        if outside is not None:
            found.append(outside)
        if status[k] == STATUS_OK:
            tau_a = tensions_exit[k]
            over = np.flatnonzero(tau_a > robot.tension_max)
            if over.size:
                found.append(
                    "without the tension_max bounds it needs, at the winch ends (exit points), "
                    + ", ".join(
                        f"{tau_a[i]:.6g} N in {names[i]!r} (max {robot.tension_max[i]:.6g})"
                        for i in over
                    )
                )
        elif upper[k]:
            found.append("it stays infeasible without the tension_max bounds")
        if model == "catenary":
            knee = knees[k]
            raised = [
                i
                for i in range(robot.m)
                if names[i] in bound["tension_min"] and knee[i] > robot.tension_min[i]
            ]
            if raised:
                found.append(
                    "sagging cables cannot go below "
                    + ", ".join(
                        f"{knee[i]:.4g} N in {names[i]!r} (min {robot.tension_min[i]:.6g})"
                        for i in raised
                    )
                    + f" ({KNEE_MARGIN} × the least tension of a catenary between the cable's ends)"
                )
        reasons.append(found)
    return reasons


def explained(message: str, reasons: Sequence[str]) -> str:
    """``message`` with ``reasons`` appended (``"<message>; why: <r1>; <r2>"``), or unchanged.

    Parameters
    ----------
    message : str
        The core's message.
    reasons : sequence of str
        From :func:`infeasibility_reasons`.

    Returns
    -------
    str
    """
    return f"{message}; why: {'; '.join(reasons)}" if reasons else message
