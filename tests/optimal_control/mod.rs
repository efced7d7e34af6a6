//! The two demos of optimal control that `tests/optimal.rs` checks and
//! `examples/optimal_control.rs` draws: the double pendulum (the bundled
//! `planar2r`, gravity along −y) swung up from hanging to upright by iLQR under
//! torque limits, then held there by LQR through a push; the Panda moving its
//! tip to a pose in 1 s (100 steps of 10 ms) under its torque limits.

use articulate::robots::models;
use articulate::runtime::control::JointState;
use articulate::runtime::optimal::ilqr::{Ilqr, Options, Problem, Summary};
use articulate::runtime::optimal::lqr::Lqr;
use articulate::runtime::optimal::{joint_state, state, Bounds, Discretised, QuadraticCost, StateCost, TipPoseCost};
use articulate::runtime::sim::{self, Integrator};
use articulate::runtime::spatial::Transform;
use articulate::runtime::{Derivatives, GenericRobot, Robot};
use core::f64::consts::FRAC_PI_2;
use nalgebra::{SMatrix, SVector};

/// The pendulum's step, s.
pub const DT: f64 = 0.02;
/// The Panda's step, s.
pub const PANDA_DT: f64 = 0.01;
/// Hanging: link 1 along −y.
pub const HANGING: [f64; 2] = [-FRAC_PI_2, 0.0];
/// Upright: link 1 along +y, link 2 in line.
pub const UPRIGHT: [f64; 2] = [FRAC_PI_2, 0.0];
/// Upright at rest, `x = (q, q̇)`.
pub const UPRIGHT_STATE: [f64; 4] = [FRAC_PI_2, 0.0, 0.0, 0.0];
/// The pendulum's torque limits, N m (holding the arm out level takes 18.2 at the shoulder).
pub const PENDULUM_LIMITS: [f64; 2] = [8.0, 4.0];
/// The swing-up's steps (3 s) and iLQR iterations.
pub const SWING_STEPS: usize = 150;
pub const SWING_ITERATIONS: usize = 40;
/// The hold's steps after the swing-up (4 s), and the push: `PUSH` N m on the
/// joints for `PUSH_STEPS` steps (0.1 s) from step `PUSH_AT` of the hold (1 s in).
pub const HOLD_STEPS: usize = 200;
pub const PUSH: [f64; 2] = [3.0, -2.0];
pub const PUSH_AT: usize = 50;
pub const PUSH_STEPS: usize = 5;

/// The Panda's torque limits, N m: a quarter of Franka's datasheet (87 and 12), so
/// that they bind in this reach.
pub const PANDA_LIMITS: [f64; 7] = [21.75, 21.75, 21.75, 21.75, 3.0, 3.0, 3.0];
/// The Panda's start (at rest) and the configuration whose tip pose is the goal.
pub const PANDA_START: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
pub const PANDA_GOAL: [f64; 7] = [0.8, -0.2, -0.4, -1.8, 0.5, 1.9, 0.2];
/// The reach's steps (1 s).
pub const REACH_STEPS: usize = 100;

pub fn pendulum() -> GenericRobot<2> {
    GenericRobot::new(models::planar2r()).unwrap()
}

pub fn panda() -> GenericRobot<7> {
    GenericRobot::new(models::panda()).unwrap()
}

/// The LQR about upright: `Q = diag(10, 10, 1, 1)`, `R = I`.
pub fn upright_lqr(system: &Discretised<'_, GenericRobot<2>, f64>) -> Lqr<f64, 4, 2> {
    let q = SMatrix::from_diagonal(&SVector::from([10.0, 10.0, 1.0, 1.0]));
    Lqr::new(system, system.equilibrium(&UPRIGHT), &q, &SMatrix::identity()).unwrap()
}

/// A trajectory: the states `x₀ … x_H` and controls `u₀ … u_{H−1}`, every `DT`.
pub struct Trajectory<const N: usize, const S: usize> {
    pub states: Vec<SVector<f64, S>>,
    pub controls: Vec<SVector<f64, N>>,
}

/// The swing-up and hold: the iLQR's trajectory, the costs of its
/// iterations (the initial rollout first) and their projected gradients, and the whole simulation (swing-up,
/// then LQR with the push).
pub struct SwingUp {
    pub costs: Vec<f64>,
    pub gradients: Vec<f64>,
    pub plan: Trajectory<2, 4>,
    pub simulated: Trajectory<2, 4>,
}

