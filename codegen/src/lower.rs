//! Lowering: a validated [`Spec`] becomes symbols in a [`Graph`] — the variable layout (time,
//! states, inputs, parameters), parameter formulas, the multibody [`Tree`] with its loads, and
//! the output expressions.

use std::collections::HashMap;

use gimbalgen_spec::{
    Ast, Axis, BinOp, Coordinate, DahlForm, Force, Func, JointKind, Scalar, Spec, TorqueFrame,
    parse_formula,
};

use crate::error::CodegenError;
use crate::expr::{Binary, Graph, Id, Unary};
use crate::forces;
use crate::mechanics::spatial::{M3, Sv, V3, mt_vec, v_add, v_cross, v_sub};
use crate::mechanics::tree::{Coord, Link, MassProps, Motion, Tree};
use crate::model::{Layout, ParamInfo, Signal};

/// Everything the derivation needs, as symbols.
pub struct Lowered {
    /// The graph holding every expression below.
    pub graph: Graph,
    /// Variable layout and names.
    pub layout: Layout,
    /// The tree and its loads.
    pub tree: Tree,
    /// Output expressions.
    pub outputs: Vec<Id>,
    /// Potential energy of the springs.
    pub spring_energy: Id,
    /// The generalized speeds, in speed order.
    pub speeds: Vec<SpeedInfo>,
    /// State index of each free coordinate, speed and auxiliary state.
    pub coordinate_state: Vec<usize>,
    /// State index of each speed.
    pub speed_state: Vec<usize>,
    /// State index and rate expression of each auxiliary state.
    pub aux: Vec<(usize, Id)>,
    /// The placeholder variables standing for the free coordinates' rates.
    pub qd_vars: Vec<u32>,
    /// Terms that are not differentiable everywhere (their derivative is taken as zero a.e.).
    pub nonsmooth: Vec<String>,
}

/// How a generalized speed is defined.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpeedDef {
    /// The rate of free coordinate number `.0`.
    RateOf(usize),
    /// The component along the unit `axis` of link `link`'s angular velocity, in its axes.
    BodyRate {
        /// The link carrying the body.
        link: usize,
        /// Unit axis in the body's axes.
        axis: [f64; 3],
    },
}

/// A generalized speed.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedInfo {
    /// Its name (a state).
    pub name: String,
    /// Its definition.
    pub def: SpeedDef,
}

/// The state vector: which name sits where, and what each speed is.
struct StatePlan {
    signals: Vec<Signal>,
    initial: Vec<f64>,
    coordinate: Vec<usize>,
    speed: Vec<usize>,
    aux: Vec<usize>,
    speeds: Vec<SpeedInfo>,
    aux_names: Vec<String>,
}

