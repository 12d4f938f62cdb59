//! Criterion benches of the elastic-catenary kernel: forward end point, single inverse solve,
//! and a batch of 1e5 inverse solves, sequential and parallel.
use cdpr_core::catenary::batch::{solve_batch, CableColumns};
use cdpr_core::catenary::{solve, Cable, SolveOptions, State};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

/// Deterministic CDPR-like cases: spans 0.5–20 m, light to heavy cables, taut to sagging.
/// Columns (x, z, l0, w, ea) of the bench cases.
type Columns = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

fn cases(n: usize) -> Columns {
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut x, mut z, mut l0, mut w, mut ea) = (vec![], vec![], vec![], vec![], vec![]);
    for _ in 0..n {
        let span = 0.5 + 19.5 * next();
        let ang = -1.3 + 2.4 * next();
        let (xi, zi) = (span * ang.cos(), span * ang.sin());
        let eai = 10f64.powf(3.0 + 5.0 * next());
        let wi = 10f64.powf(-3.0 + 3.0 * next());
        // Strain from slightly slack-by-chord (sagging) to taut.
        let strain = -1e-2 + 1.2e-2 * next();
        x.push(xi);
        z.push(zi);
        l0.push(span / (1.0 + strain));
        w.push(wi);
        ea.push(eai);
    }
    (x, z, l0, w, ea)
}

fn bench_catenary(c: &mut Criterion) {
    let opts = SolveOptions::default();
    let cable = Cable::new(9.0, 0.5 * 9.81, 1e5).unwrap();
    c.bench_function("endpoint (forward, one cable)", |b| {
        b.iter(|| {
            State::new(black_box(32.7), black_box(8.4), &cable)
                .unwrap()
                .endpoint()
        })
    });
    c.bench_function("solve (inverse, one cable)", |b| {
        b.iter(|| solve(black_box(8.0), black_box(-3.0), &cable, &opts).unwrap())
    });
    let (x, z, l0, w, ea) = cases(100_000);
    let cols = CableColumns {
        l0: &l0,
        weight: &w,
        ea: &ea,
    };
    let mut group = c.benchmark_group("solve_batch 1e5");
    group.sample_size(10);
    group.bench_function("sequential", |b| {
        b.iter(|| solve_batch(&x, &z, cols, &opts, false).unwrap())
    });
    group.bench_function("parallel", |b| {
        b.iter(|| solve_batch(&x, &z, cols, &opts, true).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench_catenary);
criterion_main!(benches);
