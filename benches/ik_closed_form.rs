//! Closed-form IK of the PUMA 560 and of the UR5, all solutions per call (8 for
//! the PUMA, up to 8 for the UR5), and the PUMA's manipulability:
//! `cargo bench --bench ik_closed_form`.
//!
//! Each call takes the next of 512 targets: the tip poses of random joint
//! positions within the limits.

use articulate::robots::{descriptions, models, Puma560, Ur5};
use articulate::runtime::ik::closed_form::{SphericalWristIk, UrIk};
use articulate::runtime::manipulability::{smallest_singular_value, Block};
use articulate::runtime::model::dh::parse_toml;
use articulate::runtime::Robot;
use criterion::{criterion_group, criterion_main, Criterion};
use proptest::prelude::RngExt;
use proptest::test_runner::{RngAlgorithm, TestRng};
use std::hint::black_box;

const TARGETS: usize = 512;

fn closed_form_ik(c: &mut Criterion) {
    let table = parse_toml(descriptions::PUMA560_TOML).unwrap();
    let ik = SphericalWristIk::from_dh(&table).unwrap();
    let mut rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[5; 32]);
    let qs: Vec<[f64; 6]> = (0..TARGETS)
        .map(|_| {
            core::array::from_fn(|i| {
                let [lower, upper] = table.joints[i].qlim.unwrap();
                rng.random_range(lower..upper)
            })
        })
        .collect();
    let targets: Vec<_> = qs.iter().map(|q| Puma560.fk(q).to_isometry()).collect();
    let mut g = c.benchmark_group("puma560");
    let mut k = 0;
    g.bench_function("closed_form_ik_all_solutions", |b| {
        b.iter(|| {
            k = (k + 1) % TARGETS;
            black_box(ik.solve(black_box(&targets[k])).unwrap().len())
        })
    });
    g.bench_function("smallest_singular_value", |b| {
        b.iter(|| {
            k = (k + 1) % TARGETS;
            black_box(smallest_singular_value(&Puma560, black_box(&qs[k]), Block::Full))
        })
    });
    g.finish();

    let ik = UrIk::from_model(&models::compiled::ur5()).unwrap();
    let targets: Vec<_> =
        (0..TARGETS).map(|_| Ur5.fk(&Ur5::JOINT_LIMITS.map(|[l, u]| rng.random_range(l..u))).to_isometry()).collect();
    let mut g = c.benchmark_group("ur5");
    g.bench_function("closed_form_ik_all_solutions", |b| {
        b.iter(|| {
            k = (k + 1) % TARGETS;
            black_box(ik.solve(black_box(&targets[k])).unwrap().len())
        })
    });
    g.finish();
}

criterion_group!(benches, closed_form_ik);
criterion_main!(benches);
