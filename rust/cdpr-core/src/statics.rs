//! Robot statics with sagging cables (docs/statics.md): the inverse problem (pose + wrench →
//! tensions and unstrained lengths, minimising Σ τ_B² within the tension bounds), the forward
//! problem (unstrained lengths + wrench → equilibrium pose), for the elastic-catenary model and
//! the classic straight massless-spring model.

use crate::catenary::{solve_from, Cable, CablePlane, SolveOptions, State};
use crate::error::CdprError;
use crate::qp::{dense_bounds, min_norm, min_norm_bounds, Bound, QpError};
use crate::robot::{Pose, Robot};
use crate::state::{
    external_wrench, residual_norm, wrench_residual, CableStatics, Load, Model, Statics,
};
use crate::stiffness::{cartesian, StiffnessModel};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3, Vector6};

/// Tolerances of the robot-level solves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticsOptions {
    /// Maximum outer iterations (SQP steps or forward Newton steps).
    pub max_iter: u32,
    /// Equilibrium tolerance, relative to the platform weight (plus the load).
    pub rtol: f64,
    /// Options of the single-cable solves.
    pub cable: SolveOptions,
}

impl Default for StaticsOptions {
    fn default() -> Self {
        StaticsOptions {
            max_iter: 100,
            rtol: 1e-12,
            cable: SolveOptions::default(),
        }
    }
}

/// Per-cable geometry at a pose.
struct Geometry {
    plane: CablePlane,
    lever: Vector3<f64>,
    chord: f64,
    dir: Vector3<f64>,
}

fn geometry(robot: &Robot, pose: &Pose) -> Result<Vec<Geometry>, CdprError> {
    robot
        .cables()
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let lever = pose.rotation * c.attachment;
            let b = pose.position + lever;
            let plane = CablePlane::new(&c.exit_point, &b)
                .map_err(|e| e.in_cable(i, &robot.cable_label(i)))?;
            let d = b - c.exit_point;
            let chord = d.norm();
            Ok(Geometry {
                plane,
                lever,
                chord,
                dir: d / chord,
            })
        })
        .collect()
}

fn weight_scale(robot: &Robot, load: &Load) -> f64 {
    ((robot.platform().mass + load.added_mass) * robot.gravity())
        .max(load.wrench.fixed_rows::<3>(0).norm())
        .max(load.wrench.fixed_rows::<3>(3).norm() / robot.length_scale())
        .max(1e-9)
}

/// A point of one cable's force curve at platform tension τ: the catenary state and the
/// tangent `d(fx, fz, l0)/dτ` along the curve (span fixed).
#[derive(Clone, Copy, Debug)]
struct CurvePoint {
    state: State,
    tangent: Vector3<f64>,
}

/// The start of [`curve_point`] without a nearby point: `(fx, fz, l0)` of the inextensible
/// catenary through the span `(x, z)` (`x > 0`) with tension `tau` at B on the taut side of
/// its knee, the length then shortened by the mean strain. Along the family of
/// [`catenary_end_tension`], `u = x w/(2 H)`: `τ_B(u) = H cosh(μ + u)` falls with `u` up to
/// the knee, so a Newton iteration in `ln u` from the straight cable's `u` (safeguarded: steps
/// of at most 1, halved while they overshoot the knee) finds it in a few steps. The force at B
/// is `(H, H sinh(μ + u))` and the length `a (sinh(μ + u) − sinh(μ − u))`, `a = H/w` (Irvine
/// 1981, §1.3). `None` where the tension lies below the knee (no taut catenary has it) or the
/// iteration does not settle; weightless cables give the straight cable exactly.
fn taut_catenary(x: f64, z: f64, weight: f64, ea: f64, tau: f64) -> Option<(f64, f64, f64)> {
    let chord = x.hypot(z);
    if !(x > 0.0 && tau > 0.0) {
        return None;
    }
    if weight == 0.0 {
        return Some((tau * x / chord, tau * z / chord, chord / (1.0 + tau / ea)));
    }
    // τ_B(u) and dτ_B/d(ln u), with sinh μ = z u / (x sinh u).
    let eval = |u: f64| {
        let a = x / (2.0 * u);
        let sh = u.sinh();
        let smu = z * u / (x * sh);
        let mu = crate::catenary::asinh(smu);
        let (e, c) = ((mu + u).sinh(), (mu + u).cosh());
        let dsmu = (z / x) * (sh - u * u.cosh()) / (sh * sh);
        let dmu = dsmu / (1.0 + smu * smu).sqrt();
        let t = weight * a * c;
        // d/du [w a cosh(μ + u)] with a' = −a/u, times u.
        let dt = weight * (-a * c + a * u * e * (dmu + 1.0));
        (t, dt, mu, a)
    };
    let mut lu = (x * weight * chord / (2.0 * tau * x)).ln();
    let (mut t, mut dt, mut mu, mut a) = eval(lu.exp());
    for _ in 0..30 {
        if !(dt < 0.0 && t.is_finite()) {
            return None;
        }
        let step = ((t - tau) / dt).clamp(-1.0, 1.0);
        let mut h = 1.0;
        let mut next = None;
        for _ in 0..20 {
            let trial = eval((lu - h * step).exp());
            if trial.1 < 0.0 && trial.0.is_finite() {
                next = Some(trial);
                break;
            }
            h *= 0.5;
        }
        let trial = next?;
        lu -= h * step;
        (t, dt, mu, a) = trial;
        // A start, not an answer: Newton's quadratic convergence has ln u within ~1e-10 of
        // the root after a step this small, and the 3×3 iteration finishes it.
        if (h * step).abs() <= 1e-5 {
            break;
        }
    }
    if (t - tau).abs() > 1e-4 * tau {
        return None;
    }
    let u = lu.exp();
    let h = weight * a;
    let (tb, ta) = (h * (mu + u).cosh(), h * (mu - u).cosh());
    let length = a * ((mu + u).sinh() - (mu - u).sinh());
    Some((
        h,
        h * (mu + u).sinh(),
        length / (1.0 + 0.5 * (tb + ta) / ea),
    ))
}

/// Solve `(fx, fz, l0)` with B at the span of `plane` and tension `tau` at B (3×3 Newton).
fn curve_point(
    plane: &CablePlane,
    weight: f64,
    ea: f64,
    tau: f64,
    start: Option<(f64, f64, f64)>,
    opts: &SolveOptions,
) -> Result<CurvePoint, CdprError> {
    let (x, z) = (plane.x, plane.z);
    let chord = x.hypot(z);
    let slack = || {
        CdprError::slack(format!(
            "no cable length gives tension {tau} N at this pose (span {chord} m, weight \
             {weight} N/m): below the lowest tension of the catenary"
        ))
    };
    if x == 0.0 {
        // Vertical: fx = 0, fz = ±τ, l0 from z = σ l0 + l0 (2 fz − w l0)/(2 EA).
        let sigma = z.signum();
        let fz = sigma * tau;
        let mut l0 = chord / (1.0 + tau / ea);
        for _ in 0..50 {
            let g = sigma * l0 + l0 * (2.0 * fz - weight * l0) / (2.0 * ea) - z;
            let dg = sigma + (fz - weight * l0) / ea;
            let step = g / dg;
            l0 -= step;
            if step.abs() <= 1e-15 * chord {
                break;
            }
        }
        let state = State::new(0.0, fz, &Cable::new(l0, weight, ea)?).map_err(|_| slack())?;
        let c = state.flexibility();
        let db = state.dendpoint_dl0();
        let dl0 = -c[(1, 1)] * sigma / db[1];
        return Ok(CurvePoint {
            state,
            tangent: Vector3::new(0.0, sigma, dl0),
        });
    }
    let (mut fx, mut fz, mut l0) = match start.or_else(|| taut_catenary(x, z, weight, ea, tau)) {
        Some(s) => s,
        None => {
            let l0 = (chord / (1.0 + tau / ea)).max(1e-9 * chord);
            let sol = solve_from(x, z, &Cable::new(l0, weight, ea)?, opts, None)?;
            (sol.state.fx, sol.state.fz, l0)
        }
    };
    let eval = |fx: f64, fz: f64, l0: f64| -> Option<(State, Vector3<f64>)> {
        if !(fx > 0.0 && l0 > 0.0 && fx.is_finite() && fz.is_finite() && l0.is_finite()) {
            return None;
        }
        let s = State::new(fx, fz, &Cable::new(l0, weight, ea).ok()?).ok()?;
        let e = s.endpoint();
        Some((s, Vector3::new(e[0] - x, e[1] - z, s.tau_b - tau)))
    };
    // Squares, not `hypot`: the residuals are small against the chord and the tension.
    let norm = |r: &Vector3<f64>| {
        ((r[0] * r[0] + r[1] * r[1]) / (chord * chord) + (r[2] / tau) * (r[2] / tau)).sqrt()
    };
    let (mut st, mut r) = eval(fx, fz, l0).ok_or_else(slack)?;
    let mut rn = norm(&r);
    let floor = 16.0 * f64::EPSILON * (1.0 + st.cable.l0 / chord);
    let jac = |s: &State| {
        let c = s.flexibility();
        let db = s.dendpoint_dl0();
        Matrix3::new(
            c[(0, 0)],
            c[(0, 1)],
            db[0],
            c[(1, 0)],
            c[(1, 1)],
            db[1],
            s.fx / s.tau_b,
            s.fz / s.tau_b,
            0.0,
        )
    };
    let mut converged = rn <= floor;
    for _ in 0..opts.max_iter {
        if converged {
            break;
        }
        let step = jac(&st).lu().solve(&(-r)).ok_or_else(slack)?;
        let mut alpha = 1.0;
        let mut accepted = None;
        for _ in 0..40 {
            if let Some((s, rt)) = eval(
                fx + alpha * step[0],
                fz + alpha * step[1],
                l0 + alpha * step[2],
            ) {
                let rtn = norm(&rt);
                if rtn < rn || rtn <= floor {
                    accepted = Some((s, rt, rtn));
                    break;
                }
            }
            alpha *= 0.5;
        }
        let Some((s, rt, rtn)) = accepted else {
            break;
        };
        let small_step =
            alpha * step[0].hypot(step[1]) <= 1e-12 * tau && alpha * step[2].abs() <= 1e-13 * chord;
        st = s;
        r = rt;
        rn = rtn;
        fx = s.fx;
        fz = s.fz;
        l0 = s.cable.l0;
        converged = rn <= floor || (rn <= 1e-13 && small_step);
    }
    if !converged && rn > 1e-12 {
        // The requested tension lies below the lowest this cable can have here, or Newton
        // failed: say so, never return an inexact point.
        return Err(slack());
    }
    let tangent = jac(&st)
        .lu()
        .solve(&Vector3::new(0.0, 0.0, 1.0))
        .ok_or_else(slack)?;
    Ok(CurvePoint { state: st, tangent })
}

