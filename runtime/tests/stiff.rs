//! The stiff integrator (RODAS) against closed forms and published reference values: Van der
//! Pol's relaxation period, Robertson's kinetics, a linear system with eigenvalues −1 and −10⁶,
//! the orders of the step and of the dense output, the finite-difference Jacobian path, Coulomb
//! friction, a stiff two-mass drive against Dormand–Prince, and its failures.

use gimbalgen_runtime::{
    Dopri5, Dopri5Options, InputFn, JacobianSource, Method, Model, Rosenbrock, RosenbrockOptions,
    SimError, SimOptions, Stepper, StiffFailure, simulate, zero_input,
};

/// The parts of [`Model`] every test model shares: no inputs, no outputs, no energy.
macro_rules! plain_model {
    ($name:literal, $states:expr) => {
        fn name(&self) -> &str {
            $name
        }
        fn n_states(&self) -> usize {
            $states.len()
        }
        fn n_inputs(&self) -> usize {
            0
        }
        fn n_outputs(&self) -> usize {
            0
        }
        fn state_name(&self, i: usize) -> &str {
            $states[i]
        }
        fn input_name(&self, _: usize) -> &str {
            unreachable!("no inputs")
        }
        fn output_name(&self, _: usize) -> &str {
            unreachable!("no outputs")
        }
        fn outputs(&self, _t: f64, _x: &[f64], _u: &[f64], _y: &mut [f64]) {}
        fn energy(&self, _t: f64, _x: &[f64], _u: &[f64]) -> f64 {
            0.0
        }
    };
}

/// Van der Pol's oscillator `x'' − μ(1 − x²)x' + x = 0` as states `[x, v]`, exact Jacobian.
struct VanDerPol {
    mu: f64,
}

impl Model for VanDerPol {
    plain_model!("van_der_pol", ["x", "v"]);
    fn rhs(&self, _t: f64, x: &[f64], _u: &[f64], xdot: &mut [f64]) {
        xdot[0] = x[1];
        xdot[1] = self.mu * (1.0 - x[0] * x[0]) * x[1] - x[0];
    }
    fn jacobian(&self, _t: f64, x: &[f64], _u: &[f64], a: &mut [f64]) -> bool {
        a.copy_from_slice(&[
            0.0,
            1.0,
            -2.0 * self.mu * x[0] * x[1] - 1.0,
            self.mu * (1.0 - x[0] * x[0]),
        ]);
        true
    }
}

/// Robertson's chemical kinetics (Hairer & Wanner II, §IV.1), exact Jacobian:
/// `y1' = −0.04·y1 + 10⁴·y2·y3`, `y2' = 0.04·y1 − 10⁴·y2·y3 − 3·10⁷·y2²`, `y3' = 3·10⁷·y2²`.
struct Robertson;

impl Model for Robertson {
    plain_model!("robertson", ["y1", "y2", "y3"]);
    fn rhs(&self, _t: f64, y: &[f64], _u: &[f64], ydot: &mut [f64]) {
        let r1 = 0.04 * y[0];
        let r2 = 1e4 * y[1] * y[2];
        let r3 = 3e7 * y[1] * y[1];
        ydot[0] = -r1 + r2;
        ydot[1] = r1 - r2 - r3;
        ydot[2] = r3;
    }
    fn jacobian(&self, _t: f64, y: &[f64], _u: &[f64], a: &mut [f64]) -> bool {
        a.copy_from_slice(&[
            -0.04,
            1e4 * y[2],
            1e4 * y[1],
            0.04,
            -1e4 * y[2] - 6e7 * y[1],
            -1e4 * y[1],
            0.0,
            6e7 * y[1],
            0.0,
        ]);
        true
    }
}

/// `y' = A·y` with `A = V·diag(λ1, λ2)·V⁻¹`, `V = [[1, 1], [0, 1]]`: `A = [[λ1, λ2 − λ1], [0,
/// λ2]]`. With `z = V⁻¹·y0 = (y0₁ − y0₂, y0₂)`, `y(t) = (z1·e^{λ1 t} + z2·e^{λ2 t}, z2·e^{λ2 t})`.
/// Exact Jacobian unless `exact_jacobian` is false.
struct LinearStiff {
    lambda1: f64,
    lambda2: f64,
    exact_jacobian: bool,
}

impl LinearStiff {
    /// Eigenvalues −1 and −10⁶.
    fn new(exact_jacobian: bool) -> Self {
        Self {
            lambda1: -1.0,
            lambda2: -1e6,
            exact_jacobian,
        }
    }

