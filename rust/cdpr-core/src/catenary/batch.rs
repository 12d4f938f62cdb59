//! Batch kernels of the elastic catenary: the same functions over arrays of cables, one status
//! per item, NaN outputs for failed items, rayon-parallel, results independent of thread count.

use super::{Cable, Solution, SolveOptions, SpatialCable, State};
use crate::error::{try_with_capacity, CdprError, Status};
use crate::parallel::map_indexed;
use nalgebra::Vector3;

/// Check that all input columns have length `n`.
fn check_lengths(n: usize, cols: &[(&str, usize)]) -> Result<(), CdprError> {
    for (name, len) in cols {
        if *len != n {
            return Err(CdprError::invalid(
                *name,
                *len as f64,
                format!("length {len} differs from the batch length {n}"),
            ));
        }
    }
    Ok(())
}

/// Cable columns of a batch: unstrained length, weight per length and axial rigidity.
#[derive(Clone, Copy, Debug)]
pub struct CableColumns<'a> {
    /// Unstrained lengths [m].
    pub l0: &'a [f64],
    /// Weights per unstrained length [N/m].
    pub weight: &'a [f64],
    /// Axial rigidities [N].
    pub ea: &'a [f64],
}

impl CableColumns<'_> {
    fn check(&self, n: usize) -> Result<(), CdprError> {
        check_lengths(
            n,
            &[
                ("l0", self.l0.len()),
                ("weight", self.weight.len()),
                ("ea", self.ea.len()),
            ],
        )
    }

    fn cable(&self, i: usize) -> Result<Cable, CdprError> {
        Cable::new(self.l0[i], self.weight[i], self.ea[i])
    }
}

/// Outputs of [`solve_batch`], one entry per item.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SolveColumns {
    /// Horizontal force at B [N].
    pub fx: Vec<f64>,
    /// Vertical force at B [N].
    pub fz: Vec<f64>,
    /// Tension at the platform [N].
    pub tension_platform: Vec<f64>,
    /// Tension at the exit point [N].
    pub tension_exit: Vec<f64>,
    /// Final end-point error relative to the chord.
    pub residual: Vec<f64>,
    /// Newton iterations.
    pub iterations: Vec<i32>,
    /// [`Status`] codes.
    pub status: Vec<i32>,
}

/// Inverse solve of `n` cables with in-plane spans `(x[i], z[i])`.
///
/// # Errors
/// [`CdprError::InvalidInput`] only when the columns differ in length; per-item failures are
/// reported in `status`.
pub fn solve_batch(
    x: &[f64],
    z: &[f64],
    cables: CableColumns<'_>,
    opts: &SolveOptions,
    parallel: bool,
) -> Result<SolveColumns, CdprError> {
    let n = x.len();
    check_lengths(n, &[("z", z.len())])?;
    cables.check(n)?;
    let items = map_indexed(n, parallel, |i| {
        cables
            .cable(i)
            .and_then(|c| super::solve(x[i], z[i], &c, opts))
    })?;
    Ok(collect_solutions(items))
}

/// Outputs of [`state_batch`]: end points, flexibilities and tensions for given end forces.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StateColumns {
    /// End points, `n × 2` row-major `(x_B, z_B)` [m].
    pub endpoint: Vec<f64>,
    /// Flexibilities, `n × 2 × 2` row-major [m/N].
    pub flexibility: Vec<f64>,
    /// End-point sensitivities to `l0`, `n × 2` [-].
    pub dendpoint_dl0: Vec<f64>,
    /// Tension at the platform [N].
    pub tension_platform: Vec<f64>,
    /// Tension at the exit point [N].
    pub tension_exit: Vec<f64>,
    /// Strained lengths [m].
    pub strained_length: Vec<f64>,
    /// [`Status`] codes.
    pub status: Vec<i32>,
}

/// Forward evaluation of `n` cables with end forces `(fx[i], fz[i])`.
///
/// # Errors
/// [`CdprError::InvalidInput`] only when the columns differ in length.
pub fn state_batch(
    fx: &[f64],
    fz: &[f64],
    cables: CableColumns<'_>,
    parallel: bool,
) -> Result<StateColumns, CdprError> {
    let n = fx.len();
    check_lengths(n, &[("fz", fz.len())])?;
    cables.check(n)?;
    let items = map_indexed(n, parallel, |i| {
        let s = cables.cable(i).and_then(|c| State::new(fx[i], fz[i], &c))?;
        s.outputs().map(|o| (s, o))
    })?;
    let mut out = StateColumns::default();
    for item in items {
        match item {
            Ok((s, o)) => {
                let (e, c, d) = (o.endpoint, o.flexibility, o.dendpoint_dl0);
                out.endpoint.extend_from_slice(&[e[0], e[1]]);
                out.flexibility
                    .extend_from_slice(&[c[(0, 0)], c[(0, 1)], c[(1, 0)], c[(1, 1)]]);
                out.dendpoint_dl0.extend_from_slice(&[d[0], d[1]]);
                out.tension_platform.push(s.tau_b);
                out.tension_exit.push(s.tau_a);
                out.strained_length.push(o.strained_length);
                out.status.push(Status::Ok.code());
            }
            Err(e) => {
                out.endpoint.extend_from_slice(&[f64::NAN; 2]);
                out.flexibility.extend_from_slice(&[f64::NAN; 4]);
                out.dendpoint_dl0.extend_from_slice(&[f64::NAN; 2]);
                out.tension_platform.push(f64::NAN);
                out.tension_exit.push(f64::NAN);
                out.strained_length.push(f64::NAN);
                out.status.push(e.status().code());
            }
        }
    }
    Ok(out)
}

