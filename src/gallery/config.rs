//! Gallery files (TOML): a base scenario and one case per pattern, each a short run
//! at a fixed `(H^, V^)` from a documented start.
//!
//! ```toml
//! name = "patterns"
//! coiling = "../data/coiling_pi3_0.csv"   # Omega_c(H^), relative to this file
//! frame_every = 0.5                       # snapshot period of the filmed part
//!
//! [base]                                  # a scenario (setup.height/belt_speed/duration unused)
//! fluid = { pi1 = 610.0, pi2 = 0.37, pi3 = 0.0 }
//! numerics = { jitter = 1e-6 }
//!
//! [analysis]                              # as in sweep files
//! window = 2000
//! hop = 500
//!
//! [[cases]]
//! label = "meanders"                      # the label the run must be classified as
//! height = 0.68                           # H^ of the recorded part
//! belt_speed = 0.02                       # V^ of the recorded part
//! settle = 1000.0                         # vertical start, not analysed
//! hold = 400.0                            # recorded and analysed
//! film = 60.0                             # then filmed (snapshots every frame_every)
//! source = "line AB, meanders at H^ = 0.588-0.773 (docs/validation.md)"
//! # start = { height = 0.5, belt_speed = 0.05, approach = 3000.0 }
//! #   settle at the start point instead, then ramp linearly to (height, belt_speed)
//! #   in `approach` time units, then hold
//! ```
//!
//! A case runs in up to four phases: `settle` (the vertical start at the start point),
//! `approach` (only with `start`: a linear ramp to the case's point), `hold` (at the
//! case's point; its record is classified) and `film` (its snapshots make the
//! animation and the 3D page).

use crate::analysis::Label;
use crate::error::{Result, StitchError, require_non_negative, require_positive};
use crate::scenario::Scenario;
use crate::sweep::config::AnalysisSpec;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The gallery shipped with stitch: `scenarios/gallery.toml`.
pub const DEFAULT_CASES: &str = include_str!("../../scenarios/gallery.toml");

/// The coiling curve the shipped gallery classifies with: `data/coiling_pi3_0.csv`.
pub const DEFAULT_COILING: &str = include_str!("../../data/coiling_pi3_0.csv");

/// Where a case starts when it does not start at its own point.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartSpec {
    /// `H^` of the vertical start.
    pub height: f64,
    /// `V^` of the vertical start.
    pub belt_speed: f64,
    /// Duration of the linear ramp from the start point to the case's point.
    pub approach: f64,
}

fn default_settle() -> f64 {
    1000.0
}
fn default_hold() -> f64 {
    400.0
}
fn default_film() -> f64 {
    60.0
}

/// One case: a run that must lay down the pattern `label`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// The label the hold's record must be classified as.
    pub label: Label,
    /// Distinguishes two cases of the same label in directory names (default: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub variant: Option<String>,
    /// Title on the pages (default: the label in words, with the variant).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub title: Option<String>,
    /// `H^` of the hold and the film.
    pub height: f64,
    /// `V^` of the hold and the film.
    pub belt_speed: f64,
    /// Start point and approach ramp (default: the vertical start at the case's point).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<StartSpec>,
    /// Time at the start point after the vertical start (default 1000).
    #[serde(default = "default_settle")]
    pub settle: f64,
    /// Recorded and classified time at the case's point (default 400).
    #[serde(default = "default_hold")]
    pub hold: f64,
    /// Filmed time after the hold (default 60).
    #[serde(default = "default_film")]
    pub film: f64,
    /// Where the point comes from (shown on the index page).
    #[serde(default)]
    pub source: String,
}

impl Case {
    /// The case's directory name: `NN-label[-variant]`.
    pub fn dir_name(&self, index: usize) -> String {
        match &self.variant {
            Some(v) => format!("{index:02}-{}-{v}", self.label.name()),
            None => format!("{index:02}-{}", self.label.name()),
        }
    }

