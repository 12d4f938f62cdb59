"""Plots of robots, pose errors, natural frequencies, FRFs, workspace maps and design studies.

matplotlib is imported only inside the functions. Each function draws on ``ax`` (or on new axes
of a new figure when ``ax`` is None), returns the Axes and never calls ``plt.show()``. No physics
is computed here: every function plots results of :mod:`cdpr_fast.statics`,
:mod:`cdpr_fast.dynamics`, :mod:`cdpr_fast.workspace` or :mod:`cdpr_fast.design` (cable profiles
from :func:`cdpr_fast.analysis.cable_profiles`).

Units on the axes: positions in m, pose errors in mm (mrad for rotations), frequencies in Hz,
receptances in m/N (translations) or rad/(N m) (rotations).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, Literal, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InvalidInputError
from .pose import real_array

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from .dynamics import FrequencyResponse, FrfPeak, Modes
    from .robot import Robot
    from .statics import PoseErrorResult, StaticsResult

__all__ = [
    "FEASIBILITY_CLASSES",
    "MODE_SCALE_FRACTION",
    "QUANTITY_UNITS",
    "SAG_SCALE_FRACTION",
    "TENSION_LOG_RATIO",
    "frf_unit",
    "plot_feasibility_slice",
    "plot_frequencies",
    "plot_frf",
    "plot_measured_frf",
    "plot_mode",
    "plot_objectives_vs_parameter",
    "plot_pareto_front",
    "plot_pose_error",
    "plot_robot",
    "plot_tensions",
    "plot_workspace_slice",
    "visible_sag_scale",
]

FloatArray = NDArray[np.float64]

DOF_NAMES = ("x", "y", "z", "rx", "ry", "rz")

#: Units of the sweep quantities known to :func:`plot_workspace_slice` (colorbar labels).
QUANTITY_UNITS: dict[str, str] = {
    "first_frequency_dsm": "Hz",
    "first_frequency_spring": "Hz",
    "first_platform_frequency_dsm": "Hz",
    "cable_modes_near_first_platform_mode": "-",
    "pose_error_catenary": "m",
    "pose_error_spring": "m",
    "min_translational_stiffness": "N/m",
    "min_rotational_stiffness": "N m/rad",
    "max_lambda2": "-",
    "clamped_cable_modes_below_sag_static": "-",
    "max_tension": "N",
    "min_tension": "N",
    "max_delta_l0": "m",
}

PLATFORM_COLOR = "C0"
CABLE_COLOR = "C3"


_invalid = InvalidInputError.of


def _new_axes(projection: str | None = None) -> Axes:
    import matplotlib.pyplot as plt

    fig = plt.figure()
    return fig.add_subplot(projection=projection) if projection else fig.add_subplot()


# -- the robot --------------------------------------------------------------------------------


def _platform_edges(points: FloatArray) -> list[tuple[int, int]]:
    """Edges of the convex hull of the attachment points (polygon for coplanar points)."""
    k = points.shape[0]
    if k < 2:
        return []
    centred = points - points.mean(axis=0)
    _, sv, vt = np.linalg.svd(centred)
    scale = max(float(sv[0]), 1e-300)
    if k >= 4 and sv[2] > 1e-6 * scale:
        from scipy.spatial import ConvexHull

        hull = ConvexHull(points)
        edges: set[tuple[int, int]] = set()
        # Keep only edges between non-coplanar facets (no triangulation diagonals).
        normals = hull.equations[:, :3]
        facet_of_edge: dict[tuple[int, int], list[int]] = {}
        for f, simplex in enumerate(hull.simplices):
            for i in range(3):
                e = (int(simplex[i]), int(simplex[(i + 1) % 3]))
                e = (min(e), max(e))
                facet_of_edge.setdefault(e, []).append(f)
        for e, facets in facet_of_edge.items():
            if len(facets) != 2 or abs(float(normals[facets[0]] @ normals[facets[1]])) < 1 - 1e-3:
                edges.add(e)
        return sorted(edges)
    # Coplanar (or collinear): a polygon ordered by angle in the best-fit plane.
    xy = centred @ vt[:2].T
    order = np.argsort(np.arctan2(xy[:, 1], xy[:, 0]))
    return [(int(order[i]), int(order[(i + 1) % k])) for i in range(k)]


SAG_SCALE_FRACTION = 0.05
"""Sag exaggeration of :func:`visible_sag_scale` (and of ``plot_robot(..., sag_scale="auto")``):
the largest sag is drawn as at least this fraction of the robot's size."""


def _chord_offsets(profiles: FloatArray) -> FloatArray:
    """Offset of each profile point from its cable's chord (first to last point), (m, n, 3)."""
    a = profiles[:, :1, :]
    d = profiles - a
    chord = profiles[:, -1:, :] - a
    length = np.linalg.norm(chord, axis=-1, keepdims=True)
    e = np.divide(chord, length, out=np.zeros_like(chord), where=length > 0)
    return np.asarray(d - np.sum(d * e, axis=-1, keepdims=True) * e)


def _robot_size(robot: Robot, statics: StaticsResult) -> float:
    """Largest side of the bounding box of the exit points and the attachments [m]."""
    pts = np.concatenate([robot.exit_points, statics.pose.transform(robot.attachments)])
    return float((pts.max(axis=0) - pts.min(axis=0)).max())


def _nice_floor(x: float) -> float:
    """``x`` rounded down to 1, 2 or 5 times a power of ten."""
    k = np.floor(np.log10(x))
    for m in (5.0, 2.0, 1.0):
        if m * 10**k <= x:
            return float(m * 10**k)
    return float(10**k)


def visible_sag_scale(
    robot: Robot, statics: StaticsResult, fraction: float = SAG_SCALE_FRACTION, *, n: int = 101
) -> float:
    """The sag exaggeration that makes the largest cable sag visible in :func:`plot_robot`.

    Parameters
    ----------
    robot : Robot
    statics : StaticsResult
        A ``"catenary"`` solution of ``robot`` (a straight-cable result has no sag: 1).
    fraction : float, optional
        The largest sag is drawn as at least this fraction of the robot's size (the largest
        side of the bounding box of its exit points and attachments).
    n : int, optional
        Points per cable profile.

    Returns
    -------
    float
        A factor >= 1 rounded down to 1, 2 or 5 times a power of ten (1 when the largest sag
        is already that visible).
    """
    from .analysis import cable_profiles

    fraction = float(fraction)
    if not (np.isfinite(fraction) and fraction > 0):
        raise _invalid("fraction", f"expected a finite fraction > 0, got {fraction!r}")
    if statics.model != "catenary":
        return 1.0
    sag = float(np.linalg.norm(_chord_offsets(cable_profiles(robot, statics, n)), axis=-1).max())
    target = fraction * _robot_size(robot, statics)
    if not (sag > 0 and np.isfinite(sag)) or sag >= target:
        return 1.0
    return max(1.0, _nice_floor(target / sag))


def _footprint(points: FloatArray) -> FloatArray:
    """Convex hull of the points projected on the (x, y) plane, as a closed polygon (k+1, 2)."""
    xy = np.asarray(points, dtype=float)[:, :2]
    xy = np.unique(xy, axis=0)
    if xy.shape[0] >= 3:
        centred = xy - xy.mean(axis=0)
        sv = np.linalg.svd(centred, compute_uv=False)
        if sv[1] > 1e-9 * max(float(sv[0]), 1e-300):
            from scipy.spatial import ConvexHull

            ring = xy[ConvexHull(xy).vertices]
            return np.concatenate([ring, ring[:1]])
    if xy.shape[0] >= 2:  # collinear: the segment between the extremes
        d = xy - xy.mean(axis=0)
        axis = np.linalg.svd(d)[2][0]
        t = d @ axis
        return np.stack([xy[np.argmin(t)], xy[np.argmax(t)]])
    return xy


