//! Each controller's documented property, in closed-loop simulation on the
//! generated robots (and the generic engine where noted), plus the energy
//! drift of the integrators.

use articulate::robots::{Panda, Puma560};
use articulate::runtime::control::*;
use articulate::runtime::ik::redundancy::{damped_pseudo_inverse, null_space_projector};
use articulate::runtime::manipulability::{smallest_singular_value, Block};
use articulate::runtime::nalgebra::{Rotation3, SMatrix, SVector, Vector3, Vector6};
use articulate::runtime::sim::{self, energy, max_stable_dt, simulate, step, step_kinematic, Integrator};
use articulate::runtime::spatial::Transform;
use articulate::runtime::trajectory::{JointTrajectory, Limits};
use articulate::runtime::{GenericRobot, Robot};

const DT: f64 = 1e-3;

/// A PUMA 560 configuration away from its singularities, near Corke's
/// nominal `qn = (0, π/4, π, 0, π/4, 0)`: the smallest eigenvalue of `Λ⁻¹`
/// stays above 0.1 along the test circle.
const PUMA_Q: [f64; 6] = [0.1, 0.8, 3.0, 0.2, 0.7, -0.1];
/// A Panda configuration near its usual ready pose.
const PANDA_Q: [f64; 7] = [0.1, -0.4, 0.2, -2.0, 0.1, 1.7, 0.6];

/// `K_p = ω² Mᵢᵢ`, `K_d = 2ω Mᵢᵢ` from the mass matrix at `q`: each joint
/// about critically damped at `ω` when the coupling is small.
fn scaled_gains<const N: usize>(robot: &impl Robot<N, Scalar = f64>, q: &[f64; N], omega: f64) -> JointGains<f64, N> {
    let m = robot.mass_matrix(q);
    JointGains::new(
        core::array::from_fn(|i| omega * omega * m[(i, i)]),
        core::array::from_fn(|i| 2.0 * omega * m[(i, i)]),
    )
    .unwrap()
}

/// The plain-PD equilibrium `K_p (q* − q) = g(q)`, by the fixed point `q ← q* − K_p⁻¹ g(q)`.
fn pd_equilibrium<const N: usize>(
    robot: &impl Robot<N, Scalar = f64>,
    target: &[f64; N],
    kp: &SVector<f64, N>,
) -> SVector<f64, N> {
    let target = SVector::from(*target);
    let mut q = target;
    for _ in 0..200 {
        q = target - robot.gravity(&q.into()).component_div(kp);
    }
    assert!((target - q - robot.gravity(&q.into()).component_div(kp)).norm() < 1e-12, "the fixed point converged");
    q
}

#[test]
fn pd_with_gravity_reaches_the_set_point_and_plain_pd_sags_as_predicted() {
    let target = [0.3, 0.5, -0.8, 0.2, 0.4, -0.3];
    let gains = scaled_gains(&Puma560, &target, 10.0);
    let goal = JointReference::set_point(target);
    let run = |torque: &dyn Fn(&JointState<f64, 6>) -> SVector<f64, 6>| {
        let mut state = JointState::at_rest([0.0; 6]);
        simulate(&Puma560, Integrator::Rk4, (0.0, DT, 4000), &mut state, |_, s| torque(s), |_, _| {}).unwrap();
        state
    };

    let compensated = run(&|s| PdGravity::new(gains).torque(&Puma560, s, &goal));
    assert!((compensated.q - goal.q).norm() < 8e-9, "PD + gravity: {:?}", compensated.q - goal.q);

    let plain = run(&|s| Pd::new(gains).torque(s, &goal));
    let predicted = pd_equilibrium(&Puma560, &target, gains.kp());
    let sag = (goal.q - predicted).norm();
    assert!((sag - 0.245).abs() < 1e-3, "gravity makes plain PD sag by 0.245 rad: {sag}");
    assert!((plain.q - predicted).norm() < 1e-6, "plain PD at {:?}, predicted {:?}", plain.q, predicted);
    println!("plain PD steady-state error {sag:.4} rad (predicted and simulated agree to 1e-6)");
}

/// The computed-torque error against `e(t) = (e₀ + (ė₀ + ω e₀) t) e^{−ωt}`, the
/// critically damped solution of `ë + 2ω ė + ω² e = 0`, along a quintic.
fn computed_torque_follows_its_error_dynamics(robot: &impl Robot<6, Scalar = f64>, steps: usize) -> f64 {
    let omega = 10.0;
    let control = ComputedTorque::new(JointGains::from_natural_frequency(omega, 1.0).unwrap());
    let start = JointReference::set_point([0.0, 0.4, -0.6, 0.0, 0.5, 0.0]);
    let end = JointReference::set_point([0.8, 0.9, -1.2, 0.6, 1.0, -0.5]);
    let trajectory = JointTrajectory::quintic(&start, &end, 1.5).unwrap();
    let (e0, ed0) =
        (SVector::from([0.05, -0.03, 0.04, 0.1, -0.08, 0.02]), SVector::from([0.2, 0.0, -0.1, 0.3, 0.0, 0.1]));
    let mut state = JointState { q: start.q - e0, qd: start.qd - ed0 };
    let mut worst = 0.0f64;
    simulate(
        robot,
        Integrator::Rk4,
        (0.0, DT, steps),
        &mut state,
        |t, s| control.torque(robot, s, &trajectory.sample(t)),
        |t, s| {
            let expected = (e0 + (ed0 + e0 * omega) * t) * (-omega * t).exp();
            worst = worst.max((trajectory.sample(t).q - s.q - expected).amax());
        },
    )
    .unwrap();
    worst
}

