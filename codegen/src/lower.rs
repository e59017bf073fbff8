//! Lowering: a validated spec's [`Resolved`] view becomes symbols in a [`Graph`] — the variable
//! layout (time, states, inputs, parameters), parameter formulas, the multibody [`Tree`] with
//! its loads (each force element lowers itself, see [`crate::forces`]), and the output
//! expressions. What validation established (the coordinates and their motion, unit axes,
//! speeds, state order) is taken from the resolved view, not checked again; what is left to
//! fail here is a formula that cannot be lowered.

use std::collections::HashMap;

use gimbalgen_spec::{Resolved, Scalar, Spec, SpeedKind};

use crate::error::CodegenError;
use crate::expr::{Graph, Id};
use crate::forces::{self, LowerCx};
use crate::formulas::Scope;
use crate::layout::{Layout, Signal};
use crate::mechanics::base;
use crate::mechanics::spatial::{M3, Sv};
use crate::mechanics::tree::{Coord, Link, MassProps, Motion, Tree};
use crate::requirements::{self, ParamRequirement};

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
    /// State index and rate expression of each auxiliary state.
    pub aux: Vec<(usize, Id)>,
    /// The placeholder variables standing for the free coordinates' rates.
    pub qd_vars: Vec<u32>,
    /// Terms that are not differentiable everywhere (their derivative is taken as zero a.e.).
    pub nonsmooth: Vec<String>,
    /// The physical requirements on parameter values, lowered.
    pub requirements: Vec<ParamRequirement>,
    /// The outputs the force elements add, after the spec's (their expressions end `outputs`).
    pub element_outputs: Vec<Signal>,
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

/// Lowers a validated spec; whatever still cannot be lowered (a formula) is an error naming
/// the field.
pub fn lower(resolved: &Resolved) -> Result<Lowered, CodegenError> {
    let spec = resolved.spec;
    let mut cx = Scope::default();
    let g_const = cx.graph.constant(spec.units.gravity_constant());
    cx.define("g", g_const);
    let t = cx.graph.var(0);
    cx.define("t", t);

    // The links: one per joint rotation (one for a fixed joint), the body on the last.
    let zero = cx.graph.zero();
    let Links {
        mut links,
        coord_link,
        last_link,
    } = links(resolved, zero);
    let body_link: HashMap<&str, usize> = spec
        .bodies
        .iter()
        .zip(&last_link)
        .map(|(b, &l)| (b.name.as_str(), l))
        .collect();

    let nf = resolved.free.len();
    let layout = Layout::of(resolved);
    let speeds: Vec<SpeedInfo> = resolved
        .speeds
        .iter()
        .map(|s| SpeedInfo {
            name: s.name.clone(),
            def: match s.kind {
                SpeedKind::RateOf(k) => SpeedDef::RateOf(k),
                SpeedKind::BodyRate { body, axis } => SpeedDef::BodyRate {
                    link: last_link[body],
                    axis,
                },
            },
        })
        .collect();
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
        cx.define(p.name.clone(), id);
    }
    // The spec's inputs, then the hybrid elements' internal ones.
    for (i, input) in layout.inputs.iter().enumerate() {
        let v = cx.graph.var(layout.input_var(i));
        cx.define(input.name.clone(), v);
    }

    // Free coordinates are states; the others get their formulas.
    let mut coords: Vec<Coord> = Vec::with_capacity(resolved.coordinates.len());
    for (i, c) in resolved.coordinates.iter().enumerate() {
        let zero = cx.graph.zero();
        let (motion, q, qd) = match resolved.free.iter().position(|&f| f == i) {
            Some(index) => (
                Motion::Free { index },
                cx.graph
                    .var(layout.state_var(layout.coordinate_states[index])),
                cx.graph.var(qd_vars[index]),
            ),
            None => (Motion::Locked, zero, zero),
        };
        let name = c.info.name.to_string();
        let link = coord_link[i];
        coords.push(Coord {
            name,
            motion,
            q,
            qd,
            qdd: zero,
            link,
        });
    }
    for c in coords
        .iter()
        .filter(|c| matches!(c.motion, Motion::Free { .. }))
    {
        cx.define(c.name.clone(), c.q);
        cx.define(format!("{}_dot", c.name), c.qd);
    }
    for (k, speed) in speeds.iter().enumerate() {
        let v = cx.graph.var(layout.state_var(layout.speed_states[k]));
        cx.define(speed.name.clone(), v);
    }
    let aux_vars: Vec<Id> = layout
        .aux_states
        .iter()
        .map(|&s| cx.graph.var(layout.state_var(s)))
        .collect();
    for (a, &v) in resolved.auxiliary.iter().zip(&aux_vars) {
        cx.define(a.name, v);
    }
    for (i, c) in resolved.coordinates.iter().enumerate() {
        let info = &c.info;
        let path = format!("bodies[{}].joint.coordinate `{}`", info.body, info.name);
        match info.motion {
            gimbalgen_spec::Motion::Free => continue,
            gimbalgen_spec::Motion::Prescribed(p) => {
                coords[i].motion = Motion::Prescribed;
                coords[i].q = cx.scalar(&p.position, &format!("{path}.prescribed.position"))?;
                coords[i].qd = cx.scalar(&p.rate, &format!("{path}.prescribed.rate"))?;
                coords[i].qdd =
                    cx.scalar(&p.acceleration, &format!("{path}.prescribed.acceleration"))?;
            }
            gimbalgen_spec::Motion::Locked(angle) => {
                coords[i].q = cx.scalar(angle, &format!("{path}.locked"))?;
            }
        }
        cx.define(info.name, coords[i].q);
        cx.define(info.rate_name(), coords[i].qd);
    }

    mass_properties(&mut cx, spec, &mut links, &last_link)?;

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
    let acceleration = match &spec.base.acceleration {
        Some(v) => cx.vec3(v, "base.acceleration")?,
        None => [z; 3],
    };
    let frame = resolved.base_frame.map(|b| last_link[b]);
    let velocity = match (&spec.base.velocity, frame) {
        (Some(v), Some(_)) => Some(cx.vec3(v, "base.velocity")?),
        _ => None,
    };
    base::prescribe(&mut cx.graph, &mut tree, frame, acceleration, velocity);

    let mut loads = LowerCx {
        scope: cx,
        tree,
        body_link: &body_link,
        aux_states: &layout.aux_states,
        spring_energy: z,
        aux: Vec::new(),
        nonsmooth: Vec::new(),
        outputs: Vec::new(),
        torque_unit: crate::layout::torque_unit(spec),
    };
    for (fi, force) in spec.forces.iter().enumerate() {
        forces::lower(&mut loads, &format!("forces[{fi}]"), force)?;
    }
    let LowerCx {
        scope: mut cx,
        tree,
        spring_energy,
        aux,
        nonsmooth,
        outputs: element_outputs,
        ..
    } = loads;

    let mut outputs = Vec::with_capacity(spec.outputs.len() + element_outputs.len());
    for (oi, o) in spec.outputs.iter().enumerate() {
        outputs.push(cx.scalar(&o.value, &format!("outputs[{oi}].value"))?);
    }
    let requirements = requirements::lower(&mut cx, &layout, &resolved.requirements)?;
    let (element_signals, element_exprs): (Vec<_>, Vec<_>) = element_outputs.into_iter().unzip();
    outputs.extend(element_exprs);
    Ok(Lowered {
        graph: cx.graph,
        layout,
        tree,
        outputs,
        spring_energy,
        speeds,
        aux,
        qd_vars,
        nonsmooth,
        requirements,
        element_outputs: element_signals,
    })
}

