//! Pictures of a thread: a three-panel PNG (oblique 3D view, side view x-z, top
//! view x-y) and an equal-aspect x-y trajectory plot.
//!
//! Every panel is drawn to scale: equal scales on both axes, and the thread as the
//! silhouette of a tube of its true radius (each edge a band of its radius
//! `sqrt(A/pi)` about the projected centre-line, with a disc of that radius at each
//! vertex: the exact outline of the tube under orthographic projection), far parts
//! first, coloured by radius (viridis scale, bar on the right). Only a tube thinner
//! than 2 pixels is widened to 2 pixels, so that it stays visible. The nozzle's
//! swell (the thread leaves the nozzle at the nozzle's radius) is thus seen as it is.
//!
//! The 3D view is an orthographic projection seen from azimuth −60° (measured in
//! the x-y plane from +x, matplotlib's convention, so the belt's direction +x runs
//! to the right) and elevation 20°; the thread's shadow and the nozzle axis are
//! drawn on the belt plane z = 0, shown as a gridded parallelogram. The side view
//! (x-z) is seen from −y, the top view (x-y) from above.

use super::camera::Camera;
use super::figure::{self, Mark};
use super::scale::{bounds, equal_aspect, nice_step, tick_formatter, viridis, with_min_span};
use super::text::Txt;
use super::tube::draw_tube;
use super::{ensure_font, plot_err};
use crate::error::{Result, StitchError};
use crate::math::Vec3;
use crate::thread::{Geometry, Thread};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// Azimuth of the 3D view, degrees from +x in the x-y plane.
pub const AZIMUTH_DEG: f64 = -60.0;
/// Elevation of the 3D view above the belt plane, degrees.
pub const ELEVATION_DEG: f64 = 20.0;

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// Per-edge radii and their range (for colours).
fn edge_radii(th: &Thread) -> (Vec<f64>, f64, f64) {
    let g = Geometry::new(th);
    let r: Vec<f64> = (0..th.n_edges()).map(|j| g.radius(j)).collect();
    let (lo, hi, _, _) = bounds(r.iter().map(|&v| (v, 0.0)));
    (r, lo, hi)
}

/// Cosine of the angle between each edge and the viewing direction `view` (unit).
fn edge_cosines(th: &Thread, view: Vec3) -> Vec<f64> {
    (0..th.n_edges())
        .map(|j| {
            let e = th.pos[j + 1] - th.pos[j];
            let l = e.norm();
            if l > 0.0 { e.dot(view) / l } else { 1.0 }
        })
        .collect()
}

