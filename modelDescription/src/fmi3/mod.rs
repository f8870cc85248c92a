//! FMI 3.0: its interface elements, whose capability flags differ from FMI 2.0's,
//! and the FMI 3.0 view of the shared model that [`to_xml_fmi3`](crate::to_xml_fmi3)
//! renders.

mod interfaces;
mod structure;
mod variables;

use serde::Serialize;

pub use interfaces::{CoSimulation, InterfaceFlags, ModelExchange};

use crate::document::{Document, Provenance};
use crate::{Error, FmiModelDescription, FmiVersion};

/// The attributes of an FMI 3.0 `fmiModelDescription`.
#[derive(Serialize)]
struct Head<'a> {
    #[serde(rename = "@fmiVersion")]
    fmi_version: FmiVersion,
    #[serde(rename = "@modelName")]
    model_name: &'a str,
    /// FMI 2.0's `guid`: the binary checks the same string in either version.
    #[serde(rename = "@instantiationToken")]
    instantiation_token: &'a str,
    #[serde(flatten)]
    provenance: Provenance<'a>,
}

/// The FMI 3.0 document of `md`.
pub(crate) fn document(md: &FmiModelDescription) -> Result<impl Serialize + '_, Error> {
    if md.type_definitions.is_some() {
        return Err(Error::model("the FMI 3.0 rendering has no TypeDefinitions"));
    }
    let references = variables::ValueReferences::of(&md.model_variables)?;
    Ok(Document {
        head: Head {
            fmi_version: FmiVersion::V3_0,
            model_name: &md.model_name,
            instantiation_token: &md.guid,
            provenance: Provenance::of(md),
        },
        model_exchange: md.fmi3_model_exchange.as_ref(),
        co_simulation: md.fmi3_co_simulation.as_ref(),
        unit_definitions: md.unit_definitions.as_ref(),
        type_definitions: None,
        log_categories: md.log_categories.as_ref(),
        default_experiment: md.default_experiment.as_ref(),
        model_variables: variables::Variables::of(&md.model_variables, &references)?,
        model_structure: structure::Structure::of(&md.model_structure, &references)?,
    })
}
