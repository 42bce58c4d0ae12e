//! An animated GIF of a run: the thread moving and the trace it lays on the belt.
//!
//! Each frame has three panels, all with equal axis scales and fixed bounds over the
//! whole animation (so that motion is motion, not a change of scale):
//!
//! * the whole thread seen from −y (x-z), the belt as a line;
//! * the part of the thread near the belt (below `zoom` times the horizontal extent
//!   of its motion) in an oblique view (azimuth −60°, elevation 25°), with the
//!   contact point's path in the nozzle frame on the belt plane;
//! * the trace on the belt (the belt frame moved with the nozzle, as in
//!   [`crate::analysis::trace`]: `X = x(t*) + int_{t*}^{t} V ds`), laid up to the
//!   frame's time, with the contact point.
//!
//! The thread is the tube of its true radius ([`super::tube`]), coloured by radius
//! (viridis, fixed range over the animation). Frames are drawn with plotters into an
//! RGB buffer and encoded with the `gif` crate on one fixed palette ([`Palette`]:
//! the colours the panels use exactly, a viridis ramp, greys and a colour cube); a
//! pixel that did not change since the previous frame is transparent, so that a
//! frame costs only what moved.

use super::camera::Camera;
use super::scale::{Bounds, bounds, with_min_span};
use super::text::{H_HAT, Txt, V_HAT};
use super::tube::draw_tube;
use super::{ensure_font, plot_err};
use crate::analysis::ContactRecord;
use crate::error::{Result, StitchError};
use crate::math::Vec3;
use crate::view::Frame;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use std::ops::Range;
use std::path::Path;

/// Options of [`write_animation`].
#[derive(Clone, Debug)]
pub struct AnimationOptions {
    /// Title drawn above the panels (default empty).
    pub title: String,
    /// Width in pixels (default 960).
    pub width: u32,
    /// Height in pixels (default 400).
    pub height: u32,
    /// Display time of a frame, in hundredths of a second (default 6).
    pub delay_cs: u16,
    /// Most frames (longer series are thinned evenly; default 150).
    pub max_frames: usize,
    /// Also draw the last frame into this PNG (a still for pages and documents).
    pub poster: Option<std::path::PathBuf>,
}

impl Default for AnimationOptions {
    fn default() -> Self {
        AnimationOptions {
            title: String::new(),
            width: 960,
            height: 400,
            delay_cs: 6,
            max_frames: 150,
            poster: None,
        }
    }
}

const TITLE_H: u32 = 34;
/// Height of a panel's caption.
const CAP_H: u32 = 24;
/// The oblique panel draws the contact point's path over this much time before the
/// frame.
const PATH_TIME: f64 = 20.0;
const CAPTION: f64 = 15.0;
const TRACE: RGBColor = RGBColor(40, 70, 150);
const CONTACT: RGBColor = RGBColor(215, 40, 30);
const BELT: RGBColor = RGBColor(150, 150, 150);

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
type DrawResult = std::result::Result<
    (),
    plotters::drawing::DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>,
>;

fn point(f: &Frame, i: usize) -> Vec3 {
    Vec3::new(f.points[3 * i], f.points[3 * i + 1], f.points[3 * i + 2])
}

/// Per-edge radii (mean of the two vertices' `radius` field).
fn edge_radii(f: &Frame) -> Vec<f64> {
    let r = &f.fields[0];
    (0..f.n().saturating_sub(1))
        .map(|j| 0.5 * (r[j] + r[j + 1]))
        .collect()
}

/// Fixed geometry of the animation.
struct Layout {
    /// Side view bounds (x0, x1, z0, z1).
    side: Bounds,
    /// Height below which the oblique panel shows the thread.
    z_zoom: f64,
    /// Oblique panel bounds (projected).
    oblique: Bounds,
    /// Trace panel: the upstream end of X and the range of Y.
    trace_x0: f64,
    trace_y: (f64, f64),
    /// Radius range (colours) of the whole thread and of the part near the belt.
    r_lo: f64,
    r_hi: f64,
    near_r: (f64, f64),
    /// Nozzle position (x, y).
    nozzle: (f64, f64),
}

