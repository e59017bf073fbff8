//! The serde types of a model spec: what a mechanism *is*, exactly as the JSON file says it.
//!
//! Every name is declared once (parameters, inputs, coordinates, bodies, outputs). Numbers may be
//! written as JSON numbers or as formula strings (`"WP / g"`); see [`Scalar`]. Checking that the
//! names resolve and that the physics is admissible is [`crate::validate`]'s job.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A whole model spec (one JSON file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// Where the JSON Schema of this format is, for editors (e.g. `"../spec.schema.json"`);
    /// ignored by the tools.
    #[serde(rename = "$schema", default, skip_serializing_if = "Option::is_none")]
    pub schema: Option<String>,
    /// Model name: a Rust identifier in snake_case; it names the generated module.
    pub name: String,
    /// What the model is, where it comes from, and the choices made in it.
    #[serde(default)]
    pub doc: String,
    /// Unit system; also defines the gravity constant `g`, usable in every formula.
    #[serde(default)]
    pub units: Units,
    /// Gravity acceleration vector in base axes (three formulas), e.g. `["0", "0", "-g"]`.
    /// Omitted: no gravity.
    #[serde(default)]
    pub gravity: Option<[Scalar; 3]>,
    /// Parameters, in declaration order. A formula may use the parameters declared before it.
    #[serde(default)]
    pub parameters: Vec<Parameter>,
    /// Inputs (the `u` vector), in order.
    #[serde(default)]
    pub inputs: Vec<Input>,
    /// The base (the root of the tree). Its origin may have a prescribed acceleration.
    #[serde(default)]
    pub base: Base,
    /// Rigid bodies. Each names a parent that is `"base"` or a body declared before it.
    pub bodies: Vec<Body>,
    /// Force elements: springs, dampers, actuators, free-form forces and torques.
    #[serde(default)]
    pub forces: Vec<Force>,
    /// Outputs `y = h(t, x, u, p)`, in order.
    #[serde(default)]
    pub outputs: Vec<Output>,
    /// User-chosen generalized speeds, one per free coordinate. Omitted: the free coordinates'
    /// rates, named `<coordinate>_dot`.
    #[serde(default)]
    pub speeds: Vec<Speed>,
    /// The state-vector order, by name (free coordinates, speeds, auxiliary states such as a
    /// Dahl friction torque). Omitted: coordinates, then speeds, then auxiliary states.
    #[serde(default)]
    pub states: Option<Vec<String>>,
}

/// A generalized speed: the rate of one free coordinate, or a component of a body's angular
/// velocity (relative to the base frame, in the body's axes) — what a rate gyro on it measures.
/// Give exactly one of `rate_of` and `body_rate`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Speed {
    /// Name, unique in the model.
    pub name: String,
    /// The free coordinate whose rate this speed is.
    #[serde(default)]
    pub rate_of: Option<String>,
    /// The body angular-rate component this speed is.
    #[serde(default)]
    pub body_rate: Option<BodyRate>,
    /// Unit (the grammar of [`crate::units`]; default `rad/s`).
    #[serde(default)]
    pub unit: String,
    /// What it is.
    #[serde(default)]
    pub doc: String,
}

/// A component of a body's angular velocity in its own axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BodyRate {
    /// The body.
    pub body: String,
    /// The body axis the component is taken along.
    pub axis: Axis,
}

/// Unit system of a model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Units {
    /// `si` (m, kg, s, N; g = 9.80665) or `ft_slug_lb_s` (ft, slug, s, lb; g = 32.174).
    #[serde(default)]
    pub system: UnitSystem,
    /// Override of the gravity constant `g` (the balloon report uses 32.2 ft/s^2).
    #[serde(default)]
    pub g: Option<f64>,
}

impl Default for Units {
    fn default() -> Self {
        Units {
            system: UnitSystem::Si,
            g: None,
        }
    }
}

impl Units {
    /// The gravity constant `g` of this unit system (the override when given).
    pub fn gravity_constant(&self) -> f64 {
        self.g.unwrap_or(match self.system {
            UnitSystem::Si => 9.80665,
            UnitSystem::FtSlugLbS => 32.174,
        })
    }

    /// Unit names for (length, mass, force, time).
    pub fn names(&self) -> (&'static str, &'static str, &'static str, &'static str) {
        match self.system {
            UnitSystem::Si => ("m", "kg", "N", "s"),
            UnitSystem::FtSlugLbS => ("ft", "slug", "lb", "s"),
        }
    }
}