/// A point of a cable's force curve over a swivelling exit pulley (docs/pulleys.md): the
/// swivel and wrap angles, the pulley geometry there, the catenary from the departure point A
/// to B with tension `tau` at B, and the unstrained lengths.
#[derive(Clone, Copy, Debug)]
pub struct PulleyCurvePoint {
    /// Swivel angle ψ [rad].
    pub psi: f64,
    /// Wrap angle β [rad].
    pub beta: f64,
    /// Pulley geometry at (ψ, β): centre, departure point A, tangent.
    pub geometry: crate::pulley::PulleyGeometry,
    /// The vertical plane of the free span, from A to B.
    pub plane: CablePlane,
    /// The free span's catenary (its `l0` is the free span's unstrained length).
    pub state: State,
    /// Unstrained length of the wrapped part, `r β/(1 + τ_A/EA)` [m].
    pub wrapped_l0: f64,
}

impl PulleyCurvePoint {
    /// Unstrained length counted from the exit point D (wrapped part plus free span) [m]: the
    /// length a winch commands.
    #[must_use]
    pub fn total_l0(&self) -> f64 {
        self.wrapped_l0 + self.state.cable.l0
    }

    /// Force of the cable on the platform at B, world frame [N].
    #[must_use]
    pub fn force_on_platform(&self) -> Vector3<f64> {
        -self.plane.to_world(self.state.fx, self.state.fz)
    }
}

/// The cable from the exit point `d` over `pulley` to the attachment `b` with tension `tau` at
/// B, as an elastic catenary from the departure point A (docs/pulleys.md): the swivel and wrap
/// angles (ψ, β) where the catenary's unit tangent at A equals the pulley's tangent `t(ψ, β)`,
/// two conditions (B in the vertical plane through A that contains `t`, and `t`'s slope). A
/// Newton iteration on (ψ, β) from the straight cable's closed form, its 2×2 Jacobian by
/// forward differences (step 1e-7 rad: the iteration contracts by about that per step), each
/// evaluation a force-curve point ([`curve_point`]) on the span A–B, warm-started.
///
/// # Errors
/// [`CdprError::Infeasible`] for an attachment inside the pulley's circle or a vertical
/// departure tangent; [`CdprError::Slack`] below the free span's lowest tension;
/// [`CdprError::NotConverged`] if the angles do not settle.
#[allow(clippy::too_many_arguments)]
pub fn pulley_curve_point(
    d: &Vector3<f64>,
    pulley: &crate::pulley::Pulley,
    b: &Vector3<f64>,
    weight: f64,
    ea: f64,
    tau: f64,
    opts: &SolveOptions,
) -> Result<PulleyCurvePoint, CdprError> {
    let (psi, beta, geometry, plane, state) = pulley_angles(d, pulley, b, |plane, _, warm| {
        Ok(curve_point(plane, weight, ea, tau, warm, opts)?.state)
    })?;
    Ok(PulleyCurvePoint {
        psi,
        beta,
        geometry,
        plane,
        state,
        wrapped_l0: pulley.radius * beta / (1.0 + state.tau_a / ea),
    })
}

/// The cable from `d` over `pulley` to `b` with the total unstrained length `l0` [m] counted
/// from D (the forward problem's cable): as [`pulley_curve_point`], each evaluation the
/// catenary of the span A–B whose free length is `l0 − r β/(1 + τ_A/EA)`, a fixed point in
/// `τ_A` (its sensitivity `r β/EA` is tiny: two or three passes to 1e-15).
///
/// # Errors
/// As [`pulley_curve_point`]; [`CdprError::InvalidInput`] when the wrap takes the whole length.
pub fn pulley_cable_at_length(
    d: &Vector3<f64>,
    pulley: &crate::pulley::Pulley,
    b: &Vector3<f64>,
    weight: f64,
    ea: f64,
    l0: f64,
    opts: &SolveOptions,
) -> Result<PulleyCurvePoint, CdprError> {
    let r = pulley.radius;
    let (psi, beta, geometry, plane, state) = pulley_angles(d, pulley, b, |plane, beta, warm| {
        let mut tau_a = warm.map_or(0.0, |(fx, fz, l)| fx.hypot(fz - weight * l));
        let mut start = warm.map(|(fx, fz, _)| (fx, fz));
        let mut last = f64::NAN;
        for _ in 0..20 {
            let free = l0 - r * beta / (1.0 + tau_a / ea);
            if free.is_nan() || free <= 0.0 {
                return Err(CdprError::invalid(
                    "unstrained_lengths",
                    l0,
                    "the wrap over the pulley takes the whole unstrained length",
                ));
            }
            let sol = solve_from(
                plane.x,
                plane.z,
                &Cable::new(free, weight, ea)?,
                opts,
                start,
            )?;
            tau_a = sol.state.tau_a;
            start = Some((sol.state.fx, sol.state.fz));
            if (free - last).abs() <= 1e-15 * l0 {
                return Ok(sol.state);
            }
            last = free;
        }
        Err(CdprError::NotConverged {
            what: "length over the pulley".into(),
            iterations: 20,
            residual: f64::NAN,
        })
    })?;
    Ok(PulleyCurvePoint {
        psi,
        beta,
        geometry,
        plane,
        state,
        wrapped_l0: l0 - state.cable.l0,
    })
}

/// The solution of [`pulley_curve_point`] and [`pulley_cable_at_length`].
type PulleyAngles = (f64, f64, crate::pulley::PulleyGeometry, CablePlane, State);

/// Swivel and wrap angles where the catenary of the span from the departure point to `b`
/// leaves along the pulley's tangent (docs/pulleys.md#sagging-cable). `span(plane, β, warm)`
/// gives the free span's catenary in `plane` (from A to B) at wrap angle β, warm-started from
/// `(fx, fz, l0)`. The residual is the catenary's unit tangent at A in the two unit directions
/// ⊥ `t(ψ, β)`; Newton on (ψ, β) from the straight cable's closed form, its Jacobian by forward
/// differences (step 1e-7 rad), halving steps that do not reduce the residual.
fn pulley_angles(
    d: &Vector3<f64>,
    pulley: &crate::pulley::Pulley,
    b: &Vector3<f64>,
    span: impl Fn(&CablePlane, f64, Option<(f64, f64, f64)>) -> Result<State, CdprError>,
) -> Result<PulleyAngles, CdprError> {
    let straight = crate::pulley::straight(d, pulley, b)?;
    let not_converged = |residual: f64, iterations: u32| CdprError::NotConverged {
        what: "pulley swivel and wrap angles".into(),
        iterations,
        residual,
    };
    let eval = |psi: f64, beta: f64, warm: Option<(f64, f64, f64)>| {
        let g = pulley.geometry(d, psi, beta);
        let t = g.tangent;
        let side = Vector3::z().cross(&t);
        let sn = side.norm();
        if sn <= 1e-9 {
            return Err(CdprError::Infeasible {
                cables: Vec::new(),
                context: "the cable leaves the pulley vertically: no plane for its catenary".into(),
            });
        }
        let p1 = side / sn;
        let p2 = t.cross(&p1);
        let plane = CablePlane::new(&g.departure, b)?;
        let s = span(&plane, beta, warm)?;
        let dir = plane.to_world(s.fx, s.fa) / s.tau_a;
        Ok((
            nalgebra::Vector2::new(dir.dot(&p1), dir.dot(&p2)),
            g,
            plane,
            s,
        ))
    };
    let (mut psi, mut beta) = (straight.psi, straight.beta);
    let (mut r, mut g, mut plane, mut st) = eval(psi, beta, None)?;
    let warm = |s: &State| Some((s.fx, s.fz, s.cable.l0));
    let h = 1e-7;
    let mut converged = r.norm() <= 1e-14;
    let mut iterations = 0;
    while !converged && iterations < 50 {
        iterations += 1;
        let (rp, ..) = eval(psi + h, beta, warm(&st))?;
        let (rb, ..) = eval(psi, beta + h, warm(&st))?;
        let jac = nalgebra::Matrix2::from_columns(&[(rp - r) / h, (rb - r) / h]);
        let step = jac
            .lu()
            .solve(&(-r))
            .ok_or_else(|| not_converged(r.norm(), iterations))?;
        let mut alpha = 1.0;
        let mut accepted = None;
        for _ in 0..30 {
            if let Ok(trial) = eval(psi + alpha * step[0], beta + alpha * step[1], warm(&st)) {
                if trial.0.norm() < r.norm() {
                    accepted = Some(trial);
                    break;
                }
            }
            alpha *= 0.5;
        }
        let Some(trial) = accepted else { break };
        psi += alpha * step[0];
        beta += alpha * step[1];
        (r, g, plane, st) = trial;
        converged = r.norm() <= 1e-14 || alpha * step.norm() <= 1e-13;
    }
    if !(converged && r.norm() <= 1e-12) {
        return Err(not_converged(r.norm(), iterations));
    }
    Ok((psi, beta, g, plane, st))
}

