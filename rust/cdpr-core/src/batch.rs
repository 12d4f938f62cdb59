//! Robot statics over many items (poses or load cases): the batch loops and the packing of the
//! per-item results into flat columns, with a status and NaN for each failed item, so that one
//! bad item loses nothing else (docs/conventions.md#errors-warnings-and-status-codes).
//!
//! Items are independent and evaluated by [`map_indexed`]: results are bit-for-bit identical
//! whatever the number of threads.

use crate::catenary::CablePlane;
use crate::error::{CdprError, Status};
use crate::parallel::map_indexed;
use crate::robot::{Pose, Robot};
use crate::state::{Load, Model, Statics};
use crate::statics::{
    forward, inextensible_knee, inverse, inverse_from, is_stable, StaticsOptions,
};
use nalgebra::Vector3;

/// One solved item: the statics and whether its equilibrium is stable.
pub type StaticsItem = Result<(Statics, bool), CdprError>;

/// Per-item statics results as flat row-major columns: `n` items of a robot with `m` cables.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StaticsColumns {
    /// Number of items.
    pub n: usize,
    /// Number of cables.
    pub m: usize,
    /// Poses `[x, y, z, rx, ry, rz]` [m, rad], `(n, 6)`.
    pub pose: Vec<f64>,
    /// Horizontal force of the platform on each cable at B [N], `(n, m)`.
    pub fx: Vec<f64>,
    /// Vertical force of the platform on each cable at B [N], `(n, m)`.
    pub fz: Vec<f64>,
    /// Unstrained lengths [m], `(n, m)`.
    pub unstrained_lengths: Vec<f64>,
    /// Tensions at the platform [N], `(n, m)`.
    pub tensions: Vec<f64>,
    /// Tensions at the exit points [N], `(n, m)`.
    pub tensions_exit: Vec<f64>,
    /// Forces of the cables on the platform, world frame [N], `(n, m, 3)`.
    pub forces: Vec<f64>,
    /// Cables at `tension_min`, `(n, m)`.
    pub at_min: Vec<bool>,
    /// Cables at `tension_max`, `(n, m)`.
    pub at_max: Vec<bool>,
    /// Straight cables gone slack, `(n, m)`.
    pub slack: Vec<bool>,
    /// Equilibrium residual [N], `(n,)`.
    pub residual: Vec<f64>,
    /// Outer iterations, `(n,)`.
    pub iterations: Vec<i32>,
    /// Stiffness of the model positive definite, `(n,)`.
    pub stable: Vec<bool>,
    /// Status code (0: solved), `(n,)`.
    pub status: Vec<i32>,
    /// Error message of each failed item (empty when solved), `(n,)`.
    pub messages: Vec<String>,
    /// Cable indices named by each item's error, `(n,)`.
    pub error_cables: Vec<Vec<usize>>,
}

