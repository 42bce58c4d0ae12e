//! Sweep files (TOML): a base scenario and a list of slow ramps across the
//! `(H^, V^)` plane, expanded into independent [`Job`]s.
//!
//! ```toml
//! name = "pi3_0"
//! settle = 1500.0            # time at the start point before the ramp
//! coiling = "coiling.csv"    # optional Omega_c(H^) curve, relative to this file
//!
//! [base]                     # a scenario without setup.height/belt_speed/duration or [ramp]
//! fluid = { pi1 = 610.0, pi2 = 0.37, pi3 = 0.0 }
//! numerics = { jitter = 1e-6 }
//!
//! [analysis]                 # sliding windows of the pattern analysis
//! window = 2000
//! hop = 500
//!
//! [[ramps]]                  # H^ ramps at fixed V^ (one job per value of `at`)
//! vary = "h"
//! at = [0.01, 0.02]
//! from = 0.5
//! to = 2.5
//! rate = 1.2739e-4           # |dH^/dt|
//! ```
//!
//! Jobs are numbered in file order (ramp blocks in order, `at` values in order); the
//! number fixes the job's directory and its shard.

use crate::analysis::AnalysisParams;
use crate::analysis::portrait::Control;
use crate::error::{Result, StitchError, require_non_negative, require_positive};
use crate::scenario::Scenario;
use crate::sim::Preset;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Which control a ramp varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Vary {
    /// Fall height `H^` at fixed belt speed.
    H,
    /// Belt speed `V^` at fixed fall height.
    V,
}

/// A block of ramps: one per value of `at`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RampBlock {
    /// The control the ramps vary.
    pub vary: Vary,
    /// Fixed values of the other control.
    pub at: Vec<f64>,
    /// Start of the varied control.
    pub from: f64,
    /// End of the varied control.
    pub to: f64,
    /// `|d(control)/dt|`.
    pub rate: f64,
}

/// Analysis settings of a sweep (the defaults of `stitch analyze`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AnalysisSpec {
    /// Samples per window (default 2000).
    pub window: usize,
    /// Samples between window starts (default 500).
    pub hop: usize,
    /// Peak threshold relative to the window's largest bin (default 0.04).
    pub peak_threshold: f64,
    /// Catenary when the standard deviations of x and y are below this (default
    /// [`Rules::rest_amplitude`](crate::analysis::Rules::rest_amplitude)).
    pub rest_amplitude: f64,
    /// ... or when that of y is and that of x is below this (default
    /// [`Rules::planar_rest_amplitude`](crate::analysis::Rules::planar_rest_amplitude)).
    pub planar_rest_amplitude: f64,
}

impl Default for AnalysisSpec {
    fn default() -> Self {
        let p = AnalysisParams::default();
        AnalysisSpec {
            window: p.window,
            hop: p.hop,
            peak_threshold: p.peak_threshold,
            rest_amplitude: p.rules.rest_amplitude,
            planar_rest_amplitude: p.rules.planar_rest_amplitude,
        }
    }
}

impl AnalysisSpec {
    /// The analysis parameters.
    pub fn params(&self) -> AnalysisParams {
        let mut p = AnalysisParams {
            window: self.window,
            hop: self.hop,
            peak_threshold: self.peak_threshold,
            ..AnalysisParams::default()
        };
        p.rules.rest_amplitude = self.rest_amplitude;
        p.rules.planar_rest_amplitude = self.planar_rest_amplitude;
        p
    }
}

/// A sweep file.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepConfig {
    /// Name written into the outputs.
    pub name: String,
    /// Settling time at each ramp's start point.
    pub settle: f64,
    /// Surface tension switched on during settling at this `d gamma^/dt` (0: the
    /// fluid's surface tension from the start): the deferred start, an option since
    /// the vertical start works with surface tension (docs/model.md, Start and
    /// ramps). With the cylinder area of 0.2.0 a vertical start with Pi3 = 1.84
    /// failed from H^ ~ 0.45 up (docs/limitations.md, Surface tension from the
    /// vertical start).
    #[serde(default)]
    pub settle_gamma_rate: f64,
    /// Settling time before the surface-tension ramp starts.
    #[serde(default)]
    pub settle_gamma_start: f64,
    /// Steady-coiling curve `Omega_c(H^)` (`coiling.csv` of `stitch coil`, or the
    /// `continuation.csv` of `stitch continuation`), relative to the sweep file.
    #[serde(default)]
    pub coiling: Option<PathBuf>,
    /// The scenario every job starts from (its height, belt speed and duration are
    /// the job's).
    pub base: Scenario,
    /// Analysis settings (default: those of `stitch analyze`).
    #[serde(default)]
    /// Analysis settings (default: those of `stitch analyze`).
    pub analysis: AnalysisSpec,
    /// The ramp blocks, in order.
    pub ramps: Vec<RampBlock>,
}

