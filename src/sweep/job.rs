//! One job of a sweep, in its own directory, resumable at any point:
//!
//! ```text
//! job-NNN-.../job.json            the job (a different job here is an error)
//!             settle/phase.json   end time of the phase; checkpoint.json; done.json
//!             ramp/phase.json     the same, plus contact.csv (saved with each checkpoint)
//!             patterns.csv        the job's windows (written last: marks it finished)
//!             result.json         status, counters, label counts
//! ```
//!
//! An interrupted phase restarts from its last checkpoint with the record cut at the
//! checkpoint's time and runs to the phase's recorded end time, so the finished job is
//! the same, bit for bit, as an uninterrupted one.

use super::config::{Job, SweepConfig};
use super::patterns::{PatternRow, write_rows};
use crate::analysis::coiling::OmegaC;
use crate::analysis::record::ContactRecord;
use crate::analysis::report::{OmegaCInfo, analyze};
use crate::drive::Progress;
use crate::drive::runner::{self, RunOptions, RunStats};
use crate::error::{Result, StitchError};
use crate::io::{ensure_dir, round_param, write_json};
use crate::scenario::Scenario;
use crate::sim::{Simulation, checkpoint};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// How a job ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Ran to the end of its ramp.
    Done,
    /// A step failed (the record up to the failure is analysed).
    Failed,
    /// Stopped by a step budget; run the sweep again to continue.
    Interrupted,
}

/// `result.json` of a job.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct JobResult {
    /// The job: its number, the control it varies and the fixed one.
    pub job: Job,
    /// Where the job stands: finished, failed or interrupted.
    pub status: Status,
    /// The failing step's message (status `failed`).
    pub failure: Option<String>,
    /// Steps of the ramp phase (this invocation).
    pub ramp_steps: u64,
    /// Wall-clock time of the ramp phase (this invocation, s).
    pub ramp_wall_seconds: f64,
    /// Wall-clock time of the settling phase (this invocation, s).
    pub settle_wall_seconds: f64,
    /// CPU time of the ramp phase's thread (this invocation, s; 0 where the platform
    /// does not report it, or in a result written before 0.3): the job's cost, not
    /// inflated by other processes sharing the cores.
    #[serde(default)]
    pub ramp_cpu_seconds: f64,
    /// CPU time of the settling phase (this invocation, s; as `ramp_cpu_seconds`).
    #[serde(default)]
    pub settle_cpu_seconds: f64,
    /// Mean vertex count of the ramp phase (this invocation).
    pub mean_vertices: f64,
    /// Whether a phase was resumed from a checkpoint.
    pub resumed: bool,
    /// `H^` reached.
    pub end_h: f64,
    /// `V^` reached.
    pub end_v: f64,
    /// Analysis windows of the ramp's record.
    pub windows: usize,
    /// Windows per label.
    pub label_counts: BTreeMap<String, usize>,
}

impl JobResult {
    /// The result of `job` once its settle phase is done (`sdone`): done, with the
    /// settle's times and state; the ramp's fields are filled in after it.
    fn after_settle(job: &Job, sdone: &PhaseDone) -> Self {
        JobResult {
            job: *job,
            status: Status::Done,
            failure: None,
            ramp_steps: 0,
            ramp_wall_seconds: 0.0,
            settle_wall_seconds: sdone.stats.wall_seconds,
            ramp_cpu_seconds: 0.0,
            settle_cpu_seconds: sdone.stats.cpu_seconds,
            mean_vertices: sdone.stats.mean_vertices,
            resumed: sdone.resumed,
            end_h: sdone.end_h,
            end_v: sdone.end_v,
            windows: 0,
            label_counts: BTreeMap::new(),
        }
    }

    /// Wall-clock time of both phases (this invocation, s).
    pub fn wall_seconds(&self) -> f64 {
        self.ramp_wall_seconds + self.settle_wall_seconds
    }

    /// CPU time of both phases (this invocation, s).
    pub fn cpu_seconds(&self) -> f64 {
        self.ramp_cpu_seconds + self.settle_cpu_seconds
    }
}

