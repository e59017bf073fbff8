//! Ensembles: many runs of one model family — each member its own parameters, initial state
//! and constant inputs — integrated [`LANES`] at a time in lockstep by fixed-step classical
//! RK4 ([`simulate_ensemble`]), the right-hand side of a group of members evaluated in one
//! batched call ([`ModelLanes`], a generated module's `rhs_lanes`).
//!
//! Every member takes the steps [`gimbalgen_runtime::Rk4`] takes over the same span with the
//! same step (equal steps of at most `step`, ending on `t_end`) and does the same arithmetic,
//! so each member's states are those of its own scalar RK4 run. A family whose module has no
//! batched right-hand side is evaluated lane by lane through its scalar models. A member whose
//! state or derivative stops being finite fails alone ([`EnsembleRun::failure`]); the others
//! go on.

use gimbalgen_runtime::{LANES, Model, ModelFamily, ModelLanes, ParamError, SimError};
#[cfg(feature = "parallel")]
use rayon::prelude::*;

/// One member of an ensemble.
#[derive(Debug, Clone, PartialEq)]
pub struct EnsembleMember {
    /// Parameter values, in the family's order.
    pub params: Vec<f64>,
    /// Initial state.
    pub x0: Vec<f64>,
    /// Inputs, held constant over the run.
    pub u: Vec<f64>,
}

/// The span and step of an ensemble run, and what it records.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnsembleOptions {
    /// Start time (s).
    pub t0: f64,
    /// End time (s).
    pub t_end: f64,
    /// The longest RK4 step (s); the steps are equal and end on `t_end`.
    pub step: f64,
    /// Record the states every this many steps (and at the end); 0 records the start and the
    /// end only.
    pub record_every: usize,
}

/// One member's run.
#[derive(Debug, Clone, PartialEq)]
pub struct EnsembleRun {
    /// The recorded times, shared by every member (the start, every `record_every` steps, the
    /// end).
    pub t: Vec<f64>,
    /// The states at those times (up to the failure, if there is one).
    pub x: Vec<Vec<f64>>,
    /// Why the member stopped early: a state or derivative that is not finite.
    pub failure: Option<SimError>,
}

/// Why an ensemble cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnsembleError {
    /// A member's parameters do not bind.
    #[error("ensemble member {member}: {source}")]
    Params {
        /// The member (0-based).
        member: usize,
        /// Why.
        source: ParamError,
    },
    /// A member's initial state or inputs have the wrong length or a value that is not finite.
    #[error("ensemble member {member}: {what}")]
    Member {
        /// The member (0-based).
        member: usize,
        /// What is wrong.
        what: String,
    },
    /// The span or step is not a positive finite interval.
    #[error("ensemble options: {0}")]
    Options(String),
}

/// Runs every member of `members` of `family` by RK4 over `opts`' span, [`LANES`] members at
/// a time (in parallel with the feature `parallel`), and returns their runs in member order.
pub fn simulate_ensemble(
    family: &dyn ModelFamily,
    members: &[EnsembleMember],
    opts: &EnsembleOptions,
) -> Result<Vec<EnsembleRun>, EnsembleError> {
    let times = step_times(opts)?;
    let groups: Vec<Group> = members
        .chunks(LANES)
        .enumerate()
        .map(|(g, chunk)| Group::new(family, g * LANES, chunk))
        .collect::<Result<_, _>>()?;
    #[cfg(feature = "parallel")]
    let runs: Vec<Vec<EnsembleRun>> = groups
        .into_par_iter()
        .map(|g| g.run(&times, opts))
        .collect();
    #[cfg(not(feature = "parallel"))]
    let runs: Vec<Vec<EnsembleRun>> = groups.into_iter().map(|g| g.run(&times, opts)).collect();
    Ok(runs.into_iter().flatten().collect())
}

