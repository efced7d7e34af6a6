//! The double pendulum (the bundled `planar2r`, gravity along −y) swung up from
//! hanging to upright by DDP under torque limits, then held there by LQR through a
//! push: the scenario that `swing_up.rs` checks and `examples/optimal_control.rs`
//! draws. It lives in the runtime's tests, which build optimised: DDP's
//! second-order terms cost 13 linearisations a step.

use articulate_runtime::control::JointState;
use articulate_runtime::model::dh;
use articulate_runtime::optimal::ilqr::{Ilqr, Options, Problem, Summary};
use articulate_runtime::optimal::lqr::Lqr;
use articulate_runtime::optimal::{state, Bounds, Discretised, QuadraticCost, StateCost};
use articulate_runtime::sim::{self, Integrator};
use articulate_runtime::GenericRobot;
use core::f64::consts::FRAC_PI_2;
use nalgebra::{SMatrix, SVector};

/// The step, s.
pub const DT: f64 = 0.02;
/// Hanging: link 1 along −y.
pub const HANGING: [f64; 2] = [-FRAC_PI_2, 0.0];
/// Upright: link 1 along +y, link 2 in line.
pub const UPRIGHT: [f64; 2] = [FRAC_PI_2, 0.0];
/// Upright at rest, `x = (q, q̇)`.
pub const UPRIGHT_STATE: [f64; 4] = [FRAC_PI_2, 0.0, 0.0, 0.0];
/// The torque limits, N m (holding the arm out level takes 18.2 at the shoulder).
pub const LIMITS: [f64; 2] = [8.0, 4.0];
/// The swing-up's steps (2.5 s) and the iterations allowed.
pub const SWING_STEPS: usize = 125;
pub const SWING_ITERATIONS: usize = 300;
/// The hold's steps after the swing-up (4 s), and the push: `PUSH` N m on the
/// joints for `PUSH_STEPS` steps (0.1 s) from step `PUSH_AT` of the hold (1 s in).
pub const HOLD_STEPS: usize = 200;
pub const PUSH: [f64; 2] = [3.0, -2.0];
pub const PUSH_AT: usize = 50;
pub const PUSH_STEPS: usize = 5;

/// The planar 2R arm: links 1.0 and 0.8 m, 1.2 and 0.9 kg.
pub fn pendulum() -> GenericRobot<2> {
    let table = dh::parse_toml(include_str!("../../../robots/descriptions/planar2r.toml")).unwrap();
    GenericRobot::new(table.build().unwrap()).unwrap()
}

/// The LQR about upright: `Q = diag(10, 10, 1, 1)`, `R = I`.
pub fn upright_lqr(system: &Discretised<'_, GenericRobot<2>, f64>) -> Lqr<f64, 4, 2> {
    let q = SMatrix::from_diagonal(&SVector::from([10.0, 10.0, 1.0, 1.0]));
    Lqr::new(system, system.equilibrium(&UPRIGHT), &q, &SMatrix::identity()).unwrap()
}

/// A trajectory: the states `x₀ … x_H` and controls `u₀ … u_{H−1}`, every `DT`.
pub struct Trajectory {
    pub states: Vec<SVector<f64, 4>>,
    pub controls: Vec<SVector<f64, 2>>,
}

/// The optimisation: how it ended, the cost of the initial rollout and after
/// every iteration, the projected gradient at the start of every iteration, and
/// the plan.
pub struct Optimised {
    pub summary: Summary<f64>,
    pub costs: Vec<f64>,
    pub gradients: Vec<f64>,
    pub plan: Trajectory,
    pub gains: Vec<SMatrix<f64, 2, 4>>,
}

/// The swing-up from hanging at rest to upright in [`SWING_STEPS`] steps of RK4 at
/// [`DT`], `|τ|` within [`LIMITS`]; running cost `10⁻² ‖τ‖²/2`, terminal
/// `10³ ‖x − x_upright‖²/2`; DDP (`second_order`) or iLQR, from zero torques.
pub fn optimise(robot: &GenericRobot<2>, second_order: bool) -> Optimised {
    let system = Discretised::new(robot, Integrator::Rk4, DT).unwrap();
    let upright = SVector::from(UPRIGHT_STATE);
    let running = QuadraticCost::new(
        StateCost::new(upright, SMatrix::zeros()).unwrap(),
        SVector::zeros(),
        SMatrix::identity() * 1e-2,
    )
    .unwrap();
    let terminal = StateCost::new(upright, SMatrix::identity() * 1e3).unwrap();
    let bounds = Bounds::symmetric(LIMITS).unwrap();
    let problem = Problem { dynamics: &system, running: &running, terminal: &terminal, bounds };
    let start = state(&JointState::at_rest(HANGING));
    let options = Options { iterations: SWING_ITERATIONS, second_order, ..Options::default() };
    let mut ilqr = Ilqr::new(problem, start, &[SVector::zeros(); SWING_STEPS], options).unwrap();
    let (mut costs, mut gradients) = (vec![ilqr.cost()], vec![]);
    let summary = ilqr
        .solve(|it| {
            costs.push(it.cost);
            gradients.push(it.gradient);
        })
        .unwrap();
    let plan = Trajectory { states: ilqr.states().to_vec(), controls: ilqr.controls().to_vec() };
    Optimised { summary, costs, gradients, plan, gains: ilqr.gains().to_vec() }
}

/// The swing-up by DDP and its simulation.
pub struct SwingUp {
    pub optimised: Optimised,
    pub simulated: Trajectory,
}

/// The swing-up by DDP ([`optimise`]), then its simulation: the plan's controls with
/// its feedback gains, then LQR (clamped to the limits) for [`HOLD_STEPS`], pushed
/// by [`PUSH`].
pub fn swing_up() -> SwingUp {
    let robot = pendulum();
    let optimised = optimise(&robot, true);
    let system = Discretised::new(&robot, Integrator::Rk4, DT).unwrap();
    let lqr = upright_lqr(&system);
    let bounds = Bounds::symmetric(LIMITS).unwrap();
    let plan = &optimised.plan;
    let mut joints = JointState::at_rest(HANGING);
    let mut simulated = Trajectory { states: vec![state(&joints)], controls: vec![] };
    for k in 0..SWING_STEPS + HOLD_STEPS {
        let x = state(&joints);
        let u = match k < SWING_STEPS {
            true => bounds.clamp(&(plan.controls[k] + optimised.gains[k] * (x - plan.states[k]))),
            false => bounds.clamp(&lqr.control(&x)),
        };
        let hold = k.wrapping_sub(SWING_STEPS);
        let push = if (PUSH_AT..PUSH_AT + PUSH_STEPS).contains(&hold) { SVector::from(PUSH) } else { SVector::zeros() };
        sim::step(&robot, Integrator::Rk4, k as f64 * DT, DT, &mut joints, |_, _| u + push).unwrap();
        simulated.states.push(state(&joints));
        simulated.controls.push(u);
    }
    SwingUp { optimised, simulated }
}
