//! The cable and robot DSM at finite frequency, damped and undamped, against truths computed
//! here: a fine lumped-mass FE chain of the same sagging cable (docs/dynamics.md#fe-chain),
//! whose condensed end stiffness converges to the DSM's 3×3 block away from its poles; the
//! complex taut string `k = (T*/l) x cot x`, `x = l √((mω² − icω)/T*)` (Starossek 1991 for the
//! damped cable DSM; the taut-string limit is the classic string impedance); the first axial
//! frequency `(π/l) √(EA/m)`; and the robot's log-determinant, batched matrices and counts
//! against dense nalgebra work on the assembled matrix.
use cdpr_core::catenary::CablePlane;
use cdpr_core::dsm::{Damping, DsmCable, DsmModel, RobotDsm};
use cdpr_core::fe_chain::FeCable;
use cdpr_core::robot::examples::cogiro;
use cdpr_core::robot::Pose;
use cdpr_core::state::{CableStatics, Load, Model};
use cdpr_core::statics::{inverse, StaticsOptions};
use nalgebra::{DMatrix, Vector3};
use num_complex::Complex64;
use std::f64::consts::PI;

mod common;

/// A hung cable's statics record (tests/common: A = (1, −2, 4) m, plane at 30° to e_x).
fn cable(l0: f64, w: f64, ea: f64, fx: f64, fz: f64) -> CableStatics {
    common::hung_cable(l0, w, ea, fx, fz).0
}

use common::rel;

#[test]
fn sagging_cable_dsm_is_the_fine_fe_chain_at_finite_frequency() {
    // 10 m of 5 N/m cable at about 815 N (d/l ≈ 7.7e-3, λ² ≈ 91 at EA = 2e7 N): the in-plane
    // symmetric modes are those of a sagging cable, not a string. Frequencies between the
    // clamped modes (where neither side has a pole) up to the fifth mode.
    let (w, ea) = (5.0, 2e7);
    let cs = cable(10.0, w, ea, 800.0, 160.0);
    let m = w / 9.81;
    let dc = DsmCable::from_statics(&cs, m).unwrap();
    // Past Irvine's crossover λ² = 4π²: the first symmetric mode is above the antisymmetric.
    assert!(dc.lambda2 > 4.0 * PI * PI, "λ² = {}", dc.lambda2);
    let fe = FeCable::new(&cs, m, 800).unwrap();
    let w1 = PI / dc.l * (dc.tension / m).sqrt(); // first taut-string frequency
    let mut worst: f64 = 0.0;
    let mut tested = 0;
    for k in 1..40 {
        let omega = 0.12 * w1 * f64::from(k);
        let dsm = dc.world(&dc.local(omega));
        let (chain, j0_fe) = fe.condensed(omega);
        // Away from a pole of either (a clamped mode within 3 % of ω makes both blow up and
        // their difference meaningless): the same clamped count on both sides of ±3 %.
        if dc.j0(omega * 0.97) != dc.j0(omega * 1.03) {
            continue;
        }
        assert_eq!(dc.j0(omega), j0_fe, "clamped count at ω = {omega}");
        worst = worst.max(rel(&dsm, &chain));
        tested += 1;
    }
    assert!(tested >= 15, "only {tested} frequencies away from poles");
    // The shallow-sag DSM against the catenary FE chain: O((d/l)²) ≈ 6e-5 model error and the
    // chain's O((ω h/c)²) discretisation at 800 elements (h = l/800). Measured 4.2e-3 over 32
    // frequencies, largest next to a pole (the error grows like 1/distance there); 1e-2 leaves
    // 2.4×.
    assert!(worst < 1e-2, "largest relative difference {worst}");
}

#[test]
fn damped_entries_without_damping_are_the_undamped_ones() {
    let cs = cable(10.0, 5.0, 2e7, 800.0, 160.0);
    let dc = DsmCable::from_statics(&cs, 5.0 / 9.81).unwrap();
    let none = Damping {
        loss_factor: 0.0,
        viscous: 0.0,
        tension: true,
    };
    for omega in [0.3, 7.0, 23.0, 61.0] {
        let r = dc.local(omega);
        let c = dc.local_damped(omega, &none);
        for (name, re, cx) in [
            ("ka", r.ka, c.ka),
            ("kapsi", r.kapsi, c.kapsi),
            ("kww", r.kww, c.kww),
            ("kvv", r.kvv, c.kvv),
            ("k24", r.k24, c.k24),
        ] {
            // The same formulas in complex arithmetic: rounding only (measured ≤ 9e-15).
            assert!(
                (cx.re - re).abs() <= 1e-13 * re.abs().max(1.0) && cx.im.abs() <= 1e-13 * re.abs(),
                "{name} at ω = {omega}: {cx} vs {re}"
            );
        }
    }
}

