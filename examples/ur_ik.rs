//! Closed-form IK of the UR5: the geometry read from its URDF, every solution of
//! one tip pose with its error through the UR5's own forward kinematics, and the
//! time per solve: `cargo run --release --example ur_ik`.

use articulate::robots::{models, Ur5};
use articulate::runtime::ik::closed_form::UrIk;
use articulate::runtime::ik::random::Xorshift64;
use articulate::runtime::ik::task::pose_error;
use articulate::runtime::Robot;
use std::hint::black_box;
use std::time::Instant;

/// Solves, prints, times.
pub fn run() -> Result<(), Box<dyn std::error::Error>> {
    let ik = UrIk::from_model(&models::compiled::ur5())?;
    let g = ik.geometry();
    println!(
        "UR5 read from its URDF: d1 {:.6}, a2 {:.6}, a3 {:.6}, d4 {:.6}, d5 {:.6}, d6 {:.6} m",
        g.d1, g.a2, g.a3, g.d4, g.d5, g.d6
    );
    let q = [0.4, -1.3, 2.0, -1.2, -1.4, 0.6];
    let target = Ur5.fk(&q);
    let solutions = ik.solve(&target.to_isometry())?;
    let angles = |q: &[f64; 6]| q.map(|x| format!("{x:6.3}")).join(" ");
    println!("{} solutions for the tip pose of q = [{}]:", solutions.len(), angles(&q));
    for s in solutions.iter() {
        let e = pose_error(&target, &Ur5.fk(&s.q));
        let flags = match (s.within_limits, s.singular) {
            (true, false) => "",
            (true, true) => ", singular",
            (false, false) => ", outside the limits",
            (false, true) => ", outside the limits, singular",
        };
        let (position, orientation) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
        println!("  [{}]  FK error {position:.1e} m, {orientation:.1e} rad{flags}", angles(&s.q));
    }
    let closest = solutions.closest_to(&q).ok_or("no solution within the limits")?;
    println!("closest to q: [{}]", angles(&closest.q));

    // the tip poses of random joint positions within the limits, solved in turn
    let mut rng = Xorshift64::new(11);
    let targets: Vec<_> =
        (0..512).map(|_| Ur5.fk(&Ur5::JOINT_LIMITS.map(|[l, u]| rng.range(l, u))).to_isometry()).collect();
    let calls = 200_000;
    let (start, mut found) = (Instant::now(), 0);
    for k in 0..calls {
        found += ik.solve(black_box(&targets[k % targets.len()]))?.len();
    }
    let per_call = start.elapsed().as_secs_f64() / calls as f64;
    println!(
        "{:.2} µs per solve, all solutions ({:.2} on average; mean of {calls} calls on 512 poses, \
         criterion: cargo bench --bench ik_closed_form)",
        per_call * 1e6,
        found as f64 / calls as f64
    );
    Ok(())
}

// The tour calls `run`.
#[allow(dead_code)]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    run()
}
