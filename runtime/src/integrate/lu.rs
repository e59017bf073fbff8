//! Dense LU factorization with partial (row) pivoting, for the small iteration matrices of the
//! implicit integrators (tens of states): factor once per step size, solve once per stage.
//!
//! The algorithm is Doolittle elimination by columns with the largest remaining entry of each
//! column as pivot (Golub & Van Loan, *Matrix Computations*, 4th ed., Alg. 3.4.1), as in
//! LINPACK's `DGEFA`/`DGESL` that Hairer's stiff codes call. The matrix counts as singular
//! when a pivot is not finite, or not larger than `n·ε` times the largest entry of its row in
//! the original matrix (ε the machine epsilon): a row that elimination cancelled down to
//! rounding error. The test is relative to each row, so it does not depend on how the rows
//! (the states' equations) are scaled.

/// An `n × n` matrix, row-major, and after [`factor`](Self::factor) its LU factors in place.
///
/// Storage is allocated in [`Lu::new`]; factoring and solving allocate nothing.
#[derive(Debug, Clone)]
pub(crate) struct Lu {
    n: usize,
    /// Row-major: before `factor` the matrix; after, `U` on and above the diagonal and the
    /// multipliers of the unit lower triangle `L` below it.
    a: Vec<f64>,
    /// `pivot[k]`: the row swapped with row `k` at elimination step `k`.
    pivot: Vec<usize>,
    /// The largest entry of each row of the original matrix, swapped along with the rows.
    row_size: Vec<f64>,
}

impl Lu {
    /// Storage for an `n × n` matrix, zero-filled.
    pub(crate) fn new(n: usize) -> Self {
        Self {
            n,
            a: vec![0.0; n * n],
            pivot: vec![0; n],
            row_size: vec![0.0; n],
        }
    }

    /// The matrix to fill, row-major (`a[i * n + j]` is row `i`, column `j`).
    pub(crate) fn matrix_mut(&mut self) -> &mut [f64] {
        &mut self.a
    }

    /// Factors the matrix in place as `P·A = L·U`.
    ///
    /// Returns `Err(k)` with the column `k` that has no usable pivot (see the module docs); the
    /// storage then holds a partial factorization, to be overwritten before the next `factor`.
    pub(crate) fn factor(&mut self) -> Result<(), usize> {
        let n = self.n;
        if n == 0 {
            return Ok(());
        }
        let a = &mut self.a;
        if let Some(k) = a.iter().position(|v| !v.is_finite()) {
            return Err(k % n);
        }
        for (size, row) in self.row_size.iter_mut().zip(a.chunks_exact(n)) {
            *size = row.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
        }
        let tiny = n as f64 * f64::EPSILON;
        for k in 0..n {
            // The largest entry of column k on or below the diagonal.
            let mut p = k;
            let mut largest = a[k * n + k].abs();
            for i in k + 1..n {
                let v = a[i * n + k].abs();
                if v > largest {
                    p = i;
                    largest = v;
                }
            }
            self.pivot[k] = p;
            if largest <= tiny * self.row_size[p] {
                return Err(k);
            }
            // Swap the remaining columns only: the multipliers of earlier columns stay where
            // they were computed, which is the order `solve` applies the swaps in (LINPACK).
            if p != k {
                for j in k..n {
                    a.swap(k * n + j, p * n + j);
                }
                self.row_size.swap(k, p);
            }
            let inv_pivot = 1.0 / a[k * n + k];
            for i in k + 1..n {
                let m = a[i * n + k] * inv_pivot;
                a[i * n + k] = m;
                if m != 0.0 {
                    for j in k + 1..n {
                        a[i * n + j] -= m * a[k * n + j];
                    }
                }
            }
        }
        Ok(())
    }

