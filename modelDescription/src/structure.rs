//! `ModelStructure`: outputs, state derivatives, initial unknowns and event indicators
//! with their dependencies.

use std::fmt;

use serde::{Serialize, Serializer};

use crate::lexical::opt_list;

/// `ModelStructure` element. FMI 2.0 writes each list as its element (`Outputs`,
/// `Derivatives`, `InitialUnknowns`) holding `Unknown`s, omitted when empty; FMI 3.0
/// writes one element per unknown (`Output`, `ContinuousStateDerivative`,
/// `InitialUnknown`, `EventIndicator`) that refers to value references.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct ModelStructure {
    /// `Outputs`: exactly the variables with causality output, in index order.
    #[serde(
        rename = "Outputs",
        serialize_with = "unknowns",
        skip_serializing_if = "Vec::is_empty"
    )]
    pub outputs: Vec<Unknown>,
    /// `Derivatives`: the state derivatives (variables with a `derivative` attribute).
    #[serde(
        rename = "Derivatives",
        serialize_with = "unknowns",
        skip_serializing_if = "Vec::is_empty"
    )]
    pub derivatives: Vec<Unknown>,
    /// `InitialUnknowns`: outputs with initial approx/calculated, calculated
    /// parameters, and approx/calculated states and derivatives, in index order.
    #[serde(
        rename = "InitialUnknowns",
        serialize_with = "unknowns",
        skip_serializing_if = "Vec::is_empty"
    )]
    pub initial_unknowns: Vec<Unknown>,
    /// FMI 3.0 `EventIndicator`s: the variables whose values
    /// `fmi3GetEventIndicators` returns, in its order (continuous Reals, not initial
    /// unknowns). FMI 2.0 has only their number, `numberOfEventIndicators`.
    #[serde(skip)]
    pub event_indicators: Vec<Unknown>,
}

/// An `Unknown`: a variable (by 1-based index) and what it depends on.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct Unknown {
    /// `index`: 1-based index into `ModelVariables`.
    #[serde(rename = "@index")]
    pub index: u32,
    /// `dependencies`: `None` means "may depend on all knowns" (attribute omitted),
    /// `Some(vec![])` means "depends on nothing" (`dependencies=""`).
    #[serde(
        rename = "@dependencies",
        serialize_with = "opt_list",
        skip_serializing_if = "Option::is_none"
    )]
    pub dependencies: Option<Vec<u32>>,
    /// `dependenciesKind`, one entry per dependency; requires `dependencies`.
    #[serde(
        rename = "@dependenciesKind",
        serialize_with = "opt_list",
        skip_serializing_if = "Option::is_none"
    )]
    pub dependencies_kind: Option<Vec<DependencyKind>>,
}

impl Unknown {
    /// An unknown with unspecified dependencies.
    pub fn new(index: u32) -> Self {
        Self {
            index,
            dependencies: None,
            dependencies_kind: None,
        }
    }

    /// An unknown with the given dependencies (an empty list means "depends on nothing").
    pub fn with_dependencies(index: u32, dependencies: Vec<u32>) -> Self {
        Self {
            index,
            dependencies: Some(dependencies),
            dependencies_kind: None,
        }
    }
}

/// An entry of `dependenciesKind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DependencyKind {
    /// `"dependent"`: no particular structure.
    Dependent,
    /// `"constant"`: constant factor.
    Constant,
    /// `"fixed"`: factor fixed after initialization.
    Fixed,
    /// `"tunable"`: factor changes only at events (tunable parameters).
    Tunable,
    /// `"discrete"`: factor changes only at events.
    Discrete,
}

impl fmt::Display for DependencyKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Dependent => "dependent",
            Self::Constant => "constant",
            Self::Fixed => "fixed",
            Self::Tunable => "tunable",
            Self::Discrete => "discrete",
        })
    }
}

/// Serializes a list of unknowns as an element holding `Unknown` children.
fn unknowns<S: Serializer>(unknowns: &[Unknown], serializer: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct List<'a> {
        #[serde(rename = "Unknown")]
        unknowns: &'a [Unknown],
    }
    List { unknowns }.serialize(serializer)
}
