//! Symbolic 3-vectors, 3×3 matrices and the spatial (6D) algebra of rigid bodies built on them:
//! motion and force vectors as angular/linear pairs, frame transforms, and inertias split into
//! 3×3 blocks. Every operation goes through the [`Graph`], so zeros and ones fold away.

use crate::expr::{Graph, Id};

/// A symbolic 3-vector.
pub type V3 = [Id; 3];
/// A symbolic 3×3 matrix, row-major.
pub type M3 = [[Id; 3]; 3];

/// The zero vector.
pub fn v_zero(g: &mut Graph) -> V3 {
    let z = g.zero();
    [z; 3]
}

/// A vector of constants.
pub fn v_const(g: &mut Graph, v: [f64; 3]) -> V3 {
    v.map(|x| g.constant(x))
}

/// `a + b`
pub fn v_add(g: &mut Graph, a: V3, b: V3) -> V3 {
    [g.add(a[0], b[0]), g.add(a[1], b[1]), g.add(a[2], b[2])]
}

/// `a - b`
pub fn v_sub(g: &mut Graph, a: V3, b: V3) -> V3 {
    [g.sub(a[0], b[0]), g.sub(a[1], b[1]), g.sub(a[2], b[2])]
}

/// `-a`
pub fn v_neg(g: &mut Graph, a: V3) -> V3 {
    a.map(|x| g.neg(x))
}

/// `k a`
pub fn v_scale(g: &mut Graph, k: Id, a: V3) -> V3 {
    a.map(|x| g.mul(k, x))
}

/// `a · b`
pub fn v_dot(g: &mut Graph, a: V3, b: V3) -> Id {
    g.dot(&[(a[0], b[0]), (a[1], b[1]), (a[2], b[2])])
}

/// `a × b`
pub fn v_cross(g: &mut Graph, a: V3, b: V3) -> V3 {
    let c0 = g.dot(&[(a[1], b[2])]);
    let c0 = sub_prod(g, c0, a[2], b[1]);
    let c1 = g.dot(&[(a[2], b[0])]);
    let c1 = sub_prod(g, c1, a[0], b[2]);
    let c2 = g.dot(&[(a[0], b[1])]);
    let c2 = sub_prod(g, c2, a[1], b[0]);
    [c0, c1, c2]
}

fn sub_prod(g: &mut Graph, acc: Id, a: Id, b: Id) -> Id {
    let p = g.mul(a, b);
    g.sub(acc, p)
}

/// `m v`
pub fn m_vec(g: &mut Graph, m: &M3, v: V3) -> V3 {
    [0, 1, 2].map(|i| g.dot(&[(m[i][0], v[0]), (m[i][1], v[1]), (m[i][2], v[2])]))
}

/// `mᵀ v`
pub fn mt_vec(g: &mut Graph, m: &M3, v: V3) -> V3 {
    [0, 1, 2].map(|i| g.dot(&[(m[0][i], v[0]), (m[1][i], v[1]), (m[2][i], v[2])]))
}

/// `a b`
pub fn m_mul(g: &mut Graph, a: &M3, b: &M3) -> M3 {
    [0, 1, 2].map(|i| {
        [0, 1, 2].map(|j| g.dot(&[(a[i][0], b[0][j]), (a[i][1], b[1][j]), (a[i][2], b[2][j])]))
    })
}

/// `mᵀ`
pub fn m_transpose(m: &M3) -> M3 {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[j][i]))
}

/// `a + b`
pub fn m_add(g: &mut Graph, a: &M3, b: &M3) -> M3 {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| g.add(a[i][j], b[i][j])))
}

/// `a - b`
pub fn m_sub(g: &mut Graph, a: &M3, b: &M3) -> M3 {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| g.sub(a[i][j], b[i][j])))
}

/// The cross-product matrix `[v]×` (so that `[v]× w = v × w`).
pub fn skew(g: &mut Graph, v: V3) -> M3 {
    let z = g.zero();
    let n = v.map(|x| g.neg(x));
    [[z, n[2], v[1]], [v[2], z, n[0]], [n[1], v[0], z]]
}

/// `eᵀ s e` for a symmetric `s`, computing only the upper triangle.
pub fn congruence_t(g: &mut Graph, e: &M3, s: &M3) -> M3 {
    let se = m_mul(g, s, e);
    let mut out = [[g.zero(); 3]; 3];
    for i in 0..3 {
        for j in i..3 {
            let v = g.dot(&[
                (e[0][i], se[0][j]),
                (e[1][i], se[1][j]),
                (e[2][i], se[2][j]),
            ]);
            out[i][j] = v;
            out[j][i] = v;
        }
    }
    out
}

