//! The whole-body CLF-CBF QP of a mobile manipulator ([`WholeBodyReach`]):
//! its Jacobian, CLF and barriers against central differences, and the mobile
//! PUMA reaching a pose past a sphere and a disc with every barrier ≥ 0
//! (`reach/mod.rs`, drawn by `examples/mobile_reach.rs`).
//!
//! [`WholeBodyReach`]: articulate::runtime::mobile::WholeBodyReach

mod reach;

use articulate::runtime::affine::rk4_step;
use articulate::runtime::cbf::DiscAhead;
use articulate::runtime::ik::task::pose_error;
use articulate::runtime::mobile::{Sphere, Unicycle};
use articulate::runtime::rotation::log_map;
use nalgebra::{Rotation3, SVector, Vector3, Vector6};
use reach::*;

/// Along `u` from `(pose, q)`, the central differences (step 1e-6 s) of the tip's
/// pose, `V`, the sphere's and the disc's `h` against `J u`, `L_g V u`, `L_g h u`:
/// the error of each.
fn derivatives(pose: Vector3<f64>, q: [f64; 6], u: SVector<f64, 8>) -> [f64; 4] {
    let robot = robot();
    let at = |t: f64| {
        let pose = rk4_step(&Unicycle, 0.0, &pose, t, |_, _| u.fixed_rows::<2>(0).into_owned());
        (pose, core::array::from_fn::<f64, 6, _>(|k| q[k] + u[k + 2] * t))
    };
    let eps = 1e-6;
    let ((p1, q1), (p0, q0)) = (at(eps), at(-eps));
    let (x1, x0) = (robot.pose(&p1, &q1), robot.pose(&p0, &q0));
    let angular = log_map(&Rotation3::from_matrix_unchecked(x1.rot * x0.rot.transpose())) / (2.0 * eps);
    let linear = (x1.trans - x0.trans) / (2.0 * eps);
    let twist = Vector6::new(linear.x, linear.y, linear.z, angular.x, angular.y, angular.z);
    let rate = |f: &dyn Fn(&Vector3<f64>, &[f64; 6]) -> f64| (f(&p1, &q1) - f(&p0, &q0)) / (2.0 * eps);
    let clf = robot.pose_clf(&pose, &q, &target(), WEIGHT);
    let v_dot = rate(&|p, q| robot.pose_clf(p, q, &target(), WEIGHT).v);
    let h_dot = rate(&|p, q| robot.tip_barrier(p, q, &SPHERE, 1.0).0);
    let d_dot = rate(&|p, _| DISC.barrier::<8>(p, 1.0).0);
    [
        (robot.pose_jacobian(&pose, &q) * u - twist).amax(),
        (clf.lg_v.dot(&u) - v_dot).abs(),
        (robot.tip_barrier(&pose, &q, &SPHERE, 1.0).1.lg_h.dot(&u) - h_dot).abs(),
        (DISC.barrier::<8>(&pose, 1.0).1.lg_h.dot(&u) - d_dot).abs(),
    ]
}

#[test]
fn the_jacobian_the_clf_and_the_barriers_are_the_derivatives() {
    let u = SVector::<f64, 8>::from_column_slice(&[0.4, -0.6, 0.3, -0.2, 0.5, 0.1, -0.3, 0.7]);
    let r = run(SPHERE, DISC, 500);
    let states = [
        (Vector3::new(0.3, -0.2, 0.9), [0.2, 0.5, -1.5, 0.3, 0.7, -0.4]),
        (Vector3::zeros(), START_Q),
        (r.poses[500], r.joints[500]),
    ];
    let worst = states
        .iter()
        .map(|(p, q)| derivatives(*p, *q, u))
        .fold([0.0f64; 4], |w, e| core::array::from_fn(|i| w[i].max(e[i])));
    println!(
        "against central differences: J u {:.1e}, L_g V u {:.1e}, sphere {:.1e}, disc {:.1e}",
        worst[0], worst[1], worst[2], worst[3]
    );
    assert!(worst.iter().all(|e| *e < 1.2e-9), "{worst:?}");
}

