"""The first platform mode of every pose of a sweep, and the cable modes around it.

A workspace sweep keeps each pose's robot DSM on the Rust side (``SweepCore``). This module
walks up the natural frequencies of all the poses of a chunk at once, one mode number per round:
each round brackets the next mode of every pose still searching with the Wittrick–Williams count
(exact at every trial frequency, so no mode is missed or taken twice), bisects the brackets
together, and computes the platform share of the modes found (the null vector of ``K_R`` at the
root and the cables' kinetic energy, as :func:`cdpr_fast.dynamics.natural_frequencies` does;
docs/dynamics.md#platform-modes). A pose is done when its mode has a platform share above the
threshold and the modes within ``±band`` of it are known, or when the completeness bound
shows that no mode above can be a platform mode (then its first platform frequency is ``inf``).
Every mode found is the one of the same number of a plain search, to the same tolerance.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .dynamics import (
    CABLE_BAND,
    COMPLETENESS_MARGIN,
    PLATFORM_THRESHOLD,
    bracketed_roots,
    cable_energy,
    lever_matrices,
    null_vectors,
)
from .errors import STATUS_DEGENERATE, STATUS_NOT_CONVERGED, STATUS_OK

__all__ = ["MAX_SEARCH_MODES", "first_platform_modes"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

MAX_SEARCH_MODES = 4000
"""Modes per pose the search walks through at most before it gives up (status not converged)."""
_GROWTH = 1.5
"""Factor by which a bracket's top grows until it holds the next mode."""
_MAX_GROWTH = 200
"""Growth steps at most per mode (1.5²⁰⁰ ≈ 1e35: no mode)."""
_SCREEN_RTOL = 1e-6
"""Tolerance of the first pass over each mode: enough for its platform share (the modes that
may be platform modes, within :data:`_SCREEN_MARGIN` of the threshold, are refined to the full
tolerance and their shares computed again)."""
_SCREEN_MARGIN = 0.05
_BOUND_EVERY = 8
"""Rounds between evaluations of the completeness bound (a batched 6×6 eigenvalue problem)."""


def _crossing_eigenvalue(
    core: Any, items: IntArray, index: IntArray
) -> Callable[[FloatArray, NDArray[np.intp]], FloatArray]:
    """The ``index``-th smallest eigenvalue of ``K_R(ω)`` of the poses ``items[entries]``.

    In a bracket holding one natural frequency and no cable pole, with ``index`` the number of
    negative eigenvalues of ``K_R`` at its bottom, this eigenvalue is continuous, decreasing
    (``∂K_R/∂ω²`` is negative definite) and changes sign once, at the natural frequency, with a
    slope of minus the mode's modal mass: the function :func:`bracketed_roots` converges on.
    """

    def eigenvalue(w: FloatArray, entries: NDArray[np.intp]) -> FloatArray:
        return np.asarray(core.eigenvalues(items[entries], np.ascontiguousarray(w), index[entries]))

    return eigenvalue


def _narrow(
    core: Any,
    items: IntArray,
    index: IntArray,
    lo: FloatArray,
    hi: FloatArray,
    sel: NDArray[np.intp],
    rtol: float,
) -> None:
    """Narrow the isolated brackets ``sel`` of poses ``items`` in place, to ``rtol``."""
    if sel.size:
        f = _crossing_eigenvalue(core, items[sel], index[sel])
        lo[sel], hi[sel] = bracketed_roots(f, lo[sel], hi[sel], rtol=rtol)


