"""What ``cdpr-fast`` prints and the HTML report shows, computed once per robot and pose.

:class:`PoseAnalysis` solves the inverse statics of one robot at one pose with the catenary and
the spring cable models (each once, on first use) and derives from those two solutions what the
command line and :func:`cdpr_fast.report.write_report` present: the statics table, the Cartesian
stiffness of three models, the natural frequencies by several methods, the FRF and its default
band, the sag of each cable and the pose error under load. Module functions cover the grid
sweeps (:func:`default_workspace_box`, :func:`workspace_data`, :func:`workspace_maps`) and the
conversion of results to JSON (:func:`jsonable`).

Nothing here prints, draws or writes files. Long work reports its progress through a callback
``progress(done, total)`` (see :data:`ProgressCallback`); ``None`` is silent.

Units: SI (m, N, kg, rad); frequencies in Hz.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import workspace
from .catenary import profile
from .dynamics import (
    AXIAL_WARNING_RATIO,
    FRF_PEAK_PROMINENCE,
    MAX_FREQUENCIES,
    MAX_MODES,
    FrequencyResponse,
    FrfPeak,
    Method,
    Modes,
    dsm_core,
    frequency_response,
    frf_peaks,
    match_modes,
    natural_frequencies,
)
from .errors import (
    STATUS_MESSAGES,
    ConvergenceError,
    InvalidInputError,
    ModelValidityWarning,
    collect_warnings,
)
from .errors import warn as _warn
from .pose import Pose
from .robot import Robot
from .statics import (
    PoseErrorResult,
    StaticsModel,
    StaticsResult,
    StiffnessModel,
    inverse_statics,
    pose_error,
    stiffness_matrix,
)
from .workspace import QUANTITIES as SWEEP_QUANTITIES
from .workspace import SweepResult

__all__ = [
    "MAX_FEASIBLE_RAYS",
    "MAX_FREQUENCIES",
    "MAX_FREQUENCY_HZ",
    "MAX_MODES",
    "MAX_WORKSPACE_POSES",
    "MODE_METHODS",
    "POSE_ERROR_CASES",
    "STIFFNESS_MODELS",
    "SWEEP_QUANTITIES",
    "PoseAnalysis",
    "ProgressCallback",
    "WorkspaceMaps",
    "as_pose",
    "cable_profiles",
    "check_limit",
    "default_frf_band",
    "default_workspace_box",
    "feasible_data",
    "frf_data",
    "jsonable",
    "modes_data",
    "pose_error_masses",
    "statics_data",
    "status_counts",
    "stiffness_data",
    "workspace_data",
    "workspace_maps",
]

FloatArray = NDArray[np.float64]

ProgressCallback = Callable[[int, int], None]
"""``progress(done, total)``: called after each step of long work (``done`` of ``total``)."""

MODE_METHODS: tuple[Literal["spring", "spring-geometric", "sag-static", "dsm"], ...] = (
    "spring",
    "spring-geometric",
    "sag-static",
    "dsm",
)
"""Methods of ``cdpr-fast modes`` (and of the report), in table order."""

STIFFNESS_MODELS: tuple[StiffnessModel, ...] = ("catenary", "spring", "spring-geometric")
"""Models of the Cartesian stiffness of ``cdpr-fast stiffness`` (and of the report)."""

POSE_ERROR_CASES: tuple[tuple[StaticsModel, StaticsModel], ...] = (
    ("catenary", "catenary"),
    ("catenary", "spring"),
    ("spring", "catenary"),
    ("spring", "spring"),
)
"""``(forward model, model whose unstrained lengths are held)`` of the report's pose errors."""

MAX_FREQUENCY_HZ = 1e6
"""Highest frequency [Hz] an FRF band or a mode search may reach (``--fmin``, ``--fmax``): far
above the axial frequencies of any cable, where the DSM stops being valid anyway."""

MAX_WORKSPACE_POSES = 1_000_000
"""Default limit on the poses of one workspace grid of the CLI and the report (``--max-poses``
raises it)."""

_invalid = InvalidInputError.of


def check_limit(option: str, value: object, limit_option: str, limit: int) -> int:
    """A positive integer size from user input, at most ``limit``; checked before any work.

    Parameters
    ----------
    option : str
        Name of the option or argument in the error (e.g. ``"--n"``).
    value : int
        The size asked for.
    limit_option : str
        The option that raises the limit, named in the error (e.g. ``"--max-frequencies"``).
    limit : int
        Largest allowed size (a positive integer).

    Returns
    -------
    int

    Raises
    ------
    InvalidInputError
        ``value`` is not a positive integer, or exceeds ``limit``; or ``limit`` is not a
        positive integer.
    """
    limit = _check_positive(limit_option, limit)
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise _invalid(option, f"expected a positive integer, got {value!r}")
    v = int(value)
    if v < 1:
        raise _invalid(option, f"expected a positive integer, got {v}", float(v))
    if v > limit:
        raise _invalid(
            option,
            f"{v} is more than the limit of {limit} (raise it with {limit_option})",
            float(v),
        )
    return v


