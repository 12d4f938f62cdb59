//! # cdpr-core
//!
//! Pure-Rust numerics of cdpr_fast: the elastic catenary of a heavy, extensible cable, and the
//! batch kernels built on it. No Python here: `cargo test` and `cargo bench` run standalone.
//! Units are SI throughout (m, N, kg, rad).
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod batch;
pub mod catenary;
pub mod dsm;
pub mod error;
pub mod fe_chain;
pub mod parallel;
pub mod platform;
pub mod pulley;
pub mod qp;
pub mod robot;
pub mod state;
pub mod statics;
pub mod stiffness;
pub mod workspace;

pub use error::{CdprError, Status};
