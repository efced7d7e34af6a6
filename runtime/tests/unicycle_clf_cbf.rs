//! A unicycle driven to the origin by the CLF-CBF QP towards a circular obstacle
//! (worked example 12.3): with the barrier on the axle it stops in front of the
//! disc; with the barrier on a point ahead of the axle it passes, the barrier
//! non-negative at every step, and comes to rest beside the goal where the CLF
//! loses its grip (Brockett's condition).

use articulate_runtime::cbf::{Barrier, ClfCbfQp, Lyapunov};
use articulate_runtime::qp::Status;
use nalgebra::{Matrix2, Vector2, Vector3};

/// `ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω`: driftless, `g(x) = [[cos θ, 0], [sin θ, 0], [0, 1]]`.
fn g(state: &Vector3<f64>) -> nalgebra::Matrix3x2<f64> {
    let (s, c) = state.z.sin_cos();
    nalgebra::Matrix3x2::new(c, 0.0, s, 0.0, 0.0, 1.0)
}

const OBSTACLE: Vector2<f64> = Vector2::new(-2.0, 0.1);
const RADIUS: f64 = 0.6;

/// `V = x² + y² + θ²`, `L_f V = 0`, `L_g V = ∇V g`.
fn lyapunov(state: &Vector3<f64>) -> Lyapunov<f64, 2> {
    let gradient = state * 2.0;
    Lyapunov { v: state.norm_squared(), lf_v: 0.0, lg_v: g(state).tr_mul(&gradient) }
}

/// The safety the test checks: `h = (x − xo)² + (y − yo)² − r² ≥ 0`.
fn h(state: &Vector3<f64>) -> f64 {
    (state.xy() - OBSTACLE).norm_squared() - RADIUS * RADIUS
}

/// How far ahead of the axle the barrier looks.
const AHEAD: f64 = 0.2;

/// The barrier the controller enforces, on the point `p = (x, y) + l (cos θ, sin θ)`
/// `l ≥ 0` ahead of the axle: `hₚ = ‖p − o‖² − (r + l)²`, `α(hₚ) = 2 hₚ`, so
/// `L_g hₚ = 2 ((p − o)·(cos θ, sin θ), l (p − o)·(−sin θ, cos θ))`. On the axle
/// (`l = 0`, `hₚ = h`) the turn rate drops out: the barrier can only brake,
/// never steer. `hₚ ≥ 0` implies `h ≥ 0` (the axle is `l` behind `p`).
fn barrier(state: &Vector3<f64>, ahead: f64) -> Barrier<f64, 2> {
    let (s, c) = state.z.sin_cos();
    let d = state.xy() + Vector2::new(c, s) * ahead - OBSTACLE;
    let h_ahead = d.norm_squared() - (RADIUS + ahead).powi(2);
    let gradient = Vector3::new(2.0 * d.x, 2.0 * d.y, 2.0 * ahead * (d.y * c - d.x * s));
    Barrier { lf_h: 0.0, lg_h: g(state).tr_mul(&gradient), alpha_h: 2.0 * h_ahead }
}

/// The CLF-CBF QP's closed loop from `(−4, 0, 0)`, 3000 Euler steps of 10 ms, with the
/// barrier `ahead` of the axle; the end state and the smallest `h` (asserted `≥ 0` at every step).
fn run(ahead: f64) -> (Vector3<f64>, f64) {
    let bounds = (Vector2::new(-1.0, -3.0), Vector2::new(1.0, 3.0));
    let mut controller =
        ClfCbfQp::<f64, 2, 3, 2>::new(Matrix2::new(1.0, 0.0, 0.0, 0.5), 10.0, 1.0, bounds, Vector2::zeros());
    let mut state = Vector3::new(-4.0, 0.0, 0.0);
    let dt = 0.01;
    let mut min_h = h(&state);
    for _ in 0..3000 {
        let input = controller.control(&lyapunov(&state), &[barrier(&state, ahead)]).unwrap();
        assert_eq!(input.status, Status::Solved);
        state += g(&state) * input.u * dt;
        min_h = min_h.min(h(&state));
        assert!(h(&state) >= 0.0, "inside the obstacle at {state}");
    }
    (state, min_h)
}

#[test]
fn on_the_axle_the_barrier_stops_the_unicycle_in_front_of_the_obstacle() {
    let (state, min_h) = run(0.0);
    eprintln!("stopped at {:?}, h = {min_h:.2e}", state.as_slice());
    // on y = θ = 0 the CLF asks no turn (L_g V = 2 (x, 0)) and the barrier cannot
    // ask one: the unicycle brakes to the disc's edge, at x = −2 − √(r² − 0.1²), and stays
    let edge = -2.0 - (RADIUS * RADIUS - 0.01f64).sqrt();
    assert!(state.y == 0.0 && state.z == 0.0, "{state}");
    // seen: 1.1e-14 m short of the edge, h = 1.3e-14
    assert!(state.x < edge && state.x > edge - 1.1e-13 && min_h < 1.3e-13, "{state}, h = {min_h}");
}

#[test]
fn ahead_of_the_axle_the_barrier_steers_the_unicycle_past_the_obstacle() {
    let (state, min_h) = run(AHEAD);
    let (x, y, theta) = (state.x, state.y, state.z);
    eprintln!(
        "minimum h {min_h:.4}; final (x, y, θ) = ({x:.2e}, {y:.4}, {theta:.2e}), V = {:.4}",
        state.norm_squared()
    );
    // Brockett: no smooth time-invariant feedback stabilises the unicycle at a
    // point. This one stops where L_g V = 2 (x cos θ + y sin θ, θ) vanishes,
    // x = θ = 0, beside the goal by the lateral offset the detour left.
    assert!(x.abs() < 1e-12 && theta.abs() < 1e-12, "not at rest on x = θ = 0: {state}");
    assert!(lyapunov(&state).lg_v.norm() < 1e-2 && (y + 0.72).abs() < 5e-3, "{state}");
    assert!((0.30..0.32).contains(&min_h), "the closest approach: h = {min_h}");
}
