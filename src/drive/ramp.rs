//! Height ramps at V = 0 (issue 3): settle steady coiling at `from`, move the nozzle
//! slowly up to `to` and back down, and measure the coil (frequency, radius, thread
//! radius at the contact) every `spacing` in `H^`, each time over the last
//! `periods` turns of the contact point. Hysteresis and jumps between branches then
//! show as differences between the `up` and `down` rows.

use super::progress::ProgressSink;
use super::runner::sample;
use crate::analysis::{ContactRecord, coil};
use crate::error::{Result, StitchError};
use crate::math::Vec3;
use crate::scenario::step_gamma;
use crate::sim::Simulation;
use serde::Serialize;
use std::f64::consts::PI;

/// Parameters of a ramp.
#[derive(Clone, Debug, Serialize)]
pub struct CoilRamp {
    pub from: f64,
    pub to: f64,
    /// `|dH^/dt|`.
    pub rate: f64,
    /// Settling time at `from` before the ramp starts.
    pub settle: f64,
    /// Spacing in `H^` of the measurements.
    pub spacing: f64,
    /// Turns per measurement window.
    pub periods: f64,
    /// Surface tension switched on while settling: `(start time, d gamma/dt, gamma)`
    /// (a vertical start with surface tension fails; see the README).
    pub settle_gamma: Option<(f64, f64, f64)>,
}

impl CoilRamp {
    pub fn validate(&self) -> Result<()> {
        for (f, v) in [
            ("from", self.from),
            ("to", self.to),
            ("rate", self.rate),
            ("settle", self.settle),
            ("spacing", self.spacing),
            ("periods", self.periods),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(StitchError::invalid(
                    f,
                    format!("must be positive, got {v}"),
                ));
            }
        }
        if self.to <= self.from {
            return Err(StitchError::invalid(
                "to",
                format!("must exceed from = {}", self.from),
            ));
        }
        Ok(())
    }
}

/// One measurement along the ramp.
#[derive(Clone, Debug, Serialize)]
pub struct CoilPoint {
    pub h: f64,
    pub omega: f64,
    pub radius: f64,
    pub a1: f64,
    pub radius_scatter: f64,
    pub direction: &'static str,
    pub time: f64,
}

/// The whole ramp's record.
#[derive(Debug, Default)]
pub struct RampResult {
    pub points: Vec<CoilPoint>,
    pub record: ContactRecord,
    /// Thread radius at the contact point, per record sample.
    pub a1: Vec<f64>,
    pub steps: u64,
    /// Whether the coil was steady (1% over 5 turns) when the ramp started.
    pub settled_steady: bool,
    pub failure: Option<String>,
}

/// Largest relative radius scatter of a window still counted as coiling.
pub const MAX_SCATTER: f64 = 0.25;

fn measure_tail(
    res: &RampResult,
    periods: f64,
    h: f64,
    dir: &'static str,
    time: f64,
) -> Option<CoilPoint> {
    let rec = &res.record;
    let n = rec.len();
    // Estimate the period over a short tail, then measure over `periods` turns.
    let k0 = n.saturating_sub(400);
    let est = coil::measure(&rec.t[k0..], &rec.x[k0..], &rec.y[k0..])?;
    let span = periods * 2.0 * PI / est.omega.max(1e-6);
    let t_end = rec.t[n - 1];
    let i0 = rec.t.partition_point(|&t| t < t_end - span);
    let m = coil::measure(&rec.t[i0..], &rec.x[i0..], &rec.y[i0..])?;
    // A contact point that does not circle (a transition between branches) has no
    // coiling frequency: such windows are not recorded.
    if m.radius_scatter > MAX_SCATTER || m.periods < 0.5 * periods {
        return None;
    }
    let a1 = res.a1[i0..].iter().sum::<f64>() / (n - i0) as f64;
    Some(CoilPoint {
        h,
        omega: m.omega,
        radius: m.radius,
        a1,
        radius_scatter: m.radius_scatter,
        direction: dir,
        time,
    })
}

/// Run the ramp on `sim` (already built at height `from`), calling `on_point` with
/// every new measurement (so that a caller can write results as they come).
pub fn run(
    sim: &mut Simulation,
    ramp: &CoilRamp,
    progress: &dyn ProgressSink,
    on_point: &mut dyn FnMut(&CoilPoint) -> Result<()>,
) -> Result<RampResult> {
    ramp.validate()?;
    let mut res = RampResult::default();
    let h = sim.numerics.h;
    let push = |sim: &Simulation, res: &mut RampResult| {
        if sample(sim, &mut res.record) {
            res.a1.push(sim.contact().map_or(f64::NAN, |c| c.radius));
        }
    };
    // Settle.
    sim.nozzle.velocity = Vec3::ZERO;
    let settle_steps = (ramp.settle / h).round() as u64;
    for k in 0..settle_steps {
        if let Some((start, rate, max)) = ramp.settle_gamma {
            sim.model.gamma = step_gamma(sim.model.gamma, sim.time, h, start, rate, max);
        }
        if let Err(e) = sim.step() {
            res.failure = Some(crate::error::chain(&e));
            return Ok(res);
        }
        res.steps += 1;
        push(sim, &mut res);
        if k % 500 == 0 {
            progress.message(&format!("settling, t = {:.0}", sim.time));
        }
    }
    let rec = &res.record;
    res.settled_steady = coil::steady(&rec.t, &rec.x, &rec.y, 5.0, 0.01).is_some();
    for (dir, sign) in [("up", 1.0), ("down", -1.0)] {
        sim.nozzle.velocity = Vec3::EZ * (sign * ramp.rate);
        let target = if sign > 0.0 { ramp.to } else { ramp.from };
        let mut next = sim.height();
        loop {
            let hh = sim.height();
            if (sign > 0.0 && hh >= target) || (sign < 0.0 && hh <= target) {
                break;
            }
            if (sign > 0.0 && hh >= next) || (sign < 0.0 && hh <= next) {
                if let Some(p) = measure_tail(&res, ramp.periods, hh, dir, sim.time) {
                    on_point(&p)?;
                    res.points.push(p);
                }
                next += sign * ramp.spacing;
                progress.message(&format!("{dir}, H = {hh:.3}"));
                progress.set_position(res.steps);
            }
            if let Err(e) = sim.step() {
                res.failure = Some(crate::error::chain(&e));
                return Ok(res);
            }
            res.steps += 1;
            push(sim, &mut res);
        }
    }
    sim.nozzle.velocity = Vec3::ZERO;
    Ok(res)
}
