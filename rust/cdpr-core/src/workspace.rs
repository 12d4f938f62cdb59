//! Workspace sweeps: the per-pose quantities of the statics and dynamics, for many poses
//! (docs/workspace.md#the-sweep).
//!
//! Each pose is independent (one inverse solve per model, forward solves under the load, the
//! stiffness, the spring and sag-static first frequencies, and the robot DSM), so a sweep is an
//! item-parallel map whose results do not depend on the number of threads. The first natural
//! frequency of the DSM is not searched here: the sweep keeps each pose's [`RobotDsm`], and the
//! one Wittrick–Williams search of the package (in Python) drives [`Sweep::counts`], batched
//! over poses.

use crate::batch::rows;
use crate::dsm::{
    check_eigenvalue_index, check_frequencies, sorted_eigenvalue, CountColumns, RobotDsm,
};
use crate::error::{try_with_capacity, CdprError, Status};
use crate::parallel::map_indexed;
use crate::platform::platform_mass;
use crate::robot::{Pose, Robot};
use crate::state::{Load, Model};
use crate::statics::{forward, inverse, StaticsOptions};
use crate::stiffness::{cartesian, StiffnessModel};
use nalgebra::{DMatrix, SymmetricEigen};

/// What to compute at each pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepOptions {
    /// The working load for the pose error (on top of the platform weight).
    pub load: Load,
    /// Compute the stiffness eigenvalues.
    pub stiffness: bool,
    /// Compute the pose error under `load` (catenary and spring, lengths held).
    pub pose_error: bool,
    /// Compute the spring and sag-static first frequencies and the cable-mode count, and keep
    /// the DSM for the search of the first DSM frequency.
    pub frequency: bool,
    /// Statics tolerances.
    pub statics: StaticsOptions,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            load: Load::default(),
            stiffness: true,
            pose_error: true,
            frequency: true,
            statics: StaticsOptions::default(),
        }
    }
}

/// Per-pose results (NaN for quantities not asked for).
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPoint {
    /// Tensions at the platform, catenary model [N] (m).
    pub tensions: Vec<f64>,
    /// Tensions at the platform, spring model [N] (m).
    pub tensions_spring: Vec<f64>,
    /// Unstrained lengths, catenary model [m] (m).
    pub unstrained_lengths: Vec<f64>,
    /// Catenary minus straight-spring unstrained lengths [m] (m).
    pub length_difference: Vec<f64>,
    /// Largest Irvine parameter λ² of the cables.
    pub max_lambda2: f64,
    /// Smallest eigenvalue of the translational block of K, catenary / spring [N/m].
    pub min_translational_stiffness: [f64; 2],
    /// Smallest eigenvalue of the rotational block of K, catenary / spring [N m/rad].
    pub min_rotational_stiffness: [f64; 2],
    /// Position error norm under the load, catenary / spring [m].
    pub pose_error: [f64; 2],
    /// Rotation error norm under the load, catenary / spring [rad].
    pub rotation_error: [f64; 2],
    /// First natural frequency of the spring and the sag-static models [rad/s].
    pub first_frequency: [f64; 2],
    /// Clamped-cable natural frequencies below the first sag-static (platform) frequency.
    pub cable_modes_below_platform: u64,
    /// Status of the pose error (a forward solve under the load can fail where the statics
    /// succeeded; its fields are then NaN and the rest of the pose is kept).
    pub pose_error_status: Status,
    /// Status of the frequencies (e.g. an unstable equilibrium).
    pub frequency_status: Status,
    /// What failed, when a requested quantity failed (empty otherwise).
    pub message: String,
}

fn block_min(k: &DMatrix<f64>, start: usize) -> f64 {
    if k.nrows() < start + 3 {
        return f64::NAN;
    }
    let b = k.fixed_view::<3, 3>(start, start).into_owned();
    SymmetricEigen::new((b + b.transpose()) * 0.5)
        .eigenvalues
        .min()
}

