//! The FMI 2.0 functions over raw C arguments, one per `fmi2*` symbol, which
//! [`export_fmi2!`](crate::export_fmi2) exports under their C names.
//!
//! Each one checks its pointers (null with a nonzero count, a count too large for memory) and
//! enumerations, runs the operation under `catch_unwind` so that no panic crosses the C
//! boundary, and on failure logs the message through the importer's logger and returns
//! [`Status::Error`], leaving the instance in the error state (only getters, `fmi2Reset` and
//! `fmi2FreeInstance` then). A null component returns `fmi2Error` with no message: there is
//! no logger to send it to.
//!
//! # Safety
//!
//! All functions are `unsafe`: the importer must pass a component that `fmi2Instantiate`
//! returned and has not been freed, and arrays of the length it states (the FMU cannot check
//! a dangling pointer or a short array).

use crate::Definition;
use crate::ffi::*;
use crate::instance::{Instance, Interface, Outcome};
use crate::log::{CATEGORIES, Log};
use std::ffi::{CStr, c_int};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Runs `op` on the instance `c`, turning an error or a panic into a logged [`Status::Error`]
/// (and the instance's error state).
///
/// `c` must be null or an instance `fmi2Instantiate` returned and not yet freed (what every
/// public function of this module requires of its caller).
fn call(c: Component, function: &str, op: impl FnOnce(&mut Instance) -> Outcome) -> Status {
    if c.is_null() {
        return Status::Error;
    }
    // SAFETY: a non-null component is an instance fmi2Instantiate returned (the caller's duty).
    let instance = unsafe { &mut *(c as *mut Instance) };
    let result = catch_unwind(AssertUnwindSafe(|| op(&mut *instance)));
    let message = match result {
        Ok(Ok(())) => return Status::Ok,
        Ok(Err(message)) => message,
        Err(panic) => format!("{function}: internal error: {}", panic_text(&panic)),
    };
    // Logging must not unwind either (a message with odd bytes, a panicking formatter).
    let _ = catch_unwind(AssertUnwindSafe(|| {
        instance.log.error(&message);
        instance.fail();
    }));
    Status::Error
}

fn panic_text(panic: &Box<dyn std::any::Any + Send>) -> &str {
    panic
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| panic.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("a panic")
}

/// The `n` elements at `ptr` (none when `n` is 0, whatever `ptr` is).
///
/// # Safety
/// A non-null `ptr` must point to `n` valid elements.
unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Outcome<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    check_array(ptr.is_null(), n, size_of::<T>(), what)?;
    // SAFETY: checked non-null; the caller vouches for the length.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// The `n` writable elements at `ptr`.
///
/// # Safety
/// A non-null `ptr` must point to `n` valid, writable elements.
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Outcome<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_array(ptr.is_null(), n, size_of::<T>(), what)?;
    // SAFETY: as for `slice`.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

fn check_array(null: bool, n: usize, size: usize, what: &str) -> Outcome {
    if null {
        return Err(format!(
            "{what} is a null pointer but {n} elements were announced"
        ));
    }
    if n > isize::MAX as usize / size.max(1) {
        return Err(format!("{what}: {n} elements cannot fit in memory"));
    }
    Ok(())
}

/// Fails when `n` of `what` values are announced: the model has no variables of that type.
fn none_of(what: &str, n: usize) -> Outcome {
    if n == 0 {
        return Ok(());
    }
    Err(format!(
        "this FMU has no {what} variables, but {n} value references were given"
    ))
}

