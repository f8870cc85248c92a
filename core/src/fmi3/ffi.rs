//! The `fmi3*` functions: turn C pointers into safe arguments and call the
//! shared instance of [`crate::fmi`] inside its guard, with FMI 3.0's state
//! table. What FMI 3.0 has and this FMU does not offer (clocks, structural
//! parameters, Co-Simulation's Event Mode, Scheduled Execution, variables of
//! the types other than Float64, Int32 and Boolean) is refused with a
//! message that says so.

#![allow(non_snake_case)]

use std::ffi::c_char;

use super::states::Call;
use super::types::*;
use crate::fmi::c_args::{out, slice, slice_mut};
use crate::fmi::c_calls;
use crate::fmi::fmu_state::SerializableModel;
use crate::fmi::guard::guard;
use crate::fmi::instance::{error, CallResult, Failure, Instance};
use crate::fmi::logger::Logger;
use crate::fmi::states::{Interface, State};
use crate::variables::{Access, BaseType, FmuModel};

/// Runs `body` on the instance behind `instance` in the shared guard (state
/// check with FMI 3.0's table, failure logged as "fmi3Xxx: reason", panic
/// turned into fmi3Fatal). A call that fails with fmi3Error leaves the
/// instance in Terminated, as FMI 3.0 says (2.3, "If any function called in
/// super state FMU State Settable returns fmi3Error, the FMU enters state
/// Terminated"): from there fmi3Reset, fmi3SetFMUState or the getters.
///
/// # Safety
/// `instance` must be NULL or an instance that fmi3Instantiate* of this
/// library returned for model `M` and that has not been freed, used by one
/// thread at a time (the standard's contract).
#[inline]
unsafe fn with_instance<M: FmuModel>(
    instance: fmi3Instance,
    call: Call,
    body: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> fmi3Status {
    let status = guard::<M, Call>(instance, call, body);
    if status == fmi3Status::Error {
        // SAFETY: as for the guard, which has returned: no borrow is alive.
        if let Some(inst) = unsafe { (instance as *mut Instance<M>).as_mut() } {
            inst.state = State::Terminated;
        }
    }
    status
}

/// An fmi3Boolean from the importer: any nonzero byte is true.
fn is_true(b: fmi3Boolean) -> bool {
    b != FMI3_FALSE
}

/// An fmi3Boolean for the importer.
fn boolean(b: bool) -> fmi3Boolean {
    if b {
        FMI3_TRUE
    } else {
        FMI3_FALSE
    }
}

/// Every variable is a scalar, so an array call has one value per reference.
fn check_values(nValueReferences: usize, nValues: usize) -> Result<(), Failure> {
    if nValues == nValueReferences {
        Ok(())
    } else {
        Err(error(format!(
            "nValues = {nValues}, but the {nValueReferences} value references are scalars"
        )))
    }
}

/// A refusal of every value reference of a type the FMU has no variable of.
fn no_variables(type_name: &str, vrs: &[fmi3ValueReference]) -> CallResult {
    match vrs.first() {
        Some(vr) => Err(error(format!(
            "unknown {type_name} value reference {vr}: this FMU has no {type_name} variables"
        ))),
        None => Ok(fmi3Status::OK),
    }
}

// ---------------------------------------------------------------- common

/// fmi3GetVersion.
pub fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// fmi3SetDebugLogging: with no categories, switches debug messages
/// (logEvents, logAll) on or off; otherwise sets each named category.
///
/// # Safety
/// `categories` must be NULL or point to `nCategories` strings.
pub unsafe fn fmi3SetDebugLogging<M: SerializableModel>(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    with_instance::<M>(instance, Call::SetDebugLogging, |inst| {
        c_calls::set_debug_logging(inst, is_true(loggingOn), nCategories, categories)
    })
}

/// fmi3InstantiateModelExchange: checks the name, the interface and the
/// instantiation token (the FMU's GUID); returns NULL, with the reason
/// logged if there is a callback, when it can't.
///
/// # Safety
/// Pointer arguments must be NULL or valid as the standard describes.
pub unsafe fn fmi3InstantiateModelExchange<M: SerializableModel>(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    let logger = |_: &str| Logger::fmi3(logMessage, instanceEnvironment, is_true(loggingOn));
    c_calls::instantiate::<M>(
        "fmi3InstantiateModelExchange",
        instanceName,
        Interface::ModelExchange,
        (instantiationToken, "instantiationToken"),
        logger,
    )
}

/// fmi3InstantiateCoSimulation: as fmi3InstantiateModelExchange; refuses
/// `eventModeUsed` (`hasEventMode="false"`). Early return is never taken, so
/// `earlyReturnAllowed` changes nothing; no intermediate variables exist.
///
/// # Safety
/// Pointer arguments must be NULL or valid as the standard describes.
#[allow(clippy::too_many_arguments)]
pub unsafe fn fmi3InstantiateCoSimulation<M: SerializableModel>(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    _earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let refusal = if is_true(eventModeUsed) {
        Some("eventModeUsed = true, but this FMU has no Event Mode in Co-Simulation (hasEventMode=\"false\")")
    } else if nRequiredIntermediateVariables != 0 {
        Some("requiredIntermediateVariables given, but this FMU provides no intermediate update")
    } else {
        None
    };
    if let Some(reason) = refusal {
        Logger::fmi3(logMessage, instanceEnvironment, false).log(
            fmi3Status::Error,
            &format!("fmi3InstantiateCoSimulation: {reason}"),
        );
        return std::ptr::null_mut();
    }
    let logger = |_: &str| Logger::fmi3(logMessage, instanceEnvironment, is_true(loggingOn));
    c_calls::instantiate::<M>(
        "fmi3InstantiateCoSimulation",
        instanceName,
        Interface::CoSimulation,
        (instantiationToken, "instantiationToken"),
        logger,
    )
}

/// fmi3InstantiateScheduledExecution: not offered; NULL, with the reason logged.
///
/// # Safety
/// `logMessage` must be NULL or a valid callback.
#[allow(clippy::too_many_arguments)]
pub unsafe fn fmi3InstantiateScheduledExecution<M: SerializableModel>(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let offered = M::INFO.interfaces;
    let offers = match (offered.co_simulation(), offered.model_exchange()) {
        (true, true) => "Co-Simulation and Model Exchange",
        (true, false) => "Co-Simulation only",
        _ => "Model Exchange only",
    };
    Logger::fmi3(logMessage, instanceEnvironment, false).log(
        fmi3Status::Error,
        &format!(
            "fmi3InstantiateScheduledExecution: Scheduled Execution is not offered: this FMU offers {offers}"
        ),
    );
    std::ptr::null_mut()
}

/// fmi3FreeInstance.
///
/// # Safety
/// `instance` must be NULL or an instance from fmi3Instantiate*, not yet freed.
pub unsafe fn fmi3FreeInstance<M: SerializableModel>(instance: fmi3Instance) {
    c_calls::free_instance::<M>(instance)
}

/// fmi3EnterInitializationMode: FMI 2.0's fmi2SetupExperiment and
/// fmi2EnterInitializationMode in one call.
///
/// # Safety
/// `instance` must be NULL or a live instance of this library.
pub unsafe fn fmi3EnterInitializationMode<M: SerializableModel>(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    with_instance::<M>(instance, Call::EnterInitializationMode, |inst| {
        let tolerance = is_true(toleranceDefined).then_some(tolerance);
        let stop = is_true(stopTimeDefined).then_some(stopTime);
        inst.setup_experiment(tolerance, startTime, stop)?;
        inst.enter_initialization_mode()
    })
}

/// fmi3ExitInitializationMode: invalid parameters are reported here;
/// Co-Simulation goes on in Step Mode, Model Exchange in Event Mode.
///
/// # Safety
/// `instance` must be NULL or a live instance of this library.
pub unsafe fn fmi3ExitInitializationMode<M: SerializableModel>(instance: fmi3Instance) -> fmi3Status {
    with_instance::<M>(instance, Call::ExitInitializationMode, |inst| {
        inst.exit_initialization_mode()
    })
}

/// fmi3EnterEventMode (Model Exchange).
///
/// # Safety
/// `instance` must be NULL or a live instance of this library.
pub unsafe fn fmi3EnterEventMode<M: SerializableModel>(instance: fmi3Instance) -> fmi3Status {
    with_instance::<M>(instance, Call::EnterEventMode, |inst| inst.enter_event_mode())
}

/// fmi3Terminate.
///
/// # Safety
/// `instance` must be NULL or a live instance of this library.
pub unsafe fn fmi3Terminate<M: SerializableModel>(instance: fmi3Instance) -> fmi3Status {
    with_instance::<M>(instance, Call::Terminate, |inst| inst.terminate())
}

/// fmi3Reset.
///
/// # Safety
/// `instance` must be NULL or a live instance of this library.
pub unsafe fn fmi3Reset<M: SerializableModel>(instance: fmi3Instance) -> fmi3Status {
    with_instance::<M>(instance, Call::Reset, |inst| inst.reset())
}

// ---------------------------------------------------------------- values

/// The values of `nvr` variables of `base` into `values`.
///
/// # Safety
/// As [`with_instance`]; the arrays must be NULL or hold `nvr` and
/// `nValues` elements.
unsafe fn get_values<M: FmuModel, T>(
    instance: fmi3Instance,
    call: Call,
    base: BaseType,
    (vr, nvr, values, nValues): (*const fmi3ValueReference, usize, *mut T, usize),
    read: impl Fn(&Access<M>, &M) -> Option<T>,
) -> fmi3Status {
    with_instance::<M>(instance, call, |inst| {
        check_values(nvr, nValues)?;
        // SAFETY: the caller passes arrays of nvr elements (or NULL, refused).
        let (vrs, values) = unsafe {
            (
                slice(vr, nvr, "valueReferences")?,
                slice_mut(values, nvr, "values")?,
            )
        };
        inst.get(base, vrs, values, read)
    })
}

/// Sets `nvr` variables of `base` from `values`, all or none.
///
/// # Safety
/// As [`with_instance`]; the arrays must be NULL or hold `nvr` and
/// `nValues` elements.
unsafe fn set_values<M: FmuModel, C: Copy, T: Copy + Into<f64> + std::fmt::Display>(
    instance: fmi3Instance,
    call: Call,
    base: BaseType,
    (vr, nvr, values, nValues): (*const fmi3ValueReference, usize, *const C, usize),
    convert: impl Fn(C) -> T,
    write: impl Fn(&Access<M>, &mut M, T),
) -> fmi3Status {
    with_instance::<M>(instance, call, |inst| {
        check_values(nvr, nValues)?;
        // SAFETY: the importer passes arrays of nvr elements (or NULL, refused).
        let (vrs, values) = unsafe { (slice(vr, nvr, "valueReferences")?, slice(values, nvr, "values")?) };
        inst.set(base, vrs, values, convert, write)
    })
}

/// A call on a type this FMU has no variables of: the arguments are
/// checked, and any value reference is unknown.
///
/// # Safety
/// As [`with_instance`]; `vr` must be NULL or hold `nvr` elements.
unsafe fn untyped<M: FmuModel>(
    instance: fmi3Instance,
    call: Call,
    type_name: &'static str,
    (vr, nvr, nValues): (*const fmi3ValueReference, usize, usize),
) -> fmi3Status {
    with_instance::<M>(instance, call, |_| {
        check_values(nvr, nValues)?;
        no_variables(type_name, slice(vr, nvr, "valueReferences")?)
    })
}

/// fmi3GetFloat64.
///
/// # Safety
/// `valueReferences` and `values` must be NULL or hold the elements their counts say.
pub unsafe fn fmi3GetFloat64<M: SerializableModel>(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    get_values::<M, _>(
        instance,
        Call::GetFloat64,
        BaseType::Real,
        (valueReferences, nValueReferences, values, nValues),
        Access::real,
    )
}

/// fmi3GetInt32.
///
/// # Safety
/// `valueReferences` and `values` must be NULL or hold the elements their counts say.
pub unsafe fn fmi3GetInt32<M: SerializableModel>(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    get_values::<M, _>(
        instance,
        Call::GetInt32,
        BaseType::Integer,
        (valueReferences, nValueReferences, values, nValues),
        Access::integer,
    )
}

/// fmi3GetBoolean.
///
/// # Safety
/// `valueReferences` and `values` must be NULL or hold the elements their counts say.
pub unsafe fn fmi3GetBoolean<M: SerializableModel>(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    get_values::<M, _>(
        instance,
        Call::GetBoolean,
        BaseType::Boolean,
        (valueReferences, nValueReferences, values, nValues),
        |access, model| access.boolean(model).map(boolean),
    )
}

/// fmi3SetFloat64: rejects the whole call, storing nothing, if any value is invalid.
///
/// # Safety
/// `valueReferences` and `values` must be NULL or hold the elements their counts say.
pub unsafe fn fmi3SetFloat64<M: SerializableModel>(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    set_values::<M, _, _>(
        instance,
        Call::SetFloat64,
        BaseType::Real,
        (valueReferences, nValueReferences, values, nValues),
        |v| v,
        Access::set_real,
    )
}

/// fmi3SetInt32: rejects the whole call, storing nothing, if any value is invalid.
///
/// # Safety
/// `valueReferences` and `values` must be NULL or hold the elements their counts say.
pub unsafe fn fmi3SetInt32<M: SerializableModel>(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    set_values::<M, _, _>(
        instance,
        Call::SetInt32,
        BaseType::Integer,
        (valueReferences, nValueReferences, values, nValues),
        |v| v,
        Access::set_integer,
    )
}

/// fmi3SetBoolean: rejects the whole call, storing nothing, if any value is invalid.
///
/// # Safety
/// `valueReferences` and `values` must be NULL or hold the elements their counts say.
pub unsafe fn fmi3SetBoolean<M: SerializableModel>(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    set_values::<M, _, _>(
        instance,
        Call::SetBoolean,
        BaseType::Boolean,
        (valueReferences, nValueReferences, values, nValues),
        is_true,
        Access::set_boolean,
    )
}

/// Declares the Get and Set functions of the types this FMU has no
/// variables of: each checks its arguments and refuses any value reference.
macro_rules! untyped_accessors {
    ($($get:ident = $get_call:ident, $set:ident = $set_call:ident, $type:ty, $name:literal;)*) => {
        $(
            #[doc = concat!(stringify!($get), ": this FMU has no ", $name, " variables.")]
            ///
            /// # Safety
            /// `valueReferences` must be NULL or hold `nValueReferences` elements.
            pub unsafe fn $get<M: SerializableModel>(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                _values: *mut $type,
                nValues: usize,
            ) -> fmi3Status {
                untyped::<M>(instance, Call::$get_call, $name, (valueReferences, nValueReferences, nValues))
            }

            #[doc = concat!(stringify!($set), ": this FMU has no ", $name, " variables.")]
            ///
            /// # Safety
            /// `valueReferences` must be NULL or hold `nValueReferences` elements.
            pub unsafe fn $set<M: SerializableModel>(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                _values: *const $type,
                nValues: usize,
            ) -> fmi3Status {
                untyped::<M>(instance, Call::$set_call, $name, (valueReferences, nValueReferences, nValues))
            }
        )*
    };
}

untyped_accessors! {
    fmi3GetFloat32 = GetFloat32, fmi3SetFloat32 = SetFloat32, fmi3Float32, "Float32";
    fmi3GetInt8 = GetInt8, fmi3SetInt8 = SetInt8, fmi3Int8, "Int8";
    fmi3GetUInt8 = GetUInt8, fmi3SetUInt8 = SetUInt8, fmi3UInt8, "UInt8";
    fmi3GetInt16 = GetInt16, fmi3SetInt16 = SetInt16, fmi3Int16, "Int16";
    fmi3GetUInt16 = GetUInt16, fmi3SetUInt16 = SetUInt16, fmi3UInt16, "UInt16";
    fmi3GetUInt32 = GetUInt32, fmi3SetUInt32 = SetUInt32, fmi3UInt32, "UInt32";
    fmi3GetInt64 = GetInt64, fmi3SetInt64 = SetInt64, fmi3Int64, "Int64";
    fmi3GetUInt64 = GetUInt64, fmi3SetUInt64 = SetUInt64, fmi3UInt64, "UInt64";
    fmi3GetString = GetString, fmi3SetString = SetString, fmi3String, "String";
}

/// fmi3GetBinary: this FMU has no Binary variables.
///
/// # Safety
/// `valueReferences` must be NULL or hold `nValueReferences` elements.
pub unsafe fn fmi3GetBinary<M: SerializableModel>(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *mut usize,
    _values: *mut fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    untyped::<M>(
        instance,
        Call::GetBinary,
        "Binary",
        (valueReferences, nValueReferences, nValues),
    )
}

/// fmi3SetBinary: this FMU has no Binary variables.
///
/// # Safety
/// `valueReferences` must be NULL or hold `nValueReferences` elements.
pub unsafe fn fmi3SetBinary<M: SerializableModel>(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *const usize,
    _values: *const fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    untyped::<M>(
        instance,
        Call::SetBinary,
        "Binary",
        (valueReferences, nValueReferences, nValues),
    )
}

// ---------------------------------------------------------------- clocks (none)

/// Declares the clock functions: this FMU has no clocks, so each refuses
/// any value reference (and accepts an empty list).
macro_rules! clock_functions {
    ($($function:ident = $call:ident($($arg:ident: $type:ty),*);)*) => {
        $(
            #[doc = concat!(stringify!($function), ": this FMU has no clocks.")]
            ///
            /// # Safety
            /// `valueReferences` must be NULL or hold `nValueReferences` elements.
            pub unsafe fn $function<M: SerializableModel>(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                $(_: $type,)*
            ) -> fmi3Status {
                with_instance::<M>(instance, Call::$call, |_| {
                    no_variables("Clock", slice(valueReferences, nValueReferences, "valueReferences")?)
                })
            }
        )*
    };
}

clock_functions! {
    fmi3GetClock = GetClock(values: *mut fmi3Clock);
    fmi3SetClock = SetClock(values: *const fmi3Clock);
    fmi3GetIntervalDecimal = GetIntervalDecimal(intervals: *mut fmi3Float64, qualifiers: *mut fmi3IntervalQualifier);
    fmi3GetIntervalFraction = GetIntervalFraction(counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64, qualifiers: *mut fmi3IntervalQualifier);
    fmi3GetShiftDecimal = GetShiftDecimal(shifts: *mut fmi3Float64);
    fmi3GetShiftFraction = GetShiftFraction(counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64);
    fmi3SetIntervalDecimal = SetIntervalDecimal(intervals: *const fmi3Float64);
    fmi3SetIntervalFraction = SetIntervalFraction(counters: *const fmi3UInt64, resolutions: *const fmi3UInt64);
    fmi3SetShiftDecimal = SetShiftDecimal(shifts: *const fmi3Float64);
    fmi3SetShiftFraction = SetShiftFraction(counters: *const fmi3UInt64, resolutions: *const fmi3UInt64);
}

// ---------------------------------------------------------------- dependencies

/// fmi3GetNumberOfVariableDependencies: not provided at run time; the
/// dependencies are the ModelStructure of modelDescription.xml.
///
/// # Safety
/// `nDependencies` must be NULL or valid for writes.
pub unsafe fn fmi3GetNumberOfVariableDependencies<M: SerializableModel>(
    instance: fmi3Instance,
    valueReference: fmi3ValueReference,
    nDependencies: *mut usize,
) -> fmi3Status {
    with_instance::<M>(instance, Call::GetNumberOfVariableDependencies, |_| {
        out(nDependencies, "nDependencies")?;
        Err(dependencies_not_provided(valueReference))
    })
}

/// fmi3GetVariableDependencies: as fmi3GetNumberOfVariableDependencies.
///
/// # Safety
/// The arrays must be NULL or hold `nDependencies` elements.
pub unsafe fn fmi3GetVariableDependencies<M: SerializableModel>(
    instance: fmi3Instance,
    dependent: fmi3ValueReference,
    _elementIndicesOfDependent: *mut usize,
    _independents: *mut fmi3ValueReference,
    _elementIndicesOfIndependents: *mut usize,
    _dependencyKinds: *mut fmi3DependencyKind,
    _nDependencies: usize,
) -> fmi3Status {
    with_instance::<M>(instance, Call::GetVariableDependencies, |_| {
        Err(dependencies_not_provided(dependent))
    })
}

fn dependencies_not_provided(vr: fmi3ValueReference) -> Failure {
    error(format!(
        "dependencies of value reference {vr}: not provided at run time \
         (they never change: see the ModelStructure of modelDescription.xml)"
    ))
}

// ---------------------------------------------------------------- FMU state

/// fmi3GetFMUState: saves everything that changes during a run; overwrites
/// `*FMUState` in place if it is a snapshot already, else allocates one.
///
/// # Safety
/// `FMUState` must be NULL or valid for reads and writes, and `*FMUState`
/// NULL or a snapshot of this library not yet freed.
pub unsafe fn fmi3GetFMUState<M: SerializableModel>(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    with_instance::<M>(instance, Call::GetFMUState, |inst| {
        c_calls::get_fmu_state(inst, FMUState)
    })
}

/// fmi3SetFMUState: restores a snapshot of an instance of this FMU with
/// the same interface kind.
///
/// # Safety
/// `FMUState` must be NULL or a snapshot of this library not yet freed.
pub unsafe fn fmi3SetFMUState<M: SerializableModel>(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    with_instance::<M>(instance, Call::SetFMUState, |inst| {
        c_calls::set_fmu_state(inst, FMUState)
    })
}

/// fmi3FreeFMUState: releases a snapshot and writes NULL back.
///
/// # Safety
/// As [`fmi3GetFMUState`].
pub unsafe fn fmi3FreeFMUState<M: SerializableModel>(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    with_instance::<M>(instance, Call::FreeFMUState, |inst| {
        c_calls::free_fmu_state(inst, FMUState)
    })
}

/// fmi3SerializedFMUStateSize.
///
/// # Safety
/// `FMUState` must be NULL or a snapshot of this library; `size` NULL or valid for writes.
pub unsafe fn fmi3SerializedFMUStateSize<M: SerializableModel>(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    with_instance::<M>(instance, Call::SerializedFMUStateSize, |inst| {
        c_calls::serialized_fmu_state_size(inst, FMUState, size)
    })
}

/// fmi3SerializeFMUState: the same byte format as FMI 2.0's.
///
/// # Safety
/// `FMUState` must be NULL or a snapshot of this library; `serializedState`
/// NULL or valid for `size` bytes of writes.
pub unsafe fn fmi3SerializeFMUState<M: SerializableModel>(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    with_instance::<M>(instance, Call::SerializeFMUState, |inst| {
        c_calls::serialize_fmu_state(inst, FMUState, serializedState, size)
    })
}

/// fmi3DeserializeFMUState.
///
/// # Safety
/// `serializedState` must be NULL or valid for `size` bytes of reads;
/// `FMUState` as in [`fmi3GetFMUState`].
pub unsafe fn fmi3DeserializeFMUState<M: SerializableModel>(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    with_instance::<M>(instance, Call::DeserializeFMUState, |inst| {
        c_calls::deserialize_fmu_state(inst, serializedState, size, FMUState)
    })
}

// ---------------------------------------------------------------- derivatives

/// The four arrays of fmi3GetDirectionalDerivative and
/// fmi3GetAdjointDerivative, with `nSeed` and `nSensitivity` checked
/// against the counts that they must equal for scalars.
///
/// # Safety
/// Each array must be NULL or hold the elements its count says.
#[allow(clippy::type_complexity)]
unsafe fn derivative_arrays<'a>(
    (unknowns, nUnknowns): (*const fmi3ValueReference, usize),
    (knowns, nKnowns): (*const fmi3ValueReference, usize),
    (seed, nSeed, expected_seed): (*const fmi3Float64, usize, usize),
    (sensitivity, nSensitivity, expected_sensitivity): (*mut fmi3Float64, usize, usize),
) -> Result<(&'a [u32], &'a [u32], &'a [f64], &'a mut [f64]), Failure> {
    if nSeed != expected_seed || nSensitivity != expected_sensitivity {
        return Err(error(format!(
            "nSeed = {nSeed} and nSensitivity = {nSensitivity}, but the variables are scalars: \
             expected {expected_seed} and {expected_sensitivity}"
        )));
    }
    Ok((
        slice(unknowns, nUnknowns, "unknowns")?,
        slice(knowns, nKnowns, "knowns")?,
        slice(seed, nSeed, "seed")?,
        slice_mut(sensitivity, nSensitivity, "sensitivity")?,
    ))
}