/// One independent ramp of a sweep.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Job {
    /// Position in the sweep (fixes the directory and the shard).
    pub index: usize,
    /// The control the ramp varies.
    pub vary: Vary,
    /// The fixed control's value.
    pub at: f64,
    /// Start of the varied control.
    pub from: f64,
    /// End of the varied control.
    pub to: f64,
    /// `|d(control)/dt|`.
    pub rate: f64,
}

impl Job {
    /// `(H^, V^)` at the start of the ramp.
    pub fn start(&self) -> (f64, f64) {
        match self.vary {
            Vary::H => (self.from, self.at),
            Vary::V => (self.at, self.from),
        }
    }

    /// Duration of the ramp.
    pub fn duration(&self) -> f64 {
        (self.to - self.from).abs() / self.rate
    }

    /// The control the ramp varies, as the frequency portrait names it.
    pub fn control(&self) -> Control {
        match self.vary {
            Vary::H => Control::Height,
            Vary::V => Control::BeltSpeed,
        }
    }

    /// Directory name, e.g. `job-003-h-at-0.02`.
    pub fn dir_name(&self) -> String {
        let v = match self.vary {
            Vary::H => "h",
            Vary::V => "v",
        };
        format!("job-{:03}-{v}-at-{}", self.index, self.at)
    }
}

