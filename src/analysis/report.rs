//! Sliding-window analysis of a contact record and its outputs (`analysis.json`,
//! `spectra.csv`).
//!
//! Windows of `window` samples start every `hop` samples (`[k hop, k hop + window)`, as
//! many as fit). For each: spectra and peaks of x and y ([`super::spectrum`]), with the
//! peak threshold `peak_threshold * A` where `A` is the largest bin amplitude of the two
//! spectra; phases made relative to the highest-frequency significant peak
//! ([`phase_reference`]); then the label ([`mod@super::classify`]).
//!
//! **Sampling requirement.** A window must span several periods of the slowest mode
//! (the slowest expected peak, `Omega^_c/3`, must lie at bin >= ~6, i.e.
//! `window * dt >= 6 * 6 pi / Omega^_c`; 10–20 periods is comfortable) and the peaks
//! must be a few bins apart (bin width `2 pi / (window dt)`); the fastest peak must be
//! well below the Nyquist frequency `pi / dt` (`dt <= ~0.5 / Omega^_c`). The paper's
//! `dt = 0.1`, `window = 2000` with `Omega^_c ~ 1-2` satisfies both.

use super::classify::{WindowFeatures, classify};
use super::coiling::OmegaC;
use super::kind::{Kind, mark_transitions, persistent_patterns};
use super::record::ContactRecord;
use super::signature::{Label, Rules};
use super::spectrum::{Peak, SpectrumAnalyzer, relative_phases};
use crate::error::{Result, StitchError};
use crate::io::round_param;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

mod files;
pub use files::{DirAnalysis, analyze_dir, run_emission_omega, write_json, write_spectra_csv};

/// Parameters of the sliding-window analysis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AnalysisParams {
    /// Samples per window (default 2000, as in the paper).
    pub window: usize,
    /// Samples between window starts (default 500).
    pub hop: usize,
    /// Peaks below this fraction of the window's largest bin amplitude are ignored
    /// (default 0.04, above the Hann side lobes at 0.027).
    pub peak_threshold: f64,
    /// At most this many peaks per axis (default 8).
    pub max_peaks: usize,
    /// Peaks must also exceed this many times the median bin amplitude of their axis
    /// (the noise floor; default 8: white noise alone then shows no peak).
    pub noise_floor_factor: f64,
    /// Peaks at least this fraction of the largest may serve as phase reference.
    pub phase_reference_min: f64,
    /// Classifier thresholds.
    pub rules: Rules,
    /// Emission frequency `omega_e` of the run that made the record, if known
    /// (default none): peaks at `omega_e` and at `|Omega -+ omega_e|` are then taken
    /// for emission lines, not pattern modes ([`mod@super::emission`]).
    pub emission_omega: Option<f64>,
}

impl Default for AnalysisParams {
    fn default() -> Self {
        AnalysisParams {
            window: 2000,
            hop: 500,
            peak_threshold: 0.04,
            max_peaks: 8,
            noise_floor_factor: 8.0,
            phase_reference_min: 0.1,
            rules: Rules::default(),
            emission_omega: None,
        }
    }
}

impl AnalysisParams {
    /// Check the parameters.
    pub fn validate(&self) -> Result<()> {
        if self.window < 16 {
            return Err(StitchError::invalid(
                "window",
                "must be at least 16 samples",
            ));
        }
        if self.hop == 0 {
            return Err(StitchError::invalid("hop", "must be at least 1 sample"));
        }
        if !(self.peak_threshold > 0.0 && self.peak_threshold < 1.0) {
            return Err(StitchError::invalid("peak_threshold", "must be in (0, 1)"));
        }
        if self.max_peaks == 0 {
            return Err(StitchError::invalid("max_peaks", "must be at least 1"));
        }
        if !(self.noise_floor_factor >= 0.0 && self.noise_floor_factor.is_finite()) {
            return Err(StitchError::invalid("noise_floor_factor", "must be >= 0"));
        }
        if self.rules.rest_amplitude.is_nan() || self.rules.rest_amplitude < 0.0 {
            return Err(StitchError::invalid("rest_amplitude", "must be >= 0"));
        }
        if let Some(w) = self.emission_omega
            && !(w.is_finite() && w > 0.0)
        {
            return Err(StitchError::invalid(
                "emission_omega",
                format!("{w} must be finite and positive"),
            ));
        }
        let pr = self.rules.planar_rest_amplitude;
        if pr.is_nan() || pr < 0.0 {
            return Err(StitchError::invalid(
                "planar_rest_amplitude",
                "must be >= 0",
            ));
        }
        Ok(())
    }
}

