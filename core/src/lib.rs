//! The shared parts of the workspace's FMUs: the hexacopter's physics and
//! controller, the simulator that combines them, each FMU's model and variable
//! table, and the FMI 2.0 and 3.0 boundary they all use. This crate exports no
//! symbol: each FMU's cdylib (the workspace root for the hexacopter,
//! `fmus/controller`, `fmus/wind`) asks for its exports once, with
//! [`export_fmi2!`] and [`export_fmi3!`] and its model type.
//!
//! Layers, each using only the ones before it in this list:
//! - [`math`]: the elementary functions (sin, atan2, exp, ...), the same
//!   bits on every platform.
//! - [`model`]: the physics (airframe, rotors and allocation, the vehicle's
//!   ODE with the effects beyond the paper, rigid body, ground, RK4, IMU,
//!   Euler angles, exact Jacobians); no controller, no FMI.
//! - [`control`]: the cascaded PID controller of paper section 4 and the
//!   inverse rotor allocation; sees the vehicle through `model`'s types only.
//! - [`estimation`]: the error-state Kalman filter that fuses the sensors
//!   into the estimate a flight controller flies on; sees the vehicle
//!   through `model`'s types only.
//! - [`simulator`]: what one hexacopter instance simulates, the plant plus the
//!   optional controller and the IMU on their sample clocks, as a
//!   Co-Simulation step, a Model Exchange right-hand side with events, and a
//!   linearization; no FMI types.
//! - [`variables`]: the machinery of a variable table (variables, units, GUID,
//!   log categories, capability flags) and the model description generated
//!   from one (with the `model-description` crate).
//! - [`fmus`]: the FMUs, one folder each: the hexacopter, the controller, the
//!   wind field, each a model with its variable table.
//! - [`fmi`], [`fmi2`], [`fmi3`]: the C boundary and the only `unsafe`
//!   code, generic over the table's `FmuModel` trait: one instance type with
//!   the standard's checks (`fmi`) under two thin C layers, FMI 2.0 and FMI
//!   3.0, each with its state table, and [`export_fmi2!`], [`export_fmi3!`].
//!
//! Frames, motor numbering and units are in `docs/conventions.md`, the
//! variables an importer sees in `docs/interface.md`.

#![warn(missing_docs)]
// The C boundary is the only place for unsafe code; everywhere else the
// compiler refuses it.
#![deny(unsafe_code)]

pub mod control;
pub mod energy;
pub mod estimation;
#[allow(unsafe_code)]
pub mod fmi;
#[allow(unsafe_code)]
pub mod fmi2;
#[allow(unsafe_code)]
pub mod fmi3;
pub mod fmus;
pub mod math;
pub mod model;
pub mod simulator;
pub mod variables;
