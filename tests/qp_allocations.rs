//! The small QP solver allocates nothing: a counting global allocator watches
//! a cold and a warm solve of a problem with inequalities, an equality and bounds
//! (`tests/counting`).

use articulate::runtime::nalgebra::{Matrix3, Vector3};
use articulate::runtime::qp::{ActiveSet, DualActiveSet, Qp, RowOutOfRange};
mod counting;
use counting::allocations;

#[test]
fn the_small_solver_does_not_allocate() -> Result<(), RowOutOfRange> {
    let h = Matrix3::new(4.0, 1.0, 0.0, 1.0, 3.0, 0.5, 0.0, 0.5, 2.0);
    let qp: Qp<f64, 3, 3> = Qp::new(h, Vector3::new(1.0, -2.0, 0.5))
        .inequality(0, Vector3::new(1.0, 1.0, 1.0), -1.0)?
        .inequality(1, Vector3::new(-1.0, 2.0, 0.0), 0.5)?
        .equality(2, Vector3::new(0.0, 1.0, -1.0), 0.2)?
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
    Ok(())
}
