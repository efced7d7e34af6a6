//! Both stabilisers from 100 seeded poses, their Lyapunov functions along the
//! way, the differential drive, and where each law is (dis)continuous.

use super::*;
use crate::affine::{rk4_step, ControlAffine};
use crate::ik::random::Xorshift64;
use crate::mobile::Unicycle;
use core::f64::consts::PI;

const GOAL: Vector3<f64> = Vector3::new(1.0, -0.5, 0.7);

/// 100 poses within 2 m of the goal (uniform over the disc), any heading.
fn starts() -> impl Iterator<Item = Vector3<f64>> {
    let mut random = Xorshift64::new(12);
    (0..100).map(move |_| {
        let (radius, bearing) = (2.0 * random.uniform().sqrt(), random.range(-PI, PI));
        Vector3::new(GOAL.x + radius * bearing.cos(), GOAL.y + radius * bearing.sin(), random.range(-PI, PI))
    })
}

/// The RK4 closed loop of `system` under `input` from `start` for `steps` steps of `dt`;
/// the end pose and the largest rise of `lyapunov` over one step.
fn simulate<S: ControlAffine<3, 2>>(
    system: &S,
    input: impl Fn(f64, &Vector3<f64>) -> Vector2<f64>,
    lyapunov: impl Fn(&Vector3<f64>) -> f64,
    start: Vector3<f64>,
    (dt, steps): (f64, usize),
) -> (Vector3<f64>, f64) {
    let (mut pose, mut rise) = (start, f64::NEG_INFINITY);
    for k in 0..steps {
        let next = rk4_step(system, k as f64 * dt, &pose, dt, &input);
        rise = rise.max(lyapunov(&next) - lyapunov(&pose));
        pose = next;
    }
    (pose, rise)
}

/// Position error and wrapped heading error from the goal.
fn errors(pose: &Vector3<f64>) -> (f64, f64) {
    ((pose.xy() - GOAL.xy()).norm(), wrap(pose[2] - GOAL[2]).abs())
}

#[test]
fn polar_stabilises_every_start() {
    let law = Polar::new(GOAL, PolarGains::default()).unwrap();
    let (mut position, mut heading, mut rise) = (0.0f64, 0.0f64, f64::NEG_INFINITY);
    for start in starts() {
        let input = |t, x: &Vector3<f64>| law.twist(t, x);
        let (end, r) = simulate(&Unicycle, input, |x| law.lyapunov(x), start, (0.01, 3000));
        let (p, h) = errors(&end);
        (position, heading, rise) = (position.max(p), heading.max(h), rise.max(r));
    }
    eprintln!("polar after 30 s: position {position:.2e} m, heading {heading:.2e} rad, largest rise of V {rise:.2e}");
    // seen: 1.00e-9 m (the arrival radius: stopped there, turned on the spot), 1.1e-14 rad;
    // V rises only on arrival, where α jumps as β is set to 0 (seen 1.6e-10; elsewhere below 1e-12 a step)
    assert!(position <= 1e-9 && heading < 1e-13, "{position} {heading}");
    assert!(rise < 2e-9, "V rose by {rise}");
}

