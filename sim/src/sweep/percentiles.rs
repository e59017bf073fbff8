//! The 5th, 50th and 95th percentiles of a sweep's column, in bounded memory: exact (numpy's
//! default, linear interpolation between the closest ranks) while the column's values fit the
//! budget it is given, else estimated by the P² algorithm (Jain and Chlamtac, "The P²
//! algorithm for dynamic calculation of quantiles and histograms without storing
//! observations", CACM 28(10), 1985), which keeps five markers per percentile and runs beside
//! the exact values from the start.

/// The percentiles reported.
pub const LEVELS: [f64; 3] = [0.05, 0.5, 0.95];

/// The percentiles of one column, value by value.
#[derive(Debug, Clone, PartialEq)]
pub struct Percentiles {
    /// The values while they fit `limit`; `None` after.
    kept: Option<Vec<f64>>,
    limit: usize,
    estimators: [P2; 3],
}

impl Percentiles {
    /// Keeps at most `limit` values exactly.
    pub fn new(limit: usize) -> Self {
        Self {
            kept: Some(Vec::new()),
            limit,
            estimators: LEVELS.map(P2::new),
        }
    }

    /// Adds a finite value.
    pub fn add(&mut self, x: f64) {
        for e in &mut self.estimators {
            e.add(x);
        }
        if let Some(kept) = &mut self.kept {
            if kept.len() < self.limit {
                kept.push(x);
            } else {
                self.kept = None;
            }
        }
    }

    /// The percentiles at [`LEVELS`] and whether they are exact; `None` without values.
    pub fn values(&self) -> Option<([f64; 3], bool)> {
        match &self.kept {
            Some(kept) if kept.is_empty() => None,
            Some(kept) => {
                let mut sorted = kept.clone();
                sorted.sort_by(f64::total_cmp);
                Some((LEVELS.map(|p| exact(&sorted, p)), true))
            }
            None => Some((self.estimators.clone().map(|e| e.estimate()), false)),
        }
    }
}

/// The `p` quantile of `sorted` (not empty) by linear interpolation between the closest ranks
/// (numpy's `percentile` default, Hyndman and Fan's type 7).
pub fn exact(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// The P² estimator of one quantile: five marker heights `q` at positions `n` (1-based), whose
/// desired positions `want` move by `step` per value.
#[derive(Debug, Clone, PartialEq)]
struct P2 {
    p: f64,
    count: usize,
    q: [f64; 5],
    n: [f64; 5],
    want: [f64; 5],
    step: [f64; 5],
}

impl P2 {
    fn new(p: f64) -> Self {
        Self {
            p,
            count: 0,
            q: [0.0; 5],
            n: [1.0, 2.0, 3.0, 4.0, 5.0],
            want: [1.0, 1.0 + 2.0 * p, 1.0 + 4.0 * p, 3.0 + 2.0 * p, 5.0],
            step: [0.0, p / 2.0, p, (1.0 + p) / 2.0, 1.0],
        }
    }

    fn add(&mut self, x: f64) {
        if self.count < 5 {
            self.q[self.count] = x;
            self.count += 1;
            if self.count == 5 {
                self.q.sort_by(f64::total_cmp);
            }
            return;
        }
        self.count += 1;
        let q = &mut self.q;
        let k = if x < q[0] {
            q[0] = x;
            0
        } else if x >= q[4] {
            q[4] = x;
            3
        } else {
            (0..4).find(|&i| x < q[i + 1]).unwrap_or(3)
        };
        for n in &mut self.n[k + 1..] {
            *n += 1.0;
        }
        for (w, s) in self.want.iter_mut().zip(&self.step) {
            *w += s;
        }
        for i in 1..4 {
            let d = self.want[i] - self.n[i];
            let up = d >= 1.0 && self.n[i + 1] - self.n[i] > 1.0;
            let down = d <= -1.0 && self.n[i - 1] - self.n[i] < -1.0;
            if up || down {
                let d = d.signum();
                let parabolic = self.parabolic(i, d);
                self.q[i] = if self.q[i - 1] < parabolic && parabolic < self.q[i + 1] {
                    parabolic
                } else {
                    let j = if d > 0.0 { i + 1 } else { i - 1 };
                    self.q[i] + d * (self.q[j] - self.q[i]) / (self.n[j] - self.n[i])
                };
                self.n[i] += d;
            }
        }
    }

    /// The piecewise-parabolic prediction of marker `i` moved by `d` (±1).
    fn parabolic(&self, i: usize, d: f64) -> f64 {
        let (q, n) = (&self.q, &self.n);
        q[i] + d / (n[i + 1] - n[i - 1])
            * ((n[i] - n[i - 1] + d) * (q[i + 1] - q[i]) / (n[i + 1] - n[i])
                + (n[i + 1] - n[i] - d) * (q[i] - q[i - 1]) / (n[i] - n[i - 1]))
    }

    /// The estimate: the middle marker (after fewer than five values, the exact quantile of
    /// those).
    fn estimate(mut self) -> f64 {
        if self.count < 5 {
            let seen = &mut self.q[..self.count];
            seen.sort_by(f64::total_cmp);
            return exact(seen, self.p);
        }
        self.q[2]
    }
}

#[cfg(test)]
mod tests {
    use super::{Percentiles, exact};
    use crate::Rng;

    #[test]
    fn exact_percentiles_are_numpys_linear_interpolation() {
        // numpy.percentile(np.arange(1, 101), [5, 50, 95]) == [5.95, 50.5, 95.05]
        let mut p = Percentiles::new(1000);
        for k in (1..=100).rev() {
            p.add(k as f64);
        }
        let (v, is_exact) = p.values().unwrap();
        assert!(is_exact);
        for (got, want) in v.iter().zip([5.95, 50.5, 95.05]) {
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
        assert_eq!(exact(&[3.0], 0.95), 3.0);
        assert!(Percentiles::new(10).values().is_none());
    }

    #[test]
    fn past_the_budget_the_p2_estimate_is_close_to_the_closed_form_quantiles() {
        // Uniform on [0, 1): the quantiles are the levels; standard normal: ±1.6449, 0.
        let mut rng = Rng::for_run(42, 0);
        let mut uniform = Percentiles::new(1000);
        let mut normal = Percentiles::new(1000);
        for _ in 0..200_000 {
            uniform.add(rng.uniform());
            normal.add(rng.normal());
        }
        let (u, u_exact) = uniform.values().unwrap();
        let (n, _) = normal.values().unwrap();
        assert!(!u_exact);
        for (got, want) in u.iter().zip([0.05, 0.5, 0.95]) {
            assert!((got - want).abs() < 3e-3, "uniform {got} vs {want}");
        }
        for (got, want) in n.iter().zip([-1.644_853_6, 0.0, 1.644_853_6]) {
            assert!((got - want).abs() < 1.5e-2, "normal {got} vs {want}");
        }
    }

    #[test]
    fn with_fewer_than_five_values_the_estimate_is_exact() {
        let mut p = Percentiles::new(0);
        for x in [4.0, 1.0, 3.0] {
            p.add(x);
        }
        let (v, is_exact) = p.values().unwrap();
        assert!(!is_exact);
        assert_eq!(v, [1.2, 3.0, 3.9]);
    }
}
