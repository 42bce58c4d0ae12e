//! What an unclassified window is: its **kind**, from its spectra (and, for
//! `transition`, its neighbours). A kind is not a pattern label: it says why no
//! signature fits, so that every unclassified window is accounted for.
//!
//! Decision, in order, for a window no signature (nor catenary, nor disorder) takes:
//!
//! 1. `emission_line` — a signature would match if an emission line
//!    ([`mod@super::emission`]) were taken for one of its modes (e.g. a sideband
//!    `Omega - omega_e` for the `Omega/2` of double coiling);
//! 2. planar (std(y) <= `planar_transverse` std(x)): `planar_not_folding` when the
//!    significant x peaks are one harmonic series `k omega_1` and the contact point
//!    does not outrun the belt (a wavy line, or a relaxation oscillation of the
//!    touchdown point); `planar_modulated` when some are not (a fold whose frequency
//!    drifts within the window under a ramp, or is modulated, or doubled: sidebands
//!    `omega_1 +- delta`, `omega_1 / 2`); `planar_other` otherwise (a harmonic fold
//!    outside the side-kicks amplitudes);
//! 3. `nearly_planar_fold` — no y peak but std(y) above `planar_transverse` std(x),
//!    and the side-kicks signature matches but for its planar criterion: the fold in
//!    x with transverse motion that has no spectral line (a transient into or out of
//!    the planar fold, or a fold with a weak broadband transverse wander);
//!    `nearly_planar` — the same without the fold;
//! 4. `transverse_only` — y peaks and no x peak;
//! 5. by the number of distinct fundamental frequencies among the significant peaks
//!    (relative amplitude >= `extra_max`, emission lines left out, both axes; peaks
//!    within `freq_tol` or `min_tol_bins` bins are one frequency, and a frequency
//!    `k f`, `k = 2..4`, of another is its harmonic): one, `one_frequency` (a coil or
//!    an oscillation at one frequency, with its harmonics, that no signature takes:
//!    its frequency locked to no branch of `Omega^_c`, or its x/y amplitude ratio
//!    or phase outside the table); two, `two_coils` when both appear on both axes
//!    (two coils at once: switching between coiling branches), else
//!    `two_frequencies`; three or more, `several_frequencies` (fewer comparable peaks
//!    than disorder needs);
//! 6. `transition` replaces the kinds of step 5 when the windows overlapping this one
//!    carry two different labels (set by [`mark_transitions`]): the window straddles
//!    a boundary between two patterns.
//!
//! Before step 6, a window of kind `several_frequencies` whose overlapping labelled
//! windows are all `disorder` is itself `disorder`, and one of kind
//! `nearly_planar_fold` whose overlapping labelled windows are all `side_kicks` is
//! side kicks ([`persistent_patterns`], [`PERSISTENT`]): they are no longer
//! unclassified.

use super::classify::WindowFeatures;
use super::emission::EmissionLines;
use super::signature::{Axis, Label, Rules, SIGNATURES};
use super::spectrum::Peak;
use serde::{Deserialize, Serialize};

/// The kind of an unclassified window (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// A signature would match with an emission line as one of its modes.
    EmissionLine,
    /// Planar, one harmonic series, the contact point slower than the belt.
    PlanarNotFolding,
    /// Planar, x peaks outside one harmonic series.
    PlanarModulated,
    /// Planar, one harmonic series that folds, outside the side-kicks amplitudes.
    PlanarOther,
    /// No y peak, transverse motion above the planar threshold, x the side-kicks fold.
    NearlyPlanarFold,
    /// No y peak, transverse motion above the planar threshold.
    NearlyPlanar,
    /// y peaks, no x peak.
    TransverseOnly,
    /// One fundamental frequency that no signature takes.
    OneFrequency,
    /// Two fundamental frequencies, each on both axes.
    TwoCoils,
    /// Two fundamental frequencies.
    TwoFrequencies,
    /// Three or more fundamental frequencies.
    SeveralFrequencies,
    /// The overlapping windows carry two different labels.
    Transition,
}

impl Kind {
    /// Every kind, in the order of the decision.
    pub const ALL: [Kind; 12] = [
        Kind::EmissionLine,
        Kind::PlanarNotFolding,
        Kind::PlanarModulated,
        Kind::PlanarOther,
        Kind::NearlyPlanarFold,
        Kind::NearlyPlanar,
        Kind::TransverseOnly,
        Kind::OneFrequency,
        Kind::TwoCoils,
        Kind::TwoFrequencies,
        Kind::SeveralFrequencies,
        Kind::Transition,
    ];

