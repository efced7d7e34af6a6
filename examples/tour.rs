//! A tour of articulate: `cargo run --release --example tour`.
//!
//! Loads every bundled robot, evaluates its kinematics and dynamics at one
//! state with the generic engine, and times each algorithm (fastest of 20 batch means;
//! for real measurements run `cargo bench`); then the same robots compiled by
//! `robot!`, checked against the engine and timed beside it; then what the
//! runtime does with them: inverse kinematics, control, mobile robots (steering and
//! closed-loop pose stabilisation), CLF/CBF safe control, optimal control (LQR, iLQR), with the
//! pictures of the examples it runs (into `target/plots/`).

// The examples that draw, run from here too (each brings its own copy of
// their shared `plots` module, as it does when built alone).
#![allow(clippy::duplicate_mod)]
#[path = "cbf.rs"]
mod cbf;
#[path = "flatness.rs"]
mod flatness;
#[path = "ik_convergence.rs"]
mod ik_convergence;
#[path = "manipulability_ellipses.rs"]
mod manipulability_ellipses;
#[path = "mobile_reach.rs"]
mod mobile_reach;
#[path = "optimal_control.rs"]
mod optimal_demos;
#[path = "quadruped_balance.rs"]
mod quadruped_balance;
#[path = "stabilise.rs"]
mod stabilise;
#[path = "steering.rs"]
mod steering;
#[path = "tracking.rs"]
mod tracking;
#[path = "ur_ik.rs"]
mod ur_ik;

use articulate::robots::{self, models};
use articulate::runtime::affine::lie::{lie_algebra_rank, Generators};
use articulate::runtime::algorithms::*;
use articulate::runtime::control::{pose_error, TaskPriority, TaskReference, VelocityTask};
use articulate::runtime::ik::closed_form::SphericalWristIk;
use articulate::runtime::ik::numerical::{Options, Solver};
use articulate::runtime::ik::random::Xorshift64;
use articulate::runtime::ik::{limits, task::Target};
use articulate::runtime::mobile::Bicycle;
use articulate::runtime::model::dh::parse_toml;
use articulate::runtime::nalgebra::{SVector, Vector3, Vector4};
use articulate::runtime::sim::step_kinematic;
use articulate::runtime::spatial::Transform;
use articulate::runtime::{Data, Model, Robot};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
use std::hint::black_box;
use std::time::Instant;

/// Time of one call of `f` in microseconds: the fastest of 20 batches' means
/// (the least disturbed by other work on the machine).
fn time(mut f: impl FnMut()) -> f64 {
    let batch = 1000;
    (0..20)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..batch {
                f();
            }
            start.elapsed().as_secs_f64() * 1e6 / batch as f64
        })
        .fold(f64::INFINITY, f64::min)
}

/// [`time`] of a function whose result is kept from the optimiser.
fn timed<T>(mut f: impl FnMut() -> T) -> f64 {
    time(|| {
        black_box(f());
    })
}

