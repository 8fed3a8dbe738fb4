//! A global allocator that counts the heap allocations of each thread, for proving that a hot
//! path (FK, dynamics, IK, a controller step, a collision check) does not allocate.
//!
//! Install it in a test binary or an application with
//! `#[global_allocator] static GLOBAL: CountingAllocator = CountingAllocator;` and read
//! [`allocations`] before and after the code in question. Each thread counts only its own
//! allocations (reallocations included), so other threads — a test harness's, say — do not
//! disturb the count. Memory comes from the system allocator.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting each thread's allocations and reallocations.
#[derive(Clone, Copy, Debug, Default)]
pub struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// Counts one allocation of the calling thread (none while the thread is being torn down).
fn count_one() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

/// The calling thread's allocations and reallocations so far (0 unless [`CountingAllocator`]
/// is the global allocator).
pub fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

/// The calling thread's allocations and reallocations while `f` runs.
pub fn allocations_during(f: impl FnOnce()) -> usize {
    let before = allocations();
    f();
    allocations() - before
}

// SAFETY: every call is passed on unchanged to the system allocator; counting touches only a
// thread-local `Cell` (no allocation).
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        // SAFETY: the caller's contract for `alloc`, passed on.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` with `layout` (this allocator's `alloc`/`realloc`).
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        // SAFETY: the caller's contract for `realloc`, passed on.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}