/// Smallest ω² of `K φ = ω² M φ` (M positive definite).
fn min_eigen(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Result<f64, CdprError> {
    let ch = m
        .clone()
        .cholesky()
        .ok_or_else(|| CdprError::degenerate("platform mass matrix is not positive definite"))?;
    let l = ch.l();
    let linv = l
        .clone()
        .try_inverse()
        .ok_or_else(|| CdprError::degenerate("platform mass matrix is singular"))?;
    let a = &linv * ((k + k.transpose()) * 0.5) * linv.transpose();
    Ok(SymmetricEigen::new(a).eigenvalues.min())
}

/// First natural frequencies `[spring, sag-static]` [rad/s] and the clamped-cable modes below
/// the sag-static one.
fn first_frequencies(
    robot: &Robot,
    pose: &Pose,
    dsm: &RobotDsm,
    kc: &DMatrix<f64>,
    ks: &DMatrix<f64>,
) -> Result<([f64; 2], u64), CdprError> {
    let mass = platform_mass(robot, pose, 0.0);
    let w_sag = min_eigen(kc, &mass)?;
    let w_spr = min_eigen(ks, &mass)?;
    if w_sag.is_nan() || w_sag <= 0.0 {
        return Err(CdprError::degenerate(
            "unstable equilibrium: the catenary stiffness is not positive definite",
        ));
    }
    let w_sag = w_sag.sqrt();
    Ok(([w_spr.max(0.0).sqrt(), w_sag], dsm.j0(w_sag)))
}

/// Every sweep quantity at one pose, and the robot DSM there when the frequencies were asked
/// for and could be evaluated.
///
/// # Errors
/// An error of the inverse statics (infeasible pose, ...) fails the pose. A failure of the
/// pose error or of the frequencies only empties those fields, with its own status.
pub fn sweep_pose(
    robot: &Robot,
    pose: &Pose,
    opts: &SweepOptions,
) -> Result<(SweepPoint, Option<RobotDsm>), CdprError> {
    let nan = f64::NAN;
    let none = Load::default();
    let cat = inverse(robot, pose, Model::Catenary, &none, &opts.statics)?;
    let spr = inverse(robot, pose, Model::Spring, &none, &opts.statics)?;
    let l0: Vec<f64> = cat.cables.iter().map(|c| c.l0).collect();
    let l0s: Vec<f64> = spr.cables.iter().map(|c| c.l0).collect();
    let mut p = SweepPoint {
        tensions: cat.cables.iter().map(|c| c.tension_platform).collect(),
        tensions_spring: spr.cables.iter().map(|c| c.tension_platform).collect(),
        length_difference: l0.iter().zip(&l0s).map(|(a, b)| a - b).collect(),
        unstrained_lengths: l0.clone(),
        max_lambda2: nan,
        min_translational_stiffness: [nan; 2],
        min_rotational_stiffness: [nan; 2],
        pose_error: [nan; 2],
        rotation_error: [nan; 2],
        first_frequency: [nan; 2],
        cable_modes_below_platform: 0,
        pose_error_status: Status::Ok,
        frequency_status: Status::Ok,
        message: String::new(),
    };
    let dsm = RobotDsm::new(robot, &cat)?;
    p.max_lambda2 = dsm.cables.iter().map(|c| c.lambda2).fold(0.0, f64::max);
    let kc = cartesian(robot, &cat, StiffnessModel::Catenary)?;
    let ks = cartesian(robot, &spr, StiffnessModel::Spring)?;
    if opts.stiffness {
        p.min_translational_stiffness = [block_min(&kc, 0), block_min(&ks, 0)];
        p.min_rotational_stiffness = [block_min(&kc, 3), block_min(&ks, 3)];
    }
    if opts.pose_error {
        let errors = || -> Result<([f64; 2], [f64; 2]), CdprError> {
            let fc = forward(robot, &l0, Model::Catenary, &opts.load, pose, &opts.statics)?;
            let fs = forward(robot, &l0s, Model::Spring, &opts.load, pose, &opts.statics)?;
            let (ec, es) = (fc.pose.error(pose), fs.pose.error(pose));
            Ok((
                [ec.fixed_rows::<3>(0).norm(), es.fixed_rows::<3>(0).norm()],
                [ec.fixed_rows::<3>(3).norm(), es.fixed_rows::<3>(3).norm()],
            ))
        };
        match errors() {
            Ok((pe, re)) => {
                p.pose_error = pe;
                p.rotation_error = re;
            }
            Err(e) => {
                p.pose_error_status = e.status();
                p.message = format!("pose error under the load: {e}");
            }
        }
    }
    if !opts.frequency {
        return Ok((p, None));
    }
    match first_frequencies(robot, pose, &dsm, &kc, &ks) {
        Ok((f, n)) => {
            p.first_frequency = f;
            p.cable_modes_below_platform = n;
            Ok((p, Some(dsm)))
        }
        Err(e) => {
            p.frequency_status = e.status();
            if p.message.is_empty() {
                p.message = format!("natural frequencies: {e}");
            }
            Ok((p, None))
        }
    }
}

/// The sweep of `n` poses as flat row-major columns (NaN where a quantity was not asked for or
/// failed), `m` cables.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SweepColumns {
    /// Number of poses.
    pub n: usize,
    /// Number of cables.
    pub m: usize,
    /// Tensions at the platform, catenary model [N], `(n, m)`.
    pub tensions: Vec<f64>,
    /// Tensions at the platform, spring model [N], `(n, m)`.
    pub tensions_spring: Vec<f64>,
    /// Unstrained lengths, catenary model [m], `(n, m)`.
    pub unstrained_lengths: Vec<f64>,
    /// Catenary minus spring unstrained lengths [m], `(n, m)`.
    pub length_difference: Vec<f64>,
    /// Largest Irvine parameter λ² [-], `(n,)`.
    pub max_lambda2: Vec<f64>,
    /// Smallest translational stiffness eigenvalue, catenary [N/m], `(n,)`.
    pub min_translational_stiffness: Vec<f64>,
    /// Smallest translational stiffness eigenvalue, spring [N/m], `(n,)`.
    pub min_translational_stiffness_spring: Vec<f64>,
    /// Smallest rotational stiffness eigenvalue, catenary [N m/rad], `(n,)`.
    pub min_rotational_stiffness: Vec<f64>,
    /// Smallest rotational stiffness eigenvalue, spring [N m/rad], `(n,)`.
    pub min_rotational_stiffness_spring: Vec<f64>,
    /// Position error norm under the load, catenary [m], `(n,)`.
    pub pose_error_catenary: Vec<f64>,
    /// Position error norm under the load, spring [m], `(n,)`.
    pub pose_error_spring: Vec<f64>,
    /// Rotation error norm under the load, catenary [rad], `(n,)`.
    pub rotation_error_catenary: Vec<f64>,
    /// Rotation error norm under the load, spring [rad], `(n,)`.
    pub rotation_error_spring: Vec<f64>,
    /// First natural frequency of the spring model [rad/s], `(n,)`.
    pub first_omega_spring: Vec<f64>,
    /// First natural frequency of the sag-static model [rad/s], `(n,)`.
    pub first_omega_sag_static: Vec<f64>,
    /// Clamped-cable modes below the sag-static frequency (NaN without frequencies), `(n,)`.
    pub cable_modes_below_sag_static: Vec<f64>,
    /// Status of the pose error, `(n,)`.
    pub pose_error_status: Vec<i32>,
    /// Status of the frequencies, `(n,)`.
    pub frequency_status: Vec<i32>,
    /// Status of the pose, `(n,)`: 0 when every requested quantity was computed, else the
    /// status of the first that failed (the statics, then the pose error, then the
    /// frequencies); the quantities that were computed are kept.
    pub status: Vec<i32>,
    /// What failed at each pose (empty when nothing did), `(n,)`.
    pub messages: Vec<String>,
}

