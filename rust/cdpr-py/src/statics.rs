//! Binding of the robot description and the robot statics (conversion only).

use crate::{run, to_pyerr};
use cdpr_core::parallel::map_indexed;
use cdpr_core::robot::{Platform, Pose, Robot, RobotCable};
use cdpr_core::statics::{
    forward, from_parts, inverse, is_stable, Load, Model, Statics, StaticsOptions,
};
use cdpr_core::stiffness::{cartesian, StiffnessModel};
use cdpr_core::{CdprError, Status};
use nalgebra::{Matrix3, Vector3, Vector6};
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A validated robot, built once from the Python description and frozen.
#[pyclass(frozen, name = "RobotCore", module = "cdpr_fast._core")]
pub struct PyRobot {
    pub(crate) inner: Robot,
}

fn v3(s: &[f64], i: usize) -> Vector3<f64> {
    Vector3::new(s[3 * i], s[3 * i + 1], s[3 * i + 2])
}

#[pymethods]
impl PyRobot {
    #[new]
    #[pyo3(signature = (exit_points, attachments, linear_density, ea, tension_min, tension_max, *,
                        rigid, mass, center_of_mass, inertia, gravity))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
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
    ) -> PyResult<Self> {
        let m = linear_density.len()?;
        let a = exit_points.as_slice()?;
        let b = attachments.as_slice()?;
        let (w, e, lo, hi) = (
            linear_density.as_slice()?,
            ea.as_slice()?,
            tension_min.as_slice()?,
            tension_max.as_slice()?,
        );
        let bad_len = [
            a.len() == 3 * m,
            b.len() == 3 * m,
            e.len() == m,
            lo.len() == m,
            hi.len() == m,
        ];
        if bad_len.iter().any(|ok| !ok) {
            return Err(to_pyerr(
                py,
                CdprError::invalid("cables", m as f64, "per-cable arrays differ in length"),
            ));
        }
        let cables = (0..m)
            .map(|i| RobotCable {
                exit_point: v3(a, i),
                attachment: v3(b, i),
                density: w[i],
                weight: 0.0,
                ea: e[i],
                tension_min: lo[i],
                tension_max: hi[i],
            })
            .collect();
        let platform = Platform {
            rigid,
            mass,
            com: Vector3::from(center_of_mass),
            inertia: Matrix3::from_fn(|i, j| inertia[i][j]),
        };
        Robot::new(cables, platform, gravity)
            .map(|inner| PyRobot { inner })
            .map_err(|err| to_pyerr(py, err))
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

pub(crate) fn model_of(py: Python<'_>, name: &str) -> PyResult<Model> {
    match name {
        "catenary" => Ok(Model::Catenary),
        "spring" => Ok(Model::Spring),
        other => Err(to_pyerr(
            py,
            CdprError::invalid(
                format!("model = {other:?}"),
                f64::NAN,
                "expected 'catenary' or 'spring'",
            ),
        )),
    }
}

pub(crate) fn pose_of(p: &[f64], i: usize) -> Result<Pose, CdprError> {
    Pose::new(v3(p, 2 * i), v3(p, 2 * i + 1)).map_err(|e| match e {
        CdprError::InvalidInput {
            field,
            value,
            reason,
        } => CdprError::InvalidInput {
            field: format!("pose.{field}"),
            value,
            reason,
        },
        other => other,
    })
}

pub(crate) fn load_of(wrench: &[f64], added_mass: &[f64], i: usize) -> Result<Load, CdprError> {
    let w = Vector6::from_column_slice(&wrench[6 * i..6 * i + 6]);
    for k in 0..6 {
        cdpr_core::error::check_finite("wrench", w[k])?;
    }
    cdpr_core::error::check_non_negative("added_mass", added_mass[i])?;
    Ok(Load {
        wrench: w,
        added_mass: added_mass[i],
    })
}

fn options(max_iter: u32, rtol: f64) -> StaticsOptions {
    StaticsOptions {
        max_iter,
        rtol,
        ..StaticsOptions::default()
    }
}

/// Columns of a batch of statics results (NaN and a status for failed items).
fn columns<'py>(
    py: Python<'py>,
    robot: &Robot,
    items: Vec<Result<(Statics, bool), CdprError>>,
) -> PyResult<Bound<'py, PyDict>> {
    let n = items.len();
    let m = robot.m();
    let nan = f64::NAN;
    let mut pose = vec![nan; 6 * n];
    let (mut fx, mut fz, mut l0) = (vec![nan; n * m], vec![nan; n * m], vec![nan; n * m]);
    let (mut tb, mut ta) = (vec![nan; n * m], vec![nan; n * m]);
    let mut force = vec![nan; 3 * n * m];
    let mut at_min = vec![false; n * m];
    let mut at_max = vec![false; n * m];
    let mut slack = vec![false; n * m];
    let mut residual = vec![nan; n];
    let mut iterations = vec![0i32; n];
    let mut stable = vec![false; n];
    let mut status = vec![Status::Ok.code(); n];
    let mut messages: Vec<String> = vec![String::new(); n];
    for (k, item) in items.into_iter().enumerate() {
        match item {
            Ok((st, stab)) => {
                let p = st.pose.position;
                let r = st.pose.rotation_vector();
                pose[6 * k..6 * k + 6].copy_from_slice(&[p[0], p[1], p[2], r[0], r[1], r[2]]);
                for (i, c) in st.cables.iter().enumerate() {
                    let j = k * m + i;
                    fx[j] = c.fx;
                    fz[j] = c.fz;
                    l0[j] = c.l0;
                    tb[j] = c.tension_platform;
                    ta[j] = c.tension_exit;
                    let f = c.force_on_platform();
                    force[3 * j..3 * j + 3].copy_from_slice(&[f[0], f[1], f[2]]);
                    slack[j] = c.slack;
                }
                for &i in &st.at_min {
                    at_min[k * m + i] = true;
                }
                for &i in &st.at_max {
                    at_max[k * m + i] = true;
                }
                residual[k] = st.residual;
                iterations[k] = st.iterations as i32;
                stable[k] = stab;
            }
            Err(e) => {
                status[k] = e.status().code();
                if let CdprError::NotConverged {
                    iterations: it,
                    residual: res,
                    ..
                } = &e
                {
                    iterations[k] = *it as i32;
                    residual[k] = *res;
                }
                messages[k] = e.to_string();
            }
        }
    }
    let d = PyDict::new(py);
    d.set_item("pose", pose.into_pyarray(py))?;
    d.set_item("fx", fx.into_pyarray(py))?;
    d.set_item("fz", fz.into_pyarray(py))?;
    d.set_item("unstrained_lengths", l0.into_pyarray(py))?;
    d.set_item("tensions", tb.into_pyarray(py))?;
    d.set_item("tensions_exit", ta.into_pyarray(py))?;
    d.set_item("forces", force.into_pyarray(py))?;
    d.set_item("at_min", at_min.into_pyarray(py))?;
    d.set_item("at_max", at_max.into_pyarray(py))?;
    d.set_item("slack", slack.into_pyarray(py))?;
    d.set_item("residual", residual.into_pyarray(py))?;
    d.set_item("iterations", iterations.into_pyarray(py))?;
    d.set_item("stable", stable.into_pyarray(py))?;
    d.set_item("status", status.into_pyarray(py))?;
    d.set_item("messages", messages)?;
    Ok(d)
}

