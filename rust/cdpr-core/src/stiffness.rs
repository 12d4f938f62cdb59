//! Cartesian stiffness of the platform (physics notes §3.5) for three cable models.
//!
//! `K = Σ G_iᵀ K_i G_i + [[0, 0], [0, K_geo]]`, `G_i = [I₃, −[r_i]×]`,
//! `K_geo = −Σ [f_i]× [r_i]× − [f_g]× [c]×` (f_i the cable forces on the platform, f_g the
//! weight applied at the COM lever c). Restoring convention: `δwrench = −K δX`.

use crate::catenary::stiffness_world;
use crate::error::CdprError;
use crate::robot::{skew, Robot};
use crate::statics::{gravity_of, Statics};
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

/// Assemble `Σ G_iᵀ K_i G_i + geometric term` from per-cable (K_i, force on platform, lever).
fn assemble(
    rigid: bool,
    parts: &[(Matrix3<f64>, Vector3<f64>, Vector3<f64>)],
    f_ext: &Vector3<f64>,
    c: &Vector3<f64>,
) -> DMatrix<f64> {
    let n = if rigid { 6 } else { 3 };
    let mut k = DMatrix::zeros(n, n);
    let mut kgeo = Matrix3::zeros();
    for (ki, fi, ri) in parts {
        let rx = skew(ri);
        let mut b00 = k.fixed_view_mut::<3, 3>(0, 0);
        b00 += ki;
        if rigid {
            let mut b01 = k.fixed_view_mut::<3, 3>(0, 3);
            b01 -= ki * rx;
            let mut b10 = k.fixed_view_mut::<3, 3>(3, 0);
            b10 += rx * ki;
            let mut b11 = k.fixed_view_mut::<3, 3>(3, 3);
            b11 -= rx * ki * rx;
            kgeo -= skew(fi) * rx;
        }
    }
    if rigid {
        kgeo -= skew(f_ext) * skew(c);
        let mut b11 = k.fixed_view_mut::<3, 3>(3, 3);
        b11 += kgeo;
    }
    k
}

/// Cartesian stiffness (6×6 rigid, 3×3 point platform) [N/m, N, N m/rad] at a statics result.
///
/// # Errors
/// [`CdprError`] if a stored cable state is invalid (cannot happen for a solver result).
pub fn cartesian(
    robot: &Robot,
    st: &Statics,
    model: StiffnessModel,
) -> Result<DMatrix<f64>, CdprError> {
    let rigid = robot.platform().rigid;
    let (fg, c) = gravity_of(robot, st);
    let mut parts = Vec::with_capacity(st.cables.len());
    for cs in &st.cables {
        if cs.slack {
            continue; // a slack straight cable carries no force and has no stiffness
        }
        let e = cs.chord_direction();
        let eet = e * e.transpose();
        match model {
            StiffnessModel::Catenary => {
                let ki = stiffness_world(&cs.state()?, &cs.plane)?;
                parts.push((ki, cs.force_on_platform(), cs.lever));
            }
            StiffnessModel::Spring => {
                parts.push((eet * (cs.ea / cs.l0), Vector3::zeros(), cs.lever));
            }
            StiffnessModel::SpringGeometric => {
                let tau = cs.tension_platform;
                let ki = eet * (cs.ea / cs.l0) + (Matrix3::identity() - eet) * (tau / cs.chord);
                parts.push((ki, -e * tau, cs.lever));
            }
        }
    }
    let f_ext = if model == StiffnessModel::Spring {
        Vector3::zeros()
    } else {
        fg
    };
    Ok(assemble(rigid, &parts, &f_ext, &c))
}
