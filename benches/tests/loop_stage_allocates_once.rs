//! The analytical Jacobians' loop stage keeps its working arrays per thread: a counting global
//! allocator (per thread, so tests running beside it do not count) sees the first call of the
//! 8-link chain's `jacobians` with the stage forced on allocate, and no later call. A binary of
//! its own, so the allocator is installed for this test only.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use gimbalgen_benches::chain_8_loop as looped;
use gimbalgen_test_support::Rng;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards every call to the system allocator; only counts on the side.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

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
