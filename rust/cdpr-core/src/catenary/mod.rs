//! The elastic catenary (Irvine) model of one heavy, extensible cable.
//!
//! Conventions (docs/conventions.md#sign-of-the-cable-forces, docs/catenary.md): the cable runs from its exit point A (the origin of its
//! vertical plane) to the platform attachment B at in-plane coordinates `(x, z)`, `x ≥ 0`
//! horizontal, `z` vertical (up). `(fx, fz)` is the force applied **by the platform on the cable
//! at B**, i.e. the tension vector at B. `w` is the weight per unstrained length [N/m], `ea` the
//! axial rigidity [N], `l0` the unstrained length [m]. The vertical force at A is
//! `fa = fz - w l0`.
//!
//! Every formula is evaluated in the stable forms of docs/catenary.md#stable-evaluation: no catastrophic cancellation for light,
//! taut cables, exact at `w = 0` (the straight elastic spring) and at `fx = 0` (vertical cable).

use crate::error::{check_finite, check_non_negative, check_positive, CdprError};
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

pub mod batch;

/// Material and length of one cable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cable {
    /// Unstrained length `L0` [m], > 0.
    pub l0: f64,
    /// Weight per unstrained length `w = ρ g` [N/m], ≥ 0.
    pub weight: f64,
    /// Axial rigidity `EA` [N], > 0.
    pub ea: f64,
}

impl Cable {
    /// A validated cable.
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] naming `l0`, `weight` or `ea` when it is NaN, infinite or out of
    /// range (`l0 > 0`, `weight ≥ 0`, `ea > 0`).
    pub fn new(l0: f64, weight: f64, ea: f64) -> Result<Self, CdprError> {
        let c = Cable { l0, weight, ea };
        c.validate()?;
        Ok(c)
    }

    /// Check the ranges of the fields (see [`Cable::new`]).
    ///
    /// # Errors
    /// As [`Cable::new`].
    pub fn validate(&self) -> Result<(), CdprError> {
        check_positive("l0", self.l0)?;
        check_non_negative("weight", self.weight)?;
        check_positive("ea", self.ea)?;
        Ok(())
    }
}

/// `√(a² + b²)`: the plain formula where it cannot overflow or underflow (an order of
/// magnitude faster than `hypot`, same accuracy to an ulp there), `hypot` elsewhere.
#[inline]
fn norm2(a: f64, b: f64) -> f64 {
    let m = a.abs().max(b.abs());
    if m > 1e-150 && m < 1e150 {
        (a * a + b * b).sqrt()
    } else {
        a.hypot(b)
    }
}

/// `asinh(t)`, as `ln1p(|t| + t²/(1 + √(1 + t²)))` with the sign of `t` (the form of the
/// standard library's, free of cancellation at small `|t|`) but with the square root in place
/// of its `hypot`, which costs several times more and is not needed below `|t| = 1e150`;
/// `ln|t| + ln 2` above, where `√(1 + t²) = |t|` in `f64`.
#[inline]
pub(crate) fn asinh(t: f64) -> f64 {
    let a = t.abs();
    let v = if a < 1e150 {
        (a + a * a / (1.0 + (1.0 + a * a).sqrt())).ln_1p()
    } else {
        a.ln() + std::f64::consts::LN_2
    };
    v.copysign(t)
}

/// `asinh(t)/t`, exact at `t = 0`.
#[inline]
fn asinhc(t: f64) -> f64 {
    if t.abs() < 1e-4 {
        let t2 = t * t;
        1.0 - t2 / 6.0 + 3.0 * t2 * t2 / 40.0
    } else {
        asinh(t) / t
    }
}

/// The outputs of a [`State`], checked finite by [`State::outputs`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateOutputs {
    /// End point `(x_B, z_B)` [m].
    pub endpoint: Vector2<f64>,
    /// Flexibility `∂(x_B, z_B)/∂(fx, fz)` [m/N].
    pub flexibility: Matrix2<f64>,
    /// End-point sensitivity to the unstrained length [-].
    pub dendpoint_dl0: Vector2<f64>,
    /// Strained arc length [m].
    pub strained_length: f64,
}

