//! The FMI 2.0 C boundary: the only `unsafe` code of the crate, shared by
//! every FMU of the workspace. Generic over the model through
//! [`crate::variables::FmuModel`]; it exports nothing by itself: each FMU's
//! cdylib instantiates [`crate::export_fmi2!`] for its model.

pub mod directional;
pub mod exports;
pub mod ffi;
pub mod fmu_state;
pub mod instance;
pub mod io_derivatives;
pub mod logger;
pub mod model_exchange;
#[cfg(test)]
mod panic_tests;
pub mod shared;
pub mod states;
pub mod types;
