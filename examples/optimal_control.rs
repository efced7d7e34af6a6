//! The two demos of `runtime::optimal` (`runtime/tests/double_pendulum/mod.rs` and
//! `tests/optimal_control/mod.rs`, checked by `runtime/tests/swing_up.rs` and
//! `tests/optimal.rs`): the double pendulum swung up by DDP under torque limits
//! and held by LQR through a push; the Panda's tip moved to a pose in 1 s under
//! torque limits. Joint angles and torques of the first, the tip's distance to
//! the goal and the torques (as fractions of their limits) of the second.
//!
//! ```sh
//! cargo run --release --example optimal_control          # writes target/plots/optimal_control.svg
//! cargo run --release --example optimal_control -- DIR   # into DIR
//! ```

#[allow(dead_code)]
#[path = "../runtime/tests/double_pendulum/mod.rs"]
mod double_pendulum;
#[allow(dead_code)]
#[path = "../tests/optimal_control/mod.rs"]
mod optimal_control;
#[allow(dead_code)]
mod plots;

use double_pendulum::{DT, HOLD_STEPS, LIMITS, PUSH_AT, SWING_STEPS, UPRIGHT_STATE};
use optimal_control::*;
use plots::{chart, draw_legend, legend_line, Result};
use plotters::prelude::*;

const COLOURS: [RGBColor; 7] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
];

pub fn main() -> Result<()> {
    let dir = plots::output_dir()?;
    let swing = double_pendulum::swing_up();
    let panda = articulate::robots::Panda;
    let reach = reach(&panda);
    let end = swing.simulated.states.last().unwrap();
    println!(
        "swing-up: cost {:.1} → {:.2} in {} iterations (projected gradient {:.1e}); after the hold and the push, \
         {:.1e} from upright",
        swing.optimised.costs[0],
        swing.optimised.costs.last().unwrap(),
        swing.optimised.summary.iterations,
        swing.optimised.summary.last.gradient,
        (end - nalgebra::SVector::from(UPRIGHT_STATE)).amax()
    );
    let (p, r) = tip_error(&panda, &reach.plan.states[REACH_STEPS], &reach.goal);
    println!(
        "Panda reach: {} iterations, tip {:.2} mm and {:.1e} rad from the goal",
        reach.summary.iterations,
        p * 1e3,
        r
    );

    let file = dir.join("optimal_control.svg");
    let root = SVGBackend::new(&file, (1200, 800)).into_drawing_area();
    root.fill(&WHITE)?;
    let areas = root.split_evenly((2, 2));
    let time = |k: usize, dt: f64| k as f64 * dt;
    let total = time(SWING_STEPS + HOLD_STEPS, DT);

    let mut c = chart(&areas[0], "double pendulum: DDP swing-up, then LQR", (0.0..total, -3.5..4.5), ("t (s)", "rad"))?;
    for (j, name) in ["q₁ (upright π/2)", "q₂ (upright 0)"].into_iter().enumerate() {
        let line = swing.simulated.states.iter().enumerate().map(|(k, x)| (time(k, DT), x[j]));
        c.draw_series(LineSeries::new(line, COLOURS[j].stroke_width(2)))?.label(name).legend(legend_line(COLOURS[j]));
    }
    let push = time(SWING_STEPS + PUSH_AT, DT);
    c.draw_series(LineSeries::new([(push, -3.5), (push, 4.5)], BLACK.mix(0.4)))?
        .label("push")
        .legend(legend_line(BLACK));
    draw_legend(&mut c, SeriesLabelPosition::LowerRight)?;

    let limit = LIMITS[0] * 1.1;
    let mut c =
        chart(&areas[1], "double pendulum: torques (limits 8, 4 N m)", (0.0..total, -limit..limit), ("t (s)", "N m"))?;
    for j in 0..2 {
        let line = swing.simulated.controls.iter().enumerate().map(|(k, u)| (time(k, DT), u[j]));
        c.draw_series(LineSeries::new(line, COLOURS[j].stroke_width(2)))?
            .label(format!("τ{}", j + 1))
            .legend(legend_line(COLOURS[j]));
    }
    draw_legend(&mut c, SeriesLabelPosition::UpperRight)?;

    let reach_end = time(REACH_STEPS, PANDA_DT);
    let start = tip_error(&panda, &reach.plan.states[0], &reach.goal).0 * 1e3;
    let mut c =
        chart(&areas[2], "Panda: tip distance to the goal", (0.0..reach_end, 0.0..start * 1.1), ("t (s)", "mm"))?;
    let line = reach
        .plan
        .states
        .iter()
        .enumerate()
        .map(|(k, x)| (time(k, PANDA_DT), tip_error(&panda, x, &reach.goal).0 * 1e3));
    c.draw_series(LineSeries::new(line, COLOURS[0].stroke_width(2)))?;

    let mut c = chart(&areas[3], "Panda: torques / limits", (0.0..reach_end, -1.1..1.1), ("t (s)", "τ / τ_max"))?;
    for j in 0..7 {
        let line = reach.plan.controls.iter().enumerate().map(|(k, u)| (time(k, PANDA_DT), u[j] / PANDA_LIMITS[j]));
        c.draw_series(LineSeries::new(line, COLOURS[j].stroke_width(2)))?
            .label(format!("τ{}", j + 1))
            .legend(legend_line(COLOURS[j]));
    }
    draw_legend(&mut c, SeriesLabelPosition::LowerRight)?;
    root.present()?;
    println!("wrote {}", file.display());
    Ok(())
}
