//! The Cartesian stiffness (docs/statics.md#cartesian-stiffness) against truths computed here:
//! the classic `Jᵀ diag(EA/L0) J` of straight springs (Behzadipour & Khajepour 2006, eq. 10),
//! central differences of the wrench of straight elastic cables built in the test, symmetry at
//! equilibrium, and the catenary's limit for very light cables.
use cdpr_core::robot::examples::{cogiro, r8};
use cdpr_core::robot::{exp_so3, Pose, Robot};
use cdpr_core::state::{Load, Model};
use cdpr_core::statics::{inverse, StaticsOptions};
use cdpr_core::stiffness::{cartesian, StiffnessModel};
use nalgebra::{DMatrix, Vector3, Vector6};

fn pose(x: f64, y: f64, z: f64, rx: f64, ry: f64, rz: f64) -> Pose {
    Pose::new(Vector3::new(x, y, z), Vector3::new(rx, ry, rz)).unwrap()
}

/// Wrench (force, moment about p) on the platform of straight elastic cables of unstrained
/// lengths `l0` plus the weight at the centre of mass, at `pose` (the model of
/// docs/statics.md#equilibrium with w = 0, written out here).
fn spring_wrench(robot: &Robot, l0: &[f64], pose: &Pose) -> Vector6<f64> {
    let pf = robot.platform();
    let fg = Vector3::new(0.0, 0.0, -pf.mass * robot.gravity());
    let c = pose.rotation * pf.com;
    let (mut f, mut m) = (fg, c.cross(&fg));
    for (cab, &l0) in robot.cables().iter().zip(l0) {
        let r = pose.rotation * cab.attachment;
        let d = pose.position + r - cab.exit_point;
        let l = d.norm();
        let tau = (cab.ea * (l - l0) / l0).max(0.0);
        let fi = -d / l * tau;
        f += fi;
        m += r.cross(&fi);
    }
    Vector6::new(f[0], f[1], f[2], m[0], m[1], m[2])
}

/// `−∂W/∂(δp, δθ)` by central differences, δθ about world axes (R ← exp([δθ]×) R).
fn fd_stiffness(robot: &Robot, l0: &[f64], p: &Pose, h: f64) -> DMatrix<f64> {
    let mut k = DMatrix::zeros(6, 6);
    for j in 0..6 {
        let mut dx = Vector6::zeros();
        dx[j] = h;
        let step = |s: f64| {
            let d = dx * s;
            Pose {
                position: p.position + d.fixed_rows::<3>(0),
                rotation: exp_so3(&d.fixed_rows::<3>(3).into_owned()) * p.rotation,
            }
        };
        let dw = (spring_wrench(robot, l0, &step(1.0)) - spring_wrench(robot, l0, &step(-1.0)))
            / (2.0 * h);
        k.set_column(j, &(-dw));
    }
    k
}

fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

fn cases() -> Vec<(Robot, Pose)> {
    vec![
        (r8(0.1), pose(0.0, 0.0, 1.0, 0.0, 0.0, 0.0)),
        (r8(0.1), pose(0.5, -0.3, 1.4, 0.05, -0.03, 0.01)),
        (cogiro(), pose(2.0, 1.0, 1.5, 0.0, 0.0, 0.02)),
    ]
}

#[test]
fn spring_model_is_the_classic_wrench_matrix_product() {
    for (robot, p) in cases() {
        let st = inverse(
            &robot,
            &p,
            Model::Spring,
            &Load::default(),
            &StaticsOptions::default(),
        )
        .unwrap();
        let mut truth = DMatrix::zeros(6, 6);
        for (cab, cs) in robot.cables().iter().zip(&st.cables) {
            let r = p.rotation * cab.attachment;
            let e = (p.position + r - cab.exit_point).normalize();
            let g = Vector6::new(e[0], e[1], e[2], 0.0, 0.0, 0.0);
            let g = {
                let m = r.cross(&e);
                Vector6::new(g[0], g[1], g[2], m[0], m[1], m[2])
            };
            truth += g * g.transpose() * (cab.ea / cs.l0);
        }
        let k = cartesian(&robot, &st, StiffnessModel::Spring).unwrap();
        // Same sums in another order: measured 5.2e-17 to 8.5e-17.
        assert!(rel(&k, &truth) < 1e-15, "{}", rel(&k, &truth));
    }
}

