//! Binding of the robot description and the robot statics (conversion only).

use crate::arrays::{output, Input};
use crate::error::CoreError;
use crate::{run, LONG_STATICS};
use cdpr_core::batch::{
    forward_batch, forward_each, inextensible_knees, inverse_batch, inverse_path, StaticsColumns,
};
use cdpr_core::robot::{Platform, Pose, Robot};
use cdpr_core::state::{Load, Model, Statics};
use cdpr_core::statics::{forward, inverse, is_stable, StaticsOptions};
use cdpr_core::stiffness::{cartesian, StiffnessModel};
use cdpr_core::CdprError;
use nalgebra::{Matrix3, Vector3, Vector6};
use numpy::{PyArrayDyn, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

/// A validated robot, built once from the Python description and frozen.
#[pyclass(frozen, name = "RobotCore", module = "cdpr_fast._core")]
pub struct PyRobot {
    pub(crate) inner: Arc<Robot>,
}

#[pymethods]
impl PyRobot {
    #[new]
    #[pyo3(signature = (exit_points, attachments, linear_density, ea, tension_min, tension_max, *,
                        rigid, mass, center_of_mass, inertia, gravity, cable_names))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        exit_points: PyReadonlyArray2<'_, f64>,
        attachments: PyReadonlyArray2<'_, f64>,
        linear_density: PyReadonlyArray1<'_, f64>,
        ea: PyReadonlyArray1<'_, f64>,
        tension_min: PyReadonlyArray1<'_, f64>,
        tension_max: PyReadonlyArray1<'_, f64>,
        rigid: bool,
        mass: f64,
        center_of_mass: [f64; 3],
        inertia: [[f64; 3]; 3],
        gravity: f64,
        cable_names: Vec<String>,
    ) -> PyResult<Self> {
        let m = Some(linear_density.len()?);
        let a = Input::new("exit_points", &exit_points, &[m, Some(3)])?;
        let b = Input::new("attachments", &attachments, &[m, Some(3)])?;
        let w = Input::new("linear_density", &linear_density, &[m])?;
        let e = Input::new("ea", &ea, &[m])?;
        let lo = Input::new("tension_min", &tension_min, &[m])?;
        let hi = Input::new("tension_max", &tension_max, &[m])?;
        let (a, b, w, e, lo, hi) = (
            a.slice()?,
            b.slice()?,
            w.slice()?,
            e.slice()?,
            lo.slice()?,
            hi.slice()?,
        );
        let platform = Platform {
            rigid,
            mass,
            com: Vector3::from(center_of_mass),
            inertia: Matrix3::from_fn(|i, j| inertia[i][j]),
        };
        let robot = Robot::from_columns(a, b, w, e, lo, hi, platform, gravity)
            .and_then(|r| r.with_names(cable_names))
            .map_err(CoreError)?;
        Ok(PyRobot {
            inner: Arc::new(robot),
        })
    }

    /// Number of cables.
    #[getter]
    fn m(&self) -> usize {
        self.inner.m()
    }

    /// Platform degrees of freedom (6 or 3).
    #[getter]
    fn dof(&self) -> usize {
        self.inner.dof()
    }

    /// Length scale used to normalise moments [m].
    #[getter]
    fn length_scale(&self) -> f64 {
        self.inner.length_scale()
    }
}

/// One solved statics state, kept on the Rust side: stiffness, mass matrix and DSM start from
/// it without rebuilding anything.
#[pyclass(frozen, name = "StaticsCore", module = "cdpr_fast._core")]
pub struct PyStatics {
    pub(crate) robot: Arc<Robot>,
    pub(crate) statics: Statics,
    stable: bool,
}

fn options(max_iter: u32, rtol: f64) -> StaticsOptions {
    StaticsOptions {
        max_iter,
        rtol,
        ..StaticsOptions::default()
    }
}

