//! `stitch analyze DIR`: sliding-window spectra, peaks and pattern labels of
//! `DIR/contact.csv`.

use crate::analysis::portrait::varying_control;
use crate::analysis::record::ContactRecord;
use crate::analysis::report::{analyze, omega_c_source, write_json, write_spectra_csv};
use crate::analysis::{AnalysisParams, Rules};
use crate::plot::analysis::{plot_nozzle, plot_portrait, plot_spectra, plot_trace, trace_span};
use clap::Args;
use std::path::PathBuf;

/// Arguments of `stitch analyze`.
#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// Directory holding `contact.csv`; outputs are written there.
    pub dir: PathBuf,
    /// Steady-coiling frequency Omega_c (constant).
    #[arg(long, conflicts_with = "coiling")]
    pub omega_c: Option<f64>,
    /// Coiling curve `coiling.csv` (columns `h,omega` and optionally `radius,a1,direction`), interpolated
    /// at each window's mean H.
    #[arg(long)]
    pub coiling: Option<PathBuf>,
    /// Samples per window.
    #[arg(long, default_value_t = 2000)]
    pub window: usize,
    /// Samples between window starts.
    #[arg(long, default_value_t = 500)]
    pub hop: usize,
    /// Peak threshold relative to the window's largest bin amplitude.
    #[arg(long, default_value_t = 0.04)]
    pub peak_threshold: f64,
    /// Maximum number of peaks per axis.
    #[arg(long, default_value_t = 8)]
    pub max_peaks: usize,
    /// Catenary when the standard deviations of x and y are below this.
    #[arg(long, default_value_t = 1e-3)]
    pub rest_amplitude: f64,
    /// ... or when that of y is and that of x is below this (a dragged catenary's
    /// ripple along the belt).
    #[arg(long, default_value_t = 5e-3)]
    pub planar_rest_amplitude: f64,
    /// Skip the PNG plots.
    #[arg(long)]
    pub no_plots: bool,
}

impl AnalyzeArgs {
    /// The defaults of the command line for `dir`, with an optional coiling curve.
    pub fn for_dir(dir: PathBuf, coiling: Option<PathBuf>) -> Self {
        AnalyzeArgs {
            dir,
            omega_c: None,
            coiling,
            window: 2000,
            hop: 500,
            peak_threshold: 0.04,
            max_peaks: 8,
            rest_amplitude: 1e-3,
            planar_rest_amplitude: 5e-3,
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
        ..AnalysisParams::default()
    };
    params.validate()?;
    let (oc, info) = omega_c_source(a.omega_c, a.coiling.as_deref())?;
    let csv = a.dir.join("contact.csv");
    let rec = ContactRecord::read_csv(&csv)?;
    let (analysis, spectra) = analyze(&rec, &params, &oc, info, &csv.display().to_string())?;
    write_json(&a.dir.join("analysis.json"), &analysis)?;
    write_spectra_csv(&a.dir.join("spectra.csv"), &analysis, &spectra)?;
    if !a.no_plots {
        let n = rec.len();
        plot_nozzle(
            &a.dir.join("nozzle.png"),
            &rec,
            n.saturating_sub(params.window)..n,
            "contact point in the nozzle frame (last window)",
        )?;
        plot_trace(
            &a.dir.join("trace.png"),
            &rec,
            trace_span(&rec, params.window),
            "trace on the belt (end of the record)",
        )?;
        plot_spectra(&a.dir.join("spectra.png"), &analysis, &spectra, &oc)?;
        if let Some(control) = varying_control(&analysis) {
            plot_portrait(&a.dir.join("portrait.png"), &analysis, control, &oc)?;
        }
    }
    let counts: Vec<String> = analysis
        .label_counts
        .iter()
        .map(|(l, c)| format!("{l}: {c}"))
        .collect();
    println!(
        "{}: {} ({} windows; {})",
        csv.display(),
        analysis.label,
        analysis.windows.len(),
        counts.join(", ")
    );
    Ok(())
}
