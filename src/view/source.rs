//! Gathering what the viewer shows from a run's or a sweep job's directory: the
//! thread frames (the `.pvd`/`.vtp` series, or the checkpoints when no snapshot was
//! written), the contact record and the parameters.
//!
//! | directory            | frames from                                          | record                |
//! |----------------------|------------------------------------------------------|-----------------------|
//! | `stitch run --out D` | `D/thread.pvd`, else `D/checkpoint.json`             | `D/contact.csv`       |
//! | a sweep job `D`      | `D/{settle,ramp}/thread.pvd`, else their checkpoints | `D/ramp/contact.csv`  |

use crate::analysis::ContactRecord;
use crate::error::{Result, StitchError};
use crate::io::vtk::{PvdWriter, SnapshotFields, snapshot_fields};
use crate::sim::{Numerics, Simulation, checkpoint};
use crate::sweep::config::{Job, Vary};
use crate::units::{Dimensionless, Groups};
use std::path::{Path, PathBuf};

/// The colour fields of a frame, in the order they are stored: the scalar point data
/// of the VTK snapshots (see [`crate::io::vtk`]) and the speed `|u|` of the vertices.
pub const FIELDS: [&str; 7] = [
    "radius",
    "speed",
    "spin",
    "dissipation_total",
    "dissipation_stretch",
    "dissipation_bend",
    "dissipation_twist",
];

/// One thread snapshot.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Time.
    pub t: f64,
    /// Fall height `H^`: the height of the nozzle exit (vertex 1).
    pub h: f64,
    /// Belt speed `V^` (from the record, else the phase's checkpoint).
    pub v: f64,
    /// The file it was read from (relative to the viewed directory).
    pub source: String,
    /// Vertex positions, flattened `x0 y0 z0 x1 ...`.
    pub points: Vec<f64>,
    /// One array per entry of [`FIELDS`], each of one value per vertex.
    pub fields: Vec<Vec<f64>>,
}

impl Frame {
    /// Number of vertices.
    pub fn n(&self) -> usize {
        self.points.len() / 3
    }
}

/// What was viewed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SourceKind {
    /// The output directory of `stitch run` (or of any command writing the same files).
    Run,
    /// One job directory of `stitch sweep`.
    SweepJob,
}

impl SourceKind {
    /// A short name for the page.
    pub fn label(self) -> &'static str {
        match self {
            SourceKind::Run => "stitch run",
            SourceKind::SweepJob => "sweep job",
        }
    }
}

/// Limits of what is embedded.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewOptions {
    /// Most frames embedded: longer series are thinned evenly, the last frame kept
    /// (default 400).
    pub max_frames: usize,
    /// Most contact samples embedded: longer records keep every k-th (default 100,000).
    pub max_samples: usize,
    /// Field the page colours the thread by at first (default `radius`).
    pub field: String,
}

impl Default for ViewOptions {
    fn default() -> Self {
        ViewOptions {
            max_frames: 400,
            max_samples: 100_000,
            field: "radius".into(),
        }
    }
}

/// Everything the page shows.
#[derive(Clone, Debug)]
pub struct ViewData {
    pub kind: SourceKind,
    /// The directory, as given.
    pub source: String,
    /// The directory's name.
    pub title: String,
    /// Dimensionless groups (from `summary.json`, else from a checkpoint).
    pub groups: Option<Groups>,
    /// Nozzle diameter `d^`.
    pub nozzle_diameter: f64,
    /// `z_c` of the contact point.
    pub contact_height: f64,
    /// Coiling frequency measured by `stitch run` (its summary's `coil.omega`).
    pub coil_omega: Option<f64>,
    /// Further `(name, value)` lines for the page's parameter table.
    pub extra: Vec<(String, String)>,
    /// The contact record, thinned to at most `max_samples`.
    pub record: ContactRecord,
    /// Belt displacement `s(t) = int V dt` at each sample of `record` (integrated on
    /// the whole record, trapezoidal rule, from 0 at its first sample).
    pub belt_shift: Vec<f64>,
    /// Every k-th sample was kept.
    pub record_stride: usize,
    /// The frames embedded, in time order.
    pub frames: Vec<Frame>,
    /// Snapshots found in all (before thinning to `max_frames`).
    pub frames_found: usize,
    /// Remarks for the user (printed by the CLI, shown on the page).
    pub notes: Vec<String>,
}

fn read_json_value(path: &Path) -> Result<Option<serde_json::Value>> {
    if !path.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(path).map_err(|e| StitchError::io(path, e))?;
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| StitchError::parse(path.display(), e.to_string()))
}

/// A snapshot still to be read.
enum Pending {
    Vtp { t: f64, path: PathBuf },
    Checkpoint { path: PathBuf },
}

