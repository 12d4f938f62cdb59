"""Design studies over the workspace (docs/design.md).

A design is a base robot and a few parameter values (:func:`design_robot`): the cable diameter
and material (``youngs_modulus`` and density give EA and ρ), a scale of the exit points about
their centroid, the upper tension bound. :func:`evaluate` sweeps a design over a grid of poses
(:func:`cdpr_fast.workspace.sweep`) and reduces the sweep to its objectives; :func:`sweep_designs`
does so for many designs, locally or on a Dask cluster (``client=``), with a status per design,
and returns an xarray dataset (design × pose). :func:`pareto_mask` marks the non-dominated
designs, :class:`Constraint` bounds an objective (a design breaking one is out of the Pareto set),
:func:`rank_designs` adds the Pareto set, the ranking and the chosen design to a dataset, and
:func:`optimize` searches the continuous parameters with NSGA-II (pymoo, optional).

A whole study is a TOML file (docs/design.md#study-files): :func:`load_spec` reads it into a
:class:`DesignSpec` and :func:`run_spec` runs it (also ``cdpr-fast design SPEC.toml``).
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._core import __version__
from .datasets import FILE_FORMAT
from .errors import CdprError, InvalidInputError, collect_warnings
from .files import path_argument
from .robot import Robot
from .statics import load_of
from .workspace import grid, sweep

__all__ = [
    "CHOSEN_RULE",
    "MATERIALS",
    "OBJECTIVES",
    "OBJECTIVE_UNITS",
    "PARAMETERS",
    "PARAMETER_UNITS",
    "Constraint",
    "DesignResult",
    "DesignSpec",
    "PoseSet",
    "SearchOptions",
    "as_constraints",
    "choose_design",
    "constraint_mask",
    "design_robot",
    "designs_dataset",
    "evaluate",
    "full_factorial",
    "grid_cell_volume",
    "load_spec",
    "optimize",
    "pareto_mask",
    "parse_spec",
    "rank_designs",
    "run_spec",
    "sampled_designs",
    "sweep_designs",
]

FloatArray = NDArray[np.float64]

MATERIALS: dict[str, tuple[float, float]] = {
    "steel": (1.0e11, 7850.0),
    "dyneema": (1.0e11, 975.0),
    "aramid": (7.0e10, 1440.0),
}
"""Cable materials: effective Young's modulus [Pa] and density [kg/m³] of the rope's
metallic (or fibre) cross-section ``π d²/4``. Steel wire rope: about half the modulus of steel
(the lay); fibre ropes: manufacturers' typical values."""

PARAMETERS = (
    "diameter",
    "material",
    "exit_scale",
    "exit_height",
    "attachment_scale",
    "tension_max",
)
"""Design parameters: cable diameter [m] (with ``material``: EA and ρ of every cable), material
(a key of :data:`MATERIALS`), scale of the exit points about their centroid [-], vertical
offset of the exit points [m], scale of the platform attachment points about their centroid
[-], upper tension bound of every cable [N]."""

OBJECTIVES: dict[str, str] = {
    "worst_platform_frequency": "max",
    "median_platform_frequency": "max",
    "worst_pose_error": "min",
    "feasible_fraction": "max",
    "feasible_volume": "max",
    "peak_tension_ratio": "min",
    "cable_mass": "min",
}
"""Each objective and whether a better design has it larger (``"max"``) or smaller."""

OBJECTIVE_UNITS: dict[str, str] = {
    "worst_platform_frequency": "Hz",
    "median_platform_frequency": "Hz",
    "worst_pose_error": "m",
    "feasible_fraction": "1",
    "feasible_volume": "m3",
    "peak_tension_ratio": "1",
    "cable_mass": "kg",
}
"""The unit of each objective (``"1"``: a ratio)."""

PARAMETER_UNITS: dict[str, str] = {
    "diameter": "m",
    "material": "",
    "exit_scale": "1",
    "exit_height": "m",
    "attachment_scale": "1",
    "tension_max": "N",
}
"""The unit of each design parameter (``""``: a name)."""

CONTINUOUS = ("diameter", "exit_scale", "exit_height", "attachment_scale", "tension_max")
"""The parameters that take any value in a range (searched by :func:`optimize`)."""

CHOSEN_RULE = (
    "the design given by the study file's chosen key; otherwise, among the Pareto designs "
    "(those meeting every constraint and dominated by no other), the best in the first "
    "objective, ties broken by the next objectives and then by the lower design number"
)
"""How :func:`choose_design` (and :func:`rank_designs`) picks the chosen design."""

POSE_FIELDS = ("first_platform_frequency_dsm", "pose_error_catenary", "status")
"""Per-pose results kept in :func:`sweep_designs`' dataset."""


def _invalid(name: str, message: str) -> InvalidInputError:
    return InvalidInputError.of(name, message)


def design_robot(base: Robot, **parameters: Any) -> Robot:
    """The base robot with design parameters applied.

    Parameters
    ----------
    base : Robot
    **parameters
        Any of :data:`PARAMETERS`: ``diameter`` [m] > 0 (EA = E π d²/4, ρ = density π d²/4,
        with ``material``, default ``"steel"``); ``material`` alone keeps the base's cable
        areas implied by its EA and the steel modulus; ``exit_scale`` > 0 scales the exit
        points about their centroid; ``exit_height`` [m] moves every exit point vertically
        (after the scale); ``attachment_scale`` > 0 scales the platform attachment points
        about their centroid in the platform frame (the attachment layout); ``tension_max``
        [N].

    Returns
    -------
    Robot

    Raises
    ------
    InvalidInputError
        An unknown parameter or material, a non-positive value.
    """
    for key in parameters:
        if key not in PARAMETERS:
            raise _invalid(
                key, f"unknown design parameter (expected one of {', '.join(PARAMETERS)})"
            )
    material = parameters.get("material", "steel")
    if material not in MATERIALS:
        raise _invalid("material", f"expected one of {', '.join(MATERIALS)}, got {material!r}")
    modulus, density = MATERIALS[material]
    cables = list(base.cables)
    if "diameter" in parameters or "material" in parameters:
        if "diameter" in parameters:
            d = float(parameters["diameter"])
            if not (math.isfinite(d) and d > 0):
                raise _invalid("diameter", f"expected a finite number > 0 [m], got {d!r}")
            areas = [math.pi * d * d / 4] * len(cables)
        else:
            areas = [c.axial_stiffness / MATERIALS["steel"][0] for c in cables]
        cables = [
            c.replace(axial_stiffness=modulus * a, linear_density=density * a)
            for c, a in zip(cables, areas, strict=True)
        ]
    if "exit_scale" in parameters:
        s = float(parameters["exit_scale"])
        if not (math.isfinite(s) and s > 0):
            raise _invalid("exit_scale", f"expected a finite number > 0, got {s!r}")
        centre = base.exit_points.mean(axis=0)
        cables = [c.replace(exit_point=centre + s * (c.exit_point - centre)) for c in cables]
    if "exit_height" in parameters:
        dz = float(parameters["exit_height"])
        if not math.isfinite(dz):
            raise _invalid("exit_height", f"expected a finite number [m], got {dz!r}")
        lift = np.array([0.0, 0.0, dz])
        cables = [c.replace(exit_point=c.exit_point + lift) for c in cables]
    if "attachment_scale" in parameters:
        s = float(parameters["attachment_scale"])
        if not (math.isfinite(s) and s > 0):
            raise _invalid("attachment_scale", f"expected a finite number > 0, got {s!r}")
        points = np.array([c.attachment for c in cables])
        middle = points.mean(axis=0)
        cables = [c.replace(attachment=middle + s * (c.attachment - middle)) for c in cables]
    if "tension_max" in parameters:
        t = float(parameters["tension_max"])
        cables = [c.replace(tension_max=t) for c in cables]
    return base.with_cables(cables)