/// A sweep: its columns, and the robot DSM of every pose whose frequencies can be searched.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sweep {
    /// The per-pose quantities.
    pub columns: SweepColumns,
    /// The DSM of each pose (None where the pose failed or frequencies were not asked for).
    pub dsms: Vec<Option<RobotDsm>>,
}

/// Sweep `poses` (`(n, 6)` flat, `[x, y, z, rx, ry, rz]`).
///
/// ```
/// use cdpr_core::robot::examples::r8;
/// use cdpr_core::workspace::{sweep, SweepOptions};
/// let robot = r8(0.1);
/// // A reachable pose, and one above the exit points (z = 3 m) that no cable can hold.
/// let poses = [0.2, -0.1, 1.2, 0.0, 0.0, 0.0, 0.0, 0.0, 3.5, 0.0, 0.0, 0.0];
/// let s = sweep(&robot, &poses, &SweepOptions::default(), true)?;
/// let c = &s.columns;
/// assert_eq!((c.n, c.m), (2, 8));
/// // The first pose is solved, its tensions within the bounds and its DSM kept; the second
/// // has a non-zero status, NaN outputs and a message, and no DSM.
/// assert_eq!(c.status[0], 0);
/// assert!(c.tensions[..8].iter().all(|&t| t >= 1.0 - 1e-9 && t.is_finite()));
/// assert!(c.first_omega_sag_static[0] > 0.0 && s.dsms[0].is_some());
/// assert_ne!(c.status[1], 0);
/// assert!(c.tensions[8..].iter().all(|t| t.is_nan()) && !c.messages[1].is_empty());
/// assert!(s.dsms[1].is_none());
/// # Ok::<(), cdpr_core::CdprError>(())
/// ```
///
/// # Errors
/// [`CdprError::InvalidInput`] when `poses` is not `(n, 6)`; per-pose failures are statuses.
pub fn sweep(
    robot: &Robot,
    poses: &[f64],
    opts: &SweepOptions,
    parallel: bool,
) -> Result<Sweep, CdprError> {
    let n = rows("poses", poses, 6)?;
    let items = map_indexed(n, parallel, |k| {
        let pose = Pose::from_slice("pose", &poses[6 * k..6 * k + 6])?;
        sweep_pose(robot, &pose, opts)
    })?;
    let m = robot.m();
    let nan = f64::NAN;
    let per_pose = || vec![nan; n];
    let per_cable = || vec![nan; n * m];
    let mut c = SweepColumns {
        n,
        m,
        tensions: per_cable(),
        tensions_spring: per_cable(),
        unstrained_lengths: per_cable(),
        length_difference: per_cable(),
        max_lambda2: per_pose(),
        min_translational_stiffness: per_pose(),
        min_translational_stiffness_spring: per_pose(),
        min_rotational_stiffness: per_pose(),
        min_rotational_stiffness_spring: per_pose(),
        pose_error_catenary: per_pose(),
        pose_error_spring: per_pose(),
        rotation_error_catenary: per_pose(),
        rotation_error_spring: per_pose(),
        first_omega_spring: per_pose(),
        first_omega_sag_static: per_pose(),
        cable_modes_below_sag_static: per_pose(),
        pose_error_status: vec![Status::Ok.code(); n],
        frequency_status: vec![Status::Ok.code(); n],
        status: vec![Status::Ok.code(); n],
        messages: vec![String::new(); n],
    };
    let mut dsms = Vec::with_capacity(n);
    for (k, item) in items.into_iter().enumerate() {
        match item {
            Ok((p, dsm)) => {
                let cable = k * m..(k + 1) * m;
                c.tensions[cable.clone()].copy_from_slice(&p.tensions);
                c.tensions_spring[cable.clone()].copy_from_slice(&p.tensions_spring);
                c.unstrained_lengths[cable.clone()].copy_from_slice(&p.unstrained_lengths);
                c.length_difference[cable].copy_from_slice(&p.length_difference);
                c.max_lambda2[k] = p.max_lambda2;
                [
                    c.min_translational_stiffness[k],
                    c.min_translational_stiffness_spring[k],
                ] = p.min_translational_stiffness;
                [
                    c.min_rotational_stiffness[k],
                    c.min_rotational_stiffness_spring[k],
                ] = p.min_rotational_stiffness;
                [c.pose_error_catenary[k], c.pose_error_spring[k]] = p.pose_error;
                [c.rotation_error_catenary[k], c.rotation_error_spring[k]] = p.rotation_error;
                [c.first_omega_spring[k], c.first_omega_sag_static[k]] = p.first_frequency;
                if opts.frequency && p.frequency_status == Status::Ok {
                    c.cable_modes_below_sag_static[k] = p.cable_modes_below_platform as f64;
                }
                c.pose_error_status[k] = p.pose_error_status.code();
                c.frequency_status[k] = p.frequency_status.code();
                let failed = [p.pose_error_status, p.frequency_status]
                    .into_iter()
                    .find(|s| *s != Status::Ok);
                if let Some(s) = failed {
                    c.status[k] = s.code();
                    c.messages[k] = p.message;
                }
                dsms.push(dsm);
            }
            Err(e) => {
                c.status[k] = e.status().code();
                c.messages[k] = e.to_string();
                dsms.push(None);
            }
        }
    }
    Ok(Sweep { columns: c, dsms })
}

