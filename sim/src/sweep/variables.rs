//! What a sweep varies: a plant parameter (`IP11` or `params.IP11`: the plant is built with the
//! drawn value, the controller keeps the nominal design), or any number of the scenario by its
//! field path (`controller.pointing_law.crossover`, `controller.pid[0].kp`, `sample_time`,
//! `initial_state.theta_P1`, `inputs.a_B1.step.after`, `parameters.LC` — the scenario's own
//! parameter, which the controller's design sees too), set in the scenario's JSON value and the
//! scenario prepared again for the run.
//!
//! A path is checked when the plan is made: it must lead to a number (or to an unset optional
//! number, or name a new entry of one of the scenario's maps of numbers: `parameters`,
//! `initial_state`, `plant.state`, `plant.inputs`, `inputs`), and an error names the sweep
//! file's field and the valid paths near the one given.

use crate::scenario::{Prepared, Scenario, ScenarioError};
use serde_json::{Number, Value};

/// What one sweep variable sets.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// The plant's parameter of this index.
    Param(usize),
    /// A number of the scenario, by its path.
    Path(FieldPath),
}

/// A path into a scenario's JSON value: object keys and array indices.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldPath(Vec<Step>);

#[derive(Debug, Clone, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

/// The maps of numbers whose entries a path may add (each checked against the model when the
/// scenario is prepared).
const OPEN_MAPS: [&[&str]; 5] = [
    &["parameters"],
    &["initial_state"],
    &["plant", "state"],
    &["plant", "inputs"],
    &["inputs"],
];

impl Target {
    /// The target sweep variable `name` (in the sweep file's field `field`) names: a plant
    /// parameter by its bare name or as `params.NAME`, else a scenario path leading to a number
    /// of `scenario` (its JSON value).
    pub fn resolve(
        name: &str,
        field: &str,
        prepared: &Prepared<'_>,
        scenario: &Value,
    ) -> Result<Self, ScenarioError> {
        if let Some(param) = name.strip_prefix("params.") {
            return prepared.param_index(param, field).map(Target::Param);
        }
        if let Some(i) = prepared.param_names().iter().position(|p| p == name) {
            return Ok(Target::Param(i));
        }
        let path = FieldPath::parse(name).map_err(|reason| invalid(field, reason))?;
        path.check(scenario, prepared)
            .map_err(|reason| invalid(field, reason))?;
        Ok(Target::Path(path))
    }
}

impl FieldPath {
    /// Parses `a.b[2].c`.
    fn parse(text: &str) -> Result<Self, String> {
        let bad = || {
            format!(
                "`{text}` is neither a plant parameter nor a scenario field path such as \
                 `controller.pid[0].kp` or `initial_state.theta_P1`"
            )
        };
        let mut steps = Vec::new();
        for part in text.split('.') {
            let (key, mut rest) = part.split_once('[').map_or((part, ""), |(k, r)| (k, r));
            if key.is_empty() {
                return Err(bad());
            }
            steps.push(Step::Key(key.to_string()));
            while !rest.is_empty() {
                let (index, after) = rest.split_once(']').ok_or_else(bad)?;
                steps.push(Step::Index(index.parse().map_err(|_| bad())?));
                rest = after.strip_prefix('[').unwrap_or(after);
                if !after.is_empty() && !after.starts_with('[') {
                    return Err(bad());
                }
            }
        }
        Ok(Self(steps))
    }

    /// The number at this path in `scenario`, if it has one there (none for an unset optional
    /// or a new map entry).
    pub fn nominal(&self, scenario: &Value) -> Option<f64> {
        let mut at = scenario;
        for step in &self.0 {
            at = match step {
                Step::Key(k) => at.get(k)?,
                Step::Index(i) => at.get(i)?,
            };
        }
        at.as_f64()
    }

    /// Fails unless the path leads to a number of `scenario` (see the module doc), saying why
    /// and which paths are near.
    fn check(&self, scenario: &Value, prepared: &Prepared<'_>) -> Result<(), String> {
        let mut at = scenario;
        for (k, step) in self.0.iter().enumerate() {
            let next = match step {
                Step::Key(key) => at.get(key),
                Step::Index(i) => at.get(i),
            };
            at = match next {
                Some(v) => v,
                None if k + 1 == self.0.len() && self.opens_map(k) => return Ok(()),
                None => return Err(self.missing(k, scenario, prepared)),
            };
        }
        match at {
            Value::Number(_) | Value::Null => Ok(()),
            other => Err(format!(
                "`{self}` is {} in the scenario, not a number; sweep a number inside it{}",
                kind(other),
                near(&numbers_under(at, &self.to_string()))
            )),
        }
    }

    /// Whether step `k` is a key of one of [`OPEN_MAPS`].
    fn opens_map(&self, k: usize) -> bool {
        OPEN_MAPS.iter().any(|map| {
            map.len() == k
                && map
                    .iter()
                    .zip(&self.0)
                    .all(|(m, s)| matches!(s, Step::Key(key) if key == m))
        })
    }