/// Everything derived from the end force of one cable; the building block of the end point,
/// the flexibility and the tensions. Construct with [`State::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// Horizontal force at B [N] (≥ 0).
    pub fx: f64,
    /// Vertical force at B [N].
    pub fz: f64,
    /// Vertical force at A, `fz - w l0` [N].
    pub fa: f64,
    /// Tension at the platform, `|(fx, fz)|` [N].
    pub tau_b: f64,
    /// Tension at the exit point, `|(fx, fa)|` [N].
    pub tau_a: f64,
    /// `P = [asinh(fz/fx) - asinh(fa/fx)]/w` [m/N], stable form (→ `l0/τ` as `w → 0`).
    pub p: f64,
    /// `G = (fz/τ_B - fa/τ_A)/w` [m/N], stable form.
    pub g: f64,
    /// `(τ_B - τ_A)/(w l0) = (fz + fa)/(τ_B + τ_A)` [-].
    pub s: f64,
    /// The cable.
    pub cable: Cable,
}

impl State {
    /// Evaluate the catenary terms for the end force `(fx, fz)` on `cable` (assumed validated).
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] for a non-finite force, `fx < 0`, or `fx = 0` when `fz` and
    /// `fa` are not of one strict sign (a vertical cable must be taut along its whole length).
    pub fn new(fx: f64, fz: f64, cable: &Cable) -> Result<Self, CdprError> {
        check_non_negative("fx", fx)?;
        check_finite("fz", fz)?;
        Self::unchecked(fx, fz, cable)
    }

    fn unchecked(fx: f64, fz: f64, cable: &Cable) -> Result<Self, CdprError> {
        let Cable { l0, weight: w, .. } = *cable;
        let fa = fz - w * l0;
        let tau_b = norm2(fx, fz);
        let tau_a = norm2(fx, fa);
        let lowest_inside = fz > 0.0 && fa < 0.0;
        if fx == 0.0 && !((fz < 0.0 && fa < 0.0) || (fz > 0.0 && fa > 0.0)) {
            return Err(CdprError::invalid(
                "fx",
                fx,
                "a vertical cable (fx = 0) needs fz and fz - weight*l0 of one strict sign",
            ));
        }
        let (p, g) = if fx > 0.0 && fz.abs().max(fa.abs()) <= 1e-8 * fx {
            // Vertical forces negligible against fx (a taut, nearly level, light cable): the
            // series of either branch in α = fa/fx, β = fz/fx, exact to O(α⁴) (< 1e-32). It
            // stays exact where w is so small that the products below would go subnormal.
            let (al, be) = (fa / fx, fz / fx);
            let m = al * al + al * be + be * be;
            (l0 / fx * (1.0 - m / 6.0), l0 / fx * (1.0 - m / 2.0))
        } else if lowest_inside {
            // The lowest point lies inside the span: both asinh terms add, no cancellation,
            // and w > 0 because fz > fa.
            (
                (asinh(fz / fx) - asinh(fa / fx)) / w,
                (fz / tau_b - fa / tau_a) / w,
            )
        } else {
            // fz and fa of one sign (or zero): the difference of asinh rewritten without
            // cancellation, q = (fz + fa)/(fz τ_A + fa τ_B) > 0, finite at fx = 0 and w = 0.
            let den = fz * tau_a + fa * tau_b;
            let q = if den != 0.0 {
                (fz + fa) / den
            } else {
                1.0 / tau_b
            };
            (
                l0 * q * asinhc(w * l0 * q),
                l0 * fx * fx * q / (tau_a * tau_b),
            )
        };
        let s = (fz + fa) / (tau_b + tau_a);
        Ok(State {
            fx,
            fz,
            fa,
            tau_b,
            tau_a,
            p,
            g,
            s,
            cable: *cable,
        })
    }

    /// End point `(x_B, z_B)` [m] relative to A.
    #[inline]
    #[must_use]
    pub fn endpoint(&self) -> Vector2<f64> {
        let Cable { l0, ea, .. } = self.cable;
        Vector2::new(
            self.fx * (l0 / ea + self.p),
            l0 * (self.fz + self.fa) / (2.0 * ea) + l0 * self.s,
        )
    }

    /// Flexibility `C = ∂(x_B, z_B)/∂(fx, fz)` [m/N], symmetric positive definite.
    #[inline]
    #[must_use]
    pub fn flexibility(&self) -> Matrix2<f64> {
        let Cable { l0, ea, .. } = self.cable;
        let e = l0 / ea;
        let cxz = -self.fx * l0 * (self.fz + self.fa)
            / (self.tau_a * self.tau_b * (self.tau_a + self.tau_b));
        Matrix2::new(e + self.p - self.g, cxz, cxz, e + self.g)
    }

    /// Sensitivity of the end point to the unstrained length, `∂(x_B, z_B)/∂L0` [-].
    #[inline]
    #[must_use]
    pub fn dendpoint_dl0(&self) -> Vector2<f64> {
        let k = (1.0 + self.tau_a / self.cable.ea) / self.tau_a;
        Vector2::new(k * self.fx, k * self.fa)
    }

    /// Out-of-plane (lateral) stiffness at B, `fx/x_B = 1/(l0/ea + P)` [N/m]; its vertical limit is
    /// the isotropic lateral stiffness of a vertical cable.
    #[inline]
    #[must_use]
    pub fn lateral_stiffness(&self) -> f64 {
        1.0 / (self.cable.l0 / self.cable.ea + self.p)
    }

    /// Every output of the state at once, checked finite: the end point, the flexibility, the
    /// end-point sensitivity to `l0` and the strained length.
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] naming `fx` when an output overflows `f64` (forces so large
    /// against the cable's stiffness and weight that the end point is not representable).
    pub fn outputs(&self) -> Result<StateOutputs, CdprError> {
        let out = StateOutputs {
            endpoint: self.endpoint(),
            flexibility: self.flexibility(),
            dendpoint_dl0: self.dendpoint_dl0(),
            strained_length: self.strained_length(),
        };
        let finite = out.endpoint.iter().all(|v| v.is_finite())
            && out.flexibility.iter().all(|v| v.is_finite())
            && out.dendpoint_dl0.iter().all(|v| v.is_finite())
            && out.strained_length.is_finite();
        if finite {
            Ok(out)
        } else {
            Err(CdprError::invalid(
                "fx",
                self.fx,
                "the end force is so large that the cable's end point or length overflows",
            ))
        }
    }

    /// Strained (stretched) arc length of the cable [m].
    #[must_use]
    pub fn strained_length(&self) -> f64 {
        let State {
            fx,
            fz,
            fa,
            tau_a,
            tau_b,
            p,
            cable,
            ..
        } = *self;
        let Cable { l0, weight: w, ea } = cable;
        // ∫ T ds = (fz τ_B − fa τ_A)/(2w) + fx² P / 2, the first term in a stable form.
        let first = if fz > 0.0 && fa < 0.0 {
            (fz * tau_b - fa * tau_a) / w
        } else {
            let den = fz * tau_b + fa * tau_a;
            if den != 0.0 {
                l0 * (fz + fa) * (fx * fx + fz * fz + fa * fa) / den
            } else {
                l0 * fx
            }
        };
        l0 + (0.5 * first + 0.5 * fx * fx * p) / ea
    }

    /// Point of the cable at unstrained arc length `s` from A (`0 ≤ s ≤ l0`), in-plane [m].
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] naming `s` when it is outside `[0, l0]`.
    pub fn point_at(&self, s: f64) -> Result<Vector2<f64>, CdprError> {
        let l0 = self.cable.l0;
        if !(s.is_finite() && (0.0..=l0).contains(&s)) {
            return Err(CdprError::invalid("s", s, "must lie in [0, l0]"));
        }
        if s == 0.0 {
            return Ok(Vector2::zeros());
        }
        // The piece of cable from A to s is a cable of length s with end force
        // (fx, fz − w (l0 − s)); its fa is this cable's fa.
        let sub = Cable {
            l0: s,
            ..self.cable
        };
        let fz_s = self.fa + self.cable.weight * s;
        Ok(State::unchecked(self.fx, fz_s, &sub)?.endpoint())
    }
}