fn qp_error(robot: &Robot, e: QpError, nineq_min: usize) -> CdprError {
    let cable = |j: usize| if j < nineq_min { j } else { j - nineq_min };
    let name = |j: usize| {
        let i = cable(j);
        if j < nineq_min {
            format!(
                "{} at tension_min = {} N",
                robot.cable_label(i),
                robot.cables()[i].tension_min
            )
        } else {
            format!(
                "{} at tension_max = {} N",
                robot.cable_label(i),
                robot.cables()[i].tension_max
            )
        }
    };
    match e {
        QpError::Infeasible { violated, active } => {
            let act: Vec<String> = active.iter().map(|&j| name(j)).collect();
            let mut cables = vec![cable(violated)];
            cables.extend(active.iter().map(|&j| cable(j)));
            CdprError::Infeasible {
                cables,
                context: format!(
                    "no tension distribution within the bounds: {} cannot be met{}",
                    name(violated).replace(" at ", " reaching "),
                    if act.is_empty() {
                        String::new()
                    } else {
                        format!(" with {}", act.join(", "))
                    }
                ),
            }
        }
        QpError::Equalities => CdprError::Infeasible {
            context: "the cables cannot balance the wrench at this pose (the wrench matrix is \
                      rank deficient or the wrench lies outside its range)"
                .into(),
            cables: Vec::new(),
        },
        QpError::IterationLimit => CdprError::NotConverged {
            what: "tension-distribution QP".into(),
            iterations: 0,
            residual: f64::NAN,
        },
    }
}

/// Split a tension QP solution's active set into cables at their min / max bounds.
fn active_bounds(active: &[usize], m: usize) -> (Vec<usize>, Vec<usize>) {
    let mut lo: Vec<usize> = active.iter().copied().filter(|&j| j < m).collect();
    let mut hi: Vec<usize> = active
        .iter()
        .copied()
        .filter(|&j| j >= m)
        .map(|j| j - m)
        .collect();
    lo.sort_unstable();
    hi.sort_unstable();
    (lo, hi)
}

/// Tensions, the cables at their lower and upper bounds, and the wrench multipliers.
struct TensionQp {
    y: DVector<f64>,
    lo: Vec<usize>,
    hi: Vec<usize>,
    lambda: DVector<f64>,
}

/// The tension QP `min Σ ½ a_i (τ_i − τ⁰_i)² + τ⁰_i (τ_i − τ⁰_i)` (with `a = 1`:
/// `min ½|τ|²`) s.t. `A τ = b`, `τ ≥ lower`, `slope_i τ_i ≤ rhs_i` (linearised `τ_A ≤ τ_max`).
/// `a_i` is the diagonal Hessian of the Lagrangian along each cable's force curve. Solved as a
/// minimum-norm problem in `z_i = √a_i (τ_i + (1 − a_i) τ⁰_i / a_i)`.
#[allow(clippy::too_many_arguments)]
fn tension_qp(
    robot: &Robot,
    lower: &[f64],
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    hi_slope: &[f64],
    hi_rhs: &[f64],
    hess: &[f64],
    tau0: &[f64],
) -> Result<TensionQp, CdprError> {
    let m = robot.m();
    // y = s z + o
    let sc: Vec<f64> = hess.iter().map(|h| 1.0 / h.sqrt()).collect();
    let off: Vec<f64> = (0..m)
        .map(|i| -(1.0 - hess[i]) * tau0[i] / hess[i])
        .collect();
    let az = DMatrix::from_fn(a.nrows(), m, |r, i| a[(r, i)] * sc[i]);
    let bz = b - a * DVector::from_column_slice(&off);
    // Each inequality bounds one z_i: rows j < m are `τ_i ≥ lower_i`, rows m + i the
    // linearised `τ_A ≤ τ_max` of cable i, dropped where that bound is infinite.
    let bound = |j: usize| {
        if j < m {
            Bound {
                var: j,
                coef: sc[j],
                d: lower[j] - off[j],
            }
        } else {
            let i = j - m;
            Bound {
                var: i,
                coef: -hi_slope[i] * sc[i],
                d: -hi_rhs[i] + hi_slope[i] * off[i],
            }
        }
    };
    let keep: Vec<usize> = (0..2 * m).filter(|&j| bound(j).d.is_finite()).collect();
    let bounds: Vec<Bound> = keep.iter().map(|&j| bound(j)).collect();
    let fast = if bounds.iter().all(|c| c.coef != 0.0 && c.coef.is_finite()) {
        min_norm_bounds(&az, &bz, &bounds)
    } else {
        None
    };
    // The closed-form projections of `min_norm_bounds` where they apply (every pose away from
    // the degenerate cases it declines), else the QR-based general solver on the same problem.
    let sol = fast
        .unwrap_or_else(|| {
            let (c, d) = dense_bounds(&bounds, m);
            min_norm(&az, &bz, &c, &d)
        })
        .map_err(|e| {
            let e = match e {
                QpError::Infeasible { violated, active } => QpError::Infeasible {
                    violated: keep[violated],
                    active: active.iter().map(|&j| keep[j]).collect(),
                },
                other => other,
            };
            qp_error(robot, e, m)
        })?;
    // Multipliers of the wrench equations: z = A_zᵀ λ + Σ u_j n_j.
    let mut r = sol.y.clone();
    for (&k, &u) in sol.active.iter().zip(&sol.multipliers) {
        r[bounds[k].var] -= bounds[k].coef * u;
    }
    // Least squares A_zᵀ λ = r by the normal equations (A_z has full row rank whenever the
    // QP had a solution with independent wrench rows; otherwise no curvature correction).
    let lambda = gram(&az)
        .cholesky()
        .map(|ch| ch.solve(&(&az * &r)))
        .unwrap_or_else(|| DVector::zeros(a.nrows()));
    let y = DVector::from_fn(m, |i, _| sc[i] * sol.y[i] + off[i]);
    let active: Vec<usize> = sol.active.iter().map(|&j| keep[j]).collect();
    let (lo, hi) = active_bounds(&active, m);
    Ok(TensionQp { y, lo, hi, lambda })
}

/// `A Aᵀ` by dot products of rows (the matrices here have at most six rows and a robot's
/// number of columns, too small for a blocked product to pay for its packing).
fn gram(a: &DMatrix<f64>) -> DMatrix<f64> {
    let r = a.nrows();
    let mut g = DMatrix::zeros(r, r);
    for i in 0..r {
        for k in 0..=i {
            let v = a.row(i).dot(&a.row(k));
            g[(i, k)] = v;
            g[(k, i)] = v;
        }
    }
    g
}

/// The minimum-norm solution of `A τ = b` clipped to `[lower, upper]` (`lower` where `A Aᵀ` is
/// singular): the start of the sag-aware iteration when straight cables cannot hold the pose.
fn least_squares_tensions(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    lower: &[f64],
    upper: &[f64],
) -> DVector<f64> {
    let m = a.ncols();
    let tau = gram(a)
        .cholesky()
        .map(|ch| a.transpose() * ch.solve(b))
        .unwrap_or_else(|| DVector::from_column_slice(lower));
    DVector::from_fn(m, |i, _| tau[i].max(lower[i]).min(upper[i].max(lower[i])))
}

/// Rows of the wrench equations: force rows and (rigid) moment rows scaled by 1/L.
fn wrench_rows(robot: &Robot) -> usize {
    robot.dof()
}

/// The wrench column of a cable force `f` at `lever`: force rows, then (rigid platforms) the
/// moment rows scaled by 1/L; the rows past [`wrench_rows`] are zero.
fn column(robot: &Robot, f: &Vector3<f64>, lever: &Vector3<f64>) -> Vector6<f64> {
    if robot.platform().rigid {
        let m = lever.cross(f) / robot.length_scale();
        Vector6::new(f[0], f[1], f[2], m[0], m[1], m[2])
    } else {
        Vector6::new(f[0], f[1], f[2], 0.0, 0.0, 0.0)
    }
}

/// Write the first `a.nrows()` entries of `col` into column `i` of `a`.
fn set_column(a: &mut DMatrix<f64>, i: usize, col: &Vector6<f64>) {
    for r in 0..a.nrows() {
        a[(r, i)] = col[r];
    }
}

fn scaled_wrench(robot: &Robot, w: &Vector6<f64>) -> DVector<f64> {
    let l = robot.length_scale();
    if robot.platform().rigid {
        DVector::from_vec(vec![w[0], w[1], w[2], w[3] / l, w[4] / l, w[5] / l])
    } else {
        DVector::from_vec(vec![w[0], w[1], w[2]])
    }
}