#[test]
fn time_varying_stabilises_every_start() {
    let law = TimeVarying::new(GOAL, TimeVaryingGains::default()).unwrap();
    let mut worst = [(0.0f64, 0.0f64); 2];
    let mut rise = f64::NEG_INFINITY;
    for start in starts() {
        // a heading within π of the goal's, the law not wrapping it
        let start = Vector3::new(start.x, start.y, GOAL[2] + wrap(start[2] - GOAL[2]));
        let input = |t, x: &Vector3<f64>| law.twist(t, x);
        for (i, seconds) in [60.0, 240.0].into_iter().enumerate() {
            let (end, r) = simulate(&Unicycle, input, |x| law.lyapunov(x), start, (0.02, (seconds / 0.02) as usize));
            let (p, h) = errors(&end);
            worst[i] = (worst[i].0.max(p), worst[i].1.max(h));
            rise = rise.max(r);
        }
    }
    let [(p60, h60), (p240, h240)] = worst;
    eprintln!(
        "time-varying: position {p60:.2e} m, heading {h60:.2e} rad after 60 s; {p240:.2e} m, {h240:.2e} rad after \
         240 s; largest rise of W {rise:.2e}"
    );
    // seen: 6.5e-2 m, 8.4e-2 rad after 60 s, 3.2e-2 m, 4.0e-2 rad after 240 s: a smooth law's
    // polynomial convergence, halved by four times the time (t^{−1/2}); W's rise is rounding (1.5e-21)
    assert!(p60 < 0.65 && h60 < 0.84 && p240 < 0.33 && h240 < 0.4, "{worst:?}");
    assert!(p240 < 0.6 * p60 && h240 < 0.6 * h60, "{worst:?}");
    assert!(rise < 2e-20, "W rose by {rise}");
}

#[test]
fn the_differential_drive_follows_the_unicycle() {
    let drive = DiffDrive::new(0.05, 0.2).unwrap();
    let polar = Polar::new(GOAL, PolarGains::default()).unwrap();
    let varying = TimeVarying::new(GOAL, TimeVaryingGains::default()).unwrap();
    for start in starts().take(5) {
        let wheels = |t, x: &Vector3<f64>| polar.wheel_speeds(&drive, t, x);
        let unicycle = simulate(&Unicycle, |t, x| polar.twist(t, x), |_| 0.0, start, (0.01, 500)).0;
        let diff = simulate(&drive, wheels, |_| 0.0, start, (0.01, 500)).0;
        assert!((unicycle - diff).norm() < 1e-12, "{unicycle} vs {diff}");
        let wheels = |t, x: &Vector3<f64>| varying.wheel_speeds(&drive, t, x);
        let unicycle = simulate(&Unicycle, |t, x| varying.twist(t, x), |_| 0.0, start, (0.01, 500)).0;
        let diff = simulate(&drive, wheels, |_| 0.0, start, (0.01, 500)).0;
        assert!((unicycle - diff).norm() < 1e-12, "{unicycle} vs {diff}");
    }
}

/// A pose `(dx, dy)` from the goal in its frame, heading `φ` from the goal's.
fn beside(dx: f64, dy: f64, phi: f64) -> Vector3<f64> {
    let (s, c) = GOAL[2].sin_cos();
    Vector3::new(GOAL.x + c * dx - s * dy, GOAL.y + s * dx + c * dy, GOAL[2] + phi)
}

#[test]
fn the_polar_law_at_its_special_points() {
    let gains = PolarGains::default();
    let law = Polar::new(GOAL, gains).unwrap();
    assert_eq!(law.twist(0.0, &GOAL), Vector2::zeros());
    // behind the goal facing it: α = β = 0 exactly, straight ahead
    let u = law.twist(0.0, &beside(-1.0, 0.0, 0.0));
    assert!((u - Vector2::new(1.0, 0.0)).norm() < 1e-15, "{u}");
    assert_eq!(law.coordinates(&beside(-1.0, 0.0, 0.0))[1], 0.0);
    // on the goal's position with another heading: turn on the spot, β = 0, α = −φ
    let u = law.twist(0.0, &beside(0.0, 0.0, 0.3));
    let turn = -gains.k_alpha * 0.3 - gains.k_rho * 0.3f64.sin() * 0.3f64.cos();
    assert!(u[0] == 0.0 && (u[1] - turn).abs() < 1e-15, "{u}");
    assert_eq!(law.twist(0.0f32, &GOAL.map(|v| v as f32)), Vector2::zeros());
    let u32 = law.twist(0.0f32, &beside(0.3, -0.8, 2.0).map(|v| v as f32));
    assert!((u32.map(f64::from) - law.twist(0.0, &beside(0.3, -0.8, 2.0))).norm() < 1e-5);
}

