//! Mobile robots: the Lie algebra rank test, one RK4 step, the flat tracker:
//! `cargo bench --bench mobile`.

use articulate::runtime::affine::lie::{lie_algebra_rank, Bracket, Generators};
use articulate::runtime::affine::rk4_step;
use articulate::runtime::mobile::flatness::{BoundaryPose, ExtendedUnicycle, FlatTracker, FlatTrajectory};
use articulate::runtime::mobile::{Bicycle, Unicycle};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Vector2, Vector3, Vector4};
use std::hint::black_box;

fn mobile(c: &mut Criterion) {
    let mut group = c.benchmark_group("mobile");
    let car = Bicycle::new(2.7, 0.55).unwrap();
    let x = Vector4::new(1.0, -0.5, 0.3, 0.2);
    let word = Bracket::lie(Bracket::Input(0), Bracket::lie(Bracket::Input(0), Bracket::Input(1)));
    group.bench_function("bicycle_bracket_g1_g1_g2", |b| b.iter(|| word.evaluate(&car, black_box(&x)).unwrap()));
    group.bench_function("bicycle_lie_rank", |b| {
        b.iter(|| lie_algebra_rank(&car, black_box(&x), Generators::Inputs, 3).unwrap().rank)
    });
    let pose = Vector3::new(0.2, 0.1, 0.7);
    group.bench_function("unicycle_rk4_step", |b| {
        b.iter(|| rk4_step(&Unicycle, 0.0, black_box(&pose), 1e-3, |_, _| Vector2::new(1.0, 0.5)))
    });
    let start = BoundaryPose { pose: Vector3::new(0.0, 0.0, 0.3), speed: 0.8 };
    let goal = BoundaryPose { pose: Vector3::new(6.0, 1.0, -0.5), speed: 0.5 };
    let path = FlatTrajectory::plan(&start, &[Vector2::new(2.0, 1.5)], &goal, &[0.0, 5.0, 10.0]).unwrap();
    let tracker = FlatTracker::new(4.0, 4.0, 0.05).unwrap();
    let state = Vector4::new(0.1, -0.1, 0.3, 0.7);
    group.bench_function("flat_reference_and_control", |b| {
        b.iter(|| tracker.control(black_box(&state), &path.flat(black_box(3.3)).unwrap()).unwrap())
    });
    group.bench_function("extended_unicycle_tracking_rk4_step", |b| {
        b.iter(|| {
            let feedback = |t: f64, x: &Vector4<f64>| tracker.control(x, &path.flat(t).unwrap()).unwrap();
            rk4_step(&ExtendedUnicycle, 3.3, black_box(&state), 1e-3, feedback)
        })
    });
    group.finish();
}

criterion_group!(benches, mobile);
criterion_main!(benches);
