//! The FMI 3.0 interface elements, `ModelExchange` and `CoSimulation`: the flags
//! of `fmi3InterfaceType` they share, then their own, by the schema's names.

use serde::Serialize;

use crate::capabilities::{flag_element, Slot};
use crate::FmiVersion;

/// The attributes every FMI 3.0 interface element has (`fmi3InterfaceType`).
///
/// Flags left `None` are omitted, which means `false` per the schema.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct InterfaceFlags {
    /// `modelIdentifier`: the binary's file name without extension.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    /// `needsExecutionTool`.
    #[serde(rename = "@needsExecutionTool", skip_serializing_if = "Option::is_none")]
    pub needs_execution_tool: Option<bool>,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    #[serde(
        rename = "@canBeInstantiatedOnlyOncePerProcess",
        skip_serializing_if = "Option::is_none"
    )]
    pub can_be_instantiated_only_once_per_process: Option<bool>,
    /// `canGetAndSetFMUState`.
    #[serde(rename = "@canGetAndSetFMUState", skip_serializing_if = "Option::is_none")]
    pub can_get_and_set_fmu_state: Option<bool>,
    /// `canSerializeFMUState` (requires `canGetAndSetFMUState`).
    #[serde(rename = "@canSerializeFMUState", skip_serializing_if = "Option::is_none")]
    pub can_serialize_fmu_state: Option<bool>,
    /// `providesDirectionalDerivatives`.
    #[serde(
        rename = "@providesDirectionalDerivatives",
        skip_serializing_if = "Option::is_none"
    )]
    pub provides_directional_derivatives: Option<bool>,
    /// `providesAdjointDerivatives`.
    #[serde(
        rename = "@providesAdjointDerivatives",
        skip_serializing_if = "Option::is_none"
    )]
    pub provides_adjoint_derivatives: Option<bool>,
    /// `providesPerElementDependencies` (array variables).
    #[serde(
        rename = "@providesPerElementDependencies",
        skip_serializing_if = "Option::is_none"
    )]
    pub provides_per_element_dependencies: Option<bool>,
}

impl InterfaceFlags {
    /// The shared flags with their attribute names, in serialization order; the
    /// destructuring is exhaustive, so a new field does not compile until named here.
    fn slots(&mut self) -> Vec<(&'static str, Slot<'_>)> {
        let Self {
            model_identifier: _,
            needs_execution_tool,
            can_be_instantiated_only_once_per_process,
            can_get_and_set_fmu_state,
            can_serialize_fmu_state,
            provides_directional_derivatives,
            provides_adjoint_derivatives,
            provides_per_element_dependencies,
        } = self;
        vec![
            ("needsExecutionTool", Slot::Bool(needs_execution_tool)),
            (
                "canBeInstantiatedOnlyOncePerProcess",
                Slot::Bool(can_be_instantiated_only_once_per_process),
            ),
            ("canGetAndSetFMUState", Slot::Bool(can_get_and_set_fmu_state)),
            ("canSerializeFMUState", Slot::Bool(can_serialize_fmu_state)),
            (
                "providesDirectionalDerivatives",
                Slot::Bool(provides_directional_derivatives),
            ),
            (
                "providesAdjointDerivatives",
                Slot::Bool(provides_adjoint_derivatives),
            ),
            (
                "providesPerElementDependencies",
                Slot::Bool(provides_per_element_dependencies),
            ),
        ]
    }
}

/// FMI 3.0 `ModelExchange` element.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct ModelExchange {
    /// The attributes of every interface element.
    #[serde(flatten)]
    pub common: InterfaceFlags,
    /// `needsCompletedIntegratorStep` (FMI 2.0 said the opposite:
    /// `completedIntegratorStepNotNeeded`).
    #[serde(
        rename = "@needsCompletedIntegratorStep",
        skip_serializing_if = "Option::is_none"
    )]
    pub needs_completed_integrator_step: Option<bool>,
    /// `providesEvaluateDiscreteStates`.
    #[serde(
        rename = "@providesEvaluateDiscreteStates",
        skip_serializing_if = "Option::is_none"
    )]
    pub provides_evaluate_discrete_states: Option<bool>,
}

