//! The flag names of `set_flag`/`flags` are the attribute names the elements
//! serialize to: a flag set by name appears in the XML under that name with
//! that value, and no attribute appears that the name list lacks.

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

fn render(model_exchange: Option<ModelExchange>, co_simulation: Option<CoSimulation>) -> String {
    let md = FmiModelDescription {
        model_exchange,
        co_simulation,
        model_variables: ModelVariables {
            variables: vec![ScalarVariable::new("x", 1, RealVariable::default())],
        },
        ..FmiModelDescription::new("demo", "{00000000-0000-0000-0000-000000000000}")
    };
    to_xml(&md).expect("renders")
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

#[test]
fn every_model_exchange_flag_renders_under_its_name() {
    let names = ModelExchange::flag_names();
    let mut me = ModelExchange::new("demo");
    for (i, name) in names.iter().enumerate() {
        me.set_flag(name, value_for(i, name)).unwrap();
    }
    let listed: Vec<_> = names
        .iter()
        .enumerate()
        .map(|(i, n)| (*n, value_for(i, n)))
        .collect();
    assert_eq!(me.flags(), listed);
    assert_eq!(
        attributes(&render(Some(me), None), "ModelExchange"),
        expected(&names)
    );
}

#[test]
fn every_co_simulation_flag_renders_under_its_name() {
    let names = CoSimulation::flag_names();
    let mut cs = CoSimulation::new("demo");
    for (i, name) in names.iter().enumerate() {
        cs.set_flag(name, value_for(i, name)).unwrap();
    }
    let listed: Vec<_> = names
        .iter()
        .enumerate()
        .map(|(i, n)| (*n, value_for(i, n)))
        .collect();
    assert_eq!(cs.flags(), listed);
    assert_eq!(
        attributes(&render(None, Some(cs)), "CoSimulation"),
        expected(&names)
    );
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
}
