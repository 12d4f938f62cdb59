//! Dynamic stiffness of sagging cables and of the robot (docs/dynamics.md#cable-dsm,
//! docs/dynamics.md#robot-dsm).
//!
//! Each cable is described in its chord frame `(e_c, e_n, e_v)` by the linear theory of Irvine &
//! Caughey (1974) / Starossek (1991): uniform dynamic tension, no axial inertia. The clamped–free
//! 3×3 dynamic stiffness at B (A clamped) is assembled into the robot's dynamic stiffness
//! `K_R(ω) = Σ Gᵢᵀ R_c K_B R_cᵀ Gᵢ + [[0,0],[0,K_geo]] − ω² M_p`, whose zeros are the natural
//! frequencies. The Wittrick–Williams count `J(ω) = Σ J0ᵢ(ω) + s{K_R(ω)}` gives the number of
//! natural frequencies below ω without missing any at the cables' poles.
//!
//! All functions are generic over the scalar: `f64` for undamped evaluations (counts, modes) and
//! `Complex<f64>` with loss factor or viscous damping (FRFs).

use crate::error::{try_with_capacity, CdprError};
use crate::fe_chain::FeCable;
use crate::parallel::map_indexed;
use crate::platform::{add_cable, add_platform, assemble, geometric_stiffness, platform_mass};
use crate::robot::Robot;
use crate::state::{gravity_of, CableStatics, Statics};
use nalgebra::{ComplexField, DMatrix, Matrix3, Matrix6, Vector3};
use num_complex::Complex64;
use std::f64::consts::PI;

/// Damping of the cables.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Damping {
    /// Loss factor η applied to EA (EA → EA(1 + iη)) [-].
    pub loss_factor: f64,
    /// Also apply the loss factor to the static tension T (damps the transverse modes).
    pub tension: bool,
    /// Viscous damping per unit length c [N s/m²] (ω̄² = l² (m ω² − i c ω)/T).
    pub viscous: f64,
}

/// Parameters of one cable in its chord frame, built from a statics solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DsmCable {
    /// Columns `e_c` (chord A→B), `e_n` (upward normal in the vertical plane), `e_v`.
    pub frame: Matrix3<f64>,
    /// Lever arm `r_i` [m].
    pub lever: Vector3<f64>,
    /// Force of the cable on the platform [N] (for the geometric term).
    pub force: Vector3<f64>,
    /// Chord length l [m].
    pub l: f64,
    /// Chord tension at mid-arc T [N].
    pub tension: f64,
    /// Weight per length normal to the chord q = w cos θ [N/m].
    pub q: f64,
    /// Axial rigidity EA [N].
    pub ea: f64,
    /// Effective length L_e = l (1 + 8 (d/l)²) [m].
    pub le: f64,
    /// Irvine's parameter λ² [-].
    pub lambda2: f64,
    /// Mass per length m [kg/m].
    pub mass: f64,
}

/// `(f(x)/x³, g(x)/x³, h(x)/x³)` with `f = 2 sin(x/2) − x cos(x/2)`,
/// `g = (1 + x²/4) sin x − x`, `h = x cos x + (x²/4 − 1) sin x`; series for |x| < 1. `trig` is
/// [`Trig`] of `x`.
fn fgh3<T: ComplexField<RealField = f64> + Copy>(x: T, trig: &Trig<T>) -> (T, T, T) {
    if x.modulus() < 1.0 {
        fgh3_series(x)
    } else {
        fgh3_direct(x, trig)
    }
}

/// Sines and cosines of `x/2` and `x` from one evaluation at `x/2`, by the double-angle
/// formulas (`sin x = 2 sin(x/2) cos(x/2)`, `cos x = cos²(x/2) − sin²(x/2)`): every cable DSM
/// entry needs these four, and a complex sine or cosine costs four real transcendental calls.
#[derive(Clone, Copy, Debug)]
struct Trig<T> {
    s: T,
    c: T,
    s1: T,
    c1: T,
}

impl<T: ComplexField<RealField = f64> + Copy> Trig<T> {
    fn new(x: T) -> Self {
        let half = x * T::from_real(0.5);
        let (s, c) = (half.sin(), half.cos());
        Trig {
            s,
            c,
            s1: T::from_real(2.0) * s * c,
            c1: c * c - s * s,
        }
    }
}

/// Taylor series of [`fgh3`] (12 terms: truncation below 1e-22 for |x| < 1).
fn fgh3_series<T: ComplexField<RealField = f64> + Copy>(x: T) -> (T, T, T) {
    let x2 = x * x;
    let (mut f, mut g, mut h) = (T::zero(), T::zero(), T::zero());
    let mut pow = T::one(); // x^{2(k−1)}
    let mut fact = 6.0; // (2k+1)!
    let mut four = 4.0; // 4^k
    for k in 1..=12 {
        let kf = k as f64;
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        let a = -sign * 2.0 * kf / (four * fact);
        let b = sign * (1.0 - kf * (2.0 * kf + 1.0) / 2.0) / fact;
        let c = sign * kf * (3.0 - 2.0 * kf) / (2.0 * fact);
        f += pow * T::from_real(a);
        g += pow * T::from_real(b);
        h += pow * T::from_real(c);
        pow *= x2;
        fact *= (2.0 * kf + 2.0) * (2.0 * kf + 3.0);
        four *= 4.0;
    }
    (f, g, h)
}

/// Closed forms of [`fgh3`] (cancellation ~eps/|x|², fine for |x| ≥ 1).
fn fgh3_direct<T: ComplexField<RealField = f64> + Copy>(x: T, trig: &Trig<T>) -> (T, T, T) {
    let x3 = x * x * x;
    let Trig { s, c, s1, c1 } = *trig;
    let x2q = x * x * T::from_real(0.25);
    (
        (s * T::from_real(2.0) - x * c) / x3,
        ((T::one() + x2q) * s1 - x) / x3,
        (x * c1 + (x2q - T::one()) * s1) / x3,
    )
}

/// `x / sin x` from `sin x`, 1 at 0.
fn x_over<T: ComplexField<RealField = f64> + Copy>(x: T, sin: T) -> T {
    if x.modulus() == 0.0 {
        T::one()
    } else {
        x / sin
    }
}

