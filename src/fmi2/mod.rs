//! The FMI 2.0 C boundary: the only `unsafe` code of the crate. Generic over
//! the model through [`crate::variables::FmuModel`], instantiated for the
//! hexacopter [`crate::simulator::Simulator`] in `ffi`.

pub mod directional;
pub mod ffi;
pub mod fmu_state;
pub mod instance;
pub mod io_derivatives;
pub mod logger;
pub mod model_exchange;
#[cfg(test)]
mod panic_tests;
pub mod states;
pub mod types;