#[test]
fn computed_torque_error_obeys_its_linear_dynamics() {
    let generated = computed_torque_follows_its_error_dynamics(&Puma560, 2000);
    let generic = GenericRobot::<6>::new(articulate::robots::models::puma560()).unwrap();
    // the engine is slower in the dev profile: a shorter run
    let interpreted = computed_torque_follows_its_error_dynamics(&generic, 300);
    println!("computed torque: largest deviation from the analytic error {generated:e} (generated), {interpreted:e} (engine)");
    assert!(generated < 1e-10 && interpreted < 1e-10, "{generated:e} {interpreted:e}");
}

#[test]
fn computed_torque_tracks_a_quintic_that_pd_with_gravity_lags_behind() {
    // examples/tracking.rs: the same bandwidth (ω = 10 rad/s), both at 1 kHz (the torque held over each step)
    let (q0, q1) = ([0.0, 0.8, 3.0, 0.0, 0.7, 0.0], [1.2, 0.3, 2.4, 0.8, 1.2, -0.6]);
    let path = JointTrajectory::quintic_rest_to_rest(q0, q1, &Limits::new([1.0; 6], [3.0; 6]).unwrap()).unwrap();
    let largest_error = |law: &dyn Fn(f64, &JointState<f64, 6>) -> SVector<f64, 6>| {
        let mut state = JointState::at_rest(q0);
        (0..((path.duration() + 1.0) / DT).round() as usize).fold(0.0f64, |worst, k| {
            let t = k as f64 * DT;
            let tau = law(t, &state);
            step(&Puma560, Integrator::Rk4, t, DT, &mut state, |_, _| tau).unwrap();
            worst.max((path.sample(t + DT).q - state.q).norm())
        })
    };
    let pd = PdGravity::new(scaled_gains(&Puma560, &q0, 10.0));
    let ct = ComputedTorque::new(JointGains::from_natural_frequency(10.0, 1.0).unwrap());
    let lag = largest_error(&|t, s| pd.torque(&Puma560, s, &path.sample(t)));
    let tracked = largest_error(&|t, s| ct.torque(&Puma560, s, &path.sample(t)));
    assert!((0.036..0.038).contains(&lag) && (1.8e-4..2e-4).contains(&tracked), "{lag:e} rad, {tracked:e} rad");
}

/// A circle of radius `r` and period `period` about `centre` in the plane of
/// `u`, `v` (orthonormal), orientation fixed: pose, twist and its rate at `t`.
fn circle(
    centre: Vector3<f64>,
    (u, v): (Vector3<f64>, Vector3<f64>),
    r: f64,
    period: f64,
    rot: Transform<f64>,
) -> impl Fn(f64) -> TaskReference<f64> {
    move |t| {
        let w = 2.0 * std::f64::consts::PI / period;
        let (s, c) = (w * t).sin_cos();
        let p = centre + (u * c + v * s) * r;
        let velocity = (v * c - u * s) * (r * w);
        let acceleration = -(u * c + v * s) * (r * w * w);
        let lin = |x: Vector3<f64>| Vector6::new(x.x, x.y, x.z, 0.0, 0.0, 0.0);
        TaskReference { pose: Transform::new(rot.rot, p), velocity: lin(velocity), acceleration: lin(acceleration) }
    }
}

/// The largest position and orientation errors of operational-space control
/// along half a circle after a 0.6 s transient, with the torque recomputed at
/// each RK4 stage (`continuous`) or once a step and held (a 1 kHz controller).
fn track_circle(continuous: bool) -> (f64, f64) {
    let control = OperationalSpace::new(TaskGains::from_natural_frequency(30.0, 1.0).unwrap(), Damping::default());
    let home = Puma560.fk(&PUMA_Q);
    let (u, v) = (Vector3::y(), Vector3::z());
    // the circle starts 1 cm from the tip and moving at 0.31 m/s: a transient
    let reference = circle(home.trans - u * 0.09, (u, v), 0.1, 2.0, home);
    let torque =
        |t: f64, s: &JointState<f64, 6>| control.torque(&Puma560, s, &reference(t), &SVector::zeros()).unwrap();
    let mut state = JointState::at_rest(PUMA_Q);
    let (mut worst_position, mut worst_orientation) = (0.0f64, 0.0f64);
    for k in 0..1600 {
        let t = k as f64 * DT;
        if continuous {
            step(&Puma560, Integrator::Rk4, t, DT, &mut state, torque).unwrap();
        } else {
            let tau = torque(t, &state);
            step(&Puma560, Integrator::Rk4, t, DT, &mut state, |_, _| tau).unwrap();
        }
        let e = pose_error(&reference(t + DT).pose, &Puma560.fk(&state.q.into()));
        if t >= 0.6 {
            worst_position = worst_position.max(e.fixed_rows::<3>(0).norm());
            worst_orientation = worst_orientation.max(e.fixed_rows::<3>(3).norm());
        }
    }
    (worst_position, worst_orientation)
}

#[test]
fn operational_space_control_tracks_a_circle() {
    let (position, orientation) = track_circle(true);
    println!("OSC circle (r 0.1 m, 2 s period), continuous: after 0.6 s position error ≤ {position:.1e} m, orientation ≤ {orientation:.1e} rad");
    assert!(position < 4e-8 && orientation < 7e-11, "{position:e} m, {orientation:e} rad");
}

#[test]
fn operational_space_control_sampled_at_1khz_tracks_to_microns() {
    let (position, orientation) = track_circle(false);
    println!("OSC circle (r 0.1 m, 2 s period), 1 kHz: after 0.6 s position error ≤ {position:.1e} m, orientation ≤ {orientation:.1e} rad");
    assert!(position < 1e-5 && orientation < 2e-5, "{position:e} m, {orientation:e} rad");
}

