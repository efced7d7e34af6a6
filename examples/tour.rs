//! A tour of articulate: `cargo run --release --example tour`.
//!
//! Loads every bundled robot, evaluates its kinematics and dynamics at one
//! state with the generic engine, and times each algorithm (mean of many calls;
//! for real measurements run `cargo bench`).

use articulate::runtime::algorithms::*;
use articulate::runtime::{Data, Model};
use std::hint::black_box;
use std::time::Instant;

/// Mean time of `f` in microseconds.
fn time(mut f: impl FnMut()) -> f64 {
    let runs = 20_000;
    let start = Instant::now();
    for _ in 0..runs {
        f();
    }
    start.elapsed().as_secs_f64() * 1e6 / runs as f64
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

fn main() -> Result<(), articulate::runtime::Error> {
    println!("articulate tour: the bundled robots through the generic engine\n");
    for (name, model) in articulate::robots::models::all() {
        show(name, &model)?;
        println!();
    }
    Ok(())
}
