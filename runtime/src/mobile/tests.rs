//! Models, constraints, steering and flatness, checked by simulation.

use super::flatness::{
    unicycle_from_flat, BoundaryPose, Direction, ExtendedUnicycle, FlatPoint, FlatTracker, FlatTrajectory, OffsetPoint,
};
use super::steering::{from_chained, rotate_drive_rotate, to_chained, SinusoidalSteering};
use super::*;
use crate::affine::{rk4_step, ControlAffine};
use nalgebra::{Vector2, Vector3, Vector4};

/// Central-difference velocity of a sampled trajectory at sample `k`.
fn sampled_velocity<const N: usize>(states: &[SVector<f64, N>], k: usize, dt: f64) -> SVector<f64, N> {
    (states[k + 1] - states[k - 1]) / (2.0 * dt)
}

/// Simulates `system` under a smooth time-varying input and checks that the
/// trajectory's own velocity satisfies the constraints (no side slip).
fn check_no_slip<S, const NX: usize, const NC: usize>(
    system: &S,
    x0: SVector<f64, NX>,
    input: impl Fn(f64) -> Vector2<f64>,
) where
    S: ControlAffine<NX, 2> + Nonholonomic<NX, NC>,
{
    let dt = 1e-3;
    let input = |t: f64, _: &SVector<f64, NX>| input(t);
    let mut states = vec![x0];
    for k in 0..3000 {
        let x = states[k];
        assert!(system.constraint_residual(&x, &system.dynamics(&x, &input(0.0, &x))).norm() < 1e-15);
        states.push(rk4_step(system, k as f64 * dt, &x, dt, input));
    }
    for k in (1..3000).step_by(50) {
        let residual = system.constraint_residual(&states[k], &sampled_velocity(&states, k, dt));
        assert!(residual.norm() < 1e-6, "side slip {residual} at step {k}");
    }
    let travelled = (states[3000] - states[0]).fixed_rows::<2>(0).norm();
    assert!(travelled > 1.0, "the test must move: {travelled}");
}

#[test]
fn no_side_slip_along_simulated_motion() {
    let twist = |t: f64| Vector2::new(1.0 + 0.5 * t.sin(), 0.4 * (2.0 * t).cos());
    check_no_slip(&Unicycle, Vector3::new(0.3, -0.2, 0.5), twist);
    let robot = DiffDrive::new(0.1, 0.25).unwrap();
    check_no_slip(&robot, Vector3::new(0.0, 1.0, -2.0), |t| robot.wheel_speeds(&twist(t)));
    check_no_slip(&Bicycle::new(2.5, 0.6).unwrap(), Vector4::new(1.0, 0.0, 0.3, -0.2), twist);
}

#[test]
fn differential_drive_is_a_unicycle_in_wheel_speeds() {
    let robot = DiffDrive::new(0.05, 0.2).unwrap();
    let twist = Vector2::new(0.7, -1.3);
    let wheels = robot.wheel_speeds(&twist);
    assert!((robot.twist(&wheels) - twist).norm() < 1e-14);
    let x = Vector3::new(0.2, 0.1, 1.1);
    assert!((robot.dynamics(&x, &wheels) - Unicycle.dynamics(&x, &twist)).norm() < 1e-14);
    assert!(DiffDrive::new(0.0, 0.2).is_err());
    assert_eq!(
        DiffDrive::new(0.05, f64::NAN).unwrap_err().to_string(),
        "half axle is NaN: it must be finite and positive"
    );
}

