//! The equations report's kinematics section: each body's angular velocity and centre-of-mass
//! velocity, as the derived model keeps them.

use super::{Lhs, Section, section};
use crate::expr::{Graph, Id};
use crate::model::DerivedModel;

/// A body quantity the kinematics section gives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyQuantity {
    /// Angular velocity, in the body's axes.
    AngularVelocity,
    /// Velocity of the centre of mass, in the body's axes.
    ComVelocity,
}

/// The kinematics section: each body's angular velocity and, when it has mass, its centre of
/// mass velocity, both in the body's axes and relative to the base frame, in the coordinates
/// and their rates.
pub(super) fn kinematics(model: &DerivedModel, graph: &mut Graph) -> Section {
    let mut eqs: Vec<(Lhs, Id)> = Vec::new();
    for body in &model.kinematics {
        let mut quantities = vec![(BodyQuantity::AngularVelocity, body.angular_velocity)];
        if let Some(v) = body.com_velocity {
            quantities.push((BodyQuantity::ComVelocity, v));
        }
        for (quantity, v) in quantities {
            for (axis, id) in v.into_iter().enumerate() {
                let lhs = Lhs::Body {
                    quantity,
                    body: body.body.clone(),
                    axis,
                };
                eqs.push((lhs, id));
            }
        }
    }
    let l = &model.layout;
    let rates: Vec<&str> = l
        .coordinate_states
        .iter()
        .map(|&s| l.states[s].name.as_str())
        .collect();
    let text = if rates.is_empty() {
        "Each body's angular velocity omega and centre-of-mass velocity v (for bodies with mass), \
         in the body's axes and relative to the base frame."
            .to_string()
    } else {
        format!(
            "Each body's angular velocity omega and centre-of-mass velocity v (for bodies with \
             mass), in the body's axes and relative to the base frame, in the coordinates and \
             their rates ({}_dot is the rate of {}).",
            rates[0], rates[0]
        )
    };
    section(graph, "Kinematics", text, eqs)
}