def plot_robot(
    robot: Robot,
    statics: StaticsResult,
    ax: Axes | None = None,
    *,
    n: int = 51,
    chords: bool = True,
    annotate: bool = False,
    sag_scale: float | Literal["auto"] = 1.0,
    floor: float | None = None,
) -> Axes:
    """Draw the robot in 3D: exit points, frame footprint, platform, cable profiles and chords.

    Parameters
    ----------
    robot : Robot
    statics : StaticsResult
        Equilibrium to draw. A ``"catenary"`` result draws each cable's elastic-catenary
        profile (from the stored end forces, nothing is re-solved); a ``"spring"`` result
        draws straight cables.
    ax : mpl_toolkits.mplot3d.Axes3D, optional
        3D axes to draw on (``projection="3d"``); new ones if None.
    n : int, optional
        Points per cable profile.
    chords : bool, optional
        Also draw the straight chords A–B dashed (the straight-cable model).
    annotate : bool, optional
        Write the cable names next to the exit points.
    sag_scale : float or "auto", optional
        Exaggeration of the sag: each profile point's distance from its chord is multiplied by
        this factor (the ends stay at A and B; 1 draws the true profile). ``"auto"``:
        :func:`visible_sag_scale`. A factor other than 1 is stated in the title.
    floor : float, optional
        Height of the floor [m], where the frame's footprint (the convex hull of the exit
        points projected on it) is drawn dashed; default 0, or the lowest point drawn when
        that is lower.

    Returns
    -------
    mpl_toolkits.mplot3d.Axes3D
        Axes in m (world frame, z up), equal aspect (the box's sides in proportion to the
        data's ranges). The legend stands beside the axes.

    Raises
    ------
    InvalidInputError
        ``ax`` is not a 3D Axes, ``n < 2``, or a bad ``sag_scale`` or ``floor``.
    """
    from .analysis import cable_profiles
    from .statics import StaticsResult

    if not isinstance(statics, StaticsResult):
        raise _invalid("statics", f"expected a StaticsResult, got {type(statics).__name__}")
    if ax is None:
        ax = _new_axes("3d")
    elif getattr(ax, "name", "") != "3d":
        raise _invalid("ax", "plot_robot needs 3D axes (add_subplot(projection='3d'))")
    if isinstance(sag_scale, str) and sag_scale == "auto":
        scale = visible_sag_scale(robot, statics)
    else:
        try:
            scale = float(sag_scale)
        except (TypeError, ValueError):
            scale = float("nan")
        if not (np.isfinite(scale) and scale > 0) or isinstance(sag_scale, (bool, np.bool_)):
            raise _invalid(
                "sag_scale", f"expected a finite factor > 0 or 'auto', got {sag_scale!r}"
            )
    ax3: Any = ax  # mpl_toolkits.mplot3d.Axes3D (its 3D methods are untyped)
    a = robot.exit_points
    b = statics.pose.transform(robot.attachments)
    catenary = statics.model == "catenary"
    if catenary:
        prof = cable_profiles(robot, statics, n)
        if scale != 1.0:
            prof = prof + (scale - 1.0) * _chord_offsets(prof)
    else:
        if not isinstance(n, (int, np.integer)) or n < 2:
            raise _invalid("n", f"expected an integer >= 2, got {n!r}")
        s = np.linspace(0.0, 1.0, int(n))
        prof = a[:, None, :] + s[None, :, None] * (b - a)[:, None, :]
    for i in range(robot.m):
        if catenary:
            label_c = "cable (catenary)" if scale == 1.0 else f"cable (catenary, sag × {scale:g})"
        else:
            label_c = "cable (straight)"
        ax3.plot(*prof[i].T, color=CABLE_COLOR, lw=1.2, label=label_c if i == 0 else None)
        if chords and catenary:
            ax3.plot(
                *np.stack([a[i], b[i]]).T,
                color="0.45",
                lw=0.8,
                ls="--",
                label="chord" if i == 0 else None,
            )
    pts = np.concatenate([a, b, prof.reshape(-1, 3)])
    pts = pts[np.isfinite(pts).all(axis=1)]
    if floor is None:
        z_floor = min(0.0, float(pts[:, 2].min()))
    else:
        z_floor = float(np.asarray(floor, dtype=float))
        if not np.isfinite(z_floor):
            raise _invalid("floor", f"expected a finite height [m], got {floor!r}")
    ring = _footprint(a)
    if ring.shape[0] >= 2:
        ax3.plot(
            ring[:, 0],
            ring[:, 1],
            np.full(ring.shape[0], z_floor),
            color="0.1",
            lw=1.0,
            ls=(0, (7, 4)),
            gid="footprint",
            label="frame footprint (floor)",
        )
    for p in a:  # where each exit point stands above the floor
        ax3.plot([p[0], p[0]], [p[1], p[1]], [z_floor, p[2]], color="0.75", lw=0.6, ls=":")
    ax3.scatter(*a.T, color="k", marker="^", s=18, depthshade=False, label="exit points A")
    if annotate:
        for name, p in zip(robot.cable_names, a, strict=True):
            ax3.text(*p, f" {name}", fontsize=7)
    if robot.platform.kind == "point":
        ax3.scatter(*statics.pose.position, color=PLATFORM_COLOR, s=40, label="platform")
    else:
        for i, j in _platform_edges(b):
            ax3.plot(*np.stack([b[i], b[j]]).T, color=PLATFORM_COLOR, lw=1.5)
        ax3.scatter(*b.T, color=PLATFORM_COLOR, s=10, label="platform attachments B")
        com = statics.pose.transform(robot.platform.center_of_mass)
        ax3.scatter(*com, color=PLATFORM_COLOR, marker="x", s=30, label="centre of mass")
    box = np.concatenate([pts, [[pts[0, 0], pts[0, 1], z_floor]]])
    lo, hi = box.min(axis=0), box.max(axis=0)
    size = max(float((hi - lo).max()), 1e-9)
    pad = 0.02 * size  # markers at the box's corners stay inside it
    lo, hi = lo - pad, hi + pad
    ax3.set_xlim(lo[0], hi[0])
    ax3.set_ylim(lo[1], hi[1])
    ax3.set_zlim(lo[2], hi[2])
    ax3.set_box_aspect(tuple(hi - lo))
    ax3.set_xlabel("x [m]")
    ax3.set_ylabel("y [m]")
    ax3.set_zlabel("z [m]")
    title = f"{robot.name} at {np.round(statics.pose.as_array(), 3).tolist()}"
    if catenary and scale != 1.0:
        title += f"\nsag drawn × {scale:g} (distance from the chord)"
    ax3.set_title(title, fontsize=10)
    ax3.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    return ax


# -- pose error ---------------------------------------------------------------------------------


def _load_axis(result: PoseErrorResult, g: float) -> tuple[FloatArray, str]:
    masses = np.asarray(result.added_mass, dtype=float)
    wrench = np.asarray(result.wrench, dtype=float).reshape(-1, 6)
    if not wrench.any():
        return masses, "added mass [kg]"
    if not masses.any():
        return np.linalg.norm(wrench[:, :3], axis=1), "external force |F| [N]"
    # Both: the total added force, weight of the mass included.
    force = wrench[:, :3].copy()
    force[:, 2] -= masses * g
    return np.linalg.norm(force, axis=1), "added force |F + m g| [N]"


