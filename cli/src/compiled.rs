//! The models compiled into this binary, looked up by name in the registry of
//! `gimbalgen-models` (`MODELS`, one family per spec of `model-spec/models/`), so a spec added
//! there is runnable with `--model` after a rebuild, with no list kept here; and the check
//! that a compiled model is still the one its spec file describes, by the spec's digest.

use std::path::Path;

use crate::assign::{self, Assignment, Target};
use crate::error::CliError;
use gimbalgen_runtime::{Model, ModelFamily, ParamError};

/// A compiled model with its parameters bound.
pub struct Compiled {
    /// The model.
    pub model: Box<dyn Model + Send + Sync>,
    /// Its family in the registry.
    pub family: &'static dyn ModelFamily,
}

/// The compiled model `name`'s family; fails on an unknown name, listing the compiled ones.
pub fn family(name: &str) -> Result<&'static dyn ModelFamily, CliError> {
    gimbalgen_models::find_model(name).ok_or_else(|| {
        let names: Vec<&str> = gimbalgen_models::MODELS.iter().map(|m| m.name()).collect();
        CliError::usage(format!(
            "no compiled model `{name}`; the compiled models are: {}",
            names.join(", ")
        ))
    })
}

/// The compiled model `name` with its default parameters changed by `settings`.
///
/// Fails on an unknown model (listing the compiled ones) or parameter (listing the model's),
/// and on values the model's `check_parameters` rejects (naming the setting).
pub fn load(name: &str, settings: &[Assignment]) -> Result<Compiled, CliError> {
    let family = family(name)?;
    let mut values = family.default_params();
    let target = Target {
        what: "parameter",
        option: "--param",
        model: family.name(),
    };
    assign::apply(settings, family.param_names(), &mut values, target)?;
    let model = family.instantiate(&values).map_err(|e| match e {
        ParamError::Invalid(v) => {
            CliError::usage(format!("{}: {v}", assign::blamed(settings, v.params)))
        }
        ParamError::Count(e) => CliError::usage(e.to_string()),
    })?;
    Ok(Compiled { model, family })
}

/// Fails unless `family` was generated from the spec file at `path` as it is now: the file
/// must describe the same model (its `name`) and have the digest the module recorded.
pub fn check_current(family: &dyn ModelFamily, path: &Path) -> Result<(), CliError> {
    let spec = gimbalgen_spec::load(path)?;
    if spec.name != family.name() {
        return Err(CliError::usage(format!(
            "`{}` is the spec of model `{}`, not of the compiled `{}`; give the matching spec, \
             or only one of SPEC and --model",
            path.display(),
            spec.name,
            family.name()
        )));
    }
    let text = gimbalgen_spec::read_text(path, gimbalgen_spec::MAX_SPEC_BYTES, "a spec file")
        .map_err(|e| CliError::usage(format!("{}: cannot read the spec: {e}", path.display())))?;
    let digest = gimbalgen_spec::digest(&text);
    if digest == family.spec_digest() {
        return Ok(());
    }
    Err(CliError::usage(format!(
        "compiled model `{}` is stale: `{}` has changed since it was generated from `{}` \
         (digest {} then, {digest} now); rebuild (cargo build) so gimbalgen-models regenerates \
         it, or drop --model to evaluate the spec as it is",
        family.name(),
        path.display(),
        family.spec_file(),
        family.spec_digest(),
    )))
}