    /// The start point `(H^, V^)`.
    pub fn start_point(&self) -> (f64, f64) {
        match &self.start {
            Some(s) => (s.height, s.belt_speed),
            None => (self.height, self.belt_speed),
        }
    }

    /// The approach ramp's duration (0 without `start`).
    pub fn approach(&self) -> f64 {
        self.start.map_or(0.0, |s| s.approach)
    }

    /// Simulated time of the whole case.
    pub fn duration(&self) -> f64 {
        self.settle + self.approach() + self.hold + self.film
    }

    /// A copy with every duration multiplied by `s`.
    pub fn scaled(&self, s: f64) -> Case {
        let mut c = self.clone();
        c.settle *= s;
        c.hold *= s;
        c.film *= s;
        if let Some(st) = c.start.as_mut() {
            st.approach *= s;
        }
        c
    }
}

/// A gallery file.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GalleryConfig {
    /// Name written into the outputs.
    pub name: String,
    /// Steady-coiling curve `Omega_c(H^)`, relative to the gallery file (default: the
    /// shipped `data/coiling_pi3_0.csv`, embedded in the program).
    #[serde(default)]
    pub coiling: Option<PathBuf>,
    /// Snapshot period of the filmed part (default 0.5).
    #[serde(default = "default_frame_every")]
    pub frame_every: f64,
    /// The scenario every case starts from (fluid, numerics, outputs); each phase
    /// sets its own height, belt speed, duration and ramps.
    pub base: Scenario,
    /// Parameters of the classification of the hold's record (default: the
    /// defaults of [`AnalysisSpec`]).
    #[serde(default)]
    pub analysis: AnalysisSpec,
    /// The cases, in order (their position numbers the directories).
    pub cases: Vec<Case>,
}

fn default_frame_every() -> f64 {
    0.5
}

impl GalleryConfig {
    /// The shipped gallery (`scenarios/gallery.toml`).
    pub fn shipped() -> Result<Self> {
        Self::from_toml(DEFAULT_CASES, "scenarios/gallery.toml")
    }

    /// Read a gallery file; a relative `coiling` path is taken relative to it.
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

    /// Parse and validate TOML text (`name` is used in error messages).
    pub fn from_toml(text: &str, name: &str) -> Result<Self> {
        let c: GalleryConfig = crate::sim::parse_toml(text, name)?;
        c.validate()?;
        Ok(c)
    }