/// fmi3GetDirectionalDerivative: exact (forward-mode dual numbers), the
/// same as fmi2GetDirectionalDerivative.
///
/// # Safety
/// Each array must be NULL or hold the elements its count says.
#[allow(clippy::too_many_arguments)]
pub unsafe fn fmi3GetDirectionalDerivative<M: SerializableModel>(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: usize,
    knowns: *const fmi3ValueReference,
    nKnowns: usize,
    seed: *const fmi3Float64,
    nSeed: usize,
    sensitivity: *mut fmi3Float64,
    nSensitivity: usize,
) -> fmi3Status {
    with_instance::<M>(instance, Call::GetDirectionalDerivative, |inst| {
        let (unknown, known, seed, sensitivity) = derivative_arrays(
            (unknowns, nUnknowns),
            (knowns, nKnowns),
            (seed, nSeed, nKnowns),
            (sensitivity, nSensitivity, nUnknowns),
        )?;
        inst.get_directional_derivative(unknown, known, seed, sensitivity)
    })
}

/// fmi3GetAdjointDerivative: the transposed Jacobian times the seed, from
/// the same exact derivatives.
///
/// # Safety
/// Each array must be NULL or hold the elements its count says.
#[allow(clippy::too_many_arguments)]
pub unsafe fn fmi3GetAdjointDerivative<M: SerializableModel>(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: usize,
    knowns: *const fmi3ValueReference,
    nKnowns: usize,
    seed: *const fmi3Float64,
    nSeed: usize,
    sensitivity: *mut fmi3Float64,
    nSensitivity: usize,
) -> fmi3Status {
    with_instance::<M>(instance, Call::GetAdjointDerivative, |inst| {
        let (unknown, known, seed, sensitivity) = derivative_arrays(
            (unknowns, nUnknowns),
            (knowns, nKnowns),
            (seed, nSeed, nUnknowns),
            (sensitivity, nSensitivity, nKnowns),
        )?;
        inst.get_adjoint_derivative(unknown, known, seed, sensitivity)
    })
}