/// The snapshots of one phase directory (a run's, or a job's `settle`/`ramp`).
fn phase_snapshots(dir: &Path) -> Result<Vec<Pending>> {
    let pvd = dir.join("thread.pvd");
    if pvd.exists() {
        let w = PvdWriter::open(&pvd)?;
        let list: Vec<Pending> = w
            .entries()
            .iter()
            .map(|(t, f)| Pending::Vtp {
                t: *t,
                path: dir.join(f),
            })
            .collect();
        if !list.is_empty() {
            return Ok(list);
        }
    }
    let cp = dir.join("checkpoint.json");
    Ok(if cp.exists() {
        vec![Pending::Checkpoint { path: cp }]
    } else {
        Vec::new()
    })
}

/// Indices of at most `max` of `n` items, evenly spread, first and last kept.
fn thin(n: usize, max: usize) -> Vec<usize> {
    let max = max.max(2);
    if n <= max {
        return (0..n).collect();
    }
    let mut out: Vec<usize> = (0..max)
        .map(|k| ((k as f64) * (n - 1) as f64 / (max - 1) as f64).round() as usize)
        .collect();
    out.dedup();
    out
}

fn frame_from_arrays(
    t: f64,
    source: String,
    points: Vec<f64>,
    vel: &[f64],
    scalars: impl Fn(&str) -> Result<Vec<f64>>,
) -> Result<Frame> {
    let n = points.len() / 3;
    let speed: Vec<f64> = (0..n)
        .map(|i| (vel[3 * i].powi(2) + vel[3 * i + 1].powi(2) + vel[3 * i + 2].powi(2)).sqrt())
        .collect();
    let mut fields = Vec::with_capacity(FIELDS.len());
    for name in FIELDS {
        fields.push(if name == "speed" {
            speed.clone()
        } else {
            scalars(name)?
        });
    }
    let h = if n >= 2 { points[5] } else { f64::NAN };
    Ok(Frame {
        t,
        h,
        v: f64::NAN,
        source,
        points,
        fields,
    })
}

fn frame_from_vtp(t: f64, path: &Path, base: &Path) -> Result<Frame> {
    let a = super::vtp::read_vtp(path)?;
    let file = path.display().to_string();
    let points = a.get("Points", 3, &file)?.to_vec();
    let vel = a.get("velocity", 3, &file)?.to_vec();
    let rel = path
        .strip_prefix(base)
        .unwrap_or(path)
        .display()
        .to_string();
    frame_from_arrays(t, rel, points, &vel, |name| {
        Ok(a.get(name, 1, &file)?.to_vec())
    })
}

fn frame_from_sim(sim: &Simulation, source: String) -> Result<Frame> {
    let th = &sim.thread;
    let f: SnapshotFields = snapshot_fields(
        th,
        sim.model.mu,
        sim.model.twist_factor,
        sim.model.spin_penalty,
    );
    let points: Vec<f64> = th.pos.iter().flat_map(|p| p.0).collect();
    let vel: Vec<f64> = if th.vel.len() == th.pos.len() {
        th.vel.iter().flat_map(|p| p.0).collect()
    } else {
        vec![0.0; points.len()]
    };
    let n = th.n_vertices();
    let total: Vec<f64> = (0..n)
        .map(|i| f.dissipation_stretch[i] + f.dissipation_bend[i] + f.dissipation_twist[i])
        .collect();
    let mut frame = frame_from_arrays(sim.time, source, points, &vel, |name| {
        Ok(match name {
            "radius" => f.radius.clone(),
            "spin" => f.spin.clone(),
            "dissipation_total" => total.clone(),
            "dissipation_stretch" => f.dissipation_stretch.clone(),
            "dissipation_bend" => f.dissipation_bend.clone(),
            "dissipation_twist" => f.dissipation_twist.clone(),
            other => unreachable!("no field {other}"),
        })
    })?;
    frame.v = sim.belt.speed;
    Ok(frame)
}

/// `s_i = int_{t_0}^{t_i} V dt` by the trapezoidal rule.
pub fn belt_shift(rec: &ContactRecord) -> Vec<f64> {
    let mut s = Vec::with_capacity(rec.len());
    let mut acc = 0.0;
    for i in 0..rec.len() {
        if i > 0 {
            acc += 0.5 * (rec.v[i] + rec.v[i - 1]) * (rec.t[i] - rec.t[i - 1]);
        }
        s.push(acc);
    }
    s
}

