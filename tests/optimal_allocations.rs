//! Optimal control allocates nothing after its set-up: a linearisation of either
//! step, a Riccati solve, and an iLQR iteration (its buffers come from
//! `Ilqr::new`), on the double pendulum through the engine, watched by the
//! counting global allocator of `tests/counting`.

mod counting;

use articulate::robots::models;
use articulate::runtime::control::JointState;
use articulate::runtime::optimal::ilqr::{Ilqr, Options, Problem};
use articulate::runtime::optimal::lqr::dare;
use articulate::runtime::optimal::{state, Bounds, Discretised, Dynamics, QuadraticCost, StateCost};
use articulate::runtime::sim::Integrator;
use articulate::runtime::GenericRobot;
use counting::allocations;
use nalgebra::{SMatrix, SVector};

#[test]
fn linearising_solving_riccati_and_iterating_allocate_nothing() {
    let arm = GenericRobot::<2>::new(models::planar2r()).unwrap();
    let x: SVector<f64, 4> = state(&JointState::new([0.3, -0.2], [0.5, 0.1]));
    let u = SVector::from([1.0, -0.5]);
    for method in [Integrator::SemiImplicitEuler, Integrator::Rk4] {
        let system = Discretised::new(&arm, method, 0.02).unwrap();
        let (q, r) = (SMatrix::<f64, 4, 4>::identity(), SMatrix::<f64, 2, 2>::identity());
        let count = allocations(|| {
            let l = system.linearise(&x, &u).unwrap();
            dare(&l.a, &l.b, &q, &r).unwrap();
        });
        assert_eq!(count, 0, "{method:?}");
    }
    let system = Discretised::new(&arm, Integrator::Rk4, 0.02).unwrap();
    let goal = SVector::from([1.5, 0.0, 0.0, 0.0]);
    let running = QuadraticCost::new(
        StateCost::new(goal, SMatrix::zeros()).unwrap(),
        SVector::zeros(),
        SMatrix::identity() * 1e-2,
    )
    .unwrap();
    let terminal = StateCost::new(goal, SMatrix::identity() * 100.0).unwrap();
    let bounds = Bounds::symmetric([5.0, 2.0]).unwrap();
    let problem = Problem { dynamics: &system, running: &running, terminal: &terminal, bounds };
    for second_order in [false, true] {
        let options = Options { second_order, ..Options::default() };
        let mut ilqr = Ilqr::new(problem, x, &[SVector::zeros(); 30], options).unwrap();
        let count = allocations(|| {
            for _ in 0..5 {
                ilqr.iterate().unwrap();
            }
        });
        assert_eq!(count, 0, "second order: {second_order}");
    }
}