/// A spatial motion or force vector: angular part first, linear part second (Featherstone).
#[derive(Debug, Clone, Copy)]
pub struct Sv {
    /// Angular part (angular velocity, or moment about the frame origin).
    pub ang: V3,
    /// Linear part (velocity of the frame origin, or force).
    pub lin: V3,
}

impl Sv {
    /// The zero spatial vector.
    pub fn zero(g: &mut Graph) -> Sv {
        Sv {
            ang: v_zero(g),
            lin: v_zero(g),
        }
    }

    /// `a + b`
    pub fn add(g: &mut Graph, a: Sv, b: Sv) -> Sv {
        Sv {
            ang: v_add(g, a.ang, b.ang),
            lin: v_add(g, a.lin, b.lin),
        }
    }

    /// `a - b`
    pub fn sub(g: &mut Graph, a: Sv, b: Sv) -> Sv {
        Sv {
            ang: v_sub(g, a.ang, b.ang),
            lin: v_sub(g, a.lin, b.lin),
        }
    }

    /// `k a`
    pub fn scale(g: &mut Graph, k: Id, a: Sv) -> Sv {
        Sv {
            ang: v_scale(g, k, a.ang),
            lin: v_scale(g, k, a.lin),
        }
    }

    /// `a · b` (a motion with a force: power).
    pub fn dot(g: &mut Graph, a: Sv, b: Sv) -> Id {
        let x = v_dot(g, a.ang, b.ang);
        let y = v_dot(g, a.lin, b.lin);
        g.add(x, y)
    }

    /// Motion cross motion `v ×m m`.
    pub fn cross_motion(g: &mut Graph, v: Sv, m: Sv) -> Sv {
        let ang = v_cross(g, v.ang, m.ang);
        let a = v_cross(g, v.ang, m.lin);
        let b = v_cross(g, v.lin, m.ang);
        Sv {
            ang,
            lin: v_add(g, a, b),
        }
    }

    /// Motion cross force `v ×f f`.
    pub fn cross_force(g: &mut Graph, v: Sv, f: Sv) -> Sv {
        let a = v_cross(g, v.ang, f.ang);
        let b = v_cross(g, v.lin, f.lin);
        let lin = v_cross(g, v.ang, f.lin);
        Sv {
            ang: v_add(g, a, b),
            lin,
        }
    }
}

/// A frame transform from a parent frame to a child frame: `e` maps parent coordinates to child
/// coordinates, `r` is the child origin in parent coordinates.
#[derive(Debug, Clone, Copy)]
pub struct Xform {
    /// Rotation, parent → child coordinates.
    pub e: M3,
    /// Child origin in parent coordinates.
    pub r: V3,
    /// When the rotation is about a coordinate axis: that axis, for the cheaper congruences.
    pub about: Option<AxisRotation>,
}

/// A rotation by an angle θ about coordinate axis `k` of the parent (child axes `= R ·` parent
/// axes), kept with the products of its cosine and sine that the congruences reuse.
#[derive(Debug, Clone, Copy)]
pub struct AxisRotation {
    /// The axis: 0, 1 or 2.
    pub k: usize,
    /// cos θ
    pub c: Id,
    /// sin θ (negated for a negative axis)
    pub s: Id,
    /// sin² θ
    pub ss: Id,
    /// cos² θ
    pub cc: Id,
    /// sin θ cos θ
    pub sc: Id,
    /// cos 2θ = 1 - 2 sin² θ
    pub c2: Id,
}

impl AxisRotation {
    /// The rotation about axis `k` (sign `+1` or `-1`) by the angle with cosine `c` and sine `s`.
    pub fn new(g: &mut Graph, k: usize, sign: f64, c: Id, s: Id) -> AxisRotation {
        let s = if sign < 0.0 { g.neg(s) } else { s };
        let ss = g.powi(s, 2);
        let one = g.one();
        let cc = g.sub(one, ss);
        let c2 = g.sub(cc, ss);
        let sc = g.mul(s, c);
        AxisRotation {
            k,
            c,
            s,
            ss,
            cc,
            sc,
            c2,
        }
    }

