//! The value references of a model's variables: one layout that the FMU's functions and its
//! `modelDescription.xml` ([`crate::description`]) both follow.
//!
//! With `n` states, `m` inputs, `p` outputs and `q` parameters, the references are, in order:
//! the states `0..n`, their derivatives `n..2n`, the inputs, the outputs, the parameters. The
//! `ScalarVariable` elements of the description are listed in the same order, so variable
//! `r` is the `(r + 1)`-th (the 1-based index `<ModelStructure>` uses).

/// What a value reference refers to, with its position in its group.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variable {
    /// State `i`.
    State(usize),
    /// The derivative of state `i`.
    Derivative(usize),
    /// Input `i`.
    Input(usize),
    /// Output `i`.
    Output(usize),
    /// Parameter `i`.
    Parameter(usize),
}

/// A group of variables: its size, and how to name its `i`-th.
type Group = (usize, fn(usize) -> Variable);

/// The sizes of a model's groups of variables, and so its value references.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// Number of states.
    pub states: usize,
    /// Number of inputs.
    pub inputs: usize,
    /// Number of outputs.
    pub outputs: usize,
    /// Number of parameters.
    pub parameters: usize,
}

impl Layout {
    /// Number of value references (variables).
    pub fn len(&self) -> usize {
        2 * self.states + self.inputs + self.outputs + self.parameters
    }

    /// Whether the model has no variables at all.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The value reference of `v`.
    pub fn reference(&self, v: Variable) -> u32 {
        let n = self.states;
        let r = match v {
            Variable::State(i) => i,
            Variable::Derivative(i) => n + i,
            Variable::Input(i) => 2 * n + i,
            Variable::Output(i) => 2 * n + self.inputs + i,
            Variable::Parameter(i) => 2 * n + self.inputs + self.outputs + i,
        };
        r as u32
    }

    /// The variable value reference `r` refers to, if any.
    pub fn variable(&self, r: u32) -> Option<Variable> {
        let mut r = r as usize;
        let groups: [Group; 5] = [
            (self.states, Variable::State),
            (self.states, Variable::Derivative),
            (self.inputs, Variable::Input),
            (self.outputs, Variable::Output),
            (self.parameters, Variable::Parameter),
        ];
        for (len, make) in groups {
            if r < len {
                return Some(make(r));
            }
            r -= len;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_reference_maps_back_to_its_variable_and_none_past_the_end() {
        let layout = Layout {
            states: 2,
            inputs: 3,
            outputs: 1,
            parameters: 4,
        };
        assert_eq!(layout.len(), 12);
        let mut seen = Vec::new();
        for r in 0..layout.len() as u32 {
            let v = layout.variable(r).unwrap();
            assert_eq!(layout.reference(v), r);
            seen.push(v);
        }
        assert_eq!(seen[0], Variable::State(0));
        assert_eq!(seen[3], Variable::Derivative(1));
        assert_eq!(seen[4], Variable::Input(0));
        assert_eq!(seen[7], Variable::Output(0));
        assert_eq!(seen[11], Variable::Parameter(3));
        assert_eq!(layout.variable(12), None);
        assert_eq!(layout.variable(u32::MAX), None);
    }
}