fn show(name: &str, model: &Model) -> Result<(), articulate::runtime::Error> {
    let n = model.dof();
    let q: Vec<f64> = (0..n).map(|i| 0.4 * (i as f64 + 1.0).sin()).collect();
    let qd = vec![0.5; n];
    let qdd = vec![-0.25; n];
    let mut data: Data<f64> = model.data();
    println!("── {name}: {n} DoF, {:.3} kg moved, tip `{}`", model.total_mass(), model.tip_frame().name);
    for w in &model.warnings {
        println!("   warning: {w}");
    }
    println!("   q       = {q:.3?}");
    let tip = forward_kinematics(model, &mut data, &q)?[model.tip];
    println!("   tip p   = {:.4?}", tip.trans.as_slice());
    let m = crba(model, &mut data, &q)?;
    println!("   diag M  = {:.4?}", m.diagonal().as_slice());
    let tau = rnea(model, &mut data, &q, &qd, &qdd)?;
    println!("   RNEA τ  = {:.4?}", tau.as_slice());
    let g = gravity(model, &mut data, &q)?;
    println!("   g(q)    = {:.4?}", g.as_slice());
    let tip_id = model.tip;
    let t = [
        (
            "FK",
            time(|| {
                black_box(forward_kinematics(model, &mut data, &q).unwrap());
            }),
        ),
        (
            "J",
            time(|| {
                black_box(frame_jacobian(model, &mut data, &q, tip_id).unwrap());
            }),
        ),
        (
            "M",
            time(|| {
                black_box(crba(model, &mut data, &q).unwrap());
            }),
        ),
        (
            "RNEA",
            time(|| {
                black_box(rnea(model, &mut data, &q, &qd, &qdd).unwrap());
            }),
        ),
        (
            "C",
            time(|| {
                black_box(coriolis_matrix(model, &mut data, &q, &qd).unwrap());
            }),
        ),
        (
            "ABA",
            time(|| {
                black_box(aba(model, &mut data, &q, &qd, &qdd).unwrap());
            }),
        ),
    ];
    let line: Vec<String> = t.iter().map(|(k, us)| format!("{k} {us:.2} µs")).collect();
    println!("   generic engine: {}", line.join(", "));
    Ok(())
}

/// The generated code (`robot!`, angles snapped) beside the engine on the
/// file's model (every angle as written): the largest difference of M and
/// RNEA over a few states, and the time of each.
fn generated<const N: usize, R: Robot<N, Scalar = f64>>(name: &str, robot: R, model: &Model) {
    let model = model.clone();
    let mut data: Data<f64> = model.data();
    let q: [f64; N] = core::array::from_fn(|i| 0.4 * (i as f64 + 1.0).sin());
    let qd = [0.5; N];
    let qdd = [-0.25; N];
    let m = crba(&model, &mut data, &q).unwrap().clone_owned();
    let tau = rnea(&model, &mut data, &q, &qd, &qdd).unwrap().clone_owned();
    let dm = (robot.mass_matrix(&q) - m).abs().max();
    let dt = (robot.rnea(&q, &qd, &qdd) - tau).abs().max();
    let tip = model.tip;
    let pairs = [
        (
            "FK",
            timed(|| robot.fk(black_box(&q))),
            timed(|| frame_forward_kinematics(&model, &mut data, &q, tip).unwrap()),
        ),
        (
            "J",
            timed(|| robot.jacobian(black_box(&q))),
            timed(|| frame_jacobian(&model, &mut data, &q, tip).unwrap()[0]),
        ),
        ("M", timed(|| robot.mass_matrix(black_box(&q))), timed(|| crba(&model, &mut data, &q).unwrap()[0])),
        (
            "RNEA",
            timed(|| robot.rnea(black_box(&q), &qd, &qdd)),
            timed(|| rnea(&model, &mut data, &q, &qd, &qdd).unwrap()[0]),
        ),
        (
            "FD",
            timed(|| robot.forward_dynamics(black_box(&q), &qd, &qdd)),
            timed(|| aba(&model, &mut data, &q, &qd, &qdd).unwrap()[0]),
        ),
    ];
    println!("── {name} (robot!): |M − M_engine| = {dm:.1e}, |τ − τ_engine| = {dt:.1e}");
    let line: Vec<String> = pairs.iter().map(|(k, g, e)| format!("{k} {:.0} ns ({:.1}×)", g * 1e3, e / g)).collect();
    println!("   generated: {}", line.join(", "));
}

