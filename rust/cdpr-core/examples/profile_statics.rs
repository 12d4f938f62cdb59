//! A timing loop over R8's sag-aware inverse statics, for profiling under `perf`:
//!
//! ```text
//! cargo build --profile profiling -p cdpr-core --example profile_statics
//! perf record --call-graph dwarf target/profiling/examples/profile_statics random 2000
//! ```
//!
//! `random N`: N poses drawn as `benches/bench_python.py::random_poses` draws them (central half
//! of the exit points' box, 10–80 % of their height, rotations within ±0.05 rad), timed apart
//! for the solved and the failed ones. `line N`: the bench's straight R8 path of N poses, cold
//! and along it as `batch::inverse_path` solves it (warm starts, stability included, one
//! thread). `failed N`: as `random`, timing the failed poses only.
use cdpr_core::batch::inverse_path;
use cdpr_core::robot::examples::r8;
use cdpr_core::robot::Pose;
use cdpr_core::state::{Load, Model};
use cdpr_core::statics::{inverse, StaticsOptions};
use nalgebra::Vector3;
use std::hint::black_box;
use std::time::Instant;

/// SplitMix64 uniform in [lo, hi).
fn uniform(state: &mut u64, lo: f64, hi: f64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let what = args.get(1).map_or("random", String::as_str);
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(2000);
    let repeats: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(5);
    let robot = r8(0.1);
    let opts = StaticsOptions::default();
    let load = Load::default();
    let poses: Vec<Pose> = if what == "line" {
        let (a, b) = (
            [-0.6, -0.4, 0.8, 0.0, 0.0, 0.0],
            [0.6, 0.5, 1.6, 0.0, 0.0, 0.05],
        );
        (0..n)
            .map(|k| {
                let s = k as f64 / (n - 1) as f64;
                let p: Vec<f64> = (0..6).map(|j| a[j] + s * (b[j] - a[j])).collect();
                Pose::new(
                    Vector3::new(p[0], p[1], p[2]),
                    Vector3::new(p[3], p[4], p[5]),
                )
                .unwrap()
            })
            .collect()
    } else {
        let mut s = 20_240_621u64;
        (0..n)
            .map(|_| {
                let x = uniform(&mut s, -1.0, 1.0);
                let y = uniform(&mut s, -1.0, 1.0);
                let z = uniform(&mut s, 0.3, 2.4);
                let r = Vector3::new(
                    uniform(&mut s, -0.05, 0.05),
                    uniform(&mut s, -0.05, 0.05),
                    uniform(&mut s, -0.05, 0.05),
                );
                Pose::new(Vector3::new(x, y, z), r).unwrap()
            })
            .collect()
    };
    let ok: Vec<bool> = poses
        .iter()
        .map(|p| inverse(&robot, p, Model::Catenary, &load, &opts).is_ok())
        .collect();
    let time = |sel: &dyn Fn(usize) -> bool, label: &str| {
        let idx: Vec<usize> = (0..n).filter(|&k| sel(k)).collect();
        let mut best = f64::INFINITY;
        let mut iters = 0u64;
        for _ in 0..repeats {
            iters = 0;
            let t0 = Instant::now();
            for &k in &idx {
                if let Ok(st) = inverse(&robot, black_box(&poses[k]), Model::Catenary, &load, &opts)
                {
                    iters += u64::from(st.iterations);
                }
            }
            best = best.min(t0.elapsed().as_secs_f64());
        }
        println!(
            "{label}: {} poses, {:.2} us per pose, {:.2} iterations per solved pose",
            idx.len(),
            best / idx.len().max(1) as f64 * 1e6,
            iters as f64 / idx.len().max(1) as f64
        );
    };
    if what != "failed" {
        time(&|k| ok[k], "cold, solved");
    }
    time(&|k| !ok[k], "cold, failed");
    if what == "line" {
        let flat: Vec<f64> = poses.iter().flat_map(|p| p.to_array()).collect();
        let (w, am) = (vec![0.0; 6 * n], vec![0.0; n]);
        let mut best = f64::INFINITY;
        let mut iters = 0u64;
        for _ in 0..repeats {
            let t0 = Instant::now();
            let items =
                inverse_path(&robot, &flat, &w, &am, Model::Catenary, &opts, false).unwrap();
            best = best.min(t0.elapsed().as_secs_f64());
            iters = items
                .iter()
                .flatten()
                .map(|(st, _)| u64::from(st.iterations))
                .sum();
        }
        println!(
            "warm path: {:.2} us per pose, {:.2} iterations per pose",
            best / n as f64 * 1e6,
            iters as f64 / n as f64
        );
    }
}
