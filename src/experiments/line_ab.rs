//! The paper's line AB (`stitch line-ab`): settle at `H^ = 0.55` on a belt at
//! `V^ = 0.02`, then raise the nozzle to `H^ = 1.55` at 1/7850 per time unit (78,500
//! steps of h = 0.1) from the settled checkpoint; the ramp's contact record is then
//! analysed window by window.
//!
//! With surface tension (`pi3 > 0`) the settling starts vertical with it, or, with
//! `defer_gamma`, without it, switching the fluid's on from [`DEFERRED_GAMMA_START`]
//! (see [`Scenario::defer_surface_tension`]); the ramp continues from the checkpoint,
//! which carries the surface tension.

use crate::error::Result;
use crate::scenario::{DEFERRED_GAMMA_START, FluidSpec, Scenario, Setup};
use serde::Serialize;
use std::path::PathBuf;

/// Height at A.
pub const H_A: f64 = 0.55;
/// Height at B.
pub const H_B: f64 = 1.55;
/// Belt speed along the line.
pub const BELT_SPEED: f64 = 0.02;
/// Rate of the height ramp, `dH^/dt` (the paper's 1/7850).
pub const RATE: f64 = 1.0 / 7850.0;
/// Settling time at A.
pub const SETTLE: f64 = 1500.0;

/// Parameters of line AB (the defaults are those of `stitch line-ab`).
#[derive(Clone, Debug, Serialize)]
pub struct LineAb {
    /// Viscous-gravity group Pi1 (default 610, Morris 2008; the paper's diagram
    /// captions quote 670).
    pub pi1: f64,
    /// Surface-tension group Pi3 (default 0; Pi2 = 0.37).
    pub pi3: f64,
    /// Seeded nozzle jitter (default 1e-6: keeps the planar catenary from sticking).
    pub jitter: f64,
    /// The `[numerics]` of both phases (default: the defaults), but for the jitter.
    pub numerics: Option<crate::sim::Numerics>,
    /// With `pi3 > 0`: the deferred start instead of a vertical start with surface
    /// tension (default false).
    pub defer_gamma: bool,
}

impl Default for LineAb {
    fn default() -> Self {
        LineAb {
            pi1: 610.0,
            pi3: 0.0,
            jitter: 1e-6,
            numerics: None,
            defer_gamma: false,
        }
    }
}

impl LineAb {
    /// The settling phase at A: no snapshots, a checkpoint every 500 time units.
    pub fn settle_scenario(&self) -> Result<Scenario> {
        let mut settle = Scenario {
            fluid: FluidSpec::from_groups(self.pi1, 0.37, self.pi3),
            setup: Setup {
                height: H_A,
                belt_speed: BELT_SPEED,
                duration: SETTLE,
                ..Setup::default()
            },
            ..Scenario::default()
        };
        if let Some(n) = &self.numerics {
            settle.numerics = n.clone();
        }
        settle.numerics.jitter = self.jitter;
        if self.pi3 > 0.0 && self.defer_gamma {
            settle.defer_surface_tension(DEFERRED_GAMMA_START, None)?;
        }
        settle.output.snapshot_every = 0.0;
        settle.output.checkpoint_every = 500.0;
        settle.validate()?;
        Ok(settle)
    }

    /// The ramp from A to B, continuing from the settling's `checkpoint`; its fluid
    /// records the given `pi3` (the checkpoint carries the ramped-up surface tension).
    pub fn ramp_scenario(&self, settle: &Scenario, checkpoint: PathBuf) -> Scenario {
        let mut ramp = settle.clone();
        ramp.ramp = Default::default();
        ramp.fluid.pi3 = self.pi3;
        ramp.setup.checkpoint = Some(checkpoint);
        ramp.setup.duration = (H_B - H_A) / RATE;
        ramp.ramp.height_rate = RATE;
        ramp.output.checkpoint_every = 1000.0;
        ramp
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ramp_continues_the_settling_from_a_to_b() {
        for (pi3, defer_gamma) in [(0.0, false), (1.84, false), (1.84, true)] {
            let ab = LineAb {
                pi3,
                defer_gamma,
                ..LineAb::default()
            };
            let s = ab.settle_scenario().unwrap();
            assert_eq!((s.setup.height, s.setup.belt_speed), (H_A, BELT_SPEED));
            assert_eq!(s.numerics.jitter, 1e-6);
            let deferred = pi3 > 0.0 && defer_gamma;
            let settle_pi3 = if deferred { 0.0 } else { pi3 };
            assert_eq!(
                s.fluid.pi3, settle_pi3,
                "deferred: settles without surface tension"
            );
            assert_eq!(s.ramp.gamma_rate > 0.0, deferred);
            let r = ab.ramp_scenario(&s, "cp.json".into());
            assert_eq!(r.fluid.pi3, pi3);
            assert_eq!(r.ramp.gamma_rate, 0.0, "no second surface-tension ramp");
            assert_eq!(r.ramp.height_rate, RATE);
            let end = H_A + r.ramp.height_rate * r.setup.duration;
            assert!((end - H_B).abs() < 1e-12, "{end}");
            assert!((r.setup.duration / r.numerics.h - 78_500.0).abs() < 1e-6);
            assert_eq!(r.setup.checkpoint, Some("cp.json".into()));
        }
    }
}
