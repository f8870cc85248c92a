//! The shared library of the Wind FMU: the shared FMI 2.0 boundary exported
//! for the wind-field model of `hexacopter_core::fmus::wind` (its variables
//! and code live there).

#![deny(unsafe_code)]
#![allow(non_snake_case)]

hexacopter_core::export_fmi2!(hexacopter_core::fmus::wind::WindField);
hexacopter_core::export_fmi3!(hexacopter_core::fmus::wind::WindField);
