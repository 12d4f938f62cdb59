"""Dynamic stiffness of robots with sagging cables: natural frequencies, FRFs, mode shapes.

Each cable is a sagging, extensible string (Irvine & Caughey 1974; Starossek 1991) whose exact
dynamic stiffness matrix (DSM) at the platform attachment is assembled into the robot DSM
``K_R(ω) = Σ Gᵢᵀ Kᵢ(ω) Gᵢ + K_geo − ω² M_p`` (see ``docs/dynamics.md``). Its zeros are the
natural frequencies, which include the cables' own modes. They are found by the
Wittrick–Williams count ``J(ω) = Σ J0ᵢ(ω) + s{K_R(ω)}`` (the number of natural frequencies below
ω) and bisection, so no mode is missed or duplicated at the poles the cable DSMs have at their
clamped frequencies. The search loop is here; every count is a batched Rust call.

Methods of :func:`natural_frequencies`: ``"dsm"`` (the above), ``"fe"`` (the same search on a
lumped-mass finite-element chain per cable, axial inertia included: the independent check),
``"spring"``, ``"spring-geometric"`` and ``"sag-static"`` (generalised eigenvalues of the
platform mass with the static stiffness of that model; no cable modes).

Every :class:`Modes` carries the modal quantities a designer acts on
(docs/dynamics.md#modal-quantities): each mode's platform share, participation factors and
effective masses against the platform mass matrix, and its direction in words;
``natural_frequencies(..., platform_modes=k)`` returns the first k platform modes with the cable
modes around them, and :func:`match_modes` pairs the platform modes of two models by the modal
assurance criterion.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from . import _core
from .catenary import as_float_array
from .errors import (
    ConvergenceError,
    InvalidInputError,
    ModelValidityWarning,
    check_int,
    collect_warnings,
)
from .errors import warn as _warn
from .pose import skew
from .robot import Robot
from .statics import StaticsResult, check_statics, stiffness_matrix

__all__ = [
    "FRF_PEAK_PROMINENCE",
    "FrequencyResponse",
    "FrfPeak",
    "ModePair",
    "Modes",
    "bracketed_roots",
    "cable_energy",
    "dsm_core",
    "dynamic_stiffness",
    "frequency_response",
    "frf_peaks",
    "lever_matrices",
    "log_determinant",
    "mac_matrix",
    "mass_matrix",
    "match_modes",
    "natural_frequencies",
    "null_vectors",
    "wittrick_williams_roots",
]

FloatArray = NDArray[np.float64]
Method = Literal["dsm", "fe", "spring", "spring-geometric", "sag-static"]
METHODS = ("dsm", "fe", "spring", "spring-geometric", "sag-static")
DEFAULT_ELEMENTS = 50
MAX_MODES = 10_000
"""Default limit on the modes one :func:`natural_frequencies` call returns (``max_modes=``)."""
MAX_ELEMENTS = 10_000
"""Default limit on the FE elements per cable (``max_elements=``)."""
MAX_FREQUENCIES = 1_000_000
"""Default limit on the frequencies of one FRF or DSM call (``max_frequencies=``)."""
AXIAL_WARNING_RATIO = 0.2  # warn when ω reaches 20 % of a cable's first axial frequency


_invalid = InvalidInputError.of


def _check_statics(robot: Robot, statics: StaticsResult, *, catenary: bool = True) -> None:
    check_statics(robot, statics, catenary=catenary)


def dsm_core(
    robot: Robot,
    statics: StaticsResult,
    *,
    elements: int | None = None,
    max_elements: int = MAX_ELEMENTS,
) -> Any:
    """The Rust DSM model of a catenary statics solution, built once and cached on it.

    Parameters
    ----------
    robot : Robot
    statics : StaticsResult
        Catenary statics solution of ``robot``.
    elements : int, optional
        Also build lumped-mass FE chains of this many elements per cable.
    max_elements : int, optional
        Most elements per cable (default :data:`MAX_ELEMENTS`).

    Returns
    -------
    cdpr_fast._core.DsmCore
    """
    _check_statics(robot, statics)
    if elements is not None:
        elements = check_int("elements", elements, maximum=max_elements)
    cache: dict[int | None, Any] = statics.__dict__.setdefault("_dsm_cache", {})
    key = None if elements is None else int(elements)
    if key not in cache:
        cache[key] = _core.DsmCore(statics.core, elements=key)
    return cache[key]


def mass_matrix(robot: Robot, statics: StaticsResult) -> FloatArray:
    """Platform mass matrix about the reference point at the statics pose.

    Parameters
    ----------
    robot : Robot
    statics : StaticsResult

    Returns
    -------
    numpy.ndarray, shape (dof, dof)
        ``[[m I, −m [c]×], [m [c]×, I_G − m [c]×[c]×]]`` [kg, kg m, kg m²] (``m I`` for a point
        platform), including the statics' added mass.
    """
    _check_statics(robot, statics, catenary=False)
    return np.asarray(statics.core.mass_matrix())


def _omegas(
    name: str, values: ArrayLike, *, hz: bool, max_frequencies: int = MAX_FREQUENCIES
) -> FloatArray:
    arr = as_float_array(name, values)
    flat = arr.reshape(-1)
    if flat.size == 0:
        raise _invalid(name, "empty: give at least one frequency")
    if flat.size > check_int("max_frequencies", max_frequencies):
        raise _invalid(name, f"{flat.size} frequencies exceed max_frequencies = {max_frequencies}")
    bad = ~(np.isfinite(flat) & (flat >= 0))
    if bad.any():
        raise _invalid(name, f"frequencies must be finite and >= 0, got {flat[bad][0]}")
    return np.ascontiguousarray(flat * (2 * np.pi if hz else 1.0))


def _damping(damping: float, viscous: float) -> tuple[float, float]:
    out = []
    for name, v in (("damping", damping), ("viscous", viscous)):
        f = float(as_float_array(name, v))
        if not (np.isfinite(f) and f >= 0):
            raise _invalid(name, f"must be finite and >= 0, got {v}")
        out.append(f)
    return out[0], out[1]


def dynamic_stiffness(
    robot: Robot,
    statics: StaticsResult,
    omega: ArrayLike,
    *,
    damping: float = 0.0,
    viscous: float = 0.0,
    damp_tension: bool = True,
    max_frequencies: int = MAX_FREQUENCIES,
) -> NDArray[np.complex128]:
    """Robot dynamic stiffness matrix ``K_R(ω)`` at circular frequencies ``omega``.

    Parameters
    ----------
    robot : Robot
    statics : StaticsResult
        Catenary statics solution (the equilibrium the motion is about).
    omega : array_like, shape (n,)
        Circular frequencies [rad/s], ``>= 0``.
    damping : float, optional
        Loss factor η of the cables: ``EA → EA(1 + iη)`` (and ``T → T(1 + iη)`` with
        ``damp_tension``).
    viscous : float, optional
        Viscous damping per unit cable length [N s/m²].
    damp_tension : bool, optional
        Apply the loss factor to the tension too (damps the transverse cable modes).
    max_frequencies : int, optional
        Most frequencies of one call (default :data:`MAX_FREQUENCIES`), checked before
        anything is allocated.

    Returns
    -------
    numpy.ndarray of complex, shape (n, dof, dof)
        ``K_R`` [N/m, N, N m/rad]; real and symmetric when undamped.
    """
    w = _omegas("omega", omega, hz=False, max_frequencies=max_frequencies)
    eta, c = _damping(damping, viscous)
    core = dsm_core(robot, statics)
    out = core.damped(w, loss_factor=eta, damp_tension=damp_tension, viscous=c)
    return out.reshape(w.size, robot.dof, robot.dof)


def log_determinant(
    robot: Robot,
    statics: StaticsResult,
    omega: ArrayLike,
    *,
    damping: float = 0.0,
    viscous: float = 0.0,
    damp_tension: bool = True,
    max_frequencies: int = MAX_FREQUENCIES,
) -> tuple[FloatArray, FloatArray]:
    """``(log |det K_R(ω)|, arg det K_R(ω))``, like :func:`numpy.linalg.slogdet` (no overflow).

    Its dips mark natural frequencies, but sign changes of the real determinant are not a
    reliable mode count (the cable DSMs have poles): use :func:`natural_frequencies`.

    Parameters
    ----------
    robot, statics, omega, damping, viscous, damp_tension, max_frequencies
        As in :func:`dynamic_stiffness`.

    Returns
    -------
    logabs, phase : numpy.ndarray, shape (n,)
        Natural log of the modulus, and the phase in (−π, π] [rad].
    """
    w = _omegas("omega", omega, hz=False, max_frequencies=max_frequencies)
    eta, c = _damping(damping, viscous)
    core = dsm_core(robot, statics)
    logabs, phase = core.slogdet(w, loss_factor=eta, damp_tension=damp_tension, viscous=c)
    return np.asarray(logabs), np.asarray(phase)


@dataclass(frozen=True)
class FrequencyResponse:
    """Frequency response of the platform to a harmonic wrench.

    Attributes
    ----------
    frequencies : numpy.ndarray, shape (n,)
        [Hz].
    receptance : numpy.ndarray of complex, shape (n, dof, dof)
        ``H = K_R⁻¹`` [m/N, rad/(N m), ...]: displacement per unit force.
    accelerance : numpy.ndarray of complex, shape (n, dof, dof)
        ``−ω² H`` [m/s²/N, ...].
    damping : float
        The cables' loss factor used.
    robot : Robot or None
        The robot (its TOML text goes into :meth:`to_xarray`).
    """

    frequencies: FloatArray
    receptance: NDArray[np.complex128]
    accelerance: NDArray[np.complex128]
    damping: float
    robot: Robot | None = field(default=None, repr=False, compare=False)

    def to_xarray(self) -> Any:
        """The response as an ``xarray.Dataset`` (needs the optional xarray; docs/results.md).

        Returns
        -------
        xarray.Dataset
            ``receptance`` and ``accelerance`` (complex; ``frequency``, ``component``: the
            response, ``component_j``: the wrench) and ``damping``, each with ``units`` and
            ``long_name``; coordinate ``frequency`` [Hz]; the robot's TOML text (when known)
            and the package version as attributes.
        """
        from .datasets import frequency_response_dataset

        return frequency_response_dataset(self)

    def save(self, path: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
        """Write :meth:`to_xarray` to a ``.nc``, ``.csv`` or ``.json`` file (docs/results.md).

        Parameters
        ----------
        path : str or os.PathLike
            The file; its extension picks the format (CSV: one row per frequency, the real
            and imaginary part of each entry in two columns).
        overwrite : bool, optional
            Replace an existing file (default: refuse it).

        Returns
        -------
        pathlib.Path
            ``path``, written whole or not at all.

        Raises
        ------
        InvalidInputError
            Another extension, a missing directory, an existing file without ``overwrite``,
            or a failed write (``field`` ``"path"``).
        """
        from .datasets import write

        return write(self.to_xarray(), path, overwrite=overwrite)

    @classmethod
    def from_xarray(cls, dataset: Any) -> FrequencyResponse:
        """The response held by a dataset of :meth:`to_xarray`.

        Parameters
        ----------
        dataset : xarray.Dataset

        Returns
        -------
        FrequencyResponse

        Raises
        ------
        InvalidInputError
            Not the dataset of a FrequencyResponse (``field`` ``"dataset"``).
        """
        from .datasets import frequency_response_fields

        return cls(**frequency_response_fields(dataset))

    @classmethod
    def load_file(cls, path: str | os.PathLike[str]) -> FrequencyResponse:
        """Read a response written by :meth:`save`.

        Parameters
        ----------
        path : str or os.PathLike
            A ``.nc``, ``.csv`` or ``.json`` file.

        Returns
        -------
        FrequencyResponse

        Raises
        ------
        InvalidInputError
            A missing or unreadable file, or not a FrequencyResponse (``field`` ``"path"``).
        """
        from .datasets import frequency_response_fields, read

        return cls(**frequency_response_fields(read(path), str(os.fspath(path))))

    def _entry(self, dof: int, force_dof: int | None) -> NDArray[np.complex128]:
        ndof = self.receptance.shape[1]
        out = []
        for name, j in (("dof", dof), ("force_dof", dof if force_dof is None else force_dof)):
            if isinstance(j, (bool, np.bool_)) or not isinstance(j, (int, np.integer)):
                raise _invalid(name, f"expected an integer in [0, {ndof - 1}], got {j!r}")
            if not 0 <= j < ndof:
                raise _invalid(name, f"expected an integer in [0, {ndof - 1}], got {j!r}")
            out.append(int(j))
        return self.receptance[:, out[0], out[1]]

    def magnitude(self, dof: int, force_dof: int | None = None) -> FloatArray:
        """``|H_jk|``: modulus of one receptance entry at every frequency.

        Parameters
        ----------
        dof : int
            Response degree of freedom j (0, 1, 2 = x, y, z; 3, 4, 5 = rotations).
        force_dof : int, optional
            Excitation degree of freedom k (default ``dof``: the direct receptance).

        Returns
        -------
        numpy.ndarray, shape (n,)
            [m/N, rad/(N m); 1/N between a translation and a rotation].
        """
        return np.asarray(np.abs(self._entry(dof, force_dof)))

    def phase(self, dof: int, force_dof: int | None = None, *, unwrap: bool = False) -> FloatArray:
        """Phase of one receptance entry ``H_jk`` (response j to a harmonic force k) [rad].

        The phase of the displacement relative to the force: ``np.angle(H_jk)`` in (−π, π],
        or continuous along the frequencies with ``unwrap`` (:func:`numpy.unwrap`). The cables'
        damping is passive, so a direct receptance (``force_dof`` None or equal to ``dof``) has
        ``Im H_jj <= 0`` and its phase lies in [−π, 0] without unwrapping: about 0 (in phase)
        below the first mode, −π/2 at each lightly damped resonance, towards −π above it.

        Parameters
        ----------
        dof : int
            Response degree of freedom j (0, 1, 2 = x, y, z; 3, 4, 5 = rotations).
        force_dof : int, optional
            Excitation degree of freedom k (default ``dof``).
        unwrap : bool, optional
            Remove the 2π jumps between consecutive frequencies.

        Returns
        -------
        numpy.ndarray, shape (n,)
            [rad].
        """
        ph = np.angle(self._entry(dof, force_dof))
        return np.asarray(np.unwrap(ph) if unwrap else ph)


def frequency_response(
    robot: Robot,
    statics: StaticsResult,
    frequencies: ArrayLike,
    *,
    damping: float = 0.01,
    viscous: float = 0.0,
    damp_tension: bool = True,
    max_frequencies: int = MAX_FREQUENCIES,
) -> FrequencyResponse:
    """Receptance and accelerance of the platform, ``H(ω) = K_R(ω)⁻¹``, with cable damping.

    Peaks of ``|H_jj|`` mark the natural frequencies, the cables' own modes included.

    Parameters
    ----------
    robot : Robot
    statics : StaticsResult
        Catenary statics solution.
    frequencies : array_like, shape (n,)
        [Hz], ``>= 0``.
    damping, viscous, damp_tension, max_frequencies
        As in :func:`dynamic_stiffness`; the default loss factor 0.01 keeps the peaks finite.

    Returns
    -------
    FrequencyResponse
    """
    w = _omegas("frequencies", frequencies, hz=True, max_frequencies=max_frequencies)
    eta, c = _damping(damping, viscous)
    core = dsm_core(robot, statics)
    h = core.damped(w, loss_factor=eta, damp_tension=damp_tension, viscous=c, inverse=True)
    h = h.reshape(w.size, robot.dof, robot.dof)
    _warn_axial(core, float(w.max()))
    return FrequencyResponse(
        frequencies=w / (2 * np.pi),
        receptance=h,
        accelerance=-(w**2)[:, None, None] * h,
        damping=eta,
        robot=robot,
    )


FRF_PEAK_PROMINENCE = 0.01
"""Prominence of the FRF peaks of :func:`frf_peaks`, in decades of ``|H_jj|``."""


@dataclass(frozen=True)
class FrfPeak:
    """One peak of a direct receptance ``|H_jj|``, tied to the natural frequency behind it.

    Attributes
    ----------
    frequency : float
        Where ``|H_jj|`` peaks on the FRF's frequency grid [Hz].
    magnitude : float
        ``|H_jj|`` there [m/N or rad/(N m)].
    phase : float
        Phase of ``H_jj`` there, in [−π, 0] [rad] (−π/2 at a lightly damped resonance).
    mode_index : int or None
        Index (0-based) into the ``modes`` given of the natural frequency the peak is tied to;
        None when no mode lies within the peak's window (or no modes were given).
    mode_frequency : float
        That natural frequency [Hz] (NaN when untied).
    label : str or None
        Its label, ``"platform"`` or ``"cable"`` (:attr:`Modes.labels`); None when untied.
    direction : str or None
        Its direction (:attr:`Modes.direction`, e.g. ``"heave"``); None when untied or the
        platform is at rest in that mode.
    """

    frequency: float
    magnitude: float
    phase: float
    mode_index: int | None
    mode_frequency: float
    label: str | None
    direction: str | None = None

    def as_dict(self) -> dict[str, Any]:
        """The fields as a plain dict (for JSON)."""
        return {
            "frequency": self.frequency,
            "magnitude": self.magnitude,
            "phase": self.phase,
            "mode_index": self.mode_index,
            "mode_frequency": self.mode_frequency,
            "label": self.label,
            "direction": self.direction,
        }


def frf_peaks(
    frf: FrequencyResponse,
    modes: Modes | None = None,
    *,
    dof: int = 2,
    prominence: float = FRF_PEAK_PROMINENCE,
    rtol: float | None = None,
) -> list[FrfPeak]:
    """Peaks of the direct receptance ``|H_jj|``, each tied to the natural frequency behind it.

    The peaks are those of :func:`scipy.signal.find_peaks` on ``log10 |H_jj|`` with the given
    ``prominence`` (in decades: 0.01 is a 2.3 % rise over the surrounding valleys). A lightly
    damped mode ``i`` peaks within its half-power band ``|f − f_i| <= η f_i / 2`` (η the
    loss factor), so each peak is tied to one of the natural frequencies within
    ``rtol · f_i`` of it plus one frequency step: the one whose term of the modal expansion
    ``H_jj ≈ Σ_i r_ij / (ω_i² (1 + iη) − ω²)`` is largest at the peak, with the residue
    ``r_ij = φ_ij² (1 − s_i)`` (``φ`` the platform-mass-normalised shape, ``s_i`` the cable
    energy share; the modal mass of a DSM mode is ``1/(1 − s_i)``). A cable mode with the
    platform at rest has no residue and marks an anti-resonance, never a peak; when every
    mode in the window has a zero residue the nearest is taken.

    Parameters
    ----------
    frf : FrequencyResponse
        From :func:`frequency_response`, on an ascending grid of frequencies.
    modes : Modes, optional
        Natural frequencies to tie the peaks to (:func:`natural_frequencies`, DSM: every mode
        of the band, e.g. ``fmax=`` its top); None leaves every peak untied.
    dof : int, optional
        Degree of freedom j (0, 1, 2 = x, y, z; 3, 4, 5 = rotations).
    prominence : float, optional
        Least prominence of a peak [decades], > 0 (default :data:`FRF_PEAK_PROMINENCE`).
    rtol : float, optional
        Relative half-width of the window around each natural frequency (default: the FRF's
        loss factor, the half-power bandwidth η f, at least 1e-3).

    Returns
    -------
    list of FrfPeak
        In ascending frequency; empty when ``|H_jj|`` has no peak in the band.

    Raises
    ------
    InvalidInputError
        ``dof`` out of range, ``prominence`` or ``rtol`` not finite and > 0, or ``modes`` of
        another number of degrees of freedom.
    """
    from scipy.signal import find_peaks

    h = frf._entry(dof, None)
    prom = float(as_float_array("prominence", prominence))
    if not (np.isfinite(prom) and prom > 0):
        raise _invalid("prominence", f"expected a finite number > 0, got {prominence!r}")
    eta = float(frf.damping)
    tol = max(eta, 1e-3) if rtol is None else float(as_float_array("rtol", rtol))
    if not (np.isfinite(tol) and tol > 0):
        raise _invalid("rtol", f"expected a finite number > 0, got {rtol!r}")
    f = np.asarray(frf.frequencies, dtype=float)
    mag = np.abs(h)
    with np.errstate(divide="ignore"):
        peaks, _ = find_peaks(np.log10(mag), prominence=prom)
    fn = np.zeros(0)
    resid = np.zeros(0)
    labels: list[str] = []
    direction = None
    if modes is not None:
        shapes = np.asarray(modes.mode_shapes, dtype=float)
        if shapes.ndim != 2 or shapes.shape[1] != frf.receptance.shape[1]:
            raise _invalid(
                "modes",
                f"mode shapes of shape {shapes.shape} do not match an FRF of "
                f"{frf.receptance.shape[1]} degrees of freedom",
            )
        fn = np.asarray(modes.frequencies, dtype=float)
        share = np.nan_to_num(np.asarray(modes.cable_energy_share, dtype=float), nan=0.0)
        resid = shapes[:, int(dof)] ** 2 * np.clip(1.0 - share, 0.0, 1.0)
        labels = list(modes.labels)
        direction = getattr(modes, "direction", None)
    out: list[FrfPeak] = []
    for k in peaks:
        fp = float(f[k])
        step = max(f[k] - f[k - 1], f[k + 1] - f[k])  # find_peaks: 0 < k < n - 1
        dist = np.abs(fn - fp)
        cand = np.flatnonzero(dist <= tol * fn + step)
        idx: int | None = None
        if cand.size:
            term = resid[cand] / np.abs(fn[cand] ** 2 * (1 + 1j * eta) - fp**2)
            pick = np.argmax(term) if np.any(term > 0) else np.argmin(dist[cand])
            idx = int(cand[pick])
        out.append(
            FrfPeak(
                frequency=fp,
                magnitude=float(mag[k]),
                phase=float(np.angle(h[k])),
                mode_index=idx,
                mode_frequency=float(fn[idx]) if idx is not None else float("nan"),
                label=labels[idx] if idx is not None else None,
                direction=(
                    str(direction[idx]) or None
                    if idx is not None and direction is not None and idx < len(direction)
                    else None
                ),
            )
        )
    return out


DIRECTION_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")
"""Words of :attr:`Modes.direction` for the platform-frame components ``x, y, z, rx, ry, rz``."""
DIRECTION_SECOND_SHARE = 0.25
"""Share of a mode's kinetic energy a second component needs to be named (``"roll+sway"``)."""
PLATFORM_THRESHOLD = 0.5
"""Default platform share above which a mode is a platform mode (``platform_threshold=``)."""
CABLE_BAND = 0.1
"""Default relative band of the cable modes listed around a platform mode (``cable_band=``)."""
MIN_MAC = 0.5
"""Default least modal assurance criterion of a pair of :func:`match_modes` (half the shape in
common; an unrelated pair of shapes has a MAC near 0, the same shape 1)."""
COMPLETENESS_MARGIN = 0.01
"""Margin on the completeness bound before a platform-mode search concludes that no mode above
holds a platform share over the threshold (:attr:`Modes.residual_share`)."""
ILL_CONDITIONED_RTOL = 1e-6
"""Relative distance to a cable's clamped frequency within which a mode is ill-conditioned."""
ILL_CONDITIONED_SHARE = 0.01
"""Platform share below which a mode near a cable's clamped frequency is not warned about (a
cable mode with the platform nearly at rest, whatever the error of its small platform motion)."""

