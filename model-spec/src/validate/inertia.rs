//! Physical admissibility of an inertia tensor about the centre of mass: positive
//! semidefinite, and principal moments that satisfy the triangle inequality.

use super::short;

/// Relative tolerance of the checks, against the largest entry of the tensor.
const TOLERANCE: f64 = 1e-9;

/// An inertia tensor's entries, as the spec names them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Tensor {
    pub xx: f64,
    pub yy: f64,
    pub zz: f64,
    pub xy: f64,
    pub xz: f64,
    pub yz: f64,
}

/// A problem with a tensor: the entry to blame (`""` for the tensor as a whole) and why.
pub(crate) type Problem = (&'static str, String);

impl Tensor {
    fn matrix(&self) -> [[f64; 3]; 3] {
        [
            [self.xx, self.xy, self.xz],
            [self.xy, self.yy, self.yz],
            [self.xz, self.yz, self.zz],
        ]
    }

    /// Check that a rigid body can have this tensor about its centre of mass.
    pub(crate) fn check(&self) -> Result<(), Problem> {
        let entries = [self.xx, self.yy, self.zz, self.xy, self.xz, self.yz];
        let scale = entries.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if scale == 0.0 {
            return Ok(());
        }
        let tol = TOLERANCE * scale;
        for (field, v) in [("xx", self.xx), ("yy", self.yy), ("zz", self.zz)] {
            if v < -tol {
                return Err((
                    field,
                    format!(
                        "negative moment of inertia {}; a moment about an axis is >= 0",
                        short(v)
                    ),
                ));
            }
        }
        let moments = principal_moments(self.matrix());
        let listed = format!(
            "{}, {}, {}",
            short(moments[0]),
            short(moments[1]),
            short(moments[2])
        );
        if moments[0] < -tol {
            let pairs = [
                ("xy", self.xy, self.xx, self.yy, "xx * yy", "x y"),
                ("xz", self.xz, self.xx, self.zz, "xx * zz", "x z"),
                ("yz", self.yz, self.yy, self.zz, "yy * zz", "y z"),
            ];
            for (field, p, a, b, product, integrand) in pairs {
                // Scaled to avoid overflow: (p/s)^2 > (a/s)(b/s).
                let (p, a, b) = (p / scale, a / scale, b / scale);
                if p * p > a * b + TOLERANCE {
                    return Err((
                        field,
                        format!(
                            "the inertia tensor is not positive semidefinite (principal moments \
                             {listed}): |{field}| = {} exceeds sqrt({product}) = {}; a product \
                             of inertia is bounded by the moments about its two axes (and \
                             `{field}` is the tensor entry -∫ {integrand} dm)",
                            short(p.abs() * scale),
                            short((a * b).sqrt() * scale),
                        ),
                    ));
                }
            }
            return Err((
                "",
                format!(
                    "the inertia tensor is not positive semidefinite: its principal moments are \
                     {listed}; check the products of inertia xy, xz, yz"
                ),
            ));
        }
        let [a, b, c] = moments;
        if a + b < c - tol {
            return Err((
                "",
                format!(
                    "principal moments {listed} break the triangle inequality ({} + {} < {}): \
                     no rigid body has them; give the tensor about the centre of mass, in body \
                     axes",
                    short(a),
                    short(b),
                    short(c)
                ),
            ));
        }
        Ok(())
    }
}

/// Eigenvalues of a symmetric 3×3 matrix in ascending order (cyclic Jacobi rotations).
pub(super) fn principal_moments(matrix: [[f64; 3]; 3]) -> [f64; 3] {
    let scale = matrix.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return [matrix[0][0], matrix[1][1], matrix[2][2]];
    }
    let mut a = matrix.map(|row| row.map(|v| v / scale));
    for _sweep in 0..64 {
        let off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        if off < 1e-32 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            // Rotation in the (p, q) plane that zeroes a[p][q] (Numerical Recipes §11.1).
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            let mut rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
            rotation[p][p] = c;
            rotation[q][q] = c;
            rotation[p][q] = s;
            rotation[q][p] = -s;
            a = multiply(transpose(rotation), multiply(a, rotation));
        }
    }
    let mut moments = [a[0][0] * scale, a[1][1] * scale, a[2][2] * scale];
    moments.sort_by(f64::total_cmp);
    moments
}

