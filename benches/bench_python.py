"""Benchmarks of cdpr_fast from Python against peer implementations.

Run ``python benches/bench_python.py [--n N] [--sections catenary,inverse_statics]``. Each
section is a function registered in ``SECTIONS``; it times every method on the *same* cases,
prints microseconds per solve, the ratio to the section's baseline (cdpr_fast batch) and the
largest disagreement of each method with the reference solution, so that a faster method is
never one that solves a different problem. Timings are medians over ``--repeats`` runs of
``time.perf_counter`` after one warm-up run, with the garbage collector off.

Sections
--------
catenary
    Inverse single-cable solves (x_B, z_B, L0 -> Fx, Fz; physics.md §2.7) by: cdpr_fast batch
    (``cat.solve`` on arrays), cdpr_fast scalar calls in a Python loop, MoorPy's ``catenary``
    (tight and default ``Tol``), and ``scipy.optimize.root`` (hybr, finite-difference Jacobian)
    on the direct end-point formulas of physics.md §2.2 from the straight-cable start.
catenary_big
    ``--big`` (default 1e6) inverse solves through one batch call.
inverse_statics
    Sag-aware inverse statics of R8 and CoGiRo (physics.md §3.2) over ``--n-poses`` random poses:
    ``cdpr_fast.statics.inverse_statics_batch`` (all poses, statuses counted; the solved poses
    again on their own; one thread; the spring model for scale) against a plain
    ``scipy.optimize.minimize(method="SLSQP")`` formulation of the same problem (variables
    ``Fx, Fz, L0`` per cable, objective ``sum tau_B^2``, the Irvine end-point equations and the
    six wrench equations as equalities, ``tension_min <= tau_B``, ``tau_A <= tension_max``) on
    the first ``--n-slsqp`` poses cdpr_fast solved.
forward_statics
    Forward statics of CoGiRo over ``--n-loads`` load cases (added masses and wrenches, L0 = the
    chords at the home pose): ``cdpr_fast.statics.forward_statics_batch`` against MoorPy's
    ``System.solveEquilibrium`` on a Body/Point/Line model of the robot (the model of
    tests/test_statics_moorpy.py) on the first ``--n-moorpy`` cases.

dsm
    Dynamics of CoGiRo at its home pose (physics.md §4-5): ``dynamics.natural_frequencies``
    (first 20 modes, rtol 1e-10; warm with the DSM model cached on the statics result, cold on a
    fresh one), the same Wittrick-Williams bisection written here driving the Rust
    ``core.counts``, and a plain NumPy implementation of the whole search (:class:`NumpyDsm`:
    chord-frame parameters, clamped cable DSMs, robot assembly, ``eigvalsh`` Sturm count, J0
    counts); per frequency over 1e4 frequencies (0.1-20 Hz): ``core.undamped``,
    ``core.counts``, ``frequency_response`` and the NumPy DSM and counts. At least 15 timed runs
    each; the notes also give the best run, which other work on the machine skews least.
sweep
    ``workspace.sweep`` of R8 on a 20x20x10 grid: all quantities (parallel and
    ``parallel=False``, with a bit-for-bit comparison of every result array), then statics
    alone and statics with each further quantity, for the per-pose cost of each; statics on the
    feasible and the infeasible poses apart. At most 3 timed rounds, each running every case
    once (interleaved, so that other work on the machine skews all cases alike).

Every section is registered with ``@section("name")``; it returns one table or a list of
tables.
"""

from __future__ import annotations

import argparse
import gc
import importlib.metadata
import math
import os
import platform
import statistics
import sys
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
T = TypeVar("T")

G = 9.81
"""Gravity [m/s^2], as in physics.md §1."""

MOORPY_TOL_PER_M = 1e-13
"""MoorPy ``Tol`` (absolute end-point residual [m]) per metre of L0; see
tests/test_catenary_moorpy.py for why this keeps MoorPy's force error below ~4e-10."""

SCIPY_XTOL = 1e-12
"""``xtol`` of ``scipy.optimize.root(method="hybr")`` (relative step); its default is 1.5e-8."""


# --------------------------------------------------------------------------------------------
# Infrastructure: configuration, results, registry, timing, printing
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class Config:
    """Options shared by all sections (see ``--help``)."""

    n: int
    n_loop: int
    repeats: int
    big: int
    seed: int
    ea_over_wl_max: float
    n_poses: int = 1000
    n_slsqp: int = 20
    n_slsqp_failed: int = 5
    n_loads: int = 200
    n_moorpy: int = 10


@dataclass(frozen=True, kw_only=True)
class Row:
    """One timed method of a section.

    Attributes
    ----------
    method : str
        What was timed.
    solves : int
        Solves per timed run.
    seconds : float or None
        Median wall time of one run [s]; None if the method is unavailable.
    failures : int
        Solves the method itself reported as failed (or returned non-finite).
    max_rel_diff : float or None
        Largest relative disagreement with the section's reference over the cases both solved
        (catenary: ``max(|dFx|, |dFz|) / tension``; statics: ``max |d tau_B| / tau_B``); None
        if not compared.
    note : str
        Free text (why unavailable, what the reference was, ...).
    """

    method: str
    solves: int
    seconds: float | None
    failures: int = 0
    max_rel_diff: float | None = None
    note: str = ""

    @property
    def us_per_solve(self) -> float | None:
        """Median time per solve [µs]."""
        return None if self.seconds is None else 1e6 * self.seconds / self.solves


@dataclass(kw_only=True)
class SectionResult:
    """Output of one section: rows, the baseline method name and free notes."""

    title: str
    rows: list[Row]
    baseline: str
    notes: list[str] = field(default_factory=list)


Section = Callable[[Config], SectionResult | list[SectionResult]]
SECTIONS: dict[str, Section] = {}


def section(name: str) -> Callable[[Section], Section]:
    """Register a benchmark section under ``name`` (run in registration order)."""

    def register(func: Section) -> Section:
        SECTIONS[name] = func
        return func

    return register


@contextmanager
def _gc_off() -> Iterator[None]:
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def median_time(
    func: Callable[[], T], repeats: int, *, times: list[float] | None = None
) -> tuple[float, T]:
    """Median wall time of ``func()`` over ``repeats`` runs after one warm-up run.

    Parameters
    ----------
    func : callable
        The work to time, without arguments.
    repeats : int
        Number of timed runs (>= 1).
    times : list of float, optional
        Receives the time of every timed run [s] (e.g. for the best of them).

    Returns
    -------
    seconds : float
        Median time of one run [s].
    result
        The return value of the warm-up run.
    """
    result = func()
    runs: list[float] = [] if times is None else times
    start = len(runs)
    with _gc_off():
        for _ in range(repeats):
            t0 = time.perf_counter()
            func()
            runs.append(time.perf_counter() - t0)
    return statistics.median(runs[start:]), result


def _fmt(value: float | None, spec: str) -> str:
    return "n/a" if value is None or not math.isfinite(value) else format(value, spec)


def print_section(result: SectionResult) -> None:
    """Print a section's table: µs/solve, ratio to the baseline, failures, disagreement."""
    base = next((r for r in result.rows if r.method == result.baseline), None)
    base_us = None if base is None else base.us_per_solve
    print(f"\n== {result.title} ==")
    header = (
        f"{'method':<50} {'solves':>8} {'total [s]':>10} {'µs/solve':>11} "
        f"{'x baseline':>10} {'failed':>6} {'max rel diff':>12}"
    )
    print(header)
    print("-" * len(header))
    for row in result.rows:
        us = row.us_per_solve
        ratio = None if us is None or not base_us else us / base_us
        print(
            f"{row.method:<50} {row.solves:>8d} {_fmt(row.seconds, '10.4f'):>10} "
            f"{_fmt(us, '11.3f'):>11} {_fmt(ratio, '10.1f'):>10} {row.failures:>6d} "
            f"{_fmt(row.max_rel_diff, '12.2e'):>12}" + (f"  {row.note}" if row.note else "")
        )
    for note in result.notes:
        print(f"  * {note}")


# --------------------------------------------------------------------------------------------
# Cases and the implementations compared
# --------------------------------------------------------------------------------------------


def random_cases(n: int, seed: int, ea_over_wl_max: float) -> dict[str, FloatArray]:
    """Random fully suspended single-cable cases over CDPR ranges.

    Same distribution as tests/test_catenary_moorpy.py: chord 0.5-50 m, elevation of B over A
    uniform in [-80, 80] deg, w 1e-3-50 N/m, half taut (strain 1e-6-1e-2), half sagging
    (L0/chord - 1 in 1e-4-0.2), EA 1e3-1e8 N capped at ``ea_over_wl_max * w * L0`` (beyond
    ~2e6 MoorPy's direct formulas lose more than 1e-9 of the force in f64). Log-uniform except
    the angle.

    Parameters
    ----------
    n : int
        Number of cases.
    seed : int
        Seed of ``numpy.random.default_rng``.
    ea_over_wl_max : float
        Cap on EA / (w L0); ``inf`` draws EA over its whole range.

    Returns
    -------
    dict of str to numpy.ndarray
        Arrays of shape (n,): ``x``, ``z``, ``l0`` [m], ``weight`` [N/m], ``ea`` [N].
    """
    rng = np.random.default_rng(seed)

    def log_uniform(lo: float | FloatArray, hi: float | FloatArray) -> FloatArray:
        return np.exp(rng.uniform(np.log(lo), np.log(hi), n))

    chord = log_uniform(0.5, 50.0)
    elevation = np.radians(rng.uniform(-80.0, 80.0, n))
    weight = log_uniform(1e-3, 50.0)
    taut = rng.random(n) < 0.5
    strain = log_uniform(1e-6, 1e-2)
    slack = log_uniform(1e-4, 0.2)
    l0 = np.where(taut, chord / (1.0 + strain), chord * (1.0 + slack))
    ea_hi = np.clip(ea_over_wl_max * weight * l0, 1e3 * (1.0 + 1e-12), 1e8)
    ea = log_uniform(1e3, ea_hi)
    return {
        "x": chord * np.cos(elevation),
        "z": chord * np.sin(elevation),
        "l0": l0,
        "weight": weight,
        "ea": ea,
    }


def _subset(cases: dict[str, FloatArray], n: int) -> list[tuple[float, float, float, float, float]]:
    x, z, l0, w, ea = (cases[k] for k in ("x", "z", "l0", "weight", "ea"))
    return [(float(x[i]), float(z[i]), float(l0[i]), float(w[i]), float(ea[i])) for i in range(n)]


