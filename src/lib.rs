//! A hexacopter flight-dynamics model after Le & Nam (2015), packaged as one
//! FMI 2.0 FMU that offers both Co-Simulation and Model Exchange, with FMU
//! state (get, set, serialize) and exact directional derivatives in both.
//!
//! The physics is a 13-state quaternion Newton-Euler rigid body driven by six
//! fixed-pitch rotors, with the paper's errata corrected as listed in
//! `docs/departures-from-the-paper.md`; frames, motor numbering and units are
//! in `docs/conventions.md`, and the variables an importer sees in
//! `docs/interface.md`.
//!
//! Five layers, each using only the ones before it in this list:
//! - [`model`]: the physics (airframe, rotors and allocation, rigid body,
//!   ground, RK4, Euler angles, exact Jacobians); no controller, no FMI.
//! - [`control`]: the cascaded PID controller of paper section 4 and the
//!   inverse rotor allocation; sees the vehicle through `model`'s types only.
//! - [`simulator`]: what one instance simulates, the plant plus the optional
//!   controller on its own sample clock, as a Co-Simulation step, a Model
//!   Exchange right-hand side with events, and a linearization; no FMI types.
//! - [`variables`]: the one table of FMU variables on the simulator, and the
//!   model description, GUID, units, log categories and capability flags
//!   generated from it (with the `model-description` crate).
//! - [`fmi2`]: the C boundary, the 44 exported `fmi2*` functions and the only
//!   `unsafe` code; generic over the table's `FmuModel` trait, instantiated
//!   for the simulator.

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
