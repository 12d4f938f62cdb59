//! The lumped-mass FE chain (docs/dynamics.md#fe-chain) against truths computed here: the
//! taut string (a weightless chain), whose clamped frequencies have the closed forms of the
//! lumped string (Rayleigh 1877, §120: `ω_n = 2√(k/M) sin(nπ/2N)`) and of the continuous string
//! (`ω_n = nπ/L √(T/m)`), and whose condensed end stiffness is that of springs in series at
//! ω = 0; and the elastic catenary's static stiffness (Irvine 1981, §2.4) for a heavy cable.
use cdpr_core::catenary::{stiffness_world, Cable, CablePlane, State};
use cdpr_core::fe_chain::FeCable;
use cdpr_core::state::CableStatics;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

const T: f64 = 1000.0; // tension [N]
const EA: f64 = 1e5; // axial rigidity [N]
const L0: f64 = 2.0; // unstrained length [m]
const RHO: f64 = 0.1; // mass per unstrained length [kg/m]
const ALPHA: f64 = 0.4; // inclination of the string above the horizontal [rad]

/// A straight weightless cable from A = (0.3, −0.2, 0.5) pulled at B with tension `T` along
/// the direction (cos α u + sin α e_z), u a horizontal unit vector at 30° from e_x, built as a
/// statics result by hand (no solver): B follows from the closed form `l = L0 (1 + T/EA)`.
fn taut_string() -> (CableStatics, Vector3<f64>) {
    let (fx, fz) = (T * ALPHA.cos(), T * ALPHA.sin());
    let l = L0 * (1.0 + T / EA);
    let u = Vector3::new(30f64.to_radians().cos(), 30f64.to_radians().sin(), 0.0);
    let e = u * ALPHA.cos() + Vector3::z() * ALPHA.sin();
    let a = Vector3::new(0.3, -0.2, 0.5);
    let b = a + e * l;
    let plane = CablePlane::new(&a, &b).unwrap();
    // The package's weightless end point is the straight elastic one.
    let cable = Cable::new(L0, 0.0, EA).unwrap();
    let p = State::new(fx, fz, &cable).unwrap().endpoint();
    assert!((plane.to_world(p[0], p[1]) - e * l).norm() <= 1e-14 * l);
    let cs = CableStatics {
        plane,
        lever: Vector3::zeros(),
        fx,
        fz,
        l0: L0,
        tension_platform: T,
        tension_exit: T,
        ea: EA,
        weight: 0.0,
        chord: l,
        slack: false,
    };
    (cs, e)
}

