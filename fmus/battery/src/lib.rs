//! The shared library of the Battery FMU: the shared FMI 2.0 and 3.0
//! boundary exported for the battery-pack model of
//! `hexacopter_core::fmus::battery` (its variables and code live there).

#![deny(unsafe_code)]
#![allow(non_snake_case)]

hexacopter_core::export_fmi2!(hexacopter_core::fmus::battery::BatteryPack);
hexacopter_core::export_fmi3!(hexacopter_core::fmus::battery::BatteryPack);