#[test]
fn impedance_deflects_by_the_compliance_times_the_force() {
    let (stiffness, inertia): ([f64; 6], [f64; 6]) =
        ([500.0, 800.0, 300.0, 40.0, 40.0, 40.0], [2.0, 2.0, 2.0, 0.5, 0.5, 0.5]);
    let damping: [f64; 6] = core::array::from_fn(|i| 2.0 * (stiffness[i] * inertia[i]).sqrt());
    let control = Impedance::new(ImpedanceGains::new(inertia, damping, stiffness).unwrap(), Damping::default());
    let goal = TaskReference::set_point(Puma560.fk(&PUMA_Q));
    let force = Vector6::new(10.0, -8.0, 6.0, 0.0, 0.0, 0.0);
    let mut state = JointState::at_rest(PUMA_Q);
    for k in 0..2000 {
        // a 1 kHz controller; the push acts continuously
        let tau = control.torque(&Puma560, &state, &goal, &force, &SVector::zeros()).unwrap();
        let push = |s: &JointState<f64, 6>| Puma560.jacobian(&s.q.into()).tr_mul(&force);
        step(&Puma560, Integrator::Rk4, k as f64 * DT, DT, &mut state, |_, s| tau + push(s)).unwrap();
    }
    let deflection = -pose_error(&goal.pose, &Puma560.fk(&state.q.into()));
    let expected = force.component_div(&Vector6::from(stiffness));
    println!("impedance deflection {:?} m, K⁻¹F {:?}", deflection.as_slice(), expected.as_slice());
    let error = deflection - expected;
    let (position, orientation) = (error.fixed_rows::<3>(0).amax(), error.fixed_rows::<3>(3).amax());
    assert!(position < 2e-10 && orientation < 2.2e-9, "{deflection:?} vs {expected:?}");
}

/// A Panda posture far from [`PANDA_Q`].
const REST: [f64; 7] = [0.8, 0.3, -0.5, -1.5, 0.6, 1.2, -0.4];

/// 20 moving Panda states about [`PANDA_Q`].
fn panda_states() -> impl Iterator<Item = JointState<f64, 7>> {
    (0..20).map(|k| {
        let x = k as f64;
        JointState::new(
            core::array::from_fn(|i| PANDA_Q[i] + 0.3 * (x + i as f64).sin()),
            core::array::from_fn(|i| 0.5 * (2.0 * x - i as f64).cos()),
        )
    })
}

/// A set point 6 cm from the Panda's tip at [`PANDA_Q`], its orientation held.
fn panda_goal() -> TaskReference<f64> {
    let home = Panda.fk(&PANDA_Q);
    TaskReference::set_point(Transform::new(home.rot, home.trans + Vector3::new(0.05, -0.03, 0.02)))
}

/// A joint-space posture torque `τ₀ = K (q_rest − q) − D q̇`: it would move the whole arm.
fn posture(s: &JointState<f64, 7>) -> SVector<f64, 7> {
    (SVector::from(REST) - s.q) * 40.0 - s.qd * 5.0
}

#[test]
fn the_null_space_torque_causes_no_tip_acceleration() {
    let gains = TaskGains::from_natural_frequency(15.0, 1.0).unwrap();
    let goal = panda_goal();
    let transpose = JacobianTranspose::new(gains, Damping::default());
    let pseudoinverse = JacobianPseudoinverse::new(gains, Damping::default());
    let operational = OperationalSpace::new(gains, Damping::default());
    let tip_acceleration = |s: &JointState<f64, 7>, tau: &SVector<f64, 7>| {
        let qdd = Panda.forward_dynamics(&s.q.into(), &s.qd.into(), &(*tau).into());
        Panda.jacobian(&s.q.into()) * qdd + Panda.jacobian_dot_times_qd(&s.q.into(), &s.qd.into())
    };
    let mut largest_projection = 0.0f64;
    for (k, s) in panda_states().enumerate() {
        let tau0 = posture(&s) * 3.0;
        type Law<'a> = &'a dyn Fn(&SVector<f64, 7>) -> SVector<f64, 7>;
        let laws: [(&str, Law); 3] = [
            ("transpose", &|n| transpose.torque(&Panda, &s, &goal, n).unwrap()),
            ("pseudoinverse", &|n| pseudoinverse.torque(&Panda, &s, &goal, n).unwrap()),
            ("operational space", &|n| operational.torque(&Panda, &s, &goal, n).unwrap()),
        ];
        for (name, law) in laws {
            let (without, with) = (law(&SVector::zeros()), law(&tau0));
            let change = (tip_acceleration(&s, &with) - tip_acceleration(&s, &without)).amax();
            let unprojected = (tip_acceleration(&s, &(without + tau0)) - tip_acceleration(&s, &without)).amax();
            assert!(unprojected > 1.0, "{name} at state {k}: τ₀ alone accelerates the tip by {unprojected:e}");
            largest_projection = largest_projection.max((with - without).norm() / tau0.norm());
            assert!(change < 3e-10, "{name} at state {k}: the null-space torque accelerates the tip by {change:e}");
        }
    }
    assert!(largest_projection > 0.1, "N τ₀ is not zero: {largest_projection}");
}

#[test]
fn the_null_space_torque_leaves_the_task_trajectory_alone() {
    let control = JacobianPseudoinverse::new(TaskGains::from_natural_frequency(15.0, 1.0).unwrap(), Damping::default());
    let goal = panda_goal();
    let run = |null: &dyn Fn(&JointState<f64, 7>) -> SVector<f64, 7>| {
        let mut state = JointState::at_rest(PANDA_Q);
        let mut tip = Vec::new();
        let torque = |_: f64, s: &JointState<f64, 7>| control.torque(&Panda, s, &goal, &null(s)).unwrap();
        simulate(&Panda, Integrator::Rk4, (0.0, DT, 800), &mut state, torque, |_, s| tip.push(Panda.fk(&s.q.into())))
            .unwrap();
        (state, tip)
    };
    let (free, free_tip) = run(&|_| SVector::zeros());
    let (postured, postured_tip) = run(&posture);
    let joints_moved = (free.q - postured.q).amax();
    let tip_moved = free_tip.iter().zip(&postured_tip).map(|(a, b)| pose_error(a, b).amax()).fold(0.0, f64::max);
    println!("null-space posture torque: joints differ by {joints_moved:.3} rad, the tip by {tip_moved:.1e}");
    assert!((joints_moved - 0.51).abs() < 0.01, "the posture torque moves the joints: {joints_moved}");
    assert!(tip_moved < 5.5e-9, "the posture torque disturbs the tip by {tip_moved:e}");
    assert!(pose_error(&goal.pose, free_tip.last().unwrap()).amax() < 1e-5, "the task converged");
}

