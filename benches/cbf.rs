//! One control tick of the safety filters: the eight-robot barrier certificate
//! (16 variables, 28 pair rows, 32 bounds) mid-swap, the PUMA 560's exponential-CBF
//! torque filter (dynamics terms, 13 barriers, QP), and the exact Lie derivatives
//! of a unicycle's disc barrier. `cargo bench --bench cbf`.

use articulate::robots::Puma560;
use articulate::runtime::cbf::{ArmAcceleration, BarrierCertificate, DiscAhead, LieDerivatives, SafetyFilter};
use articulate::runtime::mobile::Unicycle;
use articulate::runtime::qp::Status;
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{SMatrix, SVector, Vector2, Vector3};
use std::hint::black_box;

/// Eight robots on a circle of radius `r`, the stacked nominal toward the antipodes.
fn team(r: f64) -> (SVector<f64, 16>, SVector<f64, 16>) {
    let positions = SVector::from_iterator((0..8).flat_map(|i| {
        let angle = std::f64::consts::TAU * i as f64 / 8.0;
        [r * angle.cos(), r * angle.sin()]
    }));
    (positions, -positions * 2.0)
}

fn cbf(c: &mut Criterion) {
    let mut certificate = BarrierCertificate::<f64, 16, 28>::new(0.3, 5.0, 0.5).unwrap();
    for (name, r) in [("team of 8, far apart", 1.5), ("team of 8, crowded", 0.45)] {
        let (positions, u_nom) = team(r);
        assert_eq!(certificate.filter(&positions, &u_nom).status, Status::Solved);
        c.bench_function(name, |b| b.iter(|| certificate.filter(black_box(&positions), black_box(&u_nom))));
    }

    let (q, qd) = ([-0.2, 1.0, -2.5, 0.5, 1.0, -0.5], [0.5, -0.3, 0.8, 1.0, -1.0, 0.4]);
    let infinity = SVector::<f64, 6>::repeat(f64::INFINITY);
    let mut filter = SafetyFilter::<f64, 6, 13>::new(SMatrix::identity(), -infinity, infinity, SVector::zeros());
    let centre = Vector3::new(0.55, -0.1, 0.4);
    c.bench_function("PUMA 560 exponential-CBF torque filter", |b| {
        b.iter(|| {
            let arm = ArmAcceleration::at(&Puma560, black_box(&q), black_box(&qd)).unwrap();
            filter.weight = arm.inverse_mass;
            let barriers: [_; 13] = core::array::from_fn(|i| match i {
                12 => arm.tip_outside_sphere(&centre, 0.15),
                i if i % 2 == 0 => arm.lower_limit(i / 2, -3.0),
                i => arm.upper_limit(i / 2, 3.0),
            });
            filter.filter(&arm.free_acceleration, &barriers.map(|b| b.barrier(8.0, 8.0))).unwrap()
        })
    });

    let disc = DiscAhead { centre: Vector2::new(-2.0, 0.1), radius: 0.6, ahead: 0.2 };
    let pose = Vector3::new(-3.0, 0.2, 0.3);
    c.bench_function("unicycle disc barrier, exact Lie derivatives", |b| {
        b.iter(|| LieDerivatives::<3, 2>::of(&Unicycle, &disc, black_box(&pose)).unwrap())
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_secs(1));
    targets = cbf
}
criterion_main!(benches);