/// The supported unit systems.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum UnitSystem {
    /// Metre, kilogram, second, newton.
    #[default]
    Si,
    /// Foot, slug, second, pound-force.
    FtSlugLbS,
}

/// A number or a formula string.
///
/// Formulas use `+ - * / ^`, unary minus, parentheses, the functions
/// `sin cos tan asin acos atan atan2 sqrt exp ln abs sign min max`, `pi`, and the names of
/// parameters, coordinates, speeds, inputs, and `t`, `g`.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum Scalar {
    /// A literal number.
    Number(f64),
    /// A formula (see the formula language in `model-spec/README.md`).
    Formula(String),
}

impl Scalar {
    /// The formula text (numbers printed in full precision).
    pub fn text(&self) -> String {
        match self {
            Scalar::Number(v) => format!("{v:?}"),
            Scalar::Formula(s) => s.clone(),
        }
    }
}

impl From<f64> for Scalar {
    fn from(v: f64) -> Self {
        Scalar::Number(v)
    }
}

impl From<&str> for Scalar {
    fn from(s: &str) -> Self {
        Scalar::Formula(s.to_string())
    }
}

/// A named parameter with a default value (a number or a formula of earlier parameters).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// Name, unique in the model.
    pub name: String,
    /// Default value. A number makes it a field of the generated `Params`; a formula makes it
    /// derived: recomputed from the parameters it uses wherever it is needed.
    pub value: Scalar,
    /// Unit (the grammar of [`crate::units`], e.g. `"kg m^2"`).
    #[serde(default)]
    pub unit: String,
    /// What it is.
    #[serde(default)]
    pub doc: String,
}

/// A named input (an entry of `u`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Input {
    /// Name, unique in the model.
    pub name: String,
    /// Unit (the grammar of [`crate::units`]); empty when dimensionless.
    #[serde(default)]
    pub unit: String,
    /// What it is.
    #[serde(default)]
    pub doc: String,
}

/// The base: the root frame. Its axes are inertial; its origin may accelerate.
///
/// A vehicle that carries the mechanism (a helicopter) is a body on prescribed coordinates; its
/// translational motion is the base origin's, which may be given in the vehicle's own axes, as
/// its accelerometers and air-data sensors measure it (`frame`, `velocity`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Base {
    /// Prescribed translational acceleration of the base origin (three formulas, typically
    /// inputs), in base axes, or in the axes of `frame`. With `velocity`, these are instead the
    /// time derivatives `V̇` of the velocity components, and the model adds the transport term:
    /// the acceleration is `V̇ + ω × V`, `ω` the frame's angular velocity in its axes. Omitted:
    /// zero.
    #[serde(default)]
    pub acceleration: Option<[Scalar; 3]>,
    /// The body whose axes `acceleration` and `velocity` are given in: a body whose coordinates
    /// (and its ancestors') are all prescribed, locked or fixed — a vehicle, not a part of the
    /// mechanism. Omitted: base axes.
    #[serde(default)]
    pub frame: Option<String>,
    /// Velocity components `V` of the base origin in the axes of `frame` (three formulas,
    /// typically inputs). Needs `frame`.
    #[serde(default)]
    pub velocity: Option<[Scalar; 3]>,
}

/// A rigid body on a joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Name, unique in the model; `base` is reserved.
    pub name: String,
    /// `"base"` or the name of a body declared earlier.
    pub parent: String,
    /// The joint from the parent's frame to this body's frame.
    pub joint: Joint,
    /// Mass (zero allowed: a massless link).
    #[serde(default = "zero")]
    pub mass: Scalar,
    /// Centre of mass in body axes, from the body frame origin (the joint centre).
    #[serde(default = "zero3")]
    pub com: [Scalar; 3],
    /// Inertia tensor about the centre of mass, in body axes.
    #[serde(default)]
    pub inertia: Inertia,
    /// What it is.
    #[serde(default)]
    pub doc: String,
}

fn zero() -> Scalar {
    Scalar::Number(0.0)
}

pub(crate) fn zero3() -> [Scalar; 3] {
    [zero(), zero(), zero()]
}

/// An inertia tensor about the centre of mass in body axes. The `xy`, `xz`, `yz` fields are the
/// off-diagonal *entries of the tensor* (`I_xy = -∫ x y dm`), as the balloon report's `IP12`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Inertia {
    /// Moment about x.
    #[serde(default = "zero")]
    pub xx: Scalar,
    /// Moment about y.
    #[serde(default = "zero")]
    pub yy: Scalar,
    /// Moment about z.
    #[serde(default = "zero")]
    pub zz: Scalar,
    /// Tensor entry (1, 2).
    #[serde(default = "zero")]
    pub xy: Scalar,
    /// Tensor entry (1, 3).
    #[serde(default = "zero")]
    pub xz: Scalar,
    /// Tensor entry (2, 3).
    #[serde(default = "zero")]
    pub yz: Scalar,
}