impl StatePlan {
    fn new(
        spec: &Spec,
        pending: &[PendingCoord],
        free: &[usize],
        body_link: &HashMap<&str, usize>,
    ) -> Result<StatePlan, CodegenError> {
        let speeds: Vec<SpeedInfo> = if spec.speeds.is_empty() {
            free.iter()
                .enumerate()
                .map(|(k, &i)| SpeedInfo {
                    name: format!("{}_dot", pending[i].name),
                    def: SpeedDef::RateOf(k),
                })
                .collect()
        } else {
            let mut out = Vec::with_capacity(spec.speeds.len());
            for (si, sp) in spec.speeds.iter().enumerate() {
                let path = format!("speeds[{si}]");
                let def = match (&sp.rate_of, &sp.body_rate) {
                    (Some(c), None) => {
                        let k = free
                            .iter()
                            .position(|&i| &pending[i].name == c)
                            .ok_or_else(|| {
                                CodegenError::field(
                                    format!("{path}.rate_of"),
                                    format!("`{c}` is not a free coordinate"),
                                )
                            })?;
                        SpeedDef::RateOf(k)
                    }
                    (None, Some(br)) => {
                        let link = *body_link.get(br.body.as_str()).ok_or_else(|| {
                            CodegenError::field(
                                format!("{path}.body_rate.body"),
                                format!("unknown body `{}`", br.body),
                            )
                        })?;
                        let axis = unit_axis(&br.axis).map_err(|m| {
                            CodegenError::field(format!("{path}.body_rate.axis"), m)
                        })?;
                        SpeedDef::BodyRate { link, axis }
                    }
                    _ => {
                        return Err(CodegenError::field(
                            path,
                            "give exactly one of `rate_of` and `body_rate`",
                        ));
                    }
                };
                out.push(SpeedInfo {
                    name: sp.name.clone(),
                    def,
                });
            }
            if out.len() != free.len() {
                return Err(CodegenError::field(
                    "speeds".into(),
                    format!(
                        "{} speeds for {} free coordinates; give one per free coordinate",
                        out.len(),
                        free.len()
                    ),
                ));
            }
            out
        };
        let mut signals = Vec::new();
        let mut initial = Vec::new();
        for &i in free {
            signals.push(Signal {
                name: pending[i].name.clone(),
                unit: "rad".into(),
                doc: "joint angle".into(),
            });
            initial.push(match pending[i].spec {
                Coordinate::Detailed(d) => d.initial.unwrap_or(0.0),
                Coordinate::Free(_) => 0.0,
            });
        }
        for (k, sp) in speeds.iter().enumerate() {
            let (unit, doc) = match spec.speeds.get(k) {
                Some(s) => (
                    if s.unit.is_empty() {
                        "rad/s".to_string()
                    } else {
                        s.unit.clone()
                    },
                    s.doc.clone(),
                ),
                None => ("rad/s".into(), "joint rate".into()),
            };
            let doc = if doc.is_empty() {
                "generalized speed".into()
            } else {
                doc
            };
            signals.push(Signal {
                name: sp.name.clone(),
                unit,
                doc,
            });
            initial.push(0.0);
        }
        let mut aux_names = Vec::new();
        for f in &spec.forces {
            if let Force::Dahl {
                state,
                form: DahlForm::Nonlinear,
                initial: init,
                ..
            } = f
            {
                aux_names.push(state.clone());
                signals.push(Signal {
                    name: state.clone(),
                    unit: String::new(),
                    doc: "Dahl friction torque".into(),
                });
                initial.push(init.unwrap_or(0.0));
            }
        }
        let n = signals.len();
        let nf = free.len();
        let mut order: Vec<usize> = (0..n).collect();
        if let Some(names) = &spec.states {
            let mut perm = Vec::with_capacity(n);
            for (k, name) in names.iter().enumerate() {
                let i = signals
                    .iter()
                    .position(|s| &s.name == name)
                    .ok_or_else(|| {
                        CodegenError::field(
                            format!("states[{k}]"),
                            format!("`{name}` is not a state of this model"),
                        )
                    })?;
                if perm.contains(&i) {
                    return Err(CodegenError::field(
                        format!("states[{k}]"),
                        format!("`{name}` is listed twice"),
                    ));
                }
                perm.push(i);
            }
            if perm.len() != n {
                let missing: Vec<&str> = (0..n)
                    .filter(|i| !perm.contains(i))
                    .map(|i| signals[i].name.as_str())
                    .collect();
                return Err(CodegenError::field(
                    "states".into(),
                    format!("missing states: {}", missing.join(", ")),
                ));
            }
            order = perm;
        }
        // order[pos] = natural index; position of natural index i:
        let mut pos = vec![0; n];
        for (p, &i) in order.iter().enumerate() {
            pos[i] = p;
        }
        Ok(StatePlan {
            signals: order.iter().map(|&i| signals[i].clone()).collect(),
            initial: order.iter().map(|&i| initial[i]).collect(),
            coordinate: (0..nf).map(|k| pos[k]).collect(),
            speed: (0..nf).map(|k| pos[nf + k]).collect(),
            aux: (0..aux_names.len()).map(|k| pos[2 * nf + k]).collect(),
            speeds,
            aux_names,
        })
    }
}

/// A joint coordinate before lowering its formulas.
struct PendingCoord<'a> {
    name: String,
    spec: &'a Coordinate,
    link: usize,
    path: String,
}

