//! `stitch bench`: whole-step timing of a benchmark scene
//! ([`stitch::experiments::falling::bench`]), one JSON line with the machine it ran
//! on and the vertex count over the timed steps.

use clap::{Args, ValueEnum};
use stitch::error::StitchError;
use stitch::experiments::falling::{BenchScene, bench};

/// Which scene to time.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Scene {
    /// Steady coiling at H^ = 0.86, settled for 1000 time units, stepped on (the
    /// production step; N fluctuates about ~255).
    Coil,
    /// A thread of `--vertices` vertices hanging from the nozzle, every step taken
    /// from the same state (N constant), with time step `--h`.
    Hanging,
}

/// Time K steps of a benchmark scene; print one JSON line.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// The scene.
    #[arg(long, value_enum, default_value_t = Scene::Coil)]
    pub scene: Scene,
    /// Number of vertices (`--scene hanging` only; default 200).
    #[arg(long)]
    pub vertices: Option<usize>,
    /// Number of timed steps.
    #[arg(long, default_value_t = 2000)]
    pub steps: usize,
    /// Time step (`--scene hanging` only; default 0.01).
    #[arg(long)]
    pub h: Option<f64>,
}

pub fn run(a: &BenchArgs) -> anyhow::Result<()> {
    let scene = match a.scene {
        Scene::Hanging => BenchScene::Hanging {
            vertices: a.vertices.unwrap_or(200),
            h: a.h.unwrap_or(0.01),
        },
        Scene::Coil => {
            for (given, field) in [(a.vertices.is_some(), "vertices"), (a.h.is_some(), "h")] {
                if given {
                    return Err(StitchError::invalid(
                        field,
                        "applies to --scene hanging only (the coil has its own)",
                    )
                    .into());
                }
            }
            BenchScene::Coil
        }
    };
    let line = bench(scene, a.steps)?;
    println!("{}", serde_json::to_string(&line)?);
    Ok(())
}
