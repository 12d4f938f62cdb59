//! The platform as a rigid body (or a point mass) held by cables: the one assembly of cable
//! blocks into the platform's stiffness, the geometric (tension) stiffness, and the platform
//! mass matrix (docs/statics.md#cartesian-stiffness, docs/dynamics.md#robot-dsm).
//!
//! A small platform motion `δX = (δp, δθ)` moves attachment i by `δB_i = G_i δX` with
//! `G_i = [I₃, −[r_i]×]`. A cable whose attachment force responds as `δf_i = −K_i δB_i`
//! contributes `G_iᵀ K_i G_i`; the forces themselves rotate with the platform and add the
//! geometric term `K_geo = −Σ [f_i]× [r_i]× − [f_ext]× [c]×` to the rotation block. The static
//! stiffness (3×3 static cable blocks) and the dynamic stiffness (3×3 frequency-dependent cable
//! blocks, minus `ω² M_p`) are the same assembly with different blocks.

use crate::robot::{skew, Pose, Robot};
use nalgebra::{ComplexField, DMatrix, Matrix3, Matrix6, Vector3};

/// Geometric stiffness of the rotation block [N m/rad]:
/// `−Σ [f_i]× [r_i]× − [f_ext]× [c]×` for cable forces `f_i` on the platform at levers `r_i`
/// and a constant-direction force `f_ext` applied at the body point `c` (e.g. the weight at the
/// centre of mass).
#[must_use]
pub fn geometric_stiffness<'a>(
    forces_and_levers: impl IntoIterator<Item = (&'a Vector3<f64>, &'a Vector3<f64>)>,
    f_ext: &Vector3<f64>,
    c: &Vector3<f64>,
) -> Matrix3<f64> {
    let mut k = -skew(f_ext) * skew(c);
    for (f, r) in forces_and_levers {
        k -= skew(f) * skew(r);
    }
    k
}

/// Assemble `Σ G_iᵀ K_i G_i + [[0, 0], [0, K_geo]]` from world-frame 3×3 cable blocks `K_i` at
/// levers `r_i`: `dof × dof` with `dof = 6` for a rigid platform (translation, rotation) and 3
/// for a point platform (translation only; levers and `K_geo` are then unused).
#[must_use]
pub fn assemble<'a, T: ComplexField<RealField = f64> + Copy>(
    rigid: bool,
    blocks_and_levers: impl IntoIterator<Item = (Matrix3<T>, &'a Vector3<f64>)>,
    k_geo: &Matrix3<f64>,
) -> DMatrix<T> {
    let n = if rigid { 6 } else { 3 };
    let k = assemble6(rigid, blocks_and_levers, k_geo);
    DMatrix::from_fn(n, n, |i, j| k[(i, j)])
}

/// [`assemble`] into a fixed 6×6 matrix, without heap storage: a point platform's 3×3 in the
/// upper-left block and the identity in the lower-right one (so that the inverse, the
/// determinant and the factorisations of the 6×6 are those of the 3×3, extended by 1).
#[must_use]
pub fn assemble6<'a, T: ComplexField<RealField = f64> + Copy>(
    rigid: bool,
    blocks_and_levers: impl IntoIterator<Item = (Matrix3<T>, &'a Vector3<f64>)>,
    k_geo: &Matrix3<f64>,
) -> Matrix6<T> {
    let mut k = Matrix6::<T>::zeros();
    for (kb, r) in blocks_and_levers {
        add_cable(&mut k, rigid, &kb, r);
    }
    add_platform(&mut k, rigid, k_geo);
    k
}

/// Add one cable's `G_iᵀ K_i G_i` (world block `kb` at lever `r`) to a 6×6 [`assemble6`] sum.
pub fn add_cable<T: ComplexField<RealField = f64> + Copy>(
    k: &mut Matrix6<T>,
    rigid: bool,
    kb: &Matrix3<T>,
    r: &Vector3<f64>,
) {
    let mut b00 = k.fixed_view_mut::<3, 3>(0, 0);
    b00 += kb;
    if rigid {
        let rx = skew(r).map(T::from_real);
        let mut b01 = k.fixed_view_mut::<3, 3>(0, 3);
        b01 -= kb * rx;
        let mut b10 = k.fixed_view_mut::<3, 3>(3, 0);
        b10 += rx * kb;
        let mut b11 = k.fixed_view_mut::<3, 3>(3, 3);
        b11 -= rx * kb * rx;
    }
}

/// Finish a 6×6 [`assemble6`] sum: the geometric term of a rigid platform, or a point
/// platform's identity padding.
pub fn add_platform<T: ComplexField<RealField = f64> + Copy>(
    k: &mut Matrix6<T>,
    rigid: bool,
    k_geo: &Matrix3<f64>,
) {
    let mut b11 = k.fixed_view_mut::<3, 3>(3, 3);
    if rigid {
        b11 += k_geo.map(T::from_real);
    } else {
        b11.fill_with_identity();
    }
}

/// Platform mass matrix about the reference point `p` (docs/dynamics.md#platform-mass-matrix),
/// `dof × dof`: `[[m I, −m [c]×], [m [c]×, I_G − m [c]×[c]×]]` with `c = R c_p`,
/// `I_G = R I_p Rᵀ` and `m` the platform mass plus `added_mass` [kg] (at the centre of mass).
#[must_use]
pub fn platform_mass(robot: &Robot, pose: &Pose, added_mass: f64) -> DMatrix<f64> {
    let pf = robot.platform();
    let mp = pf.mass + added_mass;
    if !pf.rigid {
        return DMatrix::identity(3, 3) * mp;
    }
    let rot = pose.rotation.matrix();
    let c = rot * pf.com;
    let cx = skew(&c);
    let ig = rot * pf.inertia * rot.transpose();
    let mut m = DMatrix::zeros(6, 6);
    m.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * mp));
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-cx * mp));
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&(cx * mp));
    m.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(ig - cx * cx * mp));
    m
}
