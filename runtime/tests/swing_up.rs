//! The double pendulum swung up by DDP under torque limits and held by LQR through
//! a push (the scenario in `double_pendulum/mod.rs`, drawn by `examples/optimal_control.rs`).

mod double_pendulum;

use articulate_runtime::optimal::Bounds;
use articulate_runtime::Robot;
use double_pendulum::*;
use nalgebra::SVector;

/// Every accepted iteration lowers the cost, a rejected one keeps it.
fn monotone(costs: &[f64]) -> bool {
    costs.windows(2).all(|w| w[1] <= w[0])
}

/// DDP swings the pendulum up to within 0.03 rad of upright under its limits (the
/// elbow's binds), every accepted iteration lowering the cost, and converges: the
/// projected gradient falls from 345 to 4.5·10⁻⁶ in 71 iterations (held below 10⁻⁴
/// and 10⁻⁷ of the first; the cost from 4935 to 6.77), the last step Newton's (the
/// gradient 280 times smaller). LQR then holds the arm,
/// through a push of 0.1 s (2 rad/s off), to 10⁻³ of upright (1.6·10⁻⁴ seen).
#[test]
fn ddp_swings_the_double_pendulum_up_and_lqr_holds_it_through_a_push() {
    let run = swing_up();
    let (o, upright) = (&run.optimised, SVector::from(UPRIGHT_STATE));
    assert!(o.summary.converged && monotone(&o.costs), "{:?}", o.summary);
    let (first, last) = (o.gradients[0], o.summary.last.gradient);
    let previous = o.gradients[o.gradients.len() - 2];
    assert!(last < 1e-4 && last < 1e-7 * first, "{first} → {last}");
    assert!(last < 1e-2 * previous, "the last step is not Newton's: {previous} → {last}");
    assert!(o.costs[0] > 1e2 * o.costs[o.costs.len() - 1], "{} → {:?}", o.costs[0], o.costs.last());
    // the guide's figures: 71 iterations, 4935 → 6.77, 12 torques at a limit
    assert!(o.summary.iterations <= 140, "{} iterations", o.summary.iterations);
    assert!((2e3..1e4).contains(&o.costs[0]) && o.costs[o.costs.len() - 1] < 14.0, "{:?}", o.costs);
    let miss = (o.plan.states[SWING_STEPS] - upright).amax();
    let at_limit = o.plan.controls.iter().flat_map(|u| (0..2).filter(move |&i| u[i].abs() == LIMITS[i])).count();
    assert!(miss < 0.03 && (3..=48).contains(&at_limit), "{miss}, {at_limit}");
    let limits = Bounds::symmetric(LIMITS).unwrap();
    assert!(o.plan.controls.iter().chain(&run.simulated.controls).all(|u| limits.contains(u)));
    let pushed = (run.simulated.states[SWING_STEPS + PUSH_AT + PUSH_STEPS] - upright).amax();
    let end = (run.simulated.states.last().unwrap() - upright).amax();
    assert!(pushed > 0.5 && end < 1e-3, "pushed {pushed}, end {end}");
    // holding the arm out level takes more than twice the shoulder's limit
    let level = pendulum().gravity(&[0.0, 0.0])[0].abs();
    assert!((level - 18.2).abs() < 0.1 && level > 2.0 * LIMITS[0], "{level}");
}

/// iLQR (Gauss–Newton) reaches the same optimum, in more iterations: DDP's
/// second-order terms change the path, not the stationary point.
#[test]
fn ilqr_reaches_the_same_optimum_more_slowly() {
    let robot = pendulum();
    let (ddp, ilqr) = (optimise(&robot, true), optimise(&robot, false));
    let (a, b) = (ddp.costs.last().unwrap(), ilqr.costs.last().unwrap());
    assert!(ilqr.summary.converged && monotone(&ilqr.costs), "{:?}", ilqr.summary);
    assert!((a - b).abs() < 1e-8 * a, "{a} vs {b}");
    assert!(
        ddp.summary.iterations < ilqr.summary.iterations,
        "{} vs {}",
        ddp.summary.iterations,
        ilqr.summary.iterations
    );
    assert!(ilqr.summary.iterations <= 240, "iLQR: {} iterations (121 seen)", ilqr.summary.iterations);
}
