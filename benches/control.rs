//! One control tick on the Panda (generated code), per controller, and one
//! simulation step: `cargo bench --bench control`.

use articulate::robots::Panda;
use articulate::runtime::control::*;
use articulate::runtime::nalgebra::{SVector, Vector6};
use articulate::runtime::sim::{step, Integrator};
use articulate::runtime::Robot;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn control_tick(c: &mut Criterion) {
    let q = [0.1, -0.4, 0.2, -2.0, 0.1, 1.7, 0.6];
    let state = JointState::new(q, [0.3, -0.2, 0.1, 0.4, -0.3, 0.2, 0.5]);
    let joint_goal = JointReference::set_point([0.2, -0.3, 0.1, -1.9, 0.2, 1.6, 0.5]);
    let goal = TaskReference::set_point(Panda.fk(&[0.2, -0.3, 0.1, -1.9, 0.2, 1.6, 0.5]));
    let joint = JointGains::from_natural_frequency(10.0, 1.0).unwrap();
    let task = TaskGains::from_natural_frequency(10.0, 1.0).unwrap();
    let impedance = ImpedanceGains::new([1.0; 6], [20.0; 6], [100.0; 6]).unwrap();
    let (null, force) = (SVector::<f64, 7>::repeat(0.1), Vector6::new(1.0, 0.0, -2.0, 0.0, 0.0, 0.0));
    let damping = Damping::default();

    let mut group = c.benchmark_group("control tick, Panda");
    let pd_gravity = PdGravity::new(joint);
    group.bench_function("PdGravity", |b| b.iter(|| pd_gravity.torque(&Panda, black_box(&state), &joint_goal)));
    let computed = ComputedTorque::new(joint);
    group.bench_function("ComputedTorque", |b| b.iter(|| computed.torque(&Panda, black_box(&state), &joint_goal)));
    let operational = OperationalSpace::new(task, damping);
    group.bench_function("OperationalSpace", |b| {
        b.iter(|| operational.torque(&Panda, black_box(&state), &goal, &null).unwrap())
    });
    let transpose = JacobianTranspose::new(task, damping);
    group.bench_function("JacobianTranspose", |b| {
        b.iter(|| transpose.torque(&Panda, black_box(&state), &goal, &null).unwrap())
    });
    let pseudoinverse = JacobianPseudoinverse::new(task, damping);
    group.bench_function("JacobianPseudoinverse", |b| {
        b.iter(|| pseudoinverse.torque(&Panda, black_box(&state), &goal, &null).unwrap())
    });
    let compliant = Impedance::new(impedance, damping);
    group.bench_function("Impedance", |b| {
        b.iter(|| compliant.torque(&Panda, black_box(&state), &goal, &force, &null).unwrap())
    });
    let single = ResolvedRate::new(5.0, 1e-3).unwrap();
    group.bench_function("ResolvedRate (pose)", |b| {
        b.iter(|| single.joint_velocity(&VelocityTask::tip_pose(&Panda, &black_box(&state).q, &goal).unwrap()).unwrap())
    });
    let priority = TaskPriority::new(5.0, 2.0, 1e-4).unwrap();
    let rest = SVector::from([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]);
    group.bench_function("TaskPriority (pose, then posture)", |b| {
        b.iter(|| {
            let q = black_box(&state).q;
            let tip = VelocityTask::tip_pose(&Panda, &q, &goal).unwrap();
            priority.joint_velocity(&tip, &VelocityTask::posture(&q, &rest, &SVector::zeros())).unwrap()
        })
    });
    group.finish();

    let mut group = c.benchmark_group("simulation step, Panda");
    let tau = SVector::<f64, 7>::repeat(0.5);
    for method in [Integrator::Rk4, Integrator::SemiImplicitEuler] {
        group.bench_function(format!("{method:?}"), |b| {
            b.iter(|| {
                let mut s = black_box(state);
                step(&Panda, method, 0.0, 1e-3, &mut s, |_, _| tau).expect("a stable step");
                s
            })
        });
    }
    group.finish();
}

criterion_group!(benches, control_tick);
criterion_main!(benches);
