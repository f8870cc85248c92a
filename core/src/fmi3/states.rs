//! The standard's state machine (FMI 3.0, section 2.3, and the interface
//! sections 3.2 and 4.2) as data: which call is legal in which state, in one
//! place. The states are the shared ones of [`crate::fmi::states`]; FMI 3.0's
//! StepMode is the state FMI 2.0 calls StepComplete. Not offered, so never
//! entered: Configuration and Reconfiguration Mode (no structural
//! parameters), Co-Simulation's Event Mode (`hasEventMode="false"`),
//! Intermediate Update Mode, Clock Activation Mode, and Scheduled Execution.

use crate::fmi::states::{calls, mask, CallTable, Version};
pub use crate::fmi::states::{Interface, State};

calls!(
    Version::Fmi3,
    "fmi3",
    SetDebugLogging,
    FreeInstance,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    Terminate,
    Reset,
    GetFloat32,
    GetFloat64,
    GetInt8,
    GetUInt8,
    GetInt16,
    GetUInt16,
    GetInt32,
    GetUInt32,
    GetInt64,
    GetUInt64,
    GetBoolean,
    GetString,
    GetBinary,
    GetClock,
    SetFloat32,
    SetFloat64,
    SetInt8,
    SetUInt8,
    SetInt16,
    SetUInt16,
    SetInt32,
    SetUInt32,
    SetInt64,
    SetUInt64,
    SetBoolean,
    SetString,
    SetBinary,
    SetClock,
    GetNumberOfVariableDependencies,
    GetVariableDependencies,
    GetFMUState,
    SetFMUState,
    FreeFMUState,
    SerializedFMUStateSize,
    SerializeFMUState,
    DeserializeFMUState,
    GetDirectionalDerivative,
    GetAdjointDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    GetIntervalDecimal,
    GetIntervalFraction,
    GetShiftDecimal,
    GetShiftFraction,
    SetIntervalDecimal,
    SetIntervalFraction,
    SetShiftDecimal,
    SetShiftFraction,
    EvaluateDiscreteStates,
    UpdateDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetContinuousStateDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    GetNumberOfEventIndicators,
    GetNumberOfContinuousStates,
    EnterStepMode,
    GetOutputDerivatives,
    DoStep,
    ActivateModelPartition,
);

use State::*;

const ALL_BUT_FATAL: u16 = mask(&[
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    StepComplete,
    Terminated,
    Error,
]);
// Getting is allowed in Instantiated too in FMI 3.0 (start values), and in
// Error for debugging.
const GET_VALUES: u16 = ALL_BUT_FATAL;
const SET_VALUES: u16 = mask(&[
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    StepComplete,
]);
const INITIALIZED: u16 = mask(&[
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    StepComplete,
    Terminated,
    Error,
]);
const ME_VALUES: u16 = mask(&[
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
    Error,
]);

