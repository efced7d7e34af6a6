//! The generic engine on the bundled robots: `cargo bench --bench engine`.

use articulate::runtime::algorithms::*;
use articulate::runtime::Model;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn state(model: &Model, phase: f64) -> Vec<f64> {
    (0..model.dof()).map(|i| (0.3 + 0.7 * i as f64 + phase).sin()).collect()
}

fn engine(c: &mut Criterion) {
    let robots = articulate::robots::models::all();
    for (name, model) in robots.iter().filter(|(n, _)| ["puma560", "ur5", "panda", "iiwa"].contains(n)) {
        let mut group = c.benchmark_group(*name);
        let mut data = model.data();
        let (q, qd, qdd) = (state(model, 0.0), state(model, 1.0), state(model, 2.0));
        let tip = model.tip;
        group.bench_function("fk_all_frames", |b| {
            b.iter(|| forward_kinematics(model, &mut data, black_box(&q)).unwrap()[tip])
        });
        group.bench_function("jacobian", |b| {
            b.iter(|| frame_jacobian(model, &mut data, black_box(&q), tip).unwrap()[(0, 0)])
        });
        group.bench_function("mass_matrix", |b| b.iter(|| crba(model, &mut data, black_box(&q)).unwrap()[(0, 0)]));
        group.bench_function("rnea", |b| b.iter(|| rnea(model, &mut data, black_box(&q), &qd, &qdd).unwrap()[0]));
        group.bench_function("gravity", |b| b.iter(|| gravity(model, &mut data, black_box(&q)).unwrap()[0]));
        group.bench_function("coriolis", |b| {
            b.iter(|| coriolis_matrix(model, &mut data, black_box(&q), &qd).unwrap()[(0, 0)])
        });
        group.bench_function("aba", |b| b.iter(|| aba(model, &mut data, black_box(&q), &qd, &qdd).unwrap()[0]));
        group.finish();
    }
}

criterion_group!(benches, engine);
criterion_main!(benches);
