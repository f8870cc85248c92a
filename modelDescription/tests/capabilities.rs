//! The flag names of `set_flag`/`flags` are the attribute names the elements
//! serialize to, in FMI 2.0 and FMI 3.0: a flag set by name appears in the XML
//! under that name with that value, and no attribute appears that the name list
//! lacks; and each FMI 2.0 flag's FMI 3.0 counterpart is a flag of the same element.

use model_description::*;

/// `name="value"` pairs of the first `<element .../>` in `xml`.
fn attributes(xml: &str, element: &str) -> Vec<(String, String)> {
    let start = xml.find(&format!("<{element} ")).expect("element present") + element.len() + 2;
    let end = start + xml[start..].find("/>").expect("empty element");
    let mut rest = &xml[start..end];
    let mut pairs = Vec::new();
    while let Some(eq) = rest.find("=\"") {
        let name = rest[..eq].trim().to_string();
        let close = eq + 2 + rest[eq + 2..].find('"').expect("closing quote");
        pairs.push((name, rest[eq + 2..close].to_string()));
        rest = &rest[close + 1..];
    }
    pairs
}

/// A model of one variable with the given interface elements.
fn model(model_exchange: Option<ModelExchange>, co_simulation: Option<CoSimulation>) -> FmiModelDescription {
    FmiModelDescription {
        model_exchange,
        co_simulation,
        model_variables: ModelVariables {
            variables: vec![ScalarVariable::new("x", 1, RealVariable::default())],
        },
        ..FmiModelDescription::new("demo", "{00000000-0000-0000-0000-000000000000}")
    }
}

fn render(model_exchange: Option<ModelExchange>, co_simulation: Option<CoSimulation>) -> String {
    to_xml(&model(model_exchange, co_simulation)).expect("renders")
}

/// A value per flag that differs from flag to flag where it can, so that a
/// name mapped to the wrong field shows up as a wrong value.
fn value_for(index: usize, name: &str) -> FlagValue {
    if name == "maxOutputDerivativeOrder" {
        FlagValue::Count(3)
    } else {
        FlagValue::Bool(index % 2 == 0)
    }
}

