//! Views of a spec for the code generator: the coordinates in tree order with their motion,
//! the speeds and the state order, what each name in a formula refers to, body and parent
//! indices, axis directions.
//!
//! These read the spec as written; on a spec that passed [`crate::validate`] they are complete
//! and unambiguous (every name declared once, parents before children).

use crate::types::{Axis, Coordinate, DahlForm, Force, Joint, JointKind, Prescribed, Scalar, Spec};

/// The suffix that names a coordinate's rate in formulas: `theta_dot`.
pub const RATE_SUFFIX: &str = "_dot";

/// Names no declaration may take: time, the gravity constant, pi and the tree root.
pub const RESERVED_NAMES: [&str; 4] = ["t", "g", "pi", "base"];

/// How a coordinate moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion<'a> {
    /// A degree of freedom: part of the state.
    Free,
    /// Position, rate and acceleration given as formulas of parameters, inputs and `t`.
    Prescribed(&'a Prescribed),
    /// Fixed at this angle, a formula of parameters.
    Locked(&'a Scalar),
}

/// A joint coordinate with where it sits in the tree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoordinateInfo<'a> {
    /// Its name (its rate is [`CoordinateInfo::rate_name`]).
    pub name: &'a str,
    /// Index of the body whose joint it belongs to.
    pub body: usize,
    /// Position in that joint's rotation sequence (0 for a revolute).
    pub index_in_joint: usize,
    /// The axis it rotates about, in the frame left by the rotation before it.
    pub axis: &'a Axis,
    /// Free, prescribed or locked.
    pub motion: Motion<'a>,
    /// Initial value for simulations (0 unless the spec gives one).
    pub initial: f64,
}

impl CoordinateInfo<'_> {
    /// The name of its rate in formulas: `<name>_dot`.
    pub fn rate_name(&self) -> String {
        format!("{}{RATE_SUFFIX}", self.name)
    }
}

/// What a name in a formula refers to. Indices count in declaration order; coordinate indices
/// count in [`Spec::coordinates`] order, speed indices in `speeds`, force indices in `forces`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NameRef {
    /// `g`, the gravity constant of the unit system.
    Gravity,
    /// `t`, time.
    Time,
    /// A parameter.
    Parameter(usize),
    /// An input.
    Input(usize),
    /// A joint coordinate.
    Coordinate(usize),
    /// A coordinate's rate, `<coordinate>_dot`.
    Rate(usize),
    /// A user-chosen generalized speed, `speeds[i]`.
    Speed(usize),
    /// The friction-torque state of the Dahl friction `forces[i]`. Usable in formulas only when
    /// its form is nonlinear (the linear form has no state).
    DahlState(usize),
    /// The bristle-deflection state of the LuGre friction `forces[i]`.
    LugreState(usize),
    /// A body (not usable in formulas).
    Body(usize),
    /// An output (not usable in formulas).
    Output(usize),
}

/// A name declared in the spec and the field that declares it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Declaration<'a> {
    /// The name.
    pub name: &'a str,
    /// Field path of the declaration, e.g. `parameters[2].name`.
    pub path: String,
    /// What it declares.
    pub what: NameRef,
}

impl Joint {
    /// Its rotation axes, in rotation order (none for a fixed joint).
    pub fn axes(&self) -> &[Axis] {
        match &self.kind {
            JointKind::Revolute { axis, .. } => std::slice::from_ref(axis),
            JointKind::Universal { axes, .. } => axes,
            JointKind::Gimbal { axes, .. } => axes,
            JointKind::Fixed => &[],
        }
    }

    /// Its coordinates, in rotation order (none for a fixed joint).
    pub fn coordinates(&self) -> &[Coordinate] {
        match &self.kind {
            JointKind::Revolute { coordinate, .. } => std::slice::from_ref(coordinate),
            JointKind::Universal { coordinates, .. } => coordinates,
            JointKind::Gimbal { coordinates, .. } => coordinates,
            JointKind::Fixed => &[],
        }
    }
}

impl Coordinate {
    /// Its name.
    pub fn name(&self) -> &str {
        match self {
            Coordinate::Free(name) => name,
            Coordinate::Detailed(spec) => &spec.name,
        }
    }

