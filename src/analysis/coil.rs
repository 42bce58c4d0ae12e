//! Steady-coiling measurements from a contact-point record (docs/model.md,
//! Contact point).
//!
//! Over a window of samples: the coil centre `c` is the mean contact point, the angle
//! `theta(t) = atan2(y - c_y, x - c_x)` is unwrapped, and the coiling frequency is
//! the least-squares slope `Omega = |d theta / dt|`. The coil radius `R` is the mean
//! of `|r - c|`, its scatter the relative standard deviation (a clean circle has a
//! small scatter; a precessing rosette a large one).

use super::record::ContactRecord;
use serde::Serialize;
use std::f64::consts::PI;

/// What a window of contact points says about the coil.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CoilMeasure {
    /// Coiling frequency (rad per unit time), positive.
    pub omega: f64,
    /// Sense of rotation: +1 counter-clockwise seen from above, -1 clockwise.
    pub sense: f64,
    /// Mean coil radius.
    pub radius: f64,
    /// Relative standard deviation of the radius.
    pub radius_scatter: f64,
    /// Centre of the coil.
    pub center: (f64, f64),
    /// Number of turns in the window.
    pub periods: f64,
}

/// The coil over the last third of `rec` (the first two thirds are left to the
/// start-up transient), the measure every run summary and convergence table reports;
/// `None` for a record of 30 samples or fewer, or one whose contact point does not
/// move.
pub fn measure_last_third(rec: &ContactRecord) -> Option<CoilMeasure> {
    let n = rec.len();
    if n <= 30 {
        return None;
    }
    let i0 = n - n / 3;
    measure(&rec.t[i0..], &rec.x[i0..], &rec.y[i0..])
}

/// Radius scatter of the coil over windows of `periods` coil periods of `2 pi / omega`
/// (samples `dt` apart), every half window: how steady a circle stays. `None` when a
/// window is shorter than [`measure`] needs or its contact point does not move.
pub fn window_scatters(
    t: &[f64],
    x: &[f64],
    y: &[f64],
    omega: f64,
    periods: f64,
    dt: f64,
) -> Option<Vec<f64>> {
    let win = (periods * 2.0 * std::f64::consts::PI / omega / dt) as usize;
    let n = t.len().min(x.len()).min(y.len());
    let mut out = Vec::new();
    let mut k = 0;
    while k + win <= n {
        out.push(measure(&t[k..k + win], &x[k..k + win], &y[k..k + win])?.radius_scatter);
        k += (win / 2).max(1);
    }
    Some(out)
}

/// Measure the coil over the samples `(t, x, y)`; `None` for fewer than 8 samples or
/// a contact point that does not move.
pub fn measure(t: &[f64], x: &[f64], y: &[f64]) -> Option<CoilMeasure> {
    let n = t.len().min(x.len()).min(y.len());
    if n < 8 {
        return None;
    }
    let cx = x[..n].iter().sum::<f64>() / n as f64;
    let cy = y[..n].iter().sum::<f64>() / n as f64;
    let r: Vec<f64> = (0..n)
        .map(|i| ((x[i] - cx).powi(2) + (y[i] - cy).powi(2)).sqrt())
        .collect();
    let radius = r.iter().sum::<f64>() / n as f64;
    if radius.is_nan() || radius <= 0.0 {
        return None;
    }
    let var = r.iter().map(|v| (v - radius).powi(2)).sum::<f64>() / n as f64;
    let mut theta = Vec::with_capacity(n);
    let mut prev = 0.0;
    let mut offset = 0.0;
    for i in 0..n {
        let a = (y[i] - cy).atan2(x[i] - cx);
        if i > 0 {
            let mut d = a - prev;
            while d > PI {
                d -= 2.0 * PI;
                offset -= 2.0 * PI;
            }
            while d < -PI {
                d += 2.0 * PI;
                offset += 2.0 * PI;
            }
        }
        prev = a;
        theta.push(a + offset);
    }
    let tm = t[..n].iter().sum::<f64>() / n as f64;
    let thm = theta.iter().sum::<f64>() / n as f64;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for i in 0..n {
        sxy += (t[i] - tm) * (theta[i] - thm);
        sxx += (t[i] - tm).powi(2);
    }
    if sxx <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    Some(CoilMeasure {
        omega: slope.abs(),
        sense: slope.signum(),
        radius,
        radius_scatter: var.sqrt() / radius,
        center: (cx, cy),
        periods: (theta[n - 1] - theta[0]).abs() / (2.0 * PI),
    })
}

