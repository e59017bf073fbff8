//! A scenario plant's hybrid element ([`Hybrid`]): which adapter of [`crate::hybrid`] runs it
//! — exact stick–slip friction ([`StickSlip`]) or impact end stops ([`EndStops`]) — built
//! around each run's plant, whose internal inputs it drives and hides.

use super::error::{ScenarioError, invalid};
use crate::hybrid::{EndStops, StickSlip, StopTime, end_stop_coordinates, stick_slip_coordinates};
use gimbalgen_runtime::{Events, Model, SimError};

/// A rebound slower than this (rad/s) comes to rest at an end stop, as in
/// [`simulate_hybrid`](crate::hybrid::simulate_hybrid).
const REST_RATE: f64 = 1e-9;

/// The kind of hybrid element a scenario's plant has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Hybrid {
    /// Stick–slip friction, run by [`StickSlip`].
    StickSlip,
    /// Impact end stops, run by [`EndStops`].
    EndStops,
}

impl Hybrid {
    /// The hybrid element of `model` (the scenario's `name`), if it has one; fails for a model
    /// with both kinds, which no adapter runs together yet.
    pub(super) fn of(model: &dyn Model, name: &str) -> Result<Option<Self>, ScenarioError> {
        let friction = !stick_slip_coordinates(model).is_empty();
        let stops = !end_stop_coordinates(model).is_empty();
        match (friction, stops) {
            (false, false) => Ok(None),
            (true, false) => Ok(Some(Self::StickSlip)),
            (false, true) => Ok(Some(Self::EndStops)),
            (true, true) => Err(invalid(
                "model",
                format!(
                    "`{name}` has both stick–slip friction and impact end stops, which are not \
                     run together yet; give the end stops a stiffness (the contact model) instead"
                ),
            )),
        }
    }

    /// What the element is, for messages.
    pub(super) fn element(self) -> &'static str {
        match self {
            Self::StickSlip => "stick–slip friction",
            Self::EndStops => "impact end stops",
        }
    }

    /// The coordinates of `model` with the element, comma-separated.
    pub(super) fn coordinates(self, model: &dyn Model) -> String {
        match self {
            Self::StickSlip => stick_slip_coordinates(model),
            Self::EndStops => end_stop_coordinates(model),
        }
        .join(", ")
    }

    /// Runs `f` with the adapter around `model`, as the plant and as its events, and with
    /// the time each coordinate has spent at its end stops up to a time (none for friction).
    pub(super) fn with<R>(
        self,
        model: &dyn Model,
        f: impl FnOnce(&dyn Model, &dyn Events, &dyn Fn(f64) -> Vec<StopTime>) -> R,
    ) -> Result<R, SimError> {
        Ok(match self {
            Self::StickSlip => {
                let h = StickSlip::new(model)?;
                f(&h, &h, &|_| Vec::new())
            }
            Self::EndStops => {
                let h = EndStops::new(model, REST_RATE)?;
                f(&h, &h, &|t| h.time_at_stops(t))
            }
        })
    }
}
