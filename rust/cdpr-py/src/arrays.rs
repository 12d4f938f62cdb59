//! Shape-checked views of numpy inputs and shaped numpy outputs (no physics, no item loops).
//!
//! Inputs are borrowed (`as_array`, zero copy for C-contiguous arrays; a non-contiguous view is
//! laid out once in standard order), their shapes checked against what the core expects, and
//! a wrong shape is an `InvalidInputError` naming the argument. Outputs move the core's `Vec`s
//! into numpy arrays (zero copy) and reshape them (a view).

use crate::error::to_pyerr;
use cdpr_core::CdprError;
use numpy::ndarray::{CowArray, Dimension};
use numpy::{Element, IntoPyArray, PyArrayDyn, PyArrayMethods, PyReadonlyArray};
use pyo3::prelude::*;

/// A numeric input (float64 or int64) in standard (C) layout, its shape checked:
/// `expect[k] = None` accepts any length on axis k.
pub struct Input<'a, T: Element, D: Dimension> {
    name: &'static str,
    data: CowArray<'a, T, D>,
}

impl<'a, T: Element + Clone, D: Dimension> Input<'a, T, D> {
    /// Borrow `array` as argument `name`, checking its shape.
    pub fn new(
        name: &'static str,
        array: &'a PyReadonlyArray<'_, T, D>,
        expect: &[Option<usize>],
    ) -> PyResult<Self> {
        let view = array.as_array();
        let shape = view.shape();
        let ok = shape.len() == expect.len()
            && shape
                .iter()
                .zip(expect)
                .all(|(s, e)| e.is_none_or(|e| e == *s));
        if !ok {
            let want: Vec<String> = expect
                .iter()
                .map(|e| e.map_or("n".to_string(), |v| v.to_string()))
                .collect();
            return Err(to_pyerr(CdprError::invalid(
                name,
                f64::NAN,
                format!("expected shape ({}), got {shape:?}", want.join(", ")),
            )));
        }
        let data = if view.is_standard_layout() {
            CowArray::from(view)
        } else {
            CowArray::from(view.as_standard_layout().into_owned())
        };
        Ok(Input { name, data })
    }

    /// The numbers in row-major order.
    pub fn slice(&self) -> PyResult<&[T]> {
        self.data.as_slice().ok_or_else(|| {
            to_pyerr(CdprError::invalid(
                self.name,
                f64::NAN,
                "could not lay the array out contiguously",
            ))
        })
    }

    /// Length of axis 0.
    pub fn len(&self) -> usize {
        self.data.shape().first().copied().unwrap_or(0)
    }
}

/// Move `values` into a numpy array of `shape` (row-major).
pub fn output<'py, T: Element>(
    py: Python<'py>,
    values: Vec<T>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyArrayDyn<T>>> {
    values.into_pyarray(py).reshape(shape)
}
