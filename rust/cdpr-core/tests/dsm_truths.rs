//! The cable DSM (docs/dynamics.md#cable-dsm) against truths computed here: its ω → 0 limit is
//! the elastic catenary's exact static stiffness (Irvine 1981, §2.4) to the shallow-sag error;
//! its clamped count is the taut string's `ω_n = nπ/l √(T/m)` for a light cable (Irvine &
//! Caughey 1974, out-of-plane and antisymmetric modes); its chord frame is orthonormal with
//! `e_n` up; and the chord-frame parameters follow their definitions.
use cdpr_core::catenary::stiffness_world;
use cdpr_core::dsm::{Damping, DsmCable};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

mod common;
use common::{hung_cable as cable, rel};

const EA_LOW: f64 = 2e7;

#[test]
fn low_frequency_limit_is_the_exact_catenary_stiffness_to_the_sag_error() {
    // Three sag ratios d/l ≈ q l/(8T). The shallow-sag theory neglects the strain's effect on
    // the geometry, O(T/EA), and the sag's beyond second order, O((d/l)²).
    let mut errors = Vec::new();
    for (fx, fz) in [(4000.0, 800.0), (800.0, 160.0), (200.0, 40.0)] {
        let (cs, st, plane) = cable(10.0, 5.0, EA_LOW, fx, fz);
        let dc = DsmCable::from_statics(&cs, 5.0 / 9.81).unwrap();
        let k = dc.world(&dc.local(1e-4));
        let truth = stiffness_world(&st, &plane).unwrap();
        let t = fx.hypot(fz);
        let sag = 5.0 * 10.0 / (8.0 * t);
        errors.push((sag, t / EA_LOW, rel(&k, &truth)));
    }
    // Measured 2.4e-4, 4.4e-4, 6.0e-3 at d/l = 1.5e-3, 7.7e-3, 3.1e-2 (T/EA = 2.0e-4, 4.1e-5,
    // 1.0e-5): below 3 T/EA + 20 (d/l)², within 3× of each.
    for &(sag, strain, e) in &errors {
        assert!(
            e < 3.0 * strain + 20.0 * sag * sag,
            "sag {sag}, strain {strain}: {e}"
        );
    }
    // And it grows with the sag: a mutated parameter that cancels the sag terms would not.
    assert!(errors[2].2 > 10.0 * errors[0].2, "{errors:?}");
}

#[test]
fn light_cable_clamped_modes_are_the_taut_string() {
    // w → 0: λ² → 0 and the clamped frequencies are nπ/l √(T/m), each in-plane
    // (antisymmetric/symmetric alternate) and out of plane: two per n.
    let (cs, _, _) = cable(5.0, 1e-6, 1e7, 3000.0, 400.0);
    let m = 0.2; // kg/m (the dynamic mass, independent of the static weight here)
    let dc = DsmCable::from_statics(&cs, m).unwrap();
    let t = dc.tension;
    assert!(
        (t - 3000f64.hypot(400.0)).abs() < 1e-6 * t,
        "chord tension {t}"
    );
    assert!(dc.lambda2 < 1e-12, "λ² = {}", dc.lambda2);
    let w1 = PI / dc.l * (t / m).sqrt();
    for n in 1..=4u64 {
        let w = w1 * n as f64;
        // Just below and above the n-th pair: 2(n − 1) then 2n modes below.
        assert_eq!(dc.j0(w * (1.0 - 1e-6)), 2 * (n - 1), "below pair {n}");
        assert_eq!(dc.j0(w * (1.0 + 1e-6)), 2 * n, "above pair {n}");
    }
}

#[test]
fn chord_frame_and_parameters_follow_their_definitions() {
    let (cs, _, _) = cable(12.0, 0.6, 8e5, 450.0, 180.0);
    let dc = DsmCable::from_statics(&cs, 0.06).unwrap();
    let f = dc.frame;
    // Orthonormal, right-handed, e_c along the chord, e_n in the vertical plane and up.
    assert!((f.transpose() * f - Matrix3::identity()).norm() < 1e-14);
    assert!((f.determinant() - 1.0).abs() < 1e-14);
    let ec = f.column(0).into_owned();
    let chord = cs.chord_direction();
    assert!((ec - chord).norm() < 1e-15);
    let en = f.column(1).into_owned();
    assert!(
        en.z > 0.0 && en.dot(&cs.plane.v).abs() < 1e-14,
        "e_n = {en}"
    );
    // The parameters from their definitions, computed here.
    let l = cs.chord;
    let cos = chord.x.hypot(chord.y);
    let q = 0.6 * cos;
    let fb = cs.plane.u * cs.fx + Vector3::z() * cs.fz;
    let t = chord.dot(&(fb - Vector3::z() * (0.5 * 0.6 * 12.0)));
    let d = q * l * l / (8.0 * t);
    let le = l * (1.0 + 8.0 * (d / l) * (d / l));
    let lambda2 = (q * l / t).powi(2) * 8e5 * l / (t * le);
    for (got, want, name) in [
        (dc.l, l, "l"),
        (dc.q, q, "q"),
        (dc.tension, t, "T"),
        (dc.le, le, "L_e"),
        (dc.lambda2, lambda2, "λ²"),
    ] {
        // Same expressions in another order: a few ulps.
        assert!(
            (got - want).abs() <= 1e-13 * want.abs(),
            "{name}: {got} vs {want}"
        );
    }
    // The chord tension lies between the end tensions (the weight's chord component).
    assert!(t > cs.tension_platform.min(cs.tension_exit) * 0.9);
}

#[test]
fn damping_parameters_are_checked() {
    let ok = Damping {
        loss_factor: 0.01,
        tension: false,
        viscous: 0.0,
    };
    assert!(ok.check().is_ok());
    for bad in [
        Damping {
            loss_factor: -0.1,
            ..ok
        },
        Damping {
            loss_factor: f64::NAN,
            ..ok
        },
        Damping {
            viscous: -1.0,
            ..ok
        },
        Damping {
            viscous: f64::INFINITY,
            ..ok
        },
    ] {
        assert!(bad.check().is_err(), "{bad:?}");
    }
}
