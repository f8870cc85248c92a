//! The FMUs of the workspace, one folder each: its model, its variable table
//! and what it says of itself. Each FMU's shared library (the workspace root
//! for the hexacopter, `fmus/battery`, `fmus/controller`, `fmus/estimator`, `fmus/wind`) exports
//! the shared FMI boundary for its model with [`crate::export_fmi2!`].

pub mod battery;
pub mod controller;
pub mod estimator;
pub mod hexacopter;
pub mod parameters;
pub mod wind;

use crate::model::{ParamWarning, Severity};
use crate::variables::{flag, max_output_derivative_order, Capability, Interfaces, Notice};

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

/// Co-Simulation: the shared library is the whole FMU (every FMU here).
pub const SHARED_LIBRARY_ONLY: Capability = flag(
    "needsExecutionTool",
    Interfaces::CoSimulation,
    false,
    "The shared library is the whole FMU.",
);

/// Co-Simulation: instances share no global state (every FMU here).
pub const MANY_INSTANCES: Capability = flag(
    "canBeInstantiatedOnlyOncePerProcess",
    Interfaces::CoSimulation,
    false,
    "Instances share no global state.",
);

/// FMI 2.0 Co-Simulation: the importer's memory callbacks are never called.
pub const NO_MEMORY_CALLBACKS: Capability = flag(
    "canNotUseMemoryManagementFunctions",
    Interfaces::CoSimulation,
    true,
    "The importer's memory callbacks are never called.",
)
.fmi2_only();

/// FMI 2.0 Co-Simulation: `fmi2DoStep` computes the whole step before it returns.
pub const SYNCHRONOUS_STEPS: Capability = flag(
    "canRunAsynchronuously",
    Interfaces::CoSimulation,
    false,
    "fmi2DoStep computes the whole step before it returns.",
)
.fmi2_only();

/// FMI 3.0 Co-Simulation: scalar variables only.
pub const SCALARS_ONLY: Capability = flag(
    "providesPerElementDependencies",
    Interfaces::CoSimulation,
    false,
    "Scalar variables only, no arrays.",
)
.fmi3_only();

/// FMI 3.0: `fmi3DoStep` calls no intermediate update (every FMU here).
pub const NO_INTERMEDIATE_UPDATE: Capability = flag(
    "providesIntermediateUpdate",
    Interfaces::CoSimulation,
    false,
    "fmi3DoStep calls no intermediate update callback.",
)
.fmi3_only();

/// FMI 3.0: `fmi3DoStep` never returns early (every FMU here).
pub const NO_EARLY_RETURN: Capability = flag(
    "mightReturnEarlyFromDoStep",
    Interfaces::CoSimulation,
    false,
    "fmi3DoStep always completes the step.",
)
.fmi3_only();

/// FMI 3.0: nor after an intermediate update, which there is none of.
pub const NO_EARLY_RETURN_AFTER_UPDATE: Capability = flag(
    "canReturnEarlyAfterIntermediateUpdate",
    Interfaces::CoSimulation,
    false,
    "No intermediate update to return early from.",
)
.fmi3_only();

/// The capability flags of a Co-Simulation FMU that samples on clocks of its
/// own and has no derivatives: the controller's and the wind field's, in FMI
/// 2.0 and FMI 3.0.
pub const SAMPLED_CO_SIMULATION: &[Capability] = &[
    SHARED_LIBRARY_ONLY,
    MANY_INSTANCES,
    NO_MEMORY_CALLBACKS,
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
    )
    .fmi2_only(),
    max_output_derivative_order(0, "No output derivatives."),
    SYNCHRONOUS_STEPS,
    flag(
        "providesAdjointDerivatives",
        Interfaces::CoSimulation,
        false,
        "Sampled outputs: no adjoint derivatives either.",
    )
    .fmi3_only(),
    SCALARS_ONLY,
    NO_INTERMEDIATE_UPDATE,
    NO_EARLY_RETURN,
    NO_EARLY_RETURN_AFTER_UPDATE,
    flag(
        "hasEventMode",
        Interfaces::CoSimulation,
        false,
        "The samples fall on the FMU's own clock inside fmi3DoStep: no event mode, no clocks.",
    )
    .fmi3_only(),
    flag(
        "providesEvaluateDiscreteStates",
        Interfaces::CoSimulation,
        false,
        "The discrete states (the held samples) change only inside fmi3DoStep.",
    )
    .fmi3_only(),
];

#[cfg(test)]
mod tests {
    use super::battery::BatteryPack;
    use super::controller::Controller;
    use super::estimator::Estimator;
    use super::wind::WindField;
    use crate::simulator::Simulator;
    use crate::variables::{declared, model_description, FmuModel, Interfaces};
    use model_description as md;
    use model_description::{FlagValue, FmiVersion};

