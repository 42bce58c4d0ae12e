//! Scenario files (TOML): fluid, set-up, numerics, outputs, ramps — validated with
//! errors that name the offending field. See `scenarios/*.toml` and the guide.
//!
//! **Restarting from a checkpoint** (`setup.checkpoint`): the run continues the
//! checkpoint's state (thread, nozzle, belt, time). The scenario's other tables are
//! then
//! * `[fluid]`: checked, never applied — it must be the checkpoint's fluid (same
//!   nozzle diameter and flow rate; same surface tension unless `[ramp]` changes it),
//!   else an error naming `fluid`;
//! * `setup.height`, `setup.belt_speed`: checked — they must be the checkpoint's
//!   (move the nozzle or the belt with `[ramp]`);
//! * `[setup.start]`: refused (there is no vertical start);
//! * `[numerics]`: applied, defaults included ([`Numerics`]): a run can be
//!   continued with another time step, landing method, mesh, jitter or twisting
//!   model; only `emission_length` (the nozzle's geometry) is checked against the
//!   checkpoint's;
//! * `setup.duration`, `[output]`, `[ramp]`: applied as for a fresh run.

use crate::error::{
    Result, StitchError, require_non_negative as non_negative, require_positive as positive,
};
use crate::model::Model;
pub use crate::model::Twist;
use crate::sim::start::{self, VerticalStart};
use crate::sim::{Numerics, Preset, Simulation};
use crate::units::{Dimensionless, Groups, Physical};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The fluid: dimensionless groups, or physical values (not both).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FluidSpec {
    /// `Pi1 = (nu^5 / (g Q^3))^(1/5)` (default 610, Morris et al.'s silicone oil).
    pub pi1: f64,
    /// `Pi2 = (nu Q / (g d^4))^(1/4)` (default 0.37).
    pub pi2: f64,
    /// `Pi3 = gamma d^2 / (rho nu Q)` (default 0: no surface tension).
    pub pi3: f64,
    /// Physical values in SI units (`nu, rho, gamma, diameter, flow_rate, g`; default
    /// none). When given they define the groups, and `pi1, pi2, pi3` are refused.
    pub physical: Option<Physical>,
}

impl Default for FluidSpec {
    fn default() -> Self {
        FluidSpec {
            pi1: 610.0,
            pi2: 0.37,
            pi3: 0.0,
            physical: None,
        }
    }
}

impl FluidSpec {
    /// The fluid given by its three groups.
    pub fn from_groups(pi1: f64, pi2: f64, pi3: f64) -> Self {
        FluidSpec {
            pi1,
            pi2,
            pi3,
            physical: None,
        }
    }

    /// The dimensionless nozzle and fluid.
    pub fn dimensionless(&self) -> Result<Dimensionless> {
        match &self.physical {
            Some(p) => p.to_dimensionless(),
            None => Dimensionless::from_groups(Groups {
                pi1: self.pi1,
                pi2: self.pi2,
                pi3: self.pi3,
            }),
        }
    }
}

/// Geometry, duration and start.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Setup {
    /// Fall height `H^`, nozzle exit above the belt (default 0.86). From a checkpoint:
    /// the checkpoint's height (checked).
    pub height: f64,
    /// Belt speed `V^` (default 0). From a checkpoint: the checkpoint's (checked).
    pub belt_speed: f64,
    /// Duration of the run, dimensionless time (default 100).
    pub duration: f64,
    /// The vertical start (default: [`VerticalStart::default`]); refused with a
    /// checkpoint.
    pub start: Option<VerticalStart>,
    /// Continue from this checkpoint instead of starting vertical (default: none).
    pub checkpoint: Option<PathBuf>,
}

impl Default for Setup {
    fn default() -> Self {
        Setup {
            height: 0.86,
            belt_speed: 0.0,
            duration: 100.0,
            start: None,
            checkpoint: None,
        }
    }
}

/// What is written, and how often.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// Record the contact point every this many steps (default 1).
    pub sample_every: usize,
    /// Write a VTK snapshot every this much time (default 10; 0: none).
    pub snapshot_every: f64,
    /// Write a checkpoint every this much time (default 100; 0: only at the end).
    pub checkpoint_every: f64,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            sample_every: 1,
            snapshot_every: 10.0,
            checkpoint_every: 100.0,
        }
    }
}

