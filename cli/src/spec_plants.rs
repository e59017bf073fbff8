//! [`SpecPlants`]: a spec's plants through the evaluator, as the [`PlantFactory`] a scenario
//! or sweep runs on when no compiled model matches its spec.
//!
//! It lives in the CLI because `gimbalgen-sim` does not depend on the code generator (and
//! should not: a program that runs only compiled models needs none of it), while the CLI has
//! both. Each run gets its own [`EvalModel`], with its own scratch memory, so the runs of a
//! sweep on different threads share only the factory, which is read-only. The linearization
//! comes from the evaluator's exact Jacobians, as [`GeneratedPlants`] takes it from a compiled
//! model's, and parameter values are checked by [`Evaluator::check_params`] and reported as the
//! compiled model's `check_parameters` reports them (the same [`InvalidParams`]), so a
//! scenario says the same about bad values either way.
//!
//! [`GeneratedPlants`]: gimbalgen_sim::plant_factory::GeneratedPlants

use gimbalgen_codegen::EvalModel;
use gimbalgen_codegen::Evaluator;
use gimbalgen_codegen::expr::Tape;
use gimbalgen_runtime::{
    InvalidParams, LinearPlant, LinearPlantError, Model, ParamCount, ParamError,
};
use gimbalgen_sim::plant_factory::PlantFactory;

/// The plants of a spec, run through its evaluator.
pub struct SpecPlants {
    /// The evaluator with the spec's default parameters.
    evaluator: Evaluator,
    /// The model's name.
    name: &'static str,
    /// Its parameter names, in order.
    param_names: &'static [&'static str],
    /// The scalar conditions of the spec's parameter requirements, in the order a compiled
    /// model's `check_parameters` tests them.
    conditions: Vec<Condition>,
    /// Their margins (`margins[k]` for `conditions[k]`).
    margins: Tape,
}

/// One condition of a parameter requirement, with the texts an [`InvalidParams`] carries.
struct Condition {
    path: &'static str,
    statement: &'static str,
    strict: bool,
    params: &'static [&'static str],
}

/// `s` for the rest of the program. [`InvalidParams`] (the compiled models' error) holds
/// `'static` texts; a factory leaks its spec's names and requirement texts once when it is
/// made (a few kilobytes; a command makes one), never per run.
fn leak(s: &str) -> &'static str {
    s.to_string().leak()
}

impl SpecPlants {
    /// The plants of `evaluator`'s model; its parameter values are the defaults of every run.
    pub fn new(evaluator: Evaluator) -> Self {
        let model = &evaluator.model;
        let names: Vec<&'static str> = model.layout.params.iter().map(|p| leak(&p.name)).collect();
        let mut conditions = Vec::new();
        let mut roots = Vec::new();
        for r in &model.requirements {
            let params: Vec<&'static str> = r.params.iter().map(|&i| names[i]).collect();
            let params: &'static [&'static str] = params.leak();
            for c in &r.conditions {
                roots.push(c.margin);
                conditions.push(Condition {
                    path: leak(&c.path),
                    statement: leak(&c.statement),
                    strict: c.strict,
                    params,
                });
            }
        }
        Self {
            margins: Tape::compile(&model.graph, &roots),
            name: leak(&model.name),
            param_names: names.leak(),
            conditions,
            evaluator,
        }
    }

    /// The model with `params` bound, once they meet the spec's requirements.
    fn model(&self, params: &[f64]) -> Result<EvalModel, ParamError> {
        if params.len() != self.param_names.len() {
            return Err(ParamCount {
                model: self.name,
                expected: self.param_names.len(),
                got: params.len(),
            }
            .into());
        }
        let mut evaluator = self.evaluator.clone();
        evaluator.params = params.to_vec();
        match evaluator.check_params() {
            Ok(()) => Ok(EvalModel::new(evaluator)),
            Err(_) => Err(self.broken(&evaluator).into()),
        }
    }

    /// The requirement `evaluator`'s parameter values break, as a compiled model reports it:
    /// the first condition whose margin fails, at the initial state with zero inputs.
    fn broken(&self, evaluator: &Evaluator) -> InvalidParams {
        let layout = &evaluator.model.layout;
        let (mut vars, u) = (Vec::new(), vec![0.0; layout.inputs.len()]);
        layout.pack(0.0, &layout.initial, &u, &evaluator.params, &mut vars);
        let mut margins = vec![0.0; self.conditions.len()];
        let mut work = self.margins.workspace();
        self.margins.eval(&vars, &mut margins, &mut work);
        let holds = |m: f64, strict: bool| m.is_finite() && (m > 0.0 || (!strict && m == 0.0));
        let first = self
            .conditions
            .iter()
            .zip(&margins)
            .find(|(c, m)| !holds(**m, c.strict));
        match first {
            Some((c, _)) => InvalidParams {
                model: self.name,
                path: c.path,
                requirement: c.statement,
                params: c.params,
            },
            // The conditions hold exactly when the requirements do (codegen's
            // `requirements`); should rounding ever part them, still refuse the values.
            None => InvalidParams {
                model: self.name,
                path: "parameters",
                requirement: "the values break a physical requirement of the spec (`gimbalgen \
                              check` names it)",
                params: self.param_names,
            },
        }
    }
}

