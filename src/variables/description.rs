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
        model_exchange: Some(md::ModelExchange {
            needs_execution_tool: Some(false),
            completed_integrator_step_not_needed: Some(true),
            can_be_instantiated_only_once_per_process: Some(false),
            can_not_use_memory_management_functions: Some(true),
            can_get_and_set_fmu_state: Some(true),
            can_serialize_fmu_state: Some(true),
            provides_directional_derivative: Some(true),
            ..md::ModelExchange::new(MODEL_IDENTIFIER)
        }),
        co_simulation: Some(md::CoSimulation {
            needs_execution_tool: Some(false),
            can_handle_variable_communication_step_size: Some(true),
            can_interpolate_inputs: Some(true),
            max_output_derivative_order: Some(1),
            can_run_asynchronuously: Some(false),
            can_be_instantiated_only_once_per_process: Some(false),
            can_not_use_memory_management_functions: Some(true),
            can_get_and_set_fmu_state: Some(true),
            can_serialize_fmu_state: Some(true),
            provides_directional_derivative: Some(true),
            ..md::CoSimulation::new(MODEL_IDENTIFIER)
        }),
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