    /// The snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            Kind::EmissionLine => "emission_line",
            Kind::PlanarNotFolding => "planar_not_folding",
            Kind::PlanarModulated => "planar_modulated",
            Kind::PlanarOther => "planar_other",
            Kind::NearlyPlanarFold => "nearly_planar_fold",
            Kind::NearlyPlanar => "nearly_planar",
            Kind::TransverseOnly => "transverse_only",
            Kind::OneFrequency => "one_frequency",
            Kind::TwoCoils => "two_coils",
            Kind::TwoFrequencies => "two_frequencies",
            Kind::SeveralFrequencies => "several_frequencies",
            Kind::Transition => "transition",
        }
    }

    /// Parse a snake_case name.
    pub fn from_name(s: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.name() == s)
    }

    /// Whether [`mark_transitions`] may replace this kind by `transition`.
    pub fn by_spectrum_only(self) -> bool {
        matches!(
            self,
            Kind::OneFrequency | Kind::TwoCoils | Kind::TwoFrequencies | Kind::SeveralFrequencies
        )
    }
}

impl std::fmt::Display for Kind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The kind of an unclassified window `w` (steps 2–5 of the module documentation).
pub fn kind_of(w: &WindowFeatures, rules: &Rules) -> Kind {
    let lines = EmissionLines::find(w, rules);
    let a_max =
        w.x.iter()
            .chain(w.y)
            .fold(0.0f64, |m, p| m.max(p.amplitude));
    let significant = |axis: Axis| -> Vec<Peak> {
        let ps = match axis {
            Axis::X => w.x,
            Axis::Y => w.y,
        };
        ps.iter()
            .enumerate()
            .filter(|(i, p)| p.amplitude >= rules.extra_max * a_max && !lines.is_line(axis, *i))
            .map(|(_, p)| *p)
            .collect()
    };
    let same = |a: f64, b: f64| {
        (a - b).abs() <= (rules.freq_tol * a.max(b)).max(rules.min_tol_bins * w.d_omega)
    };
    let harmonic_of = |f: f64, g: f64| (2..=4).any(|k| same(f, k as f64 * g));
    if w.std_y <= rules.planar_transverse * w.std_x && !w.x.is_empty() {
        let xs = significant(Axis::X);
        let top =
            w.x.iter()
                .max_by(|p, q| p.amplitude.total_cmp(&q.amplitude))
                .copied();
        let Some(top) = top else {
            return Kind::PlanarModulated;
        };
        // The side-kicks signature's tolerance on its harmonics k omega_1, with its
        // spread (a fold whose frequency drifts within the window).
        let spread = SIGNATURES
            .iter()
            .find(|s| s.label == Label::SideKicks)
            .map_or(0.0, |s| s.spread);
        let on_harmonic = |p: &Peak, k: f64| {
            (p.omega - k * top.omega).abs()
                <= (rules.freq_tol.max(spread) * k * top.omega).max(rules.min_tol_bins * w.d_omega)
        };
        let series = xs.iter().all(|p| (1..=6).any(|k| on_harmonic(p, k as f64)));
        if !series {
            return Kind::PlanarModulated;
        }
        let harmonics: Vec<Peak> =
            w.x.iter()
                .filter(|p| (1..=6).any(|k| on_harmonic(p, k as f64)))
                .copied()
                .collect();
        let speed = super::classify::max_forward_speed(&harmonics, top.omega);
        return if speed > w.belt_speed {
            Kind::PlanarOther
        } else {
            Kind::PlanarNotFolding
        };
    }
    if w.y.is_empty() {
        return Kind::NearlyPlanar;
    }
    if w.x.is_empty() {
        return Kind::TransverseOnly;
    }
    let (sx, sy) = (significant(Axis::X), significant(Axis::Y));
    let mut freqs: Vec<f64> = Vec::new();
    let mut all: Vec<Peak> = sx.iter().chain(&sy).copied().collect();
    all.sort_by(|p, q| q.amplitude.total_cmp(&p.amplitude));
    for p in &all {
        if !freqs.iter().any(|&f| same(f, p.omega)) {
            freqs.push(p.omega);
        }
    }
    let fundamentals: Vec<f64> = freqs
        .iter()
        .copied()
        .filter(|&f| !freqs.iter().any(|&g| harmonic_of(f, g)))
        .collect();
    match fundamentals.len() {
        0 | 1 => Kind::OneFrequency,
        2 => {
            let on = |ps: &[Peak], f: f64| ps.iter().any(|p| same(p.omega, f));
            if fundamentals.iter().all(|&f| on(&sx, f) && on(&sy, f)) {
                Kind::TwoCoils
            } else {
                Kind::TwoFrequencies
            }
        }
        _ => Kind::SeveralFrequencies,
    }
}