#[derive(Serialize, Deserialize)]
struct PhaseInfo {
    end_time: f64,
}

/// `done.json` of a finished phase.
#[derive(Serialize, Deserialize)]
pub(crate) struct PhaseDone {
    pub(crate) stats: RunStats,
    pub(crate) resumed: bool,
    pub(crate) end_h: f64,
    pub(crate) end_v: f64,
}

fn read_json<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T> {
    let text = std::fs::read_to_string(path).map_err(|e| StitchError::io(path, e))?;
    serde_json::from_str(&text)
        .map_err(|e| StitchError::parse(path.display().to_string(), e.to_string()))
}

/// Run (or continue) one phase in `dir`, starting from `start` when it has not begun.
/// Returns the final simulation, the record (when `keep_record`) and how it ended.
/// (Also the phases of a gallery case.)
pub(crate) fn phase(
    sc: &Scenario,
    dir: &Path,
    start: impl FnOnce() -> Result<Simulation>,
    keep_record: bool,
    progress: Progress,
    budget: &mut Option<u64>,
) -> Result<(Simulation, ContactRecord, PhaseDone)> {
    ensure_dir(dir)?;
    let done_path = dir.join("done.json");
    let cp = dir.join("checkpoint.json");
    if done_path.exists() {
        let done: PhaseDone = read_json(&done_path)?;
        let csv = dir.join("contact.csv");
        let rec = if keep_record && csv.exists() {
            ContactRecord::read_csv(csv)?
        } else {
            ContactRecord::default()
        };
        return Ok((checkpoint::load(&cp)?, rec, done));
    }
    let info_path = dir.join("phase.json");
    let (sim, record, end, resumed) = if info_path.exists() && cp.exists() {
        let info: PhaseInfo = read_json(&info_path)?;
        let sim = checkpoint::load(&cp)?;
        let mut rec = ContactRecord::default();
        let csv = dir.join("contact.csv");
        if keep_record && csv.exists() {
            let full = ContactRecord::read_csv(&csv)?;
            for i in 0..full.len() {
                // Recorded times are rounded (crate::io::round_param): compare
                // within half a step.
                if full.t[i] <= sim.time + 0.5 * sim.numerics.h {
                    rec.push(full.t[i], full.x[i], full.y[i], full.h[i], full.v[i]);
                }
            }
            // The runner appends to the file: cut it at the checkpoint too.
            if rec.len() < full.len() {
                if rec.is_empty() {
                    std::fs::remove_file(&csv).map_err(|e| StitchError::io(&csv, e))?;
                } else {
                    rec.write_csv(&csv)?;
                }
            }
        }
        (sim, rec, info.end_time, true)
    } else {
        let sim = start()?;
        let end = sim.time + sc.setup.duration;
        write_json(&info_path, &PhaseInfo { end_time: end })?;
        (sim, ContactRecord::default(), end, false)
    };
    let res = runner::run_with(
        sim,
        sc,
        RunOptions {
            out: Some(dir),
            progress,
            end_time: Some(end),
            record,
            record_with_checkpoint: keep_record,
            step_budget: *budget,
            continue_snapshots: resumed,
            cancel: None,
        },
    )?;
    if let Some(b) = budget.as_mut() {
        *b = b.saturating_sub(res.stats.steps);
    }
    let done = PhaseDone {
        end_h: round_param(res.sim.height()),
        end_v: round_param(res.sim.belt.speed),
        stats: res.stats,
        resumed,
    };
    let interrupted = budget.is_some_and(|b| b == 0) && res.sim.time < end - 1e-6;
    if !interrupted {
        // A finished run saved its whole record with its last checkpoint; a failed one
        // stopped at its last good checkpoint, so its record is written here.
        if keep_record && done.stats.failure.is_some() && !res.record.is_empty() {
            res.record.write_csv(dir.join("contact.csv"))?;
        }
        write_json(&done_path, &done)?;
    }
    Ok((res.sim, res.record, done))
}

