//! A unicycle driven to the origin by the CLF-CBF QP past a circular obstacle:
//! the barrier stays non-negative at every step, and the unicycle comes to rest
//! beside the goal where the CLF loses its grip (Brockett's condition).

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
/// ahead of the axle: `hₚ = ‖p − o‖² − (r + l)²`, `α(hₚ) = 2 hₚ`. A barrier on
/// `(x, y)` alone has `L_g h = (·, 0)`: it can only brake, never steer, and the
/// unicycle stops in front of the obstacle. `hₚ ≥ 0` implies `h ≥ 0` (the axle
/// is `l` behind `p`).
fn barrier(state: &Vector3<f64>) -> Barrier<f64, 2> {
    let (s, c) = state.z.sin_cos();
    let d = state.xy() + Vector2::new(c, s) * AHEAD - OBSTACLE;
    let h_ahead = d.norm_squared() - (RADIUS + AHEAD).powi(2);
    let gradient = Vector3::new(2.0 * d.x, 2.0 * d.y, 2.0 * AHEAD * (d.y * c - d.x * s));
    Barrier { lf_h: 0.0, lg_h: g(state).tr_mul(&gradient), alpha_h: 2.0 * h_ahead }
}

#[test]
fn the_unicycle_passes_the_obstacle_safely() {
    let bounds = (Vector2::new(-1.0, -3.0), Vector2::new(1.0, 3.0));
    let mut controller =
        ClfCbfQp::<f64, 2, 3, 2>::new(Matrix2::new(1.0, 0.0, 0.0, 0.5), 10.0, 1.0, bounds, Vector2::zeros());
    let mut state = Vector3::new(-4.0, 0.0, 0.0);
    let dt = 0.01;
    let mut min_h = h(&state);
    for _ in 0..3000 {
        let input = controller.control(&lyapunov(&state), &[barrier(&state)]).unwrap();
        assert_eq!(input.status, Status::Solved);
        state += g(&state) * input.u * dt;
        min_h = min_h.min(h(&state));
        assert!(h(&state) >= 0.0, "inside the obstacle at {state}");
    }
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
