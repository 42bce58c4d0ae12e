//! Sweeps of the `(H^, V^)` plane (docs/guide/sweeps.md): independent slow ramps run in
//! parallel, each in its own resumable directory, merged into one table of labelled
//! windows (`patterns.csv`).
//!
//! ```text
//! OUT/sweep.json      the sweep (a different sweep in OUT is an error)
//!     jobs/job-NNN-*/ one directory per job (see [`job`])
//!     patterns.csv    the windows of every finished job, by job then time
//!     summary.json    provenance, shard, jobs with status and timings, label counts
//! ```
//!
//! `--shard K/N` runs the jobs whose number is `K - 1` modulo `N`; [`merge`] combines
//! shard directories into the table a single process would have written. Jobs start
//! longest first ([`schedule`]); the order changes no result.

pub mod config;
pub mod diagram;
pub mod job;
pub mod patterns;
pub mod reclassify;
pub mod report;
pub mod schedule;

pub use config::{Job, Shard, SweepConfig, Vary};
pub use job::{JobResult, Status};
pub use patterns::PatternRow;

use crate::analysis::Analysis;
use crate::analysis::coiling::OmegaC;
use crate::analysis::report::{OmegaCInfo, format_counts};
use crate::drive::{Progress, ProgressSink};
use crate::error::{Result, StitchError};
use crate::io::{ensure_dir, write_json};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A job in a summary: its result and where its directory is.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct JobEntry {
    /// Job directory (relative to the summary's directory for a sweep, as given to
    /// `merge` for a merged one).
    pub dir: PathBuf,
    /// The job's result (flattened into the entry).
    #[serde(flatten)]
    pub result: JobResult,
}

/// `summary.json` of a sweep, a shard or a merge.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepSummary {
    /// Version of `stitch` that wrote the file.
    pub stitch_version: String,
    /// The command that wrote it: `"sweep"` or `"merge"`.
    pub command: String,
    /// The sweep's configuration.
    pub config: SweepConfig,
    /// The shard run here (`--shard K/N`), if any.
    pub shard: Option<Shard>,
    /// Number of jobs in the whole sweep.
    pub total_jobs: usize,
    /// The jobs present here, by number.
    pub jobs: Vec<JobEntry>,
    /// Jobs of the sweep (or shard) not finished here.
    pub missing: Vec<usize>,
    /// Wall-clock time of this invocation of `sweep` (s; not of earlier ones it
    /// resumed), or the sum over the merged directories for `merge`.
    pub wall_seconds: f64,
    /// CPU time of the jobs present (s), summed, each job's from the invocation that
    /// ran it (0 in files written before 0.3): the sweep's cost, which the load of a
    /// shared machine does not inflate.
    #[serde(default)]
    pub cpu_seconds: f64,
    /// Wall time that running the jobs present longest first on `threads` free cores
    /// would take, from their CPU times (s; 0 for a merge; see
    /// [`schedule::longest_first_makespan`]); compare with `wall_seconds` to see what
    /// the load cost.
    #[serde(default)]
    pub scheduled_seconds: f64,
    /// Jobs run at once (`--jobs`, or the cores; 0 for a merge).
    #[serde(default)]
    pub threads: usize,
    /// The machine's load averages over 1, 5 and 15 minutes when the sweep ended
    /// (`/proc/loadavg`; absent where it cannot be read).
    #[serde(default)]
    pub load_average: Option<[f64; 3]>,
    /// Ramp steps summed over the jobs present.
    pub steps: u64,
    /// Windows per label over every job.
    pub label_counts: BTreeMap<String, usize>,
    /// Set when the recorded jobs were classified again without running a step
    /// (`sweep --reclassify`; [`reclassify`]): the run statistics above are then those
    /// of the run that recorded them. Absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reclassified: Option<Reclassified>,
}

/// Who classified a sweep's records again, and how long it took.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Reclassified {
    /// The version of `stitch` whose classifier labelled the windows.
    pub stitch_version: String,
    /// Wall-clock time of the re-classification (s).
    pub wall_seconds: f64,
}

/// `Omega^_c` for classification from the sweep's coiling curve (if any).
pub fn omega_c_of(cfg: &SweepConfig) -> Result<(OmegaC, OmegaCInfo)> {
    crate::analysis::report::omega_c_source(None, cfg.coiling.as_deref())
}

/// A finished job: its result and its windows.
pub type JobOutcome = (JobResult, Vec<PatternRow>);