/// Run or continue `job` of `cfg` in `dir`. `omega_c` classifies the windows;
/// `observer` is told when the job's record has been analysed. `budget` (tests) stops
/// the job after that many steps, as an interruption would.
pub fn run_job(
    cfg: &SweepConfig,
    job: &Job,
    dir: &Path,
    omega_c: &(OmegaC, OmegaCInfo),
    progress: Progress,
    observer: Option<&dyn super::SweepObserver>,
    budget: Option<u64>,
) -> Result<(JobResult, Vec<PatternRow>)> {
    ensure_dir(dir)?;
    let spec = dir.join("job.json");
    if spec.exists() {
        let old: Job = read_json(&spec)?;
        if old != *job {
            return Err(StitchError::invalid(
                "--out",
                format!(
                    "{} holds a different job ({:?} {} at {}); use a new output directory",
                    dir.display(),
                    old.vary,
                    old.from,
                    old.at
                ),
            ));
        }
    } else {
        write_json(&spec, job)?;
    }
    let mut budget = budget;
    let settle = cfg.settle_scenario(job)?;
    let (sim, _, sdone) = phase(
        &settle,
        &dir.join("settle"),
        || settle.build(),
        false,
        progress,
        &mut budget,
    )?;
    let mut result = JobResult::after_settle(job, &sdone);
    if budget == Some(0) && !dir.join("settle/done.json").exists() {
        result.status = Status::Interrupted;
        return Ok((result, Vec::new()));
    }
    if let Some(f) = &sdone.stats.failure {
        result.status = Status::Failed;
        result.failure = Some(format!("settling: {f}"));
        return finish(dir, result, Vec::new());
    }
    let ramp = cfg.ramp_scenario(job);
    let (_, rec, rdone) = phase(
        &ramp,
        &dir.join("ramp"),
        move || Ok(sim),
        true,
        progress,
        &mut budget,
    )?;
    result.ramp_steps = rdone.stats.steps;
    result.ramp_wall_seconds = rdone.stats.wall_seconds;
    result.ramp_cpu_seconds = rdone.stats.cpu_seconds;
    result.mean_vertices = rdone.stats.mean_vertices;
    result.resumed |= rdone.resumed;
    result.end_h = rdone.end_h;
    result.end_v = rdone.end_v;
    if !dir.join("ramp/done.json").exists() {
        result.status = Status::Interrupted;
        return Ok((result, Vec::new()));
    }
    if let Some(f) = &rdone.stats.failure {
        result.status = Status::Failed;
        result.failure = Some(format!("ramp: {f}"));
    }
    classify_record(cfg, job, dir, &rec, omega_c, observer, result)
}

/// Analyse the ramp's record `rec` of `job` (in `dir`), complete `result` with its
/// label counts and write the job's `result.json` and `patterns.csv`.
fn classify_record(
    cfg: &SweepConfig,
    job: &Job,
    dir: &Path,
    rec: &ContactRecord,
    omega_c: &(OmegaC, OmegaCInfo),
    observer: Option<&dyn super::SweepObserver>,
    mut result: JobResult,
) -> Result<(JobResult, Vec<PatternRow>)> {
    let mut params = cfg.analysis.params();
    params.emission_omega = ramp_emission_omega(dir);
    let rows = if rec.len() >= params.window {
        let (an, _) = analyze(
            rec,
            &params,
            &omega_c.0,
            omega_c.1.clone(),
            &dir.join("ramp/contact.csv").display().to_string(),
        )?;
        result.label_counts = an.label_counts.clone();
        if let Some(o) = observer {
            o.job_analysed(dir, job, &an, &omega_c.0)?;
        }
        PatternRow::from_analysis(job.index, &an)
    } else {
        Vec::new()
    };
    result.windows = rows.len();
    finish(dir, result, rows)
}

