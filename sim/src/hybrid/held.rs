//! [`Held`]: the torques on held coordinates that keep their accelerations at exactly zero,
//! for a model affine in those torques.

use gimbalgen_runtime::Model;

/// A held coordinate: its speed state and the input of the torque that holds it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Hold {
    pub(crate) speed: usize,
    pub(crate) input: usize,
}

/// Buffers to solve for holding torques.
#[derive(Debug, Clone)]
pub(crate) struct Held {
    f1: Vec<f64>,
    matrix: Vec<f64>,
    /// The holding torques of the last [`solve`](Self::solve), one per held coordinate.
    pub(crate) torques: Vec<f64>,
}

impl Held {
    /// Buffers for a model of `n` states.
    pub(crate) fn new(n: usize) -> Self {
        Self {
            f1: vec![0.0; n],
            matrix: Vec::new(),
            torques: Vec::new(),
        }
    }

    /// With `u`'s holding inputs zero and `f0 = f(t, x, u)`: sets the inputs to the torques
    /// that give the `held` speeds zero acceleration (`a₀ + B h = 0`, `B` column by column from
    /// one more right-hand side each), leaves `f(t, x, u)` with them in `f0`, and that
    /// acceleration exactly zero. A singular `B` (a torque that moves nothing) holds with none.
    pub(crate) fn solve<M: Model + ?Sized>(
        &mut self,
        model: &M,
        (t, x): (f64, &[f64]),
        u: &mut [f64],
        f0: &mut [f64],
        held: &[Hold],
    ) {
        let k = held.len();
        self.torques.clear();
        if k == 0 {
            return;
        }
        self.matrix.resize(k * k, 0.0);
        for (c, h) in held.iter().enumerate() {
            u[h.input] = 1.0;
            model.rhs(t, x, u, &mut self.f1);
            u[h.input] = 0.0;
            for (r, row) in held.iter().enumerate() {
                self.matrix[r * k + c] = self.f1[row.speed] - f0[row.speed];
            }
        }
        self.torques.extend(held.iter().map(|h| -f0[h.speed]));
        if !solve_in_place(&mut self.matrix, &mut self.torques) {
            self.torques.fill(0.0);
        }
        for (h, &tau) in held.iter().zip(&self.torques) {
            u[h.input] = tau;
        }
        model.rhs(t, x, u, f0);
        for h in held {
            f0[h.speed] = 0.0;
        }
    }
}

/// Solves `a y = b` (`a` row-major `k × k`, overwritten) into `b` by Gaussian elimination with
/// partial pivoting; `false` if `a` is singular.
pub(crate) fn solve_in_place(a: &mut [f64], b: &mut [f64]) -> bool {
    let k = b.len();
    for col in 0..k {
        let pivot = (col..k)
            .max_by(|&i, &j| a[i * k + col].abs().total_cmp(&a[j * k + col].abs()))
            .unwrap_or(col);
        let p = a[pivot * k + col];
        if p == 0.0 || !p.is_finite() {
            return false;
        }
        if pivot != col {
            for c in 0..k {
                a.swap(pivot * k + c, col * k + c);
            }
            b.swap(pivot, col);
        }
        for row in col + 1..k {
            let factor = a[row * k + col] / p;
            for c in col..k {
                a[row * k + c] -= factor * a[col * k + c];
            }
            b[row] -= factor * b[col];
        }
    }
    for row in (0..k).rev() {
        let s: f64 = (row + 1..k).map(|c| a[row * k + c] * b[c]).sum();
        b[row] = (b[row] - s) / a[row * k + row];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::solve_in_place;

    #[test]
    fn solves_a_system_that_needs_a_row_swap() {
        // [[0, 2], [3, 1]] y = [4, 5] → y = [1, 2]
        let mut a = [0.0, 2.0, 3.0, 1.0];
        let mut b = [4.0, 5.0];
        assert!(solve_in_place(&mut a, &mut b));
        assert!(
            (b[0] - 1.0).abs() < 1e-15 && (b[1] - 2.0).abs() < 1e-15,
            "{b:?}"
        );
    }

    #[test]
    fn reports_a_singular_system() {
        let mut a = [1.0, 2.0, 2.0, 4.0];
        assert!(!solve_in_place(&mut a, &mut [1.0, 1.0]));
    }
}