def plot_pose_error(
    results: Sequence[PoseErrorResult] | Mapping[str, PoseErrorResult],
    ax: Axes | None = None,
    *,
    component: Literal["x", "y", "z", "norm", "rx", "ry", "rz", "rotation"] = "z",
    gravity: float = 9.81,
) -> Axes:
    """Pose error against the added load, one curve per result.

    Parameters
    ----------
    results : sequence of PoseErrorResult, or mapping label -> PoseErrorResult
        From :func:`cdpr_fast.statics.pose_error`; a sequence is labelled
        ``"<model>, L0 of <commanded>"``. Catenary forward models are drawn solid, spring ones
        dashed. Failed load cases (NaN) leave gaps.
    ax : matplotlib.axes.Axes, optional
    component : {"x", "y", "z", "norm", "rx", "ry", "rz", "rotation"}, optional
        Position error component or its norm [mm], rotation-vector component or its norm
        [mrad].
    gravity : float, optional
        [m/s²], only to add the weight of added masses to forces when a result mixes both.

    Returns
    -------
    matplotlib.axes.Axes
        x: added mass [kg] (or the external force [N] for wrench loads); y: error [mm or mrad].
    """
    comps = ("x", "y", "z", "norm", "rx", "ry", "rz", "rotation")
    if component not in comps:
        raise _invalid("component", f"expected one of {', '.join(map(repr, comps))}")
    if isinstance(results, Mapping):
        items = list(results.items())
    else:
        items = [(f"{r.model}, L0 of {r.commanded}", r) for r in results]
    if not items:
        raise _invalid("results", "nothing to plot")
    if ax is None:
        ax = _new_axes()
    xlabel = ""
    for k, (label, r) in enumerate(items):
        x, xlabel = _load_axis(r, gravity)
        if component in ("x", "y", "z"):
            y = 1e3 * r.position_error[:, "xyz".index(component)]
        elif component == "norm":
            y = 1e3 * np.linalg.norm(r.position_error, axis=1)
        elif component == "rotation":
            y = 1e3 * np.linalg.norm(r.rotation_error, axis=1)
        else:
            y = 1e3 * r.rotation_error[:, "xyz".index(component[1])]
        ls = "-" if r.model == "catenary" else "--"
        ax.plot(x, y, ls=ls, marker="o", ms=3, color=f"C{k}", label=label)
    rot = component in ("rx", "ry", "rz", "rotation")
    name = {"norm": "|position error|", "rotation": "|rotation error|"}.get(
        component, f"{component} error"
    )
    ax.set_xlabel(xlabel)
    ax.set_ylabel(f"{name} [{'mrad' if rot else 'mm'}]")
    ax.axhline(0.0, color="0.7", lw=0.6)
    ax.grid(True, alpha=0.3)
    # Above the axes, off the curves (which cross each other anywhere inside).
    ax.legend(
        fontsize=8,
        loc="lower center",
        bbox_to_anchor=(0.5, 1.01),
        ncol=2,
        borderaxespad=0.0,
        frameon=False,
    )
    return ax


# -- natural frequencies ------------------------------------------------------------------------


def plot_frequencies(
    modes: Mapping[str, Modes] | Sequence[Modes],
    ax: Axes | None = None,
    *,
    fmax: float | None = None,
) -> Axes:
    """Natural frequencies by method, side by side, platform and cable modes distinguished.

    Parameters
    ----------
    modes : mapping method label -> Modes, or sequence of Modes
        From :func:`cdpr_fast.dynamics.natural_frequencies` (a sequence is labelled by each
        result's ``method``). Each frequency is a short horizontal bar in its method's column:
        platform modes long and blue, cable modes short and red (each result's ``labels``); a
        repeated frequency carries its multiplicity.
    ax : matplotlib.axes.Axes, optional
    fmax : float, optional
        Upper limit of the frequency axis [Hz] (default: the largest frequency shown).

    Returns
    -------
    matplotlib.axes.Axes
        x: method; y: frequency [Hz]. The legend stands above the axes, off the data.
    """
    items = list(modes.items()) if isinstance(modes, Mapping) else [(m.method, m) for m in modes]
    if not items:
        raise _invalid("modes", "nothing to plot")
    if ax is None:
        ax = _new_axes()
    top = 0.0
    for k, (_, md) in enumerate(items):
        f = np.asarray(md.frequencies, dtype=float)
        lab = np.array(md.labels)
        plat = lab == "platform"
        ax.hlines(f[plat], k - 0.35, k + 0.35, color=PLATFORM_COLOR, lw=1.6)
        ax.hlines(f[~plat], k - 0.2, k + 0.2, color=CABLE_COLOR, lw=0.9)
        mult = np.asarray(md.multiplicity)
        i = 0
        while i < f.size:
            g = max(int(mult[i]), 1)
            if g > 1:
                ax.annotate(f"×{g}", (k + 0.37, f[i]), fontsize=6, va="center")
            i += g
        if f.size:
            top = max(top, float(np.nanmax(f)))
    from matplotlib.lines import Line2D

    ax.legend(
        handles=[
            Line2D([], [], color=PLATFORM_COLOR, lw=1.6, label="platform mode"),
            Line2D([], [], color=CABLE_COLOR, lw=0.9, label="cable mode"),
        ],
        fontsize=8,
        loc="lower center",
        bbox_to_anchor=(0.5, 1.01),
        ncol=2,
        borderaxespad=0.0,
        frameon=False,
    )
    ax.set_xticks(range(len(items)))
    ax.set_xticklabels([label for label, _ in items])
    ax.set_xlim(-0.6, len(items) - 0.4)
    ax.set_ylim(0.0, fmax if fmax is not None else 1.05 * top if top > 0 else 1.0)
    ax.set_ylabel("natural frequency [Hz]")
    ax.grid(True, axis="y", alpha=0.3)
    return ax