/// The emission frequency over the ramp of the job in `dir`: the nozzle's emission
/// count and the time at the ramp's last checkpoint less those at the settling
/// phase's end (`omega_e = 2 pi dE / dt`, [`crate::analysis::emission`]; right also
/// for a resumed or failed ramp). `None` when a checkpoint is missing.
pub fn ramp_emission_omega(dir: &Path) -> Option<f64> {
    let read = |phase: &str| -> Option<(u64, f64)> {
        let text = std::fs::read_to_string(dir.join(phase).join("checkpoint.json")).ok()?;
        let v: serde_json::Value = serde_json::from_str(&text).ok()?;
        Some((
            v.get("nozzle")?.get("emissions")?.as_u64()?,
            v.get("time")?.as_f64()?,
        ))
    };
    let ((e0, t0), (e1, t1)) = (read("settle")?, read("ramp")?);
    crate::analysis::emission::emission_omega(e1.checked_sub(e0)?, t1 - t0)
}

/// Classify again the recorded ramp of `job` in `dir` without running a step
/// (`stitch sweep --reclassify`): the job's `result.json` and `patterns.csv` are
/// rewritten from its `job.json`, the phases' `done.json` and `ramp/contact.csv`, as
/// the run that recorded them would have written them with this classifier. `None`
/// when the job's phases have not both finished (nothing to classify).
pub fn reclassify_job(
    cfg: &SweepConfig,
    job: &Job,
    dir: &Path,
    omega_c: &(OmegaC, OmegaCInfo),
    observer: Option<&dyn super::SweepObserver>,
) -> Result<Option<(JobResult, Vec<PatternRow>)>> {
    let spec = dir.join("job.json");
    if !spec.exists() {
        return Ok(None);
    }
    let old: Job = read_json(&spec)?;
    if old != *job {
        return Err(StitchError::invalid(
            "--reclassify",
            format!(
                "{} holds a different job ({:?} {} at {}) than the sweep's job {}",
                dir.display(),
                old.vary,
                old.from,
                old.at,
                job.index
            ),
        ));
    }
    let settle_done = dir.join("settle/done.json");
    if !settle_done.exists() {
        return Ok(None);
    }
    let sdone: PhaseDone = read_json(&settle_done)?;
    let mut result = JobResult::after_settle(job, &sdone);
    if let Some(f) = &sdone.stats.failure {
        result.status = Status::Failed;
        result.failure = Some(format!("settling: {f}"));
        return finish(dir, result, Vec::new()).map(Some);
    }
    let ramp_done = dir.join("ramp/done.json");
    if !ramp_done.exists() {
        return Ok(None);
    }
    let rdone: PhaseDone = read_json(&ramp_done)?;
    result.ramp_steps = rdone.stats.steps;
    result.ramp_wall_seconds = rdone.stats.wall_seconds;
    result.ramp_cpu_seconds = rdone.stats.cpu_seconds;
    result.mean_vertices = rdone.stats.mean_vertices;
    result.resumed |= rdone.resumed;
    result.end_h = rdone.end_h;
    result.end_v = rdone.end_v;
    if let Some(f) = &rdone.stats.failure {
        result.status = Status::Failed;
        result.failure = Some(format!("ramp: {f}"));
    }
    let csv = dir.join("ramp/contact.csv");
    let rec = if csv.exists() {
        ContactRecord::read_csv(&csv)?
    } else {
        ContactRecord::default()
    };
    classify_record(cfg, job, dir, &rec, omega_c, observer, result).map(Some)
}

fn finish(
    dir: &Path,
    result: JobResult,
    rows: Vec<PatternRow>,
) -> Result<(JobResult, Vec<PatternRow>)> {
    write_json(&dir.join("result.json"), &result)?;
    write_rows(&dir.join("patterns.csv"), &rows)?;
    Ok((result, rows))
}

/// A finished job's result and rows, if `dir` holds one.
pub fn finished(dir: &Path) -> Result<Option<(JobResult, Vec<PatternRow>)>> {
    let p = dir.join("patterns.csv");
    let r = dir.join("result.json");
    if !(p.exists() && r.exists()) {
        return Ok(None);
    }
    Ok(Some((read_json(&r)?, super::patterns::read_rows(&p)?)))
}
