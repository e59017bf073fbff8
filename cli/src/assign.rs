//! `name=value` settings from the command line (`--state theta=0.3`, `--param l=2*0.5`) and
//! applying them to a model's named values, with errors that suggest the closest valid name and
//! list them all.

use crate::error::CliError;
use std::str::FromStr;

/// One `name=value` setting. The value is a number or a formula of numbers and `pi`
/// (`170*pi/180`), in the spec's formula syntax.
#[derive(Debug, Clone, PartialEq)]
pub struct Assignment {
    /// The name left of `=`.
    pub name: String,
    /// The value right of `=`, evaluated.
    pub value: f64,
}

impl FromStr for Assignment {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let Some((name, text)) = s.split_once('=') else {
            return Err(format!(
                "`{s}` is not of the form name=value (e.g. theta=0.3)"
            ));
        };
        let name = name.trim();
        if name.is_empty() {
            return Err(format!("`{s}` has no name before `=`"));
        }
        let text = text.trim();
        let value = match text.parse::<f64>() {
            Ok(v) => v,
            Err(_) => constant_formula(text).map_err(|e| format!("the value of `{name}`: {e}"))?,
        };
        if !value.is_finite() {
            return Err(format!(
                "the value of `{name}` is {value}; give a finite number"
            ));
        }
        Ok(Assignment {
            name: name.to_string(),
            value,
        })
    }
}

/// Evaluates a formula that uses only numbers, `pi` and the spec's functions.
fn constant_formula(text: &str) -> Result<f64, String> {
    let ast = gimbalgen_spec::parse_formula(text).map_err(|e| e.to_string())?;
    gimbalgen_spec::eval_ast(&ast, &|_| None).map_err(|e| {
        format!("{e} in `{text}`: a value may use numbers, `pi` and functions, not model names")
    })
}

/// What kind of named values a list of settings sets, for messages.
#[derive(Debug, Clone, Copy)]
pub struct Target<'a> {
    /// `state`, `input` or `parameter`.
    pub what: &'a str,
    /// The option that gives them: `--state`.
    pub option: &'a str,
    /// The model they belong to.
    pub model: &'a str,
}

/// Sets `values[i]` for every assignment whose name is `names[i]`.
///
/// Fails on a name that is not in `names` (the message lists them all) and on a name given
/// twice.
pub fn apply<S: AsRef<str>>(
    assignments: &[Assignment],
    names: &[S],
    values: &mut [f64],
    target: Target<'_>,
) -> Result<(), CliError> {
    for (k, a) in assignments.iter().enumerate() {
        if assignments[..k].iter().any(|b| b.name == a.name) {
            return Err(CliError::usage(format!(
                "{} `{}` is set twice by {}; give each name once",
                target.what, a.name, target.option
            )));
        }
        match names.iter().position(|n| n.as_ref() == a.name) {
            Some(i) => values[i] = a.value,
            None => return Err(unknown(&a.name, names, target)),
        }
    }
    Ok(())
}

/// The `--state`, `--input` and `--param` options of the commands that evaluate a model at a
/// point (`eval`, `linearize`, `simulate`), as one argument group each of them flattens.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct PointArgs {
    /// A state value, `name=value` (repeat for more). Unset states take the spec's initial
    /// state.
    #[arg(long = "state", visible_alias = "at", value_name = "NAME=VALUE")]
    pub states: Vec<Assignment>,
    /// An input value, `name=value` (repeat for more). Unset inputs are 0.
    #[arg(long = "input", value_name = "NAME=VALUE")]
    pub inputs: Vec<Assignment>,
    /// A numeric parameter, `name=value` (repeat for more). Unset parameters take the spec's
    /// defaults.
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub params: Vec<Assignment>,
}

impl PointArgs {
    /// The state and input settings, for a point of model `model`.
    pub fn point<'a>(&'a self, model: &'a str) -> PointSettings<'a> {
        PointSettings {
            states: &self.states,
            state_option: "--state",
            inputs: &self.inputs,
            model,
        }
    }
}

/// The `--state` (or `--at`) and `--input` settings of a command's point in model `model`.
#[derive(Debug, Clone, Copy)]
pub struct PointSettings<'a> {
    /// The state settings.
    pub states: &'a [Assignment],
    /// The option that gives them: `--state` or `--at`.
    pub state_option: &'a str,
    /// The input settings, given by `--input`.
    pub inputs: &'a [Assignment],
    /// The model the point belongs to.
    pub model: &'a str,
}

