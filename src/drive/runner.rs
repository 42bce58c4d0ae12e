//! Running a scenario with its observers: the contact record (every
//! `sample_every` steps), VTK snapshots, checkpoints, a progress report, and the final
//! outputs. A step that fails stops the run with a message naming the time and the
//! cause; everything recorded so far and the last good checkpoint are kept.

use super::progress::Progress;
use crate::analysis::ContactRecord;
use crate::analysis::coil::{self, CoilMeasure};
use crate::error::Result;
use crate::io::vtk::{PvdWriter, snapshot_fields};
use crate::io::{Provenance, npy, write_json};
use crate::scenario::Scenario;
use crate::sim::{Simulation, checkpoint};
use crate::units::Groups;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Counters of a run.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct RunStats {
    pub steps: u64,
    pub substeps: u64,
    pub rollbacks: u64,
    pub captures: u64,
    pub splits: u64,
    pub emissions: u64,
    pub dropped: u64,
    pub mean_vertices: f64,
    pub max_vertices: usize,
    pub wall_seconds: f64,
    pub us_per_step: f64,
    /// Fluid emitted minus fluid in the thread and on the belt (relative to emitted).
    pub mass_defect: f64,
    /// Set when a step failed: its message.
    pub failure: Option<String>,
}

/// The result of [`run`].
pub struct RunResult {
    pub sim: Simulation,
    pub record: ContactRecord,
    pub stats: RunStats,
}

/// Sample the contact point of `sim` into `rec` (nozzle frame). Returns false when
/// the thread does not reach the belt.
pub fn sample(sim: &Simulation, rec: &mut ContactRecord) -> bool {
    match sim.contact() {
        Some(c) => {
            rec.push(
                sim.time,
                c.point.x() - sim.nozzle.exit.x(),
                c.point.y() - sim.nozzle.exit.y(),
                sim.height(),
                sim.belt.speed,
            );
            true
        }
        None => false,
    }
}

/// Options of [`run_with`] beyond the scenario.
#[derive(Clone, Debug, Default)]
pub struct RunOptions<'a> {
    /// Directory for snapshots and checkpoints (none: nothing written).
    pub out: Option<&'a Path>,
    /// Where the run reports its progress (default: nowhere).
    pub progress: Progress<'a>,
    /// Run until this time instead of for `setup.duration` (resuming a phase).
    pub end_time: Option<f64>,
    /// Samples recorded before this run (a resumed phase's record so far).
    pub record: ContactRecord,
    /// Also save the record as `out/contact.csv` with every checkpoint (appending
    /// the samples since the last one, before the checkpoint, so a resumed run finds a
    /// record at least as long). `contact.csv` must then hold exactly `record`'s
    /// samples when the run starts (none: it is created).
    pub record_with_checkpoint: bool,
    /// Stop after this many steps, as an interruption would (tests of resumption).
    pub step_budget: Option<u64>,
}

/// Run `sc` for its duration, writing snapshots and checkpoints under `out` (when
/// given), without a progress report ([`run_with`] takes one). On a failed step the
/// partial result is returned with `stats.failure` set.
pub fn run(sc: &Scenario, out: Option<&Path>) -> Result<RunResult> {
    let opts = RunOptions {
        out,
        ..RunOptions::default()
    };
    run_with(sc.build()?, sc, opts)
}

