//! The exported `fmi2*` functions: turn C pointers into safe arguments, check
//! the state, catch panics, and call into [`Instance`].

#![allow(non_snake_case)]

use std::ffi::c_char;

use super::states::Call;
use super::types::*;
use crate::fmi::c_args::{out, slice, slice_mut, string};
use crate::fmi::c_calls;
use crate::fmi::fmu_state::SerializableModel;
use crate::fmi::guard::guard;
use crate::fmi::instance::{error, CallResult, Failure, Instance};
use crate::fmi::logger::Logger;
use crate::fmi::states::Interface;
use crate::fmi::status::Status;
use crate::variables::{Access, BaseType, FmuModel};

/// Runs `body` on the instance behind `c` in the shared guard (state check,
/// failure logged as "fmi2Xxx: reason", panic turned into fmi2Fatal).
///
/// # Safety
/// `c` must be NULL or a component that fmi2Instantiate of this library
/// returned for model `M` and that has not been freed, used by one thread at
/// a time (the standard's contract for every function taking a component).
#[inline]
unsafe fn with_instance<M: FmuModel>(
    c: fmi2Component,
    call: Call,
    body: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> fmi2Status {
    guard::<M, Call>(c, call, body).into()
}

/// An fmi2Boolean.
fn boolean(b: bool) -> fmi2Boolean {
    if b {
        FMI2_TRUE
    } else {
        FMI2_FALSE
    }
}

// ---------------------------------------------------------------- common

/// fmi2GetTypesPlatform.
pub fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// fmi2GetVersion.
pub fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// fmi2Instantiate: checks the callbacks, the interface type and the GUID;
/// returns NULL, with a logged reason where a logger exists, when it can't.
///
/// # Safety
/// Pointer arguments must be NULL or valid as the standard describes.
pub unsafe fn fmi2Instantiate<M: SerializableModel>(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    _fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let Some(functions) = functions.as_ref() else {
        return std::ptr::null_mut();
    };
    if functions.logger.is_none() {
        return std::ptr::null_mut();
    }
    let interface = match fmuType {
        FMI2_CO_SIMULATION => Interface::CoSimulation,
        FMI2_MODEL_EXCHANGE => Interface::ModelExchange,
        other => {
            let name = string(instanceName, "instanceName").unwrap_or("");
            let logger = Logger::new(functions.logger, functions.componentEnvironment, name, false);
            logger.log(
                Status::Error,
                &format!(
                    "fmi2Instantiate: fmuType = {other} is neither fmi2ModelExchange nor fmi2CoSimulation"
                ),
            );
            return std::ptr::null_mut();
        }
    };
    c_calls::instantiate::<M>(
        "fmi2Instantiate",
        instanceName,
        interface,
        (fmuGUID, "fmuGUID"),
        |name| {
            Logger::new(
                functions.logger,
                functions.componentEnvironment,
                name,
                loggingOn != FMI2_FALSE,
            )
        },
    )
}

/// fmi2FreeInstance. Also frees an instance in state Fatal: its memory is
/// intact (a panic unwinds cleanly), and refusing would leak it.
///
/// # Safety
/// `c` must be NULL or an instance from fmi2Instantiate, not yet freed.
pub unsafe fn fmi2FreeInstance<M: SerializableModel>(c: fmi2Component) {
    c_calls::free_instance::<M>(c)
}

/// fmi2SetDebugLogging: with no categories, switches debug messages
/// (logEvents, logAll) on or off; otherwise sets each named category.
///
/// # Safety
/// `categories` must be NULL or point to `nCategories` strings.
pub unsafe fn fmi2SetDebugLogging<M: SerializableModel>(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    with_instance::<M>(c, Call::SetDebugLogging, |inst| {
        c_calls::set_debug_logging(inst, loggingOn != FMI2_FALSE, nCategories, categories)
    })
}

/// fmi2SetupExperiment.
///
/// # Safety
/// `c` must be NULL or a live component of this library (see the standard).
pub unsafe fn fmi2SetupExperiment<M: SerializableModel>(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    with_instance::<M>(c, Call::SetupExperiment, |inst| {
        let tolerance = (toleranceDefined != FMI2_FALSE).then_some(tolerance);
        let stop = (stopTimeDefined != FMI2_FALSE).then_some(stopTime);
        inst.setup_experiment(tolerance, startTime, stop)
    })
}

/// fmi2EnterInitializationMode.
///
/// # Safety
/// `c` must be NULL or a live component of this library (see the standard).
pub unsafe fn fmi2EnterInitializationMode<M: SerializableModel>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, Call::EnterInitializationMode, |inst| {
        inst.enter_initialization_mode()
    })
}