fn expected(names: &[&'static str]) -> Vec<(String, String)> {
    let mut pairs = vec![("modelIdentifier".to_string(), "demo".to_string())];
    pairs.extend(
        names
            .iter()
            .enumerate()
            .map(|(i, n)| (n.to_string(), value_for(i, n).to_string())),
    );
    pairs
}

/// An interface element's methods by flag name, and how it renders in a model.
struct Element<E> {
    tag: &'static str,
    names: Vec<&'static str>,
    empty: E,
    set_flag: fn(&mut E, &str, FlagValue) -> Result<(), FlagError>,
    flags: fn(&E) -> Vec<(&'static str, FlagValue)>,
    xml: fn(E) -> String,
}

/// Every flag of `element`, set by name, is listed and rendered under that name.
fn every_flag_renders_under_its_name<E>(element: Element<E>) {
    let Element {
        tag,
        names,
        empty: mut e,
        set_flag,
        flags,
        xml,
    } = element;
    for (i, name) in names.iter().enumerate() {
        set_flag(&mut e, name, value_for(i, name)).unwrap();
    }
    let listed: Vec<_> = names
        .iter()
        .enumerate()
        .map(|(i, n)| (*n, value_for(i, n)))
        .collect();
    assert_eq!(flags(&e), listed);
    assert_eq!(attributes(&xml(e), tag), expected(&names));
}

#[test]
fn every_model_exchange_flag_renders_under_its_name() {
    every_flag_renders_under_its_name(Element {
        tag: "ModelExchange",
        names: ModelExchange::flag_names(),
        empty: ModelExchange::new("demo"),
        set_flag: ModelExchange::set_flag,
        flags: ModelExchange::flags,
        xml: |me| render(Some(me), None),
    });
}

#[test]
fn every_co_simulation_flag_renders_under_its_name() {
    every_flag_renders_under_its_name(Element {
        tag: "CoSimulation",
        names: CoSimulation::flag_names(),
        empty: CoSimulation::new("demo"),
        set_flag: CoSimulation::set_flag,
        flags: CoSimulation::flags,
        xml: |cs| render(None, Some(cs)),
    });
}

/// `model` with FMI 3.0 interface elements, as FMI 3.0.
fn render_fmi3(
    model_exchange: Option<fmi3::ModelExchange>,
    co_simulation: Option<fmi3::CoSimulation>,
) -> String {
    let md = FmiModelDescription {
        fmi3_model_exchange: model_exchange,
        fmi3_co_simulation: co_simulation,
        ..model(None, None)
    };
    to_xml_fmi3(&md).expect("renders")
}

#[test]
fn every_fmi3_model_exchange_flag_renders_under_its_name() {
    every_flag_renders_under_its_name(Element {
        tag: "ModelExchange",
        names: fmi3::ModelExchange::flag_names(),
        empty: fmi3::ModelExchange::new("demo"),
        set_flag: fmi3::ModelExchange::set_flag,
        flags: fmi3::ModelExchange::flags,
        xml: |me| render_fmi3(Some(me), None),
    });
}

#[test]
fn every_fmi3_co_simulation_flag_renders_under_its_name() {
    every_flag_renders_under_its_name(Element {
        tag: "CoSimulation",
        names: fmi3::CoSimulation::flag_names(),
        empty: fmi3::CoSimulation::new("demo"),
        set_flag: fmi3::CoSimulation::set_flag,
        flags: fmi3::CoSimulation::flags,
        xml: |cs| render_fmi3(None, Some(cs)),
    });
}

/// What FMI 3.0 dropped of FMI 2.0's flags.
const DROPPED: [&str; 3] = [
    "canNotUseMemoryManagementFunctions",
    "canInterpolateInputs",
    "canRunAsynchronuously",
];

#[test]
fn every_fmi2_flag_has_a_counterpart_in_the_same_fmi3_element_or_was_dropped() {
    for (fmi2, fmi3) in [
        (ModelExchange::flag_names(), fmi3::ModelExchange::flag_names()),
        (CoSimulation::flag_names(), fmi3::CoSimulation::flag_names()),
    ] {
        for name in fmi2 {
            match fmi3_counterpart(name) {
                Some(c) => assert!(fmi3.contains(&c.name()), "{name} -> {c:?}"),
                None => assert!(DROPPED.contains(&name), "{name} has no FMI 3.0 counterpart"),
            }
        }
    }
    let negated = fmi3_counterpart("completedIntegratorStepNotNeeded").unwrap();
    assert_eq!(negated.value(FlagValue::Bool(true)), FlagValue::Bool(false));
    let same = fmi3_counterpart("maxOutputDerivativeOrder").unwrap();
    assert_eq!(same.value(FlagValue::Count(1)), FlagValue::Count(1));
    assert_eq!(fmi3_counterpart("canFly"), None);
}

#[test]
fn flags_left_unset_are_neither_listed_nor_rendered() {
    let mut cs = CoSimulation::new("demo");
    cs.set_flag("canInterpolateInputs", FlagValue::Bool(false))
        .unwrap();
    assert_eq!(cs.flags(), [("canInterpolateInputs", FlagValue::Bool(false))]);
    let xml = render(None, Some(cs));
    assert_eq!(
        attributes(&xml, "CoSimulation"),
        [
            ("modelIdentifier".to_string(), "demo".to_string()),
            ("canInterpolateInputs".to_string(), "false".to_string())
        ]
    );
    assert!(ModelExchange::new("demo").flags().is_empty());
}

#[test]
fn unknown_names_and_wrong_kinds_are_refused() {
    let mut me = ModelExchange::new("demo");
    let unknown = me.set_flag("canHandleVariableCommunicationStepSize", FlagValue::Bool(true));
    assert_eq!(
        unknown.unwrap_err().to_string(),
        "ModelExchange flag canHandleVariableCommunicationStepSize: no such flag in FMI 2.0"
    );
    assert!(me.set_flag("canGetAndSetFMUstate", FlagValue::Count(1)).is_err());
    let mut cs = CoSimulation::new("demo");
    assert!(cs
        .set_flag("maxOutputDerivativeOrder", FlagValue::Bool(true))
        .is_err());
    assert_eq!(me, ModelExchange::new("demo"));
    assert_eq!(cs, CoSimulation::new("demo"));
    let mut fmi3_me = fmi3::ModelExchange::new("demo");
    let dropped = fmi3_me.set_flag("canNotUseMemoryManagementFunctions", FlagValue::Bool(true));
    assert_eq!(
        dropped.unwrap_err().to_string(),
        "ModelExchange flag canNotUseMemoryManagementFunctions: no such flag in FMI 3.0"
    );
    assert_eq!(fmi3_me, fmi3::ModelExchange::new("demo"));
}