/// Told about the jobs of a sweep as they end (the command line draws each job's
/// frequency portrait and prints a line). Every method has a default that does
/// nothing.
pub trait SweepObserver: Sync {
    /// Job `job` has been analysed, its outputs go to `dir`; called before the job is
    /// marked finished, so an error here leaves it to be analysed again.
    fn job_analysed(
        &self,
        dir: &Path,
        job: &Job,
        analysis: &Analysis,
        omega_c: &OmegaC,
    ) -> Result<()> {
        let _ = (dir, job, analysis, omega_c);
        Ok(())
    }
    /// A job has finished (or was found finished, or failed); see [`describe`].
    fn job_done(&self, result: &JobResult) {
        let _ = result;
    }
}

/// Options of [`run_sweep`].
#[derive(Clone, Copy, Default)]
pub struct SweepOptions<'a> {
    /// Run only this shard's jobs (default: all).
    pub shard: Option<Shard>,
    /// Jobs run at once (0, the default: all cores).
    pub jobs: usize,
    /// Where the sweep reports its progress: `begin` with the steps of the jobs still
    /// to run, `inc` as they advance, `finish` (default: nowhere).
    pub progress: Option<&'a dyn ProgressSink>,
    /// Told about each job (default: nobody).
    pub observer: Option<&'a dyn SweepObserver>,
    /// Stop every job after this many steps (tests of resumption; default: none).
    pub step_budget: Option<u64>,
}

/// `OUT/sweep.json` holds the sweep's configuration, the stitch version that began it
/// (`stitch_version`; absent before 0.2.0) and the command (`command`, always
/// `"sweep"`; absent from files written by 0.2.0 and earlier). Continuing needs the same sweep and the same
/// version: jobs half run by another version would mix two sets of physics.
fn check_same_sweep(out: &Path, cfg: &SweepConfig) -> Result<()> {
    let path = out.join("sweep.json");
    let version = env!("CARGO_PKG_VERSION");
    let now =
        serde_json::to_value(cfg).map_err(|e| StitchError::invalid("sweep", e.to_string()))?;
    if path.exists() {
        let text = std::fs::read_to_string(&path).map_err(|e| StitchError::io(&path, e))?;
        let mut old: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| StitchError::parse(path.display().to_string(), e.to_string()))?;
        let old_version = old
            .as_object_mut()
            .and_then(|o| {
                o.remove("command");
                o.remove("stitch_version")
            })
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_else(|| "0.1.0".into());
        if old_version != version {
            return Err(StitchError::invalid(
                "--out",
                format!(
                    "{} holds a sweep begun by stitch {old_version}; this is {version}, whose \
                     results differ: use a new output directory (or finish it with {old_version})",
                    out.display()
                ),
            ));
        }
        // Read back through `SweepConfig`, so that a field added since (with its
        // default) does not make the same sweep look different.
        let old = serde_json::from_value::<SweepConfig>(old)
            .ok()
            .and_then(|c| serde_json::to_value(c).ok());
        if old.as_ref() != Some(&now) {
            return Err(StitchError::invalid(
                "--out",
                format!(
                    "{} holds the results of a different sweep; use a new output directory",
                    out.display()
                ),
            ));
        }
        return Ok(());
    }
    let mut stamped = now;
    if let Some(o) = stamped.as_object_mut() {
        o.insert("stitch_version".into(), version.into());
        o.insert("command".into(), "sweep".into());
    }
    write_json(&path, &stamped)
}

/// Holds `OUT/sweep.lock` while a sweep runs in `OUT`, so two processes never write
/// the same directory. A lock left by a process that died on this host is taken
/// over; one held by a live process (or written on another host) is an error.
pub struct DirLock(PathBuf);

impl DirLock {
    /// Take the lock of `out` (released when the value is dropped).
    pub fn acquire(out: &Path) -> Result<DirLock> {
        let path = out.join("sweep.lock");
        let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
            .unwrap_or_default()
            .trim()
            .to_string();
        let me = format!("{host} {}", std::process::id());
        if let Ok(old) = std::fs::read_to_string(&path) {
            let mut f = old.split_whitespace();
            let (h, pid) = (f.next().unwrap_or(""), f.next().unwrap_or(""));
            let alive = h != host || Path::new("/proc").join(pid).exists();
            if alive && !pid.is_empty() {
                return Err(StitchError::invalid(
                    "--out",
                    format!(
                        "{} is in use by another stitch sweep (host {h}, pid {pid});                          wait for it, or delete {} if that process is gone",
                        out.display(),
                        path.display()
                    ),
                ));
            }
        }
        std::fs::write(&path, &me).map_err(|e| StitchError::io(&path, e))?;
        Ok(DirLock(path))
    }
}

impl Drop for DirLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

fn steps_of(cfg: &SweepConfig, job: &Job) -> u64 {
    ((cfg.settle + job.duration()) / cfg.base.numerics.h).round() as u64
}

