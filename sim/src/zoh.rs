//! The exact step of a [`LinearPlant`] over one sample interval with its inputs held
//! — the zero-order-hold discretization python-control's `c2d(sys, T, 'zoh')` and MATLAB's
//! `c2d` compute, here of the affine plant
//!
//! ```text
//! ż = A_u z + B (u − u₀) + f₀,   z = x − x₀,   A_u = A + Σₖ (u_k − u₀ₖ) Nₖ
//! ```
//!
//! With `v = [u − u₀; 1]` constant over `[a, a + h)`, `z(a + h) = Φ z(a) + Γ v` where
//! `[Φ Γ; 0 I] = exp([A_u  [B f₀]; 0 0] h)`, one matrix exponential of size `n + m + 1`
//! ([`expm`], Padé 13 with scaling and squaring, accurate to a few ulps of `‖Φ‖`). It is
//! computed again only when the interval's length (beyond the rounding of the sample instants,
//! 1e-12 of it) or a scheduled input's value changes, so a run at a fixed sample time with
//! constant scheduled inputs computes it once.
//!
//! The discretization is exact only if every input is constant over each interval: the held
//! commands are, and so are constant or step profiles that switch at sample instants. Each
//! interval's inputs are checked at four instants inside it (a quarter, a half, three quarters
//! and just before its end) and an input that differs there is an error naming it — a ramp, a
//! sine or a table between samples needs an integrator.

use crate::analysis::expm::expm;
use gimbalgen_runtime::integrate::InputFn;
use gimbalgen_runtime::{LinearPlant, Model, SimError};
use nalgebra::DMatrix;

/// The exact zero-order-hold propagation of one linear plant; see the module docs.
pub(crate) struct Zoh<'p> {
    plant: &'p LinearPlant,
    /// The interval length and scheduled input values `Φ` and `Γ` were computed for.
    key: Option<(f64, Vec<f64>)>,
    /// `[Φ Γ]`, `n × (n + m + 1)`, column-major: the product with `[z; v]` is a sum of
    /// columns, which vectorizes where row dot products are chains of dependent adds.
    step: Vec<f64>,
    /// `[z; v]` of the interval, `n + m + 1` values.
    w: Vec<f64>,
    /// The inputs at the interval's start and at a probe inside it.
    u: Vec<f64>,
    probe: Vec<f64>,
    /// Matrix exponentials computed so far.
    pub(crate) exponentials: usize,
}

impl<'p> Zoh<'p> {
    /// The propagation of `plant` (nothing is computed before the first interval).
    pub(crate) fn new(plant: &'p LinearPlant) -> Self {
        let (n, m) = (plant.n_states(), plant.n_inputs());
        Self {
            plant,
            key: None,
            step: Vec::new(),
            w: vec![0.0; n + m + 1],
            u: vec![0.0; m],
            probe: vec![0.0; m],
            exponentials: 0,
        }
    }

