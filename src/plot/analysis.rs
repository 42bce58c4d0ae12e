//! PNG plots of the pattern analysis: contact point in the nozzle frame, trace on the
//! belt, spectra (x red, y blue, as in the paper) and the frequency portrait
//! ([`super::portrait`]) with `Ω̂_c` and its multiples.

use super::figure::{self, Mark, X_AREA, Y_AREA};
use super::scale::{bounds, tick_formatter};
use super::text::{H_HAT, OMEGA, OMEGA_C, Txt, V_HAT};
use super::{ensure_font, plot_err};
use crate::analysis::coiling::OmegaC;
use crate::analysis::record::ContactRecord;
use crate::analysis::report::{Analysis, Spectra, WindowResult};
use crate::analysis::trace::belt_trace;
use crate::error::Result;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use std::ops::Range;
use std::path::Path;

pub use super::portrait::plot_portrait;

/// Multiples of `Ω̂_c` drawn for reference (the paper's 1/3, 1/2, 2/3, 4/3, 5/3, 2,
/// and 1 itself).
pub const MULTIPLES: [f64; 7] = [1.0 / 3.0, 0.5, 2.0 / 3.0, 1.0, 4.0 / 3.0, 5.0 / 3.0, 2.0];

/// How a multiple of `Ω̂_c` is labelled beside its line.
pub(super) fn multiple_name(m: f64) -> &'static str {
    const NAMES: [&str; 7] = ["1/3", "1/2", "2/3", "1", "4/3", "5/3", "2"];
    MULTIPLES
        .iter()
        .position(|&x| x == m)
        .map_or("", |k| NAMES[k])
}

pub(super) const BROWN: RGBColor = RGBColor(140, 80, 30);
pub(super) const X_RED: RGBColor = RGBColor(220, 30, 30);
pub(super) const Y_BLUE: RGBColor = RGBColor(40, 70, 230);

/// Margins around a chart and the height taken by a title (pixels).
pub(super) const MARGIN: u32 = 14;
const TITLE_H: u32 = (figure::TITLE * 1.6) as u32;
/// Room below the chart for the dimensionless note.
pub(super) const NOTE_H: u32 = 22;

/// Image size and data ranges giving equal scales on both axes for `pts` in a
/// curve plot of width `max_w` and height between `min_h` and `max_h` (pixels):
/// the plotting area is the image less the margins, label areas, title and note.
fn curve_layout(
    pts: &[(f64, f64)],
    max_w: u32,
    min_h: u32,
    max_h: u32,
) -> (u32, u32, Range<f64>, Range<f64>) {
    let extra_w = 2 * MARGIN + Y_AREA;
    let extra_h = 2 * MARGIN + X_AREA + TITLE_H + NOTE_H;
    let b = bounds(pts.iter().copied());
    let b = super::scale::with_min_span(b, 1e-3 * (b.1 - b.0).max(b.3 - b.2).max(1e-9));
    let span = (b.1 - b.0).max(b.3 - b.2);
    let (dx, dy) = (b.1 - b.0 + 0.1 * span, b.3 - b.2 + 0.1 * span);
    let pw = max_w.saturating_sub(extra_w).max(1);
    let ph = ((f64::from(pw) * dy / dx).round() as u32).clamp(
        min_h.saturating_sub(extra_h).max(1),
        max_h.saturating_sub(extra_h).max(1),
    );
    let (xr, yr, _) = super::scale::equal_aspect(b, pw, ph, 0.05);
    (max_w, ph + extra_h, xr, yr)
}

/// A curve drawn with equal scales on both axes (labels in [`super::text`] markup).
#[allow(clippy::too_many_arguments)]
fn plot_curve(
    path: &Path,
    pts: &[(f64, f64)],
    title: &str,
    xl: &str,
    yl: &str,
    max_w: u32,
    min_h: u32,
    max_h: u32,
) -> Result<()> {
    ensure_font();
    let (w, h, xr, yr) = curve_layout(pts, max_w, min_h, max_h);
    let e = |err| plot_err(path, err);
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let body = figure::title(&root, title).map_err(e)?;
    let body = body.margin(0, NOTE_H, 0, 0);
    let (fx, fy) = (tick_formatter(&xr), tick_formatter(&yr));
    let mut chart = ChartBuilder::on(&body)
        .margin(MARGIN)
        .x_label_area_size(X_AREA)
        .y_label_area_size(Y_AREA)
        .build_cartesian_2d(xr, yr)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .light_line_style(WHITE)
        .bold_line_style(RGBColor(225, 225, 225))
        .label_style(("sans-serif", figure::TICK))
        .draw()
        .map_err(e)?;
    chart
        .draw_series(LineSeries::new(pts.iter().copied(), BLACK.stroke_width(2)))
        .map_err(e)?;
    let plot = figure::relative(&body, chart.plotting_area().get_pixel_range());
    figure::describe_axes(&body, &plot, (X_AREA, Y_AREA), xl, yl).map_err(e)?;
    figure::note(&root).map_err(e)?;
    root.present().map_err(e)?;
    Ok(())
}

