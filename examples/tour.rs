//! A tour of articulate: `cargo run --release --example tour`.
//!
//! Loads every bundled robot, evaluates its kinematics and dynamics at one
//! state with the generic engine, and times each algorithm (fastest of 20 batch means;
//! for real measurements run `cargo bench`); then the same robots compiled by
//! `robot!`, checked against the engine and timed beside it.

use articulate::robots::{self, models};
use articulate::runtime::algorithms::*;
use articulate::runtime::model::SNAP_TOLERANCE;
use articulate::runtime::{Data, Model, Robot};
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

/// The generated code (`robot!`) beside the engine on the same model: the
/// largest difference of M and RNEA over a few states, and the time of each.
fn generated<const N: usize, R: Robot<N, Scalar = f64>>(name: &str, robot: R, model: &Model) {
    let model = model.snapped(SNAP_TOLERANCE); // what `robot!` compiles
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

fn main() -> Result<(), articulate::runtime::Error> {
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
    println!("\nFor measurements: `cargo bench --bench generated` (see the README's speed table).");
    Ok(())
}