impl StaticsColumns {
    /// Pack per-item results (NaN, `false` and a non-zero status for failed items).
    #[must_use]
    pub fn pack(m: usize, items: &[StaticsItem]) -> Self {
        let n = items.len();
        let nan = f64::NAN;
        let mut c = StaticsColumns {
            n,
            m,
            pose: vec![nan; 6 * n],
            fx: vec![nan; n * m],
            fz: vec![nan; n * m],
            unstrained_lengths: vec![nan; n * m],
            tensions: vec![nan; n * m],
            tensions_exit: vec![nan; n * m],
            forces: vec![nan; 3 * n * m],
            at_min: vec![false; n * m],
            at_max: vec![false; n * m],
            slack: vec![false; n * m],
            residual: vec![nan; n],
            iterations: vec![0; n],
            stable: vec![false; n],
            status: vec![Status::Ok.code(); n],
            messages: vec![String::new(); n],
            error_cables: vec![Vec::new(); n],
        };
        for (k, item) in items.iter().enumerate() {
            match item {
                Ok((st, stable)) => {
                    c.pose[6 * k..6 * k + 6].copy_from_slice(&st.pose.to_array());
                    for (i, cs) in st.cables.iter().enumerate() {
                        let j = k * m + i;
                        c.fx[j] = cs.fx;
                        c.fz[j] = cs.fz;
                        c.unstrained_lengths[j] = cs.l0;
                        c.tensions[j] = cs.tension_platform;
                        c.tensions_exit[j] = cs.tension_exit;
                        c.forces[3 * j..3 * j + 3]
                            .copy_from_slice(cs.force_on_platform().as_slice());
                        c.slack[j] = cs.slack;
                    }
                    for &i in &st.at_min {
                        c.at_min[k * m + i] = true;
                    }
                    for &i in &st.at_max {
                        c.at_max[k * m + i] = true;
                    }
                    c.residual[k] = st.residual;
                    c.iterations[k] = i32::try_from(st.iterations).unwrap_or(i32::MAX);
                    c.stable[k] = *stable;
                }
                Err(e) => {
                    c.status[k] = e.status().code();
                    if let CdprError::NotConverged {
                        iterations,
                        residual,
                        ..
                    } = e
                    {
                        c.iterations[k] = i32::try_from(*iterations).unwrap_or(i32::MAX);
                        c.residual[k] = *residual;
                    }
                    c.messages[k] = e.to_string();
                    c.error_cables[k] = e.cables().to_vec();
                }
            }
        }
        c
    }
}

/// Check that a flat array holds `n` rows of `width` numbers; returns `n`.
///
/// # Errors
/// [`CdprError::InvalidInput`] naming `field`.
pub fn rows(field: &str, values: &[f64], width: usize) -> Result<usize, CdprError> {
    if width == 0 || values.len() % width != 0 {
        return Err(CdprError::invalid(
            field,
            values.len() as f64,
            format!("expected rows of {width} numbers"),
        ));
    }
    Ok(values.len() / width)
}

/// Check that a column has `n` entries.
///
/// # Errors
/// [`CdprError::InvalidInput`] naming `field`.
pub fn check_len(field: &str, len: usize, n: usize) -> Result<(), CdprError> {
    if len == n {
        Ok(())
    } else {
        Err(CdprError::invalid(
            field,
            len as f64,
            format!("expected {n} entries, one per item"),
        ))
    }
}

/// The number of items of pose arrays `(n, 6)` with their wrenches `(n, 6)` and added masses
/// `(n,)`, checked.
fn pose_rows(poses: &[f64], wrenches: &[f64], added_mass: &[f64]) -> Result<usize, CdprError> {
    let n = rows("poses", poses, 6)?;
    check_len("wrench", rows("wrench", wrenches, 6)?, n)?;
    check_len("added_mass", added_mass.len(), n)?;
    Ok(n)
}

/// Pose and load of item `k` of checked pose arrays.
fn pose_and_load(
    poses: &[f64],
    wrenches: &[f64],
    added_mass: &[f64],
    k: usize,
) -> Result<(Pose, Load), CdprError> {
    let pose = Pose::from_slice("pose", &poses[6 * k..6 * k + 6])?;
    let load = Load::from_slice(&wrenches[6 * k..6 * k + 6], added_mass[k])?;
    Ok((pose, load))
}

/// Inverse statics of `n` poses (`poses` `(n, 6)`, `wrenches` `(n, 6)`, `added_mass` `(n,)`),
/// each item with its stability (`false` where it cannot be evaluated).
///
/// # Errors
/// [`CdprError::InvalidInput`] for inconsistent array lengths; per-item failures are items.
pub fn inverse_batch(
    robot: &Robot,
    poses: &[f64],
    wrenches: &[f64],
    added_mass: &[f64],
    model: Model,
    opts: &StaticsOptions,
    parallel: bool,
) -> Result<Vec<StaticsItem>, CdprError> {
    let n = pose_rows(poses, wrenches, added_mass)?;
    map_indexed(n, parallel, |k| {
        let (pose, load) = pose_and_load(poses, wrenches, added_mass, k)?;
        let st = inverse(robot, &pose, model, &load, opts)?;
        let stable = is_stable(robot, &st).unwrap_or(false);
        Ok((st, stable))
    })
}

