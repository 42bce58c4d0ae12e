//! `stitch sweep CONFIG.toml --out DIR [--shard K/N] [--jobs J]` and
//! `stitch merge DIR... --out DIR`.

use super::progress::Bar;
use clap::Args;
use std::path::{Path, PathBuf};
use stitch::analysis::Analysis;
use stitch::analysis::coiling::OmegaC;
use stitch::analysis::report::format_counts;
use stitch::sim::Preset;
use stitch::sweep::{
    self, Job, JobResult, Shard, SweepConfig, SweepObserver, SweepOptions, SweepSummary,
};

/// What the command line does as jobs end: draw the job's frequency portrait, print a
/// line about it.
struct Observer<'a>(&'a Bar);

impl SweepObserver for Observer<'_> {
    fn job_analysed(
        &self,
        dir: &Path,
        job: &Job,
        analysis: &Analysis,
        omega_c: &OmegaC,
    ) -> stitch::error::Result<()> {
        stitch::plot::analysis::plot_portrait(
            &dir.join("portrait.png"),
            analysis,
            job.control(),
            omega_c,
        )
    }
    fn job_done(&self, result: &JobResult) {
        self.0.println(&sweep::describe(result));
    }
}

/// Run (or continue) the sweep `cfg` in `out` with a progress bar (unless `quiet`),
/// each job's portrait and a line per job.
pub fn run_sweep(
    cfg: &SweepConfig,
    out: &Path,
    shard: Option<Shard>,
    jobs: usize,
    quiet: bool,
    step_budget: Option<u64>,
) -> stitch::error::Result<SweepSummary> {
    let bar = Bar::new(
        "{bar:40} {percent}% of {len} steps  eta {eta}  {msg}",
        quiet,
    );
    sweep::run_sweep(
        cfg,
        out,
        &SweepOptions {
            shard,
            jobs,
            progress: Some(&bar),
            observer: Some(&Observer(&bar)),
            step_budget,
        },
    )
}

/// Run (or continue) a sweep.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Sweep file (TOML; see `sweeps/` and docs/guide/sweeps.md).
    pub config: PathBuf,
    /// Output directory (re-running with the same directory resumes).
    #[arg(long)]
    pub out: PathBuf,
    /// Run only the K-th of N shards (1-based), e.g. `--shard 2/8`.
    #[arg(long)]
    pub shard: Option<String>,
    /// Jobs run at once (default: all cores).
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Numerics preset (`default` or `paper`) in place of the one the sweep file's
    /// `[base.numerics]` names; the fields that table writes still override it.
    #[arg(long)]
    pub preset: Option<Preset>,
    /// Override the seeded nozzle jitter of the sweep file (`base.numerics.jitter`);
    /// recorded in the outputs' config.
    #[arg(long)]
    pub jitter: Option<f64>,
    /// Classify the recorded jobs of `--out` again, without running a step (the sweep
    /// file and options must be those it was run with; unfinished jobs are left as
    /// they are).
    #[arg(long)]
    pub reclassify: bool,
    /// Hide the progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Stop every job after this many steps, as an interruption would (testing).
    #[arg(long, hide = true)]
    pub step_budget: Option<u64>,
}

/// Combine sweep or shard directories.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Sweep or shard directories (each with `summary.json`).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(a: &SweepArgs) -> anyhow::Result<()> {
    let mut cfg = SweepConfig::from_file_with_preset(&a.config, a.preset)?;
    if let Some(j) = a.jitter {
        cfg.base.numerics.jitter = j;
        cfg.validate()?;
    }
    let shard = a.shard.as_deref().map(Shard::parse).transpose()?;
    let n_jobs = cfg.jobs().len();
    let mine = cfg.jobs_of(shard).len();
    println!(
        "sweep `{}`: {mine} of {n_jobs} jobs{} -> {}",
        cfg.name,
        shard.map_or(String::new(), |s| format!(" (shard {}/{})", s.k, s.n)),
        a.out.display()
    );
    if a.reclassify {
        reclassify(&cfg, &a.out, shard, a.jobs)?;
        return Ok(());
    }
    let s = run_sweep(&cfg, &a.out, shard, a.jobs, a.quiet, a.step_budget)?;
    println!(
        "sweep: {} jobs finished, {} not finished, {} ramp steps in {:.1} s; windows: {}",
        s.jobs.len(),
        s.missing.len(),
        s.steps,
        s.wall_seconds,
        format_counts(&s.label_counts, " ")
    );
    println!(
        "  job CPU time {:.1} s; longest first on {} free cores: {:.1} s{}",
        s.cpu_seconds,
        s.threads,
        s.scheduled_seconds,
        s.load_average.map_or(String::new(), |l| format!(
            "; load average {:.2} {:.2} {:.2}",
            l[0], l[1], l[2]
        ))
    );
    let failed: Vec<usize> = s
        .jobs
        .iter()
        .filter(|e| e.result.status == sweep::Status::Failed)
        .map(|e| e.result.job.index)
        .collect();
    if !failed.is_empty() {
        println!(
            "  jobs {failed:?} failed (their records up to the failure are analysed; see summary.json)"
        );
    }
    if !s.missing.is_empty() {
        println!(
            "  run the same command again to continue jobs {:?}",
            s.missing
        );
    }
    Ok(())
}

/// Classify the recorded jobs of the sweep `cfg` in `out` again (no step is run),
/// drawing each job's portrait and printing a line per job and the label counts.
pub fn reclassify(
    cfg: &SweepConfig,
    out: &Path,
    shard: Option<Shard>,
    jobs: usize,
) -> stitch::error::Result<SweepSummary> {
    let bar = Bar::new("{msg}", true);
    let s = sweep::reclassify::reclassify(
        cfg,
        out,
        &SweepOptions {
            shard,
            jobs,
            progress: None,
            observer: Some(&Observer(&bar)),
            step_budget: None,
        },
    )?;
    println!(
        "reclassify: {} jobs classified again in {:.1} s (no step run), {} not finished; windows: {}",
        s.jobs.len(),
        s.reclassified.as_ref().map_or(0.0, |r| r.wall_seconds),
        s.missing.len(),
        format_counts(&s.label_counts, " ")
    );
    Ok(s)
}

pub fn merge(a: &MergeArgs) -> anyhow::Result<()> {
    let s = sweep::merge(&a.dirs, &a.out)?;
    println!(
        "merge: {} of {} jobs -> {}{}",
        s.jobs.len(),
        s.total_jobs,
        a.out.join("patterns.csv").display(),
        if s.missing.is_empty() {
            String::new()
        } else {
            format!(" (missing jobs {:?})", s.missing)
        }
    );
    Ok(())
}