fn raise_first(py: Python<'_>, items: &[Result<(Statics, bool), CdprError>]) -> PyResult<()> {
    if let Some(Err(e)) = items.first() {
        return Err(to_pyerr(py, e.clone()));
    }
    Ok(())
}

/// Inverse statics of `n` poses (`(n, 6)` position + rotation vector), wrenches `(n, 6)` and
/// added masses `(n,)`. With `raise_errors`, the first item's error is raised instead.
#[pyfunction]
#[pyo3(signature = (robot, poses, wrench, added_mass, *, model, parallel=true, threads=None,
                    raise_errors=false, max_iter=100, rtol=1e-12))]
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
    raise_errors: bool,
    max_iter: u32,
    rtol: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let mdl = model_of(py, model)?;
    let p = poses.as_slice()?;
    let (w, am) = (wrench.as_slice()?, added_mass.as_slice()?);
    let n = p.len() / 6;
    let r = &robot.inner;
    let opts = options(max_iter, rtol);
    let items = run(py, threads, || {
        map_indexed(n, parallel, |k| {
            let pose = pose_of(p, k)?;
            let load = load_of(w, am, k)?;
            let st = inverse(r, &pose, mdl, &load, &opts)?;
            let stab = is_stable(r, &st).unwrap_or(false);
            Ok((st, stab))
        })
    })?;
    if raise_errors {
        raise_first(py, &items)?;
    }
    columns(py, r, items)
}

