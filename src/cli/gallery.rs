//! `stitch gallery --out DIR [--cases FILE] [--only LABEL,..] [--jobs J]
//! [--time-scale S]`: one short run per pattern with its pictures, animation, spectra
//! and 3D page, and `DIR/index.html` (see [`stitch::gallery`]).

use super::progress::Bar;
use clap::Args;
use std::path::PathBuf;
use stitch::analysis::report::format_counts;
use stitch::gallery::{CaseResult, GalleryConfig, GalleryOptions, run_gallery};

/// Arguments of `stitch gallery`.
#[derive(Debug, Args)]
pub struct GalleryArgs {
    /// Output directory (re-running with the same directory resumes; finished cases
    /// are not run again).
    #[arg(long)]
    pub out: PathBuf,
    /// Gallery file (TOML; default: the shipped `scenarios/gallery.toml`, built in).
    #[arg(long)]
    pub cases: Option<PathBuf>,
    /// Run only the cases of these labels (comma-separated, e.g. `meanders,w_pattern`);
    /// the index shows every finished case.
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    /// Cases run at once (default: all cores).
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Multiply every duration (settle, approach, hold, film) by S: a quick look
    /// (recorded in the outputs' config). A case whose label does not match is then a
    /// note, not an error.
    #[arg(long)]
    pub time_scale: Option<f64>,
    /// Hide the progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Stop every case after this many steps, as an interruption would (testing).
    #[arg(long, hide = true)]
    pub step_budget: Option<u64>,
}

fn describe(c: &CaseResult) -> String {
    let verdict = match (&c.failure, c.matches) {
        (Some(f), _) => format!("FAILED ({f})"),
        (None, true) => "as expected".into(),
        (None, false) => format!("MISMATCH: expected {}", c.case.label),
    };
    format!(
        "{}: {} ({:.0}% of windows: {}), {verdict}; H^ = {}, V^ = {}; {} steps in {:.1} s, \
         pictures {:.1} s{}",
        c.dir,
        c.label,
        100.0 * c.label_fraction,
        format_counts(&c.label_counts, " "),
        c.case.height,
        c.case.belt_speed,
        c.steps,
        c.wall_seconds,
        c.picture_seconds,
        c.cpu_seconds
            .map_or_else(String::new, |s| format!(" (CPU {s:.1} s)"))
    )
}

pub fn run(a: &GalleryArgs) -> anyhow::Result<()> {
    let mut cfg = match &a.cases {
        Some(f) => GalleryConfig::from_file(f)?,
        None => GalleryConfig::shipped()?,
    };
    let mut only = Vec::new();
    for l in &a.only {
        match cfg.cases.iter().find(|c| c.label.name() == l) {
            Some(c) => only.push(c.label),
            None => {
                let names: Vec<&str> = cfg.cases.iter().map(|c| c.label.name()).collect();
                anyhow::bail!(
                    "invalid value for `--only`: no case is labelled `{l}` (cases: {})",
                    names.join(", ")
                );
            }
        }
    }
    if let Some(s) = a.time_scale {
        if !(s.is_finite() && s > 0.0) {
            anyhow::bail!("invalid value for `--time-scale`: {s} must be positive");
        }
        cfg.cases = cfg.cases.iter().map(|c| c.scaled(s)).collect();
        cfg.validate()?;
    }
    let bar = Bar::new(
        "{bar:40} {percent}% of {len} steps  eta {eta}  {msg}",
        a.quiet,
    );
    let print = |c: &CaseResult| bar.println(&describe(c));
    let t0 = std::time::Instant::now();
    let s = run_gallery(
        &cfg,
        &a.out,
        &GalleryOptions {
            jobs: a.jobs,
            progress: Some(&bar),
            on_case: Some(&print),
            step_budget: a.step_budget,
            only: (!only.is_empty()).then_some(only.as_slice()),
        },
    )?;
    let index = a.out.join("index.html");
    let load = s
        .load_average
        .map_or_else(String::new, |l| format!(", load average {l:.1}"));
    if s.missing.is_empty() {
        println!(
            "gallery: {} cases in {:.1} s ({} threads{load}) -> {}",
            s.cases.len(),
            t0.elapsed().as_secs_f64(),
            s.jobs,
            index.display()
        );
    } else {
        println!(
            "gallery: {} of {} cases finished in {:.1} s ({} threads{load}; run again, without \
             --only, to finish) -> {}",
            s.cases.len(),
            cfg.cases.len(),
            t0.elapsed().as_secs_f64(),
            s.jobs,
            index.display()
        );
    }
    let bad = s.mismatches();
    if !bad.is_empty() && a.time_scale.is_some() {
        println!(
            "note: {} case(s) not classified as their label with --time-scale (see {})",
            bad.len(),
            index.display()
        );
    } else if !bad.is_empty() {
        let names: Vec<String> = bad
            .iter()
            .map(|c| format!("{} (found {})", c.dir, c.label))
            .collect();
        anyhow::bail!(
            "{} case(s) not classified as their label: {} (see {})",
            bad.len(),
            names.join(", "),
            index.display()
        );
    }
    Ok(())
}