fn straight_cable(
    g: &Geometry,
    c: &crate::robot::RobotCable,
    tau: f64,
    l0: f64,
    slack: bool,
) -> CableStatics {
    CableStatics {
        plane: g.plane,
        lever: g.lever,
        fx: tau * g.plane.x / g.chord,
        fz: tau * g.plane.z / g.chord,
        l0,
        tension_platform: tau,
        tension_exit: tau,
        ea: c.ea,
        weight: c.weight,
        chord: g.chord,
        slack,
    }
}

fn catenary_cable(g: &Geometry, s: &State) -> CableStatics {
    CableStatics {
        plane: g.plane,
        lever: g.lever,
        fx: s.fx,
        fz: s.fz,
        l0: s.cable.l0,
        tension_platform: s.tau_b,
        tension_exit: s.tau_a,
        ea: s.cable.ea,
        weight: s.cable.weight,
        chord: g.chord,
        slack: false,
    }
}

/// Inverse statics: tensions and unstrained lengths holding the platform at `pose` under its
/// weight and `load`, minimising Σ τ_B² with `τ_min ≤ τ_B` and `τ_A ≤ τ_max`.
///
/// Spring model: one QP on the straight-cable wrench matrix, `l0 = l/(1 + τ/EA)`. Catenary
/// model: from that start, sequential QPs on the force curves `τ ↦ (fx, fz, l0)` of the cables
/// (each point an exact catenary solve), to a KKT point of the sag-aware problem.
///
/// ```
/// use cdpr_core::robot::{examples::r8, Pose};
/// use cdpr_core::state::{residual_vector, Load, Model};
/// use cdpr_core::statics::{forward, inverse, StaticsOptions};
/// use cdpr_core::stiffness::{cartesian, StiffnessModel};
/// use nalgebra::Vector3;
/// let robot = r8(0.1);
/// let pose = Pose::new(Vector3::new(0.2, -0.1, 1.2), Vector3::zeros())?;
/// let opts = StaticsOptions::default();
/// let st = inverse(&robot, &pose, Model::Catenary, &Load::default(), &opts)?;
/// // In equilibrium under the 10 kg platform's weight, every cable within its bounds.
/// assert!(residual_vector(&robot, &st).norm() < 1e-9 * 98.1);
/// assert!(st.cables.iter().all(|c| c.tension_platform >= 1.0 - 1e-9));
/// // Holding these unstrained lengths, the forward problem returns to the pose.
/// let l0: Vec<f64> = st.cables.iter().map(|c| c.l0).collect();
/// let fw = forward(&robot, &l0, Model::Catenary, &Load::default(), &pose, &opts)?;
/// assert!(fw.pose.error(&pose).norm() < 1e-9);
/// // The 6×6 restoring stiffness there is symmetric.
/// let k = cartesian(&robot, &st, StiffnessModel::Catenary)?;
/// assert!((&k - k.transpose()).norm() < 1e-9 * k.norm());
/// # Ok::<(), cdpr_core::CdprError>(())
/// ```
///
/// # Errors
/// [`CdprError::Infeasible`] naming the cables and bounds, [`CdprError::InvalidInput`] for a
/// pose with a coincident attachment, [`CdprError::Slack`] or [`CdprError::NotConverged`].
pub fn inverse(
    robot: &Robot,
    pose: &Pose,
    model: Model,
    load: &Load,
    opts: &StaticsOptions,
) -> Result<Statics, CdprError> {
    inverse_from(robot, pose, model, load, opts, None)
}

