//! The FMI 2.0 C layer: the C types, the standard's state table, and the
//! 44 functions, each turning C pointers into safe arguments for the shared
//! instance of [`crate::fmi`]. Generic over the model through
//! [`crate::variables::FmuModel`]; it exports nothing by itself: each FMU's
//! cdylib instantiates [`crate::export_fmi2!`] for its model.

pub mod exports;
pub mod ffi;
pub mod log_sink;
#[cfg(test)]
mod panic_tests;
pub mod states;
pub mod types;

// The shared instance and what it is made of, where FMI 2.0 code has always
// found them.
pub use crate::fmi::{
    directional, fmu_state, instance, io_derivatives, logger, model_exchange, shared, status,
};
