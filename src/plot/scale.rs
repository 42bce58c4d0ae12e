//! Scales for plots: the viridis colour map, bounding boxes, equal-aspect ranges,
//! "nice" grid steps and clean tick labels.

use plotters::style::RGBColor;
use std::ops::Range;

/// A bounding box `(x0, x1, y0, y1)`.
pub type Bounds = (f64, f64, f64, f64);

/// Viridis colour map, `t` in [0, 1] (clamped).
pub fn viridis(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * 4.0;
    let k = (x.floor() as usize).min(3);
    let f = x - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |p: f64, q: f64| (p + f * (q - p)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Bounding box `(x0, x1, y0, y1)` of the finite points; the unit box if none.
pub fn bounds(pts: impl Iterator<Item = (f64, f64)>) -> Bounds {
    let mut b = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in pts.filter(|(x, y)| x.is_finite() && y.is_finite()) {
        b = (b.0.min(x), b.1.max(x), b.2.min(y), b.3.max(y));
    }
    if b.0.is_finite() {
        b
    } else {
        (0.0, 1.0, 0.0, 1.0)
    }
}

/// The box widened about its centre so that each side is at least `min`.
pub fn with_min_span(b: Bounds, min: f64) -> Bounds {
    let widen = |lo: f64, hi: f64| {
        let grow = 0.5 * (min - (hi - lo)).max(0.0);
        (lo - grow, hi + grow)
    };
    let (x0, x1) = widen(b.0, b.1);
    let (y0, y1) = widen(b.2, b.3);
    (x0, x1, y0, y1)
}

/// Ranges containing the box, padded by `pad` (fraction of the larger span) and
/// widened along one axis so that one data unit has the same length in pixels on
/// both axes of a `w x h` pixel plot. Returns the ranges and pixels per unit.
pub fn equal_aspect(b: Bounds, w: u32, h: u32, pad: f64) -> (Range<f64>, Range<f64>, f64) {
    let (w, h) = (f64::from(w.max(1)), f64::from(h.max(1)));
    let span = (b.1 - b.0).max(b.3 - b.2).max(1e-9);
    let (sx, sy) = (b.1 - b.0 + 2.0 * pad * span, b.3 - b.2 + 2.0 * pad * span);
    let unit = (sx / w).max(sy / h); // data units per pixel
    let (cx, cy) = (0.5 * (b.0 + b.1), 0.5 * (b.2 + b.3));
    let (hx, hy) = (0.5 * unit * w, 0.5 * unit * h);
    (cx - hx..cx + hx, cy - hy..cy + hy, 1.0 / unit)
}

/// A "nice" grid step (1, 2 or 5 times a power of ten) near `span / n`.
pub fn nice_step(span: f64, n: f64) -> f64 {
    let raw = (span / n).max(1e-12);
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    p * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}

/// The typographic minus sign used in tick labels.
pub const MINUS: char = '\u{2212}';

/// Tick labels for an axis spanning `r`: shortest form (`0.5`, `2`, never `2.0`),
/// a true minus sign, and the floating-point dust that plotters' default shows as
/// "-0.0" rounded off, so that zero is always written `0`.
pub fn tick_formatter(r: &Range<f64>) -> impl Fn(&f64) -> String + use<> {
    let quantum = nice_step((r.end - r.start).abs(), 1.0) * 1e-6;
    move |v: &f64| {
        if !v.is_finite() {
            return String::new();
        }
        let q = (v / quantum).round() * quantum;
        let s = format!("{:.6}", q.abs());
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "0" {
            "0".into()
        } else if q < 0.0 {
            format!("{MINUS}{s}")
        } else {
            s.to_string()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// No tick label is a negative zero: every multiple of the grid step, shifted by
    /// float dust of either sign, over axes of every scale from 1e-6 to 1e4,
    /// symmetric or not.
    #[test]
    fn no_tick_label_is_a_negative_zero() {
        let negative_zero = |s: &str| {
            let body = s.trim_start_matches(['-', MINUS]);
            s != body && body.chars().all(|c| c == '0' || c == '.')
        };
        assert!(negative_zero("-0.0") && negative_zero("\u{2212}0") && !negative_zero("0"));
        for e in -6..=4 {
            for (lo, hi) in [(-1.0, 1.0), (-0.3, 0.7), (-2.0, 0.0), (0.0, 5.0)] {
                let s = 10f64.powi(e);
                let r = lo * s..hi * s;
                let (f, step) = (tick_formatter(&r), nice_step(hi * s - lo * s, 6.0));
                for k in -12..=12 {
                    for dust in [0.0, 1e-17, -1e-17, 3e-16 * s, -3e-16 * s, -1e-13 * step] {
                        let v = k as f64 * step + dust;
                        let label = f(&v);
                        assert!(!negative_zero(&label), "{v:e} on {r:?} gave {label}");
                        if k == 0 {
                            assert_eq!(label, "0", "{v:e} on {r:?}");
                        }
                    }
                }
                assert_eq!(f(&-0.0), "0");
            }
        }
    }

    #[test]
    fn equal_aspect_has_equal_pixels_per_unit() {
        let (xr, yr, ppu) = equal_aspect((0.0, 2.0, -0.1, 0.3), 800, 300, 0.05);
        let (ux, uy) = ((xr.end - xr.start) / 800.0, (yr.end - yr.start) / 300.0);
        assert!((ux - uy).abs() < 1e-12 * ux && (1.0 / ux - ppu).abs() < 1e-9 * ppu);
        assert!(xr.start < 0.0 && xr.end > 2.0 && yr.start < -0.1 && yr.end > 0.3);
        let b = with_min_span((1.0, 1.0, 0.0, 5.0), 0.5);
        assert_eq!(b, (0.75, 1.25, 0.0, 5.0));
        assert_eq!(bounds(std::iter::empty()), (0.0, 1.0, 0.0, 1.0));
    }

    #[test]
    fn steps_ticks_and_colours() {
        assert_eq!(nice_step(1.0, 6.0), 0.2);
        assert_eq!(nice_step(30.0, 6.0), 5.0);
        let f = tick_formatter(&(-1.0..1.0));
        assert_eq!(f(&-1e-17), "0");
        assert_eq!(f(&0.30000000000000004), "0.3");
        assert_eq!(f(&-0.5), "\u{2212}0.5");
        assert_eq!(f(&2.0), "2");
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(
            tick_formatter(&(0.0..1e-3))(&-4e-10),
            "0",
            "below the quantum"
        );
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(f64::NAN), viridis(0.0));
    }
}
