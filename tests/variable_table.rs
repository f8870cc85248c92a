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

/// The GUID is a hash of the interface (src/variables/guid.rs): refactorings
/// that keep the interface keep this exact value (the model description built
/// by `cargo xtask fmu` carries it, and importers key on it); a change of the
/// interface changes it, and then this line with it, deliberately.
#[test]
fn guid_is_pinned_to_the_interface() {
    assert_eq!(guid::<Simulator>(), "{684f23ac-7b11-564a-f123-1c414b76b171}");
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
