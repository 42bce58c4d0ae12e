//! Window classifier: matches the peaks of one window against the table of
//! [`SIGNATURES`].
//!
//! Decision, in order:
//!
//! 1. **catenary** if the contact point is at rest: the standard deviations of x and y
//!    over the window are both below [`Rules::rest_amplitude`], or that of y is and
//!    that of x is below [`Rules::planar_rest_amplitude`] (a dragged catenary's
//!    ripple along the belt), or the spectrum is empty (no peak above the threshold
//!    and the noise floor on either axis: the paper's "the FFT spectrum is then
//!    empty");
//! 2. otherwise every signature is tried (for every candidate `Omega^_c`, see
//!    [`classify`]); a signature *matches* when
//!    * the largest peak on the anchor's axis, taken as the anchor mode, gives
//!      `omega_0 = omega_peak / ratio_anchor` with `omega_0 / Omega^_c` inside `lock`;
//!    * for every expected mode the largest peak of its axis within
//!      `max(freq_tol * ratio * omega_0, min_tol_bins * d_omega)` of `ratio * omega_0`
//!      has a relative amplitude `a / A_max` in `[min, max]` (no peak counts as 0);
//!    * no peak with `a / A_max >= extra_max` is left unexplained by the expected modes
//!      (a peak within the signature's `spread * ratio * omega_0` of a mode is that
//!      mode's modulation: side kicks);
//!    * if the signature asks for quadrature, the x and y peaks at that ratio (when both
//!      exist and lie within half a bin of each other) satisfy
//!      `|sin(phi_x - phi_y)| >= quadrature_min_sin`;
//!    * if the signature is planar (side kicks), [`is_planar`]: `std_y <=
//!      planar_transverse * std_x`, or `sqrt(2) std_y` within the thread's radius;
//!    * if it folds (side kicks), the contact point outruns the belt,
//!      `max dx/dt > V^`, in at least half of the periods of `omega_0` in the
//!      window, with `x(t)` rebuilt from the x peaks its modes and their spread
//!      explain ([`folding_fraction`]);
//!
//!    among matching signatures the one with the smallest score
//!    `sum_modes ln((a/A_max + 0.02) / (nominal + 0.02))^2` wins;
//! 3. otherwise **disorder** if both axes have at least `disorder_min_peaks` peaks of at
//!    least `disorder_comparable` times the largest peak of that axis;
//! 4. otherwise **unclassified**.

use super::emission::EmissionLines;
use super::kind::{self, Kind};
use super::signature::{Axis, Label, Rules, SIGNATURES, Signature};
use super::spectrum::Peak;

/// Outcome of the classification of one window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Classification {
    /// Label.
    pub label: Label,
    /// Score of the winning signature (smaller is closer to the table), if any.
    pub score: Option<f64>,
    /// The locked frequency `omega_0` implied by the winning signature, if any.
    pub omega0: Option<f64>,
    /// Index into the candidate `Omega^_c` list that gave the label (0 when none).
    pub omega_c_index: usize,
    /// Peaks of the window taken for emission lines ([`EmissionLines`]).
    pub emission_lines: usize,
    /// What an unclassified window is ([`Kind`]; `None` for a labelled window).
    pub kind: Option<Kind>,
}

/// Everything the classifier sees of one window.
#[derive(Debug, Clone, Copy)]
pub struct WindowFeatures<'a> {
    /// Peaks of x (absolute frequencies, phases at the window start).
    pub x: &'a [Peak],
    /// Peaks of y.
    pub y: &'a [Peak],
    /// Bin width of the spectra.
    pub d_omega: f64,
    /// Standard deviation of x over the window.
    pub std_x: f64,
    /// Standard deviation of y over the window.
    pub std_y: f64,
    /// Belt speed `V^` over the window (its mean), for the folding criterion.
    pub belt_speed: f64,
    /// Emission frequency `omega_e` of the run, if known ([`mod@super::emission`]).
    pub emission_omega: Option<f64>,
    /// The thread's radius at the contact point, if known (the coiling curve's `a1`
    /// at the window's `H^`, [`super::coiling::OmegaC::contact_radius`]): the width
    /// of the laid thread, against which the planar criterion measures the
    /// transverse motion ([`is_planar`]).
    pub thread_radius: Option<f64>,
}