def _check_positive(name: str, value: object) -> int:
    """A positive integer (a limit given by the caller)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise _invalid(name, f"expected a positive integer, got {value!r}")
    if value < 1:
        raise _invalid(name, f"expected a positive integer, got {value!r}", float(value))
    return int(value)


def _check_frequency(option: str, value: float | None) -> float | None:
    """A band edge [Hz] from user input: finite, >= 0 and at most :data:`MAX_FREQUENCY_HZ`."""
    if value is None:
        return None
    try:
        v = float(value)
    except (TypeError, ValueError, OverflowError):
        raise _invalid(option, f"expected a frequency [Hz], got {value!r}") from None
    if not (np.isfinite(v) and 0 <= v <= MAX_FREQUENCY_HZ):
        raise _invalid(
            option, f"expected a frequency in [0, {MAX_FREQUENCY_HZ:g}] Hz, got {value!r}", v
        )
    return v


# -- small helpers ----------------------------------------------------------------------------


def jsonable(value: Any) -> Any:
    """Convert a result to plain JSON data.

    Parameters
    ----------
    value : any
        Nested dicts, lists, tuples, numpy arrays and scalars, Python numbers and strings.

    Returns
    -------
    any
        The same structure with lists for arrays and tuples, Python ``float``, ``int`` and
        ``bool`` for numpy scalars, and ``None`` for non-finite floats (JSON has no NaN).
    """
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, dict):
        return {k: jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, (np.floating, float)):
        f = float(value)
        return f if np.isfinite(f) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def as_pose(pose: Pose | ArrayLike) -> Pose:
    """A pose from a :class:`~cdpr_fast.pose.Pose` or from numbers.

    Parameters
    ----------
    pose : Pose or array_like, shape (6,) or (3,)
        ``[x, y, z, rx, ry, rz]`` [m, rad] or ``[x, y, z]`` [m] (no rotation).

    Returns
    -------
    Pose

    Raises
    ------
    InvalidInputError
        Not 3 or 6 finite real numbers (the error's field is ``"pose"``).
    """
    if isinstance(pose, Pose):
        return pose
    try:
        values = np.asarray(pose)
    except (TypeError, ValueError):  # ragged nested sequences: Pose.from_array names them
        return Pose.from_array(pose)
    if values.shape == (3,) and values.dtype.kind in "iuf":
        values = np.concatenate([values, np.zeros(3)])
    return Pose.from_array(values)


def cable_profiles(robot: Robot, statics: StaticsResult, n: int) -> FloatArray:
    """World points along each cable of a catenary solution, from its stored end forces.

    Nothing is re-solved: the profile of each cable follows from the forces ``fx``, ``fz`` and
    the unstrained lengths of ``statics``.

    Parameters
    ----------
    robot : Robot
    statics : StaticsResult
        A ``"catenary"`` solution of ``robot``.
    n : int
        Points per cable, from the exit point ``A`` to the attachment ``B``.

    Returns
    -------
    numpy.ndarray, shape (m, n, 3)
        World coordinates [m].
    """
    a = robot.exit_points
    b = statics.pose.transform(robot.attachments)
    d = b - a
    xh = np.hypot(d[:, 0], d[:, 1])
    u = np.zeros_like(d)
    u[:, 0] = 1.0  # any horizontal direction for a vertical cable (fx = 0 there)
    nz = xh > 0
    u[nz, :2] = d[nz, :2] / xh[nz, None]
    pts = profile(
        statics.fx,
        statics.fz,
        statics.unstrained_lengths,
        robot.weight_per_length,
        robot.axial_stiffness,
        n=n,
    )
    world = a[:, None, :] + pts[..., 0:1] * u[:, None, :]
    world[..., 2] += pts[..., 1]
    return np.asarray(world)


def status_counts(status: ArrayLike) -> dict[str, int]:
    """How many poses of a sweep ended with each status.

    Parameters
    ----------
    status : array_like of int, shape (N,)
        Status codes (see :data:`cdpr_fast.errors.STATUS_MESSAGES`).

    Returns
    -------
    dict of str to int
        Message of each status present (ascending codes) to its count.
    """
    codes, counts = np.unique(np.asarray(status), return_counts=True)
    return {
        STATUS_MESSAGES.get(int(c), f"status {int(c)}"): int(k)
        for c, k in zip(codes, counts, strict=True)
    }


def pose_error_masses(robot: Robot, loads: ArrayLike | None = None) -> FloatArray:
    """Added masses of the pose-error curves [kg].

    Parameters
    ----------
    robot : Robot
    loads : array_like, optional
        Added masses at the centre of mass [kg], >= 0. Default: 6 values from 0 to half the
        platform mass.

    Returns
    -------
    numpy.ndarray, shape (k,)
        Sorted, unique masses [kg]; 0 is always included.

    Raises
    ------
    InvalidInputError
        A mass is negative or not finite, or there is none.
    """
    if loads is None:
        return np.linspace(0.0, 0.5 * robot.platform.mass, 6)
    arr = np.asarray(loads, dtype=float).reshape(-1)
    if arr.size < 1 or not np.all(np.isfinite(arr)) or np.any(arr < 0):
        raise _invalid("loads", f"expected added masses >= 0 kg, got {np.asarray(loads).tolist()}")
    return np.unique(np.concatenate([[0.0], arr]))


def _frf_band(sg: Modes, cable_parameters: Mapping[str, FloatArray]) -> tuple[float, float]:
    w_ax = float(np.min(cable_parameters["axial_frequency"]))
    top = min(1.2 * float(sg.frequencies.max()), 0.99 * AXIAL_WARNING_RATIO * w_ax / (2 * np.pi))
    return 0.0, top


def default_frf_band(robot: Robot, statics: StaticsResult) -> tuple[float, float]:
    """Default FRF band [Hz]: from 0 to 1.2 × the highest spring-geometric natural frequency.

    The top is capped at 20 % of the lowest first axial frequency of the cables, where the DSM's
    neglect of axial inertia starts to matter (error ~ (ω/ω_ax)² = 4 %).

    Parameters
    ----------
    robot : Robot
    statics : StaticsResult
        Catenary statics solution.

    Returns
    -------
    (float, float)
        ``(fmin, fmax)`` [Hz].
    """
    sg = natural_frequencies(robot, statics, method="spring-geometric")
    return _frf_band(sg, dsm_core(robot, statics).cable_parameters())


def _check_frf_options(
    robot: Robot,
    n: int,
    dof: int,
    max_frequencies: int = MAX_FREQUENCIES,
    fmin: float | None = None,
    fmax: float | None = None,
) -> tuple[float | None, float | None]:
    """Check the FRF options before anything is solved or allocated; return ``fmin, fmax``."""
    if not 0 <= dof < robot.dof:
        raise InvalidInputError(f"--dof: expected 0..{robot.dof - 1} for {robot.name}, got {dof}")
    if isinstance(n, (int, np.integer)) and not isinstance(n, (bool, np.bool_)) and n < 3:
        raise InvalidInputError(f"--n: expected at least 3 frequencies, got {n}")
    check_limit("--n", n, "--max-frequencies", max_frequencies)
    return _check_frequency("--fmin", fmin), _check_frequency("--fmax", fmax)


def _check_modes_options(
    n_modes: int | None, fmax: float | None, max_modes: int, platform_modes: int | None = None
) -> tuple[int | None, float | None]:
    """Check the mode options before anything is solved; return ``n_modes, fmax``."""
    if n_modes is not None:
        n_modes = check_limit("n_modes", n_modes, "--max-modes", max_modes)
    else:
        _check_positive("--max-modes", max_modes)
    if platform_modes is not None:
        check_limit("--platform-modes", platform_modes, "--max-modes", max_modes)
    if fmax is not None:
        fmax = _check_frequency("fmax", fmax)
        if fmax == 0:
            raise _invalid("fmax", "expected a frequency > 0 Hz, got 0.0", 0.0)
    return n_modes, fmax


def _modes_record(md: Modes) -> dict[str, Any]:
    return {
        "frequencies": md.frequencies,
        "multiplicity": md.multiplicity,
        "labels": list(md.labels),
        "cable_energy_share": md.cable_energy_share,
        "platform_share": md.platform_share,
        "direction": list(md.direction),
        "mode_numbers": md.mode_numbers,
        "effective_mass": md.effective_mass,
    }


def _platform_modes_record(md: Modes) -> dict[str, Any]:
    """A ``platform_modes`` selection as JSON-able data (see :meth:`PoseAnalysis.modes_table`)."""
    return {
        **_modes_record(md),
        "participation": md.participation,
        "nearby_cable_modes": [
            {name: rec[name] for name in ("number", "frequency", "platform_share")}
            for rec in md.nearby_cable_modes
        ],
        "residual_share": md.residual_share,
        "search_top": md.search_top,
        "platform_threshold": md.platform_threshold,
        "cable_band": md.cable_band,
    }


# -- one robot at one pose --------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class PoseAnalysis:
    """The analyses of one robot at one pose, from one catenary and one spring statics solve.

    Build it with :meth:`solve`. Every result is computed on first use and kept, so the
    inverse statics of each cable model is solved once however many tables are asked for.

    Attributes
    ----------
    robot : Robot
    pose : Pose
        Platform pose ``[x, y, z]`` [m], rotation vector [rad].
    catenary : StaticsResult
        Inverse statics with elastic-catenary cables (solved by :meth:`solve`).
    """

    robot: Robot
    pose: Pose
    catenary: StaticsResult
    _modes: dict[tuple[str, int | None, float | None, int], Modes] = field(
        default_factory=dict, init=False, repr=False
    )

    @classmethod
    def solve(cls, robot: Robot, pose: Pose | ArrayLike) -> PoseAnalysis:
        """Solve the catenary inverse statics of ``robot`` at ``pose``.

        Parameters
        ----------
        robot : Robot
        pose : Pose or array_like, shape (6,) or (3,)
            ``[x, y, z, rx, ry, rz]`` [m, rad].

        Returns
        -------
        PoseAnalysis

        Raises
        ------
        InvalidInputError
            Bad pose.
        InfeasiblePoseError, ConvergenceError, SlackCableError
            The statics at ``pose`` cannot be solved.
        """
        p = as_pose(pose)
        return cls(robot=robot, pose=p, catenary=inverse_statics(robot, p, model="catenary"))

    # -- statics ------------------------------------------------------------------------------

    @cached_property
    def spring(self) -> StaticsResult:
        """Inverse statics with straight massless elastic cables (solved on first use)."""
        return inverse_statics(self.robot, self.pose, model="spring")

    def statics_table(self) -> dict[str, Any]:
        """Inverse statics of both models (the data behind ``cdpr-fast statics``).

        Returns
        -------
        dict
            ``robot``, ``pose`` (6,) [m, rad], ``cables`` (names), and per model
            (``catenary``, ``spring``): ``tensions`` (m,) at the platform [N],
            ``unstrained_lengths`` (m,) [m], ``at_min``, ``at_max`` (m,) bool, ``residual``
            [N]; the catenary also ``tensions_exit`` (m,) at the exit points [N] and ``nit``.
        """
        cat, spr = self.catenary, self.spring
        return {
            "robot": self.robot.name,
            "pose": self.pose.as_array(),
            "cables": list(self.robot.cable_names),
            "catenary": {
                "tensions": cat.tensions,
                "tensions_exit": cat.tensions_exit,
                "unstrained_lengths": cat.unstrained_lengths,
                "at_min": cat.at_min,
                "at_max": cat.at_max,
                "residual": cat.residual,
                "nit": cat.nit,
            },
            "spring": {
                "tensions": spr.tensions,
                "unstrained_lengths": spr.unstrained_lengths,
                "at_min": spr.at_min,
                "at_max": spr.at_max,
                "residual": spr.residual,
            },
        }

    @cached_property
    def cable_parameters(self) -> dict[str, FloatArray]:
        """Per-cable parameters of the catenary solution (shape (m,) each).

        ``chord`` [m], ``tension`` (chord tension) [N], ``lambda2`` (Irvine's λ²) [-],
        ``axial_frequency`` [rad/s], ... (see :func:`cdpr_fast.dynamics.dsm_core`).
        """
        return dict(dsm_core(self.robot, self.catenary).cable_parameters())

    @cached_property
    def sag(self) -> FloatArray:
        """Largest distance of each catenary profile from its chord, shape (m,) [m]."""
        prof = cable_profiles(self.robot, self.catenary, 101)
        a = prof[:, :1, :]
        e = prof[:, -1:, :] - a
        e = e / np.linalg.norm(e, axis=-1, keepdims=True)
        return np.asarray(np.linalg.norm(np.cross(prof - a, e), axis=-1).max(axis=1))

    @cached_property
    def axial_frequencies(self) -> FloatArray:
        """First axial frequency of each cable, shape (m,) [Hz].

        ``(1/2l)√(EA/ρ)`` at the chord ``l``: the DSM neglects axial inertia, an error of order
        ``(f/f_ax)²`` at frequency ``f`` (docs/dynamics.md#limits-and-validity).
        """
        return np.asarray(self.cable_parameters["axial_frequency"], dtype=float) / (2 * np.pi)

    def axial_reach(self, frequency: float) -> dict[str, Any]:
        """How far ``frequency`` [Hz] reaches towards the lowest axial cable frequency.

        Returns
        -------
        dict
            ``frequency`` [Hz], ``axial_frequency`` (the lowest of the cables) [Hz], ``cable``
            (its name), ``fraction`` (``frequency / axial_frequency``), ``error`` (its square,
            the order of the relative error of neglecting axial inertia) and ``limit``
            (:data:`~cdpr_fast.dynamics.AXIAL_WARNING_RATIO`, where the package warns).
        """
        f_ax = self.axial_frequencies
        k = int(np.argmin(f_ax))
        fraction = float(frequency) / float(f_ax[k])
        return {
            "frequency": float(frequency),
            "axial_frequency": float(f_ax[k]),
            "cable": self.robot.cable_names[k],
            "fraction": fraction,
            "error": fraction**2,
            "limit": AXIAL_WARNING_RATIO,
        }

    # -- stiffness ----------------------------------------------------------------------------

    @cached_property
    def stiffness_matrices(self) -> dict[str, FloatArray]:
        """Cartesian stiffness (dof, dof) of each model, at the catenary solution.

        Keyed by :data:`STIFFNESS_MODELS`; [N/m, N/rad, N m/m, N m/rad].
        """
        return {m: stiffness_matrix(self.robot, self.catenary, model=m) for m in STIFFNESS_MODELS}

    def stiffness_table(self) -> dict[str, Any]:
        """Cartesian stiffness of the three models (the data behind ``cdpr-fast stiffness``).

        Returns
        -------
        dict
            ``robot``, ``pose``, and per model ``matrix`` (dof, dof) and ``eigenvalues``
            (dof,) of its symmetric part, ascending [mixed units: N/m, N/rad, N m/rad].
        """
        out: dict[str, Any] = {"robot": self.robot.name, "pose": self.pose.as_array()}
        for model, k in self.stiffness_matrices.items():
            out[model] = {"matrix": k, "eigenvalues": np.linalg.eigvalsh(0.5 * (k + k.T))}
        return out

    @cached_property
    def translational_eigenvalues(self) -> dict[str, FloatArray]:
        """Eigenvalues (3,) of the translational block of each stiffness, ascending [N/m]."""
        return {
            m: np.asarray(np.linalg.eigvalsh(0.5 * (k + k.T)[:3, :3]), dtype=np.float64)
            for m, k in self.stiffness_matrices.items()
        }

    # -- pose error ---------------------------------------------------------------------------

    def pose_errors(self, masses: ArrayLike) -> dict[str, PoseErrorResult]:
        """Pose error under added masses, lengths held, for each of :data:`POSE_ERROR_CASES`.

        Parameters
        ----------
        masses : array_like, shape (k,)
            Added masses at the centre of mass [kg] (see :func:`pose_error_masses`).

        Returns
        -------
        dict of str to PoseErrorResult
            Keyed ``"<model> model, L0 of <commanded>"``; failed load cases are NaN.
        """
        loads = [float(v) for v in np.asarray(masses, dtype=float).reshape(-1)]
        return {
            f"{model} model, L0 of {commanded}": pose_error(
                self.robot, self.pose, loads, model=model, commanded=commanded
            )
            for model, commanded in POSE_ERROR_CASES
        }

    # -- natural frequencies ------------------------------------------------------------------

    def modes(
        self,
        method: Method = "dsm",
        *,
        n_modes: int | None = None,
        fmax: float | None = None,
        max_modes: int = MAX_MODES,
    ) -> Modes:
        """Natural frequencies of one method at the catenary solution (computed once each).

        Parameters
        ----------
        method : {"dsm", "fe", "spring", "spring-geometric", "sag-static"}, optional
        n_modes : int, optional
            Lowest modes (default as in :func:`cdpr_fast.dynamics.natural_frequencies`).
        fmax : float, optional
            Only modes below this frequency [Hz].
        max_modes : int, optional
            Most modes of the search (see :func:`cdpr_fast.dynamics.natural_frequencies`).

        Returns
        -------
        Modes
            Frequencies [Hz] with their labels (one per frequency) and multiplicities.
        """
        key = (str(method), n_modes, fmax, max_modes)
        if key not in self._modes:
            self._modes[key] = natural_frequencies(
                self.robot,
                self.catenary,
                method=method,
                n_modes=n_modes,
                fmax=fmax,
                max_modes=max_modes,
            )
        return self._modes[key]

    def modes_table(
        self,
        *,
        n_modes: int | None = 12,
        fmax: float | None = None,
        max_modes: int = MAX_MODES,
        platform_modes: int | None = None,
    ) -> dict[str, Any]:
        """Natural frequencies by :data:`MODE_METHODS` (the data behind ``cdpr-fast modes``).

        Parameters
        ----------
        n_modes : int, optional
            Lowest modes of each method (the static-stiffness methods have at most ``dof``).
        fmax : float, optional
            Only modes below this frequency [Hz] (at most :data:`MAX_FREQUENCY_HZ`).
        max_modes : int, optional
            Most DSM modes: a larger ``n_modes``, or more modes below ``fmax``, is an error
            before the search.
        platform_modes : int, optional
            Also the first this many platform modes of the DSM, the cable modes around them and
            the static models' modes paired with them (:meth:`mode_pairs`).

        Returns
        -------
        dict
            ``methods[method]`` with ``frequencies`` [Hz], ``multiplicity``, ``labels`` (one
            per frequency), ``cable_energy_share``, ``platform_share``, ``direction``,
            ``mode_numbers`` and ``effective_mass`` (k, dof) [kg, kg m²]; empty lists when no
            mode lies below ``fmax``. With ``platform_modes``, ``platform_modes``: ``dsm``
            (the selection: as a method, plus ``participation``, ``nearby_cable_modes`` (per
            mode ``number``, ``frequency`` [Hz], ``platform_share`` lists),
            ``residual_share``, ``search_top`` [Hz], ``platform_threshold``, ``cable_band``),
            ``statics`` (per static method, as a method) and ``pairs`` (per static method, the
            :meth:`~cdpr_fast.dynamics.ModePair.as_dict` of each pair; ``index_a`` into that
            method's modes, ``index_b`` into ``dsm``), and ``mass_matrix`` (dof, dof).
        """
        n_modes, fmax = _check_modes_options(n_modes, fmax, max_modes, platform_modes)
        out: dict[str, Any] = {
            "robot": self.robot.name,
            "pose": self.pose.as_array(),
            "n_modes": n_modes,
            "fmax": fmax,
            "methods": {
                method: _modes_record(
                    self.modes(method, n_modes=n_modes, fmax=fmax, max_modes=max_modes)
                )
                for method in MODE_METHODS
            },
        }
        if platform_modes is not None:
            pm = self.mode_pairs(platform_modes=platform_modes, max_modes=max_modes)
            out["platform_modes"] = {
                "platform_modes": platform_modes,
                "dsm": _platform_modes_record(pm["dsm"]),
                "statics": {m: _modes_record(md) for m, md in pm["statics"].items()},
                "pairs": {m: [p.as_dict() for p in ps] for m, ps in pm["pairs"].items()},
                "mass_matrix": pm["dsm"].mass_matrix,
            }
        return out

    def mode_pairs(self, *, platform_modes: int = 6, max_modes: int = MAX_MODES) -> dict[str, Any]:
        """The first platform modes of the DSM, and the static models' modes paired with them.

        The DSM modes are its first ``platform_modes`` platform-dominated modes
        (:func:`~cdpr_fast.dynamics.natural_frequencies` with ``platform_modes=``, each with
        the cable modes within ±10 % of it in ``nearby_cable_modes``; computed once and kept).
        Each static-stiffness method's modes (:data:`MODE_METHODS` but the DSM) are paired
        with them by :func:`~cdpr_fast.dynamics.match_modes` (MAC of the platform motions with
        the platform mass), not by their order: a static mode whose motion the DSM spreads
        over cable modes has no partner.

        Parameters
        ----------
        platform_modes : int, optional
            How many platform modes of the DSM to find.
        max_modes : int, optional
            Most DSM modes of the search.

        Returns
        -------
        dict
            ``dsm`` (the selected :class:`~cdpr_fast.dynamics.Modes`), ``statics`` (per static
            method its :class:`~cdpr_fast.dynamics.Modes`) and ``pairs`` (per static method the
            list of :class:`~cdpr_fast.dynamics.ModePair`: ``index_a`` into that method's
            modes, ``index_b`` into ``dsm``, both frequencies [Hz], ``mac``, ``direction``).
        """
        key = ("dsm-platform", int(platform_modes), None, max_modes)
        if key not in self._modes:
            self._modes[key] = natural_frequencies(
                self.robot, self.catenary, platform_modes=platform_modes, max_modes=max_modes
            )
        dsm = self._modes[key]
        others = {m: self.modes(m) for m in MODE_METHODS if m != "dsm"}
        return {
            "dsm": dsm,
            "statics": others,
            "pairs": {m: match_modes(md, dsm) for m, md in others.items()},
        }

    # -- frequency response -------------------------------------------------------------------

    @cached_property
    def frf_band(self) -> tuple[float, float]:
        """Default FRF band ``(fmin, fmax)`` [Hz] (see :func:`default_frf_band`)."""
        return _frf_band(self.modes("spring-geometric"), self.cable_parameters)

    def frf(
        self,
        frequencies: ArrayLike,
        *,
        damping: float = 0.01,
        max_frequencies: int = MAX_FREQUENCIES,
    ) -> FrequencyResponse:
        """Receptance of the DSM model at the catenary solution.

        Parameters
        ----------
        frequencies : array_like, shape (n,)
            [Hz], >= 0.
        damping : float, optional
            Loss factor of the cables.
        max_frequencies : int, optional
            Most frequencies (see :func:`cdpr_fast.dynamics.frequency_response`).

        Returns
        -------
        FrequencyResponse
            ``receptance`` (n, dof, dof) [m/N, rad/(N m)].
        """
        return frequency_response(
            self.robot,
            self.catenary,
            frequencies,
            damping=damping,
            max_frequencies=max_frequencies,
        )

    def frf_peaks(self, frf: FrequencyResponse, *, dof: int = 2) -> list[FrfPeak]:
        """Peaks of ``|H_jj|``, each tied to a DSM natural frequency and its label.

        The DSM modes are those below the top of the FRF's band (every mode there, searched
        once and kept; :func:`cdpr_fast.dynamics.frf_peaks` ties each peak to one of them).
        The search's own warnings are not repeated (the FRF warns about its band itself).
        When the band holds more than :data:`MAX_MODES` modes, or they cannot be found, the
        peaks are left untied and a warning says why.

        Parameters
        ----------
        frf : FrequencyResponse
            From :meth:`frf`.
        dof : int, optional
            Degree of freedom j (0, 1, 2 = x, y, z; 3, 4, 5 = rotations).

        Returns
        -------
        list of FrfPeak
            Ascending in frequency; ``mode_index`` indexes :meth:`modes` ``("dsm", fmax=top)``.
        """
        top = float(np.max(frf.frequencies))
        modes: Modes | None = None
        if top > 0:
            try:
                with collect_warnings() as caught:  # the FRF warns about its own band
                    modes = self.modes("dsm", fmax=top)
                for w in caught:
                    if not isinstance(w, ModelValidityWarning):
                        _warn(str(w), type(w))
            except (InvalidInputError, ConvergenceError) as exc:
                _warn(
                    f"FRF peaks not tied to natural frequencies: {exc}",
                    ModelValidityWarning,
                    stacklevel=2,
                )
        return frf_peaks(frf, modes, dof=dof)

    def frf_table(
        self,
        *,
        fmin: float | None = None,
        fmax: float | None = None,
        n: int = 4000,
        dof: int = 2,
        damping: float = 0.01,
        max_frequencies: int = MAX_FREQUENCIES,
    ) -> dict[str, Any]:
        """Direct receptance ``H_jj`` and its peaks (the data behind ``cdpr-fast frf``).

        Parameters are those of :func:`frf_data`.

        Returns
        -------
        dict
            As :func:`frf_data`.
        """
        fmin, fmax = _check_frf_options(self.robot, n, dof, max_frequencies, fmin, fmax)
        lo, hi = self.frf_band
        lo = lo if fmin is None else fmin
        hi = hi if fmax is None else fmax
        if not (np.isfinite(lo) and np.isfinite(hi) and 0 <= lo < hi):
            raise InvalidInputError(f"--fmin/--fmax: expected 0 <= fmin < fmax, got {lo}, {hi}")
        frf = self.frf(np.linspace(lo, hi, n), damping=damping, max_frequencies=max_frequencies)
        h = frf.receptance[:, dof, dof]
        peaks = self.frf_peaks(frf, dof=dof)
        return {
            "robot": self.robot.name,
            "pose": self.pose.as_array(),
            "dof": dof,
            "damping": damping,
            "prominence": FRF_PEAK_PROMINENCE,
            "frequencies": frf.frequencies,
            "receptance": {"real": h.real, "imag": h.imag},
            "magnitude": np.abs(h),
            "phase": frf.phase(dof),
            "peak_frequencies": np.array([pk.frequency for pk in peaks]),
            "peak_magnitudes": np.array([pk.magnitude for pk in peaks]),
            "peaks": [pk.as_dict() for pk in peaks],
        }


# -- the data of each subcommand --------------------------------------------------------------


def statics_data(robot: Robot, pose: Pose) -> dict[str, Any]:
    """Inverse statics of both models at ``pose`` (see :meth:`PoseAnalysis.statics_table`)."""
    return PoseAnalysis.solve(robot, pose).statics_table()


def stiffness_data(robot: Robot, pose: Pose) -> dict[str, Any]:
    """Cartesian stiffness of the three models (see :meth:`PoseAnalysis.stiffness_table`)."""
    return PoseAnalysis.solve(robot, pose).stiffness_table()


MAX_FEASIBLE_RAYS = 10_000
"""Most rays of the feasible-workspace boundary one call draws (``cdpr-fast feasible --rays``)."""


def feasible_data(
    robot: Robot,
    pose: Pose,
    *,
    box: tuple[float, float] | None = None,
    rays: int = 0,
) -> dict[str, Any]:
    """Where the robot can go, at ``pose`` and around it (the data behind ``cdpr-fast feasible``).

    Both models side by side: whether ``pose`` holds the platform weight (and, with ``box``,
    every vertex of a box of extra wrenches), its capacity margin along each axis, and with
    ``rays`` the feasible-workspace boundary along that many rays from ``pose`` with its
    volume estimate (docs/feasible-workspace.md).

    Parameters
    ----------
    robot : Robot
    pose : Pose
    box : (force, moment), optional
        Half-widths of a box of extra wrenches: forces within ``±force`` [N] and moments within
        ``±moment`` [N m] along every axis (its ``2^6`` vertices; ``2^3`` for a point platform).
    rays : int, optional
        Rays of the boundary (0: none), at most :data:`MAX_FEASIBLE_RAYS`.

    Returns
    -------
    dict
        ``{"pose", "wrenches", "models": {model: {"feasible", "message", "margin",
        "margin_axes", ["boundary": {"radius", "open", "volume", "tolerance",
        "max_distance"}]}}}``; forces [N], moments [N m], distances [m], volume [m³].

    Raises
    ------
    InvalidInputError
        A negative or non-finite box half-width, or a bad number of rays.
    """
    from . import feasible

    if rays != 0:
        rays = check_limit("rays", rays, "the source (MAX_FEASIBLE_RAYS)", MAX_FEASIBLE_RAYS)
    dof = robot.dof
    if box is None:
        wrenches = feasible.wrench_set(robot)
    else:
        f, mo = (float(v) for v in box)
        if not (math.isfinite(f) and math.isfinite(mo) and f >= 0 and mo >= 0):
            raise _invalid("box", f"expected finite half-widths >= 0, got {box!r}")
        half = np.array([f, f, f, mo, mo, mo][:dof])
        wrenches = feasible.wrench_set(robot, box=(-half, half))
    axes = ["fx", "fy", "fz", "mx", "my", "mz"][:dof]
    models: dict[str, Any] = {}
    p = pose.as_array()[None, :]
    for model in ("catenary", "spring"):
        res = feasible.feasibility(robot, p, wrenches, model=model)
        entry: dict[str, Any] = {
            "feasible": bool(res.feasible[0]),
            "message": res.messages[0],
            "margin": np.asarray(feasible.capacity_margin(robot, p, model=model))[0],
            "margin_axes": [f"{s}{a}" for a in axes for s in "+-"],
        }
        if rays and entry["feasible"]:
            b = feasible.boundary(robot, pose, n_rays=rays, model=model)
            entry["boundary"] = {
                "radius": b.radius,
                "open": int(np.count_nonzero(b.open)),
                "volume": b.volume,
                "tolerance": b.tolerance,
                "max_distance": b.max_distance,
            }
        models[model] = entry
    return {"pose": pose.as_array(), "wrenches": wrenches, "models": models}


def modes_data(
    robot: Robot,
    pose: Pose,
    *,
    n_modes: int | None = 12,
    fmax: float | None = None,
    max_modes: int = MAX_MODES,
    platform_modes: int | None = None,
) -> dict[str, Any]:
    """Natural frequencies by the four methods (the data behind ``cdpr-fast modes``).

    Parameters
    ----------
    robot : Robot
    pose : Pose
    n_modes : int, optional
        Lowest modes of each method (the static-stiffness methods have at most ``dof``).
    fmax : float, optional
        Only modes below this frequency [Hz] (at most :data:`MAX_FREQUENCY_HZ`).
    max_modes : int, optional
        Most DSM modes (default :data:`cdpr_fast.dynamics.MAX_MODES`, ``--max-modes``).
    platform_modes : int, optional
        Also the first this many platform modes of the DSM and the static modes paired with
        them (``--platform-modes``).

    Returns
    -------
    dict
        As :meth:`PoseAnalysis.modes_table`.

    Raises
    ------
    InvalidInputError
        ``n_modes`` or ``platform_modes`` not a positive integer or above ``max_modes``,
        ``fmax`` not in ``(0, MAX_FREQUENCY_HZ]`` (checked before the statics are solved), or
        more than ``max_modes`` DSM modes below ``fmax``.
    ConvergenceError
        ``max_modes`` DSM modes hold fewer than ``platform_modes`` platform modes while the
        modes above could hold more.
    """
    _check_modes_options(n_modes, fmax, max_modes, platform_modes)  # before the solve
    return PoseAnalysis.solve(robot, pose).modes_table(
        n_modes=n_modes, fmax=fmax, max_modes=max_modes, platform_modes=platform_modes
    )


def frf_data(
    robot: Robot,
    pose: Pose,
    *,
    fmin: float | None = None,
    fmax: float | None = None,
    n: int = 4000,
    dof: int = 2,
    damping: float = 0.01,
    max_frequencies: int = MAX_FREQUENCIES,
) -> dict[str, Any]:
    """Direct receptance ``H_jj`` of the DSM model and its peaks (behind ``cdpr-fast frf``).

    Parameters
    ----------
    robot : Robot
    pose : Pose
    fmin, fmax : float, optional
        Band [Hz] (default :func:`default_frf_band`), within ``[0, MAX_FREQUENCY_HZ]``.
    n : int, optional
        Number of frequencies, evenly spaced: at least 3, at most ``max_frequencies``.
    dof : int, optional
        Degree of freedom j (0, 1, 2 = x, y, z; 3, 4, 5 = rotations).
    damping : float, optional
        Loss factor of the cables.
    max_frequencies : int, optional
        Most frequencies (default :data:`cdpr_fast.dynamics.MAX_FREQUENCIES`, 10⁶;
        ``--max-frequencies``), checked before anything is solved or allocated.

    Returns
    -------
    dict
        ``frequencies`` (n,) [Hz], ``receptance`` (``real``, ``imag``) and ``magnitude`` (n,)
        of ``H_jj`` [m/N or rad/(N m)], its ``phase`` (n,) in [−π, 0] [rad],
        ``peak_frequencies`` [Hz] and ``peak_magnitudes`` (empty when no peak lies in the
        band), and ``peaks``: per peak ``frequency``, ``magnitude``, ``phase``, the DSM mode
        it is tied to (``mode_index``, 0-based among the DSM modes below ``fmax``;
        ``mode_frequency`` [Hz]), its ``label`` (``"platform"``/``"cable"``) and
        ``direction`` (None when not known; see :func:`cdpr_fast.dynamics.frf_peaks`).
        ``prominence`` is that of the peaks [decades of ``|H_jj|``].

    Raises
    ------
    InvalidInputError
        A bad ``dof``, ``n`` (or above ``max_frequencies``), or band; the message names the
        option of ``cdpr-fast frf``.
    """
    _check_frf_options(robot, n, dof, max_frequencies, fmin, fmax)  # before the solve
    return PoseAnalysis.solve(robot, pose).frf_table(
        fmin=fmin, fmax=fmax, n=n, dof=dof, damping=damping, max_frequencies=max_frequencies
    )


# -- workspace --------------------------------------------------------------------------------


def default_workspace_box(
    robot: Robot, fraction: float = 0.6
) -> tuple[tuple[float, float], tuple[float, float]]:
    """Default x and y ranges of a workspace map [m].

    The box centred on the exit points' footprint, ``fraction`` of its half-width each way.

    Parameters
    ----------
    robot : Robot
    fraction : float, optional

    Returns
    -------
    ((float, float), (float, float))
        ``(x_lo, x_hi), (y_lo, y_hi)`` [m].
    """
    a = robot.exit_points
    lo, hi = a[:, :2].min(axis=0), a[:, :2].max(axis=0)
    c, half = 0.5 * (lo + hi), 0.5 * (hi - lo) * fraction
    return (float(c[0] - half[0]), float(c[0] + half[0])), (
        float(c[1] - half[1]),
        float(c[1] + half[1]),
    )


def workspace_data(
    robot: Robot,
    pose: Pose,
    *,
    x: Any = None,
    y: Any = None,
    z: Any = None,
    n: int = 9,
    quantities: Sequence[str] | None = None,
    load: Any = None,
    progress: ProgressCallback | None = None,
    max_poses: int = MAX_WORKSPACE_POSES,
) -> tuple[dict[str, Any], SweepResult]:
    """Sweep a grid of poses (behind ``cdpr-fast workspace``).

    Parameters
    ----------
    robot : Robot
    pose : Pose
        Its rotation is the grid's orientation and its height the default z.
    x, y, z : (lo, hi, n) or float, optional
        Grid axes [m] (default: :func:`default_workspace_box` with ``n`` points, z at the pose).
    n : int, optional
        Points per default axis.
    quantities : sequence of str, optional
        Passed to :func:`cdpr_fast.workspace.sweep` (default: all).
    load : float or array_like, optional
        Passed to :func:`cdpr_fast.workspace.sweep`.
    progress : callable (done, total), optional
        Called by the sweep after each chunk of poses; None is silent.
    max_poses : int, optional
        Most poses of the grid (default :data:`MAX_WORKSPACE_POSES`, 10⁶; ``--max-poses``),
        checked before anything is allocated.

    Returns
    -------
    dict, SweepResult
        Summary (per scalar quantity: count of finite values, min, median, max; status
        counts) with the arrays (``poses`` (N, 6), ``status`` (N,), ``data``), and the sweep
        result itself.

    Raises
    ------
    InvalidInputError
        A bad axis or ``n``, or a grid of more than ``max_poses`` poses (the message names
        the options of ``cdpr-fast workspace``).
    """
    n = check_limit("--n", n, "--max-poses", max_poses)
    bx, by = default_workspace_box(robot)
    gx = (bx[0], bx[1], n) if x is None else x
    gy = (by[0], by[1], n) if y is None else y
    gz = float(pose.position[2]) if z is None else z
    counts = [_axis_points(spec) for spec in (gx, gy, gz)]
    total = counts[0] * counts[1] * counts[2]
    if total > max_poses:
        raise _invalid(
            "--x/--y/--z/--n",
            f"a grid of {counts[0]} × {counts[1]} × {counts[2]} = {total} poses is more than "
            f"the limit of {max_poses} (raise it with --max-poses)",
            float(total),
        )
    poses = workspace.grid(
        robot,
        x=gx,
        y=gy,
        z=gz,
        rotation=tuple(float(v) for v in pose.rotation),
        max_poses=max_poses,
    )
    kwargs: dict[str, Any] = {"parallel": True, "progress": progress or None}
    if quantities is not None:
        kwargs["quantities"] = tuple(quantities)
    if load is not None:
        kwargs["load"] = load
    res = workspace.sweep(robot, poses, **kwargs)
    status = np.asarray(res.status)
    summary: dict[str, Any] = {}
    for name in res.data:
        v = np.asarray(res.data[name])
        if v.ndim != 1 or v.dtype.kind not in "biuf":
            continue
        v = v.astype(float)
        ok = np.isfinite(v)
        summary[name] = {
            "finite": int(ok.sum()),
            "min": float(v[ok].min()) if ok.any() else float("nan"),
            "median": float(np.median(v[ok])) if ok.any() else float("nan"),
            "max": float(v[ok].max()) if ok.any() else float("nan"),
        }
    d = {
        "robot": robot.name,
        "grid": {"x": gx, "y": gy, "z": gz, "rotation": pose.rotation},
        "grid_shape": getattr(res, "grid_shape", None),
        "n_poses": int(status.size),
        "status_counts": status_counts(status),
        "summary": summary,
        "poses": np.asarray(res.poses),
        "status": status,
        "data": {k: np.asarray(v) for k, v in res.data.items()},
    }
    return d, res


def _axis_points(spec: Any) -> int:
    """Points along one grid axis: 1 for a value, ``n`` of ``(lo, hi, n)``.

    A malformed axis counts 1: :func:`cdpr_fast.workspace.grid` names its error.
    """
    if np.ndim(spec) == 0:
        return 1
    try:
        _, _, n = spec
    except (TypeError, ValueError):
        return 1
    if isinstance(n, (bool, np.bool_)) or not isinstance(n, (int, np.integer)) or n < 1:
        return 1
    return int(n)


@dataclass(frozen=True)
class WorkspaceMaps:
    """The report's two sweeps over a z-slice of the default workspace box.

    Attributes
    ----------
    z : float
        Height of the slice [m] (the pose's).
    shape : (int, int)
        Poses along x and y.
    load : float
        Added mass of the pose-error sweep [kg].
    frequency : SweepResult
        Statics, stiffness and first natural frequencies at each pose.
    pose_error : SweepResult
        Statics and pose error under ``load`` at each pose.
    feasible : dict of str to numpy.ndarray of bool, shape (N,)
        Whether each pose of the slice holds the platform weight, per model (``"catenary"``,
        ``"spring"``; docs/feasible-workspace.md); empty when not computed.
    """

    z: float
    shape: tuple[int, int]
    load: float
    frequency: SweepResult
    pose_error: SweepResult
    feasible: dict[str, NDArray[np.bool_]] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        """The maps' numbers, as the report's JSON holds them.

        Returns
        -------
        dict
            ``grid_shape``, ``poses`` (N, 6), ``load_added_mass`` [kg], ``status_frequency``,
            ``status_pose_error`` (N,) and ``data`` (the frequency sweep's quantities and the
            ``pose_error*`` ones of the other).
        """
        res_f, res_e = self.frequency, self.pose_error
        return {
            "grid_shape": getattr(res_f, "grid_shape", None),
            "poses": np.asarray(res_f.poses),
            "load_added_mass": self.load,
            "status_frequency": np.asarray(res_f.status),
            "status_pose_error": np.asarray(res_e.status),
            **{f"feasible_{m}": np.asarray(v) for m, v in self.feasible.items()},
            "data": {
                **{k: np.asarray(v) for k, v in res_f.data.items()},
                **{k: np.asarray(v) for k, v in res_e.data.items() if k.startswith("pose_error")},
            },
        }


def workspace_maps(
    robot: Robot,
    pose: Pose,
    shape: tuple[int, int],
    load: float,
    *,
    progress: ProgressCallback | None = None,
) -> WorkspaceMaps:
    """Sweep the z-slice of the default workspace box at the pose's height, twice.

    Parameters
    ----------
    robot : Robot
    pose : Pose
        Orientation of every pose of the grid, and its height [m].
    shape : (int, int)
        Poses along x and y (the box of :func:`default_workspace_box`).
    load : float
        Added mass of the pose-error sweep [kg].
    progress : callable (done, total), optional
        Called after each chunk of either sweep, ``total`` covering both; None is silent.

    Returns
    -------
    WorkspaceMaps

    Raises
    ------
    CdprError
        A sweep failed as a whole (single failed poses are NaN with a status, not errors).
    """
    bx, by = default_workspace_box(robot)
    z = float(pose.position[2])
    poses = workspace.grid(
        robot,
        x=(bx[0], bx[1], int(shape[0])),
        y=(by[0], by[1], int(shape[1])),
        z=z,
        rotation=tuple(float(v) for v in pose.rotation),
    )

    def stage(k: int) -> ProgressCallback | None:
        if progress is None:
            return None
        report = progress

        def update(done: int, total: int) -> None:  # sweep k of 2, each ``total`` chunks
            report(k * total + done, 2 * total)

        return update

    res_f = workspace.sweep(
        robot,
        poses,
        quantities=("statics", "stiffness", "frequency", "platform_frequency"),
        progress=stage(0),
    )
    res_e = workspace.sweep(
        robot, poses, quantities=("statics", "pose_error"), load=load, progress=stage(1)
    )
    from . import feasible as feasible_workspace

    with collect_warnings():  # the maps show the infeasible poses; no warning for them
        ok = {
            m: feasible_workspace.feasibility(robot, np.asarray(poses), model=m).feasible
            for m in ("catenary", "spring")
        }
    return WorkspaceMaps(
        z=z,
        shape=(int(shape[0]), int(shape[1])),
        load=load,
        frequency=res_f,
        pose_error=res_e,
        feasible=ok,
    )
