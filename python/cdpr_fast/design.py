"""Design studies over the workspace (docs/design.md).

A design is a base robot and a few parameter values (:func:`design_robot`): the cable diameter
and material (``youngs_modulus`` and density give EA and ρ), a scale of the exit points about
their centroid, the upper tension bound. :func:`evaluate` sweeps a design over a grid of poses
(:func:`cdpr_fast.workspace.sweep`) and reduces the sweep to its objectives; :func:`sweep_designs`
does so for many designs, locally or on a Dask cluster (``client=``), with a status per design,
and returns an xarray dataset (design × pose). :func:`pareto_mask` marks the non-dominated
designs and :func:`optimize` searches the continuous parameters with NSGA-II (pymoo, optional).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import CdprError, InvalidInputError
from .robot import Robot
from .workspace import sweep

__all__ = [
    "MATERIALS",
    "OBJECTIVES",
    "PARAMETERS",
    "DesignResult",
    "design_robot",
    "evaluate",
    "full_factorial",
    "optimize",
    "pareto_mask",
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

PARAMETERS = ("diameter", "material", "exit_scale", "tension_max")
"""Design parameters: cable diameter [m] (with ``material``: EA and ρ of every cable), material
(a key of :data:`MATERIALS`), scale of the exit points about their centroid [-], upper tension
bound of every cable [N]."""

OBJECTIVES: dict[str, str] = {
    "worst_platform_frequency": "max",
    "median_platform_frequency": "max",
    "worst_pose_error": "min",
    "feasible_fraction": "max",
    "peak_tension_ratio": "min",
    "cable_mass": "min",
}
"""Each objective and whether a better design has it larger (``"max"``) or smaller."""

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
        points about their centroid; ``tension_max`` [N].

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
    if "tension_max" in parameters:
        t = float(parameters["tension_max"])
        cables = [c.replace(tension_max=t) for c in cables]
    return base.with_cables(cables)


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


def _objectives(
    robot: Robot, data: Mapping[str, FloatArray], status: NDArray[Any]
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
    return DesignResult(params, _objectives(robot, res.data, res.status), per_pose, "ok")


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
        Variables: each objective (``design``), ``status`` (``design``, str), each parameter
        (``design``), and :data:`POSE_FIELDS` (``design``, ``pose``); coordinates ``design``
        (0-based), ``pose``; attribute ``senses`` (the :data:`OBJECTIVES` senses).
    """
    from .datasets import require_xarray

    xr = require_xarray()
    items = [dict(d) for d in designs]
    if not items:
        raise _invalid("designs", "expected at least one design")
    pose_arr = np.asarray(poses, dtype=float).reshape(-1, 6)
    if client is None:
        results = [evaluate(base, d, pose_arr, load=load) for d in items]
    else:
        base_f, poses_f = client.scatter([base, pose_arr], broadcast=True)
        futures = [
            client.submit(evaluate, base_f, d, poses_f, load=load, parallel=False, pure=False)
            for d in items
        ]
        results = client.gather(futures)
    data: dict[str, Any] = {}
    for key in OBJECTIVES:
        data[key] = ("design", np.array([r.objectives[key] for r in results]))
    data["status"] = ("design", np.array([r.status for r in results], dtype=str))
    for key in sorted({k for d in items for k in d}):
        values = [d.get(key, "") for d in items]
        data[key] = ("design", np.array(values))
    for key in POSE_FIELDS:
        data[f"pose_{key}" if key == "status" else key] = (
            ("design", "pose"),
            np.stack([r.per_pose[key] for r in results]),
        )
    coords = {"design": np.arange(len(items)), "pose": np.arange(pose_arr.shape[0])}
    attrs = {"senses": ",".join(f"{k}:{v}" for k, v in OBJECTIVES.items())}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def pareto_mask(values: ArrayLike, senses: Sequence[str]) -> NDArray[np.bool_]:
    """Which rows are non-dominated (NaN rows never are).

    A row dominates another when it is at least as good in every objective and better in one.

    Parameters
    ----------
    values : array_like, shape (n, k)
        Objective values of n designs.
    senses : sequence of {"min", "max"}, length k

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
    mask = finite.copy()
    for i in np.flatnonzero(finite):
        others = cost[finite]
        dominated = np.all(others <= cost[i], axis=1) & np.any(others < cost[i], axis=1)
        mask[i] = not bool(np.any(dominated))
    return mask


def optimize(
    base: Robot,
    bounds: Mapping[str, tuple[float, float]],
    poses: ArrayLike,
    *,
    objectives: Sequence[str] = ("worst_platform_frequency", "cable_mass"),
    fixed: Mapping[str, Any] | None = None,
    load: float | ArrayLike | None = None,
    population: int = 12,
    generations: int = 5,
    seed: int = 0,
) -> tuple[list[DesignResult], NDArray[np.bool_]]:
    """Multi-objective search over continuous parameters with NSGA-II (needs pymoo).

    NSGA-II (Deb et al. 2002) from pymoo 0.6, on the parameters of ``bounds``; designs whose
    sweep failed or gave NaN objectives get the worst value (inf). Returns every evaluated
    design and the non-dominated ones among them (:func:`pareto_mask`).

    Parameters
    ----------
    base : Robot
    bounds : mapping of str to (lo, hi)
        Continuous parameters (``diameter``, ``exit_scale``, ``tension_max``).
    poses : array_like, shape (N, 6)
    objectives : sequence of str
        Keys of :data:`OBJECTIVES`.
    fixed : mapping, optional
        Parameters held (e.g. ``{"material": "dyneema"}``).
    load : float or array_like, optional
    population, generations : int, optional
    seed : int, optional

    Returns
    -------
    designs : list of DesignResult
        In evaluation order.
    pareto : numpy.ndarray of bool
        The non-dominated designs.
    """
    try:
        from pymoo.algorithms.moo.nsga2 import NSGA2
        from pymoo.core.problem import Problem
        from pymoo.optimize import minimize
    except ImportError:
        raise _invalid("optimize", "needs pymoo: pip install 'cdpr_fast[design]'") from None
    for key in objectives:
        if key not in OBJECTIVES:
            raise _invalid(
                "objectives", f"unknown {key!r} (expected some of {', '.join(OBJECTIVES)})"
            )
    names = list(bounds)
    lo = np.array([float(bounds[k][0]) for k in names])
    hi = np.array([float(bounds[k][1]) for k in names])
    signs = np.array([1.0 if OBJECTIVES[k] == "min" else -1.0 for k in objectives])
    seen: list[DesignResult] = []
    pose_arr = np.asarray(poses, dtype=float).reshape(-1, 6)

    class _Problem(Problem):
        def __init__(self) -> None:
            super().__init__(n_var=len(names), n_obj=len(objectives), xl=lo, xu=hi)

        def _evaluate(self, x: FloatArray, out: dict[str, Any], *args: Any, **kwargs: Any) -> None:
            rows = []
            for xi in np.atleast_2d(x):
                params = {**(fixed or {}), **{k: float(v) for k, v in zip(names, xi, strict=True)}}
                r = evaluate(base, params, pose_arr, load=load)
                seen.append(r)
                vals = np.array([r.objectives[k] for k in objectives]) * signs
                rows.append(np.where(np.isfinite(vals), vals, np.inf))
            out["F"] = np.array(rows)

    minimize(
        _Problem(),
        NSGA2(pop_size=int(population)),
        ("n_gen", int(generations)),
        seed=int(seed),
        verbose=False,
    )
    values = np.array([[r.objectives[k] for k in objectives] for r in seen])
    return seen, pareto_mask(values, [OBJECTIVES[k] for k in objectives])
