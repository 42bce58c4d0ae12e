//! `stitch kinematic`: synthesise a contact record from a kinematic preset
//! ([`stitch::analysis::kinematic::Synthesis`]) and draw it.

use clap::Args;
use std::path::PathBuf;
use stitch::analysis::kinematic::Synthesis;
use stitch::error::StitchError;
use stitch::plot::analysis::{plot_nozzle, plot_trace, trace_span};

/// Arguments of `stitch kinematic`.
#[derive(Debug, Args)]
pub struct KinematicArgs {
    /// Preset name: translated_coiling, meanders, alternating_loops, double_coiling,
    /// double_meanders, stretched_coiling, w_pattern, side_kicks, catenary.
    #[arg(long)]
    pub pattern: String,
    /// Steady-coiling frequency Omega_c (the presets' frequencies are multiples of it).
    #[arg(long, default_value_t = 1.0)]
    pub omega_c: f64,
    /// Belt speed V (default: the paper's table value, rescaled to Omega_c).
    #[arg(long, allow_hyphen_values = true)]
    pub belt_speed: Option<f64>,
    /// Output directory (created if needed).
    #[arg(long)]
    pub out: PathBuf,
    /// Duration of the record (default: 6000 time steps).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Sampling step (default 0.141/Omega_c: a 2000-sample window spans 15 periods of
    /// Omega_c/3).
    #[arg(long)]
    pub dt: Option<f64>,
    /// Fall height written in the `h` column.
    #[arg(long, default_value_t = 1.0)]
    pub height: f64,
    /// Standard deviation of Gaussian noise added to x and y.
    #[arg(long, default_value_t = 0.0)]
    pub noise: f64,
    /// Seed of the noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// Run `stitch kinematic`.
pub fn run(a: KinematicArgs) -> anyhow::Result<()> {
    let (rec, p, v, dt) = Synthesis {
        pattern: a.pattern,
        omega_c: a.omega_c,
        belt_speed: a.belt_speed,
        dt: a.dt,
        duration: a.duration,
        height: a.height,
        noise: a.noise,
        seed: a.seed,
    }
    .record()?;
    let (n, omega_c) = (rec.len(), a.omega_c);
    std::fs::create_dir_all(&a.out).map_err(|e| StitchError::io(&a.out, e))?;
    let csv = a.out.join("contact.csv");
    rec.write_csv(&csv)?;
    let last = n.saturating_sub(2000)..n;
    let title = format!(
        "{}: nozzle frame (\u{3A9}\u{302}_{{c}} = {omega_c}, V\u{302} = {v:.3})",
        p.name
    );
    plot_nozzle(&a.out.join("nozzle.png"), &rec, last, &title)?;
    let title = format!("{}: trace on the belt (V\u{302} = {v:.3})", p.name);
    plot_trace(
        &a.out.join("trace.png"),
        &rec,
        trace_span(&rec, 2000),
        &title,
    )?;
    println!(
        "wrote {} ({n} samples, dt = {dt:.6}, V = {v:.4}), nozzle.png, trace.png",
        csv.display()
    );
    Ok(())
}