    fn exact(&self, y0: [f64; 2], t: f64) -> [f64; 2] {
        let (z1, z2) = (y0[0] - y0[1], y0[1]);
        let (e1, e2) = ((self.lambda1 * t).exp(), (self.lambda2 * t).exp());
        [z1 * e1 + z2 * e2, z2 * e2]
    }
}

impl Model for LinearStiff {
    plain_model!("linear_stiff", ["y1", "y2"]);
    fn rhs(&self, _t: f64, y: &[f64], _u: &[f64], ydot: &mut [f64]) {
        ydot[0] = self.lambda1 * y[0] + (self.lambda2 - self.lambda1) * y[1];
        ydot[1] = self.lambda2 * y[1];
    }
    fn jacobian(&self, _t: f64, _y: &[f64], _u: &[f64], a: &mut [f64]) -> bool {
        a.copy_from_slice(&[self.lambda1, self.lambda2 - self.lambda1, 0.0, self.lambda2]);
        self.exact_jacobian
    }
}

/// The non-autonomous `y' = cos(t)·y`: `y(t) = y(t0)·exp(sin t − sin t0)`.
struct CosineGrowth;

impl Model for CosineGrowth {
    plain_model!("cosine_growth", ["y"]);
    fn rhs(&self, t: f64, y: &[f64], _u: &[f64], ydot: &mut [f64]) {
        ydot[0] = t.cos() * y[0];
    }
    fn jacobian(&self, t: f64, _y: &[f64], _u: &[f64], a: &mut [f64]) -> bool {
        a[0] = t.cos();
        true
    }
}

/// The resonant `x'' + x = sin t` as states `[x, v]`, with the time in the right-hand side.
struct Resonance;

impl Model for Resonance {
    plain_model!("resonance", ["x", "v"]);
    fn rhs(&self, t: f64, x: &[f64], _u: &[f64], xdot: &mut [f64]) {
        xdot[0] = x[1];
        xdot[1] = -x[0] + t.sin();
    }
    fn jacobian(&self, _t: f64, _x: &[f64], _u: &[f64], a: &mut [f64]) -> bool {
        a.copy_from_slice(&[0.0, 1.0, -1.0, 0.0]);
        true
    }
}

/// A unit mass on a unit spring with Coulomb friction of level `c`: `x'' = −x − c·F(v)`, with
/// `F = sgn` (and `sgn(0) = 0`) or, when `epsilon` is given, the smooth `tanh(v/ε)`.
///
/// The Jacobian is exact where it exists: `sgn' = 0` away from `v = 0`, so the sign form's
/// Jacobian leaves the friction out, as generated models do for terms that are not
/// differentiable. (Forward differences at `v = 0` exactly would see a spurious slope
/// `c/δ` and lock the mass for a step.)
///
/// From rest at `x0 > 0` the mass slides in half-cycles of length π, the turning-point
/// amplitude shrinking by `2c` each time, `x = s·c + (A_n − s·c)·cos(t − nπ)` in half-cycle `n`
/// from amplitude `A_n` (`s = sign(A_n)`), until it turns at `|A_n| ≤ c`, where it sticks.
struct CoulombOscillator {
    c: f64,
    epsilon: Option<f64>,
}

impl CoulombOscillator {
    /// The closed-form position at `t` from rest at `x0`.
    fn exact(&self, x0: f64, t: f64) -> f64 {
        let mut amplitude = x0;
        let mut n = 0.0;
        while amplitude.abs() > self.c {
            let s = amplitude.signum();
            if t <= (n + 1.0) * std::f64::consts::PI {
                return s * self.c
                    + (amplitude - s * self.c) * (t - n * std::f64::consts::PI).cos();
            }
            amplitude = 2.0 * s * self.c - amplitude;
            n += 1.0;
        }
        amplitude
    }
}

impl Model for CoulombOscillator {
    plain_model!("coulomb_oscillator", ["x", "v"]);
    fn rhs(&self, _t: f64, x: &[f64], _u: &[f64], xdot: &mut [f64]) {
        let v = x[1];
        let friction = match self.epsilon {
            Some(eps) => (v / eps).tanh(),
            None if v == 0.0 => 0.0,
            None => v.signum(),
        };
        xdot[0] = v;
        xdot[1] = -x[0] - self.c * friction;
    }
    fn jacobian(&self, _t: f64, x: &[f64], _u: &[f64], a: &mut [f64]) -> bool {
        let friction_slope = match self.epsilon {
            Some(eps) => self.c / eps / (x[1] / eps).cosh().powi(2),
            None => 0.0,
        };
        a.copy_from_slice(&[0.0, 1.0, -1.0, -friction_slope]);
        true
    }
}

