//! [`export_fmi3!`]: writes every FMI 3.0 entry point for a model type.

/// Export the FMI 3.0 API for a [`fmu_core::Model`] type from the calling cdylib.
///
/// ```text
/// fmi3::export_fmi3!(my_crate::MyModel);
/// ```
///
/// Writes a hidden module with one `#[no_mangle] pub unsafe extern "C" fn fmi3Xxx` per function
/// of the standard (fmi3Functions.h). The Co-Simulation functions forward to the generic bodies
/// in [`crate::ffi`]; the Model Exchange, Scheduled Execution, clock, interval, binary and
/// other-integer-type functions return `fmi3Error` with a logged reason
/// ([`crate::ffi::refuse`]), and `fmi3InstantiateModelExchange` /
/// `fmi3InstantiateScheduledExecution` return NULL. Use it once per cdylib.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        #[doc(hidden)]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        pub mod __fmi3_exports {
            use super::*;
            use std::ffi::c_char;
            use $crate::c_types::*;
            use $crate::ffi;

            const SE: &str = "Scheduled Execution is not supported by this FMU";
            const CLOCKS: &str = "this FMU has no clocks";
            const NO_TYPE: &str = "this FMU has no variable of this type";
            const NO_CONFIG: &str = "this FMU has no structural parameters";

            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                c"3.0".as_ptr()
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: Fmi3Instance,
                logging_on: Fmi3Boolean,
                n_categories: usize,
                categories: *const Fmi3String,
            ) -> Fmi3StatusInt {
                unsafe { ffi::set_debug_logging::<$model>(c, logging_on, n_categories, categories) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                instance_name: Fmi3String,
                instantiation_token: Fmi3String,
                _resource_path: Fmi3String,
                _visible: Fmi3Boolean,
                logging_on: Fmi3Boolean,
                instance_environment: Fmi3InstanceEnvironment,
                log_message: Option<LogMessageCallback>,
            ) -> Fmi3Instance {
                unsafe {
                    ffi::instantiate_model_exchange::<$model>(
                        instance_name,
                        instantiation_token,
                        logging_on,
                        instance_environment,
                        log_message,
                    )
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                instance_name: Fmi3String,
                instantiation_token: Fmi3String,
                resource_path: Fmi3String,
                visible: Fmi3Boolean,
                logging_on: Fmi3Boolean,
                event_mode_used: Fmi3Boolean,
                early_return_allowed: Fmi3Boolean,
                required_intermediate_variables: *const Fmi3ValueReference,
                n_required_intermediate_variables: usize,
                instance_environment: Fmi3InstanceEnvironment,
                log_message: Option<LogMessageCallback>,
                intermediate_update: Option<IntermediateUpdateCallback>,
            ) -> Fmi3Instance {
                unsafe {
                    ffi::instantiate_co_simulation::<$model>(
                        instance_name,
                        instantiation_token,
                        resource_path,
                        visible,
                        logging_on,
                        event_mode_used,
                        early_return_allowed,
                        required_intermediate_variables,
                        n_required_intermediate_variables,
                        instance_environment,
                        log_message,
                        intermediate_update,
                    )
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                instance_name: Fmi3String,
                _instantiation_token: Fmi3String,
                _resource_path: Fmi3String,
                _visible: Fmi3Boolean,
                _logging_on: Fmi3Boolean,
                instance_environment: Fmi3InstanceEnvironment,
                log_message: Option<LogMessageCallback>,
                _clock_update: Option<ClockUpdateCallback>,
                _lock_preemption: Option<LockPreemptionCallback>,
                _unlock_preemption: Option<UnlockPreemptionCallback>,
            ) -> Fmi3Instance {
                unsafe {
                    ffi::instantiate_unsupported(
                        "fmi3InstantiateScheduledExecution",
                        "Scheduled Execution",
                        instance_name,
                        instance_environment,
                        log_message,
                    )
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(c: Fmi3Instance) {
                unsafe { ffi::free_instance::<$model>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: Fmi3Instance,
                tolerance_defined: Fmi3Boolean,
                tolerance: f64,
                start_time: f64,
                stop_time_defined: Fmi3Boolean,
                stop_time: f64,
            ) -> Fmi3StatusInt {
                unsafe {
                    ffi::enter_initialization_mode::<$model>(
                        c,
                        tolerance_defined,
                        tolerance,
                        start_time,
                        stop_time_defined,
                        stop_time,
                    )
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: Fmi3Instance) -> Fmi3StatusInt {
                unsafe { ffi::exit_initialization_mode::<$model>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3Terminate(c: Fmi3Instance) -> Fmi3StatusInt {
                unsafe { ffi::terminate::<$model>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3Reset(c: Fmi3Instance) -> Fmi3StatusInt {
                unsafe { ffi::reset::<$model>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterStepMode(c: Fmi3Instance) -> Fmi3StatusInt {
                unsafe { ffi::enter_step_mode::<$model>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterEventMode(c: Fmi3Instance) -> Fmi3StatusInt {
                unsafe { ffi::enter_event_mode::<$model>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat32(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *mut f32,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3GetFloat32", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat32(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *const f32,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3SetFloat32", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *mut f64,
                n_values: usize,
            ) -> Fmi3StatusInt {
                unsafe { ffi::get_float64::<$model>(c, vr, nvr, values, n_values) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *const f64,
                n_values: usize,
            ) -> Fmi3StatusInt {
                unsafe { ffi::set_float64::<$model>(c, vr, nvr, values, n_values) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt8(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *mut i8,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3GetInt8", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt8(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *const i8,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3SetInt8", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt8(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *mut u8,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3GetUInt8", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt8(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *const u8,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3SetUInt8", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt16(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *mut i16,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3GetInt16", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt16(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *const i16,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3SetInt16", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt16(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *mut u16,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3GetUInt16", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt16(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *const u16,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3SetUInt16", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *mut Fmi3Int32,
                n_values: usize,
            ) -> Fmi3StatusInt {
                unsafe { ffi::get_int32::<$model>(c, vr, nvr, values, n_values) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *const Fmi3Int32,
                n_values: usize,
            ) -> Fmi3StatusInt {
                unsafe { ffi::set_int32::<$model>(c, vr, nvr, values, n_values) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt32(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *mut u32,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3GetUInt32", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt32(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *const u32,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3SetUInt32", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt64(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *mut i64,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3GetInt64", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt64(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *const i64,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3SetInt64", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt64(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *mut u64,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3GetUInt64", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt64(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *const u64,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3SetUInt64", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *mut Fmi3Boolean,
                n_values: usize,
            ) -> Fmi3StatusInt {
                unsafe { ffi::get_boolean::<$model>(c, vr, nvr, values, n_values) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *const Fmi3Boolean,
                n_values: usize,
            ) -> Fmi3StatusInt {
                unsafe { ffi::set_boolean::<$model>(c, vr, nvr, values, n_values) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetString(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *mut Fmi3String,
                n_values: usize,
            ) -> Fmi3StatusInt {
                unsafe { ffi::get_string::<$model>(c, vr, nvr, values, n_values) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetString(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *const Fmi3String,
                n_values: usize,
            ) -> Fmi3StatusInt {
                unsafe { ffi::set_string::<$model>(c, vr, nvr, values, n_values) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _value_sizes: *mut usize,
                _values: *mut Fmi3Binary,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3GetBinary", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _value_sizes: *const usize,
                _values: *const Fmi3Binary,
                _n_values: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3SetBinary", NO_TYPE)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *mut Fmi3Clock,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3GetClock", CLOCKS)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _values: *const Fmi3Clock,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3SetClock", CLOCKS)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                c: Fmi3Instance,
                _vr: Fmi3ValueReference,
                _n_dependencies: *mut usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(
                    c,
                    "fmi3GetNumberOfVariableDependencies",
                    "not provided (the dependencies are in modelDescription.xml)",
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                c: Fmi3Instance,
                _dependent: Fmi3ValueReference,
                _element_indices_of_dependent: *mut usize,
                _independents: *mut Fmi3ValueReference,
                _element_indices_of_independents: *mut usize,
                _dependency_kinds: *mut std::ffi::c_int,
                _n_dependencies: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(
                    c,
                    "fmi3GetVariableDependencies",
                    "not provided (the dependencies are in modelDescription.xml)",
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(
                c: Fmi3Instance,
                state: *mut Fmi3FmuState,
            ) -> Fmi3StatusInt {
                unsafe { ffi::get_fmu_state::<$model>(c, state) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(
                c: Fmi3Instance,
                state: Fmi3FmuState,
            ) -> Fmi3StatusInt {
                unsafe { ffi::set_fmu_state::<$model>(c, state) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(
                c: Fmi3Instance,
                state: *mut Fmi3FmuState,
            ) -> Fmi3StatusInt {
                unsafe { ffi::free_fmu_state::<$model>(c, state) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                c: Fmi3Instance,
                state: Fmi3FmuState,
                size: *mut usize,
            ) -> Fmi3StatusInt {
                unsafe { ffi::serialized_fmu_state_size::<$model>(c, state, size) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                c: Fmi3Instance,
                state: Fmi3FmuState,
                bytes: *mut Fmi3Byte,
                size: usize,
            ) -> Fmi3StatusInt {
                unsafe { ffi::serialize_fmu_state::<$model>(c, state, bytes, size) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                c: Fmi3Instance,
                bytes: *const Fmi3Byte,
                size: usize,
                state: *mut Fmi3FmuState,
            ) -> Fmi3StatusInt {
                unsafe { ffi::deserialize_fmu_state::<$model>(c, bytes, size, state) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                c: Fmi3Instance,
                _unknowns: *const Fmi3ValueReference,
                _n_unknowns: usize,
                _knowns: *const Fmi3ValueReference,
                _n_knowns: usize,
                _seed: *const f64,
                _n_seed: usize,
                _sensitivity: *mut f64,
                _n_sensitivity: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(
                    c,
                    "fmi3GetDirectionalDerivative",
                    "not provided by this FMU",
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                c: Fmi3Instance,
                _unknowns: *const Fmi3ValueReference,
                _n_unknowns: usize,
                _knowns: *const Fmi3ValueReference,
                _n_knowns: usize,
                _seed: *const f64,
                _n_seed: usize,
                _sensitivity: *mut f64,
                _n_sensitivity: usize,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3GetAdjointDerivative", "not provided by this FMU")
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(c: Fmi3Instance) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3EnterConfigurationMode", NO_CONFIG)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(c: Fmi3Instance) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3ExitConfigurationMode", NO_CONFIG)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _intervals: *mut f64,
                _qualifiers: *mut std::ffi::c_int,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3GetIntervalDecimal", CLOCKS)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _counters: *mut u64,
                _resolutions: *mut u64,
                _qualifiers: *mut std::ffi::c_int,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3GetIntervalFraction", CLOCKS)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _shifts: *mut f64,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3GetShiftDecimal", CLOCKS)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftFraction(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _counters: *mut u64,
                _resolutions: *mut u64,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3GetShiftFraction", CLOCKS)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _intervals: *const f64,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3SetIntervalDecimal", CLOCKS)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _counters: *const u64,
                _resolutions: *const u64,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3SetIntervalFraction", CLOCKS)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _shifts: *const f64,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3SetShiftDecimal", CLOCKS)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftFraction(
                c: Fmi3Instance,
                _vr: *const Fmi3ValueReference,
                _nvr: usize,
                _counters: *const u64,
                _resolutions: *const u64,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3SetShiftFraction", CLOCKS)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(c: Fmi3Instance) -> Fmi3StatusInt {
                ffi::refuse::<$model>(
                    c,
                    "fmi3EvaluateDiscreteStates",
                    "not provided (providesEvaluateDiscreteStates=\"false\")",
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                c: Fmi3Instance,
                discrete_states_need_update: *mut Fmi3Boolean,
                terminate_simulation: *mut Fmi3Boolean,
                nominals_changed: *mut Fmi3Boolean,
                values_changed: *mut Fmi3Boolean,
                next_event_time_defined: *mut Fmi3Boolean,
                next_event_time: *mut f64,
            ) -> Fmi3StatusInt {
                unsafe {
                    ffi::update_discrete_states::<$model>(
                        c,
                        discrete_states_need_update,
                        terminate_simulation,
                        nominals_changed,
                        values_changed,
                        next_event_time_defined,
                        next_event_time,
                    )
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(c: Fmi3Instance) -> Fmi3StatusInt {
                unsafe { ffi::enter_continuous_time_mode::<$model>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                c: Fmi3Instance,
                _no_set_fmu_state_prior: Fmi3Boolean,
                enter_event_mode: *mut Fmi3Boolean,
                terminate_simulation: *mut Fmi3Boolean,
            ) -> Fmi3StatusInt {
                unsafe {
                    ffi::completed_integrator_step::<$model>(
                        c,
                        enter_event_mode,
                        terminate_simulation,
                    )
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetTime(c: Fmi3Instance, time: f64) -> Fmi3StatusInt {
                unsafe { ffi::set_time::<$model>(c, time) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetContinuousStates(
                c: Fmi3Instance,
                x: *const f64,
                nx: usize,
            ) -> Fmi3StatusInt {
                unsafe { ffi::set_continuous_states::<$model>(c, x, nx) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
                c: Fmi3Instance,
                values: *mut f64,
                n: usize,
            ) -> Fmi3StatusInt {
                unsafe { ffi::get_derivatives::<$model>(c, values, n) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetEventIndicators(
                c: Fmi3Instance,
                values: *mut f64,
                n: usize,
            ) -> Fmi3StatusInt {
                unsafe { ffi::get_event_indicators::<$model>(c, values, n) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStates(
                c: Fmi3Instance,
                values: *mut f64,
                n: usize,
            ) -> Fmi3StatusInt {
                unsafe { ffi::get_continuous_states::<$model>(c, values, n) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
                c: Fmi3Instance,
                values: *mut f64,
                n: usize,
            ) -> Fmi3StatusInt {
                unsafe { ffi::get_nominals::<$model>(c, values, n) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
                c: Fmi3Instance,
                n: *mut usize,
            ) -> Fmi3StatusInt {
                unsafe { ffi::get_number::<$model>(c, false, n) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
                c: Fmi3Instance,
                n: *mut usize,
            ) -> Fmi3StatusInt {
                unsafe { ffi::get_number::<$model>(c, true, n) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                orders: *const Fmi3Int32,
                values: *mut f64,
                n_values: usize,
            ) -> Fmi3StatusInt {
                unsafe {
                    ffi::get_output_derivatives::<$model>(c, vr, nvr, orders, values, n_values)
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                c: Fmi3Instance,
                current_communication_point: f64,
                communication_step_size: f64,
                no_set_fmu_state_prior_to_current_point: Fmi3Boolean,
                event_handling_needed: *mut Fmi3Boolean,
                terminate_simulation: *mut Fmi3Boolean,
                early_return: *mut Fmi3Boolean,
                last_successful_time: *mut f64,
            ) -> Fmi3StatusInt {
                unsafe {
                    ffi::do_step::<$model>(
                        c,
                        current_communication_point,
                        communication_step_size,
                        no_set_fmu_state_prior_to_current_point,
                        event_handling_needed,
                        terminate_simulation,
                        early_return,
                        last_successful_time,
                    )
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(
                c: Fmi3Instance,
                _clock_reference: Fmi3ValueReference,
                _activation_time: f64,
            ) -> Fmi3StatusInt {
                ffi::refuse::<$model>(c, "fmi3ActivateModelPartition", SE)
            }
        }
    };
}