/// Resolved-rate motion from `q0` for `steps` ms (RK4 on `q̇ = u(q)`), calling
/// `observe(t, q)` after each step.
fn resolved_rate<const N: usize>(
    q0: [f64; N],
    u: impl Fn(&SVector<f64, N>) -> SVector<f64, N>,
    steps: usize,
    mut observe: impl FnMut(f64, &SVector<f64, N>),
) {
    let mut q = SVector::from(q0);
    for k in 0..steps {
        step_kinematic(k as f64 * DT, DT, &mut q, |_, q| u(q)).unwrap();
        observe((k + 1) as f64 * DT, &q);
    }
}

/// The velocity law of `control` on the two tasks at `q`.
fn prioritised<const M1: usize, const M2: usize>(
    control: TaskPriority<f64>,
    tasks: impl Fn(&SVector<f64, 7>) -> (VelocityTask<f64, M1, 7>, VelocityTask<f64, M2, 7>),
) -> impl Fn(&SVector<f64, 7>) -> SVector<f64, 7> {
    move |q| {
        let (primary, secondary) = tasks(q);
        control.joint_velocity(&primary, &secondary).unwrap()
    }
}

#[test]
fn resolved_rate_pose_error_decays_as_e0_exp_minus_kt() {
    // the PUMA's whole pose, undamped: J square and invertible along the way
    let k = 4.0;
    let control = ResolvedRate::new(k, 0.0).unwrap();
    let home = Puma560.fk(&PUMA_Q);
    let turn = *Rotation3::new(Vector3::new(-0.1, 0.2, 0.05)).matrix();
    let goal = TaskReference::set_point(Transform::new(turn * home.rot, home.trans + Vector3::new(-0.04, 0.05, 0.03)));
    let e0 = pose_error(&goal.pose, &home);
    let mut worst = 0.0f64;
    let u = |q: &SVector<f64, 6>| control.joint_velocity(&VelocityTask::tip_pose(&Puma560, q, &goal).unwrap()).unwrap();
    resolved_rate(PUMA_Q, u, 2000, |t, q| {
        worst = worst.max((pose_error(&goal.pose, &Puma560.fk(&(*q).into())) - e0 * (-k * t).exp()).amax());
    });
    println!("resolved rate on the PUMA: largest deviation from e₀e^(−kt) {worst:.1e}");
    assert!(worst < 1.5e-12, "{worst:e}");
    // at the wrist singularity the undamped inverse is refused, the damped one is not
    let wrist = SVector::from([0.3, 0.6, -1.0, 0.4, 0.0, 0.2]);
    let task = VelocityTask::tip_pose(&Puma560, &wrist, &goal).unwrap();
    assert_eq!(control.joint_velocity(&task), Err(Error::SingularTask));
    let damped = ResolvedRate::new(k, 1e-2).unwrap().joint_velocity(&task).unwrap();
    assert!(damped.iter().all(|v| v.is_finite()) && damped.amax() < 1e3, "{damped:?}");
}

#[test]
fn velocity_task_priority_meets_both_tasks_when_it_can() {
    // position first, orientation second: 3 + 3 rows on 7 joints, both met, so
    // each error decays as e₀ e^{−kt} (the rotation vector too: ω ∥ e for a set point)
    let (k1, k2) = (5.0, 3.0);
    let control = TaskPriority::new(k1, k2, 1e-6).unwrap();
    let home = Panda.fk(&PANDA_Q);
    let turn = *Rotation3::new(Vector3::new(0.1, -0.15, 0.1)).matrix();
    let goal = TaskReference::set_point(Transform::new(turn * home.rot, home.trans + Vector3::new(0.05, -0.03, 0.02)));
    let e0 = pose_error(&goal.pose, &home);
    let mut worst = (0.0f64, 0.0f64);
    let tip = |q: &SVector<f64, 7>| {
        let tip = VelocityTask::tip_pose(&Panda, q, &goal).unwrap();
        (tip.linear(), tip.angular())
    };
    resolved_rate(PANDA_Q, prioritised(control, tip), 2000, |t, q| {
        let e = pose_error(&goal.pose, &Panda.fk(&(*q).into()));
        worst.0 = worst.0.max((e.fixed_rows::<3>(0) - e0.fixed_rows::<3>(0) * (-k1 * t).exp()).norm());
        worst.1 = worst.1.max((e.fixed_rows::<3>(3) - e0.fixed_rows::<3>(3) * (-k2 * t).exp()).norm());
    });
    println!(
        "task priority, both tasks met: largest deviation from e₀e^(−kt) {:.1e} m (primary), {:.1e} rad (secondary)",
        worst.0, worst.1
    );
    assert!(worst.0 < 1.6e-12 && worst.1 < 1.6e-12, "{worst:?}");
}