#[test]
fn the_mobile_puma_reaches_past_the_sphere_and_the_disc() {
    let robot = robot();
    let none = far(SPHERE, DISC);
    // the smallest h of the real sphere and disc (the axle's clearance ‖(x, y) − o‖² − r²) along a run
    let clearances = |r: &Run| {
        let states = r.poses.iter().zip(&r.joints);
        let sphere = states.map(|(p, q)| (robot.tip(p, q) - SPHERE.centre).norm_squared() - SPHERE.radius.powi(2));
        let disc = r.poses.iter().map(|p| DISC.clearance(p));
        (sphere.fold(f64::INFINITY, f64::min), disc.fold(f64::INFINITY, f64::min))
    };
    // each barrier alone lets the other obstacle be hit
    let unguarded = [(none.0, none.1), (SPHERE, none.1), (none.0, DISC)].map(|(s, d)| clearances(&run(s, d, 3000)));
    println!(
        "without barriers: sphere {:.3} m², disc {:.3} m²; sphere only: disc {:.3}; disc only: sphere {:.3}",
        unguarded[0].0, unguarded[0].1, unguarded[1].1, unguarded[2].0
    );
    assert!((-0.093..-0.0103).contains(&unguarded[0].0) && (-0.24..-0.026).contains(&unguarded[0].1), "{unguarded:?}");
    assert!((-0.30..-0.033).contains(&unguarded[1].1) && (-0.087..-0.0097).contains(&unguarded[2].0), "{unguarded:?}");

    let r = run(SPHERE, DISC, 3000);
    let mut min = [f64::INFINITY; ROWS];
    for tick in &r.ticks {
        for (m, v) in min.iter_mut().zip(tick.values) {
            *m = m.min(v);
        }
    }
    let joints = min[3..].iter().copied().fold(f64::INFINITY, f64::min);
    let (sphere, disc) = clearances(&r);
    let e = pose_error(&target(), &robot.pose(r.poses.last().unwrap(), r.joints.last().unwrap()));
    let (position, orientation) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
    let slack = r.ticks.iter().map(|t| t.input.slack).fold(0.0f64, f64::max);
    let jump = |r: &Run| r.ticks.windows(2).map(|w| (w[1].input.u - w[0].input.u).amax()).fold(0.0f64, f64::max);
    // the same with p = 10⁴: the QP turns bang-bang and chatters
    let mut stiff = controller(SPHERE, DISC, 2.0).unwrap();
    stiff.qp.slack_penalty = 1e4;
    let chattering = simulate(stiff, 3000);
    println!(
        "with every barrier: min h sphere {:.3} m², disc {:.4} m² (axle clearance {disc:.3} m²), joints {joints:.3} rad; \
         after 30 s the tip is {position:.1e} m, {orientation:.1e} rad from the target; largest slack {slack:.2}; \
         largest input change in a tick {:.3} (p = 10⁴: {:.3})",
        min[1],
        min[2],
        jump(&r),
        jump(&chattering)
    );
    assert!(min[1..].iter().all(|h| *h >= 0.0) && sphere >= 0.0 && disc >= 0.0, "a barrier went negative: {min:?}");
    assert!((0.0048..0.043).contains(&min[1]) && (0.0042..0.038).contains(&min[2]), "{min:?}");
    assert!((0.234..2.1).contains(&joints), "{min:?}");
    assert!(position < 4e-7 && orientation < 1.3e-6, "{position:e} m, {orientation:e} rad from the target");
    assert!(
        jump(&r) < 0.2 && jump(&chattering) > 1.0,
        "input changes {} and {} (p = 10⁴)",
        jump(&r),
        jump(&chattering)
    );
}

#[test]
fn parameters_that_are_not_finite_and_positive_are_errors() {
    let message =
        |sphere: Sphere, disc: DiscAhead, gamma: f64| controller(sphere, disc, gamma).unwrap_err().to_string();
    assert!(controller(SPHERE, DISC, 2.0).is_ok());
    assert_eq!(message(SPHERE, DISC, -1.0), "gamma must be finite and positive");
    assert_eq!(message(SPHERE, DISC, f64::NAN), "gamma must be finite and positive");
    assert_eq!(message(Sphere { radius: 0.0, ..SPHERE }, DISC, 2.0), "sphere radius must be finite and positive");
    assert_eq!(message(SPHERE, DiscAhead { ahead: 0.0, ..DISC }, 2.0), "disc look-ahead must be finite and positive");
    let mut limits = puma_limits();
    limits[2].swap(0, 1);
    let swapped = controller_within(limits, SPHERE, DISC, 2.0).unwrap_err().to_string();
    assert_eq!(swapped, "joint range upper − lower must be finite and positive");
}
