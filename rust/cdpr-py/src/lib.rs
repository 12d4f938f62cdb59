//! Thin pyo3 binding of `cdpr-core`, built by maturin as `cdpr_fast._core`.
//!
//! No physics here: each function borrows numpy arrays (zero copy), releases the GIL, calls the
//! core, and moves the result `Vec`s into numpy arrays (zero copy). Core errors are mapped to the
//! Python exception classes of `cdpr_fast.errors` in one place, [`to_pyerr`].

use cdpr_core::catenary::batch::{
    profile_batch, solve_batch, spatial_batch, state_batch, CableColumns, SolveColumns,
};
use cdpr_core::catenary::{solve, Cable, SolveOptions, SpatialCable, State};
use cdpr_core::parallel::with_threads;
use cdpr_core::CdprError;
use nalgebra::Vector3;
use numpy::{IntoPyArray, PyReadonlyArray1};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

mod dynamics;
mod statics;
mod workspace;

/// Map a core error to the matching `cdpr_fast.errors` exception, once for the whole binding.
pub(crate) fn to_pyerr(py: Python<'_>, err: CdprError) -> PyErr {
    let class = match &err {
        CdprError::InvalidInput { .. } => "InvalidInputError",
        CdprError::NotConverged { .. } => "ConvergenceError",
        CdprError::Slack { .. } => "SlackCableError",
        CdprError::Infeasible { .. } => "InfeasiblePoseError",
        CdprError::Degenerate { .. } => "DegenerateConfigurationError",
    };
    let msg = err.to_string();
    let build = || -> PyResult<PyErr> {
        let module = py.import("cdpr_fast.errors")?;
        let cls = module.getattr(class)?;
        let exc = cls.call1((msg.clone(),))?;
        if let CdprError::InvalidInput { field, value, .. } = &err {
            exc.setattr("field", field.as_str())?;
            exc.setattr("value", *value)?;
        }
        if let CdprError::NotConverged {
            iterations,
            residual,
            ..
        } = &err
        {
            exc.setattr("iterations", *iterations)?;
            exc.setattr("residual", *residual)?;
        }
        Ok(PyErr::from_value(exc))
    };
    build().unwrap_or_else(|e| e)
}

pub(crate) fn slice<'a>(name: &str, a: &'a PyReadonlyArray1<'_, f64>) -> PyResult<&'a [f64]> {
    a.as_slice().map_err(|_| {
        PyRuntimeError::new_err(format!("{name}: internal error: array is not contiguous"))
    })
}

fn options(max_iter: u32, rtol_position: f64, rtol_force: f64) -> SolveOptions {
    SolveOptions {
        max_iter,
        rtol_position,
        rtol_force,
    }
}

/// Run `f` without the GIL on `threads` workers (None: the global pool).
pub(crate) fn run<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    f: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    py.detach(|| with_threads(threads, f))
        .map_err(|e| PyRuntimeError::new_err(format!("cannot build the thread pool: {e}")))
}

fn solve_dict<'py>(py: Python<'py>, out: SolveColumns) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("fx", out.fx.into_pyarray(py))?;
    d.set_item("fz", out.fz.into_pyarray(py))?;
    d.set_item("tension_platform", out.tension_platform.into_pyarray(py))?;
    d.set_item("tension_exit", out.tension_exit.into_pyarray(py))?;
    d.set_item("residual", out.residual.into_pyarray(py))?;
    d.set_item("iterations", out.iterations.into_pyarray(py))?;
    d.set_item("status", out.status.into_pyarray(py))?;
    Ok(d)
}

/// Inverse solve of one cable; raises on failure. Returns
/// `(fx, fz, tension_platform, tension_exit, iterations, residual)`.
#[pyfunction]
#[pyo3(signature = (x, z, l0, weight, ea, max_iter=60, rtol_position=1e-12, rtol_force=1e-11))]
#[allow(clippy::too_many_arguments)]
fn catenary_solve(
    py: Python<'_>,
    x: f64,
    z: f64,
    l0: f64,
    weight: f64,
    ea: f64,
    max_iter: u32,
    rtol_position: f64,
    rtol_force: f64,
) -> PyResult<(f64, f64, f64, f64, u32, f64)> {
    let opts = options(max_iter, rtol_position, rtol_force);
    let sol = Cable::new(l0, weight, ea)
        .and_then(|c| solve(x, z, &c, &opts))
        .map_err(|e| to_pyerr(py, e))?;
    let s = sol.state;
    Ok((s.fx, s.fz, s.tau_b, s.tau_a, sol.iterations, sol.residual))
}