def sampled_designs(
    bounds: Mapping[str, tuple[float, float]],
    n: int,
    *,
    seed: int = 0,
    fixed: Mapping[str, Any] | None = None,
) -> list[dict[str, Any]]:
    """``n`` designs spread over parameter ranges by a Latin hypercube.

    SciPy's ``stats.qmc.LatinHypercube`` (McKay, Beckman & Conover 1979): each range cut into
    ``n`` equal strata, every stratum of every parameter sampled once.

    Parameters
    ----------
    bounds : mapping of str to (lo, hi)
        Continuous parameters (:data:`CONTINUOUS`) and their ranges, lo < hi.
    n : int
        Designs (>= 1).
    seed : int, optional
        Seed of the sample (the same seed, the same designs).
    fixed : mapping, optional
        Parameters held in every design (e.g. ``{"material": "dyneema"}``).

    Returns
    -------
    list of dict
        The designs, ``fixed`` merged into each.
    """
    from scipy.stats import qmc

    count = _integer("samples", n, minimum=1)
    names = list(bounds)
    if not names:
        raise _invalid("bounds", "expected at least one parameter range")
    lo = np.empty(len(names))
    hi = np.empty(len(names))
    for i, key in enumerate(names):
        if key not in CONTINUOUS:
            raise _invalid(key, f"a range needs a continuous parameter ({', '.join(CONTINUOUS)})")
        lo[i], hi[i] = (_number(key, v) for v in bounds[key])
        if not lo[i] < hi[i]:
            raise _invalid(key, f"expected min < max, got {bounds[key]!r}")
    unit = qmc.LatinHypercube(d=len(names), seed=int(seed)).random(count)
    points = qmc.scale(unit, lo, hi)
    held = dict(fixed or {})
    return [{**held, **{k: float(v) for k, v in zip(names, row, strict=True)}} for row in points]


def full_factorial(levels: Mapping[str, Sequence[Any]]) -> list[dict[str, Any]]:
    """Every combination of the parameter levels (the last parameter varies fastest).

    Parameters
    ----------
    levels : mapping of str to sequence
        E.g. ``{"diameter": [0.004, 0.006], "material": ["steel", "dyneema"]}``.

    Returns
    -------
    list of dict
    """
    designs: list[dict[str, Any]] = [{}]
    for key, values in levels.items():
        vals = list(values)
        if not vals:
            raise _invalid(key, "expected at least one level")
        designs = [{**d, key: v} for d in designs for v in vals]
    return designs


def grid_cell_volume(poses: ArrayLike) -> float:
    """Volume [m³] each position of a regular grid of poses stands for, NaN if there is none.

    The positions must lie on a grid with the same spacing along each axis (a grid with some
    points left out, as a feasible subset, is one) and span all three axes: the cell is the
    product of the three spacings. Orientations are ignored; a position held at several
    orientations counts once in :func:`evaluate`'s ``feasible_volume``.

    Parameters
    ----------
    poses : array_like, shape (N, 6)

    Returns
    -------
    float
    """
    pos = np.asarray(poses, dtype=float).reshape(-1, 6)[:, :3]
    cell = 1.0
    for axis in range(3):
        u = np.unique(pos[:, axis])
        if u.size < 2:
            return math.nan
        steps = np.diff(u)
        h = float(steps.min())
        # Every gap a whole number of steps (to rounding of the grid's linspace).
        if not np.allclose(steps / h, np.round(steps / h), rtol=0, atol=1e-6):
            return math.nan
        cell *= h
    return cell


def _objectives(
    robot: Robot, data: Mapping[str, FloatArray], status: NDArray[Any], cell: float = math.nan
) -> dict[str, float]:
    ok = status == 0
    f = np.asarray(data["first_platform_frequency_dsm"])[ok]
    err = np.asarray(data["pose_error_catenary"])[ok]
    tensions = np.asarray(data["tensions"])[ok]
    lengths = np.asarray(data["unstrained_lengths"])[ok]
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = tensions / robot.tension_max[None, :]
    out = {
        "worst_platform_frequency": float(np.min(f)) if f.size else math.nan,
        "median_platform_frequency": float(np.median(f)) if f.size else math.nan,
        "worst_pose_error": float(np.max(err)) if err.size else math.nan,
        "feasible_fraction": float(np.mean(ok)) if ok.size else math.nan,
        "feasible_volume": cell * float(np.unique(data["_positions"][ok], axis=0).shape[0])
        if ok.size
        else math.nan,
        "peak_tension_ratio": float(np.max(ratio)) if ratio.size else math.nan,
        "cable_mass": (
            float(np.sum(robot.linear_density * np.max(lengths, axis=0)))
            if lengths.size
            else math.nan
        ),
    }
    return out


@dataclass(frozen=True)
class DesignResult:
    """One design evaluated over the poses (:func:`evaluate`).

    Attributes
    ----------
    parameters : dict
        The design's parameter values.
    objectives : dict of str to float
        :data:`OBJECTIVES` over the poses solved (``worst_platform_frequency`` is inf when no
        pose has a platform mode; NaN when no pose was solved).
    per_pose : dict of str to numpy.ndarray, shape (n_poses,)
        :data:`POSE_FIELDS`.
    status : str
        ``"ok"`` or the error that stopped the design (then the objectives are NaN).
    """

    parameters: dict[str, Any]
    objectives: dict[str, float]
    per_pose: dict[str, FloatArray]
    status: str


def evaluate(
    base: Robot,
    parameters: Mapping[str, Any],
    poses: ArrayLike,
    *,
    load: float | ArrayLike | None = None,
    parallel: bool = True,
) -> DesignResult:
    """Evaluate one design over the poses: a workspace sweep reduced to the objectives.

    Parameters
    ----------
    base : Robot
    parameters : mapping
        Design parameters (:func:`design_robot`).
    poses : array_like, shape (N, 6)
        E.g. :func:`cdpr_fast.workspace.grid`.
    load : float or array_like, optional
        The load of the pose error (as :func:`cdpr_fast.workspace.sweep`).
    parallel : bool, optional
        Rust threads over the poses.

    Returns
    -------
    DesignResult
        A design that cannot be built or swept has status the error message.
    """
    params = dict(parameters)
    n = int(np.asarray(poses, dtype=float).reshape(-1, 6).shape[0])
    try:
        robot = design_robot(base, **params)
        res = sweep(
            robot,
            poses,
            quantities=("statics", "pose_error", "platform_frequency"),
            load=load,
            parallel=parallel,
            progress=None,
        )
    except CdprError as exc:
        nan = {k: math.nan for k in OBJECTIVES}
        empty = {k: np.full(n, math.nan) for k in POSE_FIELDS}
        return DesignResult(params, nan, empty, f"{type(exc).__name__}: {exc}")
    per_pose = {
        "first_platform_frequency_dsm": np.asarray(res.data["first_platform_frequency_dsm"]),
        "pose_error_catenary": np.asarray(res.data["pose_error_catenary"]),
        "status": np.asarray(res.status, dtype=float),
    }
    pose_arr = np.asarray(poses, dtype=float).reshape(-1, 6)
    data = {**res.data, "_positions": pose_arr[:, :3]}
    objectives = _objectives(robot, data, res.status, grid_cell_volume(pose_arr))
    return DesignResult(params, objectives, per_pose, "ok")


