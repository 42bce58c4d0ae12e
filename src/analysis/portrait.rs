//! Frequency portrait: the principal peak frequencies of x and y of every window against
//! the control parameter that varies along the record (`H^`, or `V^` if `H^` is
//! constant), as in the paper's frequency-content figure along the line AB.

use super::report::Analysis;

/// Which control parameter the portrait is drawn against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Fall height `H^`.
    Height,
    /// Belt speed `V^`.
    BeltSpeed,
}

/// One point of the portrait.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PortraitPoint {
    /// Control parameter (window mean).
    pub param: f64,
    /// Peak frequency.
    pub omega: f64,
    /// Peak amplitude relative to the window's largest peak.
    pub rel_amplitude: f64,
    /// True for a peak of y, false for x.
    pub is_y: bool,
}

/// Relative amplitude above which a peak is "principal" and drawn.
pub const PRINCIPAL: f64 = 0.1;

/// Smallest relative spread `(max - min) / max(|mean|, 1e-12)` of the window means that
/// counts as a varying parameter.
pub const VARIES: f64 = 1e-6;

/// The control parameter that varies over the windows, if any (`H^` first).
pub fn varying_control(a: &Analysis) -> Option<Control> {
    let spread = |f: &dyn Fn(&super::report::WindowResult) -> f64| {
        let (lo, hi, sum) = a
            .windows
            .iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY, 0.0), |(lo, hi, s), v| {
                (lo.min(v), hi.max(v), s + v)
            });
        let mean = sum / a.windows.len().max(1) as f64;
        (hi - lo) / mean.abs().max(1e-12)
    };
    if a.windows.len() < 2 {
        return None;
    }
    if spread(&|w| w.h) > VARIES {
        Some(Control::Height)
    } else if spread(&|w| w.v) > VARIES {
        Some(Control::BeltSpeed)
    } else {
        None
    }
}

/// Points of the portrait against `control`: every peak of at least [`PRINCIPAL`] of its
/// window's largest peak.
pub fn portrait_points(a: &Analysis, control: Control) -> Vec<PortraitPoint> {
    let mut out = Vec::new();
    for w in &a.windows {
        let param = match control {
            Control::Height => w.h,
            Control::BeltSpeed => w.v,
        };
        let a_max = w
            .peaks_x
            .iter()
            .chain(&w.peaks_y)
            .fold(0.0, |m: f64, p| m.max(p.amplitude));
        if a_max.is_nan() || a_max <= 0.0 {
            continue;
        }
        for (ps, is_y) in [(&w.peaks_x, false), (&w.peaks_y, true)] {
            for p in ps.iter().filter(|p| p.amplitude >= PRINCIPAL * a_max) {
                out.push(PortraitPoint {
                    param,
                    omega: p.omega,
                    rel_amplitude: p.amplitude / a_max,
                    is_y,
                });
            }
        }
    }
    out
}
