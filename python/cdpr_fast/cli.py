"""Command-line interface ``cdpr-fast``.

Each subcommand reads a robot TOML file, takes ``--pose x y z [rx ry rz]`` (default: the file's
``home_pose``), prints a readable table, or JSON with ``--json``. Errors are one line on stderr
and exit code 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from . import __version__
from .errors import CdprError
from .pose import Pose
from .robot import Robot

__all__ = ["main"]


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


COMMANDS: dict[
    str, tuple[str, Callable[[Robot, Pose, argparse.Namespace], tuple[dict[str, Any], str]]]
] = {
    "statics": ("tensions and unstrained lengths, catenary vs spring", _cmd_statics),
    "stiffness": ("6x6 Cartesian stiffness of the three models", _cmd_stiffness),
}


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``cdpr-fast``."""
    parser = argparse.ArgumentParser(
        prog="cdpr-fast",
        description="Statics and stiffness of cable-driven parallel robots with sagging cables.",
    )
    parser.add_argument("--version", action="version", version=f"cdpr_fast {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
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
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit code (0 ok, 2 on any error)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        robot = Robot.from_toml(args.robot)
        pose = _pose(robot, args.pose)
        data, text = COMMANDS[args.command][1](robot, pose, args)
    except (CdprError, OSError) as exc:
        print(f"cdpr-fast {args.command}: error: {exc}".splitlines()[0], file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(_jsonable(data), indent=1))
    else:
        print(text)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