def straight_cable_start(
    x: float, z: float, l0: float, weight: float, ea: float
) -> tuple[float, float]:
    """Straight elastic cable start of physics.md §2.7, as ``(Fx, Fz)`` at B [N]."""
    chord = math.hypot(x, z)
    tau0 = max(ea * (chord / l0 - 1.0), weight * l0)
    return tau0 * x / chord, tau0 * z / chord + 0.5 * weight * l0


def moorpy_solve(
    catenary: Callable[..., Any],
    case: tuple[float, float, float, float, float],
    tol: float | None,
) -> tuple[float, float]:
    """Inverse solve with MoorPy's ``catenary``, as in tests/test_catenary_moorpy.py.

    No seabed (``CB`` = minus a depth out of reach); cold start, then one retry from the
    straight-cable start; only ``ProfileType == 1`` with a converged Newton run is accepted
    (MoorPy's -1/-2 "last resort" fallbacks are not solutions). ``(Fx, Fz) = -(fBH, fBV)``.

    Parameters
    ----------
    catenary : callable
        ``moorpy.Catenary.catenary``.
    case : tuple of float
        ``(x, z, l0, weight, ea)``.
    tol : float or None
        MoorPy ``Tol`` [m]; None for ``MOORPY_TOL_PER_M * max(l0, 1 m)``.

    Returns
    -------
    tuple of float
        ``(Fx, Fz)`` at B [N], NaN if MoorPy did not converge.
    """
    x, z, l0, weight, ea = case
    if tol is None:
        tol = MOORPY_TOL_PER_M * max(l0, 1.0)
    depth = 1e3 * (l0 + math.hypot(x, z)) + 1e3
    fx0, fz0 = straight_cable_start(x, z, l0, weight, ea)
    warm = (fx0, fz0) if z >= 0.0 else (fx0, weight * l0 - fz0)
    for hf0, vf0 in ((0.0, 0.0), warm):
        try:
            _, _, fbh, fbv, info = catenary(
                x, z, l0, ea, weight, CB=-depth, Tol=tol, MaxIter=100, HF0=hf0, VF0=vf0
            )
        except Exception:  # MoorPy raises CatenaryError (and others) when it gives up
            continue
        newton = info.get("catenary", {})
        if (
            info["ProfileType"] == 1
            and newton.get("success", False)
            and float(np.max(np.abs(newton["err"]))) < tol
        ):
            return -float(fbh), -float(fbv)
    return math.nan, math.nan


def scipy_solve(
    root: Callable[..., Any], case: tuple[float, float, float, float, float]
) -> tuple[float, float]:
    """Inverse solve with ``scipy.optimize.root`` (hybr) on the direct formulas of §2.2.

    Parameters
    ----------
    root : callable
        ``scipy.optimize.root``.
    case : tuple of float
        ``(x, z, l0, weight, ea)``.

    Returns
    -------
    tuple of float
        ``(Fx, Fz)`` at B [N], NaN if SciPy reports failure.
    """
    x, z, l0, w, ea = case

    def residual(f: FloatArray) -> list[float]:
        fx, fz = float(f[0]), float(f[1])
        fa = fz - w * l0
        if fx <= 0.0:
            return [math.inf, math.inf]
        xb = fx * l0 / ea + fx / w * (math.asinh(fz / fx) - math.asinh(fa / fx))
        zb = fz * l0 / ea - w * l0 * l0 / (2.0 * ea) + (math.hypot(fx, fz) - math.hypot(fx, fa)) / w
        return [xb - x, zb - z]

    sol = root(residual, straight_cable_start(*case), method="hybr", options={"xtol": SCIPY_XTOL})
    if not sol.success:
        return math.nan, math.nan
    return float(sol.x[0]), float(sol.x[1])


def _import_cdpr_catenary() -> tuple[Any, str]:
    try:
        import cdpr_fast.catenary as cat
    except ImportError as exc:
        return None, f"cdpr_fast.catenary not importable ({exc})"
    return cat, ""


def _cdpr_error() -> type[Exception]:
    """Return the base class of the exceptions a failed scalar cdpr_fast call raises."""
    import cdpr_fast

    error: type[Exception] = getattr(cdpr_fast, "CdprError", Exception)
    return error


def _import_moorpy() -> tuple[Any, str]:
    try:
        from moorpy.Catenary import catenary
    except ImportError as exc:
        return None, f"moorpy not importable ({exc})"
    return catenary, ""


def _refuse_breakpoint(*args: Any, **kwargs: Any) -> None:
    raise RuntimeError("MoorPy reached a breakpoint()")


def max_rel_diff(
    fx: FloatArray, fz: FloatArray, fx_ref: FloatArray, fz_ref: FloatArray
) -> tuple[float | None, int]:
    """Largest ``max(|dFx|, |dFz|) / |F_ref|`` over the cases both solved, and their count."""
    both = np.isfinite(fx) & np.isfinite(fz) & np.isfinite(fx_ref) & np.isfinite(fz_ref)
    if not both.any():
        return None, 0
    err = np.maximum(np.abs(fx - fx_ref), np.abs(fz - fz_ref)) / np.hypot(fx_ref, fz_ref)
    return float(err[both].max()), int(both.sum())


# --------------------------------------------------------------------------------------------
# Robot statics: random poses, the SciPy SLSQP inverse, the MoorPy forward model
# --------------------------------------------------------------------------------------------

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
"""The example robot files (``r8.toml``, ``cogiro.toml``)."""

SLSQP_FTOL = 1e-11
"""``ftol`` of SLSQP on the objective normalised to ~1 (``sum (tau_B / F_s)^2``). Tighter values
(1e-12, 1e-13) are never met: SLSQP then runs to ``maxiter`` on almost every pose."""

SLSQP_MAXITER = 500
SLSQP_FEASIBLE_TOL = 1e-8
"""A SLSQP result counts as solved only if it reports success and meets every scaled constraint
(end-point errors as forces, wrench over the weight, tension bounds over F_s^2) to this."""

MOORPY_EQ_TOL = 1e-11
"""``tol`` of MoorPy's ``solveEquilibrium`` [m]; see tests/test_statics_moorpy.py (1e-10 stops
~3e-11 rad short, ~1e-8 in tension; 1e-12 is 10-40x slower; 1e-13 falls back silently)."""

MOORPY_DEPTH = 1e4
"""Water depth of the MoorPy model [m]: the seabed far below every cable."""


def _load_robot(name: str) -> tuple[Any, str]:
    """Return ``(Robot, "")`` for ``examples/<name>.toml``, or ``(None, why)``."""
    try:
        from cdpr_fast.robot import Robot
    except ImportError as exc:
        return None, f"cdpr_fast.robot not importable ({exc})"
    return Robot.from_toml(EXAMPLES / f"{name}.toml"), ""


def random_poses(robot: Any, n: int, seed: int) -> FloatArray:
    """Random poses inside the frame of a suspended robot.

    Positions uniform in the central half of the exit points' bounding box horizontally and
    between 10 % and 80 % of the mean exit-point height; rotation vectors uniform in
    ``[-0.05, 0.05]`` rad per component. Feasibility is not guaranteed.

    Parameters
    ----------
    robot : cdpr_fast.robot.Robot
    n : int
        Number of poses.
    seed : int
        Seed of ``numpy.random.default_rng``.

    Returns
    -------
    numpy.ndarray, shape (n, 6)
        ``[x, y, z, rx, ry, rz]`` [m, rad].
    """
    rng = np.random.default_rng(seed)
    a = np.asarray(robot.exit_points)
    lo, hi = a.min(axis=0), a.max(axis=0)
    centre, half = 0.5 * (lo[:2] + hi[:2]), 0.5 * (hi[:2] - lo[:2])
    top = float(a[:, 2].mean())
    xy = centre + 0.5 * half * rng.uniform(-1.0, 1.0, (n, 2))
    z = rng.uniform(0.1 * top, 0.8 * top, n)
    rot = rng.uniform(-0.05, 0.05, (n, 3))
    return np.column_stack([xy, z, rot])


def _asinh_difference(a: FloatArray, delta: FloatArray) -> FloatArray:
    """``asinh(a) - asinh(a - delta)`` without cancellation (physics.md §2.3), ``delta > 0``."""
    b = a - delta
    aa, bb = np.abs(a), np.abs(b)
    same_sign = delta * (aa + bb) / (aa * np.sqrt(1.0 + b * b) + bb * np.sqrt(1.0 + a * a))
    return np.where(a * b > 0.0, np.arcsinh(same_sign), np.arcsinh(a) - np.arcsinh(b))


def elastic_catenary(
    fx: FloatArray, fz: FloatArray, l0: FloatArray, w: FloatArray, ea: FloatArray
) -> dict[str, FloatArray]:
    """End point of B, its flexibility and length sensitivity for the force at B (physics.md §2).

    Parameters
    ----------
    fx, fz : numpy.ndarray
        Force of the platform on the cable at B, horizontal (> 0) and vertical [N].
    l0, w, ea : numpy.ndarray
        Unstrained length [m], weight per unstrained length (> 0) [N/m], EA [N].

    Returns
    -------
    dict of str to numpy.ndarray
        ``x, z`` (B relative to A in the cable plane [m]), ``cxx, cxz, czz`` (flexibility
        [m/N]), ``dx_dl0, dz_dl0`` and the tensions ``tau_b, tau_a`` [N].
    """
    fa = fz - w * l0
    tau_b, tau_a = np.hypot(fx, fz), np.hypot(fx, fa)
    p = _asinh_difference(fz / fx, w * l0 / fx) / w
    g_same = l0 * fx**2 * (fz + fa) / (tau_a * tau_b * (fz * tau_a + fa * tau_b))
    g_direct = (fz / tau_b - fa / tau_a) / w
    g = np.where(fz * fa > 0.0, g_same, g_direct)
    sens = (1.0 + tau_a / ea) / tau_a
    return {
        "x": fx * l0 / ea + fx * p,
        "z": fz * l0 / ea - w * l0**2 / (2.0 * ea) + l0 * (fz + fa) / (tau_b + tau_a),
        "cxx": l0 / ea + p - g,
        "cxz": -fx * l0 * (fz + fa) / (tau_a * tau_b * (tau_a + tau_b)),
        "czz": l0 / ea + g,
        "dx_dl0": sens * fx,
        "dz_dl0": sens * fa,
        "tau_b": tau_b,
        "tau_a": tau_a,
    }


@dataclass(frozen=True, kw_only=True)
class SlsqpSolution:
    """Result of :meth:`SlsqpInverse.solve` (tensions and lengths NaN unless ``solved``)."""

    tensions: FloatArray
    tensions_exit: FloatArray
    unstrained_lengths: FloatArray
    success: bool
    feasible: bool
    nit: int
    max_violation: float
    max_length_ratio: float

    @property
    def solved(self) -> bool:
        """SLSQP reported success and every constraint holds to ``SLSQP_FEASIBLE_TOL``."""
        return self.success and self.feasible