/// The largest change of `u` between poses `delta` apart around `pose` (6 directions, 4 times).
fn jump(input: impl Fn(f64, &Vector3<f64>) -> Vector2<f64>, pose: Vector3<f64>, delta: f64) -> f64 {
    let mut largest = 0.0f64;
    for t in [0.0, 0.7, 2.1, 4.0] {
        for axis in 0..3 {
            let step = Vector3::ith(axis, delta / 2.0);
            largest = largest.max((input(t, &(pose + step)) - input(t, &(pose - step))).norm());
        }
    }
    largest
}

#[test]
fn the_time_varying_law_is_continuous_and_the_polar_one_is_not() {
    let polar = Polar::new(GOAL, PolarGains { arrival: 0.0, ..PolarGains::default() }).unwrap();
    let varying = TimeVarying::new(GOAL, TimeVaryingGains::default()).unwrap();
    let (p, v) = (|t, x: &Vector3<f64>| polar.twist(t, x), |t, x: &Vector3<f64>| varying.twist(t, x));
    // the goal, the half-line ahead of it (β = ±π), facing away from it (α = ±π)
    let seams = [GOAL, beside(1.0, 0.0, 0.5), beside(-1.0, 0.3, (-0.3f64).atan2(1.0) + PI)];
    for pose in seams {
        let (polar_jump, varying_jump) = (jump(p, pose, 1e-9), jump(v, pose, 1e-9));
        eprintln!(
            "at {:?}: the polar law jumps by {polar_jump:.3}, the time-varying one by {varying_jump:.1e}",
            pose.as_slice()
        );
        assert!(polar_jump > 1.0 && varying_jump < 1e-7, "{polar_jump} {varying_jump}");
    }
    // at the goal the polar ω depends on the direction of approach: k_α π/2 apart
    let (ahead, aside) = (polar.twist(0.0, &beside(-1e-12, 0.0, 0.0)), polar.twist(0.0, &beside(0.0, 1e-12, 0.0)));
    assert!((ahead[1] - aside[1]).abs() >= PolarGains::default().k_alpha * PI / 2.0 - 1e-9, "{ahead} {aside}");
    // the time-varying law vanishes at the goal at every time, and is smooth around any pose
    for pose in starts().take(20) {
        assert!(jump(v, pose, 1e-7) < 1e-5);
    }
    assert!((0..50).all(|k| varying.twist(k as f64 * 0.37, &GOAL) == Vector2::zeros()));
}

#[test]
fn gains_are_checked() {
    let bad = PolarGains { k_alpha: 0.0, ..PolarGains::default() };
    assert_eq!(Polar::new(GOAL, bad).unwrap_err().to_string(), "k_alpha is 0: it must be finite and positive");
    assert!(Polar::new(GOAL, PolarGains { arrival: -1.0, ..PolarGains::default() }).is_err());
    assert!(Polar::new(GOAL, PolarGains { k_theta: f64::NAN, ..PolarGains::default() }).is_err());
    assert!(Polar::new(Vector3::new(f64::INFINITY, 0.0, 0.0), PolarGains::default()).is_err());
    let bad = TimeVaryingGains { frequency: -1.0, ..TimeVaryingGains::default() };
    assert_eq!(TimeVarying::new(GOAL, bad).unwrap_err().to_string(), "frequency is -1: it must be finite and positive");
    assert!(TimeVarying::new(Vector3::new(0.0, f64::NAN, 0.0), TimeVaryingGains::default()).is_err());
    let law = Polar::new(GOAL, PolarGains::default()).unwrap();
    assert_eq!((law.goal(), law.gains()), (GOAL, PolarGains::default()));
}

#[test]
fn saturation_keeps_the_direction() {
    let limits = Vector2::new(1.0, 2.0);
    assert_eq!(saturate(&Vector2::new(0.5, -1.0), &limits), Vector2::new(0.5, -1.0));
    assert_eq!(saturate(&Vector2::new(4.0, -2.0), &limits), Vector2::new(1.0, -0.5));
    assert_eq!(saturate(&Vector2::new(0.5, -8.0), &limits), Vector2::new(0.125, -2.0));
}
