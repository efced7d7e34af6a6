//! The mobile PUMA 560 reaching a pose 3 m away under one whole-body CLF-CBF QP
//! per tick (`mobile::WholeBodyReach`): the base drives round a disc, the tip
//! passes a sphere, the joints keep their limits. Drawn from above, with and
//! without the barriers, and the barriers `h(t)` and the CLF `V(t)` below.
//!
//! ```sh
//! cargo run --release --example mobile_reach           # writes target/plots/mobile_reach.svg
//! cargo run --release --example mobile_reach -- DIR    # into DIR
//! ```

mod plots;
#[path = "../tests/reach/mod.rs"]
mod reach;

use nalgebra::Vector3;
use plots::Result;
use plotters::prelude::*;
use reach::{far, robot, run, target, Run, DISC, DT, SPHERE};
use std::path::Path;

const STEPS: usize = 3000;

pub fn main() -> Result<()> {
    let dir = plots::output_dir()?;
    let (guarded, (sphere, disc)) = (run(SPHERE, DISC, STEPS), far(SPHERE, DISC));
    let unguarded = run(sphere, disc, STEPS);
    let file = dir.join("mobile_reach.svg");
    draw(&file, &guarded, &unguarded)?;
    println!("wrote {}", file.display());
    Ok(())
}

/// The tip's path of a run.
fn tips(r: &Run) -> Vec<(f64, f64)> {
    let robot = robot();
    r.poses.iter().zip(&r.joints).map(|(p, q)| robot.tip(p, q).xy()).map(|p| (p.x, p.y)).collect()
}

fn draw(file: &Path, guarded: &Run, unguarded: &Run) -> Result<()> {
    let root = SVGBackend::new(file, (900, 1000)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, rest) = root.split_vertically(480);
    let (middle, bottom) = rest.split_vertically(280);
    let axle = |r: &Run| r.poses.iter().map(|p: &Vector3<f64>| (p.x, p.y)).collect::<Vec<_>>();
    let paths = [axle(guarded), axle(unguarded), tips(guarded), tips(unguarded)];
    let ranges = plots::equal_axes(paths.iter().flatten().copied(), 860.0 / 400.0);
    let caption = "mobile PUMA 560: one CLF-CBF QP over (v, ω, q̇), seen from above";
    let mut chart = plots::plane_chart(&top, caption, ranges)?;
    // the obstacles as circles of their radius on the (equal) axes
    let pixels = |c: (f64, f64), r: f64| (chart.backend_coord(&(c.0 + r, c.1)).0 - chart.backend_coord(&c).0) as u32;
    let (disc, sphere) = ((DISC.centre.x, DISC.centre.y), (SPHERE.centre.x, SPHERE.centre.y));
    let (disc_px, sphere_px) = (pixels(disc, DISC.radius), pixels(sphere, SPHERE.radius));
    chart
        .draw_series(std::iter::once(Circle::new(disc, disc_px, RED.mix(0.3).filled())))?
        .label("disc (base)")
        .legend(|(x, y)| Circle::new((x + 10, y), 5, RED.mix(0.3).filled()));
    chart
        .draw_series(std::iter::once(Circle::new(sphere, sphere_px, RGBColor(255, 140, 0).mix(0.4).filled())))?
        .label(format!("sphere (tip), its section at z = {} m", SPHERE.centre.z))
        .legend(|(x, y)| Circle::new((x + 10, y), 5, RGBColor(255, 140, 0).mix(0.4).filled()));
    let series = [
        (axle(unguarded), BLUE.mix(0.35), "axle, no barriers"),
        (tips(unguarded), GREEN.mix(0.35), "tip, no barriers"),
        (axle(guarded), BLUE.mix(1.0), "axle"),
        (tips(guarded), GREEN.mix(1.0), "tip"),
    ];
    for (path, color, label) in series {
        chart
            .draw_series(LineSeries::new(path, color.stroke_width(2)))?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    }
    let goal = target().trans;
    chart
        .draw_series(std::iter::once(Cross::new((goal.x, goal.y), 6, BLACK.stroke_width(2))))?
        .label("target")
        .legend(|(x, y)| Cross::new((x + 10, y), 5, BLACK.stroke_width(2)));
    plots::draw_legend(&mut chart, SeriesLabelPosition::LowerRight)?;

    // the barriers of the guarded run: the sphere, the disc and the nearest joint limit
    let end = STEPS as f64 * DT;
    let times = |r: &Run| (0..r.ticks.len()).map(|k| k as f64 * DT).collect::<Vec<_>>();
    let t = times(guarded);
    let joints = guarded.ticks.iter().map(|tick| tick.values[3..].iter().copied().fold(f64::INFINITY, f64::min));
    let curves = [
        (
            "sphere ‖p − c‖² − r² (m²)",
            guarded.ticks.iter().map(|k| k.values[1]).collect::<Vec<_>>(),
            RGBColor(255, 140, 0),
        ),
        ("disc ‖a − o‖² − (r + l)² (m²)", guarded.ticks.iter().map(|k| k.values[2]).collect(), RED),
        ("nearest joint limit (rad)", joints.collect(), MAGENTA),
    ];
    let highest = curves.iter().flat_map(|c| c.1.iter()).fold(0.0f64, |a, &b| a.max(b));
    let caption = "barriers h(t) ≥ 0";
    let mut chart = plots::chart(&middle, caption, (0.0..end, 0.0..highest * 1.05), ("t (s)", "h"))?;
    for (label, values, color) in curves {
        chart
            .draw_series(LineSeries::new(t.iter().copied().zip(values), color.stroke_width(2)))?
            .label(label)
            .legend(plots::legend_line(color));
    }
    plots::draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;

    let log_v = |r: &Run| r.ticks.iter().map(|k| k.values[0].max(1e-16).log10()).collect::<Vec<_>>();
    let (lowest, first) = (log_v(guarded).iter().fold(0.0f64, |a, &b| a.min(b)), log_v(guarded)[0]);
    let caption = "pose CLF V = √(‖p_d − p‖² + w ‖log(R_d Rᵀ)‖²)";
    let mut chart = plots::chart(&bottom, caption, (0.0..end, lowest - 0.5..first + 0.5), ("t (s)", "log₁₀ V"))?;
    for (r, color, label) in [(unguarded, BLUE.mix(0.35), "no barriers"), (guarded, BLUE.mix(1.0), "every barrier")] {
        chart
            .draw_series(LineSeries::new(times(r).into_iter().zip(log_v(r)), color.stroke_width(2)))?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    }
    plots::draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present()?;
    Ok(())
}
