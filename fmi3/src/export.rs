//! [`export_fmu3!`]: emits every FMI 3.0 entry point for one [`fmi2::Model`].

/// Exports `$model` (a type implementing [`fmi2::Model`]) through the FMI 3.0 co-simulation interface,
/// beside the FMI 2.0 one of [`fmi2::export_fmu!`] in the same binary (the two APIs' symbols do not
/// collide).
///
/// Emits, in the calling crate:
/// - `pub fn model_description_fmi3() -> model_description::fmi3::ModelDescription`: the FMI 3.0
///   interface built from the same variable table the binary uses (with the instantiationToken), for the
///   packager;
/// - every function of `fmi3Functions.h` with `#[no_mangle] extern "C"`, each checked at compile time to
///   have exactly the type of its `fmi3XxxTYPE` alias.
///
/// Use it once per cdylib crate.
#[macro_export]
macro_rules! export_fmu3 {
    ($model:ty) => {
        /// The FMI 3.0 modelDescription of this FMU, from the variable table its binary uses.
        ///
        /// # Panics
        /// If the model's definition is invalid (the message names the variable).
        pub fn model_description_fmi3() -> $crate::model_description::fmi3::ModelDescription {
            match $crate::describe::<$model>() {
                ::core::result::Result::Ok(md) => md,
                ::core::result::Result::Err(e) => panic!("invalid FMU definition: {e}"),
            }
        }

        $crate::__export_fmi3_functions!($model);
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3_functions {
    ($model:ty) => {
        #[allow(
            non_snake_case,
            unused_variables,
            clippy::missing_safety_doc,
            clippy::too_many_arguments
        )]
        mod __fmi3_exports {
            use super::*;
            use ::std::ffi::c_char;
            use $crate::entry;
            use $crate::interface::VariableType;
            use $crate::state_machine::Function;
            use $crate::types::*;
            type M = $model;

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetVersion() -> *const c_char {
                entry::get_version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                instance: fmi3Instance,
                loggingOn: fmi3Boolean,
                nCategories: usize,
                categories: *const fmi3String,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetDebugLogging (see `entry`'s safety section).
                unsafe {
                    entry::set_debug_logging::<M>(instance, loggingOn, nCategories, categories)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
            ) -> fmi3Instance {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3InstantiateModelExchange (see `entry`'s safety section).
                unsafe {
                    entry::instantiate_model_exchange::<M>(
                        instanceName,
                        instantiationToken,
                        resourcePath,
                        visible,
                        loggingOn,
                        instanceEnvironment,
                        logMessage,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                eventModeUsed: fmi3Boolean,
                earlyReturnAllowed: fmi3Boolean,
                requiredIntermediateVariables: *const fmi3ValueReference,
                nRequiredIntermediateVariables: usize,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
                intermediateUpdate: fmi3IntermediateUpdateCallback,
            ) -> fmi3Instance {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3InstantiateCoSimulation (see `entry`'s safety section).
                unsafe {
                    entry::instantiate_co_simulation::<M>(
                        instanceName,
                        instantiationToken,
                        resourcePath,
                        visible,
                        loggingOn,
                        eventModeUsed,
                        earlyReturnAllowed,
                        requiredIntermediateVariables,
                        nRequiredIntermediateVariables,
                        instanceEnvironment,
                        logMessage,
                        intermediateUpdate,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
                clockUpdate: fmi3ClockUpdateCallback,
                lockPreemption: fmi3LockPreemptionCallback,
                unlockPreemption: fmi3UnlockPreemptionCallback,
            ) -> fmi3Instance {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3InstantiateScheduledExecution (see `entry`'s safety section).
                unsafe {
                    entry::instantiate_scheduled_execution::<M>(
                        instanceName,
                        instantiationToken,
                        resourcePath,
                        visible,
                        loggingOn,
                        instanceEnvironment,
                        logMessage,
                        clockUpdate,
                        lockPreemption,
                        unlockPreemption,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3FreeInstance (see `entry`'s safety section).
                unsafe { entry::free_instance::<M>(instance) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                instance: fmi3Instance,
                toleranceDefined: fmi3Boolean,
                tolerance: fmi3Float64,
                startTime: fmi3Float64,
                stopTimeDefined: fmi3Boolean,
                stopTime: fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3EnterInitializationMode (see `entry`'s safety section).
                unsafe {
                    entry::enter_initialization_mode::<M>(
                        instance,
                        toleranceDefined,
                        tolerance,
                        startTime,
                        stopTimeDefined,
                        stopTime,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3ExitInitializationMode (see `entry`'s safety section).
                unsafe { entry::exit_initialization_mode::<M>(instance) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3EnterEventMode (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::EnterEventMode) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3Terminate (see `entry`'s safety section).
                unsafe { entry::terminate::<M>(instance) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3Reset (see `entry`'s safety section).
                unsafe { entry::reset::<M>(instance) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFloat32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Float32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetFloat32 (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::GetFloat32,
                        VariableType::Float32,
                        valueReferences,
                        nValueReferences,
                        false,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFloat64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Float64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetFloat64 (see `entry`'s safety section).
                unsafe {
                    entry::get_float64::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int8,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetInt8 (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::GetInt8,
                        VariableType::Int8,
                        valueReferences,
                        nValueReferences,
                        false,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetUInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt8,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetUInt8 (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::GetUInt8,
                        VariableType::UInt8,
                        valueReferences,
                        nValueReferences,
                        false,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int16,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetInt16 (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::GetInt16,
                        VariableType::Int16,
                        valueReferences,
                        nValueReferences,
                        false,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetUInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt16,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetUInt16 (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::GetUInt16,
                        VariableType::UInt16,
                        valueReferences,
                        nValueReferences,
                        false,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetInt32 (see `entry`'s safety section).
                unsafe {
                    entry::get_int32::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetUInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetUInt32 (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::GetUInt32,
                        VariableType::UInt32,
                        valueReferences,
                        nValueReferences,
                        false,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetInt64 (see `entry`'s safety section).
                unsafe {
                    entry::get_int64::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetUInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetUInt64 (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::GetUInt64,
                        VariableType::UInt64,
                        valueReferences,
                        nValueReferences,
                        false,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetBoolean(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Boolean,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetBoolean (see `entry`'s safety section).
                unsafe {
                    entry::get_boolean::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetString(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3String,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetString (see `entry`'s safety section).
                unsafe {
                    entry::get_string::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetBinary(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                valueSizes: *mut usize,
                values: *mut fmi3Binary,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetBinary (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::GetBinary,
                        VariableType::Binary,
                        valueReferences,
                        nValueReferences,
                        valueSizes.is_null(),
                        values.is_null(),
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetClock(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Clock,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetClock (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::GetClock,
                        VariableType::Clock,
                        valueReferences,
                        nValueReferences,
                        values.is_null(),
                        values.is_null(),
                        nValueReferences,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFloat32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Float32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetFloat32 (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::SetFloat32,
                        VariableType::Float32,
                        valueReferences,
                        nValueReferences,
                        false,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFloat64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Float64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetFloat64 (see `entry`'s safety section).
                unsafe {
                    entry::set_float64::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int8,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetInt8 (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::SetInt8,
                        VariableType::Int8,
                        valueReferences,
                        nValueReferences,
                        false,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetUInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt8,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetUInt8 (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::SetUInt8,
                        VariableType::UInt8,
                        valueReferences,
                        nValueReferences,
                        false,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int16,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetInt16 (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::SetInt16,
                        VariableType::Int16,
                        valueReferences,
                        nValueReferences,
                        false,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetUInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt16,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetUInt16 (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::SetUInt16,
                        VariableType::UInt16,
                        valueReferences,
                        nValueReferences,
                        false,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetInt32 (see `entry`'s safety section).
                unsafe {
                    entry::set_int32::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetUInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetUInt32 (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::SetUInt32,
                        VariableType::UInt32,
                        valueReferences,
                        nValueReferences,
                        false,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetInt64 (see `entry`'s safety section).
                unsafe {
                    entry::set_int64::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetUInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetUInt64 (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::SetUInt64,
                        VariableType::UInt64,
                        valueReferences,
                        nValueReferences,
                        false,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetBoolean(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Boolean,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetBoolean (see `entry`'s safety section).
                unsafe {
                    entry::set_boolean::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetString(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3String,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetString (see `entry`'s safety section).
                unsafe {
                    entry::set_string::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetBinary(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                valueSizes: *const usize,
                values: *const fmi3Binary,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetBinary (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::SetBinary,
                        VariableType::Binary,
                        valueReferences,
                        nValueReferences,
                        valueSizes.is_null(),
                        values.is_null(),
                        nValues,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetClock(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Clock,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetClock (see `entry`'s safety section).
                unsafe {
                    entry::absent_type::<M>(
                        instance,
                        Function::SetClock,
                        VariableType::Clock,
                        valueReferences,
                        nValueReferences,
                        values.is_null(),
                        values.is_null(),
                        nValueReferences,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                instance: fmi3Instance,
                valueReference: fmi3ValueReference,
                nDependencies: *mut usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetNumberOfVariableDependencies (see `entry`'s safety section).
                unsafe {
                    entry::get_number_of_variable_dependencies::<M>(
                        instance,
                        valueReference,
                        nDependencies,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                instance: fmi3Instance,
                dependent: fmi3ValueReference,
                elementIndicesOfDependent: *mut usize,
                independents: *mut fmi3ValueReference,
                elementIndicesOfIndependents: *mut usize,
                dependencyKinds: *mut fmi3DependencyKind,
                nDependencies: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetVariableDependencies (see `entry`'s safety section).
                unsafe {
                    entry::get_variable_dependencies::<M>(
                        instance,
                        dependent,
                        elementIndicesOfDependent,
                        independents,
                        elementIndicesOfIndependents,
                        dependencyKinds,
                        nDependencies,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFMUState(
                instance: fmi3Instance,
                FMUState: *mut fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetFMUState (see `entry`'s safety section).
                unsafe { entry::get_fmu_state::<M>(instance, FMUState) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFMUState(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetFMUState (see `entry`'s safety section).
                unsafe { entry::set_fmu_state::<M>(instance, FMUState) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeFMUState(
                instance: fmi3Instance,
                FMUState: *mut fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3FreeFMUState (see `entry`'s safety section).
                unsafe { entry::free_fmu_state::<M>(instance, FMUState) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
                size: *mut usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SerializedFMUStateSize (see `entry`'s safety section).
                unsafe { entry::serialized_fmu_state_size::<M>(instance, FMUState, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
                serializedState: *mut fmi3Byte,
                size: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SerializeFMUState (see `entry`'s safety section).
                unsafe {
                    entry::serialize_fmu_state::<M>(instance, FMUState, serializedState, size)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                instance: fmi3Instance,
                serializedState: *const fmi3Byte,
                size: usize,
                FMUState: *mut fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3DeserializeFMUState (see `entry`'s safety section).
                unsafe {
                    entry::deserialize_fmu_state::<M>(instance, serializedState, size, FMUState)
                }
            }
            #[unsafe(no_mangle)]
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
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetDirectionalDerivative (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::GetDirectionalDerivative) }
            }
            #[unsafe(no_mangle)]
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
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetAdjointDerivative (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::GetAdjointDerivative) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3EnterConfigurationMode (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::EnterConfigurationMode) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3ExitConfigurationMode (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::ExitConfigurationMode) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                intervals: *mut fmi3Float64,
                qualifiers: *mut fmi3IntervalQualifier,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetIntervalDecimal (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::GetIntervalDecimal) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                counters: *mut fmi3UInt64,
                resolutions: *mut fmi3UInt64,
                qualifiers: *mut fmi3IntervalQualifier,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetIntervalFraction (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::GetIntervalFraction) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                shifts: *mut fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetShiftDecimal (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::GetShiftDecimal) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetShiftFraction(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                counters: *mut fmi3UInt64,
                resolutions: *mut fmi3UInt64,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetShiftFraction (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::GetShiftFraction) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                intervals: *const fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetIntervalDecimal (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::SetIntervalDecimal) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                counters: *const fmi3UInt64,
                resolutions: *const fmi3UInt64,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetIntervalFraction (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::SetIntervalFraction) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                shifts: *const fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetShiftDecimal (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::SetShiftDecimal) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetShiftFraction(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                counters: *const fmi3UInt64,
                resolutions: *const fmi3UInt64,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetShiftFraction (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::SetShiftFraction) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3EvaluateDiscreteStates (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::EvaluateDiscreteStates) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                instance: fmi3Instance,
                discreteStatesNeedUpdate: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
                nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
                valuesOfContinuousStatesChanged: *mut fmi3Boolean,
                nextEventTimeDefined: *mut fmi3Boolean,
                nextEventTime: *mut fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3UpdateDiscreteStates (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::UpdateDiscreteStates) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3EnterContinuousTimeMode (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::EnterContinuousTimeMode) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                instance: fmi3Instance,
                noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                enterEventMode: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3CompletedIntegratorStep (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::CompletedIntegratorStep) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetTime(
                instance: fmi3Instance,
                time: fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetTime (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::SetTime) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetContinuousStates(
                instance: fmi3Instance,
                continuousStates: *const fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3SetContinuousStates (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::SetContinuousStates) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
                instance: fmi3Instance,
                derivatives: *mut fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetContinuousStateDerivatives (see `entry`'s safety section).
                unsafe {
                    entry::unsupported::<M>(instance, Function::GetContinuousStateDerivatives)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetEventIndicators(
                instance: fmi3Instance,
                eventIndicators: *mut fmi3Float64,
                nEventIndicators: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetEventIndicators (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::GetEventIndicators) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetContinuousStates(
                instance: fmi3Instance,
                continuousStates: *mut fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetContinuousStates (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::GetContinuousStates) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
                instance: fmi3Instance,
                nominals: *mut fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetNominalsOfContinuousStates (see `entry`'s safety section).
                unsafe {
                    entry::unsupported::<M>(instance, Function::GetNominalsOfContinuousStates)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
                instance: fmi3Instance,
                nEventIndicators: *mut usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetNumberOfEventIndicators (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::GetNumberOfEventIndicators) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
                instance: fmi3Instance,
                nContinuousStates: *mut usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetNumberOfContinuousStates (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::GetNumberOfContinuousStates) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3EnterStepMode (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::EnterStepMode) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                orders: *const fmi3Int32,
                values: *mut fmi3Float64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3GetOutputDerivatives (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::GetOutputDerivatives) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DoStep(
                instance: fmi3Instance,
                currentCommunicationPoint: fmi3Float64,
                communicationStepSize: fmi3Float64,
                noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                eventHandlingNeeded: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
                earlyReturn: *mut fmi3Boolean,
                lastSuccessfulTime: *mut fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3DoStep (see `entry`'s safety section).
                unsafe {
                    entry::do_step::<M>(
                        instance,
                        currentCommunicationPoint,
                        communicationStepSize,
                        noSetFMUStatePriorToCurrentPoint,
                        eventHandlingNeeded,
                        terminateSimulation,
                        earlyReturn,
                        lastSuccessfulTime,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(
                instance: fmi3Instance,
                clockReference: fmi3ValueReference,
                activationTime: fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the arguments go on unchanged, so `entry` may rely on the importer's contract
                // for fmi3ActivateModelPartition (see `entry`'s safety section).
                unsafe { entry::unsupported::<M>(instance, Function::ActivateModelPartition) }
            }

            // Each exported function has exactly the type of the standard's alias.
            const _: fmi3GetVersionTYPE = fmi3GetVersion;
            const _: fmi3SetDebugLoggingTYPE = fmi3SetDebugLogging;
            const _: fmi3InstantiateModelExchangeTYPE = fmi3InstantiateModelExchange;
            const _: fmi3InstantiateCoSimulationTYPE = fmi3InstantiateCoSimulation;
            const _: fmi3InstantiateScheduledExecutionTYPE = fmi3InstantiateScheduledExecution;
            const _: fmi3FreeInstanceTYPE = fmi3FreeInstance;
            const _: fmi3EnterInitializationModeTYPE = fmi3EnterInitializationMode;
            const _: fmi3ExitInitializationModeTYPE = fmi3ExitInitializationMode;
            const _: fmi3EnterEventModeTYPE = fmi3EnterEventMode;
            const _: fmi3TerminateTYPE = fmi3Terminate;
            const _: fmi3ResetTYPE = fmi3Reset;
            const _: fmi3GetFloat32TYPE = fmi3GetFloat32;
            const _: fmi3GetFloat64TYPE = fmi3GetFloat64;
            const _: fmi3GetInt8TYPE = fmi3GetInt8;
            const _: fmi3GetUInt8TYPE = fmi3GetUInt8;
            const _: fmi3GetInt16TYPE = fmi3GetInt16;
            const _: fmi3GetUInt16TYPE = fmi3GetUInt16;
            const _: fmi3GetInt32TYPE = fmi3GetInt32;
            const _: fmi3GetUInt32TYPE = fmi3GetUInt32;
            const _: fmi3GetInt64TYPE = fmi3GetInt64;
            const _: fmi3GetUInt64TYPE = fmi3GetUInt64;
            const _: fmi3GetBooleanTYPE = fmi3GetBoolean;
            const _: fmi3GetStringTYPE = fmi3GetString;
            const _: fmi3GetBinaryTYPE = fmi3GetBinary;
            const _: fmi3GetClockTYPE = fmi3GetClock;
            const _: fmi3SetFloat32TYPE = fmi3SetFloat32;
            const _: fmi3SetFloat64TYPE = fmi3SetFloat64;
            const _: fmi3SetInt8TYPE = fmi3SetInt8;
            const _: fmi3SetUInt8TYPE = fmi3SetUInt8;
            const _: fmi3SetInt16TYPE = fmi3SetInt16;
            const _: fmi3SetUInt16TYPE = fmi3SetUInt16;
            const _: fmi3SetInt32TYPE = fmi3SetInt32;
            const _: fmi3SetUInt32TYPE = fmi3SetUInt32;
            const _: fmi3SetInt64TYPE = fmi3SetInt64;
            const _: fmi3SetUInt64TYPE = fmi3SetUInt64;
            const _: fmi3SetBooleanTYPE = fmi3SetBoolean;
            const _: fmi3SetStringTYPE = fmi3SetString;
            const _: fmi3SetBinaryTYPE = fmi3SetBinary;
            const _: fmi3SetClockTYPE = fmi3SetClock;
            const _: fmi3GetNumberOfVariableDependenciesTYPE = fmi3GetNumberOfVariableDependencies;
            const _: fmi3GetVariableDependenciesTYPE = fmi3GetVariableDependencies;
            const _: fmi3GetFMUStateTYPE = fmi3GetFMUState;
            const _: fmi3SetFMUStateTYPE = fmi3SetFMUState;
            const _: fmi3FreeFMUStateTYPE = fmi3FreeFMUState;
            const _: fmi3SerializedFMUStateSizeTYPE = fmi3SerializedFMUStateSize;
            const _: fmi3SerializeFMUStateTYPE = fmi3SerializeFMUState;
            const _: fmi3DeserializeFMUStateTYPE = fmi3DeserializeFMUState;
            const _: fmi3GetDirectionalDerivativeTYPE = fmi3GetDirectionalDerivative;
            const _: fmi3GetAdjointDerivativeTYPE = fmi3GetAdjointDerivative;
            const _: fmi3EnterConfigurationModeTYPE = fmi3EnterConfigurationMode;
            const _: fmi3ExitConfigurationModeTYPE = fmi3ExitConfigurationMode;
            const _: fmi3GetIntervalDecimalTYPE = fmi3GetIntervalDecimal;
            const _: fmi3GetIntervalFractionTYPE = fmi3GetIntervalFraction;
            const _: fmi3GetShiftDecimalTYPE = fmi3GetShiftDecimal;
            const _: fmi3GetShiftFractionTYPE = fmi3GetShiftFraction;
            const _: fmi3SetIntervalDecimalTYPE = fmi3SetIntervalDecimal;
            const _: fmi3SetIntervalFractionTYPE = fmi3SetIntervalFraction;
            const _: fmi3SetShiftDecimalTYPE = fmi3SetShiftDecimal;
            const _: fmi3SetShiftFractionTYPE = fmi3SetShiftFraction;
            const _: fmi3EvaluateDiscreteStatesTYPE = fmi3EvaluateDiscreteStates;
            const _: fmi3UpdateDiscreteStatesTYPE = fmi3UpdateDiscreteStates;
            const _: fmi3EnterContinuousTimeModeTYPE = fmi3EnterContinuousTimeMode;
            const _: fmi3CompletedIntegratorStepTYPE = fmi3CompletedIntegratorStep;
            const _: fmi3SetTimeTYPE = fmi3SetTime;
            const _: fmi3SetContinuousStatesTYPE = fmi3SetContinuousStates;
            const _: fmi3GetContinuousStateDerivativesTYPE = fmi3GetContinuousStateDerivatives;
            const _: fmi3GetEventIndicatorsTYPE = fmi3GetEventIndicators;
            const _: fmi3GetContinuousStatesTYPE = fmi3GetContinuousStates;
            const _: fmi3GetNominalsOfContinuousStatesTYPE = fmi3GetNominalsOfContinuousStates;
            const _: fmi3GetNumberOfEventIndicatorsTYPE = fmi3GetNumberOfEventIndicators;
            const _: fmi3GetNumberOfContinuousStatesTYPE = fmi3GetNumberOfContinuousStates;
            const _: fmi3EnterStepModeTYPE = fmi3EnterStepMode;
            const _: fmi3GetOutputDerivativesTYPE = fmi3GetOutputDerivatives;
            const _: fmi3DoStepTYPE = fmi3DoStep;
            const _: fmi3ActivateModelPartitionTYPE = fmi3ActivateModelPartition;
        }
        #[allow(unused_imports)]
        pub use __fmi3_exports::*;
    };
}

/// The names of all entry points [`export_fmu3!`] emits: every function of `fmi3Functions.h`.
pub const EXPORTED_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];