/// Raise the error of one cable state (end force + cable), if any.
#[pyfunction]
fn catenary_check_state(
    py: Python<'_>,
    fx: f64,
    fz: f64,
    l0: f64,
    weight: f64,
    ea: f64,
) -> PyResult<()> {
    Cable::new(l0, weight, ea)
        .and_then(|c| State::new(fx, fz, &c))
        .map(|_| ())
        .map_err(|e| to_pyerr(py, e))
}

/// Raise the error of one cable solved between two points, if any.
#[pyfunction]
fn catenary_check_spatial(
    py: Python<'_>,
    exit_point: [f64; 3],
    attachment: [f64; 3],
    l0: f64,
    weight: f64,
    ea: f64,
) -> PyResult<()> {
    let (a, b) = (Vector3::from(exit_point), Vector3::from(attachment));
    Cable::new(l0, weight, ea)
        .and_then(|c| SpatialCable::solve(&a, &b, &c, &SolveOptions::default()))
        .and_then(|sc| sc.stiffness_world())
        .map(|_| ())
        .map_err(|e| to_pyerr(py, e))
}

/// Inverse solve of a batch of cables (1-D float64 columns of one length).
#[pyfunction]
#[pyo3(signature = (x, z, l0, weight, ea, *, parallel=true, threads=None, max_iter=60,
                    rtol_position=1e-12, rtol_force=1e-11))]
#[allow(clippy::too_many_arguments)]
fn catenary_solve_batch<'py>(
    py: Python<'py>,
    x: PyReadonlyArray1<'py, f64>,
    z: PyReadonlyArray1<'py, f64>,
    l0: PyReadonlyArray1<'py, f64>,
    weight: PyReadonlyArray1<'py, f64>,
    ea: PyReadonlyArray1<'py, f64>,
    parallel: bool,
    threads: Option<usize>,
    max_iter: u32,
    rtol_position: f64,
    rtol_force: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let (x, z) = (slice("x", &x)?, slice("z", &z)?);
    let cols = CableColumns {
        l0: slice("l0", &l0)?,
        weight: slice("weight", &weight)?,
        ea: slice("ea", &ea)?,
    };
    let opts = options(max_iter, rtol_position, rtol_force);
    let out = run(py, threads, || solve_batch(x, z, cols, &opts, parallel))?
        .map_err(|e| to_pyerr(py, e))?;
    solve_dict(py, out)
}

/// Forward evaluation (end point, flexibility, tensions) of a batch of end forces.
#[pyfunction]
#[pyo3(signature = (fx, fz, l0, weight, ea, *, parallel=true))]
fn catenary_state_batch<'py>(
    py: Python<'py>,
    fx: PyReadonlyArray1<'py, f64>,
    fz: PyReadonlyArray1<'py, f64>,
    l0: PyReadonlyArray1<'py, f64>,
    weight: PyReadonlyArray1<'py, f64>,
    ea: PyReadonlyArray1<'py, f64>,
    parallel: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let (fx, fz) = (slice("fx", &fx)?, slice("fz", &fz)?);
    let cols = CableColumns {
        l0: slice("l0", &l0)?,
        weight: slice("weight", &weight)?,
        ea: slice("ea", &ea)?,
    };
    let out =
        run(py, None, || state_batch(fx, fz, cols, parallel))?.map_err(|e| to_pyerr(py, e))?;
    let d = PyDict::new(py);
    d.set_item("endpoint", out.endpoint.into_pyarray(py))?;
    d.set_item("flexibility", out.flexibility.into_pyarray(py))?;
    d.set_item("dendpoint_dl0", out.dendpoint_dl0.into_pyarray(py))?;
    d.set_item("tension_platform", out.tension_platform.into_pyarray(py))?;
    d.set_item("tension_exit", out.tension_exit.into_pyarray(py))?;
    d.set_item("strained_length", out.strained_length.into_pyarray(py))?;
    d.set_item("status", out.status.into_pyarray(py))?;
    Ok(d)
}