fn parse<T: std::str::FromStr<Err = CdprError>>(name: &str) -> PyResult<T> {
    name.parse::<T>().map_err(|e| CoreError(e).into())
}

/// The columns of a statics batch as a dict of shaped numpy arrays.
fn columns_dict(py: Python<'_>, c: StaticsColumns) -> PyResult<Bound<'_, PyDict>> {
    let (n, m) = (c.n, c.m);
    let d = PyDict::new(py);
    d.set_item("pose", output(py, c.pose, &[n, 6])?)?;
    d.set_item("fx", output(py, c.fx, &[n, m])?)?;
    d.set_item("fz", output(py, c.fz, &[n, m])?)?;
    d.set_item(
        "unstrained_lengths",
        output(py, c.unstrained_lengths, &[n, m])?,
    )?;
    d.set_item("tensions", output(py, c.tensions, &[n, m])?)?;
    d.set_item("tensions_exit", output(py, c.tensions_exit, &[n, m])?)?;
    d.set_item("forces", output(py, c.forces, &[n, m, 3])?)?;
    d.set_item("at_min", output(py, c.at_min, &[n, m])?)?;
    d.set_item("at_max", output(py, c.at_max, &[n, m])?)?;
    d.set_item("slack", output(py, c.slack, &[n, m])?)?;
    d.set_item("residual", output(py, c.residual, &[n])?)?;
    d.set_item("iterations", output(py, c.iterations, &[n])?)?;
    d.set_item("stable", output(py, c.stable, &[n])?)?;
    d.set_item("status", output(py, c.status, &[n])?)?;
    d.set_item("messages", c.messages)?;
    d.set_item("error_cables", c.error_cables)?;
    Ok(d)
}

#[pymethods]
impl PyStatics {
    /// The state as statics columns of one item.
    fn columns<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let item = Ok((self.statics.clone(), self.stable));
        columns_dict(py, StaticsColumns::pack(self.robot.m(), &[item]))
    }

    /// Cable model of the state (`"catenary"` or `"spring"`).
    #[getter]
    fn model(&self) -> &'static str {
        match self.statics.model {
            Model::Catenary => "catenary",
            Model::Spring => "spring",
        }
    }

    /// Cartesian stiffness `(dof, dof)` of `model` at this state.
    fn stiffness<'py>(
        &self,
        py: Python<'py>,
        model: &str,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let kmodel: StiffnessModel = parse(model)?;
        let k = cartesian(&self.robot, &self.statics, kmodel).map_err(CoreError)?;
        let n = k.nrows();
        output(py, k.transpose().as_slice().to_vec(), &[n, n])
    }

    /// Platform mass matrix about the reference point `(dof, dof)` (with the added mass).
    fn mass_matrix<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let m = cdpr_core::platform::platform_mass(
            &self.robot,
            &self.statics.pose,
            self.statics.load.added_mass,
        );
        let n = m.nrows();
        output(py, m.transpose().as_slice().to_vec(), &[n, n])
    }
}

/// Inverse statics of `n` poses (`(n, 6)`), wrenches `(n, 6)` and added masses `(n,)`: statics
/// columns with a per-item status; with `warm`, the poses are a path, each solved from the one
/// before it.
#[pyfunction]
#[pyo3(signature = (robot, poses, wrench, added_mass, *, model, parallel=true, threads=None,
                    max_iter=100, rtol=1e-12, warm=false))]
#[allow(clippy::too_many_arguments)]
pub fn inverse_statics<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    poses: PyReadonlyArray2<'py, f64>,
    wrench: PyReadonlyArray2<'py, f64>,
    added_mass: PyReadonlyArray1<'py, f64>,
    model: &str,
    parallel: bool,
    threads: Option<usize>,
    max_iter: u32,
    rtol: f64,
    warm: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let mdl: Model = parse(model)?;
    let p = Input::new("poses", &poses, &[None, Some(6)])?;
    let w = Input::new("wrench", &wrench, &[Some(p.len()), Some(6)])?;
    let am = Input::new("added_mass", &added_mass, &[Some(p.len())])?;
    let (p, w, am) = (p.slice()?, w.slice()?, am.slice()?);
    let r = &robot.inner;
    let opts = options(max_iter, rtol);
    let solve = if warm { inverse_path } else { inverse_batch };
    let items = run(py, threads, p.len() / 6 >= LONG_STATICS, || {
        solve(r, p, w, am, mdl, &opts, parallel)
    })?
    .map_err(CoreError)?;
    columns_dict(py, StaticsColumns::pack(r.m(), &items))
}