def first_platform_modes(
    core: Any,
    omega_start: FloatArray,
    ok: NDArray[np.bool_],
    *,
    rtol: float,
    threshold: float = PLATFORM_THRESHOLD,
    band: float = CABLE_BAND,
    max_modes: int = MAX_SEARCH_MODES,
) -> tuple[FloatArray, FloatArray, NDArray[np.int32], list[str]]:
    """First platform mode of each pose ``ok`` of a sweep, and the cable modes near it.

    Parameters
    ----------
    core : cdpr_fast._core.SweepCore
        The sweep, with a DSM at every pose ``ok``.
    omega_start : numpy.ndarray, shape (n,)
        A first trial frequency per pose [rad/s], > 0 where ``ok`` (the sag-static one).
    ok : numpy.ndarray of bool, shape (n,)
        The poses to search.
    rtol : float
        Relative tolerance of every frequency (bisection width).
    threshold : float, optional
        Platform share above which a mode is a platform mode.
    band : float, optional
        Relative half-width of the band of the cable modes counted around it.
    max_modes : int, optional
        Modes per pose searched at most.

    Returns
    -------
    omega : numpy.ndarray, shape (n,)
        The first platform frequency [rad/s]; ``inf`` where no mode can be a platform mode (the
        completeness bound fell below the threshold first); NaN where not searched or failed.
    near : numpy.ndarray, shape (n,)
        The number of modes with a platform share at most ``threshold`` within
        ``|f − f_p| <= band f_p``; 0 where ``omega`` is ``inf``, NaN where it is NaN.
    status : numpy.ndarray of int32, shape (n,)
        Non-zero for an unstable equilibrium (degenerate) or a search that reached
        ``max_modes`` (not converged).
    messages : list of str
        Why each failed pose failed ("" elsewhere).
    """
    n = omega_start.size
    omega = np.full(n, np.nan)
    near = np.full(n, np.nan)
    status = np.zeros(n, np.int32)
    messages = [""] * n
    items = np.flatnonzero(ok).astype(np.int64)
    k = items.size
    if k == 0:
        return omega, near, status, messages

    def count(w: FloatArray, e: NDArray[np.intp]) -> tuple[IntArray, IntArray]:
        j0, s = core.counts(items[e], np.ascontiguousarray(w))
        return np.asarray(j0), np.asarray(j0 + s)

    every = np.arange(k)
    lo_j0, lo_c = count(np.zeros(k), every)
    unstable = lo_c != 0
    for i in items[unstable]:
        status[i] = STATUS_DEGENERATE
        messages[i] = (
            "platform frequency: unstable equilibrium: the robot DSM is indefinite at zero "
            "frequency"
        )
    mass, levers = core.platform(items)
    dof = mass.shape[1]
    g = lever_matrices(np.asarray(levers), dof)
    chol = np.linalg.cholesky(mass)
    cum = np.zeros((k, dof, dof))  # Σ Lᵀψψᵀ L of the modes found
    lo = np.zeros(k)
    up = np.asarray(omega_start, dtype=np.float64)[items].copy()
    up_j0, up_c = count(up, every)
    j = np.ones(k, np.int64)  # the mode number sought
    prev = np.full(k, -np.inf)  # the previous mode's frequency [rad/s]
    pos = np.zeros(k, np.int64)  # place of the mode in its group of coincident ones
    hist_w = np.full((k, 16), np.nan)  # every mode found: frequency, platform share
    hist_s = np.full((k, 16), np.nan)
    found = np.full(k, np.nan)  # platform frequency [rad/s]
    top = np.zeros(k, np.int64)  # modes up to (1 + band) f_p: the last one to look at
    active = ~unstable
    rounds = 0

    m = g.shape[1]

    def platform_share(
        e: NDArray[np.intp], root: FloatArray, place: IntArray
    ) -> tuple[FloatArray, FloatArray]:
        """Platform share and ``ψ = φ √share`` of the modes at ``root`` of the entries ``e``."""
        if e.size == 0:
            return np.zeros(0), np.zeros((0, dof))
        kr = np.asarray(core.undamped(items[e], np.ascontiguousarray(root)))
        phi = null_vectors(kr.reshape(-1, dof, dof), place, mass[e])

        def j0_of(w: FloatArray, sel: NDArray[np.intp]) -> IntArray:
            return count(w, e[sel])[0]

        def blocks_of(w: FloatArray, sel: NDArray[np.intp]) -> FloatArray:
            out = core.cable_blocks(items[e[sel]], np.ascontiguousarray(w))
            return np.asarray(out).reshape(-1, m, 3, 3)

        e_c, _, _ = cable_energy(j0_of, blocks_of, root, g[e], phi)
        share = 1.0 / (1.0 + e_c)
        return share, phi * np.sqrt(share)[:, None]

    def fail(e: NDArray[np.intp], why: str) -> None:
        for i in e:
            status[items[i]] = STATUS_NOT_CONVERGED
            messages[items[i]] = "platform frequency: " + why
        active[e] = False

    screen = max(rtol, _SCREEN_RTOL)
    while active.any():
        a = np.flatnonzero(active)
        # Bracket the j-th mode: [lo, up] with count(lo) < j <= count(up).
        grow = a[up_c[a] < j[a]]
        for _ in range(_MAX_GROWTH):
            if grow.size == 0:
                break
            lo[grow], lo_j0[grow], lo_c[grow] = up[grow], up_j0[grow], up_c[grow]
            up[grow] *= _GROWTH
            up_j0[grow], up_c[grow] = count(up[grow], grow)
            grow = grow[up_c[grow] < j[grow]]
        if grow.size:
            fail(grow, f"no mode found below {_GROWTH:g}^{_MAX_GROWTH} x the start frequency")
            a = np.flatnonzero(active)
        # Bisect, keeping the lowest probe that already holds the next mode as its bracket top.
        hi, hi_j0, hi_c = up[a].copy(), up_j0[a].copy(), up_c[a].copy()
        nxt, nxt_j0, nxt_c = up[a].copy(), up_j0[a].copy(), up_c[a].copy()
        lo_a, lo_a_j0, lo_a_c = lo[a].copy(), lo_j0[a].copy(), lo_c[a].copy()
        ja = j[a]
        while True:
            # A bracket holding one mode and no cable pole goes to the regula falsi below.
            isolated = (hi_c - lo_a_c == 1) & (hi_j0 == lo_a_j0)
            wide = np.flatnonzero(((hi - lo_a) > rtol * hi) & ~isolated)
            if wide.size == 0:
                break
            mid = 0.5 * (lo_a[wide] + hi[wide])
            mj0, mc = count(mid, a[wide])
            above = mc >= ja[wide]
            u = wide[above]
            hi[u], hi_j0[u], hi_c[u] = mid[above], mj0[above], mc[above]
            beyond = u[mc[above] > ja[u]]
            nxt[beyond], nxt_j0[beyond], nxt_c[beyond] = hi[beyond], hi_j0[beyond], hi_c[beyond]
            d = wide[~above]
            lo_a[d], lo_a_j0[d], lo_a_c[d] = mid[~above], mj0[~above], mc[~above]
        # Isolated brackets: regula falsi steps to the screening tolerance first.
        fine = np.flatnonzero((hi - lo_a) > screen * hi)
        index = lo_a_c - lo_a_j0  # negative eigenvalues of K_R at the bracket's bottom
        _narrow(core, items[a], index, lo_a, hi, fine, screen)
        root = 0.5 * (lo_a + hi)
        # Platform share of the mode (docs/dynamics.md#mode-shapes-and-labels).
        same = root <= prev[a] * (1 + 10 * rtol)
        pos[a] = np.where(same, pos[a] + 1, 0)
        share = np.zeros(a.size)
        psi = np.zeros((a.size, dof))
        moving = (pos[a] < dof) & (hi_j0 == lo_a_j0)
        sel = np.flatnonzero(moving)
        share[sel], psi[sel] = platform_share(a[sel], root[sel], pos[a[sel]])
        # Modes that may be platform modes: to the full tolerance, and their shares again.
        again = np.flatnonzero(
            moving & (share > threshold - _SCREEN_MARGIN) & ((hi - lo_a) > rtol * hi)
        )
        if again.size:
            _narrow(core, items[a], index, lo_a, hi, again, rtol)
            root[again] = 0.5 * (lo_a[again] + hi[again])
            share[again], psi[again] = platform_share(a[again], root[again], pos[a[again]])
        prev[a] = root
        # Record the mode.
        col = ja - 1
        if int(col.max()) >= hist_w.shape[1]:
            width = max(2 * hist_w.shape[1], int(col.max()) + 1)
            hist_w = np.pad(hist_w, ((0, 0), (0, width - hist_w.shape[1])), constant_values=np.nan)
            hist_s = np.pad(hist_s, ((0, 0), (0, width - hist_s.shape[1])), constant_values=np.nan)
        hist_w[a, col], hist_s[a, col] = root, share
        seeking = np.isnan(found[a])
        u_l = np.einsum("kij,ki->kj", chol[a], psi)  # Lᵀψ
        cum[a] += u_l[:, :, None] * u_l[:, None, :]
        # A first platform mode: the modes to look at run up to (1 + band) f_p.
        hit = np.flatnonzero(seeking & (share > threshold))
        if hit.size:
            e = a[hit]
            found[e] = root[hit]
            top[e] = count(root[hit] * (1 + band), e)[1]
        # The next mode: bracket [hi or lo, the lowest probe holding it].
        single = hi_c == ja  # the top of the bracket holds this mode only
        lo[a] = np.where(single, hi, lo_a)
        lo_j0[a] = np.where(single, hi_j0, lo_a_j0)
        lo_c[a] = np.where(single, hi_c, lo_a_c)
        up[a], up_j0[a], up_c[a] = nxt, nxt_j0, nxt_c
        j[a] += 1
        done = a[~np.isnan(found[a]) & (j[a] > top[a])]
        active[done] = False
        rounds += 1
        left = np.flatnonzero(active & np.isnan(found))
        if left.size and rounds % _BOUND_EVERY == 0:
            # R = I − Σ uuᵀ, u = Lᵀψ: no mode above has a platform share over λ_max(R).
            resid = np.eye(dof) - cum[left]
            bound = np.linalg.eigvalsh(resid)[:, -1]
            none = left[bound <= threshold - COMPLETENESS_MARGIN]
            found[none] = np.inf
            active[none] = False
        over = np.flatnonzero(active & (j > max_modes))
        if over.size:
            fail(
                over,
                f"the first {max_modes} modes hold no mode with a platform share above "
                f"{threshold:g}, and the modes above could still",
            )
    for i in np.flatnonzero(~unstable & (status[items] == STATUS_OK)):
        fp = found[i]
        omega[items[i]] = fp
        if np.isinf(fp):
            near[items[i]] = 0.0
            continue
        w, s = hist_w[i], hist_s[i]
        in_band = np.isfinite(w) & (np.abs(w - fp) <= band * fp) & (s <= threshold)
        near[items[i]] = float(np.count_nonzero(in_band))
    return omega, near, status, messages