#[test]
fn bicycle_steering_stops_at_its_limit() {
    let car = Bicycle::new(2.0, 0.5).unwrap();
    let mut x = Vector4::new(0.0, 0.0, 0.0, 0.45);
    for _ in 0..100 {
        x = car.step(&x, &Vector2::new(1.0, 1.0), 0.01).unwrap();
        assert!(x[3] <= 0.5);
    }
    assert_eq!(x[3], 0.5);
    // at the limit the car turns at tan(φ_max) / L; steering back in is allowed
    assert!((car.dynamics(&x, &Vector2::new(1.0, 0.0))[2] - 0.5f64.tan() / 2.0).abs() < 1e-15);
    let back = car.step(&x, &Vector2::new(1.0, -1.0), 0.01).unwrap();
    assert!((back[3] - 0.49).abs() < 1e-12);
    assert!(car.step(&Vector4::new(0.0, 0.0, 0.0, 0.6), &Vector2::zeros(), 0.01).is_err());
    assert!(Bicycle::new(2.0, 1.6).is_err());
    assert!(Bicycle::new(-1.0, 0.5).is_err());
}

/// Poses on a spiral with headings all around.
fn poses() -> impl Iterator<Item = Vector3<f64>> {
    (0..40).map(|k| {
        let r = 0.2 + 0.1 * k as f64;
        Vector3::new(r * (1.3 * k as f64).cos(), r * (1.3 * k as f64).sin(), 0.37 * k as f64 - 7.0)
    })
}

fn same_pose(a: &Vector3<f64>, b: &Vector3<f64>, tolerance: f64) -> bool {
    (a.xy() - b.xy()).norm() < tolerance && (a[2] - b[2]).sin().abs() < tolerance && (a[2] - b[2]).cos() > 0.0
}

#[test]
fn primitives_reach_any_pose() {
    let start = Vector3::new(0.5, -0.3, 2.0);
    for goal in poses() {
        let plan = rotate_drive_rotate(&start, &goal, 0.8, 1.5).unwrap();
        assert!(plan.segments.len() <= 3);
        let end = *plan.simulate(&Unicycle, &start, 0.01).unwrap().last().unwrap();
        assert!(same_pose(&end, &goal, 1e-12), "{end} vs {goal}");
    }
    assert!(rotate_drive_rotate(&start, &start, 0.0, 1.0).is_err());
}

#[test]
fn chained_form_is_a_change_of_coordinates() {
    for pose in poses() {
        assert!((from_chained(&to_chained(&pose)) - pose).norm() < 1e-12);
        // ż₃ = z₂ w₁ along the unicycle's motion with (v, ω) = (w₂ + z₃ w₁, w₁)
        let (w1, w2) = (0.7, -0.4);
        let z = to_chained(&pose);
        let zdot = nalgebra::Matrix3::from_fn(|i, j| {
            let mut dz = Vector3::zeros();
            dz[j] = 1e-6;
            (to_chained(&(pose + dz)) - to_chained(&(pose - dz)))[i] / 2e-6
        }) * Unicycle.dynamics(&pose, &Vector2::new(w2 + z[2] * w1, w1));
        assert!((zdot - Vector3::new(w1, w2, z[1] * w1)).norm() < 1e-8);
    }
}

/// Sinusoidal steering reaches the goal within 1e-11 (RK4, 2000 steps a phase; seen 1.9e-12).
#[test]
fn sinusoidal_steering_reaches_the_goal() {
    let start = Vector3::new(0.0, 0.0, 0.0);
    for goal in poses().step_by(4) {
        let plan = SinusoidalSteering::new(&start, &goal, 2.0, 6.0).unwrap();
        let end = *plan.simulate(2000).unwrap().last().unwrap();
        assert!(same_pose(&end, &goal, 1e-11), "{end} vs {goal}");
        assert!(same_pose(&plan.pose(plan.duration()), &goal, 1e-12));
    }
    assert!(SinusoidalSteering::new(&start, &start, 1.0, -1.0).is_err());
}

