//! Scenario files (TOML): fluid, set-up, numerics, outputs, ramps — validated with
//! errors that name the offending field. See `examples/*.toml` and the README.

use crate::adapt::RefineProfile;
use crate::error::{
    Result, StitchError, require_non_negative as non_negative, require_positive as positive,
};
use crate::model::{CapillaryArea, CapillaryMode, Model};
use crate::sim::start::{self, VerticalStart};
use crate::sim::{Capture, Landing, Numerics, Simulation};
use crate::units::{Dimensionless, Groups, Physical};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The fluid: dimensionless groups, or physical values (which then take precedence).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FluidSpec {
    pub pi1: f64,
    pub pi2: f64,
    pub pi3: f64,
    /// Physical values in SI units (`nu, rho, gamma, diameter, flow_rate, g`).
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
    /// Fall height `H^` (nozzle exit above the belt).
    pub height: f64,
    /// Belt speed `V^`.
    pub belt_speed: f64,
    /// Duration of the run (dimensionless time).
    pub duration: f64,
    /// The vertical start (ignored when starting from a checkpoint).
    pub start: VerticalStart,
    /// Continue from this checkpoint instead of starting vertical.
    pub checkpoint: Option<PathBuf>,
}

impl Default for Setup {
    fn default() -> Self {
        Setup {
            height: 0.86,
            belt_speed: 0.0,
            duration: 100.0,
            start: VerticalStart::default(),
            checkpoint: None,
        }
    }
}

/// How the twisting modulus is modelled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Twist {
    /// Physical twisting modulus `2 mu I`.
    #[default]
    Physical,
    /// Twist-compliant (modulus 1e-3 of the physical one; see README limitations).
    Compliant,
}

/// Numerical parameters.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NumericsSpec {
    pub h: f64,
    /// Emission length `l_e` (converged default 0.0025: half the paper's 0.86/172).
    pub emission_length: f64,
    /// Inflow edge length after an emission, in units of `l_e` (see `Nozzle`).
    /// Default 3: the inflow edge then varies between 3 and 4 `l_e` (not 1 and 2),
    /// which removes a slow modulation of the lower coiling branch at H^ = 1.3
    /// (radius scatter 5.5% -> 2.1% with 0.1.0's roll-back; 1.24% now) and shrinks the emission-frequency ripple of a
    /// dragged thread's contact point by ~0.7x (`tests/coiling.rs`, README).
    pub top_fraction: f64,
    pub landing: Landing,
    pub capture: Capture,
    pub max_captures: usize,
    pub max_halvings: u32,
    /// Nominal edge length far from the belt (0: twice the emission length).
    pub l_far: f64,
    /// Nominal edge length at the belt.
    pub l_near: f64,
    /// Decay height of the nominal length near the belt.
    pub decay: f64,
    /// Edges shorter than this fraction of their nominal length are merged with a
    /// neighbour (default 0.25; 0 disables coarsening; must be below 1/2, the
    /// shortest child of a split).
    pub merge_fraction: f64,
    pub contact_height: f64,
    pub max_speed: f64,
    /// Seeded lateral nozzle jitter per step (keeps planar states from sticking).
    pub jitter: f64,
    pub seed: u64,
    pub twist: Twist,
    pub capillary: CapillaryMode,
    /// Lateral area in the surface energy: `"frustums"` (default: the edges'
    /// cylinders joined by conical transitions, which adds the axial curvature) or
    /// `"cylinders"` (the paper's slender limit; from a vertical start it sheds
    /// bulges from the nozzle region).
    pub capillary_area: CapillaryArea,
}

impl Default for NumericsSpec {
    fn default() -> Self {
        let n = Numerics::default();
        NumericsSpec {
            h: n.h,
            emission_length: 0.0025,
            top_fraction: 3.0,
            landing: n.landing,
            capture: n.capture,
            max_captures: n.max_captures,
            max_halvings: n.max_halvings,
            l_far: 0.0,
            l_near: n.refine.l_near,
            decay: n.refine.decay,
            merge_fraction: n.refine.merge_fraction,
            contact_height: n.contact_height,
            max_speed: n.max_speed,
            jitter: n.jitter,
            seed: n.seed,
            twist: Twist::Physical,
            capillary: CapillaryMode::default(),
            capillary_area: CapillaryArea::default(),
        }
    }
}

/// What is written, and how often.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// Record the contact point every this many steps.
    pub sample_every: usize,
    /// Write a VTK snapshot every this much time (0: none).
    pub snapshot_every: f64,
    /// Write a checkpoint every this much time (0: only at the end).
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
    /// `dH^/dt` (the nozzle moves vertically).
    pub height_rate: f64,
    /// `dV^/dt`.
    pub belt_rate: f64,
    /// `d gamma^/dt`: surface tension switched on gradually (model.md §5), e.g. from
    /// a checkpointed Pi3 = 0 coil; stops at `gamma_max`.
    pub gamma_rate: f64,
    /// Largest surface tension `gamma^` the ramp reaches.
    pub gamma_max: f64,
    /// Time at which the surface-tension ramp starts (e.g. once the start-up
    /// transient has drained).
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

