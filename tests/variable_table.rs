//! The variable table is self-consistent: what the FMI boundary dispatches
//! through and what the model description declares.

use std::collections::HashSet;

use hexacopter::simulator::Simulator;
use hexacopter::variables::{guid, Access, FmuModel, UNITS};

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

#[test]
fn guid_is_stable_and_well_formed() {
    let g = guid::<Simulator>();
    assert_eq!(g, guid::<Simulator>());
    assert_eq!(g.len(), 38);
    assert!(g.starts_with('{') && g.ends_with('}'));
}
