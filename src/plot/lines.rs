//! Simple x-y line and point plots to PNG.

use super::figure::{self, Mark, X_AREA, Y_AREA};
use super::scale::tick_formatter;
use super::{ensure_font, plot_err};
use crate::error::Result;
use plotters::prelude::*;
use std::path::Path;

/// One series of an x-y plot.
pub struct Series<'a> {
    /// Legend text ([`super::text`] markup).
    pub label: &'a str,
    pub x: &'a [f64],
    pub y: &'a [f64],
    pub color: RGBColor,
    /// Draw points instead of a line.
    pub points: bool,
}

fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = 0.05 * (hi - lo).max(1e-12);
    (lo - pad, hi + pad)
}

/// Plot the series on common axes to a PNG file, with a legend (upper left) and
/// the dimensionless note. Title and axis descriptions take [`super::text`] markup
/// (`"H\u{302}"` for Ĥ).
pub fn xy_plot(
    path: &Path,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
) -> Result<()> {
    ensure_font();
    let e = |err| plot_err(path, err);
    let root = BitMapBackend::new(path, (1000, 680)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let body = figure::title(&root, title).map_err(e)?;
    let (x0, x1) = range(series.iter().flat_map(|s| s.x.iter().copied()));
    let (y0, y1) = range(series.iter().flat_map(|s| s.y.iter().copied()));
    let (fx, fy) = (tick_formatter(&(x0..x1)), tick_formatter(&(y0..y1)));
    let mut chart = ChartBuilder::on(&body)
        .margin(15)
        .margin_bottom(28)
        .x_label_area_size(X_AREA)
        .y_label_area_size(Y_AREA)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .light_line_style(RGBColor(238, 238, 238))
        .label_style(("sans-serif", figure::TICK))
        .draw()
        .map_err(e)?;
    let mut entries = Vec::new();
    for s in series {
        let c = s.color;
        let pts = s.x.iter().copied().zip(s.y.iter().copied());
        if s.points {
            chart
                .draw_series(pts.map(|p| Circle::new(p, 4, c.filled())))
                .map_err(e)?;
            entries.push((Mark::Dot(c, 5), s.label.to_string()));
        } else {
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                .map_err(e)?;
            entries.push((Mark::Line(c, 2), s.label.to_string()));
        }
    }
    let plot = figure::relative(&body, chart.plotting_area().get_pixel_range());
    figure::describe_axes(&body, &plot, (X_AREA, Y_AREA), xlabel, ylabel).map_err(e)?;
    figure::legend(&body, (plot.0.start + 12, plot.1.start + 12), &entries).map_err(e)?;
    figure::note(&root).map_err(e)?;
    root.present().map_err(e)
}
