//! Force elements, one per file: each lowers its spec entry (`lower`) and adds its generalized
//! force or body wrench to the [`Tree`] (`apply`), returning any potential energy it stores.
//! [`lower`] dispatches a spec force to its element.

pub mod body_torque;
pub mod coulomb;
pub mod dahl;
pub mod damper;
pub mod end_stop;
pub mod joint_torque;
pub mod lugre;
pub mod spring;
pub mod stick_slip;
pub mod wire_drive;

use std::collections::HashMap;

use gimbalgen_spec::{Force, Scalar};

use crate::error::CodegenError;
use crate::expr::Id;
use crate::formulas::Scope;
use crate::layout::Signal;
use crate::mechanics::spatial::V3;
use crate::mechanics::tree::Tree;

/// What a force element's lowering works on: the formulas' scope, the tree it loads, and what
/// the elements gather besides loads (stored energy, auxiliary-state rates, non-smooth terms).
pub struct LowerCx<'a> {
    /// The graph and the names in scope.
    pub scope: Scope,
    /// The tree the loads act on.
    pub tree: Tree,
    /// The link carrying each body, by body name.
    pub body_link: &'a HashMap<&'a str, usize>,
    /// The state position of each auxiliary state, in force order.
    pub aux_states: &'a [usize],
    /// Potential energy of the elastic elements so far.
    pub spring_energy: Id,
    /// State position and rate expression of each auxiliary state lowered so far.
    pub aux: Vec<(usize, Id)>,
    /// Terms that are not differentiable everywhere.
    pub nonsmooth: Vec<String>,
    /// Outputs the elements add (a stick–slip friction's breakaway torque), after the spec's.
    pub outputs: Vec<(Signal, Id)>,
    /// The unit of a torque (`N m`).
    pub torque_unit: String,
}

impl LowerCx<'_> {
    /// A number or formula as an expression; an error names `path`.
    pub fn scalar(&mut self, s: &Scalar, path: &str) -> Result<Id, CodegenError> {
        self.scope.scalar(s, path)
    }

    /// Three numbers or formulas.
    pub fn vec3(&mut self, v: &[Scalar; 3], path: &str) -> Result<V3, CodegenError> {
        self.scope.vec3(v, path)
    }

    /// Index in the tree of the coordinate `name` that the element at `path` acts on.
    pub fn coord(&self, name: &str, path: &str) -> Result<usize, CodegenError> {
        self.tree
            .coords
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(|| {
                CodegenError::field(
                    format!("{path}.coordinate"),
                    format!("unknown coordinate `{name}`"),
                )
            })
    }

    /// The link carrying body `name`, named in field `path`.
    pub fn body(&self, name: &str, path: &str) -> Result<usize, CodegenError> {
        self.body_link
            .get(name)
            .copied()
            .ok_or_else(|| CodegenError::field(path.to_string(), format!("unknown body `{name}`")))
    }

    /// Adds `energy` to the stored potential energy.
    pub fn store(&mut self, energy: Id) {
        self.spring_energy = self.scope.graph.add(self.spring_energy, energy);
    }
}

/// The internal inputs of the hybrid elements among `forces`, after the spec's inputs, with the
/// torque unit `torque`: two per stick–slip friction, one per impact end stop.
pub fn hybrid_inputs(forces: &[Force], torque: &str) -> Vec<Signal> {
    let mut inputs = Vec::new();
    for force in forces {
        match force {
            Force::StickSlip { coordinate, .. } => {
                inputs.extend(stick_slip::inputs(coordinate, torque));
            }
            Force::EndStop {
                coordinate,
                stiffness: None,
                ..
            } => inputs.push(end_stop::input(coordinate, torque)),
            _ => {}
        }
    }
    inputs
}

/// Lowers `forces[i]` (at `path`) into `cx`: one arm per element, each its file's `lower`.
pub fn lower(cx: &mut LowerCx, path: &str, force: &Force) -> Result<(), CodegenError> {
    match force {
        Force::Spring {
            coordinate,
            stiffness,
            rest,
        } => spring::lower(cx, path, coordinate, stiffness, rest),
        Force::Damper {
            coordinate,
            coefficient,
        } => damper::lower(cx, path, coordinate, coefficient),
        Force::Actuator { coordinate, torque } => {
            joint_torque::lower(cx, path, coordinate, (torque, "torque"))
        }
        Force::GeneralizedForce { coordinate, value } => {
            joint_torque::lower(cx, path, coordinate, (value, "value"))
        }
        Force::Dahl {
            coordinate,
            stiffness,
            breakaway,
            exponent,
            form,
            state,
            ..
        } => dahl::lower(
            cx,
            path,
            coordinate,
            state,
            [stiffness, breakaway, exponent],
            *form,
        ),
        Force::Lugre {
            coordinate,
            state,
            stiffness,
            micro_damping,
            viscous,
            coulomb,
            static_friction,
            stribeck,
            exponent,
            ..
        } => lugre::lower(
            cx,
            path,
            coordinate,
            state,
            [
                stiffness,
                micro_damping,
                viscous,
                coulomb,
                static_friction,
                stribeck,
            ],
            *exponent,
        ),
        Force::Coulomb {
            coordinate,
            torque,
            smoothing,
        } => coulomb::lower(cx, path, coordinate, torque, smoothing.as_ref()),
        Force::StickSlip {
            coordinate,
            static_torque,
            kinetic,
            viscous,
            stribeck_velocity,
        } => stick_slip::lower(
            cx,
            path,
            coordinate,
            stick_slip::Law {
                static_torque,
                kinetic,
                viscous,
                stribeck_velocity: stribeck_velocity.as_ref(),
            },
        ),
        Force::EndStop {
            coordinate,
            limits,
            restitution,
            stiffness,
            damping,
        } => end_stop::lower(
            cx,
            path,
            coordinate,
            *limits,
            *restitution,
            stiffness.as_ref().map(|k| (k, damping.as_ref())),
        ),
        Force::WireDrive {
            wheels,
            segments,
            damping,
            pretension,
        } => wire_drive::lower(cx, path, wheels, segments, damping, pretension),
        Force::BodyTorque {
            body,
            torque,
            frame,
            reaction,
        } => body_torque::lower(cx, path, body, torque, *frame, reaction.as_deref()),
    }
}
