//! The state of the robot at a static equilibrium: the cable model, the external load, each
//! cable's end forces, tensions and geometry, and the wrench balance of the platform
//! (docs/statics.md#equilibrium).
//!
//! These types are produced by the solvers of [`crate::statics`] and read by the stiffness
//! ([`crate::stiffness`]) and dynamic-stiffness ([`crate::dsm`]) models, so that every later
//! step starts from one solved state and nothing recomputes it.

use crate::catenary::{Cable, CablePlane, State};
use crate::error::{check_finite, check_non_negative, CdprError};
use crate::robot::{Pose, Robot};
use nalgebra::{Vector3, Vector6};

/// Cable model of a statics solve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// Elastic catenary (heavy, extensible cables).
    Catenary,
    /// Straight massless elastic cables (the classic CDPR model).
    Spring,
}

impl std::str::FromStr for Model {
    type Err = CdprError;

    /// `"catenary"` or `"spring"`.
    fn from_str(name: &str) -> Result<Self, CdprError> {
        match name {
            "catenary" => Ok(Model::Catenary),
            "spring" => Ok(Model::Spring),
            other => Err(CdprError::invalid(
                format!("model = {other:?}"),
                f64::NAN,
                "expected 'catenary' or 'spring'",
            )),
        }
    }
}

/// External load on the platform, on top of its own weight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Load {
    /// Wrench (force [N], moment about the reference point [N m]), constant in the world frame.
    pub wrench: Vector6<f64>,
    /// Mass added at the platform's centre of mass [kg].
    pub added_mass: f64,
}

impl Load {
    /// A validated load: a finite wrench and a finite, non-negative added mass.
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] naming `wrench` or `added_mass`.
    pub fn new(wrench: Vector6<f64>, added_mass: f64) -> Result<Self, CdprError> {
        for k in 0..6 {
            check_finite("wrench", wrench[k])?;
        }
        check_non_negative("added_mass", added_mass)?;
        Ok(Load { wrench, added_mass })
    }

    /// A load from a slice `[fx, fy, fz, mx, my, mz]` (see [`Load::new`]).
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] for a slice that is not 6 long or invalid values.
    pub fn from_slice(wrench: &[f64], added_mass: f64) -> Result<Self, CdprError> {
        if wrench.len() != 6 {
            return Err(CdprError::invalid(
                "wrench",
                wrench.len() as f64,
                "expected 6 numbers (force, moment)",
            ));
        }
        Load::new(Vector6::from_column_slice(wrench), added_mass)
    }
}

impl Default for Load {
    fn default() -> Self {
        Load {
            wrench: Vector6::zeros(),
            added_mass: 0.0,
        }
    }
}

/// One cable at a statics solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CableStatics {
    /// The cable plane at this pose.
    pub plane: CablePlane,
    /// Lever arm `r_i = R b_i` [m].
    pub lever: Vector3<f64>,
    /// Horizontal force of the platform on the cable at B, in the cable plane [N].
    pub fx: f64,
    /// Vertical force of the platform on the cable at B [N].
    pub fz: f64,
    /// Unstrained length [m].
    pub l0: f64,
    /// Tension at the platform [N].
    pub tension_platform: f64,
    /// Tension at the exit point [N].
    pub tension_exit: f64,
    /// Axial rigidity [N] and weight per length [N/m] of the cable.
    pub ea: f64,
    /// Weight per unstrained length [N/m].
    pub weight: f64,
    /// Chord length |B − A| [m].
    pub chord: f64,
    /// True when a straight cable would be slack (spring model: chord shorter than `l0`).
    pub slack: bool,
}

impl CableStatics {
    /// World-frame force applied by the cable **on the platform** [N].
    #[must_use]
    pub fn force_on_platform(&self) -> Vector3<f64> {
        -self.plane.to_world(self.fx, self.fz)
    }

    /// The catenary state of this cable (no solve: an evaluation of the stored forces).
    ///
    /// # Errors
    /// As [`State::new`].
    pub fn state(&self) -> Result<State, CdprError> {
        State::new(
            self.fx,
            self.fz,
            &Cable::new(self.l0, self.weight, self.ea)?,
        )
    }

    /// Unit chord direction from A to B.
    #[must_use]
    pub fn chord_direction(&self) -> Vector3<f64> {
        self.plane.to_world(self.plane.x, self.plane.z) / self.chord
    }
}

/// Result of a statics solve.
#[derive(Clone, Debug, PartialEq)]
pub struct Statics {
    /// Platform pose.
    pub pose: Pose,
    /// Model used.
    pub model: Model,
    /// The load on top of the platform weight.
    pub load: Load,
    /// Per-cable results.
    pub cables: Vec<CableStatics>,
    /// Equilibrium residual: norm of (force [N], moment / length scale [N]).
    pub residual: f64,
    /// Outer iterations.
    pub iterations: u32,
    /// Indices of cables at `tension_min` (inverse problem).
    pub at_min: Vec<usize>,
    /// Indices of cables at `tension_max` (inverse problem).
    pub at_max: Vec<usize>,
}

/// Gravity force on the platform (with the added mass) and the world COM lever `c = R c_p`.
pub(crate) fn gravity(robot: &Robot, pose: &Pose, load: &Load) -> (Vector3<f64>, Vector3<f64>) {
    let pf = robot.platform();
    let fg = Vector3::new(0.0, 0.0, -(pf.mass + load.added_mass) * robot.gravity());
    let c = if pf.rigid {
        pose.rotation * pf.com
    } else {
        Vector3::zeros()
    };
    (fg, c)
}

/// External wrench: weight at the COM plus the load wrench (moments about p).
pub(crate) fn external_wrench(robot: &Robot, pose: &Pose, load: &Load) -> Vector6<f64> {
    let (fg, c) = gravity(robot, pose, load);
    let f = fg + load.wrench.fixed_rows::<3>(0);
    let m = c.cross(&fg) + load.wrench.fixed_rows::<3>(3);
    Vector6::new(f[0], f[1], f[2], m[0], m[1], m[2])
}

/// Sum of the cable wrenches and the external wrench (zero at equilibrium).
pub(crate) fn wrench_residual(cables: &[CableStatics], ext: &Vector6<f64>) -> Vector6<f64> {
    let mut r = *ext;
    for c in cables {
        let f = c.force_on_platform();
        let m = c.lever.cross(&f);
        r += Vector6::new(f[0], f[1], f[2], m[0], m[1], m[2]);
    }
    r
}

pub(crate) fn residual_norm(robot: &Robot, r: &Vector6<f64>) -> f64 {
    let l = robot.length_scale();
    if robot.platform().rigid {
        (r.fixed_rows::<3>(0).norm_squared() + (r.fixed_rows::<3>(3) / l).norm_squared()).sqrt()
    } else {
        r.fixed_rows::<3>(0).norm()
    }
}

/// The gravity force (with the added mass) and world COM lever of a statics result.
#[must_use]
pub fn gravity_of(robot: &Robot, st: &Statics) -> (Vector3<f64>, Vector3<f64>) {
    gravity(robot, &st.pose, &st.load)
}

/// Equilibrium residual vector (force, moment about p) of a statics result.
#[must_use]
pub fn residual_vector(robot: &Robot, st: &Statics) -> Vector6<f64> {
    wrench_residual(&st.cables, &external_wrench(robot, &st.pose, &st.load))
}
