//! `stitch coil`: steady-coiling frequency against height, ramping up and down
//! ([`stitch::experiments::coil`]), and its picture.

use super::progress::Bar;
use clap::Args;
use plotters::style::{BLUE, RED};
use std::path::PathBuf;
use stitch::drive::ramp::{Branches, FastPass};
use stitch::experiments::coil::{CoilingCurve, branch};

/// How the down ramp starts (`--branches`).
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum BranchesArg {
    /// From a pass of its own (settled at the top), beside the up ramp.
    Parallel,
    /// Continuing the up ramp (0.2's curve), one thread.
    Sequential,
}
use stitch::plot::lines::{Series, xy_plot};
use stitch::sim::Preset;

/// Ramp H^ from A up to B and back at V^ = 0, measuring the coil along the way.
#[derive(Debug, Args)]
pub struct CoilArgs {
    /// Pi3 (surface tension group).
    #[arg(long)]
    pub pi3: f64,
    /// Lowest height.
    #[arg(long)]
    pub from: f64,
    /// Highest height.
    #[arg(long)]
    pub to: f64,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Ramp rate |dH^/dt| (default: the paper's pace along line AB, 1/7850).
    #[arg(long, default_value_t = CoilingCurve::default().rate)]
    pub rate: f64,
    /// Pi1 (default: Morris 2008, 610).
    #[arg(long, default_value_t = CoilingCurve::default().pi1)]
    pub pi1: f64,
    /// Pi2 (default: Morris 2008, 0.37).
    #[arg(long, default_value_t = CoilingCurve::default().pi2)]
    pub pi2: f64,
    /// Settling time at the lowest height (at least 1000 with --defer-gamma).
    #[arg(long, default_value_t = CoilingCurve::default().settle)]
    pub settle: f64,
    /// Spacing in H^ of the measurements.
    #[arg(long, default_value_t = CoilingCurve::default().spacing)]
    pub spacing: f64,
    /// Time step (both presets': 0.1).
    #[arg(long, default_value_t = CoilingCurve::default().h)]
    pub h: f64,
    /// Numerics preset (`default` or `paper`; --h overrides its time step).
    #[arg(long, default_value_t = Preset::Default)]
    pub preset: Preset,
    /// With --pi3 > 0: settle without surface tension and switch it on between
    /// t = 500 and 800 (the deferred start) instead of starting vertical with it.
    #[arg(long)]
    pub defer_gamma: bool,
    /// How the down ramp starts: `parallel` runs it beside the up ramp from a pass of
    /// its own (up --fast-factor times faster, held --hold at the top); `sequential`
    /// continues the up ramp, as 0.2 did (the up rows are the same either way).
    #[arg(long, value_enum, default_value_t = BranchesArg::Parallel)]
    pub branches: BranchesArg,
    /// Parallel branches: rate of the down ramp's pass up over --rate.
    #[arg(long, default_value_t = FastPass::default().factor)]
    pub fast_factor: f64,
    /// Parallel branches: time the down ramp's pass holds at the top.
    #[arg(long, default_value_t = FastPass::default().hold)]
    pub hold: f64,
    /// Threads for the two branches (1: one after the other, the same results).
    #[arg(long, default_value_t = 2)]
    pub jobs: usize,
    /// Hide the progress bar.
    #[arg(long)]
    pub quiet: bool,
}

pub fn run(a: &CoilArgs) -> anyhow::Result<()> {
    let curve = CoilingCurve {
        pi1: a.pi1,
        pi2: a.pi2,
        pi3: a.pi3,
        from: a.from,
        to: a.to,
        rate: a.rate,
        settle: a.settle,
        spacing: a.spacing,
        h: a.h,
        preset: a.preset,
        defer_gamma: a.defer_gamma,
        branches: match a.branches {
            BranchesArg::Parallel => Branches::Parallel,
            BranchesArg::Sequential => Branches::Sequential,
        },
        fast_pass: FastPass {
            factor: a.fast_factor,
            hold: a.hold,
        },
        threads: a.jobs,
        ..CoilingCurve::default()
    };
    let bar = Bar::steps(a.quiet);
    let t0 = std::time::Instant::now();
    let res = curve.run(&a.out, &bar)?;
    let wall = t0.elapsed().as_secs_f64();
    let (hu, wu) = branch(&res.points, "up");
    let (hd, wd) = branch(&res.points, "down");
    xy_plot(
        &a.out.join("coiling.png"),
        &format!(
            "Steady coiling, \u{3A0}_{{1}} = {}, \u{3A0}_{{2}} = {}, \u{3A0}_{{3}} = {}",
            a.pi1, a.pi2, a.pi3
        ),
        "fall height H\u{302}",
        "coiling frequency \u{3A9}\u{302}_{c}",
        &[
            Series {
                label: "H\u{302} increasing",
                x: &hu,
                y: &wu,
                color: RED,
                points: true,
            },
            Series {
                label: "H\u{302} decreasing",
                x: &hd,
                y: &wd,
                color: BLUE,
                points: true,
            },
        ],
    )?;
    if let Some(f) = res.failure {
        anyhow::bail!("{f} (results so far are in {})", a.out.display());
    }
    println!(
        "coil: {} points, {} steps in {:.1} s -> {}",
        res.points.len(),
        res.steps,
        wall,
        a.out.display()
    );
    Ok(())
}
