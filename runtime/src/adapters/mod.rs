//! Model adapters: models built from other models.
//!
//! * [`LinearPlant`]: a model's linearization at an operating point, itself a model (with
//!   inputs that enter `A`, as the balloon report's vertical acceleration);
//! * [`StateFeedback`]: a continuous (analog) loop `u = u₀(t) + K x` closed around a model,
//!   itself a model without inputs whose Jacobian is the exact closed-loop `A + B K` (for the
//!   stiff integrator).

pub mod linear_plant;
pub mod state_feedback;

pub use linear_plant::{LinearPlant, LinearPlantError};
pub use state_feedback::{Feedforward, StateFeedback, no_feedforward};
