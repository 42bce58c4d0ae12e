//! One gallery case in its own directory, resumable at any point:
//!
//! ```text
//! NN-label/case.json          the case, the base scenario, the stitch version (a
//!                             different case here is an error)
//!          settle/ approach/  the phases before the record (checkpoints; config.toml)
//!          hold/              the classified record (contact.csv)
//!          film/              the filmed record and its snapshots (thread.pvd)
//!          analysis.json, spectra.csv, spectra.png, trace.png, nozzle.png,
//!          thread.png, animation.gif (and its last frame, animation.png), viewer.html
//!          result.json        label, timings (written last: marks the case finished)
//! ```
//!
//! Each phase is a phase of a sweep job ([`crate::sweep::job`]): an interrupted phase
//! continues from its last checkpoint, so a finished case is the same, bit for bit, as
//! an uninterrupted one.

use super::config::{Case, GalleryConfig, Phase};
use crate::analysis::coiling::OmegaC;
use crate::analysis::record::ContactRecord;
use crate::analysis::report::{self, OmegaCInfo, analyze};
use crate::analysis::{Analysis, Label};
use crate::drive::Progress;
use crate::drive::runner::RunStats;
use crate::error::{Result, StitchError};
use crate::io::{ensure_dir, write_json};
use crate::plot::analysis::{plot_nozzle, plot_spectra, plot_trace, trace_span};
use crate::plot::animation::{AnimationOptions, write_animation};
use crate::plot::thread::thread_view;
use crate::scenario::Scenario;
use crate::sim::{Simulation, checkpoint};
use crate::sweep::job::phase;
use crate::view::{ViewOptions, gather, write_viewer};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// `case.json`: what the case is and what made it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CaseSpec {
    /// Version of stitch that started the case.
    pub stitch_version: String,
    /// The command that started it (`gallery`).
    pub command: String,
    /// Position in the gallery file.
    pub index: usize,
    /// The case as given in the gallery file.
    pub case: Case,
    /// The gallery's base scenario (fluid, numerics, outputs).
    pub base: Scenario,
    /// Snapshot period of the film.
    pub frame_every: f64,
}

/// Timings and counters of one phase.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PhaseResult {
    /// The phase's name (its directory, [`Phase::dir`]).
    pub phase: String,
    /// Steps taken (this invocation's, when resumed).
    pub steps: u64,
    /// Wall time of the phase, in seconds (this invocation's, when resumed).
    pub wall_seconds: f64,
    /// Mean vertex count of the thread.
    pub mean_vertices: f64,
    /// Whether the phase was resumed from a checkpoint.
    pub resumed: bool,
    /// `H^` at the end of the phase.
    pub end_h: f64,
    /// `V^` at the end of the phase.
    pub end_v: f64,
}

/// `result.json` of a case.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CaseResult {
    /// Position in the gallery file.
    pub index: usize,
    /// The case's directory name.
    pub dir: String,
    /// The case as given in the gallery file.
    pub case: Case,
    /// The label of the hold's record (the most frequent window label).
    pub label: Label,
    /// Fraction of the hold's windows classified as `label`.
    pub label_fraction: f64,
    /// Number of windows per label name.
    pub label_counts: BTreeMap<String, usize>,
    /// Whether `label` is the case's label.
    pub matches: bool,
    /// The windows' median `Omega^_c` (null when none was used).
    pub omega_c: Option<f64>,
    /// A failed step's message (the record up to it is analysed).
    pub failure: Option<String>,
    /// Timings and counters of each phase run, in order.
    pub phases: Vec<PhaseResult>,
    /// Steps of all phases (this invocation's, for resumed phases).
    pub steps: u64,
    /// Wall time of all phases, in seconds (this invocation's, for resumed phases).
    pub wall_seconds: f64,
    /// Wall time of the pictures, the animation and the 3D page.
    pub picture_seconds: f64,
    /// Time the case's thread spent on a CPU, in seconds (run and pictures, this
    /// invocation's): on a busy machine the wall times overstate the cost (Linux;
    /// null elsewhere).
    pub cpu_seconds: Option<f64>,
    /// Time the case's thread spent waiting for a CPU, in seconds (run and pictures,
    /// this invocation's; Linux, null elsewhere).
    pub wait_seconds: Option<f64>,
    /// Frames of the animation.
    pub frames: usize,
}