/// Principal square root of `z`, by `t = √((|z| + |Re z|)/2)` (Kahan's form, no cancellation)
/// with `|z|` as `√(a² + b²)` where that cannot overflow or underflow (the frequency parameters
/// here are far inside), the library's polar form (`hypot`, `atan2`, sine and cosine) elsewhere.
fn csqrt(z: Complex64) -> Complex64 {
    let (a, b) = (z.re, z.im);
    let big = a.abs().max(b.abs());
    if !(big > 1e-150 && big < 1e150) {
        return z.sqrt();
    }
    let r = (a * a + b * b).sqrt();
    let t = (0.5 * (r + a.abs())).sqrt();
    if a >= 0.0 {
        Complex64::new(t, b / (2.0 * t))
    } else {
        Complex64::new(b.abs() / (2.0 * t), t.copysign(b))
    }
}

/// Entries of a cable's in-plane DSM: `(K_a, K_aψ, K_ww, K_vv, K_24)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CableDsm<T> {
    /// Dynamic chord stiffness.
    pub ka: T,
    /// Sag coupling chord–normal.
    pub kapsi: T,
    /// Normal (in-plane transverse) stiffness at B.
    pub kww: T,
    /// Out-of-plane stiffness at B.
    pub kvv: T,
    /// Normal coupling between A and B of the free–free 4×4.
    pub k24: T,
}

impl Damping {
    /// Check the damping: finite, non-negative loss factor and viscous coefficient.
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] naming `damping` (the loss factor) or `viscous`.
    pub fn check(&self) -> Result<(), CdprError> {
        crate::error::check_non_negative("damping", self.loss_factor)?;
        crate::error::check_non_negative("viscous", self.viscous)?;
        Ok(())
    }
}

impl DsmCable {
    /// Chord-frame parameters of a cable at a statics solution (docs/dynamics.md#cable-dsm).
    ///
    /// # Errors
    /// [`CdprError::Degenerate`] when the chord tension is not positive.
    pub fn from_statics(cs: &CableStatics, density: f64) -> Result<Self, CdprError> {
        let l = cs.chord;
        let ec = cs.chord_direction();
        let ez = Vector3::z();
        let horiz = ec[0].hypot(ec[1]);
        let en = if horiz > 1e-12 {
            let v = ez - ec * ec[2];
            v / v.norm()
        } else {
            cs.plane.u
        };
        let ev = ec.cross(&en);
        let fb = cs.plane.to_world(cs.fx, cs.fz);
        let t = ec.dot(&(fb - ez * (0.5 * cs.weight * cs.l0)));
        if !(t.is_finite() && t > 0.0) {
            return Err(CdprError::degenerate(format!(
                "chord tension {t} N is not positive: no cable DSM"
            )));
        }
        let q = cs.weight * horiz;
        let d = q * l * l / (8.0 * t);
        let le = l * (1.0 + 8.0 * (d / l).powi(2));
        let lambda2 = (q * l / t).powi(2) * cs.ea * l / (t * le);
        Ok(DsmCable {
            frame: Matrix3::from_columns(&[ec, en, ev]),
            lever: cs.lever,
            force: cs.force_on_platform(),
            l,
            tension: t,
            q,
            ea: cs.ea,
            le,
            lambda2,
            mass: density,
        })
    }

    /// Undamped frequency parameter ω̄ = ω l √(m/T).
    #[must_use]
    pub fn omega_bar(&self, omega: f64) -> f64 {
        omega * self.l * (self.mass / self.tension).sqrt()
    }

    /// First axial (longitudinal) natural frequency, `(π/l) √(EA/m)` [rad/s]; the DSM neglects
    /// axial inertia, with an error growing like `(ω/ω_ax)²`.
    #[must_use]
    pub fn axial_frequency(&self) -> f64 {
        if self.mass > 0.0 {
            PI / self.l * (self.ea / self.mass).sqrt()
        } else {
            f64::INFINITY
        }
    }

    /// The DSM entries for a (possibly complex) frequency parameter `x` = ω̄, EA* and T*.
    fn entries<T: ComplexField<RealField = f64> + Copy>(&self, x: T, ea: T, t: T) -> CableDsm<T> {
        let trig = Trig::new(x);
        let (f3, g3, h3) = fgh3(x, &trig);
        let lam2 = T::from_real(self.lambda2) * ea / T::from_real(self.ea);
        let half = x * T::from_real(0.5);
        let den = trig.c + lam2 * f3;
        let axial = ea / T::from_real(self.le);
        let tl = t / T::from_real(self.l);
        let xs2 = x_over(half, trig.s);
        let ql_t = T::from_real(self.q * self.l / self.tension);
        CableDsm {
            ka: axial * trig.c / den,
            kapsi: -axial * ql_t * x * x * f3 / (T::from_real(2.0) * den),
            kww: tl * xs2 * (trig.c1 + lam2 * g3) / den,
            kvv: tl * x_over(x, trig.s1) * trig.c1,
            k24: tl * xs2 * (lam2 * h3 - T::one()) / den,
        }
    }

    /// Undamped clamped–free DSM entries at circular frequency `omega` [rad/s].
    #[must_use]
    pub fn local(&self, omega: f64) -> CableDsm<f64> {
        self.entries(self.omega_bar(omega), self.ea, self.tension)
    }

    /// Damped DSM entries at `omega` (complex).
    #[must_use]
    pub fn local_damped(&self, omega: f64, damping: &Damping) -> CableDsm<Complex64> {
        let eta = Complex64::new(1.0, damping.loss_factor);
        let t = if damping.tension {
            Complex64::new(self.tension, 0.0) * eta
        } else {
            Complex64::new(self.tension, 0.0)
        };
        let inertia = Complex64::new(self.mass * omega * omega, -damping.viscous * omega);
        let x = csqrt(inertia / t) * self.l;
        self.entries(x, Complex64::new(self.ea, 0.0) * eta, t)
    }

    /// 3×3 world-frame DSM at B (A clamped) from the entries:
    /// `K_a e_c e_cᵀ + K_aψ (e_c e_nᵀ + e_n e_cᵀ) + K_ww e_n e_nᵀ + K_vv e_v e_vᵀ`, the real
    /// outer products of the frame's columns times the (possibly complex) entries.
    pub fn world<T: ComplexField<RealField = f64> + Copy>(&self, e: &CableDsm<T>) -> Matrix3<T> {
        let f = &self.frame;
        Matrix3::from_fn(|i, j| {
            let (ci, ni, vi) = (f[(i, 0)], f[(i, 1)], f[(i, 2)]);
            let (cj, nj, vj) = (f[(j, 0)], f[(j, 1)], f[(j, 2)]);
            e.ka * T::from_real(ci * cj)
                + e.kapsi * T::from_real(ci * nj + ni * cj)
                + e.kww * T::from_real(ni * nj)
                + e.kvv * T::from_real(vi * vj)
        })
    }

