//! Figures of the steady-coiling reference: branches of the continuation (stable and
//! unstable parts, folds) with the DVT's ramps, and profiles along the thread, in
//! one or several panels side by side.

use super::figure::{self, Mark, X_AREA, Y_AREA};
use super::scale::tick_formatter;
use super::{ensure_font, plot_err};
use crate::error::Result;
use plotters::prelude::*;
use std::path::Path;

/// How a curve is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// A solid line, 2 px.
    Line,
    /// A thin line, 1 px.
    Thin,
    /// Filled dots.
    Points,
    /// Open circles, larger (fold points).
    Rings,
}

/// One curve; an empty label puts no legend entry.
pub struct Curve<'a> {
    /// Legend entry (empty: none).
    pub label: &'a str,
    /// Abscissae.
    pub x: &'a [f64],
    /// Ordinates, one per abscissa.
    pub y: &'a [f64],
    /// Colour.
    pub color: RGBColor,
    /// How it is drawn.
    pub style: Style,
}

/// One panel: axes labels and curves.
pub struct Panel<'a> {
    /// Label of the horizontal axis.
    pub xlabel: &'a str,
    /// Label of the vertical axis.
    pub ylabel: &'a str,
    /// The curves, drawn in order.
    pub curves: &'a [Curve<'a>],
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

/// Draw `panels` side by side (each 900 x 680 px) under `title`, with the
/// dimensionless note. Title, axis labels and legend entries take [`super::text`]
/// markup (`"H\u{302}"` for Ĥ).
pub fn panels(path: &Path, title: &str, panels: &[Panel]) -> Result<()> {
    ensure_font();
    let e = |err| plot_err(path, err);
    let w = 900 * panels.len().max(1) as u32;
    let root = BitMapBackend::new(path, (w, 720)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let body = figure::title(&root, title).map_err(e)?;
    let areas = body.split_evenly((1, panels.len().max(1)));
    for (area, p) in areas.iter().zip(panels) {
        let (x0, x1) = range(p.curves.iter().flat_map(|c| c.x.iter().copied()));
        let (y0, y1) = range(p.curves.iter().flat_map(|c| c.y.iter().copied()));
        let (fx, fy) = (tick_formatter(&(x0..x1)), tick_formatter(&(y0..y1)));
        let mut chart = ChartBuilder::on(area)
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
        for c in p.curves {
            let col = c.color;
            let pts: Vec<(f64, f64)> =
                c.x.iter()
                    .copied()
                    .zip(c.y.iter().copied())
                    .filter(|(a, b)| a.is_finite() && b.is_finite())
                    .collect();
            let mark = match c.style {
                Style::Line | Style::Thin => {
                    let wd = if c.style == Style::Line { 2 } else { 1 };
                    chart
                        .draw_series(LineSeries::new(pts, col.stroke_width(wd)))
                        .map_err(e)?;
                    Mark::Line(col, wd)
                }
                Style::Points => {
                    chart
                        .draw_series(pts.into_iter().map(|q| Circle::new(q, 3, col.filled())))
                        .map_err(e)?;
                    Mark::Dot(col, 4)
                }
                Style::Rings => {
                    chart
                        .draw_series(
                            pts.into_iter()
                                .map(|q| Circle::new(q, 6, col.stroke_width(2))),
                        )
                        .map_err(e)?;
                    Mark::Ring(col, 6)
                }
            };
            if !c.label.is_empty() {
                entries.push((mark, c.label.to_string()));
            }
        }
        let plot = figure::relative(area, chart.plotting_area().get_pixel_range());
        figure::describe_axes(area, &plot, (X_AREA, Y_AREA), p.xlabel, p.ylabel).map_err(e)?;
        figure::legend(area, (plot.0.start + 12, plot.1.start + 12), &entries).map_err(e)?;
    }
    figure::note(&root).map_err(e)?;
    root.present().map_err(e)
}

/// Split a branch into runs of consecutive points with the same flag (stable or
/// not), each run sharing its end points with its neighbours so that the line is
/// unbroken.
pub fn runs(x: &[f64], y: &[f64], flag: &[bool]) -> Vec<(Vec<f64>, Vec<f64>, bool)> {
    let mut out: Vec<(Vec<f64>, Vec<f64>, bool)> = Vec::new();
    for i in 0..x.len() {
        match out.last_mut() {
            Some(r) if r.2 == flag[i] => {
                r.0.push(x[i]);
                r.1.push(y[i]);
            }
            _ => {
                let mut r = (Vec::new(), Vec::new(), flag[i]);
                if i > 0 {
                    r.0.push(x[i - 1]);
                    r.1.push(y[i - 1]);
                }
                r.0.push(x[i]);
                r.1.push(y[i]);
                out.push(r);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_share_their_ends() {
        let r = runs(&[0.0, 1.0, 2.0, 3.0], &[0.0; 4], &[true, true, false, true]);
        assert_eq!(r.len(), 3);
        assert_eq!(r[0].0, vec![0.0, 1.0]);
        assert_eq!(r[1].0, vec![1.0, 2.0]);
        assert_eq!(r[2].0, vec![2.0, 3.0]);
    }
}
