//! FMI 2.0's view of the shared model: the independent variable left implicit.
//!
//! FMI 3.0 requires the independent variable to be declared; FMI 2.0 does not
//! (section 2.2.7: "If no variable is defined as independent, it is
//! implicitly present with name = time and unit = s") and forbids it a
//! `start`. The FMI Library (the Open Simulation Platform's libcosim,
//! OMSimulator and other importers build on it) reports an explicit one at
//! error level: "Start attribute is required for this causality, variability
//! and initial combination". So the FMI 2.0 rendering leaves it out where the
//! implicit one means the same: named `time`, in s (or without a unit), and
//! referred to by no `derivative` or `ModelStructure` entry. The indices of
//! the variables after it move down by one, and every reference to them with
//! them.

use std::borrow::Cow;

use crate::{Causality, FmiModelDescription, Unknown, VariableType};

/// `md` as FMI 2.0 declares it: without its independent variable where the
/// implicit one means the same (see the module documentation), else as it is.
pub fn with_implicit_time(md: &FmiModelDescription) -> Cow<'_, FmiModelDescription> {
    let variables = &md.model_variables.variables;
    let Some(position) = variables.iter().position(|v| {
        let unit = match &v.kind {
            VariableType::Real(real) => real.unit.as_deref(),
            _ => return false,
        };
        v.causality == Some(Causality::Independent) && v.name == "time" && matches!(unit, None | Some("s"))
    }) else {
        return Cow::Borrowed(md);
    };
    // 1-based, as FMI 2.0's indices.
    let removed = position as u32 + 1;
    let structure = &md.model_structure;
    let unknowns = [
        &structure.outputs,
        &structure.derivatives,
        &structure.initial_unknowns,
    ];
    let referenced = variables.iter().any(|v| match &v.kind {
        VariableType::Real(real) => real.derivative == Some(removed),
        _ => false,
    }) || unknowns
        .iter()
        .flat_map(|list| list.iter())
        .any(|u| u.index == removed || u.dependencies.iter().flatten().any(|&d| d == removed));
    if referenced {
        return Cow::Borrowed(md);
    }
    let moved = |index: u32| if index > removed { index - 1 } else { index };
    let renumber = |list: &[Unknown]| -> Vec<Unknown> {
        list.iter()
            .map(|u| Unknown {
                index: moved(u.index),
                dependencies: u
                    .dependencies
                    .as_ref()
                    .map(|d| d.iter().map(|&i| moved(i)).collect()),
                ..u.clone()
            })
            .collect()
    };
    let mut fmi2 = md.clone();
    fmi2.model_variables.variables.remove(position);
    for v in &mut fmi2.model_variables.variables {
        if let VariableType::Real(real) = &mut v.kind {
            real.derivative = real.derivative.map(moved);
        }
    }
    fmi2.model_structure.outputs = renumber(&structure.outputs);
    fmi2.model_structure.derivatives = renumber(&structure.derivatives);
    fmi2.model_structure.initial_unknowns = renumber(&structure.initial_unknowns);
    Cow::Owned(fmi2)
}

#[cfg(test)]
mod tests {
    use super::with_implicit_time;
    use crate::*;

    fn real(name: &str, vr: u32, causality: Causality, unit: &str) -> ScalarVariable {
        ScalarVariable::new(
            name,
            vr,
            RealVariable {
                unit: Some(unit.into()),
                ..Default::default()
            },
        )
        .with_causality(causality)
    }

    /// time, then a state x (index 2), its derivative (index 3, derivative =
    /// 2) and an output y (index 4) depending on x.
    fn model(time_unit: &str) -> FmiModelDescription {
        let mut der = real("der(x)", 2, Causality::Local, "m/s");
        if let VariableType::Real(r) = &mut der.kind {
            r.derivative = Some(2);
        }
        FmiModelDescription {
            model_variables: ModelVariables {
                variables: vec![
                    real("time", 0, Causality::Independent, time_unit),
                    real("x", 1, Causality::Local, "m"),
                    der,
                    real("y", 3, Causality::Output, "m"),
                ],
            },
            model_structure: ModelStructure {
                outputs: vec![Unknown::with_dependencies(4, vec![2])],
                derivatives: vec![Unknown::new(3)],
                initial_unknowns: vec![Unknown::new(2), Unknown::new(3), Unknown::new(4)],
                event_indicators: vec![],
            },
            ..FmiModelDescription::new("m", "{0}")
        }
    }

    #[test]
    fn time_goes_and_every_index_after_it_moves_down() {
        let md = model("s");
        let fmi2 = with_implicit_time(&md);
        let names: Vec<_> = fmi2
            .model_variables
            .variables
            .iter()
            .map(|v| v.name.as_str())
            .collect();
        assert_eq!(names, ["x", "der(x)", "y"]);
        let VariableType::Real(der) = &fmi2.model_variables.variables[1].kind else {
            panic!("der(x) is Real")
        };
        assert_eq!(der.derivative, Some(1));
        let s = &fmi2.model_structure;
        assert_eq!(
            (s.outputs[0].index, s.outputs[0].dependencies.clone()),
            (3, Some(vec![1]))
        );
        assert_eq!(s.derivatives[0].index, 2);
        let initial: Vec<_> = s.initial_unknowns.iter().map(|u| u.index).collect();
        assert_eq!(initial, [1, 2, 3]);
        // FMI 3.0 keeps it.
        assert!(to_xml_fmi3(&md).unwrap().contains("name=\"time\""));
        assert!(!to_xml(&md).unwrap().contains("name=\"time\""));
    }

    #[test]
    fn an_independent_variable_that_is_not_the_implicit_one_stays() {
        let md = model("ms");
        assert_eq!(*with_implicit_time(&md), md);
        let mut referenced = model("s");
        referenced.model_structure.outputs[0].dependencies = Some(vec![1, 2]);
        assert_eq!(*with_implicit_time(&referenced), referenced);
    }
}