/// A peak as written in `analysis.json`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PeakOut {
    /// Angular frequency.
    pub omega: f64,
    /// Amplitude.
    pub amplitude: f64,
    /// Phase relative to the window's phase reference (rad, in `(-pi, pi]`).
    pub phase: f64,
    /// `omega / Omega^_c` (absent when `Omega^_c` is unknown).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub omega_over_omega_c: Option<f64>,
}

/// The mode the phases of a window are relative to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PhaseReference {
    /// `"x"` or `"y"`.
    pub axis: &'static str,
    /// Its frequency.
    pub omega: f64,
}

/// Result for one window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WindowResult {
    /// Window number (0-based).
    pub index: usize,
    /// Time of the first sample.
    pub t_start: f64,
    /// Time of the last sample.
    pub t_end: f64,
    /// Mean `H^` over the window.
    pub h: f64,
    /// Mean `V^` over the window.
    pub v: f64,
    /// `Omega^_c` used (the candidate that gave the label), if known.
    pub omega_c: Option<f64>,
    /// Pattern label.
    pub label: Label,
    /// What an unclassified window is (null for a labelled one; [`Kind`]).
    pub kind: Option<Kind>,
    /// Peaks taken for emission lines (0 when `omega_e` is unknown).
    pub emission_lines: usize,
    /// Score of the matching signature (smaller is closer to the table).
    pub score: Option<f64>,
    /// Locked frequency `omega_0` of the matching signature.
    pub omega0: Option<f64>,
    /// Standard deviation of x over the window, about its linear trend.
    pub std_x: f64,
    /// Standard deviation of y over the window, about its linear trend.
    pub std_y: f64,
    /// Bin width of the spectra.
    pub d_omega: f64,
    /// Phase reference (absent when there is no peak).
    pub phase_reference: Option<PhaseReference>,
    /// Peaks of x, by decreasing amplitude.
    pub peaks_x: Vec<PeakOut>,
    /// Peaks of y, by decreasing amplitude.
    pub peaks_y: Vec<PeakOut>,
}

/// How `Omega^_c` was obtained, as written in `analysis.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OmegaCInfo {
    /// `"constant"`, `"coiling"` or `"unknown"`.
    pub source: String,
    /// The constant value.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// The coiling file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// Directions (branches) found in the coiling file.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub branches: Vec<String>,
}

/// `Omega^_c` for the classifier and its description for `analysis.json`: a constant
/// (`--omega-c`), a coiling curve read from `file` (`--coiling`), or unknown.
pub fn omega_c_source(
    constant: Option<f64>,
    file: Option<&Path>,
) -> Result<(super::coiling::OmegaC, OmegaCInfo)> {
    use super::coiling::{CoilingCurve, OmegaC};
    let mut info = OmegaCInfo {
        source: "unknown".into(),
        value: None,
        file: None,
        branches: vec![],
    };
    let oc = match (constant, file) {
        (Some(w), _) => {
            if !(w.is_finite() && w > 0.0) {
                return Err(StitchError::invalid(
                    "--omega-c",
                    format!("{w} must be finite and positive"),
                ));
            }
            info.source = "constant".into();
            info.value = Some(w);
            OmegaC::Constant(w)
        }
        (None, Some(f)) => {
            let c = CoilingCurve::read_csv(f)?;
            info.source = "coiling".into();
            info.file = Some(f.display().to_string());
            info.branches = c.branches.iter().map(|b| b.direction.clone()).collect();
            OmegaC::Curve(c)
        }
        (None, None) => OmegaC::Unknown,
    };
    Ok((oc, info))
}

