//! Item-parallel evaluation for batch kernels.
//!
//! Every batch item is computed by the same pure function of its own inputs, so results are
//! bit-for-bit identical whatever the number of threads (or none).

use rayon::prelude::*;

/// Evaluate `f(i)` for `i in 0..n`, in parallel on the current rayon pool when `parallel`.
pub fn map_indexed<T, F>(n: usize, parallel: bool, f: F) -> Vec<T>
where
    T: Send,
    F: Fn(usize) -> T + Sync + Send,
{
    if parallel && n > 1 {
        (0..n).into_par_iter().with_min_len(64).map(f).collect()
    } else {
        (0..n).map(f).collect()
    }
}

/// Run `f` on a rayon pool with `threads` workers (`None`: the global pool).
///
/// # Errors
/// A message when the pool cannot be built.
pub fn with_threads<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> T + Send,
) -> Result<T, String> {
    match threads {
        None => Ok(f()),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build()
            .map(|pool| pool.install(f))
            .map_err(|e| e.to_string()),
    }
}