/// [`inverse`] started from the solution `start` of a nearby pose (a warm start: a trajectory's
/// previous pose). The catenary model then begins its sequential QP from `start`'s tensions and
/// cable states instead of the straight-cable solution; the answer is the same KKT point (to
/// the solve's tolerance), since the lowest admissible tension of every cable is a function of
/// the pose alone (docs/statics.md#the-knee-margin). The spring model ignores `start`.
///
/// # Errors
/// As [`inverse`]; a `start` of another robot is an [`CdprError::InvalidInput`].
pub fn inverse_from(
    robot: &Robot,
    pose: &Pose,
    model: Model,
    load: &Load,
    opts: &StaticsOptions,
    start: Option<&Statics>,
) -> Result<Statics, CdprError> {
    if let Some(st) = start {
        if st.cables.len() != robot.m() {
            return Err(CdprError::invalid(
                "start",
                st.cables.len() as f64,
                "the starting solution belongs to another robot",
            ));
        }
    }
    let start = start.filter(|st| model == Model::Catenary && st.model == Model::Catenary);
    let geo = geometry(robot, pose)?;
    let m = robot.m();
    let ext = external_wrench(robot, pose, load);
    let b = -scaled_wrench(robot, &ext);
    let rows = wrench_rows(robot);
    // Straight-cable QP.
    let mut a = DMatrix::zeros(rows, m);
    for (i, g) in geo.iter().enumerate() {
        set_column(&mut a, i, &column(robot, &(-g.dir), &g.lever));
    }
    let tmax: Vec<f64> = robot.cables().iter().map(|c| c.tension_max).collect();
    let tmin: Vec<f64> = robot.cables().iter().map(|c| c.tension_min).collect();
    let (tau0, lo0, hi0) = match start {
        Some(st) => (
            DVector::from_iterator(m, st.cables.iter().map(|c| c.tension_platform)),
            Vec::new(),
            Vec::new(),
        ),
        None => {
            let qp0 = tension_qp(
                robot,
                &tmin,
                &a,
                &b,
                &vec![1.0; m],
                &tmax,
                &vec![1.0; m],
                &vec![0.0; m],
            );
            match qp0 {
                Ok(qp0) => (qp0.y, qp0.lo, qp0.hi),
                // Straight cables cannot hold the pose, sagging ones may (their forces point
                // differently): the sag-aware iteration starts from the least-squares tensions
                // within the bounds and its own QPs decide.
                Err(CdprError::Infeasible { .. }) if model == Model::Catenary => (
                    least_squares_tensions(&a, &b, &tmin, &tmax),
                    Vec::new(),
                    Vec::new(),
                ),
                Err(e) => return Err(e),
            }
        }
    };
    if model == Model::Spring {
        let cables: Vec<CableStatics> = geo
            .iter()
            .zip(robot.cables())
            .zip(tau0.iter())
            .map(|((g, c), &t)| straight_cable(g, c, t, g.chord / (1.0 + t / c.ea), false))
            .collect();
        let residual = residual_norm(robot, &wrench_residual(&cables, &ext));
        return Ok(Statics {
            pose: *pose,
            model,
            load: *load,
            cables,
            residual,
            iterations: 1,
            at_min: lo0,
            at_max: hi0,
        });
    }
    // Sag-aware sequential QP.
    let scale = weight_scale(robot, load);
    let curve = |i: usize, tau: f64, start: Option<(f64, f64, f64)>| {
        let c = &robot.cables()[i];
        curve_point(&geo[i].plane, c.weight, c.ea, tau, start, &opts.cable)
            .map_err(|e| e.in_cable(i, &robot.cable_label(i)))
    };
    // Lowest admissible tension of each cable: max(tension_min, KNEE_MARGIN × the lowest
    // tension an inextensible catenary can have at this span), a function of the pose
    // (docs/statics.md#the-knee-margin). The knee costs a minimisation, so it is computed only
    // where it may matter: at once where it certainly does not (`tension_min` above
    // KNEE_MARGIN × one catenary's tension, `knee_above`), else when a force curve fails below
    // it or when the solution ends below KNEE_MARGIN × `knee_above` (checked after the solve).
    // `raise` lifts a bound to that value, and beyond it to KNEE_MARGIN × the elastic knee
    // should a force curve still fail (a cable stretched by more than about 5 % at its knee).
    let mut lower = tmin.clone();
    let knee_above: Vec<f64> = (0..m)
        .map(|i| knee_upper_bound(&geo[i].plane, robot.cables()[i].weight))
        .collect();
    let mut settled: Vec<bool> = (0..m)
        .map(|i| robot.cables()[i].tension_min >= KNEE_MARGIN * knee_above[i])
        .collect();
    let raise =
        |i: usize, lower: &mut Vec<f64>, settled: &mut Vec<bool>| -> Result<bool, CdprError> {
            let c = &robot.cables()[i];
            let new = if settled[i] {
                let knee = min_tension(&geo[i].plane, c.weight, c.ea, &opts.cable)
                    .map_err(|e| e.in_cable(i, &robot.cable_label(i)))?;
                KNEE_MARGIN * knee
            } else {
                settled[i] = true;
                KNEE_MARGIN * inextensible_knee(&geo[i].plane, c.weight)
            }
            .max(c.tension_min);
            if new > lower[i] * (1.0 + 1e-12) {
                lower[i] = new;
                Ok(true)
            } else {
                Ok(false)
            }
        };
    let mut tau = tau0.clone();
    let mut pts: Vec<CurvePoint> = Vec::with_capacity(m);
    for i in 0..m {
        // A start below KNEE_MARGIN × `knee_above` may lie below the knee, where no curve
        // point exists: its exact bound first, instead of a failed solve.
        if !settled[i] && tau[i] < KNEE_MARGIN * knee_above[i] {
            raise(i, &mut lower, &mut settled)?;
        }
        tau[i] = tau[i].max(lower[i]);
        let guess = start.map(|st| {
            let c = &st.cables[i];
            (c.fx, c.fz, c.l0)
        });
        let first = match guess {
            Some(g) => curve(i, tau[i], Some(g)).or_else(|_| curve(i, tau[i], None)),
            None => curve(i, tau[i], None),
        };
        let p = match first {
            Ok(p) => p,
            Err(CdprError::Slack { .. }) if raise(i, &mut lower, &mut settled)? => {
                tau[i] = tau[i].max(lower[i]);
                curve(i, tau[i], None)?
            }
            Err(e) => return Err(e),
        };
        pts.push(p);
    }
    let mut iterations = 0;
    let mut bounds = (Vec::new(), Vec::new());
    let mut lambda: Option<DVector<f64>> = None;
    let mut converged = false;
    while iterations < opts.max_iter {
        iterations += 1;
        // Linearise the cable wrenches along their force curves.
        let mut a = DMatrix::zeros(rows, m);
        let mut bl = b.clone();
        let mut slope = vec![1.0; m];
        let mut rhs = vec![f64::INFINITY; m];
        for i in 0..m {
            let (s, t) = (&pts[i].state, &pts[i].tangent);
            let g = &geo[i];
            let f = -g.plane.to_world(s.fx, s.fz);
            let df = -g.plane.to_world(t[0], t[1]);
            let col = column(robot, &df, &g.lever);
            let fcol = column(robot, &f, &g.lever);
            for r in 0..rows {
                bl[r] -= fcol[r] - col[r] * tau[i];
            }
            set_column(&mut a, i, &col);
            let dfa = t[1] - s.cable.weight * t[2];
            let dta = (s.fx * t[0] + s.fa * dfa) / s.tau_a;
            let c = &robot.cables()[i];
            if c.tension_max.is_finite() {
                slope[i] = dta;
                rhs[i] = c.tension_max - s.tau_a + dta * tau[i];
            }
        }
        // Diagonal Hessian of the Lagrangian: 1 − λᵀ d²wᵢ/dτᵢ² (the force curves' curvature,
        // by differences of the tangents), kept positive; without it the iteration can cycle
        // near strongly curved (slack-ish) cables.
        let mut hess = vec![1.0; m];
        // Only once the plain iteration has not converged in two steps: it costs a second
        // curve solve per cable, and mildly curved robots converge in 2–4 steps without it.
        let curvature = if iterations >= 3 {
            lambda.as_ref()
        } else {
            None
        };
        if let Some(lam) = curvature {
            for i in 0..m {
                let s = &pts[i].state;
                let t = &pts[i].tangent;
                let dt = 1e-6 * tau[i].max(1e-3);
                let start = (s.fx + dt * t[0], s.fz + dt * t[1], s.cable.l0 + dt * t[2]);
                if let Ok(p2) = curve(i, tau[i] + dt, Some(start)) {
                    let g = &geo[i];
                    let d1 = column(robot, &(-g.plane.to_world(t[0], t[1])), &g.lever);
                    let t2 = &p2.tangent;
                    let d2 = column(robot, &(-g.plane.to_world(t2[0], t2[1])), &g.lever);
                    let curv = (d2 - d1) / dt;
                    hess[i] = (1.0 - lam.dot(&curv.rows(0, rows))).max(0.05);
                }
            }
        }
        let qp = tension_qp(robot, &lower, &a, &bl, &slope, &rhs, &hess, tau.as_slice())?;
        let y = qp.y;
        lambda = Some(qp.lambda);
        bounds = (qp.lo, qp.hi);
        // As at the start: a cable asked for a tension that may lie below its knee gets its
        // exact bound, and the QP is solved again if that moves the bound.
        let mut moved = false;
        for i in 0..m {
            if !settled[i] && y[i] < KNEE_MARGIN * knee_above[i] {
                moved |= raise(i, &mut lower, &mut settled)?;
            }
        }
        if moved {
            continue;
        }
        // Step along y − τ, halving while a curve point cannot be solved.
        let dir = &y - &tau;
        let mut alpha = 1.0;
        let mut new_pts = None;
        for _ in 0..30 {
            let trial: Result<Vec<CurvePoint>, CdprError> = (0..m)
                .map(|i| {
                    let s = &pts[i].state;
                    let t = tau[i] + alpha * dir[i];
                    let d = t - tau[i];
                    let start = (
                        s.fx + d * pts[i].tangent[0],
                        s.fz + d * pts[i].tangent[1],
                        s.cable.l0 + d * pts[i].tangent[2],
                    );
                    curve(i, t, Some(start)).or_else(|_| curve(i, t, None))
                })
                .collect();
            match trial {
                Ok(p) => {
                    new_pts = Some(p);
                    break;
                }
                Err(e) if alpha < 1e-6 => return Err(e),
                Err(_) => alpha *= 0.5,
            }
            if alpha == 0.5 {
                // The full step failed: a cable asked for a tension below its catenary's
                // minimum raises its lower bound to it, and the QP is solved again.
                let mut changed = false;
                for i in 0..m {
                    if y[i] < tau[i] && curve(i, y[i], None).is_err() {
                        changed |= raise(i, &mut lower, &mut settled)?;
                    }
                }
                if changed {
                    break;
                }
            }
        }
        let Some(p) = new_pts else {
            if alpha == 0.5 {
                continue; // bounds raised: re-solve the QP from the same point
            }
            break;
        };
        pts = p;
        tau += &dir * alpha;

        let cables: Vec<CableStatics> = (0..m)
            .map(|i| catenary_cable(&geo[i], &pts[i].state))
            .collect();
        let res = residual_norm(robot, &wrench_residual(&cables, &ext));
        let step = alpha * dir.amax();
        if res <= opts.rtol * scale && step <= 1e-10 * tau.amax().max(scale) {
            // A cable whose knee was not needed so far but that ends within KNEE_MARGIN of an
            // upper bound of it: its exact bound, and more steps if that moves it.
            let mut moved = false;
            for i in 0..m {
                if !settled[i]
                    && pts[i].state.tau_b < KNEE_MARGIN * knee_above[i]
                    && raise(i, &mut lower, &mut settled)?
                    && tau[i] < lower[i]
                {
                    moved = true;
                    tau[i] = lower[i];
                    let s = &pts[i].state;
                    pts[i] = curve(i, tau[i], Some((s.fx, s.fz, s.cable.l0)))
                        .or_else(|_| curve(i, tau[i], None))?;
                }
            }
            if !moved {
                converged = true;
                break;
            }
        }
    }
    let cables: Vec<CableStatics> = (0..m)
        .map(|i| catenary_cable(&geo[i], &pts[i].state))
        .collect();
    let residual = residual_norm(robot, &wrench_residual(&cables, &ext));
    if !converged && residual > 1e3 * opts.rtol * scale {
        return Err(CdprError::NotConverged {
            what: "sag-aware inverse statics".into(),
            iterations,
            residual: residual / scale,
        });
    }
    Ok(Statics {
        pose: *pose,
        model,
        load: *load,
        cables,
        residual,
        iterations,
        at_min: bounds.0,
        at_max: bounds.1,
    })
}

/// A cable whose `tension_min` lies below the lowest tension its catenary can have at the
/// span gets this multiple of that minimum as its lower bound. The force curve is singular at
/// the minimum itself (the tension no longer changes with the length) and strongly curved just
/// above it: with 1.001 some poses needed 100 SQP steps or failed, with 1.05 none of 2000
/// random R8/fc8 poses did.
pub const KNEE_MARGIN: f64 = 1.05;

/// Half-span parameters `u = x/(2a)` of the grid [`inextensible_knee`] starts from (`u ≈ 1.2`
/// is a level span's optimum; steep spans with B far below A have theirs at large `u`).
const KNEE_U: [f64; 7] = [0.1, 0.3, 0.8, 1.6, 4.0, 12.0, 40.0];

