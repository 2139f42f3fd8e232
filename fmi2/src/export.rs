//! [`export_fmu!`]: emits every FMI 2.0 co-simulation entry point for one [`crate::Model`].

/// Exports `$model` (a type implementing [`crate::Model`]) as an FMI 2.0 co-simulation FMU.
///
/// Emits, in the calling crate:
/// - `pub fn model_description() -> model_description::ModelDescription`: the interface built
///   from the same table the binary uses (with the GUID), for the packager;
/// - every `fmi2*` function of the common and co-simulation API with `#[no_mangle] extern "C"`,
///   each checked at compile time to have exactly the type of its `fmi2XxxTYPE` alias.
///
/// Use it once per cdylib crate.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        /// The modelDescription of this FMU, from the variable table its binary uses.
        ///
        /// # Panics
        /// If the model's definition is invalid (the message names the variable).
        pub fn model_description() -> $crate::model_description::ModelDescription {
            match $crate::Table::build(<$model as $crate::Model>::definition())
                .and_then(|t| t.model_description())
            {
                ::core::result::Result::Ok(md) => md,
                ::core::result::Result::Err(e) => panic!("invalid FMU definition: {e}"),
            }
        }

        $crate::__export_fmi2_functions!($model);
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi2_functions {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        mod __fmi2_exports {
            use super::*;
            use $crate::entry;
            use $crate::types::*;
            type M = $model;

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
                entry::get_types_platform()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
                entry::get_version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                loggingOn: fmi2Boolean,
                nCategories: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2SetDebugLogging (`c` NULL or an instance this FMU returned; `categories` is
                // NULL or valid for `nCategories` elements).
                unsafe { entry::set_debug_logging::<M>(c, loggingOn, nCategories, categories) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                instanceName: fmi2String,
                fmuType: fmi2Type,
                fmuGUID: fmi2String,
                fmuResourceLocation: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                loggingOn: fmi2Boolean,
            ) -> fmi2Component {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2Instantiate (`c` NULL or an instance this FMU returned; `instanceName` is
                // NULL or NUL-terminated; `fmuGUID` is NULL or NUL-terminated;
                // `fmuResourceLocation` is NULL or NUL-terminated; `functions` is NULL or points to
                // the importer's callbacks).
                unsafe {
                    entry::instantiate::<M>(
                        instanceName,
                        fmuType,
                        fmuGUID,
                        fmuResourceLocation,
                        functions,
                        visible,
                        loggingOn,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2FreeInstance (`c` NULL or an instance this FMU returned).
                unsafe { entry::free_instance::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                toleranceDefined: fmi2Boolean,
                tolerance: fmi2Real,
                startTime: fmi2Real,
                stopTimeDefined: fmi2Boolean,
                stopTime: fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2SetupExperiment (`c` NULL or an instance this FMU returned).
                unsafe {
                    entry::setup_experiment::<M>(
                        c,
                        toleranceDefined,
                        tolerance,
                        startTime,
                        stopTimeDefined,
                        stopTime,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2EnterInitializationMode (`c` NULL or an instance this FMU returned).
                unsafe { entry::enter_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2ExitInitializationMode (`c` NULL or an instance this FMU returned).
                unsafe { entry::exit_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2Terminate (`c` NULL or an instance this FMU returned).
                unsafe { entry::terminate::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for fmi2Reset
                // (`c` NULL or an instance this FMU returned).
                unsafe { entry::reset::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for fmi2GetReal
                // (`c` NULL or an instance this FMU returned; `vr` is NULL or valid for `nvr`
                // elements; `value` is NULL or valid for `nvr` elements).
                unsafe { entry::get_real::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2GetInteger (`c` NULL or an instance this FMU returned; `vr` is NULL or valid
                // for `nvr` elements; `value` is NULL or valid for `nvr` elements).
                unsafe { entry::get_integer::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2GetBoolean (`c` NULL or an instance this FMU returned; `vr` is NULL or valid
                // for `nvr` elements; `value` is NULL or valid for `nvr` elements).
                unsafe { entry::get_boolean::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2GetString (`c` NULL or an instance this FMU returned; `vr` is NULL or valid
                // for `nvr` elements; `value` is NULL or valid for `nvr` elements).
                unsafe { entry::get_string::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for fmi2SetReal
                // (`c` NULL or an instance this FMU returned; `vr` is NULL or valid for `nvr`
                // elements; `value` is NULL or valid for `nvr` elements).
                unsafe { entry::set_real::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2SetInteger (`c` NULL or an instance this FMU returned; `vr` is NULL or valid
                // for `nvr` elements; `value` is NULL or valid for `nvr` elements).
                unsafe { entry::set_integer::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2SetBoolean (`c` NULL or an instance this FMU returned; `vr` is NULL or valid
                // for `nvr` elements; `value` is NULL or valid for `nvr` elements).
                unsafe { entry::set_boolean::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2SetString (`c` NULL or an instance this FMU returned; `vr` is NULL or valid
                // for `nvr` elements; `value` is NULL or valid for `nvr` elements).
                unsafe { entry::set_string::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2GetFMUstate (`c` NULL or an instance this FMU returned; `FMUstate` is NULL or
                // a state pointer (looked up among this instance's before use)).
                unsafe { entry::get_fmu_state::<M>(c, FMUstate) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2SetFMUstate (`c` NULL or an instance this FMU returned; `FMUstate` is NULL or
                // a state pointer (looked up among this instance's before use)).
                unsafe { entry::set_fmu_state::<M>(c, FMUstate) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2FreeFMUstate (`c` NULL or an instance this FMU returned; `FMUstate` is NULL
                // or a state pointer (looked up among this instance's before use)).
                unsafe { entry::free_fmu_state::<M>(c, FMUstate) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2SerializedFMUstateSize (`c` NULL or an instance this FMU returned; `FMUstate`
                // is NULL or a state pointer (looked up among this instance's before use); `size`
                // is NULL or valid to write).
                unsafe { entry::serialized_fmu_state_size::<M>(c, FMUstate, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
                serializedState: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2SerializeFMUstate (`c` NULL or an instance this FMU returned; `FMUstate` is
                // NULL or a state pointer (looked up among this instance's before use);
                // `serializedState` is NULL or valid for `size` elements).
                unsafe { entry::serialize_fmu_state::<M>(c, FMUstate, serializedState, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                serializedState: *const fmi2Byte,
                size: usize,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2DeSerializeFMUstate (`c` NULL or an instance this FMU returned;
                // `serializedState` is NULL or valid for `size` elements; `FMUstate` is NULL or a
                // state pointer (looked up among this instance's before use)).
                unsafe { entry::de_serialize_fmu_state::<M>(c, serializedState, size, FMUstate) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _vUnknown_ref: *const fmi2ValueReference,
                _nUnknown: usize,
                _vKnown_ref: *const fmi2ValueReference,
                _nKnown: usize,
                _dvKnown: *const fmi2Real,
                _dvUnknown: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2GetDirectionalDerivative (`c` NULL or an instance this FMU returned;
                // `_vUnknown_ref` is NULL or valid to read; `_vKnown_ref` is NULL or valid to read;
                // `_dvKnown` is NULL or valid to read; `_dvUnknown` is NULL or valid to write).
                unsafe { entry::get_directional_derivative::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _nvr: usize,
                _order: *const fmi2Integer,
                _value: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2SetRealInputDerivatives (`c` NULL or an instance this FMU returned; `_vr` is
                // NULL or valid to read; `_order` is NULL or valid to read; `_value` is NULL or
                // valid to read).
                unsafe { entry::set_real_input_derivatives::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _nvr: usize,
                _order: *const fmi2Integer,
                _value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2GetRealOutputDerivatives (`c` NULL or an instance this FMU returned; `_vr` is
                // NULL or valid to read; `_order` is NULL or valid to read; `_value` is NULL or
                // valid to write).
                unsafe { entry::get_real_output_derivatives::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                currentCommunicationPoint: fmi2Real,
                communicationStepSize: fmi2Real,
                noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for fmi2DoStep
                // (`c` NULL or an instance this FMU returned).
                unsafe {
                    entry::do_step::<M>(
                        c,
                        currentCommunicationPoint,
                        communicationStepSize,
                        noSetFMUStatePriorToCurrentPoint,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2CancelStep (`c` NULL or an instance this FMU returned).
                unsafe { entry::cancel_step::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Status,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2GetStatus (`c` NULL or an instance this FMU returned; `value` is NULL or
                // valid to write).
                unsafe { entry::get_status::<M>(c, s, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2GetRealStatus (`c` NULL or an instance this FMU returned; `value` is NULL or
                // valid to write).
                unsafe { entry::get_real_status::<M>(c, s, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2GetIntegerStatus (`c` NULL or an instance this FMU returned; `value` is NULL
                // or valid to write).
                unsafe { entry::get_integer_status::<M>(c, s, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2GetBooleanStatus (`c` NULL or an instance this FMU returned; `value` is NULL
                // or valid to write).
                unsafe { entry::get_boolean_status::<M>(c, s, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract for
                // fmi2GetStringStatus (`c` NULL or an instance this FMU returned; `value` is NULL
                // or valid to write).
                unsafe { entry::get_string_status::<M>(c, s, value) }
            }

            // Each exported function has exactly the type of the standard's alias.
            const _: fmi2GetTypesPlatformTYPE = fmi2GetTypesPlatform;
            const _: fmi2GetVersionTYPE = fmi2GetVersion;
            const _: fmi2SetDebugLoggingTYPE = fmi2SetDebugLogging;
            const _: fmi2InstantiateTYPE = fmi2Instantiate;
            const _: fmi2FreeInstanceTYPE = fmi2FreeInstance;
            const _: fmi2SetupExperimentTYPE = fmi2SetupExperiment;
            const _: fmi2EnterInitializationModeTYPE = fmi2EnterInitializationMode;
            const _: fmi2ExitInitializationModeTYPE = fmi2ExitInitializationMode;
            const _: fmi2TerminateTYPE = fmi2Terminate;
            const _: fmi2ResetTYPE = fmi2Reset;
            const _: fmi2GetRealTYPE = fmi2GetReal;
            const _: fmi2GetIntegerTYPE = fmi2GetInteger;
            const _: fmi2GetBooleanTYPE = fmi2GetBoolean;
            const _: fmi2GetStringTYPE = fmi2GetString;
            const _: fmi2SetRealTYPE = fmi2SetReal;
            const _: fmi2SetIntegerTYPE = fmi2SetInteger;
            const _: fmi2SetBooleanTYPE = fmi2SetBoolean;
            const _: fmi2SetStringTYPE = fmi2SetString;
            const _: fmi2GetFMUstateTYPE = fmi2GetFMUstate;
            const _: fmi2SetFMUstateTYPE = fmi2SetFMUstate;
            const _: fmi2FreeFMUstateTYPE = fmi2FreeFMUstate;
            const _: fmi2SerializedFMUstateSizeTYPE = fmi2SerializedFMUstateSize;
            const _: fmi2SerializeFMUstateTYPE = fmi2SerializeFMUstate;
            const _: fmi2DeSerializeFMUstateTYPE = fmi2DeSerializeFMUstate;
            const _: fmi2GetDirectionalDerivativeTYPE = fmi2GetDirectionalDerivative;
            const _: fmi2SetRealInputDerivativesTYPE = fmi2SetRealInputDerivatives;
            const _: fmi2GetRealOutputDerivativesTYPE = fmi2GetRealOutputDerivatives;
            const _: fmi2DoStepTYPE = fmi2DoStep;
            const _: fmi2CancelStepTYPE = fmi2CancelStep;
            const _: fmi2GetStatusTYPE = fmi2GetStatus;
            const _: fmi2GetRealStatusTYPE = fmi2GetRealStatus;
            const _: fmi2GetIntegerStatusTYPE = fmi2GetIntegerStatus;
            const _: fmi2GetBooleanStatusTYPE = fmi2GetBooleanStatus;
            const _: fmi2GetStringStatusTYPE = fmi2GetStringStatus;
        }
        #[allow(unused_imports)]
        pub use __fmi2_exports::*;
    };
}

/// The names of all entry points [`export_fmu!`] emits (34: common + co-simulation API).
pub const EXPORTED_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];