/// fmi2ExitInitializationMode: invalid parameters are reported here.
///
/// # Safety
/// `c` must be NULL or a live component of this library (see the standard).
pub unsafe fn fmi2ExitInitializationMode<M: SerializableModel>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, Call::ExitInitializationMode, |inst| {
        inst.exit_initialization_mode()
    })
}

/// fmi2Terminate.
///
/// # Safety
/// `c` must be NULL or a live component of this library (see the standard).
pub unsafe fn fmi2Terminate<M: SerializableModel>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, Call::Terminate, |inst| inst.terminate())
}

/// fmi2Reset.
///
/// # Safety
/// `c` must be NULL or a live component of this library (see the standard).
pub unsafe fn fmi2Reset<M: SerializableModel>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, Call::Reset, |inst| inst.reset())
}

// ---------------------------------------------------------------- values

/// # Safety
/// As [`guard`]; the arrays must be NULL or hold `nvr` elements.
unsafe fn get_values<M: FmuModel, T>(
    c: fmi2Component,
    call: Call,
    base: BaseType,
    (vr, nvr, value): (*const fmi2ValueReference, usize, *mut T),
    read: impl Fn(&Access<M>, &M) -> Option<T>,
) -> fmi2Status {
    with_instance::<M>(c, call, |inst| {
        // SAFETY: the caller passes arrays of nvr elements (or NULL, refused).
        let (vrs, values) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.get(base, vrs, values, read)
    })
}

/// # Safety
/// As [`guard`]; the arrays must be NULL or hold `nvr` elements.
unsafe fn set_values<M: FmuModel, C: Copy, T: Copy + Into<f64> + std::fmt::Display>(
    c: fmi2Component,
    call: Call,
    base: BaseType,
    (vr, nvr, value): (*const fmi2ValueReference, usize, *const C),
    convert: impl Fn(C) -> T,
    write: impl Fn(&Access<M>, &mut M, T),
) -> fmi2Status {
    with_instance::<M>(c, call, |inst| {
        // SAFETY: the importer passes arrays of nvr elements (or NULL, refused).
        let (vrs, values) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.set(base, vrs, values, convert, write)
    })
}

/// fmi2GetReal.
///
/// # Safety
/// `vr` and `value` must be NULL or point to `nvr` elements.
pub unsafe fn fmi2GetReal<M: SerializableModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    get_values::<M, _>(c, Call::GetReal, BaseType::Real, (vr, nvr, value), Access::real)
}

/// fmi2GetInteger.
///
/// # Safety
/// `vr` and `value` must be NULL or point to `nvr` elements.
pub unsafe fn fmi2GetInteger<M: SerializableModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    get_values::<M, _>(
        c,
        Call::GetInteger,
        BaseType::Integer,
        (vr, nvr, value),
        Access::integer,
    )
}

/// fmi2GetBoolean.
///
/// # Safety
/// `vr` and `value` must be NULL or point to `nvr` elements.
pub unsafe fn fmi2GetBoolean<M: SerializableModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    get_values::<M, _>(
        c,
        Call::GetBoolean,
        BaseType::Boolean,
        (vr, nvr, value),
        |access, model| access.boolean(model).map(boolean),
    )
}

