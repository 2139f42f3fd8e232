//! The per-step entry points (fmi2GetReal, fmi2SetReal, fmi2GetInteger, fmi2DoStep) allocate
//! nothing when they succeed with call logging off: a counting allocator (this test binary's
//! global allocator, counting per thread) sees zero allocations over thousands of calls.

mod support;
fmi2::export_fmu!(support::integrator::Integrator);

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use fmi2::types::*;
use support::integrator::*;
use support::Fmu;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(|n| n.get())
}

#[test]
fn steady_state_calls_do_not_allocate() {
    let f = Fmu::try_new("alloc", false).unwrap();
    f.initialize();
    let outputs = [ANGLE, RATE_OUT, GAIN];
    let mut values = [0.0; 3];
    let mut steps = 0;
    let h = 1e-3;
    let before = allocations();
    let mut t = 0.0;
    for k in 0..5000 {
        // SAFETY: live instance; arrays of the given lengths.
        unsafe {
            assert_eq!(
                crate::fmi2SetReal(f.c, &RATE, 1, &(k as f64 * 1e-3)),
                fmi2OK
            );
            assert_eq!(
                crate::fmi2GetReal(f.c, outputs.as_ptr(), 3, values.as_mut_ptr()),
                fmi2OK
            );
            assert_eq!(crate::fmi2GetInteger(f.c, &STEPS, 1, &mut steps), fmi2OK);
            assert_eq!(crate::fmi2DoStep(f.c, t, h, fmi2True), fmi2OK);
        }
        t += h;
    }
    let during = allocations() - before;
    assert_eq!(during, 0, "{during} allocations in 20000 calls");
    assert_eq!(steps, 4999);
    // The counter works: a failing call (message formatting) does allocate.
    let before = allocations();
    assert_eq!(f.get_real(999), Err(fmi2Error));
    assert!(allocations() > before);
}