    type Flags = Vec<(&'static str, FlagValue)>;

    /// An interface element of one version: the version, which interfaces it
    /// is for, and its declared flags with the number of flags it can carry.
    type Element = (FmiVersion, fn(Interfaces) -> bool, Option<(Flags, usize)>);

    fn sorted(mut flags: Flags) -> Flags {
        flags.sort_by_key(|(name, _)| *name);
        flags
    }

    /// The flags `M`'s capability list declares for the elements `applies`
    /// selects in `version`, sorted by name.
    fn listed<M: FmuModel>(version: FmiVersion, applies: fn(Interfaces) -> bool) -> Flags {
        let flags = declared(M::INFO.capabilities, version);
        sorted(
            flags
                .iter()
                .filter(|f| applies(f.interfaces))
                .map(|f| (f.name, f.value))
                .collect(),
        )
    }

    /// In each version, the elements declare exactly the listed flags, each
    /// once (a flag listed twice would be set twice, the second value silently
    /// winning), and every flag of the element explicitly, none left to the
    /// schema's default.
    fn elements_declare_exactly_the_listed_flags<M: FmuModel>() {
        let md = model_description::<M>();
        let elements: [Element; 4] = [
            (
                FmiVersion::V2_0,
                Interfaces::model_exchange,
                md.model_exchange
                    .map(|e| (e.flags(), md::ModelExchange::flag_names().len())),
            ),
            (
                FmiVersion::V2_0,
                Interfaces::co_simulation,
                md.co_simulation
                    .map(|e| (e.flags(), md::CoSimulation::flag_names().len())),
            ),
            (
                FmiVersion::V3_0,
                Interfaces::model_exchange,
                md.fmi3_model_exchange
                    .map(|e| (e.flags(), md::fmi3::ModelExchange::flag_names().len())),
            ),
            (
                FmiVersion::V3_0,
                Interfaces::co_simulation,
                md.fmi3_co_simulation
                    .map(|e| (e.flags(), md::fmi3::CoSimulation::flag_names().len())),
            ),
        ];
        for (version, applies, element) in elements {
            let listed = listed::<M>(version, applies);
            let mut names: Vec<_> = listed.iter().map(|(name, _)| *name).collect();
            names.dedup();
            assert_eq!(
                names.len(),
                listed.len(),
                "{}: a flag listed twice in FMI {version}",
                M::INFO.model_name
            );
            let Some((flags, all)) = element else {
                assert!(
                    listed.is_empty(),
                    "flags for an interface {} does not offer",
                    M::INFO.model_name
                );
                continue;
            };
            assert_eq!(
                sorted(flags.clone()),
                listed,
                "{} in FMI {version}",
                M::INFO.model_name
            );
            assert_eq!(
                flags.len(),
                all,
                "{}: every FMI {version} flag declared",
                M::INFO.model_name
            );
        }
    }

    #[test]
    fn every_fmu_declares_exactly_its_listed_flags_in_both_versions() {
        elements_declare_exactly_the_listed_flags::<Simulator>();
        elements_declare_exactly_the_listed_flags::<Controller>();
        elements_declare_exactly_the_listed_flags::<WindField>();
        elements_declare_exactly_the_listed_flags::<Estimator>();
        elements_declare_exactly_the_listed_flags::<BatteryPack>();
    }

    /// What the FMI 3.0 binary offers, as the lists say it.
    #[test]
    fn the_fmi3_flags_are_the_ones_offered() {
        let cs = listed::<Simulator>(FmiVersion::V3_0, Interfaces::co_simulation);
        let me = listed::<Simulator>(FmiVersion::V3_0, Interfaces::model_exchange);
        let value = |flags: &Flags, name: &str| flags.iter().find(|(n, _)| *n == name).map(|(_, v)| *v);
        for flags in [&cs, &me] {
            for name in [
                "canGetAndSetFMUState",
                "canSerializeFMUState",
                "providesDirectionalDerivatives",
                "providesAdjointDerivatives",
            ] {
                assert_eq!(value(flags, name), Some(FlagValue::Bool(true)), "{name}");
            }
        }
        assert_eq!(
            value(&me, "needsCompletedIntegratorStep"),
            Some(FlagValue::Bool(false))
        );
        assert_eq!(
            value(&cs, "canHandleVariableCommunicationStepSize"),
            Some(FlagValue::Bool(true))
        );
        assert_eq!(value(&cs, "maxOutputDerivativeOrder"), Some(FlagValue::Count(1)));
        for name in [
            "hasEventMode",
            "providesIntermediateUpdate",
            "mightReturnEarlyFromDoStep",
            "canReturnEarlyAfterIntermediateUpdate",
        ] {
            assert_eq!(value(&cs, name), Some(FlagValue::Bool(false)), "{name}");
        }
    }
}