    /// The in-plane axes `(i, j)`: the rotation takes `e_i → c e_i + s e_j`.
    fn plane(&self) -> (usize, usize) {
        ((self.k + 1) % 3, (self.k + 2) % 3)
    }

    /// `R a` for a vector of in-plane components.
    fn rotate2(&self, g: &mut Graph, x: Id, y: Id) -> (Id, Id) {
        let xc = g.mul(x, self.c);
        let ys = g.mul(y, self.s);
        let xs = g.mul(x, self.s);
        let yc = g.mul(y, self.c);
        (g.sub(xc, ys), g.add(xs, yc))
    }

    /// `R s Rᵀ` for a symmetric `s`. In the plane, with `δ = a - d`:
    /// `a' = a - y`, `d' = d + y`, `b' = δ sc + b cos 2θ`, where `y = δ s² + 2 b sc`.
    pub fn congruence_sym(&self, g: &mut Graph, s: &M3) -> M3 {
        let (i, j) = self.plane();
        let k = self.k;
        let mut out = *s;
        let (a, b, d) = (s[i][i], s[i][j], s[j][j]);
        let delta = g.sub(a, d);
        let t = g.mul(delta, self.ss);
        let two = g.constant(2.0);
        let b2 = g.mul(two, b);
        let u = g.mul(b2, self.sc);
        let y = g.add(t, u);
        out[i][i] = g.sub(a, y);
        out[j][j] = g.add(d, y);
        let ds = g.mul(delta, self.sc);
        let bc = g.mul(b, self.c2);
        let bij = g.add(ds, bc);
        out[i][j] = bij;
        out[j][i] = bij;
        let (x, y) = self.rotate2(g, s[i][k], s[j][k]);
        out[i][k] = x;
        out[k][i] = x;
        out[j][k] = y;
        out[k][j] = y;
        out
    }

    /// `R m Rᵀ` for a general `m`. In the plane, with `δ = a - d`, `y = δ s² + (q + r) sc`:
    /// `a' = a - y`, `d' = d + y`, `q' = δ sc + q c² - r s²`, `r' = δ sc + r c² - q s²`.
    pub fn congruence(&self, g: &mut Graph, m: &M3) -> M3 {
        let (i, j) = self.plane();
        let k = self.k;
        let mut out = *m;
        let (a, q, r, d) = (m[i][i], m[i][j], m[j][i], m[j][j]);
        let delta = g.sub(a, d);
        let t = g.mul(delta, self.ss);
        let qr = g.add(q, r);
        let u = g.mul(qr, self.sc);
        let y = g.add(t, u);
        out[i][i] = g.sub(a, y);
        out[j][j] = g.add(d, y);
        let ds = g.mul(delta, self.sc);
        let qc = g.mul(q, self.cc);
        let rs = g.mul(r, self.ss);
        let rc = g.mul(r, self.cc);
        let qs = g.mul(q, self.ss);
        let q1 = g.add(ds, qc);
        out[i][j] = g.sub(q1, rs);
        let r1 = g.add(ds, rc);
        out[j][i] = g.sub(r1, qs);
        let (x, y) = self.rotate2(g, m[i][k], m[j][k]);
        out[i][k] = x;
        out[j][k] = y;
        let (x, y) = self.rotate2(g, m[k][i], m[k][j]);
        out[k][i] = x;
        out[k][j] = y;
        out
    }
}

impl Xform {
    /// A motion vector from parent to child coordinates.
    pub fn motion(&self, g: &mut Graph, m: Sv) -> Sv {
        let ang = m_vec(g, &self.e, m.ang);
        let wr = v_cross(g, m.ang, self.r);
        let l = v_add(g, m.lin, wr);
        Sv {
            ang,
            lin: m_vec(g, &self.e, l),
        }
    }

    /// A force vector from child to parent coordinates (the transpose of [`Xform::motion`]).
    pub fn force_to_parent(&self, g: &mut Graph, f: Sv) -> Sv {
        let lin = mt_vec(g, &self.e, f.lin);
        let n = mt_vec(g, &self.e, f.ang);
        let rf = v_cross(g, self.r, lin);
        Sv {
            ang: v_add(g, n, rf),
            lin,
        }
    }

