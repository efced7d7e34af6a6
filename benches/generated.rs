//! Generated code (`robot!`) against the generic engine, side by side, on the
//! same robots and inputs: `cargo bench --bench generated`.
//! `cargo run --release --example bench_table` prints the README's table.
//!
//! Each call takes the next of 512 random states (q within the joint limits,
//! q̇, q̈ and τ in [-2, 2]), as the Pinocchio peer benchmark does.

use articulate::robots::{self, models};
use articulate::runtime::algorithms::*;
use articulate::runtime::model::SNAP_TOLERANCE;
use articulate::runtime::spatial::Transform;
use articulate::runtime::{Model, Robot};
use criterion::{criterion_group, criterion_main, BenchmarkGroup, Criterion};
use std::hint::black_box;

const STATES: usize = 512;

struct States<const N: usize> {
    q: Vec<[f64; N]>,
    qd: Vec<[f64; N]>,
    u: Vec<[f64; N]>,
}

/// xorshift in [0, 1).
fn uniform(x: &mut u64) -> f64 {
    *x ^= *x << 13;
    *x ^= *x >> 7;
    *x ^= *x << 17;
    (*x >> 11) as f64 / (1u64 << 53) as f64
}

fn states<const N: usize>(model: &Model) -> States<N> {
    let mut x = 0x9E3779B97F4A7C15u64;
    let mut draw = |lo: f64, hi: f64| lo + (hi - lo) * uniform(&mut x);
    let v =
        |f: &mut dyn FnMut(usize) -> f64| (0..STATES).map(|_| core::array::from_fn(&mut *f)).collect::<Vec<[f64; N]>>();
    let q = v(&mut |i| {
        let l = model.joints[i].limits.map_or((-std::f64::consts::PI, std::f64::consts::PI), |l| (l.lower, l.upper));
        draw(l.0, l.1)
    });
    let qd = v(&mut |_| draw(-2.0, 2.0));
    let u = v(&mut |_| draw(-2.0, 2.0));
    States { q, qd, u }
}

/// Benchmarks `f` over the states, cycling.
fn bench<const N: usize, R>(
    g: &mut BenchmarkGroup<criterion::measurement::WallTime>,
    id: &str,
    s: &States<N>,
    mut f: impl FnMut(&[f64; N], &[f64; N], &[f64; N]) -> R,
) {
    let mut k = 0;
    g.bench_function(id, |b| {
        // One black_box on the result: returning it to `iter`, which black-boxes it
        // again, would copy a by-value matrix through memory twice (+26 ns for the
        // Panda's 6×7 Jacobian), a cost no caller pays.
        b.iter(|| {
            k = (k + 1) % STATES;
            black_box(f(black_box(&s.q[k]), black_box(&s.qd[k]), black_box(&s.u[k])));
        })
    });
}

fn robot<const N: usize, R: Robot<N, Scalar = f64>>(c: &mut Criterion, name: &str, generated: R, model: Model) {
    let model = model.snapped(SNAP_TOLERANCE);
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
