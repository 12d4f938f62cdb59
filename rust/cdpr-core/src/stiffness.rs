//! Cartesian stiffness of the platform (docs/statics.md#cartesian-stiffness) for three cable
//! models.
//!
//! `K = Σ G_iᵀ K_i G_i + [[0, 0], [0, K_geo]]`, `G_i = [I₃, −[r_i]×]`,
//! `K_geo = −Σ [f_i]× [r_i]× − [f_g]× [c]×` (f_i the cable forces on the platform, f_g the
//! weight applied at the COM lever c), assembled by [`crate::platform::assemble`].
//! Restoring convention: `δwrench = −K δX`.

use crate::catenary::stiffness_world;
use crate::error::CdprError;
use crate::platform::{assemble, geometric_stiffness};
use crate::robot::Robot;
use crate::state::{gravity_of, Model, Statics};
use nalgebra::{DMatrix, Matrix3, Vector3};

/// Which cable model the stiffness uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StiffnessModel {
    /// Elastic catenary: 3×3 cable stiffness from the analytic flexibility, plus the geometric
    /// (tension) term with the tangent forces.
    Catenary,
    /// Classic straight springs: `Jᵀ diag(EA/L0) J`, independent of the load.
    Spring,
    /// The `w → 0` limit of the catenary form: `(EA/L0) e eᵀ + (τ/l)(I − e eᵀ)` per cable and
    /// the geometric term with chord-aligned forces.
    SpringGeometric,
}

impl std::str::FromStr for StiffnessModel {
    type Err = CdprError;

    /// `"catenary"`, `"spring"` or `"spring-geometric"`.
    fn from_str(name: &str) -> Result<Self, CdprError> {
        match name {
            "catenary" => Ok(StiffnessModel::Catenary),
            "spring" => Ok(StiffnessModel::Spring),
            "spring-geometric" => Ok(StiffnessModel::SpringGeometric),
            other => Err(CdprError::invalid(
                format!("model = {other:?}"),
                f64::NAN,
                "expected 'catenary', 'spring' or 'spring-geometric'",
            )),
        }
    }
}

/// Cartesian stiffness (6×6 rigid, 3×3 point platform) [N/m, N, N m/rad] at a statics result.
///
/// # Errors
/// [`CdprError::InvalidInput`] for the catenary stiffness of a spring statics result (its
/// cables have no catenary state); [`CdprError`] if a stored cable state is invalid (cannot
/// happen for a solver result).
#[must_use = "the stiffness is the result"]
pub fn cartesian(
    robot: &Robot,
    st: &Statics,
    model: StiffnessModel,
) -> Result<DMatrix<f64>, CdprError> {
    if model == StiffnessModel::Catenary && st.model != Model::Catenary {
        return Err(CdprError::invalid(
            "model = 'catenary'",
            f64::NAN,
            "the catenary stiffness needs a catenary statics result",
        ));
    }
    let rigid = robot.platform().rigid;
    let (fg, c) = gravity_of(robot, st);
    let m = st.cables.len();
    let (mut blocks, mut forces, mut levers) = (
        Vec::with_capacity(m),
        Vec::with_capacity(m),
        Vec::with_capacity(m),
    );
    for cs in &st.cables {
        if cs.slack {
            continue; // a slack straight cable carries no force and has no stiffness
        }
        let e = cs.chord_direction();
        let eet = e * e.transpose();
        match model {
            StiffnessModel::Catenary => {
                blocks.push(stiffness_world(&cs.state()?, &cs.plane)?);
                forces.push(cs.force_on_platform());
            }
            StiffnessModel::Spring => {
                blocks.push(eet * (cs.ea / cs.l0));
                forces.push(Vector3::zeros());
            }
            StiffnessModel::SpringGeometric => {
                let tau = cs.tension_platform;
                blocks.push(eet * (cs.ea / cs.l0) + (Matrix3::identity() - eet) * (tau / cs.chord));
                forces.push(-e * tau);
            }
        }
        levers.push(cs.lever);
    }
    let f_ext = if model == StiffnessModel::Spring {
        Vector3::zeros()
    } else {
        fg
    };
    let k_geo = geometric_stiffness(forces.iter().zip(&levers), &f_ext, &c);
    Ok(assemble(rigid, blocks.into_iter().zip(&levers), &k_geo))
}