/// Lowers a spec. The spec should have passed validation; whatever still cannot be lowered is
/// an error naming the field.
pub fn lower(spec: &Spec) -> Result<Lowered, CodegenError> {
    let mut cx = Cx {
        graph: Graph::new(),
        names: HashMap::new(),
    };
    let g_const = cx.graph.constant(spec.units.gravity_constant());
    cx.names.insert("g".into(), g_const);
    let t = cx.graph.var(0);
    cx.names.insert("t".into(), t);

    // Coordinates first: the free ones are states, so they fix the layout.
    let mut pending: Vec<PendingCoord> = Vec::new();
    let mut links: Vec<Link> = Vec::new();
    let mut body_link: HashMap<&str, usize> = HashMap::new();
    for (bi, body) in spec.bodies.iter().enumerate() {
        let steps: Vec<(&Axis, &Coordinate)> = match &body.joint.kind {
            JointKind::Revolute { axis, coordinate } => vec![(axis, coordinate)],
            JointKind::Universal { axes, coordinates } => {
                axes.iter().zip(coordinates.iter()).collect()
            }
            JointKind::Gimbal { axes, coordinates } => {
                axes.iter().zip(coordinates.iter()).collect()
            }
            JointKind::Fixed => vec![],
        };
        let parent = match body.parent.as_str() {
            "base" => None,
            p => Some(*body_link.get(p).ok_or_else(|| {
                CodegenError::field(
                    format!("bodies[{bi}].parent"),
                    format!("unknown parent body `{p}`"),
                )
            })?),
        };
        let zero = cx.graph.zero();
        if steps.is_empty() {
            links.push(Link {
                parent,
                offset: [zero; 3],
                axis: [0.0; 3],
                coord: None,
                body: None,
                spec_body: bi,
            });
        }
        for (k, (axis, coord)) in steps.into_iter().enumerate() {
            let path = format!("bodies[{bi}].joint");
            let axis =
                unit_axis(axis).map_err(|m| CodegenError::field(format!("{path}.axis"), m))?;
            let link = links.len();
            let parent = if k == 0 { parent } else { Some(link - 1) };
            pending.push(PendingCoord {
                name: coord_name(coord).to_string(),
                spec: coord,
                link,
                path,
            });
            links.push(Link {
                parent,
                offset: [zero; 3],
                axis,
                coord: Some(pending.len() - 1),
                body: None,
                spec_body: bi,
            });
        }
        body_link.insert(&body.name, links.len() - 1);
    }

    let free: Vec<usize> = (0..pending.len())
        .filter(|&i| is_free(pending[i].spec))
        .collect();
    let nf = free.len();
    let states = StatePlan::new(spec, &pending, &free, &body_link)?;
    let inputs: Vec<Signal> = spec
        .inputs
        .iter()
        .map(|i| Signal {
            name: i.name.clone(),
            unit: i.unit.clone(),
            doc: i.doc.clone(),
        })
        .collect();
    let numeric: Vec<&gimbalgen_spec::Parameter> = spec
        .parameters
        .iter()
        .filter(|p| matches!(p.value, Scalar::Number(_)))
        .collect();
    let params: Vec<ParamInfo> = numeric
        .iter()
        .map(|p| ParamInfo {
            name: p.name.clone(),
            unit: p.unit.clone(),
            doc: p.doc.clone(),
            default: match p.value {
                Scalar::Number(v) => v,
                Scalar::Formula(_) => 0.0,
            },
        })
        .collect();
    let layout = Layout {
        states: states.signals.clone(),
        inputs,
        params,
        initial: states.initial.clone(),
        n_speeds: nf,
        coordinate_states: states.coordinate.clone(),
        speed_states: states.speed.clone(),
        aux_states: states.aux.clone(),
    };
    // Placeholder variables for the free coordinates' rates, past the layout: the derivation
    // replaces them by the rates the generalized speeds give.
    let qd_vars: Vec<u32> = (0..nf).map(|k| (layout.n_vars() + k) as u32).collect();

    // Parameters in declaration order; formulas see the ones before them.
    let mut k = 0;
    for (pi, p) in spec.parameters.iter().enumerate() {
        let id = match &p.value {
            Scalar::Number(_) => {
                let v = cx.graph.var(layout.param_var(k));
                k += 1;
                v
            }
            Scalar::Formula(_) => cx.scalar(&p.value, &format!("parameters[{pi}].value"))?,
        };
        cx.names.insert(p.name.clone(), id);
    }
    for (i, input) in spec.inputs.iter().enumerate() {
        let v = cx.graph.var(layout.input_var(i));
        cx.names.insert(input.name.clone(), v);
    }

    // Free coordinates are states; the others get their formulas.
    let mut coords: Vec<Coord> = Vec::with_capacity(pending.len());
    for (i, pc) in pending.iter().enumerate() {
        let zero = cx.graph.zero();
        let coord = match free.iter().position(|&f| f == i) {
            Some(index) => Coord {
                name: pc.name.clone(),
                motion: Motion::Free { index },
                q: cx.graph.var(layout.state_var(states.coordinate[index])),
                qd: cx.graph.var(qd_vars[index]),
                qdd: zero,
                link: pc.link,
            },
            None => Coord {
                name: pc.name.clone(),
                motion: Motion::Locked,
                q: zero,
                qd: zero,
                qdd: zero,
                link: pc.link,
            },
        };
        coords.push(coord);
    }
    for c in coords
        .iter()
        .filter(|c| matches!(c.motion, Motion::Free { .. }))
    {
        cx.names.insert(c.name.clone(), c.q);
        cx.names.insert(format!("{}_dot", c.name), c.qd);
    }
    for (k, speed) in states.speeds.iter().enumerate() {
        let v = cx.graph.var(layout.state_var(states.speed[k]));
        cx.names.insert(speed.name.clone(), v);
    }
    let aux_vars: Vec<Id> = (0..states.aux.len())
        .map(|k| cx.graph.var(layout.state_var(states.aux[k])))
        .collect();
    for (k, name) in states.aux_names.iter().enumerate() {
        cx.names.insert(name.clone(), aux_vars[k]);
    }
    for (i, pc) in pending.iter().enumerate() {
        let Coordinate::Detailed(d) = pc.spec else {
            continue;
        };
        let path = format!("{}.coordinate `{}`", pc.path, pc.name);
        if let Some(p) = &d.prescribed {
            coords[i].motion = Motion::Prescribed;
            coords[i].q = cx.scalar(&p.position, &format!("{path}.prescribed.position"))?;
            coords[i].qd = cx.scalar(&p.rate, &format!("{path}.prescribed.rate"))?;
            coords[i].qdd =
                cx.scalar(&p.acceleration, &format!("{path}.prescribed.acceleration"))?;
        } else if let Some(angle) = &d.locked {
            coords[i].q = cx.scalar(angle, &format!("{path}.locked"))?;
        }
        if !matches!(coords[i].motion, Motion::Free { .. }) {
            cx.names.insert(pc.name.clone(), coords[i].q);
            cx.names.insert(format!("{}_dot", pc.name), coords[i].qd);
        }
    }

    // Offsets and mass properties.
    for (bi, body) in spec.bodies.iter().enumerate() {
        let first = links.iter().position(|l| l.spec_body == bi).unwrap_or(0);
        let last = body_link[body.name.as_str()];
        links[first].offset = cx.vec3(&body.joint.offset, &format!("bodies[{bi}].joint.offset"))?;
        let path = format!("bodies[{bi}]");
        let mass = cx.scalar(&body.mass, &format!("{path}.mass"))?;
        let com = cx.vec3(&body.com, &format!("{path}.com"))?;
        let i = &body.inertia;
        let f = |cx: &mut Cx, s: &Scalar, n: &str| cx.scalar(s, &format!("{path}.inertia.{n}"));
        let (xx, yy, zz) = (
            f(&mut cx, &i.xx, "xx")?,
            f(&mut cx, &i.yy, "yy")?,
            f(&mut cx, &i.zz, "zz")?,
        );
        let (xy, xz, yz) = (
            f(&mut cx, &i.xy, "xy")?,
            f(&mut cx, &i.xz, "xz")?,
            f(&mut cx, &i.yz, "yz")?,
        );
        let inertia: M3 = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]];
        links[last].body = Some(MassProps { mass, com, inertia });
    }

    let z = cx.graph.zero();
    let gravity = match &spec.gravity {
        Some(v) => cx.vec3(v, "gravity")?,
        None => [z; 3],
    };
    let n = links.len();
    let mut tree = Tree {
        links,
        coords,
        gen_force: vec![z; nf],
        wrench: (0..n)
            .map(|_| Sv {
                ang: [z; 3],
                lin: [z; 3],
            })
            .collect(),
        base_accel: [z; 3],
        gravity,
    };
    let base_lin = base_origin_acceleration(&mut cx, spec, &tree, &body_link)?;
    tree.base_accel = v_sub(&mut cx.graph, base_lin, gravity);

    let mut spring_energy = z;
    let mut aux: Vec<(usize, Id)> = Vec::new();
    let mut nonsmooth: Vec<String> = Vec::new();
    for (fi, force) in spec.forces.iter().enumerate() {
        let path = format!("forces[{fi}]");
        match force {
            Force::Spring {
                coordinate,
                stiffness,
                rest,
            } => {
                let c = cx.coord(&tree, coordinate, &path)?;
                let k = cx.scalar(stiffness, &format!("{path}.stiffness"))?;
                let r = cx.scalar(rest, &format!("{path}.rest"))?;
                let e = forces::spring::apply(&mut cx.graph, &mut tree, c, k, r);
                spring_energy = cx.graph.add(spring_energy, e);
            }
            Force::Damper {
                coordinate,
                coefficient,
            } => {
                let c = cx.coord(&tree, coordinate, &path)?;
                let k = cx.scalar(coefficient, &format!("{path}.coefficient"))?;
                forces::damper::apply(&mut cx.graph, &mut tree, c, k);
            }
            Force::Actuator { coordinate, torque } => {
                let c = cx.coord(&tree, coordinate, &path)?;
                let v = cx.scalar(torque, &format!("{path}.torque"))?;
                forces::joint_torque::apply(&mut cx.graph, &mut tree, c, v);
            }
            Force::Dahl {
                coordinate,
                stiffness,
                breakaway,
                exponent,
                form,
                state,
                ..
            } => {
                let c = cx.coord(&tree, coordinate, &path)?;
                let sigma = cx.scalar(stiffness, &format!("{path}.stiffness"))?;
                match form {
                    DahlForm::Linear => {
                        let zero = cx.graph.zero();
                        let e = forces::spring::apply(&mut cx.graph, &mut tree, c, sigma, zero);
                        spring_energy = cx.graph.add(spring_energy, e);
                    }
                    DahlForm::Nonlinear => {
                        nonsmooth.push(format!(
                            "Dahl friction on `{coordinate}` ({path}): sgn(q̇) at q̇ = 0"
                        ));
                        let tc = cx.scalar(breakaway, &format!("{path}.breakaway"))?;
                        let n = cx.scalar(exponent, &format!("{path}.exponent"))?;
                        let k = aux.len();
                        let torque = cx.names[state.as_str()];
                        let rate =
                            forces::dahl::apply(&mut cx.graph, &mut tree, c, torque, sigma, tc, n);
                        aux.push((states.aux[k], rate));
                    }
                }
            }
            Force::Coulomb {
                coordinate,
                torque,
                smoothing,
            } => {
                let c = cx.coord(&tree, coordinate, &path)?;
                let k = cx.scalar(torque, &format!("{path}.torque"))?;
                let eps = match smoothing {
                    Some(e) => Some(cx.scalar(e, &format!("{path}.smoothing"))?),
                    None => {
                        nonsmooth.push(format!(
                            "Coulomb friction on `{coordinate}` ({path}): sgn(q̇) at q̇ = 0"
                        ));
                        None
                    }
                };
                forces::coulomb::apply(&mut cx.graph, &mut tree, c, k, eps);
            }
            Force::WireDrive {
                wheels,
                segments,
                damping,
                pretension,
            } => {
                let mut ws = Vec::with_capacity(wheels.len());
                for (k, w) in wheels.iter().enumerate() {
                    let wp = format!("{path}.wheels[{k}]");
                    ws.push(forces::wire_drive::Wheel {
                        coord: cx.coord(&tree, &w.coordinate, &wp)?,
                        radius: cx.scalar(&w.radius, &format!("{wp}.radius"))?,
                        sense: w.sense,
                    });
                }
                let mut ks = Vec::with_capacity(segments.len());
                for (k, s) in segments.iter().enumerate() {
                    ks.push(cx.scalar(s, &format!("{path}.segments[{k}]"))?);
                }
                if ks.len() != ws.len() || ws.len() < 2 {
                    return Err(CodegenError::field(
                        format!("{path}.segments"),
                        "give one segment stiffness per wheel (at least two)",
                    ));
                }
                let mut cs = Vec::with_capacity(damping.len());
                for (k, c) in damping.iter().enumerate() {
                    cs.push(cx.scalar(c, &format!("{path}.damping[{k}]"))?);
                }
                if !cs.is_empty() && cs.len() != ks.len() {
                    return Err(CodegenError::field(
                        format!("{path}.damping"),
                        "give one damping value per segment, or none",
                    ));
                }
                let f0 = cx.scalar(pretension, &format!("{path}.pretension"))?;
                let segments = forces::wire_drive::Segments {
                    stiffness: &ks,
                    damping: &cs,
                    pretension: f0,
                };
                let e = forces::wire_drive::apply(&mut cx.graph, &mut tree, &ws, &segments);
                spring_energy = cx.graph.add(spring_energy, e);
            }
            Force::GeneralizedForce { coordinate, value } => {
                let c = cx.coord(&tree, coordinate, &path)?;
                let v = cx.scalar(value, &format!("{path}.value"))?;
                forces::joint_torque::apply(&mut cx.graph, &mut tree, c, v);
            }
            Force::BodyTorque {
                body,
                torque,
                frame,
                reaction,
            } => {
                let on = *body_link.get(body.as_str()).ok_or_else(|| {
                    CodegenError::field(format!("{path}.body"), format!("unknown body `{body}`"))
                })?;
                let react = match reaction.as_deref() {
                    None => None,
                    Some("base") => Some(None),
                    Some(r) => Some(Some(*body_link.get(r).ok_or_else(|| {
                        CodegenError::field(
                            format!("{path}.reaction"),
                            format!("unknown body `{r}`"),
                        )
                    })?)),
                };
                let v = cx.vec3(torque, &format!("{path}.torque"))?;
                let in_base = *frame == TorqueFrame::Base;
                forces::body_torque::apply(&mut cx.graph, &mut tree, on, v, in_base, react);
            }
        }
    }

    let mut outputs = Vec::with_capacity(spec.outputs.len());
    for (oi, o) in spec.outputs.iter().enumerate() {
        outputs.push(cx.scalar(&o.value, &format!("outputs[{oi}].value"))?);
    }
    Ok(Lowered {
        graph: cx.graph,
        layout,
        tree,
        outputs,
        spring_energy,
        speeds: states.speeds,
        coordinate_state: states.coordinate,
        speed_state: states.speed,
        aux,
        qd_vars,
        nonsmooth,
    })
}