/// `y1' = y2' = K·(y1 + y2)` with `K = 10³⁰`: at a point of the line `y1 + y2 = 0` the
/// solution stays put, but `J = K·[[1, 1], [1, 1]]` swamps `I/(hγ)` for any step the time
/// axis resolves, so the iteration matrix is singular in floating point.
struct HugeRankOne;

impl Model for HugeRankOne {
    plain_model!("huge_rank_one", ["p", "q"]);
    fn rhs(&self, _t: f64, y: &[f64], _u: &[f64], ydot: &mut [f64]) {
        let s = 1e30 * (y[0] + y[1]);
        ydot[0] = s;
        ydot[1] = s;
    }
}

/// `y' = −y` with a Jacobian that reports NaN: a broken generated model.
struct BrokenJacobian;

impl Model for BrokenJacobian {
    plain_model!("broken_jacobian", ["y"]);
    fn rhs(&self, _t: f64, y: &[f64], _u: &[f64], ydot: &mut [f64]) {
        ydot[0] = -y[0];
    }
    fn jacobian(&self, _t: f64, _y: &[f64], _u: &[f64], a: &mut [f64]) -> bool {
        a[0] = f64::NAN;
        true
    }
}

/// A wire-drive-like pair: motor inertia `J1` driven by the smooth torque pulse
/// `τ = τ0·(1 − cos Ωt)/2`, coupled to a load inertia `J2` by a stiff spring `k` with damper
/// `b` (no other forces), states `[θ1, ω1, θ2, ω2]`, exact Jacobian. The coupling mode is at
/// `√(k(1/J1 + 1/J2))/2π` = 300 Hz with 2 % damping; the torque varies at `Ω/2π` = 0.5 Hz.
///
/// The spring and damper are internal, so the inertia-weighted mean angle
/// `θc = (J1·θ1 + J2·θ2)/(J1 + J2)` obeys `(J1 + J2)·θc'' = τ` exactly: from rest,
/// `θc(t) = τ0/(2(J1 + J2))·(t²/2 − (1 − cos Ωt)/Ω²)`.
struct TwoMassDrive {
    j1: f64,
    j2: f64,
    k: f64,
    b: f64,
    tau0: f64,
    omega: f64,
}

impl TwoMassDrive {
    fn new() -> Self {
        let (j1, j2) = (1e-3, 1e-3);
        let reduced = j1 * j2 / (j1 + j2);
        let wn = 2.0 * std::f64::consts::PI * 300.0;
        Self {
            j1,
            j2,
            k: wn * wn * reduced,
            b: 2.0 * 0.02 * wn * reduced,
            tau0: 0.01,
            omega: std::f64::consts::PI,
        }
    }

    fn exact_mean_angle(&self, t: f64) -> f64 {
        let w = self.omega;
        self.tau0 / (2.0 * (self.j1 + self.j2)) * (t * t / 2.0 - (1.0 - (w * t).cos()) / (w * w))
    }

    fn mean_angle(&self, x: &[f64]) -> f64 {
        (self.j1 * x[0] + self.j2 * x[2]) / (self.j1 + self.j2)
    }
}

impl Model for TwoMassDrive {
    plain_model!("two_mass_drive", ["theta1", "omega1", "theta2", "omega2"]);
    fn rhs(&self, t: f64, x: &[f64], _u: &[f64], xdot: &mut [f64]) {
        let coupling = self.k * (x[0] - x[2]) + self.b * (x[1] - x[3]);
        xdot[0] = x[1];
        let torque = self.tau0 * (1.0 - (self.omega * t).cos()) / 2.0;
        xdot[1] = (torque - coupling) / self.j1;
        xdot[2] = x[3];
        xdot[3] = coupling / self.j2;
    }
    fn jacobian(&self, _t: f64, _x: &[f64], _u: &[f64], a: &mut [f64]) -> bool {
        let (k, b) = (self.k, self.b);
        let (j1, j2) = (self.j1, self.j2);
        a.copy_from_slice(&[
            0.0,
            1.0,
            0.0,
            0.0,
            -k / j1,
            -b / j1,
            k / j1,
            b / j1,
            0.0,
            0.0,
            0.0,
            1.0,
            k / j2,
            b / j2,
            -k / j2,
            -b / j2,
        ]);
        true
    }
}