/// Parameters recorded in `analysis.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParamsOut {
    /// Window function name.
    pub window_function: &'static str,
    /// Analysis parameters.
    #[serde(flatten)]
    pub params: AnalysisParams,
    /// `Omega^_c` source.
    pub omega_c: OmegaCInfo,
}

/// Contents of `analysis.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Analysis {
    /// Version of `stitch` that wrote the file.
    pub stitch_version: &'static str,
    /// The command that wrote the file: `"analyze"` (the configuration is in
    /// `parameters`).
    pub command: &'static str,
    /// The record analysed.
    pub source: String,
    /// Number of samples.
    pub samples: usize,
    /// Sampling step.
    pub dt: f64,
    /// Parameters used.
    pub parameters: ParamsOut,
    /// Overall label: the most frequent window label (ties: table order).
    pub label: Label,
    /// Fraction of the windows carrying the overall label.
    pub label_fraction: f64,
    /// Number of windows per label.
    pub label_counts: BTreeMap<String, usize>,
    /// Number of unclassified windows per kind.
    pub kind_counts: BTreeMap<String, usize>,
    /// Per-window results.
    pub windows: Vec<WindowResult>,
}

/// Amplitude spectra of every window (for `spectra.csv` and plots).
#[derive(Debug, Clone, Default)]
pub struct Spectra {
    /// `(amp_x, amp_y)` per window, bins `k = 0..=window/2`, `omega_k = k d_omega`.
    pub windows: Vec<(Vec<f64>, Vec<f64>)>,
    /// Bin width.
    pub d_omega: f64,
}

/// The highest-frequency peak among those at least `min_rel` of the largest; when an x
/// and a y peak share that frequency (within one bin), the y peak (the paper's table
/// takes y as the reference when x and y have equal frequencies).
pub fn phase_reference(x: &[Peak], y: &[Peak], min_rel: f64, d_omega: f64) -> Option<(char, Peak)> {
    let a_max = x.iter().chain(y).fold(0.0, |m: f64, p| m.max(p.amplitude));
    let top = |ps: &[Peak]| {
        ps.iter()
            .filter(|p| p.amplitude >= min_rel * a_max)
            .max_by(|p, q| p.omega.total_cmp(&q.omega))
            .copied()
    };
    match (top(x), top(y)) {
        (Some(px), Some(py)) => Some(if px.omega > py.omega + d_omega {
            ('x', px)
        } else {
            ('y', py)
        }),
        (Some(px), None) => Some(('x', px)),
        (None, Some(py)) => Some(('y', py)),
        (None, None) => None,
    }
}

