//! Renders complete model descriptions as FMI 2.0, checks the text, and validates them
//! with FMPy (FMI 2.0 XSD via lxml plus FMPy's own model checks).

mod common;

use common::{
    altitude, assert_fmpy_rejects_a_bad_date, find, omega_max, parameter, real, throttle, validate_with_fmpy,
};
use model_description::*;

const AWKWARD: [f64; 4] = [1.355525e-4, 0.1 + 0.2, 1e-300, 6.02e23];

/// Co-Simulation description: time, parameters of every type, one input, one output.
fn co_simulation() -> FmiModelDescription {
    let rad = BaseUnit {
        rad: 1,
        ..Default::default()
    };
    let rad_per_s = BaseUnit {
        rad: 1,
        s: -1,
        ..Default::default()
    };
    let mut variables = vec![
        ScalarVariable::new("time", 0, real("s"))
            .with_causality(Causality::Independent)
            .with_variability(Variability::Continuous),
        parameter(
            "yaw0",
            1,
            RealVariable {
                declared_type: Some("Angle".into()),
                display_unit: Some("deg".into()),
                start: Some(0.5),
                ..real("rad")
            },
        )
        .with_description("Initial yaw angle"),
        throttle(2).with_description("Throttle <0..1> & \"collective\" 'command'"),
        altitude(3),
        parameter(
            "mode",
            4,
            EnumerationVariable {
                declared_type: "FlightMode".into(),
                start: Some(2),
                ..Default::default()
            },
        ),
        parameter(
            "rotors",
            5,
            IntegerVariable {
                min: Some(1),
                start: Some(6),
                ..Default::default()
            },
        ),
        parameter(
            "ground",
            6,
            BooleanVariable {
                start: Some(true),
                ..Default::default()
            },
        ),
        parameter(
            "label",
            7,
            StringVariable {
                start: Some("hexa & co".into()),
                ..Default::default()
            },
        ),
        omega_max(8),
    ];
    for (i, value) in AWKWARD.into_iter().enumerate() {
        let kind = RealVariable {
            start: Some(value),
            ..Default::default()
        };
        variables.push(
            parameter(&format!("awkward{i}"), 10 + i as u32, kind).with_variability(Variability::Tunable),
        );
    }
    let model_variables = ModelVariables { variables };
    let index = |name| model_variables.index_of(name).unwrap();
    let model_structure = ModelStructure {
        outputs: vec![Unknown::with_dependencies(index("altitude"), vec![])],
        initial_unknowns: vec![
            Unknown {
                dependencies_kind: Some(vec![DependencyKind::Dependent, DependencyKind::Dependent]),
                ..Unknown::with_dependencies(index("altitude"), vec![index("yaw0"), index("throttle")])
            },
            Unknown::new(index("omega_max")),
        ],
        ..Default::default()
    };

    FmiModelDescription {
        description: Some("Hexacopter <test> & \"friends\"".into()),
        author: Some("model-description tests".into()),
        version: Some("0.1.0".into()),
        generation_tool: Some("model-description".into()),
        generation_date_and_time: Some("2026-01-01T00:00:00Z".into()),
        variable_naming_convention: Some(VariableNamingConvention::Flat),
        number_of_event_indicators: Some(0),
        co_simulation: Some(CoSimulation {
            can_handle_variable_communication_step_size: Some(true),
            can_get_and_set_fmu_state: Some(true),
            can_serialize_fmu_state: Some(true),
            max_output_derivative_order: Some(0),
            can_run_asynchronuously: Some(false),
            ..CoSimulation::new("hexacopter")
        }),
        unit_definitions: Some(UnitDefinitions {
            units: vec![
                Unit::new("1", BaseUnit::default()),
                Unit::new(
                    "s",
                    BaseUnit {
                        s: 1,
                        ..Default::default()
                    },
                ),
                Unit::new(
                    "m",
                    BaseUnit {
                        m: 1,
                        ..Default::default()
                    },
                ),
                Unit::new(
                    "N",
                    BaseUnit {
                        kg: 1,
                        m: 1,
                        s: -2,
                        ..Default::default()
                    },
                ),
                Unit::new("rad", rad)
                    .with_display_unit(DisplayUnit::new("deg", 180.0 / std::f64::consts::PI)),
                Unit::new("rad/s", rad_per_s)
                    .with_display_unit(DisplayUnit::new("rpm", 30.0 / std::f64::consts::PI))
                    .with_display_unit(DisplayUnit::new("deg/s", 180.0 / std::f64::consts::PI)),
                Unit::new(
                    "degC",
                    BaseUnit {
                        k: 1,
                        offset: Some(273.15),
                        ..Default::default()
                    },
                ),
            ],
        }),
        type_definitions: Some(TypeDefinitions {
            simple_types: vec![
                SimpleType {
                    name: "Angle".into(),
                    description: None,
                    kind: SimpleTypeKind::Real(RealType {
                        quantity: Some("Angle".into()),
                        unit: Some("rad".into()),
                        display_unit: Some("deg".into()),
                        ..Default::default()
                    }),
                },
                SimpleType {
                    name: "FlightMode".into(),
                    description: Some("Flight controller mode".into()),
                    kind: SimpleTypeKind::Enumeration(EnumerationType {
                        quantity: None,
                        items: vec![
                            Item::new("idle", 1, "Rotors stopped"),
                            Item::new("hover", 2, "Hold position"),
                            Item::new("manual", 3, "Direct <throttle> control"),
                        ],
                    }),
                },
                SimpleType {
                    name: "Flag".into(),
                    description: None,
                    kind: SimpleTypeKind::Boolean,
                },
            ],
        }),
        log_categories: Some(LogCategories {
            categories: vec![
                Category::new("logStatusError", "Errors"),
                Category {
                    name: "logAll".into(),
                    description: None,
                },
            ],
        }),
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(10.0),
            tolerance: Some(1e-6),
            step_size: Some(1e-3),
        }),
        model_structure,
        model_variables,
        ..FmiModelDescription::new("hexacopter", "{8c4e810f-3df3-4a00-8276-176fa3c9f9e0}")
    }
}

