//! `stitch line-ab`: the paper's line AB ([`stitch::experiments::line_ab`]): settle,
//! ramp, then `stitch analyze` on the ramp's record.

use super::analyze::{self, AnalyzeArgs};
use super::progress::Bar;
use super::run::write_outputs;
use clap::Args;
use std::path::PathBuf;
use stitch::drive::Progress;
use stitch::drive::runner::{self, RunOptions};
use stitch::experiments::line_ab::{BELT_SPEED, H_A, H_B, LineAb};
use stitch::io::ensure_dir;
use stitch::scenario::Scenario;
use stitch::sim::Preset;

/// Run the AB traversal and its analysis.
#[derive(Debug, Args)]
pub struct LineAbArgs {
    /// Output directory (`settle/` and `ramp/` inside).
    #[arg(long)]
    pub out: PathBuf,
    /// Pi1 (viscous-gravity group; the paper's diagrams quote 670).
    #[arg(long, default_value_t = LineAb::default().pi1)]
    pub pi1: f64,
    /// Pi3 (surface tension group).
    #[arg(long, default_value_t = LineAb::default().pi3)]
    pub pi3: f64,
    /// Coiling curve (`coiling.csv` of `stitch coil`) giving Omega_c(H) to the analysis.
    #[arg(long)]
    pub coiling: Option<PathBuf>,
    /// Seeded nozzle jitter amplitude (keeps the planar catenary from sticking).
    #[arg(long, default_value_t = LineAb::default().jitter)]
    pub jitter: f64,
    /// Scenario file whose [numerics] both phases use (the defaults without it;
    /// the jitter is --jitter's).
    #[arg(long)]
    pub numerics: Option<PathBuf>,
    /// Numerics preset (`default` or `paper`); with --numerics, in place of the
    /// preset the file names, its [numerics] fields still overriding it.
    #[arg(long)]
    pub preset: Option<Preset>,
    /// With --pi3 > 0: settle without surface tension and switch it on between
    /// t = 500 and 800 (the deferred start) instead of starting vertical with it.
    #[arg(long)]
    pub defer_gamma: bool,
    /// Hide the progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Run `sc` into `dir` with a progress bar and write its outputs; a failed step is an
/// error naming `phase`.
fn phase(sc: &Scenario, dir: &std::path::Path, phase: &str, bar: &Bar) -> anyhow::Result<u64> {
    let res = runner::run_with(
        sc.build()?,
        sc,
        RunOptions {
            out: Some(dir),
            progress: Progress::Own(bar),
            ..Default::default()
        },
    )?;
    write_outputs(sc, "line-ab", dir, &res)?;
    if let Some(f) = &res.stats.failure {
        anyhow::bail!("{phase}: {f}");
    }
    if phase == "ramp" {
        println!(
            "  {} steps in {:.1} s ({:.0} steps/s)",
            res.stats.steps,
            res.stats.wall_seconds,
            res.stats.steps as f64 / res.stats.wall_seconds
        );
    }
    Ok(res.stats.steps)
}

pub fn run(a: &LineAbArgs) -> anyhow::Result<()> {
    let numerics = match (&a.numerics, a.preset) {
        (Some(f), p) => Some(Scenario::from_file_with_preset(f, p)?.numerics),
        (None, Some(p)) => Some(p.numerics()),
        (None, None) => None,
    };
    let ab = LineAb {
        pi1: a.pi1,
        pi3: a.pi3,
        jitter: a.jitter,
        numerics,
        defer_gamma: a.defer_gamma,
    };
    let settle = ab.settle_scenario()?;
    let sdir = a.out.join("settle");
    let rdir = a.out.join("ramp");
    ensure_dir(&sdir)?;
    ensure_dir(&rdir)?;
    let bar = Bar::steps(a.quiet);
    println!("line AB 1/3: settling at H^ = {H_A}, V^ = {BELT_SPEED}");
    phase(&settle, &sdir, "settling", &bar)?;
    let ramp = ab.ramp_scenario(&settle, sdir.join("checkpoint.json"));
    println!(
        "line AB 2/3: H^ from {H_A} to {H_B} in {:.0} steps",
        ramp.setup.duration / ramp.numerics.h
    );
    phase(&ramp, &rdir, "ramp", &bar)?;
    println!("line AB 3/3: analysis");
    analyze::run(AnalyzeArgs::for_dir(rdir, a.coiling.clone()))
}
