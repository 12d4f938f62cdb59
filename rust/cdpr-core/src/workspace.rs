//! Workspace sweeps: every per-pose quantity of the statics and dynamics, for many poses.
//!
//! Each pose is independent (one inverse solve per model, forward solves under the load, the
//! stiffness, the first natural frequencies), so a sweep is an item-parallel map whose results
//! do not depend on the number of threads.

use crate::dsm::{platform_mass, RobotDsm};
use crate::error::{CdprError, Status};
use crate::robot::{Pose, Robot};
use crate::statics::{forward, inverse, Load, Model, StaticsOptions};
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
    /// Compute the first natural frequencies (DSM, spring, sag-static) and the cable-mode count.
    pub frequency: bool,
    /// Statics tolerances.
    pub statics: StaticsOptions,
    /// Relative tolerance of the first DSM frequency.
    pub rtol_frequency: f64,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            load: Load::default(),
            stiffness: true,
            pose_error: true,
            frequency: true,
            statics: StaticsOptions::default(),
            rtol_frequency: 1e-9,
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
    /// First natural frequency: DSM, spring, sag-static [rad/s].
    pub first_frequency: [f64; 3],
    /// Clamped-cable natural frequencies below the first sag-static (platform) frequency.
    pub cable_modes_below_platform: u32,
    /// Status of the pose error (a forward solve under the load can fail where the statics
    /// succeeded; its fields are then NaN and the rest of the pose is kept).
    pub pose_error_status: Status,
    /// Status of the frequencies (e.g. an unstable equilibrium).
    pub frequency_status: Status,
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
    let ch = m.clone().cholesky().ok_or_else(|| CdprError::Degenerate {
        context: "platform mass matrix is not positive definite".into(),
    })?;
    let l = ch.l();
    let linv = l
        .clone()
        .try_inverse()
        .ok_or_else(|| CdprError::Degenerate {
            context: "platform mass matrix is singular".into(),
        })?;
    let a = &linv * ((k + k.transpose()) * 0.5) * linv.transpose();
    Ok(SymmetricEigen::new(a).eigenvalues.min())
}

/// First natural frequencies `[DSM, spring, sag-static]` [rad/s] and the clamped-cable modes
/// below the sag-static one.
fn first_frequencies(
    robot: &Robot,
    pose: &Pose,
    dsm: &RobotDsm,
    kc: &DMatrix<f64>,
    ks: &DMatrix<f64>,
    rtol: f64,
) -> Result<([f64; 3], u32), CdprError> {
    let mass = platform_mass(robot, pose, 0.0);
    let w_sag = min_eigen(kc, &mass)?;
    let w_spr = min_eigen(ks, &mass)?;
    if w_sag.is_nan() || w_sag <= 0.0 {
        return Err(CdprError::Degenerate {
            context: "unstable equilibrium: the catenary stiffness is not positive definite".into(),
        });
    }
    let w_sag = w_sag.sqrt();
    let below = dsm.j0(w_sag);
    // First DSM frequency: bisection on the Wittrick–Williams count J(ω) ≥ 1.
    let count = |w: f64| {
        let (j0, s) = dsm.count(w);
        j0 + s
    };
    if count(0.0) != 0 {
        return Err(CdprError::Degenerate {
            context: "unstable equilibrium: the robot DSM is indefinite at zero frequency".into(),
        });
    }
    let mut hi = w_sag;
    let mut grow = 0;
    while count(hi) < 1 {
        hi *= 2.0;
        grow += 1;
        if grow > 60 {
            return Err(CdprError::NotConverged {
                what: "first natural frequency (no mode found)".into(),
                iterations: grow,
                residual: f64::NAN,
            });
        }
    }
    let mut lo = 0.0;
    while hi - lo > rtol * hi {
        let mid = 0.5 * (lo + hi);
        if count(mid) >= 1 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(([0.5 * (lo + hi), w_spr.max(0.0).sqrt(), w_sag], below))
}

/// Every sweep quantity at one pose.
///
/// # Errors
/// An error of the inverse statics (infeasible pose, ...) fails the pose. A failure of the
/// pose error or of the frequencies only empties those fields, with its own status.
pub fn sweep_pose(
    robot: &Robot,
    pose: &Pose,
    opts: &SweepOptions,
) -> Result<SweepPoint, CdprError> {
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
        first_frequency: [nan; 3],
        cable_modes_below_platform: 0,
        pose_error_status: Status::Ok,
        frequency_status: Status::Ok,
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
            Err(e) => p.pose_error_status = e.status(),
        }
    }
    if opts.frequency {
        match first_frequencies(robot, pose, &dsm, &kc, &ks, opts.rtol_frequency) {
            Ok((f, n)) => {
                p.first_frequency = f;
                p.cable_modes_below_platform = n;
            }
            Err(e) => p.frequency_status = e.status(),
        }
    }
    Ok(p)
}
