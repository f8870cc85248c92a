//! The C types of the FMI 2.0 headers (fmi2TypesPlatform.h, fmi2FunctionTypes.h).

#![allow(non_camel_case_types, non_snake_case)]

use std::ffi::{c_char, c_int, c_uint, c_void};

use crate::fmi::status::Status;

/// fmi2Component: pointer to an instance.
pub type fmi2Component = *mut c_void;
/// fmi2ComponentEnvironment: the importer's pointer, passed back to the logger.
pub type fmi2ComponentEnvironment = *mut c_void;
/// fmi2FMUstate: pointer to a saved state.
pub type fmi2FMUstate = *mut c_void;
/// fmi2ValueReference.
pub type fmi2ValueReference = c_uint;
/// fmi2Real.
pub type fmi2Real = f64;
/// fmi2Integer.
pub type fmi2Integer = c_int;
/// fmi2Boolean: a C int, not a Rust bool.
pub type fmi2Boolean = c_int;
/// fmi2Char.
pub type fmi2Char = c_char;
/// fmi2String.
pub type fmi2String = *const fmi2Char;
/// fmi2Byte.
pub type fmi2Byte = c_char;
/// fmi2True.
pub const FMI2_TRUE: fmi2Boolean = 1;
/// fmi2False.
pub const FMI2_FALSE: fmi2Boolean = 0;

/// fmi2Status, as the C enum's int values.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum fmi2Status {
    /// All well.
    fmi2OK = 0,
    /// Things are not quite right, but the computation can continue.
    fmi2Warning = 1,
    /// The step could not be completed; the importer may retry.
    fmi2Discard = 2,
    /// The call failed; the instance is left as it was where the log says so.
    fmi2Error = 3,
    /// The instance is unusable.
    fmi2Fatal = 4,
    /// An asynchronous step is running (never returned: no async steps).
    fmi2Pending = 5,
}

impl From<Status> for fmi2Status {
    #[inline]
    fn from(status: Status) -> Self {
        match status {
            Status::OK => Self::fmi2OK,
            Status::Warning => Self::fmi2Warning,
            Status::Discard => Self::fmi2Discard,
            Status::Error => Self::fmi2Error,
            Status::Fatal => Self::fmi2Fatal,
        }
    }
}

/// fmi2Type, passed as a C int so that an out-of-range value is not UB.
pub type fmi2Type = c_int;
/// fmi2ModelExchange.
pub const FMI2_MODEL_EXCHANGE: fmi2Type = 0;
/// fmi2CoSimulation.
pub const FMI2_CO_SIMULATION: fmi2Type = 1;

/// fmi2StatusKind, passed as a C int so that an out-of-range value is not UB.
pub type fmi2StatusKind = c_int;
/// fmi2DoStepStatus.
pub const FMI2_DO_STEP_STATUS: fmi2StatusKind = 0;
/// fmi2PendingStatus.
pub const FMI2_PENDING_STATUS: fmi2StatusKind = 1;
/// fmi2LastSuccessfulTime.
pub const FMI2_LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
/// fmi2Terminated.
pub const FMI2_TERMINATED: fmi2StatusKind = 3;

/// fmi2CallbackLogger: printf-style and variadic.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...),
>;
/// fmi2CallbackAllocateMemory.
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// fmi2CallbackFreeMemory.
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// fmi2StepFinished.
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

/// fmi2CallbackFunctions.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct fmi2CallbackFunctions {
    /// Message sink.
    pub logger: fmi2CallbackLogger,
    /// Memory allocation (not used: `canNotUseMemoryManagementFunctions="true"`).
    pub allocateMemory: fmi2CallbackAllocateMemory,
    /// Memory release (not used).
    pub freeMemory: fmi2CallbackFreeMemory,
    /// Asynchronous step completion (not used: no async steps).
    pub stepFinished: fmi2StepFinished,
    /// Passed back to the logger.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// fmi2EventInfo (Model Exchange).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct fmi2EventInfo {
    /// Another event iteration is needed.
    pub newDiscreteStatesNeeded: fmi2Boolean,
    /// The model asks to stop.
    pub terminateSimulation: fmi2Boolean,
    /// The nominals of the continuous states changed.
    pub nominalsOfContinuousStatesChanged: fmi2Boolean,
    /// The continuous states changed at the event.
    pub valuesOfContinuousStatesChanged: fmi2Boolean,
    /// `nextEventTime` is valid.
    pub nextEventTimeDefined: fmi2Boolean,
    /// Time of the next time event (s).
    pub nextEventTime: fmi2Real,
}