    /// Free–free 6×6 DSM of the cable in its chord frame, DOF order
    /// `(A: e_c, e_n, e_v, B: e_c, e_n, e_v)` (docs/dynamics.md#cable-dsm): the in-plane 4×4 with
    /// `K11 = K33 = −K13 = K_a`, `K12 = K14 = −K_aψ`, `K23 = K34 = K_aψ`, `K22 = K44 = K_ww`,
    /// `K24`, and the out-of-plane string `[[K_vv, −(T/l) ω̄/sin ω̄], [·, K_vv]]`.
    #[must_use]
    pub fn free_free(&self, omega: f64) -> nalgebra::Matrix6<f64> {
        let e = self.local(omega);
        let x = self.omega_bar(omega);
        let kv13 = -self.tension / self.l * x_over(x, x.sin());
        let (ca, na, va) = (0, 1, 2); // A: chord, normal, out-of-plane
        let (cb, nb, vb) = (3, 4, 5); // B: chord, normal, out-of-plane
        let mut k = nalgebra::Matrix6::zeros();
        let mut set = |i: usize, j: usize, val: f64| {
            k[(i, j)] = val;
            k[(j, i)] = val;
        };
        set(ca, ca, e.ka);
        set(cb, cb, e.ka);
        set(ca, cb, -e.ka);
        set(ca, na, -e.kapsi);
        set(ca, nb, -e.kapsi);
        set(na, cb, e.kapsi);
        set(cb, nb, e.kapsi);
        set(na, na, e.kww);
        set(nb, nb, e.kww);
        set(na, nb, e.k24);
        set(va, va, e.kvv);
        set(vb, vb, e.kvv);
        set(va, vb, kv13);
        k
    }

    /// Number of clamped–clamped natural frequencies of the cable below `omega`
    /// (docs/dynamics.md#wittrick-williams): in-plane antisymmetric, in-plane symmetric and
    /// out-of-plane. Saturates at `u64::MAX` for absurdly high frequencies.
    #[must_use]
    pub fn j0(&self, omega: f64) -> u64 {
        let wb = self.omega_bar(omega);
        if wb.is_nan() || wb <= 0.0 {
            return 0;
        }
        let anti = (wb / (2.0 * PI)).floor();
        let out = (wb / PI).floor();
        let beta = 0.5 * wb;
        let sym = if beta <= 0.5 * PI {
            0.0
        } else {
            let n0 = ((beta + 0.5 * PI) / PI).floor();
            if self.lambda2 == 0.0 {
                n0
            } else {
                let f = beta.tan() - beta + 4.0 * beta.powi(3) / self.lambda2;
                (n0 - 1.0) + if f > 0.0 { 1.0 } else { 0.0 }
            }
        };
        // Float-to-integer casts saturate: no overflow for any finite or infinite ω̄.
        (anti as u64)
            .saturating_add(out as u64)
            .saturating_add(sym as u64)
    }
}

/// The robot's dynamic-stiffness model at one statics solution: per-cable chord-frame data, the
/// geometric stiffness and the platform mass matrix (about the reference point).
#[derive(Clone, Debug, PartialEq)]
pub struct RobotDsm {
    /// Rigid (6 DOF) or point (3 DOF) platform.
    pub rigid: bool,
    /// Per-cable DSM data.
    pub cables: Vec<DsmCable>,
    /// Lever arms `r_i` of the cables [m] (the `lever` of each entry of `cables`).
    pub levers: Vec<Vector3<f64>>,
    /// Geometric stiffness (rotation block) [N m/rad].
    pub k_geo: Matrix3<f64>,
    /// Platform mass matrix about p, `dof × dof`.
    pub mass: DMatrix<f64>,
}