/// Inverse kinematics: the PUMA's eight closed-form solutions of one pose, and
/// the Panda's numerical IK from its home pose on random reachable targets.
fn inverse_kinematics() -> Result<(), Box<dyn std::error::Error>> {
    let ik = SphericalWristIk::from_dh(&parse_toml(robots::descriptions::PUMA560_TOML)?)?;
    let q = [0.3, 0.5, -0.4, 0.8, 0.6, -1.1];
    let target = robots::Puma560::fk(&q).to_isometry();
    let solutions = ik.solve(&target)?;
    let worst = solutions
        .iter()
        .map(|s| (robots::Puma560::fk(&s.q).to_isometry().inverse() * target).translation.vector.norm())
        .fold(0.0, f64::max);
    let inside = solutions.iter().filter(|s| s.within_limits).count();
    let t = timed(|| ik.solve(black_box(&target)).map(|s| s.len()));
    println!(
        "── PUMA 560 closed-form IK: {} solutions ({inside} within the limits), FK error ≤ {worst:.1e} m, {:.2} µs for all",
        solutions.len(),
        t
    );

    let solver = Solver::new(&robots::Panda, robots::Panda::JOINT_LIMITS, Options::default())?;
    let local =
        Solver::new(&robots::Panda, robots::Panda::JOINT_LIMITS, Options { restarts: 0, ..Options::default() })?;
    let home = [0.0, -FRAC_PI_4, 0.0, -3.0 * FRAC_PI_4, 0.0, FRAC_PI_2, FRAC_PI_4];
    let mut rng = Xorshift64::new(7);
    let (mut descent, mut solved, n) = (0, 0, 200);
    let start = Instant::now();
    for _ in 0..n {
        let q: [f64; 7] = limits::random_within(&mut rng, &robots::Panda::JOINT_LIMITS);
        let target = Target::Pose(robots::Panda::fk(&q));
        descent += usize::from(local.solve(&target, &home)?.converged());
        solved += usize::from(solver.solve(&target, &home)?.converged());
    }
    let each = start.elapsed().as_secs_f64() * 1e6 / n as f64;
    println!(
        "── Panda numerical IK (Levenberg–Marquardt, 1e-6 m / 1e-6 rad) from home on {n} random poses: {solved} \
         solved, {descent} by the first descent alone ({each:.0} µs for both solves of a target)"
    );
    Ok(())
}

/// Velocity-level control of the redundant Panda: the tip's pose first, a
/// posture of all seven joints second (resolved rate, RK4 on `q̇`, 4 s at 1 kHz).
fn task_priority() -> Result<(), Box<dyn std::error::Error>> {
    let control = TaskPriority::new(5.0, 4.0, 1e-6)?;
    let start = SVector::from([0.1, -0.4, 0.2, -2.0, 0.1, 1.7, 0.6]);
    let home = robots::Panda.fk(&start.into());
    let offset = Vector3::new(0.05, -0.03, 0.02);
    let goal = TaskReference::set_point(Transform::new(home.rot, home.trans + offset));
    let rest = SVector::from([0.8, 0.3, -0.5, -1.5, 0.6, 1.2, -0.4]);
    let mut q = start;
    for k in 0..4000 {
        let mut failed = None;
        step_kinematic(k as f64 * 1e-3, 1e-3, &mut q, |_, q| {
            let tasks = VelocityTask::tip_pose(&robots::Panda, q, &goal)
                .and_then(|tip| control.joint_velocity(&tip, &VelocityTask::posture(q, &rest, &SVector::zeros())));
            tasks.unwrap_or_else(|e| {
                failed = Some(e);
                SVector::zeros()
            })
        })?;
        if let Some(e) = failed {
            return Err(e.into());
        }
    }
    let e = pose_error(&goal.pose, &robots::Panda.fk(&q.into()));
    println!(
        "── Panda task priority (velocity level): tip moved {:.1} cm, pose error {:.1e} after 4 s; posture error {:.3} → {:.3} rad (as close as the pose allows)",
        offset.norm() * 100.0,
        e.amax(),
        (rest - start).norm(),
        (rest - q).norm()
    );
    Ok(())
}

/// Controllability of the car: the Lie brackets that span at a state.
fn controllability() -> Result<(), Box<dyn std::error::Error>> {
    let car = Bicycle::new(2.7, 0.55)?;
    let rank = lie_algebra_rank(&car, &Vector4::new(0.0, 0.0, 0.3, 0.1), Generators::Inputs, 3)?;
    let words: Vec<String> = rank.basis.iter().map(|b| b.to_string()).collect();
    println!("── bicycle, Lie algebra rank {} of 4, spanned by {}", rank.rank, words.join(", "));
    Ok(())
}

