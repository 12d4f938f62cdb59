//! Criterion benches of the robot-level kernels on the example robots (docs/examples.md):
//! sag-aware inverse statics per pose, forward statics per load case, robot DSM evaluation
//! and Wittrick–Williams count per frequency, the damped receptance over 1000 frequencies.
use cdpr_core::dsm::{Damping, DsmModel, RobotDsm};
use cdpr_core::robot::examples::{cogiro, r8};
use cdpr_core::robot::Pose;
use cdpr_core::state::{Load, Model};
use cdpr_core::statics::{forward, inverse, StaticsOptions};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Vector3, Vector6};
use std::hint::black_box;

fn bench_robot(c: &mut Criterion) {
    let opts = StaticsOptions::default();
    for (name, robot, home) in [
        ("R8", r8(0.1), Vector3::new(0.1, -0.2, 1.1)),
        ("CoGiRo", cogiro(), Vector3::new(0.5, -0.3, 2.0)),
    ] {
        let pose = Pose::new(home, Vector3::new(0.01, -0.01, 0.0)).unwrap();
        let load = Load::default();
        c.bench_function(&format!("{name}: inverse statics (catenary)"), |b| {
            b.iter(|| inverse(&robot, black_box(&pose), Model::Catenary, &load, &opts).unwrap())
        });
        c.bench_function(&format!("{name}: inverse statics (spring)"), |b| {
            b.iter(|| inverse(&robot, black_box(&pose), Model::Spring, &load, &opts).unwrap())
        });
        let st = inverse(&robot, &pose, Model::Catenary, &load, &opts).unwrap();
        let l0: Vec<f64> = st.cables.iter().map(|c| c.l0).collect();
        let extra = Load {
            wrench: Vector6::new(5.0, -3.0, -20.0, 0.5, 0.2, -0.1),
            added_mass: 2.0,
        };
        c.bench_function(
            &format!("{name}: forward statics (catenary, one load)"),
            |b| {
                b.iter(|| {
                    forward(
                        &robot,
                        black_box(&l0),
                        Model::Catenary,
                        &extra,
                        &pose,
                        &opts,
                    )
                    .unwrap()
                })
            },
        );
        let dsm = RobotDsm::new(&robot, &st).unwrap();
        c.bench_function(&format!("{name}: robot DSM at one frequency"), |b| {
            b.iter(|| dsm.matrix(black_box(25.0)))
        });
        c.bench_function(
            &format!("{name}: Wittrick-Williams count at one frequency"),
            |b| b.iter(|| dsm.count(black_box(25.0))),
        );
        // The damped receptance K_R⁻¹ over 1000 frequencies (the FRF's core work), one thread.
        let model = DsmModel::new(&robot, &st, None).unwrap();
        let damping = Damping {
            loss_factor: 0.02,
            tension: true,
            viscous: 0.0,
        };
        let omegas: Vec<f64> = (0..1000).map(|k| 1.0 + 0.25 * k as f64).collect();
        c.bench_function(
            &format!("{name}: damped receptance at 1000 frequencies"),
            |b| {
                b.iter(|| {
                    model
                        .damped(black_box(&omegas), &damping, true, false)
                        .unwrap()
                })
            },
        );
    }
}

criterion_group!(benches, bench_robot);
criterion_main!(benches);
