//! One model rendered as FMI 3.0 and as FMI 2.0: the FMI 3.0 text, what it refuses,
//! FMPy's validation of both files (the FMI 3.0 and FMI 2.0 XSDs plus FMPy's model
//! checks), and that both declare the same variables.

mod common;

use common::{
    altitude, assert_fmpy_rejects_a_bad_date, find, lines, omega_max, parameter, real, throttle,
    validate_with_fmpy,
};
use model_description::*;

const GUID: &str = "{8c4e810f-3df3-4a00-8276-176fa3c9f9e0}";

/// The FMI 3.0 value references of the two variables whose FMI 2.0 value reference
/// (1) is taken by `x` in FMI 3.0, where references are unique across types.
const ROTORS_FMI3: u32 = 1001;
const GROUND_FMI3: u32 = 2001;

/// Model Exchange and Co-Simulation in both versions: time, a state and its
/// derivative, an input, an output depending on both, parameters of each type (two
/// sharing their FMI 2.0 value reference with the state), an event indicator and a
/// calculated parameter.
fn both_versions() -> FmiModelDescription {
    let local = |name: &str, vr, kind: RealVariable| {
        ScalarVariable::new(name, vr, kind)
            .with_causality(Causality::Local)
            .with_variability(Variability::Continuous)
    };
    let variables = vec![
        ScalarVariable::new("time", 0, real("s"))
            .with_causality(Causality::Independent)
            .with_variability(Variability::Continuous),
        local(
            "x",
            1,
            RealVariable {
                start: Some(1.0),
                ..real("m")
            },
        )
        .with_initial(Initial::Exact),
        local(
            "der(x)",
            2,
            RealVariable {
                derivative: Some(2),
                ..real("m/s")
            },
        )
        .with_initial(Initial::Calculated),
        throttle(3).with_description("Throttle <0..1> & \"collective\""),
        altitude(4),
        parameter(
            "yaw0",
            5,
            RealVariable {
                display_unit: Some("deg".into()),
                start: Some(0.5),
                ..real("rad")
            },
        ),
        parameter(
            "awkward",
            6,
            RealVariable {
                start: Some(0.1 + 0.2),
                ..real("1")
            },
        )
        .with_variability(Variability::Tunable),
        ScalarVariable {
            fmi3_value_reference: Some(ROTORS_FMI3),
            ..parameter(
                "rotors",
                1,
                IntegerVariable {
                    min: Some(1),
                    start: Some(6),
                    ..Default::default()
                },
            )
        },
        ScalarVariable {
            fmi3_value_reference: Some(GROUND_FMI3),
            ..parameter(
                "ground",
                1,
                BooleanVariable {
                    start: Some(true),
                    ..Default::default()
                },
            )
        },
        local("indicator", 7, real("m")).with_initial(Initial::Calculated),
        omega_max(8),
    ];
    let model_variables = ModelVariables { variables };
    let index = |name| model_variables.index_of(name).unwrap();
    let model_structure = ModelStructure {
        outputs: vec![Unknown {
            dependencies_kind: Some(vec![DependencyKind::Dependent, DependencyKind::Constant]),
            ..Unknown::with_dependencies(index("altitude"), vec![index("x"), index("throttle")])
        }],
        derivatives: vec![Unknown::with_dependencies(index("der(x)"), vec![index("x")])],
        initial_unknowns: [index("der(x)"), index("altitude"), index("omega_max")]
            .map(Unknown::new)
            .into(),
        event_indicators: vec![Unknown::new(index("indicator"))],
    };
    let unit = |name: &str, base_unit| Unit::new(name, base_unit);
    let base = BaseUnit::default;
    FmiModelDescription {
        description: Some("Both <versions> & \"one\" model".into()),
        author: Some("model-description tests".into()),
        version: Some("0.1.0".into()),
        license: Some("MIT".into()),
        generation_tool: Some("model-description".into()),
        variable_naming_convention: Some(VariableNamingConvention::Structured),
        number_of_event_indicators: Some(1),
        model_exchange: Some(ModelExchange {
            completed_integrator_step_not_needed: Some(true),
            can_get_and_set_fmu_state: Some(true),
            ..ModelExchange::new("demo")
        }),
        co_simulation: Some(CoSimulation {
            can_handle_variable_communication_step_size: Some(true),
            max_output_derivative_order: Some(1),
            ..CoSimulation::new("demo")
        }),
        fmi3_model_exchange: Some(fmi3::ModelExchange {
            needs_completed_integrator_step: Some(false),
            ..fmi3::ModelExchange::new("demo")
        }),
        fmi3_co_simulation: Some(fmi3::CoSimulation {
            common: fmi3::InterfaceFlags {
                provides_adjoint_derivatives: Some(true),
                ..fmi3::CoSimulation::new("demo").common
            },
            max_output_derivative_order: Some(1),
            has_event_mode: Some(false),
            ..Default::default()
        }),
        unit_definitions: Some(UnitDefinitions {
            units: vec![
                unit("1", base()),
                unit("s", BaseUnit { s: 1, ..base() }),
                unit("m", BaseUnit { m: 1, ..base() }),
                unit(
                    "m/s",
                    BaseUnit {
                        m: 1,
                        s: -1,
                        ..base()
                    },
                ),
                unit("rad", BaseUnit { rad: 1, ..base() })
                    .with_display_unit(DisplayUnit::new("deg", 180.0 / std::f64::consts::PI)),
                unit(
                    "rad/s",
                    BaseUnit {
                        rad: 1,
                        s: -1,
                        ..base()
                    },
                )
                .with_display_unit(DisplayUnit::new("rpm", 30.0 / std::f64::consts::PI)),
            ],
        }),
        log_categories: Some(LogCategories {
            categories: vec![Category::new("logStatusError", "Errors")],
        }),
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(10.0),
            tolerance: None,
            step_size: Some(1e-3),
        }),
        model_variables,
        model_structure,
        ..FmiModelDescription::new("demo", GUID)
    }
}

