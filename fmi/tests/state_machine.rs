//! The exported FMI functions (`export_fmi2!` in this test binary) over test-support's
//! `Forced` model `x' = -a x + force` (output `x + force`), called as an importer would:
//! the Model Exchange derivatives and outputs equal the closed form, Co-Simulation steps
//! reproduce `x(t) = F/a + (x0 - F/a) e^(-a t)`, and every bad call — null pointers, an
//! unknown value reference, a wrong size, a call in the wrong state or interface, a parameter
//! the family rejects, a model that panics — returns fmi2Error with a logged message.

use gimbalgen_fmi::ffi::{CallbackFunctions, EventInfo, Logger, Status};
use gimbalgen_fmi::{CoSimulation, CosimMethod, Definition};
use gimbalgen_runtime::{InvalidParams, Model, ModelFamily, ParamCount, ParamError};
use gimbalgen_test_support::models::Forced;
use std::ffi::{CStr, c_char, c_int, c_void};
use std::sync::Mutex;

/// `Forced` with parameters `[a, fault]`: `fault` 1 gives a model whose rhs panics, 2 one
/// whose derivative turns NaN from t = 0.05 s.
struct ForcedFamily;

struct Faulty(Forced, f64);

impl Model for Faulty {
    gimbalgen_test_support::model_signals!("forced", states: ["x"], inputs: ["force"], outputs: ["x_plus_force"]);
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
        if self.1 == 1.0 {
            panic!("rhs panicked on purpose");
        }
        self.0.rhs(t, x, u, xdot);
        if t >= 0.05 {
            xdot[0] = f64::NAN;
        }
    }
    fn outputs(&self, t: f64, x: &[f64], u: &[f64], y: &mut [f64]) {
        self.0.outputs(t, x, u, y)
    }
    fn energy(&self, t: f64, x: &[f64], u: &[f64]) -> f64 {
        self.0.energy(t, x, u)
    }
}

impl ModelFamily for ForcedFamily {
    fn name(&self) -> &'static str {
        "forced"
    }
    fn spec_file(&self) -> &'static str {
        ""
    }
    fn spec_digest(&self) -> &'static str {
        ""
    }
    fn param_names(&self) -> &'static [&'static str] {
        &["a", "fault"]
    }
    fn param_units(&self) -> &'static [&'static str] {
        &["1/s", ""]
    }
    fn default_params(&self) -> Vec<f64> {
        vec![2.0, 0.0]
    }
    fn instantiate(&self, p: &[f64]) -> Result<Box<dyn Model + Send + Sync>, ParamError> {
        if p.len() != 2 {
            return Err(ParamCount {
                model: "forced",
                expected: 2,
                got: p.len(),
            }
            .into());
        }
        if p[0] <= 0.0 {
            return Err(InvalidParams {
                model: "forced",
                path: "parameters[0]",
                requirement: "a decay rate must be > 0",
                params: &["a"],
            }
            .into());
        }
        let model = Forced { a: p[0] };
        Ok(if p[1] != 0.0 {
            Box::new(Faulty(model, p[1]))
        } else {
            Box::new(model)
        })
    }
}

gimbalgen_fmi::export_fmi2!(Definition {
    family: &ForcedFamily,
    guid: "{forced}",
    cosim: CoSimulation {
        method: CosimMethod::Dopri5,
        rtol: 1e-10,
        atol_per_rtol: 1e-2,
    },
});

use fmi2::*;

// value references: x 0, der(x) 1, force 2, x_plus_force 3, a 4, fault 5
const X: u32 = 0;
const DER_X: u32 = 1;
const FORCE: u32 = 2;
const Y: u32 = 3;
const A: u32 = 4;
const FAULT: u32 = 5;

/// The messages one instance logged, reached through its environment pointer.
type Messages = Mutex<Vec<(c_int, String)>>;

unsafe extern "C" fn collect(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    _category: *const c_char,
    message: *const c_char,
) {
    let messages = unsafe { &*(env as *const Messages) };
    let text = unsafe { CStr::from_ptr(message) }
        .to_string_lossy()
        .into_owned();
    messages.lock().unwrap().push((status, text));
}

