//! The body tree and what hangs on it: parents, joints (axes, coordinates and their motion),
//! mass, centre of mass and inertia at the default parameter values.

use super::formulas::Scope;
use super::{Checker, short};
use crate::names::{Motion, axis_path, coordinate_path};
use crate::requirements::Rule;
use crate::suggest::did_you_mean;
use crate::types::{Axis, Body, Coordinate, Joint, Scalar};

/// The axis names a joint accepts.
const AXIS_NAMES: [&str; 6] = ["x", "y", "z", "-x", "-y", "-z"];

impl Checker<'_> {
    /// Every body, then the tree as a whole.
    pub(super) fn bodies(&mut self) {
        let spec = self.spec;
        if spec.bodies.is_empty() {
            self.report(
                "bodies",
                "the model has no bodies; add at least one body on a joint to `base` (see \
                 model-spec/README.md for an example)",
            );
            return;
        }
        let mut loaded = Vec::with_capacity(spec.bodies.len());
        let mut tree_ok = true;
        for (i, body) in spec.bodies.iter().enumerate() {
            tree_ok &= self.parent(i, body);
            self.joint(i, &body.joint);
            loaded.push(self.mass_properties(i, body));
        }
        self.cycles();
        if tree_ok {
            self.massless_free_coordinates(&loaded);
        }
    }

    /// `bodies[i].parent`: `base` or a body declared earlier. Returns whether it is.
    fn parent(&mut self, i: usize, body: &Body) -> bool {
        let spec = self.spec;
        let parent = body.parent.as_str();
        let path = format!("bodies[{i}].parent");
        if parent == "base" {
            return true;
        }
        match spec.body_index(parent) {
            Some(j) if j < i => true,
            Some(j) if j == i => {
                self.report(path, format!("body `{parent}` is its own parent; give `base` or a body declared before it"));
                false
            }
            Some(j) => {
                self.report(
                    path,
                    format!(
                        "parent `{parent}` is declared later (bodies[{j}]); declare `{parent}` \
                         before `{}`: a body's parent must come before it",
                        body.name
                    ),
                );
                false
            }
            None => {
                let candidates =
                    std::iter::once("base").chain(spec.bodies.iter().map(|b| b.name.as_str()));
                let hint = did_you_mean(parent, candidates);
                self.report(
                    path,
                    format!("unknown parent body `{parent}`{hint}; a parent is `base` or a body declared before this one"),
                );
                false
            }
        }
    }

    /// Cycles in the parent relation (bodies that are their own ancestors), each reported once
    /// at its first body. Self-parents are reported by [`Checker::parent`].
    fn cycles(&mut self) {
        let spec = self.spec;
        let n = spec.bodies.len();
        let parent_of = |i: usize| spec.body_index(&spec.bodies[i].parent);
        for start in 0..n {
            let mut members = vec![start];
            let mut current = parent_of(start);
            while let Some(j) = current {
                if j == start || members.len() > n {
                    break;
                }
                members.push(j);
                current = parent_of(j);
            }
            let is_cycle = current == Some(start) && members.len() > 1;
            if is_cycle && members.iter().all(|&m| m >= start) {
                let mut names: Vec<&str> = members
                    .iter()
                    .map(|&m| spec.bodies[m].name.as_str())
                    .collect();
                names.push(&spec.bodies[start].name);
                self.report(
                    format!("bodies[{start}].parent"),
                    format!(
                        "parent cycle {}: a body cannot be its own ancestor; the bodies must form \
                         a tree rooted at `base`",
                        names
                            .iter()
                            .map(|n| format!("`{n}`"))
                            .collect::<Vec<_>>()
                            .join(" -> ")
                    ),
                );
            }
        }
    }

    /// `bodies[i].joint`: offset, axes, coordinates and their motion.
    fn joint(&mut self, i: usize, joint: &Joint) {
        for (k, component) in joint.offset.iter().enumerate() {
            self.value(
                component,
                &format!("bodies[{i}].joint.offset[{k}]"),
                Scope::Constant,
            );
        }
        let mut directions = Vec::new();
        for (k, axis) in joint.axes().iter().enumerate() {
            directions.push(self.axis(&axis_path(i, joint, k), axis));
        }
        for (k, coordinate) in joint.coordinates().iter().enumerate() {
            self.coordinate(&coordinate_path(i, joint, k), coordinate);
        }
        // Consecutive parallel axes of two free coordinates turn the body about one line.
        let coordinates = joint.coordinates();
        for k in 1..directions.len() {
            let (Some(a), Some(b)) = (directions[k - 1], directions[k]) else {
                continue;
            };
            let cross = [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ];
            let parallel = cross.iter().map(|c| c * c).sum::<f64>() < 1e-18;
            let free = |c: &Coordinate| c.motion() == Motion::Free;
            if parallel && free(&coordinates[k - 1]) && free(&coordinates[k]) {
                self.report(
                    axis_path(i, joint, k),
                    format!(
                        "parallel to axes[{}]: free coordinates `{}` and `{}` would turn the body \
                         about the same line, so the mass matrix is singular; choose another axis \
                         (e.g. [\"z\", \"y\", \"x\"]) or prescribe or lock one of them",
                        k - 1,
                        coordinates[k - 1].name(),
                        coordinates[k].name()
                    ),
                );
            }
        }
    }

    /// One axis (of a joint, or of a body-rate speed); its unit direction when valid.
    pub(super) fn axis(&mut self, path: &str, axis: &Axis) -> Option<[f64; 3]> {
        let direction = axis.direction();
        if direction.is_some() {
            return direction;
        }
        let message = match axis {
            Axis::Named(name) => format!(
                "unknown axis \"{name}\"{}; use \"x\", \"y\", \"z\", \"-x\", \"-y\", \"-z\" or \
                 a vector such as [0, 0, 1]",
                did_you_mean(name, AXIS_NAMES)
            ),
            Axis::Vector(v) if v.iter().all(|c| c.is_finite()) => format!(
                "zero-length axis [{}, {}, {}]; give a direction such as \"z\" or [0, 0, 1]",
                short(v[0]),
                short(v[1]),
                short(v[2])
            ),
            Axis::Vector(v) => format!(
                "axis [{}, {}, {}] is not finite; give a direction such as \"z\" or [0, 0, 1]",
                v[0], v[1], v[2]
            ),
        };
        self.report(path, message);
        None
    }

    /// One coordinate: its motion is one of free, prescribed, locked, and its formulas check.
    fn coordinate(&mut self, path: &str, coordinate: &Coordinate) {
        let Coordinate::Detailed(spec) = coordinate else {
            return;
        };
        let name = &spec.name;
        if spec.prescribed.is_some() && spec.locked.is_some() {
            self.report(
                path,
                format!(
                    "`{name}` is both prescribed and locked; a coordinate is free, prescribed or \
                     locked: remove `prescribed` or `locked`"
                ),
            );
        }
        if let Some(p) = &spec.prescribed {
            for (field, value) in [
                ("position", &p.position),
                ("rate", &p.rate),
                ("acceleration", &p.acceleration),
            ] {
                self.value(value, &format!("{path}.prescribed.{field}"), Scope::Motion);
            }
        }
        if let Some(angle) = &spec.locked {
            self.value(angle, &format!("{path}.locked"), Scope::Constant);
        }
        if let Some(initial) = spec.initial {
            if !initial.is_finite() {
                self.report(
                    format!("{path}.initial"),
                    format!("{initial} is not a finite number"),
                );
            } else if spec.prescribed.is_some() || spec.locked.is_some() {
                self.report(
                    format!("{path}.initial"),
                    format!(
                        "`initial` applies only to free coordinates; `{name}` is {}, so its \
                         position is given by its formula: remove `initial`",
                        if spec.prescribed.is_some() {
                            "prescribed"
                        } else {
                            "locked"
                        }
                    ),
                );
            }
        }
    }

    /// Mass, centre of mass and inertia of body `i`. Returns whether it carries mass or inertia
    /// (`true` when that cannot be computed, so nothing more is reported for it).
    fn mass_properties(&mut self, i: usize, body: &Body) -> bool {
        let mass = self.value(&body.mass, &format!("bodies[{i}].mass"), Scope::Constant);
        if mass.is_some() {
            self.require(
                format!("bodies[{i}].mass"),
                Rule::Bound {
                    value: body.mass.clone(),
                    bound: 0.0,
                    strict: false,
                    statement: "a mass must be >= 0 (0 makes a massless link)".into(),
                },
            );
        }
        for (k, component) in body.com.iter().enumerate() {
            self.value(component, &format!("bodies[{i}].com[{k}]"), Scope::Constant);
        }
        let inertia = &body.inertia;
        let fields = [
            ("xx", &inertia.xx),
            ("yy", &inertia.yy),
            ("zz", &inertia.zz),
            ("xy", &inertia.xy),
            ("xz", &inertia.xz),
            ("yz", &inertia.yz),
        ];
        let values: Vec<Option<f64>> = fields
            .iter()
            .map(|(field, value)| {
                self.value(
                    value,
                    &format!("bodies[{i}].inertia.{field}"),
                    Scope::Constant,
                )
            })
            .collect();
        let [Some(xx), Some(yy), Some(zz), Some(xy), Some(xz), Some(yz)] = values[..] else {
            return true;
        };
        let entries = [
            &inertia.xx,
            &inertia.yy,
            &inertia.zz,
            &inertia.xy,
            &inertia.xz,
            &inertia.yz,
        ];
        self.require(
            format!("bodies[{i}].inertia"),
            Rule::Inertia(entries.map(Scalar::clone)),
        );
        let has_inertia = [xx, yy, zz, xy, xz, yz].iter().any(|v| *v != 0.0);
        mass.is_none_or(|m| m != 0.0) || has_inertia
    }

    /// A free coordinate that moves only massless bodies has a zero row in the mass matrix.
    /// `loaded[i]` says whether body `i` carries mass or inertia; parents precede children.
    fn massless_free_coordinates(&mut self, loaded: &[bool]) {
        let spec = self.spec;
        let mut subtree = loaded.to_vec();
        for i in (0..spec.bodies.len()).rev() {
            if let Some(parent) = spec.parent_index(i) {
                subtree[parent] |= subtree[i];
            }
        }
        for (i, body) in spec.bodies.iter().enumerate() {
            if subtree[i] {
                continue;
            }
            for (k, coordinate) in body.joint.coordinates().iter().enumerate() {
                if coordinate.motion() == Motion::Free {
                    self.report(
                        coordinate_path(i, &body.joint, k),
                        format!(
                            "free coordinate `{}` moves only massless bodies (`{}` and the bodies \
                             on it have no mass or inertia), so the mass matrix is singular; give \
                             one of them mass or inertia, or prescribe or lock `{}`",
                            coordinate.name(),
                            body.name,
                            coordinate.name()
                        ),
                    );
                }
            }
        }
    }
}