def sweep_designs(
    base: Robot,
    designs: Sequence[Mapping[str, Any]],
    poses: ArrayLike,
    *,
    load: float | ArrayLike | None = None,
    client: Any = None,
) -> Any:
    """Evaluate many designs over the same poses; an xarray dataset (design × pose).

    Locally the designs run one after the other, each sweep parallel over the poses (Rust
    threads); with a Dask ``client`` each design is one task (its sweep single-threaded on
    its worker), the base robot and the poses sent once. Results are identical.

    Parameters
    ----------
    base : Robot
    designs : sequence of mapping
        Parameter values of each design (e.g. :func:`full_factorial`).
    poses : array_like, shape (N, 6)
    load : float or array_like, optional
        Load of the pose error.
    client : distributed.Client, optional

    Returns
    -------
    xarray.Dataset
        As :func:`designs_dataset`.
    """
    items = [dict(d) for d in designs]
    if not items:
        raise _invalid("designs", "expected at least one design")
    pose_arr = np.asarray(poses, dtype=float).reshape(-1, 6)
    if client is None:
        results = [evaluate(base, d, pose_arr, load=load) for d in items]
    else:
        # Under keys of their own: a second study on the same client would otherwise reuse
        # (and release under the other) the first one's scattered robot.
        base_f, poses_f = client.scatter([base, pose_arr], broadcast=True, hash=False)
        futures = [
            client.submit(evaluate, base_f, d, poses_f, load=load, parallel=False, pure=False)
            for d in items
        ]
        results = client.gather(futures)
    return designs_dataset(base, results, pose_arr)


_POSE_FIELD_META = {
    "first_platform_frequency_dsm": (
        "Hz",
        "first natural frequency with a platform share above the threshold, DSM",
    ),
    "pose_error_catenary": ("m", "norm of the position error under the load, catenary model"),
}


