//! A thread drawn to scale: the outline, under orthographic projection, of a tube
//! of the thread's true radius about its centre-line.
//!
//! Each edge is a cylinder of its radius `sqrt(A/pi)`; its outline is the band of
//! that half-width about the projected edge, closed at both ends by half of the
//! projected end circle ([`cylinder_outline`]); the gap a bend leaves between two
//! bands is filled by a quadrilateral that never reaches beyond the tube
//! ([`joint`]), however short the edges (near the nozzle they are much shorter than
//! the radius). Far edges are drawn first.

use super::scale::viridis;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// The colour of radius `r` on the viridis scale from `lo` to `hi`.
pub fn color_of(r: f64, lo: f64, hi: f64) -> RGBColor {
    if hi > lo {
        viridis((r - lo) / (hi - lo))
    } else {
        viridis(0.5)
    }
}

/// Points per half-ellipse of a tube's end.
const END_POINTS: usize = 12;

/// The outline, under orthographic projection, of a cylinder of radius `r` whose
/// axis projects to the segment `a`-`b` (data units) and makes an angle with the
/// viewing direction of cosine `c`: the band of half-width `r` about the segment,
/// closed at each end by half of the projected end circle, an ellipse of
/// semi-axes `r` (across) and `c r` (along). Seen end-on (`a = b`), the circle.
pub fn cylinder_outline(a: (f64, f64), b: (f64, f64), r: f64, c: f64) -> Vec<(f64, f64)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let l = dx.hypot(dy);
    let c = c.abs().min(1.0);
    let (d, c) = if l > 1e-12 * r && l.is_finite() {
        ((dx / l, dy / l), c)
    } else {
        ((1.0, 0.0), 1.0)
    };
    let n = (-d.1, d.0);
    let mut out = Vec::with_capacity(2 * END_POINTS + 2);
    // Half-ellipse about `p` from +n to -n through the side `s d` (s = +-1).
    let mut half = |p: (f64, f64), s: f64| {
        for k in 0..=END_POINTS {
            let phi = std::f64::consts::PI * k as f64 / END_POINTS as f64;
            let (across, along) = (phi.cos() * r, phi.sin() * c * r * s);
            let across = across * s;
            out.push((
                p.0 + n.0 * across + d.0 * along,
                p.1 + n.1 * across + d.1 * along,
            ));
        }
    };
    half(b, 1.0);
    half(a, -1.0);
    out
}

/// The gap between the bands of two edges `a`-`b` (radius `ra`) and `b`-`c`
/// (radius `rc`) at a bend: the quadrilateral joining their ends across `b`. It lies
/// between the two bands' end lines, so it never reaches beyond the tube, however
/// short the edges. `None` where an edge is seen end-on.
fn joint(a: (f64, f64), b: (f64, f64), c: (f64, f64), ra: f64, rc: f64) -> Option<Vec<(f64, f64)>> {
    let normal = |p: (f64, f64), q: (f64, f64)| {
        let (dx, dy) = (q.0 - p.0, q.1 - p.1);
        let l = dx.hypot(dy);
        (l > 0.0 && l.is_finite()).then(|| (-dy / l, dx / l))
    };
    let (n1, n2) = (normal(a, b)?, normal(b, c)?);
    Some(vec![
        (b.0 + ra * n1.0, b.1 + ra * n1.1),
        (b.0 + rc * n2.0, b.1 + rc * n2.1),
        (b.0 - rc * n2.0, b.1 - rc * n2.1),
        (b.0 - ra * n1.0, b.1 - ra * n1.1),
    ])
}

/// Draw a projected tube: edge `j` from `pts[j]` to `pts[j + 1]` at radius
/// `radii[j]` (data units; at least one pixel), its axis at an angle of cosine
/// `cosines[j]` to the viewing direction, in increasing order of `depth[j]` (far
/// first), coloured by radius between `lo` and `hi` (viridis); the gap at each bend
/// is filled ([`joint`]). `ppu`: pixels per data unit, the same on both axes.
#[allow(clippy::too_many_arguments)]
pub fn draw_tube<DB: DrawingBackend>(
    chart: &mut ChartContext<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    pts: &[(f64, f64)],
    radii: &[f64],
    cosines: &[f64],
    depth: &[f64],
    ppu: f64,
    lo: f64,
    hi: f64,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let ne = pts
        .len()
        .saturating_sub(1)
        .min(radii.len())
        .min(depth.len())
        .min(cosines.len());
    let mut order: Vec<usize> = (0..ne).collect();
    order.sort_by(|&a, &b| depth[a].total_cmp(&depth[b]));
    let min_r = 1.0 / ppu.max(1e-300);
    for j in order {
        let c = color_of(radii[j], lo, hi);
        let r = radii[j].max(min_r);
        let outline = cylinder_outline(pts[j], pts[j + 1], r, cosines[j]);
        chart.draw_series(std::iter::once(Polygon::new(outline, c.filled())))?;
        if j + 1 < ne
            && let Some(wedge) = joint(pts[j], pts[j + 1], pts[j + 2], r, radii[j + 1].max(min_r))
        {
            chart.draw_series(std::iter::once(Polygon::new(wedge, c.filled())))?;
        }
    }
    Ok(())
}
