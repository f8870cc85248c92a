//! The model description, generated from the variable table.

use model_description as md;

use super::{guid, Access, Category, Causality, FmuModel, Variability, Variable, MODEL_IDENTIFIER, UNITS};
use crate::simulator::{Simulator, EVENT_INDICATOR_COUNT};

fn causality(c: Causality) -> md::Causality {
    match c {
        Causality::Parameter => md::Causality::Parameter,
        Causality::Input => md::Causality::Input,
        Causality::Output => md::Causality::Output,
        Causality::Local => md::Causality::Local,
    }
}

fn variability(v: Variability) -> md::Variability {
    match v {
        Variability::Fixed => md::Variability::Fixed,
        Variability::Tunable => md::Variability::Tunable,
        Variability::Discrete => md::Variability::Discrete,
        Variability::Continuous => md::Variability::Continuous,
    }
}

/// One ScalarVariable: start values of parameters and inputs are read from a
/// default model, so they are the values the binary starts with.
fn scalar_variable<M: FmuModel>(
    v: &Variable<M>,
    defaults: &M,
    index_of: &dyn Fn(&str) -> u32,
) -> md::ScalarVariable {
    let settable = v.is_settable();
    let kind: md::VariableType = match &v.access {
        Access::Real { get, .. } => md::RealVariable {
            unit: Some(v.unit.into()),
            display_unit: v.display_unit.map(Into::into),
            min: v.min,
            max: v.max,
            start: settable.then(|| get(defaults)),
            derivative: v.derivative_of.map(index_of),
            ..Default::default()
        }
        .into(),
        Access::Integer { get, .. } => md::IntegerVariable {
            min: v.min.map(|x| x as i32),
            max: v.max.map(|x| x as i32),
            start: settable.then(|| get(defaults)),
            ..Default::default()
        }
        .into(),
        Access::Boolean { get, .. } => md::BooleanVariable {
            start: settable.then(|| get(defaults)),
            ..Default::default()
        }
        .into(),
    };
    let initial = match v.causality {
        Causality::Parameter => Some(md::Initial::Exact),
        Causality::Output | Causality::Local => Some(md::Initial::Calculated),
        Causality::Input => None,
    };
    md::ScalarVariable {
        description: Some(v.description.to_string()),
        causality: Some(causality(v.causality)),
        variability: Some(variability(v.variability)),
        initial,
        ..md::ScalarVariable::new(v.name.to_string(), v.value_reference, kind)
    }
}

fn unit_definitions() -> md::UnitDefinitions {
    let units = UNITS
        .iter()
        .map(|u| {
            let base_unit = u.base.map(|[kg, m, s, a, k, mol, cd, rad]| md::BaseUnit {
                kg,
                m,
                s,
                a,
                k,
                mol,
                cd,
                rad,
                ..Default::default()
            });
            let unit = md::Unit {
                name: u.name.into(),
                base_unit,
                display_units: Vec::new(),
            };
            u.display.iter().fold(unit, |unit, &(name, factor)| {
                unit.with_display_unit(md::DisplayUnit::new(name, factor))
            })
        })
        .collect();
    md::UnitDefinitions { units }
}

/// The FMI interfaces a capability flag is declared for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interfaces {
    /// Both the `ModelExchange` and the `CoSimulation` element.
    Both,
    /// The `ModelExchange` element only.
    ModelExchange,
    /// The `CoSimulation` element only.
    CoSimulation,
}

impl Interfaces {
    /// Whether the flag belongs to the `ModelExchange` element.
    pub fn model_exchange(self) -> bool {
        matches!(self, Self::Both | Self::ModelExchange)
    }

    /// Whether the flag belongs to the `CoSimulation` element.
    pub fn co_simulation(self) -> bool {
        matches!(self, Self::Both | Self::CoSimulation)
    }
}

/// One capability flag of the model description and what it means for this FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Capability {
    /// The attribute name, as the FMI 2.0 schema spells it.
    pub flag: &'static str,
    /// The elements that declare it.
    pub interfaces: Interfaces,
    /// The declared value.
    pub value: md::FlagValue,
    /// What the value means for a user of this FMU, in one sentence.
    pub meaning: &'static str,
}

const fn flag(flag: &'static str, interfaces: Interfaces, value: bool, meaning: &'static str) -> Capability {
    Capability {
        flag,
        interfaces,
        value: md::FlagValue::Bool(value),
        meaning,
    }
}