/// Model Exchange description with a continuous state and its derivative.
fn model_exchange() -> FmiModelDescription {
    let state = RealVariable {
        start: Some(1.0),
        ..real("m")
    };
    let derivative = RealVariable {
        derivative: Some(2),
        ..Default::default()
    };
    FmiModelDescription {
        variable_naming_convention: Some(VariableNamingConvention::Structured),
        model_exchange: Some(ModelExchange {
            completed_integrator_step_not_needed: Some(true),
            provides_directional_derivative: Some(false),
            ..ModelExchange::new("decay")
        }),
        co_simulation: Some(CoSimulation::new("decay")),
        unit_definitions: Some(UnitDefinitions {
            units: vec![Unit::new(
                "m",
                BaseUnit {
                    m: 1,
                    ..Default::default()
                },
            )],
        }),
        model_variables: ModelVariables {
            variables: vec![
                ScalarVariable::new("time", 0, RealVariable::default())
                    .with_causality(Causality::Independent)
                    .with_variability(Variability::Continuous),
                ScalarVariable::new("x", 1, state).with_initial(Initial::Exact),
                ScalarVariable::new("der(x)", 2, derivative).with_initial(Initial::Calculated),
            ],
        },
        model_structure: ModelStructure {
            derivatives: vec![Unknown::with_dependencies(3, vec![2])],
            initial_unknowns: vec![Unknown::with_dependencies(3, vec![2])],
            ..Default::default()
        },
        ..FmiModelDescription::new("decay", "{00000000-0000-0000-0000-000000000001}")
    }
}

