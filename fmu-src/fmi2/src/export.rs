//! [`export_fmi2!`]: writes every FMI 2.0 entry point for a model type.

/// Export the FMI 2.0 Co-Simulation and Model Exchange API for a [`fmu_core::Model`] type from the calling cdylib.
///
/// ```text
/// fmi2::export_fmi2!(my_crate::MyModel);
/// ```
///
/// Writes a hidden module with one `#[no_mangle] pub unsafe extern "C" fn fmi2Xxx` per function
/// of the standard (fmi2FunctionTypes.h); each forwards to the generic body in [`crate::ffi`].
/// Use it once per cdylib.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        #[doc(hidden)]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        pub mod __fmi2_exports {
            use super::*;
            use std::ffi::{c_char, c_int};
            use $crate::c_types::*;
            use $crate::ffi;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                c"default".as_ptr()
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                c"2.0".as_ptr()
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: Fmi2Component,
                logging_on: Fmi2Boolean,
                n_categories: usize,
                categories: *const Fmi2String,
            ) -> Fmi2StatusInt {
                unsafe { ffi::set_debug_logging::<$model>(c, logging_on, n_categories, categories) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                instance_name: Fmi2String,
                fmu_type: c_int,
                fmu_guid: Fmi2String,
                fmu_resource_location: Fmi2String,
                functions: *const CallbackFunctions,
                visible: Fmi2Boolean,
                logging_on: Fmi2Boolean,
            ) -> Fmi2Component {
                unsafe {
                    ffi::instantiate::<$model>(
                        instance_name,
                        fmu_type,
                        fmu_guid,
                        fmu_resource_location,
                        functions,
                        visible,
                        logging_on,
                    )
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
                unsafe { ffi::free_instance::<$model>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: Fmi2Component,
                tolerance_defined: Fmi2Boolean,
                tolerance: f64,
                start_time: f64,
                stop_time_defined: Fmi2Boolean,
                stop_time: f64,
            ) -> Fmi2StatusInt {
                unsafe {
                    ffi::setup_experiment::<$model>(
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
            pub unsafe extern "C" fn fmi2EnterInitializationMode(
                c: Fmi2Component,
            ) -> Fmi2StatusInt {
                unsafe { ffi::enter_initialization_mode::<$model>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2StatusInt {
                unsafe { ffi::exit_initialization_mode::<$model>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2StatusInt {
                unsafe { ffi::terminate::<$model>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2StatusInt {
                unsafe { ffi::reset::<$model>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut f64,
            ) -> Fmi2StatusInt {
                unsafe { ffi::get_real::<$model>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2Integer,
            ) -> Fmi2StatusInt {
                unsafe { ffi::get_integer::<$model>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2Boolean,
            ) -> Fmi2StatusInt {
                unsafe { ffi::get_boolean::<$model>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2String,
            ) -> Fmi2StatusInt {
                unsafe { ffi::get_string::<$model>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const f64,
            ) -> Fmi2StatusInt {
                unsafe { ffi::set_real::<$model>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2Integer,
            ) -> Fmi2StatusInt {
                unsafe { ffi::set_integer::<$model>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2Boolean,
            ) -> Fmi2StatusInt {
                unsafe { ffi::set_boolean::<$model>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2String,
            ) -> Fmi2StatusInt {
                unsafe { ffi::set_string::<$model>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: Fmi2Component,
                state: *mut Fmi2FmuState,
            ) -> Fmi2StatusInt {
                unsafe { ffi::get_fmu_state::<$model>(c, state) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: Fmi2Component,
                state: Fmi2FmuState,
            ) -> Fmi2StatusInt {
                unsafe { ffi::set_fmu_state::<$model>(c, state) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: Fmi2Component,
                state: *mut Fmi2FmuState,
            ) -> Fmi2StatusInt {
                unsafe { ffi::free_fmu_state::<$model>(c, state) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Fmi2Component,
                state: Fmi2FmuState,
                size: *mut usize,
            ) -> Fmi2StatusInt {
                unsafe { ffi::serialized_fmu_state_size::<$model>(c, state, size) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Fmi2Component,
                state: Fmi2FmuState,
                bytes: *mut Fmi2Byte,
                size: usize,
            ) -> Fmi2StatusInt {
                unsafe { ffi::serialize_fmu_state::<$model>(c, state, bytes, size) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Fmi2Component,
                bytes: *const Fmi2Byte,
                size: usize,
                state: *mut Fmi2FmuState,
            ) -> Fmi2StatusInt {
                unsafe { ffi::deserialize_fmu_state::<$model>(c, bytes, size, state) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Fmi2Component,
                _v_unknown_ref: *const Fmi2ValueReference,
                _n_unknown: usize,
                _v_known_ref: *const Fmi2ValueReference,
                _n_known: usize,
                _dv_known: *const f64,
                _dv_unknown: *mut f64,
            ) -> Fmi2StatusInt {
                unsafe { ffi::get_directional_derivative::<$model>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                order: *const Fmi2Integer,
                value: *const f64,
            ) -> Fmi2StatusInt {
                unsafe { ffi::set_real_input_derivatives::<$model>(c, vr, nvr, order, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                order: *const Fmi2Integer,
                value: *mut f64,
            ) -> Fmi2StatusInt {
                unsafe { ffi::get_real_output_derivatives::<$model>(c, vr, nvr, order, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: Fmi2Component,
                current_communication_point: f64,
                communication_step_size: f64,
                no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
            ) -> Fmi2StatusInt {
                unsafe {
                    ffi::do_step::<$model>(
                        c,
                        current_communication_point,
                        communication_step_size,
                        no_set_fmu_state_prior_to_current_point,
                    )
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2StatusInt {
                unsafe { ffi::cancel_step::<$model>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: Fmi2Component,
                kind: c_int,
                value: *mut Fmi2StatusInt,
            ) -> Fmi2StatusInt {
                unsafe { ffi::get_status::<$model>(c, kind, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: Fmi2Component,
                kind: c_int,
                value: *mut f64,
            ) -> Fmi2StatusInt {
                unsafe { ffi::get_real_status::<$model>(c, kind, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: Fmi2Component,
                kind: c_int,
                value: *mut Fmi2Integer,
            ) -> Fmi2StatusInt {
                unsafe { ffi::get_integer_status::<$model>(c, kind, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Fmi2Component,
                kind: c_int,
                value: *mut Fmi2Boolean,
            ) -> Fmi2StatusInt {
                unsafe { ffi::get_boolean_status::<$model>(c, kind, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetTime(c: Fmi2Component, time: f64) -> Fmi2StatusInt {
                unsafe { ffi::set_time::<$model>(c, time) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetContinuousStates(
                c: Fmi2Component,
                x: *const f64,
                nx: usize,
            ) -> Fmi2StatusInt {
                unsafe { ffi::set_continuous_states::<$model>(c, x, nx) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: Fmi2Component) -> Fmi2StatusInt {
                unsafe { ffi::enter_event_mode::<$model>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(
                c: Fmi2Component,
                info: *mut EventInfo,
            ) -> Fmi2StatusInt {
                unsafe { ffi::new_discrete_states::<$model>(c, info) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(
                c: Fmi2Component,
            ) -> Fmi2StatusInt {
                unsafe { ffi::enter_continuous_time_mode::<$model>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: Fmi2Component,
                no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
                enter_event_mode: *mut Fmi2Boolean,
                terminate_simulation: *mut Fmi2Boolean,
            ) -> Fmi2StatusInt {
                unsafe {
                    ffi::completed_integrator_step::<$model>(
                        c,
                        no_set_fmu_state_prior_to_current_point,
                        enter_event_mode,
                        terminate_simulation,
                    )
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDerivatives(
                c: Fmi2Component,
                derivatives: *mut f64,
                nx: usize,
            ) -> Fmi2StatusInt {
                unsafe { ffi::get_derivatives::<$model>(c, derivatives, nx) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetEventIndicators(
                c: Fmi2Component,
                indicators: *mut f64,
                ni: usize,
            ) -> Fmi2StatusInt {
                unsafe { ffi::get_event_indicators::<$model>(c, indicators, ni) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetContinuousStates(
                c: Fmi2Component,
                x: *mut f64,
                nx: usize,
            ) -> Fmi2StatusInt {
                unsafe { ffi::get_continuous_states::<$model>(c, x, nx) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: Fmi2Component,
                x_nominal: *mut f64,
                nx: usize,
            ) -> Fmi2StatusInt {
                unsafe { ffi::get_nominals_of_continuous_states::<$model>(c, x_nominal, nx) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: Fmi2Component,
                kind: c_int,
                value: *mut Fmi2String,
            ) -> Fmi2StatusInt {
                unsafe { ffi::get_string_status::<$model>(c, kind, value) }
            }
        }
    };
}
