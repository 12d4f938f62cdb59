"""The robot dynamic stiffness matrix and its Wittrick–Williams search, written in NumPy.

The dynamics of docs/dynamics.md (Yuan, Courteille & Deblaise 2015) written directly, for
``tests/test_oracles.py`` and ``benches/bench_python.py``: the clamped cable DSM of Starossek
(1991) on Irvine & Caughey's (1974) linear theory, the robot DSM of docs/dynamics.md#robot-dsm,
the Wittrick–Williams counts (Wittrick & Williams 1971; docs/dynamics.md#wittrick-williams) and
a bisection search for the natural frequencies. cdpr_fast supplies only the inputs (a robot's
arrays and a catenary statics result's pose, forces and unstrained lengths), never its DSM.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from cdpr_fast.robot import Robot
    from cdpr_fast.statics import StaticsResult

FloatArray = npt.NDArray[np.float64]

DSM_STATIC_OMEGA_BAR = 1e-6
"""Below this ``|ω̄|`` [-] the cable DSM takes its static limit ``diag((EA/L_e)/(1 + λ²/12), T/l,
T/l)`` (the formulas as written are 0/0 at ω̄ = 0)."""

WW_MAX_HALVINGS = 200
"""Most doublings of the search band's top, and most halvings of the brackets."""


def skew(v: FloatArray) -> FloatArray:
    """Cross-product matrices ``[v]×`` (``[v]× u = v × u``).

    Parameters
    ----------
    v : numpy.ndarray, shape (..., 3)

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
    """
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    o = np.zeros_like(x)
    rows = [np.stack(r, axis=-1) for r in ((o, -z, y), (z, o, -x), (-y, x, o))]
    return np.stack(rows, axis=-2)


def rotation_matrix(phi: FloatArray) -> FloatArray:
    """Rotation matrix of a rotation vector (Rodrigues' formula).

    Parameters
    ----------
    phi : numpy.ndarray, shape (3,)
        Rotation vector [rad] (axis times angle, docs/conventions.md#poses-and-the-rotation-vector).

    Returns
    -------
    numpy.ndarray, shape (3, 3)
    """
    angle = float(np.linalg.norm(phi))
    if angle < 1e-12:
        return np.eye(3) + skew(phi)
    k = skew(phi / angle)
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


