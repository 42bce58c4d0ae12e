//! `stitch draw`: the exactly solvable drawn thread.

use clap::Args;
use plotters::style::{BLUE, RED};
use std::path::PathBuf;
use stitch::experiments::drawn::{self, DrawnConfig};
use stitch::plot::lines::{Series, xy_plot};

/// Run the drawn-thread validation: nozzle emitting at U0, take-up plane at depth H.
#[derive(Debug, Args)]
pub struct DrawArgs {
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Target number of vertices in the steady thread.
    #[arg(long, default_value_t = 100)]
    pub vertices: usize,
    /// Depth of the take-up plane in units of L = sqrt(6 nu U0 / g).
    #[arg(long, default_value_t = 2.0)]
    pub height: f64,
    /// Duration, in transit times.
    #[arg(long, default_value_t = 6.0)]
    pub transits: f64,
}

pub fn run(a: &DrawArgs) -> anyhow::Result<()> {
    let cfg = DrawnConfig {
        vertices: a.vertices,
        height_over_l: a.height,
        transits: a.transits,
        ..DrawnConfig::default()
    };
    let t0 = std::time::Instant::now();
    let r = drawn::run_to_dir(&cfg, &a.out)?;
    let wall = t0.elapsed().as_secs_f64();
    xy_plot(
        &a.out.join("profile.png"),
        &format!(
            "Drawn thread, N = {}: largest relative error {:.2e}",
            r.vertices, r.max_rel_error
        ),
        "depth below the nozzle z",
        "axial speed U",
        &[
            Series {
                label: "exact U = U_{0} (1 + z/L)^{2}",
                x: &r.z,
                y: &r.u_exact,
                color: BLUE,
                points: false,
            },
            Series {
                label: "simulated",
                x: &r.z,
                y: &r.u_sim,
                color: RED,
                points: true,
            },
        ],
    )?;
    println!(
        "draw: {} vertices, {} steps, max relative error {:.3e} (mean {:.3e}) in {:.2} s -> {}",
        r.vertices,
        r.steps,
        r.max_rel_error,
        r.mean_max_rel_error,
        wall,
        a.out.display()
    );
    Ok(())
}
