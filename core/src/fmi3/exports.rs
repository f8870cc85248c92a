//! The exported `fmi3*` functions, written once for every FMU of the
//! workspace: [`export_fmi3!`](crate::export_fmi3!) gives a model's cdylib its exports, each a
//! one-line call of the shared, generic implementation in [`super::ffi`],
//! in the order of `fmi3FunctionTypes.h`. As for FMI 2.0 (see
//! `crate::fmi2::exports`), this crate exports nothing itself, and
//! `cargo xtask fmu` generates the C header from the body between the BEGIN
//! and END lines, so that the official headers check every signature here.

/// Exports the FMI 3.0 functions for the model type given by its full path
/// (e.g. `hexacopter_core::simulator::Simulator`), in a module
/// `fmi3_exports` of the invoking crate. Invoke it once per cdylib, beside
/// [`crate::export_fmi2!`]: one binary offers both versions.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        /// The exported FMI 3.0 functions of this FMU.
        #[allow(non_snake_case, unsafe_code)]
        pub mod fmi3_exports {
            use std::ffi::c_char;

            use $crate::fmi3::types::*;

            // BEGIN exports
            /// fmi3GetVersion: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetVersion`.
            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                $crate::fmi3::ffi::fmi3GetVersion()
            }

            /// fmi3SetDebugLogging: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetDebugLogging`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                instance: fmi3Instance,
                loggingOn: fmi3Boolean,
                nCategories: usize,
                categories: *const fmi3String,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetDebugLogging::<$model>(instance, loggingOn, nCategories, categories)
            }

            /// fmi3InstantiateModelExchange: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3InstantiateModelExchange`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                _resourcePath: fmi3String,
                _visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
            ) -> fmi3Instance {
                $crate::fmi3::ffi::fmi3InstantiateModelExchange::<$model>(
                    instanceName,
                    instantiationToken,
                    _resourcePath,
                    _visible,
                    loggingOn,
                    instanceEnvironment,
                    logMessage,
                )
            }

            /// fmi3InstantiateCoSimulation: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3InstantiateCoSimulation`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[allow(clippy::too_many_arguments)]
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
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
                $crate::fmi3::ffi::fmi3InstantiateCoSimulation::<$model>(
                    instanceName,
                    instantiationToken,
                    _resourcePath,
                    _visible,
                    loggingOn,
                    eventModeUsed,
                    _earlyReturnAllowed,
                    _requiredIntermediateVariables,
                    nRequiredIntermediateVariables,
                    instanceEnvironment,
                    logMessage,
                    _intermediateUpdate,
                )
            }

            /// fmi3InstantiateScheduledExecution: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3InstantiateScheduledExecution`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[allow(clippy::too_many_arguments)]
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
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
                $crate::fmi3::ffi::fmi3InstantiateScheduledExecution::<$model>(
                    _instanceName,
                    _instantiationToken,
                    _resourcePath,
                    _visible,
                    _loggingOn,
                    instanceEnvironment,
                    logMessage,
                    _clockUpdate,
                    _lockPreemption,
                    _unlockPreemption,
                )
            }

            /// fmi3FreeInstance: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3FreeInstance`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
                $crate::fmi3::ffi::fmi3FreeInstance::<$model>(instance)
            }

            /// fmi3EnterInitializationMode: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3EnterInitializationMode`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                instance: fmi3Instance,
                toleranceDefined: fmi3Boolean,
                tolerance: fmi3Float64,
                startTime: fmi3Float64,
                stopTimeDefined: fmi3Boolean,
                stopTime: fmi3Float64,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3EnterInitializationMode::<$model>(
                    instance,
                    toleranceDefined,
                    tolerance,
                    startTime,
                    stopTimeDefined,
                    stopTime,
                )
            }

            /// fmi3ExitInitializationMode: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3ExitInitializationMode`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
                $crate::fmi3::ffi::fmi3ExitInitializationMode::<$model>(instance)
            }

            /// fmi3EnterEventMode: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3EnterEventMode`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
                $crate::fmi3::ffi::fmi3EnterEventMode::<$model>(instance)
            }

            /// fmi3Terminate: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3Terminate`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
                $crate::fmi3::ffi::fmi3Terminate::<$model>(instance)
            }

            /// fmi3Reset: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3Reset`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
                $crate::fmi3::ffi::fmi3Reset::<$model>(instance)
            }

            /// fmi3GetFloat32: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetFloat32`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Float32,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetFloat32::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3GetFloat64: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetFloat64`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Float64,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetFloat64::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3GetInt8: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetInt8`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int8,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetInt8::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3GetUInt8: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetUInt8`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt8,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetUInt8::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3GetInt16: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetInt16`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int16,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetInt16::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3GetUInt16: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetUInt16`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt16,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetUInt16::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3GetInt32: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetInt32`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int32,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetInt32::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3GetUInt32: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetUInt32`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt32,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetUInt32::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3GetInt64: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetInt64`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int64,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetInt64::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3GetUInt64: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetUInt64`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt64,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetUInt64::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3GetBoolean: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetBoolean`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Boolean,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetBoolean::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3GetString: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetString`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetString(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3String,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetString::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3GetBinary: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetBinary`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                _valueSizes: *mut usize,
                _values: *mut fmi3Binary,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetBinary::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    _valueSizes,
                    _values,
                    nValues,
                )
            }

            /// fmi3GetClock: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetClock`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Clock,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetClock::<$model>(instance, valueReferences, nValueReferences, values)
            }

            /// fmi3SetFloat32: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetFloat32`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Float32,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetFloat32::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3SetFloat64: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetFloat64`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Float64,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetFloat64::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3SetInt8: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetInt8`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int8,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetInt8::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3SetUInt8: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetUInt8`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt8,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetUInt8::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3SetInt16: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetInt16`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int16,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetInt16::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3SetUInt16: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetUInt16`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt16,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetUInt16::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3SetInt32: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetInt32`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int32,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetInt32::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3SetUInt32: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetUInt32`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt32,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetUInt32::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3SetInt64: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetInt64`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int64,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetInt64::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3SetUInt64: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetUInt64`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt64,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetUInt64::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3SetBoolean: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetBoolean`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Boolean,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetBoolean::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3SetString: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetString`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetString(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3String,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetString::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }

            /// fmi3SetBinary: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetBinary`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                _valueSizes: *const usize,
                _values: *const fmi3Binary,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetBinary::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    _valueSizes,
                    _values,
                    nValues,
                )
            }

            /// fmi3SetClock: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetClock`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Clock,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetClock::<$model>(instance, valueReferences, nValueReferences, values)
            }

            /// fmi3GetNumberOfVariableDependencies: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetNumberOfVariableDependencies`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                instance: fmi3Instance,
                valueReference: fmi3ValueReference,
                nDependencies: *mut usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetNumberOfVariableDependencies::<$model>(
                    instance,
                    valueReference,
                    nDependencies,
                )
            }

            /// fmi3GetVariableDependencies: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetVariableDependencies`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                instance: fmi3Instance,
                dependent: fmi3ValueReference,
                _elementIndicesOfDependent: *mut usize,
                _independents: *mut fmi3ValueReference,
                _elementIndicesOfIndependents: *mut usize,
                _dependencyKinds: *mut fmi3DependencyKind,
                _nDependencies: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetVariableDependencies::<$model>(
                    instance,
                    dependent,
                    _elementIndicesOfDependent,
                    _independents,
                    _elementIndicesOfIndependents,
                    _dependencyKinds,
                    _nDependencies,
                )
            }

            /// fmi3GetFMUState: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetFMUState`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(
                instance: fmi3Instance,
                FMUState: *mut fmi3FMUState,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetFMUState::<$model>(instance, FMUState)
            }

            /// fmi3SetFMUState: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetFMUState`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetFMUState::<$model>(instance, FMUState)
            }

            /// fmi3FreeFMUState: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3FreeFMUState`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(
                instance: fmi3Instance,
                FMUState: *mut fmi3FMUState,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3FreeFMUState::<$model>(instance, FMUState)
            }

            /// fmi3SerializedFMUStateSize: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SerializedFMUStateSize`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
                size: *mut usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SerializedFMUStateSize::<$model>(instance, FMUState, size)
            }

            /// fmi3SerializeFMUState: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SerializeFMUState`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
                serializedState: *mut fmi3Byte,
                size: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SerializeFMUState::<$model>(instance, FMUState, serializedState, size)
            }

            /// fmi3DeserializeFMUState: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3DeserializeFMUState`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                instance: fmi3Instance,
                serializedState: *const fmi3Byte,
                size: usize,
                FMUState: *mut fmi3FMUState,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3DeserializeFMUState::<$model>(
                    instance,
                    serializedState,
                    size,
                    FMUState,
                )
            }

            /// fmi3GetDirectionalDerivative: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetDirectionalDerivative`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[allow(clippy::too_many_arguments)]
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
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
                $crate::fmi3::ffi::fmi3GetDirectionalDerivative::<$model>(
                    instance,
                    unknowns,
                    nUnknowns,
                    knowns,
                    nKnowns,
                    seed,
                    nSeed,
                    sensitivity,
                    nSensitivity,
                )
            }

            /// fmi3GetAdjointDerivative: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetAdjointDerivative`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[allow(clippy::too_many_arguments)]
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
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
                $crate::fmi3::ffi::fmi3GetAdjointDerivative::<$model>(
                    instance,
                    unknowns,
                    nUnknowns,
                    knowns,
                    nKnowns,
                    seed,
                    nSeed,
                    sensitivity,
                    nSensitivity,
                )
            }

            /// fmi3EnterConfigurationMode: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3EnterConfigurationMode`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
                $crate::fmi3::ffi::fmi3EnterConfigurationMode::<$model>(instance)
            }

            /// fmi3ExitConfigurationMode: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3ExitConfigurationMode`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
                $crate::fmi3::ffi::fmi3ExitConfigurationMode::<$model>(instance)
            }

            /// fmi3GetIntervalDecimal: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetIntervalDecimal`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                intervals: *mut fmi3Float64,
                qualifiers: *mut fmi3IntervalQualifier,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetIntervalDecimal::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    intervals,
                    qualifiers,
                )
            }

            /// fmi3GetIntervalFraction: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetIntervalFraction`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                counters: *mut fmi3UInt64,
                resolutions: *mut fmi3UInt64,
                qualifiers: *mut fmi3IntervalQualifier,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetIntervalFraction::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    counters,
                    resolutions,
                    qualifiers,
                )
            }

            /// fmi3GetShiftDecimal: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetShiftDecimal`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                shifts: *mut fmi3Float64,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetShiftDecimal::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    shifts,
                )
            }

            /// fmi3GetShiftFraction: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetShiftFraction`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftFraction(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                counters: *mut fmi3UInt64,
                resolutions: *mut fmi3UInt64,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetShiftFraction::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    counters,
                    resolutions,
                )
            }

            /// fmi3SetIntervalDecimal: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetIntervalDecimal`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                intervals: *const fmi3Float64,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetIntervalDecimal::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    intervals,
                )
            }

            /// fmi3SetIntervalFraction: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetIntervalFraction`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                counters: *const fmi3UInt64,
                resolutions: *const fmi3UInt64,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetIntervalFraction::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    counters,
                    resolutions,
                )
            }

            /// fmi3SetShiftDecimal: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetShiftDecimal`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                shifts: *const fmi3Float64,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetShiftDecimal::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    shifts,
                )
            }

            /// fmi3SetShiftFraction: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetShiftFraction`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftFraction(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                counters: *const fmi3UInt64,
                resolutions: *const fmi3UInt64,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetShiftFraction::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    counters,
                    resolutions,
                )
            }

            /// fmi3EvaluateDiscreteStates: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3EvaluateDiscreteStates`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
                $crate::fmi3::ffi::fmi3EvaluateDiscreteStates::<$model>(instance)
            }

            /// fmi3UpdateDiscreteStates: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3UpdateDiscreteStates`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                instance: fmi3Instance,
                discreteStatesNeedUpdate: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
                nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
                valuesOfContinuousStatesChanged: *mut fmi3Boolean,
                nextEventTimeDefined: *mut fmi3Boolean,
                nextEventTime: *mut fmi3Float64,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3UpdateDiscreteStates::<$model>(
                    instance,
                    discreteStatesNeedUpdate,
                    terminateSimulation,
                    nominalsOfContinuousStatesChanged,
                    valuesOfContinuousStatesChanged,
                    nextEventTimeDefined,
                    nextEventTime,
                )
            }

            /// fmi3EnterContinuousTimeMode: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3EnterContinuousTimeMode`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
                $crate::fmi3::ffi::fmi3EnterContinuousTimeMode::<$model>(instance)
            }

            /// fmi3CompletedIntegratorStep: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3CompletedIntegratorStep`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                instance: fmi3Instance,
                _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                enterEventMode: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3CompletedIntegratorStep::<$model>(
                    instance,
                    _noSetFMUStatePriorToCurrentPoint,
                    enterEventMode,
                    terminateSimulation,
                )
            }

            /// fmi3SetTime: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetTime`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetTime::<$model>(instance, time)
            }

            /// fmi3SetContinuousStates: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3SetContinuousStates`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetContinuousStates(
                instance: fmi3Instance,
                continuousStates: *const fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3SetContinuousStates::<$model>(
                    instance,
                    continuousStates,
                    nContinuousStates,
                )
            }

            /// fmi3GetContinuousStateDerivatives: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetContinuousStateDerivatives`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
                instance: fmi3Instance,
                derivatives: *mut fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetContinuousStateDerivatives::<$model>(
                    instance,
                    derivatives,
                    nContinuousStates,
                )
            }

            /// fmi3GetEventIndicators: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetEventIndicators`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetEventIndicators(
                instance: fmi3Instance,
                eventIndicators: *mut fmi3Float64,
                nEventIndicators: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetEventIndicators::<$model>(
                    instance,
                    eventIndicators,
                    nEventIndicators,
                )
            }

            /// fmi3GetContinuousStates: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetContinuousStates`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStates(
                instance: fmi3Instance,
                continuousStates: *mut fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetContinuousStates::<$model>(
                    instance,
                    continuousStates,
                    nContinuousStates,
                )
            }

            /// fmi3GetNominalsOfContinuousStates: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetNominalsOfContinuousStates`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
                instance: fmi3Instance,
                nominals: *mut fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetNominalsOfContinuousStates::<$model>(
                    instance,
                    nominals,
                    nContinuousStates,
                )
            }

            /// fmi3GetNumberOfEventIndicators: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetNumberOfEventIndicators`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
                instance: fmi3Instance,
                nEventIndicators: *mut usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetNumberOfEventIndicators::<$model>(instance, nEventIndicators)
            }

            /// fmi3GetNumberOfContinuousStates: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetNumberOfContinuousStates`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
                instance: fmi3Instance,
                nContinuousStates: *mut usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetNumberOfContinuousStates::<$model>(instance, nContinuousStates)
            }

            /// fmi3EnterStepMode: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3EnterStepMode`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
                $crate::fmi3::ffi::fmi3EnterStepMode::<$model>(instance)
            }

            /// fmi3GetOutputDerivatives: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3GetOutputDerivatives`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                orders: *const fmi3Int32,
                values: *mut fmi3Float64,
                nValues: usize,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3GetOutputDerivatives::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    orders,
                    values,
                    nValues,
                )
            }

            /// fmi3DoStep: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3DoStep`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[allow(clippy::too_many_arguments)]
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                instance: fmi3Instance,
                currentCommunicationPoint: fmi3Float64,
                communicationStepSize: fmi3Float64,
                _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                eventHandlingNeeded: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
                earlyReturn: *mut fmi3Boolean,
                lastSuccessfulTime: *mut fmi3Float64,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3DoStep::<$model>(
                    instance,
                    currentCommunicationPoint,
                    communicationStepSize,
                    _noSetFMUStatePriorToCurrentPoint,
                    eventHandlingNeeded,
                    terminateSimulation,
                    earlyReturn,
                    lastSuccessfulTime,
                )
            }

            /// fmi3ActivateModelPartition: see the FMI 3.0 standard; the shared implementation is `hexacopter_core::fmi3::ffi::fmi3ActivateModelPartition`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 3.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(
                instance: fmi3Instance,
                _clockReference: fmi3ValueReference,
                _activationTime: fmi3Float64,
            ) -> fmi3Status {
                $crate::fmi3::ffi::fmi3ActivateModelPartition::<$model>(
                    instance,
                    _clockReference,
                    _activationTime,
                )
            }
            // END exports
        }
    };
}
