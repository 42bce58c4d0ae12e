//! The files of an analysis: `stitch analyze DIR` ([`analyze_dir`]) reads
//! `DIR/contact.csv` and writes `DIR/analysis.json` ([`write_json`]) and
//! `DIR/spectra.csv` ([`write_spectra_csv`]).

use super::{Analysis, AnalysisParams, Spectra, analyze, omega_c_source};
use crate::analysis::coiling::OmegaC;
use crate::analysis::record::ContactRecord;
use crate::error::{Result, StitchError};
use std::io::{BufWriter, Write};
use std::path::Path;

/// What [`analyze_dir`] read, computed and wrote.
#[derive(Debug, Clone)]
pub struct DirAnalysis {
    /// The record analysed, `DIR/contact.csv`.
    pub record: ContactRecord,
    /// Its analysis (written to `DIR/analysis.json`).
    pub analysis: Analysis,
    /// Its spectra (written to `DIR/spectra.csv`).
    pub spectra: Spectra,
    /// The `Omega^_c` the windows were matched with.
    pub omega_c: OmegaC,
}

/// `stitch analyze DIR`: analyse `dir/contact.csv` with `params` and `Omega^_c` from
/// a constant or a coiling curve ([`omega_c_source`]), and write `dir/analysis.json`
/// and `dir/spectra.csv`.
pub fn analyze_dir(
    dir: &Path,
    params: &AnalysisParams,
    omega_c: Option<f64>,
    coiling: Option<&Path>,
) -> Result<DirAnalysis> {
    params.validate()?;
    let mut params = *params;
    if params.emission_omega.is_none() {
        params.emission_omega = run_emission_omega(dir);
    }
    let params = &params;
    let (oc, info) = omega_c_source(omega_c, coiling)?;
    let csv = dir.join("contact.csv");
    let record = ContactRecord::read_csv(&csv)?;
    let (analysis, spectra) = analyze(&record, params, &oc, info, &csv.display().to_string())?;
    write_json(&dir.join("analysis.json"), &analysis)?;
    write_spectra_csv(&dir.join("spectra.csv"), &analysis, &spectra)?;
    Ok(DirAnalysis {
        record,
        analysis,
        spectra,
        omega_c: oc,
    })
}

/// The emission frequency of the run that wrote `dir/summary.json` (`stitch run`,
/// `line-ab`, `coil`, a gallery phase): `2 pi * stats.emissions / (stats.steps *
/// config.numerics.h)`, or `None` when there is no such summary.
pub fn run_emission_omega(dir: &Path) -> Option<f64> {
    let text = std::fs::read_to_string(dir.join("summary.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    let stats = v.get("stats")?;
    let steps = stats.get("steps")?.as_f64()?;
    let h = v.get("config")?.get("numerics")?.get("h")?.as_f64()?;
    crate::analysis::emission::emission_omega(stats.get("emissions")?.as_u64()?, steps * h)
}

/// Write `spectra.csv`: one row per window and bin, columns
/// `window,t_start,t_end,h,v,omega,omega_over_omega_c,amp_x,amp_y`
/// (`omega_over_omega_c` empty when `Omega^_c` is unknown).
pub fn write_spectra_csv(path: &Path, analysis: &Analysis, spectra: &Spectra) -> Result<()> {
    let f = std::fs::File::create(path).map_err(|e| StitchError::io(path, e))?;
    let mut w = BufWriter::new(f);
    let io = |e| StitchError::io(path, e);
    writeln!(
        w,
        "window,t_start,t_end,h,v,omega,omega_over_omega_c,amp_x,amp_y"
    )
    .map_err(io)?;
    for (win, (ax, ay)) in analysis.windows.iter().zip(&spectra.windows) {
        for (k, (a, b)) in ax.iter().zip(ay).enumerate() {
            let om = k as f64 * spectra.d_omega;
            let f = crate::io::fmt_float;
            let ratio = win.omega_c.map_or(String::new(), |c| f(om / c));
            writeln!(
                w,
                "{},{},{},{},{},{},{},{:e},{:e}",
                win.index,
                f(win.t_start),
                f(win.t_end),
                f(win.h),
                f(win.v),
                f(om),
                ratio,
                a,
                b
            )
            .map_err(io)?;
        }
    }
    w.flush().map_err(io)
}

/// Write `analysis.json` (pretty-printed).
pub fn write_json(path: &Path, analysis: &Analysis) -> Result<()> {
    let s = serde_json::to_string_pretty(analysis).map_err(|e| {
        StitchError::parse(path.display().to_string(), format!("cannot serialise: {e}"))
    })?;
    std::fs::write(path, s + "\n").map_err(|e| StitchError::io(path, e))
}