/// fmi2SetReal: rejects the whole call, storing nothing, if any value is invalid.
///
/// # Safety
/// `vr` and `value` must be NULL or point to `nvr` elements.
pub unsafe fn fmi2SetReal<M: SerializableModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    set_values::<M, _, _>(
        c,
        Call::SetReal,
        BaseType::Real,
        (vr, nvr, value),
        |v| v,
        Access::set_real,
    )
}

/// fmi2SetInteger: rejects the whole call, storing nothing, if any value is invalid.
///
/// # Safety
/// `vr` and `value` must be NULL or point to `nvr` elements.
pub unsafe fn fmi2SetInteger<M: SerializableModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    set_values::<M, _, _>(
        c,
        Call::SetInteger,
        BaseType::Integer,
        (vr, nvr, value),
        |v| v,
        Access::set_integer,
    )
}

/// fmi2SetBoolean: rejects the whole call, storing nothing, if any value is invalid.
///
/// # Safety
/// `vr` and `value` must be NULL or point to `nvr` elements.
pub unsafe fn fmi2SetBoolean<M: SerializableModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    set_values::<M, _, _>(
        c,
        Call::SetBoolean,
        BaseType::Boolean,
        (vr, nvr, value),
        |v| v != FMI2_FALSE,
        Access::set_boolean,
    )
}

/// fmi2GetString: the model has no String variables, so any reference is unknown.
///
/// # Safety
/// `vr` and `value` must be NULL or point to `nvr` elements.
pub unsafe fn fmi2GetString<M: SerializableModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    with_instance::<M>(c, Call::GetString, |_| {
        let vrs = slice(vr, nvr, "vr")?;
        slice_mut(value, nvr, "value")?;
        match vrs.first() {
            Some(vr) => Err(error(format!("unknown String value reference {vr}"))),
            None => Ok(Status::OK),
        }
    })
}

/// fmi2SetString: the model has no String variables, so any reference is unknown.
///
/// # Safety
/// `vr` and `value` must be NULL or point to `nvr` elements.
pub unsafe fn fmi2SetString<M: SerializableModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    with_instance::<M>(c, Call::SetString, |_| {
        let vrs = slice(vr, nvr, "vr")?;
        slice(value, nvr, "value")?;
        match vrs.first() {
            Some(vr) => Err(error(format!("unknown String value reference {vr}"))),
            None => Ok(Status::OK),
        }
    })
}

// ---------------------------------------------------------------- FMU state

/// fmi2GetFMUstate: saves everything that changes during a run. If
/// `*FMUstate` is a snapshot already, it is overwritten in place (the same
/// pointer comes back); if NULL, new memory is allocated.
///
/// # Safety
/// `FMUstate` must be NULL or valid for reads and writes, and `*FMUstate`
/// NULL or a snapshot of this library not yet freed.
pub unsafe fn fmi2GetFMUstate<M: SerializableModel>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance::<M>(c, Call::GetFMUstate, |inst| {
        c_calls::get_fmu_state(inst, FMUstate)
    })
}

/// fmi2SetFMUstate: restores a snapshot of this instance or of another
/// instance of this FMU with the same interface kind.
///
/// # Safety
/// `FMUstate` must be NULL or a snapshot of this library not yet freed.
pub unsafe fn fmi2SetFMUstate<M: SerializableModel>(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    with_instance::<M>(c, Call::SetFMUstate, |inst| {
        c_calls::set_fmu_state(inst, FMUstate)
    })
}

/// fmi2FreeFMUstate: releases a snapshot and writes NULL back; a NULL
/// `*FMUstate` is accepted and does nothing.
///
/// # Safety
/// `FMUstate` must be NULL or valid for reads and writes, and `*FMUstate`
/// NULL or a snapshot of this library not yet freed.
pub unsafe fn fmi2FreeFMUstate<M: SerializableModel>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance::<M>(c, Call::FreeFMUstate, |inst| {
        c_calls::free_fmu_state(inst, FMUstate)
    })
}

