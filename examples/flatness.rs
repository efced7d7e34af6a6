//! Flatness of the unicycle, drawn: a trajectory planned in flat space
//! through waypoints, tracked from a perturbed start by the flatness-based
//! controller (dynamic extension, PD on the flat output), and the tracking
//! error over time.
//!
//! ```sh
//! cargo run --example flatness            # writes target/plots/flatness.svg
//! cargo run --example flatness -- DIR     # into DIR
//! ```

mod plots;

use articulate::runtime::affine::rk4_step;
use articulate::runtime::mobile::flatness::{BoundaryPose, ExtendedUnicycle, FlatTracker, FlatTrajectory};
use nalgebra::{Vector2, Vector3, Vector4};
use plotters::prelude::*;

use plots::Result;

pub fn main() -> Result<()> {
    let dir = plots::output_dir()?;
    let start = BoundaryPose { pose: Vector3::new(0.0, 0.0, 0.3), speed: 0.8 };
    let goal = BoundaryPose { pose: Vector3::new(6.0, 1.0, -0.5), speed: 0.5 };
    let waypoints = [Vector2::new(2.0, 1.5), Vector2::new(4.0, -0.5)];
    let path = FlatTrajectory::plan(&start, &waypoints, &goal, &[0.0, 3.0, 6.5, 10.0])?;
    let tracker = FlatTracker::new(4.0, 4.0, 0.05)?;

    // 0.5 m off, heading 0.3 rad off, 20 % slow
    let mut x = Vector4::new(0.3, -0.4, 0.6, 0.64);
    let dt = 1e-3;
    let (mut tracked, mut errors) = (vec![x], vec![(0.0, (x.xy() - path.flat(0.0)?.position).norm())]);
    for k in 0..10000 {
        let t = k as f64 * dt;
        // the feedback at each RK4 stage; the plan is valid on [0, 10] s
        let reference = |t: f64| path.flat(t.min(path.end_time()));
        let u = |t: f64, x: &Vector4<f64>| {
            let flat = reference(t).expect("t is clamped to the plan");
            tracker.control(x, &flat).expect("the speed stays above 0.05 m/s on this plan")
        };
        x = rk4_step(&ExtendedUnicycle, t, &x, dt, u);
        tracked.push(x);
        errors.push((t + dt, (x.xy() - reference(t + dt)?.position).norm()));
    }
    for t in [0.0, 1.0, 2.0, 4.0, 6.0, 10.0] {
        println!("t = {t:4.1} s: tracking error {:.3e} m", errors[(t / dt) as usize].1);
    }

    let file = dir.join("flatness.svg");
    let planned: Vec<_> = (0..=1000)
        .map(|k| path.flat(k as f64 * 0.01).map(|f| (f.position[0], f.position[1])))
        .collect::<std::result::Result<_, _>>()?;
    draw(&file, &planned, &waypoints, &tracked, &errors)?;
    println!("wrote {}", file.display());
    Ok(())
}

fn draw(
    file: &std::path::Path,
    planned: &[(f64, f64)],
    waypoints: &[Vector2<f64>],
    tracked: &[Vector4<f64>],
    errors: &[(f64, f64)],
) -> Result<()> {
    let root = SVGBackend::new(file, (1000, 850)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, bottom) = root.split_vertically(550);
    let ranges = plots::equal_axes(planned.iter().copied().chain(tracked.iter().map(|x| (x[0], x[1]))), 960.0 / 470.0);
    let caption = "flat trajectory through waypoints, tracked from a perturbed start";
    let mut chart = plots::plane_chart(&top, caption, ranges)?;
    chart
        .draw_series(LineSeries::new(planned.iter().copied(), BLUE.stroke_width(2)))?
        .label("planned p(t)")
        .legend(plots::legend_line(BLUE));
    chart
        .draw_series(LineSeries::new(tracked.iter().map(|x| (x[0], x[1])), RED.stroke_width(2)))?
        .label("tracked (k_p = 4, k_d = 4)")
        .legend(plots::legend_line(RED));
    chart.draw_series(waypoints.iter().map(|p| Circle::new((p[0], p[1]), 5, BLACK.filled())))?;
    plots::draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;

    let mut chart = ChartBuilder::on(&bottom)
        .caption("tracking error |p − p_d| (log scale)", ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(30)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..10.0, (1e-9..1.0).log_scale())?;
    chart.configure_mesh().x_desc("t (s)").y_desc("m").y_label_formatter(&|e| format!("{e:.0e}")).draw()?;
    chart.draw_series(LineSeries::new(errors.iter().map(|&(t, e)| (t, e.max(1e-9))), RED.stroke_width(2)))?;
    root.present()?;
    Ok(())
}
