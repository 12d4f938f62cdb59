"""Sag-aware inverse statics of one pose as a single SciPy SLSQP problem.

The tension distribution of docs/statics.md#tension-distribution (Yuan, Courteille & Deblaise
2015) written directly as a nonlinear program, for ``tests/test_oracles.py`` and
``benches/bench_python.py``: variables ``(Fx_i, Fz_i, L0_i)`` per cable, objective
``sum tau_B,i^2``, equalities Irvine's end-point equations of every cable (the stable forms of
:func:`.catenary_scipy.elastic_catenary`) and the six wrench equations, inequalities
``tension_min <= tau_B`` and ``tau_A <= tension_max``. Only the robot's data is read from
cdpr_fast, never its solvers.

Two differences of formulation are deliberate (this program is the plain textbook one). At a
given span a cable's tension at B has a lowest possible value (its "knee"): a longer cable
hangs deeper and B carries more of its weight. The core raises a ``tension_min`` below the knee
to 1.05 times it (``KNEE_MARGIN``, docs/statics.md#tension-distribution) and follows each
cable's force curve on the taut side of the knee; this program takes ``tension_min`` as given
and lets ``L0`` cross the knee to the sagging branch. Where the raised bound is active (R8,
whose ``tension_min`` is 1 N, at about half of its solved poses) it reaches a slightly lower
objective than the core, with that cable at a lower tension and longer (``L0`` up to ~1.3
chords against ~1.15), and on some poses the core reports infeasible it finds "solutions" with
a cable on the sagging branch (once 40 chords long); where neither applies (CoGiRo, R8 at most
of its poses) both solve the same problem and agree to the SLSQP tolerance.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
from scipy.optimize import minimize
from scipy.spatial.transform import Rotation

from .catenary_scipy import elastic_catenary

if TYPE_CHECKING:
    from cdpr_fast.robot import Robot

FloatArray = npt.NDArray[np.float64]

SLSQP_FTOL = 1e-11
"""``ftol`` of SLSQP on the objective normalised to ~1 (``sum (tau_B / F_s)^2``). Tighter values
(1e-12, 1e-13) are never met: SLSQP then runs to ``maxiter`` on almost every pose."""

SLSQP_MAXITER = 500
"""SLSQP iteration limit."""

SLSQP_FEASIBLE_TOL = 1e-8
"""A SLSQP result counts as solved only if it reports success and meets every scaled constraint
(end-point errors as forces over F_s, wrench over the weight scales, tension bounds over F_s^2)
to this [-]."""


@dataclass(frozen=True, kw_only=True)
class SlsqpSolution:
    """Result of :meth:`SlsqpInverse.solve`.

    Attributes
    ----------
    tensions, tensions_exit : numpy.ndarray, shape (m,)
        Tensions at the platform (B) and at the exit points (A) [N], at SLSQP's last iterate.
    unstrained_lengths : numpy.ndarray, shape (m,)
        Unstrained lengths [m].
    success : bool
        SLSQP reported success.
    feasible : bool
        Every scaled constraint holds to ``SLSQP_FEASIBLE_TOL``.
    nit : int
        SLSQP iterations.
    max_violation : float
        Largest scaled constraint violation [-].
    max_length_ratio : float
        Largest ``L0 / chord`` [-].
    """

    tensions: FloatArray
    tensions_exit: FloatArray
    unstrained_lengths: FloatArray
    success: bool
    feasible: bool
    nit: int
    max_violation: float
    max_length_ratio: float

    @property
    def solved(self) -> bool:
        """SLSQP reported success and every constraint holds to ``SLSQP_FEASIBLE_TOL``."""
        return self.success and self.feasible


class SlsqpInverse:
    """Sag-aware inverse statics of one pose with ``scipy.optimize.minimize(method="SLSQP")``.

    Variables ``(Fx_i, Fz_i, L0_i)`` (the forces scaled by ``F_s`` = platform weight / m, the
    lengths by the chords); objective ``sum tau_B,i^2``; equalities: the end-point equations of
    each cable in its vertical plane (residuals as forces, ``EA/l * error``) and the six wrench
    equations of docs/statics.md#equilibrium (platform weight at the COM, no external load);
    inequalities ``tau_B >= tension_min`` and ``tau_A <= tension_max``; bounds ``Fx > 0``,
    ``L0 > 0``. Analytic gradients of every function (the flexibility and length sensitivity of
    docs/catenary.md#flexibility-and-length-sensitivity), which favours SciPy: with finite
    differences each iteration costs ``3 m + 1`` evaluations more. Start: the straight massless
    cables' minimum-norm tension distribution, clipped to the bounds, with
    ``L0 = l / (1 + tau / EA)`` and forces along the chords.

    Parameters
    ----------
    robot : cdpr_fast.robot.Robot
        A rigid-platform robot (only its data is read).
    pose : array_like, shape (6,)
        ``[x, y, z, rx, ry, rz]`` [m, rad], the rotation as a rotation vector.
    """

    def __init__(self, robot: Robot, pose: npt.ArrayLike) -> None:
        pose = np.asarray(pose, dtype=float)
        rot = Rotation.from_rotvec(np.array(pose[3:])).as_matrix()
        self.m = m = int(robot.m)
        self.lever = np.asarray(robot.attachments) @ rot.T
        d = pose[:3] + self.lever - np.asarray(robot.exit_points)
        self.x_target = np.hypot(d[:, 0], d[:, 1])
        self.z_target = d[:, 2]
        self.chord = np.linalg.norm(d, axis=1)
        self.u = np.column_stack([d[:, :2] / self.x_target[:, None], np.zeros(m)])
        self.w = np.asarray(robot.weight_per_length, dtype=float)
        self.ea = np.asarray(robot.axial_stiffness, dtype=float)
        self.tau_min = np.asarray(robot.tension_min, dtype=float)
        self.tau_max = np.asarray(robot.tension_max, dtype=float)
        self.has_max = np.isfinite(self.tau_max)
        weight = float(robot.platform.mass * robot.gravity)
        com = rot @ np.asarray(robot.platform.center_of_mass, dtype=float)
        gravity = np.array([0.0, 0.0, -weight])
        self.w_ext = np.concatenate([gravity, np.cross(com, gravity)])
        radius = float(np.max(np.linalg.norm(robot.attachments, axis=1)))
        self.wrench_scale = np.array([weight] * 3 + [weight * radius] * 3)
        self.f_s = weight / m
        self.k_s = self.ea / self.chord
        e_z = np.array([0.0, 0.0, 1.0])
        # Wrench of the cable forces on the platform, f_i = -(Fx_i u_i + Fz_i e_z): W_x Fx + W_z Fz.
        self.w_x = -np.vstack([self.u.T, np.cross(self.lever, self.u).T])
        self.w_z = -np.vstack([np.tile(e_z, (m, 1)).T, np.cross(self.lever, e_z).T])

    def _unpack(self, v: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        m = self.m
        return v[:m] * self.f_s, v[m : 2 * m] * self.f_s, v[2 * m :] * self.chord

    def start(self) -> FloatArray:
        """Scaled start vector from the straight-cable solution."""
        e = np.column_stack([self.u[:, :2] * self.x_target[:, None], self.z_target])
        e /= self.chord[:, None]
        structure = -np.vstack([e.T, np.cross(self.lever, e).T])
        tau = np.linalg.lstsq(structure, -self.w_ext, rcond=None)[0]
        tau = np.clip(tau, self.tau_min, self.tau_max)
        l0 = self.chord / (1.0 + tau / self.ea)
        fx, fz = tau * self.x_target / self.chord, tau * self.z_target / self.chord
        return np.concatenate([fx / self.f_s, fz / self.f_s, l0 / self.chord])

    def objective(self, v: FloatArray) -> float:
        """``sum (tau_B / F_s)^2`` [-]."""
        f = v[: 2 * self.m]
        return float(f @ f)

    def objective_grad(self, v: FloatArray) -> FloatArray:
        """Gradient of :meth:`objective`."""
        g = 2.0 * v
        g[2 * self.m :] = 0.0
        return g

    def equalities(self, v: FloatArray) -> FloatArray:
        """End-point errors (as forces, over F_s) and the wrench (over the weight scales) [-]."""
        fx, fz, l0 = self._unpack(v)
        c = elastic_catenary(fx, fz, l0, self.w, self.ea)
        scale = self.k_s / self.f_s
        wrench = (self.w_x @ fx + self.w_z @ fz + self.w_ext) / self.wrench_scale
        return np.concatenate(
            [(c["x"] - self.x_target) * scale, (c["z"] - self.z_target) * scale, wrench]
        )

    def equalities_jac(self, v: FloatArray) -> FloatArray:
        """Jacobian of :meth:`equalities` (analytic)."""
        m = self.m
        fx, fz, l0 = self._unpack(v)
        c = elastic_catenary(fx, fz, l0, self.w, self.ea)
        i = np.arange(m)
        k = self.k_s
        jac = np.zeros((2 * m + 6, 3 * m))
        jac[i, i], jac[i, m + i] = c["cxx"] * k, c["cxz"] * k
        jac[m + i, i], jac[m + i, m + i] = c["cxz"] * k, c["czz"] * k
        jac[i, 2 * m + i] = c["dx_dl0"] * self.chord * k / self.f_s
        jac[m + i, 2 * m + i] = c["dz_dl0"] * self.chord * k / self.f_s
        jac[2 * m :, :m] = self.w_x * self.f_s / self.wrench_scale[:, None]
        jac[2 * m :, m : 2 * m] = self.w_z * self.f_s / self.wrench_scale[:, None]
        return jac

    def inequalities(self, v: FloatArray) -> FloatArray:
        """``(tau_B^2 - tau_min^2) / F_s^2 >= 0`` and ``(tau_max^2 - tau_A^2) / F_s^2 >= 0``."""
        fx, fz, l0 = self._unpack(v)
        fa = fz - self.w * l0
        lower = (fx**2 + fz**2 - self.tau_min**2) / self.f_s**2
        upper = (self.tau_max**2 - fx**2 - fa**2) / self.f_s**2
        return np.concatenate([lower, upper[self.has_max]])

    def inequalities_jac(self, v: FloatArray) -> FloatArray:
        """Jacobian of :meth:`inequalities`."""
        m = self.m
        fx, fz, l0 = self._unpack(v)
        fa = fz - self.w * l0
        i = np.arange(m)
        lower = np.zeros((m, 3 * m))
        lower[i, i], lower[i, m + i] = 2.0 * fx / self.f_s, 2.0 * fz / self.f_s
        upper = np.zeros((m, 3 * m))
        upper[i, i], upper[i, m + i] = -2.0 * fx / self.f_s, -2.0 * fa / self.f_s
        upper[i, 2 * m + i] = 2.0 * fa * self.w * self.chord / self.f_s**2
        return np.vstack([lower, upper[self.has_max]])

    def solve(self, maxiter: int = SLSQP_MAXITER) -> SlsqpSolution:
        """Run SLSQP from :meth:`start`.

        Parameters
        ----------
        maxiter : int, optional
            SLSQP iteration limit.

        Returns
        -------
        SlsqpSolution
        """
        m = self.m
        lower = np.concatenate([np.full(m, 1e-9), np.full(m, -np.inf), np.full(m, 1e-6)])
        bounds = [(lo if np.isfinite(lo) else None, None) for lo in lower]
        constraints = [
            {"type": "eq", "fun": self.equalities, "jac": self.equalities_jac},
            {"type": "ineq", "fun": self.inequalities, "jac": self.inequalities_jac},
        ]
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)
            sol = minimize(
                self.objective,
                self.start(),
                jac=self.objective_grad,
                method="SLSQP",
                bounds=bounds,
                constraints=constraints,
                options={"ftol": SLSQP_FTOL, "maxiter": maxiter},
            )
            violation = max(
                float(np.max(np.abs(self.equalities(sol.x)))),
                float(-np.min(self.inequalities(sol.x))),
            )
            fx, fz, l0 = self._unpack(sol.x)
            c = elastic_catenary(fx, fz, l0, self.w, self.ea)
        feasible = bool(np.isfinite(violation) and violation <= SLSQP_FEASIBLE_TOL)
        return SlsqpSolution(
            tensions=c["tau_b"],
            tensions_exit=c["tau_a"],
            unstrained_lengths=l0,
            success=bool(sol.success),
            feasible=feasible,
            nit=int(sol.nit),
            max_violation=violation,
            max_length_ratio=float(np.max(l0 / self.chord)),
        )