fn coord_name(c: &Coordinate) -> &str {
    match c {
        Coordinate::Free(n) => n,
        Coordinate::Detailed(d) => &d.name,
    }
}

fn is_free(c: &Coordinate) -> bool {
    match c {
        Coordinate::Free(_) => true,
        Coordinate::Detailed(d) => d.prescribed.is_none() && d.locked.is_none(),
    }
}

/// The unit vector of an axis.
pub fn unit_axis(a: &Axis) -> Result<[f64; 3], String> {
    let v = match a {
        Axis::Named(n) => {
            let (sign, name) = match n.strip_prefix('-') {
                Some(rest) => (-1.0, rest),
                None => (1.0, n.strip_prefix('+').unwrap_or(n)),
            };
            match name {
                "x" => [sign, 0.0, 0.0],
                "y" => [0.0, sign, 0.0],
                "z" => [0.0, 0.0, sign],
                _ => {
                    return Err(format!(
                        "unknown axis `{n}`; use x, y, z, -x, -y, -z or a vector [ax, ay, az]"
                    ));
                }
            }
        }
        Axis::Vector(v) => *v,
    };
    let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if norm.is_nan() || norm <= 1e-12 || !norm.is_finite() {
        return Err(format!(
            "zero-length axis {v:?}; give a direction such as \"z\" or [0, 0, 1]"
        ));
    }
    if (norm - 1.0).abs() < 1e-15 {
        Ok(v)
    } else {
        Ok(v.map(|x| x / norm))
    }
}

