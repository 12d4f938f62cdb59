//! Binding of the workspace sweep (conversion only).

use crate::statics::{load_of, pose_of, PyRobot};
use crate::{run, to_pyerr};
use cdpr_core::parallel::map_indexed;
use cdpr_core::workspace::{sweep_pose, SweepOptions};
use cdpr_core::Status;
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Sweep `n` poses (`(n, 6)`): every quantity of [`sweep_pose`], per-pose status and NaN.
#[pyfunction]
#[pyo3(signature = (robot, poses, wrench, added_mass, *, stiffness=true, pose_error=true,
                    frequency=true, parallel=true, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn workspace_sweep<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    poses: PyReadonlyArray2<'py, f64>,
    wrench: PyReadonlyArray1<'py, f64>,
    added_mass: f64,
    stiffness: bool,
    pose_error: bool,
    frequency: bool,
    parallel: bool,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let r = &robot.inner;
    let load = load_of(wrench.as_slice()?, &[added_mass], 0).map_err(|e| to_pyerr(py, e))?;
    let opts = SweepOptions {
        load,
        stiffness,
        pose_error,
        frequency,
        ..SweepOptions::default()
    };
    let p = poses.as_slice()?;
    let n = p.len() / 6;
    let items = run(py, threads, || {
        map_indexed(n, parallel, |k| {
            let pose = pose_of(p, k)?;
            sweep_pose(r, &pose, &opts)
        })
    })?;
    let m = r.m();
    let nan = f64::NAN;
    let mut cols: Vec<(&str, Vec<f64>, usize)> = vec![
        ("tensions", vec![nan; n * m], m),
        ("tensions_spring", vec![nan; n * m], m),
        ("unstrained_lengths", vec![nan; n * m], m),
        ("length_difference", vec![nan; n * m], m),
        ("max_lambda2", vec![nan; n], 1),
        ("min_translational_stiffness", vec![nan; n], 1),
        ("min_translational_stiffness_spring", vec![nan; n], 1),
        ("min_rotational_stiffness", vec![nan; n], 1),
        ("min_rotational_stiffness_spring", vec![nan; n], 1),
        ("pose_error_catenary", vec![nan; n], 1),
        ("pose_error_spring", vec![nan; n], 1),
        ("rotation_error_catenary", vec![nan; n], 1),
        ("rotation_error_spring", vec![nan; n], 1),
        ("first_frequency_dsm", vec![nan; n], 1),
        ("first_frequency_spring", vec![nan; n], 1),
        ("first_frequency_sag_static", vec![nan; n], 1),
        ("cable_modes_below_first_platform_mode", vec![nan; n], 1),
        ("pose_error_status", vec![nan; n], 1),
        ("frequency_status", vec![nan; n], 1),
    ];
    let mut status = vec![Status::Ok.code(); n];
    let mut messages = vec![String::new(); n];
    let hz = 0.5 / std::f64::consts::PI;
    for (k, item) in items.into_iter().enumerate() {
        match item {
            Ok(s) => {
                let scalars = [
                    s.max_lambda2,
                    s.min_translational_stiffness[0],
                    s.min_translational_stiffness[1],
                    s.min_rotational_stiffness[0],
                    s.min_rotational_stiffness[1],
                    s.pose_error[0],
                    s.pose_error[1],
                    s.rotation_error[0],
                    s.rotation_error[1],
                    s.first_frequency[0] * hz,
                    s.first_frequency[1] * hz,
                    s.first_frequency[2] * hz,
                    if frequency && s.frequency_status == Status::Ok {
                        s.cable_modes_below_platform as f64
                    } else {
                        nan
                    },
                    s.pose_error_status.code() as f64,
                    s.frequency_status.code() as f64,
                ];
                let vectors = [
                    &s.tensions,
                    &s.tensions_spring,
                    &s.unstrained_lengths,
                    &s.length_difference,
                ];
                for (c, v) in cols.iter_mut().take(4).zip(vectors) {
                    c.1[k * m..(k + 1) * m].copy_from_slice(v);
                }
                for (c, v) in cols.iter_mut().skip(4).zip(scalars) {
                    c.1[k] = v;
                }
            }
            Err(e) => {
                status[k] = e.status().code();
                messages[k] = e.to_string();
            }
        }
    }
    let d = PyDict::new(py);
    for (name, v, _) in cols {
        d.set_item(name, v.into_pyarray(py))?;
    }
    d.set_item("status", status.into_pyarray(py))?;
    d.set_item("messages", messages)?;
    Ok(d)
}