/// The complex taut string's clamped–free impedances at B: diagonal `(T/l) x cot x`, coupling
/// `−(T/l) x / sin x`.
fn string(t: Complex64, l: f64, x: Complex64) -> (Complex64, Complex64) {
    let tl = t / l;
    (tl * x * x.cos() / x.sin(), -tl * x / x.sin())
}

#[test]
fn light_damped_cable_is_the_complex_taut_string() {
    // w → 0: λ² → 0, and every transverse entry is the string's with the complex wave number
    // of the damping model; the axial entry is EA*/L_e.
    let cs = cable(5.0, 1e-6, 1e7, 3000.0, 400.0);
    let m = 0.2;
    let dc = DsmCable::from_statics(&cs, m).unwrap();
    let (t, l) = (dc.tension, dc.l);
    for (eta, c, tension) in [(0.05, 0.0, true), (0.05, 0.0, false), (0.0, 3.0, false)] {
        let d = Damping {
            loss_factor: eta,
            viscous: c,
            tension,
        };
        let ts = if tension {
            Complex64::new(t, t * eta)
        } else {
            Complex64::new(t, 0.0)
        };
        for omega in [5.0, 40.0, 111.0] {
            let e = dc.local_damped(omega, &d);
            let x = (Complex64::new(m * omega * omega, -c * omega) / ts).sqrt() * l;
            let (diag, coupling) = string(ts, l, x);
            let ka = Complex64::new(dc.ea, dc.ea * eta) / dc.le;
            let scale = diag.norm().max(ts.norm() / l);
            // λ² ≈ 1e-17 and q l/T ≈ 1e-9: the sag terms are below rounding (measured 5e-15;
            // K_aψ, proportional to q l/T, measured 1.3e-9 of K_a).
            for (name, got, want, s) in [
                ("kvv", e.kvv, diag, scale),
                ("kww", e.kww, diag, scale),
                ("k24", e.k24, coupling, scale),
                ("ka", e.ka, ka, ka.norm()),
            ] {
                assert!(
                    (got - want).norm() < 5e-14 * s,
                    "{name}, η {eta}, c {c}, tension {tension}, ω {omega}: {got} vs {want}"
                );
            }
            assert!(e.kapsi.norm() < 1e-8 * ka.norm(), "kapsi {}", e.kapsi);
            // Damping dissipates: for e^{iωt} the imaginary part of a driving-point impedance
            // is positive (a loss) where that motion is damped, and zero where it is not:
            // transverse motion by tension damping or viscous drag, axial by the loss factor.
            let transverse_damped = (tension && eta > 0.0) || c > 0.0;
            if transverse_damped {
                assert!(e.kvv.im > 0.0, "kvv {} (η {eta}, c {c})", e.kvv);
            } else {
                assert_eq!(e.kvv.im, 0.0, "kvv {}", e.kvv);
            }
            if eta > 0.0 {
                assert!(e.ka.im > 0.0, "ka {}", e.ka);
            } else {
                // Viscous drag reaches the axial entry only through the sag (λ² ≈ 1e-17 here):
                // measured 9e-18 of it.
                assert!(e.ka.im.abs() <= 1e-15 * e.ka.norm(), "ka {}", e.ka);
            }
        }
    }
}

#[test]
fn axial_frequency_is_the_free_rod_closed_form() {
    let cs = cable(10.0, 5.0, 2e7, 800.0, 160.0);
    let m = 5.0 / 9.81;
    let dc = DsmCable::from_statics(&cs, m).unwrap();
    let want = PI / dc.l * (2e7 / m).sqrt();
    // The same expression: exact (measured 0).
    assert!((dc.axial_frequency() - want).abs() <= 1e-15 * want);
    let massless = DsmCable::from_statics(&cs, 0.0).unwrap();
    assert_eq!(massless.axial_frequency(), f64::INFINITY);
}