/// Seconds this thread has spent on a CPU and waiting for one
/// (`/proc/thread-self/schedstat`, Linux).
fn thread_times() -> Option<(f64, f64)> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let mut f = s.split_whitespace().map(|v| v.parse::<f64>().ok());
    Some((f.next()?? * 1e-9, f.next()?? * 1e-9))
}

fn read_json<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T> {
    let text = std::fs::read_to_string(path).map_err(|e| StitchError::io(path, e))?;
    serde_json::from_str(&text)
        .map_err(|e| StitchError::parse(path.display().to_string(), e.to_string()))
}

/// A finished case's result, if `dir` holds one.
pub fn finished(dir: &Path) -> Result<Option<CaseResult>> {
    let p = dir.join("result.json");
    if p.exists() {
        Ok(Some(read_json(&p)?))
    } else {
        Ok(None)
    }
}

/// Steps of `case` (for the progress report).
pub fn steps_of(cfg: &GalleryConfig, case: &Case) -> u64 {
    (case.duration() / cfg.base.numerics.h).round() as u64
}

fn check_spec(dir: &Path, spec: &CaseSpec) -> Result<()> {
    let path = dir.join("case.json");
    if path.exists() {
        let old: serde_json::Value = read_json(&path)?;
        let now =
            serde_json::to_value(spec).map_err(|e| StitchError::invalid("case", e.to_string()))?;
        if old != now {
            let version = old["stitch_version"].as_str().unwrap_or("?");
            return Err(StitchError::invalid(
                "--out",
                format!(
                    "{} holds a different case (or one run by stitch {version}); use a new \
                     output directory or delete it",
                    dir.display()
                ),
            ));
        }
        return Ok(());
    }
    write_json(&path, spec)
}

/// Run (or continue) case number `index` of `cfg` in `dir`, then draw its pictures.
pub fn run_case(
    cfg: &GalleryConfig,
    index: usize,
    dir: &Path,
    omega_c: &(OmegaC, OmegaCInfo),
    progress: Progress,
    budget: Option<u64>,
) -> Result<Option<CaseResult>> {
    let case = &cfg.cases[index];
    let times0 = thread_times();
    ensure_dir(dir)?;
    let spec = CaseSpec {
        stitch_version: env!("CARGO_PKG_VERSION").into(),
        command: "gallery".into(),
        index,
        case: case.clone(),
        base: cfg.base.clone(),
        frame_every: cfg.frame_every,
    };
    check_spec(dir, &spec)?;
    let mut budget = budget;
    let mut phases = Vec::new();
    let mut records: Vec<ContactRecord> = Vec::new();
    let mut failure = None;
    let mut sim: Option<Simulation> = None;
    let order: &[Phase] = if case.start.is_some() {
        &[Phase::Settle, Phase::Approach, Phase::Hold, Phase::Film]
    } else {
        &[Phase::Settle, Phase::Hold, Phase::Film]
    };
    for &ph in order {
        let sc = cfg.scenario(case, ph)?;
        let pdir = dir.join(ph.dir());
        ensure_dir(&pdir)?;
        let cfg_path = pdir.join("config.toml");
        if !cfg_path.exists() {
            let text = toml::to_string(&sc)
                .map_err(|e| StitchError::invalid("scenario", e.to_string()))?;
            std::fs::write(&cfg_path, text).map_err(|e| StitchError::io(&cfg_path, e))?;
        }
        let keep = matches!(ph, Phase::Hold | Phase::Film);
        let prev = sim.take();
        let (s, rec, done) = phase(
            &sc,
            &pdir,
            || match prev {
                Some(s) => Ok(s),
                None => sc.build(),
            },
            keep,
            progress,
            &mut budget,
        )?;
        if !pdir.join("done.json").exists() {
            return Ok(None); // interrupted by the step budget
        }
        phases.push(phase_result(
            ph,
            &done.stats,
            done.resumed,
            done.end_h,
            done.end_v,
        ));
        if keep {
            records.push(rec);
        }
        if let Some(f) = &done.stats.failure {
            failure = Some(format!("{}: {f}", ph.dir()));
            break;
        }
        sim = Some(s);
    }
    let hold = records.first().cloned().unwrap_or_default();
    let params = cfg.analysis.params();
    let t0 = std::time::Instant::now();
    let hold_csv = dir.join("hold/contact.csv");
    let (an, spectra) = if hold.len() >= params.window {
        let (an, sp) = analyze(
            &hold,
            &params,
            &omega_c.0,
            omega_c.1.clone(),
            &hold_csv.display().to_string(),
        )?;
        (Some(an), Some(sp))
    } else {
        failure.get_or_insert_with(|| "the hold recorded too few samples".into());
        (None, None)
    };
    if let (Some(an), Some(sp)) = (&an, &spectra) {
        report::write_json(&dir.join("analysis.json"), an)?;
        report::write_spectra_csv(&dir.join("spectra.csv"), an, sp)?;
        plot_spectra(&dir.join("spectra.png"), an, sp, &omega_c.0)?;
        let n = hold.len();
        plot_trace(
            &dir.join("trace.png"),
            &hold,
            trace_span(&hold, params.window),
            &format!("{}: trace on the belt", title(case)),
        )?;
        plot_nozzle(
            &dir.join("nozzle.png"),
            &hold,
            n.saturating_sub(params.window)..n,
            &format!(
                "{}: contact point in the nozzle frame (last window)",
                title(case)
            ),
        )?;
    }
    let mut frames = 0;
    let film_dir = dir.join(Phase::Film.dir());
    if failure.is_none() {
        let last = checkpoint::load(&film_dir.join("checkpoint.json"))?;
        thread_view(
            &dir.join("thread.png"),
            &last.thread,
            &format!(
                "{}: thread at t = {:.1} (H\u{302} = {:.3}, V\u{302} = {:.3})",
                title(case),
                last.time,
                last.height(),
                last.belt.speed
            ),
        )?;
        let opts = ViewOptions::default();
        write_viewer(&film_dir, Some(&dir.join("viewer.html")), &opts)?;
        let data = gather(
            &film_dir,
            &ViewOptions {
                max_frames: usize::MAX,
                ..opts
            },
        )?;
        let mut trace = hold.clone();
        if let Some(f) = records.get(1) {
            for i in 0..f.len() {
                trace.push(f.t[i], f.x[i], f.y[i], f.h[i], f.v[i]);
            }
        }
        frames = write_animation(
            &dir.join("animation.gif"),
            &data.frames,
            &trace,
            &AnimationOptions {
                title: title(case),
                poster: Some(dir.join("animation.png")),
                ..AnimationOptions::default()
            },
        )?;
    }
    let picture_seconds = t0.elapsed().as_secs_f64();
    let mut result = summarize(
        index,
        dir,
        case,
        an.as_ref(),
        failure,
        phases,
        picture_seconds,
        frames,
    );
    if let (Some(a), Some(b)) = (times0, thread_times()) {
        result.cpu_seconds = Some(b.0 - a.0);
        result.wait_seconds = Some(b.1 - a.1);
    }
    write_json(&dir.join("result.json"), &result)?;
    Ok(Some(result))
}

