//! The root element and its small children: interface capabilities, log categories,
//! default experiment.

use std::fmt;

use serde::Serialize;

use crate::lexical::opt_f64;
use crate::{fmi3, ModelStructure, ModelVariables, TypeDefinitions, UnitDefinitions};

/// Root element `fmiModelDescription`: the model that [`to_xml`](crate::to_xml) renders
/// as FMI 2.0 and [`to_xml_fmi3`](crate::to_xml_fmi3) as FMI 3.0.
///
/// Most of it means the same in both versions. The version-specific parts are named
/// so: FMI 2.0's `guid` is FMI 3.0's `instantiationToken`, `numberOfEventIndicators`
/// is FMI 2.0 only, and the interface elements have their own types per version
/// because their capability flags differ. Children are serialized in the schema's
/// order; `VendorAnnotations` and `SourceFiles` are not supported.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FmiModelDescription {
    /// `modelName` (required).
    pub model_name: String,
    /// `guid` (required) of FMI 2.0, e.g. `"{8c4e810f-3df3-4a00-8276-176fa3c9f9e0}"`;
    /// FMI 3.0 writes the same string as `instantiationToken`.
    pub guid: String,
    /// `description`.
    pub description: Option<String>,
    /// `author`.
    pub author: Option<String>,
    /// `version` of the model.
    pub version: Option<String>,
    /// `copyright`.
    pub copyright: Option<String>,
    /// `license`.
    pub license: Option<String>,
    /// `generationTool`.
    pub generation_tool: Option<String>,
    /// `generationDateAndTime`, an `xs:dateTime` such as `"2026-01-01T00:00:00Z"`.
    pub generation_date_and_time: Option<String>,
    /// `variableNamingConvention` (schema default: flat).
    pub variable_naming_convention: Option<VariableNamingConvention>,
    /// `numberOfEventIndicators` (FMI 2.0 only: FMI 3.0 lists the event indicators in
    /// `ModelStructure`, see [`ModelStructure::event_indicators`]).
    pub number_of_event_indicators: Option<u32>,
    /// FMI 2.0 `ModelExchange` element, present if the FMU supports Model Exchange.
    pub model_exchange: Option<ModelExchange>,
    /// FMI 2.0 `CoSimulation` element, present if the FMU supports Co-Simulation.
    pub co_simulation: Option<CoSimulation>,
    /// FMI 3.0 `ModelExchange` element.
    pub fmi3_model_exchange: Option<fmi3::ModelExchange>,
    /// FMI 3.0 `CoSimulation` element.
    pub fmi3_co_simulation: Option<fmi3::CoSimulation>,
    /// `UnitDefinitions`: every unit and display unit used must be defined here.
    pub unit_definitions: Option<UnitDefinitions>,
    /// `TypeDefinitions`: types referenced by `declaredType` (FMI 2.0 only here).
    pub type_definitions: Option<TypeDefinitions>,
    /// `LogCategories` the FMU's logger uses.
    pub log_categories: Option<LogCategories>,
    /// `DefaultExperiment`.
    pub default_experiment: Option<DefaultExperiment>,
    /// `ModelVariables` (required, at least one variable).
    pub model_variables: ModelVariables,
    /// `ModelStructure` (required).
    pub model_structure: ModelStructure,
}

impl FmiModelDescription {
    /// A model description with the two required attributes set and everything else empty.
    pub fn new(model_name: impl Into<String>, guid: impl Into<String>) -> Self {
        Self {
            model_name: model_name.into(),
            guid: guid.into(),
            ..Self::default()
        }
    }
}

/// An FMI version: the value of the `fmiVersion` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize)]
pub enum FmiVersion {
    /// `"2.0"`.
    #[default]
    #[serde(rename = "2.0")]
    V2_0,
    /// `"3.0"`.
    #[serde(rename = "3.0")]
    V3_0,
}

impl FmiVersion {
    /// Both versions, oldest first.
    pub const ALL: [FmiVersion; 2] = [Self::V2_0, Self::V3_0];
}

impl fmt::Display for FmiVersion {
    /// As `fmiVersion` writes it: `2.0`, `3.0`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::V2_0 => "2.0",
            Self::V3_0 => "3.0",
        })
    }
}

/// Value of `variableNamingConvention`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum VariableNamingConvention {
    /// `"flat"`: names are arbitrary strings.
    Flat,
    /// `"structured"`: names follow the FMI grammar (`a.b[1]`, `der(x)`).
    Structured,
}

/// FMI 2.0 `ModelExchange` element: the FMU's Model Exchange interface and capability flags.
///
/// Flags left `None` are omitted, which means `false` per the schema.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct ModelExchange {
    /// `modelIdentifier`: the binary's file name without extension and the symbol prefix.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    /// `needsExecutionTool`.
    #[serde(rename = "@needsExecutionTool", skip_serializing_if = "Option::is_none")]
    pub needs_execution_tool: Option<bool>,
    /// `completedIntegratorStepNotNeeded`.
    #[serde(
        rename = "@completedIntegratorStepNotNeeded",
        skip_serializing_if = "Option::is_none"
    )]
    pub completed_integrator_step_not_needed: Option<bool>,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    #[serde(
        rename = "@canBeInstantiatedOnlyOncePerProcess",
        skip_serializing_if = "Option::is_none"
    )]
    pub can_be_instantiated_only_once_per_process: Option<bool>,
    /// `canNotUseMemoryManagementFunctions`.
    #[serde(
        rename = "@canNotUseMemoryManagementFunctions",
        skip_serializing_if = "Option::is_none"
    )]
    pub can_not_use_memory_management_functions: Option<bool>,
    /// `canGetAndSetFMUstate`.
    #[serde(rename = "@canGetAndSetFMUstate", skip_serializing_if = "Option::is_none")]
    pub can_get_and_set_fmu_state: Option<bool>,
    /// `canSerializeFMUstate` (requires `canGetAndSetFMUstate`).
    #[serde(rename = "@canSerializeFMUstate", skip_serializing_if = "Option::is_none")]
    pub can_serialize_fmu_state: Option<bool>,
    /// `providesDirectionalDerivative`.
    #[serde(
        rename = "@providesDirectionalDerivative",
        skip_serializing_if = "Option::is_none"
    )]
    pub provides_directional_derivative: Option<bool>,
}