def designs_dataset(base: Robot, results: Sequence[DesignResult], poses: ArrayLike) -> Any:
    """The dataset (design × pose) of designs evaluated over the same poses.

    Parameters
    ----------
    base : Robot
        The base robot (its TOML text is the attribute ``robot``).
    results : sequence of DesignResult
        From :func:`evaluate` (or :func:`optimize`), one per design, in design order.
    poses : array_like, shape (N, 6)
        The poses every design was evaluated at.

    Returns
    -------
    xarray.Dataset
        Variables: each objective (``design``, with ``units``), ``status`` (``design``, str),
        each parameter (``design``; ``""`` where a design does not set it), and
        :data:`POSE_FIELDS` (``design``, ``pose``; ``pose_status`` for the status), ``poses``
        (``pose``, ``component``) [m, rad]; coordinates ``design`` (0-based), ``pose``,
        ``component``; attributes ``senses`` (the :data:`OBJECTIVES` senses), ``robot`` and
        those that make it a result file of :func:`cdpr_fast.datasets.write`.
    """
    from .datasets import COMPONENTS, require_xarray

    xr = require_xarray()
    items = list(results)
    if not items:
        raise _invalid("results", "expected at least one design")
    pose_arr = np.asarray(poses, dtype=float).reshape(-1, 6)
    data: dict[str, Any] = {}
    for key in OBJECTIVES:
        data[key] = (
            "design",
            np.array([r.objectives[key] for r in items], dtype=float),
            {"units": OBJECTIVE_UNITS[key], "long_name": f"objective {key} ({OBJECTIVES[key]})"},
        )
    data["status"] = (
        "design",
        np.array([r.status for r in items], dtype=str),
        {"units": "1", "long_name": "'ok' or the error that stopped the design"},
    )
    for key in sorted({k for r in items for k in r.parameters}):
        values = [r.parameters.get(key, "") for r in items]
        unit = PARAMETER_UNITS.get(key) or "1"  # "1" for a name too, as datasets' text variables
        data[key] = ("design", np.array(values), {"units": unit, "long_name": f"parameter {key}"})
    for key in POSE_FIELDS:
        unit, long_name = _POSE_FIELD_META.get(key, ("1", "status of the pose (0 ok)"))
        data[f"pose_{key}" if key == "status" else key] = (
            ("design", "pose"),
            np.stack([np.asarray(r.per_pose[key], dtype=float) for r in items]),
            {"units": unit, "long_name": long_name},
        )
    data["poses"] = (
        ("pose", "component"),
        pose_arr,
        {"units": "m (x y z); rad (rx ry rz)", "long_name": "platform pose"},
    )
    coords = {
        "design": ("design", np.arange(len(items)), {"units": "1", "long_name": "design number"}),
        "pose": ("pose", np.arange(pose_arr.shape[0]), {"units": "1", "long_name": "pose number"}),
        "component": (
            "component",
            np.array(COMPONENTS, dtype=str),
            {"units": "1", "long_name": "platform degree of freedom"},
        ),
    }
    attrs = {
        "title": f"cdpr_fast design study of robot {base.name}",
        "cdpr_fast_result": "DesignStudy",
        "cdpr_fast_version": __version__,
        "cdpr_fast_file_format": FILE_FORMAT,
        "senses": ",".join(f"{k}:{v}" for k, v in OBJECTIVES.items()),
        "robot": base.to_toml_string(),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def pareto_mask(
    values: ArrayLike, senses: Sequence[str], *, feasible: ArrayLike | None = None
) -> NDArray[np.bool_]:
    """Which rows are non-dominated (NaN rows never are).

    A row dominates another when it is at least as good in every objective and better in one.
    With ``feasible``, the rows marked False (designs breaking a constraint) are never in the
    set and dominate no other row: the set is that of the feasible rows alone.

    Parameters
    ----------
    values : array_like, shape (n, k)
        Objective values of n designs.
    senses : sequence of {"min", "max"}, length k
    feasible : array_like of bool, shape (n,), optional
        E.g. :func:`constraint_mask`; default: every row.

    Returns
    -------
    numpy.ndarray of bool, shape (n,)
    """
    v = np.asarray(values, dtype=float)
    if v.ndim != 2 or v.shape[1] != len(senses):
        raise _invalid("values", f"expected shape (n, {len(senses)}), got {v.shape}")
    if any(s not in ("min", "max") for s in senses):
        raise _invalid("senses", f"expected 'min' or 'max' each, got {list(senses)}")
    cost = v * np.array([1.0 if s == "min" else -1.0 for s in senses])
    finite = ~np.any(np.isnan(cost), axis=1)
    if feasible is not None:
        ok = np.asarray(feasible)
        if ok.shape != (v.shape[0],) or ok.dtype != np.bool_:
            raise _invalid("feasible", f"expected {v.shape[0]} booleans, got {ok!r}")
        finite &= ok
    mask = finite.copy()
    for i in np.flatnonzero(finite):
        others = cost[finite]
        dominated = np.all(others <= cost[i], axis=1) & np.any(others < cost[i], axis=1)
        mask[i] = not bool(np.any(dominated))
    return mask


_CONSTRAINT = re.compile(r"^\s*([A-Za-z_]\w*)\s*(<=|>=)\s*(\S+)\s*$")


@dataclass(frozen=True, kw_only=True)
class Constraint:
    """A bound on one objective: ``feasible_fraction >= 0.95``, ``peak_tension_ratio <= 1``.

    A design meets it when its objective value is on the allowed side of ``bound`` (the bound
    itself included); a NaN value (a failed design) never does.

    Attributes
    ----------
    objective : str
        A key of :data:`OBJECTIVES`.
    operator : {"<=", ">="}
    bound : float
        In the objective's unit (:data:`OBJECTIVE_UNITS`).
    """

    objective: str
    operator: Literal["<=", ">="]
    bound: float

    def __post_init__(self) -> None:
        if self.objective not in OBJECTIVES:
            raise _invalid(
                "constraints",
                f"unknown objective {self.objective!r} (expected one of {', '.join(OBJECTIVES)})",
            )
        if self.operator not in ("<=", ">="):
            raise _invalid("constraints", f"expected '<=' or '>=', got {self.operator!r}")
        if isinstance(self.bound, bool) or not isinstance(self.bound, (int, float)):
            raise _invalid("constraints", f"expected a number as the bound, got {self.bound!r}")
        if not math.isfinite(self.bound):
            raise _invalid("constraints", f"expected a finite bound, got {self.bound!r}")
        object.__setattr__(self, "bound", float(self.bound))

    @classmethod
    def parse(cls, text: object, name: str = "constraints") -> Constraint:
        """A constraint from its text, ``"<objective> <= <number>"`` or ``>=``.

        Raises
        ------
        InvalidInputError
            Any other text, an unknown objective or a bound that is not a finite number
            (``field`` ``name``).
        """
        m = _CONSTRAINT.match(text) if isinstance(text, str) else None
        if m is None:
            raise _invalid(name, f"expected '<objective> <= <number>' or '>=', got {text!r}")
        try:
            bound = float(m.group(3))
        except ValueError:
            raise _invalid(name, f"expected a number after {m.group(2)}, got {text!r}") from None
        try:
            return cls(objective=m.group(1), operator=m.group(2), bound=bound)  # type: ignore[arg-type]
        except InvalidInputError as exc:
            raise _invalid(name, str(exc).removeprefix("constraints: ")) from None

    def __str__(self) -> str:
        return f"{self.objective} {self.operator} {self.bound!r}"

    def holds(self, values: ArrayLike) -> NDArray[np.bool_]:
        """Where ``values`` of the objective meet the constraint (False where NaN)."""
        v = np.asarray(values, dtype=float)
        with np.errstate(invalid="ignore"):
            ok = v <= self.bound if self.operator == "<=" else v >= self.bound
        return np.asarray(ok & ~np.isnan(v))

    def violation(self, values: ArrayLike) -> FloatArray:
        """How far ``values`` lie beyond the bound (<= 0 where met; inf where NaN)."""
        v = np.asarray(values, dtype=float)
        g = v - self.bound if self.operator == "<=" else self.bound - v
        return np.where(np.isnan(g), np.inf, g)


def as_constraints(
    constraints: Sequence[Constraint | str], name: str = "constraints"
) -> tuple[Constraint, ...]:
    """Constraints from :class:`Constraint` objects or their texts (:meth:`Constraint.parse`)."""
    if isinstance(constraints, (str, Constraint)):
        constraints = [constraints]
    out = []
    for k, c in enumerate(constraints):
        out.append(c if isinstance(c, Constraint) else Constraint.parse(c, f"{name}[{k}]"))
    return tuple(out)


def constraint_mask(
    objectives: Mapping[str, ArrayLike], constraints: Sequence[Constraint | str]
) -> NDArray[np.bool_]:
    """Which designs meet every constraint.

    Parameters
    ----------
    objectives : mapping of str to array_like, shape (n,)
        The objective values of n designs (e.g. a :func:`sweep_designs` dataset).
    constraints : sequence of Constraint or str
        E.g. ``["feasible_fraction >= 0.95"]``.

    Returns
    -------
    numpy.ndarray of bool, shape (n,)
        True where every constraint holds (all True without constraints; False for a failed
        design, whose objectives are NaN, as soon as there is one constraint).
    """
    cons = as_constraints(constraints)
    n = int(np.asarray(objectives[next(iter(OBJECTIVES))]).shape[0])
    ok = np.ones(n, dtype=bool)
    for c in cons:
        ok &= c.holds(objectives[c.objective])
    return ok


def _check_objectives(objectives: Sequence[str], name: str = "objectives") -> tuple[str, ...]:
    if isinstance(objectives, str):
        objectives = [objectives]
    keys = tuple(objectives)
    if not keys:
        raise _invalid(name, "expected at least one objective")
    for key in keys:
        if key not in OBJECTIVES:
            raise _invalid(name, f"unknown {key!r} (expected some of {', '.join(OBJECTIVES)})")
    if len(set(keys)) != len(keys):
        raise _invalid(name, f"an objective is listed twice: {list(keys)}")
    return keys


def choose_design(
    values: ArrayLike,
    senses: Sequence[str],
    pareto: ArrayLike,
    *,
    chosen: int | None = None,
) -> int:
    """The chosen design, by :data:`CHOSEN_RULE`; -1 when there is none.

    Parameters
    ----------
    values : array_like, shape (n, k)
        Objective values, in the order of the objectives ranked on.
    senses : sequence of {"min", "max"}, length k
    pareto : array_like of bool, shape (n,)
        The Pareto set (:func:`pareto_mask` with the constraints).
    chosen : int, optional
        A design number given by the user (0 <= chosen < n): returned as is.

    Returns
    -------
    int
        The design number, or -1 when ``chosen`` is None and the Pareto set is empty.
    """
    v = np.asarray(values, dtype=float)
    mask = np.asarray(pareto, dtype=bool)
    n = v.shape[0]
    if chosen is not None:
        if isinstance(chosen, bool) or not isinstance(chosen, (int, np.integer)):
            raise _invalid("chosen", f"expected a design number, got {chosen!r}")
        if not 0 <= int(chosen) < n:
            raise _invalid("chosen", f"expected a design number in [0, {n - 1}], got {chosen}")
        return int(chosen)
    members = np.flatnonzero(mask)
    if members.size == 0:
        return -1
    cost = v[members] * np.array([1.0 if s == "min" else -1.0 for s in senses])
    order = np.lexsort((members, *cost.T[::-1]))
    return int(members[order[0]])


def rank_designs(
    dataset: Any,
    objectives: Sequence[str],
    *,
    constraints: Sequence[Constraint | str] = (),
    chosen: int | None = None,
) -> Any:
    """A design dataset with its constraints, Pareto set, ranking and chosen design.

    Parameters
    ----------
    dataset : xarray.Dataset
        From :func:`sweep_designs` or :func:`designs_dataset`.
    objectives : sequence of str
        The objectives ranked on (keys of :data:`OBJECTIVES`); the first decides the chosen
        design and the order of the ranking.
    constraints : sequence of Constraint or str, optional
        Designs breaking one are out of the Pareto set.
    chosen : int, optional
        The chosen design by number instead of :data:`CHOSEN_RULE`.

    Returns
    -------
    xarray.Dataset
        A copy with the variables ``meets_constraints``, ``pareto`` (``design``, bool) and
        ``rank`` (``design``, 1 the best: the Pareto designs first, then those meeting the
        constraints, then the others, then the failed ones; within each group by the first
        objective, ties by the next ones and the design number) and the attributes
        ``objectives`` (space-separated), ``constraints`` (``"; "``-separated),
        ``chosen_design`` (-1: none) and ``chosen_rule``.
    """
    keys = _check_objectives(objectives)
    cons = as_constraints(constraints)
    senses = [OBJECTIVES[k] for k in keys]
    values = np.stack([np.asarray(dataset[k].values, dtype=float) for k in keys], axis=1)
    meets = constraint_mask(dataset, cons)
    pareto = pareto_mask(values, senses, feasible=meets)
    best = choose_design(values, senses, pareto, chosen=chosen)
    failed = np.any(np.isnan(values), axis=1)
    group = np.where(pareto, 0, np.where(meets & ~failed, 1, np.where(failed, 3, 2)))
    cost = values * np.array([1.0 if s == "min" else -1.0 for s in senses])
    cost = np.where(np.isnan(cost), np.inf, cost)
    n = values.shape[0]
    order = np.lexsort((np.arange(n), *cost.T[::-1], group))
    rank = np.empty(n, dtype=np.int32)
    rank[order] = np.arange(1, n + 1)
    out = dataset.copy()
    out["meets_constraints"] = (
        "design",
        meets,
        {"units": "1", "long_name": "the design meets every constraint"},
    )
    out["pareto"] = (
        "design",
        pareto,
        {"units": "1", "long_name": "non-dominated among the designs meeting the constraints"},
    )
    out["rank"] = ("design", rank, {"units": "1", "long_name": "rank of the design (1 best)"})
    out.attrs.update(
        objectives=" ".join(keys),
        constraints="; ".join(str(c) for c in cons),
        chosen_design=int(best),
        chosen_rule="given by the user" if chosen is not None else CHOSEN_RULE,
    )
    return out


def optimize(
    base: Robot,
    bounds: Mapping[str, tuple[float, float]],
    poses: ArrayLike,
    *,
    objectives: Sequence[str] = ("worst_platform_frequency", "cable_mass"),
    fixed: Mapping[str, Any] | None = None,
    constraints: Sequence[Constraint | str] = (),
    load: float | ArrayLike | None = None,
    population: int = 12,
    generations: int = 5,
    seed: int = 0,
) -> tuple[list[DesignResult], NDArray[np.bool_]]:
    """Multi-objective search over continuous parameters with NSGA-II (needs pymoo).

    NSGA-II (Deb et al. 2002) from pymoo 0.6, on the parameters of ``bounds``; designs whose
    sweep failed or gave NaN objectives get the worst value (inf). Constraints are pymoo's
    inequality constraints (each :meth:`Constraint.violation` <= 0; NSGA-II prefers a design
    meeting them over any that does not). Returns every evaluated design and the
    non-dominated ones among those meeting the constraints (:func:`pareto_mask`).

    Parameters
    ----------
    base : Robot
    bounds : mapping of str to (lo, hi)
        Continuous parameters (:data:`CONTINUOUS`).
    poses : array_like, shape (N, 6)
    objectives : sequence of str
        Keys of :data:`OBJECTIVES`.
    fixed : mapping, optional
        Parameters held (e.g. ``{"material": "dyneema"}``).
    constraints : sequence of Constraint or str, optional
        E.g. ``["feasible_fraction >= 0.95"]``.
    load : float or array_like, optional
    population, generations : int, optional
    seed : int, optional

    Returns
    -------
    designs : list of DesignResult
        In evaluation order.
    pareto : numpy.ndarray of bool
        The non-dominated designs among those meeting the constraints.
    """
    try:
        from pymoo.algorithms.moo.nsga2 import NSGA2
        from pymoo.core.problem import Problem
        from pymoo.optimize import minimize
    except ImportError:
        raise _invalid("optimize", "needs pymoo: pip install 'cdpr_fast[design]'") from None
    objectives = _check_objectives(objectives)
    cons = as_constraints(constraints)
    names = list(bounds)
    for key in names:
        if key not in CONTINUOUS:
            raise _invalid("bounds", f"{key!r} is not continuous (expected some of {CONTINUOUS})")
    lo = np.array([float(bounds[k][0]) for k in names])
    hi = np.array([float(bounds[k][1]) for k in names])
    signs = np.array([1.0 if OBJECTIVES[k] == "min" else -1.0 for k in objectives])
    seen: list[DesignResult] = []
    pose_arr = np.asarray(poses, dtype=float).reshape(-1, 6)

    class _Problem(Problem):
        def __init__(self) -> None:
            super().__init__(
                n_var=len(names), n_obj=len(objectives), n_ieq_constr=len(cons), xl=lo, xu=hi
            )

        def _evaluate(self, x: FloatArray, out: dict[str, Any], *args: Any, **kwargs: Any) -> None:
            rows, violations = [], []
            for xi in np.atleast_2d(x):
                params = {**(fixed or {}), **{k: float(v) for k, v in zip(names, xi, strict=True)}}
                r = evaluate(base, params, pose_arr, load=load)
                seen.append(r)
                vals = np.array([r.objectives[k] for k in objectives]) * signs
                rows.append(np.where(np.isfinite(vals), vals, np.inf))
                violations.append([float(c.violation(r.objectives[c.objective])) for c in cons])
            out["F"] = np.array(rows)
            if cons:
                out["G"] = np.array(violations)

    minimize(
        _Problem(),
        NSGA2(pop_size=int(population)),
        ("n_gen", int(generations)),
        seed=int(seed),
        verbose=False,
    )
    values = np.array([[r.objectives[k] for k in objectives] for r in seen])
    meets = constraint_mask(
        {k: np.array([r.objectives[k] for r in seen]) for k in OBJECTIVES}, cons
    )
    return seen, pareto_mask(values, [OBJECTIVES[k] for k in objectives], feasible=meets)


# -- study files ------------------------------------------------------------------------------

SPEC_KEYS = (
    "name",
    "robot",
    "objectives",
    "constraints",
    "load",
    "chosen",
    "out",
    "poses",
    "parameters",
    "search",
)
"""The top-level keys of a study file (docs/design.md#study-files); any other is an error."""

POSE_KEYS = ("x", "y", "z", "rotation", "keep", "csv")
"""The keys of a study file's ``[poses]`` table."""

SEARCH_KEYS = ("method", "population", "generations", "samples", "seed")
SEARCH_METHODS = ("nsga2", "sample")
"""The keys of a study file's ``[search]`` table."""

KEEP = ("all", "feasible")
"""``poses.keep``: every grid pose, or those where the base robot holds its weight."""

Axis = float | tuple[float, float, int]


def _toml() -> Any:
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        try:
            import tomli as tomllib  # type: ignore[no-redef]
        except ModuleNotFoundError:
            raise InvalidInputError.of(
                "path", "reading study files needs Python >= 3.11 (tomllib) or 'tomli'"
            ) from None
    return tomllib


def _number(name: str, value: object, *, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise _invalid(name, f"expected a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v) or (positive and v <= 0):
        raise _invalid(name, f"expected a finite number{' > 0' if positive else ''}, got {value!r}")
    return v


def _integer(name: str, value: object, *, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise _invalid(name, f"expected an integer >= {minimum}, got {value!r}")
    return int(value)


def _unknown(name: str, keys: Mapping[str, Any], allowed: Sequence[str]) -> None:
    for key in keys:
        if key not in allowed:
            where = f"{name}.{key}" if name else key
            raise _invalid(where, f"unknown key (expected one of {', '.join(allowed)})")


@dataclass(frozen=True, kw_only=True)
class PoseSet:
    """The poses of a study: a grid (all of it, or where the base robot is feasible) or a CSV.

    Attributes
    ----------
    x, y, z : float or (lo, hi, n), optional
        The grid axes [m], as :func:`cdpr_fast.workspace.grid` (with ``csv`` None).
    rotation : (float, float, float)
        The rotation vector of every grid pose [rad].
    keep : {"all", "feasible"}
        ``"feasible"``: only the grid poses where the base robot's inverse statics (catenary
        model) holds the platform weight within the tension bounds
        (:func:`cdpr_fast.feasible.feasibility`; docs/feasible-workspace.md).
    csv : pathlib.Path, optional
        A CSV file of poses, columns ``x,y,z[,rx,ry,rz]`` [m, rad]
        (:func:`cdpr_fast.path.read_csv`).
    """

    x: Axis | None = None
    y: Axis | None = None
    z: Axis | None = None
    rotation: tuple[float, float, float] = (0.0, 0.0, 0.0)
    keep: str = "all"
    csv: Path | None = None

    def __post_init__(self) -> None:
        if self.keep not in KEEP:
            raise _invalid("poses.keep", f"expected one of {', '.join(KEEP)}, got {self.keep!r}")
        axes = {"x": self.x, "y": self.y, "z": self.z}
        if self.csv is not None:
            given = [k for k, v in axes.items() if v is not None]
            if given or self.keep != "all":
                what = given[0] if given else "keep"
                raise _invalid(f"poses.{what}", "not with poses.csv (the file gives the poses)")
            return
        for k, v in axes.items():
            if v is None:
                raise _invalid(f"poses.{k}", "required (a value or [lo, hi, n] [m]) without csv")

    def poses(self, base: Robot) -> FloatArray:
        """The poses, shape (N, 6) [m, rad].

        Raises
        ------
        InvalidInputError
            A bad grid (``field`` ``poses.<axis>``), an unreadable CSV (``poses.csv``), or no
            feasible pose (``poses.keep``).
        """
        if self.csv is not None:
            from .path import read_csv

            try:
                poses, _ = read_csv(self.csv)
            except InvalidInputError as exc:
                raise _invalid("poses.csv", str(exc).removeprefix("path: ")) from None
            return poses
        try:
            g = grid(base, x=self.x, y=self.y, z=self.z, rotation=self.rotation)  # type: ignore[arg-type]
        except InvalidInputError as exc:
            name = exc.field or "grid"
            raise _invalid(f"poses.{name}", str(exc).removeprefix(f"{name}: ")) from None
        poses = np.asarray(g, dtype=float)
        if self.keep == "feasible":
            from .feasible import feasibility

            with collect_warnings():
                ok = feasibility(base, poses).feasible
            if not ok.any():
                raise _invalid(
                    "poses.keep", f"no pose of the grid is feasible for {base.name} (keep = 'all'?)"
                )
            poses = poses[ok]
        return poses

    def to_dict(self) -> dict[str, Any]:
        """The ``[poses]`` table of a study file."""
        if self.csv is not None:
            return {"csv": str(self.csv)}
        out: dict[str, Any] = {}
        for k in ("x", "y", "z"):
            v = getattr(self, k)
            out[k] = list(v) if isinstance(v, tuple) else v
        out["rotation"] = list(self.rotation)
        out["keep"] = self.keep
        return out


@dataclass(frozen=True, kw_only=True)
class SearchOptions:
    """How a study with parameter ranges explores them.

    Attributes
    ----------
    method : {"nsga2", "sample"}
        ``"nsga2"``: the multi-objective search of :func:`optimize`; ``"sample"``: a Latin
        hypercube of ``samples`` designs over the ranges (:func:`sampled_designs`), swept like a
        full factorial (Dask-parallel with ``client=``).
    population : int
        Designs per generation (>= 2).
    generations : int
        Generations (>= 1); ``population × generations`` designs are evaluated per
        combination of the discrete levels.
    samples : int
        Designs of a sampled study per combination of the discrete levels (>= 1).
    seed : int
        Random seed (results repeat with it).
    """

    method: str = "nsga2"
    population: int = 12
    generations: int = 5
    samples: int = 20
    seed: int = 0

    def __post_init__(self) -> None:
        if self.method not in SEARCH_METHODS:
            raise _invalid(
                "search.method", f"expected one of {', '.join(SEARCH_METHODS)}, got {self.method!r}"
            )
        _integer("search.samples", self.samples, minimum=1)
        _integer("search.population", self.population, minimum=2)
        _integer("search.generations", self.generations, minimum=1)
        _integer("search.seed", self.seed, minimum=0)


def _axis(name: str, value: object) -> Axis:
    if isinstance(value, list):
        if len(value) != 3:
            raise _invalid(name, f"expected a value or [lo, hi, n] [m], got {value!r}")
        lo, hi = _number(name, value[0]), _number(name, value[1])
        return (lo, hi, _integer(name, value[2], minimum=1))
    return _number(name, value)


def _level(name: str, key: str, value: object) -> Any:
    if key == "material":
        if value not in MATERIALS:
            raise _invalid(name, f"expected one of {', '.join(MATERIALS)}, got {value!r}")
        return value
    return _number(name, value, positive=True)


def _resolve(base_dir: Path, value: object, name: str) -> Path:
    text = path_argument(name, value)
    p = Path(text)
    return p if p.is_absolute() else base_dir / p


@dataclass(frozen=True, kw_only=True)
class DesignSpec:
    """A design study: a base robot, poses, parameters, objectives and constraints.

    Read from a study file by :func:`load_spec` (format: docs/design.md#study-files), run by
    :func:`run_spec`. Validated on construction: every error is an InvalidInputError whose
    ``field`` names the entry (``parameters.diameter``, ``poses.x``, ...).

    Attributes
    ----------
    name : str
        A title of the study.
    robot : str
        A robot file (absolute path) or a bundled robot by name (:meth:`Robot.load`).
    base : Robot
        That robot.
    poses : PoseSet
    levels : dict of str to tuple
        Discrete levels of each parameter (one value: held); every combination is a design
        (:func:`full_factorial`), or, with ``bounds``, fixed during one NSGA-II run.
    bounds : dict of str to (float, float)
        Ranges of continuous parameters searched with NSGA-II (needs pymoo); empty: a full
        factorial study.
    search : SearchOptions
        Used only with ``bounds``.
    objectives : tuple of str
        The objectives ranked on (:data:`OBJECTIVES`), the first two those of the Pareto-front
        plot; the first one decides the chosen design (:data:`CHOSEN_RULE`).
    constraints : tuple of Constraint
    load : float or tuple of float, optional
        The load of the pose error: an added mass [kg] or a wrench [N, N m] (None: 10 % of the
        platform mass).
    chosen : int, optional
        The chosen design by number.
    out : pathlib.Path, optional
        The results file (``.nc``, ``.csv`` or ``.json``).
    source : str
        Where it was read from (in error messages).
    """

    name: str = "design study"
    robot: str
    base: Robot = field(repr=False, compare=False)
    poses: PoseSet
    levels: dict[str, tuple[Any, ...]] = field(default_factory=dict)
    bounds: dict[str, tuple[float, float]] = field(default_factory=dict)
    search: SearchOptions = field(default_factory=SearchOptions)
    objectives: tuple[str, ...] = ("worst_platform_frequency", "cable_mass")
    constraints: tuple[Constraint, ...] = ()
    load: float | tuple[float, ...] | None = None
    chosen: int | None = None
    out: Path | None = None
    source: str = field(default="<string>", compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str):
            raise _invalid("name", f"expected a string, got {self.name!r}")
        if not isinstance(self.base, Robot):
            raise _invalid("robot", f"expected a Robot, got {type(self.base).__name__}")
        if not isinstance(self.poses, PoseSet):
            raise _invalid("poses", f"expected a PoseSet, got {type(self.poses).__name__}")
        if not isinstance(self.search, SearchOptions):
            raise _invalid("search", f"expected SearchOptions, got {type(self.search).__name__}")
        levels = {}
        for key, values in self.levels.items():
            name = f"parameters.{key}"
            if key not in PARAMETERS:
                raise _invalid(name, f"unknown parameter (expected one of {', '.join(PARAMETERS)})")
            if isinstance(values, str) or not isinstance(values, Sequence) or not values:
                raise _invalid(name, f"expected a sequence of at least one level, got {values!r}")
            levels[key] = tuple(_level(name, key, v) for v in values)
        object.__setattr__(self, "levels", levels)
        for key, (lo, hi) in self.bounds.items():
            name = f"parameters.{key}"
            if key not in CONTINUOUS:
                raise _invalid(
                    name, f"a range needs a continuous parameter ({', '.join(CONTINUOUS)})"
                )
            if key in self.levels:
                raise _invalid(name, "given both as levels and as a range")
            signed = key == "exit_height"
            lo_v = _number(name, lo, positive=not signed)
            if not lo_v < _number(name, hi, positive=not signed):
                raise _invalid(name, f"expected min < max, got min = {lo!r}, max = {hi!r}")
        object.__setattr__(self, "objectives", _check_objectives(self.objectives))
        object.__setattr__(self, "constraints", as_constraints(self.constraints))
        if self.load is not None:
            load = self.load
            if isinstance(load, (list, tuple)):
                load = tuple(_number("load", v) for v in load)
                object.__setattr__(self, "load", load)
            else:
                load = _number("load", load)
            try:
                load_of(self.base, load, "load")
            except InvalidInputError as exc:
                raise _invalid("load", str(exc).removeprefix("load: ")) from None
        if self.chosen is not None:
            _integer("chosen", self.chosen, minimum=0)
        if self.out is not None:
            from .datasets import FORMATS

            if Path(self.out).suffix.lower() not in FORMATS:
                raise _invalid(
                    "out",
                    f"expected a file name ending in .nc, .csv or .json, got {str(self.out)!r}",
                )

    def designs(self) -> list[dict[str, Any]]:
        """The full factorial of the levels (one design, the base robot, without levels)."""
        return full_factorial(self.levels) if self.levels else [{}]

    def to_dict(self) -> dict[str, Any]:
        """The study as the tables of a study file (paths absolute)."""
        out: dict[str, Any] = {"name": self.name, "robot": self.robot}
        out["objectives"] = list(self.objectives)
        if self.constraints:
            out["constraints"] = [str(c) for c in self.constraints]
        if self.load is not None:
            out["load"] = list(self.load) if isinstance(self.load, tuple) else self.load
        if self.chosen is not None:
            out["chosen"] = self.chosen
        if self.out is not None:
            out["out"] = str(self.out)
        out["poses"] = self.poses.to_dict()
        params: dict[str, Any] = {k: list(v) for k, v in self.levels.items()}
        params.update({k: {"min": lo, "max": hi} for k, (lo, hi) in self.bounds.items()})
        if params:
            out["parameters"] = params
        if self.bounds:
            s = self.search
            out["search"] = {
                "method": s.method,
                "population": s.population,
                "generations": s.generations,
                "samples": s.samples,
                "seed": s.seed,
            }
        return out

    def to_toml_string(self) -> str:
        """The study as a study file's text (read back by :func:`parse_spec`)."""
        import tomli_w

        return str(tomli_w.dumps(self.to_dict()))


def parse_spec(
    text: str, *, base_dir: str | os.PathLike[str] = ".", source: str = "<string>"
) -> DesignSpec:
    """A study from the text of a study file (docs/design.md#study-files).

    Parameters
    ----------
    text : str
        TOML.
    base_dir : str or os.PathLike, optional
        The directory relative paths (``robot``, ``poses.csv``, ``out``) are resolved against.
    source : str, optional
        Named in the error messages.

    Returns
    -------
    DesignSpec

    Raises
    ------
    InvalidInputError
        Invalid TOML, an unknown key, a missing or bad entry; ``field`` names it
        (``"parameters.diameter"``) and the message starts with ``source``.
    InvalidConfigError
        The robot file is invalid.
    """
    try:
        data = _toml().loads(text)
    except ValueError as exc:  # tomllib.TOMLDecodeError
        raise InvalidInputError.of("path", f"{source}: not valid TOML ({exc})") from None
    try:
        return _spec_from_dict(data, Path(base_dir), source)
    except InvalidInputError as exc:
        err = InvalidInputError(f"{source}: {exc}")
        err.field, err.value = exc.field, exc.value
        raise err from None


def load_spec(path: str | os.PathLike[str]) -> DesignSpec:
    """Read a study file (docs/design.md#study-files).

    Relative paths in it are relative to the file's directory.

    Raises
    ------
    InvalidInputError
        The file cannot be read (``field`` ``"path"``), or as :func:`parse_spec`.
    """
    source = path_argument("path", path)
    try:
        text = Path(source).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InvalidInputError.of("path", f"{source}: study file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InvalidInputError.of("path", f"{source}: cannot read the file ({exc})") from None
    return parse_spec(text, base_dir=Path(source).resolve().parent, source=source)


def _spec_from_dict(data: Mapping[str, Any], base_dir: Path, source: str) -> DesignSpec:
    _unknown("", data, SPEC_KEYS)
    if "robot" not in data:
        raise _invalid("robot", "required: a robot file or a bundled robot's name")
    robot_text = path_argument("robot", data["robot"])
    candidate = Path(robot_text) if Path(robot_text).is_absolute() else base_dir / robot_text
    if candidate.exists():
        robot_text = str(candidate)
    from .examples import names

    if not candidate.exists() and robot_text.lower().removesuffix(".toml") not in names():
        raise _invalid(
            "robot",
            f"{robot_text!r}: no such file in {base_dir} and no bundled robot of that name "
            f"({', '.join(names())})",
        )
    base = Robot.load(robot_text)

    poses = data.get("poses")
    if not isinstance(poses, dict):
        raise _invalid("poses", "required: a table with x, y, z (a grid) or csv")
    _unknown("poses", poses, POSE_KEYS)
    rotation = poses.get("rotation", [0.0, 0.0, 0.0])
    if not isinstance(rotation, list) or len(rotation) != 3:
        raise _invalid("poses.rotation", f"expected 3 numbers [rad], got {rotation!r}")
    keep = poses.get("keep", "all")
    pose_set = PoseSet(
        x=None if "x" not in poses else _axis("poses.x", poses["x"]),
        y=None if "y" not in poses else _axis("poses.y", poses["y"]),
        z=None if "z" not in poses else _axis("poses.z", poses["z"]),
        rotation=tuple(_number("poses.rotation", v) for v in rotation),  # type: ignore[arg-type]
        keep=keep if isinstance(keep, str) else repr(keep),
        csv=None if "csv" not in poses else _resolve(base_dir, poses["csv"], "poses.csv"),
    )

    params = data.get("parameters", {})
    if not isinstance(params, dict):
        raise _invalid("parameters", f"expected a table, got {params!r}")
    levels: dict[str, tuple[Any, ...]] = {}
    bounds: dict[str, tuple[float, float]] = {}
    for key, value in params.items():
        name = f"parameters.{key}"
        if key not in PARAMETERS:
            raise _invalid(name, f"unknown parameter (expected one of {', '.join(PARAMETERS)})")
        if isinstance(value, dict):
            _unknown(name, value, ("min", "max"))
            if "min" not in value or "max" not in value:
                raise _invalid(name, "a range needs min and max")
            signed = key == "exit_height"  # an offset [m]: either sign
            bounds[key] = (
                _number(f"{name}.min", value["min"], positive=not signed),
                _number(f"{name}.max", value["max"], positive=not signed),
            )
        else:
            values = value if isinstance(value, list) else [value]
            levels[key] = tuple(_level(name, key, v) for v in values)

    search = data.get("search")
    if search is not None:
        if not isinstance(search, dict):
            raise _invalid("search", f"expected a table, got {search!r}")
        _unknown("search", search, SEARCH_KEYS)
        if not bounds:
            raise _invalid("search", "needs a parameter range (parameters.<name> = {min, max})")
    options = SearchOptions(**(search or {}))

    objectives = data.get("objectives", ["worst_platform_frequency", "cable_mass"])
    if not isinstance(objectives, list) or not all(isinstance(k, str) for k in objectives):
        raise _invalid("objectives", f"expected a list of objective names, got {objectives!r}")
    constraints = data.get("constraints", [])
    if not isinstance(constraints, list):
        raise _invalid("constraints", f"expected a list of texts, got {constraints!r}")
    out = data.get("out")
    name = data.get("name", "design study")
    return DesignSpec(
        name=name,
        robot=robot_text,
        base=base,
        poses=pose_set,
        levels=levels,
        bounds=bounds,
        search=options,
        objectives=tuple(objectives),
        constraints=as_constraints(constraints),
        load=tuple(data["load"]) if isinstance(data.get("load"), list) else data.get("load"),
        chosen=data.get("chosen"),
        out=None if out is None else _resolve(base_dir, out, "out"),
        source=source,
    )


def run_spec(spec: DesignSpec, *, client: Any = None) -> Any:
    """Run a study: every design over the poses, ranked (an xarray dataset, design × pose).

    A full factorial study is :func:`sweep_designs` over :meth:`DesignSpec.designs`; a study
    with ranges runs :func:`optimize` once per combination of the levels (those held), every
    evaluated design kept in evaluation order. Then :func:`rank_designs` with the study's
    objectives, constraints and ``chosen``.

    Parameters
    ----------
    spec : DesignSpec
    client : distributed.Client, optional
        Dask cluster of a full factorial study (:func:`sweep_designs`).

    Returns
    -------
    xarray.Dataset
        As :func:`rank_designs`, with the attributes ``study`` (the name), ``design_spec``
        (the study file's text, :meth:`DesignSpec.to_toml_string`) and ``pose_set`` (how the
        poses were chosen).
    """
    if not isinstance(spec, DesignSpec):
        raise _invalid("spec", f"expected a DesignSpec, got {type(spec).__name__}")
    poses = spec.poses.poses(spec.base)
    if not spec.bounds:
        ds = sweep_designs(spec.base, spec.designs(), poses, load=spec.load, client=client)
    elif spec.search.method == "sample":
        designs = [
            d
            for k, combo in enumerate(spec.designs())
            for d in sampled_designs(
                spec.bounds, spec.search.samples, seed=spec.search.seed + k, fixed=combo
            )
        ]
        ds = sweep_designs(spec.base, designs, poses, load=spec.load, client=client)
    else:
        results: list[DesignResult] = []
        for combo in spec.designs():
            seen, _ = optimize(
                spec.base,
                spec.bounds,
                poses,
                objectives=spec.objectives,
                fixed=combo,
                constraints=spec.constraints,
                load=spec.load,
                population=spec.search.population,
                generations=spec.search.generations,
                seed=spec.search.seed,
            )
            results += seen
        ds = designs_dataset(spec.base, results, poses)
    if spec.chosen is not None and spec.chosen >= ds.sizes["design"]:
        raise _invalid(
            "chosen", f"expected a design number below {ds.sizes['design']}, got {spec.chosen}"
        )
    out = rank_designs(ds, spec.objectives, constraints=spec.constraints, chosen=spec.chosen)
    p = spec.poses
    out.attrs.update(
        study=spec.name,
        design_spec=spec.to_toml_string(),
        pose_set=(
            f"csv {p.csv}" if p.csv is not None else f"grid x={p.x} y={p.y} z={p.z}, keep {p.keep}"
        ),
    )
    return out
