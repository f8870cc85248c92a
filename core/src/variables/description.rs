//! The model description, generated from the variable table.

use model_description as md;

use super::{guid, Access, Category, Causality, FmuModel, Variability, Variable, UNITS};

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

/// The units the variables of `table` use, in the order of [`UNITS`].
fn unit_definitions<M>(table: &[Variable<M>]) -> md::UnitDefinitions {
    let used = |u: &&super::UnitDef| {
        table
            .iter()
            .any(|v| matches!(v.access, Access::Real { .. }) && v.unit == u.name)
    };
    let units = UNITS
        .iter()
        .filter(used)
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

/// A Boolean capability flag.
pub const fn flag(
    flag: &'static str,
    interfaces: Interfaces,
    value: bool,
    meaning: &'static str,
) -> Capability {
    Capability {
        flag,
        interfaces,
        value: md::FlagValue::Bool(value),
        meaning,
    }
}

fn model_exchange<M: FmuModel>() -> md::ModelExchange {
    let mut element = md::ModelExchange::new(M::INFO.model_identifier);
    for c in M::INFO
        .capabilities
        .iter()
        .filter(|c| c.interfaces.model_exchange())
    {
        element
            .set_flag(c.flag, c.value)
            .expect("the capabilities name Model Exchange flags of FMI 2.0");
    }
    element
}

fn co_simulation<M: FmuModel>() -> md::CoSimulation {
    let mut element = md::CoSimulation::new(M::INFO.model_identifier);
    for c in M::INFO
        .capabilities
        .iter()
        .filter(|c| c.interfaces.co_simulation())
    {
        element
            .set_flag(c.flag, c.value)
            .expect("the capabilities name Co-Simulation flags of FMI 2.0");
    }
    element
}

/// The complete model description of the FMU of model `M`.
pub fn model_description<M: FmuModel>() -> md::FmiModelDescription {
    let info = &M::INFO;
    let defaults = M::default();
    let table = M::variables();
    // ModelStructure and `derivative` indices are 1-based positions in ModelVariables.
    let index_of = |name: &str| {
        let i = table.iter().position(|v| v.name == name);
        i.expect("a derivative or dependency names a variable of the table") as u32 + 1
    };
    let variables: Vec<_> = table
        .iter()
        .map(|v| scalar_variable(v, &defaults, &index_of))
        .collect();
    let indices_where = |keep: &dyn Fn(&Variable<M>) -> bool| -> Vec<md::Unknown> {
        let all = table.iter().enumerate();
        all.filter(|(_, v)| keep(v))
            .map(|(i, _)| md::Unknown::new(i as u32 + 1))
            .collect()
    };
    // Outputs with their dependencies: the declared direct feedthrough from
    // inputs, and every continuous state (a superset, as the standard allows).
    let states: Vec<&str> = table.iter().filter_map(|v| v.derivative_of).collect();
    let outputs = table
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| {
            let mut known: Vec<u32> = states.iter().map(|s| index_of(s)).collect();
            known.extend(v.feedthrough.iter().map(|n| index_of(n)));
            known.sort_unstable();
            md::Unknown::with_dependencies(i as u32 + 1, known)
        })
        .collect();
    let derivatives = indices_where(&|v| v.derivative_of.is_some());
    // Outputs, the calculated states and their derivatives, in index order.
    let initial_unknowns = indices_where(&|v| {
        v.causality == Causality::Output || v.derivative_of.is_some() || states.contains(&v.name.as_ref())
    });
    let offers_model_exchange = info.interfaces.model_exchange();
    md::FmiModelDescription {
        description: Some(info.description.into()),
        author: Some("The hexacopter FMU developers".into()),
        version: Some(env!("CARGO_PKG_VERSION").into()),
        license: Some(env!("CARGO_PKG_LICENSE").into()),
        generation_tool: Some(format!("hexacopter xtask {}", env!("CARGO_PKG_VERSION"))),
        variable_naming_convention: Some(md::VariableNamingConvention::Structured),
        number_of_event_indicators: offers_model_exchange.then_some(M::EVENT_INDICATOR_COUNT as u32),
        model_exchange: offers_model_exchange.then(model_exchange::<M>),
        co_simulation: info.interfaces.co_simulation().then(co_simulation::<M>),
        unit_definitions: Some(unit_definitions(&table)),
        log_categories: Some(md::LogCategories {
            categories: Category::ALL
                .iter()
                .map(|c| md::Category::new(c.name(), c.description()))
                .collect(),
        }),
        default_experiment: Some(md::DefaultExperiment {
            start_time: Some(info.default_experiment.start),
            stop_time: Some(info.default_experiment.stop),
            step_size: Some(info.default_experiment.step),
            tolerance: None,
        }),
        model_variables: md::ModelVariables { variables },
        model_structure: md::ModelStructure {
            outputs,
            derivatives,
            initial_unknowns,
            event_indicators: Vec::new(),
        },
        ..md::FmiModelDescription::new(info.model_name, guid::<M>())
    }
}

/// The model description of model `M` as XML text.
pub fn model_description_xml<M: FmuModel>() -> String {
    md::to_xml(&model_description::<M>()).expect("the model description always serializes")
}
