//! Binding of the elastic catenary of one cable (conversion only): scalar calls that raise, and
//! batch calls over 1-D columns that return per-item statuses.

use crate::arrays::Input;
use crate::error::CoreError;
use crate::{run, LONG_CHEAP};
use cdpr_core::catenary::batch::{
    profile_batch, solve_batch, spatial_batch, state_batch, CableColumns, SolveColumns,
};
use cdpr_core::catenary::{solve, Cable, SolveOptions, SpatialCable, State};
use nalgebra::Vector3;
use numpy::ndarray::Ix1;
use numpy::{IntoPyArray, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Borrow the five 1-D input columns of a batch (any common length; the core checks it).
fn columns<'a>(
    cols: [(&'static str, &'a PyReadonlyArray1<'_, f64>); 5],
) -> PyResult<[Input<'a, f64, Ix1>; 5]> {
    let [a, b, c, d, e] = cols;
    Ok([
        Input::new(a.0, a.1, &[None])?,
        Input::new(b.0, b.1, &[None])?,
        Input::new(c.0, c.1, &[None])?,
        Input::new(d.0, d.1, &[None])?,
        Input::new(e.0, e.1, &[None])?,
    ])
}

fn options(max_iter: u32, rtol_position: f64, rtol_force: f64) -> SolveOptions {
    SolveOptions {
        max_iter,
        rtol_position,
        rtol_force,
    }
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
pub fn catenary_solve(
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
        .map_err(CoreError)?;
    let s = sol.state;
    Ok((s.fx, s.fz, s.tau_b, s.tau_a, sol.iterations, sol.residual))
}

/// Raise the error of one cable state (end force + cable), if any.
#[pyfunction]
pub fn catenary_check_state(fx: f64, fz: f64, l0: f64, weight: f64, ea: f64) -> PyResult<()> {
    Cable::new(l0, weight, ea)
        .and_then(|c| State::new(fx, fz, &c))
        .and_then(|s| s.outputs())
        .map(|_| ())
        .map_err(|e| CoreError(e).into())
}

/// Raise the error of one cable solved between two points, if any.
#[pyfunction]
pub fn catenary_check_spatial(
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
        .map_err(|e| CoreError(e).into())
}

/// `(x_B, z_B, c_xx, c_xz, c_zx, c_zz, dx/dl0, dz/dl0, tension_platform, tension_exit,
/// strained_length)` of one cable state; raises like [`catenary_check_state`].
type StateTuple = (f64, f64, f64, f64, f64, f64, f64, f64, f64, f64, f64);

/// One cable state (the outputs of one item of `catenary_state_batch`); raises on failure.
#[pyfunction]
pub fn catenary_state(fx: f64, fz: f64, l0: f64, weight: f64, ea: f64) -> PyResult<StateTuple> {
    let (s, o) = Cable::new(l0, weight, ea)
        .and_then(|c| State::new(fx, fz, &c))
        .and_then(|s| s.outputs().map(|o| (s, o)))
        .map_err(CoreError)?;
    let (e, c, d) = (o.endpoint, o.flexibility, o.dendpoint_dl0);
    Ok((
        e[0],
        e[1],
        c[(0, 0)],
        c[(0, 1)],
        c[(1, 0)],
        c[(1, 1)],
        d[0],
        d[1],
        s.tau_b,
        s.tau_a,
        o.strained_length,
    ))
}

/// One cable solved between two points: its world stiffness (9, row-major) and the force at
/// the attachment (3), as one item of `catenary_spatial_batch`; raises on failure.
#[pyfunction]
pub fn catenary_spatial(
    exit_point: [f64; 3],
    attachment: [f64; 3],
    l0: f64,
    weight: f64,
    ea: f64,
) -> PyResult<[f64; 12]> {
    let (a, b) = (Vector3::from(exit_point), Vector3::from(attachment));
    let sc = Cable::new(l0, weight, ea)
        .and_then(|c| SpatialCable::solve(&a, &b, &c, &SolveOptions::default()))
        .map_err(CoreError)?;
    let k = sc.stiffness_world().map_err(CoreError)?;
    let f = sc.force_world();
    Ok([
        k[(0, 0)],
        k[(0, 1)],
        k[(0, 2)],
        k[(1, 0)],
        k[(1, 1)],
        k[(1, 2)],
        k[(2, 0)],
        k[(2, 1)],
        k[(2, 2)],
        f[0],
        f[1],
        f[2],
    ])
}

/// Inverse solve of a batch of cables (1-D float64 columns of one length).
#[pyfunction]
#[pyo3(signature = (x, z, l0, weight, ea, *, parallel=true, threads=None, max_iter=60,
                    rtol_position=1e-12, rtol_force=1e-11))]
