//! Generated code (`robot!`) against the generic engine, side by side, on the
//! same robots and inputs, the derivatives of the dynamics included: `cargo bench --bench generated`.
//! `cargo run --release --example bench_table` prints the benchmarks guide's tables.
//!
//! Each call takes the next of 512 random states (q within the joint limits,
//! q̇, q̈ and τ in [-2, 2]), as the Pinocchio peer benchmark does.

use articulate::robots::{self, models};
use articulate::runtime::algorithms::*;
use articulate::runtime::spatial::Transform;
use articulate::runtime::{Derivatives, Model, Robot};
use criterion::{criterion_group, criterion_main, Criterion};

mod common;
use common::{bench, states};

fn robot<const N: usize, R: Derivatives<N> + Robot<N, Scalar = f64>>(
    c: &mut Criterion,
    name: &str,
    generated: R,
    model: Model,
) {
    let s = states::<N>(&model);
    let mut d = model.data();
    let tip = model.tip;
    let m = &model;
    let mut g = c.benchmark_group(name);
    let mut poses = vec![Transform::identity(); model.frames.len()];
    bench(&mut g, "fk_tip/generated", &s, |q, _, _| generated.fk(q));
    bench(&mut g, "fk_tip/engine", &s, |q, _, _| frame_forward_kinematics(m, &mut d, q, tip).unwrap());
    bench(&mut g, "fk_all/generated", &s, |q, _, _| generated.frame_poses(q, &mut poses));
    bench(&mut g, "fk_all/engine", &s, |q, _, _| forward_kinematics(m, &mut d, q).unwrap()[tip]);
    bench(&mut g, "jacobian/generated", &s, |q, _, _| generated.jacobian(q));
    bench(&mut g, "jacobian/engine", &s, |q, _, _| frame_jacobian(m, &mut d, q, tip).unwrap()[(0, 0)]);
    bench(&mut g, "mass_matrix/generated", &s, |q, _, _| generated.mass_matrix(q));
    bench(&mut g, "mass_matrix/engine", &s, |q, _, _| crba(m, &mut d, q).unwrap()[(0, 0)]);
    bench(&mut g, "rnea/generated", &s, |q, qd, u| generated.rnea(q, qd, u));
    bench(&mut g, "rnea/engine", &s, |q, qd, u| rnea(m, &mut d, q, qd, u).unwrap()[0]);
    bench(&mut g, "gravity/generated", &s, |q, _, _| generated.gravity(q));
    bench(&mut g, "gravity/engine", &s, |q, _, _| gravity(m, &mut d, q).unwrap()[0]);
    bench(&mut g, "coriolis/generated", &s, |q, qd, _| generated.coriolis(q, qd));
    bench(&mut g, "coriolis/engine", &s, |q, qd, _| coriolis_matrix(m, &mut d, q, qd).unwrap()[(0, 0)]);
    bench(&mut g, "forward_dynamics/generated", &s, |q, qd, u| generated.forward_dynamics(q, qd, u));
    bench(&mut g, "forward_dynamics/engine", &s, |q, qd, u| aba(m, &mut d, q, qd, u).unwrap()[0]);
    bench(&mut g, "rnea_derivatives/generated", &s, |q, qd, u| generated.rnea_derivatives(q, qd, u));
    bench(&mut g, "rnea_derivatives/engine", &s, |q, qd, u| rnea_derivatives(m, &mut d, q, qd, u).unwrap().0[(0, 0)]);
    bench(&mut g, "forward_dynamics_derivatives/generated", &s, |q, qd, u| {
        generated.forward_dynamics_derivatives(q, qd, u)
    });
    bench(&mut g, "forward_dynamics_derivatives/engine", &s, |q, qd, u| {
        aba_derivatives(m, &mut d, q, qd, u).unwrap().dqdd_dq[(0, 0)]
    });
    bench(&mut g, "gravity_derivatives/generated", &s, |q, _, _| generated.gravity_derivatives(q));
    bench(&mut g, "gravity_derivatives/engine", &s, |q, _, _| gravity_derivatives(m, &mut d, q).unwrap()[(0, 0)]);
    bench(&mut g, "inverse_mass_matrix/generated", &s, |q, _, _| generated.inverse_mass_matrix(q));
    bench(&mut g, "inverse_mass_matrix/engine", &s, |q, _, _| mass_matrix_inverse(m, &mut d, q).unwrap()[(0, 0)]);
    g.finish();
}

fn all(c: &mut Criterion) {
    robot(c, "panda", robots::Panda, models::panda());
    robot(c, "ur5", robots::Ur5, models::ur5());
    robot(c, "iiwa", robots::Iiwa, models::iiwa());
    robot(c, "puma560", robots::Puma560, models::puma560());
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_secs(1));
    targets = all
}
criterion_main!(benches);
