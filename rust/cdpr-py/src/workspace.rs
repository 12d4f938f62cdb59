//! Binding of the workspace sweep (conversion only).

use crate::arrays::{output, Input};
use crate::dynamics::{count_arrays, CountArrays};
use crate::error::CoreError;
use crate::statics::PyRobot;
use crate::{run, LONG_CHEAP};
use cdpr_core::state::Load;
use cdpr_core::workspace::{sweep, Sweep, SweepOptions};
use nalgebra::Vector6;
use numpy::{PyArrayDyn, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Two arrays returned together.
type ArrayPair<'py> = (Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyArrayDyn<f64>>);

/// A finished sweep, kept on the Rust side: its columns, and each pose's DSM for the search of
/// the first DSM frequency.
#[pyclass(frozen, name = "SweepCore", module = "cdpr_fast._core")]
pub struct PySweep {
    inner: Sweep,
}

/// Run `f` on the pose indices and frequencies of a per-item call (shape-checked views; the
/// GIL released, and Ctrl-C polled for long batches).
fn per_item<T: Send>(
    py: Python<'_>,
    items: &PyReadonlyArray1<'_, i64>,
    omegas: &PyReadonlyArray1<'_, f64>,
    f: impl FnOnce(&[i64], &[f64]) -> Result<T, cdpr_core::error::CdprError> + Send,
) -> PyResult<(T, usize)> {
    let items = Input::new("items", items, &[None])?;
    let items = items.slice()?;
    let w = Input::new("omegas", omegas, &[Some(items.len())])?;
    let w = w.slice()?;
    let out = run(py, None, items.len() >= LONG_CHEAP, || f(items, w))?.map_err(CoreError)?;
    Ok((out, items.len()))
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
        let (counts, _) = per_item(py, &items, &omegas, |i, w| {
            self.inner.counts(i, w, parallel)
        })?;
        count_arrays(py, counts)
    }

    /// Undamped robot DSM (symmetrised) of pose `items[k]` at `omegas[k]`, `(k, dof, dof)`.
    #[pyo3(signature = (items, omegas, *, parallel=true))]
    fn undamped<'py>(
        &self,
        py: Python<'py>,
        items: PyReadonlyArray1<'py, i64>,
        omegas: PyReadonlyArray1<'py, f64>,
        parallel: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let (out, n) = per_item(py, &items, &omegas, |i, w| {
            self.inner.undamped(i, w, parallel)
        })?;
        let (dof, _) = self.inner.dimensions();
        output(py, out, &[n, dof, dof])
    }

    /// The `index[k]`-th smallest eigenvalue of the undamped robot DSM of pose `items[k]` at
    /// `omegas[k]`, `(k,)`.
    #[pyo3(signature = (items, omegas, index, *, parallel=true))]
    fn eigenvalues<'py>(
        &self,
        py: Python<'py>,
        items: PyReadonlyArray1<'py, i64>,
        omegas: PyReadonlyArray1<'py, f64>,
        index: PyReadonlyArray1<'py, i64>,
        parallel: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let index = Input::new("index", &index, &[None])?;
        let index = index.slice()?;
        let (out, n) = per_item(py, &items, &omegas, |i, w| {
            self.inner.eigenvalues(i, w, index, parallel)
        })?;
        output(py, out, &[n])
    }

    /// World-frame cable blocks of pose `items[k]` at `omegas[k]`, `(k, m, 3, 3)`.
    #[pyo3(signature = (items, omegas, *, parallel=true))]
    fn cable_blocks<'py>(
        &self,
        py: Python<'py>,
        items: PyReadonlyArray1<'py, i64>,
        omegas: PyReadonlyArray1<'py, f64>,
        parallel: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let (out, n) = per_item(py, &items, &omegas, |i, w| {
            self.inner.cable_blocks(i, w, parallel)
        })?;
        let (_, m) = self.inner.dimensions();
        output(py, out, &[n, m, 3, 3])
    }

    /// Platform mass matrices `(k, dof, dof)` and cable lever arms `(k, m, 3)` [m] of the poses.
    fn platform<'py>(
        &self,
        py: Python<'py>,
        items: PyReadonlyArray1<'py, i64>,
    ) -> PyResult<ArrayPair<'py>> {
        let items = Input::new("items", &items, &[None])?;
        let items = items.slice()?;
        let (mass, levers) = self.inner.platform(items).map_err(CoreError)?;
        let (dof, m) = self.inner.dimensions();
        Ok((
            output(py, mass, &[items.len(), dof, dof])?,
            output(py, levers, &[items.len(), m, 3])?,
        ))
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