#[test]
fn velocity_task_priority_keeps_the_primary_and_gets_the_secondary_as_close_as_it_allows() {
    // the tip's whole pose first (6 rows), a posture of all 7 joints second: one
    // degree of freedom is left for the posture, which settles where P₁ e₂ = 0
    let (k1, k2) = (5.0, 4.0);
    let control = TaskPriority::new(k1, k2, 1e-6).unwrap();
    let goal = panda_goal();
    let rest = SVector::from(REST);
    let e0 = pose_error(&goal.pose, &Panda.fk(&PANDA_Q));
    let tasks = |q: &SVector<f64, 7>| {
        (VelocityTask::tip_pose(&Panda, q, &goal).unwrap(), VelocityTask::posture(q, &rest, &SVector::zeros()))
    };
    let mut worst = 0.0f64;
    let mut last = SVector::zeros();
    resolved_rate(PANDA_Q, prioritised(control, tasks), 4000, |t, q| {
        worst = worst.max((pose_error(&goal.pose, &Panda.fk(&(*q).into())) - e0 * (-k1 * t).exp()).amax());
        last = *q;
    });
    // the posture error's null-space part |P₁ e₂|, P₁ = I − J₁⁺ J₁
    let in_null_space = |q: &SVector<f64, 7>| {
        let j1 = Panda.jacobian(&(*q).into());
        (null_space_projector(&j1, &damped_pseudo_inverse(&j1, 0.0).unwrap()) * (rest - q)).norm()
    };
    let (start, end) = (in_null_space(&SVector::from(PANDA_Q)), in_null_space(&last));
    let (from, to) = ((rest - SVector::from(PANDA_Q)).norm(), (rest - last).norm());
    println!("task priority, posture second: primary within {worst:.1e} of e₀e^(−kt); posture error {from:.3} → {to:.3} rad, its null-space part {start:.1e} → {end:.1e}");
    assert!(worst < 3.9e-12, "primary deviates by {worst:e}");
    assert!(to > 0.3 && to < from, "the posture cannot be met: {to} (from {from})");
    assert!(
        (start - 0.60).abs() < 5e-3 && end < 1e-4 * start,
        "the posture error left in the null space: {start:e} → {end:e}"
    );
}

/// `steps` steps of a 1 kHz controller: `τ = law(x)` once a step, held over it (RK4).
fn sampled<const N: usize>(
    robot: &impl Robot<N, Scalar = f64>,
    steps: usize,
    state: &mut JointState<f64, N>,
    law: impl Fn(&JointState<f64, N>) -> SVector<f64, N>,
) {
    for k in 0..steps {
        let tau = law(state);
        step(robot, Integrator::Rk4, k as f64 * DT, DT, state, |_, _| tau).unwrap();
    }
}

#[test]
fn jacobian_transpose_control_regulates_the_tip_and_its_null_space_torque_moves_only_the_joints() {
    // a spring-damper at the tip plus gravity compensation: e → 0 for a set point
    // (orientation gains sized to each wrist's inertia, about critically damped)
    let offset = |pose: Transform<f64>| {
        let turn = *Rotation3::new(Vector3::new(0.05, 0.0, -0.08)).matrix();
        TaskReference::set_point(Transform::new(turn * pose.rot, pose.trans + Vector3::new(0.03, -0.02, 0.04)))
    };
    let puma_gains = TaskGains::new([200.0, 200.0, 200.0, 2.0, 2.0, 2.0], [40.0, 40.0, 40.0, 0.1, 0.1, 0.1]).unwrap();
    let control = JacobianTranspose::new(puma_gains, Damping::default());
    let puma_goal = offset(Puma560.fk(&PUMA_Q));
    let mut puma = JointState::at_rest(PUMA_Q);
    // continuous (the torque at each RK4 stage): sampled at 1 kHz, K_d dt / I > 2 on its light wrist
    let torque = |_: f64, s: &JointState<f64, 6>| control.torque(&Puma560, s, &puma_goal, &SVector::zeros()).unwrap();
    simulate(&Puma560, Integrator::Rk4, (0.0, DT, 6000), &mut puma, torque, |_, _| {}).unwrap();
    let puma_error = pose_error(&puma_goal.pose, &Puma560.fk(&puma.q.into())).amax();

    // on the redundant Panda (a 1 kHz controller) the null space needs a torque of its
    // own (Jᵀ K_d J damps task motion only): joint damping alone, or a posture spring as well
    let panda_gains =
        TaskGains::new([200.0, 200.0, 200.0, 20.0, 20.0, 20.0], [40.0, 40.0, 40.0, 8.0, 8.0, 8.0]).unwrap();
    let control = JacobianTranspose::new(panda_gains, Damping::default());
    let panda_goal = offset(Panda.fk(&PANDA_Q));
    let run = |null: &dyn Fn(&JointState<f64, 7>) -> SVector<f64, 7>| {
        let mut state = JointState::at_rest(PANDA_Q);
        sampled(&Panda, 6000, &mut state, |s| control.torque(&Panda, s, &panda_goal, &null(s)).unwrap());
        state
    };
    let (damped, postured) = (run(&|s| -s.qd * 5.0), run(&posture));
    let error = |s: &JointState<f64, 7>| pose_error(&panda_goal.pose, &Panda.fk(&s.q.into())).amax();
    let joints_moved = (damped.q - postured.q).amax();
    println!(
        "Jacobian transpose after 6 s: PUMA error {puma_error:.1e}; Panda {:.1e} (null-space damping), {:.1e} (posture), joints differ by {joints_moved:.3} rad",
        error(&damped),
        error(&postured)
    );
    // from an error of 0.08 rad, 5 cm: down by 10⁻⁴ and more (the Panda's slowest mode decays about as e^{−1.8 t})
    let initial = pose_error(&panda_goal.pose, &Panda.fk(&PANDA_Q)).amax();
    assert!((initial - 0.08).abs() < 5e-3, "{initial}");
    assert!(puma_error < 2.2e-7 && error(&damped) < 1e-4 * initial && error(&postured) < 1e-4 * initial);
    assert!((joints_moved - 0.48).abs() < 0.01, "the posture torque moves the joints: {joints_moved}");
}

