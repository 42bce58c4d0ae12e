//! Running a scenario with its observers: the contact record (every
//! `sample_every` steps), VTK snapshots, checkpoints, a progress report, and the final
//! outputs. A step that fails stops the run with a message naming the time and the
//! cause; everything recorded so far and the last good checkpoint are kept. A run
//! cancelled through [`RunOptions::cancel`] stops between two steps, keeps its record
//! and writes a checkpoint of the state it stopped at.

use super::progress::Progress;
use crate::analysis::ContactRecord;
use crate::analysis::coil::{self, CoilMeasure};
use crate::error::Result;
use crate::io::vtk::{PvdWriter, snapshot_fields};
use crate::io::{Provenance, npy, round_param, write_json};
use crate::scenario::Scenario;
use crate::sim::{Simulation, checkpoint};
use crate::units::Groups;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// Counters of a run.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct RunStats {
    /// Steps of length `numerics.h` taken by this run (not those of the checkpoint
    /// it continues).
    pub steps: u64,
    /// Sub-steps (more than `steps` when steps were halved).
    pub substeps: u64,
    /// Solves discarded by the belt's roll-back.
    pub rollbacks: u64,
    /// Vertices captured by the belt.
    pub captures: u64,
    /// Edges split by refinement.
    pub splits: u64,
    /// Vertices removed by coarsening.
    #[serde(default)]
    pub merges: u64,
    /// Vertices emitted at the nozzle.
    pub emissions: u64,
    /// Landed vertices dropped by truncation.
    pub dropped: u64,
    /// Mean number of vertices over the steps.
    pub mean_vertices: f64,
    /// Largest number of vertices at the end of a step.
    pub max_vertices: usize,
    /// Wall-clock time of the run (s).
    pub wall_seconds: f64,
    /// Wall-clock time per step (µs).
    pub us_per_step: f64,
    /// CPU time of the run's thread (s; 0 where the platform does not report it, and
    /// in files written before 0.3): unlike the wall-clock time, not inflated by
    /// other processes sharing the cores.
    #[serde(default)]
    pub cpu_seconds: f64,
    /// Fluid emitted minus fluid in the thread and on the belt (relative to emitted).
    pub mass_defect: f64,
    /// Set when a step failed: its message.
    pub failure: Option<String>,
}

/// The result of [`run`].
pub struct RunResult {
    /// The simulation at the end (or at the last good step of a failed run).
    pub sim: Simulation,
    /// The contact record, with the samples given in [`RunOptions::record`] first.
    pub record: ContactRecord,
    /// The run's counters.
    pub stats: RunStats,
}