/// Contact-point trajectory in the nozzle frame over the samples `range`.
pub fn plot_nozzle(
    path: &Path,
    rec: &ContactRecord,
    range: Range<usize>,
    title: &str,
) -> Result<()> {
    let r = range.start.min(rec.len())..range.end.min(rec.len());
    let pts: Vec<(f64, f64)> = r.map(|i| (rec.x[i], rec.y[i])).collect();
    plot_curve(
        path,
        &pts,
        title,
        "x (along the belt's motion)",
        "y",
        800,
        420,
        860,
    )
}

/// Number of final samples whose belt trace fits a readable strip: at most `max_n`, and
/// no longer than `16 * extent / V` in time, `extent` being the largest excursion of the
/// contact point over those samples (the whole range when the belt is at rest).
pub fn trace_span(rec: &ContactRecord, max_n: usize) -> Range<usize> {
    let n = rec.len();
    let start = n.saturating_sub(max_n);
    let r = start..n;
    if r.is_empty() {
        return r;
    }
    let ext = |s: &[f64]| {
        s.iter().fold(f64::NEG_INFINITY, |a: f64, &b| a.max(b))
            - s.iter().fold(f64::INFINITY, |a: f64, &b| a.min(b))
    };
    let extent = ext(&rec.x[r.clone()]).max(ext(&rec.y[r.clone()]));
    let v = rec.v[r.clone()].iter().map(|v| v.abs()).sum::<f64>() / r.len() as f64;
    let dt = if n > 1 {
        (rec.t[n - 1] - rec.t[0]) / (n - 1) as f64
    } else {
        1.0
    };
    if v * dt <= 0.0 || extent <= 0.0 {
        return r;
    }
    let k = ((16.0 * extent / v / dt).ceil() as usize).clamp(2, r.len());
    n - k..n
}

/// Trace on the belt (at the time of the last sample) of the samples `range`.
pub fn plot_trace(
    path: &Path,
    rec: &ContactRecord,
    range: Range<usize>,
    title: &str,
) -> Result<()> {
    let pts = belt_trace(rec, range);
    plot_curve(
        path,
        &pts,
        title,
        "X (belt frame, downstream \u{2192})",
        "Y",
        1400,
        330,
        860,
    )
}

/// The `Ω̂_c` values whose multiples are drawn for a window: the one its label was
/// matched with, else every candidate at its height.
fn window_omega_c(oc: &OmegaC, w: &WindowResult) -> Vec<f64> {
    match w.omega_c {
        Some(c) => vec![c],
        None => oc.candidates(w.h),
    }
}