/// The patterns that persist through windows that fall short of their signature:
/// `(kind, label)`, an unclassified window of that kind becoming that label
/// ([`persistent_patterns`]).
///
/// * `several_frequencies` among `disorder`: the paper defines disorder by a rich
///   spectrum whose amplitudes are "strongly time-dependent" and by its persistence
///   ("the aperiodic behavior persists indefinitely in time"); within a disordered
///   stretch the count of comparable peaks of one window rises and falls about the
///   criterion's five, and a window with three or more incommensurate fundamentals
///   (no single period) that shares its samples only with disordered windows is the
///   same state.
/// * `nearly_planar_fold` among `side_kicks`: the side-kicks fold in x (the signature
///   matches but for the planar criterion) with transverse motion that shows no
///   spectral line, next to planar side kicks: the transient into or out of the
///   planar fold, dominated by the fold.
pub const PERSISTENT: [(Kind, Label); 2] = [
    (Kind::SeveralFrequencies, Label::Disorder),
    (Kind::NearlyPlanarFold, Label::SideKicks),
];

/// Relabel the unclassified windows of one record whose kind is one of
/// [`PERSISTENT`] and whose overlapping windows (the `overlap` windows before and
/// after) carry at least one label other than `unclassified`, all of them the
/// pattern's: the window takes that label (its kind cleared). `labels` are read as
/// they were before any window is relabelled (one pass, no propagation). Returns
/// the number of windows relabelled.
pub fn persistent_patterns(
    labels: &mut [Label],
    kinds: &mut [Option<Kind>],
    overlap: usize,
) -> usize {
    let n = labels.len();
    let marks: Vec<Option<Label>> = (0..n)
        .map(|i| {
            let (_, label) = PERSISTENT.iter().find(|(k, _)| kinds[i] == Some(*k))?;
            let (a, b) = (i.saturating_sub(overlap), (i + overlap + 1).min(n));
            let mut near = labels[a..b].iter().filter(|&&l| l != Label::Unclassified);
            let persists = labels[i] == Label::Unclassified
                && near.clone().next().is_some()
                && near.all(|l| l == label);
            persists.then_some(*label)
        })
        .collect();
    let mut count = 0;
    for ((l, k), m) in labels.iter_mut().zip(kinds.iter_mut()).zip(marks) {
        if let Some(m) = m {
            (*l, *k) = (m, None);
            count += 1;
        }
    }
    count
}