impl WindowFeatures<'_> {
    fn axis(&self, a: Axis) -> &[Peak] {
        match a {
            Axis::X => self.x,
            Axis::Y => self.y,
        }
    }

    fn a_max(&self) -> f64 {
        self.x
            .iter()
            .chain(self.y)
            .fold(0.0, |m, p| m.max(p.amplitude))
    }
}

/// Classify one window. `omega_c` lists the candidate steady-coiling frequencies (one
/// per branch of the coiling curve at the window's `H^`, or one constant); an empty list
/// means `Omega^_c` is unknown and the `lock` criterion is skipped. The candidate giving
/// the best-scoring match is kept.
///
/// One 2000-sample window of the paper's kinematic model of alternating loops
/// (x at `2/3 Omega^_c`, y at `1/3` and `1 Omega^_c`) with 2% noise, its spectra,
/// peaks and label, as [`analyze`](super::analyze) does for each window of a record:
///
/// ```
/// use rand::SeedableRng;
/// use stitch::analysis::report::detrended_std;
/// use stitch::analysis::{Label, Rules, SpectrumAnalyzer, WindowFeatures, classify, kinematic};
///
/// let omega_c = 1.2;
/// let motion = kinematic::preset("alternating_loops").unwrap().modes(omega_c);
/// let dt = kinematic::default_dt(omega_c); // 15 periods of Omega_c / 3 per window
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
/// let noise = 0.02 * motion.max_amplitude();
/// let rec = motion.record(2000, dt, 0.0, 0.85, 0.1, noise, &mut rng);
///
/// let mut fft = SpectrumAnalyzer::new(rec.len());
/// let (sx, sy) = (fft.transform(&rec.x, dt), fft.transform(&rec.y, dt));
/// // Peaks above 4% of the largest bin (the default of `stitch analyze`).
/// let threshold = 0.04 * sx.max_amplitude().max(sy.max_amplitude());
/// let (px, py) = (fft.peaks(&sx, threshold, 8), fft.peaks(&sy, threshold, 8));
/// let window = WindowFeatures {
///     x: &px,
///     y: &py,
///     d_omega: sx.d_omega,
///     std_x: detrended_std(&rec.x),
///     std_y: detrended_std(&rec.y),
///     belt_speed: 0.1,
///     emission_omega: None,
///     thread_radius: None,
/// };
/// let c = classify(&window, &[omega_c], &Rules::default());
/// assert_eq!(c.label, Label::AlternatingLoops);
/// // The locked frequency is the coil's to 8e-6 (the peaks fall between the bins,
/// // 2.2% of Omega_c apart, and are located to a thousandth of a bin).
/// assert!((c.omega0.unwrap() / omega_c - 1.0).abs() < 1e-4);
///
/// // The contact point at rest is a catenary.
/// let rest = WindowFeatures { x: &[], y: &[], std_x: 0.0, std_y: 0.0, ..window };
/// assert_eq!(classify(&rest, &[omega_c], &Rules::default()).label, Label::Catenary);
/// ```
pub fn classify(w: &WindowFeatures, omega_c: &[f64], rules: &Rules) -> Classification {
    let none = Classification {
        label: Label::Unclassified,
        score: None,
        omega0: None,
        omega_c_index: 0,
        emission_lines: 0,
        kind: None,
    };
    let at_rest = w.std_y < rules.rest_amplitude
        && w.std_x < rules.rest_amplitude.max(rules.planar_rest_amplitude);
    if at_rest || (w.x.is_empty() && w.y.is_empty()) {
        return Classification {
            label: Label::Catenary,
            ..none
        };
    }
    let unknown = [None];
    let cands: Vec<Option<f64>> = if omega_c.is_empty() {
        unknown.to_vec()
    } else {
        omega_c.iter().map(|&w| Some(w)).collect()
    };
    let lines = EmissionLines::find(w, rules);
    let none = Classification {
        emission_lines: lines.count(),
        ..none
    };
    let mut best: Option<Classification> = None;
    let mut only_with_lines = false;
    for (ci, &oc) in cands.iter().enumerate() {
        for sig in SIGNATURES {
            if let Some((score, omega0)) = match_with(sig, w, oc, rules, &lines, Lines::NotModes) {
                if best.is_none_or(|b| score < b.score.unwrap_or(f64::INFINITY)) {
                    best = Some(Classification {
                        label: sig.label,
                        score: Some(score),
                        omega0: Some(omega0),
                        omega_c_index: ci,
                        ..none
                    });
                }
            } else if !only_with_lines && none.emission_lines > 0 {
                // Whether the emission lines alone kept a signature from matching (the
                // kind of an unclassified window); asked until one signature says so.
                only_with_lines = match_with(sig, w, oc, rules, &lines, Lines::Modes).is_some();
            }
        }
    }
    if let Some(b) = best {
        return b;
    }
    let comparable = |ps: &[Peak]| {
        let m = ps.iter().fold(0.0, |m: f64, p| m.max(p.amplitude));
        ps.iter()
            .filter(|p| p.amplitude >= rules.disorder_comparable * m)
            .count()
    };
    if comparable(w.x) >= rules.disorder_min_peaks && comparable(w.y) >= rules.disorder_min_peaks {
        return Classification {
            label: Label::Disorder,
            ..none
        };
    }
    let kind = match kind::kind_of(w, rules) {
        _ if only_with_lines => Kind::EmissionLine,
        Kind::NearlyPlanar if folds_but_for_planar(w, rules, &lines) => Kind::NearlyPlanarFold,
        k => k,
    };
    Classification {
        kind: Some(kind),
        ..none
    }
}

