//! [`simulate`]: runs a model from an initial state over a time span with a chosen integrator
//! ([`Method`]) and samples the result into a [`Trajectory`].

use crate::error::{SimError, invalid_option};
use crate::integrate::{
    AdaptiveOptions, Dopri5, Dopri5Settings, InputFn, MethodSettings, Rk4, Rosenbrock,
    RosenbrockSettings, Stepper, check_inputs, check_start_time, check_state_length,
};
use crate::model::Model;
use crate::sample_grid::SampleGrid;
use crate::trajectory::Trajectory;

/// Most samples a trajectory may hold, to turn a mistyped interval into an error, not an
/// exhausted memory.
const MAX_SAMPLES: f64 = 1e8;

/// The integration method and its settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Classical RK4 with a fixed step (s).
    Rk4 {
        /// The step (s), > 0.
        step: f64,
    },
    /// Adaptive Dormand–Prince 5(4) with Hairer's error control (see
    /// [`Dopri5Options`](crate::Dopri5Options) for the other settings, which take their defaults here).
    Dopri5 {
        /// Relative tolerance, > 0.
        rtol: f64,
        /// Absolute tolerance, > 0.
        atol: f64,
        /// Largest step (s), > 0; `f64::INFINITY` for no bound.
        max_step: f64,
    },
    /// The linearly implicit Rosenbrock method RODAS, order 4(3), L-stable, for stiff models,
    /// with the model's exact Jacobian when it has one (see [`RosenbrockOptions`](crate::RosenbrockOptions) for the
    /// other settings, which take their defaults here).
    Rosenbrock {
        /// Relative tolerance, > 0.
        rtol: f64,
        /// Absolute tolerance, > 0.
        atol: f64,
        /// Largest step (s), > 0; `f64::INFINITY` for no bound.
        max_step: f64,
    },
}

impl Method {
    /// RK4 with this step.
    pub fn rk4(step: f64) -> Self {
        Self::Rk4 { step }
    }

    /// Dormand–Prince 5(4) with these tolerances and no step bound.
    pub fn dopri5(rtol: f64, atol: f64) -> Self {
        Self::Dopri5 {
            rtol,
            atol,
            max_step: f64::INFINITY,
        }
    }

    /// Rosenbrock (RODAS) with these tolerances and no step bound.
    pub fn rosenbrock(rtol: f64, atol: f64) -> Self {
        Self::Rosenbrock {
            rtol,
            atol,
            max_step: f64::INFINITY,
        }
    }

    /// This method's stepper for `model` at `(t0, x0)`, driven by `input`, that stops at
    /// `t_stop`. The adaptive methods try `initial_step` first when it is given (and choose
    /// their first step otherwise); RK4 takes its fixed step.
    ///
    /// Fails as the stepper's constructor does.
    pub fn stepper<'a, M: Model + ?Sized>(
        &self,
        model: &'a M,
        t0: f64,
        x0: &[f64],
        input: &'a InputFn<'a>,
        t_stop: f64,
        initial_step: Option<f64>,
    ) -> Result<Box<dyn Stepper + 'a>, SimError> {
        Ok(match *self {
            Self::Rk4 { step } => {
                let mut rk4 = Rk4::new(model, t0, x0, input, step)?;
                rk4.set_stop_time(t_stop)?;
                Box::new(rk4)
            }
            Self::Dopri5 {
                rtol,
                atol,
                max_step,
            } => {
                let opts = adaptive_options(rtol, atol, max_step, t_stop, initial_step);
                Box::new(Dopri5::new(model, t0, x0, input, &opts)?)
            }
            Self::Rosenbrock {
                rtol,
                atol,
                max_step,
            } => {
                let opts = adaptive_options(rtol, atol, max_step, t_stop, initial_step);
                Box::new(Rosenbrock::new(model, t0, x0, input, &opts)?)
            }
        })
    }
}

/// A method's defaults with these tolerances, largest step, end time and first step.
fn adaptive_options<S: MethodSettings>(
    rtol: f64,
    atol: f64,
    max_step: f64,
    t_end: f64,
    initial_step: Option<f64>,
) -> AdaptiveOptions<S> {
    AdaptiveOptions {
        initial_step,
        ..AdaptiveOptions::new(rtol, atol)
            .with_max_step(max_step)
            .with_t_end(t_end)
    }
}

impl Default for Method {
    /// Dormand–Prince 5(4) with rtol 1e-8, atol 1e-10.
    fn default() -> Self {
        Self::dopri5(1e-8, 1e-10)
    }
}

/// The time span, method and sampling of a simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Start time (s).
    pub t0: f64,
    /// End time (s), ≥ `t0`.
    pub t_end: f64,
    /// The integrator.
    pub method: Method,
    /// Sample every this many seconds from `t0` (and at `t_end`); `None` samples every step.
    ///
    /// Dopri5 and Rosenbrock sample through their dense output; RK4 shortens its step so that a whole number
    /// of steps fits each interval, and samples at the interval ends.
    pub output_interval: Option<f64>,
}

impl Default for SimOptions {
    /// 0 to 10 s with the default [`Method`], sampled every step.
    fn default() -> Self {
        Self {
            t0: 0.0,
            t_end: 10.0,
            method: Method::default(),
            output_interval: None,
        }
    }
}