impl Default for Inertia {
    fn default() -> Self {
        Inertia {
            xx: zero(),
            yy: zero(),
            zz: zero(),
            xy: zero(),
            xz: zero(),
            yz: zero(),
        }
    }
}

/// A joint: a fixed offset and orientation from the parent frame to the joint frame, then a
/// chain of rotations, each about an axis of the frame before it.
// Deserialized by hand (`crate::de`): serde's `flatten` of an internally tagged enum rejects
// every joint under `deny_unknown_fields`, and loses the line and column of nested errors.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(extend("unevaluatedProperties" = false))]
pub struct Joint {
    /// The joint kind.
    #[serde(flatten)]
    pub kind: JointKind,
    /// Position of the joint centre in parent axes, from the parent frame origin.
    #[serde(default = "zero3")]
    pub offset: [Scalar; 3],
}

/// The kinds of joint. Each composite kind is a chain of revolutes about the named axes, each
/// about the frame left by the one before.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum JointKind {
    /// One rotation about `axis`.
    Revolute {
        /// Rotation axis in the joint frame (need not be normalized; not zero).
        axis: Axis,
        /// The joint coordinate.
        coordinate: Coordinate,
    },
    /// Two rotations (a Hooke or universal joint).
    Universal {
        /// The two axes, the second about the frame after the first rotation.
        axes: [Axis; 2],
        /// The two coordinates, in rotation order.
        coordinates: [Coordinate; 2],
    },
    /// Three rotations (an Euler-angle gimbal), e.g. axes `["z", "y", "x"]`.
    Gimbal {
        /// The three axes, in rotation order.
        axes: [Axis; 3],
        /// The three coordinates, in rotation order.
        coordinates: [Coordinate; 3],
    },
    /// A rigid attachment (no coordinate).
    Fixed,
}

/// A rotation axis: `"x"`, `"y"`, `"z"` (or `"-x"`, ...) or a vector of three numbers.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum Axis {
    /// A named coordinate axis, optionally negated: `x`, `-y`, ...
    #[schemars(extend("enum" = ["x", "y", "z", "-x", "-y", "-z"]))]
    Named(String),
    /// A direction vector (normalized by the model).
    Vector([f64; 3]),
}

/// A joint coordinate: a bare name (free), or an object saying how it moves.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum Coordinate {
    /// A free coordinate (a degree of freedom).
    Free(String),
    /// A coordinate with its motion stated.
    Detailed(CoordinateSpec),
}

/// A coordinate whose motion is stated: free, prescribed, or locked.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CoordinateSpec {
    /// Name, unique in the model. Its rate is named `<name>_dot` in formulas.
    pub name: String,
    /// Prescribed motion: position, rate and acceleration as formulas (of inputs, parameters,
    /// `t`). The three must be consistent; the model takes them as given.
    #[serde(default)]
    pub prescribed: Option<Prescribed>,
    /// Locked at this angle (a formula of parameters): the coarse elevation of the balloon
    /// gimbal.
    #[serde(default)]
    pub locked: Option<Scalar>,
    /// Initial value for simulations (default 0).
    #[serde(default)]
    pub initial: Option<f64>,
}

/// Prescribed motion of a coordinate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Prescribed {
    /// Position (rad).
    pub position: Scalar,
    /// Rate (rad/s).
    pub rate: Scalar,
    /// Acceleration (rad/s^2).
    pub acceleration: Scalar,
}