impl SweepConfig {
    /// Read and validate a sweep file; `coiling` becomes relative to the working
    /// directory.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| StitchError::io(path, e))?;
        let mut c = Self::from_toml(&text, &path.display().to_string())?;
        if let Some(f) = &c.coiling
            && f.is_relative()
        {
            c.coiling = Some(path.parent().unwrap_or(Path::new("")).join(f));
        }
        Ok(c)
    }

    /// Read and validate a sweep file as [`SweepConfig::from_file`] does, with the
    /// numerics preset `preset` in place of the one `[base.numerics]` names (if
    /// any): the fields that table writes still override the preset's values.
    pub fn from_file_with_preset(path: &Path, preset: Option<Preset>) -> Result<Self> {
        let c = Self::from_file(path)?;
        let Some(p) = preset else { return Ok(c) };
        let text = std::fs::read_to_string(path).map_err(|e| StitchError::io(path, e))?;
        let text = crate::scenario::with_preset(&text, &["base", "numerics"], p)?;
        let mut c2 = Self::from_toml(&text, &path.display().to_string())?;
        c2.coiling = c.coiling;
        Ok(c2)
    }

    /// Parse and validate TOML text (`name` is used in error messages). The base
    /// scenario's `setup.height`, `setup.belt_speed`, `setup.duration` and `[ramp]`
    /// are each job's (its start point, `settle` and its ramp): giving them is an error
    /// naming the field.
    pub fn from_toml(text: &str, name: &str) -> Result<Self> {
        if let Ok(raw) = text.parse::<toml::Table>()
            && let Some(base) = raw.get("base").and_then(|b| b.as_table())
        {
            let setup = base.get("setup").and_then(|s| s.as_table());
            for (key, what) in [
                ("height", "each job starts at its ramp's start point"),
                ("belt_speed", "each job starts at its ramp's start point"),
                (
                    "duration",
                    "each job settles for `settle`, then ramps for its ramp",
                ),
            ] {
                if setup.is_some_and(|s| s.contains_key(key)) {
                    return Err(StitchError::invalid(
                        format!("base.setup.{key}"),
                        format!("is set by the sweep ({what}): remove it"),
                    ));
                }
            }
            if let Some(r) = base.get("ramp").and_then(|r| r.as_table())
                && let Some(key) = r.keys().next()
            {
                return Err(StitchError::invalid(
                    format!("base.ramp.{key}"),
                    "the ramps are the sweep's [[ramps]] (surface tension: \
                     settle_gamma_rate): remove [base.ramp]",
                ));
            }
        }
        let c: SweepConfig = crate::sim::parse_toml(text, name)?;
        c.validate()?;
        Ok(c)
    }

    /// Check every value.
    pub fn validate(&self) -> Result<()> {
        require_positive("settle", self.settle)?;
        require_non_negative("settle_gamma_rate", self.settle_gamma_rate)?;
        self.base.validate()?;
        if self.base.setup.checkpoint.is_some() {
            return Err(StitchError::invalid(
                "base.setup.checkpoint",
                "a sweep starts every job from its own settled state; remove it",
            ));
        }
        if self.settle_gamma_rate == 0.0 && self.settle_gamma_start != 0.0 {
            return Err(StitchError::invalid(
                "settle_gamma_start",
                "has no effect without settle_gamma_rate > 0",
            ));
        }
        if self.settle_gamma_rate > 0.0 {
            let g = self.base.fluid.dimensionless()?.gamma;
            if g == 0.0 {
                return Err(StitchError::invalid(
                    "settle_gamma_rate",
                    "has no effect: the base fluid has no surface tension (pi3 = 0)",
                ));
            }
            require_non_negative("settle_gamma_start", self.settle_gamma_start)?;
            if self.settle_gamma_start + g / self.settle_gamma_rate > self.settle {
                return Err(StitchError::invalid(
                    "settle_gamma_rate",
                    format!(
                        "reaches gamma^ = {g:.4e} at t = {:.0}, later than settle = {}",
                        self.settle_gamma_start + g / self.settle_gamma_rate,
                        self.settle
                    ),
                ));
            }
        }
        self.analysis.params().validate()?;
        if self.ramps.is_empty() {
            return Err(StitchError::invalid(
                "ramps",
                "at least one [[ramps]] block",
            ));
        }
        for (i, r) in self.ramps.iter().enumerate() {
            let f = |s: &str| format!("ramps[{i}].{s}");
            if r.at.is_empty() {
                return Err(StitchError::invalid(
                    f("at"),
                    "must list at least one value",
                ));
            }
            require_positive(&f("rate"), r.rate)?;
            if !(r.from.is_finite() && r.to.is_finite()) || r.from == r.to {
                return Err(StitchError::invalid(
                    f("to"),
                    "from and to must be finite and different",
                ));
            }
            let (hs, vs): (Vec<f64>, Vec<f64>) = match r.vary {
                Vary::H => (vec![r.from, r.to], r.at.clone()),
                Vary::V => (r.at.clone(), vec![r.from, r.to]),
            };
            for h in hs {
                require_positive(&f(if r.vary == Vary::H { "from/to" } else { "at" }), h)?;
            }
            for v in vs {
                if !v.is_finite() {
                    return Err(StitchError::invalid(f("at"), "must be finite"));
                }
            }
        }
        Ok(())
    }

    /// The jobs, numbered in file order.
    pub fn jobs(&self) -> Vec<Job> {
        let mut out = Vec::new();
        for r in &self.ramps {
            for &at in &r.at {
                out.push(Job {
                    index: out.len(),
                    vary: r.vary,
                    at,
                    from: r.from,
                    to: r.to,
                    rate: r.rate,
                });
            }
        }
        out
    }

    /// The jobs `shard` runs (all of them without a shard).
    pub fn jobs_of(&self, shard: Option<Shard>) -> Vec<Job> {
        self.jobs()
            .into_iter()
            .filter(|j| shard.is_none_or(|s| s.owns(j)))
            .collect()
    }

    /// Settling scenario of `job`: the base at the job's start point.
    pub fn settle_scenario(&self, job: &Job) -> Result<Scenario> {
        let mut sc = self.base.clone();
        let (h, v) = job.start();
        sc.setup.height = h;
        sc.setup.belt_speed = v;
        sc.setup.duration = self.settle;
        sc.ramp = Default::default();
        if self.settle_gamma_rate > 0.0 {
            sc.defer_surface_tension(self.settle_gamma_start, Some(self.settle_gamma_rate))?;
        }
        sc.validate()?;
        Ok(sc)
    }

    /// Ramp scenario of `job` (its start comes from the settled checkpoint).
    pub fn ramp_scenario(&self, job: &Job) -> Scenario {
        let mut sc = self.base.clone();
        let (h, v) = job.start();
        sc.setup.height = h;
        sc.setup.belt_speed = v;
        sc.setup.duration = job.duration();
        sc.ramp = Default::default();
        let rate = job.rate * (job.to - job.from).signum();
        match job.vary {
            Vary::H => sc.ramp.height_rate = rate,
            Vary::V => sc.ramp.belt_rate = rate,
        }
        sc
    }
}

