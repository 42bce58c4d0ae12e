//! From a sweep's table to a phase diagram: label regions along each ramp (where
//! the boundaries are), one example window per pattern, and the agreement between
//! two sweeps (e.g. two disturbance sizes).

use super::{JobEntry, PatternRow, Vary};
use crate::analysis::Label;
use crate::error::{Result, StitchError};
use crate::io::fmt_float;
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

/// A run of consecutive windows of one job with the same label.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Region {
    /// The job's index.
    pub job: usize,
    /// The control the job varies (`h` or `v`).
    pub vary: Vary,
    /// The fixed control's value.
    pub at: f64,
    /// The label of every window of the region.
    pub label: Label,
    /// The varied control at the first window (window mean).
    pub from: f64,
    /// The varied control at the last window (window mean).
    pub to: f64,
    /// Number of windows.
    pub windows: usize,
}

/// The label regions along every job (rows grouped by job, in time order).
pub fn regions(rows: &[PatternRow], jobs: &[JobEntry]) -> Vec<Region> {
    let mut out: Vec<Region> = Vec::new();
    for e in jobs {
        let j = &e.result.job;
        let control = |r: &PatternRow| match j.vary {
            Vary::H => r.h,
            Vary::V => r.v,
        };
        let mut cur: Option<Region> = None;
        for r in rows.iter().filter(|r| r.job == j.index) {
            match cur.as_mut() {
                Some(c) if c.label == r.label => {
                    c.to = control(r);
                    c.windows += 1;
                }
                _ => {
                    out.extend(cur.take());
                    cur = Some(Region {
                        job: j.index,
                        vary: j.vary,
                        at: j.at,
                        label: r.label,
                        from: control(r),
                        to: control(r),
                        windows: 1,
                    });
                }
            }
        }
        out.extend(cur);
    }
    out
}

/// Write `regions.csv` (`job,vary,at,label,from,to,windows`).
pub fn write_regions(path: &Path, regions: &[Region]) -> Result<()> {
    let mut s = String::from("job,vary,at,label,from,to,windows\n");
    for r in regions {
        let vary = match r.vary {
            Vary::H => "h",
            Vary::V => "v",
        };
        s += &format!(
            "{},{vary},{},{},{},{},{}\n",
            r.job,
            fmt_float(r.at),
            r.label,
            fmt_float(r.from),
            fmt_float(r.to),
            r.windows
        );
    }
    let mut f = std::fs::File::create(path).map_err(|e| StitchError::io(path, e))?;
    f.write_all(s.as_bytes())
        .map_err(|e| StitchError::io(path, e))
}

/// One example window of a pattern.
#[derive(Clone, Debug, Serialize)]
pub struct Example {
    /// The pattern.
    pub label: Label,
    /// `H^` of the window (its mean).
    pub h: f64,
    /// `V^` of the window (its mean).
    pub v: f64,
    /// The job it comes from.
    pub job: usize,
    /// Start time of the window in the job's record.
    pub t_start: f64,
    /// Windows in the region it was taken from.
    pub region_windows: usize,
}

/// For every label present: the middle window of its longest region.
pub fn examples(rows: &[PatternRow], regions: &[Region]) -> Vec<Example> {
    let mut best: BTreeMap<Label, &Region> = BTreeMap::new();
    for r in regions {
        let e = best.entry(r.label).or_insert(r);
        if r.windows > e.windows {
            *e = r;
        }
    }
    best.values()
        .filter_map(|reg| {
            let in_region: Vec<&PatternRow> = rows
                .iter()
                .filter(|r| r.job == reg.job && r.label == reg.label)
                .filter(|r| {
                    let c = match reg.vary {
                        Vary::H => r.h,
                        Vary::V => r.v,
                    };
                    let (lo, hi) = (reg.from.min(reg.to), reg.from.max(reg.to));
                    c >= lo && c <= hi
                })
                .collect();
            let r = in_region.get(in_region.len() / 2)?;
            Some(Example {
                label: reg.label,
                h: r.h,
                v: r.v,
                job: r.job,
                t_start: r.t_start,
                region_windows: reg.windows,
            })
        })
        .collect()
}

/// Agreement of two sweeps' labels, window by window (matched by job and start time
/// to 1e-3).
#[derive(Clone, Debug, Serialize)]
pub struct Agreement {
    /// Windows present in both sweeps.
    pub compared: usize,
    /// Of those, windows with the same label.
    pub same: usize,
    /// `same / compared` (0 when nothing compares).
    pub fraction: f64,
    /// Windows of each label in the first sweep and how many the second labels alike.
    pub per_label: BTreeMap<String, (usize, usize)>,
}

/// Compare `a` with `b`.
pub fn compare(a: &[PatternRow], b: &[PatternRow]) -> Agreement {
    // Window start times agree to rounding (time refinement may differ between runs).
    let key = |r: &PatternRow| (r.job, (r.t_start * 1e3).round() as i64);
    let index: BTreeMap<_, &PatternRow> = b.iter().map(|r| (key(r), r)).collect();
    let (mut compared, mut same) = (0, 0);
    let mut per_label: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    for r in a {
        if let Some(o) = index.get(&key(r)) {
            compared += 1;
            let e = per_label.entry(r.label.name().to_string()).or_default();
            e.0 += 1;
            if o.label == r.label {
                same += 1;
                e.1 += 1;
            }
        }
    }
    Agreement {
        compared,
        same,
        fraction: same as f64 / compared.max(1) as f64,
        per_label,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::{Job, JobResult, Status};

    fn row(job: usize, h: f64, label: Label) -> PatternRow {
        PatternRow {
            h,
            v: 0.02,
            label,
            omega_x1: None,
            omega_y1: None,
            omega_c: None,
            job,
            t_start: h * 100.0,
            score: None,
            kind: None,
        }
    }

    #[test]
    fn regions_examples_and_agreement() {
        let job = Job {
            index: 0,
            vary: Vary::H,
            at: 0.02,
            from: 0.5,
            to: 1.0,
            rate: 1e-3,
        };
        let entry = JobEntry {
            dir: "j".into(),
            result: JobResult {
                job,
                status: Status::Done,
                failure: None,
                ramp_steps: 0,
                ramp_wall_seconds: 0.0,
                settle_wall_seconds: 0.0,
                ramp_cpu_seconds: 0.0,
                settle_cpu_seconds: 0.0,
                mean_vertices: 0.0,
                resumed: false,
                end_h: 1.0,
                end_v: 0.02,
                windows: 5,
                label_counts: BTreeMap::new(),
            },
        };
        let m = Label::Meanders;
        let t = Label::TranslatedCoiling;
        let rows = vec![
            row(0, 0.5, m),
            row(0, 0.6, m),
            row(0, 0.7, t),
            row(0, 0.8, t),
            row(0, 0.9, t),
        ];
        let reg = regions(&rows, &[entry]);
        assert_eq!(reg.len(), 2);
        assert_eq!((reg[0].from, reg[0].to, reg[0].windows), (0.5, 0.6, 2));
        assert_eq!((reg[1].from, reg[1].to, reg[1].windows), (0.7, 0.9, 3));
        let ex = examples(&rows, &reg);
        assert_eq!(ex.len(), 2);
        let tc = ex.iter().find(|e| e.label == t).unwrap();
        assert_eq!(tc.h, 0.8);
        let mut other = rows.clone();
        other[2].label = m;
        let a = compare(&rows, &other);
        assert_eq!((a.compared, a.same), (5, 4));
        assert_eq!(a.per_label["translated_coiling"], (3, 2));
    }
}