/// Ranges of `w x h` pixels with equal scales holding bounds `b` (padded by `pad`),
/// and the pixels per unit.
fn fit(b: (f64, f64, f64, f64), w: u32, h: u32, pad: f64) -> (Range<f64>, Range<f64>, f64) {
    let (x0, x1, y0, y1) = b;
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let (sx, sy) = ((x1 - x0) * (1.0 + pad), (y1 - y0) * (1.0 + pad));
    let ppu = (w as f64 / sx).min(h as f64 / sy);
    let (hw, hh) = (0.5 * w as f64 / ppu, 0.5 * h as f64 / ppu);
    (cx - hw..cx + hw, cy - hh..cy + hh, ppu)
}

/// Panel sizes: the side view's and the oblique view's widths and the top row's
/// height (below them, the trace over the whole width), without captions (pixels).
fn panels(o: &AnimationOptions) -> (u32, u32, u32, u32) {
    let body = o.height - TITLE_H;
    let top = (body as f64 * 0.62) as u32;
    let side = (o.width as f64 * 0.2) as u32;
    (side, o.width - side, top - CAP_H, body - top - CAP_H)
}

/// Radius range of the edges below `z` (all edges when none is).
fn radius_range(frames: &[Frame], z: f64) -> (f64, f64) {
    let near = frames.iter().flat_map(|f| {
        let r = edge_radii(f);
        (0..r.len())
            .filter(move |&j| point(f, j + 1).z() <= z)
            .map(move |j| (r[j], 0.0))
            .collect::<Vec<_>>()
    });
    let (lo, hi, _, _) = bounds(near);
    if lo.is_finite() && hi.is_finite() {
        (lo, hi)
    } else {
        let (lo, hi, _, _) = bounds(frames.iter().flat_map(edge_radii).map(|r| (r, 0.0)));
        (lo, hi)
    }
}

fn layout(frames: &[Frame], rec: &ContactRecord, o: &AnimationOptions) -> Layout {
    let (_, _, _, bh) = panels(o);
    let all = || {
        frames
            .iter()
            .flat_map(|f| (0..f.n()).map(move |i| point(f, i)))
    };
    let z1 = all().map(|p| p.z()).fold(0.0, f64::max);
    // The side view's width: the free thread (the laid part runs far downstream).
    let (x0, x1, _, _) = bounds(all().filter(|p| p.z() > 0.02 * z1).map(|p| (p.x(), p.z())));
    let side = (x0, x1, 0.0, z1);
    let nozzle = frames
        .first()
        .map_or((0.0, 0.0), |f| (f.points[0], f.points[1]));
    // The motion near the belt: the contact path's extent about the nozzle axis.
    let (cx0, cx1, cy0, cy1) = with_min_span(
        bounds(rec.x.iter().zip(&rec.y).map(|(&x, &y)| (x, y))),
        0.02,
    );
    let extent = (cx1 - cx0).max(cy1 - cy0);
    let z_zoom = (1.2 * extent).max(0.05).min(z1);
    let cam = Camera::new(-60.0, 25.0);
    let near = all()
        .filter(|p| p.z() <= z_zoom)
        .map(|p| cam.project(p))
        .chain(
            [(cx0, cy0), (cx1, cy0), (cx0, cy1), (cx1, cy1)]
                .into_iter()
                .map(|(x, y)| cam.project(Vec3::new(x + nozzle.0, y + nozzle.1, 0.0))),
        );
    let ob = bounds(near);
    // Trace: the whole transverse range; along the belt from just upstream of the
    // most upstream contact point.
    let (lo_y, hi_y) = (cy0 - 0.15 * (cy1 - cy0), cy1 + 0.15 * (cy1 - cy0));
    let span_x = (hi_y - lo_y) * o.width as f64 / bh as f64;
    let (r_lo, r_hi) = radius_range(frames, f64::INFINITY);
    let near_r = radius_range(frames, z_zoom);
    Layout {
        side,
        z_zoom,
        oblique: ob,
        trace_x0: cx0 - 0.03 * span_x,
        trace_y: (lo_y, hi_y),
        r_lo,
        r_hi,
        near_r,
        nozzle,
    }
}

/// What a frame shows beside the thread (nozzle-frame and belt coordinates).
struct Contact<'a> {
    /// The trace laid so far, in the belt frame.
    trace: &'a [(f64, f64)],
    /// The contact point's recent path in the nozzle frame.
    path: &'a [(f64, f64)],
    /// The contact point now.
    now: Option<(f64, f64)>,
}

