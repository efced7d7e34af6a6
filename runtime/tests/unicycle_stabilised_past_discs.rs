//! The unicycle of `unicycle_three_discs.rs` past the same three discs, its
//! nominal input now the discontinuous polar stabiliser
//! ([`Polar`](articulate_runtime::mobile::stabilise::Polar)) under the CBF
//! safety filter: it reaches the goal pose, where the CLF-CBF QP stalls beside it
//! (Brockett), and every barrier stays non-negative at every step.

use articulate_runtime::affine::rk4_step;
use articulate_runtime::cbf::{DiscAhead, LieDerivatives, SafetyFilter, StateFunction};
use articulate_runtime::mobile::stabilise::{saturate, Polar, PolarGains, Stabiliser};
use articulate_runtime::mobile::Unicycle;
use articulate_runtime::qp::Status;
use nalgebra::{Matrix2, Vector2, Vector3};

const DISCS: [(f64, f64, f64); 3] = [(-3.0, 0.1, 0.4), (-1.8, -0.25, 0.35), (-0.9, -0.55, 0.25)];

/// Where the closed loop ends after 30 s, and the smallest axle clearances
/// `‖(x, y) − oᵢ‖² − rᵢ²` and look-ahead barrier `hₚ` met on the way.
struct Run {
    end: Vector3<f64>,
    clearances: [f64; 3],
    barrier: f64,
}

/// The polar law (default gains, goal the origin) scaled into `|v| ≤ 1`, `|ω| ≤ 3`,
/// filtered by the three look-ahead barriers (`α(h) = 2h`) in the metric
/// `H = diag(1, turn_weight)`, from `(−4, 0, 0)` by RK4 steps of 10 ms.
fn run(turn_weight: f64) -> Run {
    let discs = DISCS.map(|(x, y, radius)| DiscAhead { centre: Vector2::new(x, y), radius, ahead: 0.2 });
    let limits = Vector2::new(1.0, 3.0);
    let weight = Matrix2::new(1.0, 0.0, 0.0, turn_weight);
    let mut filter = SafetyFilter::<f64, 2, 3>::new(weight, -limits, limits, Vector2::zeros());
    let law = Polar::new(Vector3::zeros(), PolarGains::default()).unwrap();
    let mut state = Vector3::new(-4.0, 0.0, 0.0);
    let mut smallest = Run { end: state, clearances: [f64::INFINITY; 3], barrier: f64::INFINITY };
    for k in 0..3000 {
        let nominal = saturate(&law.twist(0.0, &state), &limits);
        let derivatives = discs.each_ref().map(|d| LieDerivatives::of(&Unicycle, d, &state).unwrap());
        let input = filter.filter(&nominal, &derivatives.map(|d| d.barrier(2.0))).unwrap();
        assert_eq!(input.status, Status::Solved, "step {k} at {state}");
        state = rk4_step(&Unicycle, 0.0, &state, 0.01, |_, _| input.u);
        for ((min, disc), i) in smallest.clearances.iter_mut().zip(&discs).zip(0..) {
            let (h, hp) = (disc.clearance(&state), disc.value(&state));
            // hₚ approaches 0 from above where the filter holds the vehicle on it: rounding
            assert!(h >= 0.0 && hp >= -1e-12, "disc {i}: h = {h}, hₚ = {hp} at step {k}: {state}");
            *min = min.min(h);
            smallest.barrier = smallest.barrier.min(hp);
        }
    }
    smallest.end = state;
    smallest
}

#[test]
fn the_filtered_stabiliser_reaches_the_goal_past_three_discs() {
    let Run { end, clearances, barrier } = run(0.01);
    let (x, y, theta) = (end.x, end.y, end.z);
    eprintln!("minimum clearances {clearances:.4?}, hₚ ≥ {barrier:.4}; end ({x:.2e}, {y:.2e}, {theta:.2e})");
    // seen: 9.97e-10 m from the goal (the arrival radius), heading 1.3e-20 rad
    assert!(end.xy().norm() <= 1e-9 && theta.abs() < 1e-19, "{end}");
    // seen: 0.2388, 0.2894, 0.1281 m² and hₚ ≥ 0.0188
    let closest = [0.2388, 0.2894, 0.1281];
    assert!(clearances.iter().zip(closest).all(|(h, c)| (h - c).abs() < 1e-3), "{clearances:?}");
    assert!((0.018..0.02).contains(&barrier), "{barrier}");
}

/// In the metric of the CLF-CBF demo, `H = diag(1, 0.5)`, braking is cheap enough
/// that the filter stops the unicycle in front of the first disc, an equilibrium
/// of the filtered loop where `u_nom` is a multiple of `H⁻¹ L_g hₚᵀ`.
#[test]
fn with_costly_turns_the_filter_brakes_in_front_of_the_first_disc() {
    let Run { end, clearances, barrier } = run(0.5);
    eprintln!("stopped at {:?}, clearances {clearances:.4?}, hₚ ≥ {barrier:.2e}", end.as_slice());
    // seen: (−3.783, −0.0047, −0.142), hₚ → 0
    assert!((end - Vector3::new(-3.783, -0.0047, -0.142)).norm() < 1e-3, "{end}");
    assert!(barrier < 1e-3, "{barrier}");
}