/// Draw a thread as a three-panel PNG: oblique 3D view with the belt plane, side
/// view (x-z) and top view (x-y), all with equal aspect, coloured by radius.
///
/// Fails with [`StitchError::Config`] for a thread of fewer than two vertices
/// or with non-finite positions, and with a plotting error if the file cannot be
/// written.
pub fn thread_view(path: &Path, th: &Thread, title: &str) -> Result<()> {
    if th.n_vertices() < 2 || th.n_edges() + 1 != th.n_vertices() {
        return Err(StitchError::invalid(
            "thread",
            "fewer than two vertices to draw",
        ));
    }
    if th.pos.iter().any(|p| !p.is_finite()) {
        return Err(StitchError::invalid("thread", "non-finite vertex position"));
    }
    ensure_font();
    let e = |err| plot_err(path, err);
    let root = BitMapBackend::new(path, (1600, 800)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let body = figure::title(&root, title).map_err(e)?;
    let body = body.margin(0, NOTE_H, 0, 0);
    let side: Vec<(f64, f64)> = th.pos.iter().map(|p| (p.x(), p.z())).collect();
    let top: Vec<(f64, f64)> = th.pos.iter().map(|p| (p.x(), p.y())).collect();
    let (_, body_h) = body.dim_in_pixel();
    let pw = side_panel_width(&side, &top, body_h) as i32;
    // The top view is never narrower than 400 pixels (it is only as tall as it needs).
    let tw = pw.max(400);
    let panels = body.split_by_breakpoints([1600 - pw - tw, 1600 - tw], [] as [i32; 0]);
    let (radii, lo, hi) = edge_radii(th);
    draw_oblique(&panels[0], th, &radii, lo, hi).map_err(e)?;
    let noz = th.pos[0];
    // A straight or flat thread still gets readable axes.
    let (bs, bt) = (bounds(side.iter().copied()), bounds(top.iter().copied()));
    let extent = (bs.1 - bs.0).max(bs.3 - bs.2).max(bt.3 - bt.2);
    let min_span = 0.1 * extent.max(1e-9);
    // Depths, far = small: the side view is seen from -y, the top view from +z.
    let mid = |j: usize| (th.pos[j] + th.pos[j + 1]) * 0.5;
    let side_depth: Vec<f64> = (0..th.n_edges()).map(|j| -mid(j).y()).collect();
    let top_depth: Vec<f64> = (0..th.n_edges()).map(|j| mid(j).z()).collect();
    let side_cos = edge_cosines(th, Vec3::EY);
    let top_cos = edge_cosines(th, Vec3::EZ);
    draw_projection(
        &panels[1],
        &Projection {
            caption: "side view (from \u{2212}y)",
            xlabel: "x",
            ylabel: "z",
            pts: &side,
            depth: &side_depth,
            cosines: &side_cos,
            belt: Some(0.0),
            mark: None,
            centre_line: false,
            min_span,
        },
        &radii,
        lo,
        hi,
    )
    .map_err(e)?;
    draw_projection(
        &panels[2],
        &Projection {
            caption: "top view (line: centre-line)",
            xlabel: "x",
            ylabel: "y",
            pts: &top,
            depth: &top_depth,
            cosines: &top_cos,
            belt: None,
            mark: Some((noz.x(), noz.y())),
            centre_line: true,
            min_span,
        },
        &radii,
        lo,
        hi,
    )
    .map_err(e)?;
    let (w, h) = root.dim_in_pixel();
    Txt::new(figure::NOTE)
        .color(figure::GREY)
        .anchor(HPos::Left, VPos::Bottom)
        .draw(
            &root,
            (8, h as i32 - 6),
            "drawn to scale: equal axis scales, the thread at its true radius (at least 2 px wide)",
        )
        .map_err(e)?;
    let _ = w;
    figure::note(&root).map_err(e)?;
    root.present().map_err(e)
}

/// Result of drawing on a bitmap area.
type DrawResult = std::result::Result<
    (),
    plotters::drawing::DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>,
>;

fn draw_oblique(area: &Area, th: &Thread, radii: &[f64], lo: f64, hi: f64) -> DrawResult {
    let cam = Camera::new(AZIMUTH_DEG, ELEVATION_DEG);
    let sub = caption(
        area,
        &format!("oblique view (azimuth {AZIMUTH_DEG}°, elevation {ELEVATION_DEG}°)"),
    )?;
    // Belt rectangle: the thread's x-y extent (and the nozzle axis), padded, snapped
    // to the grid step.
    let (x0, x1, y0, y1) = bounds(th.pos.iter().map(|p| (p.x(), p.y())));
    let ztop = th.pos.iter().map(|p| p.z()).fold(0.0, f64::max);
    let span = (x1 - x0).max(y1 - y0).max(0.3 * ztop).max(1e-6);
    let step = nice_step(span, 6.0);
    let snap_lo = |v: f64| ((v - 0.2 * span) / step).floor() * step;
    let snap_hi = |v: f64| ((v + 0.2 * span) / step).ceil() * step;
    let (bx0, bx1, by0, by1) = (snap_lo(x0), snap_hi(x1), snap_lo(y0), snap_hi(y1));
    let corners = [
        Vec3::new(bx0, by0, 0.0),
        Vec3::new(bx1, by0, 0.0),
        Vec3::new(bx1, by1, 0.0),
        Vec3::new(bx0, by1, 0.0),
    ];
    let proj: Vec<(f64, f64)> = th.pos.iter().map(|&p| cam.project(p)).collect();
    let pbox = bounds(
        proj.iter()
            .copied()
            .chain(corners.iter().map(|&c| cam.project(c))),
    );
    // Room for the tube's radius and the nozzle block above the first vertex.
    let rmax = radii.iter().copied().fold(0.0, f64::max);
    let pbox = (
        pbox.0 - rmax,
        pbox.1 + rmax,
        pbox.2 - rmax,
        pbox.3 + rmax + 0.04 * (pbox.3 - pbox.2),
    );
    let (mx, bar_w) = (20u32, 90u32);
    let (w, h) = sub.dim_in_pixel();
    let pw = w.saturating_sub(2 * mx + bar_w);
    let ph = h.saturating_sub(2 * mx);
    let (ux, uy, px_per_unit) = equal_aspect(pbox, pw, ph, 0.03);
    let (plot_area, bar_area) = sub.split_horizontally(w.saturating_sub(bar_w));
    let mut chart = ChartBuilder::on(&plot_area)
        .margin(mx)
        .build_cartesian_2d(ux, uy)?;
    let pr = |p: Vec3| cam.project(p);
    // Belt plane and grid.
    chart.draw_series(std::iter::once(Polygon::new(
        corners.iter().map(|&c| pr(c)).collect::<Vec<_>>(),
        RGBColor(226, 232, 240).filled(),
    )))?;
    let grid = RGBColor(178, 188, 202);
    let nx = ((bx1 - bx0) / step).round() as i64;
    let ny = ((by1 - by0) / step).round() as i64;
    for k in 0..=nx {
        let x = bx0 + k as f64 * step;
        chart.draw_series(std::iter::once(PathElement::new(
            vec![pr(Vec3::new(x, by0, 0.0)), pr(Vec3::new(x, by1, 0.0))],
            grid.stroke_width(1),
        )))?;
    }
    for k in 0..=ny {
        let y = by0 + k as f64 * step;
        chart.draw_series(std::iter::once(PathElement::new(
            vec![pr(Vec3::new(bx0, y, 0.0)), pr(Vec3::new(bx1, y, 0.0))],
            grid.stroke_width(1),
        )))?;
    }
    let mut outline: Vec<(f64, f64)> = corners.iter().map(|&c| pr(c)).collect();
    outline.push(outline[0]);
    chart.draw_series(std::iter::once(PathElement::new(
        outline,
        RGBColor(120, 130, 145).stroke_width(2),
    )))?;
    // Shadow of the thread and the nozzle axis on the belt.
    let shadow: Vec<(f64, f64)> = th
        .pos
        .iter()
        .map(|p| pr(Vec3::new(p.x(), p.y(), 0.0)))
        .collect();
    chart.draw_series(std::iter::once(PathElement::new(
        shadow,
        RGBColor(150, 158, 172).stroke_width(2),
    )))?;
    let noz = th.pos[0];
    chart.draw_series(std::iter::once(DashedPathElement::new(
        vec![pr(noz), pr(Vec3::new(noz.x(), noz.y(), 0.0))],
        6,
        5,
        RGBColor(110, 110, 110).stroke_width(1),
    )))?;
    // Thread: far edges first, at its true radius, coloured by radius.
    let depth: Vec<f64> = (0..th.n_edges())
        .map(|j| (th.pos[j] + th.pos[j + 1]).dot(cam.toward))
        .collect();
    let cosines = edge_cosines(th, cam.toward);
    draw_tube(
        &mut chart,
        &proj,
        radii,
        &cosines,
        &depth,
        px_per_unit,
        lo,
        hi,
    )?;
    // Nozzle: a dark block above the first vertex, a little wider than the thread.
    let nw = (radii[0] * px_per_unit).max(4.0).round() as i32 + 4;
    chart.draw_series(std::iter::once(
        EmptyElement::at(proj[0])
            + Rectangle::new([(-nw, -22), (nw, 0)], RGBColor(60, 60, 60).filled()),
    ))?;
    draw_triad(&plot_area, &cam, step, h)?;
    draw_colorbar(&bar_area, lo, hi)
}

/// Axis triad (x, y, z) in the lower-left corner, with the grid spacing.
fn draw_triad(area: &Area, cam: &Camera, step: f64, h: u32) -> DrawResult {
    let o = (62i32, h as i32 - 70);
    let font = ("sans-serif", 17).into_font();
    for (v, name) in [(Vec3::EX, "x"), (Vec3::EY, "y"), (Vec3::EZ, "z")] {
        let (a, b) = cam.project(v);
        let tip = (o.0 + (44.0 * a) as i32, o.1 - (44.0 * b) as i32);
        area.draw(&PathElement::new(vec![o, tip], BLACK.stroke_width(2)))?;
        let lab = (o.0 + (58.0 * a) as i32, o.1 - (58.0 * b) as i32);
        area.draw(&Text::new(
            name,
            lab,
            TextStyle::from(font.clone()).pos(Pos::new(HPos::Center, VPos::Center)),
        ))?;
    }
    area.draw(&Text::new(
        format!("belt z = 0, grid {step}"),
        (16, h as i32 - 24),
        ("sans-serif", 15).into_font(),
    ))
}

/// Vertical radius colour bar with min and max labels.
fn draw_colorbar(area: &Area, lo: f64, hi: f64) -> DrawResult {
    let (_, h) = area.dim_in_pixel();
    let (x0, x1) = (14i32, 34i32);
    let (top, bot) = (60i32, (h as i32 - 60).max(100));
    let n = (bot - top).max(1);
    for k in 0..n {
        let t = 1.0 - k as f64 / n as f64;
        area.draw(&Rectangle::new(
            [(x0, top + k), (x1, top + k + 1)],
            viridis(t).filled(),
        ))?;
    }
    area.draw(&Rectangle::new(
        [(x0, top), (x1, bot)],
        BLACK.stroke_width(1),
    ))?;
    let font = ("sans-serif", 15).into_font();
    let lab = |v: f64| format!("{v:.3}");
    Txt::new(figure::LEGEND).draw(area, (x0 - 4, top - 34), "radius")?;
    area.draw(&Text::new(lab(hi), (x1 + 4, top - 6), font.clone()))?;
    area.draw(&Text::new(lab(lo), (x1 + 4, bot - 8), font))
}

/// Margin, x-label and y-label area sizes of the projection panels (pixels), and
/// the height of their captions.
const PANEL_BOX: (u32, u32, u32, u32) = (12, 50, 78, 36);

/// Room at the bottom of a figure for its notes.
const NOTE_H: u32 = 24;

/// A panel caption (legend size) centred at the top of `area`; returns the area
/// below it.
fn caption<'a>(area: &Area<'a>, text: &str) -> std::result::Result<Area<'a>, DrawError> {
    let (w, _) = area.dim_in_pixel();
    Txt::new(figure::LEGEND + 2.0)
        .anchor(HPos::Center, VPos::Top)
        .draw(area, (w as i32 / 2, 8), text)?;
    Ok(area.margin(PANEL_BOX.3, 0, 0, 0))
}

