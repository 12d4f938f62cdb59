//! Binding of the workspace sweep (conversion only).

use crate::arrays::{output, Input};
use crate::dynamics::{count_arrays, CountArrays};
use crate::error::CoreError;
use crate::statics::PyRobot;
use crate::{run, LONG_CHEAP};
use cdpr_core::state::Load;
use cdpr_core::workspace::{sweep, Sweep, SweepOptions};
use nalgebra::Vector6;
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A finished sweep, kept on the Rust side: its columns, and each pose's DSM for the search of
/// the first DSM frequency.
#[pyclass(frozen, name = "SweepCore", module = "cdpr_fast._core")]
pub struct PySweep {
    inner: Sweep,
}

#[pymethods]
impl PySweep {
    /// The per-pose quantities as a dict of shaped numpy arrays (frequencies in rad/s).
    fn columns<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = self.inner.columns.clone();
        let (n, m) = (c.n, c.m);
        let d = PyDict::new(py);
        for (name, v) in [
            ("tensions", c.tensions),
            ("tensions_spring", c.tensions_spring),
            ("unstrained_lengths", c.unstrained_lengths),
            ("length_difference", c.length_difference),
        ] {
            d.set_item(name, output(py, v, &[n, m])?)?;
        }
        for (name, v) in [
            ("max_lambda2", c.max_lambda2),
            ("min_translational_stiffness", c.min_translational_stiffness),
            (
                "min_translational_stiffness_spring",
                c.min_translational_stiffness_spring,
            ),
            ("min_rotational_stiffness", c.min_rotational_stiffness),
            (
                "min_rotational_stiffness_spring",
                c.min_rotational_stiffness_spring,
            ),
            ("pose_error_catenary", c.pose_error_catenary),
            ("pose_error_spring", c.pose_error_spring),
            ("rotation_error_catenary", c.rotation_error_catenary),
            ("rotation_error_spring", c.rotation_error_spring),
            ("first_omega_spring", c.first_omega_spring),
            ("first_omega_sag_static", c.first_omega_sag_static),
            (
                "cable_modes_below_sag_static",
                c.cable_modes_below_sag_static,
            ),
        ] {
            d.set_item(name, output(py, v, &[n])?)?;
        }
        for (name, v) in [
            ("pose_error_status", c.pose_error_status),
            ("frequency_status", c.frequency_status),
            ("status", c.status),
        ] {
            d.set_item(name, output(py, v, &[n])?)?;
        }
        d.set_item("messages", c.messages)?;
        Ok(d)
    }

    /// Wittrick–Williams counts of pose `items[k]` at `omegas[k]` [rad/s]: `(j0, s)`.
    #[pyo3(signature = (items, omegas, *, parallel=true))]
    fn counts<'py>(
        &self,
        py: Python<'py>,
        items: PyReadonlyArray1<'py, i64>,
        omegas: PyReadonlyArray1<'py, f64>,
        parallel: bool,
    ) -> PyResult<CountArrays<'py>> {
        let items = Input::new("items", &items, &[None])?;
        let items = items.slice()?;
        let w = Input::new("omegas", &omegas, &[Some(items.len())])?;
        let w = w.slice()?;
        let counts = run(py, None, items.len() >= LONG_CHEAP, || {
            self.inner.counts(items, w, parallel)
        })?
        .map_err(CoreError)?;
        count_arrays(py, counts)
    }
}

/// Sweep `n` poses (`(n, 6)`) with one working load: a [`PySweep`].
#[pyfunction]
#[pyo3(signature = (robot, poses, wrench, added_mass, *, stiffness=true, pose_error=true,
                    frequency=true, parallel=true, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn workspace_sweep(
    py: Python<'_>,
    robot: &PyRobot,
    poses: PyReadonlyArray2<'_, f64>,
    wrench: PyReadonlyArray1<'_, f64>,
    added_mass: f64,
    stiffness: bool,
    pose_error: bool,
    frequency: bool,
    parallel: bool,
    threads: Option<usize>,
) -> PyResult<PySweep> {
    let r = &robot.inner;
    let w = Input::new("wrench", &wrench, &[Some(6)])?;
    let load = Load::new(Vector6::from_column_slice(w.slice()?), added_mass).map_err(CoreError)?;
    let opts = SweepOptions {
        load,
        stiffness,
        pose_error,
        frequency,
        ..SweepOptions::default()
    };
    let p = Input::new("poses", &poses, &[None, Some(6)])?;
    let p = p.slice()?;
    let inner = run(py, threads, true, || sweep(r, p, &opts, parallel))?.map_err(CoreError)?;
    Ok(PySweep { inner })
}
