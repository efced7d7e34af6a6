//! The ANYmal C standing on its four feet under the balance controller,
//! pushed sideways (`tests/contact.rs` checks it, `examples/quadruped_balance.rs` draws it).

use articulate::runtime::balance::Balance;
use articulate::runtime::contact::{self, FrictionCone};
use articulate::runtime::floating::{integrate, Configuration};
use articulate::runtime::model::urdf::UrdfOptions;
use articulate::runtime::qp::ActiveSet;
use articulate::runtime::{FloatingRobot, GenericFloating, Model};
use nalgebra::{Rotation3, Vector3};

pub const FEET: [&str; 4] = ["LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"];

/// The robot's four contact frames.
pub const ALL: [usize; 4] = [0, 1, 2, 3];

/// Friction `μ = 0.6`, a square pyramid.
pub const CONE: FrictionCone = FrictionCone { mu: 0.6, facets: 4 };

/// The push: newtons along the world's y on the base, for 0.1 s from t = 0.5 s.
pub const PUSH: f64 = 150.0;

/// The simulation's step (seconds).
pub const DT: f64 = 1e-3;

pub fn robot() -> GenericFloating<12, 19, 18> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/anymal_c.urdf");
    GenericFloating::new(Model::from_urdf_file(path, &UrdfOptions::floating()).unwrap(), &FEET).unwrap()
}

/// Standing on its four feet, the base 0.5 m up.
pub fn standing() -> [f64; 19] {
    let mut q = [0.0; 19];
    q[2] = 0.5;
    q[6] = 1.0;
    q[7..].copy_from_slice(&[0.0, 0.6, -1.2, 0.0, -0.6, 1.2, 0.0, 0.6, -1.2, 0.0, -0.6, 1.2]);
    q
}

/// What a run records, tick by tick.
pub struct Run {
    /// The CoM minus its target (world, metres).
    pub com_offset: Vec<Vector3<f64>>,
    /// Each foot's normal force (newtons) in the simulation.
    pub normal: Vec<[f64; 4]>,
    /// The largest `max(|f_x|, |f_y|) − μ cos(π/4) f_z` of a simulated foot force (N).
    pub outside: f64,
    /// The smallest simulated normal force (N).
    pub lowest: f64,
}

/// `seconds` at `DT` from standing still: the controller (CoM over the feet's
/// centroid at its height, the base level; gains 100/s², 20/s; |τ| ≤ 80 N m)
/// each tick, forward dynamics with the feet held, semi-implicit Euler on the
/// manifold; `push` newtons along y on the base for 0.1 s from t = 0.5 s.
pub fn simulate(push: f64, seconds: f64) -> Run {
    let robot = robot();
    let (mut q, mut v) = (standing(), [0.0; 18]);
    let feet: Vector3<f64> = (0..4).map(|k| robot.frame_pose(&q, k).trans).sum::<Vector3<f64>>() / 4.0;
    let com_target = Vector3::new(feet.x, feet.y, robot.center_of_mass(&q).z);
    let balance = Balance {
        com_target,
        orientation_target: Rotation3::identity(),
        com_gains: [100.0, 20.0],
        orientation_gains: [100.0, 20.0],
        cone: CONE,
        limits: [80.0; 12],
        regularisation: 1e-4,
    };
    let mut warm = ActiveSet::EMPTY;
    let mut run = Run { com_offset: vec![], normal: vec![], outside: f64::NEG_INFINITY, lowest: f64::INFINITY };
    let bound = CONE.mu * std::f64::consts::FRAC_1_SQRT_2;
    for step in 0..(seconds / DT).round() as usize {
        let command = balance.command::<19, 18, 4, 12, 40>(&robot, &q, &v, &ALL, warm).unwrap();
        warm = command.active;
        let mut tau = [0.0; 18];
        if (0.5..0.6).contains(&(step as f64 * DT)) {
            let r = Configuration::read(robot.model(), &q).unwrap().base.rot;
            tau[..3].copy_from_slice((r.transpose() * Vector3::new(0.0, push, 0.0)).as_slice());
        }
        tau[6..].copy_from_slice(command.torques.as_slice());
        let (qdd, lambda) = contact::contact_dynamics::<12, 19, 18, 4, 12>(&robot, &q, &v, &tau, &ALL).unwrap();
        let forces: [Vector3<f64>; 4] = core::array::from_fn(|k| lambda.fixed_rows::<3>(3 * k).into_owned());
        for f in &forces {
            run.outside = run.outside.max(f.x.abs().max(f.y.abs()) - bound * f.z);
            run.lowest = run.lowest.min(f.z);
        }
        run.normal.push(forces.map(|f| f.z));
        for (v, a) in v.iter_mut().zip(qdd.iter()) {
            *v += DT * a;
        }
        let step: Vec<f64> = v.iter().map(|v| v * DT).collect();
        let mut next = [0.0; 19];
        integrate(robot.model(), &q, &step, &mut next).unwrap();
        q = next;
        run.com_offset.push(robot.center_of_mass(&q) - com_target);
    }
    run
}
