//! The safety filters' ticks allocate nothing (`tests/counting`): the team
//! barrier certificate, and the PUMA 560's exponential-CBF torque filter with
//! its dynamics terms.

use articulate::robots::Puma560;
use articulate::runtime::cbf::{ArmAcceleration, BarrierCertificate, SafetyFilter};
use articulate::runtime::qp::Status;
use nalgebra::{SMatrix, SVector, Vector3};
mod counting;
use counting::allocations;

#[test]
fn the_team_barrier_certificate_does_not_allocate() {
    // eight robots on a circle of radius 0.4, all heading for the centre: pairs active
    let positions = SVector::<f64, 16>::from_iterator((0..8).flat_map(|i| {
        let angle = std::f64::consts::TAU * i as f64 / 8.0;
        [0.4 * angle.cos(), 0.4 * angle.sin()]
    }));
    let mut certificate = BarrierCertificate::<f64, 16, 28>::new(0.3, 5.0, 0.5).unwrap();
    let mut statuses = [Status::InvalidInput; 2];
    let count = allocations(|| {
        let cold = certificate.filter(&positions, &-positions);
        let warm = certificate.filter(&positions, &-positions);
        statuses = [cold.status, warm.status];
    });
    assert_eq!(statuses, [Status::Solved; 2]);
    let u = certificate.filter(&positions, &-positions).u;
    assert!((u + positions).norm() > 1e-3, "the certificate changed nothing: no pair is active");
    assert_eq!(count, 0);
}

#[test]
fn the_arm_torque_filter_does_not_allocate() {
    let (q, qd) = ([-0.2, 1.0, -2.5, 0.5, 1.0, -0.5], [0.5, -0.3, 0.8, 1.0, -1.0, 0.4]);
    let infinity = SVector::<f64, 6>::repeat(f64::INFINITY);
    let mut filter = SafetyFilter::<f64, 6, 13>::new(SMatrix::identity(), -infinity, infinity, SVector::zeros());
    let mut status = Status::InvalidInput;
    let count = allocations(|| {
        let arm = ArmAcceleration::at(&Puma560, &q, &qd).unwrap();
        filter.weight = arm.inverse_mass;
        let barriers: [_; 13] = core::array::from_fn(|i| match i {
            12 => arm.tip_outside_sphere(&Vector3::new(0.55, -0.1, 0.4), 0.15),
            i if i % 2 == 0 => arm.lower_limit(i / 2, -3.0),
            i => arm.upper_limit(i / 2, 3.0),
        });
        status = filter.filter(&arm.free_acceleration, &barriers.map(|b| b.barrier(8.0, 8.0))).unwrap().status;
    });
    assert_eq!(status, Status::Solved);
    assert_eq!(count, 0);
}
