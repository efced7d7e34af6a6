//! Open-loop steering, drawn: a unicycle to one pose by rotate–drive–rotate
//! primitives and by Murray–Sastry sinusoids; a car's parallel park.
//!
//! ```sh
//! cargo run --example steering            # writes target/plots/steering.svg and parking.svg
//! cargo run --example steering -- DIR     # into DIR
//! ```

mod plots;

use articulate::runtime::mobile::steering::{rotate_drive_rotate, SinusoidalSteering};
use articulate::runtime::mobile::{Bicycle, Unicycle};
use nalgebra::{Vector3, Vector4};
use plotters::prelude::*;

use plots::Result;

pub fn main() -> Result<()> {
    let dir = plots::output_dir()?;
    let (start, goal) = (Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 2.0, 0.0));
    let primitives = rotate_drive_rotate(&start, &goal, 0.5, 1.0)?.simulate(&Unicycle, &start, 1e-3)?;
    let sinusoids = SinusoidalSteering::new(&start, &goal, 2.0, 6.0)?.simulate(4000)?;
    for (name, path) in [("primitives", &primitives), ("sinusoids", &sinusoids)] {
        let end = path[path.len() - 1];
        println!("{name}: end ({:.6}, {:.6}, {:.6}), error {:.1e}", end[0], end[1], end[2], (end - goal).norm());
    }
    let file = dir.join("steering.svg");
    draw_unicycle_paths(&file, &[("rotate, drive, rotate", &primitives, BLUE), ("sinusoids", &sinusoids, RED)])?;
    println!("wrote {}", file.display());

    let car = Bicycle::new(2.7, 0.55)?;
    let park = car.parallel_park(2.2, 1.0, 0.4)?.simulate(&car, &Vector4::zeros(), 1e-3)?;
    let end = park[park.len() - 1];
    let steering = park.iter().map(|x| x[3].abs()).fold(0.0, f64::max);
    println!(
        "parallel park: end ({:.6}, {:.6}, {:.6}, {:.6}), largest |φ| {steering:.4} (limit {})",
        end[0],
        end[1],
        end[2],
        end[3],
        car.max_steering()
    );
    let file = dir.join("parking.svg");
    draw_parking(&file, &car, &park)?;
    println!("wrote {}", file.display());
    Ok(())
}

/// Paths with heading ticks every 40th sample.
fn draw_unicycle_paths(file: &std::path::Path, paths: &[(&str, &Vec<Vector3<f64>>, RGBColor)]) -> Result<()> {
    let root = SVGBackend::new(file, (900, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let points = paths.iter().flat_map(|(_, p, _)| p.iter().map(|x| (x[0], x[1])));
    let ranges = plots::equal_axes(points, 860.0 / 620.0);
    let mut chart = plots::plane_chart(&root, "unicycle from (0, 0, 0) to (1, 2, 0)", ranges)?;
    for &(label, path, color) in paths {
        chart
            .draw_series(LineSeries::new(path.iter().map(|x| (x[0], x[1])), color.stroke_width(2)))?
            .label(label)
            .legend(plots::legend_line(color));
        chart.draw_series(path.iter().step_by(path.len() / 40).map(|x| {
            let tip = (x[0] + 0.08 * x[2].cos(), x[1] + 0.08 * x[2].sin());
            PathElement::new(vec![(x[0], x[1]), tip], color)
        }))?;
    }
    plots::draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present()?;
    Ok(())
}

/// The rear axle's path and the car's outline at a few instants.
fn draw_parking(file: &std::path::Path, car: &Bicycle, path: &[Vector4<f64>]) -> Result<()> {
    let root = SVGBackend::new(file, (900, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let outline = |x: &Vector4<f64>| -> Vec<(f64, f64)> {
        let (s, c) = x[2].sin_cos();
        let corners =
            [(-0.9, -0.9), (car.wheelbase() + 0.9, -0.9), (car.wheelbase() + 0.9, 0.9), (-0.9, 0.9), (-0.9, -0.9)];
        corners.iter().map(|(a, b)| (x[0] + a * c - b * s, x[1] + a * s + b * c)).collect()
    };
    let snapshots: Vec<_> = path.iter().step_by(path.len() / 12).chain(path.last()).collect();
    let ranges = plots::equal_axes(snapshots.iter().flat_map(|x| outline(x)), 860.0 / 520.0);
    let mut chart = plots::plane_chart(&root, "parallel park: 2.2 m to the left, L = 2.7 m, |φ| ≤ 0.55 rad", ranges)?;
    chart.draw_series(snapshots.iter().map(|x| PathElement::new(outline(x), BLACK.mix(0.3))))?;
    for (x, label, color) in [(&path[0], "start", BLUE), (&path[path.len() - 1], "end", GREEN)] {
        chart
            .draw_series([PathElement::new(outline(x), color.stroke_width(2))])?
            .label(label)
            .legend(plots::legend_line(color));
    }
    chart
        .draw_series(LineSeries::new(path.iter().map(|x| (x[0], x[1])), RED.stroke_width(2)))?
        .label("rear axle")
        .legend(plots::legend_line(RED));
    plots::draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present()?;
    Ok(())
}