fn one_pose(name: &str, values: &PyReadonlyArray1<'_, f64>) -> PyResult<Pose> {
    let v = Input::new("pose", values, &[Some(6)])?;
    Ok(Pose::from_slice(name, v.slice()?).map_err(CoreError)?)
}

fn one_load(wrench: &PyReadonlyArray1<'_, f64>, added_mass: f64) -> PyResult<Load> {
    let w = Input::new("wrench", wrench, &[Some(6)])?;
    Ok(Load::new(Vector6::from_column_slice(w.slice()?), added_mass).map_err(CoreError)?)
}

/// Inverse statics of one pose `(6,)` under a wrench `(6,)` and an added mass; raises on
/// failure.
#[pyfunction]
#[pyo3(signature = (robot, pose, wrench, added_mass, *, model, max_iter=100, rtol=1e-12))]
#[allow(clippy::too_many_arguments)]
pub fn inverse_statics_one(
    py: Python<'_>,
    robot: &PyRobot,
    pose: PyReadonlyArray1<'_, f64>,
    wrench: PyReadonlyArray1<'_, f64>,
    added_mass: f64,
    model: &str,
    max_iter: u32,
    rtol: f64,
) -> PyResult<PyStatics> {
    let mdl: Model = parse(model)?;
    let p = one_pose("pose", &pose)?;
    let load = one_load(&wrench, added_mass)?;
    let r = Arc::clone(&robot.inner);
    let opts = options(max_iter, rtol);
    let (statics, stable) = py
        .detach(|| {
            inverse(&r, &p, mdl, &load, &opts).map(|st| {
                let stable = is_stable(&r, &st).unwrap_or(false);
                (st, stable)
            })
        })
        .map_err(CoreError)?;
    Ok(PyStatics {
        robot: r,
        statics,
        stable,
    })
}

/// Forward statics for unstrained lengths `(m,)` under `n` loads (wrenches `(n, 6)`, added
/// masses `(n,)`), each from the `initial` pose `(6,)`: statics columns with per-item status.
#[pyfunction]
#[pyo3(signature = (robot, unstrained_lengths, wrench, added_mass, initial, *, model,
                    parallel=true, threads=None, max_iter=100, rtol=1e-12))]
#[allow(clippy::too_many_arguments)]
pub fn forward_statics<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    unstrained_lengths: PyReadonlyArray1<'py, f64>,
    wrench: PyReadonlyArray2<'py, f64>,
    added_mass: PyReadonlyArray1<'py, f64>,
    initial: PyReadonlyArray1<'py, f64>,
    model: &str,
    parallel: bool,
    threads: Option<usize>,
    max_iter: u32,
    rtol: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let mdl: Model = parse(model)?;
    let r = &robot.inner;
    let l0 = Input::new("unstrained_lengths", &unstrained_lengths, &[Some(r.m())])?;
    let w = Input::new("wrench", &wrench, &[None, Some(6)])?;
    let am = Input::new("added_mass", &added_mass, &[Some(w.len())])?;
    let init = one_pose("initial_pose", &initial)?;
    let (l0, w, am) = (l0.slice()?, w.slice()?, am.slice()?);
    let opts = options(max_iter, rtol);
    let items = run(py, threads, w.len() / 6 >= LONG_STATICS, || {
        forward_batch(r, l0, w, am, &init, mdl, &opts, parallel)
    })?
    .map_err(CoreError)?;
    columns_dict(py, StaticsColumns::pack(r.m(), &items))
}