/// fmi3GetOutputDerivatives: first derivatives of the state outputs.
///
/// # Safety
/// `valueReferences`, `orders` and `values` must be NULL or hold the elements their counts say.
pub unsafe fn fmi3GetOutputDerivatives<M: SerializableModel>(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    orders: *const fmi3Int32,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    with_instance::<M>(instance, Call::GetOutputDerivatives, |inst| {
        check_values(nValueReferences, nValues)?;
        let vrs = slice(valueReferences, nValueReferences, "valueReferences")?;
        let orders = slice(orders, nValueReferences, "orders")?;
        inst.get_output_derivatives(vrs, orders, slice_mut(values, nValues, "values")?)
    })
}

// ---------------------------------------------------------------- configuration (none)

/// fmi3EnterConfigurationMode: refused, there being no structural parameter.
///
/// # Safety
/// `instance` must be NULL or a live instance of this library.
pub unsafe fn fmi3EnterConfigurationMode<M: SerializableModel>(instance: fmi3Instance) -> fmi3Status {
    with_instance::<M>(instance, Call::EnterConfigurationMode, |_| {
        Err(error(
            "this FMU has no structural parameters, so there is nothing to configure",
        ))
    })
}

/// fmi3ExitConfigurationMode: never legal, Configuration Mode never being entered.
///
/// # Safety
/// `instance` must be NULL or a live instance of this library.
pub unsafe fn fmi3ExitConfigurationMode<M: SerializableModel>(instance: fmi3Instance) -> fmi3Status {
    with_instance::<M>(instance, Call::ExitConfigurationMode, |_| Ok(fmi3Status::OK))
}

