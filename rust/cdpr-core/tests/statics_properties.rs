//! Robot-level checks of the statics and the stiffness (docs/references.md#robot-checks) on the
//! example robots R8 and CoGiRo.
use cdpr_core::robot::examples::{cogiro, r8};
use cdpr_core::robot::{Pose, Robot, RobotCable};
use cdpr_core::state::{residual_vector, Load, Model};
use cdpr_core::statics::{forward, inverse, StaticsOptions};
use cdpr_core::stiffness::{cartesian, StiffnessModel};
use cdpr_core::CdprError;
use nalgebra::{Vector3, Vector6};

fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, y, z)
}

fn pose(x: f64, y: f64, z: f64, rx: f64, ry: f64, rz: f64) -> Pose {
    Pose::new(v(x, y, z), v(rx, ry, rz)).unwrap()
}

fn opts() -> StaticsOptions {
    StaticsOptions::default()
}

#[test]
fn inverse_solutions_are_in_equilibrium_and_round_trip_through_forward() {
    for (robot, poses) in [
        (
            r8(0.1),
            vec![
                pose(0.0, 0.0, 1.0, 0.0, 0.0, 0.0),
                pose(0.5, -0.3, 1.4, 0.05, -0.03, 0.01),
            ],
        ),
        (
            cogiro(),
            vec![
                pose(0.0, 0.0, 2.0, 0.0, 0.0, 0.0),
                pose(2.0, 1.0, 1.5, 0.0, 0.0, 0.02),
            ],
        ),
    ] {
        let weight = robot.platform().mass * 9.81;
        for p in poses {
            let st = inverse(&robot, &p, Model::Catenary, &Load::default(), &opts()).unwrap();
            let r = residual_vector(&robot, &st);
            assert!(r.norm() <= 1e-9 * weight, "residual {} for {p:?}", r.norm());
            for (c, spec) in st.cables.iter().zip(robot.cables()) {
                assert!(c.tension_platform >= spec.tension_min * (1.0 - 1e-9));
                assert!(c.tension_exit <= spec.tension_max * (1.0 + 1e-9));
            }
            let l0: Vec<f64> = st.cables.iter().map(|c| c.l0).collect();
            // Forward from a perturbed pose returns to the nominal one.
            let start = p.increment(&v(0.01, -0.02, 0.015), &v(0.01, 0.0, -0.01));
            let fw = forward(
                &robot,
                &l0,
                Model::Catenary,
                &Load::default(),
                &start,
                &opts(),
            )
            .unwrap();
            let e = fw.pose.error(&p);
            assert!(e.fixed_rows::<3>(0).norm() <= 1e-9, "position error {e}");
            assert!(e.fixed_rows::<3>(3).norm() <= 1e-9, "rotation error {e}");
        }
    }
}

#[test]
fn catenary_stiffness_is_symmetric_and_matches_forward_differences() {
    let robot = r8(0.1);
    let p = pose(0.3, 0.2, 1.2, 0.02, -0.04, 0.0);
    let st = inverse(&robot, &p, Model::Catenary, &Load::default(), &opts()).unwrap();
    let k = cartesian(&robot, &st, StiffnessModel::Catenary).unwrap();
    let asym = (&k - k.transpose()).amax() / k.amax();
    assert!(asym <= 1e-9, "asymmetry {asym:e}");
    assert!(
        k.clone().symmetric_eigenvalues().min() > 0.0,
        "not positive definite"
    );
    // Central differences of the forward problem: the pose change under a small wrench δw
    // is K⁻¹ δw.
    let l0: Vec<f64> = st.cables.iter().map(|c| c.l0).collect();
    let kinv = k.clone().try_inverse().unwrap();
    for j in 0..6 {
        // 4th-order central differences, step 1e-3 of the weight (moments: × 0.3 m).
        let h = if j < 3 {
            1e-3 * 98.1
        } else {
            1e-3 * 98.1 * 0.3
        };
        let at = |s: f64| {
            let mut dw = Vector6::zeros();
            dw[j] = s * h;
            let load = Load {
                wrench: dw,
                added_mass: 0.0,
            };
            forward(&robot, &l0, Model::Catenary, &load, &p, &opts())
                .unwrap()
                .pose
                .error(&p)
        };
        let dx = (at(-2.0) - at(-1.0) * 8.0 + at(1.0) * 8.0 - at(2.0)) / (12.0 * h);
        let expect = kinv.column(j);
        let err = (dx - expect).norm() / expect.norm();
        // Truncation ~(h/W)⁴ ≈ 1e-12 of the load-dependence, round-off: the forward solves'
        // residual 1e-12 W over the step 1e-3 W.
        assert!(err <= 1e-7, "column {j}: relative error {err:e}");
    }
}

