//! Optimal control on the Panda (the engine, `GenericRobot`): one linearisation
//! of a simulator step, and one iLQR iteration of the 1 s reach of
//! `tests/optimal_control/mod.rs` (100 RK4 steps of 10 ms: linearise, backward
//! pass with its box QPs, line search; and the same over Euler steps), from its
//! initial guess:
//! `cargo bench --bench optimal`.

#[allow(dead_code)]
#[path = "../tests/optimal_control/mod.rs"]
mod optimal_control;

use articulate::runtime::control::JointState;
use articulate::runtime::optimal::ilqr::{Ilqr, Options, Problem};
use articulate::runtime::optimal::{state, Bounds, Discretised, Dynamics};
use articulate::runtime::sim::Integrator;
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use nalgebra::SVector;
use optimal_control::*;
use std::hint::black_box;

fn optimal(c: &mut Criterion) {
    let robot = panda();
    let x: SVector<f64, 14> = state(&JointState::new(PANDA_START, [0.3, -0.2, 0.1, 0.4, -0.3, 0.2, 0.5]));
    let u = SVector::from([1.0, -20.0, 0.5, 15.0, 0.2, 1.0, 0.1]);
    let mut group = c.benchmark_group("optimal, Panda (engine)");
    for (name, method) in
        [("linearise Euler step", Integrator::SemiImplicitEuler), ("linearise RK4 step", Integrator::Rk4)]
    {
        let system = Discretised::new(&robot, method, PANDA_DT).unwrap();
        group.bench_function(name, |b| b.iter(|| system.linearise(black_box(&x), &u).unwrap()));
    }
    let costs = reach_costs(&robot);
    let bounds = Bounds::symmetric(PANDA_LIMITS).unwrap();
    let start = state(&JointState::at_rest(PANDA_START));
    group.sample_size(20);
    for (name, method) in [
        ("iLQR iteration, 100 RK4 steps", Integrator::Rk4),
        ("iLQR iteration, 100 Euler steps", Integrator::SemiImplicitEuler),
    ] {
        let system = Discretised::new(&robot, method, PANDA_DT).unwrap();
        let problem = Problem { dynamics: &system, running: &costs.running, terminal: &costs.terminal, bounds };
        group.bench_function(name, |b| {
            b.iter_batched(
                || Ilqr::new(problem, start, &costs.controls, Options::default()).unwrap(),
                |mut ilqr| ilqr.iterate().unwrap(),
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, optimal);
criterion_main!(benches);