// ---------------------------------------------------------------- event mode

/// fmi3EvaluateDiscreteStates: not provided (`providesEvaluateDiscreteStates="false"`).
///
/// # Safety
/// `instance` must be NULL or a live instance of this library.
pub unsafe fn fmi3EvaluateDiscreteStates<M: SerializableModel>(instance: fmi3Instance) -> fmi3Status {
    with_instance::<M>(instance, Call::EvaluateDiscreteStates, |_| {
        Err(error(
            "not provided (providesEvaluateDiscreteStates=\"false\"): use fmi3UpdateDiscreteStates",
        ))
    })
}

/// fmi3UpdateDiscreteStates: one event iteration (the controller and the
/// IMU sample if due, the ground takes or releases the vehicle); the next
/// sample is the next time event.
///
/// # Safety
/// The out-pointers must be NULL or valid for writes.
pub unsafe fn fmi3UpdateDiscreteStates<M: SerializableModel>(
    instance: fmi3Instance,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    with_instance::<M>(instance, Call::UpdateDiscreteStates, |inst| {
        let need_update = out(discreteStatesNeedUpdate, "discreteStatesNeedUpdate")?;
        let terminate = out(terminateSimulation, "terminateSimulation")?;
        let nominals = out(
            nominalsOfContinuousStatesChanged,
            "nominalsOfContinuousStatesChanged",
        )?;
        let values = out(valuesOfContinuousStatesChanged, "valuesOfContinuousStatesChanged")?;
        let time_defined = out(nextEventTimeDefined, "nextEventTimeDefined")?;
        let time = out(nextEventTime, "nextEventTime")?;
        let update = inst.update_discrete_states()?;
        *need_update = FMI3_FALSE;
        *terminate = FMI3_FALSE;
        *nominals = FMI3_FALSE;
        *values = boolean(update.states_changed);
        *time_defined = boolean(update.next_event_time.is_some());
        *time = update.next_event_time.unwrap_or(0.0);
        Ok(fmi3Status::OK)
    })
}