#[test]
fn light_cables_tend_to_the_spring_geometric_model() {
    let p = pose(0.2, -0.1, 1.1, 0.0, 0.03, 0.0);
    let heavy = r8(0.1);
    let light = r8(1e-7);
    let st = inverse(&light, &p, Model::Catenary, &Load::default(), &opts()).unwrap();
    let kc = cartesian(&light, &st, StiffnessModel::Catenary).unwrap();
    let kg = cartesian(&light, &st, StiffnessModel::SpringGeometric).unwrap();
    let rel = (&kc - &kg).amax() / kg.amax();
    assert!(
        rel <= 1e-5,
        "light cables: catenary vs spring-geometric {rel:e}"
    );
    let sp = inverse(&light, &p, Model::Spring, &Load::default(), &opts()).unwrap();
    for (a, b) in st.cables.iter().zip(&sp.cables) {
        assert!((a.tension_platform - b.tension_platform).abs() <= 1e-5 * b.tension_platform);
        assert!((a.l0 - b.l0).abs() <= 1e-9 * b.l0);
    }
    // Heavy cables: the sag makes the catenary robot markedly softer.
    let st = inverse(&heavy, &p, Model::Catenary, &Load::default(), &opts()).unwrap();
    let kc = cartesian(&heavy, &st, StiffnessModel::Catenary).unwrap();
    let ks = cartesian(&heavy, &st, StiffnessModel::Spring).unwrap();
    assert!(
        kc[(2, 2)] < 0.9 * ks[(2, 2)],
        "{} vs {}",
        kc[(2, 2)],
        ks[(2, 2)]
    );
}