def plot_frf(
    frf: FrequencyResponse,
    ax: Axes | Sequence[Axes] | None = None,
    *,
    dof: int = 2,
    modes: Modes | ArrayLike | None = None,
    peaks: Sequence[FrfPeak] | None = None,
) -> Axes:
    """Direct receptance ``|H_jj|`` on a log scale (and its phase), natural frequencies marked.

    Parameters
    ----------
    frf : FrequencyResponse
        From :func:`cdpr_fast.dynamics.frequency_response`.
    ax : matplotlib.axes.Axes or (Axes, Axes), optional
        Axes of the magnitude; with two axes ``(magnitude, phase)`` the phase of ``H_jj``
        [rad] is drawn on the second (between −π and 0 for a direct receptance; its x tick
        labels carry the frequency, the magnitude's are hidden). New axes if None.
    dof : int, optional
        Platform degree of freedom j: 0, 1, 2 = x, y, z; 3, 4, 5 = rotations about x, y, z.
    modes : Modes or array_like, optional
        Natural frequencies to mark with vertical lines [Hz] (on both axes): a
        :class:`~cdpr_fast.dynamics.Modes`, its platform modes solid blue, its cable modes
        thin dashed red (:attr:`~cdpr_fast.dynamics.Modes.labels`), or plain frequencies
        (grey, dotted). The lines are one collection, in the order of the frequencies inside
        the band.
    peaks : sequence of FrfPeak, optional
        Peaks from :func:`cdpr_fast.dynamics.frf_peaks` to mark on the curve: a blue circle
        for a peak tied to a platform mode, a red triangle for a cable mode, a grey cross
        when untied.

    Returns
    -------
    matplotlib.axes.Axes
        The magnitude axes: x frequency [Hz], y ``|H_jj|`` [m/N or rad/(N m)]. The legend
        stands above them, outside the data.

    Raises
    ------
    InvalidInputError
        ``dof`` out of range, or ``ax`` neither one Axes nor two.
    """
    ndof = frf.receptance.shape[1]
    if not isinstance(dof, (int, np.integer)) or not 0 <= dof < ndof:
        raise _invalid("dof", f"expected an integer in [0, {ndof - 1}], got {dof!r}")
    phase_ax: Axes | None = None
    if ax is None:
        mag_ax = _new_axes()
    elif hasattr(ax, "semilogy"):
        mag_ax = cast("Axes", ax)
    else:  # a pair: a list, a tuple or the array of plt.subplots(2)
        pair = list(np.asarray(ax, dtype=object).reshape(-1))
        if len(pair) != 2 or not all(hasattr(a, "semilogy") for a in pair):
            raise _invalid("ax", f"expected one Axes or two (magnitude, phase), got {ax!r}")
        mag_ax, phase_ax = pair[0], pair[1]
    h = frf.receptance[:, dof, dof]
    f_all = np.asarray(frf.frequencies, dtype=float)
    name = DOF_NAMES[dof]
    unit = "m/N" if dof < 3 else "rad/(N m)"
    mag_ax.semilogy(f_all, np.abs(h), color="k", lw=1.0, label=f"|H_{name}{name}|")
    if phase_ax is not None:
        phase_ax.plot(f_all, np.angle(h), color="k", lw=1.0)
    from matplotlib.lines import Line2D

    handles: list[Any] = [Line2D([], [], color="k", lw=1.0, label=f"|H_{name}{name}|")]
    if modes is not None:
        from .dynamics import Modes

        if isinstance(modes, Modes):
            f = np.asarray(modes.frequencies, dtype=float)
            plat = np.array(modes.labels) == "platform"
        else:
            f = np.asarray(modes, dtype=float).reshape(-1)
            plat = None
        inside = (f >= f_all.min()) & (f <= f_all.max())
        styles: list[tuple[str, float, Any]]  # colour, line width, line style
        if plat is None:
            styles = [("0.5", 0.6, ":")] * int(inside.sum())
        else:
            styles = [
                (PLATFORM_COLOR, 1.0, "-") if p else (CABLE_COLOR, 0.5, "--") for p in plat[inside]
            ]
        for axis in (mag_ax, phase_ax):
            if axis is None:
                continue
            lines = axis.vlines(
                f[inside],
                0.0,
                1.0,
                colors=[s[0] for s in styles],
                linewidths=[s[1] for s in styles],
                alpha=0.75,
                transform=axis.get_xaxis_transform(),
                zorder=1,
            )
            lines.set_linestyle([s[2] for s in styles])  # one style per line
        if plat is not None:
            handles += [
                Line2D([], [], color=PLATFORM_COLOR, lw=1.0, ls="-", label="platform mode"),
                Line2D([], [], color=CABLE_COLOR, lw=0.5, ls="--", label="cable mode"),
            ]
        else:
            handles.append(Line2D([], [], color="0.5", lw=0.6, ls=":", label="natural frequency"))
    if peaks:
        kinds = {
            "platform": ("o", PLATFORM_COLOR, "peak (platform mode)"),
            "cable": ("v", CABLE_COLOR, "peak (cable mode)"),
            None: ("x", "0.4", "peak (no mode)"),
        }
        for label, (marker, color, text) in kinds.items():
            sel = [p for p in peaks if (p.label if p.label in kinds else None) == label]
            if not sel:
                continue
            style: dict[str, Any] = {
                "ls": "none",
                "marker": marker,
                "ms": 4,
                "mfc": color,
                "mec": "k",
                "mew": 0.4,
            }
            mag_ax.plot([p.frequency for p in sel], [p.magnitude for p in sel], **style, zorder=3)
            if phase_ax is not None:
                phase_ax.plot([p.frequency for p in sel], [p.phase for p in sel], **style)
            handles.append(Line2D([], [], color=color, label=text, **style))
    mag_ax.set_ylabel(f"|H_{name}{name}| [{unit}]")
    mag_ax.set_xlim(float(f_all.min()), float(f_all.max()))
    mag_ax.grid(True, which="both", alpha=0.25)
    if phase_ax is None:
        mag_ax.set_xlabel("frequency [Hz]")
    else:
        mag_ax.tick_params(labelbottom=False)
        phase_ax.set_xlim(float(f_all.min()), float(f_all.max()))
        phase_ax.set_ylim(-np.pi - 0.25, 0.25)
        phase_ax.set_yticks([-np.pi, -np.pi / 2, 0.0], ["−π", "−π/2", "0"])
        phase_ax.set_xlabel("frequency [Hz]")
        phase_ax.set_ylabel(f"phase of H_{name}{name} [rad]")
        phase_ax.grid(True, alpha=0.25)
    mag_ax.legend(
        handles=handles,
        fontsize=8,
        loc="lower center",
        bbox_to_anchor=(0.5, 1.01),
        ncol=min(len(handles), 6),
        borderaxespad=0.0,
        frameon=False,
    )
    return mag_ax


def frf_unit(output: str | None, input: str | None) -> str:
    """Unit of a receptance ``H = X_output / F_input``: m/N, rad/N, m/(N m) or rad/(N m)."""
    num = "rad" if (output or "").lower().startswith("r") else "m"
    den = "(N m)" if (input or output or "").lower().startswith("r") else "N"
    return f"{num}/{den}"


