"""A whole-robot lumped-mass finite-element model assembled in NumPy, and rigid-body truths.

Independent of the core's DSM, FE chain, mass matrix, ``G_i`` and ``K_geo`` assembly: only the
*inputs* come from cdpr_fast (the robot's arrays, a catenary statics result's pose, forces at B,
unstrained lengths, and the static catenary profile of :func:`cdpr_fast.catenary.profile_between`
on which the nodes sit). The model is the textbook one of docs/dynamics.md#fe-chain: each cable a
chain of ``n`` straight elements at equal unstrained lengths ``l0_e = L0/n``, element tangent
stiffness ``(EA/l0_e) n nᵀ + (T_e/l_e)(I − n nᵀ)``, masses ``ρ l0_e`` lumped at the nodes (half
at B), node A clamped; node B moves with the rigid platform, ``δB = δp + δθ × r`` with
``r = R b`` the world lever. The platform's mass matrix is the kinetic energy of a rigid body
(:func:`rigid_mass_matrix`) and its geometric stiffness the Hessian of the potential of the
constant forces at their levers (:func:`lever_geometric_stiffness`), both derived here from
first principles rather than copied from the core's formulas.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
import scipy.linalg
from scipy.spatial.transform import Rotation

if TYPE_CHECKING:
    from cdpr_fast.robot import Robot
    from cdpr_fast.statics import StaticsResult

FloatArray = npt.NDArray[np.float64]


def cross_matrix(v: FloatArray) -> FloatArray:
    """``[v]×`` of one 3-vector, written out (``[v]× u = v × u``)."""
    x, y, z = (float(c) for c in v)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def point_mass_matrix(masses: FloatArray, points: FloatArray) -> FloatArray:
    """6×6 mass matrix of point masses rigidly carried by the platform, about the reference point.

    The kinetic energy ``½ Σ_k m_k |δp + δθ × r_k|²`` (``r_k`` the world lever of mass k from
    the reference point) is ``½ qᵀ M q`` with ``δp + δθ × r_k = [I, −[r_k]×] q``; so
    ``M = Σ_k m_k Aᵀ A``, ``A = [I, −[r_k]×]``, summed mass by mass.
    """
    out = np.zeros((6, 6))
    for m_k, r_k in zip(masses, points, strict=True):
        a = np.hstack([np.eye(3), -cross_matrix(r_k)])
        out += float(m_k) * a.T @ a
    return out


def rigid_mass_matrix(mass: float, com: FloatArray, inertia_g: FloatArray) -> FloatArray:
    """Mass matrix of a rigid body from its kinetic energy, ``½ m |v_G|² + ½ δθᵀ I_G δθ``.

    ``v_G = δp + δθ × c`` (``c`` the world lever of the centre of mass, ``I_G`` its inertia in
    world axes): ``M = m Aᵀ A + [[0, 0], [0, I_G]]`` with ``A = [I, −[c]×]``.
    """
    out = point_mass_matrix(np.array([mass]), np.asarray(com, dtype=float)[None, :])
    out[3:, 3:] += np.asarray(inertia_g, dtype=float)
    return out


def lever_geometric_stiffness(force: FloatArray, lever: FloatArray) -> FloatArray:
    """Rotational stiffness of a constant force applied at a lever, at an equilibrium.

    The potential of a constant force f at the body point ``r(θ) = exp([θ]×) r`` is
    ``V = −f · r(θ)``; with ``exp([θ]×) r = r + θ × r + ½ θ × (θ × r) + O(θ³)`` and
    ``f · (θ × (θ × r)) = (f·θ)(r·θ) − (f·r)|θ|²`` its Hessian in θ is
    ``(f·r) I − ½ (f rᵀ + r fᵀ)`` (symmetric by construction; at an equilibrium the sum over
    all forces is the geometric stiffness in any rotation coordinates with the same first order).
    """
    f = np.asarray(force, dtype=float)
    r = np.asarray(lever, dtype=float)
    return float(f @ r) * np.eye(3) - 0.5 * (np.outer(f, r) + np.outer(r, f))


@dataclass(frozen=True)
class WholeRobotFe:
    """Global stiffness and mass of the whole robot, platform DOF first.

    Attributes
    ----------
    stiffness, mass : numpy.ndarray, shape (n_dof, n_dof)
        ``K`` [N/m, N, N m] and ``M`` [kg, kg m, kg m²]; ``n_dof = dof + 3 m (n − 1)``.
    platform_mass : numpy.ndarray, shape (dof, dof)
        The rigid platform's own mass matrix (without the cables' lumps at B).
    dof : int
        Platform DOF (6 rigid, 3 point).
    cable_slices : list of slice
        Each cable's interior-node DOF in the global vector.
    """

    stiffness: FloatArray
    mass: FloatArray
    platform_mass: FloatArray
    dof: int
    cable_slices: list[slice]

    def eig(self) -> tuple[FloatArray, FloatArray]:
        """Natural frequencies [Hz] (ascending) and mass-normalised eigenvectors (columns)."""
        lam, vec = scipy.linalg.eigh(self.stiffness, self.mass)
        return np.sqrt(np.clip(lam, 0.0, None)) / (2.0 * np.pi), vec

    def count_below(self, f_hz: FloatArray) -> npt.NDArray[np.int64]:
        """Natural frequencies of this model below each ``f_hz`` (by dense eigenvalues)."""
        f, _ = self.eig()
        return np.searchsorted(f, np.asarray(f_hz, dtype=float)).astype(np.int64)

    def platform_share(self, vec: FloatArray) -> FloatArray:
        """Share of each mode's kinetic energy in the rigid platform (not the cable lumps)."""
        q = vec[: self.dof]
        plat = np.einsum("ik,ij,jk->k", q, self.platform_mass, q)
        total = np.einsum("ik,ij,jk->k", vec, self.mass, vec)
        return plat / total