/// fmi3EnterStepMode: refused, Co-Simulation having no Event Mode here
/// (fmi3ExitInitializationMode enters Step Mode).
///
/// # Safety
/// `instance` must be NULL or a live instance of this library.
pub unsafe fn fmi3EnterStepMode<M: SerializableModel>(instance: fmi3Instance) -> fmi3Status {
    with_instance::<M>(instance, Call::EnterStepMode, |_| {
        Err(error(
            "this FMU has no Event Mode in Co-Simulation (hasEventMode=\"false\"): \
             fmi3ExitInitializationMode enters Step Mode",
        ))
    })
}

/// fmi3ActivateModelPartition: Scheduled Execution is not offered.
///
/// # Safety
/// `instance` must be NULL or a live instance of this library.
pub unsafe fn fmi3ActivateModelPartition<M: SerializableModel>(
    instance: fmi3Instance,
    _clockReference: fmi3ValueReference,
    _activationTime: fmi3Float64,
) -> fmi3Status {
    with_instance::<M>(instance, Call::ActivateModelPartition, |_| Ok(fmi3Status::OK))
}

// ---------------------------------------------------------------- co-simulation

/// fmi3DoStep: synchronous, never returns early, never asks for event
/// handling or to terminate; `currentCommunicationPoint` must be the FMU's
/// time. Every out-pointer is checked before the step.
///
/// # Safety
/// The out-pointers must be NULL or valid for writes.
#[allow(clippy::too_many_arguments)]
pub unsafe fn fmi3DoStep<M: SerializableModel>(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    with_instance::<M>(instance, Call::DoStep, |inst| {
        let event = out(eventHandlingNeeded, "eventHandlingNeeded")?;
        let terminate = out(terminateSimulation, "terminateSimulation")?;
        let early = out(earlyReturn, "earlyReturn")?;
        let last = out(lastSuccessfulTime, "lastSuccessfulTime")?;
        let status = inst.do_step(currentCommunicationPoint, communicationStepSize);
        *event = FMI3_FALSE;
        *terminate = FMI3_FALSE;
        *early = FMI3_FALSE;
        *last = inst.time();
        status
    })
}

