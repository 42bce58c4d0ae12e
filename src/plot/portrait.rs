//! The frequency portrait: principal peaks of x (red) and y (blue) of every window
//! against the control parameter that varies (`Ĥ`, or `V̂`), as in the paper's
//! frequency-content figure along the line AB, with `Ω̂_c` and its multiples.

use super::analysis::{BROWN, MARGIN, MULTIPLES, NOTE_H, X_RED, Y_BLUE, multiple_name};
use super::figure::{self, Mark, X_AREA, Y_AREA};
use super::scale::tick_formatter;
use super::text::{H_HAT, OMEGA, OMEGA_C, Txt, V_HAT};
use super::{ensure_font, plot_err};
use crate::analysis::coiling::OmegaC;
use crate::analysis::portrait::{Control, portrait_points};
use crate::analysis::report::{Analysis, WindowResult};
use crate::error::Result;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use std::path::Path;

/// Colour of a second steady-coiling branch.
const TAN: RGBColor = RGBColor(200, 150, 90);

/// The reference curves of a portrait: the `Ω̂_c` line whose multiples are drawn
/// (`primary`, the steady-coiling branch of the ramp's direction) and, where
/// another branch differs from it by more than 2%, that branch's `Ω̂_c` alone.
struct References {
    primary: Vec<(f64, f64)>,
    primary_name: String,
    others: Vec<(Vec<(f64, f64)>, String)>,
}

fn references(a: &Analysis, control: Control, oc: &OmegaC, p0: f64, p1: f64) -> References {
    let mut r = References {
        primary: Vec::new(),
        primary_name: OMEGA_C.to_string(),
        others: Vec::new(),
    };
    let steps = 300;
    let grid: Vec<f64> = (0..=steps)
        .map(|i| p0 + (p1 - p0) * i as f64 / steps as f64)
        .collect();
    match (oc, control) {
        (OmegaC::Curve(c), Control::Height) if !c.branches.is_empty() => {
            let rising = a.windows.last().map(|w| w.h) >= a.windows.first().map(|w| w.h);
            let dir = if rising { "up" } else { "down" };
            let k = c
                .branches
                .iter()
                .position(|b| b.direction == dir)
                .unwrap_or(0);
            let on = |b: &crate::analysis::coiling::Branch, h: f64| {
                let (lo, hi) = (b.points[0].0, b.points[b.points.len() - 1].0);
                h >= lo && h <= hi
            };
            let main = &c.branches[k];
            r.primary = grid
                .iter()
                .filter(|&&h| on(main, h))
                .map(|&h| (h, main.at(h)))
                .collect();
            r.primary_name = branch_label(&main.direction);
            for (j, b) in c.branches.iter().enumerate().filter(|(j, _)| *j != k) {
                // Only where it differs: split into runs of differing points.
                let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
                for &h in grid.iter().filter(|&&h| on(b, h)) {
                    let (w, w0) = (b.at(h), main.at(h));
                    if (w - w0).abs() > 0.02 * w0.abs() {
                        runs.last_mut().unwrap().push((h, w));
                    } else if !runs.last().unwrap().is_empty() {
                        runs.push(Vec::new());
                    }
                }
                let _ = j;
                for run in runs.into_iter().filter(|r| r.len() > 1) {
                    r.others.push((run, branch_label(&b.direction)));
                }
            }
        }
        _ => {
            // A constant, or a belt-speed ramp at one height: the value most windows
            // were matched with, the other candidates alone.
            let h = a.windows.iter().map(|w| w.h).sum::<f64>() / a.windows.len().max(1) as f64;
            let cands = oc.candidates(h);
            let used = |c: f64| {
                a.windows
                    .iter()
                    .filter(|w| w.omega_c.is_some_and(|u| (u - c).abs() <= 1e-9 * c.abs()))
                    .count()
            };
            if let Some(&main) = cands.iter().max_by_key(|&&c| used(c)) {
                r.primary = vec![(p0, main), (p1, main)];
                for &c in cands
                    .iter()
                    .filter(|&&c| (c - main).abs() > 0.02 * main.abs())
                {
                    r.others
                        .push((vec![(p0, c), (p1, c)], format!("{OMEGA_C}, other branch")));
                }
            }
        }
    }
    r
}

