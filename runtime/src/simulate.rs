//! [`simulate`]: runs a model from an initial state over a time span with a chosen integrator
//! ([`Method`]) and samples the result into a [`Trajectory`]; [`simulate_into`] hands each
//! sample to a sink instead (a file writer), so a long run needs no memory for its samples.

use crate::error::{SimError, invalid_option};
use crate::integrate::{
    AdaptiveOptions, Dopri5, Dopri5Settings, InputFn, MethodSettings, Rk4, Rosenbrock,
    RosenbrockSettings, Stepper, check_inputs, check_outputs, check_start_time, check_state_length,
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
        self.budgeted_stepper(model, (t0, x0), input, t_stop, initial_step, None)
    }

    /// [`stepper`](Self::stepper) with a budget of `max_steps` step attempts for the adaptive
    /// methods (their default when `None`); RK4's steps are counted by its caller.
    pub fn budgeted_stepper<'a, M: Model + ?Sized>(
        &self,
        model: &'a M,
        (t0, x0): (f64, &[f64]),
        input: &'a InputFn<'a>,
        t_stop: f64,
        initial_step: Option<f64>,
        max_steps: Option<usize>,
    ) -> Result<Box<dyn Stepper + 'a>, SimError> {
        let limits = (t_stop, initial_step, max_steps);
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
                let opts = adaptive_options(rtol, atol, max_step, limits);
                Box::new(Dopri5::new(model, t0, x0, input, &opts)?)
            }
            Self::Rosenbrock {
                rtol,
                atol,
                max_step,
            } => {
                let opts = adaptive_options(rtol, atol, max_step, limits);
                Box::new(Rosenbrock::new(model, t0, x0, input, &opts)?)
            }
        })
    }
}

/// A method's defaults with these tolerances, largest step, end time, first step and step
/// budget (the method's default when `None`).
fn adaptive_options<S: MethodSettings>(
    rtol: f64,
    atol: f64,
    max_step: f64,
    (t_end, initial_step, max_steps): (f64, Option<f64>, Option<usize>),
) -> AdaptiveOptions<S> {
    let defaults = AdaptiveOptions::new(rtol, atol);
    AdaptiveOptions {
        initial_step,
        max_steps: max_steps.unwrap_or(defaults.max_steps),
        ..defaults.with_max_step(max_step).with_t_end(t_end)
    }
}

impl Default for Method {
    /// Dormand–Prince 5(4) with rtol 1e-8, atol 1e-10.
    fn default() -> Self {
        Self::dopri5(1e-8, 1e-10)
    }
}

/// The time span, method, sampling and step budget of a simulation.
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
    /// Most step attempts of the run ([`SimError::TooManySteps`] past them); `None`: the
    /// adaptive method's default budget, and no limit for RK4.
    pub max_steps: Option<usize>,
}

impl Default for SimOptions {
    /// 0 to 10 s with the default [`Method`], sampled every step, the method's step budget.
    fn default() -> Self {
        Self::new(0.0, 10.0, Method::default())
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
            max_steps: None,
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
            } => adaptive_options::<Dopri5Settings>(
                rtol,
                atol,
                max_step,
                (self.t_end, None, self.max_steps),
            )
            .validate(),
            Method::Rosenbrock {
                rtol,
                atol,
                max_step,
            } => adaptive_options::<RosenbrockSettings>(
                rtol,
                atol,
                max_step,
                (self.t_end, None, self.max_steps),
            )
            .validate(),
        }
    }
}

/// Simulates `model` from `x0` over `opts.t0..=opts.t_end`.
///
/// `input` writes `u(t, x)` (one entry per model input); it is called at every right-hand-side
/// evaluation, so it may be a feedback law. The first sample is `(t0, x0)`, the last is at
/// `t_end`. Fails on invalid options, an `x0` of the wrong length, a used-up step budget, or a
/// state, derivative, input or output that stops being finite ([`SimError::NonFinite`] names
/// which, and when).
pub fn simulate<M: Model + ?Sized>(
    model: &M,
    x0: &[f64],
    input: &InputFn<'_>,
    opts: &SimOptions,
) -> Result<Trajectory, SimError> {
    let mut trajectory = Trajectory::new(model);
    simulate_into(model, x0, input, opts, |t, x, u, y| {
        trajectory.push(t, x, u, y);
        Ok::<_, SimError>(())
    })?;
    Ok(trajectory)
}

/// [`simulate`], handing each sample `(t, x, u, y)` to `sink` as it is computed instead of
/// keeping it; the run stops at the first error of `sink`. After a failure `sink` has had
/// every sample before it.
pub fn simulate_into<M, E, F>(
    model: &M,
    x0: &[f64],
    input: &InputFn<'_>,
    opts: &SimOptions,
    mut sink: F,
) -> Result<(), E>
where
    M: Model + ?Sized,
    E: From<SimError>,
    F: FnMut(f64, &[f64], &[f64], &[f64]) -> Result<(), E>,
{
    opts.validate()?;
    check_state_length(model, x0)?;
    let mut stepper = opts.method.budgeted_stepper(
        model,
        (opts.t0, x0),
        input,
        opts.t_end,
        None,
        opts.max_steps,
    )?;
    // Each sample's input and outputs, checked, go to the sink.
    let (mut u, mut y) = (vec![0.0; model.n_inputs()], vec![0.0; model.n_outputs()]);
    let mut record = |t: f64, x: &[f64]| -> Result<(), E> {
        input(t, x, &mut u);
        check_inputs(model, t, &u)?;
        model.outputs(t, x, &u, &mut y);
        check_outputs(model, t, &y)?;
        sink(t, x, &u, &y)
    };
    record(opts.t0, x0)?;
    // RK4 lands on every sample (every step when there is no interval), with as many equal
    // steps as needed before it; the adaptive methods sample their dense output.
    let fixed_step = match opts.method {
        Method::Rk4 { step } => Some(step),
        _ => None,
    };
    // RK4 counts its steps here; the adaptive steppers count their attempts themselves.
    let step = |stepper: &mut Box<dyn Stepper + '_>| match opts.max_steps {
        Some(max_steps) if stepper.stats().accepted >= max_steps => Err(SimError::TooManySteps {
            max_steps,
            time: stepper.t(),
        }),
        _ => stepper.step(),
    };
    let Some(dt) = opts.output_interval.or(fixed_step) else {
        while !stepper.is_finished() {
            step(&mut stepper)?;
            record(stepper.t(), stepper.x())?;
        }
        return Ok(());
    };
    let grid = SampleGrid::new(opts.t0, dt, opts.t_end);
    let mut x = vec![0.0; x0.len()];
    let mut j = 1;
    while j < grid.len() {
        if fixed_step.is_some() {
            stepper.set_stop_time(grid.time(j))?;
        }
        step(&mut stepper)?;
        while j < grid.len() && grid.time(j) <= stepper.t() {
            let t = grid.time(j);
            stepper.interpolate(t, &mut x)?;
            record(t, &x)?;
            j += 1;
        }
    }
    Ok(())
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
        check_outputs(self.model, t, &self.y)?;
        self.trajectory.push(t, x, &self.u, &self.y);
        Ok(())
    }
}
