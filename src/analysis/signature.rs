//! Spectral signatures of the patterns, as data.
//!
//! A signature lists the peaks a pattern is expected to show, each as an axis, a
//! frequency in units of the pattern's *locked* frequency `omega_0` (nominally
//! `Omega^_c`) and an admissible range of amplitude relative to the largest peak of the
//! window (both axes). This transcribes the paper's section "Identification of the
//! patterns" (frequency ratios, amplitude ratios) into relations that do not depend on
//! a phase convention. The only phase relation used is convention-free: for a coil,
//! x and y at the *same* frequency must be in quadrature-ish (an open loop rather than a
//! segment), `|sin(phi_x - phi_y)| >= Rules::quadrature_min_sin`; a phase difference at
//! equal frequency does not depend on the time origin.
//!
//! How a signature is matched is in [`mod@super::classify`].

use serde::{Deserialize, Serialize};

/// Pattern labels of the classifier.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Label {
    /// Coiling carried along by the belt: x and y at `Omega^_c`, in quadrature.
    TranslatedCoiling,
    /// Side-to-side meanders: y at `omega_0`, x at `2 omega_0`.
    Meanders,
    /// Loops alternating side to side: x at `2/3`, y at `1/3` and `1` (in `omega_0`).
    AlternatingLoops,
    /// Coiling with a period-doubling: x and y at `omega_0` and `omega_0 / 2`.
    DoubleCoiling,
    /// Meanders with a period-doubling: y at `omega_0`, x at `omega_0 / 2`.
    DoubleMeanders,
    /// Coils stretched along the belt: x and y at `omega_0 / 2`.
    StretchedCoiling,
    /// The W pattern: x at `omega_0 / 2`, y at `omega_0`.
    WPattern,
    /// Side kicks (Chiu-Webster & Lister): a planar fold, heaps along a straight
    /// trace: no transverse motion, x at `omega_1` and its harmonics, the contact
    /// point outrunning the belt once a period.
    SideKicks,
    /// The contact point at rest (a steady catenary, possibly dragged by the belt).
    Catenary,
    /// Many comparable incommensurate peaks on both axes.
    Disorder,
    /// None of the above.
    Unclassified,
}

impl Label {
    /// Every label, in the order of the paper's table, then `side_kicks`, `catenary`,
    /// `disorder`, `unclassified`.
    pub const ALL: [Label; 11] = [
        Label::TranslatedCoiling,
        Label::Meanders,
        Label::AlternatingLoops,
        Label::DoubleCoiling,
        Label::DoubleMeanders,
        Label::StretchedCoiling,
        Label::WPattern,
        Label::SideKicks,
        Label::Catenary,
        Label::Disorder,
        Label::Unclassified,
    ];

    /// The snake_case name (also the kinematic preset's name).
    pub fn name(self) -> &'static str {
        match self {
            Label::TranslatedCoiling => "translated_coiling",
            Label::Meanders => "meanders",
            Label::AlternatingLoops => "alternating_loops",
            Label::DoubleCoiling => "double_coiling",
            Label::DoubleMeanders => "double_meanders",
            Label::StretchedCoiling => "stretched_coiling",
            Label::WPattern => "w_pattern",
            Label::SideKicks => "side_kicks",
            Label::Catenary => "catenary",
            Label::Disorder => "disorder",
            Label::Unclassified => "unclassified",
        }
    }

    /// Parse a snake_case name.
    pub fn from_name(s: &str) -> Option<Label> {
        Label::ALL.into_iter().find(|l| l.name() == s)
    }
}

impl std::fmt::Display for Label {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Direction of motion of the contact point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// Longitudinal (along the belt motion).
    X,
    /// Transverse.
    Y,
}

/// One expected peak of a signature.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModeSpec {
    /// Axis of the peak.
    pub axis: Axis,
    /// Frequency in units of the locked frequency `omega_0`.
    pub ratio: f64,
    /// Typical amplitude relative to the window's largest peak (from the paper's table;
    /// used only to rank several matching signatures).
    pub nominal: f64,
    /// Smallest admissible relative amplitude (0: the peak may be absent).
    pub min: f64,
    /// Largest admissible relative amplitude.
    pub max: f64,
}