/// An instance of `fmu_type` whose messages go to `messages`.
fn instantiate(fmu_type: c_int, messages: &Messages, guid: &CStr) -> *mut c_void {
    // The logger is declared variadic in C; FMPy's (ctypes) is not either, and with no
    // variadic arguments passed the two calls agree on every platform FMI names.
    let logger: Logger = unsafe { std::mem::transmute(collect as *const c_void) };
    let callbacks = CallbackFunctions {
        logger: Some(logger),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: messages as *const Messages as *mut c_void,
    };
    unsafe {
        fmi2Instantiate(
            c"test".as_ptr(),
            fmu_type,
            guid.as_ptr(),
            c"".as_ptr(),
            &callbacks,
            0,
            0,
        )
    }
}

fn last(messages: &Messages) -> String {
    messages
        .lock()
        .unwrap()
        .last()
        .map(|m| m.1.clone())
        .unwrap_or_default()
}

fn set(c: *mut c_void, vr: u32, value: f64) -> Status {
    unsafe { fmi2SetReal(c, &vr, 1, &value) }
}

fn get(c: *mut c_void, vr: u32) -> Result<f64, Status> {
    let mut v = f64::NAN;
    match unsafe { fmi2GetReal(c, &vr, 1, &mut v) } {
        Status::Ok => Ok(v),
        s => Err(s),
    }
}

#[test]
fn model_exchange_runs_through_its_states_and_computes_the_closed_form() {
    let log = Messages::default();
    let c = instantiate(0, &log, c"{forced}");
    assert!(!c.is_null(), "{}", last(&log));
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Status::Ok);
        assert_eq!(set(c, A, 3.0), Status::Ok);
        assert_eq!(set(c, X, 0.5), Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        assert_eq!(set(c, FORCE, 1.25), Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(c), Status::Ok);
        let mut info = EventInfo::default();
        assert_eq!(fmi2NewDiscreteStates(c, &mut info), Status::Ok);
        assert_eq!(
            (
                info.new_discrete_states_needed,
                info.next_event_time_defined
            ),
            (0, 0)
        );
        assert_eq!(fmi2EnterContinuousTimeMode(c), Status::Ok);
        assert_eq!(fmi2SetTime(c, 0.7), Status::Ok);
        let x = [0.2];
        assert_eq!(fmi2SetContinuousStates(c, x.as_ptr(), 1), Status::Ok);
        let mut xdot = [0.0];
        assert_eq!(fmi2GetDerivatives(c, xdot.as_mut_ptr(), 1), Status::Ok);
        assert_eq!(xdot[0], -3.0 * 0.2 + 1.25);
        assert_eq!(get(c, DER_X), Ok(-3.0 * 0.2 + 1.25));
        assert_eq!(get(c, Y), Ok(0.2 + 1.25));
        assert_eq!(get(c, A), Ok(3.0));
        // an input may change in continuous-time mode, a parameter may not
        assert_eq!(set(c, FORCE, 0.0), Status::Ok);
        assert_eq!(get(c, DER_X), Ok(-3.0 * 0.2 + 0.0));
        assert_eq!(fmi2Terminate(c), Status::Ok);
        fmi2FreeInstance(c);
    }
    assert!(log.lock().unwrap().is_empty(), "{:?}", log.lock().unwrap());
}

