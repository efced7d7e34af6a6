//! The IK solvers allocate nothing, per iteration or per solve: a counting
//! global allocator (as in `tests/allocations.rs`) watches whole solves.

use articulate::robots::Panda;
use articulate::runtime::ik::numerical::{Method, Objective, Options, Solver};
use articulate::runtime::ik::random::Xorshift64;
use articulate::runtime::ik::task::Target;
use articulate::runtime::nalgebra::Vector3;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts the allocations of each thread (tests run in parallel).
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// How many allocations `f` makes on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn solving_does_not_allocate() {
    let home = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let pose = Target::Pose(Panda::fk(&[0.9, 0.6, -0.8, -1.2, 1.1, 2.9, -1.4]));
    let position = Target::Position(Vector3::new(0.4, -0.3, 0.6));
    let methods = [
        Method::levenberg_marquardt(),
        Method::null_space(Objective::JointLimits),
        Method::null_space(Objective::Manipulability),
    ];
    for method in methods {
        let solver = Solver::new(&Panda, Panda::JOINT_LIMITS, Options { method, ..Options::default() }).unwrap();
        let mut rng = Xorshift64::new(1);
        for target in [pose, position] {
            let mut iterations = 0;
            let n = allocations(|| {
                let s = solver.solve_with_restarts(&target, &home, 5, &mut rng).unwrap();
                iterations = s.iterations;
            });
            assert_eq!(n, 0, "{method:?} allocated {n} times in {iterations} iterations");
            assert!(iterations > 3, "{method:?}: the solve iterated ({iterations})");
        }
    }
    // the counter does count
    assert!(allocations(|| drop(std::hint::black_box(vec![1u8; 8]))) > 0);
}