#[test]
fn operational_space_damping_keeps_the_torque_bounded_at_the_stretched_singularity() {
    // a goal 3 cm past the stretched arm's wrist centre, away from the shoulder
    // (joint 2's axis): driven into the boundary singularity, where Λ⁻¹ loses rank
    // (a 1 kHz controller)
    let table = articulate::runtime::model::dh::parse_toml(articulate::robots::descriptions::PUMA560_TOML).unwrap();
    let (a3, d4) = (table.joints[2].a, table.joints[3].d);
    let mut stretched = PUMA_Q;
    stretched[2] = -d4.atan2(a3);
    let mut frames = [Transform::identity(); 7];
    Puma560.frame_poses(&stretched, &mut frames);
    let (shoulder, wrist) = (frames[1], frames[4].trans);
    let axis = shoulder.rot.column(2).into_owned();
    let radial = wrist - shoulder.trans;
    let out = (radial - axis * axis.dot(&radial)).normalize();
    let reach = Puma560.fk(&stretched);
    let goal = TaskReference::set_point(Transform::new(reach.rot, reach.trans + out * 0.03));
    let mut start = stretched;
    start[2] += 0.5;
    let gains = TaskGains::from_natural_frequency(10.0, 1.0).unwrap();
    // (|τ| largest, σ_min smallest, the step where |τ| first passed 10⁶ N m, final state)
    let run = |damping: Damping<f64>| {
        let control = OperationalSpace::new(gains, damping);
        let mut state = JointState::at_rest(start);
        let (mut largest, mut closest, mut diverged) = (0.0f64, f64::INFINITY, None);
        for k in 0..3000 {
            // a non-finite state (Err), a torque past 10⁶ N m or a diverged step counts as diverged
            let tau = control.torque(&Puma560, &state, &goal, &SVector::zeros()).unwrap_or(SVector::repeat(f64::NAN));
            if !tau.iter().all(|t| t.is_finite() && t.abs() < 1e6) {
                diverged = Some(k);
                break;
            }
            largest = largest.max(tau.amax());
            if step(&Puma560, Integrator::Rk4, k as f64 * DT, DT, &mut state, |_, _| tau).is_err() {
                diverged = Some(k);
                break;
            }
            closest = closest.min(smallest_singular_value(&Puma560, &state.q.into(), Block::Full));
        }
        (largest, closest, diverged, state)
    };
    // the default (ε = λ_max = 10⁻³, Λ exact up to 1000 kg) against ε = λ_max = 10⁻²
    let (sharp, blunt) = (run(Damping::default()), run(Damping::new(1e-2, 1e-2).unwrap()));
    let (_, undamped_closest, undamped_diverged, _) = run(Damping::new(1e-12, 0.0).unwrap());
    let report = |(largest, closest, _, end): &(f64, f64, Option<usize>, JointState<f64, 6>)| {
        let e = pose_error(&goal.pose, &Puma560.fk(&end.q.into()));
        let (position, orientation) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
        println!("  σ_min down to {closest:.1e}, |τ| ≤ {largest:.0} N m; at 3 s {position:.4} m from the goal, orientation {orientation:.1e} rad, |q̇| ≤ {:.1e}", end.qd.amax());
        (position, orientation, end.qd.amax())
    };
    println!("OSC driven 3 cm past the PUMA's reach; ε = 10⁻³ (default):");
    let (position, orientation, _) = report(&sharp);
    assert!(sharp.2.is_none() && sharp.1 < 7e-5 && sharp.0 < 1e3, "bounded at the singularity");
    assert!((position - 0.03).abs() < 1e-3 && orientation < 1e-6, "reaches the boundary: {position} {orientation}");
    println!("ε = 10⁻²:");
    let (position, orientation, speed) = report(&blunt);
    assert!(blunt.2.is_none() && blunt.0 < 100.0 && (4e-4..4.6e-4).contains(&blunt.1), "|τ| up to {}", blunt.0);
    assert!((0.033..0.035).contains(&position) && orientation < 1e-5 && speed < 1e-2, "stops 4 mm short");
    println!("undamped: |τ| passes 1e6 N m at step {undamped_diverged:?} (σ_min {undamped_closest:.1e})");
    assert!(undamped_diverged.is_some_and(|k| (150..250).contains(&k)), "without damping the torque blows up at 0.2 s");
}

/// The largest `|E(t) − E(0)|` relative to the initial kinetic energy over
/// 2 s of torque-free motion from `q` with joint rates `qd`.
fn energy_drift<const N: usize>(
    robot: &impl Robot<N, Scalar = f64>,
    method: Integrator,
    q: [f64; N],
    qd: [f64; N],
) -> f64 {
    let mut state = JointState::new(q, qd);
    let (e0, k0) = (energy(robot, &state), robot.kinetic_energy(&q, &qd));
    let mut worst = 0.0f64;
    simulate(
        robot,
        method,
        (0.0, DT, 2000),
        &mut state,
        |_, _| SVector::zeros(),
        |_, s| worst = worst.max((energy(robot, s) - e0).abs()),
    )
    .unwrap();
    worst / k0
}

