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
    sim.numerics.upgrade();
    Ok(sim)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_checkpoint_written_before_0_3_loads_with_its_numerics_and_fresh_identities() {
        let mut sim = crate::sim::tests::sim();
        for _ in 0..20 {
            sim.step().unwrap();
        }
        let dir = std::env::temp_dir().join(format!("stitch-cp-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("old.json");
        // The 0.2 form: nominal lengths in `numerics.refine`, no vertex identities.
        let mut v = serde_json::to_value(&sim).unwrap();
        let n = v["numerics"].as_object_mut().unwrap();
        let refine = serde_json::json!({
            "l_far": n.remove("l_far").unwrap(),
            "l_near": n.remove("l_near").unwrap(),
            "decay": n.remove("decay").unwrap(),
            "min_volume": n.remove("min_volume").unwrap(),
        });
        for k in ["emission_length", "top_fraction", "twist", "capillary"] {
            n.remove(k);
        }
        n.insert("refine".into(), refine);
        let t = v["thread"].as_object_mut().unwrap();
        t.remove("id");
        t.remove("next_id");
        std::fs::write(&path, v.to_string()).unwrap();
        let back = load(&path).unwrap();
        assert_eq!(
            back.numerics.refine_profile(),
            sim.numerics.refine_profile()
        );
        assert!(back.numerics.refine.is_none());
        assert_eq!(back.thread.pos, sim.thread.pos);
        let nv = back.thread.n_vertices() as u64;
        assert_eq!(back.thread.id, (0..nv).collect::<Vec<_>>());
        std::fs::remove_dir_all(&dir).ok();
    }
}
