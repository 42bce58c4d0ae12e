//! The paper's start (model.md §10): a vertical thread of uniform radius (the
//! nozzle's) in equal segments from the nozzle down to the belt, its lower end clamped
//! to the belt, with a tiny seeded lateral perturbation of the free vertices (a
//! perfectly straight thread is a symmetric state that never buckles).

use super::{Numerics, Simulation};
use crate::bc::{Belt, Nozzle};
use crate::error::{Result, StitchError};
use crate::math::Vec3;
use crate::model::Model;
use crate::units::Dimensionless;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Parameters of the vertical start.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VerticalStart {
    /// Number of equal segments between the nozzle exit and the belt (paper: 172).
    pub segments: usize,
    /// Size of the random lateral offsets of the free vertices.
    pub perturbation: f64,
    /// Seed of the perturbation.
    pub seed: u64,
}

impl Default for VerticalStart {
    fn default() -> Self {
        VerticalStart {
            segments: 172,
            perturbation: 1e-4,
            seed: 1,
        }
    }
}

/// Build the simulation of a nozzle at height `height` over a belt moving at
/// `belt_speed`, for the fluid `fluid`, starting vertical. The emission length is the
/// initial segment length `height / segments` unless `emission_length` is given.
pub fn vertical(
    fluid: &Dimensionless,
    height: f64,
    belt_speed: f64,
    start: &VerticalStart,
    emission_length: Option<f64>,
    top_fraction: f64,
    mut numerics: Numerics,
    model: Model,
) -> Result<Simulation> {
    if !(height.is_finite() && height > 0.0) {
        return Err(StitchError::invalid(
            "height",
            format!("must be positive, got {height}"),
        ));
    }
    if !belt_speed.is_finite() {
        return Err(StitchError::invalid("belt_speed", "must be finite"));
    }
    if start.segments < 4 {
        return Err(StitchError::invalid("segments", "must be at least 4"));
    }
    let seg = height / start.segments as f64;
    let l_e = emission_length.unwrap_or(seg);
    if !(l_e.is_finite() && l_e > 0.0) {
        return Err(StitchError::invalid("emission_length", "must be positive"));
    }
    if numerics.refine.l_far <= 0.0 {
        numerics.refine.l_far = 2.0 * l_e;
    }
    let a0 = std::f64::consts::PI * fluid.diameter * fluid.diameter / 4.0;
    if numerics.refine.min_volume <= 0.0 {
        numerics.refine.min_volume = 1e-5 * a0 * l_e;
    }
    let nozzle = Nozzle {
        exit: Vec3::new(0.0, 0.0, height),
        velocity: Vec3::ZERO,
        diameter: fluid.diameter,
        u0: fluid.u0(),
        emission_length: l_e,
        emitted: 0.0,
        emissions: 0,
        top_fraction,
    };
    let mut th = nozzle.vertical_thread(height, start.segments, nozzle.area());
    let mut rng = ChaCha8Rng::seed_from_u64(start.seed);
    let n = th.n_vertices();
    for i in Nozzle::FIRST_FREE..n - 1 {
        let dx = start.perturbation * rng.random_range(-1.0..1.0);
        let dy = start.perturbation * rng.random_range(-1.0..1.0);
        th.pos[i] += Vec3::new(dx, dy, 0.0);
    }
    th.landed[n - 1] = true;
    th.vel[n - 1] = Vec3::EX * belt_speed;
    let model = Model {
        gamma: fluid.gamma,
        ..model
    };
    Ok(Simulation::new(
        model,
        nozzle,
        Belt::new(belt_speed),
        th,
        numerics,
    ))
}