/// Run (or continue) a sweep in `out`; returns its summary (also written).
pub fn run_sweep(cfg: &SweepConfig, out: &Path, opts: &SweepOptions) -> Result<SweepSummary> {
    ensure_dir(&out.join("jobs"))?;
    let _lock = DirLock::acquire(out)?;
    check_same_sweep(out, cfg)?;
    let oc = omega_c_of(cfg)?;
    let all = cfg.jobs();
    let mine = cfg.jobs_of(opts.shard);
    let pending: u64 = mine
        .iter()
        .filter(|j| {
            !out.join("jobs")
                .join(j.dir_name())
                .join("patterns.csv")
                .exists()
        })
        .map(|j| steps_of(cfg, j))
        .sum();
    let progress = match opts.progress {
        Some(p) => {
            p.begin(pending);
            Progress::Shared(p)
        }
        None => Progress::Hidden,
    };
    let t0 = std::time::Instant::now();
    let pool = crate::drive::thread_pool(opts.jobs)?;
    let threads = pool.current_num_threads();
    // Longest first, each job taken by the first thread to fall free.
    let order = schedule::longest_first(cfg, &mine);
    let next = std::sync::atomic::AtomicUsize::new(0);
    let slots: Vec<std::sync::Mutex<Option<Result<JobOutcome>>>> =
        mine.iter().map(|_| std::sync::Mutex::new(None)).collect();
    let run_one = |j: &Job| -> Result<JobOutcome> {
        let dir = out.join("jobs").join(j.dir_name());
        let r = match job::finished(&dir) {
            Ok(Some(done)) => Ok(done),
            Ok(None) => job::run_job(cfg, j, &dir, &oc, progress, opts.observer, opts.step_budget),
            Err(e) => Err(e),
        };
        if let (Ok((res, _)), Some(o)) = (&r, opts.observer) {
            o.job_done(res);
        }
        r
    };
    pool.scope(|s| {
        for _ in 0..threads.min(mine.len()) {
            s.spawn(|_| {
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(&i) = order.get(k) else { break };
                    let r = run_one(&mine[i]);
                    *slots[i].lock().unwrap_or_else(|e| e.into_inner()) = Some(r);
                }
            });
        }
    });
    let results: Vec<(Job, Result<JobOutcome>)> = mine
        .iter()
        .zip(slots)
        .map(|(j, slot)| {
            let r = slot.into_inner().unwrap_or_else(|e| e.into_inner());
            (*j, r.expect("every job was run"))
        })
        .collect();
    if let Some(p) = opts.progress {
        p.finish();
    }
    let mut entries = Vec::new();
    let mut rows = Vec::new();
    let mut missing = Vec::new();
    let mut errors = Vec::new();
    for (j, r) in results {
        match r {
            Ok((res, rws)) if res.status != Status::Interrupted => {
                rows.extend(rws);
                entries.push(JobEntry {
                    dir: PathBuf::from("jobs").join(j.dir_name()),
                    result: res,
                });
            }
            Ok(_) => missing.push(j.index),
            Err(e) => {
                missing.push(j.index);
                errors.push(format!("job {}: {}", j.index, crate::error::chain(&e)));
            }
        }
    }
    let mut summary = summarize(
        cfg,
        "sweep",
        opts.shard,
        all.len(),
        entries,
        missing,
        t0.elapsed().as_secs_f64(),
    );
    let costs: Vec<f64> = summary
        .jobs
        .iter()
        .map(|e| e.result.cpu_seconds())
        .collect();
    summary.scheduled_seconds = schedule::longest_first_makespan(&costs, threads);
    summary.threads = threads;
    summary.load_average = load_average();
    patterns::write_rows(&out.join("patterns.csv"), &rows)?;
    write_json(&out.join("summary.json"), &summary)?;
    if !errors.is_empty() {
        return Err(StitchError::invalid("sweep", errors.join("; ")));
    }
    Ok(summary)
}

/// The load averages of `/proc/loadavg` (1, 5 and 15 minutes), where it can be read.
pub fn load_average() -> Option<[f64; 3]> {
    let text = std::fs::read_to_string("/proc/loadavg").ok()?;
    let mut f = text.split_whitespace().map(|w| w.parse::<f64>().ok());
    Some([f.next()??, f.next()??, f.next()??])
}