/// Every capability flag of `modelDescription.xml`. The `ModelExchange` and
/// `CoSimulation` elements are built from this list and the FMU's
/// `documentation/index.html` and `docs/interface.md` print it, so what the
/// FMU declares and what its documents say are the same facts.
pub const CAPABILITIES: &[Capability] = &[
    flag(
        "needsExecutionTool",
        Interfaces::Both,
        false,
        "The shared library is the whole FMU: no tool or licence server has to run beside it.",
    ),
    flag(
        "canBeInstantiatedOnlyOncePerProcess",
        Interfaces::Both,
        false,
        "Instances share no global state: any number can run in one process, also in parallel threads.",
    ),
    flag(
        "canNotUseMemoryManagementFunctions",
        Interfaces::Both,
        true,
        "The FMU allocates its own memory; the importer's allocateMemory and freeMemory callbacks are never called.",
    ),
    flag(
        "canGetAndSetFMUstate",
        Interfaces::Both,
        true,
        "fmi2GetFMUstate and fmi2SetFMUstate save and restore the whole instance; continuing from a restored \
         state repeats the original run bit for bit.",
    ),
    flag(
        "canSerializeFMUstate",
        Interfaces::Both,
        true,
        "A saved state serializes to a self-checking byte string (format version, GUID, checksum) that \
         fmi2DeSerializeFMUstate verifies before using it.",
    ),
    flag(
        "providesDirectionalDerivative",
        Interfaces::Both,
        true,
        "fmi2GetDirectionalDerivative gives exact tangents (forward-mode dual numbers) of the state derivatives \
         and of the attitude, thrust, torque, rotor speed and airspeed outputs, seeded on the 19 states and the \
         21 inputs motor_speed_cmd, wind, force_ext, torque_ext and rotor_health.",
    ),
    flag(
        "completedIntegratorStepNotNeeded",
        Interfaces::ModelExchange,
        true,
        "fmi2CompletedIntegratorStep does nothing and never requests an event; the quaternion is renormalized \
         at event iterations instead.",
    ),
    flag(
        "canHandleVariableCommunicationStepSize",
        Interfaces::CoSimulation,
        true,
        "Any communication step, changing from step to step: each is split into RK4 sub-steps of at most \
         integrator_max_step and ends exactly on its end time.",
    ),
    flag(
        "canInterpolateInputs",
        Interfaces::CoSimulation,
        true,
        "fmi2SetRealInputDerivatives makes motor_speed_cmd and the set-point inputs ramp linearly over the \
         next communication step; the wind, external loads and rotor health hold their values.",
    ),
    Capability {
        flag: "maxOutputDerivativeOrder",
        interfaces: Interfaces::CoSimulation,
        value: md::FlagValue::Count(1),
        meaning: "fmi2GetRealOutputDerivatives gives the first time derivative of the outputs that are continuous \
                  states (x ... r); higher orders are refused.",
    },
    flag(
        "canRunAsynchronuously",
        Interfaces::CoSimulation,
        false,
        "fmi2DoStep computes the whole step before it returns.",
    ),
];

fn model_exchange() -> md::ModelExchange {
    let mut element = md::ModelExchange::new(MODEL_IDENTIFIER);
    for c in CAPABILITIES.iter().filter(|c| c.interfaces.model_exchange()) {
        element
            .set_flag(c.flag, c.value)
            .expect("CAPABILITIES names Model Exchange flags of FMI 2.0");
    }
    element
}

fn co_simulation() -> md::CoSimulation {
    let mut element = md::CoSimulation::new(MODEL_IDENTIFIER);
    for c in CAPABILITIES.iter().filter(|c| c.interfaces.co_simulation()) {
        element
            .set_flag(c.flag, c.value)
            .expect("CAPABILITIES names Co-Simulation flags of FMI 2.0");
    }
    element
}

