//! Safe control by quadratic programs, drawn: a unicycle driven to the origin
//! past three discs by the CLF-CBF QP, which stalls beside the goal (Brockett),
//! and by the polar stabiliser under the CBF safety filter, which reaches it
//! (their paths; the CLF-CBF QP's barriers `hᵢ(t)` and CLF `V(t)`), and eight
//! robots swapping places across a circle under pairwise barrier certificates.
//!
//! ```sh
//! cargo run --example cbf            # writes target/plots/cbf_unicycle.svg, cbf_margins.svg, cbf_swap.svg
//! cargo run --example cbf -- DIR     # into DIR
//! ```

mod plots;

use articulate::runtime::affine::rk4_step;
use articulate::runtime::cbf::{
    Barrier, BarrierCertificate, ClfCbfQp, DiscAhead, LieDerivatives, SafetyFilter, StateFunction,
};
use articulate::runtime::mobile::stabilise::{saturate, Polar, PolarGains, Stabiliser};
use articulate::runtime::mobile::Unicycle;
use nalgebra::{Matrix2, RealField, Rotation2, SVector, Vector2, Vector3};
use plotters::prelude::*;
use std::path::Path;

use plots::Result;

/// `V = x² + y² + θ²`
struct Squared;
impl StateFunction<3> for Squared {
    fn value<T: RealField + Copy>(&self, x: &SVector<T, 3>) -> T {
        x.norm_squared()
    }
}

const DT: f64 = 0.01;
const COLORS: [RGBColor; 8] = [RED, BLUE, GREEN, MAGENTA, CYAN, BLACK, RGBColor(255, 140, 0), RGBColor(128, 0, 128)];

pub fn main() -> Result<()> {
    run(&plots::output_dir()?)
}

/// Writes the three SVGs into `dir`.
pub fn run(dir: &Path) -> Result<()> {
    let discs = [(-3.0, 0.1, 0.4), (-1.8, -0.25, 0.35), (-0.9, -0.55, 0.25)].map(|(x, y, radius)| DiscAhead {
        centre: Vector2::new(x, y),
        radius,
        ahead: 0.2,
    });
    let path = unicycle_past(&discs)?;
    let margins: Vec<[f64; 3]> = path.iter().map(|x| discs.each_ref().map(|d| d.clearance(x))).collect();
    let smallest = (0..3).map(|i| margins.iter().map(|m| m[i]).fold(f64::INFINITY, f64::min));
    let end = path[path.len() - 1];
    println!(
        "unicycle past three discs: smallest clearances ‖p − o‖² − r² {:.4?} m², rest at ({:.1e}, {:.4}, {:.1e})",
        smallest.collect::<Vec<_>>(),
        end.x,
        end.y,
        end.z
    );
    let stabilised = stabilised_past(&discs)?;
    let end = stabilised[stabilised.len() - 1];
    let smallest = (0..3).map(|i| stabilised.iter().map(|x| discs[i].clearance(x)).fold(f64::INFINITY, f64::min));
    println!(
        "polar stabiliser under the CBF filter: smallest clearances {:.4?} m², end ({:.1e}, {:.1e}, {:.1e})",
        smallest.collect::<Vec<_>>(),
        end.x,
        end.y,
        end.z
    );
    let file = dir.join("cbf_unicycle.svg");
    draw_unicycle(
        &file,
        &[("CLF-CBF QP", &path, BLUE), ("polar stabiliser + CBF filter", &stabilised, RGBColor(0, 150, 0))],
        &discs,
    )?;
    println!("wrote {}", file.display());
    let file = dir.join("cbf_margins.svg");
    draw_margins(&file, &path, &margins)?;
    println!("wrote {}", file.display());

    let (tracks, closest) = swap()?;
    let error = tracks.iter().map(|t| (t[t.len() - 1] + t[0]).norm()).fold(0.0, f64::max);
    println!("eight robots swap: closest approach {closest:.4} m (Dₛ = 0.3 m), worst final error {error:.1e} m");
    let file = dir.join("cbf_swap.svg");
    draw_swap(&file, &tracks)?;
    println!("wrote {}", file.display());
    Ok(())
}

