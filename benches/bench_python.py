"""Benchmarks of cdpr_fast from Python against peer implementations.

Run ``python benches/bench_python.py [--n N] [--sections catenary,inverse_statics]``. The peer
implementations are the independent reference implementations of ``tests/oracles/`` (checked
against the core by ``tests/test_oracles.py``) and MoorPy through its harness there; this script
only draws the cases, times and prints. Each section is a function registered in
``SECTIONS``; it times every method on the *same* cases, prints microseconds per solve, the
ratio to the section's baseline (cdpr_fast batch) and the largest disagreement of each method
with the reference solution, so that a faster method is never one that solves a different
problem. Timings are medians over ``--repeats`` runs of ``time.perf_counter`` after one
warm-up run, with the garbage collector off.

Sections
--------
catenary
    Inverse single-cable solves (x_B, z_B, L0 -> Fx, Fz; docs/catenary.md#inverse-problem) of
    ``tests.oracles.catenary_scipy.random_cases`` by: cdpr_fast batch (``cat.solve`` on
    arrays), cdpr_fast scalar calls in a Python loop, MoorPy's ``catenary`` (tight and default
    ``Tol``; ``tests.oracles.moorpy_harness.moorpy_solve``), and ``scipy.optimize.root`` (hybr,
    finite-difference Jacobian) on the direct end-point formulas from the straight-cable start
    (``tests.oracles.catenary_scipy.solve_root``).
catenary_big
    ``--big`` (default 1e6) inverse solves through one batch call.
catenary_scalar
    The Python cost of one scalar call of ``cat.solve``, ``state``, ``endpoint``,
    ``flexibility`` and ``stiffness`` (lists and arrays as points): the scalar call in a Python
    loop minus the core's own time per item (the same cables in one batch on one thread), and
    its ratio to the 2 µs target; the bare binding calls ``_core.catenary_solve`` and
    ``_core.catenary_check_state`` in the same loop for the floor of a scalar call. The scalar
    results are checked against the batch's.
inverse_statics
    Sag-aware inverse statics of R8 and CoGiRo (docs/statics.md#tension-distribution) over
    ``--n-poses`` random poses: ``cdpr_fast.statics.inverse_statics_batch`` (all poses, statuses
    counted; the solved poses again on their own; one thread; the spring model for scale)
    against a plain ``scipy.optimize.minimize(method="SLSQP")`` formulation of the problem
    (``tests.oracles.statics_slsqp.SlsqpInverse``: variables ``Fx, Fz, L0`` per cable,
    objective ``sum tau_B^2``, the Irvine end-point equations and the six wrench equations as
    equalities, ``tension_min <= tau_B``, ``tau_A <= tension_max``) on the first ``--n-slsqp``
    poses cdpr_fast solved. SLSQP takes ``tension_min`` as given where the core raises it to
    1.05 x a cable's lowest possible tension (its knee), and lets ``L0`` cross the knee: on R8
    (``tension_min`` 1 N) the two then solve different problems and the disagreement column
    shows it (tests/oracles/statics_slsqp.py).
forward_statics
    Forward statics of CoGiRo over ``--n-loads`` load cases (added masses and wrenches, L0 = the
    chords at the home pose): ``cdpr_fast.statics.forward_statics_batch`` against MoorPy's
    ``System.solveEquilibrium`` on a Body/Point/Line model of the robot
    (``tests.oracles.moorpy_harness.moorpy_equilibrium``) on the first ``--n-moorpy`` cases.

dsm
    Dynamics of CoGiRo at its home pose (docs/dynamics.md#wittrick-williams):
    ``dynamics.natural_frequencies`` (first 20 modes, rtol 1e-10; warm with the DSM model cached
    on the statics result, cold on a fresh one), the oracle's Wittrick-Williams bisection
    (``tests.oracles.dsm_numpy.wittrick_williams``) driving the Rust ``core.counts``, and the
    oracle's plain NumPy implementation of the whole search (``tests.oracles.dsm_numpy.NumpyDsm``:
    chord-frame parameters, clamped cable DSMs, robot assembly, ``eigvalsh`` Sturm count, J0
    counts); per frequency over 1e4 frequencies (0.1-20 Hz): ``core.undamped``,
    ``core.counts``, ``frequency_response`` and the NumPy DSM and counts. At least 15 timed runs
    each; the notes also give the best run, which other work on the machine skews least.
sweep
    ``workspace.sweep`` of R8 on a 20x20x10 grid (docs/workspace.md#benchmark-grid): all
    quantities (parallel and ``parallel=False``, with a bit-for-bit comparison of every result
    array), then statics alone and statics with each further quantity, for the per-pose cost of
    each; statics on the feasible and the infeasible poses apart. At most 3 timed rounds, each
    running every case once (interleaved, so that other work on the machine skews all cases
    alike).

design
    A design study of CoGiRo (docs/design.md#checks-and-speed): 100 designs (5 cable diameters
    2.5-5 mm x 2 materials x 5 exit-point scales x 2 tension bounds) x 500 poses (10x10x5
    over x ±3 m, y ±2 m, z 1.2-2.8 m), each with its first platform frequency and pose error
    (``design.sweep_designs``): locally (designs in turn, each sweep on both cores) and on a
    2-worker ``distributed.LocalCluster`` (one design per task, one thread each), the two
    datasets compared. One run each (the whole study is the unit; about a minute); then one
    design with 12 mm steel cables alone, for the cost's growth with the cable modes below the
    first platform mode.
identification
    One identification of EA and the loss factor of CoGiRo from 10 measured natural
    frequencies and damping ratios at 4 poses (docs/identification.md#checks-and-speed):
    ``identification.fit`` with 3 starts and the mode pairing, on synthetic measurements of a
    "real" CoGiRo (EA x 1.3, loss factor 0.02) with 1 % frequency noise; the recovered values
    against the truth.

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
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt

# The reference implementations live in the test tree (tests/oracles/, where
# tests/test_oracles.py checks them against the core); the repository root on sys.path makes
# ``tests`` importable when this script is run from anywhere.
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.oracles import catenary_scipy, dsm_numpy, statics_slsqp

FloatArray = npt.NDArray[np.float64]
T = TypeVar("T")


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


def _subset(cases: dict[str, FloatArray], n: int) -> list[tuple[float, float, float, float, float]]:
    x, z, l0, w, ea = (cases[k] for k in ("x", "z", "l0", "weight", "ea"))
    return [(float(x[i]), float(z[i]), float(l0[i]), float(w[i]), float(ea[i])) for i in range(n)]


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


def _import_moorpy_harness() -> tuple[Any, str]:
    """Return ``(tests.oracles.moorpy_harness, "")``, or ``(None, why)`` without MoorPy."""
    try:
        from tests.oracles import moorpy_harness
    except ImportError as exc:
        return None, f"moorpy not importable ({exc})"
    return moorpy_harness, ""


def _moorpy_forces(
    harness: Any, case: tuple[float, float, float, float, float], tol: float | None
) -> tuple[float, float]:
    """``(Fx, Fz)`` at B [N] of the harness's ``moorpy_solve``; NaN if MoorPy failed or raised."""
    try:
        sol = harness.moorpy_solve(*case, tol=tol)
    except Exception:  # an error the harness does not expect from MoorPy: a failed solve here
        return math.nan, math.nan
    return sol.fx, sol.fz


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


