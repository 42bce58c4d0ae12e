//! Height ramps at V = 0 (docs/guide/scenarios.md, `stitch coil`): settle steady
//! coiling at `from`, move the nozzle slowly up to `to` and back down, and measure the
//! coil (frequency, radius, thread radius at the contact) every `spacing` in `H^`, each
//! time over the last `periods` turns of the contact point. Hysteresis and jumps
//! between branches then show as differences between the `up` and `down` rows.
//!
//! The down ramp either continues the up ramp ([`Branches::Sequential`], one thread)
//! or starts from a pass of its own, settled at the top, and runs beside the up ramp
//! on a second thread ([`Branches::Parallel`], the default: half the wall time on two
//! cores).

use super::progress::ProgressSink;
use super::runner::sample;
use crate::analysis::{ContactRecord, coil};
use crate::error::{Result, StitchError};
use crate::math::Vec3;
use crate::scenario::step_gamma;
use crate::sim::Simulation;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::sync::atomic::{AtomicU64, Ordering};

/// Parameters of a ramp.
#[derive(Clone, Debug, Serialize)]
pub struct CoilRamp {
    /// Lower end of the ramp in `H^`: where the coil settles, and where the down ramp
    /// ends.
    pub from: f64,
    /// Upper end of the ramp in `H^`, where the up ramp turns back.
    pub to: f64,
    /// `|dH^/dt|`.
    pub rate: f64,
    /// Settling time at `from` before the ramp starts.
    pub settle: f64,
    /// Spacing in `H^` of the measurements.
    pub spacing: f64,
    /// Turns per measurement window.
    pub periods: f64,
    /// Surface tension switched on while settling, the deferred start:
    /// `(start time, d gamma/dt, final gamma)`, stepped by [`step_gamma`] (an option:
    /// the vertical start works with surface tension, docs/model.md, Start and
    /// ramps).
    pub settle_gamma: Option<(f64, f64, f64)>,
}

impl CoilRamp {
    /// Check that every length, rate and time is positive and `to > from`; the error
    /// names the field.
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
    /// Height of the nozzle `H^` when measured.
    pub h: f64,
    /// Coiling frequency `Omega` over the window (rad per unit time).
    pub omega: f64,
    /// Mean coil radius `R` over the window.
    pub radius: f64,
    /// Mean thread radius at the contact point over the window, `a_1`.
    pub a1: f64,
    /// Relative standard deviation of the coil radius over the window (at most
    /// [`MAX_SCATTER`]).
    pub radius_scatter: f64,
    /// `"up"` or `"down"`: the direction of the ramp.
    pub direction: &'static str,
    /// Time at the end of the window.
    pub time: f64,
}

/// The whole ramp's record.
#[derive(Debug, Default)]
pub struct RampResult {
    /// The measurements, up ramp then down ramp (windows that do not circle are left
    /// out).
    pub points: Vec<CoilPoint>,
    /// The contact point after every step, settling included.
    pub record: ContactRecord,
    /// Thread radius at the contact point, per record sample.
    pub a1: Vec<f64>,
    /// Steps taken, settling included.
    pub steps: u64,
    /// Whether the coil was steady (1% over 5 turns) when the ramp started.
    pub settled_steady: bool,
    /// Why the ramp stopped early (the error chain of the failed step), if it did;
    /// the record and points so far are kept.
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

/// How the down ramp starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Branches {
    /// The down ramp starts from a pass of its own, run beside the up ramp (on a
    /// second thread when there is one): from the settled coil at `from` the nozzle
    /// rises `fast_factor` times faster to `to`, holds there for `hold`, and the
    /// down ramp starts from that state. The up ramp is the sequential one's, bit for
    /// bit; the down ramp starts from a coil settled at `to` rather than from the end
    /// of the slow up ramp.
    #[default]
    Parallel,
    /// The down ramp continues the up ramp (0.2's curve): one thread.
    Sequential,
}

/// The down ramp's own pass up in [`Branches::Parallel`]: how much faster than the
/// ramp it rises (default [`FAST_FACTOR`]) and how long it holds at the top (default
/// [`HOLD`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FastPass {
    /// Rate of the pass up over the ramp's rate.
    pub factor: f64,
    /// Time held at the top before the down ramp starts.
    pub hold: f64,
}

/// Default [`FastPass::factor`]: the pass up costs an eighth of the up ramp.
pub const FAST_FACTOR: f64 = 8.0;
/// Default [`FastPass::hold`]: hundreds of the fall's transit times at the top
/// (a coil period is 0.4 time units at `H^` = 3), 2000 steps of h = 0.1.
pub const HOLD: f64 = 200.0;