/// CoGiRo at its home pose: the DSM model of the sag-aware statics.
fn cogiro_model() -> DsmModel {
    let robot = cogiro();
    let pose = Pose::from_slice("pose", &[0.0, 0.0, 2.0, 0.0, 0.0, 0.0]).unwrap();
    let st = inverse(
        &robot,
        &pose,
        Model::Catenary,
        &Load::default(),
        &StaticsOptions::default(),
    )
    .unwrap();
    DsmModel::new(&robot, &st, None).unwrap()
}

fn det(m: &DMatrix<Complex64>) -> Complex64 {
    m.clone().determinant()
}

#[test]
fn robot_log_determinant_is_that_of_the_assembled_matrix() {
    let model = cogiro_model();
    let dsm: &RobotDsm = &model.dsm;
    let damping = Damping {
        loss_factor: 0.02,
        viscous: 0.1,
        tension: true,
    };
    let omegas = [0.5, 9.0, 25.0, 38.0, 60.0];
    let (logabs, phase) = model.slogdet(&omegas, &damping, false).unwrap();
    assert_eq!((logabs.len(), phase.len()), (omegas.len(), omegas.len()));
    for (k, &omega) in omegas.iter().enumerate() {
        let d = det(&dsm.matrix_damped(omega, &damping));
        // The LU's pivots against nalgebra's determinant: rounding of a 6×6 product of
        // magnitudes 1e4–1e7 (measured ≤ 1.4e-14 in the log, ≤ 1.3e-15 rad in the phase).
        assert!(
            (logabs[k] - d.norm().ln()).abs() < 1e-13,
            "log|det| at {omega}: {} vs {}",
            logabs[k],
            d.norm().ln()
        );
        let dphi = (phase[k] - d.arg() + PI).rem_euclid(2.0 * PI) - PI;
        assert!(
            dphi.abs() < 1e-13,
            "arg det at {omega}: {} vs {}",
            phase[k],
            d.arg()
        );
        assert!((-PI..=PI).contains(&phase[k]));
    }
    // Undamped, the determinant is real: its phase is 0 or π (exactly: measured 0 off), and π
    // where the number of negative eigenvalues is odd.
    let none = Damping {
        loss_factor: 0.0,
        viscous: 0.0,
        tension: true,
    };
    let (_, phase0) = model.slogdet(&omegas, &none, false).unwrap();
    for (k, &omega) in omegas.iter().enumerate() {
        let s = dsm.count(omega).1;
        let want = if s % 2 == 1 { PI } else { 0.0 };
        assert!(
            (phase0[k].abs() - want).abs() < 1e-12,
            "ω {omega}: phase {} with {s} negative eigenvalues",
            phase0[k]
        );
    }
}

#[test]
fn batched_matrices_and_counts_are_the_per_frequency_ones() {
    let model = cogiro_model();
    let dsm = &model.dsm;
    let dof = dsm.dof();
    let damping = Damping {
        loss_factor: 0.03,
        viscous: 0.0,
        tension: false,
    };
    let omegas = [0.5, 9.0, 25.0, 38.0];
    let und = model.undamped(&omegas, false, true).unwrap();
    let dmp = model.damped(&omegas, &damping, false, true).unwrap();
    let inv = model.damped(&omegas, &damping, true, true).unwrap();
    let counts = model.counts(&omegas, false, true).unwrap();
    assert_eq!(und.len(), omegas.len() * dof * dof);
    assert_eq!(dmp.len(), omegas.len() * dof * dof);
    for (k, &omega) in omegas.iter().enumerate() {
        let m = dsm.matrix(omega);
        let md = dsm.matrix_damped(omega, &damping);
        let (j0, s) = dsm.count(omega);
        let as_i64 = |v: u64| i64::try_from(v).unwrap();
        assert_eq!((counts.j0[k], counts.negative[k]), (as_i64(j0), as_i64(s)));
        assert_eq!(
            j0,
            dsm.cables.iter().map(|c| c.j0(omega)).sum::<u64>(),
            "Σ J0 at {omega}"
        );
        let base = k * dof * dof;
        for i in 0..dof {
            for j in 0..dof {
                let sym = 0.5 * (m[(i, j)] + m[(j, i)]);
                assert_eq!(und[base + i * dof + j], sym);
                assert_eq!(dmp[base + i * dof + j], md[(i, j)]);
            }
        }
        // The receptance is the inverse: K_R H = I to rounding (measured ≤ 8.5e-15).
        let h = DMatrix::from_row_slice(dof, dof, &inv[base..base + dof * dof]);
        let eye = &md * &h;
        let err = (eye - DMatrix::<Complex64>::identity(dof, dof)).norm();
        assert!(err < 1e-13, "‖K_R H − I‖ at {omega}: {err}");
    }
    // The robot count at zero frequency of a stable equilibrium is zero; far above the first
    // cable modes it is positive and the clamped part is Σ J0.
    assert_eq!(dsm.count(0.0), (0, 0));
    let (j0, _) = dsm.count(200.0);
    assert!(j0 > 0);
}

