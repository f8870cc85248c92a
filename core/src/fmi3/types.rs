//! The C types of the FMI 3.0 headers (fmi3PlatformTypes.h,
//! fmi3FunctionTypes.h) that the functions here take.

#![allow(non_camel_case_types)]

use std::ffi::{c_char, c_void};

pub use crate::fmi::status::Status as fmi3Status;

/// fmi3Instance: pointer to an instance.
pub type fmi3Instance = *mut c_void;
/// fmi3InstanceEnvironment: the importer's pointer, passed back to its callbacks.
pub type fmi3InstanceEnvironment = *mut c_void;
/// fmi3FMUState: pointer to a snapshot.
pub type fmi3FMUState = *mut c_void;
/// fmi3ValueReference.
pub type fmi3ValueReference = u32;
/// fmi3Float32.
pub type fmi3Float32 = f32;
/// fmi3Float64.
pub type fmi3Float64 = f64;
/// fmi3Int8.
pub type fmi3Int8 = i8;
/// fmi3UInt8.
pub type fmi3UInt8 = u8;
/// fmi3Int16.
pub type fmi3Int16 = i16;
/// fmi3UInt16.
pub type fmi3UInt16 = u16;
/// fmi3Int32.
pub type fmi3Int32 = i32;
/// fmi3UInt32.
pub type fmi3UInt32 = u32;
/// fmi3Int64.
pub type fmi3Int64 = i64;
/// fmi3UInt64.
pub type fmi3UInt64 = u64;
/// fmi3Boolean: C's `bool`, taken as its byte so that a value other than 0
/// or 1 from the importer is not undefined behaviour here (any nonzero byte
/// is true).
pub type fmi3Boolean = u8;
/// fmi3Char.
pub type fmi3Char = c_char;
/// fmi3String.
pub type fmi3String = *const fmi3Char;
/// fmi3Byte.
pub type fmi3Byte = u8;
/// fmi3Binary.
pub type fmi3Binary = *const fmi3Byte;
/// fmi3Clock: a `bool` like fmi3Boolean.
pub type fmi3Clock = u8;
/// fmi3True.
pub const FMI3_TRUE: fmi3Boolean = 1;
/// fmi3False.
pub const FMI3_FALSE: fmi3Boolean = 0;

/// fmi3DependencyKind, as the C enum's int values.
pub type fmi3DependencyKind = i32;
/// fmi3IntervalQualifier, as the C enum's int values.
pub type fmi3IntervalQualifier = i32;

/// fmi3LogMessageCallback.
pub type fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String)>;
/// fmi3IntermediateUpdateCallback (never called: no intermediate update).
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Float64,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ),
>;
/// fmi3ClockUpdateCallback (Scheduled Execution, not offered).
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;
/// fmi3LockPreemptionCallback (Scheduled Execution, not offered).
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
/// fmi3UnlockPreemptionCallback (Scheduled Execution, not offered).
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;
