//! Item-parallel evaluation for batch kernels, and their interruption.
//!
//! Every batch item is computed by the same pure function of its own inputs, so results are
//! bit-for-bit identical whatever the number of threads (or none).
//!
//! A caller that must be able to stop long work (the Python binding on Ctrl-C) runs it inside
//! [`with_interrupt`] with a flag it may raise from another thread: every [`map_indexed`] in
//! that work then checks the flag before each item and stops with
//! [`CdprError::Interrupted`] once it is raised, so a batch stops within one item's time.

use crate::error::CdprError;
use rayon::prelude::*;
use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

thread_local! {
    /// The interrupt flag of the work running on this thread, if any.
    static INTERRUPT: RefCell<Option<Arc<AtomicBool>>> = const { RefCell::new(None) };
}

/// Run `f` with `flag` as the interrupt flag of every [`map_indexed`] it calls on this thread.
pub fn with_interrupt<T>(flag: Arc<AtomicBool>, f: impl FnOnce() -> T) -> T {
    let previous = INTERRUPT.with(|c| c.replace(Some(flag)));
    let out = f();
    INTERRUPT.with(|c| c.replace(previous));
    out
}

/// Evaluate `f(i)` for `i in 0..n`, in parallel on the current rayon pool when `parallel`.
///
/// # Errors
/// [`CdprError::Interrupted`] when the interrupt flag of [`with_interrupt`] is raised before
/// every item has run (the items already computed are dropped).
pub fn map_indexed<T, F>(n: usize, parallel: bool, f: F) -> Result<Vec<T>, CdprError>
where
    T: Send,
    F: Fn(usize) -> T + Sync + Send,
{
    let flag = INTERRUPT.with(|c| c.borrow().clone());
    let stopped = || flag.as_ref().is_some_and(|s| s.load(Ordering::Relaxed));
    let item = |i: usize| if stopped() { None } else { Some(f(i)) };
    let out: Option<Vec<T>> = if parallel && n > 1 {
        (0..n).into_par_iter().with_min_len(64).map(item).collect()
    } else {
        (0..n).map(item).collect()
    };
    out.ok_or(CdprError::Interrupted)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_do_not_depend_on_parallelism() {
        let f = |i: usize| (i as f64).sqrt().sin();
        let a = map_indexed(1000, true, f).unwrap();
        let b = map_indexed(1000, false, f).unwrap();
        assert_eq!(a, b);
        let c = with_threads(Some(3), || map_indexed(1000, true, f).unwrap()).unwrap();
        assert_eq!(a, c);
    }

    #[test]
    fn a_raised_flag_stops_the_batch() {
        let flag = Arc::new(AtomicBool::new(false));
        let done = with_interrupt(Arc::clone(&flag), || map_indexed(10, false, |i| i));
        assert_eq!(done.unwrap(), (0..10).collect::<Vec<_>>());
        flag.store(true, Ordering::Relaxed);
        for parallel in [false, true] {
            let r = with_interrupt(Arc::clone(&flag), || map_indexed(1000, parallel, |i| i));
            assert_eq!(r, Err(CdprError::Interrupted));
        }
        // Outside `with_interrupt` the flag is not seen.
        assert!(map_indexed(10, true, |i| i).is_ok());
    }
}