class NumpyDsm:
    """Undamped robot dynamic stiffness and its Wittrick–Williams counts, in NumPy.

    The per-cable parameters of docs/dynamics.md#chord-frame-parameters from a catenary statics
    result (``T = e_c · (F_B − (w L0 / 2) e_z)`` with ``F_B = −statics.forces[i]``,
    ``q = w cos θ``, ``L_e = l (1 + 8 (d/l)²)``, ``λ² = (q l/T)² EA l/(T L_e)``,
    ``ω̄ = ω l √(ρ/T)``); the undamped 3×3 clamped cable DSM of Starossek (1991) in the chord
    frame (docs/dynamics.md#dsm-at-b), its static limit for ``|ω̄| < DSM_STATIC_OMEGA_BAR``; the
    robot DSM of docs/dynamics.md#robot-dsm, ``Σ Gᵢᵀ R_c K_B R_cᵀ Gᵢ + K_geo − ω² M_p`` with
    ``K_geo = −Σ [fᵢ]×[rᵢ]× − [f_g]×[c]×`` (forces on the platform, weight at the COM lever
    ``c = R c_p``) and ``M_p`` about the reference point (docs/dynamics.md#platform-mass-matrix);
    the Sturm count as the number of negative eigenvalues (``np.linalg.eigvalsh``) and the
    clamped-cable counts ``J0`` of docs/dynamics.md#wittrick-williams. Everything is vectorised
    over frequencies and cables. The DSM's formulas are evaluated as written (not through the
    core's entire functions), so they lose accuracy ~1/distance near a clamped pole. A rigid
    (6 DOF) platform only; an external wrench of the statics result is taken at the reference
    point (no geometric term).

    Parameters
    ----------
    robot : cdpr_fast.robot.Robot
        A rigid-platform robot (only its data is read).
    statics : cdpr_fast.statics.StaticsResult
        A catenary statics solution of ``robot`` (only its pose, forces, unstrained lengths and
        added mass are read).

    Attributes
    ----------
    tension : numpy.ndarray, shape (m,)
        Chord tension ``T`` at mid-arc [N].
    chord : numpy.ndarray, shape (m,)
        Chord length ``l`` [m].
    effective_length : numpy.ndarray, shape (m,)
        ``L_e`` [m].
    lambda2 : numpy.ndarray, shape (m,)
        Irvine's parameter ``λ²`` [-].
    mass : numpy.ndarray, shape (6, 6)
        Platform mass matrix ``M_p`` about the reference point [kg, kg m, kg m²].
    k_geo : numpy.ndarray, shape (6, 6)
        Geometric stiffness of the cable forces and the weight [N m].
    """

    def __init__(self, robot: Robot, statics: StaticsResult) -> None:
        if robot.dof != 6:
            raise ValueError("NumpyDsm handles rigid (6 DOF) platforms only")
        rot = rotation_matrix(np.asarray(statics.pose.rotation, dtype=float))
        lever = np.asarray(robot.attachments, dtype=float) @ rot.T
        chord = np.asarray(statics.pose.position, dtype=float) + lever
        chord = chord - np.asarray(robot.exit_points, dtype=float)
        length = np.linalg.norm(chord, axis=1)
        e_c = chord / length[:, None]
        e_z = np.array([0.0, 0.0, 1.0])
        normal = e_z - e_c[:, 2:3] * e_c  # upward normal in the vertical plane
        vertical = np.linalg.norm(normal, axis=1) < 1e-12  # any normal will do (q = 0)
        normal[vertical] = np.array([1.0, 0.0, 0.0]) - e_c[vertical, :1] * e_c[vertical]
        e_n = normal / np.linalg.norm(normal, axis=1)[:, None]
        e_v = np.cross(e_c, e_n)
        w = np.asarray(robot.weight_per_length, dtype=float)
        l0 = np.asarray(statics.unstrained_lengths, dtype=float)
        ea = np.asarray(robot.axial_stiffness, dtype=float)
        f_b = -np.asarray(statics.forces, dtype=float)
        tension = np.einsum("ij,ij->i", e_c, f_b - (0.5 * w * l0)[:, None] * e_z)
        q = w * np.hypot(e_c[:, 0], e_c[:, 1])
        sag = q * length**2 / (8.0 * tension)
        self.effective_length = length * (1.0 + 8.0 * (sag / length) ** 2)
        self.ql_over_t = q * length / tension
        self.lambda2 = self.ql_over_t**2 * ea * length / (tension * self.effective_length)
        self.tension = tension
        self.chord = length
        self.ea_over_le = ea / self.effective_length
        self.t_over_l = tension / length
        self.wbar_per_omega = length * np.sqrt(np.asarray(robot.linear_density) / tension)
        frame = np.stack([e_c, e_n, e_v], axis=-1)  # R_c, columns e_c, e_n, e_v
        g = np.zeros((robot.m, 3, 6))
        g[:, :, :3] = np.eye(3)
        g[:, :, 3:] = -skew(lever)
        self.chord_g = np.swapaxes(frame, 1, 2) @ g  # R_cᵀ Gᵢ, (m, 3, 6)
        self.chord_g_t = np.swapaxes(self.chord_g, 1, 2).copy()
        mass = float(robot.platform.mass + statics.added_mass)
        com = rot @ np.asarray(robot.platform.center_of_mass, dtype=float)
        f_g = np.array([0.0, 0.0, -mass * float(robot.gravity)])
        forces = np.asarray(statics.forces, dtype=float)
        self.k_geo = np.zeros((6, 6))
        self.k_geo[3:, 3:] = -np.einsum("iab,ibc->ac", skew(forces), skew(lever))
        self.k_geo[3:, 3:] -= skew(f_g) @ skew(com)
        c_x = skew(com)
        i_g = rot @ np.asarray(robot.platform.inertia, dtype=float) @ rot.T
        self.mass = np.block(
            [[mass * np.eye(3), -mass * c_x], [mass * c_x, i_g - mass * c_x @ c_x]]
        )

    def omega_bar(self, omega: FloatArray) -> FloatArray:
        """Dimensionless frequencies ``ω̄ = ω l √(ρ/T)`` [-].

        Parameters
        ----------
        omega : numpy.ndarray, shape (n,)
            Circular frequencies [rad/s].

        Returns
        -------
        numpy.ndarray, shape (n, m)
        """
        return np.asarray(omega, dtype=float)[:, None] * self.wbar_per_omega

    def cable_blocks(self, omega: FloatArray) -> FloatArray:
        """Clamped cable DSMs ``K_B`` at B in the chord frame ``(e_c, e_n, e_v)`` [N/m].

        Parameters
        ----------
        omega : numpy.ndarray, shape (n,)
            Circular frequencies [rad/s].

        Returns
        -------
        numpy.ndarray, shape (n, m, 3, 3)
            Infinite or NaN at a clamped pole.
        """
        wb = self.omega_bar(omega)
        lam2 = self.lambda2
        with np.errstate(divide="ignore", invalid="ignore"):
            s, c = np.sin(0.5 * wb), np.cos(0.5 * wb)
            delta_s = wb**3 * c + lam2 * (2.0 * s - wb * c)
            k_a = self.ea_over_le * wb**3 * c / delta_s
            k_ap = self.ea_over_le * self.ql_over_t * wb**2 * (wb * c - 2.0 * s) / (2.0 * delta_s)
            num = wb**3 * np.cos(wb) + lam2 * ((1.0 + 0.25 * wb**2) * np.sin(wb) - wb)
            k_ww = self.t_over_l * wb * num / (2.0 * s * delta_s)
            k_vv = self.t_over_l * wb / np.tan(wb)
        static = np.abs(wb) < DSM_STATIC_OMEGA_BAR
        kb = np.zeros((*wb.shape, 3, 3))
        kb[..., 0, 0] = np.where(static, self.ea_over_le / (1.0 + lam2 / 12.0), k_a)
        kb[..., 0, 1] = kb[..., 1, 0] = np.where(static, 0.0, k_ap)
        kb[..., 1, 1] = np.where(static, self.t_over_l, k_ww)
        kb[..., 2, 2] = np.where(static, self.t_over_l, k_vv)
        return kb

    def undamped(self, omega: FloatArray) -> FloatArray:
        """Undamped robot DSM ``K_R(ω)`` [N/m, N, N m].

        Parameters
        ----------
        omega : numpy.ndarray, shape (n,)
            Circular frequencies [rad/s].

        Returns
        -------
        numpy.ndarray, shape (n, 6, 6)
        """
        omega = np.asarray(omega, dtype=float)
        cables = (self.chord_g_t @ self.cable_blocks(omega) @ self.chord_g).sum(axis=1)
        return cables + self.k_geo - (omega**2)[:, None, None] * self.mass

    def sturm(self, omega: FloatArray) -> npt.NDArray[np.int64]:
        """Sturm count ``s{K_R(ω)}``: negative eigenvalues of the symmetrised ``K_R(ω)``.

        Parameters
        ----------
        omega : numpy.ndarray, shape (n,)
            Circular frequencies [rad/s].

        Returns
        -------
        numpy.ndarray of int, shape (n,)
        """
        k = self.undamped(omega)
        lam = np.linalg.eigvalsh(0.5 * (k + np.swapaxes(k, 1, 2)))
        return np.count_nonzero(lam < 0.0, axis=1)

    def j0(self, omega: FloatArray) -> npt.NDArray[np.int64]:
        """``Σᵢ J0ᵢ(ω)``: natural frequencies of the clamped cables below ω.

        Per cable ``⌊ω̄/2π⌋`` in-plane antisymmetric, ``⌊ω̄/π⌋`` out-of-plane and the in-plane
        symmetric modes from the sign of ``tan β − β + 4β³/λ²`` (``β = ω̄/2``),
        docs/dynamics.md#wittrick-williams.

        Parameters
        ----------
        omega : numpy.ndarray, shape (n,)
            Circular frequencies [rad/s].

        Returns
        -------
        numpy.ndarray of int, shape (n,)
        """
        wb = self.omega_bar(omega)
        beta = 0.5 * wb
        n0 = np.floor((beta + 0.5 * np.pi) / np.pi)
        with np.errstate(divide="ignore", invalid="ignore"):
            f = np.tan(beta) - beta + 4.0 * beta**3 / self.lambda2
        sym = np.where(self.lambda2 == 0.0, n0, n0 - 1.0 + (f > 0.0))
        sym = np.where(beta <= 0.5 * np.pi, 0.0, sym)
        total = np.floor(wb / (2.0 * np.pi)) + np.floor(wb / np.pi) + sym
        return total.sum(axis=1).astype(np.int64)

    def counts(self, omega: FloatArray) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
        """Both parts of the Wittrick–Williams count ``J(ω) = Σ J0ᵢ(ω) + s{K_R(ω)}``.

        Parameters
        ----------
        omega : numpy.ndarray, shape (n,)
            Circular frequencies [rad/s].

        Returns
        -------
        j0, sturm : numpy.ndarray of int, shape (n,)
            :meth:`j0` and :meth:`sturm`.
        """
        return self.j0(omega), self.sturm(omega)

    def natural_frequencies(self, n_modes: int, rtol: float) -> FloatArray:
        """The lowest natural frequencies by :func:`wittrick_williams` on :meth:`counts`.

        Parameters
        ----------
        n_modes : int
            How many.
        rtol : float
            Relative width of the final brackets [-].

        Returns
        -------
        numpy.ndarray, shape (n_modes,)
            Frequencies [Hz], ascending, repeated by multiplicity.
        """
        omega = wittrick_williams(
            lambda w: np.add(*self.counts(w)),
            self.undamped(np.zeros(1))[0],
            self.mass,
            n_modes,
            rtol,
        )
        return omega / (2.0 * np.pi)


