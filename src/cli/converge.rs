//! `stitch converge`: steady coiling at one height with the time step, the edge
//! lengths and the emission length halved ([`stitch::experiments::converge`]).

use clap::Args;
use std::path::PathBuf;
use stitch::experiments::converge::Convergence;

/// Convergence of steady coiling in h, edge length and emission length.
#[derive(Debug, Args)]
pub struct ConvergeArgs {
    /// Fall height H^.
    #[arg(long)]
    pub height: f64,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Simulated time per run (the coil is measured over its last third).
    #[arg(long, default_value_t = Convergence::default().duration)]
    pub duration: f64,
    /// Pi1.
    #[arg(long, default_value_t = Convergence::default().pi1)]
    pub pi1: f64,
    /// Pi2.
    #[arg(long, default_value_t = Convergence::default().pi2)]
    pub pi2: f64,
    /// Pi3.
    #[arg(long, default_value_t = Convergence::default().pi3)]
    pub pi3: f64,
}

pub fn run(a: &ConvergeArgs) -> anyhow::Result<()> {
    let study = Convergence {
        height: a.height,
        duration: a.duration,
        pi1: a.pi1,
        pi2: a.pi2,
        pi3: a.pi3,
    };
    study.run(
        &a.out,
        &mut |row| {
            println!(
                "{:<18} omega {:.4} ({:+.2}%)  R {:.4} ({:+.2}%)  scatter {:.3}  N {:.0}  merges {}  {:.1} s",
                row.case,
                row.omega,
                100.0 * row.omega_change,
                row.radius,
                100.0 * row.radius_change,
                row.radius_scatter,
                row.mean_vertices,
                row.merges,
                row.wall_seconds
            );
        },
        &mut |case, failure| println!("{case:<18} failed: {failure}"),
    )?;
    Ok(())
}
