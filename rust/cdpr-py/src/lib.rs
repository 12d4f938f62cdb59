//! Thin pyo3 binding of `cdpr-core`, built by maturin as `cdpr_fast._core`.
//!
//! Conversion only: each function borrows shape-checked numpy views (zero copy), releases the
//! GIL, calls one core function, and moves the resulting `Vec`s into numpy arrays (zero copy).
//! Batch loops, status packing and every physics rule live in the core; core errors become
//! Python exceptions in one place, [`error`].

use cdpr_core::parallel::with_threads;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

mod arrays;
mod catenary;
mod dynamics;
mod error;
mod statics;
mod workspace;

/// Run `f` without the GIL on `threads` workers (None: the global pool).
pub(crate) fn run<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    f: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    py.detach(|| with_threads(threads, f))
        .map_err(|e| PyRuntimeError::new_err(format!("cannot build the thread pool: {e}")))
}

/// The private extension module of cdpr_fast.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(catenary::catenary_solve, m)?)?;
    m.add_function(wrap_pyfunction!(catenary::catenary_solve_batch, m)?)?;
    m.add_function(wrap_pyfunction!(catenary::catenary_check_state, m)?)?;
    m.add_function(wrap_pyfunction!(catenary::catenary_check_spatial, m)?)?;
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
    m.add_function(wrap_pyfunction!(workspace::workspace_sweep, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