class SlsqpInverse:
    """Sag-aware inverse statics of one pose with ``scipy.optimize.minimize(method="SLSQP")``.

    The problem of physics.md §3.2, written directly: variables ``(Fx_i, Fz_i, L0_i)`` (scaled by
    ``F_s`` = platform weight / m and by the chords); objective ``sum tau_B,i^2``; equalities:
    the Irvine end-point equations of each cable in its vertical plane (§2.2, stable forms of
    §2.3, residuals as forces ``EA/l * error``) and the six wrench equations (§3.1, platform
    weight at the COM, no external load); inequalities ``tau_B >= tension_min`` and
    ``tau_A <= tension_max``; bounds ``Fx > 0``, ``L0 > 0``. Analytic gradients of every
    function (the flexibility and length sensitivity of §2.4), which favours SciPy: with
    finite differences each iteration costs ``3 m + 1`` evaluations more. Start: the straight
    massless cables' minimum-norm tension distribution, clipped to the bounds, with
    ``L0 = l / (1 + tau / EA)`` and forces along the chords.

    Parameters
    ----------
    robot : cdpr_fast.robot.Robot
        A rigid-platform robot (only its data is read).
    pose : array_like, shape (6,)
        ``[x, y, z, rx, ry, rz]`` [m, rad].
    """

    def __init__(self, robot: Any, pose: FloatArray) -> None:
        from scipy.spatial.transform import Rotation

        pose = np.asarray(pose, dtype=float)
        rot = Rotation.from_rotvec(np.array(pose[3:])).as_matrix()
        self.m = m = int(robot.m)
        self.lever = np.asarray(robot.attachments) @ rot.T
        d = pose[:3] + self.lever - np.asarray(robot.exit_points)
        self.x_target = np.hypot(d[:, 0], d[:, 1])
        self.z_target = d[:, 2]
        self.chord = np.linalg.norm(d, axis=1)
        self.u = np.column_stack([d[:, :2] / self.x_target[:, None], np.zeros(m)])
        self.w = np.asarray(robot.weight_per_length, dtype=float)
        self.ea = np.asarray(robot.axial_stiffness, dtype=float)
        self.tau_min = np.asarray(robot.tension_min, dtype=float)
        self.tau_max = np.asarray(robot.tension_max, dtype=float)
        self.has_max = np.isfinite(self.tau_max)
        weight = float(robot.platform.mass * robot.gravity)
        com = rot @ np.asarray(robot.platform.center_of_mass, dtype=float)
        gravity = np.array([0.0, 0.0, -weight])
        self.w_ext = np.concatenate([gravity, np.cross(com, gravity)])
        radius = float(np.max(np.linalg.norm(robot.attachments, axis=1)))
        self.wrench_scale = np.array([weight] * 3 + [weight * radius] * 3)
        self.f_s = weight / m
        self.k_s = self.ea / self.chord
        e_z = np.array([0.0, 0.0, 1.0])
        # Wrench of the cable forces on the platform, f_i = -(Fx_i u_i + Fz_i e_z): W_x Fx + W_z Fz.
        self.w_x = -np.vstack([self.u.T, np.cross(self.lever, self.u).T])
        self.w_z = -np.vstack([np.tile(e_z, (m, 1)).T, np.cross(self.lever, e_z).T])

    def _unpack(self, v: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        m = self.m
        return v[:m] * self.f_s, v[m : 2 * m] * self.f_s, v[2 * m :] * self.chord

    def start(self) -> FloatArray:
        """Scaled start vector from the straight-cable solution."""
        e = np.column_stack([self.u[:, :2] * self.x_target[:, None], self.z_target])
        e /= self.chord[:, None]
        structure = -np.vstack([e.T, np.cross(self.lever, e).T])
        tau = np.linalg.lstsq(structure, -self.w_ext, rcond=None)[0]
        tau = np.clip(tau, self.tau_min, self.tau_max)
        l0 = self.chord / (1.0 + tau / self.ea)
        fx, fz = tau * self.x_target / self.chord, tau * self.z_target / self.chord
        return np.concatenate([fx / self.f_s, fz / self.f_s, l0 / self.chord])

    def objective(self, v: FloatArray) -> float:
        """``sum (tau_B / F_s)^2``."""
        f = v[: 2 * self.m]
        return float(f @ f)

    def objective_grad(self, v: FloatArray) -> FloatArray:
        """Gradient of :meth:`objective`."""
        g = 2.0 * v
        g[2 * self.m :] = 0.0
        return g

    def equalities(self, v: FloatArray) -> FloatArray:
        """End-point errors (as forces, over F_s) and the wrench (over the weight scales)."""
        fx, fz, l0 = self._unpack(v)
        c = elastic_catenary(fx, fz, l0, self.w, self.ea)
        scale = self.k_s / self.f_s
        wrench = (self.w_x @ fx + self.w_z @ fz + self.w_ext) / self.wrench_scale
        return np.concatenate(
            [(c["x"] - self.x_target) * scale, (c["z"] - self.z_target) * scale, wrench]
        )

    def equalities_jac(self, v: FloatArray) -> FloatArray:
        """Jacobian of :meth:`equalities` (analytic, physics.md §2.4)."""
        m = self.m
        fx, fz, l0 = self._unpack(v)
        c = elastic_catenary(fx, fz, l0, self.w, self.ea)
        i = np.arange(m)
        k = self.k_s
        jac = np.zeros((2 * m + 6, 3 * m))
        jac[i, i], jac[i, m + i] = c["cxx"] * k, c["cxz"] * k
        jac[m + i, i], jac[m + i, m + i] = c["cxz"] * k, c["czz"] * k
        jac[i, 2 * m + i] = c["dx_dl0"] * self.chord * k / self.f_s
        jac[m + i, 2 * m + i] = c["dz_dl0"] * self.chord * k / self.f_s
        jac[2 * m :, :m] = self.w_x * self.f_s / self.wrench_scale[:, None]
        jac[2 * m :, m : 2 * m] = self.w_z * self.f_s / self.wrench_scale[:, None]
        return jac

    def inequalities(self, v: FloatArray) -> FloatArray:
        """``(tau_B^2 - tau_min^2) / F_s^2 >= 0`` and ``(tau_max^2 - tau_A^2) / F_s^2 >= 0``."""
        fx, fz, l0 = self._unpack(v)
        fa = fz - self.w * l0
        lower = (fx**2 + fz**2 - self.tau_min**2) / self.f_s**2
        upper = (self.tau_max**2 - fx**2 - fa**2) / self.f_s**2
        return np.concatenate([lower, upper[self.has_max]])

    def inequalities_jac(self, v: FloatArray) -> FloatArray:
        """Jacobian of :meth:`inequalities`."""
        m = self.m
        fx, fz, l0 = self._unpack(v)
        fa = fz - self.w * l0
        i = np.arange(m)
        lower = np.zeros((m, 3 * m))
        lower[i, i], lower[i, m + i] = 2.0 * fx / self.f_s, 2.0 * fz / self.f_s
        upper = np.zeros((m, 3 * m))
        upper[i, i], upper[i, m + i] = -2.0 * fx / self.f_s, -2.0 * fa / self.f_s
        upper[i, 2 * m + i] = 2.0 * fa * self.w * self.chord / self.f_s**2
        return np.vstack([lower, upper[self.has_max]])

    def solve(self, minimize: Callable[..., Any], maxiter: int = SLSQP_MAXITER) -> SlsqpSolution:
        """Run SLSQP from :meth:`start`.

        Parameters
        ----------
        minimize : callable
            ``scipy.optimize.minimize``.
        maxiter : int, optional
            SLSQP iteration limit.

        Returns
        -------
        SlsqpSolution
        """
        m = self.m
        lower = np.concatenate([np.full(m, 1e-9), np.full(m, -np.inf), np.full(m, 1e-6)])
        bounds = [(lo if np.isfinite(lo) else None, None) for lo in lower]
        constraints = [
            {"type": "eq", "fun": self.equalities, "jac": self.equalities_jac},
            {"type": "ineq", "fun": self.inequalities, "jac": self.inequalities_jac},
        ]
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)
            sol = minimize(
                self.objective,
                self.start(),
                jac=self.objective_grad,
                method="SLSQP",
                bounds=bounds,
                constraints=constraints,
                options={"ftol": SLSQP_FTOL, "maxiter": maxiter},
            )
            violation = max(
                float(np.max(np.abs(self.equalities(sol.x)))),
                float(-np.min(self.inequalities(sol.x))),
            )
            fx, fz, l0 = self._unpack(sol.x)
            c = elastic_catenary(fx, fz, l0, self.w, self.ea)
        feasible = bool(np.isfinite(violation) and violation <= SLSQP_FEASIBLE_TOL)
        return SlsqpSolution(
            tensions=c["tau_b"],
            tensions_exit=c["tau_a"],
            unstrained_lengths=l0,
            success=bool(sol.success),
            feasible=feasible,
            nit=int(sol.nit),
            max_violation=violation,
            max_length_ratio=float(np.max(l0 / self.chord)),
        )


@dataclass(frozen=True, kw_only=True)
class MoorPyForward:
    """MoorPy's equilibrium of one load case in cdpr_fast's conventions (NaN if it failed)."""

    position: FloatArray
    rotation: FloatArray
    tensions: FloatArray
    ok: bool
    note: str = ""


