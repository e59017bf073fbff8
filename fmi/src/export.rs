//! [`export_fmi2!`](crate::export_fmi2): the `fmi2*` C symbols of one model, each a one-line
//! call of its function in [`crate::entry`].

/// Exports the FMI 2.0 functions (Model Exchange and Co-Simulation, `fmi2Functions.h`) for one
/// model, given as a [`Definition`](crate::Definition) constant expression, into a module
/// `fmi2` of the calling crate (a `cdylib`):
///
/// ```ignore
/// gimbalgen_fmi::export_fmi2!(gimbalgen_fmi::Definition {
///     family: &simple_pendulum::Family,
///     guid: "{...}",
///     cosim: gimbalgen_fmi::CoSimulation {
///         method: gimbalgen_fmi::CosimMethod::Dopri5,
///         rtol: 1e-8,
///         atol_per_rtol: 1e-2,
///     },
/// });
/// ```
///
/// The functions are `unsafe extern "C"` under their C names (`#[unsafe(no_mangle)]`), with
/// the C argument types; the importer's duties are those of [`crate::entry`].
#[macro_export]
macro_rules! export_fmi2 {
    ($definition:expr) => {
        /// What this FMU's binary is built from (evaluated where the macro is called).
        static GIMBALGEN_FMI_DEFINITION: $crate::Definition = $definition;

        /// The FMI 2.0 functions of this FMU under their C names (see `gimbalgen_fmi::entry`
        /// for what each checks).
        ///
        /// # Safety
        ///
        /// Every function requires a component that `fmi2Instantiate` returned and that is
        /// not yet freed, and arrays of the lengths given.
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub mod fmi2 {
            use $crate::entry::{self, StateArray};
            use $crate::ffi::*;
            use $crate::instance::Instance;
            use ::std::ffi::c_int;

            use super::GIMBALGEN_FMI_DEFINITION as DEFINITION;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> FmiString {
                TYPES_PLATFORM.as_ptr()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> FmiString {
                VERSION.as_ptr()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: FmiString,
                fmu_type: c_int,
                guid: FmiString,
                _resources: FmiString,
                functions: *const CallbackFunctions,
                _visible: Boolean,
                logging_on: Boolean,
            ) -> Component {
                unsafe {
                    entry::instantiate(&DEFINITION, name, fmu_type, guid, functions, logging_on)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Component) {
                unsafe { entry::free_instance(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: Component,
                on: Boolean,
                n: usize,
                categories: *const FmiString,
            ) -> Status {
                unsafe { entry::set_debug_logging(c, on, n, categories) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: Component,
                tol_defined: Boolean,
                tol: Real,
                start: Real,
                stop_defined: Boolean,
                stop: Real,
            ) -> Status {
                unsafe { entry::setup_experiment(c, tol_defined, tol, start, stop_defined, stop) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Component) -> Status {
                unsafe { entry::with_instance(c, "fmi2EnterInitializationMode", Instance::enter_initialization) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Component) -> Status {
                unsafe { entry::with_instance(c, "fmi2ExitInitializationMode", Instance::exit_initialization) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: Component) -> Status {
                unsafe { entry::with_instance(c, "fmi2Terminate", Instance::terminate) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: Component) -> Status {
                unsafe { entry::with_instance(c, "fmi2Reset", Instance::reset) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                value: *mut Real,
            ) -> Status {
                unsafe { entry::get_real(c, vr, n, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                value: *const Real,
            ) -> Status {
                unsafe { entry::set_real(c, vr, n, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Component,
                _vr: *const ValueReference,
                n: usize,
                _value: *mut Integer,
            ) -> Status {
                unsafe { entry::no_variables(c, "fmi2GetInteger", "Integer", n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Component,
                _vr: *const ValueReference,
                n: usize,
                _value: *const Integer,
            ) -> Status {
                unsafe { entry::no_variables(c, "fmi2SetInteger", "Integer", n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Component,
                _vr: *const ValueReference,
                n: usize,
                _value: *mut Boolean,
            ) -> Status {
                unsafe { entry::no_variables(c, "fmi2GetBoolean", "Boolean", n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Component,
                _vr: *const ValueReference,
                n: usize,
                _value: *const Boolean,
            ) -> Status {
                unsafe { entry::no_variables(c, "fmi2SetBoolean", "Boolean", n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: Component,
                _vr: *const ValueReference,
                n: usize,
                _value: *mut FmiString,
            ) -> Status {
                unsafe { entry::no_variables(c, "fmi2GetString", "String", n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: Component,
                _vr: *const ValueReference,
                n: usize,
                _value: *const FmiString,
            ) -> Status {
                unsafe { entry::no_variables(c, "fmi2SetString", "String", n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: Component, _s: *mut FmuState) -> Status {
                unsafe { entry::unsupported(c, "fmi2GetFMUstate", NO_STATE) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: Component, _s: FmuState) -> Status {
                unsafe { entry::unsupported(c, "fmi2SetFMUstate", NO_STATE) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: Component, _s: *mut FmuState) -> Status {
                unsafe { entry::unsupported(c, "fmi2FreeFMUstate", NO_STATE) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Component,
                _s: FmuState,
                _size: *mut usize,
            ) -> Status {
                unsafe { entry::unsupported(c, "fmi2SerializedFMUstateSize", NO_STATE) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Component,
                _s: FmuState,
                _bytes: *mut Byte,
                _size: usize,
            ) -> Status {
                unsafe { entry::unsupported(c, "fmi2SerializeFMUstate", NO_STATE) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Component,
                _bytes: *const Byte,
                _size: usize,
                _s: *mut FmuState,
            ) -> Status {
                unsafe { entry::unsupported(c, "fmi2DeSerializeFMUstate", NO_STATE) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Component,
                unknowns: *const ValueReference,
                n_unknown: usize,
                knowns: *const ValueReference,
                n_known: usize,
                dv_known: *const Real,
                dv_unknown: *mut Real,
            ) -> Status {
                unsafe {
                    entry::directional_derivative(
                        c, unknowns, n_unknown, knowns, n_known, dv_known, dv_unknown,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: Component) -> Status {
                unsafe { entry::with_instance(c, "fmi2EnterEventMode", Instance::enter_event_mode) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(c: Component, info: *mut EventInfo) -> Status {
                unsafe { entry::new_discrete_states(c, info) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: Component) -> Status {
                unsafe {
                    entry::with_instance(c, "fmi2EnterContinuousTimeMode", Instance::enter_continuous_time_mode)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: Component,
                no_set_prior: Boolean,
                enter_event_mode: *mut Boolean,
                terminate: *mut Boolean,
            ) -> Status {
                unsafe { entry::completed_integrator_step(c, no_set_prior, enter_event_mode, terminate) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetTime(c: Component, t: Real) -> Status {
                unsafe { entry::with_instance(c, "fmi2SetTime", |i| i.set_time(t)) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetContinuousStates(c: Component, x: *const Real, n: usize) -> Status {
                unsafe { entry::state_array(c, "fmi2SetContinuousStates", StateArray::Set(x), n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetContinuousStates(c: Component, x: *mut Real, n: usize) -> Status {
                unsafe { entry::state_array(c, "fmi2GetContinuousStates", StateArray::Get(x), n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDerivatives(c: Component, d: *mut Real, n: usize) -> Status {
                unsafe { entry::state_array(c, "fmi2GetDerivatives", StateArray::Derivatives(d), n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: Component,
                x: *mut Real,
                n: usize,
            ) -> Status {
                unsafe {
                    entry::state_array(c, "fmi2GetNominalsOfContinuousStates", StateArray::Nominals(x), n)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetEventIndicators(c: Component, z: *mut Real, n: usize) -> Status {
                unsafe {
                    entry::state_array(c, "fmi2GetEventIndicators", StateArray::EventIndicators(z), n)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Component,
                _vr: *const ValueReference,
                _n: usize,
                _order: *const Integer,
                _value: *const Real,
            ) -> Status {
                unsafe { entry::unsupported(c, "fmi2SetRealInputDerivatives", NO_DERIVATIVES) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: Component,
                _vr: *const ValueReference,
                _n: usize,
                _order: *const Integer,
                _value: *mut Real,
            ) -> Status {
                unsafe { entry::unsupported(c, "fmi2GetRealOutputDerivatives", NO_DERIVATIVES) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: Component,
                t: Real,
                h: Real,
                _no_set_prior: Boolean,
            ) -> Status {
                unsafe { entry::with_instance(c, "fmi2DoStep", |i| i.do_step(t, h)) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: Component) -> Status {
                unsafe { entry::unsupported(c, "fmi2CancelStep", NO_ASYNC) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(c: Component, _kind: c_int, _value: *mut Status) -> Status {
                unsafe { entry::unsupported(c, "fmi2GetStatus", NO_ASYNC) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: Component, kind: c_int, value: *mut Real) -> Status {
                unsafe { entry::get_real_status(c, kind, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(c: Component, _kind: c_int, _value: *mut Integer) -> Status {
                unsafe { entry::unsupported(c, "fmi2GetIntegerStatus", NO_ASYNC) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(c: Component, _kind: c_int, _value: *mut Boolean) -> Status {
                unsafe { entry::unsupported(c, "fmi2GetBooleanStatus", NO_ASYNC) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(c: Component, _kind: c_int, _value: *mut FmiString) -> Status {
                unsafe { entry::unsupported(c, "fmi2GetStringStatus", NO_ASYNC) }
            }

            const NO_STATE: &str = "this FMU cannot save and restore its state (canGetAndSetFMUstate=\"false\")";
            const NO_DERIVATIVES: &str = "inputs are held over a step, not interpolated (canInterpolateInputs=\"false\", maxOutputDerivativeOrder=\"0\")";
            const NO_ASYNC: &str = "steps run synchronously (canRunAsynchronuously=\"false\")";
        }
    };
}