/// The lowest tension at B [N] of an inextensible catenary of weight `weight` [N/m] through the
/// two ends of `plane`, over all lengths: the knee of the force curve without elasticity.
///
/// Closed form along the family: with `y = a cosh((s − s0)/a)` and `u = x/(2a)`, the tension at
/// B is `τ_B(u) = w a cosh(μ + u)`, `sinh μ = z/(2a sinh u)` (Irvine 1981, §1.3), minimised over
/// `u` on a grid then by parabolic interpolation in `ln u` (to a step of 1e-6: `τ_B` is
/// stationary there, so to about 1e-12). Vertical spans: 0 hanging, `w |z|` standing. The elastic cable's knee
/// ([`min_tension`]) lies below it by about `τ/EA` (a test measures 1e-6 on the example cables).
#[must_use]
pub fn inextensible_knee(plane: &CablePlane, weight: f64) -> f64 {
    let (x, z) = (plane.x, plane.z);
    if weight == 0.0 || (x == 0.0 && z < 0.0) {
        return 0.0;
    }
    if x == 0.0 {
        return weight * z.abs();
    }
    let f = |ln_u: f64| catenary_end_tension(x, z, weight, ln_u.exp());
    let (k, _) = KNEE_U
        .iter()
        .enumerate()
        .map(|(k, &u)| (k, f(u.ln())))
        .fold(
            (0, f64::INFINITY),
            |best, (k, v)| if v < best.1 { (k, v) } else { best },
        );
    // A bracket a < b < c around the grid's least value, then successive parabolic
    // interpolation with golden-section steps where a parabola's vertex is unusable (Brent's
    // minimiser, 1973, ch. 5): a few evaluations to 1e-7 in ln u, τ_B to ~1e-14 (stationary).
    let mut a = if k == 0 {
        KNEE_U[0].ln() - 3.0
    } else {
        KNEE_U[k - 1].ln()
    };
    let mut c = if k == KNEE_U.len() - 1 {
        KNEE_U[k].ln() + 3.0
    } else {
        KNEE_U[k + 1].ln()
    };
    let mut b = KNEE_U[k].ln();
    let (mut fa, mut fb, mut fc) = (f(a), f(b), f(c));
    let golden = 0.381_966_011_250_105_1;
    for _ in 0..100 {
        if c - a <= 1e-7 {
            break;
        }
        let p = (b - a) * (b - a) * (fb - fc) - (b - c) * (b - c) * (fb - fa);
        let q = (b - a) * (fb - fc) - (b - c) * (fb - fa);
        let mut x = if q != 0.0 { b - 0.5 * p / q } else { f64::NAN };
        let tiny = 1e-9 * (1.0 + b.abs());
        if !(x > a + tiny && x < c - tiny) || (x - b).abs() < tiny {
            // Golden step into the larger side.
            x = if c - b > b - a {
                b + golden * (c - b)
            } else {
                b - golden * (b - a)
            };
        }
        let fx = f(x);
        // A parabolic step this small: b is within it of the minimum, where τ_B is flat.
        let converged = (x - b).abs() <= 1e-6 && fx >= fb * (1.0 - 1e-13);
        if fx < fb {
            if x > b {
                (a, fa) = (b, fb);
            } else {
                (c, fc) = (b, fb);
            }
            (b, fb) = (x, fx);
        } else if x > b {
            (c, fc) = (x, fx);
        } else {
            (a, fa) = (x, fx);
        }
        if converged {
            break;
        }
    }
    let _ = (fa, fc);
    fb
}

/// Tension at B [N] of the inextensible catenary with `u = x/(2a)` through spans `(x, z)`.
fn catenary_end_tension(x: f64, z: f64, weight: f64, u: f64) -> f64 {
    let a = x / (2.0 * u);
    let mu = crate::catenary::asinh(z / (2.0 * a * u.sinh()));
    weight * a * (mu + u).cosh()
}

/// An upper bound of [`inextensible_knee`] from one catenary of its family (`u = 1.2`, near a
/// level span's optimum) [N]; the vertical spans' exact values.
fn knee_upper_bound(plane: &CablePlane, weight: f64) -> f64 {
    if plane.x > 0.0 && weight > 0.0 {
        catenary_end_tension(plane.x, plane.z, weight, 1.2)
    } else {
        inextensible_knee(plane, weight)
    }
}

/// The lowest tension at B that a cable spanning `plane` can have, over all unstrained lengths
/// (longer cables hang deeper and B carries more of their weight), by Illinois regula falsi on
/// `dτ_B/dl0 = 0` to a relative width of 1e-7 in `l0` (τ_B is stationary there).
///
/// # Errors
/// [`CdprError::NotConverged`] if the minimum cannot be bracketed.
pub fn min_tension(
    plane: &CablePlane,
    weight: f64,
    ea: f64,
    opts: &SolveOptions,
) -> Result<f64, CdprError> {
    let (x, z) = (plane.x, plane.z);
    let chord = x.hypot(z);
    if weight == 0.0 || (x == 0.0 && z < 0.0) {
        return Ok(0.0); // a weightless or hanging vertical cable can reach zero tension
    }
    if x == 0.0 {
        return Ok(weight * chord); // standing vertical: carries its own weight
    }
    // Each solve starts from the forces of the last one (the l0 change between calls is small
    // once the bracket closes in); the first from the default start.
    let last = std::cell::Cell::new(None::<(f64, f64)>);
    let evals = std::cell::Cell::new(0u32);
    let slope = |l0: f64| -> Result<(f64, f64), CdprError> {
        evals.set(evals.get() + 1);
        let cable = Cable::new(l0, weight, ea)?;
        let sol = solve_from(x, z, &cable, opts, last.get())
            .or_else(|_| solve_from(x, z, &cable, opts, None))?;
        let s = sol.state;
        last.set(Some((s.fx, s.fz)));
        let df = -s
            .flexibility()
            .try_inverse()
            .ok_or_else(|| CdprError::degenerate("singular flexibility"))?
            * s.dendpoint_dl0();
        Ok(((s.fx * df[0] + s.fz * df[1]) / s.tau_b, s.tau_b))
    };
    let not_found = || CdprError::NotConverged {
        what: "lowest catenary tension".into(),
        iterations: evals.get(),
        residual: f64::NAN,
    };
    let mut a = chord;
    let mut ga = slope(a)?.0;
    for _ in 0..60 {
        if ga < 0.0 {
            break;
        }
        a *= 0.9;
        ga = slope(a)?.0;
    }
    let mut b = 1.5 * chord;
    let mut gb = slope(b)?.0;
    for _ in 0..40 {
        if gb > 0.0 {
            break;
        }
        b *= 2.0;
        gb = slope(b)?.0;
    }
    if !(ga < 0.0 && gb > 0.0) {
        return Err(not_found());
    }
    let mut side = 0;
    for _ in 0..200 {
        let mut c = (a * gb - b * ga) / (gb - ga);
        if !(c > a && c < b) {
            c = 0.5 * (a + b); // degenerate secant (a stale end halved to nothing): bisect
        }
        let (gc, tc) = slope(c)?;
        if gc == 0.0 {
            return Ok(tc);
        }
        if gc < 0.0 {
            a = c;
            ga = gc;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        } else {
            b = c;
            gb = gc;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        }
        // τ_B is stationary at the knee, so an l0 within 1e-7 gives τ_B to about 1e-14.
        if (b - a) <= 1e-7 * b {
            return Ok(slope(0.5 * (a + b))?.1);
        }
    }
    Err(not_found())
}

/// Evaluate the cables at `pose` for fixed unstrained lengths (forward problem, one pose).
fn cables_at(
    robot: &Robot,
    pose: &Pose,
    l0: &[f64],
    model: Model,
    starts: Option<&[CableStatics]>,
    opts: &SolveOptions,
) -> Result<Vec<CableStatics>, CdprError> {
    let geo = geometry(robot, pose)?;
    geo.iter()
        .zip(robot.cables())
        .enumerate()
        .map(|(i, (g, c))| match model {
            Model::Spring => {
                let strain = g.chord / l0[i] - 1.0;
                let tau = (c.ea * strain).max(0.0);
                Ok(straight_cable(g, c, tau, l0[i], strain <= 0.0))
            }
            Model::Catenary => {
                let cable = Cable::new(l0[i], c.weight, c.ea)
                    .map_err(|e| e.in_cable(i, &robot.cable_label(i)))?;
                let start = starts.map(|s| (s[i].fx, s[i].fz));
                let sol = solve_from(g.plane.x, g.plane.z, &cable, opts, start)
                    .or_else(|_| solve_from(g.plane.x, g.plane.z, &cable, opts, None))
                    .map_err(|e| e.in_cable(i, &robot.cable_label(i)))?;
                Ok(catenary_cable(g, &sol.state))
            }
        })
        .collect()
}

