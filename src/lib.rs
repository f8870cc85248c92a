//! The hexacopter FMU's shared library: a flight-dynamics model after Le &
//! Nam (2015), one binary for an FMI 2.0 and an FMI 3.0 FMU, each offering
//! Co-Simulation and Model Exchange, with FMU state and exact directional
//! derivatives.
//!
//! Everything it runs lives in [`hexacopter_core`] (re-exported here under
//! the same module names, so `hexacopter::model`, `hexacopter::simulator`,
//! ... are the core's); this crate adds only the FMU's exports: the shared FMI
//! 2.0 and 3.0 boundary instantiated for [`simulator::Simulator`], in
//! [`fmi2::ffi`] and [`fmi3::ffi`].
//! Frames, motor numbering and units are in `docs/conventions.md`, the
//! variables an importer sees in `docs/interface.md`.

#![warn(missing_docs)]
#![deny(unsafe_code)]

pub use hexacopter_core::{control, energy, fmus, model, simulator};

/// The variable-table machinery, with the hexacopter's model identifier.
pub mod variables {
    pub use hexacopter_core::fmus::hexacopter::MODEL_IDENTIFIER;
    pub use hexacopter_core::variables::*;
}

/// The FMI 2.0 boundary of [`hexacopter_core::fmi2`], with this FMU's exports.
pub mod fmi2 {
    pub use hexacopter_core::fmi2::*;

    /// The 44 exported `fmi2*` functions of the hexacopter FMU.
    pub mod ffi {
        pub use super::fmi2_exports::*;
    }

    hexacopter_core::export_fmi2!(hexacopter_core::simulator::Simulator);
}

/// The FMI 3.0 boundary of [`hexacopter_core::fmi3`], with this FMU's exports.
pub mod fmi3 {
    pub use hexacopter_core::fmi3::*;

    /// The exported `fmi3*` functions of the hexacopter FMU.
    pub mod ffi {
        pub use super::fmi3_exports::*;
    }

    hexacopter_core::export_fmi3!(hexacopter_core::simulator::Simulator);
}