/// Whether the side-kicks signature matches `w` once its planar criterion is
/// dropped (the fold in x, the transverse motion above the planar threshold).
fn folds_but_for_planar(w: &WindowFeatures, rules: &Rules, lines: &EmissionLines) -> bool {
    let any_planar = Rules {
        planar_transverse: f64::INFINITY,
        ..*rules
    };
    SIGNATURES
        .iter()
        .filter(|s| s.planar)
        .any(|s| match_with(s, w, None, &any_planar, lines, Lines::NotModes).is_some())
}

/// Try one signature; `Some((score, omega_0))` when it matches. The window's emission
/// lines ([`EmissionLines`]) are explained by the emission and are not modes.
pub fn match_signature(
    sig: &Signature,
    w: &WindowFeatures,
    omega_c: Option<f64>,
    rules: &Rules,
) -> Option<(f64, f64)> {
    let lines = EmissionLines::find(w, rules);
    match_with(sig, w, omega_c, rules, &lines, Lines::NotModes)
}

/// What the emission lines of a window may do in [`match_with`]: both policies explain
/// them (they reject no signature as unexplained peaks); `NotModes` also keeps a
/// sideband from being taken for any mode but the anchor when it lies nearer to its
/// sideband prediction than to the mode's frequency, `Modes` does not (to tell
/// when only an emission line would have made the pattern). A ripple may be a mode:
/// a planar fold can lock to the emission frequency, and is then far larger than
/// the ripple of a dragged thread.
#[derive(Clone, Copy, PartialEq)]
enum Lines {
    NotModes,
    Modes,
}

