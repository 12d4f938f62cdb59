//! Property tests of the elastic-catenary kernel over random cases spanning CDPR ranges.
use cdpr_core::catenary::batch::{solve_batch, CableColumns};
use cdpr_core::catenary::{solve, Cable, SolveOptions, State};
use cdpr_core::{CdprError, Status};

/// Small deterministic generator (xorshift64*), so the tests need no extra crate.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
    fn log_range(&mut self, a: f64, b: f64) -> f64 {
        10f64.powf(self.range(a.log10(), b.log10()))
    }
}

/// A random cable and end force: spans 0.2–50 m, w 1e-4–50 N/m, EA 1e3–1e8 N, sag ratios
/// (w l0 / τ) 1e-6–0.3, rising and falling, some near-vertical.
fn random_case(rng: &mut Rng) -> (f64, f64, Cable) {
    let l0 = rng.log_range(0.2, 50.0);
    let w = rng.log_range(1e-4, 50.0);
    let ea = rng.log_range(1e3, 1e8);
    let sag = rng.log_range(1e-6, 0.3);
    let tau = w * l0 / sag;
    let ang = if rng.uniform() < 0.1 {
        // near-vertical, either way
        (if rng.uniform() < 0.5 { -1.0 } else { 1.0 })
            * rng.range(1.55, std::f64::consts::FRAC_PI_2 - 1e-4)
    } else {
        rng.range(-1.45, 1.45)
    };
    (
        tau * ang.cos(),
        tau * ang.sin() + 0.5 * w * l0,
        Cable::new(l0, w, ea).unwrap(),
    )
}

/// Keep the cases whose strain lies in the range of real cables (1e-6 to 5 %). Below it, the
/// end point in f64 (absolute error ~eps·l0) cannot resolve the axial compliance l0/EA to the
/// 1e-7 these tests ask of finite differences; the stable forms stay exact there (see the
/// high-precision checks of the Python suite).
fn plausible(s: &State) -> bool {
    let strain = s.tau_a.max(s.tau_b) / s.cable.ea;
    (1e-6..0.05).contains(&strain)
}

#[test]
fn flexibility_matches_central_differences() {
    let mut rng = Rng(0x1234_5678_9abc_def1);
    let mut checked = 0;
    let mut worst = 0.0f64;
    while checked < 2000 {
        let (fx, fz, cable) = random_case(&mut rng);
        let s = State::new(fx, fz, &cable).unwrap();
        if !plausible(&s) {
            continue;
        }
        checked += 1;
        let c = s.flexibility();
        // 4th-order central differences, steps relative to the tension.
        // Steps relative to the force scales (fx alone for near-vertical cables).
        let lowest_inside = fz > 0.0 && s.fa < 0.0;
        // 4th-order differences: truncation ~h⁴, so h = 1e-3 of the scale on which the end
        // point varies keeps it < 1e-11 while the f64 round-off of the end point stays below
        // 1e-8 of the entries. That scale is τ, except with the lowest point inside the span,
        // where it is fx. Near-vertical cables have fx ≪ τ: the stencil must keep fx > 0
        // (fx − 2h ≥ 0.2 fx); the end point is smooth in fx² there, so h = 0.4 fx is exact
        // to ~(fx/τ)⁴.
        let hx = if lowest_inside {
            1e-3 * fx
        } else {
            (1e-3 * s.tau_b).min(0.4 * fx)
        };
        let hz = if lowest_inside { hx } else { 1e-3 * s.tau_b };
        let end = |dfx: f64, dfz: f64| State::new(fx + dfx, fz + dfz, &cable).unwrap().endpoint();
        let d = |dfx: f64, dfz: f64, h: f64| {
            (end(-2.0 * dfx, -2.0 * dfz) - 8.0 * end(-dfx, -dfz) + 8.0 * end(dfx, dfz)
                - end(2.0 * dfx, 2.0 * dfz))
                / (12.0 * h)
        };
        let cols = [d(hx, 0.0, hx), d(0.0, hz, hz)];
        for i in 0..2 {
            for j in 0..2 {
                // Error relative to sqrt(c_ii c_jj): the entry of the normalised flexibility.
                let scale = (c[(i, i)] * c[(j, j)]).sqrt();
                let err = (cols[j][i] - c[(i, j)]).abs() / scale;
                worst = worst.max(err);
            }
        }
        assert!((c[(0, 1)] - c[(1, 0)]).abs() == 0.0, "C must be symmetric");
    }
    assert!(worst <= 1e-7, "worst normalised FD error {worst:e}");
}

