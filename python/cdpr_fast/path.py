"""Paths of platform poses for trajectories: straight lines, waypoints, CSV files.

A path is an ordered sequence of poses ``(n, 6)`` (position [m], rotation vector [rad]) with
optional times ``(n,)`` [s]. Between two poses the position moves linearly and the
orientation along the geodesic of SO(3) (spherical linear interpolation of the rotation,
``scipy.spatial.transform.Slerp``), so a constant angular velocity about a fixed axis
(docs/conventions.md#poses-and-the-rotation-vector).
"""

from __future__ import annotations

import csv
import os

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation, Slerp

from .errors import InvalidInputError, check_int
from .files import path_argument
from .pose import real_array

__all__ = ["MAX_PATH_POSES", "as_path", "line", "read_csv", "waypoints"]

FloatArray = NDArray[np.float64]

MAX_PATH_POSES = 10_000_000
"""Most poses one path may hold (checked before the poses are built)."""

CSV_COLUMNS = ("x", "y", "z", "rx", "ry", "rz")
"""Columns of a path file (``t`` optional, first or last): m and rad, times in s."""


def _poses(name: str, values: ArrayLike) -> FloatArray:
    arr = real_array(name, values, None)
    if arr.ndim != 2 or arr.shape[1] not in (3, 6) or arr.shape[0] < 1:
        raise InvalidInputError.of(name, f"expected shape (n, 6) or (n, 3), got {arr.shape}")
    if arr.shape[1] == 3:
        arr = np.concatenate([arr, np.zeros((arr.shape[0], 3))], axis=1)
    return np.array(arr, dtype=np.float64)


def waypoints(points: ArrayLike, *, n: int) -> FloatArray:
    """``n`` poses through the waypoints, evenly spaced in the waypoint parameter.

    Parameters
    ----------
    points : array_like, shape (k, 6) or (k, 3)
        Waypoints ``[x, y, z, rx, ry, rz]`` (m, rad), ``k >= 2``; ``(k, 3)``: no rotation.
    n : int
        Poses in all, ``n >= 2``, evenly spaced in the waypoint parameter (each segment the
        same number of steps); the inner waypoints are poses of the path when ``n − 1`` is a
        multiple of ``k − 1``.

    Returns
    -------
    numpy.ndarray, shape (n, 6)
        Linear in position, geodesic in rotation between consecutive waypoints.
    """
    w = _poses("points", points)
    if w.shape[0] < 2:
        raise InvalidInputError.of("points", "expected at least 2 waypoints")
    n = check_int("n", n, minimum=2, maximum=MAX_PATH_POSES)
    k = w.shape[0]
    s = np.linspace(0.0, k - 1.0, n)
    seg = np.minimum(s.astype(np.int64), k - 2)
    frac = (s - seg)[:, None]
    position = w[seg, :3] + frac * (w[seg + 1, :3] - w[seg, :3])
    slerp = Slerp(np.arange(k, dtype=np.float64), Rotation.from_rotvec(w[:, 3:]))
    rotation = slerp(s).as_rotvec()
    return np.ascontiguousarray(np.concatenate([position, rotation], axis=1))


def line(start: ArrayLike, end: ArrayLike, *, n: int) -> FloatArray:
    """``n`` poses on the straight line from ``start`` to ``end`` (ends included).

    Parameters
    ----------
    start, end : array_like, shape (6,) or (3,)
        Poses ``[x, y, z, rx, ry, rz]`` (m, rad).
    n : int
        Number of poses, ``>= 2``.

    Returns
    -------
    numpy.ndarray, shape (n, 6)
    """
    a = real_array("start", start, None).reshape(1, -1)
    b = real_array("end", end, None).reshape(1, -1)
    if a.shape != b.shape:
        raise InvalidInputError.of("end", f"expected the shape of start {a.shape}, got {b.shape}")
    return waypoints(np.concatenate([a, b]), n=n)


def read_csv(path: str | os.PathLike[str]) -> tuple[FloatArray, FloatArray | None]:
    """Poses (and times) from a CSV file with a header ``x,y,z,rx,ry,rz`` (and ``t``).

    Units: m, rad, s. Columns may come in any order; a header cell may carry a unit in
    brackets (``x [m]``), which is ignored. ``rx, ry, rz`` may be omitted (no rotation).

    Returns
    -------
    poses : numpy.ndarray, shape (n, 6)
    times : numpy.ndarray, shape (n,) or None
        Increasing times [s], when the file has a ``t`` column.

    Raises
    ------
    InvalidInputError
        A missing file, missing columns, a non-numeric cell (named by line and column),
        non-increasing times.
    """
    p = path_argument("path", path)
    try:
        with open(p, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
    except OSError as exc:
        raise InvalidInputError.of("path", f"{p}: cannot read ({exc.strerror})") from None
    if not rows:
        raise InvalidInputError.of("path", f"{p}: empty file")
    header = [h.split("[")[0].strip().lower() for h in rows[0]]
    missing = [c for c in CSV_COLUMNS[:3] if c not in header]
    if missing:
        raise InvalidInputError.of("path", f"{p}: no column {missing} in the header {rows[0]}")
    body = [r for r in rows[1:] if any(cell.strip() for cell in r)]
    if not body:
        raise InvalidInputError.of("path", f"{p}: no pose")
    if len(body) > MAX_PATH_POSES:
        raise InvalidInputError.of("path", f"{p}: more than {MAX_PATH_POSES} poses")
    names = [c for c in (*CSV_COLUMNS, "t") if c in header]
    data = np.zeros((len(body), len(names)))
    for i, r in enumerate(body):
        for j, c in enumerate(names):
            col = header.index(c)
            try:
                data[i, j] = float(r[col])
            except (ValueError, IndexError):
                cell = r[col] if col < len(r) else "(missing)"
                raise InvalidInputError.of(
                    "path", f"{p}: line {i + 2}, column {c!r}: not a number: {cell!r}"
                ) from None
    if not np.isfinite(data).all():
        raise InvalidInputError.of("path", f"{p}: non-finite values")
    poses = np.zeros((len(body), 6))
    for j, c in enumerate(names):
        if c in CSV_COLUMNS:
            poses[:, CSV_COLUMNS.index(c)] = data[:, j]
    times = data[:, names.index("t")] if "t" in names else None
    if times is not None and np.any(np.diff(times) <= 0):
        raise InvalidInputError.of("path", f"{p}: the times t must increase")
    return poses, times


def as_path(poses: ArrayLike) -> FloatArray:
    """Poses of a path as a checked ``(n, 6)`` array."""
    out = _poses("poses", poses)
    if out.shape[0] > MAX_PATH_POSES:
        raise InvalidInputError.of("poses", f"more than {MAX_PATH_POSES} poses")
    return out
