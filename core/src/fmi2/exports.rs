//! The 44 exported `fmi2*` functions, written once for every FMU of the
//! workspace: [`export_fmi2!`](crate::export_fmi2!) gives a model's cdylib its exports, each a
//! one-line call of the shared, generic implementation in [`super::ffi`].
//!
//! A library crate must not export FMI symbols by itself: every cdylib that
//! depends on it would export them again. So this crate exports nothing, and
//! each FMU's cdylib asks for its exports once, naming its model.
//! `cargo xtask fmu` generates the C header from this file (the body between
//! the BEGIN and END lines), so that the official headers check every
//! signature here.

/// Exports the FMI 2.0 functions for the model type given by its full path
/// (e.g. `hexacopter_core::simulator::Simulator`), in a module
/// `fmi2_exports` of the invoking crate. Invoke it once per cdylib.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        /// The exported FMI 2.0 functions of this FMU.
        #[allow(non_snake_case, unsafe_code)]
        pub mod fmi2_exports {
            use std::ffi::c_char;

            use $crate::fmi2::types::*;

            // BEGIN exports
            /// fmi2GetTypesPlatform: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetTypesPlatform`.
            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                $crate::fmi2::ffi::fmi2GetTypesPlatform()
            }

            /// fmi2GetVersion: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetVersion`.
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                $crate::fmi2::ffi::fmi2GetVersion()
            }

            /// fmi2Instantiate: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2Instantiate`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                instanceName: fmi2String,
                fmuType: fmi2Type,
                fmuGUID: fmi2String,
                _fmuResourceLocation: fmi2String,
                functions: *const fmi2CallbackFunctions,
                _visible: fmi2Boolean,
                loggingOn: fmi2Boolean,
            ) -> fmi2Component {
                $crate::fmi2::ffi::fmi2Instantiate::<$model>(
                    instanceName,
                    fmuType,
                    fmuGUID,
                    _fmuResourceLocation,
                    functions,
                    _visible,
                    loggingOn,
                )
            }

            /// fmi2FreeInstance: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2FreeInstance`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                $crate::fmi2::ffi::fmi2FreeInstance::<$model>(c)
            }

            /// fmi2SetDebugLogging: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2SetDebugLogging`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                loggingOn: fmi2Boolean,
                nCategories: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2SetDebugLogging::<$model>(c, loggingOn, nCategories, categories)
            }

            /// fmi2SetupExperiment: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2SetupExperiment`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                toleranceDefined: fmi2Boolean,
                tolerance: fmi2Real,
                startTime: fmi2Real,
                stopTimeDefined: fmi2Boolean,
                stopTime: fmi2Real,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2SetupExperiment::<$model>(
                    c,
                    toleranceDefined,
                    tolerance,
                    startTime,
                    stopTimeDefined,
                    stopTime,
                )
            }

            /// fmi2EnterInitializationMode: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2EnterInitializationMode`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                $crate::fmi2::ffi::fmi2EnterInitializationMode::<$model>(c)
            }

            /// fmi2ExitInitializationMode: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2ExitInitializationMode`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                $crate::fmi2::ffi::fmi2ExitInitializationMode::<$model>(c)
            }

            /// fmi2Terminate: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2Terminate`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                $crate::fmi2::ffi::fmi2Terminate::<$model>(c)
            }

            /// fmi2Reset: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2Reset`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                $crate::fmi2::ffi::fmi2Reset::<$model>(c)
            }

            /// fmi2GetReal: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetReal`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2GetReal::<$model>(c, vr, nvr, value)
            }

            /// fmi2GetInteger: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetInteger`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2GetInteger::<$model>(c, vr, nvr, value)
            }

            /// fmi2GetBoolean: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetBoolean`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2GetBoolean::<$model>(c, vr, nvr, value)
            }

            /// fmi2SetReal: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2SetReal`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Real,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2SetReal::<$model>(c, vr, nvr, value)
            }

            /// fmi2SetInteger: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2SetInteger`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Integer,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2SetInteger::<$model>(c, vr, nvr, value)
            }

            /// fmi2SetBoolean: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2SetBoolean`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Boolean,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2SetBoolean::<$model>(c, vr, nvr, value)
            }

            /// fmi2GetString: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetString`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2String,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2GetString::<$model>(c, vr, nvr, value)
            }

            /// fmi2SetString: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2SetString`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2String,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2SetString::<$model>(c, vr, nvr, value)
            }

            /// fmi2GetFMUstate: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetFMUstate`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2GetFMUstate::<$model>(c, FMUstate)
            }

            /// fmi2SetFMUstate: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2SetFMUstate`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
                $crate::fmi2::ffi::fmi2SetFMUstate::<$model>(c, FMUstate)
            }

            /// fmi2FreeFMUstate: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2FreeFMUstate`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2FreeFMUstate::<$model>(c, FMUstate)
            }

            /// fmi2SerializedFMUstateSize: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2SerializedFMUstateSize`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2SerializedFMUstateSize::<$model>(c, FMUstate, size)
            }

            /// fmi2SerializeFMUstate: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2SerializeFMUstate`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
                serializedState: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2SerializeFMUstate::<$model>(c, FMUstate, serializedState, size)
            }

            /// fmi2DeSerializeFMUstate: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2DeSerializeFMUstate`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                serializedState: *const fmi2Byte,
                size: usize,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2DeSerializeFMUstate::<$model>(c, serializedState, size, FMUstate)
            }

            /// fmi2GetDirectionalDerivative: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetDirectionalDerivative`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                vUnknown_ref: *const fmi2ValueReference,
                nUnknown: usize,
                vKnown_ref: *const fmi2ValueReference,
                nKnown: usize,
                dvKnown: *const fmi2Real,
                dvUnknown: *mut fmi2Real,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2GetDirectionalDerivative::<$model>(
                    c,
                    vUnknown_ref,
                    nUnknown,
                    vKnown_ref,
                    nKnown,
                    dvKnown,
                    dvUnknown,
                )
            }

            /// fmi2SetRealInputDerivatives: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2SetRealInputDerivatives`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                order: *const fmi2Integer,
                value: *const fmi2Real,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2SetRealInputDerivatives::<$model>(c, vr, nvr, order, value)
            }

            /// fmi2GetRealOutputDerivatives: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetRealOutputDerivatives`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                order: *const fmi2Integer,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2GetRealOutputDerivatives::<$model>(c, vr, nvr, order, value)
            }

            /// fmi2DoStep: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2DoStep`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                currentCommunicationPoint: fmi2Real,
                communicationStepSize: fmi2Real,
                _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2DoStep::<$model>(
                    c,
                    currentCommunicationPoint,
                    communicationStepSize,
                    _noSetFMUStatePriorToCurrentPoint,
                )
            }

            /// fmi2CancelStep: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2CancelStep`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                $crate::fmi2::ffi::fmi2CancelStep::<$model>(c)
            }

            /// fmi2GetStatus: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetStatus`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Status,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2GetStatus::<$model>(c, s, value)
            }

            /// fmi2GetRealStatus: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetRealStatus`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2GetRealStatus::<$model>(c, s, value)
            }

            /// fmi2GetIntegerStatus: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetIntegerStatus`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2GetIntegerStatus::<$model>(c, s, value)
            }

            /// fmi2GetBooleanStatus: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetBooleanStatus`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2GetBooleanStatus::<$model>(c, s, value)
            }

            /// fmi2GetStringStatus: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetStringStatus`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2String,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2GetStringStatus::<$model>(c, s, value)
            }

            /// fmi2EnterEventMode: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2EnterEventMode`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
                $crate::fmi2::ffi::fmi2EnterEventMode::<$model>(c)
            }

            /// fmi2NewDiscreteStates: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2NewDiscreteStates`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(
                c: fmi2Component,
                fmi2eventInfo: *mut fmi2EventInfo,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2NewDiscreteStates::<$model>(c, fmi2eventInfo)
            }

            /// fmi2EnterContinuousTimeMode: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2EnterContinuousTimeMode`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
                $crate::fmi2::ffi::fmi2EnterContinuousTimeMode::<$model>(c)
            }

            /// fmi2CompletedIntegratorStep: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2CompletedIntegratorStep`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: fmi2Component,
                _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
                enterEventMode: *mut fmi2Boolean,
                terminateSimulation: *mut fmi2Boolean,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2CompletedIntegratorStep::<$model>(
                    c,
                    _noSetFMUStatePriorToCurrentPoint,
                    enterEventMode,
                    terminateSimulation,
                )
            }

            /// fmi2SetTime: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2SetTime`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
                $crate::fmi2::ffi::fmi2SetTime::<$model>(c, time)
            }

            /// fmi2SetContinuousStates: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2SetContinuousStates`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetContinuousStates(
                c: fmi2Component,
                x: *const fmi2Real,
                nx: usize,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2SetContinuousStates::<$model>(c, x, nx)
            }

            /// fmi2GetDerivatives: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetDerivatives`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDerivatives(
                c: fmi2Component,
                derivatives: *mut fmi2Real,
                nx: usize,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2GetDerivatives::<$model>(c, derivatives, nx)
            }

            /// fmi2GetEventIndicators: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetEventIndicators`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetEventIndicators(
                c: fmi2Component,
                eventIndicators: *mut fmi2Real,
                ni: usize,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2GetEventIndicators::<$model>(c, eventIndicators, ni)
            }

            /// fmi2GetContinuousStates: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetContinuousStates`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetContinuousStates(
                c: fmi2Component,
                x: *mut fmi2Real,
                nx: usize,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2GetContinuousStates::<$model>(c, x, nx)
            }

            /// fmi2GetNominalsOfContinuousStates: see the FMI 2.0 standard; the shared implementation is `hexacopter_core::fmi2::ffi::fmi2GetNominalsOfContinuousStates`.
            ///
            /// # Safety
            /// The arguments must be as the FMI 2.0 standard requires of an importer.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: fmi2Component,
                x_nominal: *mut fmi2Real,
                nx: usize,
            ) -> fmi2Status {
                $crate::fmi2::ffi::fmi2GetNominalsOfContinuousStates::<$model>(c, x_nominal, nx)
            }
            // END exports
        }
    };
}