    /// How it moves. (A spec giving both `prescribed` and `locked` fails validation; this
    /// reads it as prescribed.)
    pub fn motion(&self) -> Motion<'_> {
        match self {
            Coordinate::Free(_) => Motion::Free,
            Coordinate::Detailed(spec) => match (&spec.prescribed, &spec.locked) {
                (Some(prescribed), _) => Motion::Prescribed(prescribed),
                (None, Some(angle)) => Motion::Locked(angle),
                (None, None) => Motion::Free,
            },
        }
    }

    /// Initial value for simulations (0 unless given).
    pub fn initial(&self) -> f64 {
        match self {
            Coordinate::Free(_) => 0.0,
            Coordinate::Detailed(spec) => spec.initial.unwrap_or(0.0),
        }
    }
}

impl Axis {
    /// The unit direction, or `None` for an unknown axis name or a zero or non-finite vector.
    pub fn direction(&self) -> Option<[f64; 3]> {
        let v = match self {
            Axis::Named(name) => match name.as_str() {
                "x" => [1.0, 0.0, 0.0],
                "y" => [0.0, 1.0, 0.0],
                "z" => [0.0, 0.0, 1.0],
                "-x" => [-1.0, 0.0, 0.0],
                "-y" => [0.0, -1.0, 0.0],
                "-z" => [0.0, 0.0, -1.0],
                _ => return None,
            },
            Axis::Vector(v) => *v,
        };
        let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        (norm.is_finite() && norm > 0.0).then(|| [v[0] / norm, v[1] / norm, v[2] / norm])
    }
}