def plot_measured_frf(
    frequencies: ArrayLike,
    measured: ArrayLike,
    models: Mapping[str, ArrayLike],
    ax: Axes | Sequence[Axes] | None = None,
    *,
    output: str | None = None,
    input: str | None = None,
    modes: ArrayLike | None = None,
) -> Axes:
    """A measured receptance against model receptances: ``|H|`` on a log scale (and phase).

    Parameters
    ----------
    frequencies : array_like, shape (n,)
        [Hz].
    measured : array_like of complex, shape (n,)
        The measured receptance (:meth:`cdpr_fast.identification.MeasuredFrf.receptance`)
        [m/N, rad/(N m), ...], drawn as black dots.
    models : mapping of str to array_like of complex, shape (n,)
        Model receptances at the same frequencies, by legend label (e.g. ``"model before
        the fit"``, ``"model after the fit"``), drawn as lines.
    ax : matplotlib.axes.Axes or (Axes, Axes), optional
        The magnitude axes, or ``(magnitude, phase)``; new axes if None.
    output, input : str, optional
        The DOF labels of the FRF (``"x"`` ... ``"rz"``), for the axis label and unit.
    modes : array_like, optional
        Frequencies to mark with vertical dotted lines [Hz] (identified modes).

    Returns
    -------
    matplotlib.axes.Axes
        The magnitude axes: x frequency [Hz], y ``|H|`` in :func:`frf_unit` units.

    Raises
    ------
    InvalidInputError
        Arrays of different lengths, or ``ax`` neither one Axes nor two.
    """
    f = np.asarray(frequencies, dtype=float).reshape(-1)
    h = np.asarray(measured, dtype=complex).reshape(-1)
    if h.size != f.size:
        raise _invalid("measured", f"expected {f.size} values (one per frequency), got {h.size}")
    curves = {k: np.asarray(v, dtype=complex).reshape(-1) for k, v in models.items()}
    for k, v in curves.items():
        if v.size != f.size:
            raise _invalid(f"models[{k!r}]", f"expected {f.size} values, got {v.size}")
    phase_ax: Axes | None = None
    if ax is None:
        mag_ax = _new_axes()
    elif hasattr(ax, "semilogy"):
        mag_ax = cast("Axes", ax)
    else:
        pair = list(np.asarray(ax, dtype=object).reshape(-1))
        if len(pair) != 2 or not all(hasattr(a, "semilogy") for a in pair):
            raise _invalid("ax", f"expected one Axes or two (magnitude, phase), got {ax!r}")
        mag_ax, phase_ax = pair[0], pair[1]
    name = f"H_{output or ''}{input or output or ''}"
    mag_ax.semilogy(f, np.abs(h), "o", ms=2.5, color="k", label=f"measured |{name}|", zorder=3)
    styles = [("C0", "--"), ("C3", "-"), ("C2", "-."), ("C1", ":")]
    for (label, v), (color, ls) in zip(curves.items(), itertools.cycle(styles), strict=False):
        mag_ax.semilogy(f, np.abs(v), color=color, ls=ls, lw=1.3, label=label)
        if phase_ax is not None:
            phase_ax.plot(f, np.angle(v), color=color, ls=ls, lw=1.3)
    if phase_ax is not None:
        phase_ax.plot(f, np.angle(h), "o", ms=2.5, color="k", zorder=3)
    if modes is not None:
        fm = np.asarray(modes, dtype=float).reshape(-1)
        fm = fm[(fm >= f.min()) & (fm <= f.max())]
        for axis in (mag_ax, phase_ax):
            if axis is not None and fm.size:
                axis.vlines(
                    fm,
                    0.0,
                    1.0,
                    colors="0.5",
                    linestyles=":",
                    lw=0.8,
                    transform=axis.get_xaxis_transform(),
                )
    mag_ax.set_ylabel(f"|{name}| [{frf_unit(output, input)}]")
    mag_ax.set_xlim(float(f.min()), float(f.max()))
    mag_ax.grid(True, which="both", alpha=0.25)
    if phase_ax is None:
        mag_ax.set_xlabel("frequency [Hz]")
    else:
        mag_ax.tick_params(labelbottom=False)
        phase_ax.set_xlim(float(f.min()), float(f.max()))
        phase_ax.set_ylim(-np.pi - 0.25, np.pi + 0.25)
        phase_ax.set_yticks([-np.pi, 0.0, np.pi], ["−π", "0", "π"])
        phase_ax.set_xlabel("frequency [Hz]")
        phase_ax.set_ylabel(f"phase of {name} [rad]")
        phase_ax.grid(True, alpha=0.25)
    mag_ax.legend(
        fontsize=8,
        loc="lower center",
        bbox_to_anchor=(0.5, 1.01),
        ncol=3,
        borderaxespad=0.0,
        frameon=False,
    )
    return mag_ax


TENSION_LOG_RATIO = 10.0
"""``plot_tensions(..., scale="auto")`` draws a log axis when the largest value shown (a
tension or a finite bound) is more than this many times the smallest tension."""


def plot_tensions(
    robot: Robot,
    statics: StaticsResult,
    ax: Axes | None = None,
    *,
    scale: Literal["auto", "linear", "log"] = "auto",
) -> Axes:
    """Each cable's tension at both ends against its bounds, as grouped bars.

    Parameters
    ----------
    robot : Robot
    statics : StaticsResult
        Inverse statics of ``robot`` (:func:`cdpr_fast.statics.inverse_statics`).
    ax : matplotlib.axes.Axes, optional
    scale : {"auto", "linear", "log"}, optional
        The tension axis. ``"auto"``: logarithmic when the bounds and tensions span more than
        :data:`TENSION_LOG_RATIO` (a ``τ_max`` far above the tensions would flatten the bars),
        else linear from 0.

    Returns
    -------
    matplotlib.axes.Axes
        x: the cables; y: tension [N]. Per cable, a blue bar for the tension at the platform
        attachment ``τ_B`` and an orange one for the tension at the exit point ``τ_A`` (the
        same for a straight spring cable), the lower bound ``τ_min`` (which ``τ_B`` must
        reach) a dashed black tick over the pair and the upper bound ``τ_max`` (which ``τ_A``
        must not pass) a solid one (not drawn when infinite). The legend stands above the
        axes.

    Raises
    ------
    InvalidInputError
        ``statics`` is not a statics result of ``robot``'s cables, or a bad ``scale``.
    """
    if scale not in ("auto", "linear", "log"):
        raise _invalid("scale", f"expected 'auto', 'linear' or 'log', got {scale!r}")
    from .statics import StaticsResult

    if not isinstance(statics, StaticsResult):
        raise _invalid("statics", f"expected a StaticsResult, got {type(statics).__name__}")
    tb = np.asarray(statics.tensions, dtype=float).reshape(-1)
    ta = np.asarray(statics.tensions_exit, dtype=float).reshape(-1)
    if tb.size != robot.m or ta.size != robot.m:
        raise _invalid("statics", f"expected {robot.m} cable tensions, got {tb.size}")
    lo = np.broadcast_to(np.asarray(robot.tension_min, dtype=float), (robot.m,))
    hi = np.broadcast_to(np.asarray(robot.tension_max, dtype=float), (robot.m,))
    if ax is None:
        ax = _new_axes()
    x = np.arange(robot.m)
    w = 0.38
    ax.bar(x - w / 2, tb, w, color=PLATFORM_COLOR, label="τ_B at the platform")
    ax.bar(x + w / 2, ta, w, color="C1", label="τ_A at the exit point")
    ax.hlines(lo, x - 0.48, x + 0.48, colors="k", linestyles="--", lw=1.2, label="τ_min")
    finite = np.isfinite(hi)
    if finite.any():
        ax.hlines(hi[finite], x[finite] - 0.48, x[finite] + 0.48, colors="k", lw=1.6, label="τ_max")
    values = np.concatenate([tb, ta, lo, hi[finite]])
    values = values[np.isfinite(values) & (values > 0)]
    top = float(values.max()) if values.size else 1.0
    low = float(values.min()) if values.size else 1.0
    tensions = np.concatenate([tb, ta])
    tensions = tensions[np.isfinite(tensions) & (tensions > 0)]
    smallest = float(tensions.min()) if tensions.size else low
    log = scale == "log" or (scale == "auto" and top > TENSION_LOG_RATIO * smallest)
    if log and values.size:
        ax.set_yscale("log")
        ax.set_ylim(0.5 * low, 1.6 * top)
        ax.grid(True, axis="y", which="minor", alpha=0.12)
    else:
        ax.set_ylim(0.0, 1.06 * top if top > 0 else 1.0)
    ax.set_xticks(x)
    ax.set_xticklabels(list(robot.cable_names))
    ax.set_xlim(-0.6, robot.m - 0.4)
    ax.set_xlabel("cable")
    ax.set_ylabel("tension [N]")
    ax.grid(True, axis="y", alpha=0.3)
    ax.set_axisbelow(True)  # the grid behind the bars
    ax.legend(
        fontsize=8,
        loc="lower center",
        bbox_to_anchor=(0.5, 1.01),
        ncol=4,
        borderaxespad=0.0,
        frameon=False,
    )
    return ax


MODE_SCALE_FRACTION = 0.1
"""Default exaggeration of :func:`plot_mode`: its largest displacement is drawn as this fraction
of the robot's size (the largest side of the bounding box of its exit points and cables)."""