/// The swing-up by iLQR from hanging at rest ([`SWING_ITERATIONS`] iterations; 3 s, RK4 at 20 ms, `|τ|` within
/// [`PENDULUM_LIMITS`]; running cost `10⁻² ‖τ‖²/2`, terminal `10³ ‖x − x_upright‖²/2`),
/// then its simulation: the plan's controls with its feedback gains, then LQR
/// (clamped to the limits) for [`HOLD_STEPS`], pushed by [`PUSH`].
pub fn swing_up() -> SwingUp {
    let robot = pendulum();
    let system = Discretised::new(&robot, Integrator::Rk4, DT).unwrap();
    let upright = SVector::from(UPRIGHT_STATE);
    let running = QuadraticCost::new(
        StateCost::new(upright, SMatrix::zeros()).unwrap(),
        SVector::zeros(),
        SMatrix::identity() * 1e-2,
    )
    .unwrap();
    let terminal = StateCost::new(upright, SMatrix::identity() * 1e3).unwrap();
    let bounds = Bounds::symmetric(PENDULUM_LIMITS).unwrap();
    let problem = Problem { dynamics: &system, running: &running, terminal: &terminal, bounds };
    let start = state(&JointState::at_rest(HANGING));
    let options = Options { iterations: SWING_ITERATIONS, ..Options::default() };
    let mut ilqr = Ilqr::new(problem, start, &[SVector::zeros(); SWING_STEPS], options).unwrap();
    let (mut costs, mut gradients) = (vec![ilqr.cost()], vec![]);
    ilqr.solve(|it| {
        costs.push(it.cost);
        gradients.push(it.gradient);
    })
    .unwrap();
    let plan = Trajectory { states: ilqr.states().to_vec(), controls: ilqr.controls().to_vec() };
    // the simulation: the plan tracked, then the LQR
    let lqr = upright_lqr(&system);
    let mut joints = JointState::at_rest(HANGING);
    let mut simulated = Trajectory { states: vec![start], controls: vec![] };
    for k in 0..SWING_STEPS + HOLD_STEPS {
        let x = state(&joints);
        let u = match k < SWING_STEPS {
            true => bounds.clamp(&(plan.controls[k] + ilqr.gains()[k] * (x - plan.states[k]))),
            false => bounds.clamp(&lqr.control(&x)),
        };
        let hold = k.wrapping_sub(SWING_STEPS);
        let push = if (PUSH_AT..PUSH_AT + PUSH_STEPS).contains(&hold) { SVector::from(PUSH) } else { SVector::zeros() };
        sim::step(&robot, Integrator::Rk4, k as f64 * DT, DT, &mut joints, |_, _| u + push).unwrap();
        simulated.states.push(state(&joints));
        simulated.controls.push(u);
    }
    SwingUp { costs, gradients, plan, simulated }
}

/// The reach and its goal.
pub struct Reach {
    pub summary: Summary<f64>,
    pub costs: Vec<f64>,
    pub plan: Trajectory<7, 14>,
    pub goal: Transform<f64>,
}

/// The reach's costs: running `10⁻³ ‖τ − g(q_start)‖²/2 + 10⁻² ‖q̇‖²/2`, terminal
/// [`TipPoseCost`] with `w_p = 10⁵`, `w_R = 10⁴`, `w_v = 10²` to the tip pose of
/// [`PANDA_GOAL`]; and the initial controls, gravity at the start held.
pub struct ReachCosts<'a, R> {
    pub running: QuadraticCost<f64, 14, 7>,
    pub terminal: TipPoseCost<'a, R, f64, 7>,
    pub controls: Vec<SVector<f64, 7>>,
    pub goal: Transform<f64>,
}

pub fn reach_costs<R: Robot<7, Scalar = f64>>(robot: &R) -> ReachCosts<'_, R> {
    let goal = robot.fk(&PANDA_GOAL);
    let rates = SMatrix::from_diagonal(&SVector::from_fn(|i, _| if i < 7 { 0.0 } else { 1e-2 }));
    let gravity = robot.gravity(&PANDA_START);
    let running =
        QuadraticCost::new(StateCost::new(SVector::zeros(), rates).unwrap(), gravity, SMatrix::identity() * 1e-3)
            .unwrap();
    let terminal = TipPoseCost::new(robot, goal, [1e5, 1e4, 100.0]).unwrap();
    ReachCosts { running, terminal, controls: vec![gravity; REACH_STEPS], goal }
}

/// The Panda's tip from [`PANDA_START`] at rest to the tip pose of [`PANDA_GOAL`] in
/// 1 s (RK4 at 10 ms, `|τ|` within [`PANDA_LIMITS`], the costs of [`reach_costs`]),
/// solved to convergence.
pub fn reach<R: Derivatives<7, Scalar = f64>>(robot: &R) -> Reach {
    let system = Discretised::new(robot, Integrator::Rk4, PANDA_DT).unwrap();
    let costs = reach_costs(robot);
    let bounds = Bounds::symmetric(PANDA_LIMITS).unwrap();
    let problem = Problem { dynamics: &system, running: &costs.running, terminal: &costs.terminal, bounds };
    let start = state(&JointState::at_rest(PANDA_START));
    let mut ilqr = Ilqr::new(problem, start, &costs.controls, Options::default()).unwrap();
    let mut history = vec![ilqr.cost()];
    let summary = ilqr.solve(|it| history.push(it.cost)).unwrap();
    let plan = Trajectory { states: ilqr.states().to_vec(), controls: ilqr.controls().to_vec() };
    Reach { summary, costs: history, plan, goal: costs.goal }
}

/// The tip's position and orientation errors (m, rad) at the state `x`.
pub fn tip_error<R: Robot<7, Scalar = f64>>(robot: &R, x: &SVector<f64, 14>, goal: &Transform<f64>) -> (f64, f64) {
    let q: JointState<f64, 7> = joint_state(x);
    let tip = robot.fk(&q.q.into());
    let r = nalgebra::Rotation3::from_matrix_unchecked(tip.rot * goal.rot.transpose());
    ((tip.trans - goal.trans).norm(), r.angle())
}