    /// Why step `k` leads nowhere: the closest valid paths.
    fn missing(&self, k: usize, scenario: &Value, prepared: &Prepared<'_>) -> String {
        let mut all = numbers_under(scenario, "");
        for (map, names) in [
            ("parameters", prepared.param_names()),
            ("initial_state", prepared.state_names()),
        ] {
            all.extend(names.iter().map(|n| format!("{map}.{n}")));
        }
        all.sort();
        all.dedup();
        let prefix = FieldPath(self.0[..k].to_vec()).to_string();
        let siblings: Vec<String> = all
            .iter()
            .filter(|p| !prefix.is_empty() && p.starts_with(&format!("{prefix}.")))
            .cloned()
            .collect();
        let hint = gimbalgen_spec::did_you_mean(&self.to_string(), all.iter().map(String::as_str));
        let list = if siblings.is_empty() {
            let params: Vec<&str> = prepared.param_names().iter().map(String::as_str).collect();
            format!(
                "; the plant parameters are: {}; the scenario's numbers are: {}",
                params.join(", "),
                cap(&numbers_under(scenario, ""))
            )
        } else {
            format!("; the numbers under `{prefix}` are: {}", cap(&siblings))
        };
        format!(
            "the scenario has no field `{self}` and no plant parameter of that name{hint}{list}"
        )
    }

    /// Sets the number at this path in `scenario` (checked when the plan was made); a whole
    /// value is written as an integer, so that integer fields (`max_steps`) take it.
    pub fn set(&self, scenario: &mut Value, value: f64) -> Result<(), String> {
        let number = if value.fract() == 0.0 && value.abs() < 9.0e15 {
            Number::from(value as i64)
        } else {
            Number::from_f64(value).ok_or_else(|| format!("{value} is not a finite number"))?
        };
        let mut at = scenario;
        for step in &self.0 {
            at = match step {
                Step::Key(key) => at
                    .as_object_mut()
                    .ok_or_else(|| format!("`{self}` does not lead to a number"))?
                    .entry(key.clone())
                    .or_insert(Value::Null),
                Step::Index(i) => at
                    .get_mut(i)
                    .ok_or_else(|| format!("`{self}` does not lead to a number"))?,
            };
        }
        *at = Value::Number(number);
        Ok(())
    }
}

impl std::fmt::Display for FieldPath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (k, step) in self.0.iter().enumerate() {
            match step {
                Step::Key(key) if k == 0 => write!(f, "{key}")?,
                Step::Key(key) => write!(f, ".{key}")?,
                Step::Index(i) => write!(f, "[{i}]")?,
            }
        }
        Ok(())
    }
}

/// The scenario with the values of its path variables set, parsed again.
pub fn with_values(
    scenario: &Value,
    paths: &[(&FieldPath, f64)],
) -> Result<Scenario, ScenarioError> {
    let mut value = scenario.clone();
    for (path, v) in paths {
        path.set(&mut value, *v)
            .map_err(|reason| invalid(path.to_string(), reason))?;
    }
    serde_json::from_value(value).map_err(|e| {
        let fields: Vec<String> = paths.iter().map(|(p, v)| format!("{p} = {v}")).collect();
        invalid(
            fields.join(", "),
            format!("the scenario does not take these values: {e}"),
        )
    })
}

/// The paths of the numbers (and unset optionals) in `value`, below `prefix`.
fn numbers_under(value: &Value, prefix: &str) -> Vec<String> {
    let join = |key: &str| {
        if prefix.is_empty() {
            key.to_string()
        } else {
            format!("{prefix}.{key}")
        }
    };
    match value {
        Value::Number(_) | Value::Null if !prefix.is_empty() => vec![prefix.to_string()],
        Value::Object(map) => map
            .iter()
            .flat_map(|(k, v)| numbers_under(v, &join(k)))
            .collect(),
        Value::Array(items) => items
            .iter()
            .enumerate()
            .flat_map(|(i, v)| numbers_under(v, &format!("{prefix}[{i}]")))
            .collect(),
        _ => Vec::new(),
    }
}

/// ` (numbers inside: a, b)`, or nothing.
fn near(paths: &[String]) -> String {
    if paths.is_empty() {
        String::new()
    } else {
        format!(" (numbers inside: {})", cap(paths))
    }
}

/// At most 40 paths, then how many more.
fn cap(paths: &[String]) -> String {
    const SHOWN: usize = 40;
    let mut text = paths
        .iter()
        .take(SHOWN)
        .cloned()
        .collect::<Vec<_>>()
        .join(", ");
    if paths.len() > SHOWN {
        text.push_str(&format!(" and {} more", paths.len() - SHOWN));
    }
    text
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "a list",
        Value::Object(_) => "an object",
    }
}

fn invalid(field: impl Into<String>, reason: impl Into<String>) -> ScenarioError {
    ScenarioError::Invalid {
        field: field.into(),
        reason: reason.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::{FieldPath, Step};
    use serde_json::json;

    #[test]
    fn paths_parse_and_print_back() {
        for text in [
            "sample_time",
            "controller.pid[0].kp",
            "controller.pointing_law.phase_margin_deg[2]",
            "a[1][2].b",
        ] {
            assert_eq!(FieldPath::parse(text).unwrap().to_string(), text);
        }
        assert_eq!(
            FieldPath::parse("a[1][2].b").unwrap().0,
            [
                Step::Key("a".into()),
                Step::Index(1),
                Step::Index(2),
                Step::Key("b".into())
            ]
        );
        for bad in ["", "a..b", ".a", "a[x]", "a[1", "a[1]b", "a.[0]"] {
            assert!(FieldPath::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn setting_writes_whole_numbers_as_integers_and_others_exactly() {
        let mut v = json!({ "a": [1.5, { "b": null }] });
        let p = FieldPath::parse("a[1].b").unwrap();
        p.set(&mut v, 3.0).unwrap();
        assert!(v["a"][1]["b"].is_i64());
        FieldPath::parse("a[0]").unwrap().set(&mut v, 0.1).unwrap();
        assert_eq!(v["a"][0].as_f64(), Some(0.1));
        assert_eq!(p.nominal(&v), Some(3.0));
        assert!(p.set(&mut v, f64::NAN).is_err());
    }
}
