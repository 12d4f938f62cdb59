//! Thin pyo3 binding of `cdpr-core`, built by maturin as `cdpr_fast._core`.
//!
//! Conversion only: each function borrows shape-checked numpy views (zero copy), releases the
//! GIL, calls one core function, and moves the resulting `Vec`s into numpy arrays (zero copy).
//! Batch loops, status packing and every physics rule live in the core; core errors become
//! Python exceptions in one place, [`error`].

use cdpr_core::parallel::{with_interrupt, with_threads};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Duration;

mod arrays;
mod catenary;
mod dynamics;
mod error;
mod statics;
mod workspace;

/// How often long work looks for a pending Ctrl-C (well under the 0.5 s the API promises).
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Items from which a batch of cheap items (catenary solves, DSM evaluations) is run
/// interruptibly; below it the batch takes milliseconds.
pub(crate) const LONG_CHEAP: usize = 1 << 16;

/// Items from which a batch of robot statics solves is run interruptibly.
pub(crate) const LONG_STATICS: usize = 64;

/// Run `f` without the GIL on `threads` workers (None: the global pool).
///
/// With `long`, `f` runs on a worker thread while this thread checks for signals every
/// [`SIGNAL_POLL`]: on Ctrl-C the core's batches stop before their next item (see
/// `cdpr_core::parallel::with_interrupt`) and the `KeyboardInterrupt` is raised.
pub(crate) fn run<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    long: bool,
    f: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    let pool_error =
        |e: String| PyRuntimeError::new_err(format!("cannot build the thread pool: {e}"));
    if !long {
        return py.detach(|| with_threads(threads, f)).map_err(pool_error);
    }
    let flag = Arc::new(AtomicBool::new(false));
    let (out, signal) = py.detach(|| {
        std::thread::scope(|scope| {
            let (tx, rx) = mpsc::channel();
            let worker_flag = Arc::clone(&flag);
            let worker = scope.spawn(move || {
                let out = with_threads(threads, || with_interrupt(worker_flag, f));
                // The receiver outlives the worker (same scope): a failed send cannot happen.
                let _ = tx.send(());
                out
            });
            let mut signal = None;
            while let Err(mpsc::RecvTimeoutError::Timeout) = rx.recv_timeout(SIGNAL_POLL) {
                if signal.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        flag.store(true, Ordering::Relaxed);
                        signal = Some(e);
                    }
                }
            }
            (worker.join(), signal)
        })
    });
    if let Some(e) = signal {
        return Err(e);
    }
    match out {
        Ok(result) => result.map_err(pool_error),
        Err(panic) => std::panic::resume_unwind(panic),
    }
}

/// The private extension module of cdpr_fast.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(catenary::catenary_solve, m)?)?;
    m.add_function(wrap_pyfunction!(statics::inextensible_knee, m)?)?;
    m.add_function(wrap_pyfunction!(catenary::catenary_solve_batch, m)?)?;
    m.add_function(wrap_pyfunction!(catenary::catenary_check_state, m)?)?;
    m.add_function(wrap_pyfunction!(catenary::catenary_check_spatial, m)?)?;
    m.add_function(wrap_pyfunction!(catenary::catenary_state, m)?)?;
    m.add_function(wrap_pyfunction!(catenary::catenary_spatial, m)?)?;
    m.add_function(wrap_pyfunction!(catenary::catenary_state_batch, m)?)?;
    m.add_function(wrap_pyfunction!(catenary::catenary_spatial_batch, m)?)?;
    m.add_function(wrap_pyfunction!(catenary::catenary_profile_batch, m)?)?;
    m.add_class::<statics::PyRobot>()?;
    m.add_class::<statics::PyStatics>()?;
    m.add_class::<dynamics::PyDsm>()?;
    m.add_class::<workspace::PySweep>()?;
    m.add_function(wrap_pyfunction!(statics::inverse_statics, m)?)?;
    m.add_function(wrap_pyfunction!(statics::inverse_statics_one, m)?)?;
    m.add_function(wrap_pyfunction!(statics::forward_statics, m)?)?;
    m.add_function(wrap_pyfunction!(statics::forward_statics_one, m)?)?;
    m.add_function(wrap_pyfunction!(statics::forward_statics_each, m)?)?;
    m.add_function(wrap_pyfunction!(workspace::workspace_sweep, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