/// A complete scenario.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    pub fluid: FluidSpec,
    pub setup: Setup,
    pub numerics: NumericsSpec,
    pub output: OutputSpec,
    pub ramp: Ramp,
}

impl Scenario {
    /// Read and validate a TOML scenario file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| StitchError::io(path, e))?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// Parse and validate TOML text (`name` is used in error messages).
    pub fn from_toml(text: &str, name: &str) -> Result<Self> {
        let sc: Scenario = toml::from_str(text).map_err(|e| {
            StitchError::parse(
                name.to_string(),
                e.to_string().replace('\n', " ").trim().to_string(),
            )
        })?;
        sc.validate()?;
        Ok(sc)
    }

    /// Check every value.
    pub fn validate(&self) -> Result<()> {
        self.fluid.dimensionless()?;
        positive("setup.height", self.setup.height)?;
        if !self.setup.belt_speed.is_finite() {
            return Err(StitchError::invalid("setup.belt_speed", "must be finite"));
        }
        positive("setup.duration", self.setup.duration)?;
        if self.setup.start.segments < 4 {
            return Err(StitchError::invalid(
                "setup.start.segments",
                "must be at least 4",
            ));
        }
        non_negative("setup.start.perturbation", self.setup.start.perturbation)?;
        let n = &self.numerics;
        positive("numerics.h", n.h)?;
        positive("numerics.emission_length", n.emission_length)?;
        positive("numerics.top_fraction", n.top_fraction)?;
        if n.top_fraction > 8.0 {
            return Err(StitchError::invalid(
                "numerics.top_fraction",
                "must be at most 8",
            ));
        }
        non_negative("numerics.l_far", n.l_far)?;
        positive("numerics.l_near", n.l_near)?;
        positive("numerics.decay", n.decay)?;
        non_negative("numerics.merge_fraction", n.merge_fraction)?;
        if n.merge_fraction >= 0.5 {
            return Err(StitchError::invalid(
                "numerics.merge_fraction",
                format!(
                    "must be below 0.5 (a split's children are half their parent), got {}",
                    n.merge_fraction
                ),
            ));
        }
        positive("numerics.contact_height", n.contact_height)?;
        positive("numerics.max_speed", n.max_speed)?;
        non_negative("numerics.jitter", n.jitter)?;
        if n.max_captures == 0 {
            return Err(StitchError::invalid(
                "numerics.max_captures",
                "must be at least 1",
            ));
        }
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
        Ok(())
    }

    /// The simulation's numerical parameters.
    pub fn sim_numerics(&self) -> Numerics {
        let n = &self.numerics;
        Numerics {
            h: n.h,
            landing: n.landing,
            capture: n.capture,
            max_captures: n.max_captures,
            max_halvings: n.max_halvings,
            refine: RefineProfile {
                l_far: if n.l_far > 0.0 {
                    n.l_far
                } else {
                    2.0 * n.emission_length
                },
                l_near: n.l_near,
                decay: n.decay,
                min_volume: 0.0,
                merge_fraction: n.merge_fraction,
            },
            contact_height: n.contact_height,
            max_speed: n.max_speed,
            jitter: n.jitter,
            seed: n.seed,
        }
    }

    /// The model (material constants from the fluid are set by the start).
    pub fn model(&self) -> Model {
        let base = match self.numerics.twist {
            Twist::Physical => Model::default(),
            Twist::Compliant => Model {
                twist_factor: 1e-3,
                ..Model::default()
            },
        };
        Model {
            capillary: self.numerics.capillary,
            capillary_area: self.numerics.capillary_area,
            ..base
        }
    }

    /// Start without surface tension and switch the fluid's on from `start` at `rate`
    /// (default: reached [`DEFERRED_GAMMA_SPAN`] after `start`): a vertical start with
    /// surface tension fails (README, "Known limitations"). Returns the fluid's
    /// `gamma^`. The fluid is left as given, except that its surface tension is zero.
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

    /// Build the simulation: from the checkpoint if one is named, else vertical.
    pub fn build(&self) -> Result<Simulation> {
        self.validate()?;
        if let Some(cp) = &self.setup.checkpoint {
            return crate::sim::checkpoint::load(cp);
        }
        let fluid = self.fluid.dimensionless()?;
        start::vertical(
            &fluid,
            self.setup.height,
            self.setup.belt_speed,
            &self.setup.start,
            Some(self.numerics.emission_length),
            self.numerics.top_fraction,
            self.sim_numerics(),
            self.model(),
        )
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
