//! The phase-diagram report of a sweep (or merged) directory (`stitch phase-diagram`,
//! without its pictures): label regions (`regions.csv`), one example window per
//! pattern, the failed jobs, the agreement with a second sweep, and
//! `phase_diagram.json` ([`DiagramSummary`]). The pictures are drawn from the
//! returned [`DiagramReport`] by the caller.

use super::diagram::{self, Agreement, Example, Region};
use super::{PatternRow, Status, SweepConfig, SweepSummary, job_dir, patterns, read_summary};
use crate::analysis::coiling::CoilingCurve;
use crate::analysis::record::ContactRecord;
use crate::error::Result;
use crate::io::write_json;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// A job that failed, where it stopped.
#[derive(Clone, Debug, Serialize)]
pub struct Failure {
    /// Job number.
    pub job: usize,
    /// `H^` reached.
    pub h: f64,
    /// `V^` reached.
    pub v: f64,
    /// The failing step's message.
    pub failure: String,
}

/// `phase_diagram.json`.
#[derive(Clone, Debug, Serialize)]
pub struct DiagramSummary {
    /// `stitch` version.
    pub stitch_version: &'static str,
    /// The command that wrote the file: `"phase-diagram"`.
    pub command: &'static str,
    /// The sweep's configuration (as in its `summary.json`).
    pub config: SweepConfig,
    /// The coiling curve drawn and used for the examples (the `--coiling` given, or
    /// the sweep's own), if any.
    pub coiling: Option<PathBuf>,
    /// The sweep directory compared with (`--compare`), if any.
    pub compare: Option<PathBuf>,
    /// The sweep's name.
    pub sweep: String,
    /// Windows of every job present.
    pub windows: usize,
    /// Jobs present.
    pub jobs: usize,
    /// Jobs of the sweep missing from the directory.
    pub missing_jobs: Vec<usize>,
    /// One example per pattern.
    pub examples: Vec<Example>,
    /// The failed jobs.
    pub failures: Vec<Failure>,
    /// Label regions along every job.
    pub regions: Vec<Region>,
    /// Agreement with the sweep given to compare with.
    pub agreement: Option<Agreement>,
    /// Windows per label over the diagram.
    pub label_counts: std::collections::BTreeMap<String, usize>,
    /// Unclassified windows per kind (`analysis::Kind`; windows of tables written
    /// before kinds, under `"unknown"`).
    pub kind_counts: std::collections::BTreeMap<String, usize>,
    /// Wall time of the sweep (sum over shards for a merge, s).
    pub wall_seconds: f64,
    /// Ramp steps per second of wall time.
    pub steps_per_second: f64,
}

/// Everything the pictures of a phase diagram need, with the summary written.
#[derive(Clone, Debug)]
pub struct DiagramReport {
    /// The sweep's summary (`DIR/summary.json`).
    pub sweep: SweepSummary,
    /// Its windows (`DIR/patterns.csv`).
    pub rows: Vec<PatternRow>,
    /// The coiling curve drawn underneath, if any.
    pub curve: Option<CoilingCurve>,
    /// The written `phase_diagram.json`.
    pub summary: DiagramSummary,
    /// Each example's window of its job's record, in the order of `summary.examples`.
    pub example_windows: Vec<(Example, ContactRecord)>,
}

/// The report of the sweep in `dir`: writes `dir/regions.csv` and
/// `dir/phase_diagram.json`. `coiling` overrides the sweep's own coiling curve;
/// `compare` names a second sweep of the same jobs whose labels are compared window
/// by window.
pub fn build(dir: &Path, coiling: Option<&Path>, compare: Option<&Path>) -> Result<DiagramReport> {
    let s = read_summary(dir)?;
    let rows = patterns::read_rows(&dir.join("patterns.csv"))?;
    let regions = diagram::regions(&rows, &s.jobs);
    let examples = diagram::examples(&rows, &regions);
    let failures: Vec<Failure> = s
        .jobs
        .iter()
        .filter(|e| e.result.status == Status::Failed)
        .map(|e| Failure {
            job: e.result.job.index,
            h: e.result.end_h,
            v: e.result.end_v,
            failure: e.result.failure.clone().unwrap_or_default(),
        })
        .collect();
    let curve_path: Option<PathBuf> = coiling.map(Path::to_path_buf).or(s.config.coiling.clone());
    let curve = curve_path
        .as_ref()
        .map(CoilingCurve::read_csv)
        .transpose()?;
    diagram::write_regions(&dir.join("regions.csv"), &regions)?;
    let window = s.config.analysis.window;
    let mut example_windows = Vec::new();
    for ex in &examples {
        let Some(e) = s.jobs.iter().find(|e| e.result.job.index == ex.job) else {
            continue;
        };
        let rec = ContactRecord::read_csv(job_dir(dir, e).join("ramp/contact.csv"))?;
        let i0 = rec.t.partition_point(|&t| t < ex.t_start - 1e-9);
        example_windows.push((ex.clone(), rec.slice(i0..i0 + window)));
    }
    let agreement = match compare {
        Some(d) => {
            let other = patterns::read_rows(&d.join("patterns.csv"))?;
            Some(diagram::compare(&rows, &other))
        }
        None => None,
    };
    let mut label_counts = std::collections::BTreeMap::new();
    let mut kind_counts = std::collections::BTreeMap::new();
    for r in &rows {
        *label_counts.entry(r.label.name().to_string()).or_insert(0) += 1;
        if r.label == crate::analysis::Label::Unclassified {
            let k = r.kind.map_or("unknown", crate::analysis::Kind::name);
            *kind_counts.entry(k.to_string()).or_insert(0) += 1;
        }
    }
    let summary = DiagramSummary {
        stitch_version: env!("CARGO_PKG_VERSION"),
        command: "phase-diagram",
        config: s.config.clone(),
        coiling: curve_path.clone(),
        compare: compare.map(Path::to_path_buf),
        sweep: s.config.name.clone(),
        windows: rows.len(),
        jobs: s.jobs.len(),
        missing_jobs: s.missing.clone(),
        examples,
        failures,
        regions,
        agreement,
        label_counts,
        kind_counts,
        wall_seconds: s.wall_seconds,
        steps_per_second: s.steps as f64 / s.wall_seconds.max(1e-9),
    };
    write_json(&dir.join("phase_diagram.json"), &summary)?;
    Ok(DiagramReport {
        sweep: s,
        rows,
        curve,
        summary,
        example_windows,
    })
}