def _moorpy_forward(
    harness: Any, robot: Any, l0: FloatArray, added_mass: float, wrench: FloatArray
) -> tuple[Any, str]:
    """The harness's ``moorpy_equilibrium`` of one load case, or ``(None, why)`` if it failed."""
    try:
        return harness.moorpy_equilibrium(robot, l0, added_mass=added_mass, wrench=wrench), ""
    except Exception as exc:  # MoorPy's SolveError, LineError, ...; a line on a fallback profile
        return None, str(exc)[:80]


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
    cases = catenary_scipy.random_cases(cfg.n, cfg.seed, cfg.ea_over_wl_max)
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

    harness, why = _import_moorpy_harness()
    for label, tol in (("tight Tol=1e-13*L0", None), ("default Tol=1e-6", 1e-6)):
        name = f"MoorPy catenary ({label})"
        if harness is None:
            rows.append(Row(method=name, solves=n_loop, seconds=None, note=why))
            continue

        def moorpy_loop(tol: float | None = tol) -> tuple[FloatArray, FloatArray]:
            out = np.array([_moorpy_forces(harness, case, tol) for case in loop_cases])
            return out[:, 0], out[:, 1]

        seconds, (fx_m, fz_m) = median_time(moorpy_loop, cfg.repeats)
        finish(name, seconds, n_loop, fx_m, fz_m, "")

    def scipy_loop() -> tuple[FloatArray, FloatArray]:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)
            out = np.array([catenary_scipy.solve_root(*case) for case in loop_cases])
        return out[:, 0], out[:, 1]

    seconds, (fx_p, fz_p) = median_time(scipy_loop, cfg.repeats)
    xtol = catenary_scipy.SCIPY_XTOL
    finish(f"scipy.optimize.root hybr (xtol={xtol:g})", seconds, n_loop, fx_p, fz_p, "")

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
    cases = catenary_scipy.random_cases(cfg.big, cfg.seed + 1, cfg.ea_over_wl_max)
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


