//! What the mobile-robot examples share: where the SVGs go and the plot ranges.

use std::ops::Range;
use std::path::PathBuf;

/// The directory given as the first argument, or `target/plots/`; created.
pub fn output_dir() -> std::io::Result<PathBuf> {
    let dir = std::env::args().nth(1).map_or_else(|| PathBuf::from("target/plots"), PathBuf::from);
    std::fs::create_dir_all(&dir)?;
    Ok(dir)
}

/// Ranges holding every point with a margin, stretched to the aspect ratio
/// `width / height` of the plot so that circles look round.
pub fn equal_axes(points: impl IntoIterator<Item = (f64, f64)>, aspect: f64) -> (Range<f64>, Range<f64>) {
    let (mut lo, mut hi) = ((f64::INFINITY, f64::INFINITY), (f64::NEG_INFINITY, f64::NEG_INFINITY));
    for (x, y) in points {
        lo = (lo.0.min(x), lo.1.min(y));
        hi = (hi.0.max(x), hi.1.max(y));
    }
    let margin = 0.1 * (hi.0 - lo.0).max(hi.1 - lo.1);
    let (cx, cy) = ((lo.0 + hi.0) / 2.0, (lo.1 + hi.1) / 2.0);
    let half_height = ((hi.1 - lo.1) / 2.0 + margin).max(((hi.0 - lo.0) / 2.0 + margin) / aspect);
    let half_width = half_height * aspect;
    (cx - half_width..cx + half_width, cy - half_height..cy + half_height)
}

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

pub type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

/// A chart of the plane in metres.
pub type PlaneChart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A captioned x–y chart (metres) on `area` over the given ranges, its mesh drawn.
pub fn plane_chart<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    caption: &str,
    ranges: (Range<f64>, Range<f64>),
) -> Result<PlaneChart<'a, 'b>> {
    chart(area, caption, ranges, ("x (m)", "y (m)"))
}

/// A captioned chart on `area` over the given ranges with axis labels, its mesh drawn.
pub fn chart<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    caption: &str,
    (xs, ys): (Range<f64>, Range<f64>),
    (x_desc, y_desc): (&str, &str),
) -> Result<PlaneChart<'a, 'b>> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(xs, ys)?;
    chart.configure_mesh().x_desc(x_desc).y_desc(y_desc).draw()?;
    Ok(chart)
}

/// The legend's sample of a line of `color`.
pub fn legend_line(color: RGBColor) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
}

/// The legend of the labelled series, boxed, at `position`.
pub fn draw_legend<'a, 'b: 'a>(chart: &mut PlaneChart<'a, 'b>, position: SeriesLabelPosition) -> Result<()> {
    chart.configure_series_labels().position(position).background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    Ok(())
}
