//! Exponential CBFs (relative degree two) on the torque-controlled PUMA 560:
//! twelve joint-limit barriers and a sphere the tip must stay out of, filtering
//! a Cartesian PD toward a target on the far side of the sphere.

use articulate::robots::{models, Puma560};
use articulate::runtime::cbf::{ArmAcceleration, SafetyFilter, SecondOrderBarrier};
use articulate::runtime::qp::Status;
use articulate::runtime::Robot;
use nalgebra::{SMatrix, SVector, Vector3};

type Joints = SVector<f64, 6>;

const START: [f64; 6] = [-0.8, 0.7, -2.0, 0.0, 0.5, 0.0];
/// The tip at `q = (0.8, 0.7, −2, 0, 0.5, 0)`, across the sphere from the start.
const TARGET: Vector3<f64> = Vector3::new(0.6314, 0.4347, 0.3741);
const CENTRE: Vector3<f64> = Vector3::new(0.55, -0.1, 0.4);
const RADIUS: f64 = 0.15;
/// The class-K gains of `ψ₁ = ḣ + α₁ h` and `ψ̇₁ + α₂ ψ₁ ≥ 0`.
const ALPHA: (f64, f64) = (8.0, 8.0);

/// The model's joint limits `(q_min, q_max)`.
fn joint_limits() -> [(f64, f64); 6] {
    let model = models::puma560();
    core::array::from_fn(|k| {
        let limits = model.joints[k].limits.expect("the PUMA's joints have limits");
        (limits.lower, limits.upper)
    })
}

/// Lower and upper limit of every joint, then the sphere.
fn barriers(arm: &ArmAcceleration<6>, limits: &[(f64, f64); 6]) -> [SecondOrderBarrier<6>; 13] {
    core::array::from_fn(|i| match i {
        12 => arm.tip_outside_sphere(&CENTRE, RADIUS),
        i if i % 2 == 0 => arm.lower_limit(i / 2, limits[i / 2].0),
        i => arm.upper_limit(i / 2, limits[i / 2].1),
    })
}

#[test]
fn the_second_derivative_is_the_simulated_one() {
    let (q, qd) = (Joints::from(START), Joints::new(0.3, -0.4, 0.5, 1.0, -0.7, 0.2));
    let tau = Joints::new(5.0, 30.0, 10.0, -0.5, 0.3, 0.1);
    let h_dot = |q: Joints, qd: Joints| {
        let arm = ArmAcceleration::at(&Puma560, &q.into(), &qd.into()).unwrap();
        (arm.tip_outside_sphere(&CENTRE, RADIUS).h_dot, arm.upper_limit(2, 0.5).h_dot)
    };
    let qdd = Puma560.forward_dynamics(&q.into(), &qd.into(), &tau.into());
    let eps = 1e-5;
    let (ahead, behind) = (
        h_dot(q + qd * eps + qdd * (eps * eps / 2.0), qd + qdd * eps),
        h_dot(q - qd * eps + qdd * (eps * eps / 2.0), qd - qdd * eps),
    );
    let arm = ArmAcceleration::at(&Puma560, &q.into(), &qd.into()).unwrap();
    let (sphere, limit) = (arm.tip_outside_sphere(&CENTRE, RADIUS), arm.upper_limit(2, 0.5));
    let h_ddot = |b: &SecondOrderBarrier<6>| b.drift + b.gain.dot(&tau);
    let sphere_difference = (ahead.0 - behind.0) / (2.0 * eps);
    assert!((h_ddot(&sphere) - sphere_difference).abs() < 1e-6, "{} vs {sphere_difference}", h_ddot(&sphere));
    assert!((h_ddot(&limit) + qdd[2]).abs() < 1e-12 && ((ahead.1 - behind.1) / (2.0 * eps) + qdd[2]).abs() < 1e-6);
}

/// The barriers the filter enforces.
#[derive(Clone, Copy, PartialEq)]
enum Enforced {
    Nothing,
    Sphere,
    Everything,
}