def moorpy_forward(
    moorpy: Any, robot: Any, l0: FloatArray, added_mass: float, wrench: FloatArray
) -> MoorPyForward:
    """Build the robot as a MoorPy system and solve its equilibrium (forward statics).

    The model of tests/test_statics_moorpy.py (see its docstring): ``System(depth=1e4, rho=0,
    g)``, one free Body at the home pose with the platform mass (plus ``added_mass``) at its COM,
    no volume and ``f6Ext = wrench``; fixed Points at the exit points, body Points at the
    attachments, one Line per cable with line type ``{m: rho, d_vol: 0, EA}`` and unstretched
    length ``l0``. ``solveEquilibrium(tol=MOORPY_EQ_TOL)``; the result counts only if every
    line ends on ProfileType 1 (no silent fallback). MoorPy's ``(roll, pitch, yaw)`` are SciPy's
    extrinsic ``"xyz"`` Euler angles.

    Parameters
    ----------
    moorpy : module
        The ``moorpy`` package.
    robot : cdpr_fast.robot.Robot
    l0 : numpy.ndarray, shape (m,)
        Unstrained lengths [m].
    added_mass : float
        Mass added at the COM [kg].
    wrench : numpy.ndarray, shape (6,)
        External force [N] and moment about the reference point [N m], world frame.

    Returns
    -------
    MoorPyForward
    """
    from scipy.spatial.transform import Rotation

    home = np.concatenate([robot.home_pose.position, robot.home_pose.rotation])
    system = moorpy.System(depth=MOORPY_DEPTH, rho=0.0, g=float(robot.gravity))
    body = system.addBody(
        0,
        home,
        m=float(robot.platform.mass + added_mass),
        v=0.0,
        rCG=np.array(robot.platform.center_of_mass, dtype=float),
        f6Ext=np.array(wrench, dtype=float),
    )
    for i in range(robot.m):
        name = f"cable{i}"
        system.lineTypes[name] = {
            "name": name,
            "m": float(robot.linear_density[i]),
            "d_vol": 0.0,
            "w": float(robot.weight_per_length[i]),
            "EA": float(robot.axial_stiffness[i]),
        }
        a = system.addPoint(1, np.array(robot.exit_points[i], dtype=float))
        b = system.addPoint(1, np.array(robot.attachments[i], dtype=float), body=body.number)
        system.addLine(float(l0[i]), name, pointA=a.number, pointB=b.number)
    nan = np.full(robot.m, math.nan)
    saved_hook = sys.breakpointhook
    sys.breakpointhook = _refuse_breakpoint
    try:
        system.initialize()
        system.solveEquilibrium(tol=MOORPY_EQ_TOL, maxIter=200)
    except Exception as exc:  # MoorPy's SolveError, LineError, CatenaryError, ...
        return MoorPyForward(
            position=nan[:3], rotation=nan[:3], tensions=nan, ok=False, note=str(exc)[:80]
        )
    finally:
        sys.breakpointhook = saved_hook
    types = [line.info.get("ProfileType") for line in system.lineList]
    if any(t != 1 for t in types):
        return MoorPyForward(
            position=nan[:3], rotation=nan[:3], tensions=nan, ok=False, note=f"profiles {types}"
        )
    return MoorPyForward(
        position=np.array(body.r6[:3]),
        rotation=Rotation.from_euler("xyz", np.array(body.r6[3:])).as_rotvec(),
        tensions=np.array([line.TB for line in system.lineList]),
        ok=True,
    )


def _status_name(code: int) -> str:
    """Name of a cdpr_fast batch status code (``"ok"``, ``"slack cable"``, ...)."""
    try:
        from cdpr_fast.errors import STATUS_MESSAGES
    except ImportError:
        return f"status {code}"
    return STATUS_MESSAGES.get(code, f"status {code}")


def _status_counts(status: npt.NDArray[np.int32]) -> str:
    """``"ok 211, slack cable 421, ..."`` for a batch's status array."""
    codes, counts = np.unique(status, return_counts=True)
    return ", ".join(f"{_status_name(int(c))} {int(k)}" for c, k in zip(codes, counts, strict=True))


def _quiet_batch(func: Callable[[], T]) -> Callable[[], T]:
    """``func`` with the batch-failure warnings of cdpr_fast silenced (statuses are counted)."""

    def run() -> T:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return func()

    return run


# --------------------------------------------------------------------------------------------
# Sections
# --------------------------------------------------------------------------------------------


@section("catenary")
def bench_catenary(cfg: Config) -> SectionResult:
    """Inverse single-cable solves: cdpr_fast batch/scalar vs MoorPy vs SciPy."""
    cases = random_cases(cfg.n, cfg.seed, cfg.ea_over_wl_max)
    n_loop = min(cfg.n_loop, cfg.n)
    loop_cases = _subset(cases, n_loop)
    rows: list[Row] = []
    notes: list[str] = [
        f"{cfg.n} cases (batch), loops on the first {n_loop}; EA <= {cfg.ea_over_wl_max:g} w L0; "
        f"seed {cfg.seed}; {cfg.repeats} timed runs each, median",
    ]
    results: dict[str, tuple[FloatArray, FloatArray]] = {}  # on the loop subset

    def finish(
        method: str, seconds: float | None, solves: int, fx: FloatArray, fz: FloatArray, note: str
    ) -> None:
        failures = int((~(np.isfinite(fx) & np.isfinite(fz))).sum())
        results[method] = (fx[:n_loop], fz[:n_loop])
        rows.append(
            Row(method=method, solves=solves, seconds=seconds, failures=failures, note=note)
        )

    cat, why = _import_cdpr_catenary()
    batch_name = "cdpr_fast cat.solve, batch (arrays)"
    scalar_name = "cdpr_fast cat.solve, scalar calls (Python loop)"
    if cat is None:
        rows.append(Row(method=batch_name, solves=cfg.n, seconds=None, note=why))
        rows.append(Row(method=scalar_name, solves=n_loop, seconds=None, note=why))
    else:
        args = tuple(cases[k] for k in ("x", "z", "l0", "weight", "ea"))
        seconds, res = median_time(lambda: cat.solve(*args), cfg.repeats)
        ok = np.asarray(res.success, dtype=bool)
        fx = np.where(ok, np.asarray(res.fx, dtype=float), np.nan)
        fz = np.where(ok, np.asarray(res.fz, dtype=float), np.nan)
        iters = np.asarray(res.iterations)
        finish(batch_name, seconds, cfg.n, fx, fz, f"iterations median {np.median(iters):g}")

        cdpr_error = _cdpr_error()

        def scalar_loop() -> tuple[FloatArray, FloatArray]:
            out = np.empty((n_loop, 2))
            for i, case in enumerate(loop_cases):
                try:  # a scalar call raises on failure (ConvergenceError, ...)
                    r = cat.solve(*case)
                except cdpr_error:
                    out[i] = math.nan
                else:
                    out[i] = (float(r.fx), float(r.fz))
            return out[:, 0], out[:, 1]

        seconds, (fx_s, fz_s) = median_time(scalar_loop, cfg.repeats)
        finish(scalar_name, seconds, n_loop, fx_s, fz_s, "")

    catenary, why = _import_moorpy()
    for label, tol in (("tight Tol=1e-13*L0", None), ("default Tol=1e-6", 1e-6)):
        name = f"MoorPy catenary ({label})"
        if catenary is None:
            rows.append(Row(method=name, solves=n_loop, seconds=None, note=why))
            continue

        def moorpy_loop(tol: float | None = tol) -> tuple[FloatArray, FloatArray]:
            out = np.array([moorpy_solve(catenary, case, tol) for case in loop_cases])
            return out[:, 0], out[:, 1]

        saved_hook = sys.breakpointhook
        sys.breakpointhook = _refuse_breakpoint
        try:
            seconds, (fx_m, fz_m) = median_time(moorpy_loop, cfg.repeats)
        finally:
            sys.breakpointhook = saved_hook
        finish(name, seconds, n_loop, fx_m, fz_m, "")

    try:
        from scipy.optimize import root
    except ImportError as exc:
        rows.append(Row(method="scipy.optimize.root", solves=n_loop, seconds=None, note=str(exc)))
    else:

        def scipy_loop() -> tuple[FloatArray, FloatArray]:
            with warnings.catch_warnings(), np.errstate(all="ignore"):
                warnings.simplefilter("ignore", RuntimeWarning)
                out = np.array([scipy_solve(root, case) for case in loop_cases])
            return out[:, 0], out[:, 1]

        seconds, (fx_p, fz_p) = median_time(scipy_loop, cfg.repeats)
        finish(f"scipy.optimize.root hybr (xtol={SCIPY_XTOL:g})", seconds, n_loop, fx_p, fz_p, "")

    # Disagreement with the reference: cdpr_fast batch if available, else tight MoorPy.
    ref_name = next((r.method for r in rows if r.seconds is not None and r.method in results), "")
    if ref_name:
        fx_ref, fz_ref = results[ref_name]
        for i, row in enumerate(rows):
            if row.method in results and row.method != ref_name:
                diff, count = max_rel_diff(*results[row.method], fx_ref, fz_ref)
                rows[i] = Row(
                    method=row.method,
                    solves=row.solves,
                    seconds=row.seconds,
                    failures=row.failures,
                    max_rel_diff=diff,
                    note=(row.note + " " if row.note else "") + f"({count} compared)",
                )
        notes.append(
            f"max rel diff = max over the loop cases of max(|dFx|, |dFz|)/|F| vs '{ref_name}'"
        )
    return SectionResult(
        title="Inverse catenary (one cable)",
        rows=rows,
        baseline=batch_name if cat is not None else ref_name,
        notes=notes,
    )


@section("catenary_big")
def bench_catenary_big(cfg: Config) -> SectionResult:
    """``--big`` inverse solves through a single batch call of cdpr_fast."""
    name = f"cdpr_fast cat.solve, one batch of {cfg.big:g}"
    cat, why = _import_cdpr_catenary()
    if cat is None:
        rows = [Row(method=name, solves=cfg.big, seconds=None, note=why)]
        return SectionResult(title="Inverse catenary, big batch", rows=rows, baseline=name)
    cases = random_cases(cfg.big, cfg.seed + 1, cfg.ea_over_wl_max)
    args = tuple(cases[k] for k in ("x", "z", "l0", "weight", "ea"))
    repeats = max(1, min(cfg.repeats, 3))
    seconds, res = median_time(lambda: cat.solve(*args), repeats)
    failures = int((~np.asarray(res.success, dtype=bool)).sum())
    row = Row(method=name, solves=cfg.big, seconds=seconds, failures=failures)
    notes = [
        f"total {seconds:.3f} s for {cfg.big:g} solves (median of {repeats}); "
        f"{os.cpu_count()} logical CPUs",
    ]
    return SectionResult(
        title="Inverse catenary, big batch", rows=[row], baseline=name, notes=notes
    )


def _timed_batch(
    method: str, func: Callable[[], Any], solves: int, repeats: int, note: str = ""
) -> tuple[Row, Any]:
    """Time a cdpr_fast batch call (its failure warnings silenced) and count failed items."""
    seconds, batch = median_time(_quiet_batch(func), repeats)
    ok = np.asarray(batch.status == 0)
    if not note and ok.any():
        note = f"iterations median {np.median(batch.nit[ok]):g}"
    failures = int((~ok).sum())
    return Row(method=method, solves=solves, seconds=seconds, failures=failures, note=note), batch


def _ratio_note(slow: Row, fast: Row, fast_one_thread: Row, what: str) -> str:
    """``"ratio <slow> / <fast> = 123x per <what> (45x against one thread)"``."""
    us, us_fast, us_one = slow.us_per_solve, fast.us_per_solve, fast_one_thread.us_per_solve
    if not (us and us_fast and us_one):
        return f"ratio {slow.method} / {fast.method}: n/a"
    return (
        f"ratio {slow.method.split(' (')[0]} / cdpr_fast batch = {us / us_fast:.0f}x per {what} "
        f"({us / us_one:.0f}x against one thread)"
    )


