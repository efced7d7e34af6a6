//! The planar 2R's manipulability ellipses over its workspace, as an SVG:
//! `cargo run --example manipulability_ellipses [out.svg]`
//! (default `target/plots/manipulability_ellipses.svg`).
//!
//! At each tip position (positive elbow), the ellipse `{J_v q̇ : |q̇| ≤ 1}` of tip
//! velocities, scaled by `SCALE`, coloured by `w / w_max = |sin q₂|`; grey: the
//! workspace boundaries `|l₁ − l₂|` and `l₁ + l₂`, where the ellipses flatten.

use articulate::robots::{descriptions, Planar2R};
use articulate::runtime::manipulability::{linear_velocity_ellipsoid, manipulability, Block};
use articulate::runtime::model::dh::parse_toml;
use articulate::runtime::Robot;
use plotters::prelude::*;
use std::f64::consts::PI;
use std::path::PathBuf;

/// Seconds: an ellipse's semi-axis of σ m/s is drawn σ · SCALE m long.
const SCALE: f64 = 0.12;

/// A closed curve `t ↦ f(t)`, `t ∈ [0, 2π]`.
fn closed_curve(f: impl Fn(f64) -> (f64, f64)) -> Vec<(f64, f64)> {
    (0..=96).map(|k| f(2.0 * PI * k as f64 / 96.0)).collect()
}

pub fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = match std::env::args().nth(1) {
        Some(path) => PathBuf::from(path),
        None => {
            let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/plots");
            std::fs::create_dir_all(&dir)?;
            dir.join("manipulability_ellipses.svg")
        }
    };
    let table = parse_toml(descriptions::PLANAR2R_TOML).map_err(articulate::runtime::Error::from)?;
    let (l1, l2) = (table.joints[0].a, table.joints[1].a);
    let reach = l1 + l2;

    let root = SVGBackend::new(&path, (900, 900)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("Planar 2R (l1 = {l1} m, l2 = {l2} m): velocity ellipses J_v q̇, |q̇| ≤ 1, × {SCALE} s"),
            ("sans-serif", 20),
        )
        .margin(15)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d(-reach - 0.3..reach + 0.3, -reach - 0.3..reach + 0.3)?;
    chart.configure_mesh().x_desc("x (m)").y_desc("y (m)").draw()?;

    for radius in [(l1 - l2).abs(), reach] {
        chart.draw_series(LineSeries::new(closed_curve(|t| (radius * t.cos(), radius * t.sin())), &BLACK.mix(0.3)))?;
    }
    let w_max = l1 * l2;
    for i in 0..16 {
        for k in 1..8 {
            let q = [2.0 * PI * i as f64 / 16.0, PI * k as f64 / 8.0];
            let tip = Planar2R.fk(&q).trans;
            let e = linear_velocity_ellipsoid(&Planar2R, &q);
            let (u, v) = (e.axes.column(0) * e.semi_axes[0] * SCALE, e.axes.column(1) * e.semi_axes[1] * SCALE);
            let ellipse =
                closed_curve(|t| (tip.x + u.x * t.cos() + v.x * t.sin(), tip.y + u.y * t.cos() + v.y * t.sin()));
            let shade = manipulability(&Planar2R, &q, Block::Linear) / w_max;
            let colour = RGBColor((255.0 * shade) as u8, 40, (255.0 * (1.0 - shade)) as u8);
            chart.draw_series(LineSeries::new(ellipse, colour.stroke_width(2)))?;
        }
    }
    // one arm configuration, for scale
    let q = [0.5f64, 1.2];
    let elbow = (l1 * q[0].cos(), l1 * q[0].sin());
    let tip = Planar2R.fk(&q).trans;
    chart.draw_series(LineSeries::new([(0.0, 0.0), elbow, (tip.x, tip.y)], BLACK.stroke_width(3)))?;
    root.present()?;
    println!("wrote {}", path.display());
    Ok(())
}