/// The spectral signature of one pattern.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Signature {
    /// Pattern recognised.
    pub label: Label,
    /// Index in `modes` of the anchor: the largest peak on the anchor's axis is taken to
    /// be this mode, which fixes `omega_0 = omega_peak / ratio`.
    pub anchor: usize,
    /// Admissible range of `omega_0 / Omega^_c` (skipped when `Omega^_c` is unknown).
    pub lock: (f64, f64),
    /// Expected peaks. Every significant peak of the window must be one of them.
    pub modes: &'static [ModeSpec],
    /// If set, the x and y peaks at this ratio must be in quadrature (open loops).
    pub quadrature: Option<f64>,
    /// Planar: the transverse motion must be below [`Rules::planar_transverse`] times
    /// the longitudinal one (standard deviations over the window).
    pub planar: bool,
    /// Folding: the contact point must outrun the belt, `max_t dx/dt > V^`, with
    /// `x(t)` rebuilt from the matched x peaks (amplitudes, frequencies and phases),
    /// so that the thread lays a heap each period instead of a wavy line (the trace
    /// `X = x(t*) + (t - t*) V` folds back where `dx/dt(t*) > V`).
    pub folds: bool,
    /// Relative frequency spread of the modes: a peak within `spread * ratio *
    /// omega_0` of a mode's frequency is that mode's modulation (its frequency drifting
    /// within the window, which splits its line into neighbouring peaks; a drift
    /// `delta` of the fundamental spreads harmonic `k` by `k delta`) and rejects no
    /// match (0: only the matching tolerance `freq_tol`). Side kicks 0.1: a fold whose
    /// period varies by up to 10 % within a window still lays heaps along a straight
    /// trace.
    pub spread: f64,
}

const fn x(ratio: f64, nominal: f64, min: f64, max: f64) -> ModeSpec {
    ModeSpec {
        axis: Axis::X,
        ratio,
        nominal,
        min,
        max,
    }
}

const fn y(ratio: f64, nominal: f64, min: f64, max: f64) -> ModeSpec {
    ModeSpec {
        axis: Axis::Y,
        ratio,
        nominal,
        min,
        max,
    }
}

const T: f64 = 1.0 / 3.0;