impl Default for FastPass {
    fn default() -> Self {
        FastPass {
            factor: FAST_FACTOR,
            hold: HOLD,
        }
    }
}

impl FastPass {
    /// Check that the factor is at least 1 and the hold non-negative (errors name
    /// `fast_factor` and `hold`).
    pub fn validate(&self) -> Result<()> {
        if !(self.factor.is_finite() && self.factor >= 1.0) {
            return Err(StitchError::invalid(
                "fast_factor",
                format!("must be at least 1, got {}", self.factor),
            ));
        }
        if !(self.hold.is_finite() && self.hold >= 0.0) {
            return Err(StitchError::invalid(
                "hold",
                format!("must be non-negative, got {}", self.hold),
            ));
        }
        Ok(())
    }
}

/// Steps of the whole run (settling, the branches and, in parallel, the down ramp's
/// pass up), for a progress report.
pub fn total_steps(ramp: &CoilRamp, branches: Branches, fast: FastPass, h: f64) -> u64 {
    let one = (ramp.to - ramp.from).abs() / ramp.rate;
    let pass = match branches {
        Branches::Sequential => 0.0,
        Branches::Parallel => one / fast.factor + fast.hold,
    };
    ((ramp.settle + 2.0 * one + pass) / h).round() as u64
}

/// Counts the steps of both branches for one progress report.
struct Steps<'a> {
    progress: &'a dyn ProgressSink,
    done: AtomicU64,
}

impl Steps<'_> {
    fn add(&self, n: u64) -> u64 {
        self.done.fetch_add(n, Ordering::Relaxed) + n
    }
}

fn push(sim: &Simulation, res: &mut RampResult) {
    if sample(sim, &mut res.record) {
        res.a1.push(sim.contact().map_or(f64::NAN, |c| c.radius));
    }
}

/// One step of `sim`, recorded in `res`; `false` (with `res.failure` set) when it
/// failed.
fn step(sim: &mut Simulation, res: &mut RampResult) -> bool {
    if let Err(e) = sim.step() {
        res.failure = Some(crate::error::chain(&e));
        return false;
    }
    res.steps += 1;
    push(sim, res);
    true
}

/// Settle `sim` at its height for `ramp.settle`; `false` when a step failed.
fn settle(sim: &mut Simulation, ramp: &CoilRamp, steps: &Steps, res: &mut RampResult) -> bool {
    let h = sim.numerics.h;
    sim.nozzle.velocity = Vec3::ZERO;
    let settle_steps = (ramp.settle / h).round() as u64;
    for k in 0..settle_steps {
        if let Some((start, rate, max)) = ramp.settle_gamma {
            sim.model.gamma = step_gamma(sim.model.gamma, sim.time, h, start, rate, max);
        }
        if !step(sim, res) {
            return false;
        }
        if k % 500 == 0 {
            steps
                .progress
                .message(&format!("settling, t = {:.0}", sim.time));
            steps
                .progress
                .set_position(steps.add(500.min(settle_steps - k)));
        }
    }
    let rec = &res.record;
    res.settled_steady = coil::steady(&rec.t, &rec.x, &rec.y, 5.0, 0.01).is_some();
    true
}

/// Move the nozzle of `sim` at `rate` (signed) until the height passes `target`,
/// measuring every `spacing` as direction `dir` when `dir` is given; `false` when a
/// step failed.
fn branch(
    sim: &mut Simulation,
    ramp: &CoilRamp,
    rate: f64,
    target: f64,
    dir: Option<&'static str>,
    steps: &Steps,
    res: &mut RampResult,
    on_point: &(dyn Fn(&CoilPoint) -> Result<()> + Sync),
) -> Result<bool> {
    let up = rate > 0.0;
    sim.nozzle.velocity = Vec3::EZ * rate;
    let mut next = sim.height();
    let mut counted = res.steps;
    loop {
        let hh = sim.height();
        if (up && hh >= target) || (!up && hh <= target) {
            break;
        }
        if (up && hh >= next) || (!up && hh <= next) {
            if let Some(dir) = dir
                && let Some(p) = measure_tail(res, ramp.periods, hh, dir, sim.time)
            {
                on_point(&p)?;
                res.points.push(p);
            }
            next += rate.signum() * ramp.spacing;
            steps.progress.message(&format!(
                "{}, H = {hh:.3}",
                dir.unwrap_or(if up { "pass up" } else { "pass down" })
            ));
            steps.progress.set_position(steps.add(res.steps - counted));
            counted = res.steps;
        }
        if !step(sim, res) {
            return Ok(false);
        }
    }
    steps.add(res.steps - counted);
    Ok(true)
}

