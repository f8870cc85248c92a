//! The variable table is self-consistent: what the FMI boundary dispatches
//! through and what the model description declares.

use std::collections::HashSet;

use hexacopter::fmus::controller::Controller;
use hexacopter::fmus::wind::WindField;
use hexacopter::simulator::Simulator;
use hexacopter::variables::{
    fmi2_value_reference, guid, model_description_xml_fmi3, Access, FmuModel, FMI3_BLOCK, UNITS,
};

#[test]
fn names_and_value_references_are_unique() {
    let table = Simulator::variables();
    let mut names = HashSet::new();
    let mut refs = HashSet::new();
    for v in &table {
        assert!(names.insert(v.name.to_string()), "duplicate name {}", v.name);
        assert!(
            refs.insert((v.base_type(), v.value_reference)),
            "duplicate VR of {}",
            v.name
        );
        assert!(!v.description.is_empty(), "{} has no description", v.name);
    }
}

#[test]
fn every_unit_and_display_unit_is_defined() {
    for v in Simulator::variables() {
        if let Access::Real { .. } = v.access {
            let unit = UNITS.iter().find(|u| u.name == v.unit);
            let unit = unit.unwrap_or_else(|| panic!("unit {} of {} is not defined", v.unit, v.name));
            if let Some(display) = v.display_unit {
                assert!(
                    unit.display.iter().any(|(d, _)| *d == display),
                    "{display} of {}",
                    v.name
                );
            }
        }
    }
}

#[test]
fn start_values_lie_within_their_ranges() {
    let defaults = Simulator::default();
    for v in Simulator::variables().iter().filter(|v| v.is_settable()) {
        let value = match v.access {
            Access::Real { get, .. } => get(&defaults),
            Access::Integer { get, .. } => get(&defaults).into(),
            Access::Boolean { get, .. } => f64::from(get(&defaults)),
        };
        assert!(
            v.min.is_none_or(|m| value >= m) && v.max.is_none_or(|m| value <= m),
            "{}",
            v.name
        );
    }
}

/// The GUID is a hash of the interface (src/variables/guid.rs): refactorings
/// that keep the interface keep this exact value (the model description built
/// by `cargo xtask fmu` carries it, and importers key on it); a change of the
/// interface changes it, and then this line with it, deliberately.
#[test]
fn guid_is_pinned_to_the_interface() {
    assert_eq!(guid::<Simulator>(), "{3f6c2886-ed11-0164-95f3-dc355dbe53f2}");
}

/// FMI 3.0 wants value references unique across all types: each table's
/// FMI 2.0 numbers stay below the block size, so that the FMI 3.0 numbers
/// (the type's block plus the FMI 2.0 number) are unique and map back.
fn fmi3_value_references_are_unique_and_map_back<M: FmuModel>() {
    let table = M::variables();
    let mut seen = HashSet::new();
    for v in &table {
        assert!(
            v.value_reference < FMI3_BLOCK,
            "{} is beyond the FMI 3.0 block",
            v.name
        );
        let fmi3 = v.fmi3_value_reference();
        assert!(
            seen.insert(fmi3),
            "FMI 3.0 value reference {fmi3} of {} taken",
            v.name
        );
        assert_eq!(fmi2_value_reference(v.base_type(), fmi3), Some(v.value_reference));
    }
    // The FMI 3.0 rendering checks them too, and refuses what it cannot express.
    assert!(model_description_xml_fmi3::<M>().contains("fmiVersion=\"3.0\""));
}

#[test]
fn every_table_has_unique_fmi3_value_references() {
    fmi3_value_references_are_unique_and_map_back::<Simulator>();
    fmi3_value_references_are_unique_and_map_back::<Controller>();
    fmi3_value_references_are_unique_and_map_back::<WindField>();
}