    /// A spatial inertia from child to parent coordinates: `Xᵀ I X`.
    pub fn inertia_to_parent(&self, g: &mut Graph, i: &Inertia6) -> Inertia6 {
        // rotate: blocks become eᵀ · e
        let (a, b, c) = match &self.about {
            Some(rot) => (
                rot.congruence_sym(g, &i.a),
                rot.congruence(g, &i.b),
                rot.congruence_sym(g, &i.c),
            ),
            None => {
                let et = m_transpose(&self.e);
                let be = m_mul(g, &i.b, &self.e);
                (
                    congruence_t(g, &self.e, &i.a),
                    m_mul(g, &et, &be),
                    congruence_t(g, &self.e, &i.c),
                )
            }
        };
        // translate by r: A' = A - K - Kᵀ - R C R, B' = B + R C, with K = B R
        let rx = skew(g, self.r);
        let k = m_mul(g, &b, &rx);
        let rc = m_mul(g, &rx, &c);
        let mut a2 = [[g.zero(); 3]; 3];
        for row in 0..3 {
            for col in row..3 {
                let kk = g.add(k[row][col], k[col][row]);
                let rcr = g.dot(&[
                    (rc[row][0], rx[0][col]),
                    (rc[row][1], rx[1][col]),
                    (rc[row][2], rx[2][col]),
                ]);
                let s = g.add(kk, rcr);
                let v = g.sub(a[row][col], s);
                a2[row][col] = v;
                a2[col][row] = v;
            }
        }
        Inertia6 {
            a: a2,
            b: m_add(g, &b, &rc),
            c,
        }
    }
}

/// A spatial inertia (rigid or articulated) about a frame origin, in 3×3 blocks:
/// `[n; f] = [[a, b], [bᵀ, c]] [ω; v]`, with `a` and `c` symmetric.
#[derive(Debug, Clone, Copy)]
pub struct Inertia6 {
    /// Angular block.
    pub a: M3,
    /// Coupling block.
    pub b: M3,
    /// Linear block.
    pub c: M3,
}

impl Inertia6 {
    /// A rigid body of mass `m`, centre of mass `com` and inertia `ic` about the centre of
    /// mass, all in this frame: `a = ic - m [c]×²`, `b = m [c]×`, `c = m 1`.
    pub fn rigid(g: &mut Graph, m: Id, com: V3, ic: &M3) -> Inertia6 {
        let cx = skew(g, com);
        let mc = m_scale(g, m, &cx);
        let mut a = [[g.zero(); 3]; 3];
        for i in 0..3 {
            for j in i..3 {
                // (m [c]×[c]×ᵀ)_ij = m (|c|² δij - c_i c_j)
                let shift = if i == j {
                    let (p, q) = ((i + 1) % 3, (i + 2) % 3);
                    let s = g.dot(&[(com[p], com[p]), (com[q], com[q])]);
                    g.mul(m, s)
                } else {
                    let cc = g.mul(com[i], com[j]);
                    let mcc = g.mul(m, cc);
                    g.neg(mcc)
                };
                let v = g.add(ic[i][j], shift);
                a[i][j] = v;
                a[j][i] = v;
            }
        }
        let z = g.zero();
        Inertia6 {
            a,
            b: mc,
            c: [[m, z, z], [z, m, z], [z, z, m]],
        }
    }

    /// The zero inertia.
    pub fn zero(g: &mut Graph) -> Inertia6 {
        let z = g.zero();
        Inertia6 {
            a: [[z; 3]; 3],
            b: [[z; 3]; 3],
            c: [[z; 3]; 3],
        }
    }

    /// `a + b`
    pub fn add(g: &mut Graph, x: &Inertia6, y: &Inertia6) -> Inertia6 {
        Inertia6 {
            a: m_add(g, &x.a, &y.a),
            b: m_add(g, &x.b, &y.b),
            c: m_add(g, &x.c, &y.c),
        }
    }

    /// `I v`
    pub fn apply(&self, g: &mut Graph, v: Sv) -> Sv {
        let a = m_vec(g, &self.a, v.ang);
        let b = m_vec(g, &self.b, v.lin);
        let bt = mt_vec(g, &self.b, v.ang);
        let c = m_vec(g, &self.c, v.lin);
        Sv {
            ang: v_add(g, a, b),
            lin: v_add(g, bt, c),
        }
    }

    /// The inertia with row and column `k` of the 6×6 matrix (angular first) set to zero.
    pub fn clear_axis(&mut self, g: &mut Graph, k: usize) {
        let z = g.zero();
        for j in 0..3 {
            if k < 3 {
                self.a[k][j] = z;
                self.a[j][k] = z;
                self.b[k][j] = z;
            } else {
                self.c[k - 3][j] = z;
                self.c[j][k - 3] = z;
                self.b[j][k - 3] = z;
            }
        }
    }

