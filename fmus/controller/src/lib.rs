//! The shared library of the HexacopterController FMU: the shared FMI 2.0
//! and 3.0 boundary exported for the controller model of
//! `hexacopter_core::fmus::controller` (its variables and code live there).

#![deny(unsafe_code)]
#![allow(non_snake_case)]

hexacopter_core::export_fmi2!(hexacopter_core::fmus::controller::Controller);
hexacopter_core::export_fmi3!(hexacopter_core::fmus::controller::Controller);