impl RobotDsm {
    /// Build the model from a catenary statics solution of `robot`.
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] if the statics is not a catenary solution of this robot;
    /// [`CdprError::Degenerate`] for a cable without positive chord tension.
    pub fn new(robot: &Robot, st: &Statics) -> Result<Self, CdprError> {
        if st.cables.len() != robot.m() {
            return Err(CdprError::invalid(
                "statics",
                st.cables.len() as f64,
                "the statics result belongs to another robot",
            ));
        }
        let cables = st
            .cables
            .iter()
            .zip(robot.cables())
            .enumerate()
            .map(|(i, (cs, c))| {
                DsmCable::from_statics(cs, c.density)
                    .map_err(|e| e.in_cable(i, &robot.cable_label(i)))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let (fg, c) = gravity_of(robot, st);
        let k_geo = geometric_stiffness(cables.iter().map(|dc| (&dc.force, &dc.lever)), &fg, &c);
        let mass = platform_mass(robot, &st.pose, st.load.added_mass);
        Ok(RobotDsm {
            rigid: robot.platform().rigid,
            levers: cables.iter().map(|dc| dc.lever).collect(),
            cables,
            k_geo,
            mass,
        })
    }

    /// Platform degrees of freedom.
    #[must_use]
    pub fn dof(&self) -> usize {
        if self.rigid {
            6
        } else {
            3
        }
    }

    /// Assemble `Σ Gᵢᵀ Kᵢ Gᵢ + geometric term − ω² M_p` from world-frame cable blocks.
    #[must_use]
    pub fn assemble<T: ComplexField<RealField = f64> + Copy>(
        &self,
        omega: f64,
        blocks: &[Matrix3<T>],
    ) -> DMatrix<T> {
        self.assemble_iter(omega, blocks.iter().copied())
    }

    /// [`RobotDsm::assemble`] from blocks produced on the fly (no intermediate vector).
    fn assemble_iter<T: ComplexField<RealField = f64> + Copy>(
        &self,
        omega: f64,
        blocks: impl Iterator<Item = Matrix3<T>>,
    ) -> DMatrix<T> {
        let mut k = assemble(self.rigid, blocks.zip(&self.levers), &self.k_geo);
        let w2 = omega * omega;
        for (kij, mij) in k.iter_mut().zip(self.mass.iter()) {
            *kij -= T::from_real(mij * w2);
        }
        k
    }

    /// Undamped robot DSM at `omega` [rad/s] (real symmetric at equilibrium).
    #[must_use]
    pub fn matrix(&self, omega: f64) -> DMatrix<f64> {
        self.assemble_iter(omega, self.cables.iter().map(|c| c.world(&c.local(omega))))
    }

    /// Damped (complex) robot DSM at `omega` [rad/s].
    #[must_use]
    pub fn matrix_damped(&self, omega: f64, damping: &Damping) -> DMatrix<Complex64> {
        let blocks = self
            .cables
            .iter()
            .map(|c| c.world(&c.local_damped(omega, damping)));
        self.assemble_iter(omega, blocks)
    }

    /// [`RobotDsm::matrix_damped`] in a fixed 6×6 matrix, without heap storage (a point
    /// platform's 3×3 in the upper-left block, the identity in the lower-right one, as
    /// [`crate::platform::assemble6`]).
    ///
    /// The assembly is linear in the cable blocks and its lever terms are real, so the real
    /// and imaginary parts are assembled apart, in real arithmetic.
    #[must_use]
    pub fn matrix_damped6(&self, omega: f64, damping: &Damping) -> Matrix6<Complex64> {
        let (mut re, mut im) = (Matrix6::<f64>::zeros(), Matrix6::<f64>::zeros());
        for (c, r) in self.cables.iter().zip(&self.levers) {
            let kb = c.world(&c.local_damped(omega, damping));
            add_cable(&mut re, self.rigid, &kb.map(|z| z.re), r);
            add_cable(&mut im, self.rigid, &kb.map(|z| z.im), r);
        }
        add_platform(&mut re, self.rigid, &self.k_geo);
        let w2 = omega * omega;
        let n = self.dof();
        for j in 0..n {
            for i in 0..n {
                re[(i, j)] -= self.mass[(i, j)] * w2;
            }
        }
        re.zip_map(&im, Complex64::new)
    }

    /// `(log |det K_R|, arg det K_R)` of the damped robot DSM (no overflow, unlike det).
    #[must_use]
    pub fn slogdet(&self, omega: f64, damping: &Damping) -> (f64, f64) {
        let lu = self.matrix_damped(omega, damping).lu();
        let u = lu.u();
        let mut logabs = 0.0;
        let mut phase = 0.0;
        for i in 0..u.nrows() {
            let d = u[(i, i)];
            logabs += d.norm().ln();
            phase += d.arg();
        }
        if lu.p().determinant::<f64>() < 0.0 {
            phase += PI;
        }
        let phase = (phase + PI).rem_euclid(2.0 * PI) - PI;
        (logabs, phase)
    }

    /// Σ J0ᵢ(ω): clamped-cable natural frequencies below `omega`.
    #[must_use]
    pub fn j0(&self, omega: f64) -> u64 {
        self.cables
            .iter()
            .fold(0u64, |acc, c| acc.saturating_add(c.j0(omega)))
    }

    /// Wittrick–Williams parts at `omega`: `(Σ J0ᵢ, s{K_R})`; their sum is the number of
    /// natural frequencies below `omega`.
    ///
    /// ```
    /// use cdpr_core::dsm::RobotDsm;
    /// use cdpr_core::robot::{examples::r8, Pose};
    /// use cdpr_core::state::{Load, Model};
    /// use cdpr_core::statics::{inverse, StaticsOptions};
    /// use nalgebra::Vector3;
    /// let robot = r8(0.1);
    /// let pose = Pose::new(Vector3::new(0.0, 0.0, 1.0), Vector3::zeros())?;
    /// let opts = StaticsOptions::default();
    /// let st = inverse(&robot, &pose, Model::Catenary, &Load::default(), &opts)?;
    /// let dsm = RobotDsm::new(&robot, &st)?;
    /// // A stable equilibrium: no mode below zero frequency.
    /// assert_eq!(dsm.count(0.0), (0, 0));
    /// // The count never decreases with the frequency, and reaches the cables' modes.
    /// let n = |w: f64| {
    ///     let (j0, s) = dsm.count(w);
    ///     j0 + s
    /// };
    /// let counts: Vec<u64> = (1..200).map(|k| n(2.0 * f64::from(k))).collect();
    /// assert!(counts.windows(2).all(|w| w[0] <= w[1]));
    /// assert!(dsm.count(400.0).0 > 0);
    /// # Ok::<(), cdpr_core::CdprError>(())
    /// ```
    #[must_use]
    pub fn count(&self, omega: f64) -> (u64, u64) {
        (self.j0(omega), negative_count(&self.matrix(omega)))
    }

    /// Robot DSM built from lumped-mass FE chains instead of the analytic cable DSMs, and the
    /// chains' clamped counts: `(K_R,FE(ω), Σ J0_FE)`.
    #[must_use]
    pub fn fe_matrix(&self, chains: &[FeCable], omega: f64) -> (DMatrix<f64>, u64) {
        let mut j0: u64 = 0;
        let blocks: Vec<Matrix3<f64>> = chains
            .iter()
            .map(|fe| {
                let (k, c) = fe.condensed(omega);
                j0 = j0.saturating_add(c);
                k
            })
            .collect();
        (self.assemble(omega, &blocks), j0)
    }

    /// The FE chains of every cable (`elements` each) at the statics solution.
    ///
    /// # Errors
    /// As [`FeCable::new`].
    pub fn fe_chains(
        robot: &Robot,
        st: &Statics,
        elements: usize,
    ) -> Result<Vec<FeCable>, CdprError> {
        st.cables
            .iter()
            .zip(robot.cables())
            .map(|(cs, c)| FeCable::new(cs, c.density, elements))
            .collect()
    }
}

/// Check that every frequency is finite and non-negative [rad/s].
///
/// # Errors
/// [`CdprError::InvalidInput`] naming `omega` and the first bad value.
pub fn check_frequencies(omegas: &[f64]) -> Result<(), CdprError> {
    match omegas.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
        Some(&w) => Err(CdprError::invalid(
            "omega",
            w,
            "frequencies must be finite and >= 0",
        )),
        None => Ok(()),
    }
}

