//! A unicycle driven to the origin by the CLF-CBF QP past three discs, one
//! barrier each, with every Lie derivative computed exactly by
//! [`LieDerivatives`]: each `hᵢ(x(t)) ≥ 0` at every step.

use articulate_runtime::affine::rk4_step;
use articulate_runtime::cbf::{Barrier, ClfCbfQp, DiscAhead, LieDerivatives, StateFunction};
use articulate_runtime::mobile::Unicycle;
use articulate_runtime::qp::Status;
use nalgebra::{Matrix2, RealField, SVector, Vector2, Vector3};

/// `V = x² + y² + θ²`
struct Squared;
impl StateFunction<3> for Squared {
    fn value<T: RealField + Copy>(&self, x: &SVector<T, 3>) -> T {
        x.norm_squared()
    }
}

/// How far ahead of the axle the barriers look ([`DiscAhead`]).
const AHEAD: f64 = 0.2;

const DISCS: [(f64, f64, f64); 3] = [(-3.0, 0.1, 0.4), (-1.8, -0.25, 0.35), (-0.9, -0.55, 0.25)];

#[test]
fn the_unicycle_passes_three_discs_safely() {
    let discs = DISCS.map(|(x, y, radius)| DiscAhead { centre: Vector2::new(x, y), radius, ahead: AHEAD });
    let bounds = (Vector2::new(-1.0, -3.0), Vector2::new(1.0, 3.0));
    let mut controller =
        ClfCbfQp::<f64, 2, 3, 4>::new(Matrix2::new(1.0, 0.0, 0.0, 0.5), 10.0, 1.0, bounds, Vector2::zeros());
    let (mut state, dt) = (Vector3::new(-4.0, 0.0, 0.0), 0.01);
    let mut min_clearance = discs.each_ref().map(|d| d.clearance(&state));
    for k in 0..1500 {
        let clf = LieDerivatives::of(&Unicycle, &Squared, &state).unwrap().lyapunov();
        let barriers: [Barrier<f64, 2>; 3] =
            discs.each_ref().map(|d| LieDerivatives::of(&Unicycle, d, &state).unwrap().barrier(2.0));
        let input = controller.control(&clf, &barriers).unwrap();
        assert_eq!(input.status, Status::Solved, "step {k} at {state}");
        state = rk4_step(&Unicycle, 0.0, &state, dt, |_, _| input.u);
        for (min, disc) in min_clearance.iter_mut().zip(&discs) {
            let h = disc.clearance(&state);
            assert!(h >= 0.0, "inside the disc at {} at step {k}: {state}", disc.centre);
            *min = min.min(h);
        }
    }
    let v = state.norm_squared();
    let (x, y, theta) = (state.x, state.y, state.z);
    eprintln!("minimum clearances {min_clearance:.4?}; final (x, y, θ) = ({x:.1e}, {y:.4}, {theta:.1e}), V = {v:.4}");
    // as past one disc: at rest where L_g V = 2 (x cos θ + y sin θ, θ) vanishes (Brockett)
    assert!(state.x.abs() < 1e-12 && state.z.abs() < 1e-12, "not at rest on x = θ = 0: {state}");
    assert!((state.y + 1.11).abs() < 0.01, "{state}");
    let closest = [0.221, 0.312, 0.256];
    assert!(min_clearance.iter().zip(closest).all(|(h, c)| (h - c).abs() < 1e-3), "{min_clearance:?}");
}
