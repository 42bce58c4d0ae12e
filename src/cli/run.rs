//! `stitch run CONFIG.toml --out DIR`: one scenario with all its outputs.

use super::progress::Bar;
use clap::Args;
use std::path::{Path, PathBuf};
use stitch::drive::Progress;
use stitch::drive::runner::{self, RunOptions};
use stitch::io::ensure_dir;
use stitch::plot::run::run_pictures;
use stitch::scenario::Scenario;

/// Run a scenario file.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (TOML).
    pub config: PathBuf,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Hide the progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Write the records of a finished (or failed) run into `out` and draw its pictures
/// (`thread.png`, `contact.png`, `trace.png`), both through the library.
pub fn write_outputs(
    sc: &Scenario,
    command: &str,
    out: &Path,
    res: &runner::RunResult,
) -> anyhow::Result<()> {
    runner::write_outputs(sc, command, out, res)?;
    run_pictures(out, res)?;
    Ok(())
}

pub fn run(a: &RunArgs) -> anyhow::Result<()> {
    let sc = Scenario::from_file(&a.config)?;
    ensure_dir(&a.out)?;
    std::fs::write(a.out.join("config.toml"), toml::to_string(&sc)?)?;
    let bar = Bar::steps(a.quiet);
    let res = runner::run_with(
        sc.build()?,
        &sc,
        RunOptions {
            out: Some(&a.out),
            progress: Progress::Own(&bar),
            ..Default::default()
        },
    )?;
    write_outputs(&sc, "run", &a.out, &res)?;
    if let Some(f) = &res.stats.failure {
        anyhow::bail!(
            "{f} (outputs so far and the last good checkpoint are in {})",
            a.out.display()
        );
    }
    println!(
        "run: t = {:.1}, {} steps in {:.2} s ({:.1} us/step, mean {:.0} vertices) -> {}",
        res.sim.time,
        res.stats.steps,
        res.stats.wall_seconds,
        res.stats.us_per_step,
        res.stats.mean_vertices,
        a.out.display()
    );
    Ok(())
}