/// End point `(x_B, z_B)` [m] of a cable with end force `(fx, fz)` [N].
///
/// # Errors
/// [`CdprError::InvalidInput`] naming the offending argument (see [`Cable::new`], [`State::new`]).
pub fn endpoint(fx: f64, fz: f64, cable: &Cable) -> Result<Vector2<f64>, CdprError> {
    cable.validate()?;
    Ok(State::new(fx, fz, cable)?.endpoint())
}

/// Options of the inverse single-cable solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveOptions {
    /// Maximum number of Newton iterations.
    pub max_iter: u32,
    /// Tolerance on the end-point error, relative to the chord.
    pub rtol_position: f64,
    /// Tolerance on the last force step, relative to `max(w l0, τ_B)`.
    pub rtol_force: f64,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            max_iter: 60,
            rtol_position: 1e-12,
            rtol_force: 1e-11,
        }
    }
}

/// Solution of the inverse single-cable problem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution {
    /// The catenary state at the solution (forces, tensions, derived terms).
    pub state: State,
    /// Newton iterations used (0 for the closed-form vertical case).
    pub iterations: u32,
    /// Final end-point error relative to the chord.
    pub residual: f64,
}

/// Start of the inverse solve. Moderate sag: the chord tension `τ` of the elastic parabolic
/// cable, the root of `l0 (1 + τ/EA) − (w cos θ)² l0³/(24 τ²) = chord` (monotone in `τ`), put
/// along the chord plus half the weight. Large sag (`l0` well above the chord, or a sag ratio
/// beyond the parabola's validity): Peyrot–Goulois.
fn initial_force(x: f64, z: f64, cable: &Cable) -> (f64, f64) {
    let Cable { l0, weight: w, ea } = *cable;
    let chord = x.hypot(z);
    let wl = w * l0;
    let wn = w * x / chord;
    let a = wn * wn * l0 * l0 * l0 / 24.0;
    let g = |tau: f64| l0 * tau / ea - a / (tau * tau) - (chord - l0);
    // Newton in ln τ on the increasing function g, from an upper bound of its root (to 1e-4:
    // only a start for the exact solve):
    // T1 + T2 when l0 ≤ chord, min(T2, sqrt(a/(l0 − chord))) otherwise, with T1 = EA (chord −
    // l0)/l0 the straight-spring tension and T2 = (a EA/l0)^(1/3) the level, exactly-long one.
    let t2 = (a * ea / l0).cbrt();
    let mut tau = if chord >= l0 {
        ea * (chord - l0) / l0 + t2
    } else {
        t2.min((a / (l0 - chord)).sqrt())
    }
    .max(f64::MIN_POSITIVE);
    for _ in 0..40 {
        let gt = g(tau);
        let dg = l0 * tau / ea + 2.0 * a / (tau * tau); // τ dg/dτ
        if !(gt.is_finite() && dg > 0.0) {
            break;
        }
        let step = (-gt / dg).clamp(-2.0, 2.0);
        tau *= step.exp();
        if step.abs() < 1e-4 {
            break;
        }
    }
    let sag_ratio = wn * l0 / tau;
    let use_straight = tau.is_finite() && tau > 0.0 && (w == 0.0 || sag_ratio < 0.5);
    if !use_straight && l0 > chord && w > 0.0 && x > 0.0 {
        let r = (l0 * l0 - z * z) / (x * x) - 1.0;
        let lam = if r.is_finite() && r > 0.0 {
            (3.0 * r).sqrt().clamp(0.2, 1e6)
        } else {
            0.2
        };
        let fx = (w * x / (2.0 * lam)).abs();
        let fz = 0.5 * w * (z / lam.tanh() + l0);
        if fx > 0.0 && fx.is_finite() && fz.is_finite() {
            return (fx, fz);
        }
    }
    let tau0 = if use_straight {
        tau
    } else {
        (ea * (chord / l0 - 1.0)).max(wl)
    }
    .max(f64::MIN_POSITIVE);
    (
        (tau0 * x / chord).max(f64::MIN_POSITIVE),
        tau0 * z / chord + 0.5 * wl,
    )
}

