//! The one mapping of core errors to the Python exception classes of `cdpr_fast.errors`.
//!
//! The classes are defined in Python (each also inherits from the builtin a user would catch,
//! e.g. `InvalidInputError(CdprError, ValueError)`) and imported once, lazily, by
//! `import_exception!`. Everything the core knows about an error travels as data on the
//! exception: `field` and `value` (bad input), `iterations` and `residual` (no convergence),
//! `cables` (indices of the cables concerned) on every class.

use cdpr_core::CdprError;
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

pyo3::import_exception!(cdpr_fast.errors, InvalidInputError);
pyo3::import_exception!(cdpr_fast.errors, ConvergenceError);
pyo3::import_exception!(cdpr_fast.errors, SlackCableError);
pyo3::import_exception!(cdpr_fast.errors, InfeasiblePoseError);
pyo3::import_exception!(cdpr_fast.errors, DegenerateConfigurationError);

/// A core error on its way to Python: `core_call().map_err(CoreError)?`.
pub struct CoreError(pub CdprError);

impl From<CoreError> for PyErr {
    fn from(err: CoreError) -> PyErr {
        let err = err.0;
        let msg = err.to_string();
        let exc = match &err {
            CdprError::InvalidInput { .. } => InvalidInputError::new_err(msg),
            CdprError::NotConverged { .. } => ConvergenceError::new_err(msg),
            CdprError::Slack { .. } => SlackCableError::new_err(msg),
            CdprError::Infeasible { .. } => InfeasiblePoseError::new_err(msg),
            CdprError::Degenerate { .. } => DegenerateConfigurationError::new_err(msg),
            CdprError::Interrupted => PyKeyboardInterrupt::new_err(msg),
        };
        Python::attach(|py| {
            let set = || -> PyResult<()> {
                let value = exc.value(py);
                match &err {
                    CdprError::InvalidInput {
                        field, value: v, ..
                    } => {
                        value.setattr("field", field.as_str())?;
                        value.setattr("value", *v)?;
                    }
                    CdprError::NotConverged {
                        iterations,
                        residual,
                        ..
                    } => {
                        value.setattr("iterations", *iterations)?;
                        value.setattr("residual", *residual)?;
                    }
                    _ => {}
                }
                value.setattr("cables", PyTuple::new(py, err.cables())?)?;
                Ok(())
            };
            // An exception whose attributes cannot be set (the class failed to import) is
            // replaced by that failure, which says what went wrong.
            match set() {
                Ok(()) => exc,
                Err(e) => e,
            }
        })
    }
}

/// Shorthand: a core error as a Python exception.
pub fn to_pyerr(err: CdprError) -> PyErr {
    CoreError(err).into()
}