#[allow(clippy::too_many_arguments)]
pub fn catenary_solve_batch<'py>(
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
    let [x, z, l0, weight, ea] = columns([
        ("x", &x),
        ("z", &z),
        ("l0", &l0),
        ("weight", &weight),
        ("ea", &ea),
    ])?;
    let (x, z) = (x.slice()?, z.slice()?);
    let cols = CableColumns {
        l0: l0.slice()?,
        weight: weight.slice()?,
        ea: ea.slice()?,
    };
    let opts = options(max_iter, rtol_position, rtol_force);
    let out = run(py, threads, x.len() >= LONG_CHEAP, || {
        solve_batch(x, z, cols, &opts, parallel)
    })?
    .map_err(CoreError)?;
    solve_dict(py, out)
}

/// Forward evaluation (end point, flexibility, tensions) of a batch of end forces.
#[pyfunction]
#[pyo3(signature = (fx, fz, l0, weight, ea, *, parallel=true))]
pub fn catenary_state_batch<'py>(
    py: Python<'py>,
    fx: PyReadonlyArray1<'py, f64>,
    fz: PyReadonlyArray1<'py, f64>,
    l0: PyReadonlyArray1<'py, f64>,
    weight: PyReadonlyArray1<'py, f64>,
    ea: PyReadonlyArray1<'py, f64>,
    parallel: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let [fx, fz, l0, weight, ea] = columns([
        ("fx", &fx),
        ("fz", &fz),
        ("l0", &l0),
        ("weight", &weight),
        ("ea", &ea),
    ])?;
    let (fx, fz) = (fx.slice()?, fz.slice()?);
    let cols = CableColumns {
        l0: l0.slice()?,
        weight: weight.slice()?,
        ea: ea.slice()?,
    };
    let out = run(py, None, fx.len() >= LONG_CHEAP, || {
        state_batch(fx, fz, cols, parallel)
    })?
    .map_err(CoreError)?;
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
pub fn catenary_spatial_batch<'py>(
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
    let [a, b, l0, weight, ea] = columns([
        ("exit_point", &exit_point),
        ("attachment", &attachment),
        ("l0", &l0),
        ("weight", &weight),
        ("ea", &ea),
    ])?;
    let (a, b) = (a.slice()?, b.slice()?);
    let cols = CableColumns {
        l0: l0.slice()?,
        weight: weight.slice()?,
        ea: ea.slice()?,
    };
    let opts = options(max_iter, rtol_position, rtol_force);
    let out = run(py, None, cols.l0.len() >= LONG_CHEAP, || {
        spatial_batch(a, b, cols, &opts, parallel)
    })?
    .map_err(CoreError)?;
    let d = solve_dict(py, out.solve)?;
    d.set_item("stiffness", out.stiffness.into_pyarray(py))?;
    d.set_item("force", out.force.into_pyarray(py))?;
    Ok(d)
}

/// In-plane profiles of a batch of cables: `(points (n*npts*2,), status (n,))`.
#[pyfunction]
#[pyo3(signature = (fx, fz, l0, weight, ea, npts, *, parallel=true))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
pub fn catenary_profile_batch<'py>(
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
    let [fx, fz, l0, weight, ea] = columns([
        ("fx", &fx),
        ("fz", &fz),
        ("l0", &l0),
        ("weight", &weight),
        ("ea", &ea),
    ])?;
    let (fx, fz) = (fx.slice()?, fz.slice()?);
    let cols = CableColumns {
        l0: l0.slice()?,
        weight: weight.slice()?,
        ea: ea.slice()?,
    };
    let out = run(
        py,
        None,
        fx.len().saturating_mul(npts) >= LONG_CHEAP,
        || profile_batch(fx, fz, cols, npts, parallel),
    )?
    .map_err(CoreError)?;
    Ok((out.points.into_pyarray(py), out.status.into_pyarray(py)))
}