/// A stepper for `model` from `(t0, x0)` to `t_end`.
fn stepper<'a, M: Model>(
    model: &'a M,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    opts: RosenbrockOptions,
) -> Rosenbrock<'a, M> {
    let input: &InputFn<'_> = &zero_input;
    Rosenbrock::new(model, t0, x0, input, &opts.with_t_end(t_end)).unwrap()
}

/// Steps to the end; returns the final state.
fn run_to_end<M: Model>(rb: &mut Rosenbrock<'_, M>) -> Vec<f64> {
    while !rb.is_finished() {
        rb.step().unwrap();
    }
    rb.x().to_vec()
}

#[test]
fn van_der_pol_at_mu_1000_has_the_relaxation_period_of_the_asymptotic_formula() {
    // For large μ the period is (3 − 2 ln 2)·μ + 3α·μ^(−1/3) + O(ln μ / μ), α = 2.338107 the
    // first zero of Ai(−x) (Dorodnitsyn 1947; Grasman, *Asymptotic Methods for Relaxation
    // Oscillations*, 1987): 1614.407 s at μ = 1000, the neglected terms ~ 0.01 s.
    let mu = 1000.0;
    let expected = (3.0 - 2.0 * 2f64.ln()) * mu + 3.0 * 2.338107 * mu.powf(-1.0 / 3.0);
    let model = VanDerPol { mu };
    let opts = RosenbrockOptions::new(1e-7, 1e-7);
    let mut rb = stepper(&model, 0.0, &[2.0, 0.0], 2.2 * expected, opts);
    // Times where x crosses zero downwards, located by bisection on the dense output.
    let mut crossings = Vec::new();
    let mut out = [0.0; 2];
    let mut x_prev = rb.x()[0];
    while !rb.is_finished() {
        rb.step().unwrap();
        let x = rb.x()[0];
        if x_prev > 0.0 && x <= 0.0 {
            let (mut a, mut b) = rb.last_step();
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                rb.interpolate(m, &mut out).unwrap();
                if out[0] > 0.0 { a = m } else { b = m }
            }
            crossings.push(0.5 * (a + b));
        }
        x_prev = x;
    }
    assert_eq!(crossings.len(), 2, "crossings {crossings:?}");
    let period = crossings[1] - crossings[0];
    assert!(
        (period - expected).abs() < 0.02,
        "period {period} s, expected {expected} s"
    );
    // Measured: about 2100 steps over 2.2 periods, most of them in the jumps (which last
    // ~1/μ); an explicit method needs ~μ² times more on the slow branches.
    let stats = rb.stats();
    assert!(stats.accepted < 3_000, "{stats:?}");
}

#[test]
fn robertson_kinetics_conserves_mass_and_matches_the_reference_at_t_40() {
    // The reference solution at t = 40 of the stiff test literature (Hairer & Wanner II,
    // §IV.10), to 10 digits.
    let reference = [0.715_827_068_7, 9.185_534_765e-6, 0.284_163_745_7];
    let opts = RosenbrockOptions::new(1e-10, 1e-16);
    let mut rb = stepper(&Robertson, 0.0, &[1.0, 0.0, 0.0], 40.0, opts);
    while !rb.is_finished() {
        rb.step().unwrap();
        let sum: f64 = rb.x().iter().sum();
        assert!(
            (sum - 1.0).abs() < 1e-8,
            "y1 + y2 + y3 = {sum} at t = {}",
            rb.t()
        );
    }
    assert!(rb.jacobian_is_exact());
    for (i, (y, r)) in rb.x().iter().zip(reference).enumerate() {
        assert!(
            (y - r).abs() < 1e-8 * r.max(1e-3),
            "y{} = {y}, reference {r}",
            i + 1
        );
    }
}

#[test]
fn robertson_runs_to_t_1e5_in_few_steps() {
    // The stiffness grows with t and the step grows with it; conservation and positivity are
    // the checks here (the t = 40 test compares with reference values).
    let opts = RosenbrockOptions::new(1e-6, 1e-12);
    let mut rb = stepper(&Robertson, 0.0, &[1.0, 0.0, 0.0], 1e5, opts);
    let x = run_to_end(&mut rb);
    assert!((x.iter().sum::<f64>() - 1.0).abs() < 1e-8, "{x:?}");
    assert!(x.iter().all(|v| *v >= -1e-12), "{x:?}");
    assert!(rb.stats().accepted < 500, "{:?}", rb.stats());
}