impl SimOptions {
    /// From `t0` to `t_end` with `method`, sampled every step.
    pub fn new(t0: f64, t_end: f64, method: Method) -> Self {
        Self {
            t0,
            t_end,
            method,
            output_interval: None,
        }
    }

    /// Sampled every `dt` seconds instead.
    pub fn with_output_interval(self, dt: f64) -> Self {
        Self {
            output_interval: Some(dt),
            ..self
        }
    }

    /// Fails with [`SimError::InvalidOption`] naming the first option out of range.
    pub fn validate(&self) -> Result<(), SimError> {
        check_start_time(self.t0)?;
        if !(self.t_end.is_finite() && self.t_end >= self.t0) {
            return invalid_option(
                "t_end",
                self.t_end,
                format!(
                    "the end time must be finite and not before t0 = {} s",
                    self.t0
                ),
            );
        }
        let span = self.t_end - self.t0;
        if let Some(dt) = self.output_interval {
            if !(dt.is_finite() && dt > 0.0) {
                return invalid_option(
                    "output_interval",
                    dt,
                    "must be a positive number of seconds",
                );
            }
            if SampleGrid::count(self.t0, dt, self.t_end) > MAX_SAMPLES {
                return invalid_option(
                    "output_interval",
                    dt,
                    format!(
                        "gives more than {MAX_SAMPLES:e} samples over {span} s; sample less often"
                    ),
                );
            }
        }
        match self.method {
            Method::Rk4 { step } => {
                if !(step.is_finite() && step > 0.0) {
                    return invalid_option(
                        "step",
                        step,
                        "the RK4 step must be a positive number of seconds",
                    );
                }
                if span / step > MAX_SAMPLES {
                    return invalid_option(
                        "step",
                        step,
                        format!(
                            "needs more than {MAX_SAMPLES:e} steps over {span} s; use a longer step or Dopri5"
                        ),
                    );
                }
                Ok(())
            }
            Method::Dopri5 {
                rtol,
                atol,
                max_step,
            } => adaptive_options::<Dopri5Settings>(rtol, atol, max_step, self.t_end, None)
                .validate(),
            Method::Rosenbrock {
                rtol,
                atol,
                max_step,
            } => adaptive_options::<RosenbrockSettings>(rtol, atol, max_step, self.t_end, None)
                .validate(),
        }
    }
}

/// Simulates `model` from `x0` over `opts.t0..=opts.t_end`.
///
/// `input` writes `u(t, x)` (one entry per model input); it is called at every right-hand-side
/// evaluation, so it may be a feedback law. The first sample is `(t0, x0)`, the last is at
/// `t_end`. Fails on invalid options, an `x0` of the wrong length, or a state, derivative or
/// input that stops being finite ([`SimError::NonFinite`] names which, and when).
pub fn simulate<M: Model + ?Sized>(
    model: &M,
    x0: &[f64],
    input: &InputFn<'_>,
    opts: &SimOptions,
) -> Result<Trajectory, SimError> {
    opts.validate()?;
    check_state_length(model, x0)?;
    let mut stepper = opts
        .method
        .stepper(model, opts.t0, x0, input, opts.t_end, None)?;
    let mut rec = Recorder::new(model, input);
    rec.record(opts.t0, x0)?;
    // RK4 lands on every sample (every step when there is no interval), with as many equal
    // steps as needed before it; the adaptive methods sample their dense output.
    let fixed_step = match opts.method {
        Method::Rk4 { step } => Some(step),
        _ => None,
    };
    let Some(dt) = opts.output_interval.or(fixed_step) else {
        while !stepper.is_finished() {
            stepper.step()?;
            rec.record(stepper.t(), stepper.x())?;
        }
        return Ok(rec.trajectory);
    };
    let grid = SampleGrid::new(opts.t0, dt, opts.t_end);
    let mut x = vec![0.0; x0.len()];
    let mut j = 1;
    while j < grid.len() {
        if fixed_step.is_some() {
            stepper.set_stop_time(grid.time(j))?;
        }
        stepper.step()?;
        while j < grid.len() && grid.time(j) <= stepper.t() {
            let t = grid.time(j);
            stepper.interpolate(t, &mut x)?;
            rec.record(t, &x)?;
            j += 1;
        }
    }
    Ok(rec.trajectory)
}

/// Builds the trajectory: evaluates the input and the outputs at each sample.
pub(crate) struct Recorder<'a, M: Model + ?Sized> {
    model: &'a M,
    input: &'a InputFn<'a>,
    u: Vec<f64>,
    y: Vec<f64>,
    pub(crate) trajectory: Trajectory,
}

impl<'a, M: Model + ?Sized> Recorder<'a, M> {
    pub(crate) fn new(model: &'a M, input: &'a InputFn<'a>) -> Self {
        Self {
            model,
            input,
            u: vec![0.0; model.n_inputs()],
            y: vec![0.0; model.n_outputs()],
            trajectory: Trajectory::new(model),
        }
    }

    pub(crate) fn record(&mut self, t: f64, x: &[f64]) -> Result<(), SimError> {
        (self.input)(t, x, &mut self.u);
        check_inputs(self.model, t, &self.u)?;
        self.model.outputs(t, x, &self.u, &mut self.y);
        self.trajectory.push(t, x, &self.u, &self.y);
        Ok(())
    }
}