    /// `I - u uᵀ k` (the articulated-inertia update with `k = 1/D`), symmetric blocks computed once.
    pub fn minus_outer(&self, g: &mut Graph, u: Sv, k: Id) -> Inertia6 {
        let uk = Sv::scale(g, k, u);
        let mut out = *self;
        for i in 0..3 {
            for j in 0..3 {
                if j >= i {
                    let pa = g.mul(uk.ang[i], u.ang[j]);
                    let va = g.sub(self.a[i][j], pa);
                    out.a[i][j] = va;
                    out.a[j][i] = va;
                    let pc = g.mul(uk.lin[i], u.lin[j]);
                    let vc = g.sub(self.c[i][j], pc);
                    out.c[i][j] = vc;
                    out.c[j][i] = vc;
                }
                let pb = g.mul(uk.ang[i], u.lin[j]);
                out.b[i][j] = g.sub(self.b[i][j], pb);
            }
        }
        out
    }
}

/// The velocity-product force `v ×f (I v)` of a rigid body of mass `m`, centre of mass `com`
/// and inertia `ic` about it (all in this frame), moving with `v`, through the centre of mass:
/// with the momentum `p = m (v + ω × c)`, it is `[ω × (I_c ω) + c × (ω × p); ω × p]` (`v × p`
/// vanishes for the part of `v` along `p`, and the Jacobi identity moves the rest). For a
/// diagonal `ic` the gyroscopic term is `(I_zz - I_yy) ω_y ω_z`, … . About half the operations
/// of [`Inertia6::rigid`] applied and crossed.
pub fn rigid_bias_force(g: &mut Graph, m: Id, com: V3, ic: &M3, v: Sv) -> Sv {
    let w = v.ang;
    let wc = v_cross(g, w, com);
    let vc = v_add(g, v.lin, wc);
    let p = v_scale(g, m, vc);
    let lin = v_cross(g, w, p);
    let diagonal = (0..3).all(|i| (0..3).all(|j| i == j || g.is_const(ic[i][j], 0.0)));
    let gyro = if diagonal {
        [0, 1, 2].map(|i| {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let d = g.sub(ic[k][k], ic[j][j]);
            let ww = g.mul(w[j], w[k]);
            g.mul(d, ww)
        })
    } else {
        let l = m_vec(g, ic, w);
        v_cross(g, w, l)
    };
    let cf = v_cross(g, com, lin);
    Sv {
        ang: v_add(g, gyro, cf),
        lin,
    }
}

/// Entry `k` of a spatial vector: `ang[k]` for `k < 3`, `lin[k - 3]` after.
pub fn sv_entry(v: Sv, k: usize) -> Id {
    if k < 3 { v.ang[k] } else { v.lin[k - 3] }
}

/// Sets entry `k` of a spatial vector (as [`sv_entry`] numbers them) to `x`.
pub fn set_entry(v: &mut Sv, k: usize, x: Id) {
    if k < 3 {
        v.ang[k] = x
    } else {
        v.lin[k - 3] = x
    }
}

/// `k m`
pub fn m_scale(g: &mut Graph, k: Id, m: &M3) -> M3 {
    m.map(|row| row.map(|x| g.mul(k, x)))
}

/// The rotation by `angle` (given as its cosine and sine) about the numeric unit axis `a`, as
/// the matrix whose columns are the rotated axes in the original frame (Rodrigues), entries
/// assembled from their numeric coefficients so that a coordinate axis gives the plain form.
pub fn rotation(g: &mut Graph, a: [f64; 3], cos: Id, sin: Id) -> M3 {
    let mut r = [[g.zero(); 3]; 3];
    // [a]× entries
    let ax = [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]];
    for i in 0..3 {
        for j in 0..3 {
            let kron = if i == j { 1.0 } else { 0.0 };
            let k1 = a[i] * a[j];
            let kc = kron - k1;
            let ks = ax[i][j];
            let one = g.constant(k1);
            let c = g.constant(kc);
            let s = g.constant(ks);
            let tc = g.mul(c, cos);
            let ts = g.mul(s, sin);
            let e = g.add(one, tc);
            r[i][j] = g.add(e, ts);
        }
    }
    r
}