/// FMI 3.0 requires exactly one independent variable; each table's is `time`,
/// Real value reference 0 (free in all three, so no number changed), never settable.
fn time_is_the_one_independent_variable<M: FmuModel>() {
    let table = M::variables();
    let independent: Vec<_> = table.iter().filter(|v| v.independent).collect();
    assert_eq!(independent.len(), 1);
    let time = independent[0];
    assert_eq!(
        (time.name.as_ref(), time.value_reference, time.unit),
        ("time", 0, "s")
    );
    assert!(!time.is_settable() && matches!(time.access, Access::Real { set: None, .. }));
}

#[test]
fn every_table_has_time_as_its_independent_variable() {
    time_is_the_one_independent_variable::<Simulator>();
    time_is_the_one_independent_variable::<Controller>();
    time_is_the_one_independent_variable::<WindField>();
}

/// The table's event indicators are the ones Model Exchange reports, in its
/// order: on the ground at rest, and flying.
#[test]
fn the_event_indicator_variables_are_the_model_exchange_ones() {
    let table = Simulator::variables();
    let getters: Vec<_> = table
        .iter()
        .filter(|v| v.event_indicator)
        .map(|v| match v.access {
            Access::Real { get, .. } => get,
            _ => panic!("{} is an event indicator but not Real", v.name),
        })
        .collect();
    assert_eq!(getters.len(), Simulator::EVENT_INDICATOR_COUNT);
    let mut sim = Simulator::default();
    FmuModel::initialize(&mut sim, 0.0).unwrap();
    let mut x = vec![0.0; Simulator::STATE_COUNT];
    for z in [0.0, 2.5] {
        FmuModel::continuous_states(&sim, &mut x);
        x[2] = z;
        FmuModel::set_continuous_states(&mut sim, &x).unwrap();
        let mut expected = vec![0.0; Simulator::EVENT_INDICATOR_COUNT];
        FmuModel::event_indicators(&mut sim, &mut expected);
        let read: Vec<f64> = getters.iter().map(|get| get(&sim)).collect();
        assert_eq!(read, expected, "z = {z}");
    }
}

/// A UUID in registry format: braces around 8-4-4-4-12 lowercase hex digits.
#[test]
fn guid_is_well_formed() {
    let g = guid::<Simulator>();
    let inner = g
        .strip_prefix('{')
        .and_then(|g| g.strip_suffix('}'))
        .unwrap_or_else(|| panic!("{g} is not in braces"));
    let groups: Vec<&str> = inner.split('-').collect();
    assert_eq!(
        groups.iter().map(|group| group.len()).collect::<Vec<_>>(),
        [8, 4, 4, 4, 12],
        "{g}"
    );
    assert!(
        groups.iter().all(|group| group
            .bytes()
            .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))),
        "{g}"
    );
}

/// FMI 2.0 leaves `time` implicit (modelDescription/src/fmi2.rs): its value
/// reference is unknown to FMI 2.0's fmi2GetReal, as any undeclared one, and
/// FMI 3.0's fmi3GetFloat64 reads it.
#[test]
fn time_is_a_variable_of_fmi3_only() {
    use hexacopter::fmi2::instance::Instance;
    use hexacopter::fmi2::logger::Logger;
    use hexacopter::fmi2::states::Interface;
    use hexacopter::variables::BaseType;
    let read = |logger: Logger| {
        let mut inst = Instance::<Simulator>::new(Interface::CoSimulation, logger);
        let mut value = [f64::NAN];
        let read = |access: &Access<Simulator>, m: &Simulator| match access {
            Access::Real { get, .. } => Some(get(m)),
            _ => None,
        };
        inst.get(BaseType::Real, &[0], &mut value, read).map(|_| value[0])
    };
    let fmi2 = read(Logger::new(None, std::ptr::null_mut(), "test", false));
    assert_eq!(fmi2.unwrap_err().message, "unknown Real value reference 0");
    assert_eq!(
        read(Logger::fmi3(None, std::ptr::null_mut(), false)).unwrap(),
        0.0
    );
    // The FMI 2.0 description declares no variable with it.
    let xml = hexacopter::variables::model_description_xml::<Simulator>();
    assert!(!xml.contains("valueReference=\"0\" description=\"Simulation time\""));
    assert!(!xml.contains("independent"));
}
