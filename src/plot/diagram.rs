//! The phase diagram in the paper's colours: every analysis window of a sweep as a
//! dot at its `(H^, V^)`, coloured by its label (translated coiling red, meanders
//! blue, alternating loops green, double coiling pink, stretched coiling yellow,
//! double meanders purple, disorder grey, catenary black, W pattern yellow circled in
//! black, unclassified hollow), failed jobs marked by a cross where they stopped, and
//! the steady-coiling curve `Omega^_c(H^)` drawn underneath on the same `H^` axis.

use super::{ensure_font, plot_err};
use crate::analysis::Label;
use crate::analysis::coiling::CoilingCurve;
use crate::error::Result;
use crate::sweep::PatternRow;
use plotters::prelude::*;
use std::path::Path;

/// The paper's colour of a label.
pub fn label_colour(l: Label) -> RGBColor {
    match l {
        Label::TranslatedCoiling => RGBColor(220, 30, 30),
        Label::Meanders => RGBColor(30, 70, 220),
        Label::AlternatingLoops => RGBColor(30, 160, 50),
        Label::DoubleCoiling => RGBColor(245, 120, 200),
        Label::StretchedCoiling | Label::WPattern => RGBColor(240, 210, 0),
        Label::DoubleMeanders => RGBColor(130, 40, 170),
        Label::Disorder => RGBColor(150, 150, 150),
        Label::Catenary => RGBColor(0, 0, 0),
        Label::Unclassified => RGBColor(200, 200, 200),
    }
}

/// Draw `rows` (and the points `failures` where jobs stopped) into a PNG at `path`,
/// with `curve` underneath when given.
pub fn plot_phase_diagram(
    path: &Path,
    rows: &[PatternRow],
    failures: &[(f64, f64)],
    curve: Option<&CoilingCurve>,
    title: &str,
) -> Result<()> {
    ensure_font();
    let e = |err| plot_err(path, err);
    let pts = rows
        .iter()
        .map(|r| (r.h, r.v))
        .chain(failures.iter().copied());
    let (mut h0, mut h1, mut v0, mut v1) = super::scale::bounds(pts);
    let pad_h = ((h1 - h0) * 0.03).max(0.01);
    let pad_v = ((v1 - v0) * 0.05).max(0.002);
    h0 -= pad_h;
    h1 += pad_h;
    v0 = (v0 - pad_v).min(0.0);
    v1 += pad_v;
    let root = BitMapBackend::new(path, (1100, 950)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let (top, bottom) = root.split_vertically(if curve.is_some() { 650 } else { 950 });
    let (plot_area, legend_area) = top.split_horizontally(880);
    let mut chart = ChartBuilder::on(&plot_area)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(h0..h1, v0..v1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("fall height H")
        .y_desc("belt speed V")
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(e)?;
    for l in Label::ALL {
        let c = label_colour(l);
        let sel = rows.iter().filter(|r| r.label == l).map(|r| (r.h, r.v));
        match l {
            Label::Unclassified => {
                chart
                    .draw_series(sel.map(|p| Circle::new(p, 3, c.stroke_width(1))))
                    .map_err(e)?;
            }
            Label::WPattern => {
                chart
                    .draw_series(sel.clone().map(|p| Circle::new(p, 4, c.filled())))
                    .map_err(e)?;
                chart
                    .draw_series(sel.map(|p| Circle::new(p, 6, BLACK.stroke_width(2))))
                    .map_err(e)?;
            }
            _ => {
                chart
                    .draw_series(sel.map(|p| Circle::new(p, 3, c.filled())))
                    .map_err(e)?;
            }
        }
    }
    chart
        .draw_series(
            failures
                .iter()
                .map(|&p| Cross::new(p, 7, RGBColor(255, 120, 0).stroke_width(3))),
        )
        .map_err(e)?;
    // Legend with counts.
    let mut y = 60;
    for l in Label::ALL {
        let n = rows.iter().filter(|r| r.label == l).count();
        if n == 0 {
            continue;
        }
        let c = label_colour(l);
        legend_area
            .draw(&Circle::new((15, y), 6, c.filled()))
            .map_err(e)?;
        if l == Label::WPattern {
            legend_area
                .draw(&Circle::new((15, y), 8, BLACK.stroke_width(2)))
                .map_err(e)?;
        }
        legend_area
            .draw(&Text::new(
                format!("{} ({n})", l.name().replace('_', " ")),
                (28, y - 8),
                ("sans-serif", 14),
            ))
            .map_err(e)?;
        y += 26;
    }
    if !failures.is_empty() {
        legend_area
            .draw(&Cross::new(
                (15, y),
                7,
                RGBColor(255, 120, 0).stroke_width(3),
            ))
            .map_err(e)?;
        legend_area
            .draw(&Text::new("job failed", (28, y - 8), ("sans-serif", 14)))
            .map_err(e)?;
    }
    if let Some(c) = curve {
        let (plot_b, _) = bottom.split_horizontally(880);
        let pts: Vec<Vec<(f64, f64)>> = c
            .branches
            .iter()
            .map(|b| {
                b.points
                    .iter()
                    .filter(|p| p.0 >= h0 && p.0 <= h1)
                    .copied()
                    .collect()
            })
            .collect();
        let wmax = pts
            .iter()
            .flatten()
            .map(|p| p.1)
            .fold(0.0, f64::max)
            .max(0.1)
            * 1.1;
        let mut ch = ChartBuilder::on(&plot_b)
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(h0..h1, 0.0..wmax)
            .map_err(e)?;
        ch.configure_mesh()
            .x_desc("fall height H")
            .y_desc("steady coiling Omega_c")
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(e)?;
        for (b, line) in c.branches.iter().zip(&pts) {
            let colour = if b.direction == "down" {
                RGBColor(30, 70, 220)
            } else {
                RGBColor(220, 30, 30)
            };
            ch.draw_series(line.iter().map(|&p| Circle::new(p, 2, colour.filled())))
                .map_err(e)?
                .label(format!("Omega_c, {}", b.direction))
                .legend(move |(x, y)| Circle::new((x, y), 4, colour.filled()));
        }
        ch.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}
