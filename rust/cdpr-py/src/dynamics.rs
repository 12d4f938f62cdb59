//! Binding of the robot dynamic-stiffness model (conversion only).

use crate::statics::{load_of, pose_of, PyRobot};
use crate::{run, to_pyerr};
use cdpr_core::dsm::{negative_count, platform_mass, Damping, RobotDsm};
use cdpr_core::fe_chain::FeCable;
use cdpr_core::parallel::map_indexed;
use cdpr_core::statics::{from_parts, Model};
use cdpr_core::CdprError;
use nalgebra::DMatrix;
use num_complex::Complex64;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `(Σ J0, s{K_R})` arrays of a count batch.
type CountArrays<'py> = (Bound<'py, PyArray1<i64>>, Bound<'py, PyArray1<i64>>);

/// Two float arrays of one batch.
type FloatPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// The robot DSM at one catenary statics solution, built once; optionally with FE chains.
#[pyclass(frozen, name = "DsmCore", module = "cdpr_fast._core")]
pub struct PyDsm {
    dsm: RobotDsm,
    fe: Option<Vec<FeCable>>,
}

fn check_omegas(omegas: &[f64]) -> Result<(), CdprError> {
    for &w in omegas {
        if !(w.is_finite() && w >= 0.0) {
            return Err(CdprError::invalid(
                "omega",
                w,
                "frequencies must be finite and >= 0",
            ));
        }
    }
    Ok(())
}

fn flat<T: Copy + nalgebra::Scalar>(ms: Vec<DMatrix<T>>) -> Vec<T> {
    // Row-major (n, dof, dof).
    ms.into_iter()
        .flat_map(|m| m.transpose().as_slice().to_vec())
        .collect()
}

