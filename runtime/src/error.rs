//! The errors of the runtime: [`SimError`] for integration and simulation, with the stiff
//! integrator's [`StiffFailure`], and [`invalid_option`], which option checks (here and in the
//! crates built on this one) fail with.

/// Why an integration or a simulation stopped or could not start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A state, a derivative or an input stopped being a finite number.
    ///
    /// `name` is the state's name for a state (`theta`), `d/dt <state>` for a derivative
    /// (`d/dt theta`), `input <input>` for an input the input function wrote (`input tau`),
    /// and `output <output>` for an output (`output tip_height`).
    #[error("{}", non_finite_message(name, *time, *value))]
    NonFinite {
        /// Time of the offending evaluation (s).
        time: f64,
        /// Which quantity: `theta`, `d/dt theta`, `input tau` or `output tip_height`.
        name: String,
        /// The offending value (NaN or ±inf).
        value: f64,
    },
    /// An option or argument is out of its range.
    #[error("invalid option `{option}` = {value}: {reason}")]
    InvalidOption {
        /// The option's name, e.g. `rtol` or `t_end`.
        option: &'static str,
        /// The value given, as text.
        value: String,
        /// What the option must be.
        reason: String,
    },
    /// The initial state does not have one entry per state of the model.
    #[error(
        "the initial state has {got} entries but model `{model}` has {expected} states \
         ({names}); give one value per state"
    )]
    StateLength {
        /// Model name.
        model: String,
        /// Number of states the model has.
        expected: usize,
        /// Number of entries given.
        got: usize,
        /// The model's state names, comma separated.
        names: String,
    },
    /// The adaptive integrator used its whole budget of steps before reaching the end time.
    #[error(
        "the integrator took its maximum of {max_steps} steps and stopped at t = {time} s; \
         loosen rtol/atol, shorten the run or raise max_steps (the model may be stiff)"
    )]
    TooManySteps {
        /// The step budget.
        max_steps: usize,
        /// Time reached.
        time: f64,
    },
    /// The run took longer than its budget of wall-clock time.
    #[error(
        "the run took longer than max_wall_s = {max_wall_s} s of wall-clock time and stopped at \
         t = {time} s; raise max_wall_s, loosen rtol/atol or shorten the run"
    )]
    OverTime {
        /// The budget (s).
        max_wall_s: f64,
        /// Time reached (s).
        time: f64,
    },
    /// The adaptive step size fell below what floating point can resolve at this time.
    #[error(
        "the step size fell to {step:e} s at t = {time} s, below the resolution of the time \
         axis; the solution may be singular there, or the tolerances are too tight"
    )]
    StepSizeTooSmall {
        /// Time reached.
        time: f64,
        /// The step size that was too small.
        step: f64,
    },
    /// A stepper was asked to step past the end time it was created with.
    #[error("the integrator already reached its end time t = {t_end} s; create a new one to go on")]
    Finished {
        /// The end time.
        t_end: f64,
    },
    /// Dense output was asked for a time outside the last step.
    #[error(
        "cannot interpolate at t = {time} s: the last step covers [{step_start}, {step_end}] s"
    )]
    OutsideLastStep {
        /// The requested time.
        time: f64,
        /// Start of the last step.
        step_start: f64,
        /// End of the last step.
        step_end: f64,
    },
    /// A buffer passed in has the wrong length.
    #[error("`{what}` has {got} entries but needs {expected}")]
    BufferLength {
        /// The buffer's role, e.g. `out`.
        what: &'static str,
        /// Needed length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// A trajectory was paired with a model of other sizes.
    #[error(
        "the trajectory of {trajectory} does not fit model {model}; use the model it came from"
    )]
    ModelMismatch {
        /// The trajectory's model and sizes.
        trajectory: String,
        /// The given model and sizes.
        model: String,
    },
    /// The stiff (Rosenbrock) integrator cannot take a step from this time and state.
    #[error(
        "the Rosenbrock integrator cannot step on from t = {time} s (last step tried {step:e} s): \
         {reason}; the state there: {state}"
    )]
    StiffStepFailed {
        /// Time reached (s).
        time: f64,
        /// The last step size tried (s).
        step: f64,
        /// Why.
        reason: StiffFailure,
        /// The state at `time`, as `name = value` pairs.
        state: String,
    },
}

/// Why the stiff integrator stopped (the reason of [`SimError::StiffStepFailed`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StiffFailure {
    /// The iteration matrix `I/(hγ) − J` had no usable pivot (zero, or only rounding error
    /// of its row) for several step sizes in a row, halving the step each time.
    #[error(
        "the iteration matrix I/(h·gamma) - J stayed singular (no pivot in the column of \
         `{column}`) for {attempts} step sizes in a row, halving the step each time; the \
         Jacobian is degenerate or huge there: check the model's parameters and its jacobian"
    )]
    SingularMatrix {
        /// The state whose column had no pivot.
        column: String,
        /// How many step sizes were tried.
        attempts: usize,
    },
    /// An entry of `∂f/∂x` (or of `∂f/∂t`) is not finite.
    #[error(
        "the Jacobian entry d(d/dt {row})/d{column} is {value}; check the model's jacobian \
         (or its right-hand side near this state)"
    )]
    NonFiniteJacobian {
        /// The state whose derivative is differentiated.
        row: String,
        /// The state differentiated by, or `t`.
        column: String,
        /// The entry.
        value: f64,
    },
    /// The step size fell below what the time axis can resolve.
    #[error(
        "the step size fell below the resolution of the time axis; the solution may be \
         singular there, or the tolerances too tight"
    )]
    StepSizeTooSmall,
    /// The step budget is used up.
    #[error(
        "the budget of {max_steps} step attempts is used up; loosen rtol/atol, shorten the run \
         or raise max_steps"
    )]
    TooManySteps {
        /// The budget.
        max_steps: usize,
    },
}

/// The message of [`SimError::NonFinite`], worded for the kind of quantity.
fn non_finite_message(name: &str, time: f64, value: f64) -> String {
    if let Some(input) = name.strip_prefix("input ") {
        format!("input `{input}` became {value} at t = {time} s; check the input function")
    } else if let Some(output) = name.strip_prefix("output ") {
        format!("output `{output}` became {value} at t = {time} s; check its formula")
    } else {
        let kind = ["state", "derivative"][usize::from(name.starts_with("d/dt "))];
        format!(
            "{kind} `{name}` became {value} at t = {time} s; check the spec's parameters and the step size"
        )
    }
}

/// `Err(SimError::InvalidOption)` for `option` = `value`, which must be as `reason` says.
pub fn invalid_option<T>(
    option: &'static str,
    value: f64,
    reason: impl Into<String>,
) -> Result<T, SimError> {
    Err(SimError::InvalidOption {
        option,
        value: value.to_string(),
        reason: reason.into(),
    })
}
