"""Command-line interface ``cdpr-fast``.

Each subcommand reads a robot TOML file, takes ``--pose x y z [rx ry rz]`` (default: the file's
``home_pose``; negative values are fine: ``--pose -0.1 0 1``), prints a readable table, or JSON
with ``--json``. Errors are one line on stderr and exit code 2; warnings of the analyses are one
line each on stderr. Long work (``workspace``, ``report``) shows a progress bar (tqdm) on stderr
when it is a terminal. Ctrl-C prints ``cdpr-fast: interrupted`` and exits with code 130 (a report
interrupted midway leaves its directory as it was); a closed output pipe (``| head``) ends the
command quietly with code 0.

Sizes from the command line are limited, checked before anything is computed: at most
:data:`~cdpr_fast.analysis.MAX_WORKSPACE_POSES` (10⁶) poses per workspace grid
(``--max-poses`` raises it), :data:`~cdpr_fast.dynamics.MAX_FREQUENCIES` (10⁶) FRF frequencies
(``--max-frequencies``), :data:`~cdpr_fast.dynamics.MAX_MODES` (10⁴) DSM modes
(``--max-modes``); frequencies at most :data:`~cdpr_fast.analysis.MAX_FREQUENCY_HZ` (10⁶ Hz) and
grid coordinates within ±:data:`~cdpr_fast.workspace.MAX_COORDINATE` (10⁶ m).

Subcommands: ``statics``, ``stiffness``, ``modes``, ``frf``, ``workspace``, ``report``,
``trajectory``, ``feasible`` (docs/feasible-workspace.md#command-line), ``fit``
(docs/identification.md#command-line); where they take a
robot file, the name of a bundled robot (``cogiro``, ``r8``, ...) works too. ``examples``
lists the bundled robots; ``caspr`` imports a CASPR model into a robot file (docs/caspr.md);
``design`` runs a design study file (docs/design.md#command-line).

This module only parses arguments and prints: the numbers come from :mod:`cdpr_fast.analysis`
(re-exported here: :func:`statics_data`, :func:`modes_data`, ...), the report from
:func:`cdpr_fast.report.write_report`.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any, NoReturn, TextIO

import numpy as np

from . import __version__, examples
from . import design as design_study
from .analysis import (
    MAX_FREQUENCIES,
    MAX_FREQUENCY_HZ,
    MAX_MODES,
    MAX_WORKSPACE_POSES,
    MODE_METHODS,
    STIFFNESS_MODELS,
    SWEEP_QUANTITIES,
    PoseAnalysis,
    ProgressCallback,
    check_limit,
    default_frf_band,
    default_workspace_box,
    feasible_data,
    frf_data,
    jsonable,
    modes_data,
    statics_data,
    stiffness_data,
    workspace_data,
)
from .datasets import (
    FORMATS,
    check_output,
    require_xarray,
    stack,
    stiffness_dataset,
    sweep_units,
    with_frf_peaks,
    with_pose,
    write,
)
from .errors import CdprError, InvalidInputError
from .pose import Pose
from .report import design_report, report_files, write_report
from .robot import Robot
from .workspace import MAX_COORDINATE

__all__ = [
    "COMMANDS",
    "EXIT_INTERRUPTED",
    "MODE_METHODS",
    "build_parser",
    "default_frf_band",
    "default_workspace_box",
    "frf_data",
    "main",
    "modes_data",
    "progress_bar",
    "statics_data",
    "stiffness_data",
    "workspace_data",
]


EXIT_INTERRUPTED = 130
"""Exit code after Ctrl-C (128 + SIGINT, as shells report it)."""

DEFAULT_PLATFORM_MODES = 6
"""Platform modes of ``cdpr-fast modes`` without ``--n-modes``/``--fmax``/``--platform-modes``."""


@contextmanager
def progress_bar(
    label: str, *, unit: str = "step", stream: TextIO | None = None, enabled: bool | None = None
) -> Iterator[ProgressCallback | None]:
    """A tqdm progress bar, as the ``progress(done, total)`` callback of long work.

    Parameters
    ----------
    label : str
        Text before the bar.
    unit : str, optional
        What is counted (shown in the rate).
    stream : file-like, optional
        Where to draw (default ``sys.stderr``).
    enabled : bool, optional
        Draw at all; default: only when ``stream`` is a terminal (logs and pipes never get
        carriage returns).

    Yields
    ------
    callable (done, total) or None
        The callback that redraws the bar (None when disabled: pass it on, it means silent).
        The bar is closed (its line ended) on exit.
    """
    out = sys.stderr if stream is None else stream
    if enabled is None:
        isatty = getattr(out, "isatty", None)
        enabled = bool(isatty()) if callable(isatty) else False
    if not enabled:
        yield None
        return
    from tqdm import tqdm

    bars: list[Any] = []  # the bar, made at the first call (when the total is known)

    def update(done: int, total: int) -> None:
        if not bars:
            bars.append(tqdm(total=total, desc=label, file=out, unit=unit, leave=True))
        bar = bars[0]
        if bar.total != total:
            bar.total = total
        bar.update(done - bar.n)

    try:
        yield update
    finally:
        for bar in bars:
            bar.close()


def _pose(robot: Robot, values: Sequence[float] | None) -> Pose:
    if values is None:
        if robot.home_pose is None:
            raise CdprError(f"{robot.name}: no --pose given and the robot file has no home_pose")
        return robot.home_pose
    if len(values) not in (3, 6):
        raise CdprError(f"--pose: expected 3 or 6 numbers, got {len(values)}")
    v = np.zeros(6)
    v[: len(values)] = values
    return Pose(position=v[:3], rotation=v[3:])


def _table(headers: Sequence[str], rows: Sequence[Sequence[Any]], floatfmt: str = ".6g") -> str:
    cells = [[f"{c:{floatfmt}}" if isinstance(c, float) else str(c) for c in r] for r in rows]
    widths = [max([len(h), *(len(r[i]) for r in cells)]) for i, h in enumerate(headers)]
    line = "  ".join(h.rjust(w) for h, w in zip(headers, widths, strict=True))
    body = ["  ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)) for r in cells]
    return "\n".join([line, "-" * len(line), *body])


# -- result files (--out) ---------------------------------------------------------------------


def _opt_out(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="FILE",
        help="also write the results to FILE, by extension: .nc (netCDF), .csv (a table, units "
        "in the header), .json; needs xarray (docs/results.md)",
    )
    p.add_argument("--overwrite", action="store_true", help="replace an existing --out file")


def _out_path(
    args: argparse.Namespace, formats: Sequence[str] = FORMATS, what: str = "a file name"
) -> Path | None:
    """``--out``, checked before any work: its extension, its directory, an existing file."""
    if getattr(args, "out", None) is None:
        return None
    out = Path(args.out)
    if out.suffix.lower() not in formats:
        names = ", ".join(formats[:-1]) + " or " + formats[-1] if len(formats) > 1 else formats[0]
        raise InvalidInputError.of("--out", f"expected {what} ending in {names}, got {out.name!r}")
    if os.path.lexists(out) and not args.overwrite:
        raise InvalidInputError.of("--out", f"{out} exists (pass --overwrite to replace it)")
    try:
        check_output(out, overwrite=True, formats=formats)
    except InvalidInputError as exc:
        raise InvalidInputError.of("--out", str(exc).removeprefix("path: ")) from None
    if formats is FORMATS:
        require_xarray()
    return out


def _report_dir(args: argparse.Namespace) -> Path | None:
    """``--report``, checked before any work: a directory, or a path that does not exist."""
    if args.report is not None and args.report.exists() and not args.report.is_dir():
        raise InvalidInputError.of("--report", f"{args.report} exists and is not a directory")
    return args.report


def _write_out(dataset: Any, out: Path, args: argparse.Namespace) -> str:
    """Write ``dataset`` to ``--out`` (whole or not at all); its path."""
    return str(write(dataset, out, overwrite=bool(args.overwrite)))


def _wrote(text: str, d: dict[str, Any]) -> str:
    return text + (f"\nwrote {d['out']}" if d.get("out") else "")


# -- statics, stiffness -----------------------------------------------------------------------


def _cmd_statics(robot: Robot, pose: Pose, args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    out = _out_path(args)
    if out is None:
        d = statics_data(robot, pose)
    else:
        an = PoseAnalysis.solve(robot, pose)
        d = an.statics_table()
        members = {"catenary": an.catenary.to_xarray(), "spring": an.spring.to_xarray()}
        d["out"] = _write_out(stack(members, "model"), out, args)
    c, s = d["catenary"], d["spring"]
    rows = [
        [
            name,
            float(c["tensions"][i]),
            float(c["tensions_exit"][i]),
            float(s["tensions"][i]),
            float(c["unstrained_lengths"][i]),
            float(s["unstrained_lengths"][i]),
            float(1e3 * (c["unstrained_lengths"][i] - s["unstrained_lengths"][i])),
            ("min" if c["at_min"][i] else "max" if c["at_max"][i] else ""),
        ]
        for i, name in enumerate(d["cables"])
    ]
    text = (
        f"{robot.name}: inverse statics at pose {np.round(pose.as_array(), 6).tolist()}\n"
        + _table(
            [
                "cable",
                "τ_B cat [N]",
                "τ_A cat [N]",
                "τ spring [N]",
                "L0 cat [m]",
                "L0 spring [m]",
                "ΔL0 [mm]",
                "bound",
            ],
            rows,
        )
        + f"\ncatenary residual {c['residual']:.2e} N after {c['nit']} iterations"
    )
    return d, _wrote(text, d)


def _cmd_stiffness(
    robot: Robot, pose: Pose, args: argparse.Namespace
) -> tuple[dict[str, Any], str]:
    out = _out_path(args)
    if out is None:
        d = stiffness_data(robot, pose)
    else:
        an = PoseAnalysis.solve(robot, pose)
        d = an.stiffness_table()
        d["out"] = _write_out(stiffness_dataset(robot, pose, an.stiffness_matrices), out, args)
    labels = ["x", "y", "z", "rx", "ry", "rz"][: robot.dof]
    rows = [
        [
            lab,
            "N/m" if i < 3 else "N m/rad",
            *(float(d[m]["matrix"][i, i]) for m in STIFFNESS_MODELS),
        ]
        for i, lab in enumerate(labels)
    ]
    eig = [
        [f"λ{i + 1}", *(float(d[m]["eigenvalues"][i]) for m in STIFFNESS_MODELS)]
        for i in range(robot.dof)
    ]
    head = ["", "catenary", "spring", "spring-geom."]
    text = (
        f"{robot.name}: Cartesian stiffness at pose {np.round(pose.as_array(), 6).tolist()}\n"
        f"diagonal [N/m | N m/rad]\n{_table(['', 'unit', *head[1:]], rows, '.4e')}\n\n"
        f"eigenvalues\n{_table(head, eig, '.4e')}"
    )
    return d, _wrote(text, d)


# -- modes ------------------------------------------------------------------------------------


def _cmd_modes(robot: Robot, pose: Pose, args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    plain = args.n_modes is not None or args.fmax is not None
    n_modes = args.n_modes
    if not plain:
        n_modes = 12  # the JSON keeps the plain list of the 12 lowest of each method
    platform_modes = args.platform_modes
    if platform_modes is None and not plain:
        platform_modes = DEFAULT_PLATFORM_MODES
    options: dict[str, Any] = {
        "n_modes": n_modes,
        "fmax": args.fmax,
        "max_modes": args.max_modes,
        "platform_modes": platform_modes,
    }
    out = _out_path(args)
    if out is None:
        d = modes_data(robot, pose, **options)
    else:
        an = PoseAnalysis.solve(robot, pose)
        d = an.modes_table(**options)
        d["out"] = _write_out(_modes_dataset(an, d, args.max_modes), out, args)
    parts = [_modes_list_text(robot, pose, d, args)] if plain else []
    if platform_modes is not None:
        parts.append(_platform_modes_text(robot, pose, d["platform_modes"]))
    return d, _wrote("\n\n".join(parts), d)


def _modes_dataset(an: PoseAnalysis, d: dict[str, Any], max_modes: int) -> Any:
    """The modes of the table ``d`` side by side along ``modes``, as one dataset.

    Each method's plain list (``spring``, ``spring-geometric``, ``sag-static``, ``dsm``) and the
    platform-mode selection (``dsm-platform``), as computed for the table (kept by ``an``, not
    searched again).
    """
    lists: dict[str, Any] = {
        m: an.modes(m, n_modes=d["n_modes"], fmax=d["fmax"], max_modes=max_modes).to_xarray()
        for m in MODE_METHODS
    }
    if "platform_modes" in d:
        k = d["platform_modes"]["platform_modes"]
        selection = an.mode_pairs(platform_modes=k, max_modes=max_modes)["dsm"]
        lists["dsm-platform"] = selection.to_xarray()
    return with_pose(stack(lists, "modes"), an.robot, an.pose)


def _modes_list_text(robot: Robot, pose: Pose, d: dict[str, Any], args: argparse.Namespace) -> str:
    """The plain list: the lowest modes of each method side by side."""
    ms = d["methods"]
    rows_n = max(len(ms[m]["frequencies"]) for m in MODE_METHODS)
    rows = []
    for i in range(rows_n):
        row: list[Any] = [i + 1]
        for m in MODE_METHODS:
            f = ms[m]["frequencies"]
            row.append(float(f[i]) if i < len(f) else "")
        dsm = ms["dsm"]
        if i < len(dsm["frequencies"]):
            share = float(dsm["cable_energy_share"][i])
            row += [dsm["labels"][i], f"{share:.2f}" if np.isfinite(share) else ""]
        else:
            row += ["", ""]
        rows.append(row)
    head = ["#", "spring", "spring-geom.", "sag-static", "DSM", "DSM mode", "cable share"]
    labels = ms["dsm"]["labels"]
    n_cable = sum(lab == "cable" for lab in labels)
    plat = [i for i, lab in enumerate(labels) if lab == "platform"]
    summary = f"DSM: {n_cable} of {len(labels)} listed modes are cable modes"
    if rows_n == 0:
        summary = f"no natural frequency of any method lies below --fmax {args.fmax:g} Hz"
    elif not labels:
        summary = f"DSM: no natural frequency lies below --fmax {args.fmax:g} Hz"
    elif plat:
        summary += (
            f"; first platform mode #{plat[0] + 1} at "
            f"{float(ms['dsm']['frequencies'][plat[0]]):.6g} Hz"
        )
    else:
        summary += "; no platform mode among them (raise --n-modes or --fmax)"
    return (
        f"{robot.name}: natural frequencies [Hz] at pose "
        f"{np.round(pose.as_array(), 6).tolist()}\n" + _table(head, rows, ".5g") + "\n" + summary
    )


def _platform_modes_text(robot: Robot, pose: Pose, pm: dict[str, Any]) -> str:
    """The first platform modes of the DSM, the cable modes around them, the paired modes."""
    dsm = pm["dsm"]
    k = pm["platform_modes"]
    threshold, band = dsm["platform_threshold"], dsm["cable_band"]
    statics = [m for m in MODE_METHODS if m != "dsm"]
    partner = {m: {p["index_b"]: (p["index_a"], p["mac"]) for p in pm["pairs"][m]} for m in statics}
    rows = []
    for i, f in enumerate(dsm["frequencies"]):
        near = dsm["nearby_cable_modes"][i]
        n_near = len(near["number"])
        cable = "none"
        if n_near:
            lo, hi = min(near["frequency"]), max(near["frequency"])
            cable = f"{n_near} in {lo:.4g}–{hi:.4g} Hz, share <= {max(near['platform_share']):.2f}"
        row: list[Any] = [
            i + 1,
            int(dsm["mode_numbers"][i]),
            float(f),
            dsm["direction"][i],
            f"{float(dsm['platform_share'][i]):.3f}",
            cable,
        ]
        for m in statics:
            if i in partner[m]:
                j, mac = partner[m][i]
                row.append(float(pm["statics"][m]["frequencies"][j]))
                if m == "spring":
                    row.append(f"{mac:.3f}")
            else:
                row += ["–", "–"] if m == "spring" else ["–"]
        rows.append(row)
    head = ["#", "DSM #", "DSM [Hz]", "direction", "platform share", f"cable modes ±{band:.0%}"]
    head += ["spring [Hz]", "MAC", "spring-geom. [Hz]", "sag-static [Hz]"]
    title = (
        f"{robot.name}: first {k} platform mode{'s' if k != 1 else ''} of the DSM (platform "
        f"share > {threshold:g}), "
        f"at pose {np.round(pose.as_array(), 6).tolist()}"
    )
    lines = [title, _table(head, rows, ".5g")] if rows else [title]
    spring = pm["statics"]["spring"]
    pairs = pm["pairs"]["spring"]
    if pairs:
        lines.append("spring ↔ DSM (one to one by the MAC of the platform motions):")
        lines += [
            f"  spring {p['frequency_a']:.4g} Hz ↔ DSM {p['frequency_b']:.4g} Hz "
            f"({p['direction']}), MAC {p['mac']:.3f}"
            for p in pairs
        ]
    paired = {p["index_a"] for p in pairs}
    lone = [
        f"{float(f):.4g} Hz ({spring['direction'][j]})"
        for j, f in enumerate(spring["frequencies"])
        if j not in paired
    ]
    n = len(dsm["frequencies"])
    if lone and n < k:  # the search covered every platform mode of the DSM
        lines.append(
            "spring modes with no DSM platform mode (the DSM spreads their motion over cable "
            "modes): " + ", ".join(lone)
        )
    elif lone:
        lines.append("spring modes not paired with the DSM modes listed: " + ", ".join(lone))
    if n < k:
        lines.append(
            (f"only {n} DSM mode{'s' if n != 1 else ''}" if n else "no DSM mode")
            + f" with a platform share above {threshold:g}: none above "
            f"{dsm['search_top']:.4g} Hz has more than {dsm['residual_share']:.2g} "
            "(mass completeness, docs/dynamics.md#platform-modes)"
        )
    return "\n".join(lines)


def _opts_modes(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--n-modes",
        type=int,
        default=None,
        help="the plain list of the lowest modes per method (at most --max-modes)",
    )
    p.add_argument(
        "--fmax",
        type=float,
        default=None,
        help=f"the plain list of the modes below FMAX [Hz] (at most {MAX_FREQUENCY_HZ:g} Hz)",
    )
    p.add_argument(
        "--platform-modes",
        type=int,
        default=None,
        metavar="K",
        help=f"the first K platform modes of the DSM, the cable modes around them and the "
        f"static models' modes paired with them (the default view, K = "
        f"{DEFAULT_PLATFORM_MODES}, when neither --n-modes nor --fmax is given)",
    )
    _opt_max_modes(p)
    _opt_out(p)


def _opt_max_modes(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--max-modes",
        type=int,
        default=MAX_MODES,
        metavar="N",
        help=f"most DSM modes of one search (default {MAX_MODES}): a larger --n-modes, or more "
        "modes below --fmax, is refused before the search",
    )


# -- frf --------------------------------------------------------------------------------------


def _cmd_frf(robot: Robot, pose: Pose, args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    options: dict[str, Any] = {
        "fmin": args.fmin,
        "fmax": args.fmax,
        "n": args.n,
        "dof": args.dof,
        "damping": args.damping,
        "max_frequencies": args.max_frequencies,
    }
    out = _out_path(args)
    if out is None:
        d = frf_data(robot, pose, **options)
    else:
        an = PoseAnalysis.solve(robot, pose)
        d = an.frf_table(**options)
        lo = an.frf_band[0] if args.fmin is None else args.fmin
        hi = an.frf_band[1] if args.fmax is None else args.fmax
        # The FRF of the table (the same frequencies), whole: every entry H_ij.
        frf = an.frf(
            np.linspace(lo, hi, args.n),
            damping=args.damping,
            max_frequencies=args.max_frequencies,
        )
        ds = with_frf_peaks(with_pose(frf.to_xarray(), robot, pose), d["peaks"], args.dof)
        d["out"] = _write_out(ds, out, args)
    name = ["x", "y", "z", "rx", "ry", "rz"][d["dof"]]
    unit = "m/N" if d["dof"] < 3 else "rad/(N m)"
    peaks = d["peaks"]
    with_direction = any(pk["direction"] is not None for pk in peaks)
    rows = []
    for i, pk in enumerate(peaks):
        tied = pk["mode_index"] is not None
        row: list[Any] = [
            i + 1,
            float(pk["frequency"]),
            float(pk["magnitude"]),
            f"{pk['phase']:.3f}",
            pk["mode_index"] + 1 if tied else "–",
            float(pk["mode_frequency"]) if tied else "–",
            pk["label"] if tied else "none",
        ]
        if with_direction:
            row.append(pk["direction"] or "")
        rows.append(row)
    head = ["#", "frequency [Hz]", f"|H| [{unit}]", "phase [rad]", "DSM mode #", "mode [Hz]"]
    head += ["mode", "direction"] if with_direction else ["mode"]
    f = d["frequencies"]
    text = (
        f"{robot.name}: peaks of |H_{name}{name}| (DSM, loss factor {d['damping']:g}) from "
        f"{f[0]:.4g} to {f[-1]:.4g} Hz, {f.size} points, at pose "
        f"{np.round(pose.as_array(), 6).tolist()}\n" + _table(head, rows, ".5g")
    )
    if not rows:
        text += f"\nno peak of |H_{name}{name}| lies in the band"
    else:
        n_plat = sum(pk["label"] == "platform" for pk in peaks)
        text += (
            f"\n{n_plat} of {len(peaks)} peaks are platform modes (each peak is tied to the DSM "
            "mode within its half-power band with the largest modal term; # from the lowest)"
        )
    return d, _wrote(text, d)


def _opts_frf(p: argparse.ArgumentParser) -> None:
    p.add_argument("--fmin", type=float, default=None, help="lowest frequency [Hz] (default 0)")
    p.add_argument(
        "--fmax",
        type=float,
        default=None,
        help="highest frequency [Hz] (default: 1.2 x the highest spring-geometric mode, "
        f"at most 20 %% of the lowest axial cable frequency; at most {MAX_FREQUENCY_HZ:g} Hz)",
    )
    p.add_argument(
        "--n",
        type=int,
        default=4000,
        help="number of frequencies (default 4000; at most --max-frequencies)",
    )
    p.add_argument(
        "--max-frequencies",
        type=int,
        default=MAX_FREQUENCIES,
        metavar="N",
        help=f"most frequencies of --n (default {MAX_FREQUENCIES}; each costs dof² complex "
        "numbers, 576 bytes at 6 DOF)",
    )
    p.add_argument(
        "--dof", type=int, default=2, help="degree of freedom 0..5 = x y z rx ry rz (default 2)"
    )
    p.add_argument("--damping", type=float, default=0.01, help="cable loss factor (0.01)")
    _opt_out(p)


# -- workspace --------------------------------------------------------------------------------


def _coordinate(option: str, value: float) -> float:
    if not math.isfinite(value):
        raise InvalidInputError.of(option, f"expected finite coordinates [m], got {value}")
    if abs(value) > MAX_COORDINATE:
        raise InvalidInputError.of(
            option, f"expected coordinates within ±{MAX_COORDINATE:g} m, got {value:g}", value
        )
    return float(value)


def _axis_range(
    name: str, values: Sequence[float] | None, default: Any, max_poses: int = MAX_WORKSPACE_POSES
) -> Any:
    """One grid axis from ``--x``, ``--y`` or ``--z``: a value or ``(lo, hi, n)``, checked."""
    option = f"--{name}"
    if values is None:
        return default
    if len(values) == 1:
        return _coordinate(option, values[0])
    if len(values) != 3:
        raise InvalidInputError.of(
            option,
            f"expected LO HI N (N a positive integer) or one value, got {len(values)} numbers",
        )
    lo, hi = _coordinate(option, values[0]), _coordinate(option, values[1])
    n = values[2]
    if not (math.isfinite(n) and n == int(n) and n >= 1):
        raise InvalidInputError.of(
            option, f"the number of points N must be a positive integer, got {n:g}", n
        )
    if n > max_poses:
        raise InvalidInputError.of(
            option,
            f"N = {n:g} points is more than the limit of {max_poses} poses (raise it with "
            "--max-poses)",
            n,
        )
    return (lo, hi, int(n))


def _cmd_workspace(
    robot: Robot, pose: Pose, args: argparse.Namespace
) -> tuple[dict[str, Any], str]:
    out = _out_path(args)
    load: Any = None
    if args.load is not None:
        if len(args.load) not in (1, 6):
            raise InvalidInputError(
                f"--load: expected an added mass [kg] or a wrench (6 numbers), got "
                f"{len(args.load)} numbers"
            )
        load = float(args.load[0]) if len(args.load) == 1 else list(args.load)
    max_poses = check_limit("--max-poses", args.max_poses, "--max-poses", sys.maxsize)
    check_limit("--n", args.n, "--max-poses", max_poses)
    axes = {ax: _axis_range(ax, getattr(args, ax), None, max_poses) for ax in ("x", "y", "z")}
    with progress_bar("sweep", unit="chunk") as progress:
        d, res = workspace_data(
            robot,
            pose,
            **axes,
            n=args.n,
            quantities=args.quantities,
            load=load,
            progress=progress,
            max_poses=max_poses,
        )
    if out is not None:
        d["out"] = _write_out(res.to_xarray(), out, args)
    rows = [
        [name, sweep_units(name), s["finite"], s["min"], s["median"], s["max"]]
        for name, s in d["summary"].items()
    ]
    counts = ", ".join(f"{k}: {v}" for k, v in d["status_counts"].items())
    head = ["quantity", "unit", "finite", "min", "median", "max"]
    text = (
        f"{robot.name}: workspace sweep of {d['n_poses']} poses (grid {d['grid_shape']}), "
        f"status {counts}\n" + _table(head, rows, ".5g")
    )
    return d, _wrote(text, d)


def _opts_workspace(p: argparse.ArgumentParser) -> None:
    for ax in ("x", "y"):
        p.add_argument(
            f"--{ax}",
            type=float,
            nargs="+",
            metavar="V",
            help=f"{ax} axis: LO HI N [m] or one value (default: 60 %% of the exit-point box)",
        )
    p.add_argument(
        "--z", type=float, nargs="+", metavar="V", help="LO HI N or one value (default: pose z)"
    )
    p.add_argument("--n", type=int, default=9, help="points per default axis (default 9)")
    _opt_max_poses(p, "the grid")
    p.add_argument(
        "--quantities",
        nargs="+",
        choices=SWEEP_QUANTITIES,
        default=None,
        help="what to compute at each pose (default: all)",
    )
    p.add_argument(
        "--load",
        type=float,
        nargs="+",
        metavar="V",
        help="load of the pose error: added mass [kg] or a wrench (6 numbers) "
        "(default: the sweep's, 10 %% of the platform mass)",
    )
    _opt_out(p)


def _opt_max_poses(p: argparse.ArgumentParser, what: str) -> None:
    p.add_argument(
        "--max-poses",
        type=int,
        default=MAX_WORKSPACE_POSES,
        metavar="N",
        help=f"most poses of {what} (default {MAX_WORKSPACE_POSES}), checked before the "
        f"sweep; coordinates lie within ±{MAX_COORDINATE:g} m",
    )


# -- report -----------------------------------------------------------------------------------


def _robot_text(path: str) -> str | None:
    """The robot file's text, echoed in the report (None if it cannot be read again)."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        try:
            return examples.text(path)
        except InvalidInputError:
            return None
    except (OSError, UnicodeDecodeError):
        return None