/// Hold `sim` at its height for `time`; `false` when a step failed.
fn hold(sim: &mut Simulation, time: f64, steps: &Steps, res: &mut RampResult) -> bool {
    sim.nozzle.velocity = Vec3::ZERO;
    let n = (time / sim.numerics.h).round() as u64;
    for _ in 0..n {
        if !step(sim, res) {
            return false;
        }
    }
    steps.progress.set_position(steps.add(n));
    true
}

/// The result of the down ramp's own pass in [`Branches::Parallel`].
#[derive(Debug, Default)]
pub struct DownPass {
    /// The contact record from the end of the settling: the pass up, the hold and
    /// the down ramp.
    pub record: ContactRecord,
    /// Thread radius at the contact point, per record sample.
    pub a1: Vec<f64>,
    /// Steps of the pass up and the hold (the down ramp's are in
    /// [`RampResult::steps`]).
    pub pass_steps: u64,
}

/// Run the ramp on `sim` (already built at height `from`) as `branches` says, on up
/// to `threads` threads, calling `on_point` with every measurement as it comes (from
/// either branch). The result holds the points up then down, the record of the
/// settling and the up ramp (sequential: and the down ramp), and the steps of every
/// phase; in parallel, the down ramp's own record comes second. `sim` ends where the
/// up ramp ends (parallel) or at `from` (sequential). Both results are independent of
/// `threads`.
pub fn run(
    sim: &mut Simulation,
    ramp: &CoilRamp,
    branches: Branches,
    fast: FastPass,
    threads: usize,
    progress: &dyn ProgressSink,
    on_point: &(dyn Fn(&CoilPoint) -> Result<()> + Sync),
) -> Result<(RampResult, Option<DownPass>)> {
    ramp.validate()?;
    fast.validate()?;
    let steps = Steps {
        progress,
        done: AtomicU64::new(0),
    };
    let mut res = RampResult::default();
    if !settle(sim, ramp, &steps, &mut res) {
        return Ok((res, None));
    }
    match branches {
        Branches::Sequential => {
            for (dir, sign) in [("up", 1.0), ("down", -1.0)] {
                let target = if sign > 0.0 { ramp.to } else { ramp.from };
                if !branch(
                    sim,
                    ramp,
                    sign * ramp.rate,
                    target,
                    Some(dir),
                    &steps,
                    &mut res,
                    on_point,
                )? {
                    return Ok((res, None));
                }
            }
            sim.nozzle.velocity = Vec3::ZERO;
            Ok((res, None))
        }
        Branches::Parallel => {
            let mut down_sim = sim.clone();
            // The down ramp measures over the record of its own pass.
            let mut down = RampResult::default();
            let up_run = |sim: &mut Simulation, res: &mut RampResult| {
                branch(
                    sim,
                    ramp,
                    ramp.rate,
                    ramp.to,
                    Some("up"),
                    &steps,
                    res,
                    on_point,
                )
            };
            // Returns the steps of the pass up and the hold.
            let down_run = |sim: &mut Simulation, down: &mut RampResult| -> Result<u64> {
                let fast_rate = ramp.rate * fast.factor;
                if !branch(sim, ramp, fast_rate, ramp.to, None, &steps, down, on_point)?
                    || !hold(sim, fast.hold, &steps, down)
                {
                    return Ok(down.steps);
                }
                let pass = down.steps;
                branch(
                    sim,
                    ramp,
                    -ramp.rate,
                    ramp.from,
                    Some("down"),
                    &steps,
                    down,
                    on_point,
                )?;
                Ok(pass)
            };
            let (a, b) = if threads >= 2 {
                rayon::join(
                    || up_run(sim, &mut res),
                    || down_run(&mut down_sim, &mut down),
                )
            } else {
                let a = up_run(sim, &mut res);
                (a, down_run(&mut down_sim, &mut down))
            };
            a?;
            let pass_steps = b?;
            sim.nozzle.velocity = Vec3::ZERO;
            res.steps += down.steps;
            res.points.append(&mut down.points);
            if res.failure.is_none() {
                res.failure = down.failure.take().map(|f| format!("down branch: {f}"));
            }
            Ok((
                res,
                Some(DownPass {
                    record: down.record,
                    a1: down.a1,
                    pass_steps,
                }),
            ))
        }
    }
}
