//! The DVT against the steady-coiling reference: DVT runs started from the
//! reference's solution on a chosen branch ([`super::cross`]), at given numerics;
//! the coil and the time-averaged shape measured at the end; extrapolation in the
//! time step.
//!
//! Starting from the reference only picks the branch: the DVT moves to its own
//! steady coil within a period or two and the thread renews itself from the nozzle
//! in about a hundred time units (docs/model.md, Steady coiling), so the coil measured after
//! `duration - window` time units is the DVT's (checked against its height ramps at
//! `h = 0.1`).

use super::cross;
use crate::analysis::{ContactRecord, coil};
use crate::continuation::equations::{IW, IX};
use crate::continuation::error::{ContinuationError, Result};
use crate::continuation::{Discrete, Setting, Tableau};
use crate::drive::runner::sample;
use crate::model::CapillaryArea;
use crate::sim::Numerics as NumericsSpec;
use crate::thread::Thread;
use serde::Serialize;
use std::f64::consts::PI;

/// How a DVT comparison run is made.
#[derive(Clone, Debug, Serialize)]
pub struct DvtRunOptions {
    /// The DVT's numerics.
    pub numerics: NumericsSpec,
    /// Simulated time.
    pub duration: f64,
    /// Final window over which the coil and the shape are measured.
    pub window: f64,
    /// Heights at which the shape is sampled (0: no shape).
    pub shape_levels: usize,
    /// Shape snapshots taken every this many steps in the window.
    pub shape_every: usize,
}

impl Default for DvtRunOptions {
    fn default() -> Self {
        DvtRunOptions {
            numerics: NumericsSpec::default(),
            duration: 300.0,
            window: 100.0,
            shape_levels: 0,
            shape_every: 20,
        }
    }
}

/// The centre-line's distance from the axis `r` and the thread radius `a` at the
/// height `z`, where the thread followed from the nozzle first comes down to `z`.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct ShapePoint {
    /// Height above the plate.
    pub z: f64,
    /// Distance of the centre-line from the axis.
    pub r: f64,
    /// Thread radius.
    pub a: f64,
}

/// What a DVT comparison run measured.
#[derive(Clone, Debug, Serialize)]
pub struct DvtCoil {
    /// Coiling frequency `Omega^` over the window (rad per unit time).
    pub omega: f64,
    /// Mean coil radius `R^` over the window.
    pub radius: f64,
    /// Thread radius at the contact point (mean over the window).
    pub a1: f64,
    /// Relative standard deviation of the coil radius over the window.
    pub radius_scatter: f64,
    /// Turns in the window.
    pub periods: f64,
    /// Time-averaged shape (empty unless asked for).
    pub shape: Vec<ShapePoint>,
    /// Mean number of vertices over the run.
    pub mean_vertices: f64,
    /// Time steps of the run.
    pub steps: u64,
    /// Sub-steps per step (the step is halved when many vertices land at once, so
    /// the effective time step is `h` divided by this, on average).
    pub substeps_per_step: f64,
    /// Wall-clock time of the run (s).
    pub wall_seconds: f64,
}

/// The heights `z_k = H (k + 1/2) / levels`, top first.
fn levels(height: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| height * (1.0 - (k as f64 + 0.5) / n as f64))
        .collect()
}

/// The shape of a DVT thread at the heights `zs` (NaN where it does not reach).
pub fn thread_shape(th: &Thread, zs: &[f64]) -> Vec<ShapePoint> {
    zs.iter()
        .map(|&z| {
            for j in 1..th.n_edges() {
                let (a, b) = (th.pos[j], th.pos[j + 1]);
                if a.z() > z && b.z() <= z {
                    let t = (a.z() - z) / (a.z() - b.z());
                    let p = a + (b - a) * t;
                    let l = (b - a).norm();
                    return ShapePoint {
                        z,
                        r: p.x().hypot(p.y()),
                        a: (th.vol[j] / (PI * l)).sqrt(),
                    };
                }
            }
            ShapePoint {
                z,
                r: f64::NAN,
                a: f64::NAN,
            }
        })
        .collect()
}