impl PointSettings<'_> {
    /// Sets the named entries of the state `x` (names `state_names`), then of the input `u`
    /// (names `input_names`); the other entries keep their values.
    ///
    /// Fails as [`apply`] does, on the states first.
    pub fn apply<S: AsRef<str>, I: AsRef<str>>(
        &self,
        state_names: &[S],
        x: &mut [f64],
        input_names: &[I],
        u: &mut [f64],
    ) -> Result<(), CliError> {
        let target = |what, option| Target {
            what,
            option,
            model: self.model,
        };
        apply(
            self.states,
            state_names,
            x,
            target("state", self.state_option),
        )?;
        apply(self.inputs, input_names, u, target("input", "--input"))
    }
}

/// The error for a name that is not among `names`.
fn unknown<S: AsRef<str>>(name: &str, names: &[S], target: Target<'_>) -> CliError {
    let Target {
        what,
        option,
        model,
    } = target;
    if names.is_empty() {
        return CliError::usage(format!(
            "unknown {what} `{name}` in {option}: model `{model}` has no {what}s"
        ));
    }
    let list: Vec<&str> = names.iter().map(AsRef::as_ref).collect();
    let hint = gimbalgen_spec::did_you_mean(name, list.iter().copied());
    CliError::usage(format!(
        "unknown {what} `{name}` in {option}{hint}; the {what}s of model `{model}` are: {}",
        list.join(", ")
    ))
}

/// The settings among `settings` of the parameters `params` (which a broken requirement
/// depends on), as the command line gave them: `--param I2 = -10`; "the parameter values"
/// when none of them was set.
pub fn blamed<S: AsRef<str>>(settings: &[Assignment], params: &[S]) -> String {
    let set: Vec<String> = settings
        .iter()
        .filter(|a| params.iter().any(|p| p.as_ref() == a.name))
        .map(|a| format!("--param {} = {}", a.name, a.value))
        .collect();
    if set.is_empty() {
        "the parameter values".to_string()
    } else {
        set.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TARGET: Target<'static> = Target {
        what: "state",
        option: "--state",
        model: "pendulum",
    };

    #[test]
    fn a_number_parses_exactly() {
        let a: Assignment = "theta=0.3".parse().unwrap();
        assert_eq!(a.name, "theta");
        assert_eq!(a.value, 0.3);
    }

    #[test]
    fn a_formula_of_constants_is_evaluated() {
        let a: Assignment = "theta = 170*pi/180".parse().unwrap();
        assert_eq!(a.name, "theta");
        assert!((a.value - 170f64.to_radians()).abs() < 1e-15);
    }

    #[test]
    fn a_missing_equals_sign_is_rejected_with_an_example() {
        let e = "theta".parse::<Assignment>().unwrap_err();
        assert!(e.contains("name=value"), "{e}");
    }

    #[test]
    fn a_value_naming_a_variable_is_rejected() {
        let e = "theta=l/2".parse::<Assignment>().unwrap_err();
        assert!(e.contains("`l`"), "{e}");
    }

    #[test]
    fn a_non_finite_value_is_rejected() {
        let e = "theta=1/0".parse::<Assignment>().unwrap_err();
        assert!(e.contains("finite"), "{e}");
    }

    #[test]
    fn apply_sets_the_named_entries_only() {
        let mut values = [1.0, 2.0, 3.0];
        let settings = ["b=5".parse().unwrap()];
        apply(&settings, &["a", "b", "c"], &mut values, TARGET).unwrap();
        assert_eq!(values, [1.0, 5.0, 3.0]);
    }

    #[test]
    fn an_unknown_name_is_reported_with_the_valid_ones() {
        let mut values = [0.0; 2];
        let settings = ["thta=1".parse().unwrap()];
        let e = apply(&settings, &["theta", "theta_dot"], &mut values, TARGET).unwrap_err();
        assert_eq!(
            e.to_string(),
            "unknown state `thta` in --state (did you mean `theta`?); the states of model \
             `pendulum` are: theta, theta_dot"
        );
    }

    #[test]
    fn the_settings_to_blame_are_those_of_the_parameters_named() {
        let settings: Vec<Assignment> = ["I2=-10", "m1=2", "l1=3"]
            .iter()
            .map(|s| s.parse().unwrap())
            .collect();
        assert_eq!(blamed(&settings, &["I2"]), "--param I2 = -10");
        assert_eq!(
            blamed(&settings, &["l1", "m1"]),
            "--param m1 = 2, --param l1 = 3"
        );
        assert_eq!(blamed(&settings, &["m2"]), "the parameter values");
    }

    #[test]
    fn a_name_given_twice_is_rejected() {
        let mut values = [0.0];
        let settings = ["a=1".parse().unwrap(), "a=2".parse().unwrap()];
        let e = apply(&settings, &["a"], &mut values, TARGET).unwrap_err();
        assert!(e.to_string().contains("twice"), "{e}");
    }
}