def plot_mode(
    robot: Robot,
    modes: Modes,
    k: int,
    *,
    statics: StaticsResult,
    ax: Axes | None = None,
    scale: float | None = None,
    n: int = 51,
) -> Axes:
    """Draw natural mode ``k`` in 3D: platform displaced, cables deflected, exaggerated.

    The cables' shapes come from :func:`cdpr_fast.cable_modes.cable_shapes` (the closed-form
    solution behind the cable DSM, docs/dynamics.md#cable-mode-shapes): the platform moves by
    its mode shape, each cable by its deflection along the arc. Undeformed robot in light grey.

    Parameters
    ----------
    robot : Robot
    modes : Modes
        From :func:`cdpr_fast.dynamics.natural_frequencies` at ``statics``.
    k : int
        Index of the mode in ``modes.frequencies`` (0-based).
    statics : StaticsResult
        The catenary statics solution the modes were computed at.
    ax : mpl_toolkits.mplot3d.Axes3D, optional
        3D axes to draw on (``projection="3d"``); new ones if None.
    scale : float, optional
        Exaggeration of the displacements [-] (a mode's amplitude is arbitrary: the platform's
        shape is mass-normalised, a pure cable mode's largest displacement is 1 m). Default:
        the largest displacement is drawn as :data:`MODE_SCALE_FRACTION` of the robot's size.
        The factor used is stated in the title.
    n : int, optional
        Points per cable.

    Returns
    -------
    mpl_toolkits.mplot3d.Axes3D
        Axes in m (world frame, z up), equal aspect.

    Raises
    ------
    InvalidInputError
        ``ax`` not a 3D Axes, a bad ``scale``, or what
        :func:`~cdpr_fast.cable_modes.cable_shapes` refuses.
    """
    from .cable_modes import cable_shapes
    from .statics import StaticsResult

    if not isinstance(statics, StaticsResult):
        raise _invalid("statics", f"expected a StaticsResult, got {type(statics).__name__}")
    if ax is not None and getattr(ax, "name", "") != "3d":
        raise _invalid("ax", "plot_mode needs 3D axes (add_subplot(projection='3d'))")
    if scale is not None:
        scale = float(np.asarray(scale, dtype=float))
        if not (np.isfinite(scale) and scale > 0):
            raise _invalid("scale", f"expected a finite factor > 0, got {scale!r}")
    shapes = cable_shapes(robot, statics, modes, k, n=n)
    if ax is None:
        ax = _new_axes("3d")
    ax3: Any = ax  # mpl_toolkits.mplot3d.Axes3D (its 3D methods are untyped)
    a = robot.exit_points
    b = statics.pose.transform(robot.attachments)
    db = shapes.displacement[:, -1, :]  # the attachments' motion δB
    pts0 = shapes.points
    box = np.concatenate([a, b, pts0.reshape(-1, 3)])
    size = float((box.max(axis=0) - box.min(axis=0)).max())
    peak = float(np.linalg.norm(shapes.displacement, axis=-1).max())
    if scale is None:
        scale = MODE_SCALE_FRACTION * size / peak if peak > 0 else 1.0
    pts1 = pts0 + scale * shapes.displacement
    for i in range(robot.m):
        ax3.plot(*pts0[i].T, color="0.8", lw=0.8, label="undeformed" if i == 0 else None)
        ax3.plot(*pts1[i].T, color=CABLE_COLOR, lw=1.2, label="cables" if i == 0 else None)
    ax3.scatter(*a.T, color="k", marker="^", s=18, label="exit points A")
    phi = np.asarray(modes.mode_shapes[k], dtype=float)
    if robot.platform.kind == "point":
        p0 = statics.pose.position
        ax3.scatter(*p0, color="0.8", s=30)
        ax3.scatter(*(p0 + scale * phi[:3]), color=PLATFORM_COLOR, s=40, label="platform")
    else:
        b1 = b + scale * db
        for i, j in _platform_edges(b):
            ax3.plot(*np.stack([b[i], b[j]]).T, color="0.8", lw=1.0)
            ax3.plot(*np.stack([b1[i], b1[j]]).T, color=PLATFORM_COLOR, lw=1.5)
        ax3.scatter(*b1.T, color=PLATFORM_COLOR, s=10, label="platform attachments B")
    pts = np.concatenate([box, pts1.reshape(-1, 3)])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    span = np.maximum(hi - lo, 1e-3 * max(float((hi - lo).max()), 1e-9))
    ax3.set_xlim(lo[0], hi[0])
    ax3.set_ylim(lo[1], hi[1])
    ax3.set_zlim(lo[2], hi[2])
    ax3.set_box_aspect(tuple(span))
    ax3.set_xlabel("x [m]")
    ax3.set_ylabel("y [m]")
    ax3.set_zlabel("z [m]")
    kk = int(k)
    ax3.set_title(
        f"{robot.name}: mode {kk}, {float(modes.frequencies[kk]):.4g} Hz "
        f"({modes.labels[kk]}), displacements × {scale:.3g}",
        fontsize=9,
    )
    ax3.legend(fontsize=7, loc="upper left")
    return ax


# -- workspace maps -----------------------------------------------------------------------------


def _lattice(poses: FloatArray) -> tuple[list[FloatArray], NDArray[np.intp]]:
    """Unique coordinates along x, y, z of lattice poses and each pose's (ix, iy, iz)."""
    axes_values: list[FloatArray] = []
    idx = np.zeros((poses.shape[0], 3), dtype=np.intp)
    for k in range(3):
        vals, inv = np.unique(poses[:, k], return_inverse=True)
        axes_values.append(vals)
        idx[:, k] = inv.reshape(-1)
    return axes_values, idx


def _edges(v: FloatArray) -> FloatArray:
    """Cell edges around cell centres ``v`` (unit-width cells for a single value)."""
    if v.size == 1:
        return np.array([v[0] - 0.5, v[0] + 0.5])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[2 * v[0] - mid[0]], mid, [2 * v[-1] - mid[-1]]])


FEASIBILITY_CLASSES = ("neither", "spring only", "catenary only", "both")
"""Categories of :func:`plot_feasibility_slice`, in the order of their codes 0..3."""


