//! Swivelling exit pulleys: the kinematics of a cable that arrives along the swivel axis, wraps
//! over a pulley free to swivel about that axis, and leaves it tangentially towards the
//! platform (Pott 2018, *Cable-Driven Parallel Robots*, Springer: pulley kinematics).
//!
//! Per cable: the exit point D (where the incoming cable first touches the pulley), the unit
//! swivel axis `a` (the direction in which the cable arrives from the winch), the radius `r` to
//! the cable's centre line. With the reference direction `e_ref`, the unit projection of world
//! x on the plane ⊥ `a` (of world y where `|a·e_x| >` [`REF_SWITCH`]), and `e_perp = a × e_ref`,
//! the swivel angle ψ gives the unit vector from D towards the pulley's centre,
//! `n(ψ) = cos ψ e_ref + sin ψ e_perp`, `C = D + r n`, and the wrap angle β ≥ 0 the departure
//! point and unit tangent
//!
//! ```text
//!     A = C − r n cos β + r a sin β,     t = a cos β + n sin β
//! ```
//!
//! (`A = D`, `t = a` at β = 0; `t ⊥ A − C`). A straight cable leaves along `B − A`; its
//! kinematics are closed form ([`straight`]).

use crate::error::CdprError;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// `|a·e_x|` above which the swivel angle's reference is the projection of world y instead of
/// world x (the projection of x would be short and ill-defined).
pub const REF_SWITCH: f64 = 0.9;

/// A swivelling pulley at a cable's exit point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pulley {
    /// Radius to the cable's centre line [m], ≥ 0.
    pub radius: f64,
    /// Unit swivel axis: the direction in which the cable arrives from the winch.
    pub axis: Vector3<f64>,
    /// Reference direction of the swivel angle (unit, ⊥ `axis`).
    pub e_ref: Vector3<f64>,
    /// `axis × e_ref`.
    pub e_perp: Vector3<f64>,
}

/// The pulley's centre, the departure point and the cable's unit tangent there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PulleyGeometry {
    /// Unit vector from D towards the centre, `n(ψ)`.
    pub normal: Vector3<f64>,
    /// Centre C [m].
    pub centre: Vector3<f64>,
    /// Departure point A [m].
    pub departure: Vector3<f64>,
    /// Unit tangent `t` at A, along the cable towards the platform.
    pub tangent: Vector3<f64>,
}

/// Straight-cable kinematics over a pulley ([`straight`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PulleyKinematics {
    /// Swivel angle ψ [rad], in (−π, π].
    pub psi: f64,
    /// Wrap angle β [rad], in [0, 2π).
    pub beta: f64,
    /// Geometry at (ψ, β).
    pub geometry: PulleyGeometry,
    /// Length of the straight span from A to B [m].
    pub free_length: f64,
}

impl Pulley {
    /// A pulley of `radius` [m] about `axis` (normalised here).
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] naming `radius` (negative or not finite) or `axis` (zero or
    /// not finite).
    pub fn new(radius: f64, axis: Vector3<f64>) -> Result<Self, CdprError> {
        crate::error::check_non_negative("radius", radius)?;
        let norm = axis.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(CdprError::invalid(
                "axis",
                norm,
                "a pulley's swivel axis must be a finite, non-zero vector",
            ));
        }
        let a = axis / norm;
        let world = if a[0].abs() > REF_SWITCH {
            Vector3::y()
        } else {
            Vector3::x()
        };
        let proj = world - a * a.dot(&world);
        let e_ref = proj / proj.norm();
        Ok(Pulley {
            radius,
            axis: a,
            e_ref,
            e_perp: a.cross(&e_ref),
        })
    }

    /// Centre, departure point and tangent at swivel angle `psi` and wrap angle `beta` [rad] for
    /// the exit point `d` [m].
    #[must_use]
    pub fn geometry(&self, d: &Vector3<f64>, psi: f64, beta: f64) -> PulleyGeometry {
        let (sp, cp) = psi.sin_cos();
        let (sb, cb) = beta.sin_cos();
        let n = self.e_ref * cp + self.e_perp * sp;
        let centre = d + n * self.radius;
        PulleyGeometry {
            normal: n,
            centre,
            departure: centre + (self.axis * sb - n * cb) * self.radius,
            tangent: self.axis * cb + n * sb,
        }
    }
}