/// The shape of a steady solution at `levels` heights (same definition).
pub fn solution_shape(
    sol: &Discrete,
    tab: &Tableau,
    setting: &Setting,
    n: usize,
) -> Vec<ShapePoint> {
    let q = setting.coefficients().flow_rate;
    let zs = levels(setting.height, n);
    // Sample the polynomials finely, then interpolate at the first crossings.
    let k = 40 * sol.intervals();
    let pts: Vec<(f64, f64, f64)> = (0..=k)
        .map(|i| {
            let y = sol.eval(tab, i as f64 / k as f64);
            (
                y[IX + 2],
                y[IX].hypot(y[IX + 1]),
                (q / (PI * y[IW].exp())).sqrt(),
            )
        })
        .collect();
    zs.iter()
        .map(|&z| {
            for w in pts.windows(2) {
                if w[0].0 > z && w[1].0 <= z {
                    let t = (w[0].0 - z) / (w[0].0 - w[1].0);
                    return ShapePoint {
                        z,
                        r: w[0].1 + t * (w[1].1 - w[0].1),
                        a: w[0].2 + t * (w[1].2 - w[0].2),
                    };
                }
            }
            ShapePoint {
                z,
                r: f64::NAN,
                a: f64::NAN,
            }
        })
        .collect()
}

/// Run the DVT from `sol` and measure its coil over the final window.
pub fn run_dvt(
    sol: &Discrete,
    tab: &Tableau,
    setting: &Setting,
    opts: &DvtRunOptions,
) -> Result<DvtCoil> {
    let t0 = std::time::Instant::now();
    let mut sim = cross::dvt_state(sol, tab, setting, &opts.numerics)?;
    let h = sim.numerics.h;
    let steps = (opts.duration / h).round() as u64;
    let start_window = opts.duration - opts.window;
    let zs = levels(setting.height, opts.shape_levels);
    let mut sums = vec![(0.0, 0.0, 0usize); zs.len()];
    let mut rec = ContactRecord::default();
    let mut a1 = Vec::new();
    let mut nsum = 0.0;
    let mut subs = 0u64;
    for k in 0..steps {
        subs += u64::from(sim.step().map_err(ContinuationError::Dvt)?.substeps);
        nsum += sim.thread.n_vertices() as f64;
        if sim.time < start_window {
            continue;
        }
        if sample(&sim, &mut rec) {
            a1.push(sim.contact().map_or(f64::NAN, |c| c.radius));
        }
        if !zs.is_empty() && k % opts.shape_every.max(1) as u64 == 0 {
            for (s, p) in sums.iter_mut().zip(thread_shape(&sim.thread, &zs)) {
                if p.r.is_finite() {
                    s.0 += p.r;
                    s.1 += p.a;
                    s.2 += 1;
                }
            }
        }
    }
    let m = coil::measure(&rec.t, &rec.x, &rec.y).ok_or_else(|| {
        ContinuationError::invalid(
            "dvt",
            format!("the DVT thread does not coil at H^ = {}", setting.height),
        )
    })?;
    let a1m = a1.iter().filter(|v| v.is_finite()).sum::<f64>() / a1.len().max(1) as f64;
    Ok(DvtCoil {
        omega: m.omega,
        radius: m.radius,
        a1: a1m,
        radius_scatter: m.radius_scatter,
        periods: m.periods,
        shape: zs
            .iter()
            .zip(&sums)
            .map(|(&z, s)| ShapePoint {
                z,
                r: if s.2 > 0 { s.0 / s.2 as f64 } else { f64::NAN },
                a: if s.2 > 0 { s.1 / s.2 as f64 } else { f64::NAN },
            })
            .collect(),
        mean_vertices: nsum / steps.max(1) as f64,
        steps,
        substeps_per_step: subs as f64 / steps.max(1) as f64,
        wall_seconds: t0.elapsed().as_secs_f64(),
    })
}

/// First-order Richardson extrapolation to `h -> 0` from values at `h` and `h/2`:
/// `2 X(h/2) - X(h)`.
pub fn richardson(x_h: f64, x_half: f64) -> f64 {
    2.0 * x_half - x_h
}

/// The default numerics with time step `h`, every length (emission length,
/// nominal edge lengths far from and at the belt) multiplied by `lengths`, and the
/// surface area `area` (the continuation's capillary tension `pi gamma a` is that of
/// [`CapillaryArea::Cylinders`], docs/model.md, Steady coiling).
pub fn numerics(h: f64, lengths: f64, area: CapillaryArea) -> NumericsSpec {
    let d = NumericsSpec::default();
    let l_far = if d.l_far > 0.0 {
        d.l_far
    } else {
        2.0 * d.emission_length
    };
    NumericsSpec {
        h,
        emission_length: d.emission_length * lengths,
        l_far: l_far * lengths,
        l_near: d.l_near * lengths,
        capillary_area: area,
        ..d
    }
}