/// Replace the spectrum-only kinds ([`Kind::by_spectrum_only`]) of the unclassified
/// windows of one record by `transition` where the windows overlapping them (the
/// `overlap` windows before and after) carry at least two different labels other than
/// `unclassified`. `labels[i]` and `kinds[i]` are window `i`'s.
pub fn mark_transitions(labels: &[Label], kinds: &mut [Option<Kind>], overlap: usize) {
    let n = labels.len();
    let marks: Vec<bool> = (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(overlap), (i + overlap + 1).min(n));
            let mut seen: Option<Label> = None;
            labels[a..b]
                .iter()
                .filter(|&&l| l != Label::Unclassified)
                .any(|&l| {
                    let two = seen.is_some_and(|s| s != l);
                    seen = Some(l);
                    two
                })
        })
        .collect();
    for (k, m) in kinds.iter_mut().zip(marks) {
        if m && k.is_some_and(Kind::by_spectrum_only) {
            *k = Some(Kind::Transition);
        }
    }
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

    fn kind(x: &[Peak], y: &[Peak], std_y: f64, v: f64) -> Kind {
        let w = WindowFeatures {
            x,
            y,
            d_omega: 0.03,
            std_x: 0.05,
            std_y,
            belt_speed: v,
            emission_omega: None,
            thread_radius: None,
        };
        kind_of(&w, &Rules::default())
    }

    #[test]
    fn kinds_from_the_spectra() {
        let fold = [pk(1.0, 0.05), pk(2.0, 0.01)];
        assert_eq!(kind(&fold, &[], 1e-8, 0.2), Kind::PlanarNotFolding);
        assert_eq!(kind(&fold, &[], 1e-8, 0.01), Kind::PlanarOther);
        let modulated = [pk(1.0, 0.05), pk(1.1, 0.02)];
        assert_eq!(kind(&modulated, &[], 1e-8, 0.01), Kind::PlanarModulated);
        assert_eq!(kind(&fold, &[], 1e-3, 0.01), Kind::NearlyPlanar);
        assert_eq!(kind(&[], &fold, 1.0, 0.01), Kind::TransverseOnly);
        // A coil and its harmonic; two coils; a coil and an x oscillation; three.
        let c = [pk(2.0, 1.0), pk(4.0, 0.2)];
        assert_eq!(kind(&c, &c, 1.0, 0.01), Kind::OneFrequency);
        let two = [pk(2.0, 1.0), pk(2.7, 0.5)];
        assert_eq!(kind(&two, &two, 1.0, 0.01), Kind::TwoCoils);
        assert_eq!(kind(&two, &c, 1.0, 0.01), Kind::TwoFrequencies);
        let three = [pk(2.0, 1.0), pk(2.7, 0.5), pk(0.75, 0.3)];
        assert_eq!(kind(&three, &c, 1.0, 0.01), Kind::SeveralFrequencies);
        for k in Kind::ALL {
            assert_eq!(Kind::from_name(k.name()), Some(k));
        }
    }

    #[test]
    fn patterns_persist_over_windows_that_fall_short() {
        use Label::*;
        let labels = [
            Disorder,
            Unclassified,
            Unclassified,
            Unclassified,
            Unclassified,
            Unclassified,
            TranslatedCoiling,
            Unclassified,
            SideKicks,
        ];
        let mut l = labels;
        let mut kinds = [
            None,
            Some(Kind::SeveralFrequencies),
            Some(Kind::TwoFrequencies),
            Some(Kind::SeveralFrequencies),
            Some(Kind::SeveralFrequencies),
            Some(Kind::NearlyPlanarFold),
            None,
            Some(Kind::NearlyPlanarFold),
            None,
        ];
        assert_eq!(persistent_patterns(&mut l, &mut kinds, 2), 1);
        // Window 1 overlaps only the disorder window; 2 has two frequencies (a
        // quasi-periodic state); 3 overlaps no labelled window (window 1 is read as
        // it was); 4 and 5 overlap the coil, 7 the coil and the side kicks.
        assert_eq!((l[1], kinds[1]), (Disorder, None));
        assert_eq!(&l[2..], &labels[2..]);
        assert_eq!(kinds[3], Some(Kind::SeveralFrequencies));
        assert_eq!(kinds[7], Some(Kind::NearlyPlanarFold));
        // Without the coil, the fold next to side kicks is side kicks.
        l[6] = Unclassified;
        // (and window 3 now overlaps window 1, relabelled by the first pass).
        assert_eq!(persistent_patterns(&mut l, &mut kinds, 2), 2);
        assert_eq!(
            &l[3..],
            &[
                Disorder,
                Unclassified,
                Unclassified,
                Unclassified,
                SideKicks,
                SideKicks
            ]
        );
    }

    #[test]
    fn transitions_need_two_labels_nearby() {
        use Label::*;
        let labels = [
            Meanders,
            Unclassified,
            Unclassified,
            Unclassified,
            Unclassified,
            TranslatedCoiling,
        ];
        let mut kinds = [
            None,
            Some(Kind::OneFrequency),
            Some(Kind::TwoCoils),
            Some(Kind::NearlyPlanar),
            Some(Kind::SeveralFrequencies),
            None,
        ];
        mark_transitions(&labels, &mut kinds, 3);
        use Kind::*;
        // Windows 2 and 3 overlap both labelled windows; 1 and 4 only one of them;
        // a nearly planar window keeps its kind.
        assert_eq!(
            kinds,
            [
                None,
                Some(OneFrequency),
                Some(Transition),
                Some(NearlyPlanar),
                Some(SeveralFrequencies),
                None
            ]
        );
    }
}