/// The kind of directory `dir` is, or an error saying what it lacks.
fn kind_of(dir: &Path) -> Result<SourceKind> {
    if !dir.is_dir() {
        return Err(StitchError::invalid(
            "DIR",
            format!("{} is not a directory", dir.display()),
        ));
    }
    if dir.join("job.json").exists() {
        return Ok(SourceKind::SweepJob);
    }
    if dir.join("sweep.json").exists() || dir.join("jobs").is_dir() {
        let mut jobs: Vec<String> = std::fs::read_dir(dir.join("jobs"))
            .map(|it| {
                it.filter_map(|e| e.ok())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .collect()
            })
            .unwrap_or_default();
        jobs.sort();
        let example = jobs.first().map_or_else(
            || "DIR/jobs/job-000-...".to_string(),
            |j| dir.join("jobs").join(j).display().to_string(),
        );
        return Err(StitchError::invalid(
            "DIR",
            format!(
                "{} is a sweep: view one of its {} jobs, e.g. `stitch view {example}`",
                dir.display(),
                jobs.len()
            ),
        ));
    }
    if ["contact.csv", "thread.pvd", "checkpoint.json"]
        .iter()
        .any(|f| dir.join(f).exists())
    {
        return Ok(SourceKind::Run);
    }
    Err(StitchError::invalid(
        "DIR",
        format!(
            "{} holds neither the outputs of `stitch run` (contact.csv, thread.pvd, checkpoint.json) nor a sweep job (job.json)",
            dir.display()
        ),
    ))
}