/// One line about a finished job.
pub fn describe(r: &JobResult) -> String {
    let j = &r.job;
    let what = match j.vary {
        Vary::H => format!("H^ {} -> {} at V^ = {}", j.from, j.to, j.at),
        Vary::V => format!("V^ {} -> {} at H^ = {}", j.from, j.to, j.at),
    };
    let status = match (&r.status, &r.failure) {
        (Status::Failed, Some(f)) => {
            format!("FAILED at H^ = {:.3}, V^ = {:.4}: {f}", r.end_h, r.end_v)
        }
        (s, _) => format!("{s:?}").to_lowercase(),
    };
    format!(
        "job {} ({what}): {status}; {} steps in {:.1} s ({:.1} s CPU); {}",
        j.index,
        r.ramp_steps,
        r.wall_seconds(),
        r.cpu_seconds(),
        format_counts(&r.label_counts, " ")
    )
}

fn summarize(
    cfg: &SweepConfig,
    command: &str,
    shard: Option<Shard>,
    total: usize,
    mut jobs: Vec<JobEntry>,
    mut missing: Vec<usize>,
    wall: f64,
) -> SweepSummary {
    jobs.sort_by_key(|e| e.result.job.index);
    missing.sort_unstable();
    let mut label_counts = BTreeMap::new();
    for e in &jobs {
        for (l, c) in &e.result.label_counts {
            *label_counts.entry(l.clone()).or_insert(0) += c;
        }
    }
    SweepSummary {
        stitch_version: env!("CARGO_PKG_VERSION").into(),
        command: command.into(),
        config: cfg.clone(),
        shard,
        total_jobs: total,
        cpu_seconds: jobs.iter().map(|e| e.result.cpu_seconds()).sum(),
        scheduled_seconds: 0.0,
        threads: 0,
        load_average: None,
        steps: jobs.iter().map(|e| e.result.ramp_steps).sum(),
        jobs,
        missing,
        wall_seconds: wall,
        label_counts,
        reclassified: None,
    }
}

/// Read `DIR/summary.json`.
pub fn read_summary(dir: &Path) -> Result<SweepSummary> {
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path).map_err(|e| StitchError::io(&path, e))?;
    serde_json::from_str(&text).map_err(|e| {
        StitchError::parse(
            path.display().to_string(),
            format!("not a sweep summary: {e}"),
        )
    })
}

/// Combine sweep or shard directories `dirs` into `out` (`patterns.csv`,
/// `summary.json`). They must come from the same sweep and hold no job twice.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<SweepSummary> {
    if dirs.is_empty() {
        return Err(StitchError::invalid(
            "DIR",
            "give at least one sweep directory",
        ));
    }
    let mut cfg: Option<(SweepConfig, serde_json::Value, PathBuf)> = None;
    let mut entries: Vec<JobEntry> = Vec::new();
    let mut rows = Vec::new();
    let mut wall = 0.0;
    for d in dirs {
        let s = read_summary(d)?;
        let v = serde_json::to_value(&s.config)
            .map_err(|e| StitchError::invalid("summary", e.to_string()))?;
        match &cfg {
            None => cfg = Some((s.config.clone(), v, d.clone())),
            Some((_, v0, d0)) if *v0 != v => {
                return Err(StitchError::invalid(
                    "DIR",
                    format!(
                        "{} and {} come from different sweeps",
                        d0.display(),
                        d.display()
                    ),
                ));
            }
            _ => {}
        }
        wall += s.wall_seconds;
        for mut e in s.jobs {
            if let Some(other) = entries
                .iter()
                .find(|o| o.result.job.index == e.result.job.index)
            {
                return Err(StitchError::invalid(
                    "DIR",
                    format!(
                        "job {} appears twice ({} and {})",
                        e.result.job.index,
                        other.dir.display(),
                        d.join(&e.dir).display()
                    ),
                ));
            }
            let jd = d.join(&e.dir);
            rows.extend(patterns::read_rows(&jd.join("patterns.csv"))?);
            e.dir = std::fs::canonicalize(&jd).unwrap_or(jd);
            entries.push(e);
        }
    }
    let (cfg, _, _) = cfg.expect("at least one directory");
    let total = cfg.jobs().len();
    let missing: Vec<usize> = (0..total)
        .filter(|i| !entries.iter().any(|e| e.result.job.index == *i))
        .collect();
    rows.sort_by_key(|r| r.job);
    ensure_dir(out)?;
    let summary = summarize(&cfg, "merge", None, total, entries, missing, wall);
    patterns::write_rows(&out.join("patterns.csv"), &rows)?;
    write_json(&out.join("summary.json"), &summary)?;
    Ok(summary)
}

/// The directory of job entry `e` of the summary read from `dir`.
pub fn job_dir(dir: &Path, e: &JobEntry) -> PathBuf {
    if e.dir.is_absolute() {
        e.dir.clone()
    } else {
        dir.join(&e.dir)
    }
}