/// The tree's links, before their offsets and bodies are lowered.
struct Links {
    /// Links in tree order.
    links: Vec<Link>,
    /// The link each coordinate turns.
    coord_link: Vec<usize>,
    /// The link carrying each body (the last of its joint).
    last_link: Vec<usize>,
}

/// One link per joint rotation of each body (one for a fixed joint), offsets still `zero`.
fn links(resolved: &Resolved, zero: Id) -> Links {
    let mut links: Vec<Link> = Vec::new();
    let mut coord_link: Vec<usize> = Vec::with_capacity(resolved.coordinates.len());
    let mut last_link: Vec<usize> = Vec::with_capacity(resolved.spec.bodies.len());
    for bi in 0..resolved.spec.bodies.len() {
        let parent = resolved.parents[bi].map(|p| last_link[p]);
        let steps: Vec<(usize, [f64; 3])> = resolved
            .coordinates
            .iter()
            .enumerate()
            .filter(|(_, c)| c.info.body == bi)
            .map(|(i, c)| (i, c.axis))
            .collect();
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
        for (k, (coordinate, axis)) in steps.into_iter().enumerate() {
            let link = links.len();
            coord_link.push(link);
            links.push(Link {
                parent: if k == 0 { parent } else { Some(link - 1) },
                offset: [zero; 3],
                axis,
                coord: Some(coordinate),
                body: None,
                spec_body: bi,
            });
        }
        last_link.push(links.len() - 1);
    }
    Links {
        links,
        coord_link,
        last_link,
    }
}

/// Lowers each body's joint offset (onto the first link of its joint) and mass properties
/// (onto the last).
fn mass_properties(
    cx: &mut Scope,
    spec: &Spec,
    links: &mut [Link],
    last_link: &[usize],
) -> Result<(), CodegenError> {
    for (bi, body) in spec.bodies.iter().enumerate() {
        let first = links.iter().position(|l| l.spec_body == bi).unwrap_or(0);
        let last = last_link[bi];
        links[first].offset = cx.vec3(&body.joint.offset, &format!("bodies[{bi}].joint.offset"))?;
        let path = format!("bodies[{bi}]");
        let mass = cx.scalar(&body.mass, &format!("{path}.mass"))?;
        let com = cx.vec3(&body.com, &format!("{path}.com"))?;
        let i = &body.inertia;
        let f = |cx: &mut Scope, s: &Scalar, n: &str| cx.scalar(s, &format!("{path}.inertia.{n}"));
        let (xx, yy, zz) = (
            f(cx, &i.xx, "xx")?,
            f(cx, &i.yy, "yy")?,
            f(cx, &i.zz, "zz")?,
        );
        let (xy, xz, yz) = (
            f(cx, &i.xy, "xy")?,
            f(cx, &i.xz, "xz")?,
            f(cx, &i.yz, "yz")?,
        );
        let inertia: M3 = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]];
        links[last].body = Some(MassProps { mass, com, inertia });
    }
    Ok(())
}