impl Call {
    /// The states in which the standard allows this call. Set* is refined per
    /// variable by the instance (causality, variability, initial).
    #[inline]
    const fn legal_states(self) -> u16 {
        match self {
            Self::SetDebugLogging | Self::Reset | Self::FreeInstance => ALL_BUT_FATAL,
            Self::EnterInitializationMode => mask(&[Instantiated]),
            Self::ExitInitializationMode => mask(&[InitializationMode]),
            Self::EnterEventMode => mask(&[ContinuousTimeMode]),
            Self::Terminate => mask(&[EventMode, ContinuousTimeMode, StepComplete]),
            Self::GetFloat32
            | Self::GetFloat64
            | Self::GetInt8
            | Self::GetUInt8
            | Self::GetInt16
            | Self::GetUInt16
            | Self::GetInt32
            | Self::GetUInt32
            | Self::GetInt64
            | Self::GetUInt64
            | Self::GetBoolean
            | Self::GetString
            | Self::GetBinary => GET_VALUES,
            Self::SetFloat32
            | Self::SetFloat64
            | Self::SetInt8
            | Self::SetUInt8
            | Self::SetInt16
            | Self::SetUInt16
            | Self::SetInt32
            | Self::SetUInt32
            | Self::SetInt64
            | Self::SetUInt64
            | Self::SetBoolean
            | Self::SetString
            | Self::SetBinary => SET_VALUES,
            Self::GetNumberOfVariableDependencies | Self::GetVariableDependencies => ALL_BUT_FATAL,
            Self::GetFMUState
            | Self::SetFMUState
            | Self::FreeFMUState
            | Self::SerializedFMUStateSize
            | Self::SerializeFMUState
            | Self::DeserializeFMUState => ALL_BUT_FATAL,
            Self::GetDirectionalDerivative | Self::GetAdjointDerivative => INITIALIZED,
            // Allowed where the standard allows it; the call itself is
            // refused, there being no structural parameter to configure.
            Self::EnterConfigurationMode => mask(&[Instantiated, EventMode, StepComplete]),
            // Configuration Mode is never entered.
            Self::ExitConfigurationMode => 0,
            // No clocks: in the states the standard allows them in for some
            // kind of clock (2.2.9, 2.3), the calls run and refuse every
            // value reference.
            Self::GetClock | Self::SetClock => mask(&[EventMode]),
            Self::GetIntervalDecimal
            | Self::GetIntervalFraction
            | Self::SetIntervalDecimal
            | Self::SetIntervalFraction => mask(&[InitializationMode, EventMode]),
            Self::GetShiftDecimal
            | Self::GetShiftFraction
            | Self::SetShiftDecimal
            | Self::SetShiftFraction => mask(&[InitializationMode]),
            Self::EvaluateDiscreteStates | Self::UpdateDiscreteStates => mask(&[EventMode]),
            Self::EnterContinuousTimeMode => mask(&[EventMode]),
            Self::CompletedIntegratorStep => mask(&[ContinuousTimeMode]),
            // Not in Event Mode: time advances between events (3.2.1).
            Self::SetTime => mask(&[ContinuousTimeMode]),
            Self::SetContinuousStates => mask(&[ContinuousTimeMode]),
            Self::GetContinuousStateDerivatives
            | Self::GetEventIndicators
            | Self::GetContinuousStates
            | Self::GetNominalsOfContinuousStates => ME_VALUES,
            Self::GetNumberOfEventIndicators | Self::GetNumberOfContinuousStates => {
                mask(&[Instantiated, EventMode])
            }
            // Only from Co-Simulation's Event Mode, which is not offered:
            // the call runs where the standard allows it and is refused.
            Self::EnterStepMode => mask(&[InitializationMode, EventMode]),
            Self::GetOutputDerivatives => mask(&[StepComplete, Terminated, Error]),
            Self::DoStep => mask(&[StepComplete]),
            // Scheduled Execution is not offered: no instance is ever in
            // Clock Activation Mode.
            Self::ActivateModelPartition => 0,
        }
    }

    /// The interface a call belongs to; None for the common functions.
    #[inline(always)]
    fn interface_of(self) -> Option<Interface> {
        match self {
            Self::EnterStepMode | Self::GetOutputDerivatives | Self::DoStep => Some(Interface::CoSimulation),
            // Event Mode exists only in Model Exchange here.
            Self::EnterEventMode
            | Self::EvaluateDiscreteStates
            | Self::UpdateDiscreteStates
            | Self::EnterContinuousTimeMode
            | Self::CompletedIntegratorStep
            | Self::SetTime
            | Self::SetContinuousStates
            | Self::GetContinuousStateDerivatives
            | Self::GetEventIndicators
            | Self::GetContinuousStates
            | Self::GetNominalsOfContinuousStates
            | Self::GetNumberOfEventIndicators
            | Self::GetNumberOfContinuousStates => Some(Interface::ModelExchange),
            _ => None,
        }
    }
}
