//! `stitch view DIR`: write `DIR/viewer.html`, the interactive 3D page of a run or a
//! sweep job (see [`stitch::view`]).

use clap::Args;
use std::path::PathBuf;
use stitch::view::{ViewOptions, write_viewer};

/// Arguments of `stitch view`.
#[derive(Debug, Args)]
pub struct ViewArgs {
    /// Output directory of `stitch run`, or one job directory of a sweep
    /// (`SWEEP/jobs/job-NNN-...`).
    pub dir: PathBuf,
    /// Write the page here instead of DIR/viewer.html.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Most thread snapshots embedded (longer series are thinned evenly).
    #[arg(long, default_value_t = ViewOptions::default().max_frames)]
    pub max_frames: usize,
    /// Most contact-point samples embedded (longer records keep every k-th).
    #[arg(long, default_value_t = ViewOptions::default().max_samples)]
    pub max_samples: usize,
    /// Field the thread is coloured by when the page opens (radius, speed, spin,
    /// dissipation_total, dissipation_stretch, dissipation_bend, dissipation_twist).
    #[arg(long, default_value_t = ViewOptions::default().field)]
    pub field: String,
}

pub fn run(a: &ViewArgs) -> anyhow::Result<()> {
    let opts = ViewOptions {
        max_frames: a.max_frames,
        max_samples: a.max_samples,
        field: a.field.clone(),
    };
    let r = write_viewer(&a.dir, a.out.as_deref(), &opts)?;
    for n in &r.notes {
        println!("note: {n}");
    }
    println!(
        "view: {} ({}, {} frames, {} contact samples, {:.1} MB) -> {}",
        a.dir.display(),
        r.kind.label(),
        r.frames,
        r.samples,
        r.bytes as f64 / 1e6,
        r.path.display()
    );
    Ok(())
}