/// Inverse problem of one cable: the end force `(fx, fz)` [N] that puts B at `(x, z)` [m]
/// relative to A, for unstrained length `cable.l0`.
///
/// Newton on the end-point equations with the analytic flexibility, a backtracking line search,
/// step control keeping `fx > 0`, and convergence judged on both the end-point error (relative
/// to the chord) and the force step (relative to `max(w l0, τ_B)`). An exactly vertical cable
/// (`x = 0`) is solved in closed form.
///
/// ```
/// use cdpr_core::catenary::{endpoint, solve, Cable, SolveOptions};
/// // 10 m of 1 N/m cable, EA = 1e6 N, B at 8 m across and 2 m up from A.
/// let cable = Cable::new(10.0, 1.0, 1e6)?;
/// let sol = solve(8.0, 2.0, &cable, &SolveOptions::default())?;
/// // The end force found puts B back where asked (the forward map, `endpoint`).
/// let b = endpoint(sol.state.fx, sol.state.fz, &cable)?;
/// assert!((b[0] - 8.0).abs() < 1e-10 && (b[1] - 2.0).abs() < 1e-10);
/// // The vertical forces at the two ends differ by the cable weight w l0.
/// assert!((sol.state.fz - sol.state.fa - 10.0).abs() < 1e-12);
/// # Ok::<(), cdpr_core::CdprError>(())
/// ```
///
/// # Errors
/// - [`CdprError::InvalidInput`] naming `x`, `z`, `l0`, `weight` or `ea` (also for coincident
///   end points, `x < 0`).
/// - [`CdprError::Slack`] when the cable cannot be taut: weightless with `l0 ≥` chord, or
///   vertical and too long.
/// - [`CdprError::Degenerate`] for an exactly vertical span with `l0` longer than the hanging
///   length (the cable would fold onto itself).
/// - [`CdprError::NotConverged`] with the iterations and the residual. Never a silent fallback.
pub fn solve(x: f64, z: f64, cable: &Cable, opts: &SolveOptions) -> Result<Solution, CdprError> {
    solve_from(x, z, cable, opts, None)
}