#[test]
fn linear_system_with_eigenvalues_minus_1_and_minus_1e6_follows_the_matrix_exponential() {
    let model = LinearStiff::new(true);
    let y0 = [2.0, 1.0];
    let opts = RosenbrockOptions::new(1e-8, 1e-10);
    let mut rb = stepper(&model, 0.0, &y0, 10.0, opts);
    let mut out = [0.0; 2];
    while !rb.is_finished() {
        rb.step().unwrap();
        let (a, b) = rb.last_step();
        for s in [0.25, 0.5, 0.75, 1.0] {
            let t = a + s * (b - a);
            rb.interpolate(t, &mut out).unwrap();
            let want = model.exact(y0, t);
            for (y, w) in out.iter().zip(want) {
                // The dense output is of order 3: looser than the step's own accuracy.
                assert!(
                    (y - w).abs() < 1e-6 * (1.0 + w.abs()),
                    "t = {t}: {out:?} vs {want:?}"
                );
            }
        }
        let want = model.exact(y0, rb.t());
        for (y, w) in rb.x().iter().zip(want) {
            assert!(
                (y - w).abs() < 1e-7 * (1e-2 + w.abs()),
                "t = {}: {y} vs {w}",
                rb.t()
            );
        }
    }
    // An explicit method would need ~10⁶·10/3.3 = 3·10⁶ steps for stability alone; this one
    // takes what accuracy on e^(−t) at rtol 1e-8 needs (measured: ~420).
    assert!(rb.stats().accepted < 1_000, "{:?}", rb.stats());
}

/// One step of length `h` of `y' = cos(t)·y` from `y(t0) = 1`, with tolerances so loose that
/// it is accepted as tried.
fn one_cosine_step(h: f64) -> Rosenbrock<'static, CosineGrowth> {
    let opts = RosenbrockOptions::new(1.0, 1.0).with_initial_step(h);
    let mut rb = stepper(&CosineGrowth, 0.5, &[1.0], f64::INFINITY, opts);
    rb.step().unwrap();
    assert_eq!(rb.stats().rejected, 0);
    assert_eq!(rb.last_step(), (0.5, 0.5 + h));
    rb
}

fn cosine_exact(t: f64) -> f64 {
    (t.sin() - 0.5f64.sin()).exp()
}

/// Asserts that `error(h)` shrinks by a factor within `expected` each time `h` halves, from
/// 0.2 to 0.1 to 0.05.
fn assert_error_ratios_on_halving(error: impl Fn(f64) -> f64, expected: std::ops::Range<f64>) {
    let (e1, e2, e3) = (error(0.2), error(0.1), error(0.05));
    for ratio in [e1 / e2, e2 / e3] {
        assert!(
            expected.contains(&ratio),
            "ratio {ratio} ({e1:e}, {e2:e}, {e3:e})"
        );
    }
}

#[test]
fn local_error_of_a_step_is_of_fifth_order_in_the_step_for_a_non_autonomous_model() {
    // Order 4 gives a local error O(h⁵): halving h divides it by 32. Wrong handling of ∂f/∂t
    // would drop the order (to O(h²) locally without it).
    let local_error = |h: f64| (one_cosine_step(h).x()[0] - cosine_exact(0.5 + h)).abs();
    assert_error_ratios_on_halving(local_error, 24.0..48.0);
}

#[test]
fn dense_output_error_is_of_fourth_order_in_the_step() {
    // The continuous extension is of order 3: its error inside a step is O(h⁴).
    let mid_error = |h: f64| {
        let rb = one_cosine_step(h);
        let mut out = [0.0];
        rb.interpolate(0.5 + 0.5 * h, &mut out).unwrap();
        (out[0] - cosine_exact(0.5 + 0.5 * h)).abs()
    };
    assert_error_ratios_on_halving(mid_error, 12.0..20.0);
}

#[test]
fn global_error_follows_the_tolerance_with_fourth_order_work() {
    // x'' + x = sin t from rest, at resonance: x = (sin t − t·cos t)/2, v = t·sin t/2.
    // Local extrapolation with an order-3 estimate: steps h ∝ tol^(1/4), so the global error
    // of the order-4 solution ∝ tol, and error ∝ (number of steps)^(−4).
    let run = |tol: f64| {
        let mut rb = stepper(
            &Resonance,
            0.0,
            &[0.0, 0.0],
            10.0,
            RosenbrockOptions::new(tol, tol),
        );
        let x = run_to_end(&mut rb);
        let t = 10.0f64;
        let exact = [(t.sin() - t * t.cos()) / 2.0, t * t.sin() / 2.0];
        let error = (x[0] - exact[0]).abs().max((x[1] - exact[1]).abs());
        (error, rb.stats().accepted as f64)
    };
    let [(e1, n1), (e2, n2), (e3, n3)] = [run(1e-5), run(1e-7), run(1e-9)];
    for ratio in [e1 / e2, e2 / e3] {
        assert!(
            (50.0..200.0).contains(&ratio),
            "ratio {ratio} ({e1:e}, {e2:e}, {e3:e})"
        );
    }
    for order in [
        (e1 / e2).ln() / (n2 / n1).ln(),
        (e2 / e3).ln() / (n3 / n2).ln(),
    ] {
        assert!(
            (3.5..4.8).contains(&order),
            "order {order} (steps {n1}, {n2}, {n3})"
        );
    }
}

