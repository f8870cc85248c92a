//! The FMUs of the workspace, one folder each: its model, its variable table
//! and what it says of itself. Each FMU's shared library (the workspace root
//! for the hexacopter, `fmus/controller`, `fmus/wind`) exports the shared FMI
//! boundary for its model with [`crate::export_fmi2!`].

pub mod controller;
pub mod hexacopter;
pub mod parameters;
pub mod wind;
