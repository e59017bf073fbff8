//! Hybrid elements: the mode logic of a spec's `stick_slip` friction ([`StickSlip`]) and
//! impact end stops ([`EndStops`]), as model adapters that are also the runtime's
//! [`Events`](gimbalgen_runtime::Events), so that any model with their internal inputs runs them
//! with [`simulate_events`](gimbalgen_runtime::simulate_events) and every integrator.
//!
//! Both hold coordinates at rest (a stuck bearing, a coordinate resting against a stop) by an
//! internal torque input that the generated right-hand side is affine in: one extra evaluation
//! per held coordinate gives how the held accelerations depend on the torques, and a small
//! linear solve the torques that keep them at zero.

mod closed_loop;
pub mod end_stops;
mod held;
pub mod stick_slip;

pub use closed_loop::ClosedLoopEvents;
pub use end_stops::{EndStops, Impact, Stop, StopTime, end_stop_coordinates};
pub(crate) use held::Held;
pub use stick_slip::{Mode, StickSlip, stick_slip_coordinates};
