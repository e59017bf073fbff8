//! [`ClosedLoopEvents`]: the events of a hybrid model inside a continuous loop
//! ([`StateFeedback`]), evaluated at the loop's input `u = u₀(t) + K x`.

use std::cell::RefCell;

use gimbalgen_runtime::{Direction, Events, Model, Response, StateFeedback};

/// The [`Events`] of the model a [`StateFeedback`] closes its loop around (a
/// [`StickSlip`](super::StickSlip), say), for running the closed loop with
/// [`simulate_events`](gimbalgen_runtime::simulate_events).
pub struct ClosedLoopEvents<'l, 'a, M: Model + Events + ?Sized> {
    plant: &'l StateFeedback<'a, M>,
    u: RefCell<Vec<f64>>,
}

impl<'l, 'a, M: Model + Events + ?Sized> ClosedLoopEvents<'l, 'a, M> {
    /// The events of `plant`'s wrapped model.
    pub fn new(plant: &'l StateFeedback<'a, M>) -> Self {
        Self {
            u: RefCell::new(vec![0.0; plant.model().n_inputs()]),
            plant,
        }
    }

    /// Runs `f` with the wrapped model and the loop's input at `(t, x)`.
    fn with<R>(&self, t: f64, x: &[f64], f: impl FnOnce(&M, &[f64]) -> R) -> R {
        let mut u = self.u.borrow_mut();
        self.plant.inputs(t, x, &mut u);
        f(self.plant.model(), &u)
    }
}

impl<M: Model + Events + ?Sized> Events for ClosedLoopEvents<'_, '_, M> {
    fn n_events(&self) -> usize {
        self.plant.model().n_events()
    }
    fn direction(&self, i: usize) -> Direction {
        self.plant.model().direction(i)
    }
    fn event_name(&self, i: usize) -> String {
        self.plant.model().event_name(i)
    }
    fn values(&self, t: f64, x: &[f64], _: &[f64], g: &mut [f64]) {
        self.with(t, x, |m, u| m.values(t, x, u, g));
    }
    fn start(&self, t: f64, x: &mut [f64], _: &[f64]) {
        let mut u = vec![0.0; self.plant.model().n_inputs()];
        self.plant.inputs(t, x, &mut u);
        self.plant.model().start(t, x, &u);
    }
    fn handle(&self, fired: &[usize], t: f64, x: &mut [f64], _: &[f64]) -> Response {
        let mut u = vec![0.0; self.plant.model().n_inputs()];
        self.plant.inputs(t, x, &mut u);
        self.plant.model().handle(fired, t, x, &u)
    }
}
