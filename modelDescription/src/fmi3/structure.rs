//! FMI 3.0 `ModelStructure`: the unknowns of the shared model, each its own element
//! and referring to value references where FMI 2.0 uses indices.

use serde::Serialize;

use super::variables::ValueReferences;
use crate::lexical::opt_list;
use crate::{DependencyKind, Error, ModelStructure, Unknown};

/// An unknown of FMI 3.0 (`fmi3Unknown`).
#[derive(Serialize)]
struct Reference {
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(
        rename = "@dependencies",
        serialize_with = "opt_list",
        skip_serializing_if = "Option::is_none"
    )]
    dependencies: Option<Vec<u32>>,
    #[serde(
        rename = "@dependenciesKind",
        serialize_with = "opt_list",
        skip_serializing_if = "Option::is_none"
    )]
    dependencies_kind: Option<Vec<DependencyKind>>,
}

/// `ModelStructure` of FMI 3.0, in the schema's order (no clocked states).
#[derive(Serialize)]
pub(crate) struct Structure {
    #[serde(rename = "Output")]
    outputs: Vec<Reference>,
    #[serde(rename = "ContinuousStateDerivative")]
    derivatives: Vec<Reference>,
    #[serde(rename = "InitialUnknown")]
    initial_unknowns: Vec<Reference>,
    #[serde(rename = "EventIndicator")]
    event_indicators: Vec<Reference>,
}

impl Structure {
    pub(crate) fn of(structure: &ModelStructure, references: &ValueReferences) -> Result<Self, Error> {
        let list = |unknowns: &[Unknown]| -> Result<Vec<Reference>, Error> {
            unknowns
                .iter()
                .map(|u| {
                    Ok(Reference {
                        value_reference: references.at(u.index)?,
                        dependencies: u
                            .dependencies
                            .as_ref()
                            .map(|d| d.iter().map(|&i| references.at(i)).collect())
                            .transpose()?,
                        dependencies_kind: u.dependencies_kind.clone(),
                    })
                })
                .collect()
        };
        Ok(Self {
            outputs: list(&structure.outputs)?,
            derivatives: list(&structure.derivatives)?,
            initial_unknowns: list(&structure.initial_unknowns)?,
            event_indicators: list(&structure.event_indicators)?,
        })
    }
}
