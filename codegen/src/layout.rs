//! The variable layout of a derived model: variable 0 is `t`, then the states, the inputs and
//! the numeric parameters; the names, units and docs of each signal and parameter; the default
//! initial state; and where the coordinates, speeds and auxiliary states sit in the state.
//! [`Layout::of`] reads it off the validated spec's resolved view.

use gimbalgen_spec::{Axis, Force, Resolved, ResolvedCoordinate, Scalar, SpeedKind, StateRef};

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
    /// The state index of each auxiliary state (Dahl friction torques, LuGre deflections).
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

impl Layout {
    /// The layout of a validated spec: its states in the state order with names, units and
    /// docs, its inputs and numeric parameters, the default initial state, and where each free
    /// coordinate, speed and auxiliary state sits.
    pub fn of(resolved: &Resolved) -> Layout {
        let spec = resolved.spec;
        let (mut states, mut initial) = (Vec::new(), Vec::new());
        for &state in &resolved.states {
            let (signal, x0) = match state {
                StateRef::Coordinate(k) => {
                    let c = &resolved.coordinates[resolved.free[k]];
                    (
                        signal(c.info.name, "rad", &joint_angle(resolved, c)),
                        c.info.initial,
                    )
                }
                StateRef::Speed(k) => {
                    let s = &resolved.speeds[k];
                    let rate = match s.kind {
                        SpeedKind::RateOf(j) => {
                            let c = &resolved.coordinates[resolved.free[j]].info;
                            format!("rate of `{}`", c.name)
                        }
                        _ => "generalized speed".to_string(),
                    };
                    let (unit, doc) = match s.declared {
                        Some(d) => (d.unit.as_str(), d.doc.as_str()),
                        None => ("rad/s", ""),
                    };
                    let unit = if unit.is_empty() { "rad/s" } else { unit };
                    let doc = if doc.is_empty() { rate.as_str() } else { doc };
                    (signal(&s.name, unit, doc), 0.0)
                }
                StateRef::Auxiliary(k) => {
                    let a = &resolved.auxiliary[k];
                    if let Force::Lugre { .. } = spec.forces[a.force] {
                        // a deflection of the joint coordinate, an angle
                        (signal(a.name, "rad", "LuGre bristle deflection"), a.initial)
                    } else {
                        let unit = torque_unit(spec);
                        (signal(a.name, &unit, "Dahl friction torque"), a.initial)
                    }
                }
            };
            states.push(signal);
            initial.push(x0);
        }
        let nf = resolved.free.len();
        let position = |r: StateRef| resolved.position(r);
        Layout {
            states,
            inputs: spec
                .inputs
                .iter()
                .map(|i| signal(&i.name, &i.unit, &i.doc))
                .chain(crate::forces::hybrid_inputs(
                    &spec.forces,
                    &torque_unit(spec),
                ))
                .collect(),
            params: spec
                .parameters
                .iter()
                .filter_map(|p| match p.value {
                    Scalar::Number(default) => Some(ParamInfo {
                        name: p.name.clone(),
                        unit: p.unit.clone(),
                        doc: p.doc.clone(),
                        default,
                    }),
                    Scalar::Formula(_) => None,
                })
                .collect(),
            initial,
            n_speeds: nf,
            coordinate_states: (0..nf).map(|k| position(StateRef::Coordinate(k))).collect(),
            speed_states: (0..nf).map(|k| position(StateRef::Speed(k))).collect(),
            aux_states: (0..resolved.auxiliary.len())
                .map(|k| position(StateRef::Auxiliary(k)))
                .collect(),
        }
    }
}

/// What a free coordinate measures: `angle of `camera` relative to `yoke` about y`.
fn joint_angle(resolved: &Resolved, c: &ResolvedCoordinate) -> String {
    let bodies = &resolved.spec.bodies;
    let parent = resolved.parents[c.info.body].map_or("base", |p| bodies[p].name.as_str());
    let axis = match c.info.axis {
        Axis::Named(name) => name.clone(),
        Axis::Vector(v) => format!("{v:?}"),
    };
    let body = &bodies[c.info.body].name;
    let in_joint = resolved
        .coordinates
        .iter()
        .filter(|o| o.info.body == c.info.body);
    if in_joint.count() == 1 {
        format!("angle of `{body}` relative to `{parent}` about {axis}")
    } else {
        let k = c.info.index_in_joint + 1;
        format!("rotation {k} of the joint of `{body}` on `{parent}`, about {axis}")
    }
}

/// A torque's unit: the unit system's force times its length, as `N m` or `lb ft`.
pub fn torque_unit(spec: &gimbalgen_spec::Spec) -> String {
    let (length, _, force, _) = spec.units.names();
    format!("{force} {length}")
}

fn signal(name: &str, unit: &str, doc: &str) -> Signal {
    Signal {
        name: name.to_string(),
        unit: unit.to_string(),
        doc: doc.to_string(),
    }
}
