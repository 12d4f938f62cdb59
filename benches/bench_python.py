"""Benchmarks of cdpr_fast from Python against peer implementations.

Run ``python benches/bench_python.py [--n N] [--sections catenary,catenary_big]``. Each section
is a function registered in ``SECTIONS``; it times every method on the *same* cases, prints
microseconds per solve, the ratio to the section's baseline (cdpr_fast batch) and the largest
disagreement of each method with the reference solution, so that a faster method is never one
that solves a different problem. Timings are medians over ``--repeats`` runs of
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

Later sections (robot statics vs SciPy SLSQP and a MoorPy equilibrium model, DSM frequency
search vs NumPy) register themselves the same way with ``@section("name")``.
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
        Largest ``max(|dFx|, |dFz|) / tension`` against the section's reference, over the cases
        both solved; None if not compared.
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


Section = Callable[[Config], SectionResult]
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


def median_time(func: Callable[[], T], repeats: int) -> tuple[float, T]:
    """Median wall time of ``func()`` over ``repeats`` runs after one warm-up run.

    Parameters
    ----------
    func : callable
        The work to time, without arguments.
    repeats : int
        Number of timed runs (>= 1).

    Returns
    -------
    seconds : float
        Median time of one run [s].
    result
        The return value of the warm-up run.
    """
    result = func()
    times = []
    with _gc_off():
        for _ in range(repeats):
            t0 = time.perf_counter()
            func()
            times.append(time.perf_counter() - t0)
    return statistics.median(times), result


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
    cfg = Config(
        n=args.n,
        n_loop=args.n_loop,
        repeats=args.repeats,
        big=args.big,
        seed=args.seed,
        ea_over_wl_max=args.ea_over_wl_max,
    )
    print(_versions())
    print(f"{platform.platform()}, {os.cpu_count()} logical CPUs")
    t0 = time.perf_counter()
    for name in names:
        print_section(SECTIONS[name](cfg))
    print(f"\n(total {time.perf_counter() - t0:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
