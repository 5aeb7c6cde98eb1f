//! A global allocator that counts the allocations made on this thread while it is armed. The
//! tests that show the VM allocates nothing per step (`runtime/tests/vm_no_alloc.rs`,
//! `tests/vm_no_alloc.rs`) install [`Counting`] as their test's allocator.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

pub struct Counting;

thread_local! {
    static ARMED: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<u64> = const { Cell::new(0) };
}

fn note() {
    if ARMED.with(Cell::get) {
        COUNT.with(|c| c.set(c.get() + 1));
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Counts allocations on this thread from now on.
pub fn arm() {
    ARMED.with(|a| a.set(true));
}

pub fn disarm() {
    ARMED.with(|a| a.set(false));
}

/// The allocations counted so far.
pub fn count() -> u64 {
    COUNT.with(Cell::get)
}

/// The allocations counted so far, starting again from zero.
pub fn take() -> u64 {
    COUNT.with(|c| c.replace(0))
}