/// Forward statics: the equilibrium pose for unstrained lengths `l0` under the platform weight
/// and `load`, by Newton on the wrench balance with the Cartesian stiffness as exact Jacobian
/// (rotations composed on SO(3)), from `initial`.
///
/// # Errors
/// [`CdprError::InvalidInput`] for a bad `l0`, [`CdprError::NotConverged`] with diagnostics,
/// or a cable error naming the cable.
pub fn forward(
    robot: &Robot,
    l0: &[f64],
    model: Model,
    load: &Load,
    initial: &Pose,
    opts: &StaticsOptions,
) -> Result<Statics, CdprError> {
    if l0.len() != robot.m() {
        return Err(CdprError::invalid(
            "unstrained_lengths",
            l0.len() as f64,
            format!("expected {} lengths", robot.m()),
        ));
    }
    for (i, &l) in l0.iter().enumerate() {
        crate::error::check_positive(&format!("unstrained_lengths[{i}]"), l)?;
    }
    let dof = robot.dof();
    let scale = weight_scale(robot, load);
    let stiff_model = match model {
        Model::Catenary => StiffnessModel::Catenary,
        Model::Spring => StiffnessModel::SpringGeometric,
    };
    let mut pose = *initial;
    let mut cables = cables_at(robot, &pose, l0, model, None, &opts.cable)?;
    let mut ext = external_wrench(robot, &pose, load);
    let mut r = wrench_residual(&cables, &ext);
    let mut rn = residual_norm(robot, &r);
    let mut iterations = 0;
    let mut converged = rn <= opts.rtol * scale;
    let mut mu = 0.0f64; // Levenberg–Marquardt damping (0: Newton)
    while !converged && iterations < opts.max_iter {
        iterations += 1;
        let st = Statics {
            pose,
            model,
            load: *load,
            cables: cables.clone(),
            residual: rn,
            iterations,
            at_min: vec![],
            at_max: vec![],
        };
        let k = cartesian(robot, &st, stiff_model)?;
        let rhs = DVector::from_iterator(dof, r.iter().take(dof).copied());
        // Levenberg–Marquardt scaling: the stiffness with every cable taut (positive on the
        // diagonal even when straight cables are slack and the exact Jacobian is singular).
        let mut taut = st.clone();
        for c in &mut taut.cables {
            c.slack = false;
        }
        let kt = cartesian(robot, &taut, stiff_model)?;
        let diag = DVector::from_fn(dof, |i, _| kt[(i, i)].abs().max(1e-12 * kt.amax()));
        let mut accepted = None;
        let mut alpha = 1.0;
        let (mut dp, mut dt) = (Vector3::zeros(), Vector3::zeros());
        for _attempt in 0..16 {
            let mut a = k.clone();
            for i in 0..dof {
                a[(i, i)] += mu * diag[i];
            }
            let step = a
                .lu()
                .solve(&rhs)
                .filter(|dx| dx.iter().all(|v| v.is_finite()));
            let Some(dx) = step else {
                mu = if mu == 0.0 { 1e-3 } else { mu * 10.0 };
                continue;
            };
            (dp, dt) = if dof == 6 {
                (
                    Vector3::new(dx[0], dx[1], dx[2]),
                    Vector3::new(dx[3], dx[4], dx[5]),
                )
            } else {
                (Vector3::new(dx[0], dx[1], dx[2]), Vector3::zeros())
            };
            alpha = 1.0;
            for _ in 0..20 {
                let trial = pose.increment(&(dp * alpha), &(dt * alpha));
                if let Ok(c) = cables_at(robot, &trial, l0, model, Some(&cables), &opts.cable) {
                    let e = external_wrench(robot, &trial, load);
                    let rt = wrench_residual(&c, &e);
                    let rtn = residual_norm(robot, &rt);
                    if rtn < rn || rtn <= opts.rtol * scale {
                        accepted = Some((trial, c, e, rt, rtn));
                        break;
                    }
                }
                alpha *= 0.5;
            }
            if accepted.is_some() {
                mu = if mu < 1e-9 { 0.0 } else { mu * 0.1 };
                break;
            }
            mu = if mu == 0.0 { 1e-3 } else { mu * 10.0 };
        }
        let Some((p, c, e, rt, rtn)) = accepted else {
            // No decrease possible: the residual is at its round-off floor (the cable forces
            // are known to ~eps EA/τ). Accept it there, never far from equilibrium.
            converged = rn <= 1e3 * opts.rtol * scale;
            break;
        };
        let step = alpha * (dp.norm() + dt.norm() * robot.length_scale());
        pose = p;
        cables = c;
        ext = e;
        r = rt;
        rn = rtn;
        converged = rn <= opts.rtol * scale
            || (step <= 1e-14 * robot.length_scale() && rn <= 1e3 * opts.rtol * scale);
    }
    let _ = ext;
    if !converged {
        return Err(CdprError::NotConverged {
            what: "forward statics".into(),
            iterations,
            residual: rn / scale,
        });
    }
    Ok(Statics {
        pose,
        model,
        load: *load,
        cables,
        residual: rn,
        iterations,
        at_min: vec![],
        at_max: vec![],
    })
}