def plot_feasibility_slice(
    poses: ArrayLike,
    catenary: ArrayLike,
    spring: ArrayLike,
    ax: Axes | None = None,
    *,
    index: int = 0,
) -> Axes:
    """Map of where each model holds the platform, on the z-slice ``index`` of a pose grid.

    Each cell is one of :data:`FEASIBILITY_CLASSES`: feasible for both models, for the
    catenary model only (sag makes the pose reachable), for the spring model only (sag costs
    the pose), or for neither (docs/feasible-workspace.md).

    Parameters
    ----------
    poses : array_like, shape (N, 6)
        Lattice poses (e.g. of :func:`cdpr_fast.workspace.grid`).
    catenary, spring : array_like of bool, shape (N,)
        Feasibility of each pose with each model.
    ax : matplotlib.axes.Axes, optional
    index : int, optional
        Which z value of the grid.

    Returns
    -------
    matplotlib.axes.Axes
        Axes in m, equal aspect, with a legend of the classes present.

    Raises
    ------
    InvalidInputError
        Arrays of other shapes, poses that are not a lattice, or a bad ``index``.
    """
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    p = real_array("poses", poses, None)
    if p.ndim != 2 or p.shape[1] != 6:
        raise _invalid("poses", f"expected shape (N, 6), got {p.shape}")
    cat = np.asarray(catenary, dtype=bool).reshape(-1)
    spr = np.asarray(spring, dtype=bool).reshape(-1)
    if cat.shape != (p.shape[0],) or spr.shape != (p.shape[0],):
        raise _invalid("catenary", f"expected {p.shape[0]} values per model")
    coords, idx = _lattice(p)
    shape = tuple(c.size for c in coords)
    if np.unique(np.ravel_multi_index(idx.T, shape)).size != p.shape[0]:
        raise _invalid("poses", "the poses are not a grid (repeated positions)")
    nz = shape[2]
    if not isinstance(index, (int, np.integer)) or not -nz <= index < nz:
        raise _invalid("index", f"expected an integer in [{-nz}, {nz - 1}] along z")
    cube = np.full(shape, np.nan)
    cube[idx[:, 0], idx[:, 1], idx[:, 2]] = 2 * cat.astype(int) + spr.astype(int)
    sl = cube[:, :, int(index)]
    colors = ["#d9d9d9", "#e6550d", "#3182bd", "#31a354"]
    if ax is None:
        ax = _new_axes()
    ax.pcolormesh(
        _edges(coords[0]),
        _edges(coords[1]),
        np.ma.masked_invalid(sl.T),
        cmap=ListedColormap(colors),
        vmin=-0.5,
        vmax=3.5,
        shading="flat",
    )
    present = sorted({int(v) for v in sl[np.isfinite(sl)]})
    ax.legend(
        handles=[Patch(color=colors[k], label=FEASIBILITY_CLASSES[k]) for k in present],
        loc="upper left",
        bbox_to_anchor=(1.02, 1.0),
        fontsize=8,
        title="holds the weight",
        title_fontsize=8,
    )
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    ax.set_title(f"z = {coords[2][int(index)]:.4g} m", fontsize=9)
    return ax


def plot_workspace_slice(
    sweep_result: Any,
    quantity: str,
    ax: Axes | None = None,
    *,
    axis: Literal["x", "y", "z"] = "z",
    index: int = 0,
    component: int | None = None,
    cmap: str = "viridis",
    vmin: float | None = None,
    vmax: float | None = None,
    scale: float = 1.0,
    unit: str | None = None,
    colorbar: bool = True,
) -> Axes:
    """Heatmap of a swept quantity on a slice of a grid of poses, with a colorbar.

    The grid is recovered from the poses themselves (their distinct x, y and z values), so the
    order in which the sweep visited them does not matter. Failed poses (NaN) show the grey
    background.

    Parameters
    ----------
    sweep_result : SweepResult
        From :func:`cdpr_fast.workspace.sweep` over a grid (``poses`` (N, 6) and ``data``, a
        mapping of quantity name to an (N, ...) array).
    quantity : str
        Name of a quantity in ``sweep_result.data`` (e.g. ``"first_frequency_dsm"`` [Hz],
        ``"pose_error_catenary"`` [m]).
    ax : matplotlib.axes.Axes, optional
    axis : {"x", "y", "z"}, optional
        Axis normal to the slice: ``"z"`` maps the (x, y) plane at one height.
    index : int, optional
        Which of the grid's distinct values along ``axis`` (negative counts from the end).
    component : int, optional
        Component of a quantity with more than one value per pose (e.g. a per-cable array).
    cmap : str, optional
        matplotlib colormap.
    vmin, vmax : float, optional
        Colour scale limits, in the unit shown (default: the data's range).
    scale : float, optional
        Factor applied to the values before drawing (e.g. ``1e3`` with ``unit="mm"`` for a
        pose error in m).
    unit : str, optional
        Unit of the values drawn, for the colorbar (default: the quantity's unit in
        :data:`QUANTITY_UNITS`).
    colorbar : bool, optional
        Draw the colorbar (False: the caller draws one, e.g. shared by several maps, from
        ``ax.collections[0]``).

    Returns
    -------
    matplotlib.axes.Axes
        Axes in m; the colorbar is labelled with the quantity and its unit.

    Raises
    ------
    InvalidInputError
        Unknown quantity, bad axis or index, a non-scalar quantity without ``component``, or
        poses that are not a lattice (two poses on one grid node), or a bad ``scale``.
    """
    if axis not in ("x", "y", "z"):
        raise _invalid("axis", f"expected 'x', 'y' or 'z', got {axis!r}")
    data = sweep_result.data
    if quantity not in data:
        raise _invalid("quantity", f"{quantity!r} not in the sweep (have: {', '.join(data)})")
    values = np.asarray(data[quantity], dtype=float)
    poses = np.asarray(sweep_result.poses, dtype=float)
    n = poses.shape[0]
    if values.shape[:1] != (n,):
        raise _invalid("quantity", f"{quantity!r} has shape {values.shape}, expected ({n}, ...)")
    if values.ndim > 1:
        if component is None:
            raise _invalid(
                "component", f"{quantity!r} has shape {values.shape}: choose a component"
            )
        values = values.reshape(n, -1)[:, component]
    elif component is not None:
        raise _invalid("component", f"{quantity!r} has one value per pose")
    factor = float(np.asarray(scale, dtype=float))
    if not (np.isfinite(factor) and factor != 0):
        raise _invalid("scale", f"expected a finite non-zero factor, got {scale!r}")
    values = factor * values
    coords, idx = _lattice(poses)
    shape = tuple(c.size for c in coords)
    if np.unique(np.ravel_multi_index(idx.T, shape)).size != n:
        raise _invalid("sweep_result", "the poses are not a grid (repeated positions)")
    cube = np.full(shape, np.nan)
    cube[idx[:, 0], idx[:, 1], idx[:, 2]] = values
    k = "xyz".index(axis)
    nk = shape[k]
    if not isinstance(index, (int, np.integer)) or not -nk <= index < nk:
        raise _invalid("index", f"expected an integer in [{-nk}, {nk - 1}] along {axis}")
    sl = np.take(cube, int(index), axis=k)
    h, v = [j for j in range(3) if j != k]
    if ax is None:
        ax = _new_axes()
    ax.set_facecolor("0.85")
    mesh = ax.pcolormesh(
        _edges(coords[h]),
        _edges(coords[v]),
        np.ma.masked_invalid(sl.T),
        cmap=cmap,
        vmin=vmin,
        vmax=vmax,
        shading="flat",
    )
    infinite = np.isinf(sl.T)
    if infinite.any():  # e.g. no platform mode at all: hatched, apart from failed (grey) cells
        from matplotlib.colors import ListedColormap

        ax.pcolor(
            _edges(coords[h]),
            _edges(coords[v]),
            np.ma.masked_where(~infinite, np.zeros(infinite.shape)),
            cmap=ListedColormap(["white"]),
            hatch="xx",
            edgecolor="0.5",
            linewidth=0.0,
        )
    shown = QUANTITY_UNITS.get(quantity) if unit is None else unit
    if colorbar:
        label = f"{quantity} [{shown}]" if shown else quantity
        ax.figure.colorbar(mesh, ax=ax, label=label)
    ax.set_xlabel(f"{'xyz'[h]} [m]")
    ax.set_ylabel(f"{'xyz'[v]} [m]")
    ax.set_aspect("equal")
    ax.set_title(f"{axis} = {coords[k][int(index)]:.4g} m", fontsize=9)
    return ax


# -- design studies -----------------------------------------------------------------------------


def _label(name: str, units: Mapping[str, str]) -> str:
    unit = units.get(name, "")
    return f"{name} [{unit}]" if unit else name