/// R8 at (0.2, −0.1, 1.2) with cables of density `rho` [kg/m] (0: massless, straight).
fn r8_model(rho: f64, elements: Option<usize>) -> (DsmModel, f64) {
    let robot = cdpr_core::robot::examples::r8(rho);
    let pose = Pose::from_slice("pose", &[0.2, -0.1, 1.2, 0.0, 0.0, 0.0]).unwrap();
    let st = inverse(
        &robot,
        &pose,
        Model::Catenary,
        &Load::default(),
        &StaticsOptions::default(),
    )
    .unwrap();
    (
        DsmModel::new(&robot, &st, elements).unwrap(),
        robot.platform().mass,
    )
}

#[test]
fn massless_cables_make_the_robot_dsm_k_minus_omega_squared_m() {
    // Without cable mass every cable entry is frequency-independent (ω̄ = 0), so
    // K_R(ω) = K_R(0) − ω² M_p exactly: the assembly's inertia term, independent of the cables.
    let (model, mass) = r8_model(0.0, None);
    let dsm = &model.dsm;
    let dof = dsm.dof();
    let m = DMatrix::from_row_slice(dof, dof, &model.mass_matrix());
    assert_eq!(m, dsm.mass);
    // The platform's translational inertia is its mass (the reference point is the origin of
    // the platform frame; the cross terms carry the centre of mass offset).
    for i in 0..3 {
        for j in 0..3 {
            let want = if i == j { mass } else { 0.0 };
            assert!(
                (m[(i, j)] - want).abs() <= 1e-12 * mass,
                "M[{i},{j}] = {}",
                m[(i, j)]
            );
        }
    }
    let k0 = dsm.matrix(0.0);
    for omega in [0.5, 7.0, 40.0] {
        let diff = dsm.matrix(omega) - &k0 + &m * (omega * omega);
        // Rounding: a few ε of the larger term at most (measured 2.5e-18 of it).
        assert!(diff.norm() <= 1e-15 * k0.norm().max(omega * omega * m.norm()));
    }
}

#[test]
fn batched_eigenvalues_blocks_and_parameters_are_the_cables_and_matrices() {
    let (model, _) = r8_model(0.1, Some(24));
    let dsm = &model.dsm;
    let dof = dsm.dof();
    let omegas = [0.5, 9.0, 25.0];
    // The index-th smallest eigenvalue of K_R, against nalgebra's symmetric eigensolver.
    for index in 0..dof {
        let idx = vec![i64::try_from(index).unwrap(); omegas.len()];
        let got = model.eigenvalues(&omegas, &idx, false, false).unwrap();
        for (k, &omega) in omegas.iter().enumerate() {
            let m = dsm.matrix(omega);
            let mut ev: Vec<f64> = ((&m + m.transpose()) * 0.5)
                .symmetric_eigenvalues()
                .iter()
                .copied()
                .collect();
            ev.sort_by(f64::total_cmp);
            // The same nalgebra eigensolver (measured: exact); 1e-13 of the largest eigenvalue
            // leaves room for a different reduction order only.
            assert!(
                (got[k] - ev[index]).abs()
                    <= 1e-13 * ev.iter().map(|v| v.abs()).fold(0.0, f64::max),
                "eigenvalue {index} at {omega}: {} vs {}",
                got[k],
                ev[index]
            );
        }
    }
    assert!(model.eigenvalues(&omegas, &[0, 0], false, false).is_err()); // lengths differ
                                                                         // Cable blocks: each cable's world-frame DSM, and the FE chains' when asked.
    let m_cables = dsm.cables.len();
    let blocks = model.cable_blocks(&omegas, false).unwrap();
    let fe_blocks = model.cable_blocks(&omegas, true).unwrap();
    assert_eq!(blocks.len(), omegas.len() * m_cables * 9);
    let fe = model.fe.as_ref().unwrap();
    assert_eq!(fe.len(), m_cables);
    for (k, &omega) in omegas.iter().enumerate() {
        for (i, c) in dsm.cables.iter().enumerate() {
            let base = (k * m_cables + i) * 9;
            let want = c.world(&c.local(omega));
            let want_fe = fe[i].condensed(omega).0;
            for r in 0..3 {
                for s in 0..3 {
                    assert_eq!(blocks[base + 3 * r + s], want[(r, s)]);
                    assert_eq!(fe_blocks[base + 3 * r + s], want_fe[(r, s)]);
                }
            }
        }
    }
    // Per-cable parameters, and the chord frame row-major.
    let p = model.cable_parameters();
    for (i, c) in dsm.cables.iter().enumerate() {
        assert_eq!(
            (
                p.lambda2[i],
                p.tension[i],
                p.chord[i],
                p.effective_length[i]
            ),
            (c.lambda2, c.tension, c.l, c.le)
        );
        assert_eq!(p.axial_frequency[i], c.axial_frequency());
        for r in 0..3 {
            for s in 0..3 {
                assert_eq!(p.frame[9 * i + 3 * r + s], c.frame[(r, s)]);
            }
        }
    }
    // Without FE chains, an FE request names `elements`.
    let (plain, _) = r8_model(0.1, None);
    let err = plain.counts(&omegas, true, false).unwrap_err();
    assert!(err.to_string().contains("elements"), "{err}");
}