/// Spectra (x red, y blue) of up to three windows (first, middle, last), with dashed
/// lines at the multiples of `Ω̂_c` (the value the window's label was matched with),
/// each labelled with its ratio.
pub fn plot_spectra(path: &Path, a: &Analysis, s: &Spectra, oc: &OmegaC) -> Result<()> {
    ensure_font();
    let nw = s.windows.len();
    if nw == 0 {
        return Ok(());
    }
    let mut idx = vec![0, nw / 2, nw - 1];
    idx.dedup();
    let e = |err| plot_err(path, err);
    let panel_h = 400u32;
    let root =
        BitMapBackend::new(path, (1200, panel_h * idx.len() as u32 + NOTE_H)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let body = root.margin(0, NOTE_H, 0, 0);
    let panels = body.split_evenly((idx.len(), 1));
    for (panel, &wi) in panels.iter().zip(&idx) {
        let win = &a.windows[wi];
        let (ax, ay) = &s.windows[wi];
        let ocs = window_omega_c(oc, win);
        let top_peak = win
            .peaks_x
            .iter()
            .chain(&win.peaks_y)
            .map(|p| p.omega)
            .fold(0.0, f64::max);
        let oc_max = ocs.iter().copied().fold(0.0, f64::max);
        let nyq = s.d_omega * (ax.len().saturating_sub(1)) as f64;
        let mut wmax = (1.25 * top_peak).max(2.2 * oc_max);
        if wmax.is_nan() || wmax <= 0.0 {
            wmax = nyq;
        }
        let wmax = wmax.min(nyq).max(s.d_omega * 4.0);
        let kmax = ((wmax / s.d_omega).ceil() as usize).min(ax.len() - 1);
        let amax = ax[..=kmax]
            .iter()
            .chain(&ay[..=kmax])
            .copied()
            .fold(0.0, f64::max)
            .max(1e-300)
            * 1.15;
        let caption = format!(
            "window {} (t = {:.1} to {:.1}, {H_HAT} = {:.3}, {V_HAT} = {:.4}): {}",
            win.index,
            win.t_start,
            win.t_end,
            win.h,
            win.v,
            win.label.name().replace('_', " ")
        );
        let sub = figure::title(panel, &caption).map_err(e)?;
        let (fw, fa) = (tick_formatter(&(0.0..wmax)), tick_formatter(&(0.0..amax)));
        let mut chart = ChartBuilder::on(&sub)
            .margin(MARGIN)
            .margin_top(4)
            .x_label_area_size(X_AREA)
            .y_label_area_size(Y_AREA)
            .build_cartesian_2d(0.0..wmax, 0.0..amax)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_label_formatter(&fw)
            .y_label_formatter(&fa)
            .y_labels(5)
            .light_line_style(WHITE)
            .bold_line_style(RGBColor(230, 230, 230))
            .label_style(("sans-serif", figure::TICK))
            .draw()
            .map_err(e)?;
        let plot = figure::relative(&sub, chart.plotting_area().get_pixel_range());
        let ratio = Txt::new(15.0)
            .color(BROWN)
            .anchor(HPos::Center, VPos::Bottom);
        for &c in &ocs {
            for m in MULTIPLES {
                let w = c * m;
                if w < wmax {
                    let width = if m == 1.0 { 2 } else { 1 };
                    chart
                        .draw_series(DashedLineSeries::new(
                            [(w, 0.0), (w, amax)],
                            5,
                            4,
                            BROWN.stroke_width(width),
                        ))
                        .map_err(e)?;
                    let (px, _) = chart.backend_coord(&(w, amax));
                    let (bx, _) = sub.get_base_pixel();
                    let name = if m == 1.0 { OMEGA_C } else { multiple_name(m) };
                    ratio
                        .draw(&sub, (px - bx, plot.1.start - 3), name)
                        .map_err(e)?;
                }
            }
        }
        let series = |amp: &[f64]| -> Vec<(f64, f64)> {
            (0..=kmax).map(|k| (k as f64 * s.d_omega, amp[k])).collect()
        };
        chart
            .draw_series(LineSeries::new(series(ax), X_RED.stroke_width(2)))
            .map_err(e)?;
        chart
            .draw_series(LineSeries::new(series(ay), Y_BLUE.stroke_width(2)))
            .map_err(e)?;
        figure::describe_axes(
            &sub,
            &plot,
            (X_AREA, Y_AREA),
            &format!("angular frequency {OMEGA}"),
            "amplitude",
        )
        .map_err(e)?;
        let entries = [
            (Mark::Line(X_RED, 2), "x (longitudinal)".to_string()),
            (Mark::Line(Y_BLUE, 2), "y (transverse)".to_string()),
            (Mark::Dashed(BROWN, 2), format!("{OMEGA_C} and multiples")),
        ];
        let (lw, _) = figure::legend_size(&entries);
        figure::legend(&sub, (plot.0.end - lw - 10, plot.1.start + 24), &entries).map_err(e)?;
    }
    figure::note(&root).map_err(e)?;
    root.present().map_err(e)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_layout_keeps_scales_equal() {
        let pts = [(0.0, 0.0), (10.0, 1.0)];
        let (w, h, xr, yr) = curve_layout(&pts, 1000, 200, 900);
        let pw = f64::from(w - 2 * MARGIN - Y_AREA);
        let ph = f64::from(h - 2 * MARGIN - X_AREA - TITLE_H - NOTE_H);
        let (sx, sy) = (pw / (xr.end - xr.start), ph / (yr.end - yr.start));
        assert!((sx / sy - 1.0).abs() < 1e-9, "{sx} {sy}");
        let (_, h2, _, _) = curve_layout(&[(0.0, 0.0), (0.1, 10.0)], 1000, 200, 900);
        assert_eq!(h2, 900);
    }

    #[test]
    fn multiples_are_named_by_their_ratio() {
        let names: Vec<&str> = MULTIPLES.iter().map(|&m| multiple_name(m)).collect();
        assert_eq!(names, ["1/3", "1/2", "2/3", "1", "4/3", "5/3", "2"]);
    }
}