def _bench_inverse_robot(cfg: Config, name: str, seed: int) -> SectionResult:
    """Inverse statics of one example robot: cdpr_fast batch vs SciPy SLSQP."""
    title = f"Inverse statics, sag-aware ({name})"
    base = "cdpr_fast inverse_statics_batch (solved poses)"
    robot, why = _load_robot(name)
    if robot is None:
        row = Row(method=base, solves=0, seconds=None, note=why)
        return SectionResult(title=title, rows=[row], baseline=base)
    from cdpr_fast import statics

    poses = random_poses(robot, cfg.n_poses, seed)
    row_all, batch_all = _timed_batch(
        "cdpr_fast inverse_statics_batch (all poses)",
        lambda: statics.inverse_statics_batch(robot, poses),
        cfg.n_poses,
        cfg.repeats,
    )
    rows = [row_all]
    notes = [
        f"{cfg.n_poses} random poses (seed {seed}): {_status_counts(batch_all.status)}",
        f"{os.cpu_count()} logical CPUs; cdpr_fast timings median of {cfg.repeats} runs",
    ]
    solved = poses[batch_all.status == 0]
    if len(solved) == 0:
        return SectionResult(title=title, rows=rows, baseline=row_all.method, notes=notes)
    row_base, batch = _timed_batch(
        base, lambda: statics.inverse_statics_batch(robot, solved), len(solved), cfg.repeats
    )
    row_one, _ = _timed_batch(
        "cdpr_fast inverse_statics_batch, 1 thread (solved)",
        lambda: statics.inverse_statics_batch(robot, solved, parallel=False),
        len(solved),
        cfg.repeats,
    )
    row_spring, _ = _timed_batch(
        "cdpr_fast inverse_statics_batch, spring (all poses)",
        lambda: statics.inverse_statics_batch(robot, poses, model="spring"),
        cfg.n_poses,
        cfg.repeats,
        note="straight massless cables, for scale",
    )
    rows += [row_base, row_one, row_spring]

    try:
        from scipy.optimize import minimize
    except ImportError as exc:
        rows.append(Row(method="scipy SLSQP", solves=0, seconds=None, note=str(exc)))
        return SectionResult(title=title, rows=rows, baseline=base, notes=notes)
    n_sub = min(cfg.n_slsqp, len(solved))
    slow_repeats = max(1, min(cfg.repeats, 3))

    def slsqp_loop() -> list[SlsqpSolution]:
        return [SlsqpInverse(robot, pose).solve(minimize) for pose in solved[:n_sub]]

    seconds, sols = median_time(slsqp_loop, slow_repeats)
    good = np.array([s.solved for s in sols])
    diff, note = None, f"iterations median {np.median([s.nit for s in sols]):g}"
    if good.any():
        tau = np.array([s.tensions for s in sols])[good]
        l0 = np.array([s.unstrained_lengths for s in sols])[good]
        ref_tau = batch.tensions[:n_sub][good]
        diff = float(np.max(np.abs(tau - ref_tau) / ref_tau))
        dl0 = float(np.max(np.abs(l0 - batch.unstrained_lengths[:n_sub][good])))
        note += f"; max |dL0| {dl0:.1e} m"
    row_slsqp = Row(
        method=f"scipy SLSQP, analytic gradients (ftol={SLSQP_FTOL:g})",
        solves=n_sub,
        seconds=seconds,
        failures=int((~good).sum()),
        max_rel_diff=diff,
        note=note,
    )
    rows.append(row_slsqp)
    notes += [
        _ratio_note(row_slsqp, row_base, row_one, "pose")
        + f"; SLSQP on the first {n_sub} solved poses, median of {slow_repeats} runs",
        "max rel diff = max over poses and cables of |tau_B - tau_B,cdpr| / tau_B,cdpr",
    ]

    unsolved = np.flatnonzero(np.isin(batch_all.status, (2, 3)))[: cfg.n_slsqp_failed]
    if unsolved.size:
        parts = []
        for k in unsolved:
            t = SlsqpInverse(robot, poses[k]).solve(minimize)
            found = (
                f"min tau_B {float(np.min(t.tensions)):.3g} N, "
                f"max L0/chord {t.max_length_ratio:.3g}"
                if t.solved
                else f"not solved ({t.nit} iterations)"
            )
            parts.append(f"pose {k} ({_status_name(int(batch_all.status[k]))}): {found}")
        notes.append("SLSQP once on poses cdpr_fast did not solve: " + "; ".join(parts))
    return SectionResult(title=title, rows=rows, baseline=base, notes=notes)


@section("inverse_statics")
def bench_inverse_statics(cfg: Config) -> list[SectionResult]:
    """Sag-aware inverse statics of R8 and CoGiRo: cdpr_fast batch vs SciPy SLSQP."""
    return [
        _bench_inverse_robot(cfg, name, cfg.seed + k)
        for k, name in enumerate(("r8", "cogiro"), start=10)
    ]


def random_loads(n: int, seed: int) -> tuple[FloatArray, FloatArray]:
    """Load cases for CoGiRo: even ones an added mass, odd ones an external wrench.

    Added masses uniform in [0, 40] kg; wrenches: horizontal forces uniform in [-50, 50] N,
    vertical in [-100, 50] N, moments in [-10, 10] N m.

    Parameters
    ----------
    n : int
        Number of load cases.
    seed : int
        Seed of ``numpy.random.default_rng``.

    Returns
    -------
    added_masses : numpy.ndarray, shape (n,)
    wrenches : numpy.ndarray, shape (n, 6)
    """
    rng = np.random.default_rng(seed)
    is_mass = np.arange(n) % 2 == 0
    masses = np.where(is_mass, rng.uniform(0.0, 40.0, n), 0.0)
    force = np.column_stack([rng.uniform(-50.0, 50.0, (n, 2)), rng.uniform(-100.0, 50.0, n)])
    moment = rng.uniform(-10.0, 10.0, (n, 3))
    wrenches = np.where(is_mass[:, None], 0.0, np.column_stack([force, moment]))
    return masses, wrenches


@section("forward_statics")
def bench_forward_statics(cfg: Config) -> SectionResult:
    """Forward statics of CoGiRo under many loads: cdpr_fast batch vs MoorPy's equilibrium."""
    title = "Forward statics, sag-aware (CoGiRo, L0 = chords at the home pose)"
    base = "cdpr_fast forward_statics_batch"
    robot, why = _load_robot("cogiro")
    if robot is None:
        row = Row(method=base, solves=0, seconds=None, note=why)
        return SectionResult(title=title, rows=[row], baseline=base)
    from cdpr_fast import statics

    home = robot.home_pose
    l0 = np.linalg.norm(robot.exit_points - home.transform(robot.attachments), axis=1)
    seed = cfg.seed + 20
    masses, wrenches = random_loads(cfg.n_loads, seed)

    def batch_call(parallel: bool) -> Any:
        return statics.forward_statics_batch(
            robot, l0, wrenches=wrenches, added_masses=masses, initial_pose=home, parallel=parallel
        )

    row_base, batch = _timed_batch(base, lambda: batch_call(True), cfg.n_loads, cfg.repeats)
    row_one, _ = _timed_batch(
        f"{base}, 1 thread", lambda: batch_call(False), cfg.n_loads, cfg.repeats
    )
    rows = [row_base, row_one]
    n_sub = min(cfg.n_moorpy, cfg.n_loads)
    cdpr_error = _cdpr_error()

    def scalar_loop() -> int:
        failures = 0
        for k in range(n_sub):
            try:
                statics.forward_statics(
                    robot, l0, wrench=wrenches[k], added_mass=masses[k], initial_pose=home
                )
            except cdpr_error:
                failures += 1
        return failures

    seconds, failures = median_time(scalar_loop, cfg.repeats)
    rows.append(
        Row(
            method="cdpr_fast forward_statics, scalar calls (loop)",
            solves=n_sub,
            seconds=seconds,
            failures=failures,
        )
    )
    notes = [
        f"{cfg.n_loads} load cases (seed {seed}), alternating added masses 0-40 kg and "
        f"wrenches (|F_x|, |F_y| <= 50 N, F_z in [-100, 50] N, |M_k| <= 10 N m); "
        f"statuses: {_status_counts(batch.status)}",
        f"{os.cpu_count()} logical CPUs; cdpr_fast timings median of {cfg.repeats} runs",
    ]
    try:
        import moorpy
    except ImportError as exc:
        rows.append(
            Row(method="MoorPy solveEquilibrium", solves=n_sub, seconds=None, note=str(exc))
        )
        return SectionResult(title=title, rows=rows, baseline=base, notes=notes)
    slow_repeats = max(1, min(cfg.repeats, 3))

    def moorpy_loop() -> list[MoorPyForward]:
        return [moorpy_forward(moorpy, robot, l0, masses[k], wrenches[k]) for k in range(n_sub)]

    seconds, mp = median_time(moorpy_loop, slow_repeats)
    good = np.array([r.ok for r in mp]) & np.asarray(batch.status[:n_sub] == 0)
    diff, note = None, ""
    if good.any():
        tau = np.array([r.tensions for r in mp])[good]
        ref_tau = batch.tensions[:n_sub][good]
        diff = float(np.max(np.abs(tau - ref_tau) / ref_tau))
        poses = batch.poses[:n_sub][good]
        dp = np.max(np.abs(np.array([r.position for r in mp])[good] - poses[:, :3]))
        dr = np.max(np.abs(np.array([r.rotation for r in mp])[good] - poses[:, 3:]))
        note = f"max |dp| {dp:.1e} m, max |drot| {dr:.1e} rad"
    why_failed = sorted({r.note for r in mp if not r.ok})
    if why_failed:
        note += f" MoorPy failures: {why_failed}"
    row_mp = Row(
        method=f"MoorPy solveEquilibrium (tol={MOORPY_EQ_TOL:g})",
        solves=n_sub,
        seconds=seconds,
        failures=sum(not r.ok for r in mp),
        max_rel_diff=diff,
        note=note,
    )
    rows.append(row_mp)
    notes += [
        _ratio_note(row_mp, row_base, row_one, "load case")
        + f"; MoorPy (model built and solved per case) on the first {n_sub} cases, "
        f"median of {slow_repeats} runs",
        "max rel diff = max over cases and cables of |tau_B - tau_B,cdpr| / tau_B,cdpr",
    ]
    return SectionResult(title=title, rows=rows, baseline=base, notes=notes)


