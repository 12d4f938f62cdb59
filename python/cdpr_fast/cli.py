"""Command-line interface ``cdpr-fast``.

Each subcommand reads a robot TOML file, takes ``--pose x y z [rx ry rz]`` (default: the file's
``home_pose``), prints a readable table, or JSON with ``--json``. Errors are one line on stderr
and exit code 2; warnings of the analyses are one line each on stderr. Long work (``workspace``,
``report``) shows a progress bar on stderr when it is a terminal.

Subcommands: ``statics``, ``stiffness``, ``modes``, ``frf``, ``workspace``, ``report``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, Literal, NoReturn

import numpy as np

from . import __version__
from .errors import CdprError, InvalidInputError
from .pose import Pose
from .robot import Robot

__all__ = [
    "COMMANDS",
    "build_parser",
    "default_frf_band",
    "default_workspace_box",
    "frf_data",
    "main",
    "modes_data",
    "statics_data",
    "stiffness_data",
    "workspace_data",
]

MODE_METHODS: tuple[Literal["spring", "spring-geometric", "sag-static", "dsm"], ...] = (
    "spring",
    "spring-geometric",
    "sag-static",
    "dsm",
)
"""Methods of ``cdpr-fast modes`` (and of the report), in table order."""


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
    widths = [max(len(h), *(len(r[i]) for r in cells)) for i, h in enumerate(headers)]
    line = "  ".join(h.rjust(w) for h, w in zip(headers, widths, strict=True))
    body = ["  ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)) for r in cells]
    return "\n".join([line, "-" * len(line), *body])


def _jsonable(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, (np.floating, float)):
        f = float(value)
        return f if np.isfinite(f) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def statics_data(robot: Robot, pose: Pose) -> dict[str, Any]:
    """Inverse statics of both models at ``pose`` (the data behind ``cdpr-fast statics``)."""
    from .statics import inverse_statics

    cat = inverse_statics(robot, pose, model="catenary")
    spr = inverse_statics(robot, pose, model="spring")
    return {
        "robot": robot.name,
        "pose": pose.as_array(),
        "cables": list(robot.cable_names),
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


def _cmd_statics(robot: Robot, pose: Pose, args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    d = statics_data(robot, pose)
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
    return d, text


def stiffness_data(robot: Robot, pose: Pose) -> dict[str, Any]:
    """Cartesian stiffness of the three models at ``pose`` (behind ``cdpr-fast stiffness``)."""
    from .statics import inverse_statics, stiffness_matrix

    cat = inverse_statics(robot, pose, model="catenary")
    out: dict[str, Any] = {"robot": robot.name, "pose": pose.as_array()}
    for model in ("catenary", "spring", "spring-geometric"):
        k = stiffness_matrix(robot, cat, model=model)
        out[model] = {"matrix": k, "eigenvalues": np.linalg.eigvalsh(0.5 * (k + k.T))}
    return out


def _cmd_stiffness(
    robot: Robot, pose: Pose, args: argparse.Namespace
) -> tuple[dict[str, Any], str]:
    d = stiffness_data(robot, pose)
    labels = ["x", "y", "z", "rx", "ry", "rz"][: robot.dof]
    rows = [
        [lab, *(float(d[m]["matrix"][i, i]) for m in ("catenary", "spring", "spring-geometric"))]
        for i, lab in enumerate(labels)
    ]
    eig = [
        [
            f"λ{i + 1}",
            *(float(d[m]["eigenvalues"][i]) for m in ("catenary", "spring", "spring-geometric")),
        ]
        for i in range(robot.dof)
    ]
    head = ["", "catenary", "spring", "spring-geom."]
    text = (
        f"{robot.name}: Cartesian stiffness at pose {np.round(pose.as_array(), 6).tolist()}\n"
        f"diagonal [N/m | N m/rad]\n{_table(head, rows, '.4e')}\n\n"
        f"eigenvalues\n{_table(head, eig, '.4e')}"
    )
    return d, text


# -- modes ------------------------------------------------------------------------------------


def modes_data(
    robot: Robot, pose: Pose, *, n_modes: int | None = 12, fmax: float | None = None
) -> dict[str, Any]:
    """Natural frequencies by the four methods (the data behind ``cdpr-fast modes``).

    Parameters
    ----------
    robot : Robot
    pose : Pose
    n_modes : int, optional
        Lowest modes of each method (the static-stiffness methods have at most ``dof``).
    fmax : float, optional
        Only modes below this frequency [Hz].

    Returns
    -------
    dict
        ``methods[method]`` with ``frequencies`` [Hz], ``multiplicity``, ``labels`` (one per
        frequency, see :func:`cdpr_fast.plotting.mode_labels`) and ``cable_energy_share``.
    """
    from .dynamics import natural_frequencies
    from .plotting import mode_labels
    from .statics import inverse_statics

    cat = inverse_statics(robot, pose, model="catenary")
    out: dict[str, Any] = {
        "robot": robot.name,
        "pose": pose.as_array(),
        "n_modes": n_modes,
        "fmax": fmax,
        "methods": {},
    }
    for method in MODE_METHODS:
        md = natural_frequencies(robot, cat, method=method, n_modes=n_modes, fmax=fmax)
        out["methods"][method] = {
            "frequencies": md.frequencies,
            "multiplicity": md.multiplicity,
            "labels": mode_labels(md),
            "cable_energy_share": md.cable_energy_share,
        }
    return out


def _cmd_modes(robot: Robot, pose: Pose, args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    n_modes = args.n_modes
    if n_modes is None and args.fmax is None:
        n_modes = 12
    d = modes_data(robot, pose, n_modes=n_modes, fmax=args.fmax)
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
    if plat:
        summary += (
            f"; first platform mode #{plat[0] + 1} at "
            f"{float(ms['dsm']['frequencies'][plat[0]]):.6g} Hz"
        )
    else:
        summary += "; no platform mode among them (raise --n-modes or --fmax)"
    text = (
        f"{robot.name}: natural frequencies [Hz] at pose "
        f"{np.round(pose.as_array(), 6).tolist()}\n" + _table(head, rows, ".5g") + "\n" + summary
    )
    return d, text


def _opts_modes(p: argparse.ArgumentParser) -> None:
    p.add_argument("--n-modes", type=int, default=None, help="lowest modes per method (default 12)")
    p.add_argument("--fmax", type=float, default=None, help="only modes below FMAX [Hz]")


# -- frf --------------------------------------------------------------------------------------


def default_frf_band(robot: Robot, statics: Any) -> tuple[float, float]:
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
    from .dynamics import AXIAL_WARNING_RATIO, dsm_core, natural_frequencies

    sg = natural_frequencies(robot, statics, method="spring-geometric")
    w_ax = float(np.min(dsm_core(robot, statics).cable_parameters()["axial_frequency"]))
    top = min(1.2 * float(sg.frequencies.max()), 0.99 * AXIAL_WARNING_RATIO * w_ax / (2 * np.pi))
    return 0.0, top


def frf_data(
    robot: Robot,
    pose: Pose,
    *,
    fmin: float | None = None,
    fmax: float | None = None,
    n: int = 4000,
    dof: int = 2,
    damping: float = 0.01,
) -> dict[str, Any]:
    """Direct receptance ``H_jj`` of the DSM model and its peaks (behind ``cdpr-fast frf``).

    Parameters
    ----------
    robot : Robot
    pose : Pose
    fmin, fmax : float, optional
        Band [Hz] (default :func:`default_frf_band`).
    n : int, optional
        Number of frequencies, evenly spaced.
    dof : int, optional
        Degree of freedom j (0, 1, 2 = x, y, z; 3, 4, 5 = rotations).
    damping : float, optional
        Loss factor of the cables.

    Returns
    -------
    dict
        ``frequencies`` [Hz], ``receptance`` (``real``, ``imag``) and ``magnitude`` of
        ``H_jj`` [m/N or rad/(N m)], ``peak_frequencies`` [Hz] and ``peak_magnitudes``.
    """
    from scipy.signal import find_peaks

    from .dynamics import frequency_response
    from .statics import inverse_statics

    if not 0 <= dof < robot.dof:
        raise InvalidInputError(f"--dof: expected 0..{robot.dof - 1} for {robot.name}, got {dof}")
    if n < 3:
        raise InvalidInputError(f"--n: expected at least 3 frequencies, got {n}")
    cat = inverse_statics(robot, pose, model="catenary")
    lo, hi = default_frf_band(robot, cat)
    lo = lo if fmin is None else fmin
    hi = hi if fmax is None else fmax
    if not (np.isfinite(lo) and np.isfinite(hi) and 0 <= lo < hi):
        raise InvalidInputError(f"--fmin/--fmax: expected 0 <= fmin < fmax, got {lo}, {hi}")
    f = np.linspace(lo, hi, n)
    frf = frequency_response(robot, cat, f, damping=damping)
    h = frf.receptance[:, dof, dof]
    mag = np.abs(h)
    peaks, _ = find_peaks(np.log10(mag), prominence=0.01)
    return {
        "robot": robot.name,
        "pose": pose.as_array(),
        "dof": dof,
        "damping": damping,
        "frequencies": frf.frequencies,
        "receptance": {"real": h.real, "imag": h.imag},
        "magnitude": mag,
        "peak_frequencies": frf.frequencies[peaks],
        "peak_magnitudes": mag[peaks],
    }


def _cmd_frf(robot: Robot, pose: Pose, args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    d = frf_data(
        robot,
        pose,
        fmin=args.fmin,
        fmax=args.fmax,
        n=args.n,
        dof=args.dof,
        damping=args.damping,
    )
    name = ["x", "y", "z", "rx", "ry", "rz"][d["dof"]]
    unit = "m/N" if d["dof"] < 3 else "rad/(N m)"
    rows = [
        [i + 1, float(f), float(m)]
        for i, (f, m) in enumerate(zip(d["peak_frequencies"], d["peak_magnitudes"], strict=True))
    ]
    f = d["frequencies"]
    text = (
        f"{robot.name}: peaks of |H_{name}{name}| (DSM, loss factor {d['damping']:g}) from "
        f"{f[0]:.4g} to {f[-1]:.4g} Hz, {f.size} points, at pose "
        f"{np.round(pose.as_array(), 6).tolist()}\n"
        + _table(["#", "frequency [Hz]", f"|H| [{unit}]"], rows, ".5g")
    )
    return d, text


def _opts_frf(p: argparse.ArgumentParser) -> None:
    p.add_argument("--fmin", type=float, default=None, help="lowest frequency [Hz] (default 0)")
    p.add_argument(
        "--fmax",
        type=float,
        default=None,
        help="highest frequency [Hz] (default: 1.2 x the highest spring-geometric mode, "
        "at most 20 %% of the lowest axial cable frequency)",
    )
    p.add_argument("--n", type=int, default=4000, help="number of frequencies (default 4000)")
    p.add_argument(
        "--dof", type=int, default=2, help="degree of freedom 0..5 = x y z rx ry rz (default 2)"
    )
    p.add_argument("--damping", type=float, default=0.01, help="cable loss factor (0.01)")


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
        ``(x_lo, x_hi), (y_lo, y_hi)``.
    """
    a = robot.exit_points
    lo, hi = a[:, :2].min(axis=0), a[:, :2].max(axis=0)
    c, half = 0.5 * (lo + hi), 0.5 * (hi - lo) * fraction
    return (float(c[0] - half[0]), float(c[0] + half[0])), (
        float(c[1] - half[1]),
        float(c[1] + half[1]),
    )