/// The case's title: its label in words.
pub fn title(case: &Case) -> String {
    if let Some(t) = &case.title {
        return t.clone();
    }
    let t = case.label.name().replace('_', " ");
    match &case.variant {
        Some(v) => format!("{t} ({v})"),
        None => t,
    }
}

fn phase_result(ph: Phase, s: &RunStats, resumed: bool, end_h: f64, end_v: f64) -> PhaseResult {
    PhaseResult {
        phase: ph.dir().into(),
        steps: s.steps,
        wall_seconds: s.wall_seconds,
        mean_vertices: s.mean_vertices,
        resumed,
        end_h,
        end_v,
    }
}

#[allow(clippy::too_many_arguments)]
fn summarize(
    index: usize,
    dir: &Path,
    case: &Case,
    an: Option<&Analysis>,
    failure: Option<String>,
    phases: Vec<PhaseResult>,
    picture_seconds: f64,
    frames: usize,
) -> CaseResult {
    let mut oc: Vec<f64> = an
        .map(|a| a.windows.iter().filter_map(|w| w.omega_c).collect())
        .unwrap_or_default();
    oc.sort_by(f64::total_cmp);
    let label = an.map_or(Label::Unclassified, |a| a.label);
    CaseResult {
        index,
        dir: dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        case: case.clone(),
        label,
        label_fraction: an.map_or(0.0, |a| a.label_fraction),
        label_counts: an.map(|a| a.label_counts.clone()).unwrap_or_default(),
        matches: an.is_some() && failure.is_none() && label == case.label,
        omega_c: oc.get(oc.len() / 2).copied(),
        failure,
        steps: phases.iter().map(|p| p.steps).sum(),
        wall_seconds: phases.iter().map(|p| p.wall_seconds).sum(),
        phases,
        picture_seconds,
        cpu_seconds: None,
        wait_seconds: None,
        frames,
    }
}