/// Whether the coiling frequency over the record's tail has been stable to `tol`
/// (relative) over at least `periods` turns: the tail spanning `periods` turns is cut
/// into one-turn pieces whose frequencies must all lie within `tol` of their mean.
/// Returns the measure over the tail when steady.
pub fn steady(t: &[f64], x: &[f64], y: &[f64], periods: f64, tol: f64) -> Option<CoilMeasure> {
    let n = t.len();
    if n < 16 {
        return None;
    }
    // Estimate the frequency over the last quarter to size the tail.
    let q = n - n / 4;
    let est = measure(&t[q..], &x[q..], &y[q..])?;
    if est.omega <= 0.0 {
        return None;
    }
    let period = 2.0 * PI / est.omega;
    let t_end = t[n - 1];
    let start = t.partition_point(|&ti| ti < t_end - periods * period);
    // The record must span the whole tail (to within a sample or so).
    if t[0] > t_end - 0.98 * periods * period {
        return None;
    }
    let tail = measure(&t[start..], &x[start..], &y[start..])?;
    let pieces = periods.floor() as usize;
    let mut omegas = Vec::new();
    for k in 0..pieces {
        let a = t_end - (k as f64 + 1.0) * period;
        let b = t_end - k as f64 * period;
        let i0 = t.partition_point(|&ti| ti < a);
        let i1 = t.partition_point(|&ti| ti < b);
        omegas.push(measure(&t[i0..i1], &x[i0..i1], &y[i0..i1])?.omega);
    }
    let mean = omegas.iter().sum::<f64>() / omegas.len() as f64;
    if omegas.iter().all(|w| (w / mean - 1.0).abs() <= tol) {
        Some(tail)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(omega: f64, r: f64, n: usize, dt: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
        let x = t.iter().map(|t| 0.3 + r * (omega * t).cos()).collect();
        let y = t.iter().map(|t| -0.1 - r * (omega * t).sin()).collect();
        (t, x, y)
    }

    #[test]
    fn measures_a_clean_circle() {
        let (t, x, y) = circle(1.3, 0.05, 2000, 0.1);
        let m = measure(&t, &x, &y).unwrap();
        assert!((m.omega / 1.3 - 1.0).abs() < 1e-3, "{m:?}");
        assert!((m.radius / 0.05 - 1.0).abs() < 1e-3);
        assert!(m.radius_scatter < 1e-2);
        assert_eq!(m.sense, -1.0);
        assert!(steady(&t, &x, &y, 5.0, 0.01).is_some());
    }

    #[test]
    fn the_last_third_leaves_the_transient_out() {
        // Two thirds of noise-free nonsense (a straight drift), then a clean circle.
        let (t, x, y) = circle(1.3, 0.05, 3000, 0.1);
        let mut rec = ContactRecord::default();
        for i in 0..3000 {
            let (xi, yi) = if i < 2000 {
                (i as f64 * 1e-3, 0.0)
            } else {
                (x[i], y[i])
            };
            rec.push(t[i], xi, yi, 1.0, 0.0);
        }
        let m = measure_last_third(&rec).unwrap();
        assert!((m.omega / 1.3 - 1.0).abs() < 1e-3, "{m:?}");
        assert!(m.radius_scatter < 1e-2, "{m:?}");
        // The same circle over the whole record is no clean circle.
        assert!(measure(&rec.t, &rec.x, &rec.y).unwrap().radius_scatter > 0.5);
        assert!(measure_last_third(&rec.slice(0..30)).is_none());
        assert_eq!(rec.slice(2990..4000).len(), 10);
    }

    #[test]
    fn a_drifting_frequency_is_not_steady() {
        let t: Vec<f64> = (0..4000).map(|i| i as f64 * 0.05).collect();
        let phase: Vec<f64> = t.iter().map(|t| 0.5 * t + 0.004 * t * t).collect();
        let x: Vec<f64> = phase.iter().map(|p| p.cos()).collect();
        let y: Vec<f64> = phase.iter().map(|p| p.sin()).collect();
        assert!(steady(&t, &x, &y, 5.0, 0.01).is_none());
    }

    /// Half-overlapping 10-period windows: a clean circle scatters by its window's
    /// fraction of a period only, a
    /// circle whose radius jumps scatters in the windows that hold the jump only, and a
    /// point at rest has no coil.
    #[test]
    fn window_scatters_find_where_a_circle_is_not_steady() {
        let (t, mut x, mut y) = circle(1.0, 0.1, 20000, 0.1);
        let s = window_scatters(&t, &x, &y, 1.0, 10.0, 0.1).unwrap();
        assert_eq!(s.len(), (20000 - 628) / 314 + 1);
        // MEASURED 3.59e-4 in every window: 628 samples are 0.05% short of ten
        // periods, which moves the mean centre (bound x1.4).
        assert!(s.iter().all(|&v| v < 5e-4), "{s:?}");
        for i in 10000..20000 {
            x[i] *= 1.1;
            y[i] *= 1.1;
        }
        let s = window_scatters(&t, &x, &y, 1.0, 10.0, 0.1).unwrap();
        let jumped = s.iter().filter(|&&v| v > 5e-3).count();
        assert!((1..=2).contains(&jumped), "{jumped} of {s:?}");
        assert!(
            window_scatters(&t, &vec![0.0; 20000], &vec![0.0; 20000], 1.0, 10.0, 0.1).is_none()
        );
    }

    #[test]
    fn a_point_at_rest_has_no_coil() {
        let t: Vec<f64> = (0..100).map(|i| i as f64).collect();
        let z = vec![0.0; 100];
        assert!(measure(&t, &z, &z).is_none());
    }
}
