//! The ANYmal C standing on its four feet under the balance controller (one
//! QP on the small solver each tick: the centroidal wrench tracking the CoM's
//! target and a level base, friction pyramids, |τ| ≤ 80 N m), simulated at
//! 1 ms with forward dynamics with the feet held, pushed sideways by 150 N for
//! 0.1 s at t = 0.5 s: the CoM's offset from its target and the feet's normal forces.
//!
//! ```sh
//! cargo run --release --example quadruped_balance            # writes target/plots/quadruped_balance.svg
//! cargo run --release --example quadruped_balance -- DIR     # into DIR
//! ```

#[allow(dead_code)] // the plane charts are the mobile examples'
mod plots;
#[path = "../tests/stance/mod.rs"]
mod stance;

use plotters::prelude::*;
use std::path::Path;

use plots::Result;

const SECONDS: f64 = 3.0;

pub fn main() -> Result<()> {
    run(&plots::output_dir()?)
}

/// Writes `quadruped_balance.svg` into `dir`.
pub fn run(dir: &Path) -> Result<()> {
    let run = stance::simulate(stance::PUSH, SECONDS);
    let t: Vec<f64> = (1..=run.com_offset.len()).map(|k| k as f64 * stance::DT).collect();
    let worst = run.com_offset.iter().map(|d| d.norm()).fold(0.0, f64::max);
    println!(
        "CoM at most {:.1} mm off, {:.1e} m at {SECONDS} s; lowest normal force {:.1} N; cones held to {:.1e} N",
        worst * 1e3,
        run.com_offset[run.com_offset.len() - 1].norm(),
        run.lowest,
        run.outside
    );
    let file = dir.join("quadruped_balance.svg");
    let root = SVGBackend::new(&file, (1000, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, bottom) = root.split_vertically(350);
    let millimetres: Vec<[f64; 3]> = run.com_offset.iter().map(|d| [d.x * 1e3, d.y * 1e3, d.z * 1e3]).collect();
    let extent = millimetres.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs())) * 1.1;
    let caption = "ANYmal C pushed by 150 N along y for 0.1 s: the CoM minus its target";
    let mut chart = plots::chart(&top, caption, (0.0..SECONDS, -extent..extent), ("t (s)", "mm"))?;
    for (axis, (label, color)) in [("x", RED), ("y", BLUE), ("z", GREEN)].into_iter().enumerate() {
        let points = t.iter().copied().zip(millimetres.iter().map(|d| d[axis]));
        chart
            .draw_series(LineSeries::new(points, color.stroke_width(2)))?
            .label(label)
            .legend(plots::legend_line(color));
    }
    plots::draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    let highest = run.normal.iter().flatten().fold(0.0f64, |a, &b| a.max(b)) * 1.1;
    let caption = "normal force of each foot (simulated; all inside the friction pyramids)";
    let mut chart = plots::chart(&bottom, caption, (0.0..SECONDS, 0.0..highest), ("t (s)", "N"))?;
    let colors = [RED, BLUE, GREEN, MAGENTA];
    for (k, (name, color)) in stance::FEET.iter().zip(colors).enumerate() {
        let points = t.iter().copied().zip(run.normal.iter().map(|f| f[k]));
        chart
            .draw_series(LineSeries::new(points, color.stroke_width(2)))?
            .label(*name)
            .legend(plots::legend_line(color));
    }
    plots::draw_legend(&mut chart, SeriesLabelPosition::LowerRight)?;
    root.present()?;
    println!("wrote {}", file.display());
    Ok(())
}
