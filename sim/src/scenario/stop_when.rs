//! A scenario's stop condition, `"stop_when": "theta_P > 0.1"`: a state or output compared
//! with a number ([`StopWhen`]), located as an event between the samples so
//! that the run ends at the instant the condition becomes true.

use std::cell::RefCell;

use super::error::{ScenarioError, invalid};
use super::preparation::ModelNames;
use crate::control::SignalRef;
use gimbalgen_runtime::{Direction, Events, Model, Response};

/// A parsed stop condition: `signal > value` (or `<`).
#[derive(Debug, Clone, PartialEq)]
pub struct StopWhen {
    /// The condition as written.
    pub text: String,
    signal: SignalRef,
    /// Whether the run stops when the signal rises above `value` (else falls below).
    above: bool,
    value: f64,
}

impl StopWhen {
    /// Parses `text` (`<state or output> > <number>`, or `<`, `>=`, `<=`) against `names`;
    /// fails naming `field`, with the closest names for an unknown signal.
    pub(super) fn parse(
        text: &str,
        names: &ModelNames,
        field: &str,
    ) -> Result<Self, ScenarioError> {
        let syntax = || {
            invalid(
                field,
                format!(
                    "`{text}` is not a condition `<state or output> <op> <number>` with op one \
                     of >, <, >=, <= (e.g. \"theta_P > 0.1\")"
                ),
            )
        };
        let at = text.find(['<', '>']).ok_or_else(syntax)?;
        let (name, rest) = (text[..at].trim(), &text[at..]);
        let above = rest.starts_with('>');
        let number = rest[1..].strip_prefix('=').unwrap_or(&rest[1..]).trim();
        let value: f64 = number.parse().map_err(|_| syntax())?;
        if name.is_empty() || !value.is_finite() {
            return Err(syntax());
        }
        let signal = names.signal(name, field).map_err(|e| match e {
            ScenarioError::Invalid { field, reason } => {
                let known = names.outputs.iter().chain(&names.states);
                let hint = match closest(name, known) {
                    Some(c) => format!(" (did you mean `{c}`?)"),
                    None => String::new(),
                };
                invalid(field, format!("{reason}{hint}"))
            }
            other => other,
        })?;
        Ok(Self {
            text: text.to_string(),
            signal,
            above,
            value,
        })
    }
}

/// The candidate nearest to `name` by edit distance, if within half its length.
fn closest<'a>(name: &str, candidates: impl Iterator<Item = &'a String>) -> Option<&'a str> {
    let distance = |a: &str, b: &str| {
        let b: Vec<char> = b.chars().collect();
        let mut row: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut prev = row[0];
            row[0] = i + 1;
            for j in 0..b.len() {
                let next = (row[j + 1] + 1)
                    .min(row[j] + 1)
                    .min(prev + usize::from(ca != b[j]));
                (prev, row[j + 1]) = (row[j + 1], next);
            }
        }
        row[b.len()]
    };
    let limit = (name.chars().count() / 2).max(1);
    candidates
        .map(|c| (distance(name, c), c.as_str()))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// A [`StopWhen`] on a plant, as the one event that stops a run.
pub(super) struct StopEvent<'a> {
    condition: &'a StopWhen,
    plant: &'a dyn Model,
    y: RefCell<Vec<f64>>,
}

impl<'a> StopEvent<'a> {
    pub(super) fn new(condition: &'a StopWhen, plant: &'a dyn Model) -> Self {
        Self {
            condition,
            plant,
            y: RefCell::new(vec![0.0; plant.n_outputs()]),
        }
    }
}

impl Events for StopEvent<'_> {
    fn n_events(&self) -> usize {
        1
    }
    fn direction(&self, _: usize) -> Direction {
        if self.condition.above {
            Direction::Rising
        } else {
            Direction::Falling
        }
    }
    fn event_name(&self, _: usize) -> String {
        format!("stop_when `{}`", self.condition.text)
    }
    /// `signal − value`: it rises through zero as `signal > value` becomes true.
    fn values(&self, t: f64, x: &[f64], u: &[f64], g: &mut [f64]) {
        let v = match self.condition.signal {
            SignalRef::State(i) => x[i],
            SignalRef::Output(i) => {
                let mut y = self.y.borrow_mut();
                self.plant.outputs(t, x, u, &mut y);
                y[i]
            }
        };
        g[0] = v - self.condition.value;
    }
    fn handle(&self, _: &[usize], _: f64, _: &mut [f64], _: &[f64]) -> Response {
        Response::Stop
    }
}