/// The Rust string of a C string argument (`None` for null).
///
/// # Safety
/// A non-null `s` must be NUL-terminated.
unsafe fn string(s: FmiString) -> Option<String> {
    if s.is_null() {
        return None;
    }
    // SAFETY: non-null and NUL-terminated (the caller's duty).
    Some(unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
}

/// `fmi2Instantiate`: a new instance, or null (with a logged reason when there is a logger).
/// The resource location and `visible` are not needed (no resources, no user interface).
///
/// # Safety
/// Strings must be NUL-terminated or null; `functions` must be null or valid.
pub unsafe fn instantiate(
    def: &'static Definition,
    instance_name: FmiString,
    fmu_type: c_int,
    guid: FmiString,
    functions: *const CallbackFunctions,
    logging_on: Boolean,
) -> Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-null; the importer's struct (copied).
    let callbacks = unsafe { *functions };
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: NUL-terminated or null (the caller's duty).
        let name = unsafe { string(instance_name) };
        let log = Log::new(
            &callbacks,
            name.as_deref().unwrap_or("?"),
            logging_on != FALSE,
        );
        let result = (|| {
            let name = name.ok_or("fmi2Instantiate: instanceName is null")?;
            if name.is_empty() {
                return Err("fmi2Instantiate: instanceName is empty".to_string());
            }
            let interface = match fmu_type {
                MODEL_EXCHANGE => Interface::ModelExchange,
                CO_SIMULATION => Interface::CoSimulation,
                other => {
                    return Err(format!(
                        "fmi2Instantiate: fmuType {other} is neither fmi2ModelExchange (0) nor \
                         fmi2CoSimulation (1)"
                    ));
                }
            };
            // SAFETY: as above.
            match unsafe { string(guid) } {
                Some(g) if g == def.guid => {}
                g => {
                    return Err(format!(
                        "fmi2Instantiate: GUID {g:?} is not this FMU's {:?}: the binary and the \
                         modelDescription.xml come from different builds",
                        def.guid
                    ));
                }
            }
            Instance::new(def, interface, log.clone())
        })();
        match result {
            Ok(instance) => Box::into_raw(Box::new(instance)) as Component,
            Err(message) => {
                log.error(&message);
                std::ptr::null_mut()
            }
        }
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` must be null or an instance not yet freed; it is invalid afterwards.
pub unsafe fn free_instance(c: Component) {
    if !c.is_null() {
        // SAFETY: made by Box::into_raw in `instantiate` (the caller's duty).
        let instance = unsafe { Box::from_raw(c as *mut Instance) };
        let _ = catch_unwind(AssertUnwindSafe(move || drop(instance)));
    }
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// As the module says; `categories` must hold `n` strings.
pub unsafe fn set_debug_logging(
    c: Component,
    logging_on: Boolean,
    n: usize,
    categories: *const FmiString,
) -> Status {
    call(c, "fmi2SetDebugLogging", |i| {
        // SAFETY: as the caller vouches.
        let names = unsafe { slice(categories, n, "categories") }?;
        for &name in names {
            // SAFETY: as the caller vouches.
            let name = unsafe { string(name) }.ok_or("fmi2SetDebugLogging: a null category")?;
            if !CATEGORIES.iter().any(|(c, _)| *c == name) {
                let known: Vec<&str> = CATEGORIES.iter().map(|(c, _)| *c).collect();
                return Err(format!(
                    "fmi2SetDebugLogging: unknown log category `{name}`; the categories are {}",
                    known.join(", ")
                ));
            }
        }
        i.log.debug = logging_on != FALSE;
        Ok(())
    })
}

/// A call with no argument besides the instance (`fmi2EnterInitializationMode`, `fmi2Reset`,
/// `fmi2SetTime` with its time captured, ...): `op` on the instance.
///
/// # Safety
/// As the module says.
pub unsafe fn with_instance(
    c: Component,
    function: &str,
    op: impl FnOnce(&mut Instance) -> Outcome,
) -> Status {
    call(c, function, op)
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// As the module says.
pub unsafe fn setup_experiment(
    c: Component,
    tolerance_defined: Boolean,
    tolerance: Real,
    start: Real,
    stop_defined: Boolean,
    stop: Real,
) -> Status {
    call(c, "fmi2SetupExperiment", |i| {
        let tol = (tolerance_defined != FALSE).then_some(tolerance);
        i.setup_experiment(tol, start, (stop_defined != FALSE).then_some(stop))
    })
}

/// `fmi2GetReal`.
///
/// # Safety
/// `vr` and `value` must hold `n` elements.
pub unsafe fn get_real(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *mut Real,
) -> Status {
    call(c, "fmi2GetReal", |i| {
        // SAFETY: as the caller vouches.
        let (refs, out) = unsafe { (slice(vr, n, "vr")?, slice_mut(value, n, "value")?) };
        i.get_real(refs, out)
    })
}

/// `fmi2SetReal`.
///
/// # Safety
/// `vr` and `value` must hold `n` elements.
pub unsafe fn set_real(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const Real,
) -> Status {
    call(c, "fmi2SetReal", |i| {
        // SAFETY: as the caller vouches.
        let (refs, values) = unsafe { (slice(vr, n, "vr")?, slice(value, n, "value")?) };
        i.set_real(refs, values)
    })
}

/// `fmi2GetInteger`, `fmi2GetBoolean`, `fmi2GetString` and their setters: the FMU has only
/// Real variables, so any value reference is unknown.
///
/// # Safety
/// As the module says.
pub unsafe fn no_variables(c: Component, function: &str, what: &str, n: usize) -> Status {
    call(c, function, |_| {
        none_of(what, n).map_err(|e| format!("{function}: {e}"))
    })
}

/// Fails with "not supported" (saved FMU states, input derivatives, asynchronous steps).
///
/// # Safety
/// As the module says.
pub unsafe fn unsupported(c: Component, function: &str, why: &str) -> Status {
    call(c, function, |_| {
        Err(format!("{function} is not supported: {why}"))
    })
}

/// `fmi2GetDirectionalDerivative`.
///
/// # Safety
/// `unknowns` and `dv_unknown` must hold `n_unknown` elements, `knowns` and `dv_known`
/// `n_known`.
pub unsafe fn directional_derivative(
    c: Component,
    unknowns: *const ValueReference,
    n_unknown: usize,
    knowns: *const ValueReference,
    n_known: usize,
    dv_known: *const Real,
    dv_unknown: *mut Real,
) -> Status {
    call(c, "fmi2GetDirectionalDerivative", |i| {
        // SAFETY: as the caller vouches.
        let (u, k, dk, du) = unsafe {
            (
                slice(unknowns, n_unknown, "vUnknown_ref")?,
                slice(knowns, n_known, "vKnown_ref")?,
                slice(dv_known, n_known, "dvKnown")?,
                slice_mut(dv_unknown, n_unknown, "dvUnknown")?,
            )
        };
        i.directional_derivative(u, k, dk, du)
    })
}

/// `fmi2NewDiscreteStates`.
///
/// # Safety
/// `info` must be null or writable.
pub unsafe fn new_discrete_states(c: Component, info: *mut EventInfo) -> Status {
    call(c, "fmi2NewDiscreteStates", |i| {
        let event = i.new_discrete_states()?;
        // SAFETY: as the caller vouches.
        let out = unsafe { slice_mut(info, 1, "fmi2EventInfo")? };
        out[0] = event;
        Ok(())
    })
}

/// `fmi2CompletedIntegratorStep`.
///
/// # Safety
/// The two flags must be writable.
pub unsafe fn completed_integrator_step(
    c: Component,
    _no_set_prior: Boolean,
    enter_event_mode: *mut Boolean,
    terminate: *mut Boolean,
) -> Status {
    call(c, "fmi2CompletedIntegratorStep", |i| {
        i.completed_integrator_step()?;
        // SAFETY: as the caller vouches.
        let (event, stop) = unsafe {
            (
                slice_mut(enter_event_mode, 1, "enterEventMode")?,
                slice_mut(terminate, 1, "terminateSimulation")?,
            )
        };
        (event[0], stop[0]) = (FALSE, FALSE);
        Ok(())
    })
}

/// `fmi2SetContinuousStates`, `fmi2GetContinuousStates`, `fmi2GetDerivatives`,
/// `fmi2GetNominalsOfContinuousStates` and `fmi2GetEventIndicators`: a state-sized array.
pub enum StateArray {
    /// `fmi2SetContinuousStates`.
    Set(*const Real),
    /// `fmi2GetContinuousStates`.
    Get(*mut Real),
    /// `fmi2GetDerivatives`.
    Derivatives(*mut Real),
    /// `fmi2GetNominalsOfContinuousStates`.
    Nominals(*mut Real),
    /// `fmi2GetEventIndicators`.
    EventIndicators(*mut Real),
}

/// One of the [`StateArray`] calls with `n` elements.
///
/// # Safety
/// The array must hold `n` elements.
pub unsafe fn state_array(c: Component, function: &str, array: StateArray, n: usize) -> Status {
    call(c, function, |i| {
        // SAFETY: as the caller vouches.
        unsafe {
            match array {
                StateArray::Set(x) => i.set_continuous_states(slice(x, n, "x")?),
                StateArray::Get(x) => i.get_continuous_states(slice_mut(x, n, "x")?),
                StateArray::Derivatives(d) => i.get_derivatives(slice_mut(d, n, "derivatives")?),
                StateArray::Nominals(x) => i.get_nominals(slice_mut(x, n, "x_nominal")?),
                StateArray::EventIndicators(_) => i.get_event_indicators(n),
            }
        }
    })
}

/// `fmi2GetRealStatus`.
///
/// # Safety
/// `value` must be writable.
pub unsafe fn get_real_status(c: Component, kind: c_int, value: *mut Real) -> Status {
    call(c, "fmi2GetRealStatus", |i| {
        if kind != LAST_SUCCESSFUL_TIME {
            return Err(format!(
                "fmi2GetRealStatus: status kind {kind} has no Real value (only \
                 fmi2LastSuccessfulTime, 2)"
            ));
        }
        let t = i.last_successful_time()?;
        // SAFETY: as the caller vouches.
        let out = unsafe { slice_mut(value, 1, "value")? };
        out[0] = t;
        Ok(())
    })
}
