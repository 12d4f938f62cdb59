"""HTML reports of one robot (:func:`write_report`) or of a design study (:func:`design_report`).

The design report holds the designs ranked, the Pareto front, the objectives against the
parameters, the chosen design and its workspace maps.

:func:`write_report` (also ``cdpr-fast report ROBOT.toml --out DIR``) runs every analysis of the
package at one pose and writes ``report.html`` (:data:`PAGE`) and the numbers as ``report.json``.
The page works when sent alone: inline CSS, its figures embedded as PNG ``data:`` URIs, no
scripts, no external links (its one link, to ``report.json`` beside it, is not needed to read
it). It echoes the command and the robot file that produced it and states the models'
assumptions. No physics is computed here: the numbers come from :mod:`cdpr_fast.analysis` (one
:class:`~cdpr_fast.analysis.PoseAnalysis`, so each inverse statics is solved once), this module
renders them.

A report is written whole or not at all. Its files are written into a temporary directory beside
the target (same parent, same file system) and moved into place only once complete: a new target
directory is the temporary one renamed; in an existing one, the files of the previous report
(listed in the hidden manifest :data:`MANIFEST`, any of :data:`REPORT_FILES`, and the names an
older version wrote: ``index.html`` and its PNG figures) are replaced or removed, the page last,
while other files are left alone. An error or ``Ctrl-C`` before that removes the temporary
directory and leaves the target as it was; ``Ctrl-C`` during the move itself (milliseconds) is
held until the move is done.
"""

from __future__ import annotations

import base64
import datetime as _dt
import html
import io
import json
import os
import secrets
import shlex
import shutil
import signal
import threading
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any, BinaryIO

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import __version__
from .analysis import (
    MAX_MODES,
    MODE_METHODS,
    STIFFNESS_MODELS,
    PoseAnalysis,
    ProgressCallback,
    WorkspaceMaps,
    as_pose,
    check_limit,
    jsonable,
    pose_error_masses,
    status_counts,
    workspace_maps,
)
from .design import CONTINUOUS, OBJECTIVE_UNITS, OBJECTIVES, PARAMETER_UNITS, PARAMETERS
from .dynamics import FrfPeak, Modes
from .errors import CdprError, InvalidInputError, collect_warnings
from .plotting import (
    plot_feasibility_slice,
    plot_frequencies,
    plot_frf,
    plot_objectives_vs_parameter,
    plot_pareto_front,
    plot_pose_error,
    plot_robot,
    plot_tensions,
    plot_workspace_slice,
    visible_sag_scale,
)
from .pose import Pose
from .robot import Robot
from .statics import PoseErrorResult
from .workspace import SweepResult

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "MANIFEST",
    "MEASUREMENT_PAGE",
    "MEASUREMENT_SECTIONS",
    "OLDER_REPORT_FILES",
    "PAGE",
    "REPORT_FILES",
    "SAG_FRACTION",
    "design_report",
    "measurement_report",
    "report_files",
    "write_report",
]

FloatArray = NDArray[np.float64]

DPI = 110

MANIFEST = ".cdpr_fast_report.json"
"""Hidden file of a report directory listing the files of its last complete report."""

PAGE = "report.html"
"""The report's page: everything in one file (figures embedded), readable when sent alone."""

REPORT_FILES = (PAGE, "report.json")
"""Every file a report writes (besides :data:`MANIFEST`); a re-run replaces these and removes
those of an earlier report (its manifest's, and :data:`OLDER_REPORT_FILES`), never other
files."""

OLDER_REPORT_FILES = (
    "index.html",
    "robot.png",
    "tensions.png",
    "pose_error.png",
    "frequencies.png",
    "frf.png",
    "workspace_frequency.png",
    "workspace_cable_modes.png",
    "workspace_pose_error.png",
)
"""The files of a report of an earlier version (the page ``index.html``, its figures as PNG files
beside it): removed by a re-run into the same directory."""

SAG_FRACTION = 0.05
"""The report's robot view exaggerates the sag so that the largest one is drawn as at least this
fraction of the robot's size (:func:`cdpr_fast.plotting.visible_sag_scale`)."""