/// `steps` RK4 steps of `DT` from `(−4, 0, 0)`, the input held over each step
/// `control(x, barriers)` of the state and the three discs' barriers (`α(h) = 2h`).
fn past(
    discs: &[DiscAhead; 3],
    steps: usize,
    mut control: impl FnMut(&Vector3<f64>, &[Barrier<f64, 2>]) -> Result<Vector2<f64>>,
) -> Result<Vec<Vector3<f64>>> {
    let mut path = vec![Vector3::new(-4.0, 0.0, 0.0)];
    for _ in 0..steps {
        let x = path[path.len() - 1];
        let mut barriers = Vec::new();
        for disc in discs {
            barriers.push(LieDerivatives::of(&Unicycle, disc, &x)?.barrier(2.0));
        }
        let u = control(&x, &barriers)?;
        path.push(rk4_step(&Unicycle, 0.0, &x, DT, |_, _| u));
    }
    Ok(path)
}

/// The CLF-CBF QP's closed loop for 10 s.
fn unicycle_past(discs: &[DiscAhead; 3]) -> Result<Vec<Vector3<f64>>> {
    let bounds = (Vector2::new(-1.0, -3.0), Vector2::new(1.0, 3.0));
    let mut controller =
        ClfCbfQp::<f64, 2, 3, 4>::new(Matrix2::new(1.0, 0.0, 0.0, 0.5), 10.0, 1.0, bounds, Vector2::zeros());
    past(discs, 1000, |x, barriers| {
        let clf = LieDerivatives::of(&Unicycle, &Squared, x)?.lyapunov();
        Ok(controller.control(&clf, barriers)?.u)
    })
}

/// The polar stabiliser (goal the origin), scaled into `|v| ≤ 1`, `|ω| ≤ 3`, under
/// the CBF safety filter with cheap turns (`H = diag(1, 0.01)`), for 30 s.
fn stabilised_past(discs: &[DiscAhead; 3]) -> Result<Vec<Vector3<f64>>> {
    let limits = Vector2::new(1.0, 3.0);
    let weight = Matrix2::new(1.0, 0.0, 0.0, 0.01);
    let mut filter = SafetyFilter::<f64, 2, 3>::new(weight, -limits, limits, Vector2::zeros());
    let law = Polar::new(Vector3::zeros(), PolarGains::default())?;
    past(discs, 3000, |x, barriers| Ok(filter.filter(&saturate(&law.twist(0.0, x), &limits), barriers)?.u))
}

/// Eight single integrators from a circle of radius 1.5 m to the opposite
/// points, `u_nom = R(0.3) (goal − p)`; every robot's track and the closest approach.
fn swap() -> Result<(Vec<Vec<Vector2<f64>>>, f64)> {
    let mut certificate = BarrierCertificate::<f64, 16, 28>::new(0.3, 5.0, 0.5)?;
    let mut positions = SVector::<f64, 16>::from_iterator((0..8).flat_map(|i| {
        let angle = std::f64::consts::TAU * i as f64 / 8.0;
        [1.5 * angle.cos(), 1.5 * angle.sin()]
    }));
    let goals = -positions;
    let turn = Rotation2::new(0.3);
    let mut tracks = vec![Vec::new(); 8];
    let mut closest = f64::INFINITY;
    for _ in 0..1500 {
        for (i, track) in tracks.iter_mut().enumerate() {
            track.push(BarrierCertificate::<f64, 16, 28>::robot(&positions, i).expect("eight robots"));
        }
        let error = goals - positions;
        let nominal = SVector::<f64, 16>::from_iterator((0..8).flat_map(|i| {
            let u = turn * BarrierCertificate::<f64, 16, 28>::robot(&error, i).expect("eight robots");
            [u.x, u.y]
        }));
        positions += certificate.filter(&positions, &nominal).u * DT;
        let h = certificate.barriers(&positions).min();
        closest = closest.min((h + 0.09).sqrt());
    }
    Ok((tracks, closest))
}