/// Read everything the page shows from `dir` (see the module documentation).
pub fn gather(dir: &Path, opts: &ViewOptions) -> Result<ViewData> {
    if !FIELDS.contains(&opts.field.as_str()) {
        return Err(StitchError::invalid(
            "--field",
            format!("`{}` is none of {}", opts.field, FIELDS.join(", ")),
        ));
    }
    if opts.max_frames < 2 {
        return Err(StitchError::invalid("--max-frames", "must be at least 2"));
    }
    if opts.max_samples < 2 {
        return Err(StitchError::invalid("--max-samples", "must be at least 2"));
    }
    let kind = kind_of(dir)?;
    let phases: Vec<PathBuf> = match kind {
        SourceKind::Run => vec![dir.to_path_buf()],
        SourceKind::SweepJob => vec![dir.join("settle"), dir.join("ramp")],
    };
    let record_path = phases[phases.len() - 1].join("contact.csv");
    let mut notes = Vec::new();
    let full = if record_path.exists() {
        ContactRecord::read_csv(&record_path)?
    } else {
        notes.push(format!(
            "no contact record ({}): no trace nor contact point",
            record_path.display()
        ));
        ContactRecord::default()
    };
    let shift_full = belt_shift(&full);
    let stride = full.len().div_ceil(opts.max_samples).max(1);
    let mut record = ContactRecord::default();
    let mut belt_shift = Vec::new();
    for i in (0..full.len()).step_by(stride) {
        record.push(full.t[i], full.x[i], full.y[i], full.h[i], full.v[i]);
        belt_shift.push(shift_full[i]);
    }

    // The snapshots of every phase, then the ones kept.
    let mut pending = Vec::new();
    let mut from_checkpoints = false;
    for p in &phases {
        let list = phase_snapshots(p)?;
        from_checkpoints |= list.iter().any(|s| matches!(s, Pending::Checkpoint { .. }));
        pending.extend(list);
    }
    if pending.is_empty() {
        return Err(StitchError::invalid(
            "DIR",
            format!(
                "{} has no thread snapshot (thread.pvd) nor checkpoint: nothing to show",
                dir.display()
            ),
        ));
    }
    if from_checkpoints {
        notes.push(
            "no VTK series in some phase: its final checkpoint is shown instead (set output.snapshot_every to animate)"
                .into(),
        );
    }
    let frames_found = pending.len();
    let mut frames = Vec::new();
    for k in thin(pending.len(), opts.max_frames) {
        frames.push(match &pending[k] {
            Pending::Vtp { t, path } => frame_from_vtp(*t, path, dir)?,
            Pending::Checkpoint { path } => {
                let sim = checkpoint::load(path)?;
                let rel = path.strip_prefix(dir).unwrap_or(path).display().to_string();
                frame_from_sim(&sim, rel)?
            }
        });
    }
    if frames.len() < frames_found {
        notes.push(format!(
            "{} of {frames_found} snapshots embedded (--max-frames)",
            frames.len()
        ));
    }

    // Parameters: the last phase's checkpoint, and the run's summary.
    let cp = phases
        .iter()
        .rev()
        .map(|p| p.join("checkpoint.json"))
        .find(|p| p.exists());
    let sim = cp.as_deref().map(checkpoint::load).transpose()?;
    let (mut groups, nozzle_diameter, contact_height) = match &sim {
        Some(s) => (
            Some(
                Dimensionless {
                    diameter: s.nozzle.diameter,
                    flow_rate: s.nozzle.flow_rate(),
                    gamma: s.model.gamma,
                }
                .groups(),
            ),
            s.nozzle.diameter,
            s.numerics.contact_height,
        ),
        None => {
            let f = &frames[0];
            let d = if f.n() >= 2 {
                2.0 * f.fields[0][1]
            } else {
                0.1
            };
            (None, d, Numerics::default().contact_height)
        }
    };
    let mut coil_omega = None;
    let mut extra = Vec::new();
    match kind {
        SourceKind::Run => {
            if let Some(s) = read_json_value(&dir.join("summary.json"))? {
                if let Ok(g) = serde_json::from_value::<Groups>(s["groups"].clone()) {
                    groups = Some(g);
                }
                coil_omega = s["coil"]["omega"].as_f64();
                if let Some(c) = s["command"].as_str() {
                    extra.push(("command".into(), c.to_string()));
                }
            }
        }
        SourceKind::SweepJob => {
            let path = dir.join("job.json");
            let text = std::fs::read_to_string(&path).map_err(|e| StitchError::io(&path, e))?;
            let job: Job = serde_json::from_str(&text)
                .map_err(|e| StitchError::parse(path.display(), e.to_string()))?;
            let (what, fixed) = match job.vary {
                Vary::H => ("Ĥ", "V̂"),
                Vary::V => ("V̂", "Ĥ"),
            };
            extra.push(("job".into(), job.index.to_string()));
            extra.push((
                "ramp".into(),
                format!("{what} {} → {} at {fixed} = {}", job.from, job.to, job.at),
            ));
            extra.push((format!("d{what}/dt"), format!("{:e}", job.rate)));
            if let Some(r) = read_json_value(&dir.join("result.json"))?
                && let Some(st) = r["status"].as_str()
            {
                extra.push(("status".into(), st.to_string()));
            }
        }
    }

    // Each frame's belt speed: the record's nearest sample when the frame lies within
    // it, else the value its phase's checkpoint holds.
    let dt = if record.len() >= 2 {
        (record.t[record.len() - 1] - record.t[0]) / (record.len() - 1) as f64
    } else {
        0.0
    };
    let mut phase_v: Vec<Option<f64>> = vec![None; phases.len()];
    for f in frames.iter_mut() {
        if f.v.is_finite() {
            continue;
        }
        if !record.is_empty() && f.t >= record.t[0] - dt && f.t <= record.t[record.len() - 1] + dt {
            let i = record.t.partition_point(|&t| t < f.t).min(record.len() - 1);
            let j = if i > 0 && (record.t[i - 1] - f.t).abs() < (record.t[i] - f.t).abs() {
                i - 1
            } else {
                i
            };
            f.v = record.v[j];
            continue;
        }
        let k = if kind == SourceKind::SweepJob && f.source.starts_with("ramp") {
            1
        } else {
            0
        };
        if phase_v[k].is_none() {
            let cp = phases[k].join("checkpoint.json");
            phase_v[k] = Some(if cp.exists() {
                checkpoint::load(&cp)?.belt.speed
            } else {
                sim.as_ref().map_or(0.0, |s| s.belt.speed)
            });
        }
        f.v = phase_v[k].unwrap_or(0.0);
    }
    for f in frames.iter_mut() {
        if !f.h.is_finite() {
            f.h = record.h.first().copied().unwrap_or(0.0);
        }
    }
    let title = dir
        .canonicalize()
        .ok()
        .as_deref()
        .and_then(Path::file_name)
        .map_or_else(
            || dir.display().to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
    Ok(ViewData {
        kind,
        source: dir.display().to_string(),
        title,
        groups,
        nozzle_diameter,
        contact_height,
        coil_omega,
        extra,
        record,
        belt_shift,
        record_stride: stride,
        frames,
        frames_found,
        notes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_ends_and_spreads_evenly() {
        assert_eq!(thin(5, 10), vec![0, 1, 2, 3, 4]);
        assert_eq!(thin(11, 3), vec![0, 5, 10]);
        let k = thin(1000, 7);
        assert_eq!(k.len(), 7);
        assert_eq!((k[0], k[6]), (0, 999));
        let gaps: Vec<usize> = k.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(gaps.iter().all(|&g| g == 166 || g == 167), "{gaps:?}");
    }

    #[test]
    fn belt_shift_integrates_the_belt_speed() {
        let mut rec = ContactRecord::default();
        // V = 0.1 + 0.01 t is integrated exactly by the trapezoidal rule.
        for i in 0..=20 {
            let t = 5.0 + 0.5 * i as f64;
            rec.push(t, 0.0, 0.0, 1.0, 0.1 + 0.01 * t);
        }
        let s = belt_shift(&rec);
        let want = |t: f64| 0.1 * (t - 5.0) + 0.005 * (t * t - 25.0);
        for i in 0..rec.len() {
            assert!(
                (s[i] - want(rec.t[i])).abs() < 1e-14,
                "{} {}",
                s[i],
                want(rec.t[i])
            );
        }
    }
}