#[test]
fn the_integrators_converge_at_their_orders() {
    // torque-free PUMA for 0.2 s: halving dt divides the error by 2⁴ (RK4) and 2 (Euler)
    let run = |method, dt: f64| {
        let mut state = JointState::new(PUMA_Q, [1.0, -0.8, 0.6, 1.5, -1.2, 2.0]);
        simulate(
            &Puma560,
            method,
            (0.0, dt, (0.2 / dt).round() as usize),
            &mut state,
            |_, _| SVector::zeros(),
            |_, _| {},
        )
        .unwrap();
        state
    };
    let reference = run(Integrator::Rk4, 2.5e-5);
    let error = |method, dt| {
        let s = run(method, dt);
        (s.q - reference.q).amax().max((s.qd - reference.qd).amax())
    };
    let rk4 = error(Integrator::Rk4, 4e-3) / error(Integrator::Rk4, 2e-3);
    let euler = error(Integrator::SemiImplicitEuler, 4e-3) / error(Integrator::SemiImplicitEuler, 2e-3);
    println!("halving dt divides the error by {rk4:.1} (RK4), {euler:.2} (semi-implicit Euler)");
    assert!((13.0..19.0).contains(&rk4) && (1.7..2.3).contains(&euler), "{rk4} {euler}");
}

#[test]
fn rk4_conserves_the_energy_of_free_motion() {
    let puma = energy_drift(&Puma560, Integrator::Rk4, PUMA_Q, [1.0, -0.8, 0.6, 1.5, -1.2, 2.0]);
    let panda = energy_drift(&Panda, Integrator::Rk4, PANDA_Q, [0.8, -0.6, 0.9, 0.5, -1.0, 1.2, -1.5]);
    let puma_euler = energy_drift(&Puma560, Integrator::SemiImplicitEuler, PUMA_Q, [1.0, -0.8, 0.6, 1.5, -1.2, 2.0]);
    println!("energy drift over 2 s at dt = 1 ms, relative to the kinetic energy: RK4 PUMA {puma:.1e}, Panda {panda:.1e}; semi-implicit Euler PUMA {puma_euler:.1e}");
    assert!(puma < 1e-7 && panda < 3e-5, "RK4 drift {puma:e} {panda:e}");
    assert!((0.2..0.26).contains(&puma_euler), "semi-implicit Euler drifts by 23 %: {puma_euler:e}");
}

#[test]
fn bad_gains_are_errors_with_messages() {
    let message = |e: Error| e.to_string();
    assert_eq!(
        message(JointGains::new([1.0, -2.0], [1.0, 1.0]).unwrap_err()),
        "kp[1] is -2: it must be finite and ≥ 0"
    );
    assert_eq!(
        message(JointGains::new([1.0, 2.0], [f64::NAN, 1.0]).unwrap_err()),
        "kd[0] is NaN: it must be finite and ≥ 0"
    );
    assert_eq!(
        message(JointGains::<f64, 3>::from_natural_frequency(-1.0, 1.0).unwrap_err()),
        "omega is -1: it must be finite and ≥ 0"
    );
    assert_eq!(
        message(TaskGains::new([1.0; 6], [1.0, 1.0, f64::INFINITY, 1.0, 1.0, 1.0]).unwrap_err()),
        "kd[2] is inf: it must be finite and ≥ 0"
    );
    assert_eq!(
        message(ImpedanceGains::new([1.0, 0.0, 1.0, 1.0, 1.0, 1.0], [1.0; 6], [1.0; 6]).unwrap_err()),
        "inertia[1] is 0: it must be finite and > 0"
    );
    assert_eq!(message(Damping::new(0.0, 1e-3).unwrap_err()), "threshold is 0: it must be finite and > 0");
    assert_eq!(message(TaskPriority::new(1.0, 1.0, 0.0).unwrap_err()), "damping is 0: it must be finite and > 0");
    let priority = TaskPriority::new(1.0, 1.0, 1e-4).unwrap();
    let mut lost =
        VelocityTask::tip_pose(&Puma560, &SVector::from(PUMA_Q), &TaskReference::set_point(Puma560.fk(&PUMA_Q)))
            .unwrap()
            .linear();
    lost.jacobian.row_mut(2).fill(0.0);
    let posture = VelocityTask::posture(&SVector::from(PUMA_Q), &SVector::zeros(), &SVector::zeros());
    assert_eq!(message(priority.joint_velocity(&lost, &posture).unwrap_err()), "the task's Jacobian is rank deficient");
    let mut unknown = posture;
    unknown.error[3] = f64::NAN;
    assert_eq!(
        message(priority.joint_velocity(&lost, &unknown).unwrap_err()),
        "secondary.velocity + k₂ secondary.error[3] is NaN: it must be finite"
    );
    let control = OperationalSpace::new(TaskGains::from_natural_frequency(1.0, 1.0).unwrap(), Damping::default());
    let nan = JointState::at_rest([0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0]);
    let goal = TaskReference::set_point(Puma560.fk(&PUMA_Q));
    assert_eq!(
        message(control.torque(&Puma560, &nan, &goal, &SVector::zeros()).unwrap_err()),
        "q[1] is NaN: it must be finite"
    );
}

/// Uniform gains on the Panda's light wrist: RK4 10 % past `max_stable_dt` stops with
/// an `Err` before any NaN, 10 % under it the same run settles.
#[test]
fn a_step_past_max_stable_dt_diverges_into_an_err() {
    let ready = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let bound = max_stable_dt(&Panda, Integrator::Rk4, &ready, &SMatrix::from_diagonal_element(20.0)).unwrap();
    assert!((bound - 9.06e-4).abs() < 1e-6, "{bound}");
    let control = PdGravity::new(JointGains::new([100.0; 7], [20.0; 7]).unwrap());
    let goal = JointReference::set_point(PANDA_Q);
    let run = |dt: f64| {
        let mut state = JointState::at_rest(ready);
        let result = simulate(
            &Panda,
            Integrator::Rk4,
            (0.0, dt, 2000),
            &mut state,
            |_, s| control.torque(&Panda, s, &goal),
            |_, s| assert!(s.q.iter().chain(&s.qd).all(|x| x.is_finite())),
        );
        (result, state)
    };
    let (result, state) = run(1.1 * bound);
    assert!(matches!(result, Err(sim::Error::Diverged { step, joint: 6, .. }) if step < 100), "{result:?}");
    assert!(state.qd.amax() * 1.1 * bound <= std::f64::consts::PI, "the last good state is kept");
    let (result, state) = run(0.9 * bound);
    assert_eq!(result, Ok(()));
    assert!((state.q - goal.q).amax() < 1e-3, "{:?}", state.q - goal.q);
}