# --------------------------------------------------------------------------------------------
# Dynamics: the robot DSM and its Wittrick–Williams search written directly in NumPy
# --------------------------------------------------------------------------------------------

DSM_STATIC_OMEGA_BAR = 1e-6
"""Below this ``|ω̄|`` the cable DSM takes its static form (physics.md §4.3)."""

DSM_MODES = 20
DSM_RTOL = 1e-10
DSM_FRF_HZ = (0.1, 20.0, 10_000)
"""``np.linspace`` arguments of the FRF band and of the per-frequency DSM timings [Hz]."""

DSM_MIN_REPEATS = 15
"""The dsm section's calls take milliseconds: at least this many timed runs each."""

WW_MAX_HALVINGS = 200


def _skew(v: FloatArray) -> FloatArray:
    """``[v]×`` of vectors ``(..., 3)``, shape ``(..., 3, 3)``."""
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    o = np.zeros_like(x)
    rows = [np.stack(r, axis=-1) for r in ((o, -z, y), (z, o, -x), (-y, x, o))]
    return np.stack(rows, axis=-2)


def _rotation_matrix(phi: FloatArray) -> FloatArray:
    """Rotation matrix of a rotation vector (Rodrigues)."""
    angle = float(np.linalg.norm(phi))
    if angle < 1e-12:
        return np.eye(3) + _skew(phi)
    k = _skew(phi / angle)
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


class NumpyDsm:
    """Robot dynamic stiffness of physics.md §4.3–5.2, written directly in NumPy.

    For the benchmark only (the package computes this in Rust): the per-cable chord-frame
    parameters of §4.1 from a catenary statics result (``T = e_c · (F_B − (w L0 / 2) e_z)``
    with ``F_B = −statics.forces[i]``), the undamped 3×3 clamped DSM of §4.3 (static form for
    ``|ω̄| < 1e-6``), the robot DSM ``Σ Gᵢᵀ R_c K_B R_cᵀ Gᵢ + K_geo − ω² M_p`` of §5.1 with
    ``K_geo = −Σ [fᵢ]×[rᵢ]× − [f_g]×[c]×`` (forces on the platform, weight at the COM lever
    ``c = R c_p``) and ``M_p`` about the reference point, the Sturm count as the number of
    negative eigenvalues (``np.linalg.eigvalsh``) and the cable counts ``J0`` of §5.2.
    Everything is vectorised over frequencies and cables. A rigid (6 DOF) platform; an external
    wrench of the statics result is taken at the reference point (no geometric term).

    Parameters
    ----------
    robot : cdpr_fast.robot.Robot
    statics : cdpr_fast.statics.StaticsResult
        A catenary statics solution of ``robot``.
    """

    def __init__(self, robot: Any, statics: Any) -> None:
        if robot.dof != 6:
            raise ValueError("NumpyDsm handles rigid (6 DOF) platforms only")
        rot = _rotation_matrix(np.asarray(statics.pose.rotation, dtype=float))
        lever = np.asarray(robot.attachments, dtype=float) @ rot.T
        chord = np.asarray(statics.pose.position, dtype=float) + lever
        chord = chord - np.asarray(robot.exit_points, dtype=float)
        length = np.linalg.norm(chord, axis=1)
        e_c = chord / length[:, None]
        e_z = np.array([0.0, 0.0, 1.0])
        normal = e_z - e_c[:, 2:3] * e_c  # upward normal in the vertical plane
        vertical = np.linalg.norm(normal, axis=1) < 1e-12  # any normal will do (q = 0)
        normal[vertical] = np.array([1.0, 0.0, 0.0]) - e_c[vertical, :1] * e_c[vertical]
        e_n = normal / np.linalg.norm(normal, axis=1)[:, None]
        e_v = np.cross(e_c, e_n)
        w = np.asarray(robot.weight_per_length, dtype=float)
        l0 = np.asarray(statics.unstrained_lengths, dtype=float)
        ea = np.asarray(robot.axial_stiffness, dtype=float)
        f_b = -np.asarray(statics.forces, dtype=float)
        tension = np.einsum("ij,ij->i", e_c, f_b - (0.5 * w * l0)[:, None] * e_z)
        q = w * np.hypot(e_c[:, 0], e_c[:, 1])
        sag = q * length**2 / (8.0 * tension)
        self.effective_length = length * (1.0 + 8.0 * (sag / length) ** 2)
        self.ql_over_t = q * length / tension
        self.lambda2 = self.ql_over_t**2 * ea * length / (tension * self.effective_length)
        self.tension = tension
        self.chord = length
        self.ea_over_le = ea / self.effective_length
        self.t_over_l = tension / length
        self.wbar_per_omega = length * np.sqrt(np.asarray(robot.linear_density) / tension)
        frame = np.stack([e_c, e_n, e_v], axis=-1)  # R_c, columns e_c, e_n, e_v
        g = np.zeros((robot.m, 3, 6))
        g[:, :, :3] = np.eye(3)
        g[:, :, 3:] = -_skew(lever)
        self.chord_g = np.swapaxes(frame, 1, 2) @ g  # R_cᵀ Gᵢ, (m, 3, 6)
        self.chord_g_t = np.swapaxes(self.chord_g, 1, 2).copy()
        mass = float(robot.platform.mass + statics.added_mass)
        com = rot @ np.asarray(robot.platform.center_of_mass, dtype=float)
        f_g = np.array([0.0, 0.0, -mass * float(robot.gravity)])
        forces = np.asarray(statics.forces, dtype=float)
        self.k_geo = np.zeros((6, 6))
        self.k_geo[3:, 3:] = -np.einsum("iab,ibc->ac", _skew(forces), _skew(lever))
        self.k_geo[3:, 3:] -= _skew(f_g) @ _skew(com)
        c_x = _skew(com)
        i_g = rot @ np.asarray(robot.platform.inertia, dtype=float) @ rot.T
        self.mass = np.block(
            [[mass * np.eye(3), -mass * c_x], [mass * c_x, i_g - mass * c_x @ c_x]]
        )

    def omega_bar(self, omega: FloatArray) -> FloatArray:
        """``ω̄ = ω l √(m/T)`` per frequency and cable, ``(n, m)``."""
        return np.asarray(omega, dtype=float)[:, None] * self.wbar_per_omega

    def cable_blocks(self, omega: FloatArray) -> FloatArray:
        """Clamped cable DSMs ``K_B`` in the chord frame ``(e_c, e_n, e_v)``, ``(n, m, 3, 3)``."""
        wb = self.omega_bar(omega)
        lam2 = self.lambda2
        with np.errstate(divide="ignore", invalid="ignore"):
            s, c = np.sin(0.5 * wb), np.cos(0.5 * wb)
            delta_s = wb**3 * c + lam2 * (2.0 * s - wb * c)
            k_a = self.ea_over_le * wb**3 * c / delta_s
            k_ap = self.ea_over_le * self.ql_over_t * wb**2 * (wb * c - 2.0 * s) / (2.0 * delta_s)
            num = wb**3 * np.cos(wb) + lam2 * ((1.0 + 0.25 * wb**2) * np.sin(wb) - wb)
            k_ww = self.t_over_l * wb * num / (2.0 * s * delta_s)
            k_vv = self.t_over_l * wb / np.tan(wb)
        static = np.abs(wb) < DSM_STATIC_OMEGA_BAR
        kb = np.zeros((*wb.shape, 3, 3))
        kb[..., 0, 0] = np.where(static, self.ea_over_le / (1.0 + lam2 / 12.0), k_a)
        kb[..., 0, 1] = kb[..., 1, 0] = np.where(static, 0.0, k_ap)
        kb[..., 1, 1] = np.where(static, self.t_over_l, k_ww)
        kb[..., 2, 2] = np.where(static, self.t_over_l, k_vv)
        return kb

    def undamped(self, omega: FloatArray) -> FloatArray:
        """Undamped robot DSM ``K_R(ω)``, ``(n, 6, 6)``."""
        omega = np.asarray(omega, dtype=float)
        cables = (self.chord_g_t @ self.cable_blocks(omega) @ self.chord_g).sum(axis=1)
        return cables + self.k_geo - (omega**2)[:, None, None] * self.mass

    def sturm(self, omega: FloatArray) -> npt.NDArray[np.int64]:
        """Negative eigenvalues of the symmetrised ``K_R(ω)``, ``(n,)``."""
        k = self.undamped(omega)
        lam = np.linalg.eigvalsh(0.5 * (k + np.swapaxes(k, 1, 2)))
        return np.count_nonzero(lam < 0.0, axis=1)

    def j0(self, omega: FloatArray) -> npt.NDArray[np.int64]:
        """``Σᵢ J0ᵢ(ω)``: clamped-cable natural frequencies below ω (physics.md §5.2), ``(n,)``."""
        wb = self.omega_bar(omega)
        beta = 0.5 * wb
        n0 = np.floor((beta + 0.5 * np.pi) / np.pi)
        with np.errstate(divide="ignore", invalid="ignore"):
            f = np.tan(beta) - beta + 4.0 * beta**3 / self.lambda2
        sym = np.where(self.lambda2 == 0.0, n0, n0 - 1.0 + (f > 0.0))
        sym = np.where(beta <= 0.5 * np.pi, 0.0, sym)
        total = np.floor(wb / (2.0 * np.pi)) + np.floor(wb / np.pi) + sym
        return total.sum(axis=1).astype(np.int64)

    def counts(self, omega: FloatArray) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
        """Wittrick–Williams parts ``(Σ J0ᵢ, s{K_R})`` at each ω."""
        return self.j0(omega), self.sturm(omega)

    def natural_frequencies(self, n_modes: int, rtol: float) -> FloatArray:
        """The first ``n_modes`` natural frequencies [Hz] by Wittrick–Williams bisection."""
        omega = wittrick_williams(
            lambda w: np.add(*self.counts(w)),
            self.undamped(np.zeros(1))[0],
            self.mass,
            n_modes,
            rtol,
        )
        return omega / (2.0 * np.pi)