fn draw_frame(
    root: &Area,
    f: &Frame,
    c: &Contact,
    lay: &Layout,
    o: &AnimationOptions,
) -> DrawResult {
    root.fill(&WHITE)?;
    let head = format!(
        "{}    t = {:.1}, {H_HAT} = {:.3}, {V_HAT} = {:.4}",
        o.title, f.t, f.h, f.v
    );
    Txt::new(22.0)
        .anchor(HPos::Center, VPos::Top)
        .draw(root, (o.width as i32 / 2, 8), &head)?;
    let body = root.margin(TITLE_H, 0, 0, 0);
    let (ws, _, th, _) = panels(o);
    let rows = body.split_by_breakpoints([] as [i32; 0], [(th + CAP_H) as i32]);
    let top = rows[0].split_by_breakpoints([ws as i32], [] as [i32; 0]);
    let panels = [top[0].clone(), top[1].clone(), rows[1].clone()];
    let radii = edge_radii(f);
    let n = f.n();
    let cap = |a: &Area, s: &str| -> DrawResult {
        Txt::new(CAPTION)
            .color(RGBColor(60, 60, 60))
            .anchor(HPos::Center, VPos::Top)
            .draw(a, (a.dim_in_pixel().0 as i32 / 2, 2), s)
    };
    // Whole thread, side view.
    {
        let a = &panels[0];
        cap(a, "side view")?;
        let a = a.margin(CAP_H, 0, 2, 2);
        let (aw, ah) = a.dim_in_pixel();
        let (xr, zr, ppu) = fit(lay.side, aw, ah, 0.08);
        let mut ch = ChartBuilder::on(&a).build_cartesian_2d(xr.clone(), zr)?;
        ch.draw_series(std::iter::once(PathElement::new(
            vec![(xr.start, 0.0), (xr.end, 0.0)],
            BELT.stroke_width(2),
        )))?;
        let pts: Vec<(f64, f64)> = (0..n).map(|i| (point(f, i).x(), point(f, i).z())).collect();
        let depth: Vec<f64> = (0..n.saturating_sub(1))
            .map(|j| -(point(f, j).y() + point(f, j + 1).y()))
            .collect();
        let cosines = edge_cosines(f, Vec3::EY);
        draw_tube(
            &mut ch, &pts, &radii, &cosines, &depth, ppu, lay.r_lo, lay.r_hi,
        )?;
    }
    // Near the belt, oblique.
    {
        let a = &panels[1];
        cap(a, "near the belt (oblique view), contact path")?;
        let a = a.margin(CAP_H, 0, 4, 4);
        let cam = Camera::new(-60.0, 25.0);
        let (aw, ah) = a.dim_in_pixel();
        let (xr, yr, ppu) = fit(lay.oblique, aw, ah, 0.1);
        let mut ch = ChartBuilder::on(&a).build_cartesian_2d(xr, yr)?;
        let path: Vec<(f64, f64)> = c
            .path
            .iter()
            .map(|&(x, y)| cam.project(Vec3::new(x + lay.nozzle.0, y + lay.nozzle.1, 0.0)))
            .collect();
        ch.draw_series(std::iter::once(PathElement::new(
            path,
            BELT.stroke_width(1),
        )))?;
        // Edges below the zoom height (and the one crossing it).
        let keep: Vec<usize> = (0..n.saturating_sub(1))
            .filter(|&j| point(f, j + 1).z() <= lay.z_zoom)
            .collect();
        if let Some(&first) = keep.first() {
            let pts: Vec<(f64, f64)> = (first..n).map(|i| cam.project(point(f, i))).collect();
            let r = &radii[first..];
            let depth: Vec<f64> = (first..n - 1)
                .map(|j| (point(f, j) + point(f, j + 1)).dot(cam.toward))
                .collect();
            let cosines: Vec<f64> = edge_cosines(f, cam.toward)[first..].to_vec();
            let (lo, hi) = lay.near_r;
            draw_tube(&mut ch, &pts, r, &cosines, &depth, ppu, lo, hi)?;
        }
        if let Some((x, y)) = c.now {
            let p = cam.project(Vec3::new(x + lay.nozzle.0, y + lay.nozzle.1, 0.0));
            ch.draw_series(std::iter::once(Circle::new(p, 4, CONTACT.filled())))?;
        }
    }
    // Trace on the belt.
    {
        let a = &panels[2];
        cap(
            a,
            "trace on the belt (belt moving \u{2192}), contact point red",
        )?;
        let a = a.margin(CAP_H, 4, 4, 4);
        let (aw, ah) = a.dim_in_pixel();
        let (y0, y1) = lay.trace_y;
        let xr = lay.trace_x0..lay.trace_x0 + (y1 - y0) * aw as f64 / ah as f64;
        let yr = y0..y1;
        let mut ch = ChartBuilder::on(&a).build_cartesian_2d(xr.clone(), yr.clone())?;
        a.draw(&Rectangle::new(
            [
                (0, 0),
                (a.dim_in_pixel().0 as i32 - 1, a.dim_in_pixel().1 as i32 - 1),
            ],
            BELT.stroke_width(1),
        ))?;
        let pts: Vec<(f64, f64)> = c
            .trace
            .iter()
            .copied()
            .filter(|&(x, _)| x <= xr.end + 0.05 * (xr.end - xr.start))
            .collect();
        ch.draw_series(std::iter::once(PathElement::new(
            pts,
            TRACE.stroke_width(2),
        )))?;
        ch.draw_series(std::iter::once(Cross::new(
            (0.0, 0.0),
            5,
            BLACK.stroke_width(1),
        )))?;
        if let Some(p) = c.now {
            ch.draw_series(std::iter::once(Circle::new(p, 4, CONTACT.filled())))?;
        }
    }
    Ok(())
}

