//! Deterministic random operating points for the tests and benches: the same seed gives the
//! same states on every machine, so the emitted code and the tape are timed and compared at
//! the same points.

/// A small deterministic generator (xorshift64*).
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed (zero is replaced, since xorshift would stay at zero).
    pub fn new(seed: u64) -> Rng {
        Rng(if seed == 0 {
            0x9E37_79B9_7F4A_7C15
        } else {
            seed
        })
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        lo + (hi - lo) * ((r >> 11) as f64 / (1u64 << 53) as f64)
    }

    /// A state: every entry (angle or rate) uniform in `[-2, 2)` — angles past ±π/2, moderate
    /// rates.
    pub fn state<const N: usize>(&mut self) -> [f64; N] {
        std::array::from_fn(|_| self.uniform(-2.0, 2.0))
    }

    /// An input vector: every entry uniform in `[-1, 1)`.
    pub fn input<const N: usize>(&mut self) -> [f64; N] {
        std::array::from_fn(|_| self.uniform(-1.0, 1.0))
    }
}