/// The end times of the steps from `t0` to `t_end`, as [`gimbalgen_runtime::Rk4`] takes
/// them: the fewest equal steps of at most `step`, the last ending on `t_end` exactly.
fn step_times(opts: &EnsembleOptions) -> Result<Vec<f64>, EnsembleError> {
    let EnsembleOptions {
        t0, t_end, step, ..
    } = *opts;
    if !(t0.is_finite() && t_end.is_finite() && t_end > t0 && step.is_finite() && step > 0.0) {
        return Err(EnsembleError::Options(format!(
            "need finite times t0 = {t0} < t_end = {t_end} and a positive step (got {step})"
        )));
    }
    let span = t_end - t0;
    let slack = 4.0 * f64::EPSILON * t_end.abs().max(t0.abs()) / step;
    let n = (span / step - slack.clamp(1e-9, 0.5)).ceil().max(1.0);
    if n > 1e9 {
        return Err(EnsembleError::Options(format!(
            "{n} steps of {step} s over {span} s is more than 10⁹"
        )));
    }
    let n = n as usize;
    Ok((1..=n)
        .map(|i| {
            if i == n {
                t_end
            } else {
                t0 + span * (i as f64 / n as f64)
            }
        })
        .collect())
}

/// Up to [`LANES`] members integrated together (a short last group repeats its last member in
/// the spare lanes, whose results are dropped).
struct Group {
    /// The members in this group (1 to `LANES`).
    len: usize,
    model: Box<dyn ModelLanes>,
    names: Vec<String>,
    x: Vec<[f64; LANES]>,
    u: Vec<[f64; LANES]>,
}

impl Group {
    fn new(
        family: &dyn ModelFamily,
        first: usize,
        chunk: &[EnsembleMember],
    ) -> Result<Group, EnsembleError> {
        let lane = |l: usize| &chunk[l.min(chunk.len() - 1)];
        let params = |l: usize| lane(l).params.as_slice();
        // Each member's parameters checked on its own, so an error names the member.
        let mut scalar: Vec<Box<dyn Model + Send + Sync>> = chunk
            .iter()
            .enumerate()
            .map(|(k, m)| {
                family
                    .instantiate(&m.params)
                    .map_err(|source| EnsembleError::Params {
                        member: first + k,
                        source,
                    })
            })
            .collect::<Result<_, _>>()?;
        let probe = &scalar[0];
        let (ns, ni) = (probe.n_states(), probe.n_inputs());
        for (k, m) in chunk.iter().enumerate() {
            let bad = |what: String| EnsembleError::Member {
                member: first + k,
                what,
            };
            if m.x0.len() != ns || m.u.len() != ni {
                return Err(bad(format!(
                    "{} states and {} inputs given, the model `{}` has {ns} and {ni}",
                    m.x0.len(),
                    m.u.len(),
                    probe.name()
                )));
            }
            if let Some(v) = m.x0.iter().chain(&m.u).find(|v| !v.is_finite()) {
                return Err(bad(format!(
                    "the initial state and inputs must be finite, not {v}"
                )));
            }
        }
        let names = (0..ns).map(|i| probe.state_name(i).to_string()).collect();
        let batched = family
            .instantiate_lanes(std::array::from_fn(params))
            .map_err(|source| EnsembleError::Params {
                member: first,
                source,
            })?;
        let model = match batched {
            Some(m) => m,
            None => {
                // the spare lanes repeat the last member
                while scalar.len() < LANES {
                    let last = chunk.len() - 1;
                    scalar.push(family.instantiate(&chunk[last].params).map_err(|source| {
                        EnsembleError::Params {
                            member: first + last,
                            source,
                        }
                    })?);
                }
                Box::new(ScalarLanes(scalar))
            }
        };
        Ok(Group {
            len: chunk.len(),
            model,
            names,
            x: (0..ns)
                .map(|i| std::array::from_fn(|l| lane(l).x0[i]))
                .collect(),
            u: (0..ni)
                .map(|i| std::array::from_fn(|l| lane(l).u[i]))
                .collect(),
        })
    }

