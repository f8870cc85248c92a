//! The FMUs of the workspace, one folder each: its model, its variable table
//! and what it says of itself. Each FMU's shared library (the workspace root
//! for the hexacopter, `fmus/controller`, `fmus/wind`) exports the shared FMI
//! boundary for its model with [`crate::export_fmi2!`].

pub mod controller;
pub mod hexacopter;
pub mod parameters;
pub mod wind;

use crate::model::{ParamWarning, Severity};
use crate::variables::{flag, Capability, Interfaces, Notice};

impl Notice {
    /// What initialization reports of an implausible airframe: a warning, or
    /// only a note for the paper's own inertia (see [`ParamWarning::severity`]).
    pub fn of(warning: &ParamWarning) -> Self {
        Self {
            warning: warning.severity() == Severity::Warning,
            message: warning.to_string(),
        }
    }
}

/// The capability flags of a Co-Simulation FMU that samples on clocks of its
/// own and has no derivatives: the controller's and the wind field's.
pub const SAMPLED_CO_SIMULATION: &[Capability] = &[
    flag(
        "needsExecutionTool",
        Interfaces::CoSimulation,
        false,
        "The shared library is the whole FMU.",
    ),
    flag(
        "canBeInstantiatedOnlyOncePerProcess",
        Interfaces::CoSimulation,
        false,
        "Instances share no global state.",
    ),
    flag(
        "canNotUseMemoryManagementFunctions",
        Interfaces::CoSimulation,
        true,
        "The importer's memory callbacks are never called.",
    ),
    flag(
        "canGetAndSetFMUstate",
        Interfaces::CoSimulation,
        true,
        "The whole instance (memory, sample clock, noise generator) is saved and restored bit for bit.",
    ),
    flag(
        "canSerializeFMUstate",
        Interfaces::CoSimulation,
        true,
        "A saved state serializes to the same self-checking byte format as the hexacopter's.",
    ),
    flag(
        "providesDirectionalDerivative",
        Interfaces::CoSimulation,
        false,
        "Sampled outputs: no derivatives.",
    ),
    flag(
        "canHandleVariableCommunicationStepSize",
        Interfaces::CoSimulation,
        true,
        "Any communication step: the samples fall on their own clock, not on the steps.",
    ),
    flag(
        "canInterpolateInputs",
        Interfaces::CoSimulation,
        false,
        "Inputs are held over a step.",
    ),
    Capability {
        flag: "maxOutputDerivativeOrder",
        interfaces: Interfaces::CoSimulation,
        value: model_description::FlagValue::Count(0),
        meaning: "No output derivatives.",
    },
    flag(
        "canRunAsynchronuously",
        Interfaces::CoSimulation,
        false,
        "fmi2DoStep computes the whole step before it returns.",
    ),
];
