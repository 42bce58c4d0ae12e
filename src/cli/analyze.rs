//! `stitch analyze DIR`: sliding-window spectra, peaks and pattern labels of
//! `DIR/contact.csv`.

use clap::Args;
use std::path::PathBuf;
use stitch::analysis::portrait::varying_control;
use stitch::analysis::report::{analyze_dir, format_counts};
use stitch::analysis::{AnalysisParams, Rules};
use stitch::plot::analysis::{plot_nozzle, plot_portrait, plot_spectra, plot_trace, trace_span};

/// Arguments of `stitch analyze`.
#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// Directory holding `contact.csv`; outputs are written there.
    pub dir: PathBuf,
    /// Steady-coiling frequency Omega_c (constant).
    #[arg(long, conflicts_with = "coiling")]
    pub omega_c: Option<f64>,
    /// Coiling curve `coiling.csv` (columns `h,omega` and optionally `radius,a1,direction`)
    /// or the `continuation.csv` of `stitch continuation` (its stable branches),
    /// interpolated at each window's mean H.
    #[arg(long)]
    pub coiling: Option<PathBuf>,
    /// Samples per window.
    #[arg(long, default_value_t = AnalysisParams::default().window)]
    pub window: usize,
    /// Samples between window starts.
    #[arg(long, default_value_t = AnalysisParams::default().hop)]
    pub hop: usize,
    /// Peak threshold relative to the window's largest bin amplitude.
    #[arg(long, default_value_t = AnalysisParams::default().peak_threshold)]
    pub peak_threshold: f64,
    /// Maximum number of peaks per axis.
    #[arg(long, default_value_t = AnalysisParams::default().max_peaks)]
    pub max_peaks: usize,
    /// Catenary when the standard deviations of x and y are below this.
    #[arg(long, default_value_t = Rules::default().rest_amplitude)]
    pub rest_amplitude: f64,
    /// ... or when that of y is and that of x is below this (a dragged catenary's
    /// ripple along the belt).
    #[arg(long, default_value_t = Rules::default().planar_rest_amplitude)]
    pub planar_rest_amplitude: f64,
    /// Emission frequency omega_e of the run (default: from `DIR/summary.json`,
    /// 2 pi emissions / duration, when there is one): peaks at omega_e and
    /// |Omega -+ omega_e| are emission lines, not pattern modes.
    #[arg(long)]
    pub emission_omega: Option<f64>,
    /// Skip the PNG plots.
    #[arg(long)]
    pub no_plots: bool,
}

impl AnalyzeArgs {
    /// The defaults of the command line for `dir`, with an optional coiling curve.
    pub fn for_dir(dir: PathBuf, coiling: Option<PathBuf>) -> Self {
        let p = AnalysisParams::default();
        AnalyzeArgs {
            dir,
            omega_c: None,
            coiling,
            window: p.window,
            hop: p.hop,
            peak_threshold: p.peak_threshold,
            max_peaks: p.max_peaks,
            rest_amplitude: p.rules.rest_amplitude,
            planar_rest_amplitude: p.rules.planar_rest_amplitude,
            emission_omega: None,
            no_plots: false,
        }
    }
}

/// Run `stitch analyze`.
pub fn run(a: AnalyzeArgs) -> anyhow::Result<()> {
    let params = AnalysisParams {
        window: a.window,
        hop: a.hop,
        peak_threshold: a.peak_threshold,
        max_peaks: a.max_peaks,
        rules: Rules {
            rest_amplitude: a.rest_amplitude,
            planar_rest_amplitude: a.planar_rest_amplitude,
            ..Rules::default()
        },
        emission_omega: a.emission_omega,
        ..AnalysisParams::default()
    };
    let dir = analyze_dir(&a.dir, &params, a.omega_c, a.coiling.as_deref())?;
    let (rec, analysis, spectra, oc) = (&dir.record, &dir.analysis, &dir.spectra, &dir.omega_c);
    let csv = a.dir.join("contact.csv");
    if !a.no_plots {
        let n = rec.len();
        plot_nozzle(
            &a.dir.join("nozzle.png"),
            rec,
            n.saturating_sub(params.window)..n,
            "contact point in the nozzle frame (last window)",
        )?;
        plot_trace(
            &a.dir.join("trace.png"),
            rec,
            trace_span(rec, params.window),
            "trace on the belt (end of the record)",
        )?;
        plot_spectra(&a.dir.join("spectra.png"), analysis, spectra, oc)?;
        if let Some(control) = varying_control(analysis) {
            plot_portrait(&a.dir.join("portrait.png"), analysis, control, oc)?;
        }
    }
    println!(
        "{}: {} ({} windows; {})",
        csv.display(),
        analysis.label,
        analysis.windows.len(),
        format_counts(&analysis.label_counts, ": ")
    );
    if !analysis.kind_counts.is_empty() {
        println!(
            "  unclassified windows by kind: {}",
            format_counts(&analysis.kind_counts, ": ")
        );
    }
    Ok(())
}