impl ModelExchange {
    /// A Model Exchange element with all flags omitted.
    pub fn new(model_identifier: impl Into<String>) -> Self {
        Self {
            model_identifier: model_identifier.into(),
            ..Self::default()
        }
    }
}

/// FMI 2.0 `CoSimulation` element: the FMU's Co-Simulation interface and capability flags.
///
/// Flags left `None` are omitted, which means `false` (or 0) per the schema.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct CoSimulation {
    /// `modelIdentifier`: the binary's file name without extension and the symbol prefix.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    /// `needsExecutionTool`.
    #[serde(rename = "@needsExecutionTool", skip_serializing_if = "Option::is_none")]
    pub needs_execution_tool: Option<bool>,
    /// `canHandleVariableCommunicationStepSize`.
    #[serde(
        rename = "@canHandleVariableCommunicationStepSize",
        skip_serializing_if = "Option::is_none"
    )]
    pub can_handle_variable_communication_step_size: Option<bool>,
    /// `canInterpolateInputs`.
    #[serde(rename = "@canInterpolateInputs", skip_serializing_if = "Option::is_none")]
    pub can_interpolate_inputs: Option<bool>,
    /// `maxOutputDerivativeOrder`.
    #[serde(rename = "@maxOutputDerivativeOrder", skip_serializing_if = "Option::is_none")]
    pub max_output_derivative_order: Option<u32>,
    /// `canRunAsynchronuously` (the schema's spelling).
    #[serde(rename = "@canRunAsynchronuously", skip_serializing_if = "Option::is_none")]
    pub can_run_asynchronuously: Option<bool>,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    #[serde(
        rename = "@canBeInstantiatedOnlyOncePerProcess",
        skip_serializing_if = "Option::is_none"
    )]
    pub can_be_instantiated_only_once_per_process: Option<bool>,
    /// `canNotUseMemoryManagementFunctions`.
    #[serde(
        rename = "@canNotUseMemoryManagementFunctions",
        skip_serializing_if = "Option::is_none"
    )]
    pub can_not_use_memory_management_functions: Option<bool>,
    /// `canGetAndSetFMUstate`.
    #[serde(rename = "@canGetAndSetFMUstate", skip_serializing_if = "Option::is_none")]
    pub can_get_and_set_fmu_state: Option<bool>,
    /// `canSerializeFMUstate` (requires `canGetAndSetFMUstate`).
    #[serde(rename = "@canSerializeFMUstate", skip_serializing_if = "Option::is_none")]
    pub can_serialize_fmu_state: Option<bool>,
    /// `providesDirectionalDerivative`.
    #[serde(
        rename = "@providesDirectionalDerivative",
        skip_serializing_if = "Option::is_none"
    )]
    pub provides_directional_derivative: Option<bool>,
}

impl CoSimulation {
    /// A Co-Simulation element with all flags omitted.
    pub fn new(model_identifier: impl Into<String>) -> Self {
        Self {
            model_identifier: model_identifier.into(),
            ..Self::default()
        }
    }
}

/// `LogCategories` element.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct LogCategories {
    /// The `Category` children (the schema requires at least one).
    #[serde(rename = "Category")]
    pub categories: Vec<Category>,
}

/// A log `Category`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct Category {
    /// `name`, e.g. `"logStatusError"`.
    #[serde(rename = "@name")]
    pub name: String,
    /// `description`.
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
}

impl Category {
    /// A category with a description.
    pub fn new(name: impl Into<String>, description: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            description: Some(description.into()),
        }
    }
}

/// `DefaultExperiment` element; all attributes optional.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct DefaultExperiment {
    /// `startTime` in seconds.
    #[serde(
        rename = "@startTime",
        serialize_with = "opt_f64",
        skip_serializing_if = "Option::is_none"
    )]
    pub start_time: Option<f64>,
    /// `stopTime` in seconds.
    #[serde(
        rename = "@stopTime",
        serialize_with = "opt_f64",
        skip_serializing_if = "Option::is_none"
    )]
    pub stop_time: Option<f64>,
    /// `tolerance` (relative).
    #[serde(
        rename = "@tolerance",
        serialize_with = "opt_f64",
        skip_serializing_if = "Option::is_none"
    )]
    pub tolerance: Option<f64>,
    /// `stepSize` in seconds.
    #[serde(
        rename = "@stepSize",
        serialize_with = "opt_f64",
        skip_serializing_if = "Option::is_none"
    )]
    pub step_size: Option<f64>,
}
