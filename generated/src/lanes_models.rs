//! [`LANES_MODELS`]: which shipped models have the batched right-hand side (read by `build.rs`
//! too, which generates them so).

/// The shipped models generated with the batched right-hand side `rhs_lanes` (and
/// `Family::instantiate_lanes`): the balloon, whose Monte Carlo
/// (`scenarios/balloon_step_monte_carlo.json`) runs its draws in lanes, and its Dahl-friction
/// variant. The others' ensembles run lane by lane: `rhs_lanes` would double their compile
/// time, which every change of their spec pays again.
pub const LANES_MODELS: &[&str] = &["balloon_pointing", "balloon_pointing_dahl"];