def _design_values(dataset: Any, name: str) -> FloatArray:
    if name not in dataset:
        raise _invalid(name, f"not a variable of the design dataset (have: {', '.join(dataset)})")
    return np.asarray(dataset[name].values, dtype=float)


def plot_pareto_front(
    dataset: Any,
    x: str,
    y: str,
    ax: Axes | None = None,
    *,
    annotate: bool = True,
) -> Axes:
    """Two objectives of every design: the Pareto set highlighted, the chosen design marked.

    Grey dots: the designs meeting the constraints; grey crosses: those breaking one; blue
    dots joined by a line (in the order of ``x``): the Pareto designs (``pareto``); red star:
    the chosen design (attribute ``chosen_design``, :data:`cdpr_fast.design.CHOSEN_RULE`).
    Designs that failed (NaN) are not drawn.

    Parameters
    ----------
    dataset : xarray.Dataset
        From :func:`cdpr_fast.design.rank_designs` (or :func:`cdpr_fast.design.run_spec`).
    x, y : str
        Objectives (keys of :data:`cdpr_fast.design.OBJECTIVES`) on the horizontal and vertical
        axes; labelled with their units (:data:`cdpr_fast.design.OBJECTIVE_UNITS`).
    ax : matplotlib.axes.Axes, optional
    annotate : bool, optional
        Write the design number beside each Pareto design.

    Returns
    -------
    matplotlib.axes.Axes

    Raises
    ------
    InvalidInputError
        An objective or ``pareto`` missing from the dataset.
    """
    from .design import OBJECTIVE_UNITS

    vx, vy = _design_values(dataset, x), _design_values(dataset, y)
    pareto = np.asarray(_design_values(dataset, "pareto"), dtype=bool)
    meets = (
        np.asarray(dataset["meets_constraints"].values, dtype=bool)
        if "meets_constraints" in dataset
        else np.ones(vx.shape, dtype=bool)
    )
    chosen = int(dataset.attrs.get("chosen_design", -1))
    if ax is None:
        ax = _new_axes()
    ok = np.isfinite(vx) & np.isfinite(vy)
    ax.scatter(vx[ok & meets], vy[ok & meets], c="0.6", s=22, label="designs", zorder=2)
    if np.any(ok & ~meets):
        ax.scatter(
            vx[ok & ~meets],
            vy[ok & ~meets],
            c="0.6",
            marker="x",
            s=26,
            label="breaks a constraint",
            zorder=2,
        )
    front = np.flatnonzero(pareto & ok)
    if front.size:
        order = front[np.argsort(vx[front], kind="stable")]
        ax.plot(vx[order], vy[order], "-o", color="C0", ms=6, lw=1.2, label="Pareto set", zorder=3)
        if annotate:
            for i in order:
                ax.annotate(
                    str(int(dataset["design"].values[i])),
                    (vx[i], vy[i]),
                    textcoords="offset points",
                    xytext=(5, 4),
                    fontsize=8,
                    color="C0",
                )
    if 0 <= chosen < vx.size and ok[chosen]:
        ax.scatter(
            [vx[chosen]],
            [vy[chosen]],
            marker="*",
            s=220,
            c="C3",
            edgecolors="k",
            linewidths=0.6,
            label=f"chosen (design {chosen})",
            zorder=4,
        )
    ax.set_xlabel(_label(x, OBJECTIVE_UNITS))
    ax.set_ylabel(_label(y, OBJECTIVE_UNITS))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return ax


def plot_objectives_vs_parameter(
    dataset: Any,
    parameter: str,
    objectives: Sequence[str] | None = None,
    axes: Sequence[Axes] | None = None,
    *,
    by: str | None = None,
) -> list[Axes]:
    """Each objective against a numeric design parameter, one line per level of another.

    Parameters
    ----------
    dataset : xarray.Dataset
        From :func:`cdpr_fast.design.sweep_designs` or :func:`cdpr_fast.design.run_spec`.
    parameter : str
        A numeric parameter of the designs (``diameter`` [m], ``exit_scale``, ``tension_max``
        [N]) on the horizontal axes.
    objectives : sequence of str, optional
        One panel each; default the dataset's ``objectives`` attribute (or all of
        :data:`cdpr_fast.design.OBJECTIVES`).
    axes : sequence of matplotlib.axes.Axes, optional
        One per objective (default: a new figure, one row of panels).
    by : str, optional
        A parameter whose levels colour the lines (e.g. ``material``); default: the first other
        parameter with more than one level, if any. Pareto designs (``pareto``) are ringed.

    Returns
    -------
    list of matplotlib.axes.Axes
        Horizontal axes ``<parameter> [unit]``, vertical ``<objective> [unit]``.

    Raises
    ------
    InvalidInputError
        A missing or non-numeric ``parameter``, an unknown objective or ``by``, or as many
        axes as objectives not given.
    """
    from .design import OBJECTIVE_UNITS, OBJECTIVES, PARAMETER_UNITS, PARAMETERS

    if parameter not in dataset:
        raise _invalid("parameter", f"{parameter!r} is not a parameter of the designs")
    try:
        px = np.asarray(dataset[parameter].values, dtype=float)
    except (TypeError, ValueError):
        raise _invalid("parameter", f"{parameter!r} is not numeric") from None
    if objectives is None:
        named = str(dataset.attrs.get("objectives", "")).split()
        objectives = named or list(OBJECTIVES)
    keys = list(objectives)
    for k in keys:
        if k not in OBJECTIVES or k not in dataset:
            raise _invalid("objectives", f"unknown objective {k!r}")
    if by is None:
        others = [p for p in PARAMETERS if p in dataset and p != parameter]
        by = next((p for p in others if np.unique(dataset[p].values).size > 1), None)
    elif by not in dataset or by == parameter:
        raise _invalid("by", f"{by!r} is not another parameter of the designs")
    groups = (
        np.asarray(dataset[by].values).astype(str)
        if by is not None
        else np.full(px.shape, "", dtype=str)
    )
    if axes is None:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=(4.2 * len(keys), 3.6), layout="constrained")
        axes = [fig.add_subplot(1, len(keys), i + 1) for i in range(len(keys))]
    axes = list(axes)
    if len(axes) != len(keys):
        raise _invalid("axes", f"expected {len(keys)} axes (one per objective), got {len(axes)}")
    pareto = (
        np.asarray(dataset["pareto"].values, dtype=bool)
        if "pareto" in dataset
        else np.zeros(px.shape, dtype=bool)
    )
    levels = list(dict.fromkeys(groups.tolist()))
    for ax, key in zip(axes, keys, strict=True):
        v = np.asarray(dataset[key].values, dtype=float)
        for j, level in enumerate(levels):
            sel = np.flatnonzero((groups == level) & np.isfinite(v) & np.isfinite(px))
            order = sel[np.argsort(px[sel], kind="stable")]
            label = f"{by} = {level}" if by is not None else None
            ax.plot(px[order], v[order], "-o", color=f"C{j}", ms=4, label=label)
        ring = pareto & np.isfinite(v) & np.isfinite(px)
        if ring.any():
            ax.scatter(
                px[ring],
                v[ring],
                s=90,
                facecolors="none",
                edgecolors="k",
                linewidths=0.9,
                label="Pareto set",
                zorder=3,
            )
        ax.set_xlabel(_label(parameter, PARAMETER_UNITS))
        ax.set_ylabel(_label(key, OBJECTIVE_UNITS))
        ax.locator_params(axis="x", nbins=5)
        ax.grid(True, alpha=0.3)
    if by is not None or pareto.any():
        axes[0].legend(fontsize=8)
    return axes