/// [`solve`] from a given starting force `(fx, fz)` (e.g. the previous solution in a
/// continuation); `None` uses the built-in start. A start with `fx ≤ 0` is ignored.
///
/// # Errors
/// As [`solve`].
pub fn solve_from(
    x: f64,
    z: f64,
    cable: &Cable,
    opts: &SolveOptions,
    start: Option<(f64, f64)>,
) -> Result<Solution, CdprError> {
    check_non_negative("x", x)?;
    check_finite("z", z)?;
    cable.validate()?;
    let chord = x.hypot(z);
    if chord == 0.0 {
        return Err(CdprError::invalid(
            "x, z",
            0.0,
            "coincident end points (zero span)",
        ));
    }
    let Cable { l0, weight: w, ea } = *cable;
    if w == 0.0 && l0 >= chord {
        return Err(CdprError::slack(format!(
            "weightless cable with l0 = {l0} m not shorter than the chord {chord} m"
        )));
    }
    if x == 0.0 {
        return solve_vertical(z, cable);
    }
    let floor = 8.0 * f64::EPSILON * (x + z.abs() + l0);
    let tol_pos = (opts.rtol_position * chord).max(floor);
    let (fx0, fz0) = match start {
        Some((fx, fz)) if fx > 0.0 && fx.is_finite() && fz.is_finite() => (fx, fz),
        _ => initial_force(x, z, cable),
    };
    let target = Vector2::new(x, z);
    let mut st = State::new(fx0, fz0, cable)?;
    let mut r = st.endpoint() - target;
    let mut rn = r.norm();
    let mut it = 0u32;
    while it < opts.max_iter {
        if rn <= floor {
            break;
        }
        it += 1;
        let c = st.flexibility();
        let det = c[(0, 0)] * c[(1, 1)] - c[(0, 1)] * c[(1, 0)];
        if !(det.is_finite() && det > 0.0) {
            break;
        }
        let step = Vector2::new(
            -(c[(1, 1)] * r[0] - c[(0, 1)] * r[1]) / det,
            -(-c[(1, 0)] * r[0] + c[(0, 0)] * r[1]) / det,
        );
        let mut alpha = 1.0f64;
        if st.fx + step[0] < 0.1 * st.fx {
            alpha = 0.9 * st.fx / (-step[0]);
        }
        let mut accepted = None;
        for _ in 0..60 {
            let fx = st.fx + alpha * step[0];
            let fz = st.fz + alpha * step[1];
            if fx > 0.0 {
                if let Ok(trial) = State::unchecked(fx, fz, cable) {
                    let rt = trial.endpoint() - target;
                    let rtn = rt.norm();
                    if rtn.is_finite() && (rtn < rn || rtn <= tol_pos) {
                        accepted = Some((trial, rt, rtn));
                        break;
                    }
                }
            }
            alpha *= 0.5;
        }
        let Some((trial, rt, rtn)) = accepted else {
            break; // no decrease possible: judged below
        };
        let df = alpha * step.norm();
        st = trial;
        r = rt;
        rn = rtn;
        let scale = (w * l0).max(st.tau_b);
        if rn <= tol_pos && df <= opts.rtol_force * scale {
            break;
        }
    }
    let scale = (w * l0).max(st.tau_b);
    let converged = rn <= floor || (rn <= tol_pos && it < opts.max_iter) || rn <= tol_pos * 1e-2;
    if converged && st.fx > 0.0 && scale.is_finite() {
        Ok(Solution {
            state: st,
            iterations: it,
            residual: rn / chord,
        })
    } else {
        Err(CdprError::NotConverged {
            what: format!("catenary solve (x = {x}, z = {z}, l0 = {l0}, weight = {w}, ea = {ea})"),
            iterations: it,
            residual: rn / chord,
        })
    }
}