/// A step count past the cap, or a bad step or segment, is an `Err` before anything is allocated.
#[test]
fn simulations_refuse_huge_step_counts_and_bad_steps() {
    let start = Vector3::new(0.0, 0.0, 0.0);
    let plan = rotate_drive_rotate(&start, &Vector3::new(1.0, 2.0, 0.5), 0.5, 1.0).unwrap();
    for max_step in [1e-12, 5e-324, 0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(plan.simulate(&Unicycle, &start, max_step), Err(Error::Parameter { name: "max step", .. })));
    }
    // a million steps in all (a few more: each segment rounds up), within the cap
    let states = plan.simulate(&Unicycle, &start, plan.duration() / 1e6).unwrap().len();
    assert!((1_000_001..=1_000_005).contains(&states), "{states}");
    assert!(plan.simulate(&Unicycle, &Vector3::new(f64::NAN, 0.0, 0.0), 0.01).is_err());
    for duration in [f64::NAN, f64::INFINITY, -1.0] {
        let mut bad = plan.clone();
        bad.segments[0].duration = duration;
        assert!(matches!(
            bad.simulate(&Unicycle, &start, 0.01),
            Err(Error::Parameter { name: "segment duration", .. })
        ));
    }
    let sinusoids = SinusoidalSteering::new(&start, &Vector3::new(0.0, 1.0, 0.0), 1.0, 4.0).unwrap();
    for steps in [0, steering::MAX_STEPS / 2 + 1, usize::MAX] {
        assert!(matches!(sinusoids.simulate(steps), Err(Error::Parameter { name: "steps", .. })), "{steps}");
    }
    assert_eq!(sinusoids.simulate(3).unwrap().len(), 7);
}

/// A parallel park ends `offset` sideways, same heading and position along
/// it, within 2e-11 m and 1e-12 rad, the steering never beyond its limit.
#[test]
fn parallel_park_moves_sideways_within_the_steering_limit() {
    let car = Bicycle::new(2.7, 0.55).unwrap();
    let heading = 0.8;
    let start = Vector4::new(3.0, -1.0, heading, 0.0);
    for offset in [2.4, 0.5, -1.0, -3.5] {
        let park = car.parallel_park(offset, 1.5, 0.4).unwrap();
        let states = park.simulate(&car, &start, 1e-3).unwrap();
        let end = states[states.len() - 1];
        let left = Vector2::new(-heading.sin(), heading.cos());
        assert!((end.xy() - start.xy() - left * offset).norm() < 2e-11, "{offset}: {end}");
        assert!((end[2] - heading).abs() < 1e-12 && end[3].abs() < 1e-12);
        assert!(states.iter().all(|x| x[3].abs() <= car.max_steering() + 1e-12));
        assert!(states.iter().any(|x| x[3].abs() > car.max_steering() - 1e-9), "uses the full lock");
    }
    let too_far = 2.0 * car.min_turning_radius() + 0.1;
    assert!(matches!(car.parallel_park(too_far, 1.0, 0.4), Err(Error::Unreachable { .. })));
}

#[test]
fn flat_output_gives_state_and_inputs() {
    // on a circle of radius 2 at 0.5 rad/s, reversing: v = −1, ω = 0.5
    let t = 0.7f64;
    let flat = FlatPoint {
        position: Vector2::new(2.0 * (0.5 * t).cos(), 2.0 * (0.5 * t).sin()),
        velocity: Vector2::new(-(0.5 * t).sin(), (0.5 * t).cos()),
        acceleration: Vector2::new(-0.5 * (0.5 * t).cos(), -0.5 * (0.5 * t).sin()),
    };
    let r = unicycle_from_flat(&flat, Direction::Reverse).unwrap();
    assert!((r.speed + 1.0).abs() < 1e-15 && (r.turn_rate - 0.5).abs() < 1e-15 && r.acceleration.abs() < 1e-15);
    let velocity = Unicycle.dynamics(&r.pose, &Vector2::new(r.speed, r.turn_rate));
    assert!((velocity.xy() - flat.velocity).norm() < 1e-15);
    let stopped = FlatPoint { velocity: Vector2::zeros(), ..flat };
    assert!(matches!(unicycle_from_flat(&stopped, Direction::Forward), Err(Error::ZeroSpeed { .. })));
}

fn planned() -> FlatTrajectory {
    let start = BoundaryPose { pose: Vector3::new(0.0, 0.0, 0.3), speed: 0.8 };
    let goal = BoundaryPose { pose: Vector3::new(6.0, 1.0, -0.5), speed: 0.5 };
    let waypoints = [Vector2::new(2.0, 1.5), Vector2::new(4.0, -0.5)];
    FlatTrajectory::plan(&start, &waypoints, &goal, &[0.0, 3.0, 6.5, 10.0]).unwrap()
}