/// Run `sim` under the ramps and outputs of `sc` until `opts.end_time` (default:
/// `setup.duration` from now). Samples are taken when the number of steps since the
/// record's first sample is a multiple of `output.sample_every`, so a resumed run
/// samples at the same times as an uninterrupted one.
pub fn run_with(mut sim: Simulation, sc: &Scenario, opts: RunOptions) -> Result<RunResult> {
    let initial = sim.fluid_accounted() - sim.nozzle.emitted;
    let h = sim.numerics.h;
    let end = opts.end_time.unwrap_or(sim.time + sc.setup.duration);
    let mut steps = ((end - sim.time) / h).round().max(0.0) as u64;
    if opts.end_time.is_none() {
        steps = steps.max(1);
    }
    let t_first = opts.record.t.first().copied().unwrap_or(sim.time + h);
    let mut rec = opts.record;
    let out = opts.out;
    let mut stats = RunStats::default();
    let mut pvd = match (out, sc.output.snapshot_every > 0.0) {
        (Some(dir), true) => Some(PvdWriter::create(&dir.join("thread.pvd"))?),
        _ => None,
    };
    let cp_path: Option<PathBuf> = out.map(|d| d.join("checkpoint.json"));
    let progress = opts.progress;
    if let Progress::Own(p) = progress {
        p.begin(steps);
    }
    // Samples already in `contact.csv` (record_with_checkpoint).
    let mut saved = rec.len();
    let mut save_cp = |sim: &Simulation, rec: &ContactRecord, cp: &Path| -> Result<()> {
        if opts.record_with_checkpoint
            && let Some(dir) = out
            && rec.len() > saved
        {
            rec.append_csv(dir.join("contact.csv"), saved)?;
            saved = rec.len();
        }
        checkpoint::save(sim, cp)
    };
    let t0 = std::time::Instant::now();
    let (mut next_snap, mut next_cp) = (sim.time, sim.time + sc.output.checkpoint_every);
    let mut nsum = 0.0;
    let mut reported = 0u64;
    for k in 0..steps {
        if opts.step_budget.is_some_and(|b| k >= b) {
            stats.failure = Some(format!("interrupted after {k} steps (step budget)"));
            break;
        }
        if let Some(p) = pvd.as_mut()
            && sim.time >= next_snap - 1e-9
        {
            {
                let f = snapshot_fields(
                    &sim.thread,
                    sim.model.mu,
                    sim.model.twist_factor,
                    sim.model.spin_penalty,
                );
                p.write_snapshot(sim.time, &sim.thread, &f)?;
                next_snap += sc.output.snapshot_every;
            }
        }
        sim.nozzle.velocity = crate::math::Vec3::EZ * sc.ramp.height_rate;
        sim.belt.speed += sc.ramp.belt_rate * h;
        sim.model.gamma = sc.ramp.gamma_after_step(sim.model.gamma, sim.time, h);
        match sim.step() {
            Ok(r) => {
                stats.steps += 1;
                stats.substeps += r.substeps as u64;
                stats.rollbacks += r.rollbacks as u64;
                stats.captures += r.captures as u64;
                stats.splits += r.splits as u64;
                stats.emissions += r.emissions as u64;
                stats.dropped += r.dropped as u64;
                nsum += r.vertices as f64;
                stats.max_vertices = stats.max_vertices.max(r.vertices);
            }
            Err(e) => {
                stats.failure = Some(crate::error::chain(&e));
                break;
            }
        }
        let since_first = ((sim.time - t_first) / h).round() as i64;
        if since_first.rem_euclid(sc.output.sample_every as i64) == 0 {
            sample(&sim, &mut rec);
        }
        if let Some(cp) = &cp_path
            && sc.output.checkpoint_every > 0.0
            && sim.time >= next_cp - 1e-9
        {
            save_cp(&sim, &rec, cp)?;
            next_cp += sc.output.checkpoint_every;
        }
        if k % 200 == 199 {
            match progress {
                Progress::Own(p) => {
                    p.set_position(k + 1);
                    p.message(&format!("t = {:.1}", sim.time));
                }
                Progress::Shared(p) => p.inc(k + 1 - reported),
                Progress::Hidden => {}
            }
            reported = k + 1;
        }
    }
    match progress {
        Progress::Own(p) => p.finish(),
        Progress::Shared(p) => p.inc(stats.steps.saturating_sub(reported)),
        Progress::Hidden => {}
    }
    stats.wall_seconds = t0.elapsed().as_secs_f64();
    stats.us_per_step = stats.wall_seconds * 1e6 / stats.steps.max(1) as f64;
    stats.mean_vertices = nsum / stats.steps.max(1) as f64;
    let accounted = sim.fluid_accounted() - initial;
    stats.mass_defect = (sim.nozzle.emitted - accounted) / sim.nozzle.emitted.max(1e-300);
    if stats.failure.is_none()
        && let Some(cp) = &cp_path
    {
        save_cp(&sim, &rec, cp)?;
    }
    Ok(RunResult {
        sim,
        record: rec,
        stats,
    })
}