impl PlantFactory for SpecPlants {
    fn model_name(&self) -> &str {
        self.name
    }
    fn param_names(&self) -> &[&str] {
        self.param_names
    }
    fn default_params(&self) -> Vec<f64> {
        self.evaluator.params.clone()
    }
    fn nonlinear(&self, params: &[f64]) -> Result<Box<dyn Model + Send>, LinearPlantError> {
        Ok(Box::new(self.model(params)?))
    }
    fn linear(
        &self,
        params: &[f64],
        x0: &[f64],
        u0: &[f64],
        scheduled: &[usize],
    ) -> Result<LinearPlant, LinearPlantError> {
        LinearPlant::linearize(&self.model(params)?, x0, u0, scheduled)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gimbalgen_codegen::DerivedModel;
    use gimbalgen_sim::plant_factory::GeneratedPlants;

    fn shipped(model: &str) -> SpecPlants {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("../model-spec/models/{model}.json"));
        let spec = gimbalgen_spec::load(&path).unwrap();
        SpecPlants::new(Evaluator::new(DerivedModel::derive(&spec).unwrap()))
    }

    fn compiled(model: &str) -> GeneratedPlants {
        GeneratedPlants(gimbalgen_models::find_model(model).unwrap())
    }

    #[test]
    fn names_and_defaults_are_the_compiled_models() {
        for model in ["balloon_pointing", "micom_mirror_stick_slip"] {
            let (spec, compiled_plants) = (shipped(model), compiled(model));
            assert_eq!(spec.model_name(), compiled_plants.model_name());
            assert_eq!(spec.param_names(), compiled_plants.param_names());
            assert_eq!(spec.default_params(), compiled_plants.default_params());
        }
    }

    #[test]
    fn bad_values_get_the_compiled_models_error() {
        let (spec, compiled_plants) = (shipped("balloon_pointing"), compiled("balloon_pointing"));
        let names = compiled_plants.param_names();
        let mut params = compiled_plants.default_params();
        // An inertia tensor no body has (a principal moment above the sum of the others),
        // then a negative one.
        for (name, value) in [("IP11", 1e6), ("IP22", -1.0)] {
            let i = names.iter().position(|n| *n == name).unwrap();
            params[i] = value;
            let want = compiled_plants
                .nonlinear(&params)
                .err()
                .map(|e| e.to_string());
            let got = spec.nonlinear(&params).err().map(|e| e.to_string());
            assert!(want.is_some(), "{name} = {value} passed the compiled check");
            assert_eq!(got, want);
            let layout = &spec.evaluator.model.layout;
            let (x0, u0) = (&layout.initial, vec![0.0; layout.inputs.len()]);
            let got = spec.linear(&params, x0, &u0, &[]).err();
            assert_eq!(got.map(|e| e.to_string()), want);
        }
        let got = spec.nonlinear(&params[1..]).err().map(|e| e.to_string());
        assert_eq!(
            got,
            compiled_plants
                .nonlinear(&params[1..])
                .err()
                .map(|e| e.to_string())
        );
    }

    #[test]
    fn linearization_is_the_compiled_models() {
        let (spec, compiled_plants) = (shipped("balloon_pointing"), compiled("balloon_pointing"));
        let p = compiled_plants.default_params();
        let probe = compiled_plants.nonlinear(&p).unwrap();
        let (n, m) = (probe.n_states(), probe.n_inputs());
        let x0: Vec<f64> = (0..n).map(|i| 0.01 * (i as f64 + 1.0)).collect();
        let u0: Vec<f64> = (0..m).map(|i| 0.1 * i as f64).collect();
        let a = spec.linear(&p, &x0, &u0, &[]).unwrap();
        let b = compiled_plants.linear(&p, &x0, &u0, &[]).unwrap();
        let (mut fa, mut fb) = (vec![0.0; n], vec![0.0; n]);
        let (x, u) = (vec![0.02; n], vec![0.3; m]);
        a.rhs(0.0, &x, &u, &mut fa);
        b.rhs(0.0, &x, &u, &mut fb);
        for (p, q) in fa.iter().zip(&fb) {
            assert!(
                (p - q).abs() <= 1e-12 * q.abs().max(1.0),
                "{fa:?} vs {fb:?}"
            );
        }
    }
}