SCALAR_TARGET_US = 2.0
"""Target of the scalar catenary calls: at most this much Python time over the core's [µs]."""


def _rel_diff(got: FloatArray, ref: FloatArray) -> float:
    """Largest ``|got - ref| / max(|ref|, tiny)`` (0 when the two are bit for bit equal)."""
    scale = np.maximum(np.abs(ref), np.finfo(float).tiny)
    return float(np.max(np.abs(got - ref) / scale))


@section("catenary_scalar")
def bench_catenary_scalar(cfg: Config) -> SectionResult:
    """Python overhead of one scalar call of each catenary function over the core's own time."""
    title = "Scalar catenary calls: Python overhead over the core"
    cat, why = _import_cdpr_catenary()
    if cat is None:
        rows = [Row(method="cdpr_fast catenary, scalar calls", solves=0, seconds=None, note=why)]
        return SectionResult(title=title, rows=rows, baseline="")
    from cdpr_fast import _core

    repeats = max(cfg.repeats, 15)
    cases = catenary_scipy.random_cases(cfg.n, cfg.seed + 2, cfg.ea_over_wl_max)
    x, z, l0, w, ea = (np.ascontiguousarray(cases[k]) for k in ("x", "z", "l0", "weight", "ea"))
    sol = _core.catenary_solve_batch(x, z, l0, w, ea, parallel=False)
    ok = sol["status"] == 0  # every later call runs on cables that solve
    x, z, l0, w, ea = (np.ascontiguousarray(v[ok]) for v in (x, z, l0, w, ea))
    fx, fz = np.ascontiguousarray(sol["fx"][ok]), np.ascontiguousarray(sol["fz"][ok])
    n = len(x)
    rng = np.random.default_rng(cfg.seed + 3)
    heading = rng.uniform(0.0, 2.0 * np.pi, n)
    exit_points = rng.uniform(-5.0, 5.0, (n, 3))
    attachments = exit_points + np.column_stack([x * np.cos(heading), x * np.sin(heading), z])
    a_flat, b_flat = exit_points.reshape(-1), attachments.reshape(-1)
    n_loop = min(cfg.n_loop, n)

    def as_floats(*cols: FloatArray) -> list[tuple[float, ...]]:
        return [tuple(float(c[i]) for c in cols) for i in range(n_loop)]

    solve_cases = as_floats(x, z, l0, w, ea)
    state_cases = as_floats(fx, fz, l0, w, ea)
    spatial_lists = [
        (exit_points[i].tolist(), attachments[i].tolist(), *case[2:])
        for i, case in enumerate(solve_cases)
    ]
    spatial_arrays = [
        (exit_points[i].copy(), attachments[i].copy(), *case[2:])
        for i, case in enumerate(solve_cases)
    ]

    def per_item(func: Callable[[], Any]) -> float:
        """Median time per item of a one-thread core batch over the ``n`` cables [s]."""
        seconds, _ = median_time(func, repeats)
        return seconds / n

    core = {
        "solve": per_item(lambda: _core.catenary_solve_batch(x, z, l0, w, ea, parallel=False)),
        "state": per_item(lambda: _core.catenary_state_batch(fx, fz, l0, w, ea, parallel=False)),
        "spatial": per_item(
            lambda: _core.catenary_spatial_batch(a_flat, b_flat, l0, w, ea, parallel=False)
        ),
    }
    # What the batch computed, to check that each scalar call returns the same numbers.
    state_ref = _core.catenary_state_batch(fx, fz, l0, w, ea, parallel=False)
    spatial_ref = _core.catenary_spatial_batch(a_flat, b_flat, l0, w, ea, parallel=False)
    reference: dict[str, FloatArray] = {
        "solve": np.column_stack([fx, fz])[:n_loop],
        "state": state_ref["flexibility"].reshape(-1, 4)[:n_loop],
        "endpoint": state_ref["endpoint"].reshape(-1, 2)[:n_loop],
        "flexibility": state_ref["flexibility"].reshape(-1, 4)[:n_loop],
        "stiffness": spatial_ref["stiffness"].reshape(-1, 9)[:n_loop],
    }
    calls: list[tuple[str, str, Callable[..., Any], list[Any], Callable[[Any], list[float]]]] = [
        ("solve", "solve", cat.solve, solve_cases, lambda r: [float(r.fx), float(r.fz)]),
        ("state", "state", cat.state, state_cases, lambda r: r.flexibility.ravel().tolist()),
        ("endpoint", "state", cat.endpoint, state_cases, lambda r: [float(r[0]), float(r[1])]),
        (
            "flexibility",
            "state",
            cat.flexibility,
            state_cases,
            lambda r: r[0].ravel().tolist(),
        ),
        (
            "stiffness",
            "spatial",
            cat.stiffness,
            spatial_lists,
            lambda r: r.stiffness.ravel().tolist(),
        ),
        (
            "stiffness",
            "spatial",
            cat.stiffness,
            spatial_arrays,
            lambda r: r.stiffness.ravel().tolist(),
        ),
    ]
    rows: list[Row] = []
    notes = [
        f"{n} cables (random_cases, seed {cfg.seed + 2}, the ones that solve); scalar calls on "
        f"the first {n_loop}, one Python loop; core = the same cables in one batch on one thread "
        f"(parallel=False), per item; median of {repeats} timed runs",
        f"overhead = scalar call - core per item; target <= {SCALAR_TARGET_US:g} µs "
        "(ratio > 1: over the target)",
    ]
    for kind, label in (("solve", "catenary_solve_batch"), ("state", "catenary_state_batch")):
        rows.append(Row(method=f"core {label}, per item", solves=n, seconds=core[kind] * n))
    rows.append(
        Row(method="core catenary_spatial_batch, per item", solves=n, seconds=core["spatial"] * n)
    )
    floors = (
        ("_core.catenary_solve (binding, loop)", _core.catenary_solve, solve_cases),
        ("_core.catenary_check_state (binding, loop)", _core.catenary_check_state, state_cases),
    )
    for method, func, loop in floors:

        def bare_loop(func: Callable[..., Any] = func, loop: list[Any] = loop) -> None:
            for case in loop:
                func(*case)

        seconds, _ = median_time(bare_loop, repeats)
        rows.append(Row(method=method, solves=n_loop, seconds=seconds))
    for name, kind, func, loop, values in calls:
        args_kind = "lists" if loop is spatial_lists else "arrays" if loop is spatial_arrays else ""
        method = f"cat.{name}, scalar calls" + (f" ({args_kind})" if args_kind else "")

        def scalar_loop(func: Callable[..., Any] = func, loop: list[Any] = loop) -> None:
            for case in loop:
                func(*case)

        times: list[float] = []
        seconds, _ = median_time(scalar_loop, repeats, times=times)
        got = np.array([values(func(*case)) for case in loop])
        diff = _rel_diff(got, reference[name])
        us_call = 1e6 * seconds / n_loop
        overhead = us_call - 1e6 * core[kind]
        rows.append(
            Row(
                method=method,
                solves=n_loop,
                seconds=seconds,
                max_rel_diff=diff,
                note=f"overhead {overhead:.2f} µs = {overhead / SCALAR_TARGET_US:.2f}x target "
                f"(best run {1e6 * min(times) / n_loop - 1e6 * core[kind]:.2f} µs)",
            )
        )
    notes.append(
        "max rel diff: scalar results against the batch's (solve: fx, fz; state, flexibility: C; "
        "endpoint: x, z; stiffness: K); 0 = bit for bit"
    )
    notes.append(f"{os.cpu_count()} logical CPUs; load average {_load_average()}")
    return SectionResult(title=title, rows=rows, baseline="", notes=notes)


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

    n_sub = min(cfg.n_slsqp, len(solved))
    slow_repeats = max(1, min(cfg.repeats, 3))

    def slsqp_loop() -> list[statics_slsqp.SlsqpSolution]:
        return [statics_slsqp.SlsqpInverse(robot, pose).solve() for pose in solved[:n_sub]]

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
        method=f"scipy SLSQP, analytic gradients (ftol={statics_slsqp.SLSQP_FTOL:g})",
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
            t = statics_slsqp.SlsqpInverse(robot, poses[k]).solve()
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