fn edge_cosines(f: &Frame, view: Vec3) -> Vec<f64> {
    (0..f.n().saturating_sub(1))
        .map(|j| {
            let e = point(f, j + 1) - point(f, j);
            let l = e.norm();
            if l > 0.0 { e.dot(view) / l } else { 1.0 }
        })
        .collect()
}

/// Indices of at most `max` of `n` items, evenly spread, the last one kept.
fn thin(n: usize, max: usize) -> Vec<usize> {
    if n <= max {
        return (0..n).collect();
    }
    let mut v: Vec<usize> = (0..max)
        .map(|k| ((k as f64) * (n - 1) as f64 / (max - 1) as f64).round() as usize)
        .collect();
    v.dedup();
    v
}

/// Write `path`, an animated GIF of `frames` (thread snapshots, in time order) and of
/// the trace of `rec` (the contact record, covering at least the frames' times).
/// Returns the number of frames written.
///
/// Fails with [`StitchError::Config`] when there are fewer than two frames or an
/// empty record, and with an I/O or plotting error when the file cannot be written.
pub fn write_animation(
    path: &Path,
    frames: &[Frame],
    rec: &ContactRecord,
    o: &AnimationOptions,
) -> Result<usize> {
    if frames.len() < 2 {
        return Err(StitchError::invalid(
            "animation",
            "fewer than two thread snapshots to animate",
        ));
    }
    if rec.is_empty() {
        return Err(StitchError::invalid("animation", "no contact record"));
    }
    if frames.iter().any(|f| f.n() < 2 || f.fields.is_empty()) {
        return Err(StitchError::invalid(
            "animation",
            "a snapshot has fewer than two vertices",
        ));
    }
    ensure_font();
    let keep = thin(frames.len(), o.max_frames.max(2));
    let chosen: Vec<Frame> = keep.iter().map(|&k| frames[k].clone()).collect();
    // The record over the frames' span, for the bounds.
    let (t0, t1) = (chosen[0].t, chosen[chosen.len() - 1].t);
    let mut span = ContactRecord::default();
    for i in 0..rec.len() {
        if rec.t[i] >= t0 - 1e-9 && rec.t[i] <= t1 + 1e-9 {
            span.push(rec.t[i], rec.x[i], rec.y[i], rec.h[i], rec.v[i]);
        }
    }
    if span.is_empty() {
        return Err(StitchError::invalid(
            "animation",
            format!("the contact record does not cover the snapshots' times {t0} .. {t1}"),
        ));
    }
    let lay = layout(&chosen, &span, o);
    // Belt displacement s(t_i) from the record's start (trapezoidal).
    let n = rec.len();
    let mut s = vec![0.0; n];
    for i in 1..n {
        s[i] = s[i - 1] + 0.5 * (rec.v[i] + rec.v[i - 1]) * (rec.t[i] - rec.t[i - 1]);
    }
    let file = std::fs::File::create(path).map_err(|e| StitchError::io(path, e))?;
    let (w, h) = (o.width, o.height);
    let gerr = |e: gif::EncodingError| plot_err(path, e);
    let mut enc = gif::Encoder::new(
        std::io::BufWriter::new(file),
        w as u16,
        h as u16,
        &Palette::new().rgb(),
    )
    .map_err(gerr)?;
    enc.set_repeat(gif::Repeat::Infinite).map_err(gerr)?;
    let mut buf = vec![0u8; (w * h * 3) as usize];
    let mut pal = Palette::new();
    // Samples further downstream than this are off the trace panel.
    let (y0, y1) = lay.trace_y;
    let x_end = lay.trace_x0 + 1.1 * (y1 - y0) * w as f64 / panels(o).3 as f64;
    for f in &chosen {
        // Samples laid up to the frame's time, moved by the belt since.
        let k = rec.t.partition_point(|&t| t <= f.t + 1e-9);
        let sk = if k > 0 { s[k - 1] } else { 0.0 };
        let mut trace = Vec::new();
        for i in (0..k).rev() {
            let x = rec.x[i] + sk - s[i];
            trace.push((x, rec.y[i]));
            if x > x_end {
                break;
            }
        }
        trace.reverse();
        let now = (k > 0).then(|| (rec.x[k - 1], rec.y[k - 1]));
        let first = rec.t.partition_point(|&t| t < f.t - PATH_TIME);
        let recent: Vec<(f64, f64)> = (first..k).map(|i| (rec.x[i], rec.y[i])).collect();
        let c = Contact {
            trace: &trace,
            path: &recent,
            now,
        };
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            draw_frame(&root, f, &c, &lay, o).map_err(|e| plot_err(path, e))?;
            root.present().map_err(|e| plot_err(path, e))?;
        }
        let frame = pal.frame(&buf, w as u16, h as u16, o.delay_cs);
        enc.write_frame(&frame).map_err(gerr)?;
        if let Some(p) = o.poster.as_deref()
            && std::ptr::eq(f, &chosen[chosen.len() - 1])
        {
            let root = BitMapBackend::new(p, (w, h)).into_drawing_area();
            draw_frame(&root, f, &c, &lay, o).map_err(|e| plot_err(p, e))?;
            root.present().map_err(|e| plot_err(p, e))?;
        }
    }
    Ok(chosen.len())
}

