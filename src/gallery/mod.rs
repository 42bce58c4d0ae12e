//! `stitch gallery`: one short run per pattern, each with its pictures, an animation,
//! its spectra and its 3D page, and an index page linking them all.
//!
//! ```text
//! OUT/gallery.json     the gallery file's contents and the stitch version
//!     NN-label/        one directory per case ([`case`])
//!     index.html       every case: animation, label, (H^, V^), start, links
//!     summary.json     provenance, the cases with their labels and timings
//! ```
//!
//! Cases run in parallel (rayon); a finished case (its `result.json`) is not run
//! again, and an interrupted one continues from its last checkpoint.
//!
//! ```no_run
//! use stitch::gallery::{GalleryConfig, GalleryOptions, run_gallery};
//! let cfg = GalleryConfig::shipped()?;
//! let summary = run_gallery(&cfg, std::path::Path::new("out/gallery"), &GalleryOptions::default())?;
//! for c in &summary.cases {
//!     println!("{}: {} ({})", c.dir, c.label, if c.matches { "as expected" } else { "MISMATCH" });
//! }
//! # Ok::<(), stitch::StitchError>(())
//! ```

pub mod case;
pub mod config;
pub mod index;

pub use case::CaseResult;
pub use config::{Case, GalleryConfig, Phase, StartSpec};

use crate::analysis::coiling::{CoilingCurve, OmegaC};
use crate::analysis::report::{OmegaCInfo, omega_c_source};
use crate::drive::{Progress, ProgressSink};
use crate::error::{Result, StitchError};
use crate::io::{ensure_dir, write_json};
use crate::sweep::DirLock;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Options of [`run_gallery`].
#[derive(Clone, Copy, Default)]
pub struct GalleryOptions<'a> {
    /// Cases run at once (0, the default: all cores).
    pub jobs: usize,
    /// Where the gallery reports its progress: `begin` with the steps still to run,
    /// `inc` as they advance, `finish` (default: nowhere).
    pub progress: Option<&'a dyn ProgressSink>,
    /// Told when a case is finished (or found finished).
    pub on_case: Option<&'a (dyn Fn(&CaseResult) + Sync)>,
    /// Stop every case after this many steps (tests of resumption; default: none).
    pub step_budget: Option<u64>,
    /// Run only the cases of these labels (default: all); the others are left as
    /// they are (finished ones still appear in the index).
    pub only: Option<&'a [crate::analysis::Label]>,
}

/// `summary.json` of a gallery.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct GallerySummary {
    /// Version of stitch that wrote the summary.
    pub stitch_version: String,
    /// The command that wrote it (`gallery`).
    pub command: String,
    /// The gallery file as read.
    pub config: GalleryConfig,
    /// The finished cases, in file order.
    pub cases: Vec<CaseResult>,
    /// Cases not finished (interrupted), by number.
    pub missing: Vec<usize>,
    /// Wall time of this invocation, in seconds.
    pub wall_seconds: f64,
    /// The machine's one-minute load average when the invocation ended (Linux; null elsewhere).
    pub load_average: Option<f64>,
    /// Cores used.
    pub jobs: usize,
}

impl GallerySummary {
    /// The finished cases whose label is not the expected one.
    pub fn mismatches(&self) -> Vec<&CaseResult> {
        self.cases.iter().filter(|c| !c.matches).collect()
    }
}

/// `Omega^_c` of the gallery: its coiling file, else the shipped curve.
pub fn omega_c_of(cfg: &GalleryConfig) -> Result<(OmegaC, OmegaCInfo)> {
    match &cfg.coiling {
        Some(f) => omega_c_source(None, Some(f)),
        None => {
            let name = "data/coiling_pi3_0.csv";
            let c = CoilingCurve::from_reader(config::DEFAULT_COILING.as_bytes(), name)?;
            let info = OmegaCInfo {
                source: "coiling".into(),
                value: None,
                file: Some(format!("{name} (built in)")),
                branches: c.branches.iter().map(|b| b.direction.clone()).collect(),
            };
            Ok((OmegaC::Curve(c), info))
        }
    }
}