TRAJECTORY_PATHS = {
    "r8": ([-0.6, -0.4, 0.8, 0.0, 0.0, 0.0], [0.6, 0.5, 1.6, 0.0, 0.0, 0.05]),
    "cogiro": ([-3.0, -2.0, 1.5, 0.0, 0.0, 0.0], [3.0, 2.0, 2.5, 0.02, 0.0, 0.03]),
}
"""Straight paths through each robot's workspace for the trajectory section (1000 poses)."""


def _bench_trajectory_robot(
    cfg: Config, name: str, a: list[float], b: list[float]
) -> SectionResult:
    """One robot's path: warm-started vs cold trajectory, and the infeasible-pose cost."""
    from cdpr_fast import path, statics

    title = f"Trajectory inverse statics ({name}, 1000 poses of a line)"
    base = "cdpr_fast trajectory, warm starts, 1 thread"
    robot, why = _load_robot(name)
    if robot is None:
        return SectionResult(
            title=title, rows=[Row(method=base, solves=0, seconds=None, note=why)], baseline=base
        )
    poses = path.line(a, b, n=1000)
    rows = []
    runs: list[tuple[str, dict[str, Any]]] = [
        (base, {"parallel": False}),
        ("cdpr_fast trajectory, cold starts, 1 thread", {"parallel": False, "warm_start": False}),
        ("cdpr_fast trajectory, warm starts, all threads", {}),
    ]
    for method, kwargs in runs:

        def run(kw: dict[str, Any] = kwargs) -> Any:
            return statics.trajectory(robot, poses, **kw)

        row, res = _timed_batch(method, run, len(poses), cfg.repeats, note="-")
        rows.append(replace(row, note=_status_counts(res.status)))
    warm, cold = rows[0].us_per_solve, rows[1].us_per_solve
    notes = ["each row includes the spring model's lengths of every pose (one more batch)"]
    if warm and cold:
        notes.insert(0, f"warm / cold = {warm / cold:.2f} per pose (1 thread)")
    # The cost of finding out that a pose is infeasible (random poses, the infeasible ones).
    rand = random_poses(robot, cfg.n_poses, cfg.seed + 30)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        bad = rand[statics.inverse_statics_batch(robot, rand).status == 4]
    if bad.size:
        row, _ = _timed_batch(
            "cdpr_fast inverse_statics_batch, infeasible poses, 1 thread",
            lambda: statics.inverse_statics_batch(robot, bad, parallel=False),
            len(bad),
            cfg.repeats,
            note="all infeasible",
        )
        rows.append(row)
    return SectionResult(title=title, rows=rows, baseline=base, notes=notes)