/// fmi2SerializedFMUstateSize: the exact size of the serialized snapshot.
///
/// # Safety
/// `FMUstate` must be NULL or a snapshot of this library not yet freed;
/// `size` NULL or valid for writes.
pub unsafe fn fmi2SerializedFMUstateSize<M: SerializableModel>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    with_instance::<M>(c, Call::SerializedFMUstateSize, |inst| {
        c_calls::serialized_fmu_state_size(inst, FMUstate, size)
    })
}

/// fmi2SerializeFMUstate: writes the snapshot in the format of
/// [`super::fmu_state`]; `size` must be at least fmi2SerializedFMUstateSize.
///
/// # Safety
/// `FMUstate` must be NULL or a snapshot of this library not yet freed;
/// `serializedState` NULL or valid for `size` bytes of writes.
pub unsafe fn fmi2SerializeFMUstate<M: SerializableModel>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    with_instance::<M>(c, Call::SerializeFMUstate, |inst| {
        c_calls::serialize_fmu_state(inst, FMUstate, serializedState as *mut u8, size)
    })
}

/// fmi2DeSerializeFMUstate: reads a serialized snapshot of this FMU (any
/// instance), checking format, checksum, GUID and values; on success stores it
/// like fmi2GetFMUstate does (in place if `*FMUstate` is a snapshot, else in
/// new memory), on failure leaves `*FMUstate` as it was.
///
/// # Safety
/// `serializedState` must be NULL or valid for `size` bytes of reads;
/// `FMUstate` NULL or valid for reads and writes, and `*FMUstate` NULL or a
/// snapshot of this library not yet freed.
pub unsafe fn fmi2DeSerializeFMUstate<M: SerializableModel>(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance::<M>(c, Call::DeSerializeFMUstate, |inst| {
        c_calls::deserialize_fmu_state(inst, serializedState as *const u8, size, FMUstate)
    })
}

// ---------------------------------------------------------------- not offered

/// fmi2GetDirectionalDerivative: exact (forward-mode dual numbers).
///
/// # Safety
/// Each array must be NULL or hold the number of elements its count says.
pub unsafe fn fmi2GetDirectionalDerivative<M: SerializableModel>(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    with_instance::<M>(c, Call::GetDirectionalDerivative, |inst| {
        let unknown = slice(vUnknown_ref, nUnknown, "vUnknown_ref")?;
        let known = slice(vKnown_ref, nKnown, "vKnown_ref")?;
        let seeds = slice(dvKnown, nKnown, "dvKnown")?;
        inst.get_directional_derivative(
            unknown,
            known,
            seeds,
            slice_mut(dvUnknown, nUnknown, "dvUnknown")?,
        )
    })
}

/// fmi2SetRealInputDerivatives: first-order ramps of inputs over the next step.
///
/// # Safety
/// `vr`, `order` and `value` must be NULL or point to `nvr` elements.
pub unsafe fn fmi2SetRealInputDerivatives<M: SerializableModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    with_instance::<M>(c, Call::SetRealInputDerivatives, |inst| {
        let (vrs, orders) = (slice(vr, nvr, "vr")?, slice(order, nvr, "order")?);
        inst.set_input_derivatives(vrs, orders, slice(value, nvr, "value")?)
    })
}

/// fmi2GetRealOutputDerivatives: first derivatives of the state outputs.
///
/// # Safety
/// `vr`, `order` and `value` must be NULL or point to `nvr` elements.
pub unsafe fn fmi2GetRealOutputDerivatives<M: SerializableModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    with_instance::<M>(c, Call::GetRealOutputDerivatives, |inst| {
        let (vrs, orders) = (slice(vr, nvr, "vr")?, slice(order, nvr, "order")?);
        inst.get_output_derivatives(vrs, orders, slice_mut(value, nvr, "value")?)
    })
}

