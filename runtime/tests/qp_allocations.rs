//! The small QP solver allocates nothing: a counting global allocator watches
//! a cold and a warm solve of a problem with inequalities, an equality and bounds
//! (the pattern of `tests/allocations.rs`).

use articulate_runtime::qp::{ActiveSet, DualActiveSet, Qp};
use nalgebra::{Matrix3, Vector3};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn the_small_solver_does_not_allocate() {
    let h = Matrix3::new(4.0, 1.0, 0.0, 1.0, 3.0, 0.5, 0.0, 0.5, 2.0);
    let qp: Qp<f64, 3, 3> = Qp::new(h, Vector3::new(1.0, -2.0, 0.5))
        .inequality(0, Vector3::new(1.0, 1.0, 1.0), -1.0)
        .inequality(1, Vector3::new(-1.0, 2.0, 0.0), 0.5)
        .equality(2, Vector3::new(0.0, 1.0, -1.0), 0.2)
        .bounds(Vector3::repeat(-0.8), Vector3::repeat(0.8));
    let solver = DualActiveSet::default();
    let mut active = ActiveSet::EMPTY;
    let count = allocations(|| {
        let cold = solver.solve(&qp, ActiveSet::EMPTY);
        let warm = solver.solve(&qp, cold.active);
        active = warm.active;
    });
    assert!(!active.is_empty(), "the test problem has active constraints");
    assert_eq!(count, 0);
}
