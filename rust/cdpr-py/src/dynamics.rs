//! Binding of the robot dynamic-stiffness model (conversion only).

use crate::arrays::{output, Input};
use crate::error::CoreError;
use crate::statics::PyStatics;
use crate::{run, LONG_CHEAP};
use cdpr_core::dsm::{CountColumns, Damping, DsmModel};
use num_complex::Complex64;
use numpy::{PyArrayDyn, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `(Σ J0, s{K_R})` arrays of a count batch.
pub(crate) type CountArrays<'py> = (Bound<'py, PyArrayDyn<i64>>, Bound<'py, PyArrayDyn<i64>>);

/// Two float arrays of one batch.
type FloatPair<'py> = (Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyArrayDyn<f64>>);

/// The two count columns as int64 arrays.
pub(crate) fn count_arrays(py: Python<'_>, counts: CountColumns) -> PyResult<CountArrays<'_>> {
    let n = counts.j0.len();
    Ok((
        output(py, counts.j0, &[n])?,
        output(py, counts.negative, &[n])?,
    ))
}

/// The robot DSM at one catenary statics state, built once; optionally with FE chains.
#[pyclass(frozen, name = "DsmCore", module = "cdpr_fast._core")]
pub struct PyDsm {
    inner: DsmModel,
}

#[pymethods]
impl PyDsm {
    #[new]
    #[pyo3(signature = (statics, *, elements=None))]
    fn new(py: Python<'_>, statics: &PyStatics, elements: Option<usize>) -> PyResult<Self> {
        let inner = py
            .detach(|| DsmModel::new(&statics.robot, &statics.statics, elements))
            .map_err(CoreError)?;
        Ok(PyDsm { inner })
    }

    /// Platform degrees of freedom.
    #[getter]
    fn dof(&self) -> usize {
        self.inner.dsm.dof()
    }

    /// Platform mass matrix about the reference point, `(dof, dof)`.
    fn mass_matrix<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.inner.dsm.dof();
        output(py, self.inner.mass_matrix(), &[n, n])
    }

    /// Per-cable chord-frame parameters.
    fn cable_parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = self.inner.cable_parameters();
        let m = c.lambda2.len();
        let d = PyDict::new(py);
        d.set_item("lambda2", output(py, c.lambda2, &[m])?)?;
        d.set_item("tension", output(py, c.tension, &[m])?)?;
        d.set_item("chord", output(py, c.chord, &[m])?)?;
        d.set_item("effective_length", output(py, c.effective_length, &[m])?)?;
        d.set_item("axial_frequency", output(py, c.axial_frequency, &[m])?)?;
        d.set_item("frame", output(py, c.frame, &[m, 3, 3])?)?;
        Ok(d)
    }

    /// Wittrick–Williams counts at many frequencies [rad/s]: `(j0 (n,), s (n,))`, analytic DSM
    /// or (`fe=True`) FE chains.
    #[pyo3(signature = (omegas, *, fe=false, parallel=true))]
    fn counts<'py>(
        &self,
        py: Python<'py>,
        omegas: PyReadonlyArray1<'py, f64>,
        fe: bool,
        parallel: bool,
    ) -> PyResult<CountArrays<'py>> {
        let w = Input::new("omegas", &omegas, &[None])?;
        let w = w.slice()?;
        let counts = run(py, None, fe || w.len() >= LONG_CHEAP, || {
            self.inner.counts(w, fe, parallel)
        })?
        .map_err(CoreError)?;
        count_arrays(py, counts)
    }

    /// Undamped (real, symmetrised) robot DSM at many frequencies, `(n, dof, dof)`.
    #[pyo3(signature = (omegas, *, fe=false, parallel=true))]
    fn undamped<'py>(
        &self,
        py: Python<'py>,
        omegas: PyReadonlyArray1<'py, f64>,
        fe: bool,
        parallel: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let w = Input::new("omegas", &omegas, &[None])?;
        let w = w.slice()?;
        let out = run(py, None, fe || w.len() >= LONG_CHEAP, || {
            self.inner.undamped(w, fe, parallel)
        })?
        .map_err(CoreError)?;
        let n = self.inner.dsm.dof();
        output(py, out, &[w.len(), n, n])
    }

    /// The `index[k]`-th smallest eigenvalue of the undamped robot DSM at `omegas[k]`, `(n,)`.
    #[pyo3(signature = (omegas, index, *, fe=false, parallel=true))]
    fn eigenvalues<'py>(
        &self,
        py: Python<'py>,
        omegas: PyReadonlyArray1<'py, f64>,
        index: PyReadonlyArray1<'py, i64>,
        fe: bool,
        parallel: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let w = Input::new("omegas", &omegas, &[None])?;
        let w = w.slice()?;
        let index = Input::new("index", &index, &[Some(w.len())])?;
        let index = index.slice()?;
        let out = run(py, None, fe || w.len() >= LONG_CHEAP, || {
            self.inner.eigenvalues(w, index, fe, parallel)
        })?
        .map_err(CoreError)?;
        output(py, out, &[w.len()])
    }

    /// Damped (complex) robot DSM at many frequencies, `(n, dof, dof)`; with `inverse=True`
    /// the receptance `K_R⁻¹` instead (NaN where singular).
    #[pyo3(signature = (omegas, *, loss_factor=0.0, damp_tension=false, viscous=0.0,
                        inverse=false, parallel=true))]
    #[allow(clippy::too_many_arguments)]
    fn damped<'py>(
        &self,
        py: Python<'py>,
        omegas: PyReadonlyArray1<'py, f64>,
        loss_factor: f64,
        damp_tension: bool,
        viscous: f64,
        inverse: bool,
        parallel: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<Complex64>>> {
        let w = Input::new("omegas", &omegas, &[None])?;
        let w = w.slice()?;
        let damping = Damping {
            loss_factor,
            tension: damp_tension,
            viscous,
        };
        let out = run(py, None, w.len() >= LONG_CHEAP, || {
            self.inner.damped(w, &damping, inverse, parallel)
        })?
        .map_err(CoreError)?;
        let n = self.inner.dsm.dof();
        output(py, out, &[w.len(), n, n])
    }

    /// `(log |det K_R|, arg det K_R)` of the damped robot DSM at many frequencies.
    #[pyo3(signature = (omegas, *, loss_factor=0.0, damp_tension=false, viscous=0.0))]
    fn slogdet<'py>(
        &self,
        py: Python<'py>,
        omegas: PyReadonlyArray1<'py, f64>,
        loss_factor: f64,
        damp_tension: bool,
        viscous: f64,
    ) -> PyResult<FloatPair<'py>> {
        let w = Input::new("omegas", &omegas, &[None])?;
        let w = w.slice()?;
        let damping = Damping {
            loss_factor,
            tension: damp_tension,
            viscous,
        };
        let (a, b) = run(py, None, w.len() >= LONG_CHEAP, || {
            self.inner.slogdet(w, &damping, true)
        })?
        .map_err(CoreError)?;
        Ok((output(py, a, &[w.len()])?, output(py, b, &[w.len()])?))
    }

    /// World-frame undamped 3×3 cable blocks at many frequencies, `(n, m, 3, 3)`.
    #[pyo3(signature = (omegas, *, fe=false))]
    fn cable_blocks<'py>(
        &self,
        py: Python<'py>,
        omegas: PyReadonlyArray1<'py, f64>,
        fe: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let w = Input::new("omegas", &omegas, &[None])?;
        let w = w.slice()?;
        let out = run(py, None, fe || w.len() >= LONG_CHEAP, || {
            self.inner.cable_blocks(w, fe)
        })?
        .map_err(CoreError)?;
        output(py, out, &[w.len(), self.inner.dsm.cables.len(), 3, 3])
    }
}
