"""Measured FRFs, modal identification and model updating (docs/identification.md).

Three steps close the loop between the model and a test of the real robot:

* :func:`read_frf` reads a measured frequency response function (CSV or netCDF) into a
  :class:`MeasuredFrf`; :meth:`MeasuredFrf.from_model` takes one entry of a model FRF.
* :func:`identify_modes` finds the natural frequencies and damping ratios in one or several
  FRFs of a common excitation: peak picking and half-power bandwidths, refined by a
  least-squares fit of a modal sum with residual terms around each peak
  (docs/identification.md#modal-identification). :func:`pair_modes` pairs the identified modes
  with the model's by frequency and, when shapes were measured, by MAC.
* :func:`fit` updates the cables' axial rigidity EA (one factor or one per cable), the loss
  factor and optionally the linear density so that the model reproduces measured natural
  frequencies and damping ratios (:class:`ModeMeasurement`), FRFs (:class:`FrfMeasurement`)
  and pose errors under loads (:class:`PoseErrorMeasurement`): ``scipy.optimize.least_squares``
  with the model in the loop, bounds, a finite-difference Jacobian and several starts; the
  estimates come with standard errors. :func:`write_robot` writes the updated robot file.
"""

from __future__ import annotations

import csv
import io
import itertools
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, BinaryIO, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import CdprError, ConvergenceError, InvalidInputError
from .files import path_argument, write_whole
from .pose import Pose
from .robot import Robot
from .statics import StaticsResult, inverse_statics, pose_array, pose_error

__all__ = [
    "DOF_LABELS",
    "MANIFEST_KEYS",
    "MEASUREMENT_KINDS",
    "Comparison",
    "FitResult",
    "FrfComparison",
    "FrfKind",
    "FrfMeasurement",
    "IdentifiedMode",
    "MeasuredFrf",
    "ModeComparison",
    "ModeMeasurement",
    "ModePairing",
    "PoseErrorComparison",
    "PoseErrorMeasurement",
    "compare",
    "fit",
    "identify_modes",
    "modal_damping",
    "pair_modes",
    "read_frf",
    "read_measurements",
    "write_robot",
]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
FrfKind = Literal["receptance", "mobility", "accelerance"]

DOF_LABELS = ("x", "y", "z", "rx", "ry", "rz")
"""Labels of the platform degrees of freedom, in the order of the model's matrices."""

FRF_KINDS: tuple[str, ...] = ("receptance", "mobility", "accelerance")
"""What a measured FRF is: displacement, velocity or acceleration per unit force."""

PEAK_PROMINENCE = 0.05
"""Default least prominence of a peak in :func:`identify_modes` [decades of ``|H|``]."""

FIT_WINDOW = 3.0
"""Default half-width of the fitting window around a peak, in half-power half-bandwidths."""

MIN_WINDOW_POINTS = 4
"""Least number of frequency points on each side of a peak in its fitting window."""


def _invalid(name: str, message: str, value: float | None = None) -> InvalidInputError:
    return InvalidInputError.of(name, message, value)


