//! Whether an evaluator's model can run as it stands: its parameter values meet the spec's
//! physical requirements ([`Evaluator::check_params`]), and at a point its mass matrix is
//! positive definite and its right-hand side and outputs are finite
//! ([`Evaluator::check_point`]). `check`, `eval`, `linearize` and `simulate` ask before they
//! report or run anything.

use crate::evaluator::Evaluator;
use crate::expr::Tape;
use crate::requirements::ParamRequirement;

/// Parameter values that break a physical requirement of the spec.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path}: {message}")]
pub struct ParamViolation {
    /// The field path of the quantity in the spec (`bodies[1].inertia.yy`).
    pub path: String,
    /// What is wrong and what must hold.
    pub message: String,
    /// The numeric parameters the quantity depends on: one of them has a wrong value.
    pub params: Vec<String>,
}

impl Evaluator {
    /// Checks the current parameter values against the spec's physical requirements (masses,
    /// inertia tensors, friction and wire-drive numbers, finite values), as the spec validator
    /// checks the defaults; the first broken one is the error.
    pub fn check_params(&self) -> Result<(), ParamViolation> {
        let reqs = &self.model.requirements;
        let roots: Vec<_> = reqs.iter().flat_map(|r| r.values.iter().copied()).collect();
        let tape = Tape::compile(&self.model.graph, &roots);
        let layout = &self.model.layout;
        let mut vars = Vec::new();
        let u = vec![0.0; layout.inputs.len()];
        layout.pack(0.0, &layout.initial, &u, &self.params, &mut vars);
        let mut values = vec![0.0; roots.len()];
        tape.eval(&vars, &mut values, &mut tape.workspace());
        let mut rest = &values[..];
        for ParamRequirement {
            requirement,
            values,
            params,
            ..
        } in reqs
        {
            let (own, next) = rest.split_at(values.len());
            rest = next;
            if let Some(v) = requirement.violation(own) {
                return Err(ParamViolation {
                    path: v.path,
                    message: v.message,
                    params: params
                        .iter()
                        .map(|&i| layout.params[i].name.clone())
                        .collect(),
                });
            }
        }
        Ok(())
    }

    /// Checks that the model can move at `(t, x, u)`: its mass matrix is positive definite
    /// (the message names the coordinate that has no inertia there) and its right-hand side
    /// and outputs are finite (the message names the first that is not). `place` says where
    /// in messages: "at the initial state".
    pub fn check_point(&self, t: f64, x: &[f64], u: &[f64], place: &str) -> Result<(), String> {
        let layout = &self.model.layout;
        let n = layout.n_speeds;
        let mut ws = self.workspace();
        let mut mass = vec![0.0; n * n];
        self.mass_matrix(t, x, u, &mut mass, &mut ws);
        if let Some(k) = not_positive_definite(&mass, n) {
            let name = &layout.states[layout.coordinate_states[k]].name;
            let scale = (0..n).map(|i| mass[i * n + i].abs()).fold(0.0, f64::max);
            return Err(if mass[k * n + k].abs() <= 1e-12 * scale || scale == 0.0 {
                format!(
                    "free coordinate `{name}` has no inertia about its axis {place}, so the mass \
                     matrix is singular: nothing it turns has mass off that axis or a moment of \
                     inertia about it (a point mass on its joint axis, or no mass at all); move a \
                     centre of mass off the axis (e.g. a nonzero arm length), give a body a \
                     moment of inertia about the axis, or prescribe or lock `{name}`"
                )
            } else {
                format!(
                    "the mass matrix is singular {place}, at free coordinate `{name}`: its motion \
                     moves nothing the coordinates before it do not (a gimbal lock, or axes \
                     that line up); start from another state, or choose other axes"
                )
            });
        }
        let mut xdot = vec![0.0; x.len()];
        self.rhs(t, x, u, &mut xdot, &mut ws);
        if let Some(i) = xdot.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "the derivative of state `{}` is {} {place}; check the spec's formulas and \
                 parameter values",
                layout.states[i].name, xdot[i]
            ));
        }
        let mut y = vec![0.0; self.model.outputs.len()];
        self.outputs(t, x, u, &mut y, &mut ws);
        if let Some(i) = y.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "output `{}` is {} {place}; check its formula (outputs[{i}].value) and where it \
                 is defined",
                self.model.outputs[i].name, y[i]
            ));
        }
        Ok(())
    }
}

