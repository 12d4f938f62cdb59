//! Helpers shared by the integration tests (a `tests/common` module is not a test target).
use cdpr_core::catenary::{Cable, CablePlane, State};
use cdpr_core::state::CableStatics;
use nalgebra::{Matrix3, Vector3};

/// A cable of unstrained length `l0`, weight `w` [N/m], rigidity `ea`, with force components
/// `(fx, fz)` at B, hung from A = (1, −2, 4) m in a vertical plane at 30° to e_x: its statics
/// record, catenary state and plane (built by hand, no robot solve).
pub fn hung_cable(l0: f64, w: f64, ea: f64, fx: f64, fz: f64) -> (CableStatics, State, CablePlane) {
    let c = Cable::new(l0, w, ea).unwrap();
    let st = State::new(fx, fz, &c).unwrap();
    let p = st.endpoint();
    let u = Vector3::new(30f64.to_radians().cos(), 30f64.to_radians().sin(), 0.0);
    let a = Vector3::new(1.0, -2.0, 4.0);
    let b = a + u * p[0] + Vector3::z() * p[1];
    let plane = CablePlane::new(&a, &b).unwrap();
    let cs = CableStatics {
        plane,
        lever: Vector3::zeros(),
        fx: st.fx,
        fz: st.fz,
        l0,
        tension_platform: st.tau_b,
        tension_exit: st.tau_a,
        ea,
        weight: w,
        chord: (b - a).norm(),
        slack: false,
    };
    (cs, st, plane)
}

/// Relative Frobenius distance `‖a − b‖ / ‖b‖`.
pub fn rel(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    (a - b).norm() / b.norm()
}
