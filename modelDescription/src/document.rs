//! The layout of `modelDescription.xml` that FMI 2.0 and FMI 3.0 share: the root's
//! provenance attributes and its children in the schema's order. Each version fills
//! in what differs (the version attributes, the interface elements, the variables
//! and the model structure); everything else is borrowed from the one model.

use serde::{Serialize, Serializer};

use crate::{
    DefaultExperiment, FmiModelDescription, FmiVersion, LogCategories, ModelStructure, ModelVariables,
    TypeDefinitions, UnitDefinitions, VariableNamingConvention,
};

/// The attributes of `fmiModelDescription` that both versions have, between the
/// version-specific ones at the start and (FMI 2.0) `numberOfEventIndicators` at the end.
#[derive(Serialize)]
pub(crate) struct Provenance<'a> {
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    description: Option<&'a String>,
    #[serde(rename = "@author", skip_serializing_if = "Option::is_none")]
    author: Option<&'a String>,
    #[serde(rename = "@version", skip_serializing_if = "Option::is_none")]
    version: Option<&'a String>,
    #[serde(rename = "@copyright", skip_serializing_if = "Option::is_none")]
    copyright: Option<&'a String>,
    #[serde(rename = "@license", skip_serializing_if = "Option::is_none")]
    license: Option<&'a String>,
    #[serde(rename = "@generationTool", skip_serializing_if = "Option::is_none")]
    generation_tool: Option<&'a String>,
    #[serde(rename = "@generationDateAndTime", skip_serializing_if = "Option::is_none")]
    generation_date_and_time: Option<&'a String>,
    #[serde(rename = "@variableNamingConvention", skip_serializing_if = "Option::is_none")]
    variable_naming_convention: Option<VariableNamingConvention>,
}

impl<'a> Provenance<'a> {
    pub(crate) fn of(md: &'a FmiModelDescription) -> Self {
        Self {
            description: md.description.as_ref(),
            author: md.author.as_ref(),
            version: md.version.as_ref(),
            copyright: md.copyright.as_ref(),
            license: md.license.as_ref(),
            generation_tool: md.generation_tool.as_ref(),
            generation_date_and_time: md.generation_date_and_time.as_ref(),
            variable_naming_convention: md.variable_naming_convention,
        }
    }
}

/// `fmiModelDescription` of one version: `Head` holds its attributes, `Me` and `Cs`
/// its interface elements, `Variables` and `Structure` its `ModelVariables` and
/// `ModelStructure`. The element name comes from the serializer's root name
/// (see `render::write`): with flattened attributes serde writes a map, which has none.
#[derive(Serialize)]
pub(crate) struct Document<'a, Head, Me, Cs, Variables, Structure> {
    #[serde(flatten)]
    pub head: Head,
    #[serde(rename = "ModelExchange", skip_serializing_if = "Option::is_none")]
    pub model_exchange: Option<Me>,
    #[serde(rename = "CoSimulation", skip_serializing_if = "Option::is_none")]
    pub co_simulation: Option<Cs>,
    #[serde(rename = "UnitDefinitions", skip_serializing_if = "Option::is_none")]
    pub unit_definitions: Option<&'a UnitDefinitions>,
    #[serde(rename = "TypeDefinitions", skip_serializing_if = "Option::is_none")]
    pub type_definitions: Option<&'a TypeDefinitions>,
    #[serde(rename = "LogCategories", skip_serializing_if = "Option::is_none")]
    pub log_categories: Option<&'a LogCategories>,
    #[serde(rename = "DefaultExperiment", skip_serializing_if = "Option::is_none")]
    pub default_experiment: Option<&'a DefaultExperiment>,
    #[serde(rename = "ModelVariables")]
    pub model_variables: Variables,
    #[serde(rename = "ModelStructure")]
    pub model_structure: Structure,
}

/// The attributes of an FMI 2.0 `fmiModelDescription`.
#[derive(Serialize)]
struct Fmi2Head<'a> {
    #[serde(rename = "@fmiVersion")]
    fmi_version: FmiVersion,
    #[serde(rename = "@modelName")]
    model_name: &'a str,
    #[serde(rename = "@guid")]
    guid: &'a str,
    #[serde(flatten)]
    provenance: Provenance<'a>,
    #[serde(rename = "@numberOfEventIndicators", skip_serializing_if = "Option::is_none")]
    number_of_event_indicators: Option<u32>,
}

/// The FMI 2.0 rendering of the model.
impl Serialize for FmiModelDescription {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let document: Document<'_, _, _, _, &ModelVariables, &ModelStructure> = Document {
            head: Fmi2Head {
                fmi_version: FmiVersion::V2_0,
                model_name: &self.model_name,
                guid: &self.guid,
                provenance: Provenance::of(self),
                number_of_event_indicators: self.number_of_event_indicators,
            },
            model_exchange: self.model_exchange.as_ref(),
            co_simulation: self.co_simulation.as_ref(),
            unit_definitions: self.unit_definitions.as_ref(),
            type_definitions: self.type_definitions.as_ref(),
            log_categories: self.log_categories.as_ref(),
            default_experiment: self.default_experiment.as_ref(),
            model_variables: &self.model_variables,
            model_structure: &self.model_structure,
        };
        document.serialize(serializer)
    }
}
