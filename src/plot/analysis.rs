//! PNG plots of the pattern analysis: contact point in the nozzle frame, trace on the
//! belt, spectra (x red, y blue, as in the paper) and the frequency portrait with
//! `Omega^_c` and its multiples.

use super::{ensure_font, plot_err};
use crate::analysis::coiling::OmegaC;
use crate::analysis::portrait::{Control, portrait_points};
use crate::analysis::record::ContactRecord;
use crate::analysis::report::{Analysis, Spectra};
use crate::analysis::trace::belt_trace;
use crate::error::Result;
use plotters::prelude::*;
use std::ops::Range;
use std::path::Path;

/// Multiples of `Omega^_c` drawn for reference (the paper's 1/3, 1/2, 2/3, 4/3, 5/3, 2,
/// and 1 itself).
pub const MULTIPLES: [f64; 7] = [1.0 / 3.0, 0.5, 2.0 / 3.0, 1.0, 4.0 / 3.0, 5.0 / 3.0, 2.0];

const BROWN: RGBColor = RGBColor(140, 80, 30);

/// Ranges and image size giving equal scales on both axes for `pts`.
fn equal_aspect(
    pts: &[(f64, f64)],
    max_w: u32,
    min_h: u32,
    max_h: u32,
) -> (u32, u32, Range<f64>, Range<f64>) {
    let (mut x0, mut x1, mut y0, mut y1) = pts.iter().fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |(a, b, c, d), &(x, y)| (a.min(x), b.max(x), c.min(y), d.max(y)),
    );
    if !(x0.is_finite() && x1.is_finite() && y0.is_finite() && y1.is_finite()) || x1 < x0 || y1 < y0
    {
        (x0, x1, y0, y1) = (-1.0, 1.0, -1.0, 1.0);
    }
    let span = (x1 - x0).max(y1 - y0).max(1e-9);
    let pad = 0.05 * span;
    let (mut xr, mut yr) = (
        (x1 - x0).max(span * 1e-3) + 2.0 * pad,
        (y1 - y0).max(span * 1e-3) + 2.0 * pad,
    );
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    // Plot area excluding label areas (approximately).
    let (lw, lh) = (80.0, 80.0);
    let aw = max_w as f64 - lw;
    let mut ah = aw * yr / xr;
    if ah < min_h as f64 - lh {
        ah = min_h as f64 - lh;
        yr = xr * ah / aw;
    } else if ah > max_h as f64 - lh {
        ah = max_h as f64 - lh;
        let aw2 = ah * xr / yr;
        xr = xr * aw / aw2;
    }
    let h = (ah + lh).round() as u32;
    (
        max_w,
        h,
        cx - 0.5 * xr..cx + 0.5 * xr,
        cy - 0.5 * yr..cy + 0.5 * yr,
    )
}

/// A curve drawn with equal scales on both axes.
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
    let (w, h, xr, yr) = equal_aspect(pts, max_w, min_h, max_h);
    let e = |err| plot_err(path, err);
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d(xr, yr)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(xl)
        .y_desc(yl)
        .light_line_style(WHITE)
        .draw()
        .map_err(e)?;
    chart
        .draw_series(LineSeries::new(pts.iter().copied(), BLACK.stroke_width(2)))
        .map_err(e)?;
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
        "x (along belt motion)",
        "y",
        700,
        300,
        700,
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
        "X (belt frame, downstream)",
        "Y",
        1400,
        260,
        800,
    )
}

fn omega_c_values(oc: &OmegaC, h: f64) -> Vec<f64> {
    oc.candidates(h)
}

/// Spectra (x red, y blue) of up to three windows (first, middle, last), with dotted
/// lines at the multiples of `Omega^_c`.
pub fn plot_spectra(path: &Path, a: &Analysis, s: &Spectra, oc: &OmegaC) -> Result<()> {
    ensure_font();
    let nw = s.windows.len();
    if nw == 0 {
        return Ok(());
    }
    let mut idx = vec![0, nw / 2, nw - 1];
    idx.dedup();
    let e = |err| plot_err(path, err);
    let root = BitMapBackend::new(path, (1100, 330 * idx.len() as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let panels = root.split_evenly((idx.len(), 1));
    for (panel, &wi) in panels.iter().zip(&idx) {
        let win = &a.windows[wi];
        let (ax, ay) = &s.windows[wi];
        let ocs = omega_c_values(oc, win.h);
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
            * 1.1;
        let mut chart = ChartBuilder::on(panel)
            .caption(
                format!(
                    "window {} (t = {:.1}..{:.1}, H = {:.3}, V = {:.3}): {}",
                    win.index, win.t_start, win.t_end, win.h, win.v, win.label
                ),
                ("sans-serif", 16),
            )
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..wmax, 0.0..amax)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("omega")
            .y_desc("amplitude")
            .light_line_style(WHITE)
            .draw()
            .map_err(e)?;
        for &c in &ocs {
            for m in MULTIPLES {
                let w = c * m;
                if w < wmax {
                    let style = if m == 1.0 {
                        BROWN.stroke_width(2)
                    } else {
                        BROWN.stroke_width(1)
                    };
                    chart
                        .draw_series(DashedLineSeries::new([(w, 0.0), (w, amax)], 4, 4, style))
                        .map_err(e)?;
                }
            }
        }
        let series = |amp: &[f64]| -> Vec<(f64, f64)> {
            (0..=kmax).map(|k| (k as f64 * s.d_omega, amp[k])).collect()
        };
        chart
            .draw_series(LineSeries::new(series(ax), RED.stroke_width(2)))
            .map_err(e)?
            .label("x (longitudinal)")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RED));
        chart
            .draw_series(LineSeries::new(series(ay), BLUE.stroke_width(2)))
            .map_err(e)?
            .label("y (transverse)")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLUE));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}