/// Wittrick–Williams counts at many frequencies, as two columns (docs/dynamics.md#wittrick-williams).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CountColumns {
    /// `Σ J0ᵢ`: clamped-cable natural frequencies below each frequency.
    pub j0: Vec<i64>,
    /// `s{K_R}`: negative eigenvalues of the undamped robot DSM at each frequency.
    pub negative: Vec<i64>,
}

impl CountColumns {
    /// Split `(Σ J0, s{K_R})` pairs into columns (counts saturate at `i64::MAX`).
    #[must_use]
    pub fn from_pairs(pairs: &[(u64, u64)]) -> Self {
        let int = |v: u64| i64::try_from(v).unwrap_or(i64::MAX);
        CountColumns {
            j0: pairs.iter().map(|p| int(p.0)).collect(),
            negative: pairs.iter().map(|p| int(p.1)).collect(),
        }
    }
}

/// Append the entries of `m` in row-major order.
fn push_row_major<T: nalgebra::Scalar + Copy>(out: &mut Vec<T>, m: &DMatrix<T>) {
    for i in 0..m.nrows() {
        out.extend(m.row(i).iter().copied());
    }
}

/// Per-cable chord-frame parameters of a robot DSM, one entry per cable.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CableParameters {
    /// Irvine's parameter λ² [-].
    pub lambda2: Vec<f64>,
    /// Chord tension at mid-arc T [N].
    pub tension: Vec<f64>,
    /// Chord length l [m].
    pub chord: Vec<f64>,
    /// Effective length L_e [m].
    pub effective_length: Vec<f64>,
    /// First axial natural frequency [rad/s].
    pub axial_frequency: Vec<f64>,
    /// Chord frames `[e_c, e_n, e_v]` as columns, `(m, 3, 3)` row-major.
    pub frame: Vec<f64>,
}

/// The robot DSM at one statics solution, optionally with lumped-mass FE chains of its cables,
/// evaluated in batches over frequencies (rayon-parallel, independent of the thread count).
#[derive(Clone, Debug, PartialEq)]
pub struct DsmModel {
    /// The analytic robot DSM.
    pub dsm: RobotDsm,
    /// FE chains of the cables, when built.
    pub fe: Option<Vec<FeCable>>,
}

impl DsmModel {
    /// Build the DSM of a catenary statics solution, and FE chains of `elements` elements per
    /// cable when asked.
    ///
    /// # Errors
    /// As [`RobotDsm::new`] and [`FeCable::new`]; [`CdprError::InvalidInput`] for a statics
    /// result that is not of the catenary model, or `elements == 0`.
    pub fn new(robot: &Robot, st: &Statics, elements: Option<usize>) -> Result<Self, CdprError> {
        if st.model != crate::state::Model::Catenary {
            return Err(CdprError::invalid(
                "statics",
                f64::NAN,
                "the DSM needs a catenary statics result",
            ));
        }
        let dsm = RobotDsm::new(robot, st)?;
        let fe = match elements {
            Some(0) => {
                return Err(CdprError::invalid(
                    "elements",
                    0.0,
                    "expected a positive number of elements",
                ))
            }
            Some(n) => Some(RobotDsm::fe_chains(robot, st, n)?),
            None => None,
        };
        Ok(DsmModel { dsm, fe })
    }