/// Label counts as one line, `label{sep}count` joined by commas (console summaries).
pub fn format_counts(counts: &BTreeMap<String, usize>, sep: &str) -> String {
    counts
        .iter()
        .map(|(l, c)| format!("{l}{sep}{c}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Standard deviation of `s` about its least-squares straight line (a slow drift of
/// the mean position under a ramp of `H^` or `V^` is not motion): with `k` centred on
/// the window, `s_k = m + b k + r_k`, `b = sum k s_k / sum k^2`, returns `rms(r)`.
pub fn detrended_std(s: &[f64]) -> f64 {
    let n = s.len();
    if n < 2 {
        return 0.0;
    }
    let c = (n as f64 - 1.0) / 2.0;
    let m = s.iter().sum::<f64>() / n as f64;
    let (mut sks, mut skk) = (0.0, 0.0);
    for (i, v) in s.iter().enumerate() {
        let k = i as f64 - c;
        sks += k * (v - m);
        skk += k * k;
    }
    let b = sks / skk;
    let r2: f64 = s
        .iter()
        .enumerate()
        .map(|(i, v)| (v - m - b * (i as f64 - c)).powi(2))
        .sum();
    (r2 / n as f64).sqrt()
}

fn median(s: &[f64]) -> f64 {
    if s.is_empty() {
        return 0.0;
    }
    let mut v = s.to_vec();
    let k = v.len() / 2;
    v.select_nth_unstable_by(k, f64::total_cmp);
    v[k]
}

fn mean(s: &[f64]) -> f64 {
    s.iter().sum::<f64>() / s.len().max(1) as f64
}

/// Analyse a record. `source` names it in the output.
pub fn analyze(
    rec: &ContactRecord,
    params: &AnalysisParams,
    omega_c: &OmegaC,
    omega_info: OmegaCInfo,
    source: &str,
) -> Result<(Analysis, Spectra)> {
    params.validate()?;
    rec.validate()?;
    let n = rec.len();
    if n < params.window {
        return Err(StitchError::parse(
            source,
            format!(
                "{n} samples, fewer than one analysis window of {} samples (use a longer \
                 record or a smaller --window)",
                params.window
            ),
        ));
    }
    // The record's own errors name the record: name its file instead.
    let dt = rec.uniform_dt().map_err(|e| match e {
        StitchError::Config(c) => StitchError::parse(source, c.reason),
        e => e,
    })?;
    let mut an = SpectrumAnalyzer::new(params.window);
    let mut windows = Vec::new();
    let mut spectra = Spectra::default();
    let mut start = 0;
    while start + params.window <= n {
        let r = start..start + params.window;
        let sx = an.transform(&rec.x[r.clone()], dt);
        let sy = an.transform(&rec.y[r.clone()], dt);
        let top = sx.max_amplitude().max(sy.max_amplitude());
        let thr = params.peak_threshold * top;
        let floor = |a: &[f64]| {
            params.noise_floor_factor * median(&a[2.min(a.len())..a.len().saturating_sub(1)])
        };
        let px = an.peaks(&sx, thr.max(floor(&sx.amplitudes)), params.max_peaks);
        let py = an.peaks(&sy, thr.max(floor(&sy.amplitudes)), params.max_peaks);
        let d_omega = sx.d_omega;
        // Window means are parameters: rounded like them (crate::io, "How numbers
        // are written").
        let h = round_param(mean(&rec.h[r.clone()]));
        let feats = WindowFeatures {
            x: &px,
            y: &py,
            d_omega,
            std_x: detrended_std(&rec.x[r.clone()]),
            std_y: detrended_std(&rec.y[r.clone()]),
            belt_speed: mean(&rec.v[r.clone()]),
            emission_omega: params.emission_omega,
            thread_radius: omega_c.contact_radius(h),
        };
        let cands = omega_c.candidates(h);
        let c = classify(&feats, &cands, &params.rules);
        let oc = cands.get(c.omega_c_index).copied();
        let reference = phase_reference(&px, &py, params.phase_reference_min, d_omega);
        let (mut rx, mut ry) = (px.clone(), py.clone());
        if let Some((_, p)) = reference {
            relative_phases(&mut rx, p);
            relative_phases(&mut ry, p);
        }
        let out = |ps: &[Peak]| {
            ps.iter()
                .map(|p| PeakOut {
                    omega: p.omega,
                    amplitude: p.amplitude,
                    phase: p.phase,
                    omega_over_omega_c: oc.map(|w| p.omega / w),
                })
                .collect()
        };
        windows.push(WindowResult {
            index: windows.len(),
            t_start: rec.t[r.start],
            t_end: rec.t[r.end - 1],
            h,
            v: round_param(mean(&rec.v[r.clone()])),
            omega_c: oc,
            label: c.label,
            kind: c.kind,
            emission_lines: c.emission_lines,
            score: c.score,
            omega0: c.omega0,
            std_x: feats.std_x,
            std_y: feats.std_y,
            d_omega,
            phase_reference: reference.map(|(a, p)| PhaseReference {
                axis: if a == 'x' { "x" } else { "y" },
                omega: p.omega,
            }),
            peaks_x: out(&rx),
            peaks_y: out(&ry),
        });
        spectra.d_omega = d_omega;
        spectra.windows.push((sx.amplitudes, sy.amplitudes));
        start += params.hop;
    }
    let mut labels: Vec<Label> = windows.iter().map(|w| w.label).collect();
    let mut kinds: Vec<Option<Kind>> = windows.iter().map(|w| w.kind).collect();
    let overlap = (params.window - 1) / params.hop;
    persistent_patterns(&mut labels, &mut kinds, overlap);
    mark_transitions(&labels, &mut kinds, overlap);
    let mut kind_counts: BTreeMap<String, usize> = BTreeMap::new();
    for ((w, k), l) in windows.iter_mut().zip(kinds).zip(labels) {
        (w.label, w.kind) = (l, k);
        if let Some(k) = k {
            *kind_counts.entry(k.name().to_string()).or_default() += 1;
        }
    }
    let mut counts: BTreeMap<Label, usize> = BTreeMap::new();
    for w in &windows {
        *counts.entry(w.label).or_default() += 1;
    }
    let (label, count) = Label::ALL
        .iter()
        .map(|l| (*l, counts.get(l).copied().unwrap_or(0)))
        .fold(
            (Label::Unclassified, 0),
            |b, c| if c.1 > b.1 { c } else { b },
        );
    let analysis = Analysis {
        stitch_version: env!("CARGO_PKG_VERSION"),
        command: "analyze",
        source: source.to_string(),
        samples: n,
        dt,
        parameters: ParamsOut {
            window_function: "hann",
            params: *params,
            omega_c: omega_info,
        },
        label,
        label_fraction: count as f64 / windows.len().max(1) as f64,
        label_counts: counts
            .iter()
            .map(|(l, c)| (l.name().to_string(), *c))
            .collect(),
        kind_counts,
        windows,
    };
    Ok((analysis, spectra))
}

#[cfg(test)]
mod tests {
    use super::{AnalysisParams, analyze_dir, detrended_std, format_counts};
    use crate::analysis::kinematic::{default_dt, preset};
    use rand::SeedableRng;

    #[test]
    fn a_directory_is_analysed_in_place() {
        let dir = std::env::temp_dir().join(format!("stitch-analyze-dir-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = preset("meanders").unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let dt = default_dt(1.0);
        let rec = p
            .modes(1.0)
            .record(4000, dt, 0.0, 1.0, p.typical_belt_speed(1.0), 0.0, &mut rng);
        rec.write_csv(dir.join("contact.csv")).unwrap();
        let params = AnalysisParams::default();
        let a = analyze_dir(&dir, &params, Some(1.0), None).unwrap();
        assert_eq!(a.record.len(), 4000);
        assert_eq!(a.analysis.label.name(), "meanders");
        assert_eq!(a.analysis.windows.len(), 5);
        assert!(dir.join("analysis.json").exists() && dir.join("spectra.csv").exists());
        let e = analyze_dir(&dir, &params, Some(-1.0), None).unwrap_err();
        assert!(e.to_string().contains("--omega-c"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn label_counts_on_one_line() {
        let c: std::collections::BTreeMap<String, usize> =
            [("meanders".to_string(), 3), ("catenary".to_string(), 12)].into();
        assert_eq!(format_counts(&c, " "), "catenary 12, meanders 3");
        assert_eq!(format_counts(&c, ": "), "catenary: 12, meanders: 3");
        assert_eq!(format_counts(&Default::default(), " "), "");
    }

    #[test]
    fn a_drift_is_not_motion() {
        let n = 2000;
        let ramp: Vec<f64> = (0..n).map(|i| 0.3 + 1e-5 * i as f64).collect();
        assert!(detrended_std(&ramp) < 1e-12);
        // A sine of amplitude A over whole periods on top of the drift: A / sqrt(2).
        let s: Vec<f64> = (0..n)
            .map(|i| ramp[i] + 0.01 * (2.0 * std::f64::consts::PI * i as f64 / 100.0).sin())
            .collect();
        let d = detrended_std(&s);
        assert!((d - 0.01 / 2f64.sqrt()).abs() < 2e-4, "{d}");
        assert_eq!(detrended_std(&[1.0]), 0.0);
    }
}