// ---------------------------------------------------------------- model exchange

/// fmi3EnterContinuousTimeMode.
///
/// # Safety
/// `instance` must be NULL or a live instance of this library.
pub unsafe fn fmi3EnterContinuousTimeMode<M: SerializableModel>(instance: fmi3Instance) -> fmi3Status {
    with_instance::<M>(instance, Call::EnterContinuousTimeMode, |inst| {
        inst.enter_continuous_time_mode()
    })
}

/// fmi3CompletedIntegratorStep: no step events, nothing to terminate.
///
/// # Safety
/// The out-pointers must be NULL or valid for writes.
pub unsafe fn fmi3CompletedIntegratorStep<M: SerializableModel>(
    instance: fmi3Instance,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    enterEventMode: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status {
    with_instance::<M>(instance, Call::CompletedIntegratorStep, |inst| {
        let enter = out(enterEventMode, "enterEventMode")?;
        let terminate = out(terminateSimulation, "terminateSimulation")?;
        *enter = boolean(inst.completed_integrator_step()?);
        *terminate = FMI3_FALSE;
        Ok(fmi3Status::OK)
    })
}

/// fmi3SetTime.
///
/// # Safety
/// `instance` must be NULL or a live instance of this library.
pub unsafe fn fmi3SetTime<M: SerializableModel>(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    with_instance::<M>(instance, Call::SetTime, |inst| inst.set_time(time))
}

/// fmi3SetContinuousStates.
///
/// # Safety
/// `continuousStates` must be NULL or hold `nContinuousStates` elements.
pub unsafe fn fmi3SetContinuousStates<M: SerializableModel>(
    instance: fmi3Instance,
    continuousStates: *const fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    with_instance::<M>(instance, Call::SetContinuousStates, |inst| {
        inst.set_continuous_states(slice(continuousStates, nContinuousStates, "continuousStates")?)
    })
}

/// fmi3GetContinuousStateDerivatives.
///
/// # Safety
/// `derivatives` must be NULL or hold `nContinuousStates` elements.
pub unsafe fn fmi3GetContinuousStateDerivatives<M: SerializableModel>(
    instance: fmi3Instance,
    derivatives: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    with_instance::<M>(instance, Call::GetContinuousStateDerivatives, |inst| {
        inst.get_derivatives(slice_mut(derivatives, nContinuousStates, "derivatives")?)
    })
}

/// fmi3GetEventIndicators.
///
/// # Safety
/// `eventIndicators` must be NULL or hold `nEventIndicators` elements.
pub unsafe fn fmi3GetEventIndicators<M: SerializableModel>(
    instance: fmi3Instance,
    eventIndicators: *mut fmi3Float64,
    nEventIndicators: usize,
) -> fmi3Status {
    with_instance::<M>(instance, Call::GetEventIndicators, |inst| {
        inst.get_event_indicators(slice_mut(eventIndicators, nEventIndicators, "eventIndicators")?)
    })
}

/// fmi3GetContinuousStates.
///
/// # Safety
/// `continuousStates` must be NULL or hold `nContinuousStates` elements.
pub unsafe fn fmi3GetContinuousStates<M: SerializableModel>(
    instance: fmi3Instance,
    continuousStates: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    with_instance::<M>(instance, Call::GetContinuousStates, |inst| {
        inst.get_continuous_states(slice_mut(
            continuousStates,
            nContinuousStates,
            "continuousStates",
        )?)
    })
}

/// fmi3GetNominalsOfContinuousStates.
///
/// # Safety
/// `nominals` must be NULL or hold `nContinuousStates` elements.
pub unsafe fn fmi3GetNominalsOfContinuousStates<M: SerializableModel>(
    instance: fmi3Instance,
    nominals: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    with_instance::<M>(instance, Call::GetNominalsOfContinuousStates, |inst| {
        inst.get_nominals(slice_mut(nominals, nContinuousStates, "nominals")?)
    })
}

/// fmi3GetNumberOfEventIndicators: fixed, as in modelDescription.xml.
///
/// # Safety
/// `nEventIndicators` must be NULL or valid for writes.
pub unsafe fn fmi3GetNumberOfEventIndicators<M: SerializableModel>(
    instance: fmi3Instance,
    nEventIndicators: *mut usize,
) -> fmi3Status {
    with_instance::<M>(instance, Call::GetNumberOfEventIndicators, |_| {
        *out(nEventIndicators, "nEventIndicators")? = M::EVENT_INDICATOR_COUNT;
        Ok(fmi3Status::OK)
    })
}

/// fmi3GetNumberOfContinuousStates: fixed, as in modelDescription.xml.
///
/// # Safety
/// `nContinuousStates` must be NULL or valid for writes.
pub unsafe fn fmi3GetNumberOfContinuousStates<M: SerializableModel>(
    instance: fmi3Instance,
    nContinuousStates: *mut usize,
) -> fmi3Status {
    with_instance::<M>(instance, Call::GetNumberOfContinuousStates, |_| {
        *out(nContinuousStates, "nContinuousStates")? = M::STATE_COUNT;
        Ok(fmi3Status::OK)
    })
}
