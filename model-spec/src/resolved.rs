//! The resolved view of a validated spec: what validation established, in the form the code
//! generator consumes — the coordinates in tree order with their unit axes and motion, each
//! body's parent, the free coordinates, the generalized speeds with their definitions, the
//! auxiliary states, the state order and the frame of the base's motion.
//!
//! Only [`crate::validate`] builds it, and only for a spec that passed, so every name in it is
//! known and every index in range.

use crate::names::{CoordinateInfo, Motion};
use crate::requirements::Requirement;
use crate::types::{Spec, Speed};

/// A validated spec, resolved. Returned by [`crate::validate`].
#[derive(Debug, Clone)]
pub struct Resolved<'a> {
    /// The spec itself (for its formulas).
    pub spec: &'a Spec,
    /// Every joint coordinate in tree order ([`Spec::coordinates`]).
    pub coordinates: Vec<ResolvedCoordinate<'a>>,
    /// The parent of each body: `None` for the base, else a body declared before it.
    pub parents: Vec<Option<usize>>,
    /// The free coordinates in tree order, as indices into `coordinates`.
    pub free: Vec<usize>,
    /// The generalized speeds, one per free coordinate, in speed order.
    pub speeds: Vec<ResolvedSpeed<'a>>,
    /// The auxiliary states (of the nonlinear Dahl and the LuGre frictions), in force order.
    pub auxiliary: Vec<AuxiliaryState<'a>>,
    /// The state vector: what each position holds.
    pub states: Vec<StateRef>,
    /// The body whose axes the base's acceleration and velocity are in; `None` for base axes.
    pub base_frame: Option<usize>,
    /// The physical requirements on parameter values validation checked at the defaults,
    /// for checking values from elsewhere.
    pub requirements: Vec<Requirement>,
}

/// A joint coordinate with its axis resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResolvedCoordinate<'a> {
    /// Name, body, place in its joint, motion and initial value.
    pub info: CoordinateInfo<'a>,
    /// The unit rotation axis, in the frame left by the rotation before it.
    pub axis: [f64; 3],
}

/// A generalized speed with its definition resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct ResolvedSpeed<'a> {
    /// Its name (a state).
    pub name: String,
    /// What it is.
    pub kind: SpeedKind,
    /// The spec's `speeds` entry; `None` for the implicit rates `<coordinate>_dot`.
    pub declared: Option<&'a Speed>,
}

/// What a generalized speed is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpeedKind {
    /// The rate of free coordinate number `.0` (an index into [`Resolved::free`]).
    RateOf(usize),
    /// The component along the unit `axis` (in the body's axes) of body `body`'s angular
    /// velocity.
    BodyRate {
        /// The body.
        body: usize,
        /// Unit axis in the body's axes.
        axis: [f64; 3],
    },
}

/// An auxiliary state: the friction torque of a nonlinear Dahl friction, or the bristle
/// deflection of a LuGre friction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuxiliaryState<'a> {
    /// Index in `forces` of the force that declares it.
    pub force: usize,
    /// Its name.
    pub name: &'a str,
    /// Initial value (0 unless given).
    pub initial: f64,
}

/// What a position of the state vector holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StateRef {
    /// Free coordinate number `.0` (an index into [`Resolved::free`]).
    Coordinate(usize),
    /// Generalized speed number `.0`.
    Speed(usize),
    /// Auxiliary state number `.0`.
    Auxiliary(usize),
}

impl<'a> Resolved<'a> {
    /// The resolved view of `spec`, which passed validation (so each lookup below succeeds).
    pub(crate) fn of_valid(spec: &'a Spec) -> Resolved<'a> {
        const VALID: &str = "a validated spec";
        let coordinates: Vec<ResolvedCoordinate> = spec
            .coordinates()
            .into_iter()
            .map(|info| ResolvedCoordinate {
                info,
                axis: info.axis.direction().expect(VALID),
            })
            .collect();
        let parents = spec
            .bodies
            .iter()
            .map(|b| match b.parent.as_str() {
                "base" => None,
                p => Some(spec.body_index(p).expect(VALID)),
            })
            .collect();
        let free: Vec<usize> = (0..coordinates.len())
            .filter(|&i| coordinates[i].info.motion == Motion::Free)
            .collect();
        let speeds: Vec<ResolvedSpeed> = if spec.speeds.is_empty() {
            free.iter()
                .enumerate()
                .map(|(k, &i)| ResolvedSpeed {
                    name: coordinates[i].info.rate_name(),
                    kind: SpeedKind::RateOf(k),
                    declared: None,
                })
                .collect()
        } else {
            let free_index = |name: &str| {
                free.iter()
                    .position(|&i| coordinates[i].info.name == name)
                    .expect(VALID)
            };
            spec.speeds
                .iter()
                .map(|s| ResolvedSpeed {
                    name: s.name.clone(),
                    kind: match (&s.rate_of, &s.body_rate) {
                        (Some(c), None) => SpeedKind::RateOf(free_index(c)),
                        (None, Some(r)) => SpeedKind::BodyRate {
                            body: spec.body_index(&r.body).expect(VALID),
                            axis: r.axis.direction().expect(VALID),
                        },
                        _ => unreachable!("{VALID} gives one of `rate_of` and `body_rate`"),
                    },
                    declared: Some(s),
                })
                .collect()
        };
        let auxiliary: Vec<AuxiliaryState> = spec
            .auxiliary_states()
            .into_iter()
            .map(|(force, name)| AuxiliaryState {
                force,
                name,
                initial: match &spec.forces[force] {
                    crate::types::Force::Dahl { initial, .. }
                    | crate::types::Force::Lugre { initial, .. } => initial.unwrap_or(0.0),
                    _ => unreachable!("an auxiliary state belongs to a Dahl or LuGre friction"),
                },
            })
            .collect();
        let default: Vec<StateRef> = (0..free.len())
            .map(StateRef::Coordinate)
            .chain((0..speeds.len()).map(StateRef::Speed))
            .chain((0..auxiliary.len()).map(StateRef::Auxiliary))
            .collect();
        let states = match &spec.states {
            None => default,
            Some(names) => {
                let natural = spec.default_state_order();
                names
                    .iter()
                    .map(|n| default[natural.iter().position(|m| m == n).expect(VALID)])
                    .collect()
            }
        };
        let base_frame = match spec.base.frame.as_deref() {
            None | Some("base") => None,
            Some(name) => Some(spec.body_index(name).expect(VALID)),
        };
        Resolved {
            spec,
            coordinates,
            parents,
            free,
            speeds,
            auxiliary,
            states,
            base_frame,
            requirements: Vec::new(),
        }
    }

    /// The position in the state vector of `state`.
    pub fn position(&self, state: StateRef) -> usize {
        self.states
            .iter()
            .position(|&s| s == state)
            .expect("every state has a position")
    }
}