fn match_with(
    sig: &Signature,
    w: &WindowFeatures,
    omega_c: Option<f64>,
    rules: &Rules,
    lines: &EmissionLines,
    policy: Lines,
) -> Option<(f64, f64)> {
    let a_max = w.a_max();
    if a_max.is_nan() || a_max <= 0.0 {
        return None;
    }
    let anchor = sig.modes.get(sig.anchor)?;
    let top = w
        .axis(anchor.axis)
        .iter()
        .max_by(|p, q| p.amplitude.total_cmp(&q.amplitude))?;
    let omega0 = top.omega / anchor.ratio;
    if let Some(oc) = omega_c {
        let r = omega0 / oc;
        if !(r >= sig.lock.0 && r <= sig.lock.1) {
            return None;
        }
    }
    if sig.planar && !is_planar(w, rules) {
        return None;
    }
    let tol = |ratio: f64| (rules.freq_tol * ratio * omega0).max(rules.min_tol_bins * w.d_omega);
    let near = |p: &Peak, ratio: f64| (p.omega - ratio * omega0).abs() <= tol(ratio);
    let mut score = 0.0;
    let mut matched: Vec<Option<Peak>> = Vec::with_capacity(sig.modes.len());
    for (k, spec) in sig.modes.iter().enumerate() {
        let found = w
            .axis(spec.axis)
            .iter()
            .enumerate()
            .filter(|(i, p)| {
                // A sideband serves as a mode only when nearer to the mode's
                // frequency than to its sideband prediction.
                let off = (p.omega - spec.ratio * omega0).abs();
                near(p, spec.ratio)
                    && !(policy == Lines::NotModes
                        && k != sig.anchor
                        && lines
                            .sideband_offset(spec.axis, *i)
                            .is_some_and(|d| d < off))
            })
            .max_by(|p, q| p.1.amplitude.total_cmp(&q.1.amplitude))
            .map(|(_, p)| *p);
        let rel = found.map_or(0.0, |p| p.amplitude / a_max);
        if rel < spec.min || rel > spec.max {
            return None;
        }
        score += ((rel + 0.02) / (spec.nominal + 0.02)).ln().powi(2);
        matched.push(found);
    }
    for axis in [Axis::X, Axis::Y] {
        for (i, p) in w.axis(axis).iter().enumerate() {
            if p.amplitude / a_max < rules.extra_max || lines.is_line(axis, i) {
                continue;
            }
            // A mode explains the peaks within its tolerance and, for a signature
            // with a spread (side kicks), those of its modulation.
            let explained = sig.modes.iter().any(|s| {
                s.axis == axis
                    && (near(p, s.ratio)
                        || (p.omega - s.ratio * omega0).abs() <= sig.spread * s.ratio * omega0)
            });
            if !explained {
                return None;
            }
        }
    }
    if let Some(ratio) = sig.quadrature {
        let find = |axis: Axis| {
            sig.modes
                .iter()
                .zip(&matched)
                .find(|(s, _)| s.axis == axis && (s.ratio - ratio).abs() < 1e-9)
                .and_then(|(_, m)| *m)
        };
        if let (Some(px), Some(py)) = (find(Axis::X), find(Axis::Y))
            && (px.omega - py.omega).abs() < 0.5 * w.d_omega
            && (px.phase - py.phase).sin().abs() < rules.quadrature_min_sin
        {
            return None;
        }
    }
    if sig.folds {
        let folds = if sig.spread > 0.0 {
            // A drifting fold's line is split into neighbouring peaks: x(t) is
            // rebuilt from all the peaks its modes explain, over the whole window.
            let xs: Vec<Peak> =
                w.x.iter()
                    .enumerate()
                    .filter(|(i, p)| {
                        !lines.is_line(Axis::X, *i)
                            && sig.modes.iter().any(|s| {
                                s.axis == Axis::X
                                    && (near(p, s.ratio)
                                        || (p.omega - s.ratio * omega0).abs()
                                            <= sig.spread * s.ratio * omega0)
                            })
                    })
                    .map(|(_, p)| *p)
                    .collect();
            let duration = 2.0 * std::f64::consts::PI / w.d_omega;
            folding_fraction(&xs, omega0, duration, w.belt_speed) >= 0.5
        } else {
            let xs: Vec<Peak> = sig
                .modes
                .iter()
                .zip(&matched)
                .filter(|(s, _)| s.axis == Axis::X)
                .filter_map(|(_, m)| *m)
                .collect();
            let speed = max_forward_speed(&xs, omega0);
            speed > w.belt_speed
        };
        if !folds {
            return None;
        }
    }
    Some((score, omega0))
}