    /// The FE chains when `fe`, None otherwise.
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] naming `elements` when `fe` but no chains were built.
    fn chains(&self, fe: bool) -> Result<Option<&[FeCable]>, CdprError> {
        match (fe, &self.fe) {
            (false, _) => Ok(None),
            (true, Some(ch)) => Ok(Some(ch)),
            (true, None) => Err(CdprError::invalid(
                "elements",
                f64::NAN,
                "this DSM was built without FE chains",
            )),
        }
    }

    /// Wittrick–Williams counts `(Σ J0, s{K_R})` at each frequency [rad/s], analytic DSM or
    /// (`fe`) FE chains.
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] for a bad frequency or missing FE chains.
    pub fn counts(
        &self,
        omegas: &[f64],
        fe: bool,
        parallel: bool,
    ) -> Result<CountColumns, CdprError> {
        check_frequencies(omegas)?;
        let chains = self.chains(fe)?;
        let pairs = map_indexed(omegas.len(), parallel, |k| match chains {
            Some(ch) => {
                let (m, j0) = self.dsm.fe_matrix(ch, omegas[k]);
                (j0, negative_count(&m))
            }
            None => self.dsm.count(omegas[k]),
        })?;
        Ok(CountColumns::from_pairs(&pairs))
    }

    /// Undamped robot DSM (real, symmetrised) at each frequency, `(n, dof, dof)` row-major.
    ///
    /// # Errors
    /// As [`DsmModel::counts`].
    pub fn undamped(
        &self,
        omegas: &[f64],
        fe: bool,
        parallel: bool,
    ) -> Result<Vec<f64>, CdprError> {
        check_frequencies(omegas)?;
        let chains = self.chains(fe)?;
        let dof = self.dsm.dof();
        let mut out = try_with_capacity("omegas", omegas.len().checked_mul(dof * dof))?;
        let ms = map_indexed(omegas.len(), parallel, |k| {
            let m = match chains {
                Some(ch) => self.dsm.fe_matrix(ch, omegas[k]).0,
                None => self.dsm.matrix(omegas[k]),
            };
            (&m + m.transpose()) * 0.5
        })?;
        for m in &ms {
            push_row_major(&mut out, m);
        }
        Ok(out)
    }

    /// Damped (complex) robot DSM at each frequency, `(n, dof, dof)` row-major; with `inverse`
    /// the receptance `K_R⁻¹` instead (NaN where singular).
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] for a bad frequency or damping.
    pub fn damped(
        &self,
        omegas: &[f64],
        damping: &Damping,
        inverse: bool,
        parallel: bool,
    ) -> Result<Vec<Complex64>, CdprError> {
        check_frequencies(omegas)?;
        damping.check()?;
        let n = self.dsm.dof();
        let mut out = try_with_capacity("omegas", omegas.len().checked_mul(n * n))?;
        // Fixed-size matrices on the stack: no heap storage per frequency.
        let ms = map_indexed(omegas.len(), parallel, |k| {
            let m = self.dsm.matrix_damped6(omegas[k], damping);
            if inverse {
                m.try_inverse()
                    .unwrap_or_else(|| Matrix6::from_element(Complex64::new(f64::NAN, f64::NAN)))
            } else {
                m
            }
        })?;
        for m in &ms {
            for i in 0..n {
                for j in 0..n {
                    out.push(m[(i, j)]);
                }
            }
        }
        Ok(out)
    }

    /// `(log |det K_R|, arg det K_R)` of the damped robot DSM at each frequency, as two
    /// columns.
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] for a bad frequency or damping.
    pub fn slogdet(
        &self,
        omegas: &[f64],
        damping: &Damping,
        parallel: bool,
    ) -> Result<(Vec<f64>, Vec<f64>), CdprError> {
        check_frequencies(omegas)?;
        damping.check()?;
        Ok(map_indexed(omegas.len(), parallel, |k| {
            self.dsm.slogdet(omegas[k], damping)
        })?
        .into_iter()
        .unzip())
    }

    /// The `index[k]`-th smallest eigenvalue (0-based) of the undamped robot DSM (analytic, or
    /// the FE chains' when `fe`) at `omegas[k]` [rad/s]: the function the root refinement of
    /// an isolated bracket converges on (docs/dynamics.md#wittrick-williams).
    ///
    /// # Errors
    /// As [`DsmModel::counts`], arrays of different lengths, or an index outside `0..dof`.
    pub fn eigenvalues(
        &self,
        omegas: &[f64],
        index: &[i64],
        fe: bool,
        parallel: bool,
    ) -> Result<Vec<f64>, CdprError> {
        crate::batch::check_len("index", index.len(), omegas.len())?;
        check_frequencies(omegas)?;
        check_eigenvalue_index(index, self.dsm.dof())?;
        let chains = self.chains(fe)?;
        map_indexed(omegas.len(), parallel, |k| {
            let m = match chains {
                Some(ch) => self.dsm.fe_matrix(ch, omegas[k]).0,
                None => self.dsm.matrix(omegas[k]),
            };
            sorted_eigenvalue(&m, usize::try_from(index[k]).unwrap_or(0)).unwrap_or(f64::NAN)
        })
    }

    /// World-frame undamped 3×3 cable blocks at each frequency, `(n, m, 3, 3)` row-major
    /// (analytic DSM, or the condensed FE chains when `fe`).
    ///
    /// # Errors
    /// As [`DsmModel::counts`].
    pub fn cable_blocks(&self, omegas: &[f64], fe: bool) -> Result<Vec<f64>, CdprError> {
        check_frequencies(omegas)?;
        let chains = self.chains(fe)?;
        let mut out = try_with_capacity(
            "omegas",
            omegas.len().checked_mul(self.dsm.cables.len() * 9),
        )?;
        for &om in omegas {
            for (i, c) in self.dsm.cables.iter().enumerate() {
                let b = match chains {
                    Some(ch) => ch[i].condensed(om).0,
                    None => c.world(&c.local(om)),
                };
                out.extend(b.transpose().iter().copied());
            }
        }
        Ok(out)
    }

    /// Per-cable chord-frame parameters.
    #[must_use]
    pub fn cable_parameters(&self) -> CableParameters {
        let c = &self.dsm.cables;
        CableParameters {
            lambda2: c.iter().map(|k| k.lambda2).collect(),
            tension: c.iter().map(|k| k.tension).collect(),
            chord: c.iter().map(|k| k.l).collect(),
            effective_length: c.iter().map(|k| k.le).collect(),
            axial_frequency: c.iter().map(DsmCable::axial_frequency).collect(),
            frame: c
                .iter()
                .flat_map(|k| k.frame.transpose().iter().copied().collect::<Vec<_>>())
                .collect(),
        }
    }

    /// Platform mass matrix about the reference point, `(dof, dof)` row-major.
    #[must_use]
    pub fn mass_matrix(&self) -> Vec<f64> {
        let mut out = Vec::new();
        push_row_major(&mut out, &self.dsm.mass);
        out
    }
}

/// The `index`-th smallest eigenvalue (0-based) of the symmetric part of a 3×3 or 6×6 `a`
/// (fixed-size eigensolvers; `None` for another size or an index out of range).
#[must_use]
pub fn sorted_eigenvalue(a: &DMatrix<f64>, index: usize) -> Option<f64> {
    let sym = (a + a.transpose()) * 0.5;
    let mut lam: Vec<f64> = match a.nrows() {
        6 if a.ncols() == 6 => Matrix6::from_iterator(sym.iter().copied())
            .symmetric_eigenvalues()
            .iter()
            .copied()
            .collect(),
        3 if a.ncols() == 3 => Matrix3::from_iterator(sym.iter().copied())
            .symmetric_eigenvalues()
            .iter()
            .copied()
            .collect(),
        _ => return None,
    };
    lam.sort_by(f64::total_cmp);
    lam.get(index).copied()
}

/// Check eigenvalue indices against the platform's degrees of freedom.
///
/// # Errors
/// [`CdprError::InvalidInput`] naming `index` for an index outside `0..dof`.
pub fn check_eigenvalue_index(index: &[i64], dof: usize) -> Result<(), CdprError> {
    match index
        .iter()
        .find(|&&i| usize::try_from(i).map_or(true, |i| i >= dof))
    {
        Some(&bad) => Err(CdprError::invalid(
            "index",
            bad as f64,
            "an eigenvalue index outside 0..dof",
        )),
        None => Ok(()),
    }
}

/// Number of negative eigenvalues of the symmetric part of `a` (Sylvester inertia by a
/// Bunch–Parlett symmetric-pivoting LDLᵀ, with 1×1 and 2×2 pivots).
#[must_use]
pub fn negative_count(a: &DMatrix<f64>) -> u64 {
    let n = a.nrows();
    // Platform matrices are at most 6×6: work on the stack; larger ones on the heap.
    const SMALL: usize = 6;
    let (mut stack_m, mut stack_idx) = ([0.0; SMALL * SMALL], [0usize; SMALL]);
    let (mut heap_m, mut heap_idx) = (Vec::new(), Vec::new());
    let (m, idx) = if n <= SMALL {
        (&mut stack_m[..n * n], &mut stack_idx[..n])
    } else {
        heap_m.resize(n * n, 0.0);
        heap_idx.resize(n, 0);
        (&mut heap_m[..], &mut heap_idx[..])
    };
    for i in 0..n {
        for j in 0..n {
            m[i * n + j] = 0.5 * (a[(i, j)] + a[(j, i)]);
        }
        idx[i] = i;
    }
    negatives_in_place(m, n, idx)
}