/// Closed-form solve of an exactly vertical cable (`x = 0`).
fn solve_vertical(z: f64, cable: &Cable) -> Result<Solution, CdprError> {
    let Cable { l0, weight: w, ea } = *cable;
    // With fx = 0 and fz, fa of one sign σ: z = σ l0 + l0 (2 fz − w l0)/(2 ea).
    let sigma = z.signum();
    let fz = ea * (z - sigma * l0) / l0 + 0.5 * w * l0;
    let fa = fz - w * l0;
    let ok = if sigma < 0.0 { fz < 0.0 } else { fa > 0.0 };
    if !ok {
        let context = format!(
            "vertical span z = {z} m with l0 = {l0} m, weight = {w} N/m, ea = {ea} N: \
             the cable would be slack at {}",
            if sigma < 0.0 { "B" } else { "A" }
        );
        return if l0 > z.abs() {
            Err(CdprError::degenerate(context))
        } else {
            Err(CdprError::slack(context))
        };
    }
    let state = State::new(0.0, fz, cable)?;
    let res = (state.endpoint()[1] - z).abs() / z.abs();
    Ok(Solution {
        state,
        iterations: 0,
        residual: res,
    })
}

/// Unit vectors and in-plane span of the vertical plane through A and B.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CablePlane {
    /// Local x: horizontal unit vector from A towards B (arbitrary `e_x` for a vertical cable).
    pub u: Vector3<f64>,
    /// Local y: `e_z × u`.
    pub v: Vector3<f64>,
    /// Horizontal span `x_B` [m].
    pub x: f64,
    /// Vertical span `z_B` [m].
    pub z: f64,
}

impl CablePlane {
    /// The plane of the cable from exit point `a` to attachment `b` (world frame, z up).
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] naming `exit_point` / `attachment` for non-finite coordinates,
    /// or both for coincident points.
    pub fn new(a: &Vector3<f64>, b: &Vector3<f64>) -> Result<Self, CdprError> {
        for k in 0..3 {
            check_finite("exit_point", a[k])?;
            check_finite("attachment", b[k])?;
        }
        let d = b - a;
        let xh = d[0].hypot(d[1]);
        let z = d[2];
        if xh.hypot(z) == 0.0 {
            return Err(CdprError::invalid(
                "exit_point, attachment",
                0.0,
                "coincident end points (zero span)",
            ));
        }
        // A horizontal offset below ~1e-14 of the span is rounding noise: treat as vertical.
        let (u, x) = if xh <= 1e-14 * z.abs() {
            (Vector3::x(), 0.0)
        } else {
            (Vector3::new(d[0] / xh, d[1] / xh, 0.0), xh)
        };
        let v = Vector3::new(-u[1], u[0], 0.0);
        Ok(CablePlane { u, v, x, z })
    }

    /// World-frame vector of in-plane components `(h, vz)`: `h u + vz e_z`.
    #[inline]
    #[must_use]
    pub fn to_world(&self, h: f64, vz: f64) -> Vector3<f64> {
        self.u * h + Vector3::z() * vz
    }

    /// Rotation from local `(u, v, e_z)` to world.
    #[inline]
    #[must_use]
    pub fn rotation(&self) -> Matrix3<f64> {
        Matrix3::from_columns(&[self.u, self.v, Vector3::z()])
    }
}

/// 3×3 world-frame restoring stiffness at B [N/m] (`δ(force on cable at B) = K δB`), docs/catenary.md#stiffness-at-b:
/// the inverse of the in-plane flexibility, and the lateral stiffness `fx/x_B` out of plane.
///
/// # Errors
/// [`CdprError::Degenerate`] if the flexibility is singular (cannot happen for a valid state).
pub fn stiffness_world(state: &State, plane: &CablePlane) -> Result<Matrix3<f64>, CdprError> {
    let kc = state
        .flexibility()
        .try_inverse()
        .ok_or_else(|| CdprError::degenerate("singular cable flexibility"))?;
    let kloc = Matrix3::new(
        kc[(0, 0)],
        0.0,
        kc[(0, 1)],
        0.0,
        state.lateral_stiffness(),
        0.0,
        kc[(1, 0)],
        0.0,
        kc[(1, 1)],
    );
    let r = plane.rotation();
    Ok(r * kloc * r.transpose())
}

