//! [`Prepared::run_lockstep`]: runs of a prepared scenario on plants of other parameters,
//! [`LANES`] at a time in lockstep ([`crate::lockstep`]) where that applies, each with the
//! result [`Prepared::run`] gives it.

use super::super::error::{ScenarioError, plant_error};
use super::super::format::PlantKind;
use super::{Prepared, ScenarioRun};
use crate::control::Controller;
use crate::lockstep::simulate_sampled_lanes;
use crate::sampled::IntervalMethod;
use gimbalgen_runtime::{LANES, Model};

impl Prepared<'_> {
    /// Whether [`run_lockstep`](Self::run_lockstep) can run its runs in lockstep: a nonlinear
    /// plant without a hybrid element, carried between samples by the sample-aligned RK4
    /// steps (which locate no events), without a wall-clock budget (which a run keeps alone:
    /// in lockstep its clock would also count the other lanes' work). The plant factory must
    /// also evaluate its right-hand sides in lanes
    /// ([`PlantFactory::nonlinear_lanes`](crate::PlantFactory::nonlinear_lanes)).
    pub fn runs_in_lockstep(&self) -> bool {
        self.kind == PlantKind::Nonlinear
            && self.hybrid.is_none()
            && self.stop_when.is_none()
            && self.options.budget.max_wall_s.is_none()
            && matches!(self.options.method, IntervalMethod::Rk4Aligned { .. })
    }

    /// [`run`](Self::run) (without progress) on the plant of each of `plant_params`, in
    /// order: groups of [`LANES`] in lockstep when [`runs_in_lockstep`](Self::runs_in_lockstep)
    /// and the factory has lanes (a short group's spare lanes repeat a member, whose results
    /// are dropped), else one after another. A run's result does not depend on its group.
    pub fn run_lockstep(&self, plant_params: &[&[f64]]) -> Vec<Result<ScenarioRun, ScenarioError>> {
        plant_params
            .chunks(LANES)
            .flat_map(|group| self.run_group(group))
            .collect()
    }

    /// The runs of up to [`LANES`] parameter sets.
    fn run_group(&self, group: &[&[f64]]) -> Vec<Result<ScenarioRun, ScenarioError>> {
        let one_by_one = || group.iter().map(|p| self.run(Some(p), None)).collect();
        if !self.runs_in_lockstep() {
            return one_by_one();
        }
        let defaults = self.factory.default_params();
        let models: Vec<_> = group
            .iter()
            .map(|p| {
                (self.factory.nonlinear(p))
                    .map_err(|e| plant_error(e, (&self.names.params, &defaults, p), ""))
            })
            .collect();
        // a lane whose member's values do not bind (or a spare lane) runs a copy of one that does
        let Some((first, first_params)) = models
            .iter()
            .zip(group)
            .find_map(|(m, p)| m.as_ref().ok().map(|m| (m.as_ref() as &dyn Model, *p)))
        else {
            return one_by_one();
        };
        let bound = |l: usize| models.get(l).and_then(|m| m.as_ref().ok());
        let params = std::array::from_fn(|l| bound(l).map_or(first_params, |_| group[l]));
        let Some(batched) = self.factory.nonlinear_lanes(params) else {
            return one_by_one();
        };
        let plants: [&dyn Model; LANES] =
            std::array::from_fn(|l| bound(l).map_or(first, |m| m.as_ref() as &dyn Model));
        let mut controllers: [Box<dyn Controller>; LANES] =
            std::array::from_fn(|_| self.controller.instance());
        let exogenous = |t: f64, _x: &[f64], u: &mut [f64]| self.exogenous(t, u);
        let runs = simulate_sampled_lanes(
            batched.as_ref(),
            plants,
            controllers
                .each_mut()
                .map(|c| c.as_mut() as &mut dyn Controller),
            &self.x0,
            &exogenous,
            &self.options,
        );
        models
            .into_iter()
            .zip(runs)
            .map(|(model, run)| {
                model?;
                self.finish(run?, Vec::new())
            })
            .collect()
    }
}