fn multiply(a: [[f64; 3]; 3], b: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            *entry = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    out
}

fn transpose(a: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut out = a;
    for (i, row) in out.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            *entry = a[j][i];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn eigenvalues_of_a_diagonal_matrix_are_its_sorted_diagonal() {
        let m = principal_moments([[3.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 2.0]]);
        assert_eq!(m, [1.0, 2.0, 3.0]);
    }

    #[test]
    fn eigenvalues_match_closed_forms() {
        // [[2,1,0],[1,2,0],[0,0,3]]: 2 ± 1 and 3.
        let m = principal_moments([[2.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 3.0]]);
        assert!(close(m, [1.0, 3.0, 3.0]), "{m:?}");
        // The all-ones matrix: 0, 0, 3.
        let m = principal_moments([[1.0; 3]; 3]);
        assert!(close(m, [0.0, 0.0, 3.0]), "{m:?}");
        // [[2,-1,0],[-1,2,-1],[0,-1,2]]: 2 - √2, 2, 2 + √2.
        let m = principal_moments([[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 2.0]]);
        let r = 2f64.sqrt();
        assert!(close(m, [2.0 - r, 2.0, 2.0 + r]), "{m:?}");
    }

    #[test]
    fn rotated_tensor_keeps_its_moments() {
        // diag(1, 2, 2.5) rotated by 30° about z has products xy = -(2-1) sin60/2.
        let (s, c) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
        let t = Tensor {
            xx: c * c * 1.0 + s * s * 2.0,
            yy: s * s * 1.0 + c * c * 2.0,
            zz: 2.5,
            xy: c * s * (1.0 - 2.0),
            xz: 0.0,
            yz: 0.0,
        };
        let m = principal_moments(t.matrix());
        assert!(close(m, [1.0, 2.0, 2.5]), "{m:?}");
        assert_eq!(t.check(), Ok(()));
    }

    #[test]
    fn point_mass_rod_and_disk_are_admissible() {
        let zero = Tensor {
            xx: 0.0,
            yy: 0.0,
            zz: 0.0,
            xy: 0.0,
            xz: 0.0,
            yz: 0.0,
        };
        assert_eq!(zero.check(), Ok(()));
        let rod = Tensor {
            xx: 1.0,
            yy: 1.0,
            ..zero
        };
        assert_eq!(rod.check(), Ok(()));
        let disk = Tensor {
            xx: 1e-5,
            yy: 2e-5,
            zz: 1e-5,
            ..zero
        };
        assert_eq!(disk.check(), Ok(()));
    }

    #[test]
    fn large_product_blames_that_entry() {
        let t = Tensor {
            xx: 1.0,
            yy: 1.0,
            zz: 1.5,
            xy: 0.0,
            xz: 0.0,
            yz: 1.3,
        };
        let (field, message) = t.check().unwrap_err();
        assert_eq!(field, "yz");
        assert!(message.contains("not positive semidefinite"), "{message}");
    }

    #[test]
    fn indefinite_tensor_without_a_bad_pair_is_reported_whole() {
        // Every 2×2 minor is fine, the determinant is negative: 1 - 3 * 0.81 + 2 * 0.729 < 0.
        let t = Tensor {
            xx: 1.0,
            yy: 1.0,
            zz: 1.0,
            xy: 0.9,
            xz: -0.9,
            yz: 0.9,
        };
        let (field, message) = t.check().unwrap_err();
        assert_eq!(field, "");
        assert!(message.contains("not positive semidefinite"), "{message}");
    }

    #[test]
    fn triangle_inequality_is_enforced() {
        let t = Tensor {
            xx: 1.0,
            yy: 1.0,
            zz: 3.0,
            xy: 0.0,
            xz: 0.0,
            yz: 0.0,
        };
        let (field, message) = t.check().unwrap_err();
        assert_eq!(field, "");
        assert!(message.contains("triangle inequality"), "{message}");
    }

    #[test]
    fn negative_moment_blames_that_entry() {
        let t = Tensor {
            xx: 1.0,
            yy: -1.0,
            zz: 1.0,
            xy: 0.0,
            xz: 0.0,
            yz: 0.0,
        };
        assert_eq!(t.check().unwrap_err().0, "yy");
    }
}
