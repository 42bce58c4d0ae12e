//! Pattern analysis through the library: a kinematic record (or a run's
//! `contact.csv`), its sliding-window spectra, peaks and labels.
//!
//! ```text
//! cargo run --release --example spectrum -- [PATTERN] [OMEGA_C]
//! cargo run --release --example spectrum -- path/to/contact.csv OMEGA_C
//! ```
//!
//! Defaults: the paper's kinematic alternating loops (seed Section IV) at
//! Omega_c = 1, 6000 samples with Gaussian noise of standard deviation 0.02
//! (2% of the largest amplitude). Prints the overall label, the labels of
//! the windows, and the peaks of the first window in units of Omega_c: for the
//! kinematic alternating loops x at 2/3 and y at 1/3 and 1. The same analysis as
//! files: `stitch kinematic --pattern alternating_loops --omega-c 1 --out DIR` then
//! `stitch analyze DIR --omega-c 1` (docs/guide/analysis.md).

use stitch::StitchError;
use stitch::analysis::kinematic::{Synthesis, preset_names};
use stitch::analysis::report::{OmegaCInfo, PeakOut, omega_c_source};
use stitch::analysis::{AnalysisParams, ContactRecord, analyze};

fn main() -> Result<(), StitchError> {
    let what = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "alternating_loops".into());
    let omega_c: f64 = match std::env::args().nth(2) {
        None => 1.0,
        Some(s) => s
            .parse()
            .map_err(|_| StitchError::invalid("OMEGA_C", format!("not a number: {s}")))?,
    };

    let record: ContactRecord = if what.ends_with(".csv") {
        ContactRecord::read_csv(&what)?
    } else {
        println!("kinematic patterns: {}", preset_names());
        let synthesis = Synthesis {
            pattern: what.clone(),
            omega_c,
            belt_speed: None, // the paper's table value, rescaled to Omega_c
            dt: None,         // kinematic::default_dt(Omega_c)
            duration: None,   // 6000 samples
            height: 1.0,
            noise: 0.02,
            seed: 1,
        };
        let (rec, preset, v, dt) = synthesis.record()?;
        println!(
            "{}: {} samples, dt = {dt:.4}, belt speed {v:.3}",
            preset.name,
            rec.len()
        );
        rec
    };

    // Omega_c as a constant (`--omega-c`); `omega_c_source(None, Some(path))` reads a
    // coiling curve instead (`--coiling`).
    let (oc, info): (_, OmegaCInfo) = omega_c_source(Some(omega_c), None)?;
    let params = AnalysisParams::default(); // windows of 2000 samples, hop 500
    let (analysis, _spectra) = analyze(&record, &params, &oc, info, &what)?;

    println!(
        "label: {} ({:.0}% of {} windows)",
        analysis.label.name(),
        100.0 * analysis.label_fraction,
        analysis.windows.len()
    );
    for w in &analysis.windows {
        println!(
            "  window {:2}: t = {:8.2} .. {:8.2}  {}",
            w.index,
            w.t_start,
            w.t_end,
            w.label.name()
        );
    }
    let ratios = |ps: &[PeakOut]| {
        ps.iter()
            .map(|p| format!("{:.3} (a = {:.3})", p.omega / omega_c, p.amplitude))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if let Some(w) = analysis.windows.first() {
        println!("first window, peaks of x at {} Omega_c", ratios(&w.peaks_x));
        println!("first window, peaks of y at {} Omega_c", ratios(&w.peaks_y));
    }
    Ok(())
}