_REPORT_SUFFIXES = (".html", ".json", ".png")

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
.figs figure.wide { flex-basis: 100%; }
figcaption { font-size: 85%; color: #555; }
.note { background: #fff8e5; border-left: 4px solid #f0ad4e; padding: .4em .8em; margin: .5em 0; }
code { background: #f4f4f4; padding: 0 .2em; }
div.scroll { overflow-x: auto; }
pre, code { font-family: ui-monospace, SFMono-Regular, Menlo, Consolas, "DejaVu Sans Mono",
            monospace; }
pre { background: #f6f8fa; border: 1px solid #e1e4e8; padding: .6em .8em; overflow-x: auto;
      font-size: .85rem; line-height: 1.35; }
pre code { background: none; padding: 0; }
details { margin: .6em 0; }
summary { cursor: pointer; }
nav { font-size: 90%; margin: .8em 0; }
nav a { margin-right: .9em; white-space: nowrap; }
ul.assumptions li { margin: .25em 0; }
p.ok { color: #2a6e2a; }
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
    """HTML sections, their figures embedded, and the files written into ``out``."""

    def __init__(self, out: Path) -> None:
        self.out = out
        self.parts: list[str] = []
        self.files: list[str] = []
        self.figures: list[str] = []

    def add(self, text: str) -> None:
        self.parts.append(text)

    def write_json(self, data: Any) -> None:
        """Write ``data`` (made JSON-able) as ``report.json`` beside the page."""
        (self.out / "report.json").write_text(
            json.dumps(jsonable(data), indent=1), encoding="utf-8"
        )
        self.files.append("report.json")

    def figure(self, fig: Figure, name: str, caption: str, *, wide: bool = False) -> str:
        """Render ``fig`` as an embedded PNG; return its ``<figure>`` element (``id`` ``name``).

        A ``wide`` figure takes a row of the page to itself.
        """
        buf = io.BytesIO()
        fig.savefig(
            buf,
            format="png",
            dpi=DPI,
            bbox_inches="tight",  # nothing drawn outside the axes (a legend) is cut off
            pad_inches=0.06,
            metadata={"Software": None},
        )
        data = base64.b64encode(buf.getvalue()).decode("ascii")
        self.figures.append(name)
        cls = ' class="wide"' if wide else ""
        return (
            f'<figure id="{_e(name)}"{cls}><img src="data:image/png;base64,{data}" '
            f'alt="{_e(caption)}"><figcaption>{_e(caption)}</figcaption></figure>'
        )


def _html_document(title: str, body: str) -> str:
    """A whole page: the shared style sheet, ``title`` (escaped) and the ``body`` markup."""
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        f"<title>{_e(title)}</title><style>{CSS}</style></head>"
        f"<body>{body}</body></html>\n"
    )


def _new_figure(width: float, height: float) -> Figure:
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


def _modes_rows(modes: dict[str, Modes], n: int) -> tuple[list[list[Any]], list[str]]:
    methods = list(modes)
    dsm = modes["dsm"]
    labels = dsm.labels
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


REPORT_STEPS = 6
"""Steps of :func:`write_report` besides the workspace sweeps: statics, stiffness, pose error,
natural frequencies, FRF and the page."""


class _Steps:
    """The report's progress as ``progress(done, total)`` calls.

    Each step counts 1; the workspace maps count the chunks of their two sweeps (2 until the
    sweeps tell their total).
    """

    def __init__(self, callback: ProgressCallback | None, workspace: bool) -> None:
        self.callback = callback
        self.done = 0
        self.sweep_units = 2 if workspace else 0

    def emit(self, done: int) -> None:
        if self.callback is not None:
            self.callback(done, REPORT_STEPS + self.sweep_units)

    def step(self) -> None:
        self.done += 1
        self.emit(self.done)

    def sweeps(self) -> ProgressCallback | None:
        """The callback of the workspace sweeps (None when silent)."""
        if self.callback is None:
            return None
        base = self.done

        def update(done: int, total: int) -> None:
            self.sweep_units = total
            self.emit(base + done)

        return update

    def sweeps_done(self) -> None:
        self.done += self.sweep_units
        self.emit(self.done)


def _callback(progress: ProgressCallback | None) -> ProgressCallback | None:
    if progress is None or progress is False:
        return None
    if not callable(progress):
        raise _invalid(
            "progress", f"expected a callable progress(done, total) or None, got {progress!r}"
        )
    return progress


# -- writing the files: whole reports only ------------------------------------------------------


def _out_dir(out_dir: object) -> Path:
    """``out_dir`` as a path: a non-empty str or path-like, not an existing non-directory."""
    try:
        text = os.fspath(out_dir)  # type: ignore[call-overload]
    except TypeError:
        text = None
    if not isinstance(text, str) or not text:
        raise _invalid(
            "out_dir", f"expected a directory path (str or os.PathLike), got {out_dir!r}"
        )
    out = Path(text)
    if out.exists() and not out.is_dir():
        raise _invalid("out_dir", f"{text!r} exists and is not a directory")
    return out


def _is_report_name(name: object) -> bool:
    """A plain file name a report may have written (no directory part, a report suffix)."""
    return (
        isinstance(name, str)
        and name not in ("", ".", "..", MANIFEST)
        and "/" not in name
        and "\\" not in name
        and name.endswith(_REPORT_SUFFIXES)
    )


def _listed_files(directory: Path) -> list[str]:
    """The report files the manifest of ``directory`` lists ([] without a readable one)."""
    try:
        listed = json.loads((directory / MANIFEST).read_text(encoding="utf-8"))["files"]
    except (OSError, ValueError, KeyError, TypeError):
        return []
    return [n for n in listed if _is_report_name(n)] if isinstance(listed, list) else []


def report_files(out_dir: str | Path) -> list[str]:
    """The files of the last complete report in ``out_dir``, as its manifest lists them.

    Parameters
    ----------
    out_dir : str or path
        A directory :func:`write_report` wrote into.

    Returns
    -------
    list of str
        Sorted file names (``report.html`` and ``report.json``), without the manifest itself;
        empty when ``out_dir`` holds no report.
    """
    d = Path(out_dir)
    return sorted(n for n in _listed_files(d) if (d / n).is_file())


def _previous_files(directory: Path) -> set[str]:
    """Files of an earlier report in ``directory``.

    Those its manifest lists, and any of :data:`REPORT_FILES` and :data:`OLDER_REPORT_FILES`
    (a report written before manifests existed, or before the figures were embedded).
    """
    names = set(_listed_files(directory)) | set(REPORT_FILES) | set(OLDER_REPORT_FILES)
    return {n for n in names if (directory / n).is_file() or (directory / n).is_symlink()}


@contextmanager
def _interrupts_held() -> Iterator[None]:
    """Hold Ctrl-C (SIGINT) during the block, then deliver it.

    Only in the main thread with a Python-level handler installed (elsewhere signals cannot
    be caught, and the block runs as is). A SIGINT received meanwhile is raised again once the
    previous handler is back: the default handler raises ``KeyboardInterrupt`` right after
    the block.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.getsignal(signal.SIGINT)
    if previous is None:  # installed outside Python: it could not be restored
        yield
        return
    received: list[int] = []

    def hold(signum: int, frame: object) -> None:
        received.append(signum)

    signal.signal(signal.SIGINT, hold)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if received and previous is not signal.SIG_IGN:
            signal.raise_signal(signal.SIGINT)


def _remove_empty(directories: Sequence[Path]) -> None:
    """Remove ``directories`` (deepest first) while they are empty."""
    for d in directories:
        try:
            d.rmdir()
        except OSError:
            break


class _Staging:
    """The temporary directory a report is written into, and its move into place.

    Attributes
    ----------
    target : pathlib.Path
        The report directory (symbolic links resolved).
    path : pathlib.Path
        The temporary directory: a hidden sibling of ``target`` (same parent, so a rename
        moves it atomically), or inside an existing ``target`` when that is the root of
        another file system or its parent is not writable.
    created : list of pathlib.Path
        The parents of ``target`` made for it, deepest first (removed again on failure).
    """

    def __init__(self, target: Path, path: Path, created: list[Path]) -> None:
        self.target = target
        self.path = path
        self.created = created

    @classmethod
    def create(cls, out: Path) -> _Staging:
        """Make the temporary directory of a report into ``out`` (and ``out``'s parents)."""
        target = Path(os.path.realpath(out))
        parent = target.parent
        created: list[Path] = []
        p = parent
        while not p.exists():
            created.append(p)
            p = p.parent
        name = f".{target.name or 'report'}.cdpr_fast-tmp-{secrets.token_hex(6)}"
        try:
            parent.mkdir(parents=True, exist_ok=True)
            inside = target.is_dir() and os.stat(target).st_dev != os.stat(parent).st_dev
            path = (target if inside else parent) / name  # a mount point: rename within it
            try:
                path.mkdir()
            except PermissionError:
                if inside or not target.is_dir():
                    raise
                path = target / name  # a parent we may not write to (``--out .`` in ~)
                path.mkdir()
        except BaseException:
            _remove_empty(created)
            raise
        return cls(target, path, created)

    def discard(self) -> None:
        """Remove the temporary directory and the parents made for the report."""
        with _interrupts_held():
            shutil.rmtree(self.path, ignore_errors=True)
            _remove_empty(self.created)

    def publish(self, files: Sequence[str]) -> None:
        """Move the complete report (``files`` and the manifest) into ``target``.

        Raises
        ------
        InvalidInputError
            A directory in ``target`` has the name of a report file (nothing is moved then).
        """
        (self.path / MANIFEST).write_text(
            json.dumps({"generator": "cdpr_fast", "version": __version__, "files": list(files)}),
            encoding="utf-8",
        )
        with _interrupts_held():
            if not self.target.exists():
                try:
                    os.rename(self.path, self.target)
                except OSError:
                    if not self.target.is_dir():  # not a directory made meanwhile
                        raise
                else:
                    return
            self._merge(files)

    def _merge(self, files: Sequence[str]) -> None:
        """Replace the files of an earlier report in ``target`` by the new ones."""
        tmp, target = self.path, self.target
        names = [*files, MANIFEST]
        for name in names:
            dest = target / name
            if dest.is_dir() and not dest.is_symlink():
                raise _invalid("out_dir", f"{str(dest)!r} is a directory, not a report file")
        stale = _previous_files(target) - set(names)
        page = target / PAGE
        # No moment with an old page beside new numbers: the page goes first, comes back last.
        if page.is_file() or page.is_symlink():
            page.unlink()
        for name in files:
            if name != PAGE:
                os.replace(tmp / name, target / name)
        for name in sorted(stale):
            (target / name).unlink(missing_ok=True)
        os.replace(tmp / MANIFEST, target / MANIFEST)
        if PAGE in files:
            os.replace(tmp / PAGE, page)
        tmp.rmdir()


def _check_command(command: object) -> str | None:
    """``command`` as one line of text: a str as is, a sequence of str shell-quoted."""
    if command is None:
        return None
    if isinstance(command, str):
        return command
    if isinstance(command, Sequence) and all(isinstance(c, str) for c in command):
        return shlex.join(command)
    raise _invalid(
        "command", f"expected a str, a sequence of str (an argv) or None, got {command!r}"
    )


def _literal(value: object) -> str:
    """``value`` as it would be typed in a call (arrays as lists, callables by name)."""
    if isinstance(value, Pose):
        return repr(np.round(value.as_array(), 12).tolist())
    if isinstance(value, np.ndarray):
        return repr(value.tolist())
    if isinstance(value, os.PathLike):
        return repr(os.fspath(value))
    if callable(value):
        return f"<{getattr(value, '__name__', 'callable')}>"
    return repr(value)


def _api_command(robot: Robot, out_dir: object, arguments: dict[str, object]) -> str:
    """The ``write_report(...)`` call that wrote the report, with its arguments."""
    args = ", ".join(f"{k}={_literal(v)}" for k, v in arguments.items())
    return f"write_report(<Robot {robot.name!r}>, {_literal(out_dir)}, {args})"


def write_report(
    robot: Robot,
    out_dir: str | Path,
    *,
    pose: Pose | ArrayLike | None = None,
    loads: ArrayLike | None = None,
    n_modes: int = 12,
    workspace_shape: tuple[int, int] | None = (9, 9),
    progress: ProgressCallback | None = None,
    max_modes: int = MAX_MODES,
    command: str | Sequence[str] | None = None,
    robot_toml: str | None = None,
) -> Path:
    """Run the analyses of ``robot`` at ``pose`` and write an HTML report into ``out_dir``.

    The report holds: the command and the robot file that produced it, the models' assumptions
    and the warnings of the analyses; the robot with its sagging cable profiles (sag
    exaggerated, factor stated); the statics of both models (tensions at the platform and exit
    points against the bounds, unstrained lengths and their difference, sag); the eigenvalues
    of the Cartesian stiffness of the three models; the pose error against the added load
    (catenary and spring forward models, each with the lengths commanded by either model); the
    natural frequencies by the spring, spring-geometric, sag-static and DSM methods with their
    cable/platform labels; the FRF ``|H_zz|`` of the DSM model; and maps of the platform
    frequency, the cable-mode interference and the pose error on a z-slice at the pose's
    height.

    Parameters
    ----------
    robot : Robot
    out_dir : str or path
        Directory to write into (created if needed): ``report.html``, ``report.json`` and a
        hidden manifest. The report is written into a temporary directory beside it and moved
        in only once complete: the files of an earlier report there (:data:`REPORT_FILES`,
        :data:`OLDER_REPORT_FILES`, and those its :data:`MANIFEST` lists) are replaced or
        removed, other files are left alone. On an error or ``KeyboardInterrupt`` before that,
        ``out_dir`` is left as it was (or not created).
    pose : Pose or array_like, optional
        ``[x, y, z, rx, ry, rz]`` [m, rad]; default the robot's ``home_pose``.
    loads : array_like, optional
        Added masses at the centre of mass for the pose-error curves [kg] (0 is always
        included); default 6 values from 0 to half the platform mass.
    n_modes : int, optional
        Lowest DSM modes listed in the table, at most ``max_modes``.
    workspace_shape : (int, int) or None, optional
        Points of the workspace maps along x and y; None skips them.
    progress : callable (done, total), optional
        Called with the steps done and their total after each step of the report (and each
        chunk of the workspace sweeps); None (or False) is silent. Nothing is drawn here:
        ``cdpr-fast report`` passes a progress bar.
    max_modes : int, optional
        Most DSM modes of one search (default :data:`cdpr_fast.dynamics.MAX_MODES`).
    command : str or sequence of str, optional
        The command that produced the report, echoed on the page (``cdpr-fast report`` passes
        its argv; a sequence is shell-quoted). Default: this ``write_report(...)`` call with
        its arguments.
    robot_toml : str, optional
        The text of the robot file, echoed on the page (``cdpr-fast report`` passes the file
        it read). Default: ``robot.to_toml_string()``.

    Returns
    -------
    pathlib.Path
        The written ``report.html``.

    Raises
    ------
    InvalidInputError
        Bad ``out_dir`` (not a path, or an existing file), pose, loads, ``n_modes``,
        ``workspace_shape``, ``progress``, ``command`` or ``robot_toml``; or a directory in
        ``out_dir`` has the name of a report file.
    InfeasiblePoseError, ConvergenceError
        The statics at ``pose`` cannot be solved (nothing is written then).
    """
    t0 = time.perf_counter()
    if not isinstance(robot, Robot):
        raise _invalid("robot", f"expected a Robot, got {type(robot).__name__}")
    out = _out_dir(out_dir)
    call = _check_command(command)
    if robot_toml is not None and not isinstance(robot_toml, str):
        raise _invalid(
            "robot_toml", f"expected the robot file's text (a str), got {type(robot_toml).__name__}"
        )
    if call is None:
        arguments: dict[str, object] = {
            "pose": pose,
            "loads": loads,
            "n_modes": n_modes,
            "workspace_shape": workspace_shape,
        }
        if progress is not None:
            arguments["progress"] = progress
        if max_modes != MAX_MODES:
            arguments["max_modes"] = max_modes
        call = _api_command(robot, out_dir, arguments)
    if pose is None:
        if robot.home_pose is None:
            raise _invalid("pose", "required: the robot has no home_pose")
        pose = robot.home_pose
    pose = as_pose(pose)
    masses = pose_error_masses(robot, loads)
    n_modes = check_limit("n_modes", n_modes, "max_modes", max_modes)
    ws_shape: tuple[int, int] | None = None
    if workspace_shape is not None:
        shape = tuple(workspace_shape)
        if len(shape) != 2 or not all(isinstance(v, (int, np.integer)) and v >= 1 for v in shape):
            raise _invalid("workspace_shape", f"expected two positive integers, got {shape!r}")
        ws_shape = (int(shape[0]), int(shape[1]))
    steps = _Steps(_callback(progress), workspace=ws_shape is not None)
    data: dict[str, Any] = {
        "robot": robot.name,
        "pose": pose.as_array(),
        "version": __version__,
        "command": call,
    }
    notes: list[str] = []

    staging: _Staging | None = None
    try:
        with collect_warnings() as caught:
            steps.emit(0)

            # -- statics and the robot figure ------------------------------------------------------
            an = PoseAnalysis.solve(robot, pose)  # before anything is written
            staging = _Staging.create(out)
            page = _Page(staging.path)
            sd = an.statics_table()
            data["statics"] = sd
            sag_scale = visible_sag_scale(robot, an.catenary, SAG_FRACTION)
            fig = _new_figure(8.0, 5.6)
            plot_robot(robot, an.catenary, fig.add_subplot(projection="3d"), sag_scale=sag_scale)
            sag_text = (
                f", their sag (each point's distance from its chord) drawn {sag_scale:g} times "
                "its true size so that it shows (the table below gives the true sag)"
                if sag_scale != 1
                else ", true to scale"
            )
            fig_robot = page.figure(
                fig,
                "robot",
                "The robot at the pose, axes in m on equal scales. Solid red: the cables as "
                f"elastic catenaries{sag_text}. Dashed grey: the straight chords. Black "
                "triangles: the exit points A; dashed black: the frame's footprint on the "
                "floor (the convex hull of the exit points). Blue: the platform.",
            )
            fig = _new_figure(max(6.0, 0.55 * robot.m + 2.5), 3.6)
            plot_tensions(robot, an.catenary, fig.add_subplot())
            fig_tensions = page.figure(
                fig,
                "tensions",
                "Catenary tensions [N] of each cable at the platform (τ_B) and at the exit point "
                "(τ_A), against the bounds: τ_min [N] (dashed) applies to τ_B, τ_max [N] (solid) "
                "to τ_A. A log axis when the bounds span more than a decade over the tensions.",
            )
            steps.step()

            # -- stiffness -------------------------------------------------------------------------
            kd = an.stiffness_table()
            data["stiffness"] = kd
            trans = an.translational_eigenvalues
            data["stiffness_translational_eigenvalues"] = trans
            steps.step()

            # -- pose error ------------------------------------------------------------------------
            results = an.pose_errors(masses)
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
                "pose_error",
                "Pose error [mm] against the added mass [kg], unstrained lengths held: vertical "
                "component (left) and norm (right). Solid: catenary forward model; dashed: "
                "spring.",
                wide=True,
            )
            steps.step()

            # -- natural frequencies ---------------------------------------------------------------
            modes: dict[str, Modes] = {m: an.modes(m) for m in MODE_METHODS[:-1]}
            modes["dsm"] = an.modes("dsm", n_modes=n_modes, max_modes=max_modes)
            f_lo, f_hi = an.frf_band
            band = an.modes("dsm", fmax=f_hi)
            data["modes"] = {
                m: {
                    "frequencies": md.frequencies,
                    "labels": list(md.labels),
                    "cable_energy_share": md.cable_energy_share,
                }
                for m, md in modes.items()
            }
            data["dsm_band"] = {
                "fmax": f_hi,
                "frequencies": band.frequencies,
                "labels": list(band.labels),
            }
            pairing: dict[str, Any] | None
            try:
                pairing = an.mode_pairs(max_modes=max_modes)
            except CdprError as exc:  # the table lines the modes up by index instead
                pairing = None
                notes.append(f"DSM platform modes not paired with the static models: {exc}")
            else:
                sel = pairing["dsm"]
                data["mode_pairs"] = {
                    "dsm": {
                        "frequencies": sel.frequencies,
                        "mode_numbers": sel.mode_numbers,
                        "direction": list(sel.direction),
                        "platform_share": sel.platform_share,
                        "nearby_cable_modes": [
                            {"number": c["number"], "frequency": c["frequency"]}
                            for c in sel.nearby_cable_modes
                        ],
                    },
                    "pairs": {
                        m: [
                            {
                                "index": int(pr.index_a),
                                "dsm_index": int(pr.index_b),
                                "frequency": float(pr.frequency_a),
                                "dsm_frequency": float(pr.frequency_b),
                                "mac": float(pr.mac),
                            }
                            for pr in pairs
                        ]
                        for m, pairs in pairing["pairs"].items()
                    },
                }
            fig = _new_figure(7.0, 5.0)
            shown: dict[str, Modes] = {m: modes[m] for m in MODE_METHODS[:-1]}
            shown[f"dsm (< {f_hi:.3g} Hz)"] = band
            plot_frequencies(shown, fig.add_subplot(), fmax=f_hi)
            fig_freq = page.figure(
                fig,
                "frequencies",
                "Natural frequencies [Hz] by method: platform modes long blue bars, cable modes "
                f"short red ones; the DSM column holds every mode below {f_hi:.3g} Hz.",
            )
            steps.step()

            # -- FRF -------------------------------------------------------------------------------
            frf = an.frf(np.linspace(f_lo, f_hi, 3000))
            dof_z = 2
            peaks = an.frf_peaks(frf, dof=dof_z)
            data["frf"] = {
                "dof": dof_z,
                "damping": frf.damping,
                "fmin": f_lo,
                "fmax": f_hi,
                "peaks": [pk.as_dict() for pk in peaks],
            }
            fig = _new_figure(10.0, 5.6)
            grid = fig.add_gridspec(2, 1, height_ratios=(2.3, 1.0))
            ax_mag = fig.add_subplot(grid[0])
            plot_frf(
                frf,
                (ax_mag, fig.add_subplot(grid[1], sharex=ax_mag)),
                dof=dof_z,
                modes=band,
                peaks=peaks,
            )
            fig_frf = page.figure(
                fig,
                "frf",
                f"Receptance |H_zz| [m/N] of the DSM model (cable loss factor {frf.damping:g}) "
                "and its phase [rad] against the frequency [Hz]; vertical lines: DSM natural "
                "frequencies, solid blue for platform modes, thin dashed red for cable modes; "
                "markers: the peaks, tied to a platform mode (blue circle) or a cable mode (red "
                "triangle).",
                wide=True,
            )
            steps.step()

            # -- workspace maps --------------------------------------------------------------------
            if ws_shape is None:
                ws_html = '<p class="note">Workspace maps skipped (no grid requested).</p>'
            else:
                try:
                    maps = workspace_maps(
                        robot, pose, ws_shape, float(masses.max()), progress=steps.sweeps()
                    )
                except CdprError as exc:
                    ws_html = f'<p class="note">Workspace sweep failed: {_e(exc)}</p>'
                else:
                    data["workspace"] = maps.as_dict()
                    ws_html = _workspace_section(maps, page)
                steps.sweeps_done()

        for w in caught:
            text = str(w).strip().splitlines()[0] if str(w).strip() else ""
            if text and text not in notes:
                notes.append(text)
        data["warnings"] = notes
        reach = _dsm_reach(f_hi, modes["dsm"], band, pairing)
        data["assumptions"] = {
            "axial_inertia": an.axial_reach(reach),
            "largest_sag_ratio": float(np.max(an.sag / an.cable_parameters["chord"])),
            "sag_drawn_scale": sag_scale,
        }
        data["seconds"] = time.perf_counter() - t0

        # -- the page -----------------------------------------------------------------------------
        params, sag = an.cable_parameters, an.sag
        page.add(_header(robot, pose, __version__))
        page.add(_input_section(robot, call, robot_toml))
        page.add(_assumptions_section(data["assumptions"], float(frf.damping)))
        page.add(_warnings_section(notes))
        page.add(
            '<h2 id="robot-view">Robot and cable profiles</h2>'
            f'<div class="figs">{fig_robot}</div>'
            + _table(
                [
                    "cable",
                    "chord l [m]",
                    "sag [mm]",
                    "sag / l [%]",
                    "chord tension T [N]",
                    "λ² [-]",
                ],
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
            + "<p>Sag: largest distance of the catenary from its chord [mm]. λ²: Irvine's "
            "parameter (sag dominates the axial compliance when it is large, λ² ≳ 1).</p>"
        )
        page.add(_statics_section(robot, sd, fig_tensions))
        page.add(_stiffness_section(robot, kd, trans))
        page.add(_pose_error_section(results, masses, fig_pe))
        page.add(_modes_section(modes, band, f_hi, int(n_modes), fig_freq, pairing))
        page.add(_frf_section(peaks, band, fig_frf, dof_z))
        page.add(f'<h2 id="workspace">Workspace maps</h2>{ws_html}')
        page.write_json(data)
        page.add(
            f'<footer>Numbers (SI units): <a href="report.json">report.json</a>, written beside '
            f"this page. Written by cdpr_fast {_e(__version__)} on "
            f"{_e(_dt.datetime.now().strftime('%Y-%m-%d %H:%M'))} in {data['seconds']:.1f} s. "
            "Models: elastic catenary (Irvine 1981), cable dynamic stiffness (Irvine &amp; "
            "Caughey 1974; Starossek 1991) and its robot assembly (Yuan, Courteille &amp; "
            "Deblaise 2015), Wittrick–Williams mode count (1971).</footer>"
        )
        (page.out / PAGE).write_text(
            _html_document(f"{robot.name}: cdpr_fast report", "".join(page.parts)),
            encoding="utf-8",
        )
        page.files.append(PAGE)
        staging.publish(page.files)
    except BaseException:  # also Ctrl-C: nothing half-written is left behind
        if staging is not None:
            staging.discard()
        raise
    steps.step()
    return out / PAGE


def _dsm_reach(f_hi: float, listed: Modes, band: Modes, pairing: dict[str, Any] | None) -> float:
    """The highest frequency [Hz] at which the report uses the DSM.

    The top of the FRF band, the modes found and the tops of the mode searches (the
    platform-mode search may go far above the modes it finds).
    """
    searches = [listed, band] + ([pairing["dsm"]] if pairing is not None else [])
    found = [f_hi]
    for md in searches:
        found += [*np.asarray(md.frequencies, dtype=float), float(md.search_top)]
    values = np.asarray(found, dtype=float)
    values = values[np.isfinite(values)]
    return float(values.max()) if values.size else float(f_hi)


SECTIONS = (
    ("input", "Input"),
    ("assumptions", "Assumptions"),
    ("warnings", "Warnings"),
    ("robot-view", "Robot"),
    ("statics", "Statics"),
    ("stiffness", "Stiffness"),
    ("pose-error", "Pose error"),
    ("modes", "Natural frequencies"),
    ("frf-section", "FRF"),
    ("workspace", "Workspace maps"),
)
"""The page's sections (their ``id`` and title in the table of contents)."""


def _input_section(robot: Robot, call: str, robot_toml: str | None) -> str:
    if robot_toml is None:
        text, what = robot.to_toml_string(), "as the package holds it (Robot.to_toml_string())"
    else:
        text, what = robot_toml, "as read"
    n_lines = len(text.splitlines())
    return (
        '<h2 id="input">Input</h2>'
        f"<p>Command:</p><pre><code>{_e(call)}</code></pre>"
        f"<details><summary>Robot file of {_e(robot.name)} ({_e(what)}, TOML, {n_lines} "
        f"lines)</summary><pre><code>{_e(text)}</code></pre></details>"
    )


def _assumptions_section(facts: dict[str, Any], damping: float) -> str:
    ax = facts["axial_inertia"]
    sag_ratio = 100 * facts["largest_sag_ratio"]
    reach = (
        f"The highest frequency at which the DSM is used here, {ax['frequency']:.4g} Hz (the "
        "top of the FRF band, or the highest mode a mode search reached), is "
        f"{100 * ax['fraction']:.3g} % of the lowest first axial frequency of the cables "
        f"({ax['axial_frequency']:.4g} Hz, cable {ax['cable']}): an error of order (f/f_ax)² ≈ "
        f"{100 * ax['error']:.2g} % there"
        + (
            f", above the {100 * ax['limit']:.3g} % where the package warns: the DSM's highest "
            "modes are not reliable (see Warnings)."
            if ax["fraction"] > ax["limit"]
            else f" (the package warns above {100 * ax['limit']:.3g} %)."
        )
    )
    items = [
        "Fixed exit points: each cable leaves the frame at a fixed point A; pulley kinematics "
        "(the exit point moving round its pulley, the cable wrapped on it) are not modelled.",
        "Statics: each cable an elastic catenary (Irvine); the tension distribution minimises "
        "Σ τ_B² within the bounds. Knee margin of the sag-aware inverse statics: a τ_min below "
        "the lowest tension a catenary can have at B over its span is raised to 1.05 × that "
        "tension, where the cable's force curve is regular (docs/statics.md of cdpr_fast).",
        "Cable dynamics (DSM): the linear theory of a shallow-sag cable (Irvine–Caughey 1974), "
        "small vibrations about a parabolic static profile; the largest sag/chord ratio here is "
        f"{sag_ratio:.3g} % (the theory asks for a shallow profile, up to about 1:8).",
        "No axial inertia in the DSM: the dynamic tension is uniform along each cable. " + reach,
        "The static-stiffness models (spring, spring-geometric, sag-static) carry the platform "
        "mass only: they have no cable modes. Natural frequencies are undamped; the FRF uses a "
        f"cable loss factor of {damping:g}.",
        "Units: SI (m, N, kg, s, rad); frequencies in Hz; stiffness in N/m, N/rad, N m/rad. The "
        "tables and figures show sag, ΔL0 and pose errors in mm (stated in each header); "
        "report.json holds every number in SI.",
    ]
    return (
        '<h2 id="assumptions">Assumptions</h2><ul class="assumptions">'
        + "".join(f"<li>{_e(t)}</li>" for t in items)
        + "</ul>"
    )


def _warnings_section(notes: Sequence[str]) -> str:
    if not notes:
        return '<h2 id="warnings">Warnings</h2><p class="ok">No warnings.</p>'
    return (
        f'<h2 id="warnings">Warnings</h2><p>{len(notes)} warning(s) from the analyses:</p>'
        + "".join(f'<p class="note">{_e(n)}</p>' for n in notes)
    )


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
        "<p>Catenary: heavy elastic cables (Irvine's elastic catenary). Spring: the classic "
        "straight massless elastic cables. Forces are the tensions of the cables. Units: see "
        "Assumptions.</p>"
        + "<nav>On this page: "
        + "".join(f'<a href="#{k}">{_e(t)}</a>' for k, t in SECTIONS)
        + "</nav>"
    )


def _statics_section(robot: Robot, sd: dict[str, Any], fig_tensions: str = "") -> str:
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
        '<h2 id="statics">Statics: catenary vs spring</h2>'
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
        + (f'<div class="figs">{fig_tensions}</div>' if fig_tensions else "")
    )


def _stiffness_section(robot: Robot, kd: dict[str, Any], trans: dict[str, FloatArray]) -> str:
    models = STIFFNESS_MODELS
    rows = [
        [f"λ{i + 1}", *(float(kd[m]["eigenvalues"][i]) for m in models)] for i in range(robot.dof)
    ]
    rows_t = [[f"λ{i + 1}", *(float(trans[m][i]) for m in models)] for i in range(3)]
    ratio = float(trans["spring"][0] / trans["catenary"][0])
    return (
        '<h2 id="stiffness">Cartesian stiffness</h2>'
        "<p>Eigenvalues of the 6×6 restoring stiffness (mixed units: N/m, N/rad, N m/rad).</p>"
        + _table(["", "catenary", "spring", "spring-geometric"], rows, ".4e")
        + "<p>Eigenvalues of its translational block [N/m].</p>"
        + _table(["", "catenary", "spring", "spring-geometric"], rows_t, ".4e")
        + f"<p>The spring model over-predicts the weakest translational stiffness by a factor "
        f"{ratio:.3g}.</p>"
    )


def _pose_error_section(
    results: dict[str, PoseErrorResult], masses: FloatArray, fig_html: str
) -> str:
    rows = []
    for k, m in enumerate(masses):
        rows.append([f"{m:.4g}", *(float(1e3 * r.position_error[k, 2]) for r in results.values())])
    return (
        '<h2 id="pose-error">Pose error under load</h2>'
        "<p>Unstrained lengths commanded for the pose at the platform weight by either model, "
        "then held while a mass is added at the centre of mass; each forward model finds the "
        "new equilibrium. A failed load case is shown as –.</p>"
        f'<div class="figs">{fig_html}</div>'
        + _table(["added mass [kg]", *(f"Δz {k} [mm]" for k in results)], rows, ".4g")
    )


def _first_platform_text(band: Modes, f_hi: float) -> str:
    plat = [i for i, lab in enumerate(band.labels) if lab == "platform"]
    if plat:
        return (
            f"The first platform-dominated DSM mode is #{plat[0] + 1} at "
            f"{band.frequencies[plat[0]]:.4g} Hz: {plat[0]} cable mode(s) lie below it."
        )
    return (
        f"No DSM mode below {f_hi:.3g} Hz is platform-dominated: "
        f"all {band.frequencies.size} are cable modes."
    )


def _paired_rows(pairing: dict[str, Any]) -> tuple[list[list[Any]], list[str], str]:
    """Rows of the mode table pairing the static models' modes with the DSM's (by MAC).

    One row per selected DSM platform mode: its number among all the DSM's modes, frequency,
    direction, platform share and the cable modes near it, then each static method's mode
    paired with it. Returns the rows, their CSS classes and a note naming the static modes
    with no DSM partner.
    """
    dsm: Modes = pairing["dsm"]
    methods = list(pairing["pairs"])
    by_dsm = {m: {int(p.index_b): p for p in pairs} for m, pairs in pairing["pairs"].items()}
    f = dsm.frequencies
    numbers = getattr(dsm, "mode_numbers", np.arange(1, f.size + 1))
    direction = list(getattr(dsm, "direction", [""] * f.size))
    share = getattr(dsm, "platform_share", 1.0 - np.nan_to_num(dsm.cable_energy_share))
    nearby = tuple(getattr(dsm, "nearby_cable_modes", ()))
    rows: list[list[Any]] = []
    for k in range(f.size):
        near = nearby[k] if k < len(nearby) else None
        if near is None:
            cables = ""
        elif len(near) == 0:
            cables = "none"
        else:
            fr = np.asarray(near["frequency"], dtype=float)
            cables = f"{len(near)}: {fr.min():.4g}–{fr.max():.4g}"
        row: list[Any] = [
            str(int(numbers[k])),
            float(f[k]),
            direction[k] if k < len(direction) else "",
            _num(float(share[k]), ".2f"),
            cables,
        ]
        first = by_dsm[methods[0]].get(k)
        if first is not None:
            fs = float(first.frequency_a)
            row += [fs, _num(float(first.mac), ".3f"), _num(100 * (f[k] / fs - 1), "+.1f")]
        else:
            row += ["–", "", ""]
        for m in methods[1:]:
            pair = by_dsm[m].get(k)
            row.append(float(pair.frequency_a) if pair is not None else "–")
        rows.append(row)
    lonely = []
    for m in methods:
        md: Modes = pairing["statics"][m]
        paired = {int(p.index_a) for p in pairing["pairs"][m]}
        words = list(getattr(md, "direction", [""] * md.frequencies.size))
        missing = [
            f"#{i + 1} {md.frequencies[i]:.4g} Hz" + (f" ({words[i]})" if words[i] else "")
            for i in range(md.frequencies.size)
            if i not in paired
        ]
        if missing:
            lonely.append(f"{m}: {', '.join(missing)}")
    note = (
        "Static-model modes with no DSM platform mode of similar shape (their motion is spread "
        "over cable modes, or lies above the modes listed): " + "; ".join(lonely) + "."
        if lonely
        else "Every static-model mode has a DSM partner."
    )
    return rows, ["platform"] * len(rows), note


def _modes_section(
    modes: dict[str, Modes],
    band: Modes,
    f_hi: float,
    n_modes: int,
    fig_freq: str,
    pairing: dict[str, Any] | None = None,
) -> str:
    intro = (
        '<h2 id="modes">Natural frequencies</h2>'
        "<p>spring, spring-geometric, sag-static: the platform mass on the static stiffness of "
        "that model (no cable modes). DSM: the robot dynamic stiffness with sagging, vibrating "
        "cables; every mode found by the Wittrick–Williams count; a mode is labelled cable or "
        "platform by where most of its kinetic energy is.</p>"
    )
    if pairing is None or pairing["dsm"].frequencies.size == 0:
        rows, classes = _modes_rows(modes, n_modes)
        table = _table(
            ["#", *(f"{m} [Hz]" for m in modes), "DSM mode", "cable energy share"],
            rows,
            ".5g",
            row_classes=classes,
        )
        after = ""
        if pairing is not None:  # the platform-mode search found none
            top = float(getattr(pairing["dsm"], "search_top", float("nan")))
            where = f" up to {top:.4g} Hz" if np.isfinite(top) else ""
            after = (
                f'<p class="note">The DSM has no platform-dominated mode{_e(where)}: the '
                "modes are listed by order, not paired by shape.</p>"
            )
    else:
        rows, classes, note = _paired_rows(pairing)
        others = list(pairing["pairs"])
        table = _table(
            [
                "DSM #",
                "DSM [Hz]",
                "direction",
                "platform share",
                "cable modes ±10 % [Hz]",
                f"{others[0]} [Hz]",
                "MAC",
                f"DSM vs {others[0]} [%]",
                *(f"{m} [Hz]" for m in others[1:]),
            ],
            rows,
            ".5g",
            row_classes=classes,
        )
        n_plat = pairing["dsm"].frequencies.size
        after = (
            f"<p>The first {n_plat} platform modes of the DSM (DSM #: the mode's number among "
            "all the DSM's modes, cable modes included) with the cable modes within ±10 % of "
            "each, and on its row the mode of each static model paired with it by the MAC of "
            "the platform motion with the platform mass (not by order). "
            f"{_e(note)}</p>"
        )
    return (
        intro
        + table
        + after
        + f"<p>{_e(_first_platform_text(band, f_hi))}</p>"
        + f'<div class="figs">{fig_freq}</div>'
    )


def _frf_section(peaks: Sequence[FrfPeak], band: Modes, fig_frf: str, dof: int) -> str:
    name = "xyz"[dof] * 2 if dof < 3 else ("rx", "ry", "rz")[dof - 3] * 2
    unit = "m/N" if dof < 3 else "rad/(N m)"
    with_direction = any(pk.direction is not None for pk in peaks)
    shown = list(peaks)
    omitted = 0
    if len(shown) > 24:  # many cable peaks: list the platform ones
        shown = [pk for pk in peaks if pk.label == "platform"]
        omitted = len(peaks) - len(shown)
    rows = []
    for pk in shown:
        row: list[Any] = [
            f"{pk.frequency:.5g}",
            float(pk.magnitude),
            _num(pk.phase, ".2f"),
            str(pk.mode_index + 1) if pk.mode_index is not None else "–",
            float(pk.mode_frequency),
            pk.label or "none",
        ]
        if with_direction:
            row.append(pk.direction or "")
        rows.append(row)
    classes = ["platform" if pk.label == "platform" else "" for pk in shown]
    head = ["peak [Hz]", f"|H_{name}| [{unit}]", "phase [rad]", "DSM #", "mode [Hz]", "mode"]
    if with_direction:
        head.append("direction")
    n_plat = sum(pk.label == "platform" for pk in peaks)
    text = (
        f"{len(peaks)} peaks of |H_{name}| in the band, {n_plat} of them platform modes"
        + (f" ({omitted} cable-mode peaks not listed: see report.json)" if omitted else "")
        + ". Peaks: scipy.signal.find_peaks on log10 |H| (prominence 0.01 decade), each tied "
        "to the DSM mode within its half-power band (≈ η f) whose modal term is largest; the "
        "phase passes through −π/2 at a lightly damped resonance."
    )
    return (
        '<h2 id="frf-section">Frequency response (FRF)</h2>'
        f'<div class="figs">{fig_frf}</div>'
        + (_table(head, rows, ".4g", row_classes=classes) if rows else "")
        + f"<p>{_e(text)}</p>"
    )


def _status_text(res: SweepResult) -> str:
    return ", ".join(f"{k} {msg}" for msg, k in status_counts(res.status).items())


def _map_height(res: SweepResult) -> float:
    """Height [in] of a row of maps 4.6 in wide each, so that its colour bar spans the maps."""
    poses = np.asarray(res.poses, dtype=float)
    spans = [float(np.ptp(poses[:, k])) if poses.size else 0.0 for k in (0, 1)]
    aspect = spans[1] / spans[0] if spans[0] > 0 and spans[1] > 0 else 1.0
    return float(np.clip(1.1 + 3.5 * aspect, 2.6, 7.5))


def _workspace_section(maps: WorkspaceMaps, page: _Page) -> str:
    res_f, res_e, z = maps.frequency, maps.pose_error, maps.z
    figs = []
    if "first_platform_frequency_dsm" in res_f.data:
        dsm_q = "first_platform_frequency_dsm"
        dsm_text = "first platform-dominated frequency of the DSM (left)"
    else:
        dsm_q = "first_frequency_dsm"
        dsm_text = "first natural frequency of the DSM (left, cable modes included)"
    near = "cable_modes_near_first_platform_mode"
    # (sweep, figure id, quantities, caption, colour map, factor, colour bar label)
    pairs: list[tuple[SweepResult, str, tuple[str, ...], str, str | None, float, str]] = [
        (
            res_f,
            "workspace_frequency",
            (dsm_q, "first_frequency_spring"),
            f"Platform frequency [Hz] on one colour scale: {dsm_text} and first natural "
            "frequency of the spring model (right). Axes: x, y [m].",
            None,
            1.0,
            "platform frequency [Hz]",
        ),
        (
            res_f,
            "workspace_cable_modes",
            (near,),
            "Cable-mode interference: the number of cable modes [-] within ±10 % of the first "
            "platform mode of the DSM at each pose (0: no cable mode near it). Axes: x, y [m].",
            "magma_r",
            1.0,
            "cable modes within ±10 % [-]",
        ),
        (
            res_e,
            "workspace_pose_error",
            ("pose_error_catenary", "pose_error_spring"),
            f"Norm of the position error [mm] under {maps.load:g} kg added at the centre of "
            "mass, lengths of each model held: catenary (left) and spring (right) models, on "
            "one colour scale. Axes: x, y [m].",
            None,
            1e3,
            "|position error| [mm]",
        ),
    ]
    for res, name, quantities, caption, cmap, factor, label in pairs:
        have = [q for q in quantities if q in res.data]
        if not have:
            continue
        vals = np.concatenate([np.asarray(res.data[q], dtype=float).reshape(-1) for q in have])
        vals = factor * vals[np.isfinite(vals)]
        lims = (float(vals.min()), float(vals.max())) if vals.size else (None, None)
        if cmap is not None and vals.size:  # a count: from 0, at least 0..1
            lims = (0.0, max(1.0, float(vals.max())))
        fig = _new_figure(4.6 * len(have) + 1.0, _map_height(res))
        axes = []
        for k, q in enumerate(have):
            ax = fig.add_subplot(1, len(have), k + 1)
            plot_workspace_slice(
                res,
                q,
                ax,
                axis="z",
                index=0,
                vmin=lims[0],
                vmax=lims[1],
                cmap=cmap or "viridis",
                scale=factor,
                colorbar=False,
            )
            ax.set_title(f"{q}, z = {z:.3g} m", fontsize=9)
            axes.append(ax)
        fig.colorbar(axes[0].collections[0], ax=axes, label=label)
        figs.append(page.figure(fig, name, caption, wide=len(have) > 1))
    if maps.feasible:
        cat, spr = maps.feasible["catenary"], maps.feasible["spring"]
        fig = _new_figure(6.4, _map_height(res_f))
        ax = fig.add_subplot(1, 1, 1)
        plot_feasibility_slice(res_f.poses, cat, spr, ax)
        ax.set_title(f"wrench feasibility under the weight, z = {z:.3g} m", fontsize=9)
        gained, lost = int(np.sum(cat & ~spr)), int(np.sum(spr & ~cat))
        caption = (
            "Where each model holds the platform weight within the tension bounds "
            f"(feasible workspace): {int(np.sum(cat))} poses with sagging cables, "
            f"{int(np.sum(spr))} with straight ones; sag makes {gained} reachable and costs "
            f"{lost}. Axes: x, y [m]."
        )
        figs.append(page.figure(fig, "workspace_feasible", caption, wide=False))
    nx, ny = maps.shape
    return (
        f"<p>{nx} × {ny} poses at z = {z:.4g} m with the pose's "
        f"orientation. Frequency maps: {_e(_status_text(res_f))}; pose-error maps: "
        f"{_e(_status_text(res_e))}. Grey cells: poses that failed (infeasible, or the "
        "forward problem under the load did not converge); hatched cells: no mode with a "
        "platform share above one half (the completeness bound), so no platform frequency.</p>"
        + f'<div class="figs">{"".join(figs)}</div>'
    )


# -- the measurement comparison -----------------------------------------------------------------

MEASUREMENT_PAGE = "measurements.html"
"""The page of :func:`measurement_report`: the model against measurements, before and after a
fit, figures embedded."""

MEASUREMENT_SECTIONS = (
    ("fit-input", "Input"),
    ("fit-parameters", "Fitted parameters"),
    ("fit-modes", "Modes"),
    ("fit-frf", "FRFs"),
    ("fit-pose-errors", "Pose errors"),
    ("fit-residuals", "Residuals"),
)
"""The sections of :data:`MEASUREMENT_PAGE` (``id``, title)."""

_UNITS = {"axial_stiffness": "N", "loss_factor": "-", "linear_density": "kg/m"}


def _pose_text(pose: ArrayLike) -> str:
    return str(np.round(np.asarray(pose, dtype=float), 4).tolist())


def measurement_report(
    robot: Robot,
    result: Any,
    measurements: Sequence[Any],
    out_dir: str | Path,
    *,
    command: str | Sequence[str] | None = None,
) -> Path:
    """Write the measurement comparison page of a fit: ``measurements.html`` in ``out_dir``.

    Sections: the fitted parameters with their standard errors against the base robot's; the
    measured modes and the modes identified in each measured FRF against the paired model
    modes before and after the fit (frequency, damping ratio, MAC where a shape was measured);
    each measured FRF overlaid on the model's before and after the fit (``|H|`` on a log scale,
    and the phase); the measured pose errors against the model's; the residuals of the fit per
    measurement. The numbers come from :func:`cdpr_fast.identification.compare`. The page is
    one file, its figures embedded as PNG ``data:`` URIs, written whole or not at all (other
    files in ``out_dir``, a :func:`write_report` among them, are left alone).

    Parameters
    ----------
    robot : Robot
        The base robot given to :func:`cdpr_fast.identification.fit`.
    result : FitResult
        What the fit returned.
    measurements : sequence of ModeMeasurement, FrfMeasurement, PoseErrorMeasurement
        The measurements of the fit.
    out_dir : str or path
        Directory to write into (created if needed).
    command : str or sequence of str, optional
        The command that produced the fit, echoed on the page.

    Returns
    -------
    pathlib.Path
        The written page.

    Raises
    ------
    InvalidInputError
        Bad ``out_dir``, ``command`` or ``result``.
    """
    from .files import write_whole
    from .identification import FitResult, compare
    from .plotting import frf_unit, plot_measured_frf

    if not isinstance(robot, Robot):
        raise _invalid("robot", f"expected a Robot, got {type(robot).__name__}")
    if not isinstance(result, FitResult):
        raise _invalid("result", f"expected a FitResult, got {type(result).__name__}")
    out = _out_dir(out_dir)
    call = _check_command(command) or (
        f"measurement_report(<Robot {robot.name!r}>, <FitResult>, <{len(measurements)} "
        f"measurements>, {_literal(out_dir)})"
    )
    with collect_warnings() as caught:
        comp = compare(robot, result, measurements)
    page = _Page(out)
    # -- parameters
    rows = []
    for name, value, se, factor in zip(
        result.names, result.values, result.standard_errors, result.factors, strict=True
    ):
        key = name.split("[")[0]
        base = result.initial_loss_factor if key == "loss_factor" else value / factor
        rows.append(
            [
                name,
                _UNITS[key],
                float(base),
                float(value),
                float(se),
                _num(100 * se / value if value else float("nan"), ".2g"),
                _num(factor if key != "loss_factor" else value / base, ".5g"),
            ]
        )
    params_html = (
        '<h2 id="fit-parameters">Fitted parameters</h2>'
        + _table(
            [
                "parameter",
                "unit",
                "base",
                "estimate",
                "standard error",
                "std. error [%]",
                "estimate / base",
            ],
            rows,
            ".6g",
        )
        + f"<p>Base: the robot file's value (the loss factor: the fit's start). Standard "
        f"errors from the Jacobian of the weighted residuals at the solution, scaled by the "
        f"residual variance (docs/identification.md#standard-errors). Cost ½Σr² = "
        f"{result.cost:.5g} over {result.residuals.size} residuals, {result.nfev} model "
        f"evaluations over {len(result.starts)} starts.</p>"
    )
    # -- modes
    mode_rows = []
    for m in comp.modes:
        mode_rows.append(
            [
                f"{m.measurement} ({'measured' if m.source == 'modes' else 'identified in FRF'})",
                _pose_text(m.pose[:3]),
                float(m.frequency),
                str(m.mode_before or "–"),
                float(m.frequency_before),
                str(m.mode_after or "–"),
                float(m.frequency_after),
                _num(100 * (m.frequency_after / m.frequency - 1), "+.2f"),
                _num(m.damping_ratio, ".4g"),
                _num(m.damping_before, ".4g"),
                _num(m.damping_after, ".4g"),
                _num(m.mac, ".3f"),
            ]
        )
    modes_html = '<h2 id="fit-modes">Modes: measured and identified vs model</h2>' + (
        _table(
            [
                "measurement",
                "position [m]",
                "f measured [Hz]",
                "DSM # before",
                "f before [Hz]",
                "DSM # after",
                "f after [Hz]",
                "f after vs measured [%]",
                "ζ measured [-]",
                "ζ before [-]",
                "ζ after [-]",
                "MAC",
            ],
            mode_rows,
            ".5g",
        )
        + "<p>DSM #: the paired model mode's number in the plain list of DSM modes at that pose "
        "(cable modes included); before: the base robot at the starting loss factor "
        f"{comp.loss_factor_before:g}; after: the fitted robot at the loss factor "
        f"{comp.loss_factor_after:.4g}. Modes identified in a measured FRF by peak picking and "
        "a local modal fit (docs/identification.md#modal-identification). ζ: equivalent "
        "viscous damping ratio. MAC: of the measured shape with the fitted model's platform "
        "shape (– without a measured shape over two DOFs or more).</p>"
        if mode_rows
        else "<p>No modes were measured or identified.</p>"
    )
    # -- FRFs
    figs = []
    for c in comp.frfs:
        fr = c.measured
        fig = _new_figure(10.0, 5.2)
        grid = fig.add_gridspec(2, 1, height_ratios=(2.3, 1.0))
        ax_mag = fig.add_subplot(grid[0])
        identified = [m.frequency for m in comp.modes if m.measurement == c.measurement]
        plot_measured_frf(
            fr.frequencies,
            fr.receptance(),
            {
                f"model before the fit (η {comp.loss_factor_before:g})": c.before,
                f"model after the fit (η {comp.loss_factor_after:.3g})": c.after,
            },
            (ax_mag, fig.add_subplot(grid[1], sharex=ax_mag)),
            output=fr.output,
            input=fr.input,
            modes=identified,
        )
        unit = frf_unit(fr.output, fr.input)
        name = f"H_{fr.output}{fr.input or fr.output}"
        figs.append(
            page.figure(
                fig,
                f"frf_{c.measurement}",
                f"Measurement {c.measurement}: receptance |{name}| [{unit}] (log scale) and its "
                f"phase [rad] against the frequency [Hz] at position {_pose_text(c.pose[:3])} m; "
                "dots: measured (as a receptance); dashed: the model before the fit; solid: "
                "after; dotted vertical lines: the modes identified in the measurement.",
                wide=True,
            )
        )
    frf_html = '<h2 id="fit-frf">FRFs: measured vs model</h2>' + (
        f'<div class="figs">{"".join(figs)}</div>' if figs else "<p>No FRF was measured.</p>"
    )
    # -- pose errors
    pe_rows = []
    labels = ("x", "y", "z", "rx", "ry", "rz")
    for pe in comp.pose_errors:
        load = f"{pe.load:g} kg" if np.ndim(pe.load) == 0 else _pose_text(pe.load)
        for k in range(pe.measured.size):
            pe_rows.append(
                [
                    f"{pe.measurement}: {labels[k]}",
                    load,
                    float(1e3 * pe.measured[k]),  # mm | mrad
                    float(1e3 * pe.before[k]),
                    float(1e3 * pe.after[k]),
                ]
            )
    pe_html = '<h2 id="fit-pose-errors">Pose errors under loads</h2>' + (
        _table(
            [
                "measurement: component",
                "load",
                "measured [mm | mrad]",
                "before [mm | mrad]",
                "after [mm | mrad]",
            ],
            pe_rows,
            ".4g",
        )
        + "<p>The platform's displacement under the load, the cable lengths held "
        "(docs/statics.md#pose-error): translations in mm, rotations in mrad.</p>"
        if pe_rows
        else "<p>No pose error was measured.</p>"
    )
    # -- residuals
    res_rows = [
        [str(r["measurement"]), r["quantity"], str(r["n"]), float(r["rms"]), float(r["max"])]
        for r in sorted(result.residual_table(), key=lambda r: int(r["measurement"]))
    ]
    res_html = (
        '<h2 id="fit-residuals">Residuals</h2>'
        + _table(["measurement", "quantity", "n", "rms [σ]", "largest |r| [σ]"], res_rows, ".3g")
        + "<p>Weighted residuals at the solution: (model − measured)/σ for frequencies and "
        "damping ratios (relative), ln H (magnitude and phase) of FRFs, displacement "
        "components. Of order 1 when the model fits the measurements to their noise.</p>"
    )
    notes = []
    for w in caught:
        text = str(w).strip().splitlines()[0] if str(w).strip() else ""
        if text and text not in notes:
            notes.append(text)
    warn_html = "".join(f'<p class="note">{_e(n)}</p>' for n in notes)
    head = (
        f"<h1>{_e(robot.name)}: the model against measurements</h1>"
        + "<nav>On this page: "
        + "".join(f'<a href="#{k}">{_e(t)}</a>' for k, t in MEASUREMENT_SECTIONS)
        + "</nav>"
        + '<h2 id="fit-input">Input</h2>'
        + f"<p>Command:</p><pre><code>{_e(call)}</code></pre>"
        + f"<p>{len(measurements)} measurements; fitted: {_e(', '.join(result.names))}.</p>"
        + warn_html
    )
    text = _html_document(
        f"{robot.name}: model vs measurements",
        f"{head}{params_html}{modes_html}{frf_html}{pe_html}{res_html}"
        f"<footer>Written by cdpr_fast {_e(__version__)} on "
        f"{_e(_dt.datetime.now().strftime('%Y-%m-%d %H:%M'))}.</footer>",
    )
    out.mkdir(parents=True, exist_ok=True)
    target = out / MEASUREMENT_PAGE
    payload = text.encode("utf-8")

    def write(fh: BinaryIO) -> None:
        fh.write(payload)

    write_whole(target, write)
    return target


# -- design studies -----------------------------------------------------------------------------

DESIGN_SECTIONS = (
    ("input", "Input"),
    ("designs", "Designs"),
    ("pareto-front", "Pareto front"),
    ("parameters", "Objectives and parameters"),
    ("chosen", "Chosen design"),
)
"""The sections of a design report (their ``id`` and title in the table of contents)."""

MAX_MAP_SLICES = 4
"""Most z-slices of the chosen design's workspace maps in a design report."""


def _unit(name: str) -> str:
    unit = OBJECTIVE_UNITS.get(name, PARAMETER_UNITS.get(name, ""))
    return f"{name} [{unit}]" if unit else name


def _study_columns(ds: Any) -> tuple[list[str], list[str]]:
    """The parameters of the designs, and the objectives shown (ranked on, then constrained)."""
    params = [k for k in PARAMETERS if k in ds.data_vars]
    ranked = str(ds.attrs.get("objectives", "")).split()
    constrained = [
        c.split()[0] for c in str(ds.attrs.get("constraints", "")).split("; ") if c.strip()
    ]
    shown = list(dict.fromkeys([*ranked, *constrained])) or list(OBJECTIVES)
    return params, [k for k in shown if k in ds.data_vars]


def _design_rows(ds: Any, designs: Sequence[int]) -> list[list[Any]]:
    params, shown = _study_columns(ds)
    rows = []
    for i in designs:
        row: list[Any] = [str(i), int(ds["rank"].values[i])]
        for k in params:
            v = ds[k].values[i]
            row.append(float(v) if k in CONTINUOUS and str(v) != "" else str(v))
        row += [float(ds[k].values[i]) for k in shown]
        row += [
            "yes" if ds["meets_constraints"].values[i] else "no",
            "yes" if ds["pareto"].values[i] else "",
            str(ds["status"].values[i]),
        ]
        rows.append(row)
    return rows


def _design_headers(ds: Any) -> list[str]:
    params, shown = _study_columns(ds)
    return [
        "design",
        "rank",
        *(_unit(k) for k in params),
        *(_unit(k) for k in shown),
        "constraints met",
        "Pareto",
        "status",
    ]


def _chosen_maps(ds: Any, chosen: int, page: _Page) -> str:
    """The chosen design's per-pose results on z-slices of the study's poses."""
    poses = np.asarray(ds["poses"].values, dtype=float)
    status = np.asarray(ds["pose_status"].values[chosen], dtype=float)
    res = SweepResult(
        poses=poses,
        status=np.where(np.isfinite(status), status, -1).astype(np.int32),
        messages=[""] * poses.shape[0],
        data={
            "first_platform_frequency_dsm": np.asarray(
                ds["first_platform_frequency_dsm"].values[chosen], dtype=float
            ),
            "pose_error_catenary": np.asarray(
                ds["pose_error_catenary"].values[chosen], dtype=float
            ),
        },
    )
    zs = np.unique(poses[:, 2])
    shown_z = list(range(min(zs.size, MAX_MAP_SLICES)))
    figs = []
    maps = (
        ("first_platform_frequency_dsm", 1.0, "first platform frequency (DSM) [Hz]", "viridis"),
        ("pose_error_catenary", 1e3, "|position error| under the load [mm]", "magma_r"),
    )
    for q, factor, label, cmap in maps:
        vals = factor * res.data[q]
        vals = vals[np.isfinite(vals)]
        lims = (float(vals.min()), float(vals.max())) if vals.size else (None, None)
        fig = _new_figure(3.9 * len(shown_z) + 1.0, _map_height(res))
        axes = []
        try:
            for k in shown_z:
                ax = fig.add_subplot(1, len(shown_z), k + 1)
                plot_workspace_slice(
                    res,
                    q,
                    ax,
                    axis="z",
                    index=k,
                    vmin=lims[0],
                    vmax=lims[1],
                    cmap=cmap,
                    scale=factor,
                    colorbar=False,
                )
                axes.append(ax)
        except CdprError as exc:  # poses that are no lattice (a CSV path): no map
            return f'<p class="note">No workspace maps: {_e(exc)}</p>'
        fig.colorbar(axes[0].collections[0], ax=axes, label=label)
        caption = (
            f"Design {chosen}: {label} at the study's poses, one z-slice per panel (axes x, y "
            "[m]); grey: poses not in the study or not solved; hatched: no platform mode."
        )
        figs.append(page.figure(fig, f"chosen_{q}", caption, wide=True))
    more = (
        f" The first {MAX_MAP_SLICES} of {zs.size} heights are shown."
        if zs.size > MAX_MAP_SLICES
        else ""
    )
    return f"<p>Workspace maps of the chosen design.{more}</p>" + (
        f'<div class="figs">{"".join(figs)}</div>'
    )


def design_report(
    dataset: Any,
    out_dir: str | Path,
    *,
    command: str | Sequence[str] | None = None,
    spec_toml: str | None = None,
) -> Path:
    """Write the HTML report of a design study into ``out_dir``.

    The page holds: the command and the study file; the designs ranked (parameters, objectives
    with units, constraints met, Pareto set, status); the Pareto front of the first two
    objectives ranked on (:func:`cdpr_fast.plotting.plot_pareto_front`); each objective
    against the first numeric parameter with more than one level, coloured by a discrete one
    (:func:`cdpr_fast.plotting.plot_objectives_vs_parameter`); and the chosen design
    (:data:`cdpr_fast.design.CHOSEN_RULE`): its parameters, objectives and workspace maps (its
    first platform frequency and pose error at the study's poses, per z-slice). Written whole
    or not at all, as :func:`write_report` (``report.html``, ``report.json``, the manifest).

    Parameters
    ----------
    dataset : xarray.Dataset
        From :func:`cdpr_fast.design.run_spec` (or :func:`cdpr_fast.design.rank_designs`).
    out_dir : str or path
        Directory to write into (created if needed).
    command : str or sequence of str, optional
        The command that produced the study, echoed on the page.
    spec_toml : str, optional
        The study file's text, echoed; default the dataset's ``design_spec`` attribute.

    Returns
    -------
    pathlib.Path
        The written ``report.html``.

    Raises
    ------
    InvalidInputError
        Not a ranked design dataset (``dataset``), a bad ``out_dir`` or ``command``.
    """
    t0 = time.perf_counter()
    needed = ("rank", "pareto", "meets_constraints", "status", "poses", "pose_status")
    missing = [k for k in needed if k not in getattr(dataset, "data_vars", ())]
    if missing:
        raise _invalid(
            "dataset",
            "expected a ranked design dataset (design.run_spec or rank_designs), missing "
            f"{missing}",
        )
    out = _out_dir(out_dir)
    call = _check_command(command) or "design_report(<dataset>, ...)"
    ds = dataset
    spec_text = spec_toml if spec_toml is not None else str(ds.attrs.get("design_spec", ""))
    ranked = str(ds.attrs.get("objectives", "")).split() or ["worst_platform_frequency"]
    chosen = int(ds.attrs.get("chosen_design", -1))
    n = int(ds.sizes["design"])
    order = [int(i) for i in np.argsort(np.asarray(ds["rank"].values), kind="stable")]
    params, shown = _study_columns(ds)
    staging: _Staging | None = None
    try:
        staging = _Staging.create(out)
        page = _Page(staging.path)
        with collect_warnings():
            # -- Pareto front
            x = ranked[1] if len(ranked) > 1 else "cable_mass"
            y = ranked[0] if ranked[0] != x else "worst_platform_frequency"
            fig = _new_figure(7.0, 5.0)
            plot_pareto_front(ds, x, y, fig.add_subplot())
            front_note = (
                ""
                if len(ranked) > 1
                else f" (ranked on {ranked[0]} alone; {x} is shown for the trade-off)"
            )
            fig_front = page.figure(
                fig,
                "pareto_front",
                f"Pareto front: {_unit(y)} against {_unit(x)} of every design{front_note}. Grey "
                "dots: designs meeting the constraints; grey crosses: designs breaking one; "
                "blue: the Pareto set (non-dominated among those meeting the constraints, over "
                "all the objectives ranked on), numbered; red star: the chosen design.",
            )
            # -- objectives against a parameter
            numeric = [
                k
                for k in params
                if k in CONTINUOUS and np.unique(np.asarray(ds[k].values).astype(str)).size > 1
            ]
            if numeric:
                ncols = min(3, len(shown))
                nrows = -(-len(shown) // ncols)
                fig = _new_figure(3.6 * ncols + 0.5, 3.0 * nrows + 0.3)
                axes = [fig.add_subplot(nrows, ncols, k + 1) for k in range(len(shown))]
                plot_objectives_vs_parameter(ds, numeric[0], shown, axes)
                fig_par = page.figure(
                    fig,
                    "objectives_vs_parameter",
                    f"Each objective shown against {_unit(numeric[0])}, one line per level of "
                    "the other parameter with several levels (if any); ringed: the Pareto set.",
                    wide=True,
                )
                par_html = f'<div class="figs">{fig_par}</div>'
            else:
                par_html = '<p class="note">No numeric parameter takes more than one value.</p>'
            # -- the chosen design
            if 0 <= chosen < n:
                chosen_rows: list[list[Any]] = [
                    [_unit(k), _num(ds[k].values[chosen])] for k in params
                ]
                chosen_rows += [[_unit(k), float(ds[k].values[chosen])] for k in OBJECTIVES]
                chosen_html = (
                    f"<p>Design {chosen}, rule: {_e(ds.attrs.get('chosen_rule', ''))}.</p>"
                    + _table(["quantity", "value"], chosen_rows)
                    + _chosen_maps(ds, chosen, page)
                )
            else:
                chosen_html = (
                    '<p class="note">No design is chosen: none meets every constraint '
                    "with finite objectives.</p>"
                )
        n_pareto = int(np.sum(ds["pareto"].values))
        n_meets = int(np.sum(ds["meets_constraints"].values))
        constraints = str(ds.attrs.get("constraints", "")) or "none"
        title = str(ds.attrs.get("study", "design study"))
        robot_name = str(ds.attrs.get("title", "")).removeprefix("cdpr_fast design study of robot ")
        facts = [
            ["base robot", robot_name],
            ["designs", f"{n} ({n_meets} meet the constraints, {n_pareto} Pareto)"],
            ["poses", f"{int(ds.sizes['pose'])}: {ds.attrs.get('pose_set', '')}"],
            ["objectives ranked on", ", ".join(_unit(k) for k in ranked)],
            ["constraints", constraints],
        ]
        page.add(
            f"<h1>{_e(title)}: design study</h1><table>"
            + "".join(
                f'<tr><th class="l">{_e(k)}</th><td class="l">{_e(v)}</td></tr>' for k, v in facts
            )
            + "</table><nav>On this page: "
            + "".join(f'<a href="#{k}">{_e(t)}</a>' for k, t in DESIGN_SECTIONS)
            + "</nav>"
        )
        page.add(
            '<h2 id="input">Input</h2>'
            f"<p>Command:</p><pre><code>{_e(call)}</code></pre>"
            f"<details><summary>Study file (TOML, {len(spec_text.splitlines())} lines)"
            f"</summary><pre><code>{_e(spec_text)}</code></pre></details>"
        )
        page.add(
            '<h2 id="designs">Designs</h2><p>Ranked: the Pareto designs first, then those '
            "meeting the constraints, then the others, then the failed ones; within each "
            f"group by {_e(ranked[0])}.</p>"
            + '<div class="scroll">'
            + _table(
                _design_headers(ds),
                _design_rows(ds, order),
                row_classes=["platform" if i == chosen else "" for i in order],
            )
            + "</div><p>Highlighted: the chosen design.</p>"
        )
        page.add(f'<h2 id="pareto-front">Pareto front</h2><div class="figs">{fig_front}</div>')
        page.add(f'<h2 id="parameters">Objectives and parameters</h2>{par_html}')
        page.add(f'<h2 id="chosen">Chosen design</h2>{chosen_html}')
        seconds = time.perf_counter() - t0
        data = {
            "study": title,
            "command": call,
            "chosen_design": chosen,
            "chosen_rule": ds.attrs.get("chosen_rule", ""),
            "objectives": ranked,
            "constraints": constraints,
            "designs": [
                {
                    "design": i,
                    "rank": int(ds["rank"].values[i]),
                    "parameters": {k: ds[k].values[i].item() for k in params},
                    "objectives": {k: float(ds[k].values[i]) for k in OBJECTIVES},
                    "meets_constraints": bool(ds["meets_constraints"].values[i]),
                    "pareto": bool(ds["pareto"].values[i]),
                    "status": str(ds["status"].values[i]),
                }
                for i in range(n)
            ],
            "version": __version__,
            "seconds": seconds,
        }
        page.write_json(data)
        page.add(
            f'<footer>Numbers (SI units): <a href="report.json">report.json</a>, written beside '
            f"this page. Written by cdpr_fast {_e(__version__)} on "
            f"{_e(_dt.datetime.now().strftime('%Y-%m-%d %H:%M'))} in {seconds:.1f} s. "
            "Pareto sets: non-dominated designs; NSGA-II: Deb et al. (2002).</footer>"
        )
        (page.out / PAGE).write_text(
            _html_document(f"{title}: cdpr_fast design study", "".join(page.parts)),
            encoding="utf-8",
        )
        page.files.append(PAGE)
        staging.publish(page.files)
    except BaseException:
        if staging is not None:
            staging.discard()
        raise
    return out / PAGE