type DrawError =
    plotters::drawing::DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>;

/// Width of each of the side and top panels: both at the common scale that fits
/// the taller of the two in the available height, between 16% and 30% of the image
/// width, so that narrow data (a coil at V = 0) leaves more room to the 3D view.
fn side_panel_width(side: &[(f64, f64)], top: &[(f64, f64)], body_h: u32) -> u32 {
    let (m, xl, yl, cap) = PANEL_BOX;
    let bs = bounds(side.iter().copied());
    let bt = bounds(top.iter().copied());
    let dx = (bs.1 - bs.0).max(1e-9);
    // The side view always shows the belt line z = 0.
    let dz = bs.3.max(0.0) - bs.2.min(0.0);
    let dy = bt.3 - bt.2;
    let plot_h = f64::from(body_h.saturating_sub(cap + 2 * m + xl));
    let scale = plot_h / (1.12 * dz.max(dy).max(1e-9));
    let w = 1.12 * dx * scale + f64::from(2 * m + yl);
    w.clamp(256.0, 480.0) as u32
}

/// What a projection panel shows: the projected vertices `pts`, per-edge depths
/// (far = small) and cosines of the edges with the viewing direction, a horizontal
/// belt line at `belt`, a cross at the nozzle `mark`,
/// and each axis spanning at least `min_span`.
struct Projection<'a> {
    caption: &'a str,
    xlabel: &'a str,
    ylabel: &'a str,
    pts: &'a [(f64, f64)],
    depth: &'a [f64],
    cosines: &'a [f64],
    belt: Option<f64>,
    mark: Option<(f64, f64)>,
    /// Draw the centre-line over the tube (where the tube hides itself).
    centre_line: bool,
    min_span: f64,
}