/// Runs the closed loop for 4 s from rest at `START`, the nominal torques
/// through the filter with the `enforced` barriers; the smallest value of each
/// barrier and the final tip.
fn simulate(enforced: Enforced) -> ([f64; 13], Vector3<f64>) {
    let limits = joint_limits();
    let infinity = Joints::repeat(f64::INFINITY);
    let mut filter = SafetyFilter::<f64, 6, 13>::new(SMatrix::identity(), -infinity, infinity, Joints::zeros());
    let (mut q, mut qd) = (START, [0.0; 6]);
    let (kp, kd, damping, dt) = (400.0, 50.0, 2.0, 1e-3);
    let mut min_h = [f64::INFINITY; 13];
    for k in 0..4000 {
        let arm = ArmAcceleration::at(&Puma560, &q, &qd).unwrap();
        let barriers = barriers(&arm, &limits);
        for (min, b) in min_h.iter_mut().zip(&barriers) {
            *min = min.min(b.h);
        }
        // gravity compensation, a Cartesian PD on the tip, and joint damping through
        // the inertia (`−c M q̇`, a decay rate `c` on every joint however light)
        let force = (TARGET - arm.tip) * kp - arm.tip_velocity() * kd;
        let joint_damping = Puma560.mass_matrix(&q) * Joints::from(qd) * damping;
        let mut tau = Puma560.gravity(&q) + arm.jacobian.tr_mul(&force) - joint_damping;
        if enforced != Enforced::Nothing {
            // the input metric M⁻¹: the torque nearest the nominal in acceleration (Gauss)
            filter.weight = arm.inverse_mass;
            let constraints = barriers.map(|b| b.barrier(ALPHA.0, ALPHA.1));
            let first = if enforced == Enforced::Sphere { 12 } else { 0 };
            let safe = filter.filter(&tau, &constraints[first..]).unwrap();
            assert_eq!(safe.status, Status::Solved, "step {k}");
            tau = safe.u;
        }
        // semi-implicit Euler
        let qdd = Puma560.forward_dynamics(&q, &qd, &tau.into());
        qd = (Joints::from(qd) + qdd * dt).into();
        q = (Joints::from(q) + Joints::from(qd) * dt).into();
    }
    (min_h, Puma560.fk(&q).trans)
}

#[test]
fn the_puma_reaches_round_the_sphere_within_its_limits() {
    // the nominal alone enters the sphere and leaves the joint range; the sphere's
    // barrier alone keeps the tip out but not the joints in
    let (unfiltered, _) = simulate(Enforced::Nothing);
    assert!(
        (-0.022..-0.02).contains(&unfiltered[12]),
        "the nominal controller alone enters the sphere: {}",
        unfiltered[12]
    );
    let (sphere_only, _) = simulate(Enforced::Sphere);
    assert!(sphere_only[12] >= 0.0 && sphere_only[..12].iter().any(|&h| h < 0.0), "{sphere_only:?}");
    let (min_h, tip) = simulate(Enforced::Everything);
    let (error, clearance) = ((tip - TARGET).norm(), (tip - CENTRE).norm() - RADIUS);
    eprintln!("minimum joint-limit margins (rad) {:.4?}", &min_h[..12]);
    eprintln!(
        "minimum sphere h {:.2e} m² (unfiltered {:.2e}, sphere alone {:.2e}); final tip error {error:.2e} m, \
         clearance {clearance:.3} m",
        min_h[12], unfiltered[12], sphere_only[12]
    );
    assert!(min_h.iter().all(|&h| h >= 0.0), "a barrier went negative: {min_h:?}");
    // joint 4's upper and joint 5's lower limit are reached, the sphere kept at a distance
    assert!(min_h[7] < 1e-4 && min_h[8] < 1e-4 && (0.025..0.027).contains(&min_h[12]), "{min_h:?}");
    assert!(error < 2.3e-3, "the tip ends {error} m from the target");
}
