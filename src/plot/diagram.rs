//! The phase diagram in the paper's colours: every analysis window of a sweep as a
//! dot at its `(Ĥ, V̂)`, coloured by its label (translated coiling red, meanders
//! blue, alternating loops green, double coiling pink, stretched coiling yellow,
//! double meanders purple, disorder grey, catenary black, W pattern yellow circled in
//! black; side kicks, which the paper does not draw, cyan; unclassified hollow), failed jobs marked by a cross where they stopped, and
//! the steady-coiling curve `Ω̂_c(Ĥ)` drawn underneath on the same `Ĥ` axis.

use super::figure::{self, Mark, X_AREA, Y_AREA};
use super::scale::tick_formatter;
use super::text::{H_HAT, OMEGA_C, V_HAT};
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
        // Not in the paper's diagrams: a colour none of its patterns uses.
        Label::SideKicks => RGBColor(0, 175, 190),
        Label::Disorder => RGBColor(150, 150, 150),
        Label::Catenary => RGBColor(0, 0, 0),
        // Drawn hollow: a darker grey than disorder's filled dots stays visible.
        Label::Unclassified => RGBColor(140, 140, 140),
    }
}

const FAILED: RGBColor = RGBColor(255, 120, 0);

/// The colour of a coiling-curve branch (`direction` "up" red, "down" blue).
fn branch_colour(direction: &str) -> RGBColor {
    if direction == "down" {
        RGBColor(30, 70, 220)
    } else {
        RGBColor(220, 30, 30)
    }
}

/// How a branch's direction reads in a legend.
fn branch_name(direction: &str) -> String {
    match direction {
        "up" => format!("{OMEGA_C}, {H_HAT} increasing"),
        "down" => format!("{OMEGA_C}, {H_HAT} decreasing"),
        "" => OMEGA_C.to_string(),
        d => format!("{OMEGA_C}, {d}"),
    }
}

/// Draw `rows` (and the points `failures` where jobs stopped) into a PNG at `path`,
/// with `curve` underneath when given. `title` takes [`super::text`] markup.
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
    let (width, height) = (1200u32, if curve.is_some() { 1040 } else { 760 });
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let body = figure::title(&root, title).map_err(e)?;
    let body = body.margin(0, 24, 0, 0);
    let (top, bottom) = body.split_vertically(if curve.is_some() { 660 } else { 720 });
    let plot_w = 900;
    let (plot_area, legend_area) = top.split_horizontally(plot_w);
    let (fh, fv) = (tick_formatter(&(h0..h1)), tick_formatter(&(v0..v1)));
    let mut chart = ChartBuilder::on(&plot_area)
        .margin(10)
        .x_label_area_size(X_AREA)
        .y_label_area_size(Y_AREA)
        .build_cartesian_2d(h0..h1, v0..v1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_label_formatter(&fh)
        .y_label_formatter(&fv)
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(RGBColor(225, 225, 225))
        .label_style(("sans-serif", figure::TICK))
        .draw()
        .map_err(e)?;
    for l in Label::ALL {
        let c = label_colour(l);
        let sel = rows.iter().filter(|r| r.label == l).map(|r| (r.h, r.v));
        match l {
            Label::Unclassified => {
                chart
                    .draw_series(sel.map(|p| Circle::new(p, 4, c.stroke_width(1))))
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
                    .draw_series(sel.map(|p| Circle::new(p, 4, c.filled())))
                    .map_err(e)?;
            }
        }
    }
    chart
        .draw_series(
            failures
                .iter()
                .map(|&p| Cross::new(p, 7, FAILED.stroke_width(3))),
        )
        .map_err(e)?;
    let plot = figure::relative(&plot_area, chart.plotting_area().get_pixel_range());
    figure::describe_axes(
        &plot_area,
        &plot,
        (X_AREA, Y_AREA),
        &format!("fall height {H_HAT}"),
        &format!("belt speed {V_HAT}"),
    )
    .map_err(e)?;
    // Legend with counts, and what a dot is.
    let mut entries: Vec<(Mark, String)> = Vec::new();
    for l in Label::ALL {
        let n = rows.iter().filter(|r| r.label == l).count();
        if n == 0 {
            continue;
        }
        let c = label_colour(l);
        let mark = match l {
            Label::WPattern => Mark::RingedDot(c, 5),
            Label::Unclassified => Mark::Ring(c, 5),
            _ => Mark::Dot(c, 6),
        };
        entries.push((mark, format!("{} ({n})", l.name().replace('_', " "))));
    }
    if !failures.is_empty() {
        entries.push((
            Mark::Cross(FAILED),
            format!("job failed ({})", failures.len()),
        ));
    }
    figure::legend(&legend_area, (6, plot.1.start), &entries).map_err(e)?;
    let (_, lh) = figure::legend_size(&entries);
    let about = [
        (Mark::None, "one dot: one analysis".to_string()),
        (Mark::None, "window, at its mean".to_string()),
        (Mark::None, format!("({H_HAT}, {V_HAT}); count in ( )")),
    ];
    figure::legend(&legend_area, (6, plot.1.start + lh + 14), &about).map_err(e)?;
    if let Some(c) = curve {
        let (plot_b, _) = bottom.split_horizontally(plot_w);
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
        let fw = tick_formatter(&(0.0..wmax));
        let mut ch = ChartBuilder::on(&plot_b)
            .margin(10)
            .x_label_area_size(X_AREA)
            .y_label_area_size(Y_AREA)
            .build_cartesian_2d(h0..h1, 0.0..wmax)
            .map_err(e)?;
        ch.configure_mesh()
            .x_label_formatter(&fh)
            .y_label_formatter(&fw)
            .y_labels(6)
            .light_line_style(WHITE.mix(0.0))
            .bold_line_style(RGBColor(225, 225, 225))
            .label_style(("sans-serif", figure::TICK))
            .draw()
            .map_err(e)?;
        let mut entries = Vec::new();
        for (b, line) in c.branches.iter().zip(&pts) {
            let colour = branch_colour(&b.direction);
            ch.draw_series(line.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                .map_err(e)?;
            entries.push((Mark::Dot(colour, 4), branch_name(&b.direction)));
        }
        let pb = figure::relative(&plot_b, ch.plotting_area().get_pixel_range());
        figure::describe_axes(
            &plot_b,
            &pb,
            (X_AREA, Y_AREA),
            &format!("fall height {H_HAT}"),
            &format!("steady coiling {OMEGA_C}"),
        )
        .map_err(e)?;
        // Lower right: the curve rises with the height.
        let (lw, lh) = figure::legend_size(&entries);
        figure::legend(&plot_b, (pb.0.end - lw - 12, pb.1.end - lh - 10), &entries).map_err(e)?;
    }
    figure::note(&root).map_err(e)?;
    root.present().map_err(e)?;
    Ok(())
}