#[test]
fn length_sensitivity_matches_central_differences() {
    let mut rng = Rng(0xfeed_beef_0bad_cafe);
    let mut checked = 0;
    while checked < 2000 {
        let (fx, fz, cable) = random_case(&mut rng);
        let s = State::new(fx, fz, &cable).unwrap();
        if !plausible(&s) {
            continue;
        }
        checked += 1;
        let h = 1e-4 * cable.l0;
        let end = |dl: f64| {
            let c = Cable::new(cable.l0 + dl, cable.weight, cable.ea).unwrap();
            State::new(fx, fz, &c).unwrap().endpoint()
        };
        let fd = (end(-2.0 * h) - 8.0 * end(-h) + 8.0 * end(h) - end(2.0 * h)) / (12.0 * h);
        let an = s.dendpoint_dl0();
        let err = (fd - an).norm() / an.norm();
        assert!(
            err <= 1e-7,
            "dB/dL0 FD error {err:e} for {fx} {fz} {cable:?}"
        );
    }
}

#[test]
fn round_trip_force_to_endpoint_to_force() {
    let mut rng = Rng(0x0dd_ba11_5eed_2024);
    let opts = SolveOptions::default();
    let mut checked = 0;
    let mut max_iter = 0;
    let mut max_iter_light = 0; // sag ratio w l0 / τ below 1e-3
    while checked < 20_000 {
        let (fx, fz, cable) = random_case(&mut rng);
        let s = State::new(fx, fz, &cable).unwrap();
        if !plausible(&s) {
            continue;
        }
        checked += 1;
        let e = s.endpoint();
        let sol = solve(e[0], e[1], &cable, &opts)
            .unwrap_or_else(|err| panic!("{err} for fx={fx} fz={fz} {cable:?}"));
        // f64 conditioning: an end point known to ~eps·l gives forces to ~eps·(EA/τ)
        // relative; the strain range of `plausible` keeps that below 1e-10 · 1e-1.
        let strain = s.tau_b.max(s.tau_a) / cable.ea;
        let tol = 1e-10f64.max(64.0 * f64::EPSILON / strain);
        let err =
            (sol.state.fx - fx).hypot(sol.state.fz - fz) / s.tau_b.max(cable.weight * cable.l0);
        assert!(
            err <= tol,
            "round trip error {err:e} > {tol:e}: fx={fx} fz={fz} {cable:?}"
        );
        max_iter = max_iter.max(sol.iterations);
        if cable.weight * cable.l0 < 1e-3 * s.tau_b.max(s.tau_a) {
            max_iter_light = max_iter_light.max(sol.iterations);
        }
    }
    // The start (the elastic parabola, or Peyrot–Goulois for large sag) is close enough for
    // Newton to need at most 4 steps over these cases, 1 for light cables (measured: 4 and 1
    // of 20 000); one more step of margin each. A start that lost its accuracy shows here.
    assert!(max_iter <= 5, "worst case took {max_iter} iterations");
    assert!(
        max_iter_light <= 2,
        "light cables took {max_iter_light} iterations"
    );
}

#[test]
fn inextensible_level_span_matches_closed_form() {
    // l = (2H/w) asinh(w L0/(2H)), sag d = (H/w)(cosh(w l/(2H)) − 1).
    let (l0, w) = (10.0f64, 2.0f64);
    for h in [1.0f64, 10.0, 100.0, 1e4] {
        let span = 2.0 * h / w * (w * l0 / (2.0 * h)).asinh();
        let cable = Cable::new(l0, w, 1e30).unwrap();
        let sol = solve(span, 0.0, &cable, &SolveOptions::default()).unwrap();
        assert!(
            (sol.state.fx - h).abs() <= 1e-7 * h,
            "H {h}: {}",
            sol.state.fx
        );
        // The lowest point is at mid span (s = l0/2).
        let mid = sol.state.point_at(0.5 * l0).unwrap();
        let sag = h / w * ((w * span / (2.0 * h)).cosh() - 1.0);
        assert!((mid[0] - 0.5 * span).abs() <= 1e-9 * span);
        assert!(
            (-mid[1] - sag).abs() <= 1e-7 * sag.max(1e-3),
            "{} vs {sag}",
            -mid[1]
        );
    }
}

#[test]
fn shallow_span_matches_parabola() {
    // Taut level span: sag ≈ w l²/(8H), error O((sag/l)²).
    let (l, w) = (20.0f64, 0.5f64);
    let h = 5000.0f64;
    let parabola = w * l * l / (8.0 * h);
    // The inextensible cable of the catenary with horizontal force h.
    let l0 = 2.0 * h / w * (w * l / (2.0 * h)).sinh();
    let cable = Cable::new(l0, w, 1e30).unwrap();
    let sol = solve(l, 0.0, &cable, &SolveOptions::default()).unwrap();
    let sag = -sol.state.point_at(0.5 * l0).unwrap()[1];
    assert!((sag - parabola).abs() <= 2.0 * (parabola / l).powi(2) * parabola + 1e-9);
}

#[test]
fn cable_longer_than_chord_hangs_under_its_own_weight() {
    let cable = Cable::new(12.0, 1.0, 1e6).unwrap();
    for (x, z) in [(8.0, -3.0), (8.0, 3.0), (0.5, -6.0), (10.0, 0.0)] {
        let sol = solve(x, z, &cable, &SolveOptions::default()).unwrap();
        assert!(sol.state.fx > 0.0 && sol.state.tau_b > 0.0);
        let e = sol.state.endpoint();
        assert!((e[0] - x).abs() <= 1e-12 * 12.0 && (e[1] - z).abs() <= 1e-12 * 12.0);
    }
}

