//! The mobile PUMA 560 reaching a pose past a sphere (for the tip) and a disc
//! (for the base) under [`WholeBodyReach`]: the scenario `tests/mobile_reach.rs`
//! checks and `examples/mobile_reach.rs` draws.

use articulate::robots::{models, Puma560};
use articulate::runtime::affine::rk4_step;
use articulate::runtime::cbf::{ClfCbfQp, DiscAhead, InvalidParameter};
use articulate::runtime::ik::limits;
use articulate::runtime::mobile::{MobileManipulator, Reach, Sphere, Unicycle, WholeBodyReach};
use articulate::runtime::qp::Status;
use articulate::runtime::spatial::Transform;
use nalgebra::{Rotation3, SMatrix, SVector, Vector2, Vector3};

/// The arm's base on the mobile base.
pub const MOUNT: Vector3<f64> = Vector3::new(0.1, 0.0, 0.4);
/// The joints at the start (the base at the origin, heading 0).
pub const START_Q: [f64; 6] = [0.0, 0.7, -2.0, 0.0, 0.5, 0.0];
/// The step, s.
pub const DT: f64 = 0.01;
/// The rows: the CLF, the sphere, the disc, 12 joint limits.
pub const ROWS: usize = 15;
/// The CLF's orientation weight (m² per rad²).
pub const WEIGHT: f64 = 0.25;
/// The slack penalty `p` and the CLF rate `γ_V`. Where `V̇ ≤ −γ_V V` is out of
/// the input bounds' reach, a large `p` makes the QP nearly the LP
/// `min L_g V u` over the box: every input at a bound, the sign of the small
/// entries of `L_g V` flipping tick to tick (chattering, with `p = 10⁴`).
/// A small `p γ_V` trades the rate for a smooth input.
pub const SLACK_PENALTY: f64 = 10.0;
pub const CLF_RATE: f64 = 2.0;

/// The sphere the tip keeps out of.
pub const SPHERE: Sphere = Sphere { centre: Vector3::new(1.6, 0.3, 0.6), radius: 0.25 };
/// The disc the base keeps out of.
pub const DISC: DiscAhead = DiscAhead { centre: Vector2::new(1.2, -0.05), radius: 0.35, ahead: 0.2 };

pub type Robot = MobileManipulator<Puma560, 6, 8>;
pub type Controller = WholeBodyReach<6, 8, 9, ROWS>;

pub fn robot() -> Robot {
    MobileManipulator::new(Puma560, MOUNT)
}

/// The tip's goal: 3 m ahead, turned by 0.6 rad about z and tilted by 0.3 rad about y.
pub fn target() -> Transform<f64> {
    let start = robot().pose(&Vector3::zeros(), &START_Q);
    let turn = Rotation3::from_euler_angles(0.0, 0.3, 0.6);
    Transform::new(turn.matrix() * start.rot, Vector3::new(3.0, 0.4, 0.5))
}

/// One closed-loop run: the base poses, the joints and each tick's [`Reach`].
pub struct Run {
    pub poses: Vec<Vector3<f64>>,
    pub joints: Vec<[f64; 6]>,
    pub ticks: Vec<Reach<8, ROWS>>,
}

/// Obstacles moved 1 km away: no barrier acts.
pub fn far(sphere: Sphere, disc: DiscAhead) -> (Sphere, DiscAhead) {
    let far = Vector3::new(1e3, 1e3, 0.0);
    (Sphere { centre: far, ..sphere }, DiscAhead { centre: far.xy(), ..disc })
}

/// The controller of the scenario, past `sphere` and `disc`, with barrier gain `gamma`.
pub fn controller(sphere: Sphere, disc: DiscAhead, gamma: f64) -> Result<Controller, InvalidParameter> {
    controller_within(puma_limits(), sphere, disc, gamma)
}

/// The PUMA 560's joint limits, `[lower, upper]`.
pub fn puma_limits() -> [[f64; 2]; 6] {
    limits::of_model(&models::puma560()).expect("the PUMA 560 has six joints")
}

/// [`controller`] with the joint limits `limits`.
pub fn controller_within(
    limits: [[f64; 2]; 6],
    sphere: Sphere,
    disc: DiscAhead,
    gamma: f64,
) -> Result<Controller, InvalidParameter> {
    let bound = SVector::<f64, 8>::from_column_slice(&[0.5, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]);
    // the joints cost more than the wheels: the base does the travelling
    let weight =
        SMatrix::<f64, 8, 8>::from_diagonal(&SVector::from_column_slice(&[1.0, 1.0, 4.0, 4.0, 4.0, 4.0, 4.0, 4.0]));
    let qp = ClfCbfQp::<f64, 8, 9, ROWS>::new(weight, SLACK_PENALTY, CLF_RATE, (-bound, bound), SVector::zeros());
    WholeBodyReach::new(target(), WEIGHT, (sphere, disc), limits, gamma, qp)
}

/// `steps` ticks from the start past `sphere` and `disc` (`γ = 2`).
pub fn run(sphere: Sphere, disc: DiscAhead, steps: usize) -> Run {
    simulate(controller(sphere, disc, 2.0).unwrap(), steps)
}

/// `steps` ticks of `control` from the start (RK4 on the base, Euler on the joints).
pub fn simulate(mut control: Controller, steps: usize) -> Run {
    let robot = robot();
    let (mut pose, mut q) = (Vector3::zeros(), START_Q);
    let mut r = Run { poses: vec![pose], joints: vec![q], ticks: vec![] };
    for _ in 0..steps {
        let tick = control.control(&robot, &pose, &q);
        assert_eq!(tick.input.status, Status::Solved);
        let u = tick.input.u;
        pose = rk4_step(&Unicycle, 0.0, &pose, DT, |_, _| u.fixed_rows::<2>(0).into_owned());
        q = core::array::from_fn(|i| q[i] + u[i + 2] * DT);
        r.poses.push(pose);
        r.joints.push(q);
        r.ticks.push(tick);
    }
    r
}