/// Forward statics of unstrained lengths `(m,)` under one load from `initial` `(6,)`; raises on
/// failure.
#[pyfunction]
#[pyo3(signature = (robot, unstrained_lengths, wrench, added_mass, initial, *, model,
                    max_iter=100, rtol=1e-12))]
#[allow(clippy::too_many_arguments)]
pub fn forward_statics_one(
    py: Python<'_>,
    robot: &PyRobot,
    unstrained_lengths: PyReadonlyArray1<'_, f64>,
    wrench: PyReadonlyArray1<'_, f64>,
    added_mass: f64,
    initial: PyReadonlyArray1<'_, f64>,
    model: &str,
    max_iter: u32,
    rtol: f64,
) -> PyResult<PyStatics> {
    let mdl: Model = parse(model)?;
    let r = Arc::clone(&robot.inner);
    let l0 = Input::new("unstrained_lengths", &unstrained_lengths, &[Some(r.m())])?;
    let l0 = l0.slice()?;
    let init = one_pose("initial_pose", &initial)?;
    let load = one_load(&wrench, added_mass)?;
    let opts = options(max_iter, rtol);
    let (statics, stable) = py
        .detach(|| {
            forward(&r, l0, mdl, &load, &init, &opts)
                .and_then(|st| is_stable(&r, &st).map(|stable| (st, stable)))
        })
        .map_err(CoreError)?;
    Ok(PyStatics {
        robot: r,
        statics,
        stable,
    })
}

/// Forward statics of `n` items, each with its own unstrained lengths (`(n, m)`) from its own
/// initial pose (`(n, 6)`), under one load (wrench `(6,)`, added mass): statics columns.
#[pyfunction]
#[pyo3(signature = (robot, unstrained_lengths, initial_poses, wrench, added_mass, *, model,
                    parallel=true, threads=None, max_iter=100, rtol=1e-12))]
#[allow(clippy::too_many_arguments)]
pub fn forward_statics_each<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    unstrained_lengths: PyReadonlyArray2<'py, f64>,
    initial_poses: PyReadonlyArray2<'py, f64>,
    wrench: PyReadonlyArray1<'py, f64>,
    added_mass: f64,
    model: &str,
    parallel: bool,
    threads: Option<usize>,
    max_iter: u32,
    rtol: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let mdl: Model = parse(model)?;
    let r = &robot.inner;
    let init = Input::new("initial_poses", &initial_poses, &[None, Some(6)])?;
    let l0 = Input::new(
        "unstrained_lengths",
        &unstrained_lengths,
        &[Some(init.len()), Some(r.m())],
    )?;
    let load = one_load(&wrench, added_mass)?;
    let (l0, init) = (l0.slice()?, init.slice()?);
    let opts = options(max_iter, rtol);
    let items = run(py, threads, init.len() / 6 >= LONG_STATICS, || {
        forward_each(r, l0, init, &load, mdl, &opts, parallel)
    })?
    .map_err(CoreError)?;
    columns_dict(py, StaticsColumns::pack(r.m(), &items))
}

/// Lowest tension at B of inextensible catenaries through spans `x` (horizontal, m), `z` (B above
/// A, m) of weights `weight` (N/m), all `(n,)`: `(n,)` [N].
#[pyfunction]
pub fn inextensible_knee<'py>(
    py: Python<'py>,
    x: PyReadonlyArray1<'py, f64>,
    z: PyReadonlyArray1<'py, f64>,
    weight: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = Input::new("x", &x, &[None])?;
    let z = Input::new("z", &z, &[Some(x.len())])?;
    let w = Input::new("weight", &weight, &[Some(x.len())])?;
    let out = inextensible_knees(x.slice()?, z.slice()?, w.slice()?).map_err(CoreError)?;
    output(py, out, &[x.len()])
}