/// A cable solved between two points in space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialCable {
    /// The cable plane.
    pub plane: CablePlane,
    /// The in-plane solution.
    pub solution: Solution,
}

impl SpatialCable {
    /// Solve the cable from exit point `a` to attachment `b` (world frame).
    ///
    /// # Errors
    /// As [`CablePlane::new`] and [`solve`].
    pub fn solve(
        a: &Vector3<f64>,
        b: &Vector3<f64>,
        cable: &Cable,
        opts: &SolveOptions,
    ) -> Result<Self, CdprError> {
        let plane = CablePlane::new(a, b)?;
        let solution = solve(plane.x, plane.z, cable, opts)?;
        Ok(SpatialCable { plane, solution })
    }

    /// World-frame force applied by the platform on the cable at B [N] (the cable pulls the
    /// platform with the opposite force).
    #[must_use]
    pub fn force_world(&self) -> Vector3<f64> {
        let s = &self.solution.state;
        self.plane.to_world(s.fx, s.fz)
    }

    /// World-frame 3×3 stiffness at B [N/m].
    ///
    /// # Errors
    /// As [`stiffness_world`].
    pub fn stiffness_world(&self) -> Result<Matrix3<f64>, CdprError> {
        stiffness_world(&self.solution.state, &self.plane)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn state(fx: f64, fz: f64, l0: f64, rho: f64, ea: f64) -> State {
        State::new(fx, fz, &Cable::new(l0, rho * 9.81, ea).unwrap()).unwrap()
    }

    /// `value` equals the printed reference to half a unit of its last printed digit.
    fn matches_printed(value: f64, printed: &str) {
        let reference: f64 = printed.parse().unwrap();
        let (mantissa, exp) = match printed.split_once('e') {
            Some((m, e)) => (m, e.parse::<i32>().unwrap()),
            None => (printed, 0),
        };
        let decimals = i32::try_from(mantissa.split_once('.').map_or(0, |(_, d)| d.len())).unwrap();
        let tol = 0.5 * 10f64.powi(exp - decimals) * (1.0 + 1e-9);
        assert!(
            (value - reference).abs() <= tol,
            "{value} differs from the printed reference {printed} by more than {tol:e}"
        );
    }

    #[test]
    fn reference_endpoints_and_flexibilities() {
        // The single-cable reference table of docs/references.md#single-cable-reference-table,
        // each value to the digits printed there.
        let cases = [
            (
                100.0,
                -30.0,
                10.0,
                0.5,
                1e5,
                ["8.76758929", "-4.70843271"],
                ["0.0198283342", "0.0353384817", "0.0679475588"],
            ),
            (
                100.0,
                20.0,
                10.0,
                0.5,
                1e5,
                ["9.90300729", "-0.43952894"],
                ["0.0021730988", "0.0041345730", "0.0969569741"],
            ),
            (
                5.0,
                -200.0,
                3.0,
                0.1,
                2e5,
                ["0.07450562", "-3.00209859"],
                ["0.0148919608", "0.0003692207", "2.41635884e-5"],
            ),
            (
                500.0,
                -500.0,
                4.0,
                1e-6,
                2e5,
                ["2.83842707", "-2.83842718"],
                ["0.0028484272", "0.0028284271", "0.0028484270"],
            ),
        ];
        for (fx, fz, l0, rho, ea, xz, c) in cases {
            let s = state(fx, fz, l0, rho, ea);
            let e = s.endpoint();
            matches_printed(e[0], xz[0]);
            matches_printed(e[1], xz[1]);
            let f = s.flexibility();
            matches_printed(f[(0, 0)], c[0]);
            matches_printed(f[(0, 1)], c[1]);
            matches_printed(f[(1, 0)], c[1]);
            matches_printed(f[(1, 1)], c[2]);
        }
    }

    #[test]
    fn reference_inverse_solve() {
        let cable = Cable::new(9.0, 0.5 * 9.81, 1e5).unwrap();
        let sol = solve(8.0, -3.0, &cable, &SolveOptions::default()).unwrap();
        assert_relative_eq!(sol.state.fx, 32.68390866, max_relative = 1e-9);
        assert_relative_eq!(sol.state.fz, 8.37962968, max_relative = 1e-9);
        assert!(sol.iterations <= 12, "{} iterations", sol.iterations);
    }

    #[test]
    fn near_taut_mooring_case_has_no_spring_fallback_error() {
        // Lower end at the origin, upper end at (x, z): here A is the upper end, B the lower one.
        let (xu, zu) = (246.22420940032947, 263.55766330843164);
        let cable = Cable::new(360.63566262396927, 3.08735, 7e8).unwrap();
        let sol = solve(xu, -zu, &cable, &SolveOptions::default()).unwrap();
        let s = sol.state;
        assert_relative_eq!(s.fx, 58377.241423, max_relative = 1e-9);
        // Vertical force at the lower end (B) points down, at the upper end (A) it carries more.
        assert_relative_eq!(-s.fz, 61931.004443, max_relative = 1e-9);
        assert_relative_eq!(-s.fa, 63044.412956, max_relative = 1e-9);
    }

    #[test]
    fn weightless_cable_is_the_straight_spring() {
        let ea = 2e5;
        let l0 = 3.0;
        let (fx, fz) = (300.0, -400.0);
        let s = State::new(fx, fz, &Cable::new(l0, 0.0, ea).unwrap()).unwrap();
        let tau = 500.0;
        let l = l0 * (1.0 + tau / ea);
        let e = s.endpoint();
        assert_relative_eq!(e[0], l * 0.6, max_relative = 1e-15);
        assert_relative_eq!(e[1], -l * 0.8, max_relative = 1e-15);
        assert_relative_eq!(s.strained_length(), l, max_relative = 1e-15);
        // Stiffness: (EA/L0) e eᵀ + (τ/l)(I − e eᵀ).
        let plane = CablePlane::new(&Vector3::zeros(), &Vector3::new(e[0], 0.0, e[1])).unwrap();
        let k = stiffness_world(&s, &plane).unwrap();
        let d = Vector3::new(0.6, 0.0, -0.8);
        let expect =
            d * d.transpose() * (ea / l0) + (Matrix3::identity() - d * d.transpose()) * (tau / l);
        for i in 0..3 {
            for j in 0..3 {
                assert!((k[(i, j)] - expect[(i, j)]).abs() <= 1e-10 * ea / l0);
            }
        }
    }

    #[test]
    fn vertical_cable_matches_closed_form() {
        let cable = Cable::new(2.0, 5.0, 1e4).unwrap();
        let sol = solve(0.0, -2.1, &cable, &SolveOptions::default()).unwrap();
        // Mid-length tension EA (l/L0 − 1), B tension lower by w L0 / 2.
        let tau_b = 1e4 * (2.1 / 2.0 - 1.0) - 5.0;
        assert_relative_eq!(-sol.state.fz, tau_b, max_relative = 1e-12);
        assert_eq!(sol.state.fx, 0.0);
        let s = sol.state;
        assert_relative_eq!(s.p, (s.tau_a / s.tau_b).ln() / 5.0, max_relative = 1e-12);
        // A slightly inclined cable converges to the same forces.
        let tilted = solve(1e-9, -2.1, &cable, &SolveOptions::default()).unwrap();
        assert_relative_eq!(tilted.state.fz, s.fz, max_relative = 1e-9);
        // Lateral stiffness isotropic: 1/(l0/EA + P).
        let plane = CablePlane::new(&Vector3::zeros(), &Vector3::new(0.0, 0.0, -2.1)).unwrap();
        let k = stiffness_world(&s, &plane).unwrap();
        assert_relative_eq!(k[(0, 0)], k[(1, 1)], max_relative = 1e-14);
        assert_relative_eq!(k[(0, 0)], 1.0 / (2.0 / 1e4 + s.p), max_relative = 1e-12);
        // Too long: slack or folded, reported, never hidden.
        assert!(matches!(
            solve(0.0, -1.5, &cable, &SolveOptions::default()),
            Err(CdprError::Degenerate { .. })
        ));
        assert!(matches!(
            solve(0.0, 1.5, &cable, &SolveOptions::default()),
            Err(CdprError::Degenerate { .. })
        ));
        // Standing above A, stretched too little to carry its own weight: slack at A.
        assert!(matches!(
            solve(0.0, 2.0001, &cable, &SolveOptions::default()),
            Err(CdprError::Slack { .. })
        ));
    }
}