NEARBY_DTYPE = np.dtype(
    [("number", np.int64), ("frequency", np.float64), ("platform_share", np.float64)]
)
"""Record of one entry of :attr:`Modes.nearby_cable_modes`."""


@dataclass(frozen=True)
class Modes:
    """Natural frequencies, mode shapes and modal quantities (docs/dynamics.md#modal-quantities).

    Every per-mode array has one row per mode, in ascending frequency. The fields after
    ``counts_at_fmax`` are filled by :func:`natural_frequencies`; built by hand without them,
    they take neutral values (``platform_share`` from ``cable_energy_share``, NaN modal
    quantities, empty directions).

    Attributes
    ----------
    frequencies : numpy.ndarray, shape (k,)
        Natural frequencies [Hz], ascending, each repeated by its multiplicity.
    multiplicity : numpy.ndarray of int, shape (k,)
        Number of modes sharing each frequency (to the search tolerance), counted in the full
        list of the model's modes.
    mode_shapes : numpy.ndarray, shape (k, dof)
        Platform motion ``φ = (δp, δθ)`` [m, rad] of each mode about the reference point, world
        axes, scaled to a unit platform modal mass ``φᵀ M_p φ = 1`` (zero for a mode with the
        platform at rest). The mode's modal mass, cables included, is ``1 / platform_share``:
        ``φ √platform_share`` has unit modal mass.
    cable_displacements : numpy.ndarray, shape (k, m, 3)
        Motion of each cable's attachment point (world frame) [m], ``G_i φ``.
    labels : list of str
        ``"platform"`` or ``"cable"``: which holds most of the mode's kinetic energy.
    cable_energy_share : numpy.ndarray, shape (k,)
        Fraction of the kinetic energy in the cables (NaN for methods without cable modes).
    method : str
        The method used.
    counts_at_fmax : int or None
        Wittrick–Williams count at the top of the band (DSM/FE), for completeness checks.
    platform_share : numpy.ndarray, shape (k,)
        Fraction of the kinetic energy in the platform, in [0, 1]: ``1 − cable_energy_share``
        (1 for the static-stiffness methods, 0 for a mode with the platform at rest).
    participation : numpy.ndarray, shape (k, dof)
        Modal participation factors ``Γ_kj = ψ_kᵀ M_p e_j`` [kg^½, kg^½ m] of a load (or base)
        excitation along world axis ``j = x, y, z`` and about ``j = rx, ry, rz`` through the
        reference point: ``ψ_k = φ_k √platform_share_k`` the shape of unit modal mass, ``e_j``
        the unit rigid motion.
    effective_mass : numpy.ndarray, shape (k, dof)
        Effective modal masses ``Γ_kj²`` [kg, kg m²]; over all the modes of the model they sum
        to the diagonal of ``mass_matrix`` (see :meth:`effective_mass_sum`).
    mass_matrix : numpy.ndarray, shape (dof, dof)
        Platform mass matrix ``M_p`` about the reference point [kg, kg m, kg m²]
        (:func:`mass_matrix`).
    direction : list of str
        Dominant direction of each mode's platform motion in the platform frame: ``"surge"``,
        ``"sway"``, ``"heave"`` (along x, y, z), ``"roll"``, ``"pitch"``, ``"yaw"`` (about x, y,
        z), ``"roll+sway"`` when a second component carries at least
        :data:`DIRECTION_SECOND_SHARE` of the platform's kinetic energy, ``""`` with the
        platform at rest (rule: docs/dynamics.md#direction-of-a-mode).
    mode_numbers : numpy.ndarray of int, shape (k,)
        Position of each mode (1-based) in the ascending list of all the model's natural
        frequencies: ``1..k`` for a plain list, the Wittrick–Williams index of each selected
        mode for a platform-mode selection.
    nearby_cable_modes : tuple of numpy.ndarray
        For a platform-mode selection (``platform_modes=``), one structured array
        (:data:`NEARBY_DTYPE`: ``number``, ``frequency`` [Hz], ``platform_share``) per mode: the
        modes of the full list within ``±cable_band`` (relative) of its frequency whose
        platform share is at most the threshold, ascending. Empty for a plain list (which holds
        its own neighbours).
    residual_share : float
        Completeness bound: no mode of the model above those searched (``search_top``) has a
        platform share larger than this (``λ_max(I − Σ_k Lᵀψ_k ψ_kᵀL)``, ``M_p = L Lᵀ``, over
        the modes searched); NaN when not computed.
    search_top : float
        Frequency of the last mode searched [Hz]: every mode up to it was searched (for a
        selection, the last mode of the last search; NaN when no mode was found).
    platform_threshold : float or None
        The threshold of a platform-mode selection (None for a plain list).
    cable_band : float or None
        The relative band of ``nearby_cable_modes`` (None for a plain list).
    ill_conditioned : numpy.ndarray of bool, shape (k,)
        Modes whose shape and label are ill-conditioned (next to a cable's clamped frequency,
        docs/dynamics.md#mode-shapes-and-labels); a ``ModelValidityWarning`` names them.
    robot : Robot or None
        The robot (its cable names and TOML text go into :meth:`to_xarray`).
    """

    frequencies: FloatArray
    multiplicity: NDArray[np.int64]
    mode_shapes: FloatArray
    cable_displacements: FloatArray
    labels: list[str]
    cable_energy_share: FloatArray
    method: str
    counts_at_fmax: int | None = None
    platform_share: FloatArray = field(default_factory=lambda: np.zeros(0))
    participation: FloatArray = field(default_factory=lambda: np.zeros((0, 0)))
    effective_mass: FloatArray = field(default_factory=lambda: np.zeros((0, 0)))
    mass_matrix: FloatArray = field(default_factory=lambda: np.zeros((0, 0)))
    direction: list[str] = field(default_factory=list)
    mode_numbers: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, np.int64))
    nearby_cable_modes: tuple[NDArray[Any], ...] = ()
    residual_share: float = float("nan")
    search_top: float = float("nan")
    platform_threshold: float | None = None
    cable_band: float | None = None
    ill_conditioned: NDArray[np.bool_] = field(default_factory=lambda: np.zeros(0, bool))
    robot: Robot | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        k = int(np.asarray(self.frequencies).size)
        shapes = np.asarray(self.mode_shapes)
        dof = int(shapes.shape[1]) if shapes.ndim == 2 else 0
        fill: dict[str, Any] = {}
        if np.asarray(self.platform_share).size != k:
            share = np.asarray(self.cable_energy_share, dtype=float)
            fill["platform_share"] = np.clip(1.0 - np.nan_to_num(share, nan=0.0), 0.0, 1.0)
        if np.asarray(self.mass_matrix).size == 0 and dof:
            fill["mass_matrix"] = np.full((dof, dof), np.nan)
        for name in ("participation", "effective_mass"):
            if np.asarray(getattr(self, name)).shape != (k, dof):
                fill[name] = np.full((k, dof), np.nan)
        if len(self.direction) != k:
            fill["direction"] = [""] * k
        if np.asarray(self.mode_numbers).size != k:
            fill["mode_numbers"] = np.arange(1, k + 1, dtype=np.int64)
        if np.asarray(self.ill_conditioned).size != k:
            fill["ill_conditioned"] = np.zeros(k, bool)
        for name, value in fill.items():
            object.__setattr__(self, name, value)

    def _band(self, fmax: float | None) -> NDArray[np.bool_]:
        f = np.asarray(self.frequencies)
        if fmax is None:
            return np.ones(f.size, bool)
        top = float(as_float_array("fmax", fmax))
        if np.isnan(top):
            raise _invalid("fmax", f"expected a frequency [Hz], got {fmax!r}")
        return np.asarray(f <= top)

    def effective_mass_matrix(self, fmax: float | None = None) -> FloatArray:
        """``Σ_k Γ_kᵀ Γ_k`` over the modes held (below ``fmax``): the mass they capture.

        Over every mode of the model it is the platform mass matrix ``M_p`` (Ewins' modal
        completeness): exactly for the ``dof`` modes of a static-stiffness method, in the limit
        of a wide band for the DSM (docs/dynamics.md#participation-and-effective-mass).

        Parameters
        ----------
        fmax : float, optional
            Only the modes at or below this frequency [Hz] (default all held).

        Returns
        -------
        numpy.ndarray, shape (dof, dof)
            [kg, kg m, kg m²].
        """
        g = np.asarray(self.participation)[self._band(fmax)]
        return np.asarray(g.T @ g)

    def effective_mass_sum(self, fmax: float | None = None) -> FloatArray:
        """Sum of the effective masses per DOF over the modes held (below ``fmax``).

        Parameters
        ----------
        fmax : float, optional
            Only the modes at or below this frequency [Hz] (default all held).

        Returns
        -------
        numpy.ndarray, shape (dof,)
            ``Σ_k Γ_kj²`` [kg for x, y, z; kg m² for rx, ry, rz]: tends to the platform mass
            and its inertia about the reference point (the diagonal of ``mass_matrix``) as the
            band grows.
        """
        return np.asarray(np.asarray(self.effective_mass)[self._band(fmax)].sum(axis=0))

    def effective_mass_fraction(self, fmax: float | None = None) -> FloatArray:
        """:meth:`effective_mass_sum` over the diagonal of ``mass_matrix``: 1 when complete.

        Parameters
        ----------
        fmax : float, optional
            Only the modes at or below this frequency [Hz] (default all held).

        Returns
        -------
        numpy.ndarray, shape (dof,)
            Fraction of the platform mass (x, y, z) and inertia (rx, ry, rz) captured.
        """
        return np.asarray(self.effective_mass_sum(fmax) / np.diag(self.mass_matrix))

    def to_xarray(self) -> Any:
        """The modes as an ``xarray.Dataset`` (needs the optional xarray; docs/results.md).

        Returns
        -------
        xarray.Dataset
            One variable per field, each with ``units`` and ``long_name``; dimensions
            ``mode`` (coordinate 1..k, the position in this list), ``cable``, ``component``,
            ``component_j``, ``axis`` and, for a platform-mode selection, ``nearby`` (the
            nearby cable modes flattened: ``nearby_mode``, ``nearby_number``,
            ``nearby_frequency``, ``nearby_platform_share``); None values as -1
            (``counts_at_fmax``) or NaN (``platform_threshold``, ``cable_band``); the robot's
            TOML text (when known) and the package version as attributes.
        """
        from .datasets import modes_dataset

        return modes_dataset(self)

    def save(self, path: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
        """Write :meth:`to_xarray` to a ``.nc``, ``.csv`` or ``.json`` file (docs/results.md).

        Parameters
        ----------
        path : str or os.PathLike
            The file; its extension picks the format (CSV: one row per mode).
        overwrite : bool, optional
            Replace an existing file (default: refuse it).

        Returns
        -------
        pathlib.Path
            ``path``, written whole or not at all.

        Raises
        ------
        InvalidInputError
            Another extension, a missing directory, an existing file without ``overwrite``,
            or a failed write (``field`` ``"path"``).
        """
        from .datasets import write

        return write(self.to_xarray(), path, overwrite=overwrite)

    @classmethod
    def from_xarray(cls, dataset: Any) -> Modes:
        """The modes held by a dataset of :meth:`to_xarray`.

        Parameters
        ----------
        dataset : xarray.Dataset

        Returns
        -------
        Modes
            Plain data, as computed: :func:`match_modes`, :func:`mac_matrix`,
            :func:`frf_peaks` and the effective-mass methods work on it.

        Raises
        ------
        InvalidInputError
            Not the dataset of a Modes (``field`` ``"dataset"``).
        """
        from .datasets import modes_fields

        return cls(**modes_fields(dataset))

    @classmethod
    def load_file(cls, path: str | os.PathLike[str]) -> Modes:
        """Read modes written by :meth:`save`.

        Parameters
        ----------
        path : str or os.PathLike
            A ``.nc``, ``.csv`` or ``.json`` file.

        Returns
        -------
        Modes

        Raises
        ------
        InvalidInputError
            A missing or unreadable file, or not a Modes (``field`` ``"path"``).
        """
        from .datasets import modes_fields, read

        return cls(**modes_fields(read(path), str(os.fspath(path))))


def lever_matrices(levers: FloatArray, dof: int) -> FloatArray:
    """``G_i = [I, −[r_i]×]`` (attachment motion per platform motion) from lever arms ``r_i``.

    Parameters
    ----------
    levers : numpy.ndarray, shape (..., m, 3)
        Lever arms from the platform's reference point to the attachments, world frame [m].
    dof : int
        6 (rigid platform) or 3 (point: ``G_i = I``).

    Returns
    -------
    numpy.ndarray, shape (..., m, 3, dof)
    """
    r = np.asarray(levers, dtype=np.float64)
    g = np.zeros((*r.shape, dof))
    g[..., :3] = np.eye(3)
    if dof == 6:
        g[..., 3:] = -skew(r.reshape(-1, 3)).reshape(*r.shape, 3)
    return g


def null_vectors(kr: FloatArray, place: NDArray[np.intp], mass: FloatArray) -> FloatArray:
    """Mode shapes at natural frequencies: null vectors of ``K_R``, unit platform modal mass.

    Parameters
    ----------
    kr : numpy.ndarray, shape (k, dof, dof)
        The undamped robot DSM at each natural frequency.
    place : numpy.ndarray of int, shape (k,)
        Which eigenvector: that of the ``place``-th smallest ``|λ|`` (0 for a single mode, the
        mode's place within its group of coincident frequencies otherwise).
    mass : numpy.ndarray, shape (dof, dof) or (k, dof, dof)
        Platform mass matrix (shared or per entry).

    Returns
    -------
    numpy.ndarray, shape (k, dof)
        ``φ`` with ``φᵀ M_p φ = 1`` (docs/dynamics.md#mode-shapes-and-labels).
    """
    lam, vec = np.linalg.eigh(kr)
    order = np.argsort(np.abs(lam), axis=1)
    rows = np.arange(kr.shape[0])
    phi = vec[rows, :, order[rows, place]]
    spec = "ij" if mass.ndim == 2 else "kij"
    return np.asarray(phi / np.sqrt(np.einsum(f"ki,{spec},kj->k", phi, mass, phi))[:, None])


def _lever_matrices(robot: Robot, statics: StaticsResult) -> FloatArray:
    """``G_i`` (m, 3, dof) of ``robot`` at the pose of ``statics``."""
    r = statics.pose.transform(robot.attachments) - statics.pose.position
    return lever_matrices(r.reshape(robot.m, 3), robot.dof)


def _directions(shapes: FloatArray, mass: FloatArray, rot: FloatArray) -> list[str]:
    """Dominant direction of each platform motion in the platform frame, in words.

    The kinetic energy of each component of the motion of the centre of mass and of the
    rotation about it, in platform axes: ``m v_j²`` (surge, sway, heave) and ``I_jj ω_j²``
    (roll, pitch, yaw), ``I`` the inertia about the centre of mass in platform axes
    (docs/dynamics.md#direction-of-a-mode). Derived from ``mass`` (about the reference point,
    world axes) and the platform rotation ``rot``.
    """
    k, dof = shapes.shape
    if k == 0:
        return []
    m = float(mass[0, 0])
    if dof == 6:
        mc = mass[3:, :3] / m  # [c]×, c from the reference point to the centre of mass
        c = np.array([mc[2, 1], mc[0, 2], mc[1, 0]])
        inertia_g = mass[3:, 3:] + m * (mc @ mc)  # I_G = M_rr + m [c]×[c]×
        inertia = np.diag(rot.T @ inertia_g @ rot)
        v_g = shapes[:, :3] + np.cross(shapes[:, 3:], c)
        energy = np.concatenate([m * (v_g @ rot) ** 2, inertia * (shapes[:, 3:] @ rot) ** 2], 1)
    else:
        energy = m * (shapes @ rot) ** 2
    total = energy.sum(axis=1)
    share = energy / np.where(total > 0, total, 1.0)[:, None]
    order = np.argsort(-share, axis=1, kind="stable")
    names = np.array(DIRECTION_NAMES[:dof], dtype=object)
    first = names[order[:, 0]]
    rows = np.arange(k)
    second = np.where(
        share[rows, order[:, 1]] >= DIRECTION_SECOND_SHARE, "+" + names[order[:, 1]], ""
    )
    out = np.where(total > 0, first + second, "")
    return [str(s) for s in out]


def _residual_shares(psi: FloatArray, mass: FloatArray, *, cumulative: bool = True) -> FloatArray:
    """Completeness bound after each mode: ``λ_max(I − Σ_{i<=k} Lᵀψ_i ψ_iᵀ L)``, ``M = L Lᵀ``.

    Over all the modes of the model ``Σ Lᵀψψᵀ L = I`` (the platform receptance tends to
    ``−M⁻¹/ω²``), so no mode after the k-th has a platform share ``|Lᵀψ|²`` above the k-th
    value (docs/dynamics.md#platform-modes). Shape (k,), or (1,) when not ``cumulative``.
    """
    dof = mass.shape[0]
    if psi.shape[0] == 0:
        return np.zeros(0)
    u = psi @ np.linalg.cholesky(mass)  # rows Lᵀψ
    if cumulative:
        cum = np.cumsum(u[:, :, None] * u[:, None, :], axis=0)
    else:  # only after the last mode
        cum = (u.T @ u)[None]
    lam = np.linalg.eigvalsh(np.eye(dof) - cum)[:, -1]
    return np.asarray(np.clip(lam, 0.0, 1.0))


def _modal_fields(
    shapes: FloatArray, platform_share: FloatArray, mass: FloatArray, rot: FloatArray
) -> dict[str, Any]:
    """The modal quantities of :class:`Modes` from the shapes (unit platform modal mass)."""
    psi = shapes * np.sqrt(platform_share)[:, None]
    gamma = psi @ mass
    resid = _residual_shares(psi, mass, cumulative=False)
    return {
        "platform_share": platform_share,
        "participation": gamma,
        "effective_mass": gamma**2,
        "mass_matrix": mass,
        "direction": _directions(shapes, mass, rot),
        "residual_share": float(resid[-1]) if resid.size else 1.0,
    }


def _warn_axial(core: Any, omega_max: float, *, stacklevel: int = 3) -> None:
    wax = core.cable_parameters()["axial_frequency"]
    ratio = omega_max / float(np.min(wax))
    if ratio > AXIAL_WARNING_RATIO:
        _warn(
            f"the band reaches {100 * ratio:.4g} % of a cable's first axial frequency "
            f"({float(np.min(wax)) / (2 * np.pi):.4g} Hz): the DSM neglects axial inertia, "
            f"error ~ (ω/ω_ax)² = {100 * ratio * ratio:.4g} %",
            ModelValidityWarning,
            stacklevel=stacklevel,
        )


def _eig_modes(
    robot: Robot, statics: StaticsResult, method: str, n_modes: int | None, fmax: float | None
) -> Modes:
    model = {"spring": "spring", "spring-geometric": "spring-geometric", "sag-static": "catenary"}
    if method == "sag-static" and statics.model != "catenary":
        raise _invalid("method", "'sag-static' needs a catenary statics result")
    k = stiffness_matrix(robot, statics, model=model[method])  # type: ignore[arg-type]
    mass = mass_matrix(robot, statics)
    k = 0.5 * (k + k.T)
    lam, vec = scipy.linalg.eigh(k, mass)
    if lam.min() <= 0:
        raise ConvergenceError(
            f"{method}: the stiffness is not positive definite (smallest eigenvalue "
            f"{lam.min():.3e}): unstable equilibrium, no natural frequencies"
        )
    f = np.sqrt(lam) / (2 * np.pi)
    keep = np.ones(f.size, bool)
    if fmax is not None:
        keep &= f <= fmax
    idx = np.flatnonzero(keep)[: n_modes if n_modes is not None else None]
    f, vec = f[idx], vec[:, idx]
    mult = _multiplicity(f, 1e-9)
    g = _lever_matrices(robot, statics)
    shapes = vec.T.copy()
    return Modes(
        frequencies=f,
        multiplicity=mult,
        mode_shapes=shapes,
        cable_displacements=np.einsum("mij,kj->kmi", g, shapes),
        labels=["platform"] * f.size,
        cable_energy_share=np.full(f.size, np.nan),
        method=method,
        mode_numbers=np.arange(1, f.size + 1, dtype=np.int64),
        search_top=float(f[-1]) if f.size else float("nan"),
        robot=robot,
        **_modal_fields(shapes, np.ones(f.size), mass, np.asarray(statics.pose.matrix)),
    )


def _multiplicity(f: FloatArray, rtol: float) -> NDArray[np.int64]:
    mult = np.ones(f.size, dtype=np.int64)
    start = 0
    for i in range(1, f.size + 1):
        if i == f.size or abs(f[i] - f[start]) > rtol * max(abs(f[start]), 1e-300):
            mult[start:i] = i - start
            start = i
    return mult


def bracketed_roots(
    f: Callable[[FloatArray, NDArray[np.intp]], FloatArray],
    lo: FloatArray,
    hi: FloatArray,
    *,
    rtol: float,
    max_iter: int = 100,
) -> tuple[FloatArray, FloatArray]:
    """Narrow brackets ``[lo, hi]`` each holding one sign change of ``f`` (a regula falsi).

    The regula falsi with the Anderson–Björck modification (Anderson and Björck, 1973; the
    Illinois method of Dowell and Jarratt, 1971, with a better weight): the secant point of the
    bracket; when the new point keeps the sign of the newest one, the far end's value is scaled
    by ``1 − f3/f2`` (0.5 when that is not positive), so both ends converge superlinearly. A
    secant point within half the tolerance of the newest point is moved 0.5 ``rtol`` past it,
    which closes the bracket; one outside the bracket, or not finite, is replaced by the
    midpoint, and so is the next point whenever the newest value is not below half the one
    before it (a safeguard in the spirit of Dekker's and Brent's: stagnation falls back on
    bisection). All brackets advance together, one batched call of
    ``f`` per step. Used on ``det K_R(ω)`` between consecutive Wittrick–Williams counts once a
    bracket holds one natural frequency and no cable pole: there ``det K_R`` is continuous and
    changes sign once (docs/dynamics.md#wittrick-williams).

    Parameters
    ----------
    f : callable
        ``f(omega, entries)``: the function of the entries ``entries`` at ``omega``, shape (k,).
    lo, hi : numpy.ndarray, shape (n,)
        Brackets with ``f(lo) f(hi) <= 0``; not modified.
    rtol : float
        Relative width at which a bracket is converged.
    max_iter : int, optional
        Steps at most (then the brackets are returned as they are).

    Returns
    -------
    lo, hi : numpy.ndarray, shape (n,)
        The narrowed brackets; ``f`` still changes sign in each.
    """
    # x2 is the newest point, x1 the other end of the bracket (Anderson–Björck form).
    x1, x2 = lo.copy(), hi.copy()
    every = np.arange(x1.size)
    both = f(np.concatenate([x1, x2]), np.concatenate([every, every]))
    f1, f2 = both[: x1.size].copy(), both[x1.size :].copy()
    f_before = np.full(x1.size, np.inf)  # |f| at the point before the newest
    for _ in range(max_iter):
        act = np.flatnonzero(
            (np.abs(x2 - x1) > rtol * np.maximum(np.abs(x1), np.abs(x2))) & (f1 != 0) & (f2 != 0)
        )
        if act.size == 0:
            break
        a1, a2, y1, y2 = x1[act], x2[act], f1[act], f2[act]
        with np.errstate(divide="ignore", invalid="ignore"):
            c = a2 - y2 * (a2 - a1) / (y2 - y1)
        lo_, hi_ = np.minimum(a1, a2), np.maximum(a1, a2)
        # Closing step: a secant point within half the tolerance of the newest point: that
        # point is within the tolerance of the root, and one 0.5 rtol past it (towards the
        # other end) closes the bracket.
        h = 0.5 * rtol * np.abs(a2)
        towards = np.sign(a1 - a2)
        closing = np.abs(c - a2) < h
        c = np.where(closing, a2 + towards * h, c)
        # Safeguard: when the newest value did not halve on the one before, bisect.
        slow = np.abs(y2) > 0.5 * f_before[act]
        bad = ~np.isfinite(c) | (c <= lo_) | (c >= hi_) | slow
        c[bad] = 0.5 * (lo_[bad] + hi_[bad])
        y3 = f(c, act)
        # A sign change against the newest point: it becomes the other end, unweighted;
        # else the other end stays, its value scaled by m = 1 − f3/f2 (0.5 when m <= 0).
        flip = np.sign(y3) != np.sign(y2)
        with np.errstate(divide="ignore", invalid="ignore"):
            m = 1.0 - y3 / y2
        m = np.where((m > 0) & np.isfinite(m), m, 0.5)
        f_before[act] = np.abs(y2)
        x1[act] = np.where(flip, a2, a1)
        f1[act] = np.where(flip, y2, m * y1)
        x2[act], f2[act] = c, y3
    # A zero hit exactly: a degenerate bracket at the root.
    z1, z2 = f1 == 0, f2 == 0
    x2[z1], x1[z2] = x1[z1], x2[z2]
    a, b = np.minimum(x1, x2), np.maximum(x1, x2)
    return a, b


def wittrick_williams_roots(
    counts: Callable[[FloatArray, NDArray[np.intp]], tuple[NDArray[np.int64], NDArray[np.int64]]],
    eigenvalue: Callable[[FloatArray, NDArray[np.intp], NDArray[np.int64]], FloatArray],
    target: NDArray[np.int64],
    lo: FloatArray,
    hi: FloatArray,
    *,
    rtol: float,
    max_iter: int = 200,
) -> tuple[FloatArray, FloatArray]:
    """Narrow brackets of natural frequencies: the count isolates, a regula falsi converges.

    Entry k brackets the ``target[k]``-th natural frequency: ``count(lo) < target <=
    count(hi)``. Brackets are bisected on the Wittrick–Williams count (one batched call per
    step, exact at every trial frequency, so no root is missed or taken twice) until each
    holds one natural frequency and no cable pole (``J0`` the same at both ends); such a
    bracket is then narrowed by :func:`bracketed_roots` on the eigenvalue of ``K_R`` that
    changes sign in it, the ``s``-th smallest with ``s`` the negative count at its bottom
    (continuous and decreasing there, with one zero: docs/dynamics.md#wittrick-williams).
    Coincident frequencies (a bracket that never isolates) are bisected to ``rtol``.

    Parameters
    ----------
    counts : callable
        ``counts(omega, entries) -> (j0, count)``: ``Σ J0_i`` and the count ``J`` of the
        entries ``entries`` at ``omega`` [rad/s], shape (k,).
    eigenvalue : callable
        ``eigenvalue(omega, entries, index)``: the ``index``-th smallest eigenvalue (0-based) of
        the undamped ``K_R`` of the entries at ``omega``.
    target : numpy.ndarray of int, shape (n,)
        Which natural frequency (1-based) each bracket holds.
    lo, hi : numpy.ndarray, shape (n,)
        Brackets [rad/s]; not modified.
    rtol : float
        Relative width at which a bracket is converged.
    max_iter : int, optional
        Bisection steps at most.

    Returns
    -------
    lo, hi : numpy.ndarray, shape (n,)
        The converged brackets; the frequency is ``0.5 * (lo + hi)``.
    """
    lo, hi = lo.copy(), hi.copy()
    every = np.arange(lo.size)
    both_j0, both_c = counts(np.concatenate([lo, hi]), np.concatenate([every, every]))
    lo_j0, hi_j0 = both_j0[: lo.size].copy(), both_j0[lo.size :].copy()
    lo_c, hi_c = both_c[: lo.size].copy(), both_c[lo.size :].copy()
    for _ in range(max_iter):
        isolated = (hi_c - lo_c == 1) & (hi_j0 == lo_j0)
        active = np.flatnonzero(((hi - lo) > rtol * hi) & ~isolated)
        if active.size == 0:
            break
        mid = 0.5 * (lo[active] + hi[active])
        mj0, mc = counts(mid, active)
        above = mc >= target[active]
        u, d = active[above], active[~above]
        hi[u], hi_j0[u], hi_c[u] = mid[above], mj0[above], mc[above]
        lo[d], lo_j0[d], lo_c[d] = mid[~above], mj0[~above], mc[~above]
    fine = np.flatnonzero((hi - lo) > rtol * hi)
    if fine.size:
        index = (lo_c - lo_j0)[fine]

        def f(w: FloatArray, e: NDArray[np.intp]) -> FloatArray:
            return eigenvalue(w, fine[e], index[e])

        lo[fine], hi[fine] = bracketed_roots(f, lo[fine], hi[fine], rtol=rtol)
    return lo, hi


def natural_frequencies(
    robot: Robot,
    statics: StaticsResult,
    *,
    method: Method = "dsm",
    n_modes: int | None = None,
    fmax: float | None = None,
    rtol: float = 1e-10,
    elements: int | None = None,
    max_modes: int = MAX_MODES,
    platform_modes: int | None = None,
    platform_threshold: float = PLATFORM_THRESHOLD,
    cable_band: float = CABLE_BAND,
) -> Modes:
    """Natural frequencies of the platform and its cables, with mode shapes and modal quantities.

    ``"dsm"`` and ``"fe"`` find every natural frequency below ``fmax`` (or the first
    ``n_modes``) by Wittrick–Williams bisection: the count ``J(ω)`` of natural frequencies below
    ω is exact at every ω, so none is missed and repeated frequencies come with their
    multiplicity. The other methods solve ``K φ = ω² M_p φ`` with that model's static stiffness.

    With ``platform_modes=k`` the result is instead the first ``k`` *platform modes*, those
    whose platform share exceeds ``platform_threshold``, with the cable modes within
    ``±cable_band`` of each (:attr:`Modes.nearby_cable_modes`): the search runs on growing
    bands (doubling the number of modes) until it holds them, or until the completeness bound
    (:attr:`Modes.residual_share`) shows that no mode above has a platform share over the
    threshold, in which case fewer than ``k`` are returned (docs/dynamics.md#platform-modes).
    Every mode returned is the one of the same number in a plain search.

    Parameters
    ----------
    robot : Robot
    statics : StaticsResult
        The equilibrium (catenary for ``"dsm"``, ``"fe"``, ``"sag-static"``).
    method : {"dsm", "fe", "spring", "spring-geometric", "sag-static"}, optional
    n_modes : int, optional
        Number of lowest modes (default 10 when ``fmax`` is not given).
    fmax : float, optional
        Upper end of the band [Hz]: every mode below it.
    rtol : float, optional
        Relative tolerance of each frequency (bisection width).
    elements : int, optional
        Elements per cable for ``"fe"`` (default 50: first cable modes to ~1e-3; at most
        :data:`MAX_ELEMENTS`).
    max_modes : int, optional
        Most modes one call returns (default :data:`MAX_MODES`): an ``n_modes`` above it, or an
        ``fmax`` with more modes below it, is an error before any search. For
        ``platform_modes``, the most modes searched.
    platform_modes : int, optional
        Return the first this many platform modes (not with ``n_modes`` or ``fmax``).
    platform_threshold : float, optional
        Platform share above which a mode is a platform mode, in [0, 1) (default 0.5: most of
        the kinetic energy in the platform; the static-stiffness methods have only platform
        modes).
    cable_band : float, optional
        Relative half-width of the band of the cable modes listed around each platform mode,
        in [0, 1) (default 0.1: ±10 %).

    Returns
    -------
    Modes

    Raises
    ------
    InvalidInputError
        Bad method, band, tolerance, threshold, ``platform_modes`` with ``n_modes`` or
        ``fmax``, or a statics result of another robot.
    ConvergenceError
        The equilibrium is unstable (the count at zero frequency is not zero), or
        ``max_modes`` modes hold fewer than ``platform_modes`` platform modes while the modes
        above could still hold more.
    """
    if method not in METHODS:
        raise _invalid("method", f"expected one of {', '.join(map(repr, METHODS))}, got {method!r}")
    max_modes = check_int("max_modes", max_modes)
    if n_modes is not None:
        n_modes = check_int("n_modes", n_modes, maximum=max_modes)
    if fmax is not None:
        fm = float(as_float_array("fmax", fmax))
        if not (np.isfinite(fm) and fm > 0):
            raise _invalid("fmax", f"expected a finite frequency > 0 Hz, got {fmax!r}")
        fmax = fm
    rt = float(as_float_array("rtol", rtol))
    if not (1e-15 <= rt < 0.1):
        raise _invalid("rtol", f"expected 1e-15 <= rtol < 0.1, got {rtol!r}")
    if platform_modes is not None:
        if n_modes is not None or fmax is not None:
            raise _invalid(
                "platform_modes", "give platform_modes, or n_modes/fmax for a plain list, not both"
            )
        return _platform_modes(
            robot,
            statics,
            method=method,
            k=check_int("platform_modes", platform_modes, maximum=max_modes),
            threshold=_fraction("platform_threshold", platform_threshold),
            band=_fraction("cable_band", cable_band),
            rtol=rt,
            elements=elements,
            max_modes=max_modes,
        )
    if method not in ("dsm", "fe"):
        _check_statics(robot, statics, catenary=False)
        return _eig_modes(robot, statics, method, n_modes, fmax)
    if n_modes is None and fmax is None:
        n_modes = 10
    fe = method == "fe"
    n_el = DEFAULT_ELEMENTS if elements is None else elements
    core = dsm_core(robot, statics, elements=n_el if fe else None)

    def count(w: FloatArray, entries: NDArray[np.intp] | None = None) -> NDArray[np.int64]:
        j0, s = core.counts(np.ascontiguousarray(w, dtype=np.float64), fe=fe)
        return np.asarray(j0 + s)

    c0 = int(count(np.array([0.0]))[0])
    if c0 != 0:
        raise ConvergenceError(
            f"the equilibrium is unstable: {c0} negative eigenvalue(s) of the static stiffness"
        )
    # Top of the band.
    massless = not np.any(robot.linear_density > 0)
    if fmax is not None:
        w_top = 2 * np.pi * fmax
        n_top = int(count(np.array([w_top]))[0])
        if n_modes is None and n_top > max_modes:
            raise _invalid(
                "fmax",
                f"{n_top} natural frequencies lie below {fmax:.6g} Hz, more than max_modes = "
                f"{max_modes}: lower fmax, give n_modes, or raise max_modes",
                fmax,
            )
        n = n_top if n_modes is None else min(n_modes, n_top)
    else:
        assert n_modes is not None
        # Massless cables have no modes of their own: the robot has exactly dof of them.
        n = min(n_modes, robot.dof) if massless else n_modes
        k = stiffness_matrix(robot, statics, model="spring-geometric")
        lam = scipy.linalg.eigvalsh(0.5 * (k + k.T), mass_matrix(robot, statics))
        w_top = float(np.sqrt(max(lam.max(), 1e-12)))
        for _ in range(200):
            if int(count(np.array([w_top]))[0]) >= n:
                break
            w_top *= 2.0
        else:  # pragma: no cover - guards against a broken count
            raise ConvergenceError(f"could not bracket {n} modes (count stuck below {n})")
        n_top = int(count(np.array([w_top]))[0])
    if n == 0:
        return Modes(
            np.zeros(0),
            np.zeros(0, np.int64),
            np.zeros((0, robot.dof)),
            np.zeros((0, robot.m, 3)),
            [],
            np.zeros(0),
            method,
            n_top,
            mass_matrix=mass_matrix(robot, statics),
            residual_share=1.0,
            robot=robot,
        )
    # Global grid, then vectorised bisection of every mode's bracket.
    grid = np.linspace(0.0, w_top, max(64, 8 * n) + 1)
    cg = np.maximum.accumulate(count(grid))
    ks = np.arange(1, n + 1)
    hi_idx = np.searchsorted(cg, ks, side="left")

    def counts(w: FloatArray, _: NDArray[np.intp]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        j0, s = core.counts(np.ascontiguousarray(w, dtype=np.float64), fe=fe)
        return np.asarray(j0), np.asarray(j0 + s)

    def eigenvalue(w: FloatArray, _: NDArray[np.intp], index: NDArray[np.int64]) -> FloatArray:
        return np.asarray(core.eigenvalues(np.ascontiguousarray(w), index, fe=fe))

    lo, hi = wittrick_williams_roots(
        counts, eigenvalue, ks, grid[hi_idx - 1], grid[hi_idx], rtol=rt
    )
    omega = 0.5 * (lo + hi)
    _warn_axial(core, float(omega.max()))
    return _shapes(robot, statics, core, omega, lo, hi, fe, rt, method, n_top)


def _shapes(
    robot: Robot,
    statics: StaticsResult,
    core: Any,
    omega: FloatArray,
    lo: FloatArray,
    hi: FloatArray,
    fe: bool,
    rtol: float,
    method: str,
    n_top: int,
) -> Modes:
    """Mode shapes, cable energy shares, labels and modal quantities at the converged frequencies.

    Batched: one DSM evaluation and one eigendecomposition per frequency, all in single calls.
    """
    dof = robot.dof
    n = omega.size
    f = omega / (2 * np.pi)
    mult = _multiplicity(f, 10 * rtol)
    mass = mass_matrix(robot, statics)
    g = _lever_matrices(robot, statics)
    kr = core.undamped(omega, fe=fe).reshape(-1, dof, dof)
    j0_lo, _ = core.counts(lo, fe=fe)
    j0_hi, _ = core.counts(hi, fe=fe)
    # Each mode's place in its group of coincident frequencies; the j-th mode of a group takes
    # the eigenvector of the j-th smallest |eigenvalue| of K_R at the group's first frequency.
    start = np.zeros(n, dtype=np.intp)
    i = 0
    while i < n:
        start[i : i + int(mult[i])] = i
        i += int(mult[i])
    pos = np.arange(n) - start
    # More coincident modes than platform DOF, or a cable's clamped frequency within the
    # bracket (J0 jumps): the platform is at rest, a pure cable mode.
    moving = np.flatnonzero((pos < dof) & (j0_hi == j0_lo))
    phi = null_vectors(kr[start[moving]], pos[moving], mass)

    def j0_of(w: FloatArray, _: NDArray[np.intp]) -> NDArray[np.int64]:
        return np.asarray(core.counts(np.ascontiguousarray(w), fe=fe)[0])

    def blocks_of(w: FloatArray, _: NDArray[np.intp]) -> FloatArray:
        out = core.cable_blocks(np.ascontiguousarray(w), fe=fe)
        return np.asarray(out).reshape(-1, robot.m, 3, 3)

    e_cable, near, unresolved = cable_energy(
        j0_of, blocks_of, omega[moving], g, phi, steps=_FE_FD_STEPS if fe else _FD_STEPS
    )
    shapes = np.zeros((n, dof))
    shapes[moving] = phi
    platform_share = np.zeros(n)
    platform_share[moving] = 1.0 / (1.0 + e_cable)
    share = 1.0 - platform_share
    labels = ["cable" if s > 0.5 else "platform" for s in share]
    # A mode whose platform moves but that lies next to a cable pole (J0 jumps within 1e-6,
    # outside the converged bracket): the DSM is near-singular and near-infinite there, so its
    # shape and label are ill-conditioned; not warned about when the platform is nearly at rest
    # (a cable mode whatever the error of its small platform motion).
    ill = np.zeros(n, bool)
    ill[moving] = (near | unresolved) & (platform_share[moving] >= ILL_CONDITIONED_SHARE)
    _warn_ill_conditioned(f, ill, stacklevel=4)
    return Modes(
        frequencies=f,
        multiplicity=mult,
        mode_shapes=shapes,
        cable_displacements=np.einsum("mij,kj->kmi", g, shapes),
        labels=labels,
        cable_energy_share=share,
        method=method,
        counts_at_fmax=n_top,
        mode_numbers=np.arange(1, n + 1, dtype=np.int64),
        search_top=float(f.max()) if n else float("nan"),
        ill_conditioned=ill,
        robot=robot,
        **_modal_fields(shapes, platform_share, mass, np.asarray(statics.pose.matrix)),
    )


_FD_STEPS = (2.5e-7, 2.5e-8, 2.5e-9, 2.5e-10)
"""Relative steps of the central difference of the cable DSMs in ω²; a step is used when no
cable's clamped frequency lies within 4 steps (the first: within ILL_CONDITIONED_RTOL)."""
_FE_FD_STEPS = (1e-5, 1e-6, 1e-7, 1e-8)
"""The steps for the FE chains' condensed blocks, whose rounding error (about 1e-9 of the block,
from the condensation's cancellation) swamps a step of 2.5e-7: on CoGiRo's first platform mode at
30 elements the share is 0.899 with it, 0.930 with 1e-5 (the chain's eigenvector: 0.928)."""


def cable_energy(
    j0: Callable[[FloatArray, NDArray[np.intp]], NDArray[np.int64]],
    blocks: Callable[[FloatArray, NDArray[np.intp]], FloatArray],
    omega: FloatArray,
    g: FloatArray,
    phi: FloatArray,
    *,
    steps: tuple[float, ...] = _FD_STEPS,
) -> tuple[FloatArray, NDArray[np.bool_], NDArray[np.bool_]]:
    """The cables' kinetic energy ``e_c = −Σ_i δB_iᵀ (∂K_i/∂ω²) δB_i`` of each platform shape.

    ``∂K_i/∂ω²`` by a central difference whose stencil holds no pole of any cable DSM: a step
    of 2.5e-7 ω, else 10, 100, 1000 times smaller, as needed (so the difference neither
    straddles a pole nor loses accuracy next to one: its relative error is at most
    ``(step/distance)² <= 1/16``). The platform share of the mode is ``1 / (1 + e_c)``
    (docs/dynamics.md#mode-shapes-and-labels).

    Parameters
    ----------
    j0 : callable
        ``j0(omega, entries)``: the clamped-cable counts ``Σ J0_i`` of the entries ``entries``
        (indices into ``omega``) at the frequencies ``omega`` [rad/s], shape (j,).
    blocks : callable
        ``blocks(omega, entries)``: their world-frame cable DSM blocks, shape (j, m, 3, 3).
    omega : numpy.ndarray, shape (k,)
        Natural frequencies [rad/s].
    g : numpy.ndarray, shape (m, 3, dof) or (k, m, 3, dof)
        Attachment motion per platform motion ``G_i``, shared or per entry.
    phi : numpy.ndarray, shape (k, dof)
        Platform mode shapes, unit platform modal mass.
    steps : tuple of float, optional
        Relative steps tried in turn (default 2.5e-7 and 10, 100, 1000 times smaller).

    Returns
    -------
    e_cable : numpy.ndarray, shape (k,)
        ``>= 0`` [dimensionless: per unit platform modal mass]; only its order of magnitude
        where ``unresolved``.
    near : numpy.ndarray of bool, shape (k,)
        A clamped frequency within :data:`ILL_CONDITIONED_RTOL` (relative).
    unresolved : numpy.ndarray of bool, shape (k,)
        A clamped frequency within 1e-9 (relative): no step was clean.
    """
    k = omega.size
    m = g.shape[-3]
    dk = np.zeros((k, m, 3, 3))
    near = np.zeros(k, bool)
    unresolved = np.zeros(k, bool)
    todo = np.arange(k)
    for step_i, h in enumerate(steps):
        if todo.size == 0:
            break
        w = omega[todo]
        dirty = j0(w * (1 + 4 * h), todo) != j0(w * (1 - 4 * h), todo)
        if step_i == 0:
            if 4 * h == ILL_CONDITIONED_RTOL:  # the first stencil is the ill-conditioned window
                near[todo] = dirty
            else:
                r = ILL_CONDITIONED_RTOL
                near[todo] = j0(w * (1 + r), todo) != j0(w * (1 - r), todo)
        if step_i == len(steps) - 1:
            unresolved[todo] = dirty
            dirty[:] = False
        clean = todo[~dirty]
        if clean.size:
            wc = omega[clean]
            diff = blocks(wc * (1 + h), clean) - blocks(wc * (1 - h), clean)
            dk[clean] = diff / (wc**2 * 4 * h)[:, None, None, None]
        todo = todo[dirty]
    spec = "mij" if g.ndim == 3 else "kmij"
    d_b = np.einsum(f"{spec},kj->kmi", g, phi)
    e_cable = -np.einsum("kmi,kmij,kmj->k", d_b, dk, d_b)
    # e_c >= 0 exactly (a kinetic energy); a difference straddling a pole within 1e-9 has the
    # wrong sign but the order of magnitude of the (huge) energy next to the pole.
    return np.abs(e_cable), near, unresolved


def _warn_ill_conditioned(f: FloatArray, ill: NDArray[np.bool_], *, stacklevel: int) -> None:
    if ill.any():
        _warn(
            f"natural frequencies {np.round(f[ill], 6).tolist()} Hz lie within "
            f"{ILL_CONDITIONED_RTOL:g} of a cable's clamped frequency: their mode shapes and "
            "labels are ill-conditioned",
            ModelValidityWarning,
            stacklevel=stacklevel,
        )


def _fraction(name: str, value: float) -> float:
    v = float(as_float_array(name, value))
    if not (np.isfinite(v) and 0.0 <= v < 1.0):
        raise _invalid(name, f"expected a number in [0, 1), got {value!r}")
    return v


def _select(full: Modes, idx: NDArray[np.intp], threshold: float, band: float) -> Modes:
    """The modes ``idx`` of ``full`` with, for each, the cable modes within ``±band``."""
    f, ps = full.frequencies, full.platform_share
    cable = ps <= threshold
    nearby = []
    for fp in f[idx]:  # one small mask per selected mode (k of them, not per frequency)
        j = np.flatnonzero(cable & (np.abs(f - fp) <= band * fp))
        rec = np.zeros(j.size, dtype=NEARBY_DTYPE)
        rec["number"], rec["frequency"], rec["platform_share"] = full.mode_numbers[j], f[j], ps[j]
        nearby.append(rec)
    return replace(
        full,
        frequencies=f[idx],
        multiplicity=full.multiplicity[idx],
        mode_shapes=full.mode_shapes[idx],
        cable_displacements=full.cable_displacements[idx],
        labels=[full.labels[i] for i in idx],
        cable_energy_share=full.cable_energy_share[idx],
        platform_share=ps[idx],
        participation=full.participation[idx],
        effective_mass=full.effective_mass[idx],
        direction=[full.direction[i] for i in idx],
        mode_numbers=full.mode_numbers[idx],
        nearby_cable_modes=tuple(nearby),
        platform_threshold=threshold,
        cable_band=band,
        ill_conditioned=full.ill_conditioned[idx],
    )


def _platform_modes(
    robot: Robot,
    statics: StaticsResult,
    *,
    method: str,
    k: int,
    threshold: float,
    band: float,
    rtol: float,
    elements: int | None,
    max_modes: int,
) -> Modes:
    """The first ``k`` platform modes and the cable modes around them (growing searches)."""
    if method not in ("dsm", "fe"):
        full = natural_frequencies(robot, statics, method=method)  # type: ignore[arg-type]
        return _select(full, np.flatnonzero(full.platform_share > threshold)[:k], threshold, band)
    fe = method == "fe"
    core = dsm_core(
        robot,
        statics,
        elements=(DEFAULT_ELEMENTS if elements is None else elements) if fe else None,
    )

    def below(f_hz: float) -> int:
        j0, s = core.counts(np.array([2 * np.pi * f_hz]), fe=fe)
        return int(j0[0] + s[0])

    mass = mass_matrix(robot, statics)
    # First band: the k-th spring-geometric frequency, widened by the cable band and 10 %.
    ksg = stiffness_matrix(robot, statics, model="spring-geometric")
    lam = scipy.linalg.eigvalsh(0.5 * (ksg + ksg.T), mass)
    f_guess = 1.1 * (1 + band) * float(np.sqrt(max(lam[min(k, robot.dof) - 1], 0.0))) / (2 * np.pi)
    n = below(f_guess) if f_guess > 0 else 0
    # The first search is the band up to the guess (its grid spans just that band), the next
    # ones the first n modes, n doubling.
    band_top: float | None = f_guess if max(2 * k, 16) <= n <= max_modes else None
    n = min(max(n, 2 * k, 16), max_modes)
    while True:
        with collect_warnings() as caught:
            full = natural_frequencies(
                robot,
                statics,
                method=method,  # type: ignore[arg-type]
                n_modes=None if band_top else n,
                fmax=band_top,
                rtol=rtol,
                elements=elements,
                max_modes=max_modes,
            )
        for w in caught:  # ModelValidityWarning is re-issued below for what is kept
            if not isinstance(w, ModelValidityWarning):
                _warn(str(w), type(w))
        band_top = None
        n = full.frequencies.size
        f, ps = full.frequencies, full.platform_share
        plat = np.flatnonzero(ps > threshold)
        relied = 0.0  # highest frequency the answer rests on [Hz]
        chosen: NDArray[np.intp] | None = None
        bound = float("nan")
        if plat.size >= k:
            chosen = plat[:k]
        else:
            bounds = _residual_shares(full.mode_shapes * np.sqrt(ps)[:, None], mass)
            bound = float(bounds[-1]) if bounds.size else 1.0
            done = np.flatnonzero(bounds <= threshold - COMPLETENESS_MARGIN)
            if done.size:
                chosen = plat
                relied = float(f[done[0]])
        if chosen is not None:
            top = float(f[chosen[-1]]) * (1 + band) if chosen.size else 0.0
            need = below(top) if chosen.size else 0
            if need <= f.size:
                break
            reason = (
                f"the cable modes within ±{band:g} of the platform modes need {need} modes "
                f"(up to {top:.6g} Hz)"
            )
            n_next = need + 1
        else:
            reason = (
                f"the first {f.size} natural frequencies (up to {f[-1]:.6g} Hz) hold {plat.size} "
                f"of the {k} modes with a platform share above {threshold:g} asked for, and a "
                f"mode above could still have a platform share up to {bound:.3g}"
            )
            n_next = 2 * n
        if n >= max_modes:
            raise ConvergenceError(
                f"{method}: {reason}; the search stops at max_modes = {max_modes}: raise "
                "max_modes, or ask for fewer platform_modes (or a lower platform_threshold, a "
                "narrower cable_band)"
            )
        n = min(max(n_next, n + 1), max_modes)
    out = _select(full, chosen, threshold, band)
    kept = np.concatenate([chosen, *(rec["number"] - 1 for rec in out.nearby_cable_modes)])
    relied = max(relied, float(f[kept].max(initial=0.0)))
    if relied > 0:
        _warn_axial(core, 2 * np.pi * relied, stacklevel=4)
    _warn_ill_conditioned(f, np.isin(np.arange(f.size), kept) & full.ill_conditioned, stacklevel=4)
    return out


@dataclass(frozen=True)
class ModePair:
    """A platform mode of one model paired with the most similar one of another (by MAC).

    Attributes
    ----------
    index_a, index_b : int
        Indices (0-based) of the two modes in ``a.frequencies`` and ``b.frequencies``.
    frequency_a, frequency_b : float
        Their natural frequencies [Hz].
    mac : float
        Modal assurance criterion of their platform shapes with the platform mass matrix, in
        [0, 1] (1: the same shape up to scale).
    direction : str
        The direction of mode ``a`` (:attr:`Modes.direction`).
    """

    index_a: int
    index_b: int
    frequency_a: float
    frequency_b: float
    mac: float
    direction: str

    def as_dict(self) -> dict[str, Any]:
        """The fields as a plain dict (for JSON)."""
        return {
            "index_a": self.index_a,
            "index_b": self.index_b,
            "frequency_a": self.frequency_a,
            "frequency_b": self.frequency_b,
            "mac": self.mac,
            "direction": self.direction,
        }


def _pair_mass(a: Modes, b: Modes) -> FloatArray:
    if not (isinstance(a, Modes) and isinstance(b, Modes)):
        raise _invalid("modes", f"expected two Modes, got {type(a).__name__}, {type(b).__name__}")
    if a.mode_shapes.shape[1:] != b.mode_shapes.shape[1:]:
        raise _invalid(
            "modes",
            f"mode shapes of {a.mode_shapes.shape[1:]} and {b.mode_shapes.shape[1:]} degrees "
            "of freedom: not the same robot",
        )
    for mm in (a.mass_matrix, b.mass_matrix):
        mass = np.asarray(mm, dtype=float)
        if mass.size and np.all(np.isfinite(mass)):
            return mass
    raise _invalid("modes", "neither Modes holds a mass matrix (use natural_frequencies)")


def mac_matrix(a: Modes, b: Modes) -> FloatArray:
    """Modal assurance criterion between every platform shape of ``a`` and of ``b``.

    ``MAC_kl = (φ_kᵀ M φ_l)² / ((φ_kᵀ M φ_k)(φ_lᵀ M φ_l))`` with the platform mass matrix ``M``
    (Allemang & Brown 1982; docs/dynamics.md#modal-assurance-criterion), 0 where a mode has the
    platform at rest.

    Parameters
    ----------
    a, b : Modes
        Modes of the same robot and pose (``a.mass_matrix`` is used, else ``b``'s).

    Returns
    -------
    numpy.ndarray, shape (ka, kb)
        In [0, 1].
    """
    mass = _pair_mass(a, b)
    pa, pb = np.asarray(a.mode_shapes, float), np.asarray(b.mode_shapes, float)
    cross = pa @ mass @ pb.T
    na = np.einsum("ki,ij,kj->k", pa, mass, pa)
    nb = np.einsum("ki,ij,kj->k", pb, mass, pb)
    den = np.outer(na, nb)
    with np.errstate(invalid="ignore", divide="ignore"):
        mac = np.where(den > 0, cross**2 / np.where(den > 0, den, 1.0), 0.0)
    return np.asarray(np.clip(mac, 0.0, 1.0))


def match_modes(
    a: Modes, b: Modes, *, threshold: float = PLATFORM_THRESHOLD, min_mac: float = MIN_MAC
) -> list[ModePair]:
    """Pair each platform mode of ``a`` with the most similar platform mode of ``b``, one to one.

    The platform modes of each (platform share above ``threshold``: every mode of a
    static-stiffness method) are paired by the modal assurance criterion of their platform
    shapes with the platform mass matrix (:func:`mac_matrix`; Allemang & Brown 1982, Ewins 2000)
    by the Hungarian algorithm (:func:`scipy.optimize.linear_sum_assignment`, largest total
    MAC over the pairs with a MAC of at least ``min_mac``), so no mode of ``b`` serves twice.
    A mode of ``a`` with no platform mode of ``b`` of similar shape left (its motion spread over
    cable modes of ``b``, or ``b`` has fewer platform modes) is not in the list
    (docs/dynamics.md#modal-assurance-criterion).

    Parameters
    ----------
    a, b : Modes
        From :func:`natural_frequencies` for the same robot and pose (e.g. ``"spring"`` and
        ``"dsm"``, a plain list or a ``platform_modes`` selection).
    threshold : float, optional
        Platform share above which a mode takes part, in [0, 1).
    min_mac : float, optional
        Least MAC of a pair, in [0, 1) (default :data:`MIN_MAC`).

    Returns
    -------
    list of ModePair
        In the order of ``a``'s modes.

    Raises
    ------
    InvalidInputError
        Not two ``Modes`` of the same number of degrees of freedom, no mass matrix, or a bad
        threshold.
    """
    from scipy.optimize import linear_sum_assignment

    t = _fraction("threshold", threshold)
    least = _fraction("min_mac", min_mac)
    mac = mac_matrix(a, b)

    def platform(md: Modes) -> NDArray[np.intp]:
        moving = np.any(np.asarray(md.mode_shapes) != 0, axis=1)
        return np.flatnonzero((np.asarray(md.platform_share) > t) & moving)

    ia, ib = platform(a), platform(b)
    if ia.size == 0 or ib.size == 0:
        return []
    sub = mac[np.ix_(ia, ib)]
    rows, cols = linear_sum_assignment(np.where(sub >= least, sub, 0.0), maximize=True)
    keep = sub[rows, cols] >= max(least, 1e-300)
    rows, cols = rows[keep], cols[keep]
    pairs = [
        ModePair(
            index_a=int(ia[r]),
            index_b=int(ib[c]),
            frequency_a=float(a.frequencies[ia[r]]),
            frequency_b=float(b.frequencies[ib[c]]),
            mac=float(mac[ia[r], ib[c]]),
            direction=str(a.direction[ia[r]]) if len(a.direction) > ia[r] else "",
        )
        for r, c in zip(rows, cols, strict=True)
    ]
    return sorted(pairs, key=lambda p: p.index_a)