#[test]
fn finite_difference_jacobian_gives_the_solution_of_the_exact_jacobian() {
    let run = |source: JacobianSource| {
        let opts = RosenbrockOptions::new(1e-8, 1e-14).with_jacobian(source);
        let mut rb = stepper(&Robertson, 0.0, &[1.0, 0.0, 0.0], 40.0, opts);
        let x = run_to_end(&mut rb);
        (x, rb.stats(), rb.jacobian_is_exact())
    };
    let (x_exact, exact, is_exact) = run(JacobianSource::Model);
    let (x_fd, fd, fd_is_exact) = run(JacobianSource::FiniteDifference);
    assert!(is_exact && !fd_is_exact);
    for (a, b) in x_exact.iter().zip(&x_fd) {
        assert!((a - b).abs() < 1e-7 * a.abs(), "{x_exact:?} vs {x_fd:?}");
    }
    assert!(
        exact.accepted.abs_diff(fd.accepted) <= exact.accepted / 10,
        "{exact:?} vs {fd:?}"
    );

    // A model without a Jacobian falls back to differences, with the same solution.
    let y0 = [2.0, 1.0];
    let (with, without) = (LinearStiff::new(true), LinearStiff::new(false));
    let opts = RosenbrockOptions::new(1e-8, 1e-10);
    let mut rb_with = stepper(&with, 0.0, &y0, 3.0, opts.clone());
    let mut rb_without = stepper(&without, 0.0, &y0, 3.0, opts);
    let (a, b) = (run_to_end(&mut rb_with), run_to_end(&mut rb_without));
    assert!(rb_with.jacobian_is_exact() && !rb_without.jacobian_is_exact());
    let want = with.exact(y0, 3.0);
    for ((a, b), w) in a.iter().zip(&b).zip(want) {
        assert!(
            (a - w).abs() < 1e-8 && (b - w).abs() < 1e-8,
            "{a} {b} vs {w}"
        );
    }
}

#[test]
fn coulomb_sign_changes_do_not_stall_the_controller() {
    // Five sign changes of the rate (t = kπ) while the mass slides; it sticks at t = 5π.
    let model = CoulombOscillator {
        c: 0.1,
        epsilon: None,
    };
    let x0 = 1.05;
    let t_end = 4.9 * std::f64::consts::PI;
    let mut rb = stepper(
        &model,
        0.0,
        &[x0, 0.0],
        t_end,
        RosenbrockOptions::new(1e-6, 1e-8),
    );
    while !rb.is_finished() {
        rb.step().unwrap();
        let t = rb.t();
        assert!(
            (rb.x()[0] - model.exact(x0, t)).abs() < 1e-5,
            "t = {t}: {:?}",
            rb.x()
        );
    }
    // Each sign change costs a few rejections; the step then grows back.
    let stats = rb.stats();
    assert!(stats.accepted + stats.rejected < 2_000, "{stats:?}");
}

#[test]
fn coulomb_sticking_ends_in_the_step_budget_error_not_a_hang() {
    // With sgn, a stuck mass chatters about v = 0 in steps of about atol/c: steps in
    // proportion to the stick time. The budget stops it where it sticks, naming the state.
    let model = CoulombOscillator {
        c: 0.1,
        epsilon: None,
    };
    let opts = RosenbrockOptions::new(1e-6, 1e-8).with_max_steps(20_000);
    let mut rb = stepper(&model, 0.0, &[1.05, 0.0], 20.0, opts);
    let err = loop {
        if let Err(e) = rb.step() {
            break e;
        }
    };
    match &err {
        SimError::StiffStepFailed {
            time,
            reason: StiffFailure::TooManySteps { max_steps: 20_000 },
            state,
            ..
        } => {
            assert!((time - 5.0 * std::f64::consts::PI).abs() < 0.05, "{err}");
            assert!(state.starts_with("x = -0.0499"), "{state}");
        }
        other => panic!("expected the step budget, got {other:?}"),
    }
}

