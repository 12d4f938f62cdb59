//! The one error type of the core and the per-item status codes of batch calls.

use std::fmt;

/// Per-item outcome of a batch call (stored as `i32` in the output arrays).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(i32)]
pub enum Status {
    /// Solved; all outputs are valid.
    Ok = 0,
    /// An input of this item is out of range (NaN, inf, non-physical); outputs are NaN.
    InvalidInput = 1,
    /// The iterative solve did not converge; outputs are NaN.
    NotConverged = 2,
    /// The cable cannot carry tension here (slack); outputs are NaN.
    Slack = 3,
    /// No admissible tension distribution exists for this pose and wrench; outputs are NaN.
    Infeasible = 4,
    /// A degenerate configuration the model cannot represent; outputs are NaN.
    Degenerate = 5,
    /// The caller interrupted the batch (Ctrl-C); no outputs.
    Interrupted = 6,
}

impl Status {
    /// The status as stored in batch output arrays.
    #[must_use]
    pub fn code(self) -> i32 {
        self as i32
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            Status::Ok => "ok",
            Status::InvalidInput => "invalid input",
            Status::NotConverged => "not converged",
            Status::Slack => "slack cable",
            Status::Infeasible => "infeasible",
            Status::Degenerate => "degenerate configuration",
            Status::Interrupted => "interrupted",
        };
        f.write_str(s)
    }
}

/// Everything that can go wrong in the core. No function of the crate panics on user input;
/// every failure is one of these.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CdprError {
    /// An input is NaN, infinite or outside its physical range.
    #[error("{field} = {value}: {reason}")]
    InvalidInput {
        /// Name of the argument or field (as the Python API spells it), e.g. `"l0"`.
        field: String,
        /// The offending value (the first offending component for vectors).
        value: f64,
        /// What was expected.
        reason: String,
    },
    /// An iterative solve stopped without meeting its tolerances.
    #[error("{what} did not converge after {iterations} iterations (residual {residual:.3e})")]
    NotConverged {
        /// Which solve.
        what: String,
        /// Iterations performed.
        iterations: u32,
        /// Last residual, in the solve's own normalised units.
        residual: f64,
    },
    /// A cable would have to push or be slack.
    #[error("slack cable: {context}")]
    Slack {
        /// What was found (which cable, which tension).
        context: String,
        /// Indices of the cables concerned (empty when not known, e.g. a lone cable).
        cables: Vec<usize>,
    },
    /// No admissible tension distribution exists.
    #[error("infeasible: {context}")]
    Infeasible {
        /// Which cables hit which bounds.
        context: String,
        /// Indices of the cables named in `context`.
        cables: Vec<usize>,
    },
    /// A configuration the model cannot represent (e.g. an exactly vertical cable folded on itself).
    #[error("degenerate configuration: {context}")]
    Degenerate {
        /// What is degenerate.
        context: String,
        /// Indices of the cables concerned (empty when not about one cable).
        cables: Vec<usize>,
    },
    /// The work was interrupted by its caller before it finished.
    #[error("interrupted")]
    Interrupted,
}

impl CdprError {
    /// Shorthand for [`CdprError::InvalidInput`].
    pub fn invalid(field: impl Into<String>, value: f64, reason: impl Into<String>) -> Self {
        CdprError::InvalidInput {
            field: field.into(),
            value,
            reason: reason.into(),
        }
    }

    /// Shorthand for [`CdprError::Slack`] (no cable index yet, see [`CdprError::in_cable`]).
    pub fn slack(context: impl Into<String>) -> Self {
        CdprError::Slack {
            context: context.into(),
            cables: Vec::new(),
        }
    }

    /// Shorthand for [`CdprError::Degenerate`] (no cable index yet).
    pub fn degenerate(context: impl Into<String>) -> Self {
        CdprError::Degenerate {
            context: context.into(),
            cables: Vec::new(),
        }
    }

    /// The cable indices this error is about (empty when none is known).
    #[must_use]
    pub fn cables(&self) -> &[usize] {
        match self {
            CdprError::Slack { cables, .. }
            | CdprError::Infeasible { cables, .. }
            | CdprError::Degenerate { cables, .. } => cables,
            CdprError::InvalidInput { .. }
            | CdprError::NotConverged { .. }
            | CdprError::Interrupted => &[],
        }
    }