/// A 2-D projection panel with equal aspect and the thread to scale.
fn draw_projection(area: &Area, p: &Projection, radii: &[f64], lo: f64, hi: f64) -> DrawResult {
    let sub = caption(area, p.caption)?;
    let (m, xl, yl, _) = PANEL_BOX;
    let (w, h) = sub.dim_in_pixel();
    // The tube's radius is part of the picture.
    let rmax = radii.iter().copied().fold(0.0, f64::max);
    let mut b = with_min_span(bounds(p.pts.iter().copied()), p.min_span);
    b = (b.0 - rmax, b.1 + rmax, b.2 - rmax, b.3 + rmax);
    // Without a belt line (the top view), the panel is only as tall as the data
    // need at the panel's width: the rest stays blank below.
    let (sub, h) = if p.belt.is_none() {
        let pw = f64::from(w.saturating_sub(2 * m + yl));
        let need = (pw * (b.3 - b.2) / (b.1 - b.0).max(1e-12)).max(0.6 * pw) as u32 + 2 * m + xl;
        let h2 = need.min(h);
        (sub.split_vertically(h2).0, h2)
    } else {
        (sub, h)
    };
    if let Some(z) = p.belt {
        b.2 = b.2.min(z);
        b.3 = b.3.max(z);
    }
    let (xr, yr, ppu) = equal_aspect(
        b,
        w.saturating_sub(2 * m + yl),
        h.saturating_sub(2 * m + xl),
        0.06,
    );
    // With a belt, extra vertical room goes above the data, not below the belt.
    let yr = match p.belt {
        Some(_) => {
            let floor = b.2 - 0.06 * (b.1 - b.0).max(b.3 - b.2);
            let up = (floor - yr.start).max(0.0);
            yr.start + up..yr.end + up
        }
        None => yr,
    };
    let (bx0, bx1) = (xr.start, xr.end);
    let (fx, fy) = (tick_formatter(&xr), tick_formatter(&yr));
    let mut chart = ChartBuilder::on(&sub)
        .margin(m)
        .x_label_area_size(xl)
        .y_label_area_size(yl)
        .build_cartesian_2d(xr, yr)?;
    chart
        .configure_mesh()
        .x_labels(if w < 350 { 4 } else { 6 })
        .y_labels(8)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .light_line_style(RGBColor(242, 242, 242))
        .label_style(("sans-serif", 16))
        .draw()?;
    if let Some(z) = p.belt {
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(bx0, z), (bx1, z)],
            RGBColor(120, 130, 145).stroke_width(3),
        )))?;
    }
    draw_tube(&mut chart, p.pts, radii, p.cosines, p.depth, ppu, lo, hi)?;
    if p.centre_line {
        chart.draw_series(std::iter::once(PathElement::new(
            p.pts.to_vec(),
            BLACK.mix(0.55).stroke_width(1),
        )))?;
    }
    if let Some(q) = p.mark {
        chart.draw_series(std::iter::once(Cross::new(q, 7, RED.stroke_width(2))))?;
    }
    let plot = figure::relative(&sub, chart.plotting_area().get_pixel_range());
    figure::describe_axes(&sub, &plot, (xl, yl), p.xlabel, p.ylabel)
}