/// `--shard K/N`: run the jobs whose index is `K - 1` modulo `N`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl Shard {
    /// Parse `K/N` with `1 <= K <= N`.
    pub fn parse(s: &str) -> Result<Shard> {
        let bad = || {
            StitchError::invalid(
                "--shard",
                format!("`{s}` is not K/N with 1 <= K <= N (e.g. 2/8)"),
            )
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if n == 0 || k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }

    /// Whether this shard runs `job`.
    pub fn owns(&self, job: &Job) -> bool {
        job.index % self.n == self.k - 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOML: &str = "name = \"t\"\nsettle = 100.0\n[base]\n[[ramps]]\nvary = \"h\"\n\
        at = [0.01, 0.02]\nfrom = 0.5\nto = 0.7\nrate = 1e-3\n[[ramps]]\nvary = \"v\"\n\
        at = [0.6]\nfrom = 0.1\nto = 0.0\nrate = 1e-4\n";

    #[test]
    fn jobs_are_numbered_in_file_order() {
        let c = SweepConfig::from_toml(TOML, "t.toml").unwrap();
        let j = c.jobs();
        assert_eq!(j.len(), 3);
        assert_eq!(j[1].start(), (0.5, 0.02));
        assert_eq!(j[2].start(), (0.6, 0.1));
        assert!((j[2].duration() - 1000.0).abs() < 1e-9);
        let r = c.ramp_scenario(&j[2]);
        assert_eq!(r.ramp.belt_rate, -1e-4);
        assert_eq!(j[1].dir_name(), "job-001-h-at-0.02");
    }

    #[test]
    fn shards_partition_the_jobs() {
        let c = SweepConfig::from_toml(TOML, "t.toml").unwrap();
        let jobs = c.jobs();
        let mut seen = vec![0; jobs.len()];
        for k in 1..=2 {
            let s = Shard::parse(&format!("{k}/2")).unwrap();
            for j in jobs.iter().filter(|j| s.owns(j)) {
                seen[j.index] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c == 1));
        let s = Shard::parse("2/2").unwrap();
        let idx: Vec<usize> = c.jobs_of(Some(s)).iter().map(|j| j.index).collect();
        assert_eq!(idx, [1]);
        assert_eq!(c.jobs_of(None).len(), 3);
        for bad in ["0/2", "3/2", "1/0", "a/b", "2"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn bad_sweeps_name_the_field() {
        let e = SweepConfig::from_toml(&TOML.replace("rate = 1e-4", "rate = 0.0"), "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("ramps[1].rate"), "{e}");
        let e = SweepConfig::from_toml(&TOML.replace("at = [0.6]", "at = []"), "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("ramps[1].at"), "{e}");
        let e = SweepConfig::from_toml(&TOML.replace("settle = 100.0", "settle = -1.0"), "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("settle"), "{e}");
        let late = TOML
            .replace(
                "settle = 100.0",
                "settle = 100.0\nsettle_gamma_rate = 1e-6\nsettle_gamma_start = 50.0",
            )
            .replace("[base]", "[base]\nfluid = { pi3 = 1.84 }");
        let e = SweepConfig::from_toml(&late, "t").unwrap_err().to_string();
        assert!(
            e.contains("settle_gamma_rate") && e.contains("later than settle"),
            "{e}"
        );
        let e = SweepConfig::from_toml(&format!("{TOML}bogus = 1\n"), "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("bogus"), "{e}");
        for bad in ["-1e-3", "nan"] {
            let text = TOML.replacen(
                "[[ramps]]",
                &format!("[analysis]\nplanar_rest_amplitude = {bad}\n\n[[ramps]]"),
                1,
            );
            let e = SweepConfig::from_toml(&text, "t").unwrap_err().to_string();
            assert!(e.contains("planar_rest_amplitude"), "{bad}: {e}");
        }
    }
}