TRAJECTORY_PATHS = {
    "r8": ([-0.6, -0.4, 0.8, 0.0, 0.0, 0.0], [0.6, 0.5, 1.6, 0.0, 0.0, 0.05]),
    "cogiro": ([-3.0, -2.0, 1.5, 0.0, 0.0, 0.0], [3.0, 2.0, 2.5, 0.02, 0.0, 0.03]),
}
"""Straight paths through each robot's workspace for the trajectory section (1000 poses)."""


@section("trajectory")
def bench_trajectory(cfg: Config) -> list[SectionResult]:
    """A 1000-pose path of R8 and CoGiRo: warm-started vs cold, and infeasible-pose cost."""
    return [_bench_trajectory_robot(cfg, n, a, b) for n, (a, b) in TRAJECTORY_PATHS.items()]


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
    harness, why = _import_moorpy_harness()
    if harness is None:
        rows.append(Row(method="MoorPy solveEquilibrium", solves=n_sub, seconds=None, note=why))
        return SectionResult(title=title, rows=rows, baseline=base, notes=notes)
    slow_repeats = max(1, min(cfg.repeats, 3))

    def moorpy_loop() -> list[tuple[Any, str]]:
        return [
            _moorpy_forward(harness, robot, l0, float(masses[k]), wrenches[k]) for k in range(n_sub)
        ]

    seconds, mp = median_time(moorpy_loop, slow_repeats)
    eqs = [r for r, _ in mp]
    good = np.array([r is not None for r in eqs]) & np.asarray(batch.status[:n_sub] == 0)
    diff, note = None, ""
    if good.any():
        both = [eqs[k] for k in np.flatnonzero(good)]
        ref_tau = batch.tensions[:n_sub][good]
        diff = float(np.max(np.abs(np.array([r.tensions for r in both]) - ref_tau) / ref_tau))
        poses = batch.poses[:n_sub][good]
        dp = np.max(np.abs(np.array([r.position for r in both]) - poses[:, :3]))
        dr = np.max(np.abs(np.array([r.rotation for r in both]) - poses[:, 3:]))
        note = f"max |dp| {dp:.1e} m, max |drot| {dr:.1e} rad"
    why_failed = sorted({why for r, why in mp if r is None})
    if why_failed:
        note += f" MoorPy failures: {why_failed}"
    row_mp = Row(
        method=f"MoorPy solveEquilibrium (tol={harness.MOORPY_EQ_TOL:g})",
        solves=n_sub,
        seconds=seconds,
        failures=sum(r is None for r in eqs),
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
# Dynamics: the robot DSM and its Wittrick–Williams search, Rust against the NumPy oracle
# --------------------------------------------------------------------------------------------

DSM_MODES = 20
DSM_RTOL = 1e-10
DSM_FRF_HZ = (0.1, 20.0, 10_000)
"""``np.linspace`` arguments of the FRF band and of the per-frequency DSM timings [Hz]."""

DSM_MIN_REPEATS = 15
"""The dsm section's calls take milliseconds: at least this many timed runs each."""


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
            return dsm_numpy.wittrick_williams(
                lambda w: np.add(*core.counts(np.ascontiguousarray(w))),
                core.undamped(np.zeros(1)).reshape(dof, dof),
                core.mass_matrix().reshape(dof, dof),
                DSM_MODES,
                DSM_RTOL,
            )

        t_rloop, w_rloop = timed("rloop", rust_loop)
        t_np, f_np = timed(
            "numpy", lambda: dsm_numpy.NumpyDsm(robot, st).natural_frequencies(DSM_MODES, DSM_RTOL)
        )

    def rel(f: FloatArray) -> float:
        return float(np.max(np.abs(f - f_ref) / f_ref))

    f_rloop = w_rloop / (2.0 * np.pi)
    ref = dsm_numpy.NumpyDsm(robot, st)
    counter = {"calls": 0, "omegas": 0}

    def counting(w: FloatArray) -> npt.NDArray[np.int64]:
        counter["calls"] += 1
        counter["omegas"] += w.size
        return np.add(*ref.counts(w))

    dsm_numpy.wittrick_williams(
        counting, ref.undamped(np.zeros(1))[0], ref.mass, DSM_MODES, DSM_RTOL
    )
    rows_nf = [
        Row(method=base_nf, solves=1, seconds=t_warm, note="incl. mode shapes and labels"),
        Row(
            method="cdpr_fast natural_frequencies, cold (fresh statics)",
            solves=1,
            seconds=statistics.median(cold),
            note="builds the Rust DSM model",
        ),
        Row(
            method="the oracle's W-W loop on cdpr_fast core.counts",
            solves=1,
            seconds=t_rloop,
            max_rel_diff=rel(f_rloop),
            note="same search as the NumPy row, no mode shapes",
        ),
        Row(
            method="NumPy DSM + W-W loop (oracle)",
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
            method="NumPy undamped K_R (oracle)",
            solves=n_freq,
            seconds=t_np_und,
            max_rel_diff=float(np.nanmax(k_diff)),
            note=f"median rel diff {np.nanmedian(k_diff):.1e}",
        ),
        Row(
            method="NumPy counts, eigvalsh (oracle)",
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
"""The R8 grid of the sweep section (20×20×10, docs/workspace.md#benchmark-grid)."""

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
        "+ platform frequency": ("statics", "platform_frequency"),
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
        f"{n} poses: {_status_counts(res.status)}; all quantities {t_all:.2f} s (target <= 10 s "
        f"for statics + stiffness + frequency, docs/workspace.md#benchmark-grid: "
        f"{times['+ stiffness + frequency']:.2f} s)",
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


DESIGN_GRID = {"x": (-3.0, 3.0, 10), "y": (-2.0, 2.0, 10), "z": (1.2, 2.8, 5)}
"""The CoGiRo poses of the design section (10×10×5, docs/design.md#checks-and-speed)."""
DESIGN_LEVELS: dict[str, list[Any]] = {
    "diameter": [0.0025, 0.003, 0.0035, 0.004, 0.005],
    "material": ["steel", "dyneema"],
    "exit_scale": [0.9, 0.95, 1.0, 1.05, 1.1],
    "tension_max": [3000.0, 5000.0],
}
"""The 100 designs of the design section (full factorial) around CoGiRo's own cable (a 4 mm
steel wire rope of 3.2 mm metallic diameter, 5 kN bound)."""
HEAVY_DESIGN = {"diameter": 0.012, "material": "steel"}
"""A design far outside that space (14× the cable's area): hundreds of cable modes below its
first platform mode, timed alone for the cost's growth with them."""


def _same_dataset(a: Any, b: Any) -> bool:
    """Every variable of two design datasets equal (NaN equal to NaN)."""
    if set(a.data_vars) != set(b.data_vars):
        return False
    for k in a.data_vars:
        x, y = np.asarray(a[k]), np.asarray(b[k])
        if x.dtype.kind == "f":
            if not np.array_equal(x, y, equal_nan=True):
                return False
        elif not np.array_equal(x, y):
            return False
    return True


@section("design")
def bench_design(cfg: Config) -> SectionResult:
    """100 CoGiRo designs × 500 poses: locally and on a 2-worker LocalCluster."""
    title = "Design study (CoGiRo, 100 designs x 500 poses, platform frequency + pose error)"
    base = "design.sweep_designs, local"
    robot, why = _load_robot("cogiro")
    if robot is None:
        return SectionResult(
            title=title, rows=[Row(method=base, solves=0, seconds=None, note=why)], baseline=base
        )
    from cdpr_fast import design, workspace

    poses = np.asarray(workspace.grid(robot, **DESIGN_GRID)).reshape(-1, 6)  # type: ignore[arg-type]
    designs = design.full_factorial(DESIGN_LEVELS)
    n = len(designs) * poses.shape[0]

    def run(client: Any = None) -> Any:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # failed poses are counted from the statuses
            return design.sweep_designs(robot, designs, poses, client=client)

    design.evaluate(robot, designs[0], poses[:20])  # imports and first-call costs
    t0 = time.perf_counter()
    local = run()
    t_local = time.perf_counter() - t0
    rows = [Row(method=base, solves=n, seconds=t_local)]
    notes = [
        f"{len(designs)} designs x {poses.shape[0]} poses: {t_local:.1f} s locally "
        f"(target <= 60 s), {t_local / len(designs):.2f} s per design, "
        f"{1e3 * t_local / n:.2f} ms per design-pose",
    ]
    try:
        from distributed import Client, LocalCluster
    except ImportError as exc:
        rows.append(
            Row(
                method="design.sweep_designs, LocalCluster 2 workers",
                solves=n,
                seconds=None,
                note=f"distributed not installed ({exc})",
            )
        )
    else:
        with (
            LocalCluster(
                n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
            ) as cluster,
            Client(cluster) as client,
        ):
            design.sweep_designs(robot, designs[:2], poses[:20], client=client)  # warm-up
            t0 = time.perf_counter()
            remote = run(client)
            t_dask = time.perf_counter() - t0
        same = _same_dataset(local, remote)
        rows.append(
            Row(
                method="design.sweep_designs, LocalCluster 2 workers",
                solves=n,
                seconds=t_dask,
                note=f"identical to local: {same}",
            )
        )
        notes.append(
            f"2-worker LocalCluster {t_dask:.1f} s: speed-up {t_local / t_dask:.2f}x over the "
            "local run (which already runs each sweep's Rust work on both cores)"
        )
    t0 = time.perf_counter()
    heavy = design.evaluate(robot, HEAVY_DESIGN, poses)
    t_heavy = time.perf_counter() - t0
    rows.append(
        Row(
            method=f"design.evaluate {HEAVY_DESIGN}".replace("'", ""),
            solves=poses.shape[0],
            seconds=t_heavy,
            note=f"median first platform frequency "
            f"{heavy.objectives['median_platform_frequency']:.1f} Hz",
        )
    )
    notes.append(
        f"cost per design grows with the cable modes below the first platform mode: the "
        f"12 mm steel design takes {t_heavy:.1f} s ({t_heavy / (t_local / len(designs)):.0f}x "
        "the mean design above)"
    )
    ok = np.asarray(local["status"]) == "ok"
    f = np.asarray(local["worst_platform_frequency"])[ok]
    notes.append(
        f"{int(ok.sum())} designs ok; worst platform frequency over the designs "
        f"{np.nanmin(f):.2f}-{np.nanmax(f[np.isfinite(f)]):.2f} Hz; load average "
        f"{_load_average()}"
    )
    return SectionResult(title=title, rows=rows, baseline=base, notes=notes)


@section("identification")
def bench_identification(cfg: Config) -> SectionResult:
    """One fit of EA and the loss factor of CoGiRo to 10 noisy natural frequencies."""
    title = "Identification (CoGiRo, EA and loss factor from 10 measured modes)"
    base = "identification.fit, 3 starts"
    robot, why = _load_robot("cogiro")
    if robot is None:
        return SectionResult(
            title=title, rows=[Row(method=base, solves=0, seconds=None, note=why)], baseline=base
        )
    from cdpr_fast import dynamics, identification, statics

    ea_factor, eta_true = 1.3, 0.02
    truth = robot.with_cable_properties(axial_stiffness=robot.axial_stiffness[0] * ea_factor)
    home = np.r_[robot.home_pose.position, 0.0, 0.0, 0.0]
    steps = ([0, 0, 0], [1.0, 0, 0], [0, 1.0, 0], [-1.0, -0.5, 0.5])
    rng = np.random.default_rng(cfg.seed)
    meas = []
    for step in steps:
        pose = home + np.r_[step, 0.0, 0.0, 0.0]
        st = statics.inverse_statics(truth, pose)
        md = dynamics.natural_frequencies(truth, st, platform_modes=3)
        zeta = identification.modal_damping(truth, st, md, eta_true)
        for f, z in zip(md.frequencies, zeta, strict=True):
            meas.append(
                identification.ModeMeasurement(
                    pose,
                    f * (1 + 0.01 * rng.standard_normal()),
                    damping_ratio=z * (1 + 0.05 * rng.standard_normal()),
                    sigma_frequency=0.01,
                    sigma_damping=0.05,
                )
            )
    meas = meas[:10]
    times: list[float] = []
    t, res = median_time(
        lambda: identification.fit(robot, meas, starts=3, seed=0),
        max(1, min(cfg.repeats, 3)),
        times=times,
    )
    ea_true = robot.axial_stiffness[0] * ea_factor
    rows = [
        Row(
            method=base,
            solves=1,
            seconds=t,
            max_rel_diff=abs(res.values[0] / ea_true - 1),
            note="max rel diff: fitted EA vs the truth",
        )
    ]
    notes = [
        f"one fit {t:.2f} s (best {min(times):.2f} s; target <= 5 s); EA {res.values[0]:.4g} N "
        f"(truth {ea_true:.4g}, error {100 * (res.values[0] / ea_true - 1):+.2f} %), "
        f"loss factor {res.loss_factor:.4f} (truth {eta_true}, error "
        f"{100 * (res.loss_factor / eta_true - 1):+.1f} %)",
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
