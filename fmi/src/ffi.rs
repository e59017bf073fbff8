//! The C types of the FMI 2.0 interface (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`) as
//! Rust declares them: the status codes, the callback functions an importer hands
//! `fmi2Instantiate`, and the event-info record of Model Exchange.
//!
//! Enumerations the importer passes in (`fmi2Type`, `fmi2StatusKind`) are plain `c_int` here,
//! so an out-of-range value is an error the FMU reports, not undefined behaviour.

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: an instance, as the importer holds it.
pub type Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's pointer, handed back to its logger.
pub type ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: a saved instance state (not supported: `canGetAndSetFMUstate="false"`).
pub type FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type ValueReference = c_uint;
/// `fmi2Real`.
pub type Real = f64;
/// `fmi2Integer`.
pub type Integer = c_int;
/// `fmi2Boolean` (`fmi2True` = 1, `fmi2False` = 0).
pub type Boolean = c_int;
/// `fmi2String`: a NUL-terminated string.
pub type FmiString = *const c_char;
/// `fmi2Byte`.
pub type Byte = c_char;

/// `fmi2True`.
pub const TRUE: Boolean = 1;
/// `fmi2False`.
pub const FALSE: Boolean = 0;

/// `fmi2Type`: the interface an instance is created for.
pub const MODEL_EXCHANGE: c_int = 0;
/// `fmi2CoSimulation`.
pub const CO_SIMULATION: c_int = 1;

/// `fmi2LastSuccessfulTime`, the one `fmi2StatusKind` answered (by `fmi2GetRealStatus`).
pub const LAST_SUCCESSFUL_TIME: c_int = 2;

/// `fmi2Status`: what every function returns.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// All well.
    Ok = 0,
    /// Something is not right, but the computation goes on.
    Warning = 1,
    /// The call could not be carried out this time (not used here).
    Discard = 2,
    /// The call failed; the instance is in the error state until `fmi2Reset` or freed.
    Error = 3,
    /// The instance is unusable (not used here: every failure is an `Error`).
    Fatal = 4,
    /// An asynchronous step is running (not used here).
    Pending = 5,
}

/// `fmi2CallbackLogger`: `logger(env, instanceName, status, category, message, ...)`, where
/// `message` is a `printf` format (the FMU doubles every `%` and passes no arguments).
pub type Logger =
    unsafe extern "C" fn(ComponentEnvironment, FmiString, c_int, FmiString, FmiString, ...);

/// `fmi2CallbackFunctions`: what the importer gives `fmi2Instantiate`. The FMU uses only the
/// logger and the environment pointer; it allocates with Rust's allocator.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct CallbackFunctions {
    /// Where messages go; may be null (then the FMU logs nothing).
    pub logger: Option<Logger>,
    /// `calloc`-like allocator (unused).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// `free`-like deallocator (unused).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// Asynchronous step notification (unused: steps are synchronous).
    pub step_finished: Option<unsafe extern "C" fn(ComponentEnvironment, c_int)>,
    /// Passed back as the logger's first argument.
    pub component_environment: ComponentEnvironment,
}

/// `fmi2EventInfo`: what `fmi2NewDiscreteStates` reports. These models have no events: it
/// always says no further iteration, no termination and no next time event.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EventInfo {
    /// `newDiscreteStatesNeeded`.
    pub new_discrete_states_needed: Boolean,
    /// `terminateSimulation`.
    pub terminate_simulation: Boolean,
    /// `nominalsOfContinuousStatesChanged`.
    pub nominals_of_continuous_states_changed: Boolean,
    /// `valuesOfContinuousStatesChanged`.
    pub values_of_continuous_states_changed: Boolean,
    /// `nextEventTimeDefined`.
    pub next_event_time_defined: Boolean,
    /// `nextEventTime`.
    pub next_event_time: Real,
}

/// `fmi2GetTypesPlatform()`.
pub const TYPES_PLATFORM: &std::ffi::CStr = c"default";
/// `fmi2GetVersion()`.
pub const VERSION: &std::ffi::CStr = c"2.0";
