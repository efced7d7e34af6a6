//! The control loop allocates nothing: every controller (the velocity-level
//! ones with their kinematic step too), the integrators and
//! the trajectory, on a generated robot and on the generic engine, watched
//! by the counting global allocator of `tests/counting`.

use articulate::robots::{Panda, Puma560};
use articulate::runtime::control::*;
use articulate::runtime::nalgebra::{SVector, Vector6};
use articulate::runtime::sim::{simulate, step_kinematic, Integrator};
use articulate::runtime::trajectory::{JointTrajectory, Limits};
use articulate::runtime::{GenericRobot, Robot};

mod counting;
use counting::allocations;

/// A torque law `τ(t, x)`.
type Law<'a, const N: usize> = &'a dyn Fn(f64, &JointState<f64, N>) -> SVector<f64, N>;

/// Every controller in turn drives `robot` along a quintic for a few steps of
/// both integrators; returns how many allocations that made.
fn closed_loop_allocations<const N: usize>(robot: &impl Robot<N, Scalar = f64>) -> usize {
    // set-up: gains, trajectory and task goal
    let q0: [f64; N] = core::array::from_fn(|i| 0.1 * i as f64 + 0.2);
    let q1: [f64; N] = core::array::from_fn(|i| 0.3 - 0.05 * i as f64);
    let trajectory = JointTrajectory::quintic_rest_to_rest(q0, q1, &Limits::new([1.0; N], [4.0; N]).unwrap()).unwrap();
    let joint = JointGains::from_natural_frequency(10.0, 1.0).unwrap();
    let task = TaskGains::from_natural_frequency(10.0, 1.0).unwrap();
    let impedance = ImpedanceGains::new([1.0; 6], [20.0; 6], [100.0; 6]).unwrap();
    let damping = Damping::default();
    let goal = TaskReference::set_point(robot.fk(&q0));
    let (pd, pd_gravity, computed) = (Pd::new(joint), PdGravity::new(joint), ComputedTorque::new(joint));
    let (operational, transpose) = (OperationalSpace::new(task, damping), JacobianTranspose::new(task, damping));
    let (pseudoinverse, compliant) = (JacobianPseudoinverse::new(task, damping), Impedance::new(impedance, damping));
    let kinematic = PseudoinverseTaskForce::new(task, damping);
    let null = SVector::<f64, N>::repeat(0.1);
    let force = Vector6::new(1.0, 0.0, -2.0, 0.0, 0.0, 0.0);
    let laws: [Law<N>; 8] = [
        &|t, s| pd.torque(s, &trajectory.sample(t)),
        &|t, s| pd_gravity.torque(robot, s, &trajectory.sample(t)),
        &|t, s| computed.torque(robot, s, &trajectory.sample(t)),
        &|_, s| operational.torque(robot, s, &goal, &null).unwrap(),
        &|_, s| transpose.torque(robot, s, &goal, &null).unwrap(),
        &|_, s| pseudoinverse.torque(robot, s, &goal, &null).unwrap(),
        &|_, s| compliant.torque(robot, s, &goal, &force, &null).unwrap(),
        &|_, s| kinematic.torque(robot, s, &goal, &null).unwrap(),
    ];
    let priority = TaskPriority::new(5.0, 2.0, 1e-4).unwrap();
    let resolved_rate = |_: f64, q: &SVector<f64, N>| {
        let tip = VelocityTask::tip_pose(robot, q, &goal).unwrap();
        let posture = VelocityTask::posture(q, &SVector::from(q1), &SVector::zeros());
        priority.joint_velocity(&tip.linear(), &posture).unwrap()
    };
    let single = ResolvedRate::new(5.0, 1e-3).unwrap();
    let single_task = |_: f64, q: &SVector<f64, N>| {
        single.joint_velocity(&VelocityTask::tip_pose(robot, q, &goal).unwrap().linear()).unwrap()
    };
    allocations(|| {
        let mut q = SVector::from(q0);
        for k in 0..5 {
            step_kinematic(k as f64 * 1e-3, 1e-3, &mut q, resolved_rate).unwrap();
            step_kinematic(k as f64 * 1e-3, 1e-3, &mut q, single_task).unwrap();
        }
        assert!(q.iter().all(|q| q.is_finite()));
        for law in laws {
            for method in [Integrator::Rk4, Integrator::SemiImplicitEuler] {
                // short steps: the light wrists make uniform gains stiff
                let mut state = JointState::at_rest(q0);
                simulate(robot, method, (0.0, 1e-5, 5), &mut state, law, |_, _| {}).unwrap();
                assert!(state.q.iter().all(|q| q.is_finite()));
            }
        }
    })
}

#[test]
fn the_control_loop_does_not_allocate() {
    assert_eq!(closed_loop_allocations(&Panda), 0, "Panda allocated");
    assert_eq!(closed_loop_allocations(&Puma560), 0, "Puma560 allocated");
    let generic = GenericRobot::<6>::new(articulate::robots::models::puma560()).unwrap();
    assert_eq!(closed_loop_allocations(&generic), 0, "GenericRobot allocated");
    // the counter does count
    assert!(allocations(|| drop(GenericRobot::<6>::new(articulate::robots::models::puma560()))) > 0);
}
