//! Pose stabilisation past Brockett, drawn: unicycles from a ring of poses
//! 2 m around the goal (the origin, heading 0), every start heading 0, under
//! the discontinuous polar law (20 s) and the smooth time-varying one (60 s).
//!
//! ```sh
//! cargo run --example stabilise            # writes target/plots/stabilise.svg
//! cargo run --example stabilise -- DIR     # into DIR
//! ```

mod plots;

use articulate::runtime::affine::rk4_step;
use articulate::runtime::mobile::stabilise::{Polar, PolarGains, Stabiliser, TimeVarying, TimeVaryingGains};
use articulate::runtime::mobile::Unicycle;
use nalgebra::Vector3;
use plotters::prelude::*;
use std::path::Path;

use plots::Result;

const DT: f64 = 0.01;
const STARTS: usize = 12;

pub fn main() -> Result<()> {
    run(&plots::output_dir()?)
}

/// Writes `stabilise.svg` into `dir`.
pub fn run(dir: &Path) -> Result<()> {
    let polar = Polar::new(Vector3::zeros(), PolarGains::default())?;
    let varying = TimeVarying::new(Vector3::zeros(), TimeVaryingGains::default())?;
    let starts: Vec<Vector3<f64>> = (0..STARTS)
        .map(|k| {
            let bearing = std::f64::consts::TAU * k as f64 / STARTS as f64;
            Vector3::new(2.0 * bearing.cos(), 2.0 * bearing.sin(), 0.0)
        })
        .collect();
    let polar_paths: Vec<_> = starts.iter().map(|x| closed_loop(&polar, x, 20.0)).collect();
    let varying_paths: Vec<_> = starts.iter().map(|x| closed_loop(&varying, x, 60.0)).collect();
    for (name, paths) in [("polar, 20 s", &polar_paths), ("time-varying, 60 s", &varying_paths)] {
        let worst = paths.iter().map(|p| p[p.len() - 1].norm()).fold(0.0, f64::max);
        println!("{name}: largest final pose error {worst:.1e}");
    }
    let file = dir.join("stabilise.svg");
    let root = SVGBackend::new(&file, (1200, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(600);
    draw(&left, "discontinuous: polar coordinates (Aicardi et al.)", &polar_paths)?;
    draw(&right, "smooth, time-varying (chained form)", &varying_paths)?;
    root.present()?;
    println!("wrote {}", file.display());
    Ok(())
}

/// The RK4 closed loop from `start` for `seconds`.
fn closed_loop(law: &impl Stabiliser, start: &Vector3<f64>, seconds: f64) -> Vec<Vector3<f64>> {
    let mut path = vec![*start];
    for k in 0..(seconds / DT) as usize {
        let x = path[k];
        path.push(rk4_step(&Unicycle, k as f64 * DT, &x, DT, |t, x| law.twist(t, x)));
    }
    path
}

/// The paths, a heading tick at each start and the goal.
fn draw(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    caption: &str,
    paths: &[Vec<Vector3<f64>>],
) -> Result<()> {
    let points = paths.iter().flatten().map(|x| (x.x, x.y));
    let mut chart = plots::plane_chart(area, caption, plots::equal_axes(points, 560.0 / 520.0))?;
    for (k, path) in paths.iter().enumerate() {
        let color = Palette99::pick(k).to_rgba();
        chart.draw_series(LineSeries::new(path.iter().map(|x| (x.x, x.y)), color.stroke_width(2)))?;
        let start = path[0];
        let tip = (start.x + 0.25 * start.z.cos(), start.y + 0.25 * start.z.sin());
        chart.draw_series([PathElement::new(vec![(start.x, start.y), tip], color.stroke_width(3))])?;
        chart.draw_series([Circle::new((start.x, start.y), 3, color.filled())])?;
    }
    chart
        .draw_series([Cross::new((0.0, 0.0), 6, BLACK.stroke_width(2))])?
        .label("goal (0, 0, 0); starts: dot and heading")
        .legend(plots::legend_line(BLACK));
    plots::draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    Ok(())
}