def _cmd_report(robot: Robot, pose: Pose, args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    t0 = time.perf_counter()
    shape = None if args.no_workspace else tuple(args.workspace_shape)
    max_poses = check_limit("--max-poses", args.max_poses, "--max-poses", sys.maxsize)
    if shape is not None:
        nx, ny = (check_limit("--workspace-shape", v, "--max-poses", max_poses) for v in shape)
        if nx * ny > max_poses:
            raise InvalidInputError.of(
                "--workspace-shape",
                f"{nx} × {ny} = {nx * ny} poses is more than the limit of {max_poses} (raise it "
                "with --max-poses)",
                float(nx * ny),
            )
    check_limit("--n-modes", args.n_modes, "--max-modes", args.max_modes)
    with progress_bar(f"report {robot.name}") as progress:
        index = write_report(
            robot,
            args.out,
            pose=pose,
            loads=args.loads,
            n_modes=args.n_modes,
            workspace_shape=shape,
            progress=progress,
            max_modes=args.max_modes,
            command=["cdpr-fast", *getattr(args, "argv", ["report", args.robot])],
            robot_toml=_robot_text(args.robot),
        )
    seconds = time.perf_counter() - t0
    files = report_files(index.parent)
    d = {"robot": robot.name, "index": str(index), "files": files, "seconds": seconds}
    return d, f"{robot.name}: wrote {index} ({len(files)} files) in {seconds:.1f} s"


def _opts_report(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--out",
        type=Path,
        required=True,
        help="output directory (created; the files of an earlier report there are replaced "
        "only once the new one is complete, other files are left alone)",
    )
    p.add_argument(
        "--loads",
        type=float,
        nargs="+",
        metavar="KG",
        help="added masses of the pose-error curves [kg] (default: 0 to half the platform mass)",
    )
    p.add_argument(
        "--n-modes", type=int, default=12, help="lowest DSM modes listed (12; at most --max-modes)"
    )
    _opt_max_modes(p)
    p.add_argument(
        "--workspace-shape",
        type=int,
        nargs=2,
        default=(9, 9),
        metavar=("NX", "NY"),
        help="grid of the workspace maps (default 9 9)",
    )
    p.add_argument("--no-workspace", action="store_true", help="skip the workspace maps")
    _opt_max_poses(p, "the workspace maps (NX x NY)")


def _cmd_trajectory(
    robot: Robot, pose: Pose, args: argparse.Namespace
) -> tuple[dict[str, Any], str]:
    """Inverse statics along the poses of a CSV path; the lengths to a CSV file (--out)."""
    from .path import read_csv
    from .statics import trajectory

    poses, times = read_csv(args.path)
    load = args.load[0] if args.load is not None and len(args.load) == 1 else args.load
    tr = trajectory(robot, poses, times=times, load=load)
    out = None
    if args.out is not None:
        out = tr.save(args.out, overwrite=args.overwrite)
    ok = tr.success
    diff_mm = 1e3 * tr.length_difference[ok]
    data = {
        "robot": robot.name,
        "poses": int(poses.shape[0]),
        "solved": int(ok.sum()),
        "status": tr.status.tolist(),
        "messages": tr.messages,
        "unstrained_lengths": tr.unstrained_lengths.tolist(),
        "length_difference": tr.length_difference.tolist(),
        "out": None if out is None else str(out),
    }
    lines = [f"{robot.name}: {int(ok.sum())} of {poses.shape[0]} poses solved"]
    if ok.any():
        lines.append(
            f"sag compensation L0 - L0_spring [mm]: min {np.min(diff_mm):.3f}, "
            f"max {np.max(diff_mm):.3f}"
        )
    first_bad = np.flatnonzero(~ok)
    if first_bad.size:
        k = int(first_bad[0])
        lines.append(f"first failed pose {k} {np.round(poses[k], 4).tolist()}: {tr.messages[k]}")
    if out is not None:
        lines.append(f"wrote {out}")
    return data, "\n".join(lines)


def _opts_trajectory(p: argparse.ArgumentParser) -> None:
    p.add_argument("path", type=Path, help="CSV path: columns x,y,z[,rx,ry,rz][,t] (m, rad, s)")
    p.add_argument(
        "--out", type=Path, help="write the lengths and tensions per pose (.csv, units in header)"
    )
    p.add_argument("--overwrite", action="store_true", help="replace an existing --out file")
    p.add_argument(
        "--load",
        type=float,
        nargs="+",
        metavar="V",
        help="a load change (kg, or 6 wrench values) for the pose error at every pose",
    )


# -- feasible -----------------------------------------------------------------------------------


def _cmd_feasible(robot: Robot, pose: Pose, args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    box = None if args.box is None else (args.box[0], args.box[1])
    d = feasible_data(robot, pose, box=box, rays=args.rays)
    what = (
        "the platform weight"
        if box is None
        else f"the weight and a box of ±{box[0]:g} N, ±{box[1]:g} N m "
        f"({len(d['wrenches'])} vertices)"
    )
    cat, spr = d["models"]["catenary"], d["models"]["spring"]
    rows = [
        [axis, float(cat["margin"][k]), float(spr["margin"][k])]
        for k, axis in enumerate(cat["margin_axes"])
    ]
    lines = [
        f"{robot.name}: wrench feasibility at pose {np.round(pose.as_array(), 6).tolist()} "
        f"against {what}",
        *(
            f"  {m}: " + ("feasible" if e["feasible"] else "infeasible: " + e["message"])
            for m, e in d["models"].items()
        ),
        "capacity margin: the largest extra force [N] or moment [N m] along each axis",
        _table(["axis", "catenary", "spring"], rows, ".4g"),
    ]
    for m, e in d["models"].items():
        b = e.get("boundary")
        if b is not None:
            lines.append(
                f"{m} boundary, {len(b['radius'])} rays: radius {np.min(b['radius']):.4g}–"
                f"{np.max(b['radius']):.4g} m (±{b['tolerance']:g} m), {b['open']} open, "
                f"volume ≈ {b['volume']:.4g} m³"
            )
    return d, "\n".join(lines)


def _opts_feasible(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--box",
        type=float,
        nargs=2,
        metavar=("FORCE", "MOMENT"),
        help="also every vertex of a box of extra wrenches: ±FORCE [N], ±MOMENT [N m] per axis",
    )
    p.add_argument(
        "--rays",
        type=int,
        default=0,
        help="draw the feasible-workspace boundary along this many rays from the pose "
        "(default 0: none)",
    )


# -- fit --------------------------------------------------------------------------------------

FIT_PARAMETERS = {
    "ea": "axial_stiffness",
    "loss_factor": "loss_factor",
    "density": "linear_density",
}
"""The names of ``cdpr-fast fit --parameters`` and the fitted quantities they stand for."""

PARAMETER_UNITS = {"axial_stiffness": "N", "loss_factor": "-", "linear_density": "kg/m"}


def _fit_measurements(paths: Sequence[str], pose: Pose) -> tuple[list[Any], list[str]]:
    """The measurements of manifests (.toml) and FRF files (.csv, .nc at ``--pose``)."""
    from .identification import FrfMeasurement, read_frf, read_measurements

    meas: list[Any] = []
    sources: list[str] = []
    for path in paths:
        suffix = Path(path).suffix.lower()
        try:
            if suffix == ".toml":
                found = read_measurements(path)
            elif suffix in (".csv", ".nc"):
                frf = read_frf(path)
                if frf.output is None:
                    raise InvalidInputError.of(
                        "output", "the file names no output (a '# output = z' line)"
                    )
                found = [FrfMeasurement(pose, frf)]
            else:
                raise InvalidInputError.of(
                    "measurements", "expected a manifest (.toml) or an FRF file (.csv, .nc)"
                )
        except InvalidInputError as exc:
            err = InvalidInputError(f"{path}: {exc}")
            err.field, err.value = exc.field, exc.value
            raise err from None
        meas += found
        sources += [Path(path).name] * len(found)
    return meas, sources


def _fit_parameters(text: str | None, meas: Sequence[Any]) -> tuple[str, ...]:
    """``--parameters`` as fitted quantities; default EA, and η if damping was measured."""
    from .identification import FrfMeasurement, ModeMeasurement

    if text is None:
        damped = any(
            isinstance(m, FrfMeasurement)
            or (isinstance(m, ModeMeasurement) and m.damping_ratio is not None)
            for m in meas
        )
        return ("axial_stiffness", "loss_factor") if damped else ("axial_stiffness",)
    names = [t.strip() for t in text.split(",") if t.strip()]
    if not names:
        raise InvalidInputError.of(
            "--parameters", f"expected a list such as ea,loss_factor, got {text!r}"
        )
    for n in names:
        if n not in FIT_PARAMETERS:
            raise InvalidInputError.of(
                "--parameters", f"unknown parameter {n!r} (expected {', '.join(FIT_PARAMETERS)})"
            )
    return tuple(FIT_PARAMETERS[n] for n in names)


def _measurement_text(m: Any, dof: int) -> tuple[str, str]:
    """The kind of a measurement and what it is, for the residual table."""
    from .identification import FrfMeasurement, ModeMeasurement

    if isinstance(m, ModeMeasurement):
        return "mode", f"{m.frequency:.5g} Hz"
    if isinstance(m, FrfMeasurement):
        f = m.frf.frequencies
        return "frf", f"H_{m.frf.output}{m.frf.input or m.frf.output} {f[0]:.4g}–{f[-1]:.4g} Hz"
    load = m.load
    what = f"{float(load):g} kg" if np.ndim(load) == 0 else f"wrench {np.round(load, 4).tolist()}"
    return "pose_error", what


def _count(n: int, what: str) -> str:
    return f"{n} {what}{'' if n == 1 else 's'}"


def _cmd_fit(robot: Robot, pose: Pose, args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    """Fit EA (common or per cable), the loss factor and ρ to measurements; write the robot."""
    from .identification import fit, write_robot

    t0 = time.perf_counter()
    out = _out_path(args, (".toml",), "a robot file")
    _report_dir(args)
    meas, sources = _fit_measurements(args.measurements, pose)
    params = _fit_parameters(args.parameters, meas)
    if args.per_cable and "axial_stiffness" not in params:
        raise InvalidInputError.of("--per-cable", "needs ea among --parameters")
    axial = ("per_cable" if args.per_cable else "common") if "axial_stiffness" in params else None
    res = fit(
        robot,
        meas,
        axial_stiffness=axial,  # type: ignore[arg-type]
        loss_factor="loss_factor" in params,
        linear_density="linear_density" in params,
        initial_loss_factor=args.loss_factor,
        starts=args.starts,
    )
    seconds = time.perf_counter() - t0
    rows = []
    estimates = []
    for name, value, se, factor in zip(
        res.names, res.values, res.standard_errors, res.factors, strict=True
    ):
        key = name.split("[")[0]
        base = value / factor if key != "loss_factor" else res.initial_loss_factor
        rel = 100 * se / value if value else math.nan
        rows.append(
            [name, PARAMETER_UNITS[key], float(base), float(value), f"{se:.3g}", f"{rel:.2g}"]
        )
        estimates.append(
            {
                "name": name,
                "unit": PARAMETER_UNITS[key],
                "base": base,
                "value": value,
                "standard_error": se,
                "factor": factor,
            }
        )
    resid_rows = []
    for r in sorted(res.residual_table(), key=lambda r: int(r["measurement"])):
        kind, what = _measurement_text(meas[r["measurement"]], robot.dof)
        resid_rows.append(
            [
                r["measurement"],
                sources[r["measurement"]],
                kind,
                what,
                r["quantity"],
                r["n"],
                r["rms"],
                r["max"],
            ]
        )
    counts = {
        k: sum(_measurement_text(m, robot.dof)[0] == k for m in meas)
        for k in ("mode", "frf", "pose_error")
    }
    d: dict[str, Any] = {
        "robot": robot.name,
        "measurements": len(meas),
        "counts": counts,
        "estimates": estimates,
        "loss_factor": res.loss_factor,
        "mode_numbers": list(res.mode_numbers),
        "residuals": res.residual_table(),
        "cost": res.cost,
        "nfev": res.nfev,
        "seconds": seconds,
        "out": None,
        "report": None,
    }
    lines = [
        f"{robot.name}: fit of {len(meas)} measurements ({_count(counts['mode'], 'mode')}, "
        f"{_count(counts['frf'], 'FRF')}, {_count(counts['pose_error'], 'pose error')}) in "
        f"{seconds:.1f} s, {res.nfev} model "
        f"evaluations over {len(res.starts)} starts",
        _table(
            ["parameter", "unit", "base", "estimate", "std. error", "std. error [%]"], rows, ".6g"
        ),
        "",
        "residuals (model − measured) / sigma, per measurement",
        _table(
            ["#", "file", "kind", "measured", "quantity", "n", "rms [σ]", "max [σ]"],
            resid_rows,
            ".3g",
        ),
        f"cost ½Σr² = {res.cost:.6g} over {res.residuals.size} residuals",
    ]
    if out is not None:
        d["out"] = str(write_robot(res, out, overwrite=bool(args.overwrite)))
        lines.append(f"wrote {out}")
    if args.report is not None:
        from .report import measurement_report

        page = measurement_report(
            robot,
            res,
            meas,
            args.report,
            command=["cdpr-fast", *getattr(args, "argv", ["fit", args.robot])],
        )
        d["report"] = str(page)
        lines.append(f"wrote {page}")
    return d, "\n".join(lines)


def _opts_fit(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "measurements",
        nargs="+",
        help="measurement manifests (.toml, docs/identification.md#measurement-files) or FRF "
        "files (.csv, .nc: measured at --pose, labels in the file)",
    )
    p.add_argument(
        "--parameters",
        default=None,
        metavar="LIST",
        help="what to fit, comma-separated from ea, loss_factor, density (default: ea, and "
        "loss_factor when damping ratios or FRFs were measured)",
    )
    p.add_argument(
        "--per-cable", action="store_true", help="one EA per cable (default: one for all)"
    )
    p.add_argument(
        "--loss-factor",
        type=float,
        default=0.01,
        help="starting (or held) cable loss factor (0.01)",
    )
    p.add_argument("--starts", type=int, default=3, help="starts of the least squares (default 3)")
    p.add_argument(
        "--out", type=Path, default=None, metavar="FILE", help="write the fitted robot file (.toml)"
    )
    p.add_argument("--overwrite", action="store_true", help="replace an existing --out file")
    p.add_argument(
        "--report",
        type=Path,
        default=None,
        metavar="DIR",
        help="write the measurement comparison page (measurements.html) into DIR",
    )


# -- the parser -------------------------------------------------------------------------------

Command = Callable[[Robot, Pose, argparse.Namespace], tuple[dict[str, Any], str]]

COMMANDS: dict[str, tuple[str, Command]] = {
    "statics": ("tensions and unstrained lengths, catenary vs spring", _cmd_statics),
    "stiffness": ("6x6 Cartesian stiffness of the three models", _cmd_stiffness),
    "modes": ("natural frequencies: spring, spring-geometric, sag-static, DSM", _cmd_modes),
    "frf": ("receptance H_jj of the DSM model: its peaks, tied to natural frequencies", _cmd_frf),
    "workspace": ("sweep a grid of poses and summarise the maps", _cmd_workspace),
    "report": ("write a self-contained HTML report with figures", _cmd_report),
    "trajectory": ("sag-compensated cable lengths along a path of poses (CSV)", _cmd_trajectory),
    "feasible": ("wrench feasibility, capacity margin and workspace boundary", _cmd_feasible),
    "fit": ("fit the cables' EA, loss factor and density to measurements", _cmd_fit),
}

OPTIONS: dict[str, Callable[[argparse.ArgumentParser], None]] = {
    "statics": _opt_out,
    "stiffness": _opt_out,
    "modes": _opts_modes,
    "frf": _opts_frf,
    "workspace": _opts_workspace,
    "report": _opts_report,
    "trajectory": _opts_trajectory,
    "feasible": _opts_feasible,
    "fit": _opts_fit,
}
"""Extra options of each subcommand (on top of ``robot``, ``--pose`` and ``--json``)."""


def _cmd_examples(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    """The bundled robots: name, cables, platform kind and mass."""
    rows = []
    for name in examples.names():
        robot = Robot.example(name)
        rows.append([name, robot.name, robot.m, robot.platform.kind, robot.platform.mass])
    data = {
        "examples": [
            {"name": r[0], "robot": r[1], "cables": r[2], "platform": r[3], "mass": r[4]}
            for r in rows
        ]
    }
    head = ["name", "robot", "cables", "platform", "mass [kg]"]
    text = _table(head, rows, ".6g") + "\nuse a name where a robot file is expected"
    return data, text


def _opts_examples(p: argparse.ArgumentParser) -> None:
    del p  # no options of its own


def _cmd_caspr(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    """Import a CASPR model (a folder, or the bodies and cables files) into a robot file."""
    material: dict[str, float] = {}
    for key in ("linear_density", "axial_stiffness", "youngs_modulus", "diameter", "area"):
        value = getattr(args, key)
        if value is not None:
            material[key] = value
    files = list(args.files)
    if len(files) not in (1, 2):
        raise InvalidInputError.of(
            "files", f"expected a CASPR model folder or the bodies and cables files, got {files}"
        )
    robot = Robot.from_caspr(
        files[0], files[1] if len(files) == 2 else None, cable=material, cable_set=args.cable_set
    )
    data: dict[str, Any] = {"robot": robot.name, "cables": list(robot.cable_names), "out": None}
    text = (
        f"{robot.name}: {robot.m} cables, {robot.platform.kind} platform of "
        f"{robot.platform.mass:g} kg"
    )
    if args.out is not None:
        if args.out.exists() and not args.overwrite:
            raise InvalidInputError.of("--out", f"{args.out} exists (use --overwrite)")
        robot.to_toml(args.out)
        data["out"] = str(args.out)
        text += f"\nwrote {args.out}"
    else:
        text += "\n" + robot.to_toml_string()
    return data, text


def _opts_caspr(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "files", nargs="+", help="a CASPR model folder, or its *_bodies.xml and *_cables.xml"
    )
    p.add_argument("--cable-set", help="the cable set (default: the file's default_cable_set)")
    p.add_argument(
        "--linear-density", type=float, required=True, help="cable mass per metre [kg/m]"
    )
    p.add_argument("--axial-stiffness", type=float, help="cable EA [N]")
    p.add_argument("--youngs-modulus", type=float, help="E [Pa] (with --diameter or --area)")
    p.add_argument("--diameter", type=float, help="cable diameter [m]")
    p.add_argument("--area", type=float, help="cable cross-section [m²]")
    p.add_argument("--out", type=Path, help="write the robot file (TOML); default: print it")
    p.add_argument("--overwrite", action="store_true", help="replace an existing --out file")


def _cmd_design(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    """Run a design study file: the designs ranked; the dataset to --out, a page to --report."""
    spec = design_study.load_spec(args.spec)
    if args.out is None and spec.out is not None:
        args.out = spec.out
    out = _out_path(args)
    _report_dir(args)
    ds = design_study.run_spec(spec)
    params = [k for k in design_study.PARAMETERS if k in ds.data_vars]
    ranked = list(spec.objectives)
    shown = list(dict.fromkeys([*ranked, *(c.objective for c in spec.constraints)]))
    order = [int(i) for i in np.argsort(ds["rank"].values, kind="stable")]
    chosen = int(ds.attrs["chosen_design"])
    rows = []
    for i in order:
        row: list[Any] = [int(ds["rank"].values[i]), i]
        for k in params:
            v = ds[k].values[i]
            row.append(float(v) if k in design_study.CONTINUOUS and str(v) != "" else str(v))
        row += [float(ds[k].values[i]) for k in shown]
        row += [
            "yes" if ds["meets_constraints"].values[i] else "no",
            "*" if ds["pareto"].values[i] else "",
            str(ds["status"].values[i]),
        ]
        rows.append(row)

    def head(k: str) -> str:
        unit = design_study.OBJECTIVE_UNITS.get(k, design_study.PARAMETER_UNITS.get(k, ""))
        return f"{k} [{unit}]" if unit else k

    headers = ["rank", "design", *map(head, params), *map(head, shown)]
    headers += ["constraints", "Pareto", "status"]
    n = int(ds.sizes["design"])
    lines = [
        f"{spec.name}: {n} designs of {spec.base.name} over {int(ds.sizes['pose'])} poses "
        f"({ds.attrs['pose_set']}); constraints: {ds.attrs['constraints'] or 'none'}",
        _table(headers, rows, ".5g"),
    ]
    if chosen >= 0:
        values = ", ".join(f"{k} = {ds[k].values[chosen]}" for k in params) or "the base robot"
        rule = (
            "given by the study file"
            if spec.chosen is not None
            else f"the best {ranked[0]} among the Pareto designs"
        )
        lines.append(f"chosen design {chosen} ({values}): {rule}")
    else:
        lines.append("no design chosen: none meets every constraint with finite objectives")
    data: dict[str, Any] = {
        "study": spec.name,
        "robot": spec.base.name,
        "poses": int(ds.sizes["pose"]),
        "objectives": ranked,
        "constraints": [str(c) for c in spec.constraints],
        "chosen_design": chosen,
        "designs": [
            {
                "design": i,
                "rank": int(ds["rank"].values[i]),
                "parameters": {k: ds[k].values[i].item() for k in params},
                "objectives": {k: float(ds[k].values[i]) for k in design_study.OBJECTIVES},
                "meets_constraints": bool(ds["meets_constraints"].values[i]),
                "pareto": bool(ds["pareto"].values[i]),
                "status": str(ds["status"].values[i]),
            }
            for i in range(n)
        ],
        "out": None,
        "report": None,
    }
    if out is not None:
        table = out.suffix.lower() == ".csv"  # the table of the designs, one row each
        written = ds[[k for k in ds.data_vars if ds[k].dims == ("design",)]] if table else ds
        data["out"] = _write_out(written, out, args)
        lines.append(f"wrote {data['out']}")
    if args.report is not None:
        page = design_report(
            ds,
            args.report,
            command=["cdpr-fast", *getattr(args, "argv", ["design", args.spec])],
            spec_toml=Path(args.spec).read_text(encoding="utf-8"),
        )
        data["report"] = str(page)
        lines.append(f"wrote {page}")
    return data, "\n".join(lines)


def _opts_design(p: argparse.ArgumentParser) -> None:
    p.add_argument("spec", help="the study file (TOML; docs/design.md#study-files)")
    _opt_out(p)
    p.add_argument(
        "--report",
        type=Path,
        default=None,
        metavar="DIR",
        help="also write the study's HTML report into DIR (Pareto front, objectives against a "
        "parameter, the chosen design's workspace maps)",
    )


Tool = Callable[[argparse.Namespace], tuple[dict[str, Any], str]]

TOOLS: dict[str, tuple[str, Tool]] = {
    "examples": ("list the robots bundled with the package (usable by name)", _cmd_examples),
    "caspr": ("import a CASPR model (XML) into a robot file, with the cable material", _cmd_caspr),
    "design": ("run a design study file: designs ranked, Pareto set, chosen design", _cmd_design),
}
"""Subcommands that take no robot and pose."""

TOOL_OPTIONS: dict[str, Callable[[argparse.ArgumentParser], None]] = {
    "examples": _opts_examples,
    "caspr": _opts_caspr,
    "design": _opts_design,
}


_NEGATIVE_NUMBER = re.compile(
    r"^-(?:(?:\d+\.?\d*|\.\d+)(?:e[+-]?\d+)?|inf|infinity|nan)$", re.IGNORECASE
)
"""What argparse must take as a negative number (a value), not an option: every negative
``float`` literal (``-1e-1``, ``-5.``, ``-inf``), not only ``-1`` and ``-0.5``."""


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr (exit code 2).

    Negative numbers of any float spelling are values (``--pose -1e-1 0 1``): no option of
    ``cdpr-fast`` looks like a negative number.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        # argparse's own pattern knows only "-1" and "-0.5"; it is read by parse_args to tell
        # an option from a negative value (the same attribute in Python 3.10 to 3.13).
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message.splitlines()[0]} (see --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``cdpr-fast``."""
    parser = _Parser(
        prog="cdpr-fast",
        description="Statics, stiffness and dynamics of cable-driven parallel robots with "
        "sagging cables.",
    )
    parser.add_argument("--version", action="version", version=f"cdpr_fast {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, (help_text, _) in COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        p.add_argument(
            "robot",
            help="robot description (TOML file), or a bundled robot by name (see "
            "'cdpr-fast examples')",
        )
        p.add_argument(
            "--pose",
            type=float,
            nargs="+",
            metavar="V",
            help="x y z [rx ry rz] in m and rad (default: the file's home_pose)",
        )
        p.add_argument("--json", action="store_true", help="print machine-readable JSON")
        if name in OPTIONS:
            OPTIONS[name](p)
    for name, (help_text, _) in TOOLS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        p.add_argument("--json", action="store_true", help="print machine-readable JSON")
        TOOL_OPTIONS[name](p)
    return parser


def _one_line(text: str) -> str:
    lines = str(text).strip().splitlines()
    return lines[0] if lines else ""


def _stdout_to_devnull() -> None:
    """Point the process's stdout at the null device (after the reader of a pipe has gone).

    Python flushes ``sys.stdout`` at exit; into a closed pipe that would print "Exception
    ignored ... BrokenPipeError". Nothing to do when stdout is no file descriptor (a test's
    capture).
    """
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, fd)
    finally:
        os.close(devnull)


def _run(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    args.argv = list(sys.argv[1:] if argv is None else argv)  # echoed by the report
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            if args.command in TOOLS:
                data, text = TOOLS[args.command][1](args)
            else:
                robot = Robot.load(args.robot)
                pose = _pose(robot, args.pose)
                data, text = COMMANDS[args.command][1](robot, pose, args)
            out = json.dumps(jsonable(data), indent=1) if args.json else text
    except (CdprError, OSError) as exc:
        print(_one_line(f"cdpr-fast {args.command}: error: {exc}"), file=sys.stderr)
        return 2
    except MemoryError:
        print(f"cdpr-fast {args.command}: error: out of memory", file=sys.stderr)
        return 2
    seen: set[str] = set()
    for w in caught:
        msg = _one_line(f"cdpr-fast {args.command}: warning: {w.message}")
        if msg not in seen:
            seen.add(msg)
            print(msg, file=sys.stderr)
    print(out)
    sys.stdout.flush()  # a closed pipe shows here, not at exit
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit code.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0 on success, also when the reader of stdout went away (``cdpr-fast ... | head``);
        2 on an error (one line on stderr; argparse errors exit with 2 too);
        :data:`EXIT_INTERRUPTED` (130) on Ctrl-C (``cdpr-fast: interrupted`` on stderr).
    """
    try:
        return _run(argv)
    except KeyboardInterrupt:
        print("cdpr-fast: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        _stdout_to_devnull()
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
