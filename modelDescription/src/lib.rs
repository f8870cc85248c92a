//! Serde types for the model description (`modelDescription.xml`) and its
//! rendering to XML with quick-xml, as FMI 2.0 ([`to_xml`]) and as FMI 3.0
//! ([`to_xml_fmi3`]) from the same model.
//!
//! Field names are Rust-style; serde renames map them to the attribute and element
//! names of the FMI 2.0 schema (`fmi2ModelDescription.xsd`). What FMI 3.0 names or
//! lays out differently is translated by its rendering ([`fmi3`]), except the
//! interface elements: their capability flags differ, so each version has its own
//! types. Optional attributes are `Option`s and are omitted when `None`, so the
//! schema's defaults apply. Children are declared in the order the schema requires.
//!
//! ```
//! use model_description::*;
//!
//! let md = FmiModelDescription {
//!     co_simulation: Some(CoSimulation::new("demo")),
//!     model_variables: ModelVariables {
//!         variables: vec![ScalarVariable::new("time", 0, RealVariable::default())
//!             .with_causality(Causality::Independent)
//!             .with_variability(Variability::Continuous)],
//!     },
//!     ..FmiModelDescription::new("demo", "{00000000-0000-0000-0000-000000000000}")
//! };
//! let xml = to_xml(&md).unwrap();
//! assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription"));
//! let fmi3 = to_xml_fmi3(&md).unwrap();
//! assert!(fmi3.contains("<Float64 name=\"time\" valueReference=\"0\" causality=\"independent\""));
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod capabilities;
mod document;
mod error;
pub mod fmi2;
pub mod fmi3;
mod lexical;
mod model;
mod render;
mod structure;
mod types;
mod units;
mod variables;

pub use capabilities::{fmi3_counterpart, Counterpart, FlagError, FlagValue};
pub use error::Error;
pub use lexical::format_f64;
pub use model::{
    Category, CoSimulation, DefaultExperiment, FmiModelDescription, FmiVersion, LogCategories, ModelExchange,
    VariableNamingConvention,
};
pub use render::{to_xml, to_xml_fmi3};
pub use structure::{DependencyKind, ModelStructure, Unknown};
pub use types::{EnumerationType, IntegerType, Item, RealType, SimpleType, SimpleTypeKind, TypeDefinitions};
pub use units::{BaseUnit, DisplayUnit, Unit, UnitDefinitions};
pub use variables::{
    BooleanVariable, Causality, EnumerationVariable, Initial, IntegerVariable, ModelVariables, RealVariable,
    ScalarVariable, StringVariable, Variability, VariableType,
};