/// Frequency portrait: principal peaks of x (red) and y (blue) of every window against
/// the control parameter, with `Omega^_c` (solid brown) and its multiples (dotted).
pub fn plot_portrait(path: &Path, a: &Analysis, control: Control, oc: &OmegaC) -> Result<()> {
    ensure_font();
    let pts = portrait_points(a, control);
    let e = |err| plot_err(path, err);
    let param = |w: &crate::analysis::report::WindowResult| match control {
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
    // Reference curves: Omega_c along the windows (each candidate branch).
    let mut refs: Vec<Vec<(f64, f64)>> = Vec::new();
    match (oc, control) {
        (OmegaC::Curve(c), Control::Height) => {
            for b in &c.branches {
                let steps = 200;
                let line: Vec<(f64, f64)> = (0..=steps)
                    .map(|i| p0 + (p1 - p0) * i as f64 / steps as f64)
                    .filter(|&h| h >= b.points[0].0 && h <= b.points[b.points.len() - 1].0)
                    .map(|h| (h, b.at(h)))
                    .collect();
                if line.len() > 1 {
                    refs.push(line);
                }
            }
        }
        _ => {
            let h = a.windows.iter().map(|w| w.h).sum::<f64>() / a.windows.len().max(1) as f64;
            for c in oc.candidates(h) {
                refs.push(vec![(p0, c), (p1, c)]);
            }
        }
    }
    let wmax_pts = pts.iter().map(|p| p.omega).fold(0.0, f64::max);
    let wmax_ref = refs.iter().flatten().map(|p| p.1).fold(0.0, f64::max);
    let wmax = (1.05 * wmax_pts).max(2.1 * wmax_ref).max(1e-9);
    let root = BitMapBackend::new(path, (1000, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let xdesc = match control {
        Control::Height => "fall height H",
        Control::BeltSpeed => "belt speed V",
    };
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Frequency portrait: x (red), y (blue); Omega_c and multiples (brown)",
            ("sans-serif", 18),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(p0..p1, 0.0..wmax)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(xdesc)
        .y_desc("omega")
        .light_line_style(WHITE)
        .draw()
        .map_err(e)?;
    for line in &refs {
        chart
            .draw_series(LineSeries::new(line.iter().copied(), BROWN.stroke_width(2)))
            .map_err(e)?;
        for m in MULTIPLES.iter().filter(|&&m| m != 1.0) {
            chart
                .draw_series(DashedLineSeries::new(
                    line.iter().map(|&(x, y)| (x, y * m)),
                    3,
                    5,
                    BROWN.stroke_width(1),
                ))
                .map_err(e)?;
        }
    }
    chart
        .draw_series(pts.iter().filter(|p| !p.is_y).map(|p| {
            Circle::new(
                (p.param, p.omega),
                (2.0 + 3.0 * p.rel_amplitude) as i32,
                RED.filled(),
            )
        }))
        .map_err(e)?;
    chart
        .draw_series(pts.iter().filter(|p| p.is_y).map(|p| {
            Circle::new(
                (p.param, p.omega),
                (2.0 + 3.0 * p.rel_amplitude) as i32,
                BLUE.mix(0.7).filled(),
            )
        }))
        .map_err(e)?;
    root.present().map_err(e)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_aspect_keeps_scales_equal() {
        let pts = [(0.0, 0.0), (10.0, 1.0)];
        let (w, h, xr, yr) = equal_aspect(&pts, 1000, 200, 900);
        let sx = (w as f64 - 80.0) / (xr.end - xr.start);
        let sy = (h as f64 - 80.0) / (yr.end - yr.start);
        assert!((sx / sy - 1.0).abs() < 0.02, "{sx} {sy}");
        let (_, h2, _, _) = equal_aspect(&[(0.0, 0.0), (0.1, 10.0)], 1000, 200, 900);
        assert_eq!(h2, 900);
    }
}
