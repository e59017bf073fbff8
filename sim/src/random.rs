//! [`Rng`]: the small seeded random generator of Monte Carlo sweeps (SplitMix64), with one
//! independent stream per run, so a run's draws depend only on the seed and its index — not on
//! the thread, the shard or the order runs are taken in.

/// A SplitMix64 generator (Steele, Lea & Flood 2014), uniform and normal draws.
#[derive(Debug, Clone)]
pub struct Rng {
    state: u64,
}

impl Rng {
    /// The stream of run `run` of a sweep seeded with `seed`.
    pub fn for_run(seed: u64, run: u64) -> Self {
        // Mix the pair so neighbouring seeds and runs start far apart.
        let mut mixer = Self {
            state: seed ^ run.wrapping_mul(0xD1B5_4A32_D192_ED03),
        };
        Self {
            state: mixer.next_u64() ^ run,
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)` (53 random bits).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        // 1 − u is in (0, 1], so the logarithm is finite.
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::Rng;

    #[test]
    fn uniform_draws_have_the_moments_of_the_unit_interval() {
        let mut rng = Rng::for_run(7, 3);
        let n = 200_000;
        let draws: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
        let mean = draws.iter().sum::<f64>() / n as f64;
        let var = draws.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        // Standard errors: 1/sqrt(12 n) ≈ 6.5e-4 for the mean, ≈ 2e-4 for the variance.
        assert!((mean - 0.5).abs() < 4e-3, "mean {mean}");
        assert!((var - 1.0 / 12.0).abs() < 2e-3, "variance {var}");
        assert!(draws.iter().all(|x| (0.0..1.0).contains(x)));
    }

    #[test]
    fn normal_draws_have_zero_mean_and_unit_variance() {
        let mut rng = Rng::for_run(1988, 0);
        let n = 200_000;
        let draws: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
        let mean = draws.iter().sum::<f64>() / n as f64;
        let var = draws.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 1e-2, "mean {mean}");
        assert!((var - 1.0).abs() < 2e-2, "variance {var}");
    }

    #[test]
    fn streams_depend_on_seed_and_run_only() {
        let a: Vec<u64> = (0..4).map(|_| Rng::for_run(5, 9).next_u64()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        let first = |seed, run| Rng::for_run(seed, run).next_u64();
        assert_ne!(first(5, 9), first(5, 10));
        assert_ne!(first(5, 9), first(6, 9));
    }
}