/// FMI 3.0 `CoSimulation` element. `fixedInternalStepSize` and
/// `recommendedIntermediateInputSmoothness` are not supported.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct CoSimulation {
    /// The attributes of every interface element.
    #[serde(flatten)]
    pub common: InterfaceFlags,
    /// `canHandleVariableCommunicationStepSize`.
    #[serde(
        rename = "@canHandleVariableCommunicationStepSize",
        skip_serializing_if = "Option::is_none"
    )]
    pub can_handle_variable_communication_step_size: Option<bool>,
    /// `maxOutputDerivativeOrder` (`fmi3GetOutputDerivatives`).
    #[serde(rename = "@maxOutputDerivativeOrder", skip_serializing_if = "Option::is_none")]
    pub max_output_derivative_order: Option<u32>,
    /// `providesIntermediateUpdate`.
    #[serde(
        rename = "@providesIntermediateUpdate",
        skip_serializing_if = "Option::is_none"
    )]
    pub provides_intermediate_update: Option<bool>,
    /// `mightReturnEarlyFromDoStep`.
    #[serde(
        rename = "@mightReturnEarlyFromDoStep",
        skip_serializing_if = "Option::is_none"
    )]
    pub might_return_early_from_do_step: Option<bool>,
    /// `canReturnEarlyAfterIntermediateUpdate`.
    #[serde(
        rename = "@canReturnEarlyAfterIntermediateUpdate",
        skip_serializing_if = "Option::is_none"
    )]
    pub can_return_early_after_intermediate_update: Option<bool>,
    /// `hasEventMode`.
    #[serde(rename = "@hasEventMode", skip_serializing_if = "Option::is_none")]
    pub has_event_mode: Option<bool>,
    /// `providesEvaluateDiscreteStates`.
    #[serde(
        rename = "@providesEvaluateDiscreteStates",
        skip_serializing_if = "Option::is_none"
    )]
    pub provides_evaluate_discrete_states: Option<bool>,
}

impl ModelExchange {
    /// A Model Exchange element with all flags omitted.
    pub fn new(model_identifier: impl Into<String>) -> Self {
        Self {
            common: InterfaceFlags {
                model_identifier: model_identifier.into(),
                ..InterfaceFlags::default()
            },
            ..Self::default()
        }
    }

    fn slots(&mut self) -> Vec<(&'static str, Slot<'_>)> {
        let Self {
            common,
            needs_completed_integrator_step,
            provides_evaluate_discrete_states,
        } = self;
        let mut slots = common.slots();
        slots.extend([
            (
                "needsCompletedIntegratorStep",
                Slot::Bool(needs_completed_integrator_step),
            ),
            (
                "providesEvaluateDiscreteStates",
                Slot::Bool(provides_evaluate_discrete_states),
            ),
        ]);
        slots
    }
}

impl CoSimulation {
    /// A Co-Simulation element with all flags omitted.
    pub fn new(model_identifier: impl Into<String>) -> Self {
        Self {
            common: InterfaceFlags {
                model_identifier: model_identifier.into(),
                ..InterfaceFlags::default()
            },
            ..Self::default()
        }
    }

    fn slots(&mut self) -> Vec<(&'static str, Slot<'_>)> {
        let Self {
            common,
            can_handle_variable_communication_step_size,
            max_output_derivative_order,
            provides_intermediate_update,
            might_return_early_from_do_step,
            can_return_early_after_intermediate_update,
            has_event_mode,
            provides_evaluate_discrete_states,
        } = self;
        let mut slots = common.slots();
        slots.extend([
            (
                "canHandleVariableCommunicationStepSize",
                Slot::Bool(can_handle_variable_communication_step_size),
            ),
            (
                "maxOutputDerivativeOrder",
                Slot::Count(max_output_derivative_order),
            ),
            (
                "providesIntermediateUpdate",
                Slot::Bool(provides_intermediate_update),
            ),
            (
                "mightReturnEarlyFromDoStep",
                Slot::Bool(might_return_early_from_do_step),
            ),
            (
                "canReturnEarlyAfterIntermediateUpdate",
                Slot::Bool(can_return_early_after_intermediate_update),
            ),
            ("hasEventMode", Slot::Bool(has_event_mode)),
            (
                "providesEvaluateDiscreteStates",
                Slot::Bool(provides_evaluate_discrete_states),
            ),
        ]);
        slots
    }
}

flag_element!(ModelExchange, "ModelExchange", FmiVersion::V3_0);
flag_element!(CoSimulation, "CoSimulation", FmiVersion::V3_0);