/// The complete model description of the hexacopter FMU.
pub fn model_description() -> md::FmiModelDescription {
    let defaults = Simulator::default();
    let table = Simulator::variables();
    // ModelStructure and `derivative` indices are 1-based positions in ModelVariables.
    let index_of = |name: &str| {
        let i = table.iter().position(|v| v.name == name);
        i.expect("a derivative names a variable of the table") as u32 + 1
    };
    let variables: Vec<_> = table
        .iter()
        .map(|v| scalar_variable(v, &defaults, &index_of))
        .collect();
    let indices_where = |keep: &dyn Fn(&Variable<Simulator>) -> bool| -> Vec<md::Unknown> {
        let all = table.iter().enumerate();
        all.filter(|(_, v)| keep(v))
            .map(|(i, _)| md::Unknown::new(i as u32 + 1))
            .collect()
    };
    let outputs = indices_where(&|v| v.causality == Causality::Output);
    let derivatives = indices_where(&|v| v.derivative_of.is_some());
    // Outputs, the calculated states and their derivatives, in index order.
    let states: Vec<&str> = table.iter().filter_map(|v| v.derivative_of).collect();
    let initial_unknowns = indices_where(&|v| {
        v.causality == Causality::Output || v.derivative_of.is_some() || states.contains(&v.name.as_ref())
    });
    md::FmiModelDescription {
        description: Some(
            "Hexacopter flight dynamics after Le & Nam (2015): quaternion Newton-Euler rigid body, \
             six rotors (thrust C_T w^2, drag torque C_tau w^2, gyroscopic effect), RK4"
                .into(),
        ),
        author: Some("The hexacopter FMU developers".into()),
        version: Some(env!("CARGO_PKG_VERSION").into()),
        license: Some(env!("CARGO_PKG_LICENSE").into()),
        generation_tool: Some(format!("hexacopter xtask {}", env!("CARGO_PKG_VERSION"))),
        variable_naming_convention: Some(md::VariableNamingConvention::Structured),
        number_of_event_indicators: Some(EVENT_INDICATOR_COUNT as u32),
        model_exchange: Some(model_exchange()),
        co_simulation: Some(co_simulation()),
        unit_definitions: Some(unit_definitions()),
        log_categories: Some(md::LogCategories {
            categories: Category::ALL
                .iter()
                .map(|c| md::Category::new(c.name(), c.description()))
                .collect(),
        }),
        default_experiment: Some(md::DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(30.0),
            step_size: Some(0.01),
            tolerance: None,
        }),
        model_variables: md::ModelVariables { variables },
        model_structure: md::ModelStructure {
            outputs,
            derivatives,
            initial_unknowns,
        },
        ..md::FmiModelDescription::new("Hexacopter", guid::<Simulator>())
    }
}

/// The model description as XML text.
pub fn model_description_xml() -> String {
    md::to_xml(&model_description()).expect("the model description always serializes")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A flag listed twice for one element would be set twice, the second
    /// value silently winning over the first.
    #[test]
    fn each_flag_is_listed_once_per_element() {
        for (element, applies) in [
            (
                "ModelExchange",
                Interfaces::model_exchange as fn(Interfaces) -> bool,
            ),
            ("CoSimulation", Interfaces::co_simulation),
        ] {
            let mut names: Vec<_> = CAPABILITIES
                .iter()
                .filter(|c| applies(c.interfaces))
                .map(|c| c.flag)
                .collect();
            let count = names.len();
            names.sort_unstable();
            names.dedup();
            assert_eq!(names.len(), count, "a {element} flag is listed twice");
        }
    }

    #[test]
    fn the_elements_declare_exactly_the_listed_flags() {
        let sorted = |mut flags: Vec<(&'static str, md::FlagValue)>| {
            flags.sort_by_key(|(name, _)| *name);
            flags
        };
        let listed = |applies: fn(Interfaces) -> bool| {
            sorted(
                CAPABILITIES
                    .iter()
                    .filter(|c| applies(c.interfaces))
                    .map(|c| (c.flag, c.value))
                    .collect(),
            )
        };
        let md = model_description();
        let me = md.model_exchange.expect("Model Exchange is offered");
        let cs = md.co_simulation.expect("Co-Simulation is offered");
        assert_eq!(sorted(me.flags()), listed(Interfaces::model_exchange));
        assert_eq!(sorted(cs.flags()), listed(Interfaces::co_simulation));
        // Every flag FMI 2.0 defines is declared explicitly, none left to the schema's default.
        assert_eq!(me.flags().len(), md::ModelExchange::flag_names().len());
        assert_eq!(cs.flags().len(), md::CoSimulation::flag_names().len());
    }
}
