//! `stitch accuracy`: coiling against the time step with its `h -> 0` limit
//! ([`stitch::experiments::accuracy`]).

use clap::Args;
use std::path::PathBuf;
use stitch::experiments::accuracy::Accuracy;
use stitch::scenario::Scenario;

/// Coiling frequency and radius against the time step, with the h -> 0 limit.
#[derive(Debug, Args)]
pub struct AccuracyArgs {
    /// Fall height H^.
    #[arg(long)]
    pub height: f64,
    /// Belt speed V^ (0: steady coiling).
    #[arg(long, default_value_t = 0.0)]
    pub belt_speed: f64,
    /// Time steps, largest first, comma-separated (successive halvings for the
    /// extrapolation from the three smallest).
    #[arg(long, value_delimiter = ',', default_value = "0.1,0.05,0.025")]
    pub steps: Vec<f64>,
    /// Scenario file whose [numerics] every run uses (the defaults without it).
    #[arg(long)]
    pub numerics: Option<PathBuf>,
    /// Simulated time per run (the coil is measured over its last third).
    #[arg(long, default_value_t = 1500.0)]
    pub duration: f64,
    /// Pi3 (surface tension group; Pi1 = 610, Pi2 = 0.37).
    #[arg(long, default_value_t = 0.0)]
    pub pi3: f64,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(a: &AccuracyArgs) -> anyhow::Result<()> {
    let numerics = a.numerics.as_deref().map(Scenario::from_file).transpose()?;
    let study = Accuracy::new(
        a.height,
        a.belt_speed,
        a.duration,
        a.pi3,
        numerics.as_ref(),
        a.steps.clone(),
    )?;
    let (rows, ex) = study.run(&a.out, &mut |r| {
        println!(
            "h {:<8} omega {:.5}  R {:.5}  scatter {:.3}  sub/step {:.2}  rb/step {:.2}  N {:.0}  mass {:.1e}  {:.1} s",
            r.h,
            r.omega,
            r.radius,
            r.radius_scatter,
            r.substeps_per_step,
            r.rollbacks_per_step,
            r.mean_vertices,
            r.mass_defect,
            r.wall_seconds
        );
    })?;
    if let Some(e) = ex {
        println!(
            "h -> 0: omega {:.5} (observed order {:.2}; {:.5} at order {}), R {:.5} (order {:.2}; {:.5})",
            e.omega_limit,
            e.omega_order,
            e.omega_limit_nominal,
            e.nominal_order,
            e.radius_limit,
            e.radius_order,
            e.radius_limit_nominal
        );
        for r in &rows {
            println!(
                "h {:<8} omega {:+.3}%  R {:+.3}% of the limit",
                r.h,
                100.0 * r.omega_error,
                100.0 * r.radius_error
            );
        }
    }
    Ok(())
}