def whole_robot_fe(
    robot: Robot, statics: StaticsResult, n_elements: int, profile_between
) -> WholeRobotFe:
    """Assemble :class:`WholeRobotFe` for a catenary statics solution.

    Parameters
    ----------
    robot : cdpr_fast.robot.Robot
    statics : cdpr_fast.statics.StaticsResult
        Catenary solution (pose, ``forces``, ``fx``, ``fz``, ``unstrained_lengths``, added mass).
    n_elements : int
        Elements per cable.
    profile_between : callable
        :func:`cdpr_fast.catenary.profile_between` (the static profile the nodes sit on).
    """
    n = int(n_elements)
    m = robot.m
    dof = robot.dof
    rot = Rotation.from_rotvec(np.array(statics.pose.rotation, dtype=float)).as_matrix()
    if dof == 3:
        rot = np.eye(3)
    p = np.asarray(statics.pose.position, dtype=float)
    levers = np.asarray(robot.attachments, dtype=float) @ rot.T
    n_dof = dof + 3 * m * (n - 1)
    k_glob = np.zeros((n_dof, n_dof))
    m_glob = np.zeros((n_dof, n_dof))
    slices = []
    added = float(statics.added_mass)
    mass = float(robot.platform.mass) + added
    if dof == 6:
        com = rot @ np.asarray(robot.platform.center_of_mass, dtype=float)
        i_g = rot @ np.asarray(robot.platform.inertia, dtype=float) @ rot.T
        m_plat = rigid_mass_matrix(mass, com, i_g)
        weight = np.array([0.0, 0.0, -mass * float(robot.gravity)])
        k_glob[3:6, 3:6] += lever_geometric_stiffness(weight, com)
    else:
        m_plat = mass * np.eye(3)
    m_glob[:dof, :dof] += m_plat
    for i in range(m):
        a_pt = np.asarray(robot.exit_points[i], dtype=float)
        b_pt = p + levers[i]
        l0 = float(statics.unstrained_lengths[i])
        w = float(robot.weight_per_length[i])
        ea = float(robot.axial_stiffness[i])
        rho = float(robot.linear_density[i])
        pts = profile_between(a_pt, b_pt, l0, w, ea, n=n + 1)
        l0e = l0 / n
        fx, fz = float(statics.fx[i]), float(statics.fz[i])
        fa = fz - w * l0  # vertical force of the cable on A's side, at s = 0
        # Map from (platform q, cable i's interior nodes) to node displacements: node 0 (A)
        # fixed, nodes 1..n-1 their own DOF, node n (B) = G_i q.
        base = dof + 3 * i * (n - 1)
        slices.append(slice(base, base + 3 * (n - 1)))
        if dof == 6:
            g = np.hstack([np.eye(3), -cross_matrix(levers[i])])
        else:
            g = np.eye(3)

        def node_map(j: int, base: int = base, g: FloatArray = g) -> tuple[list[int], FloatArray]:
            if j == 0:
                return [], np.zeros((3, 0))
            if j == n:
                return list(range(dof)), g
            return list(range(base + 3 * (j - 1), base + 3 * j)), np.eye(3)

        for e in range(n):
            d = pts[e + 1] - pts[e]
            le = float(np.linalg.norm(d))
            nv = d / le
            te = float(np.hypot(fx, fa + w * l0e * (e + 0.5)))
            ke = ea / l0e * np.outer(nv, nv) + te / le * (np.eye(3) - np.outer(nv, nv))
            ia, ta = node_map(e)
            ib, tb = node_map(e + 1)
            idx = ia + ib
            t = np.zeros((6, len(idx)))
            t[:3, : len(ia)] = ta
            t[3:, len(ia) :] = tb
            kel = np.block([[ke, -ke], [-ke, ke]])
            k_glob[np.ix_(idx, idx)] += t.T @ kel @ t
        for j in range(1, n + 1):
            idx, tj = node_map(j)
            lump = rho * l0e * (0.5 if j == n else 1.0)
            m_glob[np.ix_(idx, idx)] += lump * tj.T @ tj
        if dof == 6:
            force = np.asarray(statics.forces[i], dtype=float)  # cable i's force on the platform
            k_glob[3:6, 3:6] += lever_geometric_stiffness(force, levers[i])
    k_glob = 0.5 * (k_glob + k_glob.T)
    return WholeRobotFe(k_glob, m_glob, m_plat, dof, slices)