    /// Carries `x` from `a` to `b` in place with the inputs `input` held over `[a, b)`.
    ///
    /// Fails with [`SimError::InvalidOption`] when an input changes inside the interval or the
    /// exponential is not finite, and with [`SimError::NonFinite`] when the new state is not.
    pub(crate) fn advance(
        &mut self,
        (a, b): (f64, f64),
        x: &mut [f64],
        input: &InputFn<'_>,
    ) -> Result<(), SimError> {
        let plant = self.plant;
        let (n, m) = (plant.n_states(), plant.n_inputs());
        let h = b - a;
        let (u, probe) = (&mut self.u, &mut self.probe);
        input(a, x, u);
        for fraction in [0.25, 0.5, 0.75, 1.0 - 1e-9] {
            let t = a + fraction * h;
            input(t, x, probe);
            if let Some(k) = (0..m).find(|&k| probe[k].to_bits() != u[k].to_bits()) {
                return Err(SimError::InvalidOption {
                    option: "integrator",
                    value: "exact_zoh".into(),
                    reason: format!(
                        "input `{}` changes between the samples at {a} s and {b} s ({} at {a} \
                         s, {} at {t} s): the exact zero-order-hold step needs every input held \
                         between samples (constant, or steps at sample instants); use an \
                         integrator such as dopri5",
                        plant.input_name(k),
                        u[k],
                        probe[k]
                    ),
                });
            }
        }
        // The sample instants t0 + k T are rounded, so the intervals differ from T in their last
        // bits: Φ(T) serves every interval within 1e-12 T of T.
        let reusable = self.key.as_ref().is_some_and(|(length, values)| {
            (h - length).abs() <= 1e-12 * length
                && plant
                    .scheduled()
                    .iter()
                    .zip(values)
                    .all(|((k, _), v)| u[*k] == *v)
        });
        if !reusable {
            let u = self.u.clone();
            self.discretize(h, &u)?;
            let scheduled = plant.scheduled().iter().map(|(k, _)| u[*k]).collect();
            self.key = Some((h, scheduled));
        }
        let (x0, u0, _) = plant.operating_point();
        let w = &mut self.w;
        for ((w, x), x0) in w.iter_mut().zip(x.iter()).zip(x0) {
            *w = x - x0;
        }
        for ((w, u), u0) in w[n..].iter_mut().zip(&self.u).zip(u0) {
            *w = u - u0;
        }
        w[n + m] = 1.0;
        // four columns at a time: a quarter of the loads and stores of `x`
        x.fill(0.0);
        let blocks = self.step.chunks_exact(4 * n);
        let rest = blocks.remainder();
        for (block, w) in blocks.zip(w.chunks_exact(4)) {
            let (c0, c1, c2, c3) = (
                &block[..n],
                &block[n..2 * n],
                &block[2 * n..3 * n],
                &block[3 * n..],
            );
            for i in 0..n {
                x[i] += c0[i] * w[0] + c1[i] * w[1] + c2[i] * w[2] + c3[i] * w[3];
            }
        }
        let done = (n + m + 1) / 4 * 4;
        for (column, w) in rest.chunks_exact(n).zip(&w[done..]) {
            for (x, c) in x.iter_mut().zip(column) {
                *x += c * w;
            }
        }
        for (x, x0) in x.iter_mut().zip(x0) {
            *x += x0;
        }
        crate::sampled::finite_state(plant, b, x)
    }

    /// `Φ`, `Γ` for the interval length `h` and the inputs `u` (their scheduled entries).
    fn discretize(&mut self, h: f64, u: &[f64]) -> Result<(), SimError> {
        let plant = self.plant;
        let (n, m) = (plant.n_states(), plant.n_inputs());
        let (x0, _, f0) = plant.operating_point();
        let mut a = vec![0.0; n * n];
        plant.jacobian(0.0, x0, u, &mut a);
        let size = n + m + 1;
        let mut big = DMatrix::zeros(size, size);
        for r in 0..n {
            for c in 0..n {
                big[(r, c)] = a[r * n + c] * h;
            }
            for c in 0..m {
                big[(r, n + c)] = plant.b()[r * m + c] * h;
            }
            big[(r, n + m)] = f0[r] * h;
        }
        let e = expm(&big).map_err(|e| SimError::InvalidOption {
            option: "integrator",
            value: "exact_zoh".into(),
            reason: format!(
                "the discretization of `{}` over {h} s is not finite ({e}): check the scheduled \
                 inputs' values",
                plant.name()
            ),
        })?;
        if let Some(bad) = e.iter().find(|v| !v.is_finite()) {
            return Err(SimError::InvalidOption {
                option: "integrator",
                value: "exact_zoh".into(),
                reason: format!(
                    "the discretization of `{}` over {h} s overflows ({bad}): the plant grows \
                     too fast over one sample; sample faster",
                    plant.name()
                ),
            });
        }
        self.step = e.view((0, 0), (n, n + m + 1)).iter().copied().collect();
        self.exponentials += 1;
        Ok(())
    }
}