impl Spec {
    /// Every joint coordinate in tree order: bodies in declaration order, each joint's
    /// coordinates in rotation order.
    pub fn coordinates(&self) -> Vec<CoordinateInfo<'_>> {
        let mut out = Vec::new();
        for (body, b) in self.bodies.iter().enumerate() {
            for (index_in_joint, (coordinate, axis)) in
                b.joint.coordinates().iter().zip(b.joint.axes()).enumerate()
            {
                out.push(CoordinateInfo {
                    name: coordinate.name(),
                    body,
                    index_in_joint,
                    axis,
                    motion: coordinate.motion(),
                    initial: coordinate.initial(),
                });
            }
        }
        out
    }

    /// Index of the body with this name.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Index of the parent of body `body`; `None` when the parent is the base (or unknown, or
    /// `body` is out of range).
    pub fn parent_index(&self, body: usize) -> Option<usize> {
        self.body_index(&self.bodies.get(body)?.parent)
    }

    /// Every declared name with the field that declares it, in file order: parameters,
    /// inputs, bodies (each followed by its coordinates), Dahl and LuGre friction states, outputs,
    /// speeds.
    pub fn declarations(&self) -> Vec<Declaration<'_>> {
        let mut out = Vec::new();
        for (i, p) in self.parameters.iter().enumerate() {
            out.push(Declaration {
                name: &p.name,
                path: format!("parameters[{i}].name"),
                what: NameRef::Parameter(i),
            });
        }
        for (i, input) in self.inputs.iter().enumerate() {
            out.push(Declaration {
                name: &input.name,
                path: format!("inputs[{i}].name"),
                what: NameRef::Input(i),
            });
        }
        let mut k = 0;
        for (i, body) in self.bodies.iter().enumerate() {
            out.push(Declaration {
                name: &body.name,
                path: format!("bodies[{i}].name"),
                what: NameRef::Body(i),
            });
            for (j, coordinate) in body.joint.coordinates().iter().enumerate() {
                let mut path = coordinate_path(i, &body.joint, j);
                if let Coordinate::Detailed(_) = coordinate {
                    path.push_str(".name");
                }
                out.push(Declaration {
                    name: coordinate.name(),
                    path,
                    what: NameRef::Coordinate(k),
                });
                k += 1;
            }
        }
        for (i, force) in self.forces.iter().enumerate() {
            let what = match force {
                Force::Dahl { state, .. } => Some((state, NameRef::DahlState(i))),
                Force::Lugre { state, .. } => Some((state, NameRef::LugreState(i))),
                _ => None,
            };
            if let Some((state, what)) = what {
                out.push(Declaration {
                    name: state,
                    path: format!("forces[{i}].state"),
                    what,
                });
            }
        }
        for (i, output) in self.outputs.iter().enumerate() {
            out.push(Declaration {
                name: &output.name,
                path: format!("outputs[{i}].name"),
                what: NameRef::Output(i),
            });
        }
        for (i, speed) in self.speeds.iter().enumerate() {
            out.push(Declaration {
                name: &speed.name,
                path: format!("speeds[{i}].name"),
                what: NameRef::Speed(i),
            });
        }
        out
    }

    /// Whether `forces[i]` is a Dahl friction of the nonlinear form (one with a state).
    pub fn is_nonlinear_dahl(&self, i: usize) -> bool {
        matches!(
            self.forces.get(i),
            Some(Force::Dahl {
                form: DahlForm::Nonlinear,
                ..
            })
        )
    }

    /// The names of the generalized speeds, in order: the `speeds` when given, else the rates
    /// `<coordinate>_dot` of the free coordinates in tree order.
    pub fn speed_names(&self) -> Vec<String> {
        if self.speeds.is_empty() {
            self.coordinates()
                .iter()
                .filter(|c| c.motion == Motion::Free)
                .map(CoordinateInfo::rate_name)
                .collect()
        } else {
            self.speeds.iter().map(|s| s.name.clone()).collect()
        }
    }

    /// The auxiliary states, in force order, each with the index in `forces` of the force that
    /// declares it: the `state` of every nonlinear Dahl friction and every LuGre friction.
    pub fn auxiliary_states(&self) -> Vec<(usize, &str)> {
        self.forces
            .iter()
            .enumerate()
            .filter_map(|(i, force)| match force {
                Force::Dahl {
                    state,
                    form: DahlForm::Nonlinear,
                    ..
                } => Some((i, state.as_str())),
                Force::Lugre { state, .. } => Some((i, state.as_str())),
                _ => None,
            })
            .collect()
    }

    /// The state names in the default order: the free coordinates in tree order, then the
    /// speeds ([`Spec::speed_names`]), then the auxiliary states.
    pub fn default_state_order(&self) -> Vec<String> {
        let mut out: Vec<String> = self
            .coordinates()
            .iter()
            .filter(|c| c.motion == Motion::Free)
            .map(|c| c.name.to_string())
            .collect();
        out.extend(self.speed_names());
        out.extend(self.auxiliary_states().iter().map(|(_, s)| s.to_string()));
        out
    }

    /// The state vector's names in order: `states` when given, else
    /// [`Spec::default_state_order`]. (On a valid spec the two hold the same names.)
    pub fn state_names(&self) -> Vec<String> {
        match &self.states {
            Some(states) => states.clone(),
            None => self.default_state_order(),
        }
    }

    /// What `name` refers to in a formula: `t`, `g`, a declared name (the first, should it be
    /// declared twice: a parameter, input, coordinate, speed, Dahl state, body or output) or a
    /// coordinate rate `<coordinate>_dot`.
    pub fn lookup_name(&self, name: &str) -> Option<NameRef> {
        match name {
            "t" => return Some(NameRef::Time),
            "g" => return Some(NameRef::Gravity),
            _ => {}
        }
        let declarations = self.declarations();
        if let Some(d) = declarations.iter().find(|d| d.name == name) {
            return Some(d.what);
        }
        let coordinate = name.strip_suffix(RATE_SUFFIX)?;
        declarations.iter().find_map(|d| match d.what {
            NameRef::Coordinate(k) if d.name == coordinate => Some(NameRef::Rate(k)),
            _ => None,
        })
    }
}

/// Field path of coordinate `k` of body `body`'s joint: `bodies[0].joint.coordinate` for a
/// revolute, `bodies[0].joint.coordinates[k]` otherwise.
pub(crate) fn coordinate_path(body: usize, joint: &Joint, k: usize) -> String {
    match joint.kind {
        JointKind::Revolute { .. } => format!("bodies[{body}].joint.coordinate"),
        _ => format!("bodies[{body}].joint.coordinates[{k}]"),
    }
}

/// Field path of axis `k` of body `body`'s joint.
pub(crate) fn axis_path(body: usize, joint: &Joint, k: usize) -> String {
    match joint.kind {
        JointKind::Revolute { .. } => format!("bodies[{body}].joint.axis"),
        _ => format!("bodies[{body}].joint.axes[{k}]"),
    }
}
