//! Classify a recorded sweep again without running a step (`stitch sweep FILE --out
//! DIR --reclassify`, `stitch phase-diagram DIR --reclassify`): every job whose ramp
//! has finished is analysed again from its `ramp/contact.csv` with this version's
//! classifier and the sweep's own analysis settings and coiling curve; the jobs'
//! `result.json` and `patterns.csv`, and the sweep's `patterns.csv` and
//! `summary.json`, are rewritten. Jobs that have not finished are left as they are
//! and listed as missing. The run statistics of the summary (wall and CPU times,
//! threads, load) are those of the run that recorded the jobs.
//!
//! The sweep must be the one recorded in `DIR/sweep.json` (the same configuration,
//! whatever the version that ran it: the records are what they are, only their labels
//! change), and every job directory must hold its job.

use super::config::SweepConfig;
use super::job::reclassify_job;
use super::{JobEntry, JobOutcome, SweepOptions, SweepSummary, omega_c_of, patterns, summarize};
use crate::error::{Result, StitchError};
use crate::io::write_json;
use std::path::{Path, PathBuf};

/// The configuration recorded in `out/sweep.json` (the version and command stamps
/// removed; fields added since take their defaults).
pub fn recorded_config(out: &Path) -> Result<SweepConfig> {
    let path = out.join("sweep.json");
    if !path.exists() {
        return Err(StitchError::invalid(
            "--reclassify",
            format!("{} has no sweep.json: not a sweep directory", out.display()),
        ));
    }
    let text = std::fs::read_to_string(&path).map_err(|e| StitchError::io(&path, e))?;
    let mut v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| StitchError::parse(path.display().to_string(), e.to_string()))?;
    if let Some(o) = v.as_object_mut() {
        o.remove("command");
        o.remove("stitch_version");
    }
    serde_json::from_value(v).map_err(|e| {
        StitchError::parse(
            path.display().to_string(),
            format!("not a sweep configuration: {e}"),
        )
    })
}

/// The fields of `a` and `b` that differ (top-level keys of their JSON forms, and one
/// level below for `base`), for the refusal's message.
fn differences(a: &SweepConfig, b: &SweepConfig) -> Vec<String> {
    let (Ok(va), Ok(vb)) = (serde_json::to_value(a), serde_json::to_value(b)) else {
        return vec!["(unreadable)".into()];
    };
    let mut out = Vec::new();
    let (Some(oa), Some(ob)) = (va.as_object(), vb.as_object()) else {
        return out;
    };
    for (k, x) in oa {
        let y = ob.get(k);
        if y == Some(x) {
            continue;
        }
        match (x.as_object(), y.and_then(|y| y.as_object())) {
            (Some(xa), Some(yb)) if k == "base" => {
                for (k2, x2) in xa {
                    match (x2.as_object(), yb.get(k2).and_then(|y| y.as_object())) {
                        (Some(xa2), Some(yb2)) => {
                            for (k3, x3) in xa2 {
                                if yb2.get(k3) != Some(x3) {
                                    out.push(format!("base.{k2}.{k3}"));
                                }
                            }
                        }
                        _ if yb.get(k2) != Some(x2) => out.push(format!("base.{k2}")),
                        _ => {}
                    }
                }
            }
            _ => out.push(k.clone()),
        }
    }
    out.sort();
    out
}

/// Re-classify the sweep `cfg` recorded in `out` (see the module documentation). The
/// configuration must be the recorded one: otherwise a one-line error names the
/// fields that differ. `opts.shard` restricts it to a shard's jobs, `opts.jobs` sets
/// the threads, `opts.observer` is told about each job; no step is run.
pub fn reclassify(cfg: &SweepConfig, out: &Path, opts: &SweepOptions) -> Result<SweepSummary> {
    let recorded = recorded_config(out)?;
    let diff = differences(cfg, &recorded);
    if !diff.is_empty() {
        return Err(StitchError::invalid(
            "--reclassify",
            format!(
                "{} was recorded with another configuration ({} differ{}); re-classify \
                 with the sweep file and options it was run with, or with `stitch \
                 phase-diagram {} --reclassify`, which uses the recorded one",
                out.display(),
                diff.join(", "),
                if diff.len() == 1 { "s" } else { "" },
                out.display()
            ),
        ));
    }
    let _lock = super::DirLock::acquire(out)?;
    if let Some(c) = &cfg.coiling
        && !c.exists()
    {
        return Err(StitchError::invalid(
            "--reclassify",
            format!(
                "the sweep's coiling curve {} (relative to the directory the sweep ran \
                 in) is not found from here",
                c.display()
            ),
        ));
    }
    let oc = omega_c_of(cfg)?;
    let all = cfg.jobs();
    let mine = cfg.jobs_of(opts.shard);
    let t0 = std::time::Instant::now();
    let pool = crate::drive::thread_pool(opts.jobs)?;
    let results: Vec<Result<Option<JobOutcome>>> = pool.install(|| {
        use rayon::prelude::*;
        mine.par_iter()
            .map(|j| {
                let dir = out.join("jobs").join(j.dir_name());
                let r = reclassify_job(cfg, j, &dir, &oc, opts.observer);
                if let (Ok(Some((res, _))), Some(o)) = (&r, opts.observer) {
                    o.job_done(res);
                }
                r
            })
            .collect()
    });
    let mut entries = Vec::new();
    let mut rows = Vec::new();
    let mut missing = Vec::new();
    for (j, r) in mine.iter().zip(results) {
        match r? {
            Some((res, rws)) => {
                rows.extend(rws);
                entries.push(JobEntry {
                    dir: PathBuf::from("jobs").join(j.dir_name()),
                    result: res,
                });
            }
            None => missing.push(j.index),
        }
    }
    let old = super::read_summary(out).ok();
    let mut summary = summarize(
        cfg,
        "sweep",
        opts.shard,
        all.len(),
        entries,
        missing,
        old.as_ref().map_or(0.0, |o| o.wall_seconds),
    );
    if let Some(o) = &old {
        summary.scheduled_seconds = o.scheduled_seconds;
        summary.threads = o.threads;
        summary.load_average = o.load_average;
    }
    summary.reclassified = Some(super::Reclassified {
        stitch_version: env!("CARGO_PKG_VERSION").into(),
        wall_seconds: t0.elapsed().as_secs_f64(),
    });
    patterns::write_rows(&out.join("patterns.csv"), &rows)?;
    write_json(&out.join("summary.json"), &summary)?;
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_name_the_fields() {
        let text = "name = \"t\"\nsettle = 10.0\n[base.fluid]\npi1 = 610.0\npi2 = 0.37\npi3 = 0.0\n\
                    [[ramps]]\nvary = \"h\"\nat = [0.02]\nfrom = 0.5\nto = 0.6\nrate = 0.01\n";
        let a = SweepConfig::from_toml(text, "a").unwrap();
        let mut b = a.clone();
        assert!(differences(&a, &b).is_empty());
        b.base.numerics.jitter = 1e-5;
        b.settle = 20.0;
        assert_eq!(differences(&a, &b), ["base.numerics.jitter", "settle"]);
    }
}