#[test]
fn planned_trajectory_meets_its_boundaries_and_is_c2() {
    let path = planned();
    let (first, last) = (path.reference(0.0).unwrap(), path.reference(10.0).unwrap());
    assert!((first.pose - Vector3::new(0.0, 0.0, 0.3)).norm() < 1e-14 && (first.speed - 0.8).abs() < 1e-14);
    assert!((last.pose - Vector3::new(6.0, 1.0, -0.5)).norm() < 1e-14 && (last.speed - 0.5).abs() < 1e-14);
    assert!((path.flat(3.0).unwrap().position - Vector2::new(2.0, 1.5)).norm() < 1e-14);
    for knot in [3.0, 6.5] {
        let (before, after) = (path.flat(knot - 1e-9).unwrap(), path.flat(knot + 1e-9).unwrap());
        assert!((before.velocity - after.velocity).norm() < 1e-7);
        assert!((before.acceleration - after.acceleration).norm() < 1e-7);
    }
    // heading and speed derivatives agree with ω and v̇
    for t in [0.5, 2.0, 5.0, 9.0] {
        let (r, ahead, behind) =
            (path.reference(t).unwrap(), path.reference(t + 1e-6).unwrap(), path.reference(t - 1e-6).unwrap());
        assert!(((ahead.pose[2] - behind.pose[2]) / 2e-6 - r.turn_rate).abs() < 1e-6);
        assert!(((ahead.speed - behind.speed) / 2e-6 - r.acceleration).abs() < 1e-6);
    }
    assert!(path.flat(10.5).is_err());
}

#[test]
fn planning_rejects_bad_requests() {
    let start = BoundaryPose { pose: Vector3::new(0.0, 0.0, 0.0), speed: 1.0 };
    let stop = BoundaryPose { pose: Vector3::new(3.0, 0.0, 0.0), speed: 0.0 };
    let back = BoundaryPose { pose: Vector3::new(-3.0, 0.0, 0.0), speed: -1.0 };
    let go = BoundaryPose { speed: 1.0, ..stop };
    assert!(FlatTrajectory::plan(&start, &[], &stop, &[0.0, 1.0]).is_err());
    assert!(FlatTrajectory::plan(&start, &[], &BoundaryPose { speed: -1.0, ..stop }, &[0.0, 1.0]).is_err());
    assert!(FlatTrajectory::plan(&start, &[], &go, &[0.0]).is_err());
    assert!(FlatTrajectory::plan(&start, &[], &go, &[1.0, 1.0]).is_err());
    let reverse = FlatTrajectory::plan(&BoundaryPose { speed: -1.0, ..start }, &[], &back, &[0.0, 3.0]).unwrap();
    assert_eq!(reverse.direction(), Direction::Reverse);
    let r = reverse.reference(2.0).unwrap();
    assert!(r.speed < 0.0 && (r.pose[2]).abs() < 1e-12, "reversing along −x keeps heading 0");
}

/// The flat feedforward alone drives the unicycle along the plan (no feedback).
#[test]
fn flat_feedforward_reproduces_the_plan() {
    let path = planned();
    let (steps, dt) = (10000, 1e-3);
    let mut x = path.reference(0.0).unwrap().pose;
    for k in 0..steps {
        let input = |t: f64, _: &Vector3<f64>| {
            let r = path.reference(t.min(10.0)).unwrap();
            Vector2::new(r.speed, r.turn_rate)
        };
        x = rk4_step(&Unicycle, k as f64 * dt, &x, dt, input);
    }
    assert!((x - path.reference(10.0).unwrap().pose).norm() < 1e-6, "{x}");
}