/// Closed-form kinematics of a straight cable from the exit point `d` over `pulley` to the
/// attachment `b` (Pott 2018): `n` is the unit projection of `B − D` on the plane ⊥ `a` (ψ = 0
/// where B lies on the swivel axis); in the pulley plane, with coordinates `(u, v)` along
/// `(a, n)` from C, the free length is the tangent length `l = √(|B − C|² − r²)` and
/// `β = atan2(b_v, b_u) + atan2(r, l)` (mod 2π).
///
/// # Errors
/// [`CdprError::Infeasible`] when B lies inside or on the pulley's circle (no tangent).
pub fn straight(
    d: &Vector3<f64>,
    pulley: &Pulley,
    b: &Vector3<f64>,
) -> Result<PulleyKinematics, CdprError> {
    let a = pulley.axis;
    let v = b - d;
    let r = pulley.radius;
    // The angle of the projection of B − D on the plane ⊥ a (its components on e_ref, e_perp).
    let (pr, pp) = (v.dot(&pulley.e_ref), v.dot(&pulley.e_perp));
    let psi = if pr.hypot(pp) > 1e-12 * v.norm().max(r) {
        pp.atan2(pr)
    } else {
        0.0
    };
    let n = pulley.e_ref * psi.cos() + pulley.e_perp * psi.sin();
    let (bu, bv) = (a.dot(&v), n.dot(&v) - r);
    let rho2 = bu * bu + bv * bv;
    if rho2 <= r * r {
        return Err(CdprError::Infeasible {
            cables: Vec::new(),
            context: format!(
                "the attachment lies inside the pulley's circle ({} m from its centre, radius \
                 {r} m): no tangent departure",
                rho2.sqrt()
            ),
        });
    }
    let free_length = (rho2 - r * r).sqrt();
    let beta = (bv.atan2(bu) + r.atan2(free_length)).rem_euclid(2.0 * PI);
    Ok(PulleyKinematics {
        psi,
        beta,
        geometry: pulley.geometry(d, psi, beta),
        free_length,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (exit point, swivel axis, radius, attachment)
    type Case = (Vector3<f64>, Vector3<f64>, f64, Vector3<f64>);

    fn cases() -> Vec<Case> {
        let axes = [
            Vector3::new(0.0, 0.0, -1.0),
            Vector3::new(-0.6, 0.0, -0.8),
            Vector3::new(1.0, 0.0, 0.0),
        ];
        let mut out = Vec::new();
        for a in axes {
            out.push((
                Vector3::new(7.5, 5.5, 5.5),
                a,
                0.05,
                Vector3::new(0.5, 0.3, 2.0),
            ));
            out.push((
                Vector3::new(2.0, 1.8, 3.0),
                a,
                0.02,
                Vector3::new(0.15, 0.15, 1.15),
            ));
        }
        out
    }

    /// The closed form leaves A along the tangent to B, on the circle, in the pulley plane: on
    /// the example cables, on an attachment just outside the pulley's circle, and on one above
    /// and behind the pulley, wrapped by more than π.
    #[test]
    fn straight_cable_leaves_tangentially_towards_b() {
        let mut all = cases();
        let down = Vector3::new(0.0, 0.0, -1.0);
        all.push((Vector3::zeros(), down, 0.5, Vector3::new(0.5, 0.0, -0.6)));
        all.push((Vector3::zeros(), down, 0.05, Vector3::new(0.04, 0.0, 0.5)));
        for (d, a, r, b) in all {
            let p = Pulley::new(r, a).unwrap();
            let k = straight(&d, &p, &b).unwrap();
            let g = k.geometry;
            let chord = (b - d).norm();
            // Rounding of a few operations on coordinates of ~10 m: measured 1.8e-15 m.
            assert!((g.departure + g.tangent * k.free_length - b).norm() < 1e-14 * chord);
            assert!(((g.departure - g.centre).norm() - r).abs() < 1e-15 * chord);
            assert!(g.tangent.dot(&(g.departure - g.centre)).abs() < 1e-15 * chord);
            assert!((g.tangent.norm() - 1.0).abs() < 1e-15);
            // The pulley plane (spanned by a and n) contains A and B.
            let normal = p.axis.cross(&g.normal);
            assert!(normal.dot(&(b - d)).abs() < 1e-14 * chord);
            assert!(k.beta >= 0.0 && k.beta < 2.0 * PI);
            if b[2] > d[2] {
                assert!(k.beta > PI, "{}", k.beta); // above and behind: more than half a turn
            }
        }
    }

    /// The closed form against the NumPy oracle `tests/oracles/pulley_scipy.py`
    /// (`straight_kinematics`, values printed to 16 digits): ψ, β and the free length to 1e-13.
    #[test]
    fn straight_cable_matches_the_oracle() {
        // (exit point, axis, radius, attachment) → (ψ, β, free length)
        let reference = [
            (
                2.502_678_668_585_906,
                1.192_463_558_267_981_7,
                9.349_758_864_577_007,
            ),
            (
                2.413_275_272_598_609_5,
                0.932_282_578_959_508_3,
                3.077_067_363_245_413,
            ),
            (
                2.163_223_680_226_775_2,
                0.731_659_350_836_362_6,
                9.362_861_883_111_991,
            ),
            (
                1.791_389_580_749_042_3,
                0.579_457_220_995_459_5,
                3.082_184_445_814_331_5,
            ),
            (
                -2.549_165_300_157_914_4,
                2.420_613_696_275_818_5,
                9.362_861_883_111_991,
            ),
            (
                -2.299_113_707_786_08,
                2.222_309_281_996_218_5,
                3.077_067_363_245_413,
            ),
        ];
        for ((d, a, r, b), (psi, beta, l)) in cases().into_iter().zip(reference) {
            let k = straight(&d, &Pulley::new(r, a).unwrap(), &b).unwrap();
            // Same closed form, other rounding: measured below 1e-15.
            assert!((k.psi - psi).abs() < 1e-13, "{} {psi}", k.psi);
            assert!((k.beta - beta).abs() < 1e-13, "{} {beta}", k.beta);
            assert!((k.free_length - l).abs() < 1e-13 * l);
        }
    }

    /// r = 0: the departure point is the exit point and the cable runs straight from it.
    #[test]
    fn zero_radius_is_the_fixed_exit() {
        for (d, a, _, b) in cases() {
            let k = straight(&d, &Pulley::new(0.0, a).unwrap(), &b).unwrap();
            assert_eq!(k.geometry.departure, d);
            assert!((k.free_length - (b - d).norm()).abs() < 1e-14 * k.free_length);
            assert!((k.geometry.tangent - (b - d).normalize()).norm() < 1e-14);
        }
    }

    #[test]
    fn bad_pulleys_and_attachments_inside_are_errors() {
        assert!(Pulley::new(-0.1, Vector3::z()).is_err());
        assert!(Pulley::new(f64::NAN, Vector3::z()).is_err());
        assert!(Pulley::new(0.1, Vector3::zeros()).is_err());
        let p = Pulley::new(0.5, -Vector3::z()).unwrap();
        let d = Vector3::zeros();
        // B at the centre's distance 0.2 < r from C.
        let k = straight(&d, &p, &Vector3::new(0.4, 0.3, -0.1));
        assert!(matches!(k, Err(CdprError::Infeasible { .. })), "{k:?}");
    }
}