    /// The same error located at cable `index`, called `label` in messages (e.g.
    /// `"cable 'NE'"`): input fields get the prefix `cables[index].`, other errors the label
    /// and the index as data.
    #[must_use]
    pub fn in_cable(self, index: usize, label: &str) -> Self {
        match self {
            CdprError::InvalidInput {
                field,
                value,
                reason,
            } => CdprError::InvalidInput {
                field: format!("cables[{index}].{field}"),
                value,
                reason: format!("{reason} ({label})"),
            },
            CdprError::NotConverged {
                what,
                iterations,
                residual,
            } => CdprError::NotConverged {
                what: format!("{label}: {what}"),
                iterations,
                residual,
            },
            CdprError::Slack { context, cables } => CdprError::Slack {
                context: format!("{label}: {context}"),
                cables: with_first(index, cables),
            },
            CdprError::Infeasible { context, cables } => CdprError::Infeasible {
                context: format!("{label}: {context}"),
                cables: with_first(index, cables),
            },
            CdprError::Degenerate { context, cables } => CdprError::Degenerate {
                context: format!("{label}: {context}"),
                cables: with_first(index, cables),
            },
            CdprError::Interrupted => CdprError::Interrupted,
        }
    }

    /// The batch status code of this error.
    #[must_use]
    pub fn status(&self) -> Status {
        match self {
            CdprError::InvalidInput { .. } => Status::InvalidInput,
            CdprError::NotConverged { .. } => Status::NotConverged,
            CdprError::Slack { .. } => Status::Slack,
            CdprError::Infeasible { .. } => Status::Infeasible,
            CdprError::Degenerate { .. } => Status::Degenerate,
            CdprError::Interrupted => Status::Interrupted,
        }
    }

    /// Prefix the field name (e.g. `"cables[3]."`), for errors raised inside a larger model.
    #[must_use]
    pub fn in_field(self, prefix: &str) -> Self {
        match self {
            CdprError::InvalidInput {
                field,
                value,
                reason,
            } => CdprError::InvalidInput {
                field: format!("{prefix}{field}"),
                value,
                reason,
            },
            other => other,
        }
    }
}

/// `cables` with `index` in front: the cable an error is located at comes first.
fn with_first(index: usize, mut cables: Vec<usize>) -> Vec<usize> {
    cables.insert(0, index);
    cables
}

/// Check that `value` is finite, naming `field` otherwise.
///
/// # Errors
/// [`CdprError::InvalidInput`] naming `field` when `value` is not finite.
pub fn check_finite(field: &str, value: f64) -> Result<f64, CdprError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(CdprError::invalid(field, value, "must be finite"))
    }
}

/// Check that `value` is finite and strictly positive.
///
/// # Errors
/// [`CdprError::InvalidInput`] naming `field` when `value` is not finite and strictly positive.
pub fn check_positive(field: &str, value: f64) -> Result<f64, CdprError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CdprError::invalid(field, value, "must be finite and > 0"))
    }
}

/// Check that `value` is finite and non-negative.
///
/// # Errors
/// [`CdprError::InvalidInput`] naming `field` when `value` is not finite and non-negative.
pub fn check_non_negative(field: &str, value: f64) -> Result<f64, CdprError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(CdprError::invalid(field, value, "must be finite and >= 0"))
    }
}

/// The most numbers one output of the core may hold, `2³⁰` (8 GiB of `f64`): a size computed
/// from user input above it is an input error, not an allocation that aborts the process.
pub const MAX_OUTPUT_LEN: usize = 1 << 30;

/// An empty vector with room for `len` elements, or an error naming `field` when `len`
/// overflows, exceeds [`MAX_OUTPUT_LEN`] or cannot be allocated.
///
/// # Errors
/// [`CdprError::InvalidInput`] naming `field` and the requested length.
pub fn try_with_capacity<T>(field: &str, len: Option<usize>) -> Result<Vec<T>, CdprError> {
    let too_big = || {
        CdprError::invalid(
            field,
            len.map_or(f64::INFINITY, |n| n as f64),
            format!("the output would hold more than {MAX_OUTPUT_LEN} numbers"),
        )
    };
    let n = len.filter(|&n| n <= MAX_OUTPUT_LEN).ok_or_else(too_big)?;
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| CdprError::invalid(field, n as f64, "not enough memory for the output"))?;
    Ok(v)
}