#[test]
fn batch_is_independent_of_parallelism() {
    let mut rng = Rng(42);
    let n = 5000;
    let (mut x, mut z, mut l0, mut w, mut ea) = (vec![], vec![], vec![], vec![], vec![]);
    for _ in 0..n {
        let (fx, fz, cable) = random_case(&mut rng);
        let e = State::new(fx, fz, &cable).unwrap().endpoint();
        x.push(e[0]);
        z.push(e[1]);
        l0.push(cable.l0);
        w.push(cable.weight);
        ea.push(cable.ea);
    }
    // A few bad items must not spoil the others.
    l0[7] = f64::NAN;
    ea[11] = -1.0;
    let cols = CableColumns {
        l0: &l0,
        weight: &w,
        ea: &ea,
    };
    let opts = SolveOptions::default();
    let seq = solve_batch(&x, &z, cols, &opts, false).unwrap();
    let par = solve_batch(&x, &z, cols, &opts, true).unwrap();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap()
        .install(|| solve_batch(&x, &z, cols, &opts, true).unwrap());
    for (a, b) in [(&seq, &par), (&seq, &one)] {
        assert_eq!(a.status, b.status);
        let bits = |v: &Vec<f64>| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a.fx), bits(&b.fx));
        assert_eq!(bits(&a.fz), bits(&b.fz));
    }
    assert_eq!(seq.status[7], Status::InvalidInput.code());
    assert_eq!(seq.status[11], Status::InvalidInput.code());
    assert!(seq.fx[7].is_nan() && seq.fz[11].is_nan());
    assert_eq!(
        seq.status.iter().filter(|&&s| s != 0).count(),
        2,
        "only the two bad items fail"
    );
}

#[test]
fn garbage_never_panics() {
    let specials = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        0.0,
        -0.0,
        -1.0,
        1e-300,
        1e300,
        f64::MIN_POSITIVE,
        5e-324,
        1.0,
        3.0,
    ];
    let opts = SolveOptions::default();
    for &x in &specials {
        for &z in &specials {
            for &l0 in &specials {
                for &w in &[f64::NAN, 0.0, 1e-300, 1.0, 1e300, -1.0] {
                    for &ea in &[f64::NAN, 0.0, 1e-300, 1e5, 1e300] {
                        let r = Cable::new(l0, w, ea).and_then(|c| solve(x, z, &c, &opts));
                        if let Ok(sol) = r {
                            assert!(sol.state.fx.is_finite() && sol.state.fz.is_finite());
                        }
                        let r = Cable::new(l0, w, ea).and_then(|c| State::new(x, z, &c));
                        if let Ok(s) = r {
                            let _ = s.endpoint();
                            let _ = s.flexibility();
                        }
                    }
                }
            }
        }
    }
    assert!(matches!(
        Cable::new(1.0, 1.0, f64::NAN),
        Err(CdprError::InvalidInput { ref field, .. }) if field == "ea"
    ));
}

#[test]
fn strained_length_is_the_arc_length_of_the_hanging_curve() {
    // The stretched length ∫(1 + T/EA) ds against the length of a fine polyline through
    // `point_at` (an independent route: the end points of the sub-cables from A). Random cases
    // with the lowest point inside the span, beyond it, and near-vertical ones; the sag
    // ratios and strains of real cables.
    let mut rng = Rng(0x5eed_1234_abcd_0001);
    let mut checked = 0;
    let mut worst: f64 = 0.0;
    let n = 4000;
    while checked < 60 {
        let (fx, fz, cable) = random_case(&mut rng);
        let Ok(st) = State::new(fx, fz, &cable) else {
            continue;
        };
        let strain = st.tau_a.max(st.tau_b) / cable.ea;
        if !(1e-5..0.05).contains(&strain) {
            continue;
        }
        let mut polyline = 0.0;
        let mut prev = st.point_at(0.0).unwrap();
        for k in 1..=n {
            let s = cable.l0 * f64::from(k) / f64::from(n);
            let p = st.point_at(s.min(cable.l0)).unwrap();
            polyline += (p - prev).norm();
            prev = p;
        }
        // The polyline is short of the arc by ~ l0 (κ h)²/24 with h = l0/n, κ the curvature.
        let extension = st.strained_length() - cable.l0;
        let err = (st.strained_length() - polyline).abs();
        worst = worst.max(err / extension);
        checked += 1;
    }
    // Relative to the elastic extension l − l0 (what the formula adds): measured 2.7e-6 at
    // worst, the polyline's chord error and rounding of point_at; an error in the formula
    // changes it by O(1).
    assert!(worst < 3e-5, "largest error over the extension {worst}");
}