    /// The group's runs, stepping to each of `times` in turn.
    fn run(mut self, times: &[f64], opts: &EnsembleOptions) -> Vec<EnsembleRun> {
        let ns = self.x.len();
        let zero = vec![[0.0; LANES]; ns];
        let (mut k1, mut k2, mut k3, mut k4, mut stage) =
            (zero.clone(), zero.clone(), zero.clone(), zero.clone(), zero);
        let column = |x: &[[f64; LANES]], l: usize| x.iter().map(|r| r[l]).collect::<Vec<_>>();
        let mut runs: Vec<EnsembleRun> = (0..self.len)
            .map(|l| EnsembleRun {
                t: vec![opts.t0],
                x: vec![column(&self.x, l)],
                failure: None,
            })
            .collect();
        let mut t = opts.t0;
        for (s, &t_next) in times.iter().enumerate() {
            let h = t_next - t;
            let half = 0.5 * h;
            let t_mid = t + half;
            let f = |x: &[[f64; LANES]], xdot: &mut [[f64; LANES]], t: f64| {
                self.model.rhs_lanes(t, x, &self.u, xdot);
            };
            f(&self.x, &mut k1, t);
            axpy(&mut stage, &self.x, half, &k1);
            f(&stage, &mut k2, t_mid);
            axpy(&mut stage, &self.x, half, &k2);
            f(&stage, &mut k3, t_mid);
            axpy(&mut stage, &self.x, h, &k3);
            f(&stage, &mut k4, t_next);
            let sixth = h / 6.0;
            for (((s, x), (a, b)), (c, d)) in stage
                .iter_mut()
                .zip(&self.x)
                .zip(k1.iter().zip(&k2))
                .zip(k3.iter().zip(&k4))
            {
                *s = std::array::from_fn(|l| x[l] + sixth * (a[l] + 2.0 * (b[l] + c[l]) + d[l]));
            }
            for (l, run) in runs.iter_mut().enumerate() {
                if run.failure.is_none() {
                    run.failure = self.non_finite(l, t, [&k1, &k2, &k3, &k4], t_next, &stage);
                }
            }
            std::mem::swap(&mut self.x, &mut stage);
            t = t_next;
            let last = s + 1 == times.len();
            if last || (opts.record_every > 0 && (s + 1) % opts.record_every == 0) {
                for (l, run) in runs.iter_mut().enumerate() {
                    run.t.push(t);
                    if run.failure.is_none() {
                        run.x.push(column(&self.x, l));
                    }
                }
            }
        }
        for run in &mut runs {
            run.t.truncate(run.x.len());
        }
        runs
    }

    /// Lane `l`'s first non-finite derivative of a step from `t` or state at `t_next`, as the
    /// scalar integrators name it.
    fn non_finite(
        &self,
        l: usize,
        t: f64,
        stages: [&[[f64; LANES]]; 4],
        t_next: f64,
        x: &[[f64; LANES]],
    ) -> Option<SimError> {
        for k in stages {
            if let Some(i) = (0..k.len()).find(|&i| !k[i][l].is_finite()) {
                return Some(SimError::NonFinite {
                    time: t,
                    name: format!("d/dt {}", self.names[i]),
                    value: k[i][l],
                });
            }
        }
        let i = (0..x.len()).find(|&i| !x[i][l].is_finite())?;
        Some(SimError::NonFinite {
            time: t_next,
            name: self.names[i].clone(),
            value: x[i][l],
        })
    }
}

/// `out = x + a * k`, lane by lane.
fn axpy(out: &mut [[f64; LANES]], x: &[[f64; LANES]], a: f64, k: &[[f64; LANES]]) {
    for ((o, xi), ki) in out.iter_mut().zip(x).zip(k) {
        *o = std::array::from_fn(|l| xi[l] + a * ki[l]);
    }
}

/// The lanes of a family without a batched right-hand side: one scalar model a lane.
struct ScalarLanes(Vec<Box<dyn Model + Send + Sync>>);

impl ModelLanes for ScalarLanes {
    fn rhs_lanes(&self, t: f64, x: &[[f64; LANES]], u: &[[f64; LANES]], xdot: &mut [[f64; LANES]]) {
        let (mut xs, mut us, mut d) = (vec![0.0; x.len()], vec![0.0; u.len()], vec![0.0; x.len()]);
        for (l, model) in self.0.iter().enumerate() {
            xs.iter_mut().zip(x).for_each(|(v, r)| *v = r[l]);
            us.iter_mut().zip(u).for_each(|(v, r)| *v = r[l]);
            model.rhs(t, &xs, &us, &mut d);
            xdot.iter_mut().zip(&d).for_each(|(r, v)| r[l] = *v);
        }
    }
}