    /// Overwrites `b` with the solution `x` of `A·x = b`, using the factors of the last
    /// successful [`factor`](Self::factor). `b` has `n` entries.
    pub(crate) fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        let a = &self.a;
        // Forward substitution with L, applying the row swaps as they were made.
        for k in 0..n {
            b.swap(k, self.pivot[k]);
            let bk = b[k];
            if bk != 0.0 {
                for i in k + 1..n {
                    b[i] -= a[i * n + k] * bk;
                }
            }
        }
        // Back substitution with U.
        for k in (0..n).rev() {
            let mut s = b[k];
            for j in k + 1..n {
                s -= a[k * n + j] * b[j];
            }
            b[k] = s / a[k * n + k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Lu;

    fn factored(n: usize, rows: &[f64]) -> Lu {
        let mut lu = Lu::new(n);
        lu.matrix_mut().copy_from_slice(rows);
        lu.factor().unwrap();
        lu
    }

    #[test]
    fn solves_a_system_that_needs_a_row_swap() {
        // A zero leading entry: elimination without pivoting would divide by zero.
        // [0 2 1; 1 1 1; 2 1 0] x = [5, 4, 4] has the solution x = (1, 2, 1).
        let lu = factored(3, &[0.0, 2.0, 1.0, 1.0, 1.0, 1.0, 2.0, 1.0, 0.0]);
        let mut b = [5.0, 4.0, 4.0];
        lu.solve(&mut b);
        for (x, want) in b.iter().zip([1.0, 2.0, 1.0]) {
            assert!((x - want).abs() < 1e-14, "{b:?}");
        }
    }

    #[test]
    fn solves_a_system_that_swaps_rows_at_every_step() {
        // A rank-one matrix growing down the rows plus a nonsingular Toeplitz part: partial
        // pivoting swaps rows at more than one step. A·x = b for x = (1, −2, 3, −4, 5).
        let n = 5;
        let a: Vec<f64> = (0..n * n)
            .map(|k| {
                let (i, j) = ((k / n) as f64, (k % n) as f64);
                (1.0 + i) * (1.0 + 0.5 * j) + 1.0 / (1.0 + (i - j) * (i - j))
            })
            .collect();
        let x = [1.0, -2.0, 3.0, -4.0, 5.0];
        let mut b: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| a[i * n + j] * x[j]).sum())
            .collect();
        let lu = factored(n, &a);
        assert!(lu.pivot.iter().enumerate().filter(|(k, p)| k != *p).count() >= 2);
        lu.solve(&mut b);
        for (got, want) in b.iter().zip(x) {
            assert!((got - want).abs() < 1e-12, "{b:?}");
        }
    }

    #[test]
    fn solves_the_hilbert_system_to_its_conditioning() {
        // The 6×6 Hilbert matrix (condition ≈ 1.5e7) times ones; the solution is all ones.
        let n = 6;
        let h: Vec<f64> = (0..n * n)
            .map(|k| 1.0 / ((k / n + k % n + 1) as f64))
            .collect();
        let mut b: Vec<f64> = (0..n).map(|i| h[i * n..(i + 1) * n].iter().sum()).collect();
        factored(n, &h).solve(&mut b);
        for x in &b {
            assert!((x - 1.0).abs() < 1e-8, "{b:?}");
        }
    }

    #[test]
    fn reports_the_column_of_a_zero_pivot() {
        // Rows 1 and 2 are multiples: the second column has no pivot left.
        let mut lu = Lu::new(2);
        lu.matrix_mut().copy_from_slice(&[1.0, 2.0, 2.0, 4.0]);
        assert_eq!(lu.factor(), Err(1));
    }

    #[test]
    fn reports_a_row_cancelled_to_rounding_error_as_singular() {
        // Equal rows up to the last bit: elimination leaves rounding error, not a pivot.
        let big = 1e30;
        let mut lu = Lu::new(2);
        lu.matrix_mut()
            .copy_from_slice(&[big, big, big * (1.0 + f64::EPSILON), big]);
        assert_eq!(lu.factor(), Err(1));
    }

    #[test]
    fn accepts_rows_of_very_different_scales() {
        // diag(1e12, 1e-12) with small couplings: every pivot is large for its own row.
        let lu = factored(2, &[1e12, 1.0, 1e-24, 1e-12]);
        let mut b = [1e12 + 1.0, 1e-24 + 1e-12];
        lu.solve(&mut b);
        assert!(
            (b[0] - 1.0).abs() < 1e-12 && (b[1] - 1.0).abs() < 1e-12,
            "{b:?}"
        );
    }

    #[test]
    fn reports_a_nan_entry_as_singular() {
        let mut lu = Lu::new(2);
        lu.matrix_mut().copy_from_slice(&[1.0, 0.0, 0.0, f64::NAN]);
        assert_eq!(lu.factor(), Err(1));
    }
}