#[test]
fn fmi3_elements_in_schema_order_with_key_attributes() {
    let md = both_versions();
    let xml = to_xml_fmi3(&md).unwrap();
    assert_eq!(xml, to_xml_fmi3(&md).unwrap(), "deterministic");
    assert!(xml.starts_with(&format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"3.0\" \
         modelName=\"demo\" instantiationToken=\"{GUID}\" description=\"Both &lt;versions&gt; &amp; \
         &quot;one&quot; model\""
    )));
    assert!(xml.ends_with("</fmiModelDescription>\n"));
    let order = [
        "<ModelExchange ",
        "<CoSimulation ",
        "<UnitDefinitions>",
        "<LogCategories>",
        "<DefaultExperiment ",
        "<ModelVariables>",
        "<ModelStructure>",
        "<Output ",
        "<ContinuousStateDerivative ",
        "<InitialUnknown ",
        "<EventIndicator ",
    ];
    let positions: Vec<usize> = order.iter().map(|needle| find(&xml, needle)).collect();
    assert!(positions.windows(2).all(|w| w[0] < w[1]), "{positions:?}\n{xml}");
    for needle in [
        "<ModelExchange modelIdentifier=\"demo\" needsCompletedIntegratorStep=\"false\"/>",
        "<CoSimulation modelIdentifier=\"demo\" providesAdjointDerivatives=\"true\" \
         maxOutputDerivativeOrder=\"1\" hasEventMode=\"false\"/>",
        "<Unit name=\"rad\">\n      <BaseUnit rad=\"1\"/>\n      <DisplayUnit name=\"deg\" factor=\"57.29577951308232\"/>",
        "<DefaultExperiment startTime=\"0\" stopTime=\"10\" stepSize=\"0.001\"/>",
        "<Float64 name=\"time\" valueReference=\"0\" causality=\"independent\" variability=\"continuous\" \
         unit=\"s\"/>",
        "<Float64 name=\"x\" valueReference=\"1\" causality=\"local\" variability=\"continuous\" \
         initial=\"exact\" unit=\"m\" start=\"1\"/>",
        // The state by its value reference, not its index (3).
        "<Float64 name=\"der(x)\" valueReference=\"2\" causality=\"local\" variability=\"continuous\" \
         initial=\"calculated\" unit=\"m/s\" derivative=\"1\"/>",
        "description=\"Throttle &lt;0..1&gt; &amp; &quot;collective&quot;\" causality=\"input\" \
         variability=\"continuous\" unit=\"1\" min=\"0\" max=\"1\" start=\"0.25\"/>",
        "unit=\"rad\" displayUnit=\"deg\" start=\"0.5\"/>",
        "variability=\"tunable\" initial=\"exact\" unit=\"1\" start=\"0.30000000000000004\"/>",
        "<Int32 name=\"rotors\" valueReference=\"1001\" causality=\"parameter\" variability=\"fixed\" \
         initial=\"exact\" min=\"1\" start=\"6\"/>",
        "<Boolean name=\"ground\" valueReference=\"2001\" causality=\"parameter\" variability=\"fixed\" \
         initial=\"exact\" start=\"true\"/>",
        "causality=\"calculatedParameter\" variability=\"fixed\" initial=\"calculated\" unit=\"rad/s\" \
         displayUnit=\"rpm\"/>",
        "<Output valueReference=\"4\" dependencies=\"1 3\" dependenciesKind=\"dependent constant\"/>",
        "<ContinuousStateDerivative valueReference=\"2\" dependencies=\"1\"/>",
        "<InitialUnknown valueReference=\"2\"/>\n    <InitialUnknown valueReference=\"4\"/>\n    \
         <InitialUnknown valueReference=\"8\"/>",
        "<EventIndicator valueReference=\"7\"/>\n  </ModelStructure>",
    ] {
        find(&xml, needle);
    }
    for absent in [
        "guid=",
        "numberOfEventIndicators",
        "ScalarVariable",
        "<Real",
        "completedIntegrator",
    ] {
        assert!(!xml.contains(absent), "{absent} in\n{xml}");
    }
    // And FMI 2.0 writes none of the FMI 3.0 parts.
    let fmi2 = to_xml(&md).unwrap();
    for absent in [
        "<EventIndicator",
        "Float64",
        "1001",
        "needsCompletedIntegratorStep",
        "hasEventMode",
    ] {
        assert!(!fmi2.contains(absent), "{absent} in\n{fmi2}");
    }
}