def wittrick_williams(
    count: Callable[[FloatArray], npt.NDArray[np.int64]],
    k_static: FloatArray,
    mass: FloatArray,
    n_modes: int,
    rtol: float,
) -> FloatArray:
    """The first ``n_modes`` natural circular frequencies by Wittrick–Williams bisection.

    The bracket's top starts at the largest frequency of the static stiffness with the
    platform mass and doubles until ``J(ω_top) >= n_modes``; a grid of ``max(64, 8 n) + 1``
    frequencies over ``[0, ω_top]`` brackets every mode, and all brackets are then halved
    together (one batched count per halving) until ``hi − lo <= rtol · hi``.

    Parameters
    ----------
    count : callable
        ``J(ω)`` at an array of circular frequencies.
    k_static : numpy.ndarray, shape (dof, dof)
        ``K_R(0)``.
    mass : numpy.ndarray, shape (dof, dof)
        ``M_p``.
    n_modes : int
    rtol : float

    Returns
    -------
    numpy.ndarray, shape (n_modes,)
        Bracket midpoints [rad/s].
    """
    if int(count(np.zeros(1))[0]) != 0:
        raise RuntimeError("unstable equilibrium: J(0) != 0")
    inv_chol = np.linalg.inv(np.linalg.cholesky(mass))
    lam = np.linalg.eigvalsh(inv_chol @ (0.5 * (k_static + k_static.T)) @ inv_chol.T)
    w_top = math.sqrt(max(float(lam.max()), 1e-12))
    for _ in range(WW_MAX_HALVINGS):
        if int(count(np.array([w_top]))[0]) >= n_modes:
            break
        w_top *= 2.0
    grid = np.linspace(0.0, w_top, max(64, 8 * n_modes) + 1)
    on_grid = np.maximum.accumulate(count(grid))
    ks = np.arange(1, n_modes + 1)
    upper = np.searchsorted(on_grid, ks, side="left")
    lo, hi = grid[upper - 1], grid[upper]
    for _ in range(WW_MAX_HALVINGS):
        active = np.flatnonzero(hi - lo > rtol * hi)
        if active.size == 0:
            break
        mid = 0.5 * (lo[active] + hi[active])
        above = count(mid) >= ks[active]
        hi[active[above]] = mid[above]
        lo[active[~above]] = mid[~above]
    return 0.5 * (lo + hi)


def _load_average() -> str:
    """``"1.23, 1.10, 0.98"``: the 1, 5 and 15 min load averages (other work skews timings)."""
    return ", ".join(f"{x:.2f}" for x in os.getloadavg())


def _matrix_rel_diffs(k: FloatArray, k_ref: FloatArray) -> FloatArray:
    """``max|K_n − K_ref,n| / max|K_ref,n|`` per matrix (NaN where not finite)."""
    scale = np.max(np.abs(k_ref), axis=(1, 2))
    err = np.max(np.abs(k - k_ref), axis=(1, 2)) / scale
    return np.where(np.isfinite(err), err, np.nan)


@section("dsm")
def bench_dsm(cfg: Config) -> list[SectionResult]:
    """CoGiRo natural frequencies, robot DSM per frequency and FRF: cdpr_fast vs NumPy."""
    title_nf = (
        f"Natural frequencies, DSM Wittrick-Williams (CoGiRo home pose, first {DSM_MODES}, "
        f"rtol {DSM_RTOL:g})"
    )
    lo_hz, hi_hz, n_freq = DSM_FRF_HZ
    title_pf = f"Robot DSM per frequency (CoGiRo, {n_freq:g} frequencies {lo_hz:g}-{hi_hz:g} Hz)"
    base_nf = "cdpr_fast natural_frequencies, warm (DSM cached)"
    base_pf = "cdpr_fast core.undamped"
    robot, why = _load_robot("cogiro")
    if robot is None:
        return [
            SectionResult(
                title=t, rows=[Row(method=b, solves=0, seconds=None, note=why)], baseline=b
            )
            for t, b in ((title_nf, base_nf), (title_pf, base_pf))
        ]
    from cdpr_fast import dynamics, statics

    repeats = max(cfg.repeats, DSM_MIN_REPEATS)
    st = statics.inverse_statics(robot, robot.home_pose)
    best: dict[str, float] = {}

    def timed(key: str, func: Callable[[], T]) -> tuple[float, T]:
        runs: list[float] = []
        seconds, result = median_time(func, repeats, times=runs)
        best[key] = min(runs)
        return seconds, result

    def nf(s: Any) -> Any:
        return dynamics.natural_frequencies(robot, s, n_modes=DSM_MODES, rtol=DSM_RTOL)

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        # Cold: a fresh statics result each run (its DSM model is built inside the timed call).
        cold = []
        for _ in range(repeats):
            fresh = statics.inverse_statics(robot, robot.home_pose)
            t0 = time.perf_counter()
            nf(fresh)
            cold.append(time.perf_counter() - t0)
        t_warm, modes = timed("warm", lambda: nf(st))
        f_ref = np.asarray(modes.frequencies)
        core = dynamics.dsm_core(robot, st)

        def rust_loop() -> FloatArray:
            dof = robot.dof
            return wittrick_williams(
                lambda w: np.add(*core.counts(np.ascontiguousarray(w))),
                core.undamped(np.zeros(1)).reshape(dof, dof),
                core.mass_matrix().reshape(dof, dof),
                DSM_MODES,
                DSM_RTOL,
            )

        t_rloop, w_rloop = timed("rloop", rust_loop)
        t_np, f_np = timed(
            "numpy", lambda: NumpyDsm(robot, st).natural_frequencies(DSM_MODES, DSM_RTOL)
        )

    def rel(f: FloatArray) -> float:
        return float(np.max(np.abs(f - f_ref) / f_ref))

    f_rloop = w_rloop / (2.0 * np.pi)
    ref = NumpyDsm(robot, st)
    counter = {"calls": 0, "omegas": 0}

    def counting(w: FloatArray) -> npt.NDArray[np.int64]:
        counter["calls"] += 1
        counter["omegas"] += w.size
        return np.add(*ref.counts(w))

    wittrick_williams(counting, ref.undamped(np.zeros(1))[0], ref.mass, DSM_MODES, DSM_RTOL)
    rows_nf = [
        Row(method=base_nf, solves=1, seconds=t_warm, note="incl. mode shapes and labels"),
        Row(
            method="cdpr_fast natural_frequencies, cold (fresh statics)",
            solves=1,
            seconds=statistics.median(cold),
            note="builds the Rust DSM model",
        ),
        Row(
            method="this script's W-W loop on cdpr_fast core.counts",
            solves=1,
            seconds=t_rloop,
            max_rel_diff=rel(f_rloop),
            note="same search as the NumPy row, no mode shapes",
        ),
        Row(
            method="NumPy DSM + W-W loop (this script)",
            solves=1,
            seconds=t_np,
            max_rel_diff=rel(f_np),
            note="incl. building the cable parameters",
        ),
    ]
    mass_diff = float(np.max(np.abs(ref.mass - dynamics.mass_matrix(robot, st))))
    params = core.cable_parameters()
    par_diff = max(
        float(np.max(np.abs(ref.lambda2 / params["lambda2"] - 1.0))),
        float(np.max(np.abs(ref.tension / params["tension"] - 1.0))),
        float(np.max(np.abs(ref.effective_length / params["effective_length"] - 1.0))),
    )
    labels = [lab[0] for lab in modes.labels]
    listing = ", ".join(f"{f:.4f}{lab}" for f, lab in zip(f_ref, labels, strict=True))
    notes_nf = [
        f"warm {1e3 * t_warm:.2f} ms (best {1e3 * best['warm']:.2f}), cold "
        f"{1e3 * statistics.median(cold):.2f} ms (best {1e3 * min(cold):.2f}) (target <= 10 ms); "
        f"median of {repeats} runs; load average {_load_average()}",
        f"best runs: W-W loop on Rust counts {1e3 * best['rloop']:.2f} ms, NumPy "
        f"{1e3 * best['numpy']:.2f} ms; ratio of the best NumPy / cdpr_fast warm "
        f"{best['numpy'] / best['warm']:.1f}x",
        f"ratio NumPy / cdpr_fast natural_frequencies = {t_np / t_warm:.1f}x (warm), "
        f"{t_np / statistics.median(cold):.1f}x (cold); NumPy / the same loop on Rust counts = "
        f"{t_np / t_rloop:.1f}x",
        f"the W-W loop makes {counter['calls']} batched counts at {counter['omegas']} "
        f"frequencies in all",
        f"max rel diff = max over the {DSM_MODES} modes of |f - f_cdpr| / f_cdpr; NumPy vs "
        f"cdpr_fast: M_p max abs diff {mass_diff:.1e}, cable T / L_e / lambda^2 max rel diff "
        f"{par_diff:.1e}",
        f"frequencies [Hz] (c = cable, p = platform): {listing}",
    ]

    # Per-frequency evaluations over the FRF band.
    freqs = np.linspace(lo_hz, hi_hz, n_freq)
    omegas = 2.0 * np.pi * freqs
    t_und, k_rust = timed("und", lambda: core.undamped(omegas))
    t_und1, _ = timed("und1", lambda: core.undamped(omegas, parallel=False))
    t_cnt, (j0_r, s_r) = timed("cnt", lambda: core.counts(omegas))
    t_cnt1, _ = timed("cnt1", lambda: core.counts(omegas, parallel=False))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t_frf, _ = timed("frf", lambda: dynamics.frequency_response(robot, st, freqs))
    t_np_und, k_np = timed("np_und", lambda: ref.undamped(omegas))
    t_np_cnt, (j0_n, s_n) = timed("np_cnt", lambda: ref.counts(omegas))
    k_rust = np.asarray(k_rust).reshape(n_freq, robot.dof, robot.dof)
    j_rust, j_np = j0_r + s_r, j0_n + s_n
    k_diff = _matrix_rel_diffs(k_np, k_rust)
    worst = int(np.nanargmax(k_diff))
    wb_worst = ref.omega_bar(omegas[worst : worst + 1])[0]
    pole_gap = float(np.min(np.abs(wb_worst - np.pi * np.round(wb_worst / np.pi))))
    mismatch = int(np.count_nonzero(j_rust != j_np))
    rows_pf = [
        Row(method=base_pf, solves=n_freq, seconds=t_und),
        Row(method="cdpr_fast core.undamped, parallel=False", solves=n_freq, seconds=t_und1),
        Row(
            method="cdpr_fast core.counts (J0 + Sturm)",
            solves=n_freq,
            seconds=t_cnt,
            note=f"J ranges {int(j_rust.min())}-{int(j_rust.max())}",
        ),
        Row(method="cdpr_fast core.counts, parallel=False", solves=n_freq, seconds=t_cnt1),
        Row(
            method="cdpr_fast frequency_response (FRF, damping 0.01)",
            solves=n_freq,
            seconds=t_frf,
            note="receptance K_R^-1 and accelerance",
        ),
        Row(
            method="NumPy undamped K_R (this script)",
            solves=n_freq,
            seconds=t_np_und,
            max_rel_diff=float(np.nanmax(k_diff)),
            note=f"median rel diff {np.nanmedian(k_diff):.1e}",
        ),
        Row(
            method="NumPy counts, eigvalsh (this script)",
            solves=n_freq,
            seconds=t_np_cnt,
            failures=mismatch,
            note="failed = frequencies where J differs from cdpr_fast's",
        ),
    ]
    notes_pf = [
        f"core.undamped {1e6 * t_und / n_freq:.2f} µs per frequency (best "
        f"{1e6 * best['und'] / n_freq:.2f}; target <= 2 µs); FRF {1e3 * t_frf:.1f} ms (best "
        f"{1e3 * best['frf']:.1f}) for {n_freq:g} frequencies (target <= 50 ms); median of "
        f"{repeats} runs, {os.cpu_count()} logical CPUs, load average {_load_average()}",
        "max rel diff = max over frequencies of max|K - K_cdpr| / max|K_cdpr| (entries of one "
        f"frequency); the largest at {freqs[worst]:.4f} Hz, where a cable's omega_bar is "
        f"{pole_gap:.1e} from a clamped pole n pi (relative conditioning ~ 1/distance)",
        f"ratio NumPy / cdpr_fast: undamped K_R {t_np_und / t_und:.1f}x, counts "
        f"{t_np_cnt / t_cnt:.1f}x (best runs {best['np_und'] / best['und']:.1f}x, "
        f"{best['np_cnt'] / best['cnt']:.1f}x)",
    ]
    return [
        SectionResult(title=title_nf, rows=rows_nf, baseline=base_nf, notes=notes_nf),
        SectionResult(title=title_pf, rows=rows_pf, baseline=base_pf, notes=notes_pf),
    ]