/// A force element.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Force {
    /// Torsional spring on a joint coordinate: `-k (q - rest)`.
    Spring {
        /// The coordinate it acts on.
        coordinate: String,
        /// Stiffness.
        stiffness: Scalar,
        /// Rest angle.
        #[serde(default = "zero")]
        rest: Scalar,
    },
    /// Viscous damper on a joint coordinate: `-c qdot`.
    Damper {
        /// The coordinate it acts on.
        coordinate: String,
        /// Damping coefficient.
        coefficient: Scalar,
    },
    /// Actuator torque along a joint axis (reacting on the parent): `+torque`.
    Actuator {
        /// The coordinate it acts on.
        coordinate: String,
        /// Torque, a formula (usually an input name).
        torque: Scalar,
    },
    /// Dahl solid friction on a joint (Dahl 1976): an auxiliary state `T`, the friction torque,
    /// with `dT/dt = σ (1 - (T/T_c) sgn q̇)^n q̇`, acting as `-T` on the coordinate. Its
    /// small-motion limit (`T = σ q` from rest at `q = 0`) is a spring of stiffness σ: the
    /// balloon report's `T_fA = J_A θ_P1`; `form: "linear"` uses that limit (no state).
    Dahl {
        /// The coordinate it acts on.
        coordinate: String,
        /// Name of the auxiliary state (the friction torque).
        state: String,
        /// Rest stiffness σ (torque per radian).
        stiffness: Scalar,
        /// Coulomb (breakaway) torque `T_c`.
        breakaway: Scalar,
        /// Shape exponent `n` (the report's square law: 2).
        #[serde(default = "two")]
        exponent: Scalar,
        /// `nonlinear` (default: the auxiliary state) or `linear` (the spring limit).
        #[serde(default)]
        form: DahlForm,
        /// Initial friction torque (default 0).
        #[serde(default)]
        initial: Option<f64>,
    },
    /// LuGre friction on a joint (Canudas de Wit, Olsson, Åström and Lischinsky, IEEE TAC 40(3),
    /// 1995): an auxiliary state `z`, the mean bristle deflection (in the coordinate's unit),
    /// with `ż = q̇ - σ0 |q̇| z / g(q̇)`, `g(q̇) = F_c + (F_s - F_c) exp(-|q̇/v_s|^δ)`, and the
    /// friction `F = σ0 z + σ1 ż + σ2 q̇` acting as `-F` on the coordinate (reacting on the
    /// parent). In steady sliding `F = g(q̇) sgn(q̇) + σ2 q̇` (the Stribeck curve); below
    /// breakaway the bristles act as a spring of stiffness σ0 (presliding).
    Lugre {
        /// The coordinate it acts on.
        coordinate: String,
        /// Name of the auxiliary state (the bristle deflection `z`).
        state: String,
        /// Bristle stiffness σ0 (torque per radian).
        stiffness: Scalar,
        /// Bristle (micro-)damping σ1 (torque per rad/s; default 0).
        #[serde(default = "zero")]
        micro_damping: Scalar,
        /// Viscous friction σ2 (torque per rad/s; default 0).
        #[serde(default = "zero")]
        viscous: Scalar,
        /// Coulomb friction torque `F_c`.
        coulomb: Scalar,
        /// Static (stiction) friction torque `F_s >= F_c`.
        #[serde(rename = "static")]
        static_friction: Scalar,
        /// Stribeck rate `v_s` (rad/s).
        stribeck: Scalar,
        /// Stribeck shape exponent δ, a whole number from 1 to 16 (default 2, the paper's
        /// Gaussian curve).
        #[serde(default = "two_f64")]
        exponent: f64,
        /// Initial bristle deflection (default 0).
        #[serde(default)]
        initial: Option<f64>,
    },
    /// Coulomb friction on a joint, `-C sgn(q̇)` (with `sgn(0) = 0`), reacting on the parent;
    /// with `smoothing` ε, `-C tanh(q̇/ε)` for integrators that need a smooth right-hand side.
    /// Not differentiable at `q̇ = 0`: the linearization lists it in `NONSMOOTH`.
    Coulomb {
        /// The coordinate it acts on.
        coordinate: String,
        /// Friction torque magnitude `C`.
        torque: Scalar,
        /// Smoothing rate ε (rad/s); omitted: the exact sign law.
        #[serde(default)]
        smoothing: Option<Scalar>,
    },
    /// Exact stick–slip Coulomb friction on a joint, a hybrid element: stuck (the rate held at
    /// exactly zero by whatever torque does it, up to the breakaway torque `static`), or sliding
    /// forward or backward against `kinetic + (static − kinetic) exp(−(q̇/v_s)²)` (the Stribeck
    /// drop, with `stribeck_velocity` v_s; without it, `kinetic` at any nonzero rate) plus the
    /// viscous `viscous·q̇`. The model gets the inputs `<coordinate>_slip` (the sliding
    /// direction, 0 while stuck) and `<coordinate>_stick_torque` (the holding torque) and the
    /// output `<coordinate>_breakaway`, which the runtime's `StickSlip` adapter drives and
    /// hides (`gimbalgen-sim`'s `hybrid::StickSlip`), switching modes at events.
    StickSlip {
        /// The coordinate it acts on (its speed must be its rate, `<coordinate>_dot`).
        coordinate: String,
        /// Breakaway (static) torque, ≥ `kinetic`.
        #[serde(rename = "static")]
        static_torque: Scalar,
        /// Kinetic (sliding) Coulomb torque, ≥ 0.
        kinetic: Scalar,
        /// Viscous coefficient (torque per rad/s, default 0).
        #[serde(default = "zero")]
        viscous: Scalar,
        /// Stribeck velocity (rad/s, > 0); omitted: the torque drops to `kinetic` at once.
        #[serde(default)]
        stribeck_velocity: Option<Scalar>,
    },
    /// Mechanical end stops at `limits` = `[lower, upper]` on a joint coordinate: with
    /// `restitution` e, an impact at an event that turns the rate `q̇` into `−e q̇` (and a rest
    /// against the stop, held by the input `<coordinate>_stop_torque`, once the rebound is
    /// slower than the adapter's rest rate), run by `gimbalgen-sim`'s `EndStops` adapter; with `stiffness` (and
    /// `damping`) instead, a stiff spring–damper contact `−k·δ − c·δ̇` while the stop is
    /// penetrated by δ.
    EndStop {
        /// The coordinate it limits.
        coordinate: String,
        /// `[lower, upper]` (rad), lower < upper.
        limits: [f64; 2],
        /// Coefficient of restitution in [0, 1]: the impact model.
        #[serde(default)]
        restitution: Option<f64>,
        /// Contact stiffness (torque per radian of penetration, > 0): the contact model.
        #[serde(default)]
        stiffness: Option<Scalar>,
        /// Contact damping (torque per rad/s of penetration rate, ≥ 0; default 0).
        #[serde(default)]
        damping: Option<Scalar>,
    },
    /// A linear-elastic wire (belt) drive over wheels on joint coordinates: wheel `i` moves the
    /// wire by `x_i = sense_i r_i q_i`; segment `k` runs from wheel `k` to wheel `k + 1` (the last
    /// back to the first) with stiffness `K_k` (EA/S) and stretch `e_k = x_k - x_(k+1)`; tension
    /// `F0 + K_k e_k + c_k ė_k` with the optional internal (Kelvin–Voigt) damping `c_k`.
    /// Energy `½ Σ K_k e_k²`; the pretension cancels around the loop.
    WireDrive {
        /// The wheels in loop order.
        wheels: Vec<Wheel>,
        /// Stiffness of each segment, `segments[k]` from wheel `k` to wheel `k + 1`.
        segments: Vec<Scalar>,
        /// Internal damping of each segment (tension per stretch rate, N s/m), one per segment;
        /// omitted: none (an undamped wire rings at its modes).
        #[serde(default)]
        damping: Vec<Scalar>,
        /// Pretension `F0` of every segment (default 0).
        #[serde(default = "zero")]
        pretension: Scalar,
    },
    /// A free-form generalized force on a coordinate.
    GeneralizedForce {
        /// The coordinate it acts on.
        coordinate: String,
        /// Its value, a formula.
        value: Scalar,
    },
    /// A free-form torque on a body, in the body's axes (or the base's), optionally reacting on
    /// another body.
    BodyTorque {
        /// The body it acts on.
        body: String,
        /// The torque vector (three formulas).
        torque: [Scalar; 3],
        /// Axes the vector is given in: `body` (default) or `base`.
        #[serde(default)]
        frame: TorqueFrame,
        /// A body (or `base`) that receives the opposite torque.
        #[serde(default)]
        reaction: Option<String>,
    },
}

/// A wheel of a wire drive.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Wheel {
    /// The coordinate that turns the wheel.
    pub coordinate: String,
    /// Wheel radius.
    pub radius: Scalar,
    /// `1` or `-1`: which way the wire runs over it.
    #[serde(default = "one")]
    pub sense: f64,
}

fn one() -> f64 {
    1.0
}

fn two() -> Scalar {
    Scalar::Number(2.0)
}

fn two_f64() -> f64 {
    2.0
}

/// Which Dahl model to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DahlForm {
    /// The full model with its auxiliary state.
    #[default]
    Nonlinear,
    /// The small-motion limit: a spring of the rest stiffness.
    Linear,
}

/// The axes a body torque is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum TorqueFrame {
    /// The body's own axes.
    #[default]
    Body,
    /// The base axes.
    Base,
}

/// A named output `y = h(t, x, u, p)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Name, unique in the model.
    pub name: String,
    /// Its value, a formula of coordinates, rates (`<coord>_dot`), inputs, parameters and `t`.
    pub value: Scalar,
    /// Unit (the grammar of [`crate::units`]); empty when dimensionless.
    #[serde(default)]
    pub unit: String,
    /// What it is.
    #[serde(default)]
    pub doc: String,
}