/// [`inextensible_knee`] of `n` spans: horizontal `x` ≥ 0 [m], vertical `z` of B above A [m],
/// cable weights `weight` ≥ 0 [N/m], all `(n,)`.
///
/// # Errors
/// [`CdprError::InvalidInput`] naming the array for a length mismatch or a value out of range.
pub fn inextensible_knees(x: &[f64], z: &[f64], weight: &[f64]) -> Result<Vec<f64>, CdprError> {
    check_len("z", z.len(), x.len())?;
    check_len("weight", weight.len(), x.len())?;
    let bad = |field: &str, v: f64, what: &str| Err(CdprError::invalid(field, v, what));
    for k in 0..x.len() {
        if !(x[k].is_finite() && x[k] >= 0.0) {
            return bad("x", x[k], "a horizontal span must be finite and >= 0");
        }
        if !z[k].is_finite() {
            return bad("z", z[k], "a vertical span must be finite");
        }
        if !(weight[k].is_finite() && weight[k] >= 0.0) {
            return bad(
                "weight",
                weight[k],
                "a cable weight must be finite and >= 0",
            );
        }
    }
    Ok((0..x.len())
        .map(|k| {
            let plane = CablePlane {
                u: Vector3::x(),
                v: Vector3::y(),
                x: x[k],
                z: z[k],
            };
            inextensible_knee(&plane, weight[k])
        })
        .collect())
}

/// Poses of a path solved one after the other, each from the previous solution (a fixed
/// number, so that the segments, solved in parallel, do not depend on the thread count).
pub const PATH_SEGMENT: usize = 64;

/// Inverse statics along an ordered path of `n` poses (arrays as in [`inverse_batch`]), each
/// pose warm-started from the solution of the pose before it ([`inverse_from`]) within
/// segments of [`PATH_SEGMENT`] poses; a pose after a failed one starts cold, and a warm start
/// that fails is retried cold. Each solution is the one [`inverse_batch`] gives, to the solve's
/// tolerance, except on the workspace boundary, where the warm start can find a solution the
/// cold iteration misses (docs/statics.md#trajectories).
///
/// # Errors
/// As [`inverse_batch`].
pub fn inverse_path(
    robot: &Robot,
    poses: &[f64],
    wrenches: &[f64],
    added_mass: &[f64],
    model: Model,
    opts: &StaticsOptions,
    parallel: bool,
) -> Result<Vec<StaticsItem>, CdprError> {
    let n = pose_rows(poses, wrenches, added_mass)?;
    let segments = n.div_ceil(PATH_SEGMENT);
    let parts = map_indexed(segments, parallel, |s| {
        let mut out: Vec<StaticsItem> = Vec::with_capacity(PATH_SEGMENT);
        let mut previous: Option<Statics> = None;
        let mut before: Option<Statics> = None;
        for k in s * PATH_SEGMENT..((s + 1) * PATH_SEGMENT).min(n) {
            let item = pose_and_load(poses, wrenches, added_mass, k).and_then(|(pose, load)| {
                // From the two solutions before, extrapolated to this pose, else the last.
                let start = match (&previous, &before) {
                    (Some(p), Some(b)) => Some(extrapolate(robot, b, p, &pose)),
                    (p, _) => p.clone(),
                };
                // A warm start that fails is retried cold: a pose is reported failed only
                // where the cold solve fails too.
                inverse_from(robot, &pose, model, &load, opts, start.as_ref()).or_else(|e| {
                    if start.is_some() {
                        inverse(robot, &pose, model, &load, opts)
                    } else {
                        Err(e)
                    }
                })
            });
            before = if item.is_ok() { previous.take() } else { None };
            previous = item.as_ref().ok().cloned();
            out.push(item.map(|st| {
                let stable = is_stable(robot, &st).unwrap_or(false);
                (st, stable)
            }));
        }
        out
    })?;
    Ok(parts.into_iter().flatten().collect())
}

