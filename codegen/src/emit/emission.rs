//! The choice of how the Rust printer writes function bodies: tuned (the default), with an
//! FMA variant, or as before tuning.

/// How the printer writes function bodies. All compute the same expressions; `Baseline` and
/// `Tuned` bit for bit the same values, `Fma` the same up to the last bits.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Emission {
    /// Temporaries in register order ([`super::order`]), so the optimizer keeps more of them
    /// in registers, and a long function's parts as modules of their own passing only the
    /// values that cross parts ([`super::parts`]), so rustc checks them fast and optimizes
    /// them in parallel.
    #[default]
    Tuned,
    /// `Tuned`, and on x86-64 `rhs` and `outputs` a second time compiled for CPUs with FMA and
    /// AVX2, with every `a * b ± c` one `f64::mul_add` and their own sine and cosine (within
    /// 1 ulp), chosen at the call when the CPU has them (`is_x86_feature_detected!`, which
    /// caches its answer); `rhs_lanes` likewise, lane for lane the operations of `rhs_fma`
    /// ([`super::lanes`]). A fused operation rounds once where the plain code rounds twice, so
    /// these functions may differ from the plain code (and from the evaluator) in the last
    /// bits: about one rounding of a product per fused operation (relative 1e-16 each), which
    /// the arguments of `sign`, `abs`, `min` and `max` never see fused. Opt-in: a
    /// simulation's adaptive steps carry such differences into a trajectory (relative 5e-9
    /// on the MICOM base-motion run), where the workspace's tests hold compiled runs to the
    /// evaluator's at 1e-10.
    Fma,
    /// Temporaries in graph order, long functions' parts in one module, no FMA variant: the
    /// emission before tuning, kept so a benchmark can time both in one run.
    Baseline,
}