def _workspace_module() -> Any:
    from . import workspace

    return workspace


def _axis_range(name: str, values: Sequence[float] | None, default: Any) -> Any:
    if values is None:
        return default
    if len(values) == 1:
        return float(values[0])
    if len(values) != 3 or values[2] != int(values[2]) or values[2] < 1:
        raise InvalidInputError(f"--{name}: expected LO HI N (N a positive integer) or one value")
    return (float(values[0]), float(values[1]), int(values[2]))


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
    progress: bool = False,
) -> tuple[dict[str, Any], Any]:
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
    progress : bool, optional
        Show the sweep's progress bar.

    Returns
    -------
    dict, SweepResult
        Summary (per scalar quantity: count of finite values, min, median, max; status
        counts) with the arrays, and the sweep result itself.
    """
    from .errors import STATUS_MESSAGES

    ws = _workspace_module()
    bx, by = default_workspace_box(robot)
    gx = (bx[0], bx[1], n) if x is None else x
    gy = (by[0], by[1], n) if y is None else y
    gz = float(pose.position[2]) if z is None else z
    poses = ws.grid(robot, x=gx, y=gy, z=gz, rotation=tuple(float(v) for v in pose.rotation))
    kwargs: dict[str, Any] = {"parallel": True, "progress": progress}
    if quantities is not None:
        kwargs["quantities"] = tuple(quantities)
    if load is not None:
        kwargs["load"] = load
    res = ws.sweep(robot, poses, **kwargs)
    status = np.asarray(res.status)
    codes, counts = np.unique(status, return_counts=True)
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
        "status_counts": {
            STATUS_MESSAGES.get(int(c), f"status {int(c)}"): int(k)
            for c, k in zip(codes, counts, strict=True)
        },
        "summary": summary,
        "poses": np.asarray(res.poses),
        "status": status,
        "data": {k: np.asarray(v) for k, v in res.data.items()},
    }
    return d, res


def _cmd_workspace(
    robot: Robot, pose: Pose, args: argparse.Namespace
) -> tuple[dict[str, Any], str]:
    load: Any = None
    if args.load is not None:
        if len(args.load) not in (1, 6):
            raise InvalidInputError(
                f"--load: expected an added mass [kg] or a wrench (6 numbers), got "
                f"{len(args.load)} numbers"
            )
        load = float(args.load[0]) if len(args.load) == 1 else list(args.load)
    if args.n < 1:
        raise InvalidInputError(f"--n: expected a positive integer, got {args.n}")
    d, _ = workspace_data(
        robot,
        pose,
        x=_axis_range("x", args.x, None),
        y=_axis_range("y", args.y, None),
        z=_axis_range("z", args.z, None),
        n=args.n,
        quantities=args.quantities,
        load=load,
        progress=sys.stderr.isatty(),
    )
    rows = [
        [name, s["finite"], s["min"], s["median"], s["max"]] for name, s in d["summary"].items()
    ]
    counts = ", ".join(f"{k}: {v}" for k, v in d["status_counts"].items())
    text = (
        f"{robot.name}: workspace sweep of {d['n_poses']} poses (grid {d['grid_shape']}), "
        f"status {counts}\n" + _table(["quantity", "finite", "min", "median", "max"], rows, ".5g")
    )
    return d, text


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
    p.add_argument(
        "--quantities",
        nargs="+",
        choices=("statics", "stiffness", "pose_error", "frequency"),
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


# -- report -----------------------------------------------------------------------------------


def _cmd_report(robot: Robot, pose: Pose, args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from .report import write_report

    t0 = time.perf_counter()
    shape = None if args.no_workspace else tuple(args.workspace_shape)
    index = write_report(
        robot,
        args.out,
        pose=pose,
        loads=args.loads,
        n_modes=args.n_modes,
        workspace_shape=shape,
        progress=sys.stderr.isatty(),
    )
    seconds = time.perf_counter() - t0
    files = sorted(p.name for p in index.parent.iterdir() if p.is_file())
    d = {"robot": robot.name, "index": str(index), "files": files, "seconds": seconds}
    return d, f"{robot.name}: wrote {index} ({len(files)} files) in {seconds:.1f} s"


def _opts_report(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", type=Path, required=True, help="output directory (created)")
    p.add_argument(
        "--loads",
        type=float,
        nargs="+",
        metavar="KG",
        help="added masses of the pose-error curves [kg] (default: 0 to half the platform mass)",
    )
    p.add_argument("--n-modes", type=int, default=12, help="lowest DSM modes listed (12)")
    p.add_argument(
        "--workspace-shape",
        type=int,
        nargs=2,
        default=(9, 9),
        metavar=("NX", "NY"),
        help="grid of the workspace maps (default 9 9)",
    )
    p.add_argument("--no-workspace", action="store_true", help="skip the workspace maps")


# -- the parser -------------------------------------------------------------------------------

Command = Callable[[Robot, Pose, argparse.Namespace], tuple[dict[str, Any], str]]

COMMANDS: dict[str, tuple[str, Command]] = {
    "statics": ("tensions and unstrained lengths, catenary vs spring", _cmd_statics),
    "stiffness": ("6x6 Cartesian stiffness of the three models", _cmd_stiffness),
    "modes": ("natural frequencies: spring, spring-geometric, sag-static, DSM", _cmd_modes),
    "frf": ("receptance |H_jj| of the DSM model and its peaks", _cmd_frf),
    "workspace": ("sweep a grid of poses and summarise the maps", _cmd_workspace),
    "report": ("write a self-contained HTML report with figures", _cmd_report),
}

OPTIONS: dict[str, Callable[[argparse.ArgumentParser], None]] = {
    "modes": _opts_modes,
    "frf": _opts_frf,
    "workspace": _opts_workspace,
    "report": _opts_report,
}
"""Extra options of each subcommand (on top of ``robot``, ``--pose`` and ``--json``)."""


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr (exit code 2)."""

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
        p.add_argument("robot", help="robot description (TOML)")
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
    return parser


def _one_line(text: str) -> str:
    lines = str(text).strip().splitlines()
    return lines[0] if lines else ""


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit code (0 ok, 2 on any error)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            robot = Robot.from_toml(args.robot)
            pose = _pose(robot, args.pose)
            data, text = COMMANDS[args.command][1](robot, pose, args)
    except (CdprError, OSError) as exc:
        print(_one_line(f"cdpr-fast {args.command}: error: {exc}"), file=sys.stderr)
        return 2
    seen: set[str] = set()
    for w in caught:
        msg = _one_line(f"cdpr-fast {args.command}: warning: {w.message}")
        if msg not in seen:
            seen.add(msg)
            print(msg, file=sys.stderr)
    if args.json:
        print(json.dumps(_jsonable(data), indent=1))
    else:
        print(text)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
