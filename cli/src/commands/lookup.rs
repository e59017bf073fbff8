//! Names given to an option (`--free theta`, `--from tau`) looked up in a model's list, with a
//! "did you mean" and the valid names when one is unknown.

use crate::error::CliError;

/// The index of `name` in `names`; otherwise a usage error naming the option, the closest
/// names and all of them. `what` is the kind of name, singular and plural.
pub fn find(
    name: &str,
    names: &[&str],
    (what, whats): (&str, &str),
    option: &str,
    model: &str,
) -> Result<usize, CliError> {
    if let Some(i) = names.iter().position(|n| *n == name) {
        return Ok(i);
    }
    let hint = gimbalgen_spec::did_you_mean(name, names.iter().copied());
    Err(CliError::usage(if names.is_empty() {
        format!("unknown {what} `{name}` in {option}: model `{model}` has no {whats}")
    } else {
        format!(
            "unknown {what} `{name}` in {option}{hint}; the {whats} of model `{model}` are: {}",
            names.join(", ")
        )
    }))
}

/// One flag a name, set for each of `chosen` (each looked up as [`find`] does); fails on a
/// name given twice.
pub fn flags(
    chosen: &[String],
    names: &[&str],
    what: &str,
    option: &str,
    model: &str,
) -> Result<Vec<bool>, CliError> {
    let mut out = vec![false; names.len()];
    for name in chosen {
        let i = find(name, names, (what, &format!("{what}s")), option, model)?;
        if out[i] {
            return Err(CliError::usage(format!(
                "{what} `{name}` is given twice in {option}; give each name once"
            )));
        }
        out[i] = true;
    }
    Ok(out)
}