def _shown(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _positive_float(name: str, value: object, *, allow_zero: bool = False) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(
        value, (int, float, np.integer, np.floating)
    ):
        raise _invalid(name, f"expected a number, got {_shown(value)}")
    x = float(value)
    ok = x >= 0.0 if allow_zero else x > 0.0
    if not (math.isfinite(x) and ok):
        bound = ">= 0" if allow_zero else "> 0"
        raise _invalid(name, f"expected a finite number {bound}, got {x!r}", x)
    return x


def dof_index(robot_dof: int, label: str | int, name: str = "dof") -> int:
    """Index of a platform degree of freedom from its label (``"x"`` ... ``"rz"``) or index.

    Parameters
    ----------
    robot_dof : int
        Number of platform degrees of freedom (3 or 6).
    label : str or int
        ``"x"``, ``"y"``, ``"z"``, ``"rx"``, ``"ry"``, ``"rz"`` (case-insensitive) or 0-based.
    name : str, optional
        Argument name for error messages.

    Returns
    -------
    int

    Raises
    ------
    InvalidInputError
        An unknown label or an index out of range.
    """
    labels = DOF_LABELS[:robot_dof]
    if isinstance(label, str):
        key = label.strip().lower()
        if key in labels:
            return labels.index(key)
    elif isinstance(label, (int, np.integer)) and not isinstance(label, (bool, np.bool_)):
        if 0 <= int(label) < robot_dof:
            return int(label)
    raise _invalid(
        name, f"expected one of {', '.join(labels)} (or 0..{robot_dof - 1}), got {label!r}"
    )


# ---------------------------------------------------------------------------------------------
# Measured FRFs
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class MeasuredFrf:
    """One measured frequency response function: response ``output`` to a force at ``input``.

    Parameters
    ----------
    frequencies : array_like, shape (n,)
        Ascending frequencies [Hz], > 0, at least 3.
    values : array_like of complex, shape (n,)
        The FRF, of the kind ``kind``: receptance [m/N] (or rad/(N m), ...), mobility
        [m/(s N)] or accelerance [m/(s² N)].
    output, input : str or None, optional
        Labels of the response and excitation degrees of freedom (``"x"`` ... ``"rz"`` for
        the platform's, :data:`DOF_LABELS`; any other name for a sensor). None: unknown.
    kind : {"receptance", "mobility", "accelerance"}, optional
        Default ``"receptance"``.

    Raises
    ------
    InvalidInputError
        Frequencies not ascending, not positive or not finite; values of another length or
        not finite; an unknown ``kind``.
    """

    frequencies: FloatArray
    values: ComplexArray
    output: str | None = None
    input: str | None = None
    kind: FrfKind = "receptance"

    def __post_init__(self) -> None:
        f = np.array(self.frequencies, dtype=np.float64).reshape(-1)
        try:
            h = np.array(self.values, dtype=np.complex128).reshape(-1)
        except (TypeError, ValueError):
            raise _invalid(
                "values", f"expected complex numbers, got {_shown(self.values)}"
            ) from None
        if f.size < 3 or not np.all(np.isfinite(f)) or not np.all(f > 0):
            raise _invalid(
                "frequencies", f"expected at least 3 finite frequencies > 0 [Hz], got {f.size}"
            )
        if np.any(np.diff(f) <= 0):
            k = int(np.flatnonzero(np.diff(f) <= 0)[0])
            raise _invalid(
                "frequencies", f"must be strictly ascending; f[{k + 1}] = {f[k + 1]} <= {f[k]}"
            )
        if h.size != f.size:
            raise _invalid("values", f"expected {f.size} values (one per frequency), got {h.size}")
        if not np.all(np.isfinite(h)):
            raise _invalid("values", "must be finite")
        if self.kind not in FRF_KINDS:
            raise _invalid("kind", f"expected one of {', '.join(FRF_KINDS)}, got {self.kind!r}")
        for name in ("output", "input"):
            v = getattr(self, name)
            if v is not None and not isinstance(v, str):
                raise _invalid(name, f"expected a label (str) or None, got {_shown(v)}")
        f.setflags(write=False)
        h.setflags(write=False)
        object.__setattr__(self, "frequencies", f)
        object.__setattr__(self, "values", h)

    def receptance(self) -> ComplexArray:
        """The FRF as a receptance ``H = X/F``: mobility divided by ``iω``, accelerance by ``−ω²``.

        Returns
        -------
        numpy.ndarray of complex, shape (n,)
        """
        w = 2 * np.pi * self.frequencies
        if self.kind == "mobility":
            return np.asarray(self.values / (1j * w))
        if self.kind == "accelerance":
            return np.asarray(self.values / (-(w**2)))
        return np.asarray(self.values.copy())

    @classmethod
    def from_model(
        cls,
        frf: Any,
        output: str | int,
        input: str | int | None = None,
        *,
        kind: FrfKind = "receptance",
    ) -> MeasuredFrf:
        """One entry of a model FRF (:class:`cdpr_fast.dynamics.FrequencyResponse`).

        Parameters
        ----------
        frf : FrequencyResponse
        output, input : str or int
            Response and excitation degrees of freedom (labels or indices; ``input`` defaults
            to ``output``, the driving point).
        kind : {"receptance", "mobility", "accelerance"}, optional
            What to return.

        Returns
        -------
        MeasuredFrf
        """
        dof = int(frf.receptance.shape[1])
        j = dof_index(dof, output, "output")
        k = dof_index(dof, output if input is None else input, "input")
        f = np.asarray(frf.frequencies, dtype=float)
        h = np.asarray(frf.receptance[:, j, k])
        w = 2 * np.pi * f
        values = {"receptance": h, "mobility": 1j * w * h, "accelerance": -(w**2) * h}
        if kind not in values:
            raise _invalid("kind", f"expected one of {', '.join(FRF_KINDS)}, got {kind!r}")
        return cls(f, values[kind], DOF_LABELS[j], DOF_LABELS[k], kind)

    def to_csv(self, path: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
        """Write the FRF as a CSV file that :func:`read_frf` reads back.

        Comment lines ``# output = ...``, ``# input = ...``, ``# kind = ...`` and the columns
        ``frequency``, ``re``, ``im`` (``repr`` of each float, which round-trips exactly).

        Parameters
        ----------
        path : str or os.PathLike
        overwrite : bool, optional
            Replace an existing file (default: refuse it).

        Returns
        -------
        pathlib.Path
        """
        target = Path(path_argument("path", path))
        out = io.StringIO()
        for key in ("output", "input", "kind"):
            value = getattr(self, key)
            if value is not None:
                out.write(f"# {key} = {value}\n")
        out.write("frequency,re,im\n")
        for f, h in zip(self.frequencies, self.values, strict=True):
            out.write(f"{float(f)!r},{float(h.real)!r},{float(h.imag)!r}\n")
        payload = out.getvalue().encode("utf-8")

        def write(fh: BinaryIO) -> None:
            fh.write(payload)

        write_whole(target, write, overwrite=overwrite)
        return target


_RE_NAMES = ("re", "real")
_IM_NAMES = ("im", "imag")
_MAG_NAMES = ("magnitude", "mag", "abs")
_PHASE_RAD = ("phase", "phase_rad")
_PHASE_DEG = ("phase_deg",)


def _pick(columns: Mapping[str, Any], names: Sequence[str]) -> Any | None:
    for n in names:
        if n in columns:
            return columns[n]
    return None


def _values_from_columns(columns: Mapping[str, Any], source: str) -> ComplexArray:
    re_, im_ = _pick(columns, _RE_NAMES), _pick(columns, _IM_NAMES)
    if re_ is not None and im_ is not None:
        return np.asarray(re_, dtype=float) + 1j * np.asarray(im_, dtype=float)
    mag = _pick(columns, _MAG_NAMES)
    rad, deg = _pick(columns, _PHASE_RAD), _pick(columns, _PHASE_DEG)
    if mag is not None and (rad is not None or deg is not None):
        phase = np.asarray(rad, float) if rad is not None else np.deg2rad(np.asarray(deg, float))
        return np.asarray(np.asarray(mag, float) * np.exp(1j * phase))
    raise _invalid(
        "path",
        f"{source}: expected columns re and im (or real, imag), or magnitude and phase "
        f"[rad] (or phase_deg); got {', '.join(columns) or 'none'}",
    )


def _read_csv(path: Path) -> tuple[dict[str, FloatArray], dict[str, str]]:
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise _invalid("path", f"{path}: cannot read the file ({exc})") from None
    meta: dict[str, str] = {}
    rows: list[str] = []
    for line in text.splitlines():
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            key, sep, value = stripped[1:].partition("=")
            if sep:
                meta[key.strip().lower()] = value.strip()
            continue
        rows.append(line)
    reader = csv.reader(rows)
    try:
        header = [h.strip().lower() for h in next(reader)]
    except StopIteration:
        raise _invalid("path", f"{path}: no header row") from None
    data: list[list[float]] = []
    for number, row in enumerate(reader, 2):
        if len(row) != len(header):
            raise _invalid(
                "path", f"{path}: row {number}: expected {len(header)} columns, got {len(row)}"
            )
        try:
            data.append([float(v) for v in row])
        except ValueError:
            raise _invalid("path", f"{path}: row {number}: not a number in {row!r}") from None
    table = np.array(data, dtype=float).reshape(-1, len(header))
    return {h: table[:, i] for i, h in enumerate(header)}, meta


def _read_netcdf(
    path: Path, variable: str | None, output: str | None, input: str | None
) -> tuple[FloatArray, ComplexArray, dict[str, str]]:
    try:
        import xarray as xr
    except ImportError:  # pragma: no cover - xarray is a dependency of the netCDF path
        raise _invalid("path", f"{path}: reading netCDF needs xarray") from None
    try:
        ds = xr.load_dataset(path)
    except (OSError, ValueError, TypeError) as exc:
        raise _invalid("path", f"{path}: cannot read the netCDF file ({exc})") from None
    meta = {str(k).lower(): str(v) for k, v in ds.attrs.items()}
    if "frequency" not in ds.coords and "frequency" not in ds.variables:
        raise _invalid("path", f"{path}: no 'frequency' coordinate")
    f = np.asarray(ds["frequency"].values, dtype=float)
    names = {str(k).lower(): str(k) for k in ds.data_vars}
    if variable is not None:
        if variable not in ds.data_vars:
            raise _invalid(
                "variable",
                f"{path}: no variable {variable!r} (has {', '.join(map(str, ds.data_vars))})",
            )
        da = ds[variable]
        if "complex_part" in da.dims:  # this package's files: real and imaginary parts
            da = da.sel(complex_part="real") + 1j * da.sel(complex_part="imag")
        if "component" in da.dims:  # a cdpr_fast FrequencyResponse: pick the entry
            if output is None:
                raise _invalid(
                    "output", f"{path}: {variable!r} is a matrix; give output (and input)"
                )
            dof = da.sizes["component"]
            j = dof_index(dof, output, "output")
            k = dof_index(dof, output if input is None else input, "input")
            da = da.isel(component=j, component_j=k)
            meta.setdefault("output", DOF_LABELS[j])
            meta.setdefault("input", DOF_LABELS[k])
        return f, np.asarray(da.values, dtype=np.complex128).reshape(-1), meta
    columns = {low: ds[name].values for low, name in names.items()}
    complex_vars = [n for n in ds.data_vars if np.iscomplexobj(ds[n].values)]
    if complex_vars:
        return f, np.asarray(ds[complex_vars[0]].values, dtype=np.complex128).reshape(-1), meta
    return f, _values_from_columns(columns, str(path)), meta


def read_frf(
    path: str | os.PathLike[str],
    *,
    output: str | None = None,
    input: str | None = None,
    kind: FrfKind | None = None,
    variable: str | None = None,
) -> MeasuredFrf:
    """Read a measured FRF from a CSV or netCDF file.

    CSV: a header row with a ``frequency`` column [Hz] and either ``re`` and ``im`` (or
    ``real``, ``imag``) or ``magnitude`` and ``phase`` [rad] (or ``phase_deg`` [°]); comment
    lines ``# output = z``, ``# input = z``, ``# kind = accelerance`` before it give the labels.
    netCDF (``.nc``, read with xarray): a ``frequency`` coordinate and a complex variable, or the
    same real columns as variables; attributes ``output``, ``input``, ``kind``. A file of
    :meth:`cdpr_fast.dynamics.FrequencyResponse.save` is read with ``variable="receptance"``
    and ``output``/``input``. Arguments override the file's labels.

    Parameters
    ----------
    path : str or os.PathLike
        A ``.csv`` or ``.nc`` file.
    output, input : str, optional
        Response and excitation labels (:data:`DOF_LABELS` for platform DOFs).
    kind : {"receptance", "mobility", "accelerance"}, optional
        What the values are (default: the file's, else ``"receptance"``).
    variable : str, optional
        netCDF only: the variable holding the FRF.

    Returns
    -------
    MeasuredFrf

    Raises
    ------
    InvalidInputError
        Another extension, a missing or malformed file (``field`` ``"path"``), or invalid
        values (the :class:`MeasuredFrf` checks).
    """
    target = Path(path_argument("path", path))
    if not target.is_file():
        raise _invalid("path", f"{target}: no such file")
    suffix = target.suffix.lower()
    if suffix == ".csv":
        columns, meta = _read_csv(target)
        if "frequency" not in columns:
            raise _invalid("path", f"{target}: no 'frequency' column (got {', '.join(columns)})")
        f, h = columns["frequency"], _values_from_columns(columns, str(target))
    elif suffix == ".nc":
        f, h, meta = _read_netcdf(target, variable, output, input)
    else:
        raise _invalid("path", f"{target}: expected a .csv or .nc file")
    chosen = kind if kind is not None else meta.get("kind", "receptance")
    return MeasuredFrf(
        f,
        h,
        output if output is not None else meta.get("output"),
        input if input is not None else meta.get("input"),
        chosen,  # type: ignore[arg-type]
    )


# ---------------------------------------------------------------------------------------------
# Modal identification
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class IdentifiedMode:
    """A mode identified in measured FRFs (:func:`identify_modes`).

    Attributes
    ----------
    frequency : float
        Natural frequency ``f_n = √Re p`` [Hz] of the fitted pole ``p = f_n² (1 + iη)``.
    loss_factor : float
        Modal loss factor ``η = Im p / Re p`` (hysteretic damping).
    damping_ratio : float
        Equivalent viscous damping ratio ``ζ = η/2`` (equal dissipation per cycle at
        resonance).
    peak_frequency : float
        Frequency of the peak on the measurement grid [Hz].
    half_power_damping_ratio : float
        ``ζ`` of the half-power bandwidth, the fit's starting value (NaN where a side of the
        peak did not fall to half power).
    residues : numpy.ndarray of complex, shape (n_frf,)
        Modal constant of each FRF (receptance units × Hz²).
    shape : numpy.ndarray, shape (n_frf,)
        The real mode shape over the FRFs' outputs: the residues rotated to real, with unit
        Euclidean norm and a positive largest entry.
    outputs : tuple of str or None
        The output label of each FRF.
    fit_error : float
        Root-mean-square relative misfit of the local fit, ``|H_fit − H|/|H|``.
    """

    frequency: float
    loss_factor: float
    damping_ratio: float
    peak_frequency: float
    half_power_damping_ratio: float
    residues: ComplexArray
    shape: FloatArray
    outputs: tuple[str | None, ...]
    fit_error: float


def _half_power(f: FloatArray, power: FloatArray, k: int, lo: int, hi: int) -> float:
    """Loss factor of the half-power band of the peak at index k (NaN if not resolved).

    For ``H = r/(f_n²(1 + iη) − f²)`` the power ``|H|²`` halves where ``|f_n² − f²| = η f_n²``,
    so ``η = (f₂² − f₁²)/(2 f_n²)`` exactly; the crossings are interpolated linearly in f².
    """
    half = 0.5 * power[k]
    f2 = f**2
    left = right = math.nan
    for i in range(k, lo, -1):
        if power[i - 1] <= half:
            t = (power[i] - half) / (power[i] - power[i - 1])
            left = f2[i] - t * (f2[i] - f2[i - 1])
            break
    for i in range(k, hi - 1):
        if power[i + 1] <= half:
            t = (power[i] - half) / (power[i] - power[i + 1])
            right = f2[i] + t * (f2[i + 1] - f2[i])
            break
    return float((right - left) / (2 * f2[k]))


def _modal_columns(f2: FloatArray, poles: ComplexArray) -> ComplexArray:
    """Columns ``1/(p_k − f²)`` for each pole, then the residual terms 1 and f²/max f²."""
    cols = [1.0 / (p - f2) for p in poles]
    cols += [np.ones_like(f2, dtype=complex), f2.astype(complex) / f2.max()]
    return np.asarray(np.stack(cols, axis=1))


def _linear_fit(
    f2: FloatArray, h: ComplexArray, poles: ComplexArray
) -> tuple[ComplexArray, ComplexArray]:
    """Residues and residual terms for given poles (weighted complex least squares).

    Returns the coefficients (n_terms, n_frf) and the weighted residuals (n_points, n_frf).
    """
    a = _modal_columns(f2, poles)
    weight = 1.0 / np.abs(h)
    coef = np.empty((a.shape[1], h.shape[1]), dtype=complex)
    for j in range(h.shape[1]):
        aw = a * weight[:, j, None]
        coef[:, j] = np.linalg.lstsq(aw, h[:, j] * weight[:, j], rcond=None)[0]
    resid = (a @ coef - h) * weight
    return coef, resid


def _fit_group(
    f: FloatArray,
    h: ComplexArray,
    fn0: FloatArray,
    eta0: FloatArray,
    fixed: ComplexArray,
) -> tuple[FloatArray, FloatArray, ComplexArray, float]:
    """Fit the poles of a group of peaks over its window (variable projection).

    ``fixed`` are the poles of the other peaks, held (their residues are still fitted): the
    modes just outside a window vary too fast across it for the two residual terms alone.
    """
    from scipy.optimize import least_squares

    f2 = f**2
    n = fn0.size

    def poles(x: FloatArray) -> ComplexArray:
        fn = x[:n]
        eta = np.exp(x[n:])
        return np.asarray(np.concatenate([fn**2 * (1 + 1j * eta), fixed]))

    def residuals(x: FloatArray) -> FloatArray:
        _, r = _linear_fit(f2, h, poles(x))
        return np.concatenate([r.real.ravel(), r.imag.ravel()])

    x0 = np.concatenate([fn0, np.log(eta0)])
    lo = np.concatenate([np.full(n, f[0]), np.full(n, math.log(1e-7))])
    hi = np.concatenate([np.full(n, f[-1]), np.zeros(n)])
    x0 = np.clip(x0, lo + 1e-12 * np.abs(lo), hi - 1e-12 * np.abs(hi))
    sol = least_squares(residuals, x0, bounds=(lo, hi), x_scale="jac", xtol=1e-12, ftol=1e-12)
    p = poles(sol.x)
    coef, r = _linear_fit(f2, h, p)
    rms = float(np.sqrt(np.mean(np.abs(r) ** 2)))
    return np.sqrt(p[:n].real), p[:n].imag / p[:n].real, coef[:n], rms


def identify_modes(
    frfs: MeasuredFrf | Sequence[MeasuredFrf],
    *,
    fmin: float | None = None,
    fmax: float | None = None,
    prominence: float = PEAK_PROMINENCE,
    window: float = FIT_WINDOW,
) -> list[IdentifiedMode]:
    """Natural frequencies and damping ratios from FRFs of one excitation.

    1. Peaks of the summed power ``Σ_j |H_j|²`` (receptances) are picked with
       :func:`scipy.signal.find_peaks` on its logarithm, with the least ``prominence``.
    2. Each peak's half-power bandwidth gives a starting loss factor ``η₀``.
    3. Around each peak, over ``|f_n² − f²| <= window · η₀ f_n²`` (at least
       :data:`MIN_WINDOW_POINTS` points each side; overlapping windows merged), the modal sum
       ``H_j(f) ≈ Σ_k A_jk/(f_k² (1 + iη_k) − f²) + C_j + D_j f²`` is fitted by
       ``scipy.optimize.least_squares`` on the poles, with the residues and the two residual
       terms (the modes outside the window) solved linearly for given poles (variable
       projection; residuals relative to ``|H_j|``).

    Parameters
    ----------
    frfs : MeasuredFrf or sequence of MeasuredFrf
        On one frequency grid (several outputs of one input give a shape).
    fmin, fmax : float, optional
        Band searched for peaks [Hz] (default: the whole grid).
    prominence : float, optional
        Least prominence of a peak [decades of ``|H|``], > 0.
    window : float, optional
        Half-width of the fitting window in half-power half-bandwidths, > 0.

    Returns
    -------
    list of IdentifiedMode
        In ascending frequency (empty when there is no peak).

    Raises
    ------
    InvalidInputError
        FRFs on different grids, an empty band, or non-positive ``prominence``/``window``.
    """
    from scipy.signal import find_peaks

    items = [frfs] if isinstance(frfs, MeasuredFrf) else list(frfs)
    if not items or not all(isinstance(x, MeasuredFrf) for x in items):
        raise _invalid(
            "frfs", f"expected a MeasuredFrf or a non-empty sequence of them, got {_shown(frfs)}"
        )
    f = items[0].frequencies
    for i, item in enumerate(items[1:], 1):
        if item.frequencies.shape != f.shape or not np.array_equal(item.frequencies, f):
            raise _invalid("frfs", f"frfs[{i}] is on another frequency grid than frfs[0]")
    prom = _positive_float("prominence", prominence)
    width = _positive_float("window", window)
    h = np.stack([item.receptance() for item in items], axis=1)
    if np.any(h == 0):
        raise _invalid("frfs", "an FRF value is exactly zero (the fit is relative to |H|)")
    power = np.sum(np.abs(h) ** 2, axis=1)
    lo_f = f[0] if fmin is None else _positive_float("fmin", fmin)
    hi_f = f[-1] if fmax is None else _positive_float("fmax", fmax)
    band = np.flatnonzero((f >= lo_f) & (f <= hi_f))
    if band.size < 3:
        raise _invalid("fmax", f"the band [{lo_f}, {hi_f}] Hz holds fewer than 3 frequencies")
    peaks, _ = find_peaks(0.5 * np.log10(power), prominence=prom)
    peaks = peaks[(peaks >= band[0]) & (peaks <= band[-1])]
    if peaks.size == 0:
        return []
    # half-power starting values, each within the valleys around its peak
    bounds = [0, *[(a + b) // 2 for a, b in itertools.pairwise(peaks)], f.size]
    eta0 = np.empty(peaks.size)
    hp = np.empty(peaks.size)
    for i, k in enumerate(peaks):
        lo_i = max(bounds[i], int(np.argmin(power[bounds[i] : k + 1])) + bounds[i])
        hi_i = min(bounds[i + 1], k + int(np.argmin(power[k : bounds[i + 1]])) + 1)
        hp[i] = _half_power(f, power, int(k), lo_i, hi_i)
        step = (f[min(k + 1, f.size - 1)] - f[max(k - 1, 0)]) / f[k]
        eta0[i] = hp[i] if np.isfinite(hp[i]) and hp[i] > 0 else max(step, 1e-4)
    # windows in f², merged where they overlap
    f2 = f**2
    spans: list[tuple[int, int, list[int]]] = []
    for i, k in enumerate(peaks):
        a = np.searchsorted(f2, f2[k] * (1 - width * eta0[i]), side="left")
        b = np.searchsorted(f2, f2[k] * (1 + width * eta0[i]), side="right")
        a = min(a, max(int(k) - MIN_WINDOW_POINTS, 0))
        b = max(b, min(int(k) + MIN_WINDOW_POINTS + 1, f.size))
        spans.append((int(a), int(b), [i]))
    groups = [spans[0]]
    for s in spans[1:]:
        if s[0] < groups[-1][1]:
            a0, b0, members0 = groups[-1]
            groups[-1] = (a0, max(b0, s[1]), members0 + s[2])
        else:
            groups.append(s)
    outputs = tuple(item.output for item in items)
    out: list[IdentifiedMode] = []
    # pass 1: each group alone; pass 2: each group with the others' poles of pass 1 held
    fn_all = f[peaks].astype(float)
    eta_all = eta0.copy()
    results: list[tuple[FloatArray, FloatArray, ComplexArray, float]] = []
    for sweep in range(2):
        results = []
        held = fn_all**2 * (1 + 1j * eta_all)
        for a, b, members in groups:
            idx = np.asarray(members)
            others = held[np.setdiff1d(np.arange(peaks.size), idx)] if sweep else held[:0]
            results.append(_fit_group(f[a:b], h[a:b], fn_all[idx], eta_all[idx], others))
        for (_, _, members), (fn, eta, _, _) in zip(groups, results, strict=True):
            fn_all[np.asarray(members)] = fn
            eta_all[np.asarray(members)] = eta
    for (_, _, members), (fn, eta, res, rms) in zip(groups, results, strict=True):
        idx = np.asarray(members)
        for j, i in enumerate(idx):
            r = res[j]
            k = int(np.argmax(np.abs(r)))
            rot = r * np.exp(-1j * np.angle(r[k]))
            shape = rot.real / np.linalg.norm(rot.real)
            out.append(
                IdentifiedMode(
                    frequency=float(fn[j]),
                    loss_factor=float(eta[j]),
                    damping_ratio=float(eta[j] / 2),
                    peak_frequency=float(f[peaks[i]]),
                    half_power_damping_ratio=float(hp[i] / 2),
                    residues=np.asarray(r),
                    shape=np.asarray(shape),
                    outputs=outputs,
                    fit_error=rms,
                )
            )
    return sorted(out, key=lambda m: m.frequency)


@dataclass(frozen=True)
class ModePairing:
    """An identified mode paired with a model mode (:func:`pair_modes`).

    Attributes
    ----------
    identified : int
        Index into the identified modes.
    model : int
        Index into the model's modes (0-based; its mode number is ``model + 1`` for a plain
        list of modes).
    frequency_error : float
        ``f_model/f_identified − 1``.
    mac : float
        Modal assurance criterion of the shapes (NaN when no shape was compared).
    """

    identified: int
    model: int
    frequency_error: float
    mac: float


def _mac_vectors(a: FloatArray, b: FloatArray) -> float:
    den = float(np.dot(a, a) * np.dot(b, b))
    return float(np.dot(a, b) ** 2 / den) if den > 0 else 0.0


def pair_modes(
    identified: Sequence[IdentifiedMode] | Sequence[float],
    model_frequencies: ArrayLike,
    model_shapes: ArrayLike | None = None,
    *,
    dofs: Sequence[str | int] | None = None,
    rtol: float = 0.1,
    min_mac: float = 0.5,
) -> list[ModePairing]:
    """Pair identified modes one to one with model modes, by frequency and MAC.

    The pairs minimise the total cost ``|ln(f_model/f_id)| + (1 − MAC)`` (the MAC term only
    where shapes are compared) by :func:`scipy.optimize.linear_sum_assignment`, among the
    candidates within ``rtol`` in frequency (and MAC >= ``min_mac`` when compared).

    Parameters
    ----------
    identified : sequence of IdentifiedMode or of float
        Identified modes (or bare frequencies [Hz]).
    model_frequencies : array_like, shape (k,)
        [Hz].
    model_shapes : array_like, shape (k, dof), optional
        Model mode shapes (``Modes.mode_shapes``); compared with the identified ``shape`` over
        the DOFs ``dofs`` (default: the identified modes' output labels).
    dofs : sequence of str or int, optional
        The model DOF of each entry of the identified shapes.
    rtol : float, optional
        Largest relative frequency distance of a pair, > 0.
    min_mac : float, optional
        Least MAC of a pair with shapes, in [0, 1].

    Returns
    -------
    list of ModePairing
        Sorted by the identified index; unpaired modes are left out.
    """
    from scipy.optimize import linear_sum_assignment

    tol = _positive_float("rtol", rtol)
    mmin = _positive_float("min_mac", min_mac, allow_zero=True)
    fid = np.array([m.frequency if isinstance(m, IdentifiedMode) else float(m) for m in identified])
    fm = np.asarray(model_frequencies, dtype=float).reshape(-1)
    if fid.size == 0 or fm.size == 0:
        return []
    dist = np.abs(np.log(fm[None, :] / fid[:, None]))
    mac = np.full(dist.shape, np.nan)
    if model_shapes is not None and all(isinstance(m, IdentifiedMode) for m in identified):
        shapes = np.asarray(model_shapes, dtype=float)
        if shapes.ndim != 2 or shapes.shape[0] != fm.size:
            raise _invalid("model_shapes", f"expected shape ({fm.size}, dof), got {shapes.shape}")
        for i, m in enumerate(identified):
            assert isinstance(m, IdentifiedMode)
            labels = list(dofs) if dofs is not None else list(m.outputs)
            if len(labels) != m.shape.size or any(lab is None for lab in labels):
                raise _invalid(
                    "dofs", f"give the model DOF of each of the {m.shape.size} shape entries"
                )
            cols = [dof_index(shapes.shape[1], lab, "dofs") for lab in labels]  # type: ignore[arg-type]
            for k in range(fm.size):
                mac[i, k] = _mac_vectors(m.shape, shapes[k, cols])
    cost = dist + np.nan_to_num(1.0 - mac, nan=0.0)
    allowed = (dist <= tol) & (np.isnan(mac) | (mac >= mmin))
    big = 1e6
    rows, cols_ = linear_sum_assignment(np.where(allowed, cost, big))
    pairs = [
        ModePairing(int(i), int(k), float(fm[k] / fid[i] - 1), float(mac[i, k]))
        for i, k in zip(rows, cols_, strict=True)
        if allowed[i, k]
    ]
    return sorted(pairs, key=lambda p: p.identified)


# ---------------------------------------------------------------------------------------------
# Model damping of a mode
# ---------------------------------------------------------------------------------------------


def modal_damping(
    robot: Robot,
    statics: StaticsResult,
    modes: Any,
    loss_factor: float,
    *,
    damp_tension: bool = True,
) -> FloatArray:
    """Equivalent viscous damping ratio of each mode for a cable loss factor η.

    First-order perturbation of the zero of ``φᵀ K_R(ω) φ`` (docs/identification.md#model-damping):
    with ``φ`` the platform shape (unit platform modal mass) and ``1 + e_c`` the mode's modal
    mass (cables included), ``Δ(ω²) = φᵀ [K_R(ω_n; η) − K_R(ω_n; 0)] φ / (1 + e_c)``, so the
    mode's loss factor is ``Im Δ(ω²)/ω_n²`` and ``ζ = Im Δ(ω²)/(2 ω_n²)``. The condensed DSM
    holds the cables' internal motion, so their dissipation is included.

    Parameters
    ----------
    robot : Robot
    statics : StaticsResult
    modes : Modes
        DSM modes of ``statics`` (:func:`cdpr_fast.dynamics.natural_frequencies`).
    loss_factor : float
        The cables' loss factor η, >= 0.
    damp_tension : bool, optional
        Also damp the tension term (as :func:`cdpr_fast.dynamics.dynamic_stiffness`).

    Returns
    -------
    numpy.ndarray, shape (k,)
        ``ζ`` of each mode; NaN for a mode with the platform at rest (no platform shape).
    """
    from .dynamics import dynamic_stiffness

    eta = _positive_float("loss_factor", loss_factor, allow_zero=True)
    f = np.asarray(modes.frequencies, dtype=float)
    if f.size == 0:
        return np.zeros(0)
    phi = np.asarray(modes.mode_shapes, dtype=float)
    share = np.asarray(modes.cable_energy_share, dtype=float)
    w = 2 * np.pi * f
    k_damped = dynamic_stiffness(robot, statics, w, damping=eta, damp_tension=damp_tension)
    k_plain = dynamic_stiffness(robot, statics, w)
    d = np.einsum("ki,kij,kj->k", phi, k_damped - k_plain, phi)
    with np.errstate(invalid="ignore", divide="ignore"):
        modal_mass = 1.0 / (1.0 - share)
        zeta = d.imag / modal_mass / (2 * w**2)
    zeta = np.where(np.sum(phi**2, axis=1) > 0, zeta, np.nan)
    return np.asarray(zeta, dtype=float)


# ---------------------------------------------------------------------------------------------
# Measurements for model updating
# ---------------------------------------------------------------------------------------------


def _pose6(value: Pose | ArrayLike) -> FloatArray:
    if isinstance(value, Pose):
        return np.concatenate([value.position, value.rotation])
    arr = np.asarray(value, dtype=float).reshape(-1)
    return np.concatenate([arr, np.zeros(3)]) if arr.size == 3 else arr


@dataclass(frozen=True, eq=False)
class ModeMeasurement:
    """A measured natural frequency (and optionally damping ratio and shape) at a pose.

    Parameters
    ----------
    pose : Pose or array_like, shape (6,) or (3,)
        Where the robot was tested [m, rad].
    frequency : float
        Natural frequency [Hz], > 0.
    damping_ratio : float, optional
        Equivalent viscous damping ratio ζ (:attr:`IdentifiedMode.damping_ratio`), > 0.
    mode_number : int, optional
        The model mode it is (1-based, in the plain list of DSM modes at that pose); None:
        paired by :func:`pair_modes` at each start of :func:`fit`, then held.
    shape : array_like, optional
        Measured real shape over ``dofs`` (used for the pairing only).
    dofs : sequence of str, optional
        The platform DOF of each entry of ``shape`` (:data:`DOF_LABELS`).
    sigma_frequency : float, optional
        Relative standard deviation of the frequency (weight of its residual; default 0.01).
    sigma_damping : float, optional
        Relative standard deviation of the damping ratio (default 0.1).
    """

    pose: Pose | ArrayLike
    frequency: float
    damping_ratio: float | None = None
    mode_number: int | None = None
    shape: ArrayLike | None = None
    dofs: Sequence[str] | None = None
    sigma_frequency: float = 0.01
    sigma_damping: float = 0.1

    def __post_init__(self) -> None:
        _positive_float("frequency", self.frequency)
        if self.damping_ratio is not None:
            _positive_float("damping_ratio", self.damping_ratio)
        if self.mode_number is not None and (
            isinstance(self.mode_number, bool)
            or not isinstance(self.mode_number, (int, np.integer))
            or self.mode_number < 1
        ):
            raise _invalid("mode_number", f"expected an integer >= 1, got {self.mode_number!r}")
        _positive_float("sigma_frequency", self.sigma_frequency)
        _positive_float("sigma_damping", self.sigma_damping)


@dataclass(frozen=True, eq=False)
class FrfMeasurement:
    """A measured FRF at a pose; its residuals are ``ln H_model − ln H`` (real and imaginary).

    Parameters
    ----------
    pose : Pose or array_like
        [m, rad].
    frf : MeasuredFrf
        ``output`` and ``input`` must be platform DOF labels (:data:`DOF_LABELS`).
    sigma : float, optional
        Standard deviation of ``ln |H|`` and of the phase [rad] (default 0.05).
    """

    pose: Pose | ArrayLike
    frf: MeasuredFrf
    sigma: float = 0.05

    def __post_init__(self) -> None:
        if not isinstance(self.frf, MeasuredFrf):
            raise _invalid("frf", f"expected a MeasuredFrf, got {_shown(self.frf)}")
        if self.frf.output is None:
            raise _invalid("frf", "the FRF needs an output label (x, y, z, rx, ry, rz)")
        _positive_float("sigma", self.sigma)


@dataclass(frozen=True, eq=False)
class PoseErrorMeasurement:
    """A measured displacement of the platform under a load, the cable lengths held.

    Parameters
    ----------
    pose : Pose or array_like
        Nominal pose [m, rad] (lengths commanded there for the platform's own weight).
    load : float or array_like, shape (6,)
        Added mass [kg] or external wrench [N, N m] (:func:`cdpr_fast.statics.pose_error`).
    displacement : array_like, shape (dof,)
        Measured ``[δx, δy, δz(, δrx, δry, δrz)]`` [m, rad].
    sigma : float, optional
        Standard deviation of each component [m or rad] (default 1e-4).
    """

    pose: Pose | ArrayLike
    load: float | ArrayLike
    displacement: ArrayLike
    sigma: float = 1e-4

    def __post_init__(self) -> None:
        d = np.asarray(self.displacement, dtype=float).reshape(-1)
        if d.size not in (3, 6) or not np.all(np.isfinite(d)):
            raise _invalid(
                "displacement", f"expected 3 or 6 finite numbers, got {_shown(self.displacement)}"
            )
        _positive_float("sigma", self.sigma)


Measurement = ModeMeasurement | FrfMeasurement | PoseErrorMeasurement


# ---------------------------------------------------------------------------------------------
# The measurement manifest (docs/identification.md#measurement-files)
# ---------------------------------------------------------------------------------------------

MEASUREMENT_KINDS: tuple[str, ...] = ("modes", "frf", "pose_error")
"""The ``kind`` of an entry of a measurement manifest."""

MANIFEST_KEYS: dict[str, tuple[str, ...]] = {
    "modes": (
        "kind",
        "pose",
        "frequencies",
        "damping_ratios",
        "mode_numbers",
        "sigma_frequency",
        "sigma_damping",
    ),
    "frf": (
        "kind",
        "pose",
        "file",
        "output",
        "input",
        "frf_kind",
        "variable",
        "fmin",
        "fmax",
        "sigma",
    ),
    "pose_error": ("kind", "pose", "load", "displacement", "sigma"),
}
"""The keys an entry of each kind may have (any other is an error)."""

_REQUIRED_KEYS: dict[str, tuple[str, ...]] = {
    "modes": ("pose", "frequencies"),
    "frf": ("pose", "file", "output"),
    "pose_error": ("pose", "load", "displacement"),
}


def _number(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise _invalid(name, f"expected a number, got {_shown(value)}")
    x = float(value)
    if not math.isfinite(x):
        raise _invalid(name, f"expected a finite number, got {x!r}", x)
    return x


def _number_list(name: str, value: object, sizes: Sequence[int] | None = None) -> list[float]:
    if not isinstance(value, list) or not value:
        raise _invalid(name, f"expected a non-empty list of numbers, got {_shown(value)}")
    if sizes is not None and len(value) not in sizes:
        expected = " or ".join(str(n) for n in sizes)
        plural = "" if list(sizes) == [1] else "s"
        raise _invalid(name, f"expected {expected} number{plural}, got {len(value)}")
    return [_number(f"{name}[{j}]", v) for j, v in enumerate(value)]


def _label(name: str, value: object) -> str:
    if not isinstance(value, str) or value.strip().lower() not in DOF_LABELS:
        raise _invalid(name, f"expected one of {', '.join(DOF_LABELS)}, got {_shown(value)}")
    return value.strip().lower()


def _manifest_entry(name: str, entry: Mapping[str, Any], folder: Path) -> list[Measurement]:
    kind = entry.get("kind")
    if kind not in MEASUREMENT_KINDS:
        raise _invalid(
            f"{name}.kind", f"expected one of {', '.join(MEASUREMENT_KINDS)}, got {_shown(kind)}"
        )
    allowed = MANIFEST_KEYS[kind]
    for key in entry:
        if key not in allowed:
            raise _invalid(
                f"{name}.{key}",
                f"unknown key of a {kind!r} entry (expected one of {', '.join(allowed)})",
            )
    for key in _REQUIRED_KEYS[kind]:
        if key not in entry:
            raise _invalid(f"{name}.{key}", f"required in a {kind!r} entry")
    pose = _number_list(f"{name}.pose", entry["pose"], (3, 6))
    if kind == "modes":
        freqs = _number_list(f"{name}.frequencies", entry["frequencies"])
        n = len(freqs)
        for j, f in enumerate(freqs):
            _positive_float(f"{name}.frequencies[{j}]", f)
        zetas: list[float | None] = [None] * n
        if "damping_ratios" in entry:
            zetas = list(_number_list(f"{name}.damping_ratios", entry["damping_ratios"], (n,)))
            for j, z in enumerate(zetas):
                _positive_float(f"{name}.damping_ratios[{j}]", z)
        numbers: list[int | None] = [None] * n
        if "mode_numbers" in entry:
            raw = entry["mode_numbers"]
            if not isinstance(raw, list) or len(raw) != n:
                raise _invalid(
                    f"{name}.mode_numbers", f"expected {n} integers >= 1, got {_shown(raw)}"
                )
            for j, v in enumerate(raw):
                if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                    raise _invalid(
                        f"{name}.mode_numbers[{j}]", f"expected an integer >= 1, got {_shown(v)}"
                    )
            numbers = list(raw)
        sig_f = _positive_float(f"{name}.sigma_frequency", entry.get("sigma_frequency", 0.01))
        sig_z = _positive_float(f"{name}.sigma_damping", entry.get("sigma_damping", 0.1))
        return [
            ModeMeasurement(
                pose,
                f,
                damping_ratio=z,
                mode_number=k,
                sigma_frequency=sig_f,
                sigma_damping=sig_z,
            )
            for f, z, k in zip(freqs, zetas, numbers, strict=True)
        ]
    if kind == "frf":
        file = entry["file"]
        if not isinstance(file, str) or not file:
            raise _invalid(f"{name}.file", f"expected a file name, got {_shown(file)}")
        output = _label(f"{name}.output", entry["output"])
        input_ = _label(f"{name}.input", entry["input"]) if "input" in entry else output
        frf_kind = entry.get("frf_kind")
        if frf_kind is not None and frf_kind not in FRF_KINDS:
            raise _invalid(
                f"{name}.frf_kind",
                f"expected one of {', '.join(FRF_KINDS)}, got {_shown(frf_kind)}",
            )
        variable = entry.get("variable")
        if variable is not None and not isinstance(variable, str):
            raise _invalid(f"{name}.variable", f"expected a variable name, got {_shown(variable)}")
        try:
            frf = read_frf(
                folder / file, output=output, input=input_, kind=frf_kind, variable=variable
            )
        except InvalidInputError as exc:
            message = str(exc).removeprefix(f"{exc.field}: ") if exc.field else str(exc)
            raise _invalid(f"{name}.file", message) from None
        lo = _positive_float(f"{name}.fmin", entry["fmin"]) if "fmin" in entry else 0.0
        hi = _positive_float(f"{name}.fmax", entry["fmax"]) if "fmax" in entry else math.inf
        keep = (frf.frequencies >= lo) & (frf.frequencies <= hi)
        if int(keep.sum()) < 3:
            raise _invalid(
                f"{name}.fmin", f"fewer than 3 frequencies of {file} lie in [{lo:g}, {hi:g}] Hz"
            )
        if not keep.all():
            frf = MeasuredFrf(
                frf.frequencies[keep], frf.values[keep], frf.output, frf.input, frf.kind
            )
        sigma = _positive_float(f"{name}.sigma", entry.get("sigma", 0.05))
        return [FrfMeasurement(pose, frf, sigma=sigma)]
    raw_load = entry["load"]
    load: float | list[float]
    if isinstance(raw_load, list):
        load = _number_list(f"{name}.load", raw_load, (6,))
    else:
        load = _number(f"{name}.load", raw_load)
    disp = _number_list(f"{name}.displacement", entry["displacement"], (3, 6))
    sigma = _positive_float(f"{name}.sigma", entry.get("sigma", 1e-4))
    return [PoseErrorMeasurement(pose, load, disp, sigma=sigma)]


def read_measurements(path: str | os.PathLike[str]) -> list[Measurement]:
    """Read a measurement manifest (TOML) into the measurements of :func:`fit`.

    The file holds one ``[[measurement]]`` table per measurement, each with a ``kind`` and a
    ``pose`` (``[x, y, z]`` or ``[x, y, z, rx, ry, rz]`` [m, rad]):

    * ``kind = "modes"``: ``frequencies`` [Hz] and optionally ``damping_ratios`` (ζ),
      ``mode_numbers`` (1-based, in the plain list of DSM modes), ``sigma_frequency``,
      ``sigma_damping`` (relative): one :class:`ModeMeasurement` per frequency;
    * ``kind = "frf"``: ``file`` (CSV or netCDF, :func:`read_frf`; relative to the manifest),
      ``output`` and optionally ``input`` (platform DOF labels, :data:`DOF_LABELS`; default
      the output), ``frf_kind`` (receptance, mobility, accelerance; default the file's),
      ``variable`` (netCDF), ``fmin``, ``fmax`` [Hz] (the band used), ``sigma``;
    * ``kind = "pose_error"``: ``load`` (added mass [kg] or a wrench of 6 numbers [N, N m]),
      ``displacement`` (3 or 6 numbers [m, rad]) and optionally ``sigma`` [m or rad].

    Parameters
    ----------
    path : str or os.PathLike
        The manifest (docs/identification.md#measurement-files).

    Returns
    -------
    list of ModeMeasurement, FrfMeasurement, PoseErrorMeasurement
        In the order of the file (a ``modes`` entry gives one per frequency).

    Raises
    ------
    InvalidInputError
        An unreadable file (``field`` ``"path"``), an unknown key, a missing or invalid field
        (``field`` names it, e.g. ``"measurement[2].frequencies[0]"``), an FRF file that cannot
        be read (``"measurement[k].file"``).
    """
    target = Path(path_argument("path", path))
    try:
        text = target.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise _invalid("path", f"{target}: cannot read the file ({exc})") from None
    try:
        import tomllib
    except ImportError:  # pragma: no cover - Python 3.10
        import tomli as tomllib  # type: ignore[no-redef]
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise _invalid("path", f"{target}: not a valid TOML file ({exc})") from None
    for key in data:
        if key != "measurement":
            raise _invalid(key, f"{target}: unknown key (expected [[measurement]] tables)")
    entries = data.get("measurement")
    if not isinstance(entries, list) or not entries:
        raise _invalid("measurement", f"{target}: expected at least one [[measurement]] table")
    out: list[Measurement] = []
    for i, entry in enumerate(entries):
        if not isinstance(entry, dict):
            raise _invalid(f"measurement[{i}]", f"expected a table, got {_shown(entry)}")
        out += _manifest_entry(f"measurement[{i}]", entry, target.parent)
    return out


# ---------------------------------------------------------------------------------------------
# The fit
# ---------------------------------------------------------------------------------------------

MAX_REPAIRINGS = 3
"""Fits per start in :func:`fit`: after each, the modes are paired again at the solution, and
the fit repeated from there if the pairing changed."""

PARAMETER_BOUNDS: dict[str, tuple[float, float]] = {
    "axial_stiffness": (0.05, 20.0),
    "loss_factor": (1e-5, 0.5),
    "linear_density": (0.2, 5.0),
}
"""Default bounds: factors on the base robot's EA and ρ, and the loss factor itself."""


@dataclass(frozen=True, eq=False)
class FitResult:
    """What :func:`fit` found.

    Attributes
    ----------
    robot : Robot
        The base robot with the fitted cables (EA, ρ).
    names : tuple of str
        The parameters, e.g. ``("axial_stiffness", "loss_factor")`` or
        ``("axial_stiffness[c1]", ..., "loss_factor")``.
    values : numpy.ndarray, shape (p,)
        Estimates: EA [N] (a common value: the factor times each cable's EA, reported for the
        first cable), the loss factor, ρ [kg/m] (first cable).
    factors : numpy.ndarray, shape (p,)
        The fitted factors on the base robot (EA, ρ) and the loss factor.
    standard_errors : numpy.ndarray, shape (p,)
        Of ``values``: ``value × σ(ln value)``, with the covariance of the log parameters
        ``s² (JᵀJ)⁻¹`` (``s² = Σr²/(n − p)``, J the weighted residuals' Jacobian).
    covariance : numpy.ndarray, shape (p, p)
        Of the log parameters.
    loss_factor : float or None
        The fitted (or held) loss factor.
    residuals : numpy.ndarray, shape (n,)
        Weighted residuals at the solution (model − measured, over sigma).
    residual_names : tuple of str
        What each residual is, e.g. ``"mode[3].frequency"``.
    mode_numbers : tuple of int
        The model mode paired with each ModeMeasurement.
    cost : float
        ``½ Σ r²``.
    starts : list of dict
        Each start: ``x0``, ``cost``, ``success``, ``nfev``, ``message``.
    nfev : int
        Model evaluations of all starts.
    initial_loss_factor : float
        The loss factor of start 0 (and the held one when it was not fitted).
    damp_tension : bool
        As given to :func:`fit` (how the model FRFs and damping were computed).
    """

    robot: Robot
    names: tuple[str, ...]
    values: FloatArray
    factors: FloatArray
    standard_errors: FloatArray
    covariance: FloatArray
    loss_factor: float | None
    residuals: FloatArray
    residual_names: tuple[str, ...]
    mode_numbers: tuple[int, ...]
    cost: float
    starts: list[dict[str, Any]] = field(repr=False)
    nfev: int = 0
    initial_loss_factor: float = 0.01
    damp_tension: bool = True

    def residual_table(self) -> list[dict[str, Any]]:
        """The weighted residuals grouped by measurement and quantity.

        Returns
        -------
        list of dict
            In the order of the residuals: ``measurement`` (its index in the measurements
            given to :func:`fit`), ``quantity`` (``frequency``, ``damping_ratio``,
            ``log_magnitude``, ``phase`` or ``displacement``), ``n`` (how many), ``rms`` and
            ``max`` (largest absolute value) of the residuals (model − measured, over sigma).
        """
        groups: dict[tuple[int, str], list[float]] = {}
        for name, r in zip(self.residual_names, self.residuals, strict=True):
            head, _, quantity = name.partition("].")
            index = int(head.rpartition("[")[2])
            groups.setdefault((index, quantity.split("[")[0]), []).append(float(r))
        return [
            {
                "measurement": index,
                "quantity": quantity,
                "n": len(values),
                "rms": float(np.sqrt(np.mean(np.square(values)))),
                "max": float(np.max(np.abs(values))),
            }
            for (index, quantity), values in groups.items()
        ]

    def summary(self) -> str:
        """The estimates with their standard errors, one per line."""
        lines = [
            f"{n} = {v:.6g} ± {s:.2g}"
            for n, v, s in zip(self.names, self.values, self.standard_errors, strict=True)
        ]
        lines.append(f"cost = {self.cost:.6g} over {self.residuals.size} residuals")
        return "\n".join(lines)


class _Model:
    """The robot for a parameter vector (log factors, log loss factor) and its predictions."""

    def __init__(
        self,
        robot: Robot,
        measurements: Sequence[Measurement],
        per_cable: bool,
        fit_ea: bool,
        fit_eta: bool,
        fit_rho: bool,
        loss_factor: float,
        damp_tension: bool,
        rtol: float,
    ) -> None:
        self.base = robot
        self.meas = list(measurements)
        self.per_cable = per_cable
        self.fit_ea, self.fit_eta, self.fit_rho = fit_ea, fit_eta, fit_rho
        self.eta_fixed = loss_factor
        self.damp_tension = damp_tension
        self.rtol = rtol
        names: list[str] = []
        if fit_ea:
            names += (
                [f"axial_stiffness[{c}]" for c in robot.cable_names]
                if per_cable
                else ["axial_stiffness"]
            )
        if fit_eta:
            names.append("loss_factor")
        if fit_rho:
            names.append("linear_density")
        self.names = tuple(names)
        poses: list[tuple[float, ...]] = []
        self.pose_of: list[int] = []
        for i, m in enumerate(self.meas):
            p = tuple(pose_array(robot, _pose6(m.pose), f"measurements[{i}].pose").tolist())
            if p not in poses:
                poses.append(p)
            self.pose_of.append(poses.index(p))
        self.poses = [np.array(p) for p in poses]
        self.mode_numbers: list[int | None] = [
            m.mode_number if isinstance(m, ModeMeasurement) else None for m in self.meas
        ]

    def split(self, x: FloatArray) -> tuple[FloatArray, float, float]:
        k = 0
        ea = np.ones(self.base.m)
        if self.fit_ea:
            n = self.base.m if self.per_cable else 1
            ea = ea * np.exp(x[k : k + n])
            k += n
        eta = self.eta_fixed
        if self.fit_eta:
            eta = float(np.exp(x[k]))
            k += 1
        rho = float(np.exp(x[k])) if self.fit_rho else 1.0
        return ea, eta, rho

    def robot(self, x: FloatArray) -> Robot:
        ea, _, rho = self.split(x)
        cables = [
            c.replace(
                axial_stiffness=c.axial_stiffness * ea[i], linear_density=c.linear_density * rho
            )
            for i, c in enumerate(self.base.cables)
        ]
        return self.base.with_cables(cables)

    def modes_at(self, robot: Robot, st: StaticsResult, need: int) -> Any:
        from .dynamics import natural_frequencies

        return natural_frequencies(robot, st, n_modes=need, rtol=self.rtol)

    def pair(self, x: FloatArray) -> None:
        """Pair the ModeMeasurements without a mode number at the parameters x."""
        robot = self.robot(x)
        for p, pose in enumerate(self.poses):
            idx = [
                i
                for i, m in enumerate(self.meas)
                if self.pose_of[i] == p and isinstance(m, ModeMeasurement) and m.mode_number is None
            ]
            if not idx:
                continue
            measured = np.array([getattr(self.meas[i], "frequency", np.nan) for i in idx])
            fmax = 1.5 * float(measured.max())
            from .dynamics import natural_frequencies

            st = inverse_statics(robot, pose)
            md = natural_frequencies(robot, st, fmax=fmax, rtol=1e-8)
            fm = np.asarray(md.frequencies)
            if fm.size < len(idx):
                raise ConvergenceError(
                    f"measurements: {len(idx)} modes at pose {pose.tolist()} but the model "
                    f"has {fm.size} below {fmax:.4g} Hz"
                )
            rows, cols = _platform_pairing(measured, fm, np.asarray(md.platform_share))
            for r_, c_ in zip(rows, cols, strict=True):
                self.mode_numbers[idx[r_]] = int(c_) + 1

    def residuals(self, x: FloatArray) -> tuple[FloatArray, list[str]]:
        from .dynamics import frequency_response

        robot = self.robot(x)
        _, eta, _ = self.split(x)
        out: list[float] = []
        names: list[str] = []
        for p, pose in enumerate(self.poses):
            here = [i for i in range(len(self.meas)) if self.pose_of[i] == p]
            st = inverse_statics(robot, pose)
            modal = [i for i in here if isinstance(self.meas[i], ModeMeasurement)]
            if modal:
                need = max(int(self.mode_numbers[i] or 1) for i in modal)
                md = self.modes_at(robot, st, need)
                sel = np.array([int(self.mode_numbers[i] or 1) - 1 for i in modal])
                f = np.asarray(md.frequencies)[sel]
                damped = [j for j, i in enumerate(modal) if self.meas[i].damping_ratio is not None]  # type: ignore[union-attr]
                zeta = np.full(sel.size, np.nan)
                if damped:
                    sub = _ModeSubset(md, sel[damped])
                    zeta[damped] = modal_damping(
                        robot, st, sub, eta, damp_tension=self.damp_tension
                    )
                for j, i in enumerate(modal):
                    m = self.meas[i]
                    assert isinstance(m, ModeMeasurement)
                    out.append((f[j] / m.frequency - 1) / m.sigma_frequency)
                    names.append(f"measurements[{i}].frequency")
                    if m.damping_ratio is not None:
                        out.append((zeta[j] / m.damping_ratio - 1) / m.sigma_damping)
                        names.append(f"measurements[{i}].damping_ratio")
            for i in here:
                m = self.meas[i]
                if isinstance(m, FrfMeasurement):
                    frf = frequency_response(
                        robot, st, m.frf.frequencies, damping=eta, damp_tension=self.damp_tension
                    )
                    j = dof_index(robot.dof, m.frf.output or "", "frf.output")
                    k = dof_index(robot.dof, m.frf.input or m.frf.output or "", "frf.input")
                    d = np.log(frf.receptance[:, j, k] / m.frf.receptance())
                    d = d.real + 1j * np.angle(np.exp(1j * d.imag))
                    out += list(d.real / m.sigma) + list(d.imag / m.sigma)
                    names += [f"measurements[{i}].log_magnitude"] * d.size + [
                        f"measurements[{i}].phase"
                    ] * d.size
                elif isinstance(m, PoseErrorMeasurement):
                    pe = pose_error(robot, pose, [m.load])
                    err = np.concatenate([pe.position_error[0], pe.rotation_error[0]])[: robot.dof]
                    meas = np.asarray(m.displacement, dtype=float).reshape(-1)
                    if meas.size != robot.dof:
                        raise _invalid(
                            f"measurements[{i}].displacement",
                            f"expected {robot.dof} numbers, got {meas.size}",
                        )
                    out += list((err - meas) / m.sigma)
                    names += [
                        f"measurements[{i}].displacement[{c}]" for c in DOF_LABELS[: robot.dof]
                    ]
        r = np.asarray(out, dtype=float)
        if not np.all(np.isfinite(r)):
            bad = names[int(np.flatnonzero(~np.isfinite(r))[0])]
            raise ConvergenceError(
                f"{bad}: the model gave a non-finite residual (a mode with the platform "
                "at rest, or a failed solve)"
            )
        return r, names


PLATFORM_WEIGHT = 0.1
"""Weight of ``1 − platform share`` against ``|ln(f_model/f)|`` in the pairing of measured
modes with model modes by :func:`fit` (a measured mode moves the platform)."""


def _platform_pairing(
    measured: FloatArray, model: FloatArray, share: FloatArray
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """One-to-one pairs (rows into measured, columns into model) of least total cost.

    The cost of a pair is ``|ln(f_model/f)| + PLATFORM_WEIGHT (1 − platform share)``.
    """
    from scipy.optimize import linear_sum_assignment

    dist = np.abs(np.log(model[None, :] / measured[:, None]))
    cost = dist + PLATFORM_WEIGHT * (1 - share[None, :])
    rows, cols = linear_sum_assignment(cost)
    return np.asarray(rows, dtype=np.intp), np.asarray(cols, dtype=np.intp)


class _ModeSubset:
    """The fields of some modes of a Modes that :func:`modal_damping` reads."""

    def __init__(self, modes: Any, idx: NDArray[np.intp]) -> None:
        self.frequencies = np.asarray(modes.frequencies)[idx]
        self.mode_shapes = np.asarray(modes.mode_shapes)[idx]
        self.cable_energy_share = np.asarray(modes.cable_energy_share)[idx]


def fit(
    robot: Robot,
    measurements: Sequence[Measurement],
    *,
    axial_stiffness: Literal["common", "per_cable"] | None = "common",
    loss_factor: bool = True,
    linear_density: bool = False,
    initial_loss_factor: float = 0.01,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    starts: int = 3,
    seed: int = 0,
    spread: float = 2.0,
    damp_tension: bool = True,
    rtol: float = 1e-10,
) -> FitResult:
    """Fit the cables' EA, the loss factor and optionally ρ to measurements, model in the loop.

    Minimises ``½ Σ r²`` over the weighted residuals of every measurement (relative frequency
    and damping errors over their sigmas, log-FRF errors, pose-error components) with
    ``scipy.optimize.least_squares`` (trust-region reflective, bounds, a finite-difference
    Jacobian) in the logarithms of the parameters: factors on the base robot's EA (common or
    per cable) and ρ, and the loss factor. Start 0 is the base robot with
    ``initial_loss_factor``; the others are drawn log-uniformly within a factor ``spread`` of
    it (seeded). At each start the ModeMeasurements without a ``mode_number`` are paired with
    the model's modes at that start (frequency and platform share), then held; the best start
    wins. Standard errors: docs/identification.md#standard-errors.

    Parameters
    ----------
    robot : Robot
        The base robot (its EA and ρ are the reference of the factors).
    measurements : sequence of ModeMeasurement, FrfMeasurement, PoseErrorMeasurement
    axial_stiffness : {"common", "per_cable"} or None, optional
        Fit one EA factor for all cables, one per cable, or hold EA.
    loss_factor : bool, optional
        Fit the loss factor (needs damping ratios or FRFs); else hold ``initial_loss_factor``.
    linear_density : bool, optional
        Fit a common factor on ρ.
    initial_loss_factor : float, optional
        > 0.
    bounds : mapping, optional
        ``{"axial_stiffness": (lo, hi), "loss_factor": ..., "linear_density": ...}`` overriding
        :data:`PARAMETER_BOUNDS` (factors for EA and ρ).
    starts : int, optional
        Number of starts, >= 1.
    seed : int, optional
        Of the random starts.
    spread : float, optional
        Factor of the random starts around start 0, >= 1.
    damp_tension : bool, optional
        As in :func:`cdpr_fast.dynamics.frequency_response`.
    rtol : float, optional
        Relative tolerance of the natural frequencies.

    Returns
    -------
    FitResult

    Raises
    ------
    InvalidInputError
        No measurement, no parameter to fit, fewer residuals than parameters, bad bounds.
    ConvergenceError
        Every start failed (the message gives the first failure).
    """
    from scipy.optimize import least_squares

    meas = list(measurements)
    if not meas:
        raise _invalid("measurements", "expected at least one measurement")
    for i, m in enumerate(meas):
        if not isinstance(m, (ModeMeasurement, FrfMeasurement, PoseErrorMeasurement)):
            raise _invalid(
                f"measurements[{i}]",
                "expected a ModeMeasurement, FrfMeasurement or PoseErrorMeasurement, "
                f"got {_shown(m)}",
            )
    if axial_stiffness not in ("common", "per_cable", None):
        raise _invalid(
            "axial_stiffness", f"expected 'common', 'per_cable' or None, got {axial_stiffness!r}"
        )
    eta0 = _positive_float("initial_loss_factor", initial_loss_factor)
    model = _Model(
        robot,
        meas,
        axial_stiffness == "per_cable",
        axial_stiffness is not None,
        bool(loss_factor),
        bool(linear_density),
        eta0,
        damp_tension,
        rtol,
    )
    if not model.names:
        raise _invalid(
            "axial_stiffness", "nothing to fit: give axial_stiffness, loss_factor or linear_density"
        )
    b = dict(PARAMETER_BOUNDS)
    for key, value in (bounds or {}).items():
        if key not in b:
            raise _invalid("bounds", f"unknown parameter {key!r} (expected one of {', '.join(b)})")
        lo_, hi_ = (float(v) for v in value)
        if not (0 < lo_ < hi_ and math.isfinite(hi_)):
            raise _invalid(f"bounds[{key!r}]", f"expected 0 < lo < hi, finite, got {value!r}")
        b[key] = (lo_, hi_)
    lo, hi, x0 = [], [], []
    for name in model.names:
        key = name.split("[")[0]
        lo.append(math.log(b[key][0]))
        hi.append(math.log(b[key][1]))
        x0.append(math.log(eta0) if key == "loss_factor" else 0.0)
    lo_a, hi_a, x0_a = np.array(lo), np.array(hi), np.array(x0)
    if not np.all((x0_a > lo_a) & (x0_a < hi_a)):
        raise _invalid(
            "bounds",
            "the starting point (factors 1, initial_loss_factor) must lie inside the bounds",
        )
    n_starts = int(starts)
    if isinstance(starts, bool) or n_starts < 1:
        raise _invalid("starts", f"expected an integer >= 1, got {starts!r}")
    spread_ = _positive_float("spread", spread)
    rng = np.random.default_rng(seed)
    points = [x0_a]
    for _ in range(n_starts - 1):
        jitter = rng.uniform(-math.log(max(spread_, 1.0)), math.log(max(spread_, 1.0)), x0_a.size)
        points.append(np.clip(x0_a + jitter, lo_a + 1e-9, hi_a - 1e-9))
    runs: list[dict[str, Any]] = []
    best: tuple[float, Any, list[int | None]] | None = None
    nfev = 0
    first_error: str | None = None
    for x_start in points:
        model.mode_numbers = [
            m.mode_number if isinstance(m, ModeMeasurement) else None for m in meas
        ]
        try:
            model.pair(x_start)
            r0, _ = model.residuals(x_start)
            if r0.size < x0_a.size:
                raise _invalid("measurements", f"{r0.size} residuals for {x0_a.size} parameters")
            x_here = x_start
            for _ in range(MAX_REPAIRINGS):
                sol = least_squares(
                    lambda x: model.residuals(x)[0],
                    x_here,
                    bounds=(lo_a, hi_a),
                    diff_step=1e-6,
                    x_scale=1.0,
                    xtol=1e-10,
                    ftol=1e-10,
                )
                nfev += int(sol.nfev)
                before = list(model.mode_numbers)
                model.mode_numbers = [
                    m.mode_number if isinstance(m, ModeMeasurement) else None for m in meas
                ]
                model.pair(sol.x)
                if model.mode_numbers == before:
                    break
                x_here = sol.x  # the pairing moved with the parameters: fit again from here
        except (CdprError, np.linalg.LinAlgError) as exc:
            if isinstance(exc, InvalidInputError):
                raise
            first_error = first_error or str(exc)
            runs.append(
                {"x0": x_start, "cost": math.inf, "success": False, "nfev": 0, "message": str(exc)}
            )
            continue
        runs.append(
            {
                "x0": x_start,
                "cost": float(sol.cost),
                "success": bool(sol.success),
                "nfev": int(sol.nfev),
                "message": str(sol.message),
            }
        )
        if best is None or sol.cost < best[0]:
            best = (float(sol.cost), sol, list(model.mode_numbers))
    if best is None:
        raise ConvergenceError(f"fit: every start failed; first: {first_error}")
    cost, sol, numbers = best
    model.mode_numbers = numbers
    r, rnames = model.residuals(sol.x)
    jac = np.asarray(sol.jac, dtype=float)
    dof_resid = max(r.size - sol.x.size, 1)
    s2 = float(r @ r) / dof_resid
    try:
        cov = s2 * np.linalg.inv(jac.T @ jac)
    except np.linalg.LinAlgError:
        cov = np.full((sol.x.size, sol.x.size), np.inf)
    se_log = np.sqrt(np.clip(np.diag(cov), 0, None))
    fitted = model.robot(sol.x)
    _, eta, _ = model.split(sol.x)
    values, factors = [], []
    for k, name in enumerate(model.names):
        key = name.split("[")[0]
        fac = float(np.exp(sol.x[k]))
        factors.append(fac)
        if key == "axial_stiffness":
            i = robot.cable_index(name[len(key) + 1 : -1]) if "[" in name else 0
            values.append(float(fitted.axial_stiffness[i]))
        elif key == "loss_factor":
            values.append(eta)
        else:
            values.append(float(fitted.linear_density[0]))
    vals = np.array(values)
    return FitResult(
        robot=fitted,
        names=model.names,
        values=vals,
        factors=np.array(factors),
        standard_errors=vals * se_log,
        covariance=cov,
        loss_factor=eta,
        residuals=r,
        residual_names=tuple(rnames),
        mode_numbers=tuple(int(n) for n in numbers if n is not None),
        cost=cost,
        starts=runs,
        nfev=nfev,
        initial_loss_factor=eta0,
        damp_tension=bool(damp_tension),
    )


def write_robot(
    result: FitResult, path: str | os.PathLike[str], *, overwrite: bool = False
) -> Path:
    """Write the updated robot file (TOML), the fit in its header comments.

    The loss factor is not a field of a robot file: it and every estimate with its standard
    error are written as comment lines, above the robot of :meth:`Robot.to_toml_string`, so that
    :meth:`Robot.from_toml` reads the file as the fitted robot.

    Parameters
    ----------
    result : FitResult
    path : str or os.PathLike
    overwrite : bool, optional
        Replace an existing file (default: refuse it).

    Returns
    -------
    pathlib.Path
    """
    target = Path(path_argument("path", path))
    head = ["# cables updated by cdpr_fast.identification.fit (docs/identification.md)"]
    head += [f"# {line}" for line in result.summary().splitlines()]
    payload = ("\n".join(head) + "\n" + result.robot.to_toml_string()).encode("utf-8")

    def write(fh: BinaryIO) -> None:
        fh.write(payload)

    write_whole(target, write, overwrite=overwrite)
    return target


# ---------------------------------------------------------------------------------------------
# The model against the measurements, before and after a fit
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class ModeComparison:
    """A measured or identified mode against the model's, before and after the fit.

    Attributes
    ----------
    measurement : int
        Index into the measurements.
    source : str
        ``"modes"`` (a :class:`ModeMeasurement`) or ``"frf"`` (identified in an FRF by
        :func:`identify_modes`).
    pose : numpy.ndarray, shape (6,)
        [m, rad].
    frequency, damping_ratio : float
        Measured (or identified) natural frequency [Hz] and damping ratio (NaN if none).
    mode_before, mode_after : int
        The paired model mode (1-based, in the plain list of DSM modes); 0 when unpaired.
    frequency_before, frequency_after : float
        Its natural frequency [Hz] for the base and the fitted robot (NaN when unpaired).
    damping_before, damping_after : float
        Its damping ratio (:func:`modal_damping`) at the initial and the fitted loss factor.
    mac : float
        MAC of the measured shape with the fitted model's platform shape (NaN without a
        measured shape over at least two DOFs).
    """

    measurement: int
    source: str
    pose: FloatArray
    frequency: float
    damping_ratio: float
    mode_before: int
    mode_after: int
    frequency_before: float
    frequency_after: float
    damping_before: float
    damping_after: float
    mac: float


FRF_PAIRING_RTOL = 0.2
"""Largest ``|ln(f_model/f)|`` of a mode identified in an FRF and its model mode in
:func:`compare`."""


@dataclass(frozen=True, eq=False)
class FrfComparison:
    """A measured FRF with the model's, before and after the fit.

    Attributes
    ----------
    measurement : int
        Index into the measurements.
    pose : numpy.ndarray, shape (6,)
    measured : MeasuredFrf
    before, after : numpy.ndarray of complex, shape (n,)
        The model's receptance at the measured frequencies [m/N or rad/(N m), ...] for the
        base robot with the initial loss factor, and for the fitted robot and loss factor.
    """

    measurement: int
    pose: FloatArray
    measured: MeasuredFrf
    before: ComplexArray
    after: ComplexArray


@dataclass(frozen=True, eq=False)
class PoseErrorComparison:
    """A measured displacement under a load with the model's, before and after the fit.

    Attributes
    ----------
    measurement : int
    pose : numpy.ndarray, shape (6,)
    load : float or numpy.ndarray
        [kg] or [N, N m].
    measured, before, after : numpy.ndarray, shape (dof,)
        Displacements [m, rad].
    """

    measurement: int
    pose: FloatArray
    load: float | FloatArray
    measured: FloatArray
    before: FloatArray
    after: FloatArray


@dataclass(frozen=True, eq=False)
class Comparison:
    """The model against the measurements before and after a fit (:func:`compare`).

    Attributes
    ----------
    modes : list of ModeComparison
        The measured modes, then the modes identified in each FRF.
    frfs : list of FrfComparison
    pose_errors : list of PoseErrorComparison
    loss_factor_before, loss_factor_after : float
    """

    modes: list[ModeComparison]
    frfs: list[FrfComparison]
    pose_errors: list[PoseErrorComparison]
    loss_factor_before: float
    loss_factor_after: float


def _fitted_model(robot: Robot, result: FitResult, meas: Sequence[Measurement]) -> _Model:
    keys = [n.split("[")[0] for n in result.names]
    return _Model(
        robot,
        meas,
        any("[" in n for n in result.names),
        "axial_stiffness" in keys,
        "loss_factor" in keys,
        "linear_density" in keys,
        result.initial_loss_factor,
        result.damp_tension,
        1e-8,
    )


def _paired_model_modes(
    model: _Model, x: FloatArray
) -> tuple[Robot, float, list[int | None], dict[int, tuple[Any, StaticsResult]]]:
    """The robot at x, its loss factor, the mode numbers of the ModeMeasurements, modes per pose."""
    from .dynamics import natural_frequencies

    model.mode_numbers = [
        m.mode_number if isinstance(m, ModeMeasurement) else None for m in model.meas
    ]
    model.pair(x)
    robot = model.robot(x)
    _, eta, _ = model.split(x)
    per_pose: dict[int, tuple[Any, StaticsResult]] = {}
    for p, pose in enumerate(model.poses):
        need = [int(n) for i, n in enumerate(model.mode_numbers) if model.pose_of[i] == p and n]
        fmax = [
            float(m.frf.frequencies[-1]) * 1.2
            for i, m in enumerate(model.meas)
            if model.pose_of[i] == p and isinstance(m, FrfMeasurement)
        ]
        if not need and not fmax:
            continue
        st = inverse_statics(robot, pose)
        md = natural_frequencies(robot, st, n_modes=max(need), rtol=1e-8) if need else None
        if fmax:
            band = natural_frequencies(robot, st, fmax=max(fmax), rtol=1e-8)
            if md is None or band.frequencies.size > md.frequencies.size:
                md = band
        per_pose[p] = (md, st)
    return robot, eta, list(model.mode_numbers), per_pose


def _mode_values(
    robot: Robot, eta: float, damp_tension: bool, modes: Any, st: StaticsResult, number: int
) -> tuple[float, float, FloatArray]:
    """Frequency [Hz], damping ratio and platform shape of mode ``number`` (1-based)."""
    if not number or number > np.asarray(modes.frequencies).size:
        return math.nan, math.nan, np.zeros(robot.dof)
    sub = _ModeSubset(modes, np.array([number - 1]))
    zeta = modal_damping(robot, st, sub, eta, damp_tension=damp_tension)[0]
    return float(sub.frequencies[0]), float(zeta), np.asarray(sub.mode_shapes[0], dtype=float)


def compare(
    robot: Robot,
    result: FitResult,
    measurements: Sequence[Measurement],
    *,
    prominence: float = 0.2,
) -> Comparison:
    """The base and the fitted model against the measurements of a fit.

    For each :class:`ModeMeasurement`: the model mode paired with it (its ``mode_number``, or
    paired as in :func:`fit`, at the base and at the fitted parameters), its frequency and
    damping ratio, and the MAC of a measured shape. For each :class:`FrfMeasurement`: the
    model's receptance at the measured frequencies, before and after, and the modes
    :func:`identify_modes` finds in the measured FRF paired (:func:`pair_modes`) with the model
    modes of its band. For each :class:`PoseErrorMeasurement`: the model's displacements.

    Parameters
    ----------
    robot : Robot
        The base robot given to :func:`fit`.
    result : FitResult
        What :func:`fit` returned for ``measurements``.
    measurements : sequence of ModeMeasurement, FrfMeasurement, PoseErrorMeasurement
        Those given to :func:`fit`.
    prominence : float, optional
        Least peak prominence [decades] of the identification in the measured FRFs.

    Returns
    -------
    Comparison

    Raises
    ------
    InvalidInputError
        ``result`` is not a FitResult, or its parameters are not those of a fit of this robot.
    """
    from .dynamics import frequency_response

    if not isinstance(result, FitResult):
        raise _invalid("result", f"expected a FitResult, got {_shown(result)}")
    meas = list(measurements)
    model = _fitted_model(robot, result, meas)
    if model.names != result.names:
        raise _invalid(
            "result", f"its parameters {result.names} are not those of this robot {model.names}"
        )
    x_after = np.log(np.asarray(result.factors, dtype=float))
    x_before = np.array(
        [math.log(result.initial_loss_factor) if n == "loss_factor" else 0.0 for n in model.names]
    )
    states = {}
    for label, x in (("before", x_before), ("after", x_after)):
        states[label] = _paired_model_modes(model, x)
    modes_out: list[ModeComparison] = []
    frfs_out: list[FrfComparison] = []
    pe_out: list[PoseErrorComparison] = []
    for i, m in enumerate(meas):
        p = model.pose_of[i]
        pose = model.poses[p]
        if isinstance(m, ModeMeasurement):
            values = {}
            for label, (rob, eta, numbers, per_pose) in states.items():
                md, st = per_pose[p]
                values[label] = (
                    numbers[i] or 0,
                    *_mode_values(rob, eta, result.damp_tension, md, st, numbers[i] or 0),
                )
            mac = math.nan
            if m.shape is not None and m.dofs is not None and len(m.dofs) >= 2:
                shape = np.asarray(m.shape, dtype=float).reshape(-1)
                cols = [dof_index(robot.dof, d, "dofs") for d in m.dofs]
                mac = _mac_vectors(shape, values["after"][3][cols])
            modes_out.append(
                ModeComparison(
                    i,
                    "modes",
                    pose,
                    float(m.frequency),
                    math.nan if m.damping_ratio is None else float(m.damping_ratio),
                    int(values["before"][0]),
                    int(values["after"][0]),
                    values["before"][1],
                    values["after"][1],
                    values["before"][2],
                    values["after"][2],
                    mac,
                )
            )
        elif isinstance(m, FrfMeasurement):
            h: dict[str, ComplexArray] = {}
            j = dof_index(robot.dof, m.frf.output or "", "frf.output")
            k = dof_index(robot.dof, m.frf.input or m.frf.output or "", "frf.input")
            for label, (rob, eta, _, _) in states.items():
                st = inverse_statics(rob, pose)
                frf = frequency_response(
                    rob, st, m.frf.frequencies, damping=eta, damp_tension=result.damp_tension
                )
                h[label] = np.asarray(frf.receptance[:, j, k])
            frfs_out.append(FrfComparison(i, pose, m.frf, h["before"], h["after"]))
            identified = identify_modes(m.frf, prominence=prominence)
            picked: dict[str, list[ModePairing]] = {}
            for label, (_, _, _, per_pose) in states.items():
                md, _ = per_pose[p]
                fm = np.asarray(md.frequencies)
                fid = np.array([q.frequency for q in identified])
                # as the fit pairs measured modes: by frequency, weighted to platform modes
                ids_, picks = _platform_pairing(fid, fm, np.asarray(md.platform_share))
                picked[label] = [
                    ModePairing(int(a), int(b), float(fm[b] / fid[a] - 1), math.nan)
                    for a, b in zip(ids_, picks, strict=True)
                    if abs(math.log(fm[b] / fid[a])) <= FRF_PAIRING_RTOL
                ]
            for q, ident in enumerate(identified):
                row: dict[str, tuple[int, float, float]] = {}
                for label, (rob, eta, _, per_pose) in states.items():
                    md, st = per_pose[p]
                    pair = next((pp for pp in picked[label] if pp.identified == q), None)
                    n = 0 if pair is None else pair.model + 1
                    row[label] = (n, *_mode_values(rob, eta, result.damp_tension, md, st, n)[:2])
                modes_out.append(
                    ModeComparison(
                        i,
                        "frf",
                        pose,
                        ident.frequency,
                        ident.damping_ratio,
                        row["before"][0],
                        row["after"][0],
                        row["before"][1],
                        row["after"][1],
                        row["before"][2],
                        row["after"][2],
                        math.nan,
                    )
                )
        else:
            disp = {}
            for label, (rob, _, _, _) in states.items():
                pe = pose_error(rob, pose, [m.load])
                disp[label] = np.concatenate([pe.position_error[0], pe.rotation_error[0]])[
                    : robot.dof
                ]
            load = m.load if isinstance(m.load, (int, float)) else np.asarray(m.load, float)
            measured = np.asarray(m.displacement, dtype=float).reshape(-1)[: robot.dof]
            pe_out.append(
                PoseErrorComparison(i, pose, load, measured, disp["before"], disp["after"])
            )
    return Comparison(
        modes_out,
        frfs_out,
        pe_out,
        float(result.initial_loss_factor),
        float(states["after"][1]),
    )
