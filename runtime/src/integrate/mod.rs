//! The integrators: fixed-step classical RK4 ([`Rk4`]) and adaptive Dormand–Prince 5(4) with
//! dense output ([`Dopri5`]), both stepping a [`Model`](crate::Model) closed by an input function.

pub mod dopri5;
pub mod rk4;
mod system;

pub use dopri5::{Dopri5, Dopri5Options, Dopri5Stats};
pub use rk4::Rk4;
pub use system::{InputFn, zero_input};
pub(crate) use system::{check_inputs, check_state_length};