/// How a coiling-curve branch is named in a portrait's legend.
fn branch_label(direction: &str) -> String {
    match direction {
        "up" => format!("{OMEGA_C} ({H_HAT} increasing)"),
        "down" => format!("{OMEGA_C} ({H_HAT} decreasing)"),
        _ => OMEGA_C.to_string(),
    }
}

/// Marker radius (pixels) of a portrait peak of relative amplitude `rel` (0.1 to 1).
fn marker_radius(rel: f64) -> i32 {
    (2.0 + 4.0 * rel.clamp(0.0, 1.0)).round() as i32
}

/// Frequency portrait: principal peaks of x (red) and y (blue) of every window against
/// the control parameter, marker size growing with the peak's amplitude relative to
/// its window's largest, with `Ω̂_c` (solid brown) and its multiples (dashed, each
/// labelled with its ratio at the right), drawn once, from the steady-coiling branch
/// of the ramp's direction; another branch is drawn alone (light, solid) where it
/// differs.
pub fn plot_portrait(path: &Path, a: &Analysis, control: Control, oc: &OmegaC) -> Result<()> {
    ensure_font();
    let pts = portrait_points(a, control);
    let e = |err| plot_err(path, err);
    let param = |w: &WindowResult| match control {
        Control::Height => w.h,
        Control::BeltSpeed => w.v,
    };
    let (p0, p1) = a
        .windows
        .iter()
        .map(param)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
    if p1.is_nan() || p0.is_nan() || p1 <= p0 {
        return Ok(());
    }
    let refs = references(a, control, oc, p0, p1);
    let wmax_pts = pts.iter().map(|p| p.omega).fold(0.0, f64::max);
    let wmax_ref = refs
        .primary
        .iter()
        .chain(refs.others.iter().flat_map(|o| o.0.iter()))
        .map(|p| p.1)
        .fold(0.0, f64::max);
    let wmax = (1.05 * wmax_pts).max(2.1 * wmax_ref).max(1e-9);
    let root = BitMapBackend::new(path, (1300, 800)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let body = figure::title(
        &root,
        &format!(
            "Frequency portrait: principal peaks of x and y against {}",
            match control {
                Control::Height => H_HAT,
                Control::BeltSpeed => V_HAT,
            }
        ),
    )
    .map_err(e)?;
    let body = body.margin(0, NOTE_H, 0, 0);
    let (plot_area, side) = body.split_horizontally(1000);
    let (xdesc, fx) = match control {
        Control::Height => (format!("fall height {H_HAT}"), tick_formatter(&(p0..p1))),
        Control::BeltSpeed => (format!("belt speed {V_HAT}"), tick_formatter(&(p0..p1))),
    };
    let fy = tick_formatter(&(0.0..wmax));
    let mut chart = ChartBuilder::on(&plot_area)
        .margin(MARGIN)
        .margin_right(60)
        .x_label_area_size(X_AREA)
        .y_label_area_size(Y_AREA)
        .build_cartesian_2d(p0..p1, 0.0..wmax)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .light_line_style(WHITE)
        .bold_line_style(RGBColor(230, 230, 230))
        .label_style(("sans-serif", figure::TICK))
        .draw()
        .map_err(e)?;
    let plot = figure::relative(&plot_area, chart.plotting_area().get_pixel_range());
    // Reference lines; each multiple labelled at its right end.
    let line = &refs.primary;
    let ratio = Txt::new(16.0).color(BROWN).anchor(HPos::Left, VPos::Center);
    let mut last_y = i32::MIN;
    for m in MULTIPLES {
        let scaled: Vec<(f64, f64)> = line.iter().map(|&(x, y)| (x, y * m)).collect();
        if m == 1.0 {
            chart
                .draw_series(LineSeries::new(
                    scaled.iter().copied(),
                    BROWN.stroke_width(3),
                ))
                .map_err(e)?;
        } else {
            chart
                .draw_series(std::iter::once(DashedPathElement::new(
                    scaled.clone(),
                    6,
                    5,
                    BROWN.stroke_width(1),
                )))
                .map_err(e)?;
        }
        if let Some(&(x, y)) = scaled.last()
            && y < wmax
        {
            let (bx, by) = plot_area.get_base_pixel();
            let (px, py) = chart.backend_coord(&(x, y));
            let py = py - by;
            // Skip a label that would overlap the one below it.
            if (py - last_y).abs() >= 16 || last_y == i32::MIN {
                let name = if m == 1.0 { OMEGA_C } else { multiple_name(m) };
                ratio.draw(&plot_area, (px - bx + 6, py), name).map_err(e)?;
                last_y = py;
            }
        }
    }
    for (other, _) in &refs.others {
        chart
            .draw_series(LineSeries::new(other.iter().copied(), TAN.stroke_width(3)))
            .map_err(e)?;
    }
    for (is_y, c) in [(false, X_RED.mix(1.0)), (true, Y_BLUE.mix(0.75))] {
        chart
            .draw_series(pts.iter().filter(|p| p.is_y == is_y).map(|p| {
                Circle::new(
                    (p.param, p.omega),
                    marker_radius(p.rel_amplitude),
                    c.filled(),
                )
            }))
            .map_err(e)?;
    }
    figure::describe_axes(
        &plot_area,
        &plot,
        (X_AREA, Y_AREA),
        &xdesc,
        &format!("peak frequency {OMEGA}"),
    )
    .map_err(e)?;
    let mut entries = vec![
        (Mark::Dot(X_RED, 5), "peaks of x (longitudinal)".to_string()),
        (Mark::Dot(Y_BLUE, 5), "peaks of y (transverse)".to_string()),
    ];
    if refs.primary.is_empty() {
        entries.push((Mark::None, format!("{OMEGA_C} unknown")));
    } else {
        entries.push((Mark::Line(BROWN, 3), refs.primary_name.clone()));
        entries.push((
            Mark::Dashed(BROWN, 1),
            "its multiples, ratio at right".to_string(),
        ));
    }
    let mut seen: Vec<String> = Vec::new();
    for (_, name) in &refs.others {
        if !seen.contains(name) {
            seen.push(name.clone());
            entries.push((Mark::Line(TAN, 3), name.clone()));
        }
    }
    figure::legend(&side, (4, plot.1.start), &entries).map_err(e)?;
    let (_, lh) = figure::legend_size(&entries);
    let sizes = [
        (Mark::None, "marker size: amplitude relative".to_string()),
        (Mark::None, "to the window's largest peak".to_string()),
        (
            Mark::Dot(RGBColor(90, 90, 90), marker_radius(0.1)),
            "0.1 (smallest drawn)".to_string(),
        ),
        (
            Mark::Dot(RGBColor(90, 90, 90), marker_radius(0.5)),
            "0.5".to_string(),
        ),
        (
            Mark::Dot(RGBColor(90, 90, 90), marker_radius(1.0)),
            "1 (the largest)".to_string(),
        ),
    ];
    figure::legend(&side, (4, plot.1.start + lh + 14), &sizes).map_err(e)?;
    figure::note(&root).map_err(e)?;
    root.present().map_err(e)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marker_sizes_grow_with_the_amplitude() {
        assert_eq!(marker_radius(0.1), 2);
        assert_eq!(marker_radius(0.5), 4);
        assert_eq!(marker_radius(1.0), 6);
    }
}