    /// Check every value.
    pub fn validate(&self) -> Result<()> {
        require_positive("frame_every", self.frame_every)?;
        self.base.validate()?;
        if self.base.setup.checkpoint.is_some() {
            return Err(StitchError::invalid(
                "base.setup.checkpoint",
                "every case starts from its own vertical start; remove it",
            ));
        }
        let params = self.analysis.params();
        params.validate()?;
        if self.cases.is_empty() {
            return Err(StitchError::invalid("cases", "no case given"));
        }
        let h = self.base.numerics.h;
        let mut names = std::collections::BTreeSet::new();
        for (i, c) in self.cases.iter().enumerate() {
            let f = |k: &str| format!("cases[{i}].{k}");
            require_positive(&f("height"), c.height)?;
            require_non_negative(&f("belt_speed"), c.belt_speed)?;
            require_positive(&f("settle"), c.settle)?;
            require_positive(&f("film"), c.film)?;
            if let Some(s) = &c.start {
                require_positive(&f("start.height"), s.height)?;
                require_non_negative(&f("start.belt_speed"), s.belt_speed)?;
                require_positive(&f("start.approach"), s.approach)?;
            }
            let samples = (c.hold / h).round() as usize / self.base.output.sample_every.max(1);
            if samples < params.window {
                return Err(StitchError::invalid(
                    f("hold"),
                    format!(
                        "{} time units give {samples} samples, fewer than one analysis window \
                         of {} (make hold at least {})",
                        c.hold,
                        params.window,
                        params.window as f64 * h * self.base.output.sample_every.max(1) as f64
                    ),
                ));
            }
            if c.film < 2.0 * self.frame_every {
                return Err(StitchError::invalid(
                    f("film"),
                    format!(
                        "{} holds fewer than two frames of frame_every = {}",
                        c.film, self.frame_every
                    ),
                ));
            }
            if !names.insert(c.dir_name(0)) {
                return Err(StitchError::invalid(
                    f("variant"),
                    format!(
                        "a second `{}` case needs a distinct `variant`",
                        c.label.name()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The scenario of phase `phase` of `case` (its start comes from the previous
    /// phase, except for `Phase::Settle`).
    pub fn scenario(&self, case: &Case, phase: Phase) -> Result<Scenario> {
        let mut sc = self.base.clone();
        sc.ramp = Default::default();
        let (h0, v0) = case.start_point();
        let (h, v) = match phase {
            Phase::Settle | Phase::Approach => (h0, v0),
            Phase::Hold | Phase::Film => (case.height, case.belt_speed),
        };
        sc.setup.height = h;
        sc.setup.belt_speed = v;
        sc.setup.duration = match phase {
            Phase::Settle => case.settle,
            Phase::Approach => case.approach(),
            Phase::Hold => case.hold,
            Phase::Film => case.film,
        };
        sc.output.snapshot_every = match phase {
            Phase::Film => self.frame_every,
            _ => 0.0,
        };
        if phase == Phase::Approach {
            let t = case.approach();
            sc.ramp.height_rate = (case.height - h0) / t;
            sc.ramp.belt_rate = (case.belt_speed - v0) / t;
        }
        if sc.setup.duration > 0.0 {
            sc.validate()?;
        }
        Ok(sc)
    }
}

/// The phases of a case, in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// The vertical start, run for `settle` at the start point.
    Settle,
    /// The ramp from the start point to the case's point (of length 0 without `start`).
    Approach,
    /// The recorded and classified time at the case's point.
    Hold,
    /// The filmed time after the hold (snapshots every `frame_every`).
    Film,
}

impl Phase {
    /// The phase's directory inside the case's.
    pub fn dir(self) -> &'static str {
        match self {
            Phase::Settle => "settle",
            Phase::Approach => "approach",
            Phase::Hold => "hold",
            Phase::Film => "film",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_gallery_is_valid_and_names_distinct_labels() {
        let g = GalleryConfig::shipped().unwrap();
        let mut labels: Vec<Label> = g.cases.iter().map(|c| c.label).collect();
        let n = labels.len();
        labels.dedup();
        assert_eq!(labels.len(), n, "one case per label");
        for c in &g.cases {
            assert!(!c.source.is_empty(), "{}: no source", c.label);
        }
    }

    #[test]
    fn bad_cases_name_their_field() {
        let base = "name = \"t\"\n[base]\n[analysis]\nwindow = 100\nhop = 50\n";
        let e = GalleryConfig::from_toml(
            &format!("{base}[[cases]]\nlabel = \"meanders\"\nheight = 0.5\nbelt_speed = 0.02\nhold = 5.0\n"),
            "g.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("cases[0].hold") && e.contains("fewer than one analysis window"),
            "{e}"
        );
        let e = GalleryConfig::from_toml(
            &format!("{base}[[cases]]\nlabel = \"spirals\"\nheight = 0.5\nbelt_speed = 0.02\n"),
            "g.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("g.toml") && e.contains("spirals"), "{e}");
        let two = format!(
            "{base}[[cases]]\nlabel = \"meanders\"\nheight = 0.5\nbelt_speed = 0.02\n\
             [[cases]]\nlabel = \"meanders\"\nheight = 0.6\nbelt_speed = 0.02\n"
        );
        let e = GalleryConfig::from_toml(&two, "g.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("cases[1].variant"), "{e}");
    }
}