#[test]
fn smooth_tanh_friction_goes_through_the_stick_phase_in_few_steps() {
    let model = CoulombOscillator {
        c: 0.1,
        epsilon: Some(1e-4),
    };
    let x0 = 1.05;
    let mut rb = stepper(
        &model,
        0.0,
        &[x0, 0.0],
        20.0,
        RosenbrockOptions::new(1e-6, 1e-8),
    );
    let x = run_to_end(&mut rb);
    // tanh lets the stuck mass creep at v = ε·atanh(−x/c) ≈ 5.5e-5: 2e-4 over the stick.
    assert!((x[0] - model.exact(x0, 20.0)).abs() < 5e-4, "{x:?}");
    let stats = rb.stats();
    assert!(stats.accepted + stats.rejected < 3_000, "{stats:?}");
}

#[test]
fn singular_iteration_matrix_is_an_error_naming_the_time_and_the_state() {
    for source in [JacobianSource::Model, JacobianSource::FiniteDifference] {
        let opts = RosenbrockOptions::new(1e-6, 1e-9).with_jacobian(source);
        let mut rb = stepper(&HugeRankOne, 0.0, &[1.0, -1.0], 1.0, opts);
        let err = rb.step().unwrap_err();
        match &err {
            SimError::StiffStepFailed {
                time,
                reason: StiffFailure::SingularMatrix { attempts, .. },
                state,
                ..
            } => {
                assert_eq!((*time, *attempts), (0.0, 5));
                assert_eq!(state, "p = 1, q = -1");
            }
            other => panic!("expected a singular matrix, got {other:?}"),
        }
        let message = err.to_string();
        for part in ["t = 0 s", "singular", "p = 1, q = -1"] {
            assert!(message.contains(part), "{message}");
        }
        assert_eq!(rb.t(), 0.0);
    }
}