/// The circle of `centre` and `radius` as a closed polyline.
fn circle(centre: Vector2<f64>, radius: f64) -> Vec<(f64, f64)> {
    (0..=90)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 90.0;
            (centre.x + radius * a.cos(), centre.y + radius * a.sin())
        })
        .collect()
}

/// The axle's paths, each with its end marked.
fn draw_unicycle(file: &Path, paths: &[(&str, &Vec<Vector3<f64>>, RGBColor)], discs: &[DiscAhead; 3]) -> Result<()> {
    let root = SVGBackend::new(file, (900, 500)).into_drawing_area();
    root.fill(&WHITE)?;
    let points = paths.iter().flat_map(|(_, p, _)| p.iter().map(|x| (x.x, x.y))).chain([(-4.0, 0.8), (0.3, -1.4)]);
    let ranges = plots::equal_axes(points, 860.0 / 420.0);
    let caption = "unicycle from (−4, 0, 0) to the origin past three discs";
    let mut chart = plots::plane_chart(&root, caption, ranges)?;
    for disc in discs {
        chart.draw_series(std::iter::once(Polygon::new(circle(disc.centre, disc.radius), RED.mix(0.3))))?;
    }
    for &(label, path, color) in paths {
        chart
            .draw_series(LineSeries::new(path.iter().map(|x| (x.x, x.y)), color.stroke_width(2)))?
            .label(label)
            .legend(plots::legend_line(color));
        let end = path[path.len() - 1];
        chart.draw_series(std::iter::once(Circle::new((end.x, end.y), 4, color.filled())))?;
    }
    plots::draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present()?;
    Ok(())
}

/// The three clearances and `V` against time, in two panels.
fn draw_margins(file: &Path, path: &[Vector3<f64>], margins: &[[f64; 3]]) -> Result<()> {
    let root = SVGBackend::new(file, (900, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, bottom) = root.split_vertically(350);
    let end = (path.len() - 1) as f64 * DT;
    let highest = margins.iter().flatten().fold(0.0f64, |a, &b| a.max(b));
    let caption = "barriers hᵢ(t) = ‖(x, y) − oᵢ‖² − rᵢ² ≥ 0";
    let mut chart = plots::chart(&top, caption, (0.0..end, 0.0..highest * 1.05), ("t (s)", "h (m²)"))?;
    for (i, color) in COLORS[..3].iter().enumerate() {
        let series = margins.iter().enumerate().map(|(k, m)| (k as f64 * DT, m[i]));
        chart
            .draw_series(LineSeries::new(series, color.stroke_width(2)))?
            .label(format!("disc {}", i + 1))
            .legend(plots::legend_line(*color));
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    let v0 = path[0].norm_squared();
    let mut chart = plots::chart(&bottom, "CLF V(t) = x² + y² + θ²", (0.0..end, 0.0..v0 * 1.05), ("t (s)", "V"))?;
    let series = path.iter().enumerate().map(|(k, x)| (k as f64 * DT, x.norm_squared()));
    chart.draw_series(LineSeries::new(series, BLUE.stroke_width(2)))?;
    root.present()?;
    Ok(())
}

fn draw_swap(file: &Path, tracks: &[Vec<Vector2<f64>>]) -> Result<()> {
    let root = SVGBackend::new(file, (700, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let ranges = plots::equal_axes(tracks.iter().flatten().map(|p| (p.x, p.y)), 660.0 / 620.0);
    let mut chart = plots::plane_chart(&root, "eight robots swap under barrier certificates (Dₛ = 0.3 m)", ranges)?;
    for (track, color) in tracks.iter().zip(COLORS) {
        chart.draw_series(LineSeries::new(track.iter().map(|p| (p.x, p.y)), color.stroke_width(2)))?;
        // the robot's safety disc (radius Dₛ / 2) at start and every 1.5 s
        for p in track.iter().step_by(150) {
            chart.draw_series(std::iter::once(PathElement::new(circle(*p, 0.15), color.mix(0.5))))?;
        }
    }
    root.present()?;
    Ok(())
}