#[test]
fn fmi3_refuses_what_it_cannot_express() {
    let error = |md: &FmiModelDescription| to_xml_fmi3(md).unwrap_err().to_string();
    let mut shared = both_versions();
    shared.model_variables.variables[7].fmi3_value_reference = None;
    assert!(
        error(&shared).contains("rotors and x have the same FMI 3.0 value reference 1"),
        "{}",
        error(&shared)
    );
    let typed = FmiModelDescription {
        type_definitions: Some(TypeDefinitions::default()),
        ..both_versions()
    };
    assert!(error(&typed).contains("TypeDefinitions"));
    let mut string = both_versions();
    string
        .model_variables
        .variables
        .push(parameter("label", 9, StringVariable::default()));
    assert!(error(&string).contains("label: the FMI 3.0 rendering has no String"));
    let mut dangling = both_versions();
    dangling.model_structure.event_indicators = vec![Unknown::new(99)];
    assert!(error(&dangling).contains("index 99 names no variable"));
}

/// FMPy's view of a variable, FMI 3.0's type name in place of FMI 2.0's.
fn in_fmi3_terms(line: &str) -> String {
    let mut fields: Vec<String> = line.split(' ').map(String::from).collect();
    fields[2] = match fields[2].as_str() {
        "Real" => "Float64".into(),
        "Integer" => "Int32".into(),
        other => other.into(),
    };
    fields[1] = match fields[0].as_str() {
        "rotors" => ROTORS_FMI3.to_string(),
        "ground" => GROUND_FMI3.to_string(),
        _ => fields[1].clone(),
    };
    fields.join(" ")
}

#[test]
fn both_versions_pass_fmpy_validation_and_declare_the_same_variables() {
    let md = both_versions();
    let Some(fmi2) = validate_with_fmpy("both_fmi2", &to_xml(&md).unwrap()) else {
        return;
    };
    let fmi3 = validate_with_fmpy("both_fmi3", &to_xml_fmi3(&md).unwrap()).unwrap();
    // Names, value references (FMI 3.0's own for the two that needed one), types,
    // causalities, variabilities, units and start values, variable by variable.
    // FMI 3.0 declares the independent variable, FMI 2.0 leaves it implicit (src/fmi2.rs).
    let expected: Vec<String> = lines(&fmi2, "variable").into_iter().map(in_fmi3_terms).collect();
    let declared = lines(&fmi3, "variable");
    assert_eq!(declared[0], "time 0 Float64 independent continuous s None");
    assert_eq!(declared[1..], expected);
    assert_eq!(expected.len() + 1, md.model_variables.variables.len());
    for kind in ["start", "output", "initial", "derivative"] {
        assert_eq!(lines(&fmi3, kind), lines(&fmi2, kind), "{kind}");
    }
    assert_eq!(lines(&fmi3, "output"), ["altitude 'x throttle'"]);
    assert_eq!(lines(&fmi3, "event"), ["indicator None"]);
    assert!(lines(&fmi2, "event").is_empty());
}

#[test]
fn fmpy_rejects_fmi3_schema_violations() {
    assert_fmpy_rejects_a_bad_date("fmi3_invalid", both_versions(), to_xml_fmi3);
}