/// Outputs of [`spatial_batch`]: cables solved between points in space.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SpatialColumns {
    /// World-frame stiffness at B, `n × 3 × 3` row-major [N/m].
    pub stiffness: Vec<f64>,
    /// World-frame force of the platform on the cable at B, `n × 3` [N].
    pub force: Vec<f64>,
    /// In-plane solution columns.
    pub solve: SolveColumns,
}

/// Solve `n` cables from exit points `a` to attachments `b` (both `n × 3`, world frame) and
/// return their world-frame stiffness and force at B.
///
/// # Errors
/// [`CdprError::InvalidInput`] only when the columns differ in length.
pub fn spatial_batch(
    a: &[f64],
    b: &[f64],
    cables: CableColumns<'_>,
    opts: &SolveOptions,
    parallel: bool,
) -> Result<SpatialColumns, CdprError> {
    let n = cables.l0.len();
    check_lengths(3 * n, &[("exit_point", a.len()), ("attachment", b.len())])?;
    cables.check(n)?;
    let items = map_indexed(n, parallel, |i| {
        let pa = Vector3::new(a[3 * i], a[3 * i + 1], a[3 * i + 2]);
        let pb = Vector3::new(b[3 * i], b[3 * i + 1], b[3 * i + 2]);
        let cable = cables.cable(i)?;
        let sc = SpatialCable::solve(&pa, &pb, &cable, opts)?;
        let k = sc.stiffness_world()?;
        Ok::<_, CdprError>((sc, k))
    })?;
    let mut out = SpatialColumns::default();
    let mut sol = Vec::with_capacity(n);
    for item in items {
        match item {
            Ok((sc, k)) => {
                out.stiffness.extend(k.transpose().iter().copied());
                out.force.extend(sc.force_world().iter().copied());
                sol.push(Ok(sc.solution));
            }
            Err(e) => {
                out.stiffness.extend_from_slice(&[f64::NAN; 9]);
                out.force.extend_from_slice(&[f64::NAN; 3]);
                sol.push(Err(e));
            }
        }
    }
    out.solve = collect_solutions(sol);
    Ok(out)
}

fn collect_solutions(items: Vec<Result<Solution, CdprError>>) -> SolveColumns {
    let mut out = SolveColumns::default();
    for item in items {
        match item {
            Ok(sol) => {
                let s = sol.state;
                out.fx.push(s.fx);
                out.fz.push(s.fz);
                out.tension_platform.push(s.tau_b);
                out.tension_exit.push(s.tau_a);
                out.residual.push(sol.residual);
                out.iterations
                    .push(i32::try_from(sol.iterations).unwrap_or(i32::MAX));
                out.status.push(Status::Ok.code());
            }
            Err(e) => {
                out.fx.push(f64::NAN);
                out.fz.push(f64::NAN);
                out.tension_platform.push(f64::NAN);
                out.tension_exit.push(f64::NAN);
                let (it, res) = match e {
                    CdprError::NotConverged {
                        iterations,
                        residual,
                        ..
                    } => (i32::try_from(iterations).unwrap_or(i32::MAX), residual),
                    _ => (0, f64::NAN),
                };
                out.residual.push(res);
                out.iterations.push(it);
                out.status.push(e.status().code());
            }
        }
    }
    out
}

/// Outputs of [`profile_batch`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ProfileColumns {
    /// In-plane points, `n × npts × 2` row-major `(x, z)` [m], at unstrained arc lengths
    /// `s_k = l0 k/(npts − 1)` from A.
    pub points: Vec<f64>,
    /// [`Status`] codes.
    pub status: Vec<i32>,
}

/// Profiles of `n` cables with end forces `(fx[i], fz[i])`, `npts ≥ 2` points each.
///
/// # Errors
/// [`CdprError::InvalidInput`] when the columns differ in length or `npts < 2`.
pub fn profile_batch(
    fx: &[f64],
    fz: &[f64],
    cables: CableColumns<'_>,
    npts: usize,
    parallel: bool,
) -> Result<ProfileColumns, CdprError> {
    let n = fx.len();
    check_lengths(n, &[("fz", fz.len())])?;
    cables.check(n)?;
    if npts < 2 {
        return Err(CdprError::invalid(
            "n",
            npts as f64,
            "need at least 2 points",
        ));
    }
    let total = n.checked_mul(npts).and_then(|p| p.checked_mul(2));
    let mut points = try_with_capacity::<f64>("n", total)?;
    let items = map_indexed(n, parallel, |i| {
        let c = cables.cable(i)?;
        let s = State::new(fx[i], fz[i], &c)?;
        let mut pts = try_with_capacity("n", Some(2 * npts))?;
        for k in 0..npts {
            let arc = if k + 1 == npts {
                c.l0
            } else {
                c.l0 * k as f64 / (npts - 1) as f64
            };
            let p = s.point_at(arc)?;
            pts.push(p[0]);
            pts.push(p[1]);
        }
        Ok::<_, CdprError>(pts)
    })?;
    let mut status = Vec::with_capacity(n);
    for item in items {
        match item {
            Ok(p) => {
                points.extend(p);
                status.push(Status::Ok.code());
            }
            Err(e) => {
                points.extend(std::iter::repeat_n(f64::NAN, 2 * npts));
                status.push(e.status().code());
            }
        }
    }
    Ok(ProfileColumns { points, status })
}