/// The table of signatures (frequencies in units of `omega_0 ~ Omega^_c`, amplitudes
/// relative to the window's largest peak).
///
/// | pattern | anchor | peaks (axis@ratio: [min, max]) | lock |
/// |---|---|---|---|
/// | translated coiling | y@1 | x@1 [0.12,1], y@1 [0.12,1], harmonics @2, @3 [0,0.3]; quadrature at 1 | 0.7–1.3 |
/// | meanders | y@1 | y@1 [0.95,1], x@2 [0.03,0.6], harmonics x@4, y@3 [0,0.3] | 0.5–1.5 |
/// | alternating loops | x@2/3 | x@2/3 [0.95,1], y@1/3 [0.2,0.95], y@1 [0.2,0.95], x@4/3, y@5/3 [0,0.6] | 0.75–1.25 |
/// | double coiling | y@1 | x@1 [0.55,1], y@1 [0.55,1], x@1/2 [0.12,0.8], y@1/2 [0,0.6], harmonics [0,0.3]; quadrature at 1 | 0.75–1.25 |
/// | double meanders | y@1 | y@1 [0.87,1], x@1/2 [0.25,1], x@1 [0,0.4], y@1/2 [0,0.4] | 0.75–1.25 |
/// | stretched coiling | x@1/2 | x@1/2 [0.95,1], y@1/2 [0.15,0.95], y@1 [0,0.22], x@1 [0,0.4] | 0.75–1.25 |
/// | W pattern | x@1/2 | x@1/2 [0.95,1], y@1 [0.22,0.87], y@1/2 [0,0.6], x@1 [0,0.5] | 0.75–1.25 |
/// | side kicks | x@1 | x@1 [0.95,1], x@2 [0,0.8], x@3 [0,0.6], x@4 [0,0.4], x@5, x@6 [0,0.3]; planar; folds; spread 0.1 | none |
///
/// Translated coiling's loop may be an ellipse: the smaller of x@1 and y@1 need only
/// be a significant line (`Rules::extra_max`, 0.12, of the larger), elongated along
/// or across the belt (the paper's table draws a circle; the model's coils at
/// H^ = 1.5–1.65 on the slowest belts and at 2.4 have axes 1 : 0.15–0.55).
///
/// Side kicks are not in the paper's table: the seed mentions them (after
/// Chiu-Webster & Lister) as heaps along a straight trace. Their frequency `omega_1` is
/// the fold's, not a coil's (measured at 0.15–0.77 `Omega^_c` on the Pi3 = 0 diagram,
/// docs/validation.md): it has no lock.
pub const SIGNATURES: &[Signature] = &[
    Signature {
        label: Label::TranslatedCoiling,
        anchor: 1,
        lock: (0.7, 1.3),
        modes: &[
            x(1.0, 1.0, 0.12, 1.0),
            y(1.0, 1.0, 0.12, 1.0),
            x(2.0, 0.0, 0.0, 0.3),
            y(2.0, 0.0, 0.0, 0.3),
            x(3.0, 0.0, 0.0, 0.3),
            y(3.0, 0.0, 0.0, 0.3),
        ],
        quadrature: Some(1.0),
        planar: false,
        folds: false,
        spread: 0.0,
    },
    Signature {
        label: Label::Meanders,
        anchor: 0,
        lock: (0.5, 1.5),
        modes: &[
            y(1.0, 1.0, 0.95, 1.0),
            x(2.0, 0.2, 0.03, 0.6),
            x(4.0, 0.0, 0.0, 0.3),
            y(3.0, 0.0, 0.0, 0.3),
        ],
        quadrature: None,
        planar: false,
        folds: false,
        spread: 0.0,
    },
    Signature {
        label: Label::AlternatingLoops,
        anchor: 0,
        lock: (0.75, 1.25),
        modes: &[
            x(2.0 * T, 1.0, 0.95, 1.0),
            y(T, 0.5, 0.2, 0.95),
            y(1.0, 0.5, 0.2, 0.95),
            x(4.0 * T, 0.0, 0.0, 0.6),
            y(5.0 * T, 0.0, 0.0, 0.6),
        ],
        quadrature: None,
        planar: false,
        folds: false,
        spread: 0.0,
    },
    Signature {
        label: Label::DoubleCoiling,
        anchor: 1,
        lock: (0.75, 1.25),
        modes: &[
            x(1.0, 1.0, 0.55, 1.0),
            y(1.0, 1.0, 0.55, 1.0),
            x(0.5, 0.33, 0.12, 0.8),
            y(0.5, 0.07, 0.0, 0.6),
            x(1.5, 0.0, 0.0, 0.3),
            y(1.5, 0.0, 0.0, 0.3),
            x(2.0, 0.0, 0.0, 0.3),
            y(2.0, 0.0, 0.0, 0.3),
        ],
        quadrature: Some(1.0),
        planar: false,
        folds: false,
        spread: 0.0,
    },
    Signature {
        label: Label::DoubleMeanders,
        anchor: 0,
        lock: (0.75, 1.25),
        modes: &[
            y(1.0, 1.0, 0.87, 1.0),
            x(0.5, 0.67, 0.25, 1.0),
            x(1.0, 0.0, 0.0, 0.4),
            y(0.5, 0.0, 0.0, 0.4),
            x(1.5, 0.0, 0.0, 0.3),
            y(2.0, 0.0, 0.0, 0.3),
        ],
        quadrature: None,
        planar: false,
        folds: false,
        spread: 0.0,
    },
    Signature {
        label: Label::StretchedCoiling,
        anchor: 0,
        lock: (0.75, 1.25),
        modes: &[
            x(0.5, 1.0, 0.95, 1.0),
            y(0.5, 0.5, 0.15, 0.95),
            y(1.0, 0.1, 0.0, 0.22),
            x(1.0, 0.1, 0.0, 0.4),
            x(1.5, 0.0, 0.0, 0.3),
            y(1.5, 0.0, 0.0, 0.3),
        ],
        quadrature: None,
        planar: false,
        folds: false,
        spread: 0.0,
    },
    Signature {
        label: Label::WPattern,
        anchor: 0,
        lock: (0.75, 1.25),
        modes: &[
            x(0.5, 1.0, 0.95, 1.0),
            y(1.0, 0.5, 0.22, 0.87),
            y(0.5, 0.2, 0.0, 0.6),
            x(1.0, 0.2, 0.0, 0.5),
            x(1.5, 0.0, 0.0, 0.3),
            y(1.5, 0.0, 0.0, 0.3),
        ],
        quadrature: None,
        planar: false,
        folds: false,
        spread: 0.0,
    },
    Signature {
        label: Label::SideKicks,
        anchor: 0,
        lock: (0.0, f64::INFINITY),
        modes: &[
            x(1.0, 1.0, 0.95, 1.0),
            x(2.0, 0.35, 0.0, 0.8),
            x(3.0, 0.15, 0.0, 0.6),
            x(4.0, 0.08, 0.0, 0.4),
            x(5.0, 0.0, 0.0, 0.3),
            x(6.0, 0.0, 0.0, 0.3),
        ],
        quadrature: None,
        planar: true,
        folds: true,
        spread: 0.1,
    },
];