def wittrick_williams(
    count: Callable[[FloatArray], npt.NDArray[np.int64]],
    k_static: FloatArray,
    mass: FloatArray,
    n_modes: int,
    rtol: float,
) -> FloatArray:
    """The first ``n_modes`` natural circular frequencies by Wittrick–Williams bisection.

    The bracket's top starts at the largest frequency of the static stiffness with the
    platform mass and doubles until ``J(ω_top) >= n_modes``; a grid of ``max(64, 8 n) + 1``
    frequencies over ``[0, ω_top]`` brackets every mode, and all brackets are then halved
    together (one batched count per halving) until ``hi − lo <= rtol · hi``.

    Parameters
    ----------
    count : callable
        ``J(ω)`` at an array of circular frequencies [rad/s].
    k_static : numpy.ndarray, shape (dof, dof)
        ``K_R(0)`` [N/m, N, N m].
    mass : numpy.ndarray, shape (dof, dof)
        ``M_p`` [kg, kg m, kg m²].
    n_modes : int
        How many modes.
    rtol : float
        Relative width of the final brackets [-].

    Returns
    -------
    numpy.ndarray, shape (n_modes,)
        Bracket midpoints [rad/s].

    Raises
    ------
    RuntimeError
        ``J(0) != 0`` (an unstable equilibrium), or the band's top never reached ``n_modes``.
    """
    if int(count(np.zeros(1))[0]) != 0:
        raise RuntimeError("unstable equilibrium: J(0) != 0")
    inv_chol = np.linalg.inv(np.linalg.cholesky(mass))
    lam = np.linalg.eigvalsh(inv_chol @ (0.5 * (k_static + k_static.T)) @ inv_chol.T)
    w_top = math.sqrt(max(float(lam.max()), 1e-12))
    for _ in range(WW_MAX_HALVINGS):
        if int(count(np.array([w_top]))[0]) >= n_modes:
            break
        w_top *= 2.0
    else:
        raise RuntimeError(f"J(ω) stays below {n_modes} up to ω = {w_top:.3g} rad/s")
    grid = np.linspace(0.0, w_top, max(64, 8 * n_modes) + 1)
    on_grid = np.maximum.accumulate(count(grid))
    ks = np.arange(1, n_modes + 1)
    upper = np.searchsorted(on_grid, ks, side="left")
    lo, hi = grid[upper - 1], grid[upper]
    for _ in range(WW_MAX_HALVINGS):
        active = np.flatnonzero(hi - lo > rtol * hi)
        if active.size == 0:
            break
        mid = 0.5 * (lo[active] + hi[active])
        above = count(mid) >= ks[active]
        hi[active[above]] = mid[above]
        lo[active[~above]] = mid[~above]
    return 0.5 * (lo + hi)
