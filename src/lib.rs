//! A hexacopter flight-dynamics model (Le & Nam, 2015, with the corrections of
//! `docs/conventions.md`) packaged as an FMI 2.0 Co-Simulation FMU.
//!
//! Layers, each using only those below it:
//! - [`model`]: the physics (rigid body, rotors, ground, RK4), no FMI, no controller.
//! - [`control`]: the cascaded PID controller of paper section 4 and the rotor
//!   allocation, on top of `model`'s types only, no FMI.

#![warn(missing_docs)]
// The C boundary is the only place for unsafe code; everywhere else the
// compiler refuses it.
#![deny(unsafe_code)]

pub mod control;
#[allow(unsafe_code)]
pub mod fmi2;
pub mod model;
pub mod simulator;
pub mod variables;
