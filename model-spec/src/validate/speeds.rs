//! User-chosen generalized speeds: one per free coordinate, each the rate of a free coordinate
//! (each at most once) or a component of a body's angular velocity along a body axis, with the
//! components of one body linearly independent. Whether the speeds determine the coordinate
//! rates as a whole is the code generator's (numerical) check.

use super::Checker;
use crate::names::{Motion, NameRef};
use crate::suggest::did_you_mean;
use crate::types::{BodyRate, Spec};

/// Below this, unit axes count as parallel (|a × b|) or coplanar (|det|).
const DEPENDENT: f64 = 1e-9;

/// A body-rate speed with a valid body and axis.
struct Component {
    /// Its index in `speeds`.
    speed: usize,
    /// The body.
    body: usize,
    /// The unit axis.
    axis: [f64; 3],
}

impl Checker<'_> {
    /// `speeds`: one per free coordinate, each well formed.
    pub(super) fn speeds(&mut self) {
        let spec = self.spec;
        if spec.speeds.is_empty() {
            return;
        }
        let coordinates = spec.coordinates();
        let free: Vec<&str> = coordinates
            .iter()
            .filter(|c| c.motion == Motion::Free)
            .map(|c| c.name)
            .collect();
        if spec.speeds.len() != free.len() {
            let listed: Vec<String> = free.iter().map(|c| format!("`{c}`")).collect();
            self.report(
                "speeds",
                format!(
                    "{} speed{} given, but the model has {} free coordinate{}{}: give exactly one \
                     speed per free coordinate, or omit `speeds` to use the rates \
                     `<coordinate>_dot`",
                    spec.speeds.len(),
                    if spec.speeds.len() == 1 { "" } else { "s" },
                    free.len(),
                    if free.len() == 1 { "" } else { "s" },
                    if free.is_empty() {
                        String::new()
                    } else {
                        format!(" ({})", listed.join(", "))
                    },
                ),
            );
        }
        let mut components: Vec<Component> = Vec::new();
        for (i, speed) in spec.speeds.iter().enumerate() {
            let name = &speed.name;
            match (&speed.rate_of, &speed.body_rate) {
                (None, None) => self.report(
                    format!("speeds[{i}]"),
                    format!(
                        "speed `{name}` gives neither `rate_of` nor `body_rate`; give one: \
                         `\"rate_of\": \"<free coordinate>\"` or `\"body_rate\": {{ \"body\": \
                         \"<body>\", \"axis\": \"x\" }}`"
                    ),
                ),
                (Some(_), Some(_)) => self.report(
                    format!("speeds[{i}]"),
                    format!(
                        "speed `{name}` gives both `rate_of` and `body_rate`; a speed is one of \
                         the two: remove the other"
                    ),
                ),
                (Some(coordinate), None) => self.rate_of(i, coordinate, &free),
                (None, Some(rate)) => {
                    if let Some(component) = self.body_rate(i, rate) {
                        self.independent(&component, &components);
                        components.push(component);
                    }
                }
            }
        }
    }

    /// `speeds[i].rate_of`: a free coordinate whose rate no earlier speed is.
    fn rate_of(&mut self, i: usize, name: &str, free: &[&str]) {
        let spec = self.spec;
        let path = format!("speeds[{i}].rate_of");
        let earlier = spec.speeds[..i]
            .iter()
            .position(|s| s.rate_of.as_deref() == Some(name) && s.body_rate.is_none());
        if free.contains(&name) {
            if let Some(j) = earlier {
                self.report(
                    path,
                    format!(
                        "the rate of `{name}` is already speeds[{j}] (`{}`); each free \
                         coordinate's rate may be a speed at most once",
                        spec.speeds[j].name
                    ),
                );
            }
            return;
        }
        let message = match self.resolve(name) {
            Some((NameRef::Coordinate(k), _)) => {
                let why = match spec.coordinates()[k].motion {
                    Motion::Locked(_) => "locked",
                    _ => "prescribed",
                };
                format!(
                    "`{name}` is {why}, so its rate is not a degree of freedom; `rate_of` names \
                     a free coordinate{}",
                    did_you_mean(name, free.iter().copied())
                )
            }
            Some((NameRef::Rate(k), _)) => format!(
                "`{name}` is the rate of `{c}`; `rate_of` names the coordinate itself: \"{c}\"",
                c = spec.coordinates()[k].name
            ),
            Some((NameRef::Body(_), _)) => format!(
                "`{name}` is a body, not a coordinate; for a component of its angular velocity \
                 use `\"body_rate\": {{ \"body\": \"{name}\", \"axis\": \"x\" }}`"
            ),
            _ => format!(
                "unknown coordinate `{name}`{}; `rate_of` names a free coordinate",
                did_you_mean(name, free.iter().copied())
            ),
        };
        self.report(path, message);
    }

    /// `speeds[i].body_rate`: a body a free coordinate turns, and an axis. Returns the
    /// component when both are valid.
    fn body_rate(&mut self, i: usize, rate: &BodyRate) -> Option<Component> {
        let spec = self.spec;
        let path = format!("speeds[{i}].body_rate.body");
        let name = rate.body.as_str();
        let body = if name == "base" {
            self.report(
                path,
                "the base does not turn (only its origin may accelerate), so its rate is zero; \
                 name a body",
            );
            None
        } else if let Some(b) = spec.body_index(name) {
            if turned_by_free_coordinate(spec, b) == Some(false) {
                self.report(
                    path,
                    format!(
                        "no free coordinate turns `{name}` (every joint from `base` to it is \
                         fixed, locked or prescribed), so its rate is not a degree of freedom; \
                         name a body that a free coordinate turns"
                    ),
                );
                None
            } else {
                Some(b)
            }
        } else {
            self.report(
                path,
                format!(
                    "unknown body `{name}`{}; `body_rate.body` names one of `bodies`",
                    did_you_mean(name, spec.bodies.iter().map(|b| b.name.as_str()))
                ),
            );
            None
        };
        let axis = self.axis(&format!("speeds[{i}].body_rate.axis"), &rate.axis);
        Some(Component {
            speed: i,
            body: body?,
            axis: axis?,
        })
    }

    /// A body-rate component is independent of the earlier ones of the same body: not
    /// parallel to one, not coplanar with two, and not a fourth.
    fn independent(&mut self, component: &Component, earlier: &[Component]) {
        let spec = self.spec;
        let same: Vec<&Component> = earlier
            .iter()
            .filter(|c| c.body == component.body)
            .collect();
        let body = &spec.bodies[component.body].name;
        let list = |cs: &[&Component]| {
            cs.iter()
                .map(|c| format!("speeds[{}] (`{}`)", c.speed, spec.speeds[c.speed].name))
                .collect::<Vec<_>>()
                .join(" and ")
        };
        let a = component.axis;
        let problem = if same.len() >= 3 {
            Some(format!(
                "`{body}` already has three rate speeds ({}), and an angular velocity has only \
                 three components",
                list(&same[..3])
            ))
        } else if let Some(c) = same.iter().find(|c| norm(cross(c.axis, a)) < DEPENDENT) {
            Some(format!(
                "this axis is parallel to that of {}, the same component of `{body}`'s angular \
                 velocity",
                list(&[c])
            ))
        } else if same.len() == 2 && dot(cross(same[0].axis, same[1].axis), a).abs() < DEPENDENT {
            Some(format!(
                "this axis lies in the plane of the axes of {}, so this component of `{body}`'s \
                 angular velocity follows from those two",
                list(&same)
            ))
        } else {
            None
        };
        if let Some(problem) = problem {
            self.report(
                format!("speeds[{}].body_rate.axis", component.speed),
                format!(
                    "{problem}; the speeds would not determine the coordinate rates: choose an \
                     axis independent of the others, or a speed of another kind"
                ),
            );
        }
    }
}

/// Whether a free coordinate is on the joints from `base` to body `body`; `None` when the
/// chain is broken (an unknown or later parent, already reported).
pub(super) fn turned_by_free_coordinate(spec: &Spec, body: usize) -> Option<bool> {
    let mut current = body;
    loop {
        let b = &spec.bodies[current];
        if b.joint
            .coordinates()
            .iter()
            .any(|c| c.motion() == Motion::Free)
        {
            return Some(true);
        }
        if b.parent == "base" {
            return Some(false);
        }
        // Parents come before children, so this walk ends.
        match spec.body_index(&b.parent) {
            Some(parent) if parent < current => current = parent,
            _ => return None,
        }
    }
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}
