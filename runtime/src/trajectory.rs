//! [`Trajectory`]: the sampled result of a simulation — times, states, inputs and outputs, with
//! the model's names — and lookups on it.

use crate::error::SimError;
use crate::model::Model;

/// Samples of a run: at each time `t[j]` the state `x[j]`, the input `u[j] = u(t, x)` and the
/// output `y[j] = h(t, x, u)`, with the names copied from the model.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    /// The model's name.
    pub model: String,
    /// State names, in state order.
    pub state_names: Vec<String>,
    /// Input names, in input order.
    pub input_names: Vec<String>,
    /// Output names, in output order.
    pub output_names: Vec<String>,
    /// State units as the spec declares them (`rad`, `ft/s`), in state order; empty strings
    /// where a state has none, and an empty list when the trajectory was built without them.
    pub state_units: Vec<String>,
    /// Input units, in input order (as `state_units`).
    pub input_units: Vec<String>,
    /// Output units, in output order (as `state_units`).
    pub output_units: Vec<String>,
    /// Sample times (s), increasing.
    pub t: Vec<f64>,
    /// States per sample.
    pub x: Vec<Vec<f64>>,
    /// Inputs per sample.
    pub u: Vec<Vec<f64>>,
    /// Outputs per sample.
    pub y: Vec<Vec<f64>>,
}

impl Trajectory {
    /// An empty trajectory with the names of `model`.
    pub fn new<M: Model + ?Sized>(model: &M) -> Self {
        Self {
            model: model.name().to_string(),
            state_names: (0..model.n_states())
                .map(|i| model.state_name(i).to_string())
                .collect(),
            input_names: (0..model.n_inputs())
                .map(|i| model.input_name(i).to_string())
                .collect(),
            output_names: (0..model.n_outputs())
                .map(|i| model.output_name(i).to_string())
                .collect(),
            state_units: (0..model.n_states())
                .map(|i| model.state_unit(i).to_string())
                .collect(),
            input_units: (0..model.n_inputs())
                .map(|i| model.input_unit(i).to_string())
                .collect(),
            output_units: (0..model.n_outputs())
                .map(|i| model.output_unit(i).to_string())
                .collect(),
            ..Self::default()
        }
    }

    /// Appends a sample.
    pub fn push(&mut self, t: f64, x: &[f64], u: &[f64], y: &[f64]) {
        self.t.push(t);
        self.x.push(x.to_vec());
        self.u.push(u.to_vec());
        self.y.push(y.to_vec());
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The names of every signal: `t`, then the states, inputs and outputs.
    pub fn signal_names(&self) -> impl Iterator<Item = &str> {
        std::iter::once("t")
            .chain(self.state_names.iter().map(String::as_str))
            .chain(self.input_names.iter().map(String::as_str))
            .chain(self.output_names.iter().map(String::as_str))
    }

    /// The values of the signal `name` (`t`, a state, an input or an output) over the samples,
    /// or `None` if there is no such signal. A row too short for the signal reads as NaN.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        if name == "t" {
            return Some(self.t.clone());
        }
        let pick = |names: &[String], rows: &[Vec<f64>]| {
            let i = names.iter().position(|n| n == name)?;
            Some(
                rows.iter()
                    .map(|row| row.get(i).copied().unwrap_or(f64::NAN))
                    .collect(),
            )
        };
        pick(&self.state_names, &self.x)
            .or_else(|| pick(&self.input_names, &self.u))
            .or_else(|| pick(&self.output_names, &self.y))
    }

    /// The unit of the signal `name` (`s` for `t`), `Some("")` for a signal without one (or
    /// from a trajectory built without units), or `None` if there is no such signal.
    pub fn unit(&self, name: &str) -> Option<&str> {
        if name == "t" {
            return Some("s");
        }
        fn pick<'a>(names: &[String], units: &'a [String], name: &str) -> Option<&'a str> {
            let i = names.iter().position(|n| n == name)?;
            Some(units.get(i).map_or("", String::as_str))
        }
        pick(&self.state_names, &self.state_units, name)
            .or_else(|| pick(&self.input_names, &self.input_units, name))
            .or_else(|| pick(&self.output_names, &self.output_units, name))
    }

    /// The last sample's time.
    pub fn final_time(&self) -> Option<f64> {
        self.t.last().copied()
    }

    /// The last sample's state.
    pub fn final_state(&self) -> Option<&[f64]> {
        self.x.last().map(Vec::as_slice)
    }

    /// The model's total energy at every sample.
    ///
    /// Fails with [`SimError::ModelMismatch`] if `model` does not have this trajectory's
    /// numbers of states and inputs.
    pub fn energy<M: Model + ?Sized>(&self, model: &M) -> Result<Vec<f64>, SimError> {
        let sizes = |name: &str, states: usize, inputs: usize| {
            format!("`{name}` ({states} states, {inputs} inputs)")
        };
        let (states, inputs) = (self.state_names.len(), self.input_names.len());
        if model.n_states() != states || model.n_inputs() != inputs {
            return Err(SimError::ModelMismatch {
                trajectory: sizes(&self.model, states, inputs),
                model: sizes(model.name(), model.n_states(), model.n_inputs()),
            });
        }
        Ok(self
            .t
            .iter()
            .zip(self.x.iter().zip(&self.u))
            .map(|(&t, (x, u))| model.energy(t, x, u))
            .collect())
    }
}