/// The start of a path's next pose from the solutions `before` and `last` of the two poses
/// before it: each cable's tension, forces and length extrapolated linearly along the path,
/// `last + r (last − before)`, with `r` the ratio of the pose steps (positions plus rotations
/// times the robot's length scale); `last` itself where the steps are too uneven for a line
/// (`r` outside (0, 2]). A start only: [`inverse_from`] solves the pose from it.
fn extrapolate(robot: &Robot, before: &Statics, last: &Statics, pose: &Pose) -> Statics {
    let l = robot.length_scale();
    let dist = |a: &Pose, b: &Pose| {
        let e = a.error(b);
        (e.fixed_rows::<3>(0).norm_squared() + l * l * e.fixed_rows::<3>(3).norm_squared()).sqrt()
    };
    let (d1, d0) = (dist(pose, &last.pose), dist(&last.pose, &before.pose));
    let r = d1 / d0;
    let mut start = last.clone();
    if !(r > 0.0 && r <= 2.0) || before.cables.len() != last.cables.len() {
        return start;
    }
    for (c, b) in start.cables.iter_mut().zip(&before.cables) {
        let ext = |now: f64, then: f64| now + r * (now - then);
        c.tension_platform = ext(c.tension_platform, b.tension_platform);
        c.fx = ext(c.fx, b.fx);
        c.fz = ext(c.fz, b.fz);
        c.l0 = ext(c.l0, b.l0);
    }
    start
}

/// Forward statics of unstrained lengths `l0` `(m,)` under `n` loads (`wrenches` `(n, 6)`,
/// `added_mass` `(n,)`), each from `initial`.
///
/// # Errors
/// [`CdprError::InvalidInput`] for inconsistent array lengths; per-item failures are items.
#[allow(clippy::too_many_arguments)]
pub fn forward_batch(
    robot: &Robot,
    l0: &[f64],
    wrenches: &[f64],
    added_mass: &[f64],
    initial: &Pose,
    model: Model,
    opts: &StaticsOptions,
    parallel: bool,
) -> Result<Vec<StaticsItem>, CdprError> {
    let n = rows("wrench", wrenches, 6)?;
    check_len("added_mass", added_mass.len(), n)?;
    check_len("unstrained_lengths", l0.len(), robot.m())?;
    map_indexed(n, parallel, |k| {
        let load = Load::from_slice(&wrenches[6 * k..6 * k + 6], added_mass[k])?;
        let st = forward(robot, l0, model, &load, initial, opts)?;
        let stable = is_stable(robot, &st)?;
        Ok((st, stable))
    })
}

/// Forward statics of `n` items, item k with its own unstrained lengths `l0[k]` (`(n, m)`)
/// from its own initial pose (`initials` `(n, 6)`), all under one `load`: the pose error
/// along a trajectory whose lengths are held.
///
/// # Errors
/// [`CdprError::InvalidInput`] for inconsistent array lengths; per-item failures are items.
pub fn forward_each(
    robot: &Robot,
    l0: &[f64],
    initials: &[f64],
    load: &Load,
    model: Model,
    opts: &StaticsOptions,
    parallel: bool,
) -> Result<Vec<StaticsItem>, CdprError> {
    let m = robot.m();
    let n = rows("initial_poses", initials, 6)?;
    check_len("unstrained_lengths", rows("unstrained_lengths", l0, m)?, n)?;
    map_indexed(n, parallel, |k| {
        let init = Pose::from_slice("initial_pose", &initials[6 * k..6 * k + 6])?;
        let st = forward(robot, &l0[m * k..m * (k + 1)], model, load, &init, opts)?;
        let stable = is_stable(robot, &st)?;
        Ok((st, stable))
    })
}