impl Sweep {
    /// The DSM of each pose `items[k]`, for evaluations at `omegas[k]` (checked).
    fn checked(&self, items: &[i64], omegas: &[f64]) -> Result<Vec<&RobotDsm>, CdprError> {
        crate::batch::check_len("omegas", omegas.len(), items.len())?;
        check_frequencies(omegas)?;
        self.dsms_of(items)
    }

    /// The DSM of each pose `items[k]`.
    fn dsms_of(&self, items: &[i64]) -> Result<Vec<&RobotDsm>, CdprError> {
        items
            .iter()
            .map(
                |&k| match usize::try_from(k).ok().and_then(|k| self.dsms.get(k)) {
                    Some(Some(d)) => Ok(d),
                    _ => Err(CdprError::invalid(
                        "items",
                        k as f64,
                        "no DSM for this pose (it failed, or frequencies were not asked for)",
                    )),
                },
            )
            .collect()
    }

    /// Platform degrees of freedom and cables of the swept robot (3 and 0 for an empty sweep).
    #[must_use]
    pub fn dimensions(&self) -> (usize, usize) {
        self.dsms
            .iter()
            .flatten()
            .next()
            .map_or((3, 0), |d| (d.dof(), d.cables.len()))
    }

    /// Wittrick–Williams counts `(Σ J0, s{K_R})` of pose `items[k]` at `omegas[k]` [rad/s]
    /// (docs/dynamics.md#wittrick-williams): the batch the frequency search drives.
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] for arrays of different lengths, a pose index out of range
    /// or without a DSM (failed, or frequencies were not asked for), or a negative or non-finite
    /// frequency.
    pub fn counts(
        &self,
        items: &[i64],
        omegas: &[f64],
        parallel: bool,
    ) -> Result<CountColumns, CdprError> {
        let dsms = self.checked(items, omegas)?;
        let pairs = map_indexed(items.len(), parallel, |k| dsms[k].count(omegas[k]))?;
        Ok(CountColumns::from_pairs(&pairs))
    }

    /// Undamped robot DSM (symmetrised) of pose `items[k]` at `omegas[k]` [rad/s],
    /// `(k, dof, dof)` row-major: the mode shapes of the platform-mode search.
    ///
    /// # Errors
    /// As [`Sweep::counts`].
    pub fn undamped(
        &self,
        items: &[i64],
        omegas: &[f64],
        parallel: bool,
    ) -> Result<Vec<f64>, CdprError> {
        let dsms = self.checked(items, omegas)?;
        let (dof, _) = self.dimensions();
        let mut out = try_with_capacity("items", items.len().checked_mul(dof * dof))?;
        let ms = map_indexed(items.len(), parallel, |k| {
            let m = dsms[k].matrix(omegas[k]);
            (&m + m.transpose()) * 0.5
        })?;
        for m in &ms {
            for i in 0..m.nrows() {
                out.extend(m.row(i).iter().copied());
            }
        }
        Ok(out)
    }

    /// The `index[k]`-th smallest eigenvalue (0-based) of the undamped robot DSM of pose
    /// `items[k]` at `omegas[k]` [rad/s]: in a bracket holding one natural frequency and no
    /// cable pole, with `index` the negative count at its bottom, a continuous decreasing
    /// function with one zero, at the natural frequency (docs/dynamics.md#wittrick-williams).
    ///
    /// # Errors
    /// As [`Sweep::counts`], and an `index` outside `0..dof`.
    pub fn eigenvalues(
        &self,
        items: &[i64],
        omegas: &[f64],
        index: &[i64],
        parallel: bool,
    ) -> Result<Vec<f64>, CdprError> {
        crate::batch::check_len("index", index.len(), items.len())?;
        let dsms = self.checked(items, omegas)?;
        let (dof, _) = self.dimensions();
        check_eigenvalue_index(index, dof)?;
        map_indexed(items.len(), parallel, |k| {
            let m = dsms[k].matrix(omegas[k]);
            sorted_eigenvalue(&m, usize::try_from(index[k]).unwrap_or(0)).unwrap_or(f64::NAN)
        })
    }

    /// World-frame undamped 3×3 cable blocks of pose `items[k]` at `omegas[k]` [rad/s],
    /// `(k, m, 3, 3)` row-major: the cables' kinetic energy of a mode.
    ///
    /// # Errors
    /// As [`Sweep::counts`].
    pub fn cable_blocks(
        &self,
        items: &[i64],
        omegas: &[f64],
        parallel: bool,
    ) -> Result<Vec<f64>, CdprError> {
        let dsms = self.checked(items, omegas)?;
        let (_, m) = self.dimensions();
        let mut out = try_with_capacity("items", items.len().checked_mul(m * 9))?;
        let blocks = map_indexed(items.len(), parallel, |k| {
            let d = dsms[k];
            d.cables
                .iter()
                .flat_map(|c| {
                    c.world(&c.local(omegas[k]))
                        .transpose()
                        .iter()
                        .copied()
                        .collect::<Vec<_>>()
                })
                .collect::<Vec<f64>>()
        })?;
        for b in &blocks {
            out.extend_from_slice(b);
        }
        Ok(out)
    }

    /// Platform mass matrix about the reference point [kg, kg m, kg m²] and the cables' lever
    /// arms `r_i` [m] of each pose `items[k]`: `(k, dof, dof)` and `(k, m, 3)` row-major.
    ///
    /// # Errors
    /// As [`Sweep::counts`].
    pub fn platform(&self, items: &[i64]) -> Result<(Vec<f64>, Vec<f64>), CdprError> {
        let dsms = self.dsms_of(items)?;
        let (dof, m) = self.dimensions();
        let mut mass = try_with_capacity("items", items.len().checked_mul(dof * dof))?;
        let mut levers = try_with_capacity("items", items.len().checked_mul(m * 3))?;
        for d in dsms {
            for i in 0..dof {
                mass.extend(d.mass.row(i).iter().copied());
            }
            for r in &d.levers {
                levers.extend(r.iter().copied());
            }
        }
        Ok((mass, levers))
    }
}
