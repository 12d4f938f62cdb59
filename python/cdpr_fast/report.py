"""The HTML report of one robot: statics, stiffness, pose error, modes, FRF and workspace maps.

:func:`write_report` (also ``cdpr-fast report ROBOT.toml --out DIR``) runs every analysis of the
package at one pose and writes ``index.html`` with its figures as PNG files beside it and the
numbers as ``report.json``. The page is self-contained: inline CSS, no scripts, no external links;
it references only the files written next to it. No physics is computed here.
"""

from __future__ import annotations

import datetime as _dt
import html
import json
import time
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._progress import ProgressBar
from .errors import STATUS_MESSAGES, CdprError, InvalidInputError
from .pose import Pose
from .robot import Robot

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from .dynamics import Modes

__all__ = ["write_report"]

FloatArray = NDArray[np.float64]

DPI = 110

CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", Helvetica, Arial, sans-serif;
       max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; line-height: 1.45; }
h1 { border-bottom: 2px solid #1f77b4; padding-bottom: .2em; }
h2 { margin-top: 2em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: .8em 0; font-size: 90%; }
th, td { border: 1px solid #ccc; padding: .25em .6em; text-align: right; }
th { background: #f0f4f8; }
td.l, th.l { text-align: left; }
tr.platform td { background: #eef5fc; }
img { max-width: 100%; border: 1px solid #eee; }
.figs { display: flex; flex-wrap: wrap; gap: 1em; }
.figs figure { margin: 0; flex: 1 1 480px; }
figcaption { font-size: 85%; color: #555; }
.note { background: #fff8e5; border-left: 4px solid #f0ad4e; padding: .4em .8em; margin: .5em 0; }
code { background: #f4f4f4; padding: 0 .2em; }
footer { margin-top: 3em; font-size: 80%; color: #666; }
"""


_invalid = InvalidInputError.of


def _e(text: object) -> str:
    return html.escape(str(text))


def _num(value: object, fmt: str = ".5g") -> str:
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return _e(value)
    return "–" if not np.isfinite(v) else format(v, fmt)


def _table(
    headers: Sequence[str],
    rows: Sequence[Sequence[Any]],
    fmt: str = ".5g",
    *,
    row_classes: Sequence[str] | None = None,
) -> str:
    """An HTML table; the first column is left-aligned text, numbers formatted with ``fmt``."""
    head = "".join(
        f'<th class="l">{_e(h)}</th>' if i == 0 else f"<th>{_e(h)}</th>"
        for i, h in enumerate(headers)
    )
    body = []
    for k, row in enumerate(rows):
        cells = []
        for i, c in enumerate(row):
            if isinstance(c, (float, np.floating)):
                text = _num(c, fmt)
            else:
                text = _e(c)
            cells.append(f'<td class="l">{text}</td>' if i == 0 else f"<td>{text}</td>")
        cls = f' class="{row_classes[k]}"' if row_classes and row_classes[k] else ""
        body.append(f"<tr{cls}>{''.join(cells)}</tr>")
    return f"<table><tr>{head}</tr>{''.join(body)}</table>"


class _Page:
    """HTML sections and the figures saved beside the page."""

    def __init__(self, out: Path) -> None:
        self.out = out
        self.parts: list[str] = []
        self.files: list[str] = []

    def add(self, text: str) -> None:
        self.parts.append(text)

    def figure(self, fig: Figure, name: str, caption: str) -> str:
        """Save ``fig`` as ``name`` beside the page; return its ``<figure>`` element."""
        fig.savefig(self.out / name, dpi=DPI)
        self.files.append(name)
        return (
            f'<figure><img src="{_e(name)}" alt="{_e(caption)}">'
            f"<figcaption>{_e(caption)}</figcaption></figure>"
        )


def _new_figure(width: float, height: float) -> Figure:
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


def _loads(robot: Robot, loads: ArrayLike | None) -> FloatArray:
    if loads is None:
        return np.linspace(0.0, 0.5 * robot.platform.mass, 6)
    arr = np.asarray(loads, dtype=float).reshape(-1)
    if arr.size < 1 or not np.all(np.isfinite(arr)) or np.any(arr < 0):
        raise _invalid("loads", f"expected added masses >= 0 kg, got {np.asarray(loads).tolist()}")
    return np.unique(np.concatenate([[0.0], arr]))


def _sag(robot: Robot, statics: Any) -> FloatArray:
    """Largest distance of each catenary profile from its chord [m]."""
    from .plotting import _cable_profiles

    prof = _cable_profiles(robot, statics, 101)
    a = prof[:, :1, :]
    e = prof[:, -1:, :] - a
    e = e / np.linalg.norm(e, axis=-1, keepdims=True)
    return np.asarray(np.linalg.norm(np.cross(prof - a, e), axis=-1).max(axis=1))


def _modes_rows(modes: dict[str, Modes], n: int) -> tuple[list[list[Any]], list[str]]:
    from .plotting import mode_labels

    methods = list(modes)
    dsm = modes["dsm"]
    labels = mode_labels(dsm)
    rows, classes = [], []
    size = max(min(n, dsm.frequencies.size), *(modes[m].frequencies.size for m in methods[:-1]))
    for i in range(size):
        row: list[Any] = [str(i + 1)]
        for m in methods:
            f = modes[m].frequencies
            limit = n if m == "dsm" else f.size
            row.append(float(f[i]) if i < min(f.size, limit) else "")
        if i < min(n, dsm.frequencies.size):
            share = float(dsm.cable_energy_share[i])
            row += [labels[i], _num(share, ".2f")]
            classes.append("platform" if labels[i] == "platform" else "")
        else:
            row += ["", ""]
            classes.append("")
        rows.append(row)
    return rows, classes


def write_report(
    robot: Robot,
    out_dir: str | Path,
    *,
    pose: Pose | ArrayLike | None = None,
    loads: ArrayLike | None = None,
    n_modes: int = 12,
    workspace_shape: tuple[int, int] | None = (9, 9),
    progress: bool = False,
) -> Path:
    """Run the analyses of ``robot`` at ``pose`` and write an HTML report into ``out_dir``.

    The report holds: the robot with its sagging cable profiles; the statics of both models
    (tensions at the platform and exit points, unstrained lengths and their difference, sag);
    the eigenvalues of the Cartesian stiffness of the three models; the pose error against the
    added load (catenary and spring forward models, each with the lengths commanded by
    either model); the natural frequencies by the spring, spring-geometric, sag-static and DSM
    methods with their cable/platform labels; the FRF ``|H_zz|`` of the DSM model; and, when
    :mod:`cdpr_fast.workspace` is available, maps of the first natural frequency and of the
    pose error on a z-slice at the pose's height.

    Parameters
    ----------
    robot : Robot
    out_dir : str or path
        Directory to write into (created if needed); existing files of the same names are
        replaced.
    pose : Pose or array_like, optional
        ``[x, y, z, rx, ry, rz]`` [m, rad]; default the robot's ``home_pose``.
    loads : array_like, optional
        Added masses at the centre of mass for the pose-error curves [kg] (0 is always
        included); default 6 values from 0 to half the platform mass.
    n_modes : int, optional
        Lowest DSM modes listed in the table.
    workspace_shape : (int, int) or None, optional
        Points of the workspace maps along x and y; None skips them.
    progress : bool, optional
        Draw a progress bar on stderr.

    Returns
    -------
    pathlib.Path
        The written ``index.html``.

    Raises
    ------
    InvalidInputError
        Bad pose, loads, ``n_modes`` or ``workspace_shape``.
    InfeasiblePoseError, ConvergenceError
        The statics at ``pose`` cannot be solved.
    """
    from . import __version__
    from .cli import (
        MODE_METHODS,
        _jsonable,
        default_frf_band,
        default_workspace_box,
        statics_data,
        stiffness_data,
    )
    from .dynamics import dsm_core, frequency_response, natural_frequencies
    from .plotting import (
        mode_labels,
        plot_frequencies,
        plot_frf,
        plot_pose_error,
        plot_robot,
        plot_workspace_slice,
    )
    from .statics import _pose_array, inverse_statics, pose_error

    t0 = time.perf_counter()
    if not isinstance(robot, Robot):
        raise _invalid("robot", f"expected a Robot, got {type(robot).__name__}")
    if pose is None:
        if robot.home_pose is None:
            raise _invalid("pose", "required: the robot has no home_pose")
        pose = robot.home_pose
    p6 = _pose_array(robot, pose)
    pose = Pose(position=p6[:3], rotation=p6[3:])
    masses = _loads(robot, loads)
    if not isinstance(n_modes, (int, np.integer)) or n_modes < 1:
        raise _invalid("n_modes", f"expected a positive integer, got {n_modes!r}")
    if workspace_shape is not None:
        ws_shape = tuple(workspace_shape)
        if len(ws_shape) != 2 or not all(
            isinstance(v, (int, np.integer)) and v >= 1 for v in ws_shape
        ):
            raise _invalid("workspace_shape", f"expected two positive integers, got {ws_shape!r}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    page = _Page(out)
    data: dict[str, Any] = {"robot": robot.name, "pose": pose.as_array(), "version": __version__}
    bar = ProgressBar(8, f"report {robot.name}", enabled=progress)
    notes: list[str] = []

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")

        # -- statics and the robot figure -----------------------------------------------------
        bar.update(0, "statics")
        cat = inverse_statics(robot, pose, model="catenary")
        sd = statics_data(robot, pose)
        data["statics"] = sd
        sag = _sag(robot, cat)
        params = dsm_core(robot, cat).cable_parameters()
        fig = _new_figure(7.5, 6.0)
        plot_robot(robot, cat, fig.add_subplot(projection="3d"))
        fig_robot = page.figure(
            fig, "robot.png", "Cables as elastic catenaries (solid) and straight chords (dashed)."
        )
        bar.update(1, "stiffness")

        # -- stiffness ------------------------------------------------------------------------
        kd = stiffness_data(robot, pose)
        data["stiffness"] = kd
        k_models = ("catenary", "spring", "spring-geometric")
        trans = {
            m: np.linalg.eigvalsh(0.5 * (kd[m]["matrix"] + kd[m]["matrix"].T)[:3, :3])
            for m in k_models
        }
        data["stiffness_translational_eigenvalues"] = trans
        bar.update(1, "pose error")

        # -- pose error -----------------------------------------------------------------------
        results = {}
        for model in ("catenary", "spring"):
            for commanded in ("catenary", "spring"):
                results[f"{model} model, L0 of {commanded}"] = pose_error(
                    robot, pose, list(masses), model=model, commanded=commanded
                )
        data["pose_error"] = {
            k: {
                "added_mass": r.added_mass,
                "position_error": r.position_error,
                "rotation_error": r.rotation_error,
                "status": r.status,
            }
            for k, r in results.items()
        }
        fig = _new_figure(11.0, 4.2)
        plot_pose_error(results, fig.add_subplot(1, 2, 1), component="z")
        plot_pose_error(results, fig.add_subplot(1, 2, 2), component="norm")
        fig_pe = page.figure(
            fig,
            "pose_error.png",
            "Pose error against the added mass, unstrained lengths held: vertical component "
            "(left) and norm (right). Solid: catenary forward model; dashed: spring.",
        )
        bar.update(1, "natural frequencies")

        # -- natural frequencies --------------------------------------------------------------
        modes: dict[str, Modes] = {}
        for method in MODE_METHODS[:-1]:
            modes[method] = natural_frequencies(robot, cat, method=method)
        modes["dsm"] = natural_frequencies(robot, cat, method="dsm", n_modes=int(n_modes))
        f_lo, f_hi = default_frf_band(robot, cat)
        band = natural_frequencies(robot, cat, method="dsm", fmax=f_hi)
        band_labels = mode_labels(band)
        data["modes"] = {
            m: {
                "frequencies": md.frequencies,
                "labels": mode_labels(md),
                "cable_energy_share": md.cable_energy_share,
            }
            for m, md in modes.items()
        }
        data["dsm_band"] = {
            "fmax": f_hi,
            "frequencies": band.frequencies,
            "labels": band_labels,
        }
        fig = _new_figure(7.0, 5.0)
        shown: dict[str, Modes] = {m: modes[m] for m in MODE_METHODS[:-1]}
        shown[f"dsm (< {f_hi:.3g} Hz)"] = band
        plot_frequencies(shown, fig.add_subplot(), fmax=f_hi)
        fig_freq = page.figure(
            fig,
            "frequencies.png",
            f"Natural frequencies by method; the DSM column holds every mode below {f_hi:.3g} Hz.",
        )
        bar.update(1, "FRF")

        # -- FRF ------------------------------------------------------------------------------
        freqs = np.linspace(f_lo, f_hi, 3000)
        frf = frequency_response(robot, cat, freqs)
        dof_z = 2
        fig = _new_figure(9.0, 4.2)
        plot_frf(frf, fig.add_subplot(), dof=dof_z, modes=band)
        fig_frf = page.figure(
            fig,
            "frf.png",
            f"Receptance |H_zz| of the DSM model (cable loss factor {frf.damping:g}); dotted "
            "lines: DSM natural frequencies (blue platform, red cable).",
        )
        bar.update(1, "workspace")

        # -- workspace maps -------------------------------------------------------------------
        ws_html = ""
        if workspace_shape is None:
            ws_html = '<p class="note">Workspace maps skipped (no grid requested).</p>'
        else:
            from . import workspace

            bar.close()
            ws_html = _workspace_section(
                robot,
                pose,
                workspace,
                ws_shape,
                float(masses.max()),
                page,
                data,
                default_workspace_box,
                plot_workspace_slice,
                progress,
            )
        bar.update(1, "writing")

    for w in caught:
        text = str(w.message).strip().splitlines()[0] if str(w.message).strip() else ""
        if text and text not in notes:
            notes.append(text)
    data["warnings"] = notes
    data["seconds"] = time.perf_counter() - t0

    # -- the page -----------------------------------------------------------------------------
    page.add(_header(robot, pose, __version__))
    page.add(
        "<h2>Robot and cable profiles</h2>"
        f'<div class="figs">{fig_robot}</div>'
        + _table(
            ["cable", "chord l [m]", "sag [mm]", "sag / l [%]", "chord tension T [N]", "λ² [-]"],
            [
                [
                    name,
                    float(params["chord"][i]),
                    float(1e3 * sag[i]),
                    float(100 * sag[i] / params["chord"][i]),
                    float(params["tension"][i]),
                    float(params["lambda2"][i]),
                ]
                for i, name in enumerate(robot.cable_names)
            ],
        )
        + "<p>Sag: largest distance of the catenary from its chord. λ²: Irvine's parameter "
        "(sag dominates the axial compliance when it is large, λ² ≳ 1).</p>"
    )
    page.add(_statics_section(robot, sd))
    page.add(_stiffness_section(robot, kd, trans))
    page.add(_pose_error_section(results, masses, fig_pe))
    page.add(_modes_section(modes, band, band_labels, f_hi, int(n_modes), fig_freq, fig_frf))
    page.add(f"<h2>Workspace maps</h2>{ws_html}")
    if notes:
        page.add("<h2>Warnings</h2>" + "".join(f'<p class="note">{_e(n)}</p>' for n in notes))
    (out / "report.json").write_text(json.dumps(_jsonable(data), indent=1), encoding="utf-8")
    page.files.append("report.json")
    page.add(
        f'<footer>Numbers: <a href="report.json">report.json</a>. Written by cdpr_fast '
        f"{_e(__version__)} on {_e(_dt.datetime.now().strftime('%Y-%m-%d %H:%M'))} in "
        f"{data['seconds']:.1f} s. Models: elastic catenary (Irvine 1981), cable dynamic "
        "stiffness (Irvine &amp; Caughey 1974; Starossek 1991) and its robot assembly (Yuan, "
        "Courteille &amp; Deblaise 2015), Wittrick–Williams mode count (1971).</footer>"
    )
    index = out / "index.html"
    index.write_text(
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{_e(robot.name)}: cdpr_fast report</title><style>{CSS}</style></head>"
        f"<body>{''.join(page.parts)}</body></html>\n",
        encoding="utf-8",
    )
    bar.update(1, "done")
    bar.close()
    return index


def _header(robot: Robot, pose: Pose, version: str) -> str:
    p = robot.platform
    ea, rho = robot.axial_stiffness, robot.linear_density
    rows = [
        ["platform", f"{p.kind}, {p.mass:g} kg, {robot.dof} DOF"],
        [
            "cables",
            f"{robot.m}: EA {ea.min():.4g}–{ea.max():.4g} N, ρ {rho.min():.4g}–"
            f"{rho.max():.4g} kg/m (weight {robot.weight_per_length.min():.4g} N/m)",
        ],
        ["tension bounds", f"{robot.tension_min.min():g}–{robot.tension_max.max():g} N"],
        ["gravity", f"{robot.gravity:g} m/s² along −z"],
        [
            "pose",
            f"position {np.round(pose.position, 6).tolist()} m, rotation vector "
            f"{np.round(pose.rotation, 6).tolist()} rad",
        ],
    ]
    body = "".join(
        f'<tr><th class="l">{_e(k)}</th><td class="l">{_e(v)}</td></tr>' for k, v in rows
    )
    return (
        f"<h1>{_e(robot.name)}: statics and dynamics with sagging cables</h1>"
        f"<table>{body}</table>"
        "<p>SI units. Catenary: heavy elastic cables (Irvine's elastic catenary). Spring: the "
        "classic straight massless elastic cables. Forces are the tensions of the cables.</p>"
    )


def _statics_section(robot: Robot, sd: dict[str, Any]) -> str:
    c, s = sd["catenary"], sd["spring"]
    rows = []
    for i, name in enumerate(robot.cable_names):
        bound = "min" if c["at_min"][i] else "max" if c["at_max"][i] else ""
        rows.append(
            [
                name,
                float(c["tensions"][i]),
                float(c["tensions_exit"][i]),
                float(s["tensions"][i]),
                float(c["unstrained_lengths"][i]),
                float(s["unstrained_lengths"][i]),
                float(1e3 * (c["unstrained_lengths"][i] - s["unstrained_lengths"][i])),
                bound,
            ]
        )
    return (
        "<h2>Statics: catenary vs spring</h2>"
        + _table(
            [
                "cable",
                "τ_B catenary [N]",
                "τ_A catenary [N]",
                "τ spring [N]",
                "L0 catenary [m]",
                "L0 spring [m]",
                "ΔL0 [mm]",
                "bound",
            ],
            rows,
            ".7g",
        )
        + f"<p>Minimum of Σ τ_B² within the tension bounds. τ_B: tension at the platform, τ_A: "
        f"at the exit point. ΔL0 = L0 catenary − L0 spring: what a controller using the spring "
        f"model commands wrong. Catenary equilibrium residual {c['residual']:.2e} N after "
        f"{c['nit']} iterations.</p>"
    )


def _stiffness_section(robot: Robot, kd: dict[str, Any], trans: dict[str, FloatArray]) -> str:
    models = ("catenary", "spring", "spring-geometric")
    rows = [
        [f"λ{i + 1}", *(float(kd[m]["eigenvalues"][i]) for m in models)] for i in range(robot.dof)
    ]
    rows_t = [[f"λ{i + 1}", *(float(trans[m][i]) for m in models)] for i in range(3)]
    ratio = float(trans["spring"][0] / trans["catenary"][0])
    return (
        "<h2>Cartesian stiffness</h2>"
        "<p>Eigenvalues of the 6×6 restoring stiffness (mixed units: N/m, N/rad, N m/rad).</p>"
        + _table(["", "catenary", "spring", "spring-geometric"], rows, ".4e")
        + "<p>Eigenvalues of its translational block [N/m].</p>"
        + _table(["", "catenary", "spring", "spring-geometric"], rows_t, ".4e")
        + f"<p>The spring model over-predicts the weakest translational stiffness by a factor "
        f"{ratio:.3g}.</p>"
    )


def _pose_error_section(results: dict[str, Any], masses: FloatArray, fig_html: str) -> str:
    rows = []
    for k, m in enumerate(masses):
        rows.append([f"{m:.4g}", *(float(1e3 * r.position_error[k, 2]) for r in results.values())])
    return (
        "<h2>Pose error under load</h2>"
        "<p>Unstrained lengths commanded for the pose at the platform weight by either model, "
        "then held while a mass is added at the centre of mass; each forward model finds the "
        "new equilibrium. A failed load case is shown as –.</p>"
        f'<div class="figs">{fig_html}</div>'
        + _table(["added mass [kg]", *(f"Δz {k} [mm]" for k in results)], rows, ".4g")
    )


def _modes_section(
    modes: dict[str, Modes],
    band: Modes,
    band_labels: list[str],
    f_hi: float,
    n_modes: int,
    fig_freq: str,
    fig_frf: str,
) -> str:
    rows, classes = _modes_rows(modes, n_modes)
    plat = [i for i, lab in enumerate(band_labels) if lab == "platform"]
    if plat:
        first = (
            f"The first platform-dominated DSM mode is #{plat[0] + 1} at "
            f"{band.frequencies[plat[0]]:.4g} Hz: {plat[0]} cable mode(s) lie below it."
        )
    else:
        first = (
            f"No DSM mode below {f_hi:.3g} Hz is platform-dominated: "
            f"all {band.frequencies.size} are cable modes."
        )
    return (
        "<h2>Natural frequencies</h2>"
        "<p>spring, spring-geometric, sag-static: the platform mass on the static stiffness of "
        "that model (no cable modes). DSM: the robot dynamic stiffness with sagging, vibrating "
        "cables; every mode found by the Wittrick–Williams count; a mode is labelled cable or "
        "platform by where most of its kinetic energy is.</p>"
        + _table(
            ["#", *(f"{m} [Hz]" for m in modes), "DSM mode", "cable energy share"],
            rows,
            ".5g",
            row_classes=classes,
        )
        + f"<p>{_e(first)}</p>"
        + f'<div class="figs">{fig_freq}{fig_frf}</div>'
    )


def _workspace_section(
    robot: Robot,
    pose: Pose,
    workspace: Any,
    shape: tuple[int, ...],
    load: float,
    page: _Page,
    data: dict[str, Any],
    default_box: Any,
    plot_slice: Any,
    progress: bool,
) -> str:
    bx, by = default_box(robot)
    z = float(pose.position[2])
    poses = workspace.grid(
        robot,
        x=(bx[0], bx[1], int(shape[0])),
        y=(by[0], by[1], int(shape[1])),
        z=z,
        rotation=tuple(float(v) for v in pose.rotation),
    )
    try:
        res_f = workspace.sweep(
            robot, poses, quantities=("statics", "stiffness", "frequency"), progress=progress
        )
        res_e = workspace.sweep(
            robot, poses, quantities=("statics", "pose_error"), load=load, progress=progress
        )
    except CdprError as exc:
        return f'<p class="note">Workspace sweep failed: {_e(exc)}</p>'

    def status_text(res: Any) -> str:
        codes, counts = np.unique(np.asarray(res.status), return_counts=True)
        return ", ".join(
            f"{int(k)} {STATUS_MESSAGES.get(int(c), f'status {int(c)}')}"
            for c, k in zip(codes, counts, strict=True)
        )

    data["workspace"] = {
        "grid_shape": getattr(res_f, "grid_shape", None),
        "poses": np.asarray(res_f.poses),
        "load_added_mass": load,
        "status_frequency": np.asarray(res_f.status),
        "status_pose_error": np.asarray(res_e.status),
        "data": {
            **{k: np.asarray(v) for k, v in res_f.data.items()},
            **{k: np.asarray(v) for k, v in res_e.data.items() if k.startswith("pose_error")},
        },
    }
    figs = []
    pairs = [
        (
            res_f,
            "workspace_frequency.png",
            ("first_frequency_dsm", "first_frequency_spring"),
            "First natural frequency [Hz]: DSM (left, cable modes included) and spring (right).",
        ),
        (
            res_e,
            "workspace_pose_error.png",
            ("pose_error_catenary", "pose_error_spring"),
            f"Norm of the position error [m] under {load:g} kg added at the centre of mass, "
            "lengths of each model held: catenary (left) and spring (right) models.",
        ),
    ]
    for res, name, quantities, caption in pairs:
        have = [q for q in quantities if q in res.data]
        if not have:
            continue
        vals = np.concatenate([np.asarray(res.data[q], dtype=float).reshape(-1) for q in have])
        vals = vals[np.isfinite(vals)]
        lims = (float(vals.min()), float(vals.max())) if vals.size else (None, None)
        fig = _new_figure(5.2 * len(have), 4.2)
        for k, q in enumerate(have):
            ax = fig.add_subplot(1, len(have), k + 1)
            plot_slice(res, q, ax, axis="z", index=0, vmin=lims[0], vmax=lims[1])
            ax.set_title(f"{q}, z = {z:.3g} m", fontsize=9)
        figs.append(page.figure(fig, name, caption))
    return (
        f"<p>{int(shape[0])} × {int(shape[1])} poses at z = {z:.4g} m with the pose's "
        f"orientation. Frequency maps: {_e(status_text(res_f))}; pose-error maps: "
        f"{_e(status_text(res_e))}. Grey cells: poses that failed (infeasible, or the "
        "forward problem under the load did not converge).</p>"
        + f'<div class="figs">{"".join(figs)}</div>'
    )