/// Image size for an equal-aspect plot of the box `b`: the longer data side gets
/// 840 plot pixels, the shorter its share, at least 360 (extras = non-plot pixels).
fn trajectory_size(b: (f64, f64, f64, f64), extra_w: u32, extra_h: u32) -> (u32, u32) {
    const LONG: f64 = 840.0;
    let (dx, dy) = ((b.1 - b.0).max(1e-12), (b.3 - b.2).max(1e-12));
    // The same padding as `equal_aspect(.., 0.06)`.
    let pad = 0.12 * dx.max(dy);
    let (dx, dy) = (dx + pad, dy + pad);
    let (pw, ph) = if dx >= dy {
        (LONG, (LONG * dy / dx).max(360.0))
    } else {
        ((LONG * dx / dy).max(360.0), LONG)
    };
    (pw as u32 + extra_w, ph as u32 + extra_h)
}

/// Plot the path `(x[k], y[k])` with equal aspect to a PNG, coloured from dark
/// (first sample) to light (last), with the start (circle) and end (square) marked.
/// Non-finite samples are skipped. Used for the contact-point trajectory in the
/// nozzle frame and for the trace on the belt.
pub fn trajectory(
    path: &Path,
    x: &[f64],
    y: &[f64],
    title: &str,
    xlabel: &str,
    ylabel: &str,
) -> Result<()> {
    if x.len() != y.len() {
        return Err(StitchError::invalid(
            "trajectory",
            format!("{} x values but {} y values", x.len(), y.len()),
        ));
    }
    ensure_font();
    let e = |err| plot_err(path, err);
    let pts: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .map(|(&a, &b)| (a, b))
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .collect();
    let mag = pts
        .iter()
        .fold(0.0f64, |m, p| m.max(p.0.abs()).max(p.1.abs()));
    let b = with_min_span(
        bounds(pts.iter().copied()),
        if mag > 0.0 { 0.02 * mag } else { 1.0 },
    );
    let (m, xl, yl, cap) = (
        18u32,
        figure::X_AREA,
        figure::Y_AREA,
        (figure::TITLE * 1.6) as u32,
    );
    let size = trajectory_size(b, 2 * m + yl, 2 * m + xl + cap + NOTE_H);
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let sub = figure::title(&root, title).map_err(e)?;
    let sub = sub.margin(0, NOTE_H, 0, 0);
    let (w, h) = sub.dim_in_pixel();
    let (xr, yr, _) = equal_aspect(
        b,
        w.saturating_sub(2 * m + yl),
        h.saturating_sub(2 * m + xl),
        0.06,
    );
    let (fx, fy) = (tick_formatter(&xr), tick_formatter(&yr));
    let mut chart = ChartBuilder::on(&sub)
        .margin(m)
        .x_label_area_size(xl)
        .y_label_area_size(yl)
        .build_cartesian_2d(xr, yr)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .light_line_style(RGBColor(242, 242, 242))
        .label_style(("sans-serif", figure::TICK))
        .draw()
        .map_err(e)?;
    let n = pts.len();
    for k in 1..n {
        let c = viridis(0.85 * (k as f64 / (n - 1).max(1) as f64));
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![pts[k - 1], pts[k]],
                c.stroke_width(2),
            )))
            .map_err(e)?;
    }
    let plot = figure::relative(&sub, chart.plotting_area().get_pixel_range());
    figure::describe_axes(&sub, &plot, (xl, yl), xlabel, ylabel).map_err(e)?;
    if let (Some(&first), Some(&last)) = (pts.first(), pts.last()) {
        chart
            .draw_series(std::iter::once(Circle::new(first, 6, BLACK.filled())))
            .map_err(e)?;
        chart
            .draw_series(std::iter::once(
                EmptyElement::at(last) + Rectangle::new([(-6, -6), (6, 6)], RED.filled()),
            ))
            .map_err(e)?;
        let entries = [
            (Mark::Dot(BLACK, 5), "start".to_string()),
            (Mark::Square(RED), "end".to_string()),
            (Mark::Line(viridis(0.0), 3), "early".to_string()),
            (Mark::Line(viridis(0.85), 3), "late".to_string()),
        ];
        let (lw, _) = figure::legend_size(&entries);
        figure::legend(&sub, (plot.0.end - lw - 8, plot.1.start + 8), &entries).map_err(e)?;
    }
    figure::note(&root).map_err(e)?;
    root.present().map_err(e)
}

#[cfg(test)]
#[path = "thread_tests.rs"]
mod tests;