/// Formula lowering context: the names in scope so far.
struct Cx {
    graph: Graph,
    names: HashMap<String, Id>,
}

impl Cx {
    fn scalar(&mut self, s: &Scalar, path: &str) -> Result<Id, CodegenError> {
        match s {
            Scalar::Number(v) => Ok(self.graph.constant(*v)),
            Scalar::Formula(text) => {
                let ast = parse_formula(text)
                    .map_err(|e| CodegenError::field(path.to_string(), e.to_string()))?;
                self.ast(&ast)
                    .map_err(|m| CodegenError::field(path.to_string(), m))
            }
        }
    }

    fn vec3(&mut self, v: &[Scalar; 3], path: &str) -> Result<V3, CodegenError> {
        Ok([
            self.scalar(&v[0], &format!("{path}[0]"))?,
            self.scalar(&v[1], &format!("{path}[1]"))?,
            self.scalar(&v[2], &format!("{path}[2]"))?,
        ])
    }

    fn coord(&self, tree: &Tree, name: &str, path: &str) -> Result<usize, CodegenError> {
        tree.coords
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(|| {
                CodegenError::field(
                    format!("{path}.coordinate"),
                    format!("unknown coordinate `{name}`"),
                )
            })
    }

    fn ast(&mut self, ast: &Ast) -> Result<Id, String> {
        let g = &mut self.graph;
        Ok(match ast {
            Ast::Num(v) => g.constant(*v),
            Ast::Name(n) => *self
                .names
                .get(n)
                .ok_or_else(|| format!("`{n}` is not defined here"))?,
            Ast::Neg(a) => {
                let a = self.ast(a)?;
                self.graph.neg(a)
            }
            Ast::Binary(op, a, b) => {
                let (a, b) = (self.ast(a)?, self.ast(b)?);
                let g = &mut self.graph;
                match op {
                    BinOp::Add => g.add(a, b),
                    BinOp::Sub => g.sub(a, b),
                    BinOp::Mul => g.mul(a, b),
                    BinOp::Div => g.div(a, b),
                    BinOp::Pow => g.pow(a, b),
                }
            }
            Ast::Call(f, args) => {
                let args = args
                    .iter()
                    .map(|a| self.ast(a))
                    .collect::<Result<Vec<_>, _>>()?;
                if args.len() != f.arity() {
                    return Err(format!(
                        "{} takes {} argument(s), got {}",
                        f.name(),
                        f.arity(),
                        args.len()
                    ));
                }
                let g = &mut self.graph;
                let un = |g: &mut Graph, u: Unary| g.unary(u, args[0]);
                match f {
                    Func::Sin => un(g, Unary::Sin),
                    Func::Cos => un(g, Unary::Cos),
                    Func::Tan => un(g, Unary::Tan),
                    Func::Asin => un(g, Unary::Asin),
                    Func::Acos => un(g, Unary::Acos),
                    Func::Atan => un(g, Unary::Atan),
                    Func::Sqrt => un(g, Unary::Sqrt),
                    Func::Exp => un(g, Unary::Exp),
                    Func::Ln => un(g, Unary::Ln),
                    Func::Abs => un(g, Unary::Abs),
                    Func::Sign => un(g, Unary::Sign),
                    Func::Atan2 => g.binary(Binary::Atan2, args[0], args[1]),
                    Func::Min => g.binary(Binary::Min, args[0], args[1]),
                    Func::Max => g.binary(Binary::Max, args[0], args[1]),
                }
            }
        })
    }
}

