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
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from . import _core
from .catenary import as_float_array
from .errors import ConvergenceError, InvalidInputError, ModelValidityWarning, check_int
from .pose import skew
from .robot import Robot
from .statics import StaticsResult, check_statics, stiffness_matrix

__all__ = [
    "FrequencyResponse",
    "Modes",
    "dsm_core",
    "dynamic_stiffness",
    "frequency_response",
    "log_determinant",
    "mass_matrix",
    "natural_frequencies",
    "wittrick_williams_bisect",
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
    """

    frequencies: FloatArray
    receptance: NDArray[np.complex128]
    accelerance: NDArray[np.complex128]
    damping: float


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
    )


@dataclass(frozen=True)
class Modes:
    """Natural frequencies and mode shapes.

    Attributes
    ----------
    frequencies : numpy.ndarray, shape (k,)
        Natural frequencies [Hz], ascending, each repeated by its multiplicity.
    multiplicity : numpy.ndarray of int, shape (k,)
        Number of modes sharing each frequency (to the search tolerance).
    mode_shapes : numpy.ndarray, shape (k, dof)
        Platform motion ``(δp, δθ)`` of each mode, unit mass-normalised (zero for a mode with
        the platform at rest).
    cable_displacements : numpy.ndarray, shape (k, m, 3)
        Motion of each cable's attachment point (world frame).
    labels : list of str
        ``"platform"`` or ``"cable"``: which holds most of the mode's kinetic energy.
    cable_energy_share : numpy.ndarray, shape (k,)
        Fraction of the kinetic energy in the cables (NaN for methods without cable modes).
    method : str
        The method used.
    counts_at_fmax : int or None
        Wittrick–Williams count at the top of the band (DSM/FE), for completeness checks.
    """

    frequencies: FloatArray
    multiplicity: NDArray[np.int64]
    mode_shapes: FloatArray
    cable_displacements: FloatArray
    labels: list[str]
    cable_energy_share: FloatArray
    method: str
    counts_at_fmax: int | None = None


def _lever_matrices(robot: Robot, statics: StaticsResult) -> FloatArray:
    """``G_i`` (m, 3, dof): attachment motion per platform motion."""
    m, dof = robot.m, robot.dof
    g = np.zeros((m, 3, dof))
    g[:, :, :3] = np.eye(3)
    if dof == 6:
        r = statics.pose.transform(robot.attachments) - statics.pose.position
        g[:, :, 3:] = -skew(r)
    return g


def _warn_axial(core: Any, omega_max: float) -> None:
    wax = core.cable_parameters()["axial_frequency"]
    ratio = omega_max / float(np.min(wax))
    if ratio > AXIAL_WARNING_RATIO:
        warnings.warn(
            f"the band reaches {100 * ratio:.4g} % of a cable's first axial frequency "
            f"({float(np.min(wax)) / (2 * np.pi):.4g} Hz): the DSM neglects axial inertia, "
            f"error ~ (ω/ω_ax)² = {100 * ratio * ratio:.4g} %",
            ModelValidityWarning,
            stacklevel=3,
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
    return Modes(
        frequencies=f,
        multiplicity=mult,
        mode_shapes=vec.T.copy(),
        cable_displacements=np.einsum("mij,kj->kmi", g, vec.T),
        labels=["platform"] * f.size,
        cable_energy_share=np.full(f.size, np.nan),
        method=method,
    )


def _multiplicity(f: FloatArray, rtol: float) -> NDArray[np.int64]:
    mult = np.ones(f.size, dtype=np.int64)
    start = 0
    for i in range(1, f.size + 1):
        if i == f.size or abs(f[i] - f[start]) > rtol * max(abs(f[start]), 1e-300):
            mult[start:i] = i - start
            start = i
    return mult


def wittrick_williams_bisect(
    count: Callable[[FloatArray, NDArray[np.intp]], NDArray[np.int64]],
    target: NDArray[np.int64],
    lo: FloatArray,
    hi: FloatArray,
    *,
    rtol: float,
    max_iter: int = 200,
) -> tuple[FloatArray, FloatArray]:
    """Narrow brackets ``[lo, hi]`` of natural frequencies by bisection on the mode count.

    Entry k brackets the ``target[k]``-th natural frequency: ``count(lo) < target <=
    count(hi)``. Each step halves every bracket wider than ``rtol * hi`` with one batched call
    of ``count``, so one search serves the modes of one pose and the first mode of every pose of
    a sweep alike (docs/dynamics.md#wittrick-williams). The count is exact at every trial
    frequency, poles of the cable DSMs included, so no root is missed or taken twice.

    Parameters
    ----------
    count : callable
        ``count(omega, entries)``: the Wittrick–Williams count ``J`` (natural frequencies below
        ``omega``) of the entries ``entries`` (indices into the brackets) at ``omega`` [rad/s],
        both shape (k,).
    target : numpy.ndarray of int, shape (n,)
        Which natural frequency (1-based) each bracket holds.
    lo, hi : numpy.ndarray, shape (n,)
        Brackets [rad/s]; not modified.
    rtol : float
        Relative width at which a bracket is converged.
    max_iter : int, optional
        Bisection steps at most (200 halve any bracket of doubles).

    Returns
    -------
    lo, hi : numpy.ndarray, shape (n,)
        The converged brackets; the frequency is ``0.5 * (lo + hi)``.
    """
    lo, hi = lo.copy(), hi.copy()
    for _ in range(max_iter):
        active = np.flatnonzero((hi - lo) > rtol * hi)
        if active.size == 0:
            break
        mid = 0.5 * (lo[active] + hi[active])
        above = count(mid, active) >= target[active]
        hi[active[above]] = mid[above]
        lo[active[~above]] = mid[~above]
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
) -> Modes:
    """Natural frequencies of the platform and its cables, with mode shapes and labels.

    ``"dsm"`` and ``"fe"`` find every natural frequency below ``fmax`` (or the first
    ``n_modes``) by Wittrick–Williams bisection: the count ``J(ω)`` of natural frequencies below
    ω is exact at every ω, so none is missed and repeated frequencies come with their
    multiplicity. The other methods solve ``K φ = ω² M_p φ`` with that model's static stiffness.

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
        ``fmax`` with more modes below it, is an error before any search.

    Returns
    -------
    Modes

    Raises
    ------
    InvalidInputError
        Bad method, band, tolerance, or a statics result of another robot.
    ConvergenceError
        The equilibrium is unstable (the count at zero frequency is not zero).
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
        )
    # Global grid, then vectorised bisection of every mode's bracket.
    grid = np.linspace(0.0, w_top, max(64, 8 * n) + 1)
    cg = np.maximum.accumulate(count(grid))
    ks = np.arange(1, n + 1)
    hi_idx = np.searchsorted(cg, ks, side="left")
    lo, hi = wittrick_williams_bisect(count, ks, grid[hi_idx - 1], grid[hi_idx], rtol=rt)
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
    """Mode shapes, cable energy shares and labels at the converged frequencies."""
    dof, m = robot.dof, robot.m
    f = omega / (2 * np.pi)
    mult = _multiplicity(f, 10 * rtol)
    mass = mass_matrix(robot, statics)
    g = _lever_matrices(robot, statics)
    kr = core.undamped(omega, fe=fe).reshape(-1, dof, dof)
    j0_lo, _ = core.counts(lo, fe=fe)
    j0_hi, _ = core.counts(hi, fe=fe)
    h = 1e-6
    blocks_p = core.cable_blocks(omega * (1 + h), fe=fe).reshape(-1, m, 3, 3)
    blocks_m = core.cable_blocks(omega * (1 - h), fe=fe).reshape(-1, m, 3, 3)
    dkdw2 = (blocks_p - blocks_m) / ((omega**2 * 4 * h)[:, None, None, None])
    shapes = np.zeros((omega.size, dof))
    share = np.zeros(omega.size)
    labels: list[str] = []
    k = 0
    while k < omega.size:
        g_size = int(mult[k])
        lam, vec = np.linalg.eigh(kr[k])
        order = list(np.argsort(np.abs(lam))[:g_size])
        for j in range(g_size):
            i = k + j
            if j >= len(order) or j0_hi[i] > j0_lo[i]:
                # More coincident modes than platform DOF, or a cable's clamped frequency: the
                # platform is at rest, a cable mode.
                shapes[i] = 0.0
                share[i] = 1.0
                labels.append("cable")
                continue
            phi = vec[:, order[j]]
            phi = phi / np.sqrt(phi @ mass @ phi)
            d_b = np.einsum("mij,j->mi", g, phi)
            e_cable = -np.einsum("mi,mij,mj->", d_b, dkdw2[i], d_b)
            e_plat = 1.0
            shapes[i] = phi
            share[i] = e_cable / (e_cable + e_plat)
            labels.append("cable" if share[i] > 0.5 else "platform")
        k += g_size
    # A mode whose platform moves but that lies next to a cable pole (J0 jumps within 1e-6,
    # outside the converged bracket): the DSM is near-singular and near-infinite there, so its
    # shape and label are ill-conditioned.
    near = 1e-6
    j0_a, _ = core.counts(omega * (1 - near), fe=fe)
    j0_b, _ = core.counts(omega * (1 + near), fe=fe)
    close = (j0_b > j0_a) & (j0_hi == j0_lo)
    if close.any():
        warnings.warn(
            f"natural frequencies {np.round(f[close], 6).tolist()} Hz lie within {near:g} of a "
            "cable's clamped frequency: their mode shapes and labels are ill-conditioned",
            ModelValidityWarning,
            stacklevel=3,
        )
    return Modes(
        frequencies=f,
        multiplicity=mult,
        mode_shapes=shapes,
        cable_displacements=np.einsum("mij,kj->kmi", g, shapes),
        labels=labels,
        cable_energy_share=share,
        method=method,
        counts_at_fmax=n_top,
    )