/// The fixed palette of the animation and the mapping of RGB pixels to it.
///
/// Entries: the panels' own colours (exact), 64 steps of viridis, 24 greys, a
/// 5 x 5 x 5 colour cube, and the last entry (255) transparent. Each distinct colour
/// is mapped once to its nearest entry (squared RGB distance) and cached.
pub struct Palette {
    colours: Vec<[u8; 3]>,
    cache: std::collections::HashMap<[u8; 3], u8>,
    /// Indices of the previous frame (empty before the first).
    prev: Vec<u8>,
}

impl Default for Palette {
    fn default() -> Self {
        Self::new()
    }
}

impl Palette {
    /// Index of the transparent entry.
    pub const TRANSPARENT: u8 = 255;

    /// The fixed palette of the animation's colours, with its transparent entry.
    pub fn new() -> Self {
        let rgb = |c: RGBColor| [c.0, c.1, c.2];
        let mut colours = vec![
            [255, 255, 255],
            [0, 0, 0],
            rgb(TRACE),
            rgb(CONTACT),
            rgb(BELT),
            [60, 60, 60],
        ];
        for k in 0..64 {
            colours.push(rgb(super::scale::viridis(k as f64 / 63.0)));
        }
        for k in 0..24 {
            let g = (k * 255 / 23) as u8;
            colours.push([g, g, g]);
        }
        for r in 0..5 {
            for g in 0..5 {
                for b in 0..5 {
                    colours.push([r * 63, g * 63, b * 63]);
                }
            }
        }
        assert!(colours.len() < 255);
        colours.resize(256, [255, 255, 255]);
        Palette {
            colours,
            cache: std::collections::HashMap::new(),
            prev: Vec::new(),
        }
    }

