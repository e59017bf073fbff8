//! Force elements (on a free coordinate, or a torque on a body), the numbers of a Dahl
//! friction, and outputs. A number that depends only on parameters and has a physical bound
//! (a damping coefficient, a friction torque, a wheel radius, ...) is a [`Rule::Bound`]
//! requirement.

use super::formulas::Scope;
use super::{Checker, short};
use crate::names::{Motion, NameRef};
use crate::requirements::Rule;
use crate::suggest::did_you_mean;
use crate::types::{DahlForm, Force, Scalar, Wheel};

impl Checker<'_> {
    /// `forces[i]`: what each acts on, and its formulas; one arm per element.
    pub(super) fn forces(&mut self) {
        let spec = self.spec;
        for (i, force) in spec.forces.iter().enumerate() {
            match force {
                Force::Spring {
                    coordinate,
                    stiffness,
                    rest,
                } => self.on_coordinate(
                    i,
                    "a spring",
                    coordinate,
                    &[("stiffness", stiffness), ("rest", rest)],
                ),
                Force::Damper {
                    coordinate,
                    coefficient,
                } => {
                    let path = format!("forces[{i}].coordinate");
                    self.force_coordinate(&path, "a damper", coordinate);
                    self.bound(
                        coefficient,
                        format!("forces[{i}].coefficient"),
                        (0.0, false),
                        "a damping coefficient cannot be negative (it would feed energy in)",
                    );
                }
                Force::Actuator { coordinate, torque } => {
                    self.on_coordinate(i, "an actuator", coordinate, &[("torque", torque)])
                }
                Force::Dahl {
                    coordinate,
                    stiffness,
                    breakaway,
                    exponent,
                    form,
                    initial,
                    ..
                } => {
                    let path = format!("forces[{i}].coordinate");
                    self.force_coordinate(&path, "Dahl friction", coordinate);
                    self.dahl(i, [stiffness, breakaway, exponent], *form, *initial);
                }
                Force::Lugre {
                    coordinate,
                    stiffness,
                    micro_damping,
                    viscous,
                    coulomb,
                    static_friction,
                    stribeck,
                    exponent,
                    initial,
                    ..
                } => {
                    let path = format!("forces[{i}].coordinate");
                    self.force_coordinate(&path, "LuGre friction", coordinate);
                    let numbers = [
                        stiffness,
                        micro_damping,
                        viscous,
                        coulomb,
                        static_friction,
                        stribeck,
                    ];
                    self.lugre(i, numbers, *exponent, *initial);
                }
                Force::Coulomb {
                    coordinate,
                    torque,
                    smoothing,
                } => self.coulomb(i, coordinate, torque, smoothing.as_ref()),
                Force::StickSlip {
                    coordinate,
                    static_torque,
                    kinetic,
                    viscous,
                    stribeck_velocity,
                } => self.stick_slip(
                    i,
                    coordinate,
                    [static_torque, kinetic, viscous],
                    stribeck_velocity.as_ref(),
                ),
                Force::EndStop {
                    coordinate,
                    limits,
                    restitution,
                    stiffness,
                    damping,
                } => self.end_stop(
                    i,
                    coordinate,
                    *limits,
                    *restitution,
                    [stiffness.as_ref(), damping.as_ref()],
                ),
                Force::WireDrive {
                    wheels,
                    segments,
                    damping,
                    pretension,
                } => self.wire_drive(i, wheels, segments, damping, pretension),
                Force::GeneralizedForce { coordinate, value } => {
                    self.on_coordinate(i, "a generalized force", coordinate, &[("value", value)])
                }
                Force::BodyTorque {
                    body,
                    torque,
                    reaction,
                    ..
                } => {
                    self.torque_bodies(i, body, reaction.as_deref());
                    for (k, component) in torque.iter().enumerate() {
                        let path = format!("forces[{i}].torque[{k}]");
                        self.value(component, &path, Scope::State);
                    }
                }
            }
        }
    }

    /// `forces[i]`, `kind` on `coordinate` (a spring, damper, ...): the coordinate, then the
    /// element's formulas (field name, value).
    fn on_coordinate(
        &mut self,
        i: usize,
        kind: &str,
        coordinate: &str,
        formulas: &[(&str, &Scalar)],
    ) {
        self.force_coordinate(&format!("forces[{i}].coordinate"), kind, coordinate);
        for (field, value) in formulas {
            self.value(value, &format!("forces[{i}].{field}"), Scope::State);
        }
    }

    /// `forces[i]`, a Coulomb friction: its coordinate and formulas, and at the default
    /// parameter values a torque that is not negative and a smoothing rate that is positive (a
    /// negative one makes the friction feed energy in, zero divides by zero).
    fn coulomb(&mut self, i: usize, coordinate: &str, torque: &Scalar, smoothing: Option<&Scalar>) {
        self.force_coordinate(
            &format!("forces[{i}].coordinate"),
            "Coulomb friction",
            coordinate,
        );
        let path = |field: &str| format!("forces[{i}].{field}");
        self.bound(
            torque,
            path("torque"),
            (0.0, false),
            "a Coulomb friction torque cannot be negative (it would feed energy in)",
        );
        let Some(eps) = smoothing else { return };
        self.bound(
            eps,
            path("smoothing"),
            (0.0, true),
            "the smoothing rate of a Coulomb friction must be > 0 (the law is -C tanh(rate / \
             smoothing); leave it out for the exact sgn law)",
        );
    }

    /// `forces[i]`, a stick–slip friction: its coordinate and formulas, and at the default
    /// parameter values `static ≥ kinetic ≥ 0`, a viscous coefficient ≥ 0 and a Stribeck
    /// velocity > 0.
    fn stick_slip(
        &mut self,
        i: usize,
        coordinate: &str,
        [fs, fk, viscous]: [&Scalar; 3],
        stribeck: Option<&Scalar>,
    ) {
        let path = |field: &str| format!("forces[{i}].{field}");
        self.force_coordinate(&path("coordinate"), "stick–slip friction", coordinate);
        let fs = self.value(fs, &path("static"), Scope::State);
        let fk = self.value(fk, &path("kinetic"), Scope::State);
        if let Some(k) = fk.filter(|k| *k < 0.0) {
            self.report(
                path("kinetic"),
                format!(
                    "the kinetic friction torque cannot be negative, got {} (it would feed \
                     energy in)",
                    short(k)
                ),
            );
        }
        if let (Some(s), Some(k)) = (fs, fk)
            && s < k
        {
            self.report(
                path("static"),
                format!(
                    "the static (breakaway) torque {} is below the kinetic torque {}: a \
                     friction holds at least as much as it drags, so give static >= kinetic \
                     (equal for plain Coulomb friction)",
                    short(s),
                    short(k)
                ),
            );
        }
        if let Some(c) = self.value(viscous, &path("viscous"), Scope::State)
            && c < 0.0
        {
            self.report(
                path("viscous"),
                format!(
                    "the viscous coefficient cannot be negative, got {}",
                    short(c)
                ),
            );
        }
        if let Some(v) =
            stribeck.and_then(|v| self.value(v, &path("stribeck_velocity"), Scope::State))
            && v <= 0.0
        {
            self.report(
                path("stribeck_velocity"),
                format!(
                    "the Stribeck velocity must be > 0 rad/s, got {}; leave it out for a drop \
                     to the kinetic torque at any nonzero rate",
                    short(v)
                ),
            );
        }
    }

    /// `forces[i]`, end stops: the coordinate, finite limits `lower < upper`, and exactly one
    /// model: a restitution in [0, 1] (impact), or a positive stiffness with a damping ≥ 0
    /// (contact).
    fn end_stop(
        &mut self,
        i: usize,
        coordinate: &str,
        [lo, hi]: [f64; 2],
        restitution: Option<f64>,
        [stiffness, damping]: [Option<&Scalar>; 2],
    ) {
        let path = |field: &str| format!("forces[{i}].{field}");
        self.force_coordinate(&path("coordinate"), "an end stop", coordinate);
        if !(lo.is_finite() && hi.is_finite()) {
            self.report(
                path("limits"),
                "the limits must be finite numbers [lower, upper]",
            );
        } else if lo >= hi {
            self.report(
                path("limits"),
                format!(
                    "the lower limit {} must be below the upper limit {}: give [lower, upper]",
                    short(lo),
                    short(hi)
                ),
            );
        }
        match (restitution, stiffness) {
            (Some(e), None) if !(0.0..=1.0).contains(&e) => self.report(
                path("restitution"),
                format!(
                    "a coefficient of restitution is in [0, 1] (0: the coordinate stays at the \
                     stop, 1: it rebounds at the speed it hit), got {}",
                    short(e)
                ),
            ),
            (Some(_), None) if damping.is_some() => self.report(
                path("damping"),
                "`damping` belongs to the contact model (with `stiffness`); an impact with \
                 `restitution` has none",
            ),
            (Some(_), None) => {}
            (None, Some(k)) => {
                if let Some(k) = self.value(k, &path("stiffness"), Scope::State)
                    && k <= 0.0
                {
                    self.report(
                        path("stiffness"),
                        format!("the contact stiffness must be > 0, got {}", short(k)),
                    );
                }
                if let Some(c) = damping.and_then(|c| self.value(c, &path("damping"), Scope::State))
                    && c < 0.0
                {
                    self.report(
                        path("damping"),
                        format!("the contact damping cannot be negative, got {}", short(c)),
                    );
                }
            }
            _ => self.report(
                path("restitution"),
                "give an end stop either `restitution` (an impact at an event) or `stiffness` \
                 (a spring–damper contact), not both or neither",
            ),
        }
    }

    /// `forces[i]`, a wire drive: at least two wheels, each on a free coordinate with a
    /// positive radius and a sense of ±1, one nonnegative stiffness per segment (one segment
    /// per wheel), no damping or one nonnegative value per segment, and the pretension.
    fn wire_drive(
        &mut self,
        i: usize,
        wheels: &[Wheel],
        segments: &[Scalar],
        damping: &[Scalar],
        pretension: &Scalar,
    ) {
        let path = |field: &str| format!("forces[{i}].{field}");
        if wheels.len() < 2 {
            self.report(path("wheels"), "a wire drive needs at least two wheels");
        }
        if segments.len() != wheels.len() {
            self.report(
                path("segments"),
                format!(
                    "{} segments for {} wheels; give one stiffness per segment, \
                     segments[k] running from wheel k to wheel k + 1 (the last back to the first)",
                    segments.len(),
                    wheels.len()
                ),
            );
        }
        for (k, w) in wheels.iter().enumerate() {
            let wp = path(&format!("wheels[{k}]"));
            self.force_coordinate(
                &format!("{wp}.coordinate"),
                "a wire-drive wheel",
                &w.coordinate,
            );
            self.bound(
                &w.radius,
                format!("{wp}.radius"),
                (0.0, true),
                "a wheel radius must be positive (the radius at the wire)",
            );
            if w.sense != 1.0 && w.sense != -1.0 {
                self.report(
                    format!("{wp}.sense"),
                    format!("sense {} must be 1 or -1", w.sense),
                );
            }
        }
        for (k, s) in segments.iter().enumerate() {
            self.bound(
                s,
                path(&format!("segments[{k}]")),
                (0.0, false),
                "a segment stiffness (EA/S) cannot be negative",
            );
        }
        if !damping.is_empty() && damping.len() != segments.len() {
            self.report(
                path("damping"),
                format!(
                    "{} damping values for {} segments; give one per segment, or \
                     none",
                    damping.len(),
                    segments.len()
                ),
            );
        }
        for (k, c) in damping.iter().enumerate() {
            self.bound(
                c,
                path(&format!("damping[{k}]")),
                (0.0, false),
                "a segment damping cannot be negative (it would feed energy in)",
            );
        }
        self.value(pretension, &path("pretension"), Scope::State);
    }

    /// `forces[i]`, a Dahl friction: its formulas, and at the default parameter values a
    /// positive rest stiffness and breakaway torque, an exponent of at least 1, and an initial
    /// friction torque (nonlinear form only) strictly inside the breakaway band.
    fn dahl(&mut self, i: usize, numbers: [&Scalar; 3], form: DahlForm, initial: Option<f64>) {
        let path = |field: &str| format!("forces[{i}].{field}");
        let [stiffness, breakaway, exponent] = numbers;
        self.bound(
            stiffness,
            path("stiffness"),
            (0.0, true),
            "the rest stiffness of a Dahl friction must be > 0 (it is the slope dT/dq of the \
             friction torque at rest)",
        );
        let tc = self.bound(
            breakaway,
            path("breakaway"),
            (0.0, true),
            "the breakaway torque of a Dahl friction must be > 0 (it is the Coulomb torque the \
             friction approaches in steady sliding)",
        );
        self.bound(
            exponent,
            path("exponent"),
            (1.0, false),
            "the Dahl shape exponent must be >= 1 (below 1 the friction's rate is not \
             differentiable at the breakaway torque; use 1, or 2 for the square law)",
        );
        let Some(t0) = initial else { return };
        if !t0.is_finite() {
            self.report(path("initial"), format!("{t0} is not a finite number"));
        } else if form == DahlForm::Linear {
            self.report(
                path("initial"),
                "`initial` applies only to the nonlinear form: the linear form has no state (its \
                 friction torque is `stiffness * <coordinate>`); remove `initial` or use \
                 `\"form\": \"nonlinear\"`",
            );
        } else if tc.is_some_and(|tc| tc > 0.0) {
            let statement = format!(
                "initial friction torque {} is outside the breakaway band unless the breakaway \
                 torque is > |initial| (a Dahl friction torque never reaches the breakaway \
                 torque)",
                short(t0)
            );
            self.require(
                path("initial"),
                Rule::Bound {
                    value: breakaway.clone(),
                    bound: t0.abs(),
                    strict: true,
                    statement,
                },
            );
        }
    }

    /// Check `value` at `path` (a force's number, so in [`Scope::State`]) and, when it depends
    /// only on parameters, require it to be at least `bound.0` (more when `bound.1`, strict);
    /// `statement` is the rule for messages. Returns the default value when it has one.
    fn bound(
        &mut self,
        value: &Scalar,
        path: String,
        bound: (f64, bool),
        statement: &str,
    ) -> Option<f64> {
        let v = self.value(value, &path, Scope::State)?;
        let rule = Rule::Bound {
            value: value.clone(),
            bound: bound.0,
            strict: bound.1,
            statement: statement.to_string(),
        };
        self.require(path, rule);
        Some(v)
    }

    /// The coordinate a spring, damper, actuator, Dahl or LuGre friction or generalized force
    /// acts on: it exists and is free.
    fn force_coordinate(&mut self, path: &str, kind: &str, name: &str) {
        let spec = self.spec;
        let coordinates = spec.coordinates();
        if let Some(c) = coordinates.iter().find(|c| c.name == name) {
            let why = match c.motion {
                Motion::Free => return,
                Motion::Locked(_) => "locked, so it never moves",
                Motion::Prescribed(_) => {
                    "prescribed: its motion is given, and what it takes to drive it is a \
                     reaction, not part of the equations of motion"
                }
            };
            self.report(
                path,
                format!(
                    "{kind} on `{name}` has no effect: `{name}` is {why}; remove the force or \
                     make `{name}` free"
                ),
            );
            return;
        }
        let message = match self.resolve(name) {
            Some((NameRef::Body(_), _)) => format!(
                "`{name}` is a body, not a coordinate; {kind} acts on a joint coordinate (a \
                 `body_torque` acts on a body)"
            ),
            _ => format!(
                "unknown coordinate `{name}`{}; {kind} acts on a coordinate named in a body's \
                 joint",
                did_you_mean(name, coordinates.iter().map(|c| c.name))
            ),
        };
        self.report(path, message);
    }

    /// The body of a `body_torque` and the body taking its reaction.
    fn torque_bodies(&mut self, i: usize, body: &str, reaction: Option<&str>) {
        let spec = self.spec;
        let names = || spec.bodies.iter().map(|b| b.name.as_str());
        if body == "base" {
            self.report(
                format!("forces[{i}].body"),
                "a torque on `base` has no effect: the base's motion is given; apply it to a body \
                 (and use `reaction: \"base\"` for the opposite torque)",
            );
        } else if spec.body_index(body).is_none() {
            self.report(
                format!("forces[{i}].body"),
                format!(
                    "unknown body `{body}`{}; name one of `bodies`",
                    did_you_mean(body, names())
                ),
            );
        }
        let Some(reaction) = reaction else { return };
        let path = format!("forces[{i}].reaction");
        if reaction == body {
            self.report(
                path,
                format!("the reaction is on `{body}` itself, so the two torques cancel; name another body or `base`"),
            );
        } else if reaction != "base" && spec.body_index(reaction).is_none() {
            let hint = did_you_mean(reaction, std::iter::once("base").chain(names()));
            self.report(
                path,
                format!("unknown body `{reaction}`{hint}; the reaction acts on `base` or one of `bodies`"),
            );
        }
    }

    /// `outputs[i].value`: formulas of the state, inputs, parameters and time.
    pub(super) fn outputs(&mut self) {
        let spec = self.spec;
        for (i, output) in spec.outputs.iter().enumerate() {
            self.value(&output.value, &format!("outputs[{i}].value"), Scope::State);
        }
    }
}