/// Fraction of the periods `2 pi / omega_0` within `[0, duration)` in which the
/// contact point outruns the belt, `max dx/dt > v` with `x(t) = sum_j a_j cos(omega_j
/// t + phi_j)` (the `peaks`, phases at the window's start), sampled 64 times a period.
/// With the exact harmonics of one fold every period is alike (the fraction is 0 or
/// 1, as [`max_forward_speed`] says); with a fold whose frequency drifts within the
/// window, its lines split into neighbouring peaks that beat, and the fraction says
/// in how many periods it lays a heap. 0 for no peak or a bad `omega_0`.
pub fn folding_fraction(peaks: &[Peak], omega0: f64, duration: f64, v: f64) -> f64 {
    let period = 2.0 * std::f64::consts::PI / omega0;
    if peaks.is_empty() || !(period > 0.0 && period.is_finite() && duration >= period) {
        return 0.0;
    }
    let n = (duration / period).floor() as usize;
    let folding = (0..n)
        .filter(|&k| {
            (0..64).any(|i| {
                let t = period * (k as f64 + i as f64 / 64.0);
                let speed = -peaks
                    .iter()
                    .map(|p| p.amplitude * p.omega * (p.omega * t + p.phase).sin())
                    .sum::<f64>();
                speed > v
            })
        })
        .count();
    folding as f64 / n as f64
}

/// Whether the contact point's motion is planar for the planar signatures (side
/// kicks): its transverse standard deviation is below [`Rules::planar_transverse`]
/// times the longitudinal one, or, when the thread's radius `a` at the contact point
/// is known, the transverse amplitude `sqrt(2) std(y)` (that of a sinusoid of that
/// standard deviation) is below [`Rules::planar_radius`] times `a`: the laid thread
/// then strays sideways by less than its own radius, and its trace is a straight
/// band of the thread's width (docs/guide/analysis.md, Classifier).
pub fn is_planar(w: &WindowFeatures, rules: &Rules) -> bool {
    if w.std_y.is_nan() {
        return false;
    }
    w.std_y <= rules.planar_transverse * w.std_x
        || w.thread_radius
            .is_some_and(|a| std::f64::consts::SQRT_2 * w.std_y <= rules.planar_radius * a)
}