/// The base origin's acceleration in base axes from `spec.base`: `acceleration` as given, or,
/// in the axes of a prescribed `frame` body `F`, `R_F a_F` with `a_F = V̇ + ω_F × V` when a
/// `velocity` `V` is given (the transport term of components in turning axes).
fn base_origin_acceleration(
    cx: &mut Cx,
    spec: &Spec,
    tree: &Tree,
    body_link: &HashMap<&str, usize>,
) -> Result<V3, CodegenError> {
    let base = &spec.base;
    let z = cx.graph.zero();
    let mut a = match &base.acceleration {
        Some(v) => cx.vec3(v, "base.acceleration")?,
        None => [z; 3],
    };
    let frame = match base.frame.as_deref() {
        None | Some("base") => return Ok(a),
        Some(name) => *body_link.get(name).ok_or_else(|| {
            CodegenError::field("base.frame".to_string(), format!("unknown body `{name}`"))
        })?,
    };
    let kin = tree.kinematics(&mut cx.graph);
    if let Some(v) = &base.velocity {
        let v = cx.vec3(v, "base.velocity")?;
        let transport = v_cross(&mut cx.graph, kin.vel[frame].ang, v);
        a = v_add(&mut cx.graph, a, transport);
    }
    // Link axes to base axes: each joint's `E` maps parent components to the link's.
    let mut link = Some(frame);
    while let Some(i) = link {
        a = mt_vec(&mut cx.graph, &kin.xform[i].e, a);
        link = tree.links[i].parent;
    }
    Ok(a)
}