/// The smallest ω at which the chain's clamped count reaches `k` (bisection to 1e-14).
fn kth_frequency(chain: &FeCable, k: u64, hi: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, hi);
    assert!(chain.condensed(hi).1 >= k, "bracket too small");
    while hi - lo > 1e-14 * hi {
        let mid = 0.5 * (lo + hi);
        if chain.condensed(mid).1 >= k {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn taut_string_frequencies_are_the_lumped_string_closed_form() {
    // Lumped string of N elements, N − 1 interior nodes of mass M = ρ l0/N on springs
    // k = T/l_e (transverse, two directions) and EA/l0_e (axial): ω_n = 2√(k/M) sin(nπ/2N).
    let (cs, _) = taut_string();
    let n_el = 16;
    let chain = FeCable::new(&cs, RHO, n_el).unwrap();
    let (de, le) = (L0 / n_el as f64, cs.chord / n_el as f64);
    let m = RHO * de;
    let lumped =
        |k: f64, n: usize| 2.0 * (k / m).sqrt() * (n as f64 * PI / (2 * n_el) as f64).sin();
    let mut truth: Vec<f64> = Vec::new();
    for n in 1..n_el {
        truth.extend([lumped(T / le, n); 2]); // two transverse directions
        truth.push(lumped(EA / de, n)); // axial
    }
    truth.sort_by(f64::total_cmp);
    // The count between consecutive distinct closed-form frequencies is the number below.
    let top = truth[truth.len() - 1] * 1.01;
    for w in [
        0.5 * truth[0],
        1.2 * truth[0],
        0.7 * truth[20],
        1.5 * truth[30],
        top,
    ] {
        let below = truth.iter().filter(|&&t| t < w).count() as u64;
        assert_eq!(chain.condensed(w).1, below, "count at ω = {w}");
    }
    // The first six transverse pairs and the first axial mode by bisection of the count (the
    // pairs above the first once hit a pivot-inverse bug: see the test of monotone counts).
    for n in 1..=6 {
        let w = kth_frequency(&chain, 2 * n as u64 - 1, 10.0 * truth[0] * n as f64);
        let t = lumped(T / le, n);
        // Bisection to 1e-14 and a Sylvester count of a well-conditioned chain: measured
        // 5.6e-16 to 1.2e-14 over the six pairs.
        assert!((w / t - 1.0).abs() < 1e-13, "mode {n}: {w} vs {t}");
    }
    let ax = lumped(EA / de, 1);
    let below = truth.iter().filter(|&&t| t < ax).count() as u64;
    let w = kth_frequency(&chain, below + 1, 1.1 * ax);
    // The axial pivots carry EA/l0_e ≈ 8e5 against the transverse ≈ 8e3: measured 3.7e-12.
    assert!((w / ax - 1.0).abs() < 3e-11, "axial: {w} vs {ax}");
}

#[test]
fn taut_string_frequencies_converge_to_the_continuous_string_at_second_order() {
    // ω_n = nπ/L √(T/m), m = ρ L0/L the mass per strained length; the lumped error is
    // (nπ/2N)²/6 (series of sin x/x), so halving the element length divides it by 4.
    let (cs, _) = taut_string();
    let mu = RHO * L0 / cs.chord;
    let n = 1;
    let exact = n as f64 * PI / cs.chord * (T / mu).sqrt();
    let mut errors = Vec::new();
    for n_el in [10, 20, 40, 80] {
        let chain = FeCable::new(&cs, RHO, n_el).unwrap();
        let w = kth_frequency(&chain, 2 * n - 1, 2.0 * exact);
        let err = 1.0 - w / exact;
        let predicted = (n as f64 * PI / (2 * n_el) as f64).powi(2) / 6.0;
        // Leading term of the sin-series; the next one is x⁴/120 relative: < 2 % of it here.
        assert!(
            (err / predicted - 1.0).abs() < 0.02,
            "N = {n_el}: error {err:e}, predicted {predicted:e}"
        );
        errors.push(err);
    }
    for pair in errors.windows(2) {
        let rate = (pair[0] / pair[1]).log2();
        // Second order: measured rates 1.9987, 1.9997, 1.9999.
        assert!((rate - 2.0).abs() < 0.02, "convergence rate {rate}");
    }
}

#[test]
fn condensed_end_stiffness_at_rest_is_the_springs_in_series() {
    // At ω = 0 N elements in series: axial EA/(N l0_e) = EA/L0, transverse T/(N l_e) = T/L.
    let (cs, e) = taut_string();
    let chain = FeCable::new(&cs, RHO, 25).unwrap();
    let (k0, count) = chain.condensed(0.0);
    assert_eq!(count, 0);
    let eet = e * e.transpose();
    let truth = eet * (EA / L0) + (Matrix3::identity() - eet) * (T / cs.chord);
    // 24 Schur steps of a matrix with condition EA L/(T L0) ≈ 100: measured 1.3e-13 relative.
    assert!(
        (k0 - truth).norm() <= 1e-12 * truth.norm(),
        "{k0} vs {truth}"
    );
    // Low frequency: K(ω) = K(0) − ω² M_s + O(ω⁴), M_s = Σ M_j (j/N)² = ρ L0 (1/3 + 1/(6N²)) I
    // (Rayleigh's quotient with the linear static shape; the continuous string's third of its
    // mass as N → ∞).
    let n = 25.0;
    let ms = RHO * L0 * (1.0 / 3.0 + 1.0 / (6.0 * n * n));
    let w1 = PI / cs.chord * (T / (RHO * L0 / cs.chord)).sqrt();
    let w = 0.01 * w1;
    let (kw, count) = chain.condensed(w);
    assert_eq!(count, 0);
    let slope = (k0 - kw) / (w * w);
    // The next term is of relative size (ω/ω_1)² = 1e-4: measured 9.3e-5.
    assert!(
        (slope - Matrix3::identity() * ms).norm() <= 1e-3 * ms,
        "{slope} vs {ms}"
    );
}

#[test]
fn heavy_chain_static_stiffness_converges_to_the_elastic_catenary() {
    // A sagging CoGiRo-like cable (steel, 0.064 kg/m, 12 m, 500 N): the chord stiffness of the
    // chain at ω = 0 tends to the inverse of the catenary flexibility at second order.
    let cable = Cable::new(12.0, 0.064 * 9.81, 820e3).unwrap();
    let st = State::new(480.0, 150.0, &cable).unwrap();
    let p = st.endpoint();
    let a = Vector3::new(-7.0, -5.0, 5.4);
    let b = a + Vector3::new(p[0] * 0.8, p[0] * 0.6, p[1]);
    let plane = CablePlane::new(&a, &b).unwrap();
    let cs = CableStatics {
        plane,
        lever: Vector3::zeros(),
        fx: st.fx,
        fz: st.fz,
        l0: cable.l0,
        tension_platform: st.tau_b,
        tension_exit: st.tau_a,
        ea: cable.ea,
        weight: cable.weight,
        chord: (b - a).norm(),
        slack: false,
    };
    let truth = stiffness_world(&st, &plane).unwrap();
    let mut errors = Vec::new();
    for n_el in [10, 20, 40, 80] {
        let (k, _) = FeCable::new(&cs, 0.064, n_el).unwrap().condensed(0.0);
        errors.push((k - truth).norm() / truth.norm());
    }
    // Measured 2.7e-4 with 10 elements (then 6.8e-5, 1.7e-5, 4.3e-6).
    assert!(errors[0] < 2e-3, "{errors:?}");
    for pair in errors.windows(2) {
        let rate = (pair[0] / pair[1]).log2();
        // Second order in the element length: measured 2.00 (errors down 4.00x per halving).
        assert!((rate - 2.0).abs() < 0.05, "rate {rate} in {errors:?}");
    }
}

#[test]
fn zero_elements_is_an_input_error() {
    let (cs, _) = taut_string();
    let err = FeCable::new(&cs, RHO, 0).unwrap_err();
    assert!(err.to_string().starts_with("elements = 0"), "{err}");
}

#[test]
fn clamped_count_is_monotone_next_to_a_degenerate_pair() {
    // 1e-8 above the second transverse pair of the 16-element string (310.5954014 rad/s, the
    // lumped closed form) the count of modes below is 4 (two pairs), as a dense eigen solve of
    // the same chain gives; measured 5.
    let (cs, _) = taut_string();
    let chain = FeCable::new(&cs, RHO, 16).unwrap();
    let le = cs.chord / 16.0;
    let w2 = 2.0 * (T / (le * RHO * L0 / 16.0)).sqrt() * (2.0 * PI / 32.0).sin();
    for k in 1..=20 {
        let w = w2 * (1.0 + 5e-9 * f64::from(k));
        assert_eq!(chain.condensed(w).1, 4, "count at ω = {w}");
    }
}