#[test]
fn co_simulation_steps_reproduce_the_exponential_approach() {
    let log = Messages::default();
    let c = instantiate(1, &log, c"{forced}");
    let (a, force, x0) = (2.0, 0.8, 1.0);
    unsafe {
        assert_eq!(set(c, X, x0), Status::Ok);
        assert_eq!(set(c, FORCE, force), Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(c), Status::Ok);
        let h = 0.1;
        for k in 0..20 {
            assert_eq!(
                fmi2DoStep(c, k as f64 * h, h, 1),
                Status::Ok,
                "{}",
                last(&log)
            );
            let t = (k + 1) as f64 * h;
            let exact = force / a + (x0 - force / a) * (-a * t).exp();
            let x = get(c, X).unwrap();
            assert!((x - exact).abs() < 1e-9, "t = {t}: {x} vs {exact}");
        }
        let mut t = 0.0;
        assert_eq!(fmi2GetRealStatus(c, 2, &mut t), Status::Ok);
        assert!((t - 2.0).abs() < 1e-12);
        // a step from a time the instance is not at
        assert_eq!(fmi2DoStep(c, 5.0, 0.1, 1), Status::Error);
        assert!(
            last(&log).contains("is not the instance's time"),
            "{}",
            last(&log)
        );
        // a step whose integration fails: the runtime's message, the state kept
        assert_eq!(fmi2Reset(c), Status::Ok);
        assert_eq!(set(c, FAULT, 2.0), Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(c), Status::Ok);
        assert_eq!(fmi2DoStep(c, 0.0, 0.01, 1), Status::Ok, "{}", last(&log));
        let before = get(c, X).unwrap();
        assert_eq!(fmi2DoStep(c, 0.01, 0.1, 1), Status::Error);
        let message = last(&log);
        assert!(
            message.contains("fmi2DoStep from t = 0.01 s over 0.1 s failed"),
            "{message}"
        );
        assert!(message.contains("became NaN"), "{message}");
        assert_eq!(get(c, X), Ok(before));
        fmi2FreeInstance(c);
    }
}

#[test]
fn bad_calls_return_an_error_with_a_message_and_the_error_state_until_reset() {
    let log = Messages::default();
    unsafe {
        assert!(instantiate(0, &log, c"{other}").is_null());
        assert!(last(&log).contains("GUID"), "{}", last(&log));
        assert!(instantiate(2, &log, c"{forced}").is_null());
        assert!(last(&log).contains("fmuType 2"));
        assert_eq!(
            fmi2GetReal(std::ptr::null_mut(), &X, 1, &mut 0.0),
            Status::Error
        );
        assert_eq!(
            fmi2EnterInitializationMode(std::ptr::null_mut()),
            Status::Error
        );

        let c = instantiate(0, &log, c"{forced}");
        let expect = |status: Status, needle: &str| {
            assert_eq!(status, Status::Error);
            let message = last(&log);
            assert!(message.contains(needle), "`{message}` lacks `{needle}`");
            // in the error state everything but getters, reset and free is refused
            assert_eq!(fmi2EnterInitializationMode(c), Status::Error);
            assert!(last(&log).contains("call fmi2Reset"), "{}", last(&log));
            assert_eq!(fmi2Reset(c), Status::Ok);
        };
        expect(
            fmi2GetReal(c, &X, 1, &mut 0.0),
            "not allowed in the instantiated state",
        );
        expect(set(c, 77, 1.0), "unknown value reference 77");
        expect(fmi2SetReal(c, std::ptr::null(), 1, &1.0), "null pointer");
        expect(set(c, DER_X, 1.0), "cannot be set");
        expect(set(c, X, f64::NAN), "give a finite number");
        expect(fmi2DoStep(c, 0.0, 0.1, 1), "is a Co-Simulation function");
        expect(fmi2SetTime(c, 1.0), "not allowed in the instantiated state");
        let mut state = std::ptr::null_mut();
        expect(fmi2GetFMUstate(c, &mut state), "not supported");
        expect(fmi2GetInteger(c, &X, 1, &mut 0), "no Integer variables");
        assert_eq!(set(c, A, -1.0), Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        expect(fmi2ExitInitializationMode(c), "a decay rate must be > 0");
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        let mut xdot = [0.0; 2];
        expect(
            fmi2GetDerivatives(c, xdot.as_mut_ptr(), 2),
            "the model has 1 continuous states",
        );
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        let (known, unknown, mut out) = ([X], [DER_X], [0.0]);
        expect(
            fmi2GetDirectionalDerivative(
                c,
                unknown.as_ptr(),
                1,
                known.as_ptr(),
                1,
                [1.0].as_ptr(),
                out.as_mut_ptr(),
            ),
            "no exact Jacobian",
        );
        // a panic in the model is caught at the boundary and reported
        assert_eq!(set(c, FAULT, 1.0), Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        expect(fmi2ExitInitializationMode(c), "rhs panicked on purpose");
        fmi2FreeInstance(c);
        fmi2FreeInstance(std::ptr::null_mut());
    }
}
