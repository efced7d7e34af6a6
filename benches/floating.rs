//! The floating-base engine on the ANYmal C and the Unitree G1:
//! `cargo bench --bench floating`.

use articulate::runtime::floating::*;
use articulate::runtime::model::urdf::UrdfOptions;
use articulate::runtime::Model;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

/// A configuration (the base yawed and pitched, the joints spread) and two
/// velocity-sized vectors.
fn state(model: &Model) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (s, c) = 0.2f64.sin_cos();
    let base = [0.1, -0.2, 0.5, 0.0, s, 0.0, c];
    let joints = (0..model.dof()).map(|i| (0.3 + 0.7 * i as f64).sin());
    let q = base.into_iter().chain(joints).collect();
    let wave = |phase: f64| (0..nv(model)).map(|i| (0.5 * i as f64 + phase).sin()).collect();
    (q, wave(1.0), wave(2.0))
}

fn floating(c: &mut Criterion) {
    for (name, frame) in [("anymal_c", "LF_FOOT"), ("g1", "left_ankle_roll_link")] {
        let path = format!("{}/tests/data/{name}.urdf", env!("CARGO_MANIFEST_DIR"));
        let model = Model::from_urdf_file(path, &UrdfOptions::floating()).unwrap();
        let mut data = FloatingData::new(&model);
        let (q, v, a) = state(&model);
        let foot = model.frame_id(frame).unwrap();
        let mut group = c.benchmark_group(format!("floating/{name}"));
        group.bench_function("fk_all_frames", |b| {
            b.iter(|| forward_kinematics(&model, &mut data, black_box(&q)).unwrap()[foot])
        });
        group.bench_function("frame_jacobian", |b| {
            b.iter(|| frame_jacobian(&model, &mut data, black_box(&q), foot).unwrap()[(0, 6)])
        });
        group.bench_function("mass_matrix", |b| b.iter(|| crba(&model, &mut data, black_box(&q)).unwrap()[(0, 0)]));
        group.bench_function("rnea", |b| b.iter(|| rnea(&model, &mut data, black_box(&q), &v, &a).unwrap()[0]));
        group.bench_function("gravity", |b| b.iter(|| gravity(&model, &mut data, black_box(&q)).unwrap()[0]));
        group.bench_function("nonlinear_effects", |b| {
            b.iter(|| nonlinear_effects(&model, &mut data, black_box(&q), &v).unwrap()[0])
        });
        group.bench_function("aba", |b| b.iter(|| aba(&model, &mut data, black_box(&q), &v, &a).unwrap()[0]));
        group.bench_function("com_jacobian", |b| {
            b.iter(|| center_of_mass_jacobian(&model, &mut data, black_box(&q)).unwrap()[(0, 0)])
        });
        group.bench_function("centroidal_momentum_matrix", |b| {
            b.iter(|| centroidal_momentum_matrix(&model, &mut data, black_box(&q)).unwrap()[(0, 0)])
        });
        group.finish();
    }
}

criterion_group!(benches, floating);
criterion_main!(benches);
