//! The FMI 3.0 C layer: the C types, the standard's state table, and the
//! functions, each turning C pointers into safe arguments for the same
//! shared instance of [`crate::fmi`] as the FMI 2.0 layer. Generic over the
//! model; each FMU's cdylib instantiates [`crate::export_fmi3!`] for its model.

pub mod exports;
pub mod ffi;
pub mod log_sink;
pub mod states;
pub mod types;