#[test]
fn a_cable_pushing_on_its_chord_has_no_dsm() {
    // A level chord from A to B with the force at B along ±u: a positive chord tension pulls,
    // a negative one would push; that is a degenerate input, not a cable.
    let a = Vector3::new(0.0, 0.0, 1.0);
    let b = Vector3::new(5.0, 0.0, 1.0);
    let make = |fx: f64| CableStatics {
        plane: CablePlane::new(&a, &b).unwrap(),
        lever: Vector3::zeros(),
        fx,
        fz: 0.0,
        l0: 5.0,
        tension_platform: fx.abs(),
        tension_exit: fx.abs(),
        ea: 1e6,
        weight: 0.0,
        chord: 5.0,
        slack: false,
    };
    let pulling = DsmCable::from_statics(&make(10.0), 0.1).unwrap();
    assert!((pulling.tension - 10.0).abs() < 1e-12);
    let err = DsmCable::from_statics(&make(-10.0), 0.1).unwrap_err();
    assert!(err.to_string().contains("not positive"), "{err}");
}

#[test]
fn free_free_out_of_plane_block_is_the_taut_string_at_finite_frequency() {
    // Out of plane the cable is a string at any sag: the free–free 2×2 of (A_v, B_v) is
    // (T/l) [[x cot x, −x/sin x], [−x/sin x, x cot x]], x = ω l √(m/T).
    let cs = cable(10.0, 5.0, 2e7, 800.0, 160.0);
    let m = 5.0 / 9.81;
    let dc = DsmCable::from_statics(&cs, m).unwrap();
    for omega in [3.0, 11.0, 29.0] {
        let k = dc.free_free(omega);
        let x = omega * dc.l * (m / dc.tension).sqrt();
        let tl = dc.tension / dc.l;
        let (diag, coupling) = (tl * x * x.cos() / x.sin(), -tl * x / x.sin());
        // The same closed form evaluated twice: rounding (measured ≤ 1e-15 relative).
        let s = diag.abs().max(coupling.abs());
        assert!((k[(2, 2)] - diag).abs() < 1e-13 * s, "A_v at {omega}");
        assert!((k[(5, 5)] - diag).abs() < 1e-13 * s, "B_v at {omega}");
        assert!(
            (k[(2, 5)] - coupling).abs() < 1e-13 * s,
            "A_v–B_v at {omega}"
        );
        assert!((k[(5, 2)] - coupling).abs() < 1e-13 * s);
    }
}

#[test]
fn negative_count_of_zero_diagonal_matrices() {
    // Zero diagonals force 2×2 pivots: c (J − I) has eigenvalues c (n − 1) and −c (n − 1
    // times) for the all-ones J, at scales far from 1 in both directions.
    for n in 2..7 {
        for c in [1e-3, 0.1, 7.0, 1e4] {
            let a = DMatrix::from_fn(n, n, |i, j| if i == j { 0.0 } else { c });
            assert_eq!(
                cdpr_core::dsm::negative_count(&a),
                u64::try_from(n - 1).unwrap(),
                "n {n}, c {c}"
            );
            let neg = -&a;
            assert_eq!(cdpr_core::dsm::negative_count(&neg), 1, "n {n}, c {c}");
        }
    }
}