/// Solve cables between exit points and attachments (`n × 3` flattened) and return their
/// world-frame stiffness and force at the attachment.
#[pyfunction]
#[pyo3(signature = (exit_point, attachment, l0, weight, ea, *, parallel=true, max_iter=60,
                    rtol_position=1e-12, rtol_force=1e-11))]
#[allow(clippy::too_many_arguments)]
fn catenary_spatial_batch<'py>(
    py: Python<'py>,
    exit_point: PyReadonlyArray1<'py, f64>,
    attachment: PyReadonlyArray1<'py, f64>,
    l0: PyReadonlyArray1<'py, f64>,
    weight: PyReadonlyArray1<'py, f64>,
    ea: PyReadonlyArray1<'py, f64>,
    parallel: bool,
    max_iter: u32,
    rtol_position: f64,
    rtol_force: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let (a, b) = (
        slice("exit_point", &exit_point)?,
        slice("attachment", &attachment)?,
    );
    let cols = CableColumns {
        l0: slice("l0", &l0)?,
        weight: slice("weight", &weight)?,
        ea: slice("ea", &ea)?,
    };
    let opts = options(max_iter, rtol_position, rtol_force);
    let out = run(py, None, || spatial_batch(a, b, cols, &opts, parallel))?
        .map_err(|e| to_pyerr(py, e))?;
    let d = solve_dict(py, out.solve)?;
    d.set_item("stiffness", out.stiffness.into_pyarray(py))?;
    d.set_item("force", out.force.into_pyarray(py))?;
    Ok(d)
}

/// In-plane profiles of a batch of cables: `(points (n*npts*2,), status (n,))`.
#[pyfunction]
#[pyo3(signature = (fx, fz, l0, weight, ea, npts, *, parallel=true))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn catenary_profile_batch<'py>(
    py: Python<'py>,
    fx: PyReadonlyArray1<'py, f64>,
    fz: PyReadonlyArray1<'py, f64>,
    l0: PyReadonlyArray1<'py, f64>,
    weight: PyReadonlyArray1<'py, f64>,
    ea: PyReadonlyArray1<'py, f64>,
    npts: usize,
    parallel: bool,
) -> PyResult<(
    Bound<'py, numpy::PyArray1<f64>>,
    Bound<'py, numpy::PyArray1<i32>>,
)> {
    let (fx, fz) = (slice("fx", &fx)?, slice("fz", &fz)?);
    let cols = CableColumns {
        l0: slice("l0", &l0)?,
        weight: slice("weight", &weight)?,
        ea: slice("ea", &ea)?,
    };
    let out = run(py, None, || profile_batch(fx, fz, cols, npts, parallel))?
        .map_err(|e| to_pyerr(py, e))?;
    Ok((out.points.into_pyarray(py), out.status.into_pyarray(py)))
}

/// The private extension module of cdpr_fast.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(catenary_solve, m)?)?;
    m.add_function(wrap_pyfunction!(catenary_solve_batch, m)?)?;
    m.add_function(wrap_pyfunction!(catenary_check_state, m)?)?;
    m.add_function(wrap_pyfunction!(catenary_check_spatial, m)?)?;
    m.add_function(wrap_pyfunction!(catenary_state_batch, m)?)?;
    m.add_function(wrap_pyfunction!(catenary_spatial_batch, m)?)?;
    m.add_function(wrap_pyfunction!(catenary_profile_batch, m)?)?;
    m.add_class::<statics::PyRobot>()?;
    m.add_class::<dynamics::PyDsm>()?;
    m.add_function(wrap_pyfunction!(dynamics::platform_mass_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(workspace::workspace_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(statics::inverse_statics, m)?)?;
    m.add_function(wrap_pyfunction!(statics::forward_statics, m)?)?;
    m.add_function(wrap_pyfunction!(statics::stiffness_matrix, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