/// From 0.5 m and 0.3 rad off, 20 % slow, the tracking error (kp = 4, kd = 4:
/// a double pole at −2, envelope (1 + 2t) e^{−2t}) falls below 0.5 % of its
/// start in 4 s (seen: 1.2e-3 m) and below 1e-7 m by the end, 10 s (seen:
/// 1.7e-8 m). The feedback is continuous (evaluated at each RK4 stage).
#[test]
fn flat_tracking_error_decays_from_a_perturbed_start() {
    let path = planned();
    let tracker = FlatTracker::new(4.0, 4.0, 0.05).unwrap();
    let dt = 1e-3;
    let r0 = path.reference(0.0).unwrap();
    let mut x = Vector4::new(r0.pose[0] + 0.3, r0.pose[1] - 0.4, r0.pose[2] + 0.3, 0.8 * r0.speed);
    let error = |x: &Vector4<f64>, t: f64| (x.xy() - path.flat(t).unwrap().position).norm();
    let initial = error(&x, 0.0);
    let feedback = |t: f64, x: &Vector4<f64>| tracker.control(x, &path.flat(t.min(10.0)).unwrap()).unwrap();
    for k in 0..10000 {
        x = rk4_step(&ExtendedUnicycle, k as f64 * dt, &x, dt, feedback);
        if k + 1 == 4000 {
            assert!(error(&x, 4.0) < 0.005 * initial, "{} of {initial} at 4 s", error(&x, 4.0));
        }
    }
    assert!((initial - 0.5).abs() < 1e-12);
    assert!(error(&x, 10.0) < 1e-7, "{}", error(&x, 10.0));
    let stopped = Vector4::new(0.0, 0.0, 0.0, 0.0);
    assert!(matches!(tracker.control(&stopped, &path.flat(0.0).unwrap()), Err(Error::ZeroSpeed { .. })));
    assert!(FlatTracker::new(-1.0, 1.0, 0.1).is_err());
}

/// The offset point moves at the commanded velocity: after 5 s it is where
/// the integral of the command puts it, to 1e-9 m.
#[test]
fn offset_point_follows_the_commanded_velocity() {
    let point = OffsetPoint::new(0.3).unwrap();
    let command = |t: f64| Vector2::new(0.5 * t.cos(), 0.4 - 0.3 * (2.0 * t).sin());
    let integral = |t: f64| Vector2::new(0.5 * t.sin(), 0.4 * t + 0.15 * ((2.0 * t).cos() - 1.0));
    let start = Vector3::new(1.0, -1.0, 2.5);
    let mut x = start;
    let dt = 1e-3;
    for k in 0..5000 {
        x = rk4_step(&Unicycle, k as f64 * dt, &x, dt, |t, x| point.inputs(x, &command(t)));
    }
    let expected = point.position(&start) + integral(5.0);
    assert!((point.position(&x) - expected).norm() < 1e-9, "{}", point.position(&x) - expected);
    assert!(OffsetPoint::new(0.0).is_err());
}

/// The models and controllers run on `f32` too, agreeing with `f64`.
#[test]
fn single_precision() {
    let car = Bicycle::new(2.5, 0.6).unwrap();
    let (mut x32, mut x64) = (Vector4::<f32>::new(0.0, 0.0, 0.2, 0.1), Vector4::new(0.0, 0.0, 0.2, 0.1));
    for _ in 0..200 {
        x32 = car.step(&x32, &Vector2::new(1.0, 0.3), 0.01).unwrap();
        x64 = car.step(&x64, &Vector2::new(1.0, 0.3), 0.01).unwrap();
    }
    assert!((x32.cast::<f64>() - x64).norm() < 1e-4, "{}", x32.cast::<f64>() - x64);
    let flat = FlatPoint {
        position: Vector2::new(0.1f32, 0.0),
        velocity: Vector2::new(1.0, 0.0),
        acceleration: Vector2::zeros(),
    };
    let tracker = FlatTracker::new(4.0, 4.0, 0.05).unwrap();
    let u = tracker.control(&Vector4::new(0.0f32, 0.0, 0.0, 1.0), &flat).unwrap();
    assert_eq!(u, Vector2::new(0.4, 0.0));
}
