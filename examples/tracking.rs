//! PD + gravity against computed torque on the PUMA 560 following a quintic:
//! the joint tracking error `|q_d − q|` over time, as an SVG plot.
//!
//! ```sh
//! cargo run --example tracking                 # writes target/plots/tracking.svg
//! cargo run --example tracking -- out.svg
//! ```
//!
//! Both controllers run at 1 kHz (torque held over each step), the robot is
//! simulated with RK4 at the same step.

use articulate::robots::Puma560;
use articulate::runtime::control::{ComputedTorque, JointGains, JointState, PdGravity};
use articulate::runtime::nalgebra::SVector;
use articulate::runtime::sim::{self, step, Integrator};
use articulate::runtime::trajectory::{JointTrajectory, Limits};
use articulate::runtime::Robot;
use plotters::prelude::*;
use std::path::PathBuf;

const DT: f64 = 1e-3;

/// The tracking error `|q_d(t) − q(t)|` at each step under the torque law `torque`.
fn track(
    trajectory: &JointTrajectory<f64, 6>,
    end: f64,
    torque: impl Fn(&JointState<f64, 6>, f64) -> SVector<f64, 6>,
) -> Result<Vec<(f64, f64)>, sim::Error> {
    let mut state = JointState { q: trajectory.sample(0.0).q, qd: SVector::zeros() };
    (0..(end / DT).round() as usize)
        .map(|k| {
            let t = k as f64 * DT;
            let tau = torque(&state, t);
            step(&Puma560, Integrator::Rk4, t, DT, &mut state, |_, _| tau)?;
            Ok((t + DT, (trajectory.sample(t + DT).q - state.q).norm()))
        })
        .collect()
}

pub fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = match std::env::args().nth(1) {
        Some(path) => PathBuf::from(path),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/plots/tracking.svg"),
    };
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }

    let (q0, q1) = ([0.0, 0.8, 3.0, 0.0, 0.7, 0.0], [1.2, 0.3, 2.4, 0.8, 1.2, -0.6]);
    let trajectory = JointTrajectory::quintic_rest_to_rest(q0, q1, &Limits::new([1.0; 6], [3.0; 6])?)?;
    let end = trajectory.duration() + 1.0;
    println!(
        "quintic of {:.2} s (joint speed ≤ 1 rad/s, acceleration ≤ 3 rad/s²), then 1 s at rest",
        trajectory.duration()
    );

    // Same bandwidth, ω = 10 rad/s: PD gains scaled by the inertia at the start.
    let omega = 10.0;
    let m = Puma560.mass_matrix(&q0);
    let pd = PdGravity::new(JointGains::new(
        core::array::from_fn(|i| omega * omega * m[(i, i)]),
        core::array::from_fn(|i| 2.0 * omega * m[(i, i)]),
    )?);
    let ct = ComputedTorque::new(JointGains::from_natural_frequency(omega, 1.0)?);
    let pd_error = track(&trajectory, end, |s, t| pd.torque(&Puma560, s, &trajectory.sample(t)))?;
    let ct_error = track(&trajectory, end, |s, t| ct.torque(&Puma560, s, &trajectory.sample(t)))?;
    let worst = |e: &[(f64, f64)]| e.iter().map(|p| p.1).fold(0.0, f64::max);
    println!(
        "largest |q_d − q|: PD + gravity {:.2e} rad, computed torque {:.2e} rad",
        worst(&pd_error),
        worst(&ct_error)
    );

    let root = SVGBackend::new(&path, (900, 500)).into_drawing_area();
    root.fill(&WHITE)?;
    let floor = 1e-10;
    let mut chart = ChartBuilder::on(&root)
        .caption("PUMA 560 on a quintic, 1 kHz control: joint tracking error", ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..end, (floor..1.0).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc("|q_d − q| (rad)")
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .draw()?;
    for (error, name, colour) in [(&pd_error, "PD + gravity", RED), (&ct_error, "computed torque", BLUE)] {
        let points = error.iter().map(|&(t, e)| (t, e.max(floor)));
        chart
            .draw_series(LineSeries::new(points, colour.stroke_width(2)))?
            .label(name)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2)));
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    root.present()?;
    println!("wrote {}", path.display());
    Ok(())
}