#[test]
fn non_finite_jacobian_entry_is_an_error_naming_the_entry() {
    let mut rb = stepper(
        &BrokenJacobian,
        0.0,
        &[1.0],
        1.0,
        RosenbrockOptions::default(),
    );
    let err = rb.step().unwrap_err();
    assert!(
        matches!(
            &err,
            SimError::StiffStepFailed { reason: StiffFailure::NonFiniteJacobian { row, column, value }, .. }
                if row == "y" && column == "y" && value.is_nan()
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("d(d/dt y)/dy is NaN"), "{err}");
}

#[test]
fn exhausted_step_budget_is_an_error_with_the_time_and_the_state() {
    let model = VanDerPol { mu: 1000.0 };
    let opts = RosenbrockOptions::new(1e-8, 1e-8).with_max_steps(50);
    let mut rb = stepper(&model, 0.0, &[2.0, 0.0], 3000.0, opts);
    let err = loop {
        if let Err(e) = rb.step() {
            break e;
        }
    };
    match &err {
        SimError::StiffStepFailed {
            time,
            reason: StiffFailure::TooManySteps { max_steps: 50 },
            state,
            ..
        } => {
            assert_eq!(*time, rb.t());
            assert!(
                state.starts_with("x = ") && state.contains(", v = "),
                "{state}"
            );
        }
        other => panic!("expected the step budget, got {other:?}"),
    }
    assert!(err.to_string().contains("max_steps"), "{err}");
}

#[test]
fn non_finite_stage_is_retried_shorter_then_reported() {
    // y' = y², y(0) = 1 blows up at t = 1: the run must stop with an error, not hang.
    struct BlowUp;
    impl Model for BlowUp {
        plain_model!("blow_up", ["y"]);
        fn rhs(&self, _t: f64, y: &[f64], _u: &[f64], ydot: &mut [f64]) {
            ydot[0] = y[0] * y[0];
        }
    }
    let mut rb = stepper(
        &BlowUp,
        0.0,
        &[1.0],
        2.0,
        RosenbrockOptions::new(1e-6, 1e-9),
    );
    let err = loop {
        if let Err(e) = rb.step() {
            break e;
        }
    };
    assert!(
        (rb.t() - 1.0).abs() < 1e-3,
        "stopped at t = {}: {err}",
        rb.t()
    );
    assert!(
        matches!(
            err,
            SimError::StiffStepFailed { .. } | SimError::NonFinite { .. }
        ),
        "{err:?}"
    );
}

#[test]
fn stiff_two_mass_drive_takes_far_fewer_steps_than_dormand_prince() {
    let model = TwoMassDrive::new();
    let (rtol, atol, t_end) = (1e-6, 1e-9, 2.0);
    let x0 = [0.0; 4];
    let mut rb = stepper(&model, 0.0, &x0, t_end, RosenbrockOptions::new(rtol, atol));
    let x_rb = run_to_end(&mut rb);
    let input: &InputFn<'_> = &zero_input;
    let dopts = Dopri5Options::new(rtol, atol).with_t_end(t_end);
    let mut dp = Dopri5::new(&model, 0.0, &x0, input, &dopts).unwrap();
    while !dp.is_finished() {
        dp.step().unwrap();
    }
    // Both follow the exact motion of the mean angle (5 rad at t = 2 s).
    let want = model.exact_mean_angle(t_end);
    for x in [&x_rb[..], dp.x()] {
        let got = model.mean_angle(x);
        assert!((got - want).abs() < 1e-5 * want, "{got} vs {want}");
    }
    let (r, d) = (rb.stats(), dp.stats());
    println!("two-mass drive over {t_end} s: Rosenbrock {r:?}, Dopri5 {d:?}");
    assert!(
        d.accepted > 10 * r.accepted,
        "Rosenbrock {r:?}, Dopri5 {d:?}"
    );
}

#[test]
fn simulate_with_the_rosenbrock_method_samples_through_dense_output() {
    let model = LinearStiff::new(true);
    let y0 = [2.0, 1.0];
    let opts = SimOptions::new(0.0, 5.0, Method::rosenbrock(1e-8, 1e-10)).with_output_interval(0.5);
    let traj = simulate(&model, &y0, &zero_input, &opts).unwrap();
    assert_eq!(traj.len(), 11);
    for (k, t) in traj.t.iter().enumerate() {
        assert!((t - 0.5 * k as f64).abs() < 1e-12);
        let want = model.exact(y0, *t);
        let got = [traj.column("y1").unwrap()[k], traj.column("y2").unwrap()[k]];
        for (g, w) in got.iter().zip(want) {
            assert!(
                (g - w).abs() < 1e-6 * (1.0 + w.abs()),
                "t = {t}: {got:?} vs {want:?}"
            );
        }
    }
    let bad = SimOptions::new(0.0, 1.0, Method::rosenbrock(-1.0, 1e-10));
    let err = simulate(&model, &y0, &zero_input, &bad).unwrap_err();
    assert!(
        matches!(err, SimError::InvalidOption { option: "rtol", .. }),
        "{err}"
    );
}

#[test]
fn invalid_options_are_errors_that_name_the_option() {
    let cases = [
        ("rtol", RosenbrockOptions::new(0.0, 1e-9)),
        ("atol", RosenbrockOptions::new(1e-6, f64::NAN)),
        ("max_step", RosenbrockOptions::default().with_max_step(-1.0)),
        (
            "initial_step",
            RosenbrockOptions::default().with_initial_step(0.0),
        ),
        ("max_steps", RosenbrockOptions::default().with_max_steps(0)),
        (
            "max_factor",
            RosenbrockOptions {
                max_factor: 0.5,
                ..Default::default()
            },
        ),
        ("t_end", RosenbrockOptions::default().with_t_end(-1.0)),
    ];
    let input: &InputFn<'_> = &zero_input;
    for (name, opts) in cases {
        match Rosenbrock::new(&Robertson, 0.0, &[1.0, 0.0, 0.0], input, &opts) {
            Err(SimError::InvalidOption { option, .. }) => assert_eq!(option, name),
            Err(other) => panic!("{name}: {other}"),
            Ok(_) => panic!("{name}: accepted"),
        }
    }
}

#[test]
fn stepping_past_the_end_and_interpolating_outside_the_step_are_errors() {
    let model = LinearStiff::new(true);
    let mut rb = stepper(&model, 0.0, &[2.0, 1.0], 1.0, RosenbrockOptions::default());
    let mut out = [0.0; 2];
    assert!(matches!(
        rb.interpolate(0.5, &mut out),
        Err(SimError::OutsideLastStep { .. })
    ));
    run_to_end(&mut rb);
    assert_eq!(rb.t(), 1.0);
    assert!(matches!(rb.step(), Err(SimError::Finished { t_end: 1.0 })));
    let (a, _) = rb.last_step();
    assert!(matches!(
        rb.interpolate(a - 1.0, &mut out),
        Err(SimError::OutsideLastStep { .. })
    ));
    assert!(matches!(
        rb.interpolate(1.0, &mut [0.0; 3]),
        Err(SimError::BufferLength { .. })
    ));
}