#[test]
fn elements_in_schema_order_with_key_attributes() {
    let xml = to_xml(&co_simulation()).unwrap();
    assert!(xml
        .starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\""));
    assert!(xml.ends_with("</fmiModelDescription>\n"));

    let order = [
        "<CoSimulation ",
        "<UnitDefinitions>",
        "<TypeDefinitions>",
        "<LogCategories>",
        "<DefaultExperiment ",
        "<ModelVariables>",
        "<ModelStructure>",
        "<Outputs>",
        "<InitialUnknowns>",
    ];
    let positions: Vec<usize> = order.iter().map(|needle| find(&xml, needle)).collect();
    assert!(positions.windows(2).all(|w| w[0] < w[1]), "{positions:?}\n{xml}");

    for needle in [
        "\n  <CoSimulation modelIdentifier=\"hexacopter\" canHandleVariableCommunicationStepSize=\"true\"",
        "canRunAsynchronuously=\"false\"",
        "modelName=\"hexacopter\" guid=\"{8c4e810f-3df3-4a00-8276-176fa3c9f9e0}\"",
        "description=\"Hexacopter &lt;test&gt; &amp; &quot;friends&quot;\"",
        "generationDateAndTime=\"2026-01-01T00:00:00Z\" variableNamingConvention=\"flat\"",
        "<Unit name=\"1\">\n      <BaseUnit/>\n    </Unit>",
        "<BaseUnit kg=\"1\" m=\"1\" s=\"-2\"/>",
        "<BaseUnit K=\"1\" offset=\"273.15\"/>",
        "<Unit name=\"rad\">\n      <BaseUnit rad=\"1\"/>\n      <DisplayUnit name=\"deg\" factor=\"57.29577951308232\"/>\n    </Unit>",
        "<DisplayUnit name=\"rpm\" factor=\"9.549296585513721\"/>\n      <DisplayUnit name=\"deg/s\" factor=\"57.29577951308232\"/>",
        "<SimpleType name=\"Angle\">\n      <Real quantity=\"Angle\" unit=\"rad\" displayUnit=\"deg\"/>",
        "<Item name=\"manual\" value=\"3\" description=\"Direct &lt;throttle&gt; control\"/>",
        "<SimpleType name=\"Flag\">\n      <Boolean/>\n    </SimpleType>",
        "<Category name=\"logAll\"/>",
        "<DefaultExperiment startTime=\"0\" stopTime=\"10\" tolerance=\"1e-6\" stepSize=\"0.001\"/>",
        "causality=\"parameter\" variability=\"fixed\" initial=\"exact\">\n      <Real declaredType=\"Angle\" unit=\"rad\" displayUnit=\"deg\" start=\"0.5\"/>",
        "description=\"Throttle &lt;0..1&gt; &amp; &quot;collective&quot; 'command'\" causality=\"input\"",
        "<Real unit=\"1\" min=\"0\" max=\"1\" start=\"0.25\"/>",
        "causality=\"output\" variability=\"continuous\" initial=\"calculated\">\n      <Real unit=\"m\"/>",
        "<Enumeration declaredType=\"FlightMode\" start=\"2\"/>",
        "<Integer min=\"1\" start=\"6\"/>",
        "<Boolean start=\"true\"/>",
        "<String start=\"hexa &amp; co\"/>",
        "causality=\"calculatedParameter\" variability=\"fixed\" initial=\"calculated\">",
        "<Real start=\"0.0001355525\"/>",
        "<Real start=\"0.30000000000000004\"/>",
        "<Real start=\"1e-300\"/>",
        "<Real start=\"6.02e23\"/>",
        // Indices of FMI 2.0, the implicit time not counted (src/fmi2.rs).
        "<Outputs>\n      <Unknown index=\"3\" dependencies=\"\"/>\n    </Outputs>",
        "<Unknown index=\"3\" dependencies=\"1 2\" dependenciesKind=\"dependent dependent\"/>",
        "<Unknown index=\"8\"/>",
    ] {
        find(&xml, needle);
    }
    assert!(!xml.contains("Derivatives") && !xml.contains("ModelExchange"));
    assert!(!xml.contains("reinit") && !xml.contains("derivative="));
    // FMI 2.0 leaves the independent variable implicit.
    assert!(!xml.contains("name=\"time\"") && !xml.contains("independent"));
}

#[test]
fn rendering_is_deterministic() {
    assert_eq!(
        to_xml(&co_simulation()).unwrap(),
        to_xml(&co_simulation()).unwrap()
    );
}

#[test]
fn model_exchange_with_derivatives() {
    let xml = to_xml(&model_exchange()).unwrap();
    let me = find(
        &xml,
        "<ModelExchange modelIdentifier=\"decay\" completedIntegratorStepNotNeeded=\"true\"",
    );
    assert!(me < find(&xml, "<CoSimulation modelIdentifier=\"decay\"/>"));
    // The implicit time not counted (src/fmi2.rs).
    find(&xml, "<Real derivative=\"1\"/>");
    find(
        &xml,
        "<Derivatives>\n      <Unknown index=\"2\" dependencies=\"1\"/>\n    </Derivatives>",
    );
}

#[test]
fn awkward_doubles_round_trip() {
    for value in AWKWARD {
        let text = format_f64(value);
        assert_eq!(text.parse::<f64>().unwrap().to_bits(), value.to_bits(), "{text}");
    }
}

#[test]
fn co_simulation_passes_fmpy_validation() {
    let Some(report) = validate_with_fmpy("co_simulation", &to_xml(&co_simulation()).unwrap()) else {
        return;
    };
    for line in [
        "output altitude ''",
        "initial altitude 'yaw0 throttle'",
        "initial omega_max None",
        "start throttle 0.25",
    ] {
        assert!(
            report.lines().any(|l| l == line),
            "{line:?} missing from {report}"
        );
    }
    // FMPy reads the awkward start values back bit for bit.
    for (i, value) in AWKWARD.into_iter().enumerate() {
        let prefix = format!("start awkward{i} ");
        let line = report.lines().find(|l| l.starts_with(&prefix)).unwrap();
        let read: f64 = line[prefix.len()..].parse().unwrap();
        assert_eq!(read.to_bits(), value.to_bits(), "{line}");
    }
}

#[test]
fn model_exchange_passes_fmpy_validation() {
    let Some(report) = validate_with_fmpy("model_exchange", &to_xml(&model_exchange()).unwrap()) else {
        return;
    };
    assert!(report.lines().any(|l| l == "derivative der(x) 'x'"), "{report}");
}

#[test]
fn fmpy_rejects_schema_violations() {
    assert_fmpy_rejects_a_bad_date("invalid", model_exchange(), to_xml);
}