/// The Bunch–Parlett elimination of [`negative_count`] on a symmetric row-major `n × n`
/// matrix `m` (overwritten), with `idx` the rows still to eliminate (initially `0..n`).
fn negatives_in_place(m: &mut [f64], n: usize, idx: &mut [usize]) -> u64 {
    let at = |i: usize, j: usize| i * n + j;
    let mut len = idx.len();
    let mut neg = 0;
    let alpha = (1.0 + 17f64.sqrt()) / 8.0;
    while len > 0 {
        let live = &idx[..len];
        let (mut pd, mut dmax) = (live[0], -1.0);
        for &i in live {
            if m[at(i, i)].abs() > dmax {
                dmax = m[at(i, i)].abs();
                pd = i;
            }
        }
        let (mut po, mut omax) = ((live[0], live[0]), 0.0);
        for (a_, &i) in live.iter().enumerate() {
            for &j in &live[a_ + 1..] {
                if m[at(i, j)].abs() > omax {
                    omax = m[at(i, j)].abs();
                    po = (i, j);
                }
            }
        }
        if dmax == 0.0 && omax == 0.0 {
            break; // remaining block is zero: no negative eigenvalues left
        }
        if dmax >= alpha * omax {
            let p = pd;
            let d = m[at(p, p)];
            if d < 0.0 {
                neg += 1;
            }
            len = retain(idx, len, |k| k != p);
            let live = &idx[..len];
            for &i in live {
                let lij = m[at(i, p)] / d;
                for &j in live {
                    m[at(i, j)] -= lij * m[at(p, j)];
                }
            }
        } else {
            let (p, q) = po;
            // det < 0: one negative and one positive eigenvalue.
            neg += 1;
            let (app, apq, aqq) = (m[at(p, p)], m[at(p, q)], m[at(q, q)]);
            let det = app * aqq - apq * apq;
            len = retain(idx, len, |k| k != p && k != q);
            let live = &idx[..len];
            for &i in live {
                let (aip, aiq) = (m[at(i, p)], m[at(i, q)]);
                // row i of A_{i,[p q]} inv(E)
                let l1 = (aip * aqq - aiq * apq) / det;
                let l2 = (aiq * app - aip * apq) / det;
                for &j in live {
                    m[at(i, j)] -= l1 * m[at(p, j)] + l2 * m[at(q, j)];
                }
            }
        }
    }
    neg
}