/// The task force with the kinematic projector `I − J⁺ J` against the
/// dynamically consistent one (`OperationalSpace`), the same law but for the
/// projector: without a null-space torque the same torque, tracking the task;
/// the posture torque accelerates the tip through `I − J⁺ J` (at 20 Panda
/// states) and, in closed loop, pushes it off its path to a steady offset
/// `K_p e = −J M⁻¹ (I − J⁺ J) τ₀`, while through `N` it changes nothing.
#[test]
fn the_kinematic_projector_lets_the_posture_torque_accelerate_the_tip() {
    let gains = TaskGains::from_natural_frequency(15.0, 1.0).unwrap();
    let goal = panda_goal();
    let kinematic = PseudoinverseTaskForce::new(gains, Damping::default());
    let consistent = OperationalSpace::new(gains, Damping::default());
    let q_ddot = |s: &JointState<f64, 7>, tau: &SVector<f64, 7>| {
        Panda.forward_dynamics(&s.q.into(), &s.qd.into(), &(*tau).into())
    };
    let (mut leak, mut held) = ((f64::INFINITY, 0.0f64), 0.0f64);
    for s in panda_states() {
        let tau0 = posture(&s) * 3.0;
        let without = kinematic.torque(&Panda, &s, &goal, &SVector::zeros()).unwrap();
        assert_eq!(without, consistent.torque(&Panda, &s, &goal, &SVector::zeros()).unwrap(), "τ₀ = 0: one law");
        let tip_change =
            |with: SVector<f64, 7>| (Panda.jacobian(&s.q.into()) * (q_ddot(&s, &with) - q_ddot(&s, &without))).amax();
        let a = tip_change(kinematic.torque(&Panda, &s, &goal, &tau0).unwrap());
        leak = (leak.0.min(a), leak.1.max(a));
        held = held.max(tip_change(consistent.torque(&Panda, &s, &goal, &tau0).unwrap()));
    }
    println!(
        "the posture torque accelerates the tip by {:.2e} to {:.2e} m/s² through I − J⁺J, by {held:.1e} through N",
        leak.0, leak.1
    );
    assert!(leak.0 > 0.15 && leak.1 < 5e4, "through I − J⁺J: {leak:?}");
    assert!(held < 3e-10, "through N: {held:e}");

    // 2 s in closed loop (RK4, the torque at each stage), the posture torque against none
    type Law<'a> = &'a dyn Fn(&JointState<f64, 7>, &SVector<f64, 7>) -> SVector<f64, 7>;
    let run = |law: Law, postured: bool| {
        let (mut state, mut tip) = (JointState::at_rest(PANDA_Q), Vec::new());
        let null = |s: &JointState<f64, 7>| if postured { posture(s) } else { SVector::zeros() };
        simulate(
            &Panda,
            Integrator::Rk4,
            (0.0, DT, 2000),
            &mut state,
            |_, s| law(s, &null(s)),
            |_, s| tip.push(Panda.fk(&s.q.into())),
        )
        .unwrap();
        (state, tip)
    };
    let kinematic_law: Law = &|s, n| kinematic.torque(&Panda, s, &goal, n).unwrap();
    let consistent_law: Law = &|s, n| consistent.torque(&Panda, s, &goal, n).unwrap();
    let (_, free) = run(consistent_law, false);
    let (_, free_kinematic) = run(kinematic_law, false);
    let error = |tip: &[Transform<f64>]| pose_error(&goal.pose, tip.last().unwrap());
    let off_path =
        |tip: &[Transform<f64>]| free.iter().zip(tip).map(|(a, b)| pose_error(a, b).amax()).fold(0.0, f64::max);
    let (end, pushed) = run(kinematic_law, true);
    let (_, steered) = run(consistent_law, true);
    // at rest, J q̈ = K_p e + J M⁻¹ (I − J⁺J) τ₀ = 0
    let j = Panda.jacobian(&end.q.into());
    let pinv = damped_pseudo_inverse(&j, 0.0).unwrap();
    let push = j * Panda
        .mass_matrix(&end.q.into())
        .cholesky()
        .unwrap()
        .solve(&(null_space_projector(&j, &pinv) * posture(&end)));
    let offset = (gains.kp().component_mul(&error(&pushed)) + push).amax() / push.amax();
    println!(
        "closed loop, posture torque: through I − J⁺J the tip leaves its path by {:.3} m and ends {:.2e} from the goal \
         (K_p e + J M⁻¹ (I − J⁺J) τ₀ = {offset:.1e} of its terms; without τ₀ {:.1e}, {:.1e} through N); \
         through N {:.1e} off its path, {:.1e} from the goal",
        off_path(&pushed),
        error(&pushed).amax(),
        error(&free_kinematic).amax(),
        error(&free).amax(),
        off_path(&steered),
        error(&steered).amax()
    );
    assert!((0.0186..1.86).contains(&off_path(&pushed)), "through I − J⁺J the tip is pushed off its path");
    assert!((2.25e-3..0.225).contains(&error(&pushed).amax()) && offset < 1.3e-5, "the steady offset");
    let tracked = [&free_kinematic, &free, &steered].map(|tip| error(tip).amax());
    assert!(tracked[0] < 2e-12 && tracked[1] < 2e-12 && tracked[2] < 1.4e-12, "the task is tracked: {tracked:?}");
    assert!(off_path(&steered) < 1.7e-8, "through N the tip keeps its path");
}
