//! The integrators: fixed-step classical RK4 ([`Rk4`]), adaptive Dormand–Prince 5(4) with
//! dense output ([`Dopri5`]), and for stiff models the linearly implicit Rosenbrock method
//! RODAS ([`Rosenbrock`]), all stepping a [`Model`](crate::Model) closed by an input function,
//! and all driven through one trait, [`Stepper`].

mod adaptive;
pub mod dopri5;
mod jacobian;
mod lu;
pub mod rk4;
pub mod rosenbrock;
mod stepper;
mod system;

pub use adaptive::{AdaptiveOptions, MethodSettings};
pub use dopri5::{Dopri5, Dopri5Options, Dopri5Settings};
pub use jacobian::JacobianSource;
pub use rk4::Rk4;
pub use rosenbrock::{Rosenbrock, RosenbrockOptions, RosenbrockSettings};
pub use stepper::{StepStats, Stepper};
pub use system::{InputFn, zero_input};
pub use system::{check_inputs, check_outputs, check_start_time, check_state_length};
