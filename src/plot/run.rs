//! The pictures of a scenario run (`stitch run`, `stitch.run` in Python): the thread
//! at the end, the contact point in the nozzle frame, the trace on the belt.

use super::analysis::{plot_trace, trace_span};
use super::thread::{thread_view, trajectory};
use crate::drive::runner::RunResult;
use crate::error::Result;
use std::path::Path;

/// Samples of the record drawn in `contact.png` and `trace.png` (the last ones).
pub const RECENT_SAMPLES: usize = 3000;

/// Draw `out/thread.png` (the final thread), and when the record has more than two
/// samples `out/contact.png` (its last [`RECENT_SAMPLES`] in the nozzle frame) and
/// `out/trace.png` (the trace they lay on the belt).
pub fn run_pictures(out: &Path, res: &RunResult) -> Result<()> {
    let rec = &res.record;
    let n = rec.len();
    thread_view(
        &out.join("thread.png"),
        &res.sim.thread,
        &format!(
            "thread at t = {:.1} (H\u{302} = {:.3}, V\u{302} = {:.3})",
            res.sim.time,
            res.sim.height(),
            res.sim.belt.speed
        ),
    )?;
    if n > 2 {
        let k = n.saturating_sub(RECENT_SAMPLES);
        trajectory(
            &out.join("contact.png"),
            &rec.x[k..],
            &rec.y[k..],
            "contact point in the nozzle frame (last 3000 samples)",
            "x (along the belt's motion)",
            "y",
        )?;
        plot_trace(
            &out.join("trace.png"),
            rec,
            trace_span(rec, RECENT_SAMPLES),
            "trace on the belt",
        )?;
    }
    Ok(())
}