#[test]
fn infeasible_pose_names_the_bounds() {
    let mut robot = r8(0.1);
    // Far outside the exit-point footprint the suspended robot cannot hold the platform.
    let p = pose(5.0, 0.0, 1.0, 0.0, 0.0, 0.0);
    match inverse(&robot, &p, Model::Catenary, &Load::default(), &opts()) {
        Err(CdprError::Infeasible { context, cables }) => {
            assert!(context.contains("cable") && !cables.is_empty(), "{context}")
        }
        other => panic!("expected infeasible, got {other:?}"),
    }
    // A tension_min the weight cannot reach on all cables is active on some.
    let cables: Vec<RobotCable> = robot
        .cables()
        .iter()
        .map(|c| RobotCable {
            tension_min: 15.0,
            ..*c
        })
        .collect();
    robot = Robot::new(cables, *robot.platform(), 9.81).unwrap();
    let p = pose(0.5, -0.3, 1.4, 0.0, 0.0, 0.0);
    for model in [Model::Spring, Model::Catenary] {
        let st = inverse(&robot, &p, model, &Load::default(), &opts()).unwrap();
        // Spring: cables 0 and 7 (as SciPy's SLSQP finds); catenary: cable 7.
        assert!(
            st.at_min.contains(&7),
            "{model:?}: cable 7 should sit on tension_min"
        );
        for (i, c) in st.cables.iter().enumerate() {
            assert!(c.tension_platform >= 15.0 * (1.0 - 1e-12));
            if st.at_min.contains(&i) {
                assert!((c.tension_platform - 15.0).abs() <= 1e-9 * 15.0);
            }
        }
        let r = residual_vector(&robot, &st);
        assert!(r.norm() <= 1e-9 * 98.1);
    }
    // τ_min = 21 N on every cable at the home pose cannot be met (LP-checked).
    let cables: Vec<RobotCable> = robot
        .cables()
        .iter()
        .map(|c| RobotCable {
            tension_min: 21.0,
            ..*c
        })
        .collect();
    let robot = Robot::new(cables, *robot.platform(), 9.81).unwrap();
    let p = pose(0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
    assert!(matches!(
        inverse(&robot, &p, Model::Spring, &Load::default(), &opts()),
        Err(CdprError::Infeasible { .. })
    ));
}

#[test]
fn inextensible_knee_is_the_elastic_knee_within_the_stretch() {
    use cdpr_core::catenary::{CablePlane, SolveOptions};
    use cdpr_core::statics::{inextensible_knee, min_tension};
    let mut worst: f64 = 0.0;
    for k in 0..400 {
        let x = 0.2 + (k % 20) as f64;
        let z = -20.0 + (k / 20) as f64 * 1.6;
        let plane = CablePlane {
            u: Vector3::x(),
            v: Vector3::y(),
            x,
            z,
        };
        for (w, ea) in [(1.0, 1e5), (10.0, 1e6), (0.5, 2e4)] {
            let elastic = min_tension(&plane, w, ea, &SolveOptions::default()).unwrap();
            let rigid = inextensible_knee(&plane, w);
            // Stretch lightens the cable per stretched length: the elastic knee is lower, by
            // about the strain τ/EA, τ up to τ_B + w × the span along the cable.
            let stretch = (rigid + w * x.hypot(z)) / ea;
            assert!(
                elastic <= rigid * (1.0 + 1e-9),
                "x {x} z {z}: {elastic} > {rigid}"
            );
            assert!(
                rigid - elastic <= 3.0 * stretch * rigid,
                "x {x} z {z}: {elastic} vs {rigid}"
            );
            worst = worst.max((rigid - elastic) / rigid);
        }
    }
    // The 5 % knee margin covers it many times over.
    assert!(worst < 0.05 / 4.0, "{worst}");
}

#[test]
fn warm_starts_reach_the_cold_solution() {
    use cdpr_core::statics::inverse_from;
    let robot = r8(0.1);
    let load = Load::default();
    let mut previous = None;
    let (mut solved, mut failed) = (0, 0);
    for k in 0..60 {
        let t = f64::from(k) / 59.0;
        let p = pose(
            -2.4 + 4.8 * t,
            -0.3 + 0.6 * t,
            1.0 + 0.5 * t,
            0.0,
            0.0,
            0.05 * t,
        );
        let cold = inverse(&robot, &p, Model::Catenary, &load, &opts());
        let warm = inverse_from(
            &robot,
            &p,
            Model::Catenary,
            &load,
            &opts(),
            previous.as_ref(),
        );
        match (&cold, &warm) {
            (Ok(cold), Ok(warm)) => {
                solved += 1;
                for (a, b) in cold.cables.iter().zip(&warm.cables) {
                    // The SQP stops at a step below 1e-10 of the tension scale.
                    let t = a.tension_platform;
                    assert!((t - b.tension_platform).abs() <= 1e-9 * t);
                    assert!((a.l0 - b.l0).abs() <= 1e-9 * a.l0);
                }
            }
            (Err(_), Err(_)) => failed += 1,
            _ => panic!("pose {k}: cold {cold:?} but warm {warm:?}"),
        }
        previous = warm.ok();
    }
    // The path leaves the workspace and comes back.
    assert!(
        solved >= 10 && failed >= 1,
        "{solved} solved, {failed} failed"
    );
}

#[test]
fn straight_cable_infeasibility_does_not_reject_a_sag_feasible_pose() {
    // Near CoGiRo's workspace boundary: straight cables would need c3 below tension_min, the
    // sagging ones hold the pose (c2 at tension_min).
    let robot = cogiro();
    let p = pose(
        -4.0 + 10.5 * 586.0 / 599.0,
        -3.0 + 7.5 * 586.0 / 599.0,
        1.2 + 1.6 * 586.0 / 599.0,
        0.02 * 586.0 / 599.0,
        0.0,
        0.03 * 586.0 / 599.0,
    );
    let load = Load::default();
    assert!(matches!(
        inverse(&robot, &p, Model::Spring, &load, &opts()),
        Err(CdprError::Infeasible { .. })
    ));
    let st = inverse(&robot, &p, Model::Catenary, &load, &opts()).unwrap();
    let tmin = robot.cables()[1].tension_min;
    assert!(st
        .cables
        .iter()
        .all(|c| c.tension_platform >= tmin * (1.0 - 1e-12)));
    assert!(st.residual <= 1e-9 * robot.platform().mass * 9.81);
}