/// Global thresholds of the classifier (all documented in docs/guide/analysis.md,
/// Classifier).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rules {
    /// Relative frequency tolerance when looking for an expected peak at `ratio * omega_0`
    /// (the window is also given at least `min_tol_bins` bins).
    pub freq_tol: f64,
    /// Smallest frequency tolerance, in bins.
    pub min_tol_bins: f64,
    /// A peak at least this large (relative to the window's largest) that no mode of a
    /// signature explains rejects the signature.
    pub extra_max: f64,
    /// Quadrature criterion `|sin(phi_x - phi_y)| >=` this.
    pub quadrature_min_sin: f64,
    /// Disorder: at least this many peaks on *each* axis ...
    pub disorder_min_peaks: usize,
    /// ... each at least this fraction of the largest peak of its axis.
    pub disorder_comparable: f64,
    /// Catenary: the contact point is at rest when the standard deviation of both x and y
    /// over the window is below this (record length units).
    pub rest_amplitude: f64,
    /// Catenary dragged by the belt: the transverse motion at rest (standard deviation
    /// of y below `rest_amplitude`) and the longitudinal one below this (record length
    /// units; default 5e-3, one nominal edge length at the belt). A dragged thread's
    /// contact point ripples along the belt at the emission frequency by up to ~3e-3 (a
    /// numerical artefact that shrinks with the emission length: docs/limitations.md,
    /// Emission ripple of a dragged thread), not a pattern; in-plane folding moves it
    /// by ~5e-2.
    pub planar_rest_amplitude: f64,
    /// Planar signatures (side kicks): the standard deviation of y over the window
    /// below this times that of x (default 1e-3; the model's planar folding has
    /// 1e-7–1e-4, its 3D states above 1e-2: docs/validation.md, Planar folding).
    #[serde(default = "default_planar_transverse")]
    pub planar_transverse: f64,
    /// Planar signatures (side kicks), when the thread's radius `a` at the contact
    /// point is known (a coiling curve with `a1`): the motion is also planar when its
    /// transverse amplitude `sqrt(2) std(y)` is below this times `a` (default 1: the
    /// laid thread strays sideways by less than its own radius, a straight trace).
    #[serde(default = "default_planar_radius")]
    pub planar_radius: f64,
    /// Emission lines (`analysis::emission`) lie within this many bins of
    /// `omega_e` or of a sideband `|Omega -+ omega_e|` (default 1).
    #[serde(default = "default_emission_tol_bins")]
    pub emission_tol_bins: f64,
}

fn default_emission_tol_bins() -> f64 {
    1.0
}

fn default_planar_transverse() -> f64 {
    1e-3
}

fn default_planar_radius() -> f64 {
    1.0
}

impl Default for Rules {
    fn default() -> Self {
        Rules {
            freq_tol: 0.06,
            min_tol_bins: 1.5,
            extra_max: 0.12,
            quadrature_min_sin: 0.5,
            disorder_min_peaks: 5,
            disorder_comparable: 0.2,
            rest_amplitude: 1e-3,
            planar_rest_amplitude: 5e-3,
            planar_transverse: default_planar_transverse(),
            planar_radius: default_planar_radius(),
            emission_tol_bins: default_emission_tol_bins(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_consistent() {
        for s in SIGNATURES {
            assert!(s.anchor < s.modes.len(), "{}", s.label);
            assert!(s.lock.0 < s.lock.1);
            for m in s.modes {
                assert!(
                    m.min <= m.max && m.max <= 1.0 && m.min >= 0.0,
                    "{}",
                    s.label
                );
                assert!(m.ratio > 0.0);
            }
            // No two modes of one axis at the same frequency.
            for (i, a) in s.modes.iter().enumerate() {
                for b in &s.modes[i + 1..] {
                    assert!(
                        !(a.axis == b.axis && (a.ratio - b.ratio).abs() < 0.1),
                        "{}",
                        s.label
                    );
                }
            }
        }
        for l in Label::ALL {
            assert_eq!(Label::from_name(l.name()), Some(l));
            assert_eq!(
                serde_json::to_string(&l).unwrap(),
                format!("\"{}\"", l.name())
            );
        }
    }
}