/// Slow, continuous changes during the run.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Ramp {
    /// `dH^/dt` (the nozzle moves vertically; default 0).
    pub height_rate: f64,
    /// `dV^/dt` (default 0).
    pub belt_rate: f64,
    /// `d gamma^/dt` (default 0: none): surface tension switched on gradually
    /// (docs/model.md, Start and ramps), e.g. from a checkpointed Pi3 = 0 coil; stops
    /// at `gamma_max`.
    pub gamma_rate: f64,
    /// Largest surface tension `gamma^` the ramp reaches (default 0; required, and
    /// only allowed, with `gamma_rate > 0`).
    pub gamma_max: f64,
    /// Time at which the surface-tension ramp starts, e.g. once the start-up
    /// transient has drained (default 0; only with `gamma_rate > 0`).
    pub gamma_start: f64,
}

impl Ramp {
    /// Surface tension after one step of length `h` that starts at `time`: raised by
    /// `gamma_rate h` once `time >= gamma_start`, up to `gamma_max`.
    pub fn gamma_after_step(&self, gamma: f64, time: f64, h: f64) -> f64 {
        step_gamma(
            gamma,
            time,
            h,
            self.gamma_start,
            self.gamma_rate,
            self.gamma_max,
        )
    }
}

/// `gamma` after one step `h` at `time` of a ramp from `start` at `rate` up to `max`.
pub fn step_gamma(gamma: f64, time: f64, h: f64, start: f64, rate: f64, max: f64) -> f64 {
    if rate > 0.0 && time >= start - 1e-9 && gamma < max {
        (gamma + rate * h).min(max)
    } else {
        gamma
    }
}

/// When surface tension is deferred by [`Scenario::defer_surface_tension`] with its
/// defaults: switched on from t = 500 (the vertical start has drained and coils) ...
pub const DEFERRED_GAMMA_START: f64 = 500.0;
/// ... over 300 time units.
pub const DEFERRED_GAMMA_SPAN: f64 = 300.0;

/// TOML `text` (already read without error) with `preset = "NAME"` written in the
/// table at `path` (e.g. `["base", "numerics"]`), created if absent.
pub fn with_preset(text: &str, path: &[&str], preset: Preset) -> Result<String> {
    let mut root: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| StitchError::parse("preset", e.message().to_string()))?;
    let mut t = &mut root;
    for key in path {
        t = t
            .entry(key.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            .as_table_mut()
            .ok_or_else(|| StitchError::invalid(path.join("."), "must be a table"))?;
    }
    t.insert("preset".into(), toml::Value::String(preset.name().into()));
    toml::to_string(&root).map_err(|e| StitchError::parse("preset", e.to_string()))
}

/// A complete scenario.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// `[fluid]`: the dimensionless groups or the physical values.
    pub fluid: FluidSpec,
    /// `[setup]`: height, belt speed, duration, the start or a checkpoint.
    pub setup: Setup,
    /// `[numerics]`: its `preset` (default `default`), then the fields it writes
    /// ([`Numerics::from_table`]).
    #[serde(deserialize_with = "crate::sim::deserialize_with_preset")]
    pub numerics: Numerics,
    /// `[output]`: sampling, snapshots, checkpoints.
    pub output: OutputSpec,
    /// `[ramp]`: slow changes of height, belt speed and surface tension.
    pub ramp: Ramp,
}