/// `summary.json` of a run: provenance, the fluid's groups, the final state, the
/// counters and the coil over the last third of the record.
#[derive(Debug, Serialize)]
pub struct RunSummary<'a> {
    /// Version, command and the scenario.
    #[serde(flatten)]
    pub provenance: Provenance<'a, Scenario>,
    /// The fluid's dimensionless groups.
    pub groups: Groups,
    /// Time, height and belt speed at the end.
    pub final_time: f64,
    pub final_height: f64,
    pub final_belt_speed: f64,
    /// Vertices at the end.
    pub vertices: usize,
    /// Samples of the contact record.
    pub samples: usize,
    /// The run's counters.
    pub stats: &'a RunStats,
    /// Coil over the last third of the record (when the contact point circles; see
    /// [`coil::measure_last_third`]).
    pub coil: Option<CoilMeasure>,
}

impl<'a> RunSummary<'a> {
    /// The summary of `res`, a run of `sc` by `command`.
    pub fn new(sc: &'a Scenario, command: &'a str, res: &'a RunResult) -> Result<Self> {
        Ok(RunSummary {
            provenance: Provenance::new(command, sc),
            groups: sc.fluid.dimensionless()?.groups(),
            final_time: res.sim.time,
            final_height: res.sim.height(),
            final_belt_speed: res.sim.belt.speed,
            vertices: res.sim.thread.n_vertices(),
            samples: res.record.len(),
            stats: &res.stats,
            coil: coil::measure_last_third(&res.record),
        })
    }
}

/// Write the records of a finished (or failed) run of `sc` into `out`:
/// `contact.csv`, `contact.npy` (columns `t, x, y, h, v`) and `summary.json`
/// ([`RunSummary`]); returns the summary. Pictures are the caller's.
pub fn write_outputs<'a>(
    sc: &'a Scenario,
    command: &'a str,
    out: &Path,
    res: &'a RunResult,
) -> Result<RunSummary<'a>> {
    let rec = &res.record;
    rec.write_csv(out.join("contact.csv"))?;
    npy::write_columns(
        &out.join("contact.npy"),
        &[&rec.t, &rec.x, &rec.y, &rec.h, &rec.v],
    )?;
    let s = RunSummary::new(sc, command, res)?;
    write_json(&out.join("summary.json"), &s)?;
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_writes_its_record_and_a_summary_naming_its_scenario() {
        let sc = Scenario::from_toml(
            "[setup]\nheight = 0.5\nduration = 5.0\n[output]\nsnapshot_every = 0.0\n",
            "t",
        )
        .unwrap();
        let res = run(&sc, None).unwrap();
        assert_eq!(res.stats.steps, 50);
        assert_eq!(res.record.len(), 50, "one sample per step");
        let dir = std::env::temp_dir().join(format!("stitch-runner-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let s = write_outputs(&sc, "test", &dir, &res).unwrap();
        assert_eq!(s.samples, 50);
        assert!(s.coil.is_some() || res.record.len() <= 30);
        let back = ContactRecord::read_csv(dir.join("contact.csv")).unwrap();
        assert_eq!(back.t, res.record.t);
        let j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(j["command"], "test");
        assert_eq!(j["config"]["setup"]["height"], 0.5);
        assert_eq!(j["stats"]["steps"], 50);
        assert_eq!(j["final_time"].as_f64(), Some(res.sim.time));
        std::fs::remove_dir_all(&dir).ok();
    }
}
