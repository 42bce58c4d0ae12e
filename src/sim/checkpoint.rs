//! Checkpoints: the whole [`Simulation`] as JSON. `serde_json` writes every `f64`
//! with its shortest round-tripping representation, so a run resumed from a
//! checkpoint continues bit for bit. Files are written to a temporary name and
//! renamed, so an interrupted write never leaves a broken checkpoint.

use super::Simulation;
use crate::error::{Result, StitchError};
use std::path::Path;

/// Write `sim` to `path` atomically.
pub fn save(sim: &Simulation, path: &Path) -> Result<()> {
    let text = serde_json::to_string(sim)
        .map_err(|e| StitchError::parse(path.display().to_string(), e.to_string()))?;
    let tmp = path.with_extension("json.tmp");
    std::fs::write(&tmp, text).map_err(|e| StitchError::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| StitchError::io(path, e))
}

/// Read a checkpoint written by [`save`].
pub fn load(path: &Path) -> Result<Simulation> {
    let text = std::fs::read_to_string(path).map_err(|e| StitchError::io(path, e))?;
    let mut sim: Simulation = serde_json::from_str(&text).map_err(|e| {
        StitchError::parse(
            path.display().to_string(),
            format!("not a stitch checkpoint: {e}"),
        )
    })?;
    sim.thread.ensure_ids();
    Ok(sim)
}
