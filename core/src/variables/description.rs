//! The model description, generated from the variable table: one model that
//! renders as FMI 2.0 and as FMI 3.0 ([`model_description_xml`],
//! [`model_description_xml_fmi3`]).

use model_description as md;
use model_description::FmiVersion;

use super::{
    declared, guid, Access, Category, Causality, FmuModel, Interfaces, Variability, Variable, UNITS,
};

fn causality<M>(v: &Variable<M>) -> md::Causality {
    if v.independent {
        return md::Causality::Independent;
    }
    match v.causality {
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
        // The independent variable has none.
        _ if v.independent => None,
        Causality::Parameter => Some(md::Initial::Exact),
        Causality::Output | Causality::Local => Some(md::Initial::Calculated),
        Causality::Input => None,
    };
    let fmi3_value_reference = v.fmi3_value_reference();
    md::ScalarVariable {
        fmi3_value_reference: (fmi3_value_reference != v.value_reference).then_some(fmi3_value_reference),
        description: Some(v.description.to_string()),
        causality: Some(causality(v)),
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

/// The interface element of `version` that `empty` is, for the interfaces that
/// `applies` selects, with the flags `M`'s capability list declares for it there.
fn interface<M: FmuModel, E>(
    version: FmiVersion,
    applies: fn(Interfaces) -> bool,
    mut element: E,
    set_flag: fn(&mut E, &str, md::FlagValue) -> Result<(), md::FlagError>,
) -> E {
    for flag in declared(M::INFO.capabilities, version) {
        if applies(flag.interfaces) {
            set_flag(&mut element, flag.name, flag.value)
                .unwrap_or_else(|e| panic!("the capability list names a flag FMI {version} lacks: {e}"));
        }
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
    let event_indicators = indices_where(&|v| v.event_indicator);
    let (id, v2, v3) = (info.model_identifier, FmiVersion::V2_0, FmiVersion::V3_0);
    let offers_model_exchange = info.interfaces.model_exchange();
    let offers_co_simulation = info.interfaces.co_simulation();
    md::FmiModelDescription {
        description: Some(info.description.into()),
        author: Some("The hexacopter FMU developers".into()),
        version: Some(env!("CARGO_PKG_VERSION").into()),
        license: Some(env!("CARGO_PKG_LICENSE").into()),
        generation_tool: Some(format!("hexacopter xtask {}", env!("CARGO_PKG_VERSION"))),
        variable_naming_convention: Some(md::VariableNamingConvention::Structured),
        number_of_event_indicators: offers_model_exchange.then_some(M::EVENT_INDICATOR_COUNT as u32),
        model_exchange: offers_model_exchange.then(|| {
            interface::<M, _>(
                v2,
                Interfaces::model_exchange,
                md::ModelExchange::new(id),
                md::ModelExchange::set_flag,
            )
        }),
        co_simulation: offers_co_simulation.then(|| {
            interface::<M, _>(
                v2,
                Interfaces::co_simulation,
                md::CoSimulation::new(id),
                md::CoSimulation::set_flag,
            )
        }),
        fmi3_model_exchange: offers_model_exchange.then(|| {
            let empty = md::fmi3::ModelExchange::new(id);
            interface::<M, _>(
                v3,
                Interfaces::model_exchange,
                empty,
                md::fmi3::ModelExchange::set_flag,
            )
        }),
        fmi3_co_simulation: offers_co_simulation.then(|| {
            let empty = md::fmi3::CoSimulation::new(id);
            interface::<M, _>(
                v3,
                Interfaces::co_simulation,
                empty,
                md::fmi3::CoSimulation::set_flag,
            )
        }),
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
            event_indicators,
        },
        ..md::FmiModelDescription::new(info.model_name, guid::<M>())
    }
}

/// The model description of model `M` as FMI 2.0 XML text.
pub fn model_description_xml<M: FmuModel>() -> String {
    md::to_xml(&model_description::<M>()).expect("the model description always serializes")
}

/// The model description of model `M` as FMI 3.0 XML text: the same model, so
/// the same variables (names, units, start values; value references as
/// [`Variable::fmi3_value_reference`] gives them), GUID (`instantiationToken`) and
/// structure, with the FMI 3.0 capability flags of its capability list.
pub fn model_description_xml_fmi3<M: FmuModel>() -> String {
    md::to_xml_fmi3(&model_description::<M>()).expect("every table renders as FMI 3.0")
}