/// The UR5 as a product of exponentials (its home pose and screw axes, what
/// `articulate poe` prints), read back as a PoE table, against the URDF model.
fn product_of_exponentials() -> Result<(), Box<dyn std::error::Error>> {
    use articulate::runtime::model::poe::PoeTable;
    use articulate::runtime::screw::Poe;
    let ur5 = models::ur5();
    let table = PoeTable::from_model(&ur5)?;
    let chain = Poe::<6>::from_table(&table)?;
    println!("── the UR5 as a product of exponentials, T(q) = e^[S1]q1 ⋯ e^[S6]q6 M:");
    let m = chain.home.trans;
    println!("   M: tip at ({:.5}, {:.5}, {:.5}) m at home", m.x, m.y, m.z);
    for (j, s) in table.joints.iter().zip(&chain.screws) {
        let r = |x: f64| if x.abs() < 1e-9 { 0.0 } else { x };
        println!(
            "   S {:20} ω = ({:>5.2}, {:>5.2}, {:>5.2}), v = ({:>8.5}, {:>8.5}, {:>8.5})",
            j.name,
            r(s[0]),
            r(s[1]),
            r(s[2]),
            r(s[3]),
            r(s[4]),
            r(s[5])
        );
    }
    let q = [0.3, -1.2, 0.8, 0.1, -0.7, 2.0];
    let mut data = ur5.data();
    let (poe, engine) = (chain.fk(&q), forward_kinematics(&ur5, &mut data, &q)?[ur5.tip]);
    let back = articulate::runtime::model::poe::load_str(&table.to_toml())?;
    let error = (poe.trans - engine.trans).amax().max((poe.rot - engine.rot).amax());
    println!(
        "   at q = {q:?}: PoE FK against the engine on the URDF {error:.1e}; the table read back: {} DoF, tip `{}`",
        back.dof(),
        back.tip_frame().name
    );
    println!("   PoE FK {:.2} µs a call (six exponentials)", timed(|| chain.fk(black_box(&q))));
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("articulate tour: the bundled robots through the generic engine\n");
    for (name, model) in models::all() {
        show(name, &model)?;
        println!();
    }
    println!("The same robots compiled by robot! (times: fastest batch mean; × = faster than the engine)\n");
    generated("panda", robots::Panda, &models::panda());
    generated("ur5", robots::Ur5, &models::ur5());
    generated("iiwa", robots::Iiwa, &models::iiwa());
    generated("puma560", robots::Puma560, &models::puma560());
    println!("\nFor measurements: `cargo bench --bench generated` (see the README's speed table).\n");

    println!("What the runtime does with them (pictures in target/plots/)\n");
    product_of_exponentials()?;
    inverse_kinematics()?;
    task_priority()?;
    println!("── manipulability ellipses of the planar 2R:");
    manipulability_ellipses::main()?;
    println!("── IK convergence:");
    ik_convergence::main()?;
    println!("── closed-form IK of the UR5 (every solution, its FK error, time per solve):");
    ur_ik::run()?;
    println!("── PD + gravity against computed torque on the PUMA 560:");
    tracking::main()?;
    controllability()?;
    println!("── steering a unicycle and parking a car:");
    steering::main()?;
    println!("── closed-loop pose stabilisation past Brockett (polar and time-varying feedback):");
    stabilise::main()?;
    println!("── flatness-based tracking of a unicycle:");
    flatness::main()?;
    println!(
        "── safe control: a unicycle past obstacles (CLF-CBF QP), eight robots swapping places (barrier certificates):"
    );
    cbf::main()?;
    println!("── a mobile PUMA 560 reaching past a sphere and a disc (one whole-body CLF-CBF QP per tick):");
    mobile_reach::main()?;
    println!(
        "── optimal control: the double pendulum swung up by iLQR and held by LQR, the Panda's tip to a pose in 1 s:"
    );
    optimal_demos::main()?;
    println!("── the ANYmal C balancing on four feet after a push (one contact-force QP per tick):");
    quadruped_balance::main()?;
    Ok(())
}