/// Largest forward speed `max_t dx/dt` of `x(t) = sum_j a_j cos(omega_j t + phi_j)`
/// (the `peaks`, phases at one time origin), sampled at 256 points over one period
/// of `omega_0`: `dx/dt = -sum_j a_j omega_j sin(omega_j t + phi_j)`. With the
/// harmonics of a fold it is the fold's speed, larger than its fundamental's
/// `a_1 omega_1` (a sawtooth).
pub fn max_forward_speed(peaks: &[Peak], omega0: f64) -> f64 {
    if peaks.is_empty() || omega0.is_nan() || omega0 <= 0.0 {
        return 0.0;
    }
    let period = 2.0 * std::f64::consts::PI / omega0;
    (0..256)
        .map(|i| {
            let t = period * i as f64 / 256.0;
            -peaks
                .iter()
                .map(|p| p.amplitude * p.omega * (p.omega * t + p.phase).sin())
                .sum::<f64>()
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn pk(omega: f64, amplitude: f64, phase: f64) -> Peak {
        Peak {
            omega,
            amplitude,
            phase,
        }
    }

    fn feats<'a>(x: &'a [Peak], y: &'a [Peak]) -> WindowFeatures<'a> {
        WindowFeatures {
            x,
            y,
            d_omega: 0.02,
            std_x: 1.0,
            std_y: 1.0,
            belt_speed: 0.1,
            emission_omega: None,
            thread_radius: None,
        }
    }

    #[test]
    fn ideal_peaks_get_their_labels() {
        let r = Rules::default();
        let c = |x: &[Peak], y: &[Peak]| classify(&feats(x, y), &[1.0], &r).label;
        assert_eq!(
            c(&[pk(1.0, 1.0, FRAC_PI_2)], &[pk(1.0, 1.0, 0.0)]),
            Label::TranslatedCoiling
        );
        // A segment (x, y in phase) is not a coil.
        assert_eq!(
            c(&[pk(1.0, 1.0, 0.0)], &[pk(1.0, 1.0, 0.0)]),
            Label::Unclassified
        );
        // An elliptic loop is a coil while its minor axis is a significant line
        // (at least extra_max of the major one), elongated along or across the belt.
        for (ax, ay) in [(1.0, 0.13), (0.13, 1.0), (1.0, 0.5)] {
            assert_eq!(
                c(&[pk(1.0, ax, FRAC_PI_2)], &[pk(1.0, ay, 0.0)]),
                Label::TranslatedCoiling,
                "{ax} {ay}"
            );
        }
        assert_eq!(
            c(&[pk(1.0, 1.0, FRAC_PI_2)], &[pk(1.0, 0.11, 0.0)]),
            Label::Unclassified
        );
        assert_eq!(
            c(&[pk(2.0, 0.2, 0.0)], &[pk(1.0, 1.0, 0.0)]),
            Label::Meanders
        );
        assert_eq!(
            c(
                &[pk(2.0 / 3.0, 1.0, 0.0)],
                &[pk(1.0 / 3.0, 0.5, 0.0), pk(1.0, 0.5, 0.0)]
            ),
            Label::AlternatingLoops
        );
        assert_eq!(
            c(
                &[pk(1.0, 1.5, FRAC_PI_2), pk(0.5, 0.5, 0.0)],
                &[pk(1.0, 1.5, 0.0), pk(0.5, 0.1, 0.0)]
            ),
            Label::DoubleCoiling
        );
        assert_eq!(
            c(&[pk(0.5, 1.0, 0.0)], &[pk(1.0, 1.5, 0.0)]),
            Label::DoubleMeanders
        );
        assert_eq!(
            c(
                &[pk(0.5, 1.0, 0.0), pk(1.0, 0.1, 0.0)],
                &[pk(0.5, 0.5, 0.0), pk(1.0, 0.1, 0.0)]
            ),
            Label::StretchedCoiling
        );
        assert_eq!(
            c(
                &[pk(0.5, 1.0, 0.0), pk(1.0, 0.2, 0.0)],
                &[pk(0.5, 0.2, 0.0), pk(1.0, 0.5, 0.0)]
            ),
            Label::WPattern
        );
        let six: Vec<Peak> = (0..6)
            .map(|i| pk(0.3 + 0.37 * i as f64, 1.0, 0.0))
            .collect();
        assert_eq!(c(&six, &six), Label::Disorder);
        let rest = WindowFeatures {
            std_x: 1e-7,
            std_y: 1e-7,
            ..feats(&[], &[])
        };
        assert_eq!(classify(&rest, &[1.0], &r).label, Label::Catenary);
        assert_eq!(c(&[], &[]), Label::Catenary);
        // A ripple along the belt below `planar_rest_amplitude`, y at rest: catenary;
        // the same in y, or a larger one in x (in-plane folding): not.
        let ripple = [pk(2.62, 1.0, 0.0)];
        let dragged = |sx: f64, sy: f64, x: &[Peak], y: &[Peak]| {
            let f = WindowFeatures {
                std_x: sx,
                std_y: sy,
                ..feats(x, y)
            };
            classify(&f, &[1.0], &r).label
        };
        assert_eq!(dragged(2e-3, 1e-8, &ripple, &[]), Label::Catenary);
        assert_eq!(dragged(1e-8, 2e-3, &[], &ripple), Label::Unclassified);
        assert_eq!(dragged(5e-2, 1e-8, &ripple, &[]), Label::SideKicks);
    }

    #[test]
    fn an_emission_sideband_is_no_pattern_mode() {
        let r = Rules::default();
        // A coil at 2.2 with its lower sideband 2.2 - omega_e at 1.05 (within 5 % of
        // Omega/2, a fifth of the coil: the paper preset's line AB at Pi1 = 670).
        let x = [pk(2.2, 1.0, FRAC_PI_2), pk(1.05, 0.2, 0.0)];
        let y = [pk(2.2, 1.0, 0.0), pk(1.05, 0.2, 0.0)];
        let with = |we: Option<f64>| {
            let f = WindowFeatures {
                emission_omega: we,
                ..feats(&x, &y)
            };
            classify(&f, &[2.2], &r)
        };
        assert_eq!(with(None).label, Label::DoubleCoiling);
        let c = with(Some(1.15));
        assert_eq!((c.label, c.emission_lines), (Label::TranslatedCoiling, 2));
        // An emission frequency that puts no sideband there changes nothing.
        assert_eq!(with(Some(1.3)).label, Label::DoubleCoiling);
        // A coil locked to the emission frequency is a coil, not a ripple (which
        // would let meanders explain it away).
        let xc = [pk(1.163, 0.084, 1.67), pk(2.329, 0.0082, -1.81)];
        let yc = [pk(1.164, 0.085, 0.0), pk(2.329, 0.0081, 2.87)];
        let f = WindowFeatures {
            emission_omega: Some(1.183),
            ..feats(&xc, &yc)
        };
        assert_eq!(classify(&f, &[1.15], &r).label, Label::TranslatedCoiling);
        // Double meanders whose Omega/2 is nearer its sideband prediction than
        // Omega/2 (0.005 against 0.025): nothing else fits, and the kind says why.
        let (xm, ym) = ([pk(0.475, 0.6, 0.0)], [pk(1.0, 1.0, 0.0)]);
        let f = WindowFeatures {
            emission_omega: Some(0.52),
            ..feats(&xm, &ym)
        };
        assert_eq!(
            classify(&feats(&xm, &ym), &[1.0], &r).label,
            Label::DoubleMeanders
        );
        let c = classify(&f, &[1.0], &r);
        assert_eq!(
            (c.label, c.kind),
            (Label::Unclassified, Some(Kind::EmissionLine))
        );
        // Nearer Omega/2 than the sideband (a pattern mode that a sideband happens to
        // fall near, as alternating loops' Omega/3 when omega_e ~ 4/3 Omega): kept.
        let xk = [pk(0.505, 0.6, 0.0)];
        let f = WindowFeatures {
            emission_omega: Some(0.45),
            ..feats(&xk, &ym)
        };
        assert_eq!(classify(&f, &[1.0], &r).label, Label::DoubleMeanders);
    }

    #[test]
    fn side_kicks_are_planar_harmonic_folds() {
        let r = Rules::default();
        // A fold at 0.6 with two harmonics: fundamental speed 0.06, the harmonics'
        // in phase make the largest forward speed 0.06 + 0.024 + 0.0108 = 0.0948.
        let x = [
            pk(0.6, 0.1, -FRAC_PI_2),
            pk(1.2, 0.02, -FRAC_PI_2),
            pk(1.8, 0.006, -FRAC_PI_2),
        ];
        assert!((max_forward_speed(&x, 0.6) - 0.0948).abs() < 1e-12);
        let d = 200.0;
        assert_eq!(folding_fraction(&x, 0.6, d, 0.094), 1.0);
        assert_eq!(folding_fraction(&x, 0.6, d, 0.095), 0.0);
        // A fold split into two lines 0.03 apart (a drift within the window) beats
        // with a period of 2 pi / 0.03: where the two are in phase it folds, not
        // where they cancel; its speed's envelope is about 0.0492 |cos(dphi / 2)|,
        // above 0.03 over 2 acos(0.61) / pi = 58 % of a beat.
        let split = [pk(0.6, 0.04, 0.0), pk(0.63, 0.04, 0.0)];
        let beats = 2.0 * 2.0 * std::f64::consts::PI / 0.03;
        let f = folding_fraction(&split, 0.6, beats, 0.03);
        assert!((f - 0.58).abs() < 0.04, "{f}");
        assert_eq!(folding_fraction(&split, 0.6, d, 0.05), 0.0);
        assert_eq!(folding_fraction(&[], 0.6, d, 0.0), 0.0);
        assert_eq!(folding_fraction(&split, 0.0, d, 0.0), 0.0);
        let planar = |std_y: f64, v: f64, x: &[Peak], y: &[Peak]| {
            let f = WindowFeatures {
                std_x: 0.07,
                std_y,
                belt_speed: v,
                ..feats(x, y)
            };
            classify(&f, &[1.0], &r).label
        };
        assert_eq!(planar(1e-7, 0.09, &x, &[]), Label::SideKicks);
        // Not folding (the belt outruns it, although by less than the fundamental
        // alone would say): a wavy line, not side kicks.
        assert_eq!(planar(1e-7, 0.0949, &x, &[]), Label::Unclassified);
        // Transverse motion above 1e-3 of the longitudinal: not planar.
        assert_eq!(planar(0.0701e-3, 0.05, &x, &[]), Label::Unclassified);
        assert_eq!(planar(0.0699e-3, 0.05, &x, &[]), Label::SideKicks);
        // ... unless the transverse amplitude sqrt(2) std(y) is within the thread's
        // radius at the contact point (a straight band of the thread's width).
        let within = |std_y: f64, a: Option<f64>| {
            let f = WindowFeatures {
                std_x: 0.07,
                std_y,
                belt_speed: 0.05,
                thread_radius: a,
                ..feats(&x, &[])
            };
            classify(&f, &[1.0], &r).label
        };
        let a = 0.0065;
        let edge = a / std::f64::consts::SQRT_2;
        assert_eq!(within(0.999 * edge, Some(a)), Label::SideKicks);
        assert_eq!(within(1.001 * edge, Some(a)), Label::Unclassified);
        assert_eq!(within(0.999 * edge, None), Label::Unclassified);
        let wider = Rules {
            planar_radius: 2.0,
            ..r
        };
        let f = WindowFeatures {
            std_x: 0.07,
            std_y: 1.5 * edge,
            belt_speed: 0.05,
            thread_radius: Some(a),
            ..feats(&x, &[])
        };
        assert_eq!(classify(&f, &[1.0], &wider).label, Label::SideKicks);
        assert!(!is_planar(
            &WindowFeatures {
                std_y: f64::NAN,
                ..f
            },
            &wider
        ));
        // A y peak, or an x peak that is no harmonic (a period doubling), rejects it.
        assert_eq!(
            planar(1e-7, 0.05, &x, &[pk(0.45, 0.02, 0.0)]),
            Label::Unclassified
        );
        let doubled = [x[0], x[1], pk(0.3, 0.02, 0.0)];
        assert_eq!(planar(1e-7, 0.05, &doubled, &[]), Label::Unclassified);
        // Its frequency is the fold's, not locked to Omega_c.
        let f = WindowFeatures {
            std_x: 0.07,
            std_y: 1e-7,
            belt_speed: 0.05,
            ..feats(&x, &[])
        };
        assert_eq!(classify(&f, &[5.0], &r).label, Label::SideKicks);
    }

    #[test]
    fn lock_and_branches() {
        let r = Rules::default();
        let x = [pk(2.0, 1.0, FRAC_PI_2)];
        let y = [pk(2.0, 1.0, 0.0)];
        let f = feats(&x, &y);
        // Coiling at 2.0 is not locked to Omega_c = 1 ...
        assert_eq!(classify(&f, &[1.0], &r).label, Label::Unclassified);
        // ... but is with the upper branch, or with Omega_c unknown.
        let c = classify(&f, &[1.0, 2.1], &r);
        assert_eq!((c.label, c.omega_c_index), (Label::TranslatedCoiling, 1));
        assert_eq!(classify(&f, &[], &r).label, Label::TranslatedCoiling);
    }
}