    /// The palette as `r g b` triples (the GIF's global colour table).
    pub fn rgb(&self) -> Vec<u8> {
        self.colours.iter().flatten().copied().collect()
    }

    /// The entry nearest to `c` (never the transparent one).
    pub fn index(&mut self, c: [u8; 3]) -> u8 {
        if let Some(&i) = self.cache.get(&c) {
            return i;
        }
        let d = |p: &[u8; 3]| {
            (0..3)
                .map(|k| (p[k] as i32 - c[k] as i32).pow(2))
                .sum::<i32>()
        };
        let i = (0..Self::TRANSPARENT as usize)
            .min_by_key(|&k| d(&self.colours[k]))
            .unwrap_or(0) as u8;
        self.cache.insert(c, i);
        i
    }

    /// The GIF frame of the RGB image `buf` (`w x h`), shown for `delay` hundredths
    /// of a second: pixels unchanged since the previous frame are transparent, and
    /// the frame is cut to the rectangle that changed.
    pub fn frame(&mut self, buf: &[u8], w: u16, h: u16, delay: u16) -> gif::Frame<'static> {
        let idx: Vec<u8> = buf
            .chunks_exact(3)
            .map(|p| self.index([p[0], p[1], p[2]]))
            .collect();
        let (wu, hu) = (w as usize, h as usize);
        let mut f = gif::Frame {
            delay,
            dispose: gif::DisposalMethod::Keep,
            ..gif::Frame::default()
        };
        if self.prev.len() != idx.len() {
            f.width = w;
            f.height = h;
            f.buffer = std::borrow::Cow::Owned(idx.clone());
        } else {
            // The rectangle of changed pixels (at least one pixel).
            let (mut x0, mut x1, mut y0, mut y1) = (wu, 0, hu, 0);
            for y in 0..hu {
                for x in 0..wu {
                    if idx[y * wu + x] != self.prev[y * wu + x] {
                        x0 = x0.min(x);
                        x1 = x1.max(x);
                        y0 = y0.min(y);
                        y1 = y1.max(y);
                    }
                }
            }
            if x0 > x1 {
                (x0, x1, y0, y1) = (0, 0, 0, 0);
            }
            let mut out = Vec::with_capacity((x1 - x0 + 1) * (y1 - y0 + 1));
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let k = y * wu + x;
                    out.push(if idx[k] == self.prev[k] {
                        Self::TRANSPARENT
                    } else {
                        idx[k]
                    });
                }
            }
            f.left = x0 as u16;
            f.top = y0 as u16;
            f.width = (x1 - x0 + 1) as u16;
            f.height = (y1 - y0 + 1) as u16;
            f.transparent = Some(Self::TRANSPARENT);
            f.buffer = std::borrow::Cow::Owned(out);
        }
        self.prev = idx;
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_palette_keeps_the_panels_colours_and_frames_carry_only_changes() {
        let mut p = Palette::new();
        for c in [TRACE, CONTACT, BELT, WHITE, BLACK] {
            let i = p.index([c.0, c.1, c.2]) as usize;
            assert_eq!(p.colours[i], [c.0, c.1, c.2], "{c:?} exact");
        }
        let (w, h) = (8u16, 4u16);
        let mut img = vec![255u8; 8 * 4 * 3];
        let first = p.frame(&img, w, h, 5);
        assert_eq!((first.width, first.height), (8, 4));
        assert!(first.buffer.iter().all(|&i| i == 0), "white is entry 0");
        // One red pixel at (5, 2): the next frame is that pixel alone.
        let k = (2 * 8 + 5) * 3;
        img[k..k + 3].copy_from_slice(&[CONTACT.0, CONTACT.1, CONTACT.2]);
        let second = p.frame(&img, w, h, 5);
        assert_eq!(
            (second.left, second.top, second.width, second.height),
            (5, 2, 1, 1)
        );
        assert_eq!(
            p.colours[second.buffer[0] as usize],
            [CONTACT.0, CONTACT.1, CONTACT.2]
        );
        // Nothing changed: one transparent pixel.
        let third = p.frame(&img, w, h, 5);
        assert_eq!(third.buffer.as_ref(), &[Palette::TRANSPARENT]);
    }
}