#[pymethods]
impl PyDsm {
    #[new]
    #[pyo3(signature = (robot, pose, fx, fz, unstrained_lengths, wrench, added_mass, *,
                        elements=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        robot: &PyRobot,
        pose: PyReadonlyArray1<'_, f64>,
        fx: PyReadonlyArray1<'_, f64>,
        fz: PyReadonlyArray1<'_, f64>,
        unstrained_lengths: PyReadonlyArray1<'_, f64>,
        wrench: PyReadonlyArray1<'_, f64>,
        added_mass: f64,
        elements: Option<usize>,
    ) -> PyResult<Self> {
        let r = &robot.inner;
        let build = || -> Result<PyDsm, CdprError> {
            let p = pose_of(
                pose.as_slice()
                    .map_err(|_| CdprError::invalid("pose", f64::NAN, "not contiguous"))?,
                0,
            )?;
            let load = load_of(wrench.as_slice().unwrap_or(&[]), &[added_mass], 0)?;
            let st = from_parts(
                r,
                &p,
                fx.as_slice().unwrap_or(&[]),
                fz.as_slice().unwrap_or(&[]),
                unstrained_lengths.as_slice().unwrap_or(&[]),
                Model::Catenary,
                &load,
            )?;
            let dsm = RobotDsm::new(r, &st)?;
            let fe = match elements {
                Some(n) => Some(RobotDsm::fe_chains(r, &st, n)?),
                None => None,
            };
            Ok(PyDsm { dsm, fe })
        };
        build().map_err(|e| to_pyerr(py, e))
    }

    /// Platform degrees of freedom.
    #[getter]
    fn dof(&self) -> usize {
        self.dsm.dof()
    }

    /// Platform mass matrix about the reference point, `(dof, dof)` flat.
    fn mass_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        flat(vec![self.dsm.mass.clone()]).into_pyarray(py)
    }

    /// Per-cable chord-frame parameters.
    fn cable_parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let c = &self.dsm.cables;
        d.set_item(
            "lambda2",
            c.iter()
                .map(|k| k.lambda2)
                .collect::<Vec<_>>()
                .into_pyarray(py),
        )?;
        d.set_item(
            "tension",
            c.iter()
                .map(|k| k.tension)
                .collect::<Vec<_>>()
                .into_pyarray(py),
        )?;
        d.set_item(
            "chord",
            c.iter().map(|k| k.l).collect::<Vec<_>>().into_pyarray(py),
        )?;
        d.set_item(
            "effective_length",
            c.iter().map(|k| k.le).collect::<Vec<_>>().into_pyarray(py),
        )?;
        d.set_item(
            "axial_frequency",
            c.iter()
                .map(|k| k.axial_frequency())
                .collect::<Vec<_>>()
                .into_pyarray(py),
        )?;
        d.set_item(
            "frame",
            c.iter()
                .flat_map(|k| k.frame.transpose().as_slice().to_vec())
                .collect::<Vec<_>>()
                .into_pyarray(py),
        )?;
        Ok(d)
    }

    /// Wittrick–Williams counts at many frequencies: `(j0 (n,), s (n,))`, analytic DSM or
    /// (`fe=True`) FE chains.
    #[pyo3(signature = (omegas, *, fe=false, parallel=true))]
    fn counts<'py>(
        &self,
        py: Python<'py>,
        omegas: PyReadonlyArray1<'py, f64>,
        fe: bool,
        parallel: bool,
    ) -> PyResult<CountArrays<'py>> {
        let w = omegas.as_slice()?;
        check_omegas(w).map_err(|e| to_pyerr(py, e))?;
        let chains = self.chains(py, fe)?;
        let items = run(py, None, || {
            map_indexed(w.len(), parallel, |k| match chains {
                Some(ch) => {
                    let (m, j0) = self.dsm.fe_matrix(ch, w[k]);
                    (j0 as i64, negative_count(&m) as i64)
                }
                None => {
                    let (j0, s) = self.dsm.count(w[k]);
                    (j0 as i64, s as i64)
                }
            })
        })?;
        let (j0, s): (Vec<i64>, Vec<i64>) = items.into_iter().unzip();
        Ok((j0.into_pyarray(py), s.into_pyarray(py)))
    }

    /// Undamped (real, symmetrised) robot DSM at many frequencies, `(n, dof, dof)` flat.
    #[pyo3(signature = (omegas, *, fe=false, parallel=true))]
    fn undamped<'py>(
        &self,
        py: Python<'py>,
        omegas: PyReadonlyArray1<'py, f64>,
        fe: bool,
        parallel: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let w = omegas.as_slice()?;
        check_omegas(w).map_err(|e| to_pyerr(py, e))?;
        let chains = self.chains(py, fe)?;
        let ms = run(py, None, || {
            map_indexed(w.len(), parallel, |k| {
                let m = match chains {
                    Some(ch) => self.dsm.fe_matrix(ch, w[k]).0,
                    None => self.dsm.matrix(w[k]),
                };
                (&m + m.transpose()) * 0.5
            })
        })?;
        Ok(flat(ms).into_pyarray(py))
    }

    /// Damped (complex) robot DSM at many frequencies, `(n, dof, dof)` flat; with
    /// `inverse=True` the receptance `K_R⁻¹` instead (NaN where singular).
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
    ) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
        let w = omegas.as_slice()?;
        check_omegas(w).map_err(|e| to_pyerr(py, e))?;
        for (name, v) in [("damping", loss_factor), ("viscous", viscous)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(to_pyerr(
                    py,
                    CdprError::invalid(name, v, "must be finite and >= 0"),
                ));
            }
        }
        let damping = Damping {
            loss_factor,
            tension: damp_tension,
            viscous,
        };
        let n = self.dsm.dof();
        let ms = run(py, None, || {
            map_indexed(w.len(), parallel, |k| {
                let m = self.dsm.matrix_damped(w[k], &damping);
                if inverse {
                    m.try_inverse().unwrap_or_else(|| {
                        DMatrix::from_element(n, n, Complex64::new(f64::NAN, f64::NAN))
                    })
                } else {
                    m
                }
            })
        })?;
        Ok(flat(ms).into_pyarray(py))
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
        let w = omegas.as_slice()?;
        check_omegas(w).map_err(|e| to_pyerr(py, e))?;
        let damping = Damping {
            loss_factor,
            tension: damp_tension,
            viscous,
        };
        let items = run(py, None, || {
            map_indexed(w.len(), true, |k| self.dsm.slogdet(w[k], &damping))
        })?;
        let (a, b): (Vec<f64>, Vec<f64>) = items.into_iter().unzip();
        Ok((a.into_pyarray(py), b.into_pyarray(py)))
    }

    /// World-frame undamped 3×3 cable blocks at many frequencies, `(n, m, 3, 3)` flat.
    #[pyo3(signature = (omegas, *, fe=false))]
    fn cable_blocks<'py>(
        &self,
        py: Python<'py>,
        omegas: PyReadonlyArray1<'py, f64>,
        fe: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let w = omegas.as_slice()?;
        check_omegas(w).map_err(|e| to_pyerr(py, e))?;
        let chains = self.chains(py, fe)?;
        let mut out = Vec::with_capacity(w.len() * self.dsm.cables.len() * 9);
        for &om in w {
            for (i, c) in self.dsm.cables.iter().enumerate() {
                let b = match chains {
                    Some(ch) => ch[i].condensed(om).0,
                    None => c.world(&c.local(om)),
                };
                out.extend(b.transpose().iter().copied());
            }
        }
        Ok(out.into_pyarray(py))
    }

    /// Per-cable clamped counts J0ᵢ at many frequencies, `(n, m)` flat (analytic DSM).
    fn cable_counts<'py>(
        &self,
        py: Python<'py>,
        omegas: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<i64>>> {
        let w = omegas.as_slice()?;
        check_omegas(w).map_err(|e| to_pyerr(py, e))?;
        let out: Vec<i64> = w
            .iter()
            .flat_map(|&om| self.dsm.cables.iter().map(move |c| c.j0(om) as i64))
            .collect();
        Ok(out.into_pyarray(py))
    }
}

impl PyDsm {
    fn chains<'a>(&'a self, py: Python<'_>, fe: bool) -> PyResult<Option<&'a Vec<FeCable>>> {
        if !fe {
            return Ok(None);
        }
        match &self.fe {
            Some(ch) => Ok(Some(ch)),
            None => Err(to_pyerr(
                py,
                CdprError::invalid("elements", f64::NAN, "this DSM was built without FE chains"),
            )),
        }
    }
}

/// Platform mass matrix about the reference point at a pose, `(dof, dof)` flat.
#[pyfunction]
pub fn platform_mass_matrix<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    pose: PyReadonlyArray1<'py, f64>,
    added_mass: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = pose_of(pose.as_slice()?, 0).map_err(|e| to_pyerr(py, e))?;
    Ok(flat(vec![platform_mass(&robot.inner, &p, added_mass)]).into_pyarray(py))
}