/// Keep the entries of `idx[..len]` for which `keep` holds, in order; returns the new length.
fn retain(idx: &mut [usize], len: usize, keep: impl Fn(usize) -> bool) -> usize {
    let mut out = 0;
    for r in 0..len {
        if keep(idx[r]) {
            idx[out] = idx[r];
            out += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cable(lambda2: f64) -> DsmCable {
        // A level cable (θ = 0) with l = 10 m, T = 1000 N, m = 1 kg/m; EA set to give λ².
        let (l, t, m) = (10.0, 1000.0, 1.0);
        let q = m * 9.81;
        let d = q * l * l / (8.0 * t);
        let le = l * (1.0 + 8.0 * (d / l).powi(2));
        let ea = if lambda2 > 0.0 {
            lambda2 * t * le / ((q * l / t).powi(2) * l)
        } else {
            1e6
        };
        DsmCable {
            frame: Matrix3::identity(),
            lever: Vector3::zeros(),
            force: Vector3::zeros(),
            l,
            tension: t,
            q: if lambda2 == 0.0 { 0.0 } else { q },
            ea,
            le,
            lambda2,
            mass: m,
        }
    }

    #[test]
    fn sorted_eigenvalue_of_a_rotated_diagonal_matrix() {
        // Q diag(3, -1, 2, 5, -4, 0.5) Qᵀ with Q a rotation: sorted -4, -1, 0.5, 2, 3, 5.
        let d = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
            3.0, -1.0, 2.0, 5.0, -4.0, 0.5,
        ]));
        let q = nalgebra::Rotation3::from_euler_angles(0.3, -0.7, 1.1).into_inner();
        let mut rot = DMatrix::<f64>::identity(6, 6);
        rot.view_mut((0, 0), (3, 3)).copy_from(&q);
        rot.view_mut((3, 3), (3, 3)).copy_from(&q.transpose());
        let a = &rot * d * rot.transpose();
        let expected = [-4.0, -1.0, 0.5, 2.0, 3.0, 5.0];
        for (i, e) in expected.iter().enumerate() {
            // Eigenvalues of a well-conditioned 6×6 to a few ulps of the largest.
            assert!((sorted_eigenvalue(&a, i).unwrap() - e).abs() < 1e-13);
        }
        assert_eq!(sorted_eigenvalue(&a, 6), None);
        assert_eq!(sorted_eigenvalue(&DMatrix::zeros(4, 4), 0), None);
        let a3 = DMatrix::from_row_slice(3, 3, &[2.0, 1.0, 0.0, 1.0, 2.0, 0.0, 0.0, 0.0, -1.0]);
        assert!((sorted_eigenvalue(&a3, 1).unwrap() - 1.0).abs() < 1e-14);
        assert!(check_eigenvalue_index(&[0, 5], 6).is_ok());
        assert!(check_eigenvalue_index(&[6], 6).is_err());
        assert!(check_eigenvalue_index(&[-1], 3).is_err());
    }

    /// Δ_s/ω̄³ = cos(ω̄/2) + λ² f(ω̄)/ω̄³, entire in ω̄: its zeros are the symmetric modes.
    fn delta(l2: f64, x: f64) -> f64 {
        (0.5 * x).cos() + l2 * fgh3(x, &Trig::new(x)).0
    }

    /// Root of Δ_s in [a, b] by bisection to 1e-13.
    fn root(l2: f64, mut a: f64, mut b: f64) -> f64 {
        let fa = delta(l2, a);
        assert!(fa * delta(l2, b) < 0.0, "no sign change in [{a}, {b}]");
        while b - a > 1e-13 {
            let c = 0.5 * (a + b);
            if delta(l2, c) * fa > 0.0 {
                a = c;
            } else {
                b = c;
            }
        }
        0.5 * (a + b)
    }

    #[test]
    fn irvine_caughey_symmetric_roots_are_zeros_of_delta() {
        // Irvine & Caughey (1974) symmetric roots (docs/references.md#irvine-and-caughey-roots), printed to 6 decimals: found to 1e-10 and compared to one
        // unit of the last printed digit (15.450503 is 2 × 7.7252518369 = 15.4505036738
        // truncated, not rounded).
        for (l2, roots) in [
            (1.0, [3.267886, 9.429603]),
            (4.0 * PI * PI, [2.0 * PI, 9.718273]),
            (100.0, [8.159296, 10.931722]),
            (1e14, [8.986819, 15.450503]), // λ² → ∞: 2 × roots of tan x = x
        ] {
            for r in roots {
                let found = root(l2, r - 1e-3, r + 1e-3);
                assert!((found - r).abs() <= 1e-6, "λ² = {l2}: root {found} vs {r}");
            }
        }
    }

    #[test]
    fn j0_counts_every_clamped_mode_below_omega() {
        // Count the symmetric roots of Δ_s, the antisymmetric (2nπ) and out-of-plane (nπ)
        // poles by scanning, and compare with the closed-form count J0 at many ω.
        for l2 in [0.0, 0.5, 4.0 * PI * PI, 60.0, 500.0, 1e5] {
            let c = cable(l2);
            let wmax = 60.0;
            let mut sym = Vec::new();
            if l2 > 0.0 {
                let mut x = 1e-3;
                let step = 1e-3;
                while x < c.omega_bar(wmax) {
                    if delta(l2, x) * delta(l2, x + step) < 0.0 {
                        sym.push(root(l2, x, x + step));
                    }
                    x += step;
                }
            } else {
                let mut n = 1.0;
                while (2.0 * n - 1.0) * PI < c.omega_bar(wmax) {
                    sym.push((2.0 * n - 1.0) * PI);
                    n += 1.0;
                }
            }
            for k in 1..600 {
                let w = wmax * k as f64 / 600.0;
                let xb = c.omega_bar(w);
                let expect = sym.iter().filter(|&&r| r < xb).count()
                    + (xb / (2.0 * PI)).floor() as usize
                    + (xb / PI).floor() as usize;
                assert_eq!(c.j0(w) as usize, expect, "λ² = {l2}, ω̄ = {xb}");
            }
        }
    }

    #[test]
    fn free_free_coupling_is_the_string_at_zero_frequency() {
        let c = cable(10.0);
        let e = c.local(1e-9);
        assert!((e.k24 + c.tension / c.l).abs() <= 1e-9 * c.tension / c.l);
    }

    #[test]
    fn free_free_matrix_is_symmetric_and_its_clamped_b_block_is_the_3x3() {
        for l2 in [0.0, 3.0, 80.0] {
            let c = cable(l2);
            for w in [1e-3, 4.0, 11.0, 27.0] {
                let k = c.free_free(w);
                assert!((k - k.transpose()).amax() == 0.0);
                // A clamped: the B block (rows/cols 3..6) is the 3×3 DSM at B.
                let e = c.local(w);
                let b = k.fixed_view::<3, 3>(3, 3);
                let expect = Matrix3::new(e.ka, e.kapsi, 0.0, e.kapsi, e.kww, 0.0, 0.0, 0.0, e.kvv);
                assert!((b - expect).amax() <= 1e-12 * expect.amax());
            }
            // Static limit: rigid translations of both ends cost no force (massless string
            // with constant axial stiffness): K (1,0,0,1,0,0) = 0 and K (0,1,0,0,1,0) = 0.
            let k = c.free_free(1e-9);
            let t = nalgebra::Vector6::new(1.0, 0.0, 0.0, 1.0, 0.0, 0.0);
            let n = nalgebra::Vector6::new(0.0, 1.0, 0.0, 0.0, 1.0, 0.0);
            let v = nalgebra::Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 1.0);
            for u in [t, n, v] {
                assert!((k * u).amax() <= 1e-9 * k.amax(), "{}", k * u);
            }
        }
    }

    #[test]
    fn static_limit_and_taut_string() {
        let c = cable(4.0);
        let e = c.local(1e-9);
        assert!((e.ka - c.ea / c.le / (1.0 + 4.0 / 12.0)).abs() < 1e-9 * e.ka);
        assert!((e.kww - c.tension / c.l).abs() < 1e-9 * e.kww);
        assert!((e.kvv - c.tension / c.l).abs() < 1e-9 * e.kvv);
        assert!(e.kapsi.abs() < 1e-9 * e.ka);
        // λ = 0: transverse (T/l) ω̄ cot ω̄ both ways.
        let s = cable(0.0);
        for w in [3.0, 17.0, 40.0] {
            let e = s.local(w);
            let x = s.omega_bar(w);
            let cot = s.tension / s.l * x / x.tan();
            assert!((e.kvv - cot).abs() <= 1e-9 * cot.abs().max(1.0));
            // The in-plane normal stiffness of a taut string clamped at A: same.
            assert!(
                (e.kww - cot).abs() <= 1e-9 * cot.abs().max(1.0),
                "{} vs {cot}",
                e.kww
            );
        }
    }

    #[test]
    fn series_and_direct_forms_agree_at_the_switch() {
        for x in [0.5f64, 0.9, 1.0, 1.1] {
            let (a, b) = (fgh3_series(x), fgh3_direct(x, &Trig::new(x)));
            // The direct forms lose ~eps/x² to cancellation; the series truncates below 1e-20.
            for (u, v) in [(a.0, b.0), (a.1, b.1), (a.2, b.2)] {
                assert!((u - v).abs() <= 1e-14, "x = {x}: {u} vs {v}");
            }
            let z = Complex64::new(x, 0.3);
            let (c, d) = (fgh3_series(z), fgh3_direct(z, &Trig::new(z)));
            assert!((c.0 - d.0).norm() <= 1e-14 && (c.1 - d.1).norm() <= 1e-14);
        }
    }

    #[test]
    fn negative_count_matches_eigenvalues() {
        let mut state = 7u64;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for n in 1..8 {
            for _ in 0..200 {
                let a = DMatrix::from_fn(n, n, |_, _| rnd());
                let s = (&a + a.transpose()) * 0.5;
                let expect = s
                    .clone()
                    .symmetric_eigenvalues()
                    .iter()
                    .filter(|&&v| v < 0.0)
                    .count();
                assert_eq!(negative_count(&s) as usize, expect);
            }
        }
        // Zero diagonal (forces 2×2 pivots).
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 1.0, 0.0]);
        assert_eq!(negative_count(&a), 1);
    }
}