/// The first pivot at which a Cholesky factorization of the symmetric `n×n` matrix fails.
pub(crate) fn not_positive_definite(m: &[f64], n: usize) -> Option<usize> {
    let mut l = vec![0.0; n * n];
    let scale = (0..n).map(|i| m[i * n + i].abs()).fold(0.0f64, f64::max);
    for j in 0..n {
        let d = m[j * n + j] - (0..j).map(|k| l[j * n + k] * l[j * n + k]).sum::<f64>();
        if d.is_nan() || d <= 1e-12 * scale {
            return Some(j);
        }
        let d = d.sqrt();
        l[j * n + j] = d;
        for i in j + 1..n {
            let s = m[i * n + j] - (0..j).map(|k| l[i * n + k] * l[j * n + k]).sum::<f64>();
            l[i * n + j] = s / d;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::DerivedModel;

    fn pendulum(l: f64, output: &str) -> Evaluator {
        let spec = gimbalgen_spec::from_str(
            &format!(
                r#"{{
                "name": "p",
                "gravity": [0, 0, "-g"],
                "parameters": [{{"name": "m", "value": 1.0}}, {{"name": "l", "value": {l:?}}}],
                "bodies": [{{"name": "bob", "parent": "base", "mass": "m", "com": [0, 0, "-l"],
                    "inertia": {{"xx": "0.01 * m", "yy": "0.01 * m", "zz": "0.01 * m"}},
                    "joint": {{"type": "revolute", "axis": "y", "coordinate": "theta"}}}}],
                "outputs": [{{"name": "y", "value": "{output}"}}]
            }}"#
            ),
            "p.json",
        )
        .unwrap();
        Evaluator::new(DerivedModel::derive(&spec).unwrap())
    }

    #[test]
    fn params_breaking_a_requirement_name_the_field_and_the_parameters() {
        let mut eval = pendulum(1.0, "theta");
        assert_eq!(eval.check_params(), Ok(()));
        eval.set_param("m", -2.0);
        let e = eval.check_params().unwrap_err();
        assert_eq!(e.path, "bodies[0].mass");
        assert_eq!(e.params, ["m"]);
        assert!(e.message.contains("got -2"), "{e}");
    }

    #[test]
    fn a_mass_on_the_axis_names_the_coordinate_without_inertia() {
        let mut eval = pendulum(1.0, "theta");
        let x = eval.model.layout.initial.clone();
        assert_eq!(eval.check_point(0.0, &x, &[], "here"), Ok(()));
        // No inertia and no arm: the bob sits on the axis.
        eval.set_param("m", 0.0);
        let e = eval.check_point(0.0, &x, &[], "here").unwrap_err();
        assert!(
            e.contains("`theta` has no inertia about its axis here"),
            "{e}"
        );
    }

    #[test]
    fn an_output_not_finite_at_the_point_is_named() {
        let eval = pendulum(1.0, "sqrt(theta - 1)");
        let e = eval.check_point(0.0, &[0.0, 0.0], &[], "at the initial state");
        let e = e.unwrap_err();
        assert!(e.contains("output `y` is NaN at the initial state"), "{e}");
    }

    #[test]
    fn cholesky_finds_the_first_dependent_row() {
        assert_eq!(not_positive_definite(&[2.0, 1.0, 1.0, 2.0], 2), None);
        assert_eq!(not_positive_definite(&[1.0, 1.0, 1.0, 1.0], 2), Some(1));
        assert_eq!(not_positive_definite(&[0.0, 0.0, 0.0, 1.0], 2), Some(0));
        assert_eq!(
            not_positive_definite(&[1.0, 0.0, 0.0, f64::NAN], 2),
            Some(1)
        );
    }
}