impl Scenario {
    /// Read and validate a TOML scenario file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| StitchError::io(path, e))?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// Read and validate a scenario file as [`Scenario::from_file`] does, with the
    /// numerics preset `preset` in place of the one the file names (if any): the
    /// fields its `[numerics]` writes still override the preset's values.
    pub fn from_file_with_preset(path: &Path, preset: Option<Preset>) -> Result<Self> {
        let sc = Self::from_file(path)?;
        let Some(p) = preset else { return Ok(sc) };
        let text = std::fs::read_to_string(path).map_err(|e| StitchError::io(path, e))?;
        let text = with_preset(&text, &["numerics"], p)?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// Parse and validate TOML text (`name` is used in error messages). Without a
    /// checkpoint, an absent `[setup.start]` becomes the default start, so that the
    /// scenario written back records it.
    pub fn from_toml(text: &str, name: &str) -> Result<Self> {
        let mut sc: Scenario = crate::sim::parse_toml(text, name)?;
        if sc.setup.checkpoint.is_none() && sc.setup.start.is_none() {
            sc.setup.start = Some(VerticalStart::default());
        }
        sc.validate()?;
        Ok(sc)
    }

    /// Check every value (and, with a checkpoint, that no `[setup.start]` is given).
    pub fn validate(&self) -> Result<()> {
        self.fluid.dimensionless()?;
        positive("setup.height", self.setup.height)?;
        if !self.setup.belt_speed.is_finite() {
            return Err(StitchError::invalid("setup.belt_speed", "must be finite"));
        }
        positive("setup.duration", self.setup.duration)?;
        match (&self.setup.start, &self.setup.checkpoint) {
            (Some(_), Some(cp)) => {
                return Err(StitchError::invalid(
                    "setup.start",
                    format!(
                        "a run from the checkpoint {} has no vertical start: remove \
                         [setup.start]",
                        cp.display()
                    ),
                ));
            }
            (Some(st), None) => {
                if st.segments < 4 {
                    return Err(StitchError::invalid(
                        "setup.start.segments",
                        "must be at least 4",
                    ));
                }
                non_negative("setup.start.perturbation", st.perturbation)?;
            }
            _ => {}
        }
        self.numerics.validate()?;
        if self.output.sample_every == 0 {
            return Err(StitchError::invalid(
                "output.sample_every",
                "must be at least 1",
            ));
        }
        non_negative("output.snapshot_every", self.output.snapshot_every)?;
        non_negative("output.checkpoint_every", self.output.checkpoint_every)?;
        if !self.ramp.height_rate.is_finite() {
            return Err(StitchError::invalid("ramp.height_rate", "must be finite"));
        }
        if !self.ramp.belt_rate.is_finite() {
            return Err(StitchError::invalid("ramp.belt_rate", "must be finite"));
        }
        non_negative("ramp.gamma_rate", self.ramp.gamma_rate)?;
        non_negative("ramp.gamma_max", self.ramp.gamma_max)?;
        if !self.ramp.gamma_start.is_finite() {
            return Err(StitchError::invalid("ramp.gamma_start", "must be finite"));
        }
        if self.ramp.gamma_rate > 0.0 && self.ramp.gamma_max == 0.0 {
            return Err(StitchError::invalid(
                "ramp.gamma_max",
                "must be positive with ramp.gamma_rate > 0 (the ramp stops there)",
            ));
        }
        if self.ramp.gamma_rate == 0.0 {
            for (field, v) in [
                ("ramp.gamma_max", self.ramp.gamma_max),
                ("ramp.gamma_start", self.ramp.gamma_start),
            ] {
                if v != 0.0 {
                    return Err(StitchError::invalid(
                        field,
                        "has no effect without ramp.gamma_rate > 0",
                    ));
                }
            }
        }
        if self.fluid.physical.is_some() {
            let d = FluidSpec::default();
            for (field, v, default) in [
                ("fluid.pi1", self.fluid.pi1, d.pi1),
                ("fluid.pi2", self.fluid.pi2, d.pi2),
                ("fluid.pi3", self.fluid.pi3, d.pi3),
            ] {
                if v != default {
                    return Err(StitchError::invalid(
                        field,
                        "has no effect with fluid.physical (which gives the groups): \
                         remove one of them",
                    ));
                }
            }
        }
        Ok(())
    }

    /// The model: material constants from the fluid are set by the start; twist and
    /// capillary treatment from `[numerics]`.
    pub fn model(&self) -> Model {
        let mut m = Model::default();
        self.numerics.configure(&mut m);
        m
    }

    /// Start without surface tension and switch the fluid's on from `start` at `rate`
    /// (default: reached [`DEFERRED_GAMMA_SPAN`] after `start`): the deferred start
    /// (docs/model.md, Start and ramps). Returns the fluid's `gamma^`. The fluid is
    /// left as given, except that its surface tension is zero.
    pub fn defer_surface_tension(&mut self, start: f64, rate: Option<f64>) -> Result<f64> {
        let gamma = self.fluid.dimensionless()?.gamma;
        self.fluid.pi3 = 0.0;
        if let Some(p) = self.fluid.physical.as_mut() {
            p.gamma = 0.0;
        }
        self.ramp.gamma_start = start;
        self.ramp.gamma_max = gamma;
        self.ramp.gamma_rate = rate.unwrap_or(gamma / DEFERRED_GAMMA_SPAN);
        Ok(gamma)
    }

    /// Build the simulation: from the checkpoint if one is named (see the module doc
    /// for what the scenario then checks and applies), else vertical.
    pub fn build(&self) -> Result<Simulation> {
        self.validate()?;
        let fluid = self.fluid.dimensionless()?;
        if let Some(cp) = &self.setup.checkpoint {
            let mut sim = crate::sim::checkpoint::load(cp)?;
            self.check_restart(&sim, &fluid, cp)?;
            let mut num = self.numerics.clone();
            num.resolve(sim.nozzle.area());
            num.configure(&mut sim.model);
            sim.nozzle.top_fraction = num.top_fraction;
            sim.numerics = num;
            return Ok(sim);
        }
        let start = self.setup.start.clone().unwrap_or_default();
        start::vertical(
            &fluid,
            self.setup.height,
            self.setup.belt_speed,
            &start,
            self.numerics.clone(),
            self.model(),
        )
    }

    /// A restart from the checkpoint `cp` holding `sim`: the fluid, the height, the
    /// belt speed and the emission length must be the checkpoint's.
    fn check_restart(&self, sim: &Simulation, fluid: &Dimensionless, cp: &Path) -> Result<()> {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0);
        let nz = &sim.nozzle;
        let same_nozzle = close(fluid.diameter, nz.diameter) && close(fluid.u0(), nz.u0);
        let same_gamma = self.ramp.gamma_rate > 0.0 || close(fluid.gamma, sim.model.gamma);
        if !(same_nozzle && same_gamma) {
            return Err(StitchError::invalid(
                "fluid",
                format!(
                    "differs from the fluid of the checkpoint {} (nozzle diameter {:.6e}, \
                     ejection speed {:.6e}, surface tension {:.6e}; this [fluid] gives \
                     {:.6e}, {:.6e}, {:.6e}): a restart continues the checkpoint's fluid \
                     (change surface tension with [ramp] gamma_rate)",
                    cp.display(),
                    nz.diameter,
                    nz.u0,
                    sim.model.gamma,
                    fluid.diameter,
                    fluid.u0(),
                    fluid.gamma
                ),
            ));
        }
        for (field, given, there, how) in [
            (
                "setup.height",
                self.setup.height,
                sim.height(),
                "move the nozzle with [ramp]",
            ),
            (
                "setup.belt_speed",
                self.setup.belt_speed,
                sim.belt.speed,
                "change it with [ramp]",
            ),
            (
                "numerics.emission_length",
                self.numerics.emission_length,
                sim.nozzle.emission_length,
                "the nozzle's vertices are placed with it",
            ),
        ] {
            if !close(given, there) {
                return Err(StitchError::invalid(
                    field,
                    format!(
                        "is {given}, the checkpoint {} has {there}: a restart continues \
                         it (write {there}; {how})",
                        cp.display()
                    ),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deferred_surface_tension_starts_at_zero_and_reaches_the_fluids() {
        let mut sc = Scenario {
            fluid: FluidSpec::from_groups(610.0, 0.37, 1.84),
            ..Scenario::default()
        };
        let g = sc
            .defer_surface_tension(DEFERRED_GAMMA_START, None)
            .unwrap();
        assert!((g - 1.2026e-3).abs() < 1e-6, "{g}");
        assert_eq!(sc.fluid.pi3, 0.0);
        assert_eq!(sc.fluid.dimensionless().unwrap().gamma, 0.0);
        let (mut gamma, mut t, h) = (0.0, 0.0, 0.1);
        while t < DEFERRED_GAMMA_START + DEFERRED_GAMMA_SPAN + 1.0 {
            let before = gamma;
            gamma = sc.ramp.gamma_after_step(gamma, t, h);
            if t < DEFERRED_GAMMA_START - 1e-6 {
                assert_eq!(gamma, 0.0, "t = {t}");
            } else {
                assert!(gamma >= before && gamma <= g);
            }
            t += h;
        }
        assert_eq!(gamma, g, "reached after {DEFERRED_GAMMA_SPAN} time units");
    }
}
