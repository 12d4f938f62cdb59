//! The sweep (docs/workspace.md#the-sweep): its columns equal per-pose inverse, forward and
//! Cartesian-stiffness calls made here, a failed pose is a status with NaN outputs that leaves
//! the other poses untouched, and the batched counts refuse bad items.
use cdpr_core::platform::platform_mass;
use cdpr_core::robot::examples::r8;
use cdpr_core::robot::Pose;
use cdpr_core::state::{Load, Model};
use cdpr_core::statics::{forward, inverse};
use cdpr_core::stiffness::{cartesian, StiffnessModel};
use cdpr_core::workspace::{sweep, SweepOptions};
use cdpr_core::Status;
use nalgebra::{SymmetricEigen, Vector6};

const GOOD: [[f64; 6]; 2] = [
    [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
    [0.5, -0.3, 1.4, 0.05, -0.03, 0.01],
];
/// Above the exit points (z = 3 m): no cable can hold the platform up.
const BAD: [f64; 6] = [0.0, 0.0, 3.5, 0.0, 0.0, 0.0];

fn opts() -> SweepOptions {
    SweepOptions {
        load: Load::new(Vector6::new(5.0, 0.0, -20.0, 0.0, 0.0, 0.0), 0.0).unwrap(),
        ..SweepOptions::default()
    }
}

fn min_eig(k: &nalgebra::DMatrix<f64>, start: usize) -> f64 {
    let b = k.fixed_view::<3, 3>(start, start).into_owned();
    SymmetricEigen::new((b + b.transpose()) * 0.5)
        .eigenvalues
        .min()
}

#[test]
fn sweep_columns_equal_per_pose_calls() {
    let robot = r8(0.1);
    let poses: Vec<f64> = GOOD.iter().flatten().copied().collect();
    let o = opts();
    let s = sweep(&robot, &poses, &o, false).unwrap();
    let c = &s.columns;
    let m = robot.m();
    assert_eq!((c.n, c.m), (2, m));
    let none = Load::default();
    for (k, p) in GOOD.iter().enumerate() {
        let pose = Pose::from_slice("pose", p).unwrap();
        let cat = inverse(&robot, &pose, Model::Catenary, &none, &o.statics).unwrap();
        let spr = inverse(&robot, &pose, Model::Spring, &none, &o.statics).unwrap();
        for i in 0..m {
            // The same deterministic solves: bit-identical.
            assert_eq!(c.tensions[k * m + i], cat.cables[i].tension_platform);
            assert_eq!(c.tensions_spring[k * m + i], spr.cables[i].tension_platform);
            assert_eq!(c.unstrained_lengths[k * m + i], cat.cables[i].l0);
            assert_eq!(
                c.length_difference[k * m + i],
                cat.cables[i].l0 - spr.cables[i].l0
            );
        }
        let kc = cartesian(&robot, &cat, StiffnessModel::Catenary).unwrap();
        let ks = cartesian(&robot, &spr, StiffnessModel::Spring).unwrap();
        assert_eq!(c.min_translational_stiffness[k], min_eig(&kc, 0));
        assert_eq!(c.min_translational_stiffness_spring[k], min_eig(&ks, 0));
        assert_eq!(c.min_rotational_stiffness[k], min_eig(&kc, 3));
        assert_eq!(c.min_rotational_stiffness_spring[k], min_eig(&ks, 3));
        let l0: Vec<f64> = cat.cables.iter().map(|c| c.l0).collect();
        let fc = forward(&robot, &l0, Model::Catenary, &o.load, &pose, &o.statics).unwrap();
        let e = fc.pose.error(&pose);
        let (pe, re) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
        // The load moves the platform by about |f|/k ≈ 1e-4 m; same Newton solve: bit-identical.
        assert!(pe > 1e-6, "{pe}");
        assert_eq!(c.pose_error_catenary[k], pe);
        assert_eq!(c.rotation_error_catenary[k], re);
        // First frequencies: ω² the smallest eigenvalue of M⁻¹K, here from the dense
        // non-symmetric eigenvalues of M⁻¹K (another route than the sweep's Cholesky).
        let mass = platform_mass(&robot, &pose, 0.0);
        let minv = mass.clone().try_inverse().unwrap();
        for (kk, col) in [
            (&kc, c.first_omega_sag_static[k]),
            (&ks, c.first_omega_spring[k]),
        ] {
            let ev = (&minv * kk).complex_eigenvalues();
            let w2 = ev.iter().map(|z| z.re).fold(f64::INFINITY, f64::min);
            // Two eigen solvers on a 6×6 with a spread of ~1e3: measured 0 to 1.1e-14.
            assert!(
                (col / w2.sqrt() - 1.0).abs() < 1e-13,
                "{col} vs {}",
                w2.sqrt()
            );
        }
        assert_eq!(c.status[k], 0);
        assert!(s.dsms[k].is_some());
    }
    // Parallel and serial sweeps agree exactly (each pose independent).
    let par = sweep(&robot, &poses, &o, true).unwrap();
    assert_eq!(par.columns, s.columns);
}

#[test]
fn a_failed_pose_is_a_status_with_nan_and_leaves_the_rest_untouched() {
    let robot = r8(0.1);
    let o = opts();
    let good: Vec<f64> = GOOD.iter().flatten().copied().collect();
    let mixed: Vec<f64> = [GOOD[0], BAD, GOOD[1]].iter().flatten().copied().collect();
    let (s, g) = (
        sweep(&robot, &mixed, &o, false).unwrap(),
        sweep(&robot, &good, &o, false).unwrap(),
    );
    let (c, cg, m) = (&s.columns, &g.columns, robot.m());
    assert_ne!(c.status[1], Status::Ok.code());
    assert!(!c.messages[1].is_empty());
    assert!(c.tensions[m..2 * m].iter().all(|t| t.is_nan()));
    assert!(c.pose_error_catenary[1].is_nan() && c.first_omega_sag_static[1].is_nan());
    assert!(s.dsms[1].is_none());
    for (k, kg) in [(0, 0), (2, 1)] {
        assert_eq!(c.status[k], 0);
        assert_eq!(
            c.tensions[k * m..(k + 1) * m],
            cg.tensions[kg * m..(kg + 1) * m]
        );
        assert_eq!(c.pose_error_catenary[k], cg.pose_error_catenary[kg]);
        assert_eq!(c.first_omega_sag_static[k], cg.first_omega_sag_static[kg]);
    }
    // counts() for the good poses equals RobotDsm::count; bad items are input errors.
    let w = c.first_omega_sag_static[0];
    let cols = s.counts(&[0, 2], &[w, w], false).unwrap();
    let direct = [
        s.dsms[0].as_ref().unwrap().count(w),
        s.dsms[2].as_ref().unwrap().count(w),
    ];
    let again = s.counts(&[0, 2], &[w, w], true).unwrap();
    assert_eq!(cols, again);
    assert_eq!(cols, cdpr_core::dsm::CountColumns::from_pairs(&direct));
    for (items, omegas) in [
        (vec![1_i64], vec![w]), // the failed pose has no DSM
        (vec![3], vec![w]),     // out of range
        (vec![-1], vec![w]),    // negative
        (vec![0], vec![-1.0]),  // negative frequency
        (vec![0], vec![f64::NAN]),
        (vec![0, 2], vec![w]), // lengths differ
    ] {
        let e = s.counts(&items, &omegas, false).unwrap_err();
        assert_eq!(
            e.status(),
            Status::InvalidInput,
            "{items:?} {omegas:?}: {e}"
        );
    }
    assert!(sweep(&robot, &mixed[..7], &o, false).is_err()); // not (n, 6)
}
