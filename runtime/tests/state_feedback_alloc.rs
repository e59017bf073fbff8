//! `StateFeedback` evaluates without allocating: a counting global allocator (per thread, so
//! tests running beside it do not count) sees no allocation in its right-hand side, Jacobian,
//! outputs, energy or inputs once it is built. A binary of its own, so the allocator is
//! installed for this test only.

use gimbalgen_test_support::alloc::{CountingAllocator, allocations};

use gimbalgen_runtime::Model;
use gimbalgen_runtime::StateFeedback;

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

/// `ẋ = v`, `v̇ = u₀ + x u₁` with both Jacobians and one output.
struct Plant;

impl Model for Plant {
    fn name(&self) -> &str {
        "plant"
    }
    fn n_states(&self) -> usize {
        2
    }
    fn n_inputs(&self) -> usize {
        2
    }
    fn n_outputs(&self) -> usize {
        1
    }
    fn state_name(&self, i: usize) -> &str {
        ["x", "v"][i]
    }
    fn input_name(&self, i: usize) -> &str {
        ["f", "k"][i]
    }
    fn output_name(&self, _: usize) -> &str {
        "f"
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
        xdot[0] = x[1];
        xdot[1] = u[0] + x[0] * u[1];
    }
    fn outputs(&self, _t: f64, _x: &[f64], u: &[f64], y: &mut [f64]) {
        y[0] = u[0];
    }
    fn energy(&self, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        0.5 * x[1] * x[1]
    }
    fn jacobian(&self, _t: f64, _x: &[f64], u: &[f64], a: &mut [f64]) -> bool {
        a.copy_from_slice(&[0.0, 1.0, u[1], 0.0]);
        true
    }
    fn input_jacobian(&self, _t: f64, x: &[f64], _u: &[f64], b: &mut [f64]) -> bool {
        b.copy_from_slice(&[0.0, 0.0, 1.0, x[0]]);
        true
    }
}

#[test]
fn state_feedback_evaluations_allocate_nothing() {
    let feedforward = |t: f64, u: &mut [f64]| {
        u[0] = t.sin();
        u[1] = -0.1;
    };
    let closed = StateFeedback::new(&Plant, &feedforward, vec![-4.0, -1.0, 0.5, 0.0]).unwrap();
    let (mut xdot, mut a, mut y, mut u) = ([0.0; 2], [0.0; 4], [0.0; 1], [0.0; 2]);
    let mut energy = 0.0;
    let before = allocations();
    for i in 0..1000 {
        let t = 1e-3 * i as f64;
        let x = [t.cos(), -t];
        closed.rhs(t, &x, &[], &mut xdot);
        assert!(closed.jacobian(t, &x, &[], &mut a));
        closed.outputs(t, &x, &[], &mut y);
        energy += closed.energy(t, &x, &[]);
        closed.inputs(t, &x, &mut u);
    }
    let counted = allocations() - before;
    assert_eq!(counted, 0, "{counted} allocations in 1000 evaluations");
    assert!(energy.is_finite() && xdot[1].is_finite());
    // the counter does see allocations on this thread
    let boxed = std::hint::black_box(Box::new(1.0));
    assert!(
        allocations() > before + counted,
        "the counting allocator counted nothing"
    );
    drop(boxed);
}