# --------------------------------------------------------------------------------------------
# Workspace sweep
# --------------------------------------------------------------------------------------------

SWEEP_GRID = {"x": (-1.5, 1.5, 20), "y": (-1.5, 1.5, 20), "z": (0.4, 2.2, 10)}
"""The R8 grid of the sweep section (issue 5: 20×20×10)."""

SWEEP_MAX_REPEATS = 3


@section("sweep")
def bench_sweep(cfg: Config) -> SectionResult:
    """R8 workspace sweep on a 20×20×10 grid: total time and the per-pose cost of each quantity."""
    shape = "x".join(str(v[2]) for v in SWEEP_GRID.values())
    title = f"Workspace sweep (R8, {shape} grid)"
    base = "sweep, all quantities"
    robot, why = _load_robot("r8")
    if robot is None:
        return SectionResult(
            title=title, rows=[Row(method=base, solves=0, seconds=None, note=why)], baseline=base
        )
    from cdpr_fast import workspace

    grid = workspace.grid(robot, **SWEEP_GRID)  # type: ignore[arg-type]
    n = len(grid)
    repeats = max(1, min(cfg.repeats, SWEEP_MAX_REPEATS))

    def sweep(poses: Any, **kwargs: Any) -> Any:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the failed poses are counted from the statuses
            return workspace.sweep(robot, poses, progress=False, **kwargs)

    res = sweep(grid)
    ok = np.asarray(res.success)
    n_ok = int(ok.sum())
    poses = np.asarray(grid)
    increments = {
        "statics": ("statics",),
        "+ stiffness": ("statics", "stiffness"),
        "+ pose error": ("statics", "pose_error"),
        "+ frequency": ("statics", "frequency"),
        "+ stiffness + frequency": ("statics", "stiffness", "frequency"),
    }
    runs: dict[str, tuple[Any, dict[str, Any]]] = {
        "all": (grid, {}),
        "sequential": (grid, {"parallel": False}),
        **{k: (grid, {"quantities": q}) for k, q in increments.items()},
    }
    if 0 < n_ok < n:
        runs["feasible"] = (poses[ok], {"quantities": ("statics",)})
        runs["infeasible"] = (poses[~ok], {"quantities": ("statics",)})
    # Interleaved (one run of every case per round, after a warm-up round) so that other work
    # on the machine skews every case alike; the median over the rounds of each case.
    results = {k: sweep(p, **kw) for k, (p, kw) in runs.items()}
    timings: dict[str, list[float]] = {k: [] for k in runs}
    with _gc_off():
        for _ in range(repeats):
            for k, (p, kw) in runs.items():
                t0 = time.perf_counter()
                sweep(p, **kw)
                timings[k].append(time.perf_counter() - t0)
    times = {k: statistics.median(v) for k, v in timings.items()}
    t_all, t_seq = times["all"], times["sequential"]
    t_feasible, t_infeasible = times.get("feasible"), times.get("infeasible")
    res_seq = results["sequential"]
    wall, cpu = time.perf_counter(), time.process_time()
    sweep(grid)
    busy = (time.process_time() - cpu) / (time.perf_counter() - wall)
    identical = bool(np.array_equal(res.status, res_seq.status)) and all(
        np.array_equal(res.data[k], res_seq.data[k], equal_nan=True) for k in res.data
    )
    rows = [
        Row(method=base, solves=n, seconds=t_all, failures=n - n_ok),
        Row(
            method="sweep, all quantities, parallel=False",
            solves=n,
            seconds=t_seq,
            failures=n - n_ok,
            note=f"bit-identical to parallel: {identical}",
        ),
    ]
    for label, q in increments.items():
        rows.append(
            Row(
                method=f"sweep quantities={q}".replace("'", ""),
                solves=n,
                seconds=times[label],
                failures=n - n_ok,
            )
        )
    rows += [
        Row(method="sweep statics, feasible poses only", solves=n_ok, seconds=t_feasible),
        Row(
            method="sweep statics, infeasible poses only",
            solves=n - n_ok,
            seconds=t_infeasible,
            failures=n - n_ok,
        ),
    ]

    def per_pose(label: str) -> str:
        dt = times[label] - times["statics"]
        return f"{label} {1e6 * dt / n:.0f} µs/pose ({1e6 * dt / max(n_ok, 1):.0f} per feasible)"

    f1 = res.data["first_frequency_dsm"][ok]
    notes = [
        f"{n} poses: {_status_counts(res.status)}; all quantities {t_all:.2f} s (target <= 10 s; "
        f"issue 5's set statics + stiffness + frequency {times['+ stiffness + frequency']:.2f} s)",
        f"2-core speed-up {t_seq / t_all:.2f}x (parallel=False {t_seq:.2f} s; one more "
        f"parallel run used {busy:.2f} CPU-s per wall-s); every res.data "
        f"array and the statuses np.array_equal(equal_nan=True): {identical}",
        "per-pose cost (differences of the medians above, so within a few µs of noise; "
        "negative = below it): statics "
        f"{1e6 * times['statics'] / n:.0f} µs/pose; "
        + "; ".join(per_pose(k) for k in ("+ stiffness", "+ pose error", "+ frequency")),
        f"first DSM frequency over the feasible poses: {np.nanmin(f1):.3f}-{np.nanmax(f1):.3f} "
        f"Hz (median {np.nanmedian(f1):.3f})"
        if n_ok
        else "no feasible pose",
        f"median of {repeats} interleaved rounds after a warm-up round; {os.cpu_count()} logical "
        f"CPUs; load average {_load_average()}",
    ]
    return SectionResult(title=title, rows=rows, baseline=base, notes=notes)


# --------------------------------------------------------------------------------------------
# Command line
# --------------------------------------------------------------------------------------------


def _versions() -> str:
    parts = [f"python {platform.python_version()}"]
    for dist in ("numpy", "scipy", "moorpy", "cdpr_fast"):
        try:
            parts.append(f"{dist} {importlib.metadata.version(dist)}")
        except importlib.metadata.PackageNotFoundError:
            parts.append(f"{dist} (not installed)")
    return ", ".join(parts)


def main(argv: Sequence[str] | None = None) -> int:
    """Parse the command line, run the selected sections and print their tables."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", type=int, default=10_000, help="cases for batch calls")
    parser.add_argument(
        "--n-loop", type=int, default=1000, help="cases (the first of --n) for Python-loop methods"
    )
    parser.add_argument("--repeats", type=int, default=5, help="timed runs per method (median)")
    parser.add_argument("--big", type=int, default=1_000_000, help="solves in the big batch")
    parser.add_argument("--seed", type=int, default=20240611)
    parser.add_argument(
        "--ea-over-wl-max",
        type=float,
        default=2e6,
        help="cap on EA/(w L0) of the cases (inf: whole EA range, where MoorPy loses accuracy)",
    )
    parser.add_argument(
        "--n-poses", type=int, default=1000, help="random poses per robot (inverse_statics)"
    )
    parser.add_argument(
        "--n-slsqp", type=int, default=20, help="solved poses per robot timed with SciPy SLSQP"
    )
    parser.add_argument(
        "--n-slsqp-failed",
        type=int,
        default=5,
        help="poses cdpr_fast did not solve, tried once with SLSQP (inverse_statics; 0: none)",
    )
    parser.add_argument(
        "--n-loads", type=int, default=200, help="load cases of CoGiRo (forward_statics)"
    )
    parser.add_argument(
        "--n-moorpy", type=int, default=10, help="load cases (the first) solved with MoorPy"
    )
    parser.add_argument(
        "--sections",
        default=",".join(SECTIONS),
        help=f"comma-separated, from: {', '.join(SECTIONS)}",
    )
    args = parser.parse_args(argv)
    names = [s.strip() for s in args.sections.split(",") if s.strip()]
    unknown = [s for s in names if s not in SECTIONS]
    if unknown:
        parser.error(f"unknown section(s) {unknown}; choose from {list(SECTIONS)}")
    if args.n < 1 or args.n_loop < 1 or args.repeats < 1 or args.big < 1:
        parser.error("--n, --n-loop, --repeats and --big must be >= 1")
    if min(args.n_poses, args.n_slsqp, args.n_loads, args.n_moorpy) < 1 or args.n_slsqp_failed < 0:
        parser.error("--n-poses, --n-slsqp, --n-loads, --n-moorpy must be >= 1")
    cfg = Config(
        n=args.n,
        n_loop=args.n_loop,
        repeats=args.repeats,
        big=args.big,
        seed=args.seed,
        ea_over_wl_max=args.ea_over_wl_max,
        n_poses=args.n_poses,
        n_slsqp=args.n_slsqp,
        n_slsqp_failed=args.n_slsqp_failed,
        n_loads=args.n_loads,
        n_moorpy=args.n_moorpy,
    )
    print(_versions())
    print(f"{platform.platform()}, {os.cpu_count()} logical CPUs")
    t0 = time.perf_counter()
    for name in names:
        out = SECTIONS[name](cfg)
        for result in out if isinstance(out, list) else [out]:
            print_section(result)
    print(f"\n(total {time.perf_counter() - t0:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
