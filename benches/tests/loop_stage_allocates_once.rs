//! The analytical Jacobians' loop stage keeps its working arrays per thread: a counting global
//! allocator (per thread, so tests running beside it do not count) sees the first call of the
//! 8-link chain's `jacobians` with the stage forced on allocate, and no later call. A binary of
//! its own, so the allocator is installed for this test only.

use gimbalgen_test_support::alloc::{CountingAllocator, allocations};

use gimbalgen_benches::chain_8_loop as looped;
use gimbalgen_test_support::Rng;

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn the_loop_stage_allocates_at_a_threads_first_call_only() {
    const NS: usize = looped::N_STATES;
    const NI: usize = looped::N_INPUTS;
    let mut rng = Rng::new(8);
    let p = looped::Params::DEFAULT;
    let (mut a, mut b) = ([[0.0; NS]; NS], [[0.0; NI]; NS]);
    let x: [f64; NS] = std::array::from_fn(|_| rng.uniform(-0.5, 0.5));
    let u: [f64; NI] = std::array::from_fn(|_| rng.uniform(-1.0, 1.0));
    let before = allocations();
    looped::jacobians(0.0, &x, &u, &p, &mut a, &mut b);
    assert!(allocations() > before, "the first call sets up the scratch");
    let first = (a, b);
    let after_first = allocations();
    for _ in 0..5 {
        looped::jacobians(0.0, &x, &u, &p, &mut a, &mut b);
    }
    assert_eq!(allocations(), after_first, "a later call allocated");
    // the reused arrays give the same Jacobians as the first call's fresh ones
    assert_eq!((a, b), first);
}