#[test]
fn spring_geometric_model_is_the_derivative_of_the_straight_cable_wrench() {
    for (robot, p) in cases() {
        let st = inverse(
            &robot,
            &p,
            Model::Spring,
            &Load::default(),
            &StaticsOptions::default(),
        )
        .unwrap();
        let l0: Vec<f64> = st.cables.iter().map(|c| c.l0).collect();
        // The straight-cable wrench balances at the spring solution.
        let w0 = spring_wrench(&robot, &l0, &p);
        let weight = robot.platform().mass * robot.gravity();
        assert!(w0.norm() < 1e-9 * weight, "residual {}", w0.norm());
        let k = cartesian(&robot, &st, StiffnessModel::SpringGeometric).unwrap();
        let fd = fd_stiffness(&robot, &l0, &p, 1e-6);
        // Central differences, h = 1e-6: truncation h² ≈ 1e-12, rounding eps·|W|/(h|K|) ≈ 1e-9.
        assert!(rel(&k, &fd) < 1e-7, "{}", rel(&k, &fd));
        // The geometric term matters: without it the difference is far above that.
        let ks = cartesian(&robot, &st, StiffnessModel::Spring).unwrap();
        assert!(rel(&ks, &fd) > 1e-4, "{}", rel(&ks, &fd));
        // Symmetric at equilibrium (a conservative system).
        assert!((&k - k.transpose()).norm() < 1e-10 * k.norm());
    }
}

#[test]
fn catenary_stiffness_is_symmetric_at_equilibrium() {
    for (robot, p) in cases() {
        let st = inverse(
            &robot,
            &p,
            Model::Catenary,
            &Load::default(),
            &StaticsOptions::default(),
        )
        .unwrap();
        let k = cartesian(&robot, &st, StiffnessModel::Catenary).unwrap();
        let asym = (&k - k.transpose()).norm() / k.norm();
        // Symmetric by construction up to round-off: measured 2.5e-17 to 7.6e-17.
        assert!(asym < 1e-15, "asymmetry {asym}");
    }
}

#[test]
fn catenary_tends_to_spring_geometric_for_very_light_cables() {
    // The difference is of order λ² ∝ w²: measured 1.2e-2, 1.3e-4, 1.3e-6 (ratio 94, 100).
    let p = pose(0.3, -0.2, 1.2, 0.02, 0.0, -0.01);
    let mut diffs = Vec::new();
    for rho in [1e-3, 1e-4, 1e-5] {
        let robot = r8(rho);
        let st = inverse(
            &robot,
            &p,
            Model::Catenary,
            &Load::default(),
            &StaticsOptions::default(),
        )
        .unwrap();
        let kc = cartesian(&robot, &st, StiffnessModel::Catenary).unwrap();
        let kg = cartesian(&robot, &st, StiffnessModel::SpringGeometric).unwrap();
        diffs.push(rel(&kc, &kg));
    }
    assert!(diffs[2] < 1e-5, "{diffs:?}");
    for pair in diffs.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((50.0..200.0).contains(&ratio), "{diffs:?}");
    }
}

#[test]
fn catenary_stiffness_of_a_spring_result_is_refused() {
    let robot = r8(0.1);
    let p = pose(0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
    let st = inverse(
        &robot,
        &p,
        Model::Spring,
        &Load::default(),
        &StaticsOptions::default(),
    )
    .unwrap();
    let err = cartesian(&robot, &st, StiffnessModel::Catenary).unwrap_err();
    assert!(
        err.to_string().contains("needs a catenary statics result"),
        "{err}"
    );
    assert!("catenary".parse::<StiffnessModel>() == Ok(StiffnessModel::Catenary));
    assert!("spring-geometric".parse::<StiffnessModel>() == Ok(StiffnessModel::SpringGeometric));
    assert!("springs".parse::<StiffnessModel>().is_err());
}