/// Forward statics for unstrained lengths `(m,)` under `n` loads (wrenches `(n, 6)`, added
/// masses `(n,)`), each from the `initial` pose `(6,)`.
#[pyfunction]
#[pyo3(signature = (robot, unstrained_lengths, wrench, added_mass, initial, *, model,
                    parallel=true, threads=None, raise_errors=false, max_iter=100, rtol=1e-12))]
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
    raise_errors: bool,
    max_iter: u32,
    rtol: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let mdl = model_of(py, model)?;
    let l0 = unstrained_lengths.as_slice()?;
    let (w, am) = (wrench.as_slice()?, added_mass.as_slice()?);
    let init = pose_of(initial.as_slice()?, 0).map_err(|e| to_pyerr(py, e.in_field("initial_")))?;
    let n = am.len();
    let r = &robot.inner;
    let opts = options(max_iter, rtol);
    let items = run(py, threads, || {
        map_indexed(n, parallel, |k| {
            let load = load_of(w, am, k)?;
            let st = forward(r, l0, mdl, &load, &init, &opts)?;
            let stab = is_stable(r, &st)?;
            Ok((st, stab))
        })
    })?;
    if raise_errors {
        raise_first(py, &items)?;
    }
    columns(py, r, items)
}

/// Cartesian stiffness (`(dof, dof)`, row-major flat) of a stored statics result.
#[pyfunction]
#[pyo3(signature = (robot, pose, fx, fz, unstrained_lengths, wrench, added_mass, *,
                    statics_model, model))]
#[allow(clippy::too_many_arguments)]
pub fn stiffness_matrix<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    pose: PyReadonlyArray1<'py, f64>,
    fx: PyReadonlyArray1<'py, f64>,
    fz: PyReadonlyArray1<'py, f64>,
    unstrained_lengths: PyReadonlyArray1<'py, f64>,
    wrench: PyReadonlyArray1<'py, f64>,
    added_mass: f64,
    statics_model: &str,
    model: &str,
) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
    let smodel = model_of(py, statics_model)?;
    let kmodel = match model {
        "catenary" => StiffnessModel::Catenary,
        "spring" => StiffnessModel::Spring,
        "spring-geometric" => StiffnessModel::SpringGeometric,
        other => {
            return Err(to_pyerr(
                py,
                CdprError::invalid(
                    format!("model = {other:?}"),
                    f64::NAN,
                    "expected 'catenary', 'spring' or 'spring-geometric'",
                ),
            ))
        }
    };
    if kmodel == StiffnessModel::Catenary && smodel != Model::Catenary {
        return Err(to_pyerr(
            py,
            CdprError::invalid(
                "model = 'catenary'",
                f64::NAN,
                "the catenary stiffness needs a catenary statics result",
            ),
        ));
    }
    let r = &robot.inner;
    let p = pose_of(pose.as_slice()?, 0).map_err(|e| to_pyerr(py, e))?;
    let load = load_of(wrench.as_slice()?, &[added_mass], 0).map_err(|e| to_pyerr(py, e))?;
    let st = from_parts(
        r,
        &p,
        fx.as_slice()?,
        fz.as_slice()?,
        unstrained_lengths.as_slice()?,
        smodel,
        &load,
    )
    .map_err(|e| to_pyerr(py, e))?;
    let k = cartesian(r, &st, kmodel).map_err(|e| to_pyerr(py, e))?;
    Ok(k.transpose().as_slice().to_vec().into_pyarray(py))
}
