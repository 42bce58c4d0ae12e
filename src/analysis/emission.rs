//! Emission lines: the peaks of a window that the periodic emission at the nozzle
//! explains.
//!
//! The nozzle emits a vertex every time the inflow edge has grown by one emission
//! length (docs/model.md, Nozzle), at the angular frequency
//! `omega_e = 2 pi * emissions / duration` of the run (constant along a run to within
//! 1 %: the inflow is). This forcing shows in the contact point's motion as a ripple
//! at `omega_e` itself (a dragged thread) and as sidebands `|Omega - omega_e|` and
//! `Omega + omega_e` of its strong peaks `Omega` (a coil: docs/validation.md, The
//! two-frequency state of line AB). These are numerical, not pattern modes:
//!
//! * a peak `p` is a **sideband** when a larger peak `q` of either axis has
//!   `| omega_p - |omega_q - omega_e| | <= tol` or `| omega_p - (omega_q + omega_e) | <=
//!   tol`, and `p` is no harmonic `k omega_q'`, `k = 2..4`, of a larger peak `q'`
//!   (within `tol`, where the two cannot be told apart);
//! * a peak is a **ripple** when `| omega_p - omega_e | <= tol` and it is not the
//!   largest of its axis (that is the pattern itself locked to the emission);
//!
//! with `tol = Rules::emission_tol_bins * d_omega` (default one bin; the sidebands of
//! the recorded runs sit within 0.2 bin of the prediction). How the classifier uses
//! them is in [`mod@super::classify`].

use super::classify::WindowFeatures;
use super::signature::{Axis, Rules};
use super::spectrum::Peak;

/// Which peaks of a window are emission lines (indices as in
/// [`WindowFeatures::x`] and [`WindowFeatures::y`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EmissionLines {
    /// Per x peak: (distance to the nearest sideband prediction when it is a
    /// sideband, ripple).
    pub x: Vec<(Option<f64>, bool)>,
    /// Per y peak: the same.
    pub y: Vec<(Option<f64>, bool)>,
}

impl EmissionLines {
    /// The emission lines of `w` (none when `w.emission_omega` is unknown).
    pub fn find(w: &WindowFeatures, rules: &Rules) -> Self {
        let Some(we) = w.emission_omega.filter(|we| we.is_finite() && *we > 0.0) else {
            return EmissionLines {
                x: vec![(None, false); w.x.len()],
                y: vec![(None, false); w.y.len()],
            };
        };
        let tol = rules.emission_tol_bins * w.d_omega;
        let all: Vec<&Peak> = w.x.iter().chain(w.y).collect();
        let flag = |p: &Peak| {
            let larger = || all.iter().filter(|q| q.amplitude > p.amplitude);
            let harmonic =
                larger().any(|q| (2..=4).any(|k| (p.omega - k as f64 * q.omega).abs() <= tol));
            let offset = larger()
                .map(|q| {
                    (p.omega - (q.omega - we).abs())
                        .abs()
                        .min((p.omega - (q.omega + we)).abs())
                })
                .fold(f64::INFINITY, f64::min);
            let sideband = (!harmonic && offset <= tol).then_some(offset);
            (sideband, (p.omega - we).abs() <= tol)
        };
        // The largest peak of an axis at omega_e is the pattern itself locked to the
        // emission (a coil, a fold), not a ripple on it.
        let axis = |ps: &[Peak]| -> Vec<(Option<f64>, bool)> {
            let top = ps.iter().fold(0.0f64, |m, p| m.max(p.amplitude));
            ps.iter()
                .map(|p| {
                    let (s, r) = flag(p);
                    (s, r && p.amplitude < top)
                })
                .collect()
        };
        EmissionLines {
            x: axis(w.x),
            y: axis(w.y),
        }
    }

    fn flags(&self, axis: Axis, i: usize) -> (Option<f64>, bool) {
        let v = match axis {
            Axis::X => &self.x,
            Axis::Y => &self.y,
        };
        v.get(i).copied().unwrap_or((None, false))
    }

    /// Peak `i` of `axis` is a sideband.
    pub fn is_sideband(&self, axis: Axis, i: usize) -> bool {
        self.flags(axis, i).0.is_some()
    }

    /// Distance of peak `i` of `axis` to its sideband prediction, if it is a sideband.
    pub fn sideband_offset(&self, axis: Axis, i: usize) -> Option<f64> {
        self.flags(axis, i).0
    }

    /// Peak `i` of `axis` is a sideband or a ripple.
    pub fn is_line(&self, axis: Axis, i: usize) -> bool {
        let (s, r) = self.flags(axis, i);
        s.is_some() || r
    }

    /// Peak `i` of `axis` lies at the emission frequency.
    pub fn is_ripple(&self, axis: Axis, i: usize) -> bool {
        self.flags(axis, i).1
    }

    /// Number of emission lines over both axes.
    pub fn count(&self) -> usize {
        self.x
            .iter()
            .chain(&self.y)
            .filter(|(s, r)| s.is_some() || *r)
            .count()
    }
}

/// `omega_e = 2 pi * emissions / duration`: the emission frequency of a run that
/// emitted `emissions` vertices in `duration` time units (`None` unless both are
/// positive).
pub fn emission_omega(emissions: u64, duration: f64) -> Option<f64> {
    (emissions > 0 && duration.is_finite() && duration > 0.0)
        .then(|| 2.0 * std::f64::consts::PI * emissions as f64 / duration)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pk(omega: f64, amplitude: f64) -> Peak {
        Peak {
            omega,
            amplitude,
            phase: 0.0,
        }
    }

    #[test]
    fn sidebands_and_ripples_are_found_within_a_bin() {
        let x = [pk(2.2, 1.0), pk(2.2 - 1.27 + 0.02, 0.2), pk(4.4, 0.1)];
        let y = [pk(2.2, 1.0), pk(2.2 + 1.27 - 0.04, 0.1), pk(1.27, 0.05)];
        let mut w = WindowFeatures {
            x: &x,
            y: &y,
            d_omega: 0.031,
            std_x: 1.0,
            std_y: 1.0,
            belt_speed: 0.02,
            emission_omega: Some(1.27),
            thread_radius: None,
        };
        let r = Rules::default();
        let l = EmissionLines::find(&w, &r);
        // The lower sideband (0.02 off), not the upper (0.04 > one bin), nor the
        // harmonic; the ripple at omega_e itself.
        assert!(l.is_sideband(Axis::X, 1) && !l.is_sideband(Axis::X, 0));
        assert!((l.sideband_offset(Axis::X, 1).unwrap() - 0.02).abs() < 1e-12);
        assert!(!l.is_line(Axis::X, 2) && !l.is_line(Axis::Y, 1));
        assert!(l.is_ripple(Axis::Y, 2) && !l.is_sideband(Axis::Y, 2));
        assert_eq!(l.count(), 2);
        // A sideband that is also a harmonic is not counted.
        w.emission_omega = Some(2.2);
        let l = EmissionLines::find(&w, &r);
        assert!(!l.is_sideband(Axis::X, 2));
        w.emission_omega = None;
        assert_eq!(EmissionLines::find(&w, &r).count(), 0);
        assert_eq!(
            emission_omega(1580, 7850.0).map(|w| (w * 1e3).round()),
            Some(1265.0)
        );
        assert_eq!(emission_omega(0, 7850.0), None);
    }
}