/// `OUT/gallery.json`: continuing needs the same gallery file and the same version.
fn check_same_gallery(out: &Path, cfg: &GalleryConfig) -> Result<()> {
    let path = out.join("gallery.json");
    let version = env!("CARGO_PKG_VERSION");
    let mut now =
        serde_json::to_value(cfg).map_err(|e| StitchError::invalid("gallery", e.to_string()))?;
    if let Some(o) = now.as_object_mut() {
        o.insert("stitch_version".into(), version.into());
        o.insert("command".into(), "gallery".into());
    }
    if path.exists() {
        let text = std::fs::read_to_string(&path).map_err(|e| StitchError::io(&path, e))?;
        let old: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| StitchError::parse(path.display().to_string(), e.to_string()))?;
        if old != now {
            return Err(StitchError::invalid(
                "--out",
                format!(
                    "{} holds a different gallery (other cases, options or stitch version \
                     than {version}); use a new output directory",
                    out.display()
                ),
            ));
        }
        return Ok(());
    }
    write_json(&path, &now)
}

/// Load average over the last minute (Linux), to report how busy the machine was.
pub fn load_average() -> Option<f64> {
    std::fs::read_to_string("/proc/loadavg")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// Run (or continue) the gallery `cfg` in `out`, write `index.html` and
/// `summary.json`, and return the summary. Cases whose label differs from the
/// expected one are in the summary (`matches` false), not errors.
pub fn run_gallery(
    cfg: &GalleryConfig,
    out: &Path,
    opts: &GalleryOptions,
) -> Result<GallerySummary> {
    cfg.validate()?;
    ensure_dir(out)?;
    let _lock = DirLock::acquire(out)?;
    check_same_gallery(out, cfg)?;
    let oc = omega_c_of(cfg)?;
    let n = cfg.cases.len();
    let dirs: Vec<_> = (0..n).map(|i| out.join(cfg.cases[i].dir_name(i))).collect();
    let chosen = |i: usize| opts.only.is_none_or(|l| l.contains(&cfg.cases[i].label));
    let pending: u64 = (0..n)
        .filter(|&i| chosen(i) && !dirs[i].join("result.json").exists())
        .map(|i| case::steps_of(cfg, &cfg.cases[i]))
        .sum();
    let progress = match opts.progress {
        Some(p) => {
            p.begin(pending);
            Progress::Shared(p)
        }
        None => Progress::Hidden,
    };
    let pool = crate::drive::thread_pool(opts.jobs)?;
    let threads = pool.current_num_threads();
    let t0 = std::time::Instant::now();
    // The longest cases first, so that the last one to start is a short one.
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(case::steps_of(cfg, &cfg.cases[i])));
    let results: Vec<(usize, Result<Option<CaseResult>>)> = pool.install(|| {
        order
            .par_iter()
            .map(|&i| {
                let r = match case::finished(&dirs[i]) {
                    Ok(Some(done)) => Ok(Some(done)),
                    Ok(None) if !chosen(i) => Ok(None),
                    Ok(None) => case::run_case(cfg, i, &dirs[i], &oc, progress, opts.step_budget),
                    Err(e) => Err(e),
                };
                if let (Ok(Some(res)), Some(f)) = (&r, opts.on_case) {
                    f(res);
                }
                (i, r)
            })
            .collect()
    });
    if let Some(p) = opts.progress {
        p.finish();
    }
    let mut cases = Vec::new();
    let mut missing = Vec::new();
    let mut errors = Vec::new();
    for (i, r) in results {
        match r {
            Ok(Some(c)) => cases.push(c),
            Ok(None) => missing.push(i),
            Err(e) => {
                missing.push(i);
                errors.push(format!("case {i}: {}", crate::error::chain(&e)));
            }
        }
    }
    cases.sort_by_key(|c| c.index);
    missing.sort_unstable();
    let summary = GallerySummary {
        stitch_version: env!("CARGO_PKG_VERSION").into(),
        command: "gallery".into(),
        config: cfg.clone(),
        cases,
        missing,
        wall_seconds: t0.elapsed().as_secs_f64(),
        load_average: load_average(),
        jobs: threads,
    };
    write_json(&out.join("summary.json"), &summary)?;
    index::write_index(&out.join("index.html"), &summary)?;
    if !errors.is_empty() {
        return Err(StitchError::invalid("gallery", errors.join("; ")));
    }
    Ok(summary)
}
