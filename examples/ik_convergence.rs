//! Residual against iteration of each numerical IK method on a few UR5 pose
//! targets, as an SVG: `cargo run --release --example ik_convergence [out.svg]`
//! (default `target/plots/ik_convergence.svg`).
//!
//! The solver is deterministic, so the residual after `k` iterations is that of
//! a solve capped at `max_iterations = k`; a line ends where its solve stopped
//! (converged, or stalled: `|e|` not halved in 8 steps; the descent alone, `restarts: 0`). The UR5 has no null
//! space (6 DoF, 6 task rows), so the two null-space objectives draw the same lines.

use articulate::robots::Ur5;
use articulate::runtime::ik::limits;
use articulate::runtime::ik::numerical::{Method, Objective, Options, Solver};
use articulate::runtime::ik::random::Xorshift64;
use articulate::runtime::ik::task::Target;
use plotters::prelude::*;
use std::f64::consts::PI;
use std::path::PathBuf;

const ITERATIONS: usize = 40;
const TARGETS: usize = 3;
/// The plotted floor: residuals below it (exact zeros included) are drawn on it.
const FLOOR: f64 = 1e-14;

pub fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args().nth(1).map_or_else(|| PathBuf::from("target/plots/ik_convergence.svg"), PathBuf::from);
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let home = [0.0, -PI / 2.0, PI / 2.0, -PI / 2.0, -PI / 2.0, 0.0];
    let methods = [
        ("Newton-Raphson", Method::NewtonRaphson, RED, 2),
        ("Levenberg-Marquardt", Method::levenberg_marquardt(), BLUE, 2),
        ("null space, joint limits", Method::null_space(Objective::JointLimits), GREEN, 5),
        ("null space, manipulability", Method::null_space(Objective::Manipulability), MAGENTA, 2),
    ];
    let mut rng = Xorshift64::new(42);
    let targets: Vec<Target<f64>> =
        (0..TARGETS).map(|_| Target::Pose(Ur5::fk(&limits::random_within(&mut rng, &Ur5::JOINT_LIMITS)))).collect();

    let root = SVGBackend::new(&out, (900, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption("UR5 numerical IK: residual |e_p| + |e_o| per iteration (3 random pose targets)", ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0..ITERATIONS, (FLOOR..10.0).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("iteration")
        .y_desc("residual (m + rad)")
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .draw()?;
    for (name, method, color, width) in methods {
        for (t, target) in targets.iter().enumerate() {
            // a series ends where its solve stopped (converged or stalled)
            let mut points = Vec::new();
            for k in 0..=ITERATIONS {
                let options = Options { method, max_iterations: k, restarts: 0, ..Options::default() };
                let s = Solver::new(&Ur5, Ur5::JOINT_LIMITS, options)?.solve(target, &home)?;
                if s.iterations < k {
                    break;
                }
                points.push((k, (s.position_error + s.orientation_error).max(FLOOR)));
            }
            let series = chart.draw_series(LineSeries::new(points, color.stroke_width(width)))?;
            if t == 0 {
                series.label(name).legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color));
            }
        }
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    root.present()?;
    println!("wrote {}", out.display());
    Ok(())
}