// ---------------------------------------------------------------- co-simulation

/// fmi2DoStep: synchronous; `currentCommunicationPoint` must be the FMU's time.
///
/// # Safety
/// `c` must be NULL or a live component of this library (see the standard).
pub unsafe fn fmi2DoStep<M: SerializableModel>(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    with_instance::<M>(c, Call::DoStep, |inst| {
        inst.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

/// fmi2CancelStep: steps are never asynchronous, so there is nothing to cancel.
///
/// # Safety
/// `c` must be NULL or a live component of this library (see the standard).
pub unsafe fn fmi2CancelStep<M: SerializableModel>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, Call::CancelStep, |_| Ok(Status::OK))
}

fn status_kind_not_provided(kind: fmi2StatusKind, what: &str) -> CallResult {
    Err(Failure {
        status: Status::Discard,
        message: format!("status kind {kind} has no {what} value here (steps are never asynchronous)"),
    })
}

/// fmi2GetStatus: no status kind applies (steps never return fmi2Pending).
///
/// # Safety
/// `value` must be NULL or valid for writes.
pub unsafe fn fmi2GetStatus<M: SerializableModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    with_instance::<M>(c, Call::GetStatus, |_| {
        out(value, "value")?;
        status_kind_not_provided(s, "fmi2Status")
    })
}

/// fmi2GetRealStatus: answers fmi2LastSuccessfulTime.
///
/// # Safety
/// `value` must be NULL or valid for writes.
pub unsafe fn fmi2GetRealStatus<M: SerializableModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    with_instance::<M>(c, Call::GetRealStatus, |inst| {
        let value = out(value, "value")?;
        if s != FMI2_LAST_SUCCESSFUL_TIME {
            return status_kind_not_provided(s, "Real");
        }
        *value = inst.time();
        Ok(Status::OK)
    })
}

/// fmi2GetIntegerStatus: no status kind has an Integer value.
///
/// # Safety
/// `value` must be NULL or valid for writes.
pub unsafe fn fmi2GetIntegerStatus<M: SerializableModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    with_instance::<M>(c, Call::GetIntegerStatus, |_| {
        out(value, "value")?;
        status_kind_not_provided(s, "Integer")
    })
}

/// fmi2GetBooleanStatus: answers fmi2Terminated (the model never asks to stop).
///
/// # Safety
/// `value` must be NULL or valid for writes.
pub unsafe fn fmi2GetBooleanStatus<M: SerializableModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    with_instance::<M>(c, Call::GetBooleanStatus, |_| {
        let value = out(value, "value")?;
        if s != FMI2_TERMINATED {
            return status_kind_not_provided(s, "Boolean");
        }
        *value = FMI2_FALSE;
        Ok(Status::OK)
    })
}

/// fmi2GetStringStatus: fmi2PendingStatus never applies (no asynchronous steps).
///
/// # Safety
/// `value` must be NULL or valid for writes.
pub unsafe fn fmi2GetStringStatus<M: SerializableModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    with_instance::<M>(c, Call::GetStringStatus, |_| {
        out(value, "value")?;
        status_kind_not_provided(s, "String")
    })
}

// ---------------------------------------------------------------- model exchange

/// fmi2EnterEventMode.
///
/// # Safety
/// `c` must be NULL or a live component of this library (see the standard).
pub unsafe fn fmi2EnterEventMode<M: SerializableModel>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, Call::EnterEventMode, |inst| inst.enter_event_mode())
}