/// Is the equilibrium stable (Cartesian stiffness of its own model positive definite)?
///
/// # Errors
/// As [`cartesian`].
pub fn is_stable(robot: &Robot, st: &Statics) -> Result<bool, CdprError> {
    let model = match st.model {
        Model::Catenary => StiffnessModel::Catenary,
        Model::Spring => StiffnessModel::SpringGeometric,
    };
    let k = cartesian(robot, st, model)?;
    let ks = (&k + k.transpose()) * 0.5;
    Ok(ks.cholesky().is_some())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The catenary over a swivelling pulley against the NumPy/SciPy oracle
    /// (`tests/oracles/pulley_scipy.py::cable_inverse`, values printed to 16 digits; the oracle
    /// solves its five equations to 1e-12 of the chord): a CoGiRo-like and an R8-like cable
    /// over a vertical, a tilted and a horizontal swivel axis. Angles [rad], lengths and forces
    /// (relative) to 5e-14: measured 5.1e-15, two solvers of the same equations.
    #[test]
    fn pulley_catenary_matches_the_oracle() {
        use crate::pulley::Pulley;
        let cogiro = (
            Vector3::new(7.5, 5.5, 5.5),
            Vector3::new(0.5, 0.3, 2.0),
            0.05,
            100.0,
        );
        let r8 = (
            Vector3::new(2.0, 1.8, 3.0),
            Vector3::new(0.15, 0.15, 1.15),
            0.02,
            30.0,
        );
        // axis, case → (ψ, β, total L0, wrapped L0, force on the platform, τ_A)
        let cases = [
            (
                Vector3::new(0.0, 0.0, -1.0),
                cogiro,
                (
                    2.502_678_668_585_906,
                    1.151_017_445_683_041,
                    9.402_563_032_812_907,
                    0.057_491_434_611_551_74,
                    [
                        75.786_454_460_531_74,
                        56.298_509_027_823_59,
                        32.968_033_025_126_27,
                    ],
                    103.385_265_999_921_71,
                ),
            ),
            (
                Vector3::new(0.0, 0.0, -1.0),
                r8,
                (
                    2.413_275_272_598_609_5,
                    0.893_778_209_558_038_3,
                    3.095_547_502_630_753_7,
                    0.017_869_881_747_209_965,
                    [
                        18.497_341_828_185_11,
                        16.497_629_198_111_046,
                        16.901_969_593_302_056,
                    ],
                    31.799_001_421_434_273,
                ),
            ),
            (
                Vector3::new(-0.6, 0.0, -0.8),
                cogiro,
                (
                    2.128_670_080_878_737_5,
                    0.696_951_423_694_157_6,
                    9.392_645_973_350_705,
                    0.034_811_573_066_448_435,
                    [
                        75.687_083_760_725_05,
                        56.312_369_650_613_47,
                        33.172_011_939_731_05,
                    ],
                    103.408_479_101_867_95,
                ),
            ),
            (
                Vector3::new(-0.6, 0.0, -0.8),
                r8,
                (
                    1.738_023_504_283_673_6,
                    0.553_779_955_910_502,
                    3.093_612_480_821_662_3,
                    0.011_072_077_496_701_55,
                    [
                        18.458_955_638_446_26,
                        16.493_797_458_943_72,
                        16.947_613_463_883_78,
                    ],
                    31.806_330_018_390_38,
                ),
            ),
            (
                Vector3::new(1.0, 0.0, 0.0),
                cogiro,
                (
                    -2.494_974_153_537_991,
                    2.401_133_070_005_81,
                    9.477_096_612_882_736,
                    0.119_932_668_669_131_95,
                    [
                        76.309_873_742_494_84,
                        55.662_948_611_786_58,
                        32.839_599_894_732_33,
                    ],
                    103.378_697_843_048_88,
                ),
            ),
            (
                Vector3::new(1.0, 0.0, 0.0),
                r8,
                (
                    -2.260_112_529_721_187,
                    2.200_233_368_445_954_5,
                    3.121_363_715_702_831,
                    0.043_990_682_623_782_41,
                    [
                        18.714_591_431_068_6,
                        16.344_132_219_116_858,
                        16.811_704_540_950_03,
                    ],
                    31.790_243_530_169_548,
                ),
            ),
        ];
        let opts = SolveOptions::default();
        let mut worst: f64 = 0.0;
        for (axis, (d, b, r, tau), (psi, beta, l0, wrapped, force, tau_a)) in cases {
            let p = Pulley::new(r, axis).unwrap();
            let c = pulley_curve_point(&d, &p, &b, 0.981, 1e5, tau, &opts).unwrap();
            worst = worst.max((c.psi - psi).abs()).max((c.beta - beta).abs());
            worst = worst.max((c.total_l0() - l0).abs() / l0);
            worst = worst.max((c.wrapped_l0 - wrapped).abs() / wrapped);
            worst = worst.max((c.force_on_platform() - Vector3::from(force)).norm() / tau);
            worst = worst.max((c.state.tau_a - tau_a).abs() / tau_a);
            // The catenary's unit tangent at A is the pulley's tangent (to the solve's 1e-14).
            let s = c.state;
            let dir = c.plane.to_world(s.fx, s.fa) / s.tau_a;
            assert!((dir - c.geometry.tangent).norm() < 1e-12);
        }
        assert!(worst < 5e-14, "worst {worst:e}");
    }

    /// The cable at a given total length is the cable of the tension it was solved for: the
    /// inverse and the forward per-cable solves over a pulley are one another's inverses
    /// (angles to 1e-12 rad, tension to 3e-11 relative; measured 1.4e-13 rad and 3.5e-12, the
    /// two stopping rules' residuals amplified by the force curve's slope).
    #[test]
    fn pulley_cable_at_its_length_has_its_tension() {
        use crate::pulley::Pulley;
        let opts = SolveOptions::default();
        let (d, b) = (Vector3::new(7.5, 5.5, 5.5), Vector3::new(0.5, 0.3, 2.0));
        for axis in [
            Vector3::new(0.0, 0.0, -1.0),
            Vector3::new(-0.6, 0.0, -0.8),
            Vector3::x(),
        ] {
            let p = Pulley::new(0.05, axis).unwrap();
            for tau in [20.0, 100.0, 500.0] {
                let inv = pulley_curve_point(&d, &p, &b, 0.981, 1e5, tau, &opts).unwrap();
                let fw =
                    pulley_cable_at_length(&d, &p, &b, 0.981, 1e5, inv.total_l0(), &opts).unwrap();
                assert!((fw.psi - inv.psi).abs() < 1e-11 && (fw.beta - inv.beta).abs() < 1e-11);
                assert!(
                    (fw.state.tau_b - tau).abs() < 1e-10 * tau,
                    "{} {tau}",
                    fw.state.tau_b
                );
                assert!((fw.total_l0() - inv.total_l0()).abs() < 1e-14 * inv.total_l0());
            }
        }
    }

    /// A vanishing radius gives the fixed-exit force-curve point; a weightless, stiff cable
    /// gives the straight closed form of the pulley kinematics.
    #[test]
    fn pulley_catenary_limits() {
        use crate::pulley::{straight, Pulley};
        let opts = SolveOptions::default();
        let (d, b) = (Vector3::new(7.5, 5.5, 5.5), Vector3::new(0.5, 0.3, 2.0));
        for axis in [Vector3::new(0.0, 0.0, -1.0), Vector3::new(-0.6, 0.0, -0.8)] {
            let c = pulley_curve_point(
                &d,
                &Pulley::new(1e-9, axis).unwrap(),
                &b,
                0.981,
                1e5,
                100.0,
                &opts,
            )
            .unwrap();
            let fixed = curve_point(
                &CablePlane::new(&d, &b).unwrap(),
                0.981,
                1e5,
                100.0,
                None,
                &opts,
            )
            .unwrap();
            // Differences of order r/l ≈ 1e-10 at r = 1e-9 m: measured 2.8e-11 relative.
            assert!((c.total_l0() - fixed.state.cable.l0).abs() < 3e-10 * fixed.state.cable.l0);
            assert!((c.state.fx - fixed.state.fx).abs() < 3e-10 * 100.0);
            let p = Pulley::new(0.05, axis).unwrap();
            let light = pulley_curve_point(&d, &p, &b, 1e-9, 1e12, 100.0, &opts).unwrap();
            let k = straight(&d, &p, &b).unwrap();
            // Sag of order w l²/τ ≈ 1e-9 m over ~9 m: measured 4.3e-11 rad, 2.2e-12 m.
            assert!((light.psi - k.psi).abs() < 5e-10 && (light.beta - k.beta).abs() < 5e-10);
            assert!((light.geometry.departure - k.geometry.departure).norm() < 5e-11);
        }
    }

    /// The bound-constrained QP of the sag-free tension distribution, solved by the
    /// closed-form `min_norm_bounds` and by the QR-based `min_norm`, at 600 poses of R8 and
    /// CoGiRo spread over and beyond their workspaces (outside the frame, near its edges, with
    /// rotations up to 0.4 rad): where the bound form accepts a problem, both take the same
    /// steps (same active set or same infeasibility certificate) and agree to 5e-13 of the
    /// largest tension (measured 6.3e-14). On the workspace boundary the active normals become
    /// nearly dependent; there the bound form must decline (and the QR solver take over)
    /// rather than return a drifted point, so every accepted solution is also checked against
    /// its own bounds to 1e-9 N.
    #[test]
    fn bound_form_qp_matches_the_qr_solver_on_robot_poses() {
        use crate::qp::{dense_bounds, min_norm, min_norm_bounds, Bound};
        use crate::robot::examples::{cogiro, r8};
        let mut state = 99u64;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut accepted, mut infeasible, mut declined) = (0, 0, 0);
        let mut worst: f64 = 0.0;
        for (robot, half, top) in [(r8(0.1), 2.6, 3.0), (cogiro(), 9.0, 5.5)] {
            for _ in 0..300 {
                let p = Vector3::new(
                    half * (2.0 * next() - 1.0),
                    half * (2.0 * next() - 1.0),
                    top * (1.1 * next() - 0.05),
                );
                let r = Vector3::new(0.8 * next() - 0.4, 0.8 * next() - 0.4, 0.8 * next() - 0.4);
                let Ok(pose) = Pose::new(p, r) else { continue };
                let Ok(geo) = geometry(&robot, &pose) else {
                    continue;
                };
                let m = robot.m();
                let mut a = DMatrix::zeros(wrench_rows(&robot), m);
                for (i, g) in geo.iter().enumerate() {
                    set_column(&mut a, i, &column(&robot, &(-g.dir), &g.lever));
                }
                let b = -scaled_wrench(&robot, &external_wrench(&robot, &pose, &Load::default()));
                let mut bounds = Vec::new();
                for (i, c) in robot.cables().iter().enumerate() {
                    bounds.push(Bound {
                        var: i,
                        coef: 1.0,
                        d: c.tension_min,
                    });
                    bounds.push(Bound {
                        var: i,
                        coef: -1.0,
                        d: -c.tension_max,
                    });
                }
                let (c, d) = dense_bounds(&bounds, m);
                let general = min_norm(&a, &b, &c, &d);
                let Some(fast) = min_norm_bounds(&a, &b, &bounds) else {
                    declined += 1;
                    continue;
                };
                match (general, fast) {
                    (Ok(g), Ok(f)) => {
                        accepted += 1;
                        assert_eq!(g.active, f.active);
                        worst = worst.max((&g.y - &f.y).amax() / g.y.amax());
                        for k in &bounds {
                            assert!(k.coef * f.y[k.var] - k.d > -1e-9, "bound drifted");
                        }
                    }
                    (Err(g), Err(f)) => {
                        infeasible += 1;
                        assert_eq!(g, f);
                    }
                    (g, f) => panic!("general {g:?}, bound form {f:?} at {pose:?}"),
                }
            }
        }
        assert!(worst < 5e-13, "worst {worst}");
        // Both kinds occur (measured 81 solved, 519 infeasible, none declined).
        assert!(
            accepted > 50 && infeasible > 100,
            "{accepted} {infeasible} {declined}"
        );
    }

    /// A curve point reaches B with the asked tension, and its tangent is the derivative of
    /// `(fx, fz, l0)` along the force curve (central differences of neighbouring points).
    fn check_curve_point(x: f64, z: f64, weight: f64, ea: f64, tau: f64) {
        let plane = CablePlane {
            u: Vector3::x(),
            v: Vector3::y(),
            x,
            z,
        };
        let opts = SolveOptions::default();
        let p = curve_point(&plane, weight, ea, tau, None, &opts).unwrap();
        let e = p.state.endpoint();
        let chord = x.hypot(z);
        // Newton to the round-off floor: measured at most 2.8e-16 of the chord, 1.4e-16 of τ.
        assert!((e[0] - x).abs() <= 2e-15 * chord && (e[1] - z).abs() <= 2e-15 * chord);
        assert!(
            (p.state.tau_b - tau).abs() <= 1e-15 * tau,
            "{} vs {tau}",
            p.state.tau_b
        );
        if x == 0.0 {
            assert_eq!(p.state.fx, 0.0);
        }
        let h = 1e-5 * tau;
        let a = curve_point(&plane, weight, ea, tau + h, None, &opts)
            .unwrap()
            .state;
        let b = curve_point(&plane, weight, ea, tau - h, None, &opts)
            .unwrap()
            .state;
        let fd = Vector3::new(a.fx - b.fx, a.fz - b.fz, a.cable.l0 - b.cable.l0) / (2.0 * h);
        // Central difference of step 1e-5 τ: truncation ~1e-10 relative; measured at most 9.2e-12.
        let scale = Vector3::new(1.0, 1.0, chord / tau);
        for k in 0..3 {
            let err = (p.tangent[k] - fd[k]).abs() / scale[k];
            assert!(
                err <= 1e-10,
                "x {x} z {z}: tangent[{k}] {} vs {}",
                p.tangent[k],
                fd[k]
            );
        }
    }

    #[test]
    fn curve_points_reach_b_with_the_tension_and_their_tangent_is_the_derivative() {
        check_curve_point(6.0, -2.0, 5.0, 2e5, 400.0); // sagging, B below A
        check_curve_point(6.0, 3.0, 5.0, 2e5, 400.0); // B above A
        check_curve_point(0.0, -4.0, 5.0, 2e5, 300.0); // vertical, hanging from A
        check_curve_point(0.0, 4.0, 5.0, 2e5, 300.0); // vertical, standing on A
                                                      // Below the lowest tension of the span: no cable length gives it.
        let plane = CablePlane {
            u: Vector3::x(),
            v: Vector3::y(),
            x: 10.0,
            z: 0.0,
        };
        let opts = SolveOptions::default();
        let knee = inextensible_knee(&plane, 5.0);
        assert!(matches!(
            curve_point(&plane, 5.0, 2e5, 0.5 * knee, None, &opts),
            Err(CdprError::Slack { .. })
        ));
    }

    #[test]
    fn lowest_tension_of_a_sagging_cable_is_a_minimum_over_lengths() {
        let plane = CablePlane::new(&Vector3::zeros(), &Vector3::new(1.103, 0.0, -1.298)).unwrap();
        let opts = SolveOptions::default();
        let tmin = min_tension(&plane, 0.981, 1e5, &opts).unwrap();
        let chord = 1.103f64.hypot(1.298);
        for f in [1.0, 1.1, 1.2, 1.3, 1.4, 1.6, 2.0] {
            let c = Cable::new(f * chord, 0.981, 1e5).unwrap();
            let t = solve_from(1.103, -1.298, &c, &opts, None)
                .unwrap()
                .state
                .tau_b;
            assert!(t >= tmin * (1.0 - 1e-12), "{f}: {t} < {tmin}");
        }
        assert!(tmin > 0.4 && tmin < 0.47, "{tmin}");
    }
}
