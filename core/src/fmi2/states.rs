//! The standard's state machine (FMI 2.0, sections 3.2.3 and 4.2.4) as data:
//! which call is legal in which state, in one place.

use crate::fmi::states::{calls, mask, CallTable, Version};
pub use crate::fmi::states::{Interface, State};

calls!(
    Version::Fmi2,
    "fmi2",
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
);

use State::*;

const ALL_BUT_FATAL: u16 = mask(&[
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
const GET_VALUES: u16 = mask(&[
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
const SET_VALUES: u16 = mask(&[
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    StepComplete,
]);
const GET_STATE: u16 = mask(&[
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
const CS_STATUS: u16 = mask(&[StepComplete, StepFailed, StepCanceled, Terminated]);

impl Call {
    /// The states in which the standard allows this call. Set* is refined per
    /// variable by the instance (causality, variability, initial).
    #[inline]
    const fn legal_states(self) -> u16 {
        match self {
            Self::SetDebugLogging | Self::Reset | Self::FreeInstance => ALL_BUT_FATAL,
            Self::SetupExperiment | Self::EnterInitializationMode => mask(&[Instantiated]),
            Self::ExitInitializationMode => mask(&[InitializationMode]),
            Self::Terminate => mask(&[EventMode, ContinuousTimeMode, StepComplete, StepFailed]),
            Self::GetReal | Self::GetInteger | Self::GetBoolean | Self::GetString => GET_VALUES,
            Self::SetReal | Self::SetInteger | Self::SetBoolean | Self::SetString => SET_VALUES,
            Self::GetFMUstate => GET_STATE,
            Self::SetFMUstate
            | Self::FreeFMUstate
            | Self::SerializedFMUstateSize
            | Self::SerializeFMUstate
            | Self::DeSerializeFMUstate => ALL_BUT_FATAL,
            Self::GetDirectionalDerivative => mask(&[
                InitializationMode,
                EventMode,
                ContinuousTimeMode,
                StepComplete,
                StepFailed,
                StepCanceled,
                Terminated,
                Error,
            ]),
            Self::SetRealInputDerivatives => mask(&[Instantiated, InitializationMode, StepComplete]),
            Self::GetRealOutputDerivatives => {
                mask(&[StepComplete, StepFailed, StepCanceled, Terminated, Error])
            }
            Self::DoStep => mask(&[StepComplete]),
            // Only legal while an asynchronous step runs, which this FMU never starts.
            Self::CancelStep => 0,
            Self::GetStatus
            | Self::GetRealStatus
            | Self::GetIntegerStatus
            | Self::GetBooleanStatus
            | Self::GetStringStatus => CS_STATUS,
            Self::EnterEventMode => mask(&[EventMode, ContinuousTimeMode]),
            Self::NewDiscreteStates => mask(&[EventMode]),
            Self::EnterContinuousTimeMode => mask(&[EventMode]),
            Self::CompletedIntegratorStep => mask(&[ContinuousTimeMode]),
            Self::SetTime => mask(&[EventMode, ContinuousTimeMode]),
            Self::SetContinuousStates => mask(&[ContinuousTimeMode]),
            Self::GetDerivatives | Self::GetEventIndicators => mask(&[
                InitializationMode,
                EventMode,
                ContinuousTimeMode,
                Terminated,
                Error,
            ]),
            // Nominals may be asked for before initialization (FMI 2.0, 3.2.3).
            Self::GetNominalsOfContinuousStates => mask(&[
                Instantiated,
                InitializationMode,
                EventMode,
                ContinuousTimeMode,
                Terminated,
                Error,
            ]),
            Self::GetContinuousStates => mask(&[
                InitializationMode,
                EventMode,
                ContinuousTimeMode,
                Terminated,
                Error,
            ]),
        }
    }

    /// The interface a call belongs to; None for the common functions.
    #[inline(always)]
    fn interface_of(self) -> Option<Interface> {
        match self {
            Self::SetRealInputDerivatives
            | Self::GetRealOutputDerivatives
            | Self::DoStep
            | Self::CancelStep
            | Self::GetStatus
            | Self::GetRealStatus
            | Self::GetIntegerStatus
            | Self::GetBooleanStatus
            | Self::GetStringStatus => Some(Interface::CoSimulation),
            Self::EnterEventMode
            | Self::NewDiscreteStates
            | Self::EnterContinuousTimeMode
            | Self::CompletedIntegratorStep
            | Self::SetTime
            | Self::SetContinuousStates
            | Self::GetDerivatives
            | Self::GetEventIndicators
            | Self::GetContinuousStates
            | Self::GetNominalsOfContinuousStates => Some(Interface::ModelExchange),
            _ => None,
        }
    }
}