/// fmi2NewDiscreteStates.
///
/// # Safety
/// `fmi2eventInfo` must be NULL or valid for writes.
pub unsafe fn fmi2NewDiscreteStates<M: SerializableModel>(
    c: fmi2Component,
    fmi2eventInfo: *mut fmi2EventInfo,
) -> fmi2Status {
    with_instance::<M>(c, Call::NewDiscreteStates, |inst| {
        let info = out(fmi2eventInfo, "eventInfo")?;
        let update = inst.update_discrete_states()?;
        *info = fmi2EventInfo {
            newDiscreteStatesNeeded: FMI2_FALSE,
            terminateSimulation: FMI2_FALSE,
            nominalsOfContinuousStatesChanged: FMI2_FALSE,
            valuesOfContinuousStatesChanged: boolean(update.states_changed),
            nextEventTimeDefined: boolean(update.next_event_time.is_some()),
            nextEventTime: update.next_event_time.unwrap_or(0.0),
        };
        Ok(Status::OK)
    })
}

/// fmi2EnterContinuousTimeMode.
///
/// # Safety
/// `c` must be NULL or a live component of this library (see the standard).
pub unsafe fn fmi2EnterContinuousTimeMode<M: SerializableModel>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, Call::EnterContinuousTimeMode, |inst| {
        inst.enter_continuous_time_mode()
    })
}

/// fmi2CompletedIntegratorStep.
///
/// # Safety
/// The out-pointers must be NULL or valid for writes.
pub unsafe fn fmi2CompletedIntegratorStep<M: SerializableModel>(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    with_instance::<M>(c, Call::CompletedIntegratorStep, |inst| {
        let enter = out(enterEventMode, "enterEventMode")?;
        let terminate = out(terminateSimulation, "terminateSimulation")?;
        *enter = boolean(inst.completed_integrator_step()?);
        *terminate = FMI2_FALSE;
        Ok(Status::OK)
    })
}

/// fmi2SetTime.
///
/// # Safety
/// `c` must be NULL or a live component of this library (see the standard).
pub unsafe fn fmi2SetTime<M: SerializableModel>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    with_instance::<M>(c, Call::SetTime, |inst| inst.set_time(time))
}

/// fmi2SetContinuousStates.
///
/// # Safety
/// `x` must be NULL or point to `nx` elements.
pub unsafe fn fmi2SetContinuousStates<M: SerializableModel>(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    with_instance::<M>(c, Call::SetContinuousStates, |inst| {
        inst.set_continuous_states(slice(x, nx, "x")?)
    })
}

/// fmi2GetDerivatives.
///
/// # Safety
/// `derivatives` must be NULL or point to `nx` elements.
pub unsafe fn fmi2GetDerivatives<M: SerializableModel>(
    c: fmi2Component,
    derivatives: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    with_instance::<M>(c, Call::GetDerivatives, |inst| {
        inst.get_derivatives(slice_mut(derivatives, nx, "derivatives")?)
    })
}

/// fmi2GetEventIndicators.
///
/// # Safety
/// `eventIndicators` must be NULL or point to `ni` elements.
pub unsafe fn fmi2GetEventIndicators<M: SerializableModel>(
    c: fmi2Component,
    eventIndicators: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    with_instance::<M>(c, Call::GetEventIndicators, |inst| {
        inst.get_event_indicators(slice_mut(eventIndicators, ni, "eventIndicators")?)
    })
}

/// fmi2GetContinuousStates.
///
/// # Safety
/// `x` must be NULL or point to `nx` elements.
pub unsafe fn fmi2GetContinuousStates<M: SerializableModel>(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    with_instance::<M>(c, Call::GetContinuousStates, |inst| {
        inst.get_continuous_states(slice_mut(x, nx, "x")?)
    })
}

/// fmi2GetNominalsOfContinuousStates.
///
/// # Safety
/// `x_nominal` must be NULL or point to `nx` elements.
pub unsafe fn fmi2GetNominalsOfContinuousStates<M: SerializableModel>(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    with_instance::<M>(c, Call::GetNominalsOfContinuousStates, |inst| {
        inst.get_nominals(slice_mut(x_nominal, nx, "x_nominal")?)
    })
}