/// Sample the contact point of `sim` into `rec` (nozzle frame). Returns false when
/// the thread does not reach the belt. The time, height and belt speed are rounded by
/// [`round_param`] (they carry the float dust of their accumulation); the position is
/// stored exactly.
pub fn sample(sim: &Simulation, rec: &mut ContactRecord) -> bool {
    match sim.contact() {
        Some(c) => {
            rec.push(
                round_param(sim.time),
                c.point.x() - sim.nozzle.exit.x(),
                c.point.y() - sim.nozzle.exit.y(),
                round_param(sim.height()),
                round_param(sim.belt.speed),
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
    /// The run continues an interrupted one in `out`: keep the snapshots of
    /// `out/thread.pvd` up to the start time and number the next ones after them
    /// (default: start a new collection).
    pub continue_snapshots: bool,
    /// Stop before the next step once this flag is set (by another thread, a signal
    /// handler or the progress report): `stats.failure` then reads `interrupted at
    /// t = ...` and, unlike a failed step, a checkpoint of the state reached is written
    /// (the state is whole), so the run can be continued from it.
    pub cancel: Option<&'a AtomicBool>,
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
    let mut next_snap = sim.time;
    let mut pvd = match (out, sc.output.snapshot_every > 0.0) {
        (Some(dir), true) if opts.continue_snapshots => {
            let mut p = PvdWriter::open(&dir.join("thread.pvd"))?;
            // Snapshots written after the checkpoint are written again.
            p.truncate_after(sim.time + 0.5 * h)?;
            if let Some(&(t, _)) = p.entries().last() {
                next_snap = t + sc.output.snapshot_every;
            }
            Some(p)
        }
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
    let cpu = super::cpu::ThreadTimer::start();
    let mut next_cp = sim.time + sc.output.checkpoint_every;
    let mut nsum = 0.0;
    let mut reported = 0u64;
    let mut cancelled = false;
    for k in 0..steps {
        if opts.step_budget.is_some_and(|b| k >= b) {
            stats.failure = Some(format!("interrupted after {k} steps (step budget)"));
            break;
        }
        if opts.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            stats.failure = Some(format!(
                "interrupted at t = {:.4} after {k} of {steps} steps",
                sim.time
            ));
            cancelled = true;
            break;
        }
        if let Some(p) = pvd.as_mut()
            && sim.time >= next_snap - 1e-9
        {
            write_snapshot(p, &sim)?;
            next_snap += sc.output.snapshot_every;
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
                stats.merges += r.merges as u64;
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
    // The final state closes the time series (unless it was just written). After a
    // failed step the state may not be drawable: the series then ends at the last
    // snapshot, and the failure is what the run reports.
    if let Some(p) = pvd.as_mut()
        && p.entries()
            .last()
            .is_none_or(|e| e.0 < round_param(sim.time) - 1e-9)
    {
        let written = write_snapshot(p, &sim);
        if stats.failure.is_none() {
            written?;
        }
    }
    match progress {
        Progress::Own(p) => p.finish(),
        Progress::Shared(p) => p.inc(stats.steps.saturating_sub(reported)),
        Progress::Hidden => {}
    }
    stats.wall_seconds = t0.elapsed().as_secs_f64();
    stats.cpu_seconds = cpu.seconds();
    stats.us_per_step = stats.wall_seconds * 1e6 / stats.steps.max(1) as f64;
    stats.mean_vertices = nsum / stats.steps.max(1) as f64;
    let accounted = sim.fluid_accounted() - initial;
    stats.mass_defect = (sim.nozzle.emitted - accounted) / sim.nozzle.emitted.max(1e-300);
    if (stats.failure.is_none() || cancelled)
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

/// Append a snapshot of `sim` at its (rounded) time to `pvd`.
fn write_snapshot(pvd: &mut PvdWriter, sim: &Simulation) -> Result<()> {
    let f = snapshot_fields(
        &sim.thread,
        sim.model.mu,
        sim.model.twist_factor,
        sim.model.spin_penalty,
    );
    pvd.write_snapshot(round_param(sim.time), &sim.thread, &f)?;
    Ok(())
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
    /// Time at the end (rounded by [`round_param`]).
    pub final_time: f64,
    /// Height of the nozzle at the end (rounded).
    pub final_height: f64,
    /// Belt speed at the end (rounded).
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
            final_time: round_param(res.sim.time),
            final_height: round_param(res.sim.height()),
            final_belt_speed: round_param(res.sim.belt.speed),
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
        assert_eq!(j["final_time"].as_f64(), Some(5.0));
        std::fs::remove_dir_all(&dir).ok();
    }

    fn entries(dir: &Path) -> Vec<(f64, String)> {
        PvdWriter::open(&dir.join("thread.pvd"))
            .unwrap()
            .entries()
            .to_vec()
    }

    #[test]
    fn the_time_series_ends_with_the_final_state_also_when_resumed() {
        let sc = Scenario::from_toml(
            "[setup]\nheight = 0.5\nduration = 5.0\n\
             [output]\nsnapshot_every = 2.0\ncheckpoint_every = 2.0\n",
            "t",
        )
        .unwrap();
        let base = std::env::temp_dir().join(format!("stitch-pvd-{}", std::process::id()));
        let (whole, cut) = (base.join("whole"), base.join("cut"));
        for d in [&whole, &cut] {
            std::fs::create_dir_all(d).unwrap();
        }
        run(&sc, Some(&whole)).unwrap();
        let all = entries(&whole);
        let times: Vec<f64> = all.iter().map(|e| e.0).collect();
        assert_eq!(
            times,
            [0.0, 2.0, 4.0, 5.0],
            "snapshots every 2, and the end"
        );
        assert!(whole.join(&all[3].1).exists());
        // Interrupted at t = 3 (last checkpoint t = 2), resumed to t = 5: the same
        // collection, the snapshot at t = 3 written after the checkpoint dropped.
        let opts = |budget, cont| RunOptions {
            out: Some(&cut),
            end_time: Some(5.0),
            step_budget: budget,
            continue_snapshots: cont,
            ..RunOptions::default()
        };
        let first = run_with(sc.build().unwrap(), &sc, opts(Some(30), false)).unwrap();
        assert!(first.stats.failure.is_some());
        let t: Vec<f64> = entries(&cut).iter().map(|e| e.0).collect();
        assert_eq!(t, [0.0, 2.0, 3.0]);
        let sim = checkpoint::load(&cut.join("checkpoint.json")).unwrap();
        assert_eq!(round_param(sim.time), 2.0);
        run_with(sim, &sc, opts(None, true)).unwrap();
        assert_eq!(entries(&cut), all);
        std::fs::remove_dir_all(&base).ok();
    }

    /// Sets its flag once the run reports `at` steps done.
    struct CancelAt<'a>(u64, &'a AtomicBool);
    impl crate::drive::ProgressSink for CancelAt<'_> {
        fn set_position(&self, pos: u64) {
            if pos >= self.0 {
                self.1.store(true, Ordering::Relaxed);
            }
        }
    }

    #[test]
    fn a_cancelled_run_stops_between_steps_and_continues_from_its_checkpoint() {
        let sc = Scenario::from_toml(
            "[setup]\nheight = 0.5\nduration = 100.0\n\
             [output]\nsnapshot_every = 0.0\ncheckpoint_every = 0.0\n",
            "t",
        )
        .unwrap();
        let whole = run(&sc, None).unwrap();
        assert_eq!(whole.stats.steps, 1000);
        let dir = std::env::temp_dir().join(format!("stitch-cancel-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let flag = AtomicBool::new(false);
        let sink = CancelAt(400, &flag);
        let cut = run_with(
            sc.build().unwrap(),
            &sc,
            RunOptions {
                out: Some(&dir),
                progress: Progress::Own(&sink),
                cancel: Some(&flag),
                ..RunOptions::default()
            },
        )
        .unwrap();
        // The progress report comes every 200 steps: the flag set at 400 stops the
        // run before step 401.
        assert_eq!(cut.stats.steps, 400);
        let msg = cut.stats.failure.as_deref().unwrap();
        assert!(
            msg.starts_with("interrupted at t = 40.0000 after 400 of 1000 steps"),
            "{msg}"
        );
        assert_eq!(cut.record.t, whole.record.t[..400]);
        // The checkpoint holds the state the run stopped at; continuing from it to the
        // end reproduces the uninterrupted run bit for bit.
        let sim = checkpoint::load(&dir.join("checkpoint.json")).unwrap();
        assert_eq!(sim.time, cut.sim.time);
        let end = run_with(
            sim,
            &sc,
            RunOptions {
                end_time: Some(whole.sim.time),
                record: cut.record,
                ..RunOptions::default()
            },
        )
        .unwrap();
        assert!(end.stats.failure.is_none());
        assert_eq!(end.record.x, whole.record.x);
        assert_eq!(end.record.y, whole.record.y);
        assert_eq!(end.sim.thread.pos, whole.sim.thread.pos);
        std::fs::remove_dir_all(&dir).ok();
    }
}
