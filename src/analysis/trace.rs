//! Unfolding of the contact-point motion into the pattern laid on the belt.
//!
//! A material point laid at time `t*` at the contact point `x(t*) + i y(t*)` (nozzle
//! frame) is carried downstream by the belt. At time `t` it sits at
//!
//! ```text
//! X(t, t*) = x(t*) + \int_{t*}^{t} V(s) ds  + i y(t*),
//! ```
//!
//! which for a constant belt speed is the paper's `X(t, t*) = x(t*) + (t - t*) V`.
//! The integral is evaluated with the trapezoidal rule on the recorded `v` column.

use super::record::ContactRecord;

/// Belt trace at the time of the last sample, for samples `range` of the record:
/// returns `(X, Y)` of the material points laid at `t*` = `rec.t[range]`.
///
/// An out-of-bounds or empty range gives an empty trace.
pub fn belt_trace(rec: &ContactRecord, range: std::ops::Range<usize>) -> Vec<(f64, f64)> {
    let n = rec.len();
    if n == 0 || range.start >= range.end || range.end > n {
        return Vec::new();
    }
    // Distance travelled by the belt from sample i to the last sample:
    // D_i = \int_{t_i}^{t_{n-1}} V ds (trapezoidal, accumulated backwards).
    let mut dist = vec![0.0; n];
    for i in (0..n - 1).rev() {
        dist[i] = dist[i + 1] + 0.5 * (rec.v[i] + rec.v[i + 1]) * (rec.t[i + 1] - rec.t[i]);
    }
    range.map(|i| (rec.x[i] + dist[i], rec.y[i])).collect()
}

/// Same as [`belt_trace`] for bare arrays with a constant belt speed `v`:
/// `X_i = x_i + (t_now - t_i) v`.
pub fn belt_trace_constant(t: &[f64], x: &[f64], y: &[f64], v: f64, t_now: f64) -> Vec<(f64, f64)> {
    t.iter()
        .zip(x.iter().zip(y))
        .map(|(&ti, (&xi, &yi))| (xi + (t_now - ti) * v, yi))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_speed_matches_formula() {
        let mut r = ContactRecord::default();
        for i in 0..50 {
            let t = 0.2 * i as f64;
            r.push(t, t.cos(), t.sin(), 1.0, 0.7);
        }
        let a = belt_trace(&r, 0..50);
        let b = belt_trace_constant(&r.t, &r.x, &r.y, 0.7, r.t[49]);
        for (p, q) in a.iter().zip(&b) {
            assert!((p.0 - q.0).abs() < 1e-12 && (p.1 - q.1).abs() < 1e-15);
        }
        assert!(belt_trace(&r, 10..60).is_empty());
    }

    #[test]
    fn varying_speed_integrates() {
        // v = t: distance from t_i to T is (T^2 - t_i^2)/2, exact for the trapezoid rule
        // up to the O(dt^2) term (zero here since v is linear).
        let mut r = ContactRecord::default();
        for i in 0..11 {
            let t = i as f64 * 0.1;
            r.push(t, 0.0, 0.0, 1.0, t);
        }
        let tr = belt_trace(&r, 0..11);
        assert!((tr[0].0 - 0.5).abs() < 1e-12);
    }
}
