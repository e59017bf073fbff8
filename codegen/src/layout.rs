//! The variable layout of a derived model: variable 0 is `t`, then the states, the inputs and
//! the numeric parameters; the names, units and docs of each signal and parameter; the default
//! initial state; and where the coordinates, speeds and auxiliary states sit in the state.

/// A named signal (state, input or output) with its unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    /// Name.
    pub name: String,
    /// Unit, free text.
    pub unit: String,
    /// What it is.
    pub doc: String,
}

/// A numeric parameter (a field of the generated `Params`).
#[derive(Debug, Clone, PartialEq)]
pub struct ParamInfo {
    /// Name.
    pub name: String,
    /// Unit, free text.
    pub unit: String,
    /// What it is.
    pub doc: String,
    /// Default value from the spec.
    pub default: f64,
}

/// Variable layout: variable 0 is `t`, then the states, the inputs, the numeric parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// States: free coordinates, then their rates.
    pub states: Vec<Signal>,
    /// Inputs.
    pub inputs: Vec<Signal>,
    /// Numeric parameters.
    pub params: Vec<ParamInfo>,
    /// Default initial state.
    pub initial: Vec<f64>,
    /// Number of generalized speeds (free coordinates).
    pub n_speeds: usize,
    /// The state index of each free coordinate, in free-coordinate (mass-matrix) order.
    pub coordinate_states: Vec<usize>,
    /// The state index of each generalized speed.
    pub speed_states: Vec<usize>,
    /// The state index of each auxiliary state (Dahl friction torques).
    pub aux_states: Vec<usize>,
}

impl Layout {
    /// Total number of variables.
    pub fn n_vars(&self) -> usize {
        1 + self.states.len() + self.inputs.len() + self.params.len()
    }

    /// Variable of state `i`.
    pub fn state_var(&self, i: usize) -> u32 {
        (1 + i) as u32
    }

    /// Variable of input `i`.
    pub fn input_var(&self, i: usize) -> u32 {
        (1 + self.states.len() + i) as u32
    }

    /// Variable of numeric parameter `i`.
    pub fn param_var(&self, i: usize) -> u32 {
        (1 + self.states.len() + self.inputs.len() + i) as u32
    }

    /// What variable `v` is.
    pub fn classify(&self, v: u32) -> VarKind {
        let v = v as usize;
        let (ns, ni) = (self.states.len(), self.inputs.len());
        if v == 0 {
            VarKind::Time
        } else if v <= ns {
            VarKind::State(v - 1)
        } else if v <= ns + ni {
            VarKind::Input(v - 1 - ns)
        } else {
            VarKind::Param(v - 1 - ns - ni)
        }
    }

    /// Packs `(t, x, u, p)` into a variable vector.
    pub fn pack(&self, t: f64, x: &[f64], u: &[f64], p: &[f64], vars: &mut Vec<f64>) {
        vars.clear();
        vars.push(t);
        vars.extend_from_slice(x);
        vars.extend_from_slice(u);
        vars.extend_from_slice(p);
    }
}

/// The kind of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarKind {
    /// Time `t`.
    Time,
    /// State number.
    State(usize),
    /// Input number.
    Input(usize),
    /// Numeric parameter number.
    Param(usize),
}
