//! The steady-coiling curve `Omega^_c(H^)` at `V^ = 0` (`stitch coil`): settle at the
//! lowest height, ramp the nozzle up to the highest and back down
//! ([`crate::drive::ramp`]), measuring the coil every `spacing` in `H^`.
//!
//! With surface tension (`pi3 > 0`) the thread starts vertical with it, unless
//! `defer_gamma`: then it settles without surface tension and the fluid's is switched
//! on from [`DEFERRED_GAMMA_START`] over [`crate::scenario::DEFERRED_GAMMA_SPAN`] (see
//! [`Scenario::defer_surface_tension`]), and the settling must last at least
//! [`MIN_SETTLE_WITH_SURFACE_TENSION`].
//!
//! The down ramp runs beside the up ramp from a pass of its own by default
//! ([`Branches::Parallel`]; [`Branches::Sequential`] continues the up ramp, as 0.2
//! did).
//!
//! Outputs in the output directory: `coiling.csv` (`h,omega,radius,a1,direction`,
//! written as the ramps go, so an interrupted ramp loses nothing, and rewritten at the
//! end up rows first, then down), `scatter.csv`, `contact.npy` (settling and up ramp;
//! sequential: and the down ramp), `contact_down.npy` (parallel: the down ramp's pass
//! up, hold and ramp, from the end of the settling) and `summary.json` ([`Summary`]).

use crate::drive::ProgressSink;
use crate::drive::ramp::{self, Branches, CoilPoint, CoilRamp, FastPass, RampResult};
use crate::error::{Result, StitchError};
use crate::io::{Provenance, ensure_dir, npy, write_csv, write_json};
use crate::scenario::{DEFERRED_GAMMA_SPAN, DEFERRED_GAMMA_START, FluidSpec, Scenario, Setup};
use serde::Serialize;
use std::io::Write;
use std::path::Path;

/// Shortest settling with surface tension: the deferred ramp ends at
/// `DEFERRED_GAMMA_START + DEFERRED_GAMMA_SPAN` (t = 800), and the coil then needs
/// 200 time units to settle before the height ramp starts.
pub const MIN_SETTLE_WITH_SURFACE_TENSION: f64 = DEFERRED_GAMMA_START + DEFERRED_GAMMA_SPAN + 200.0;

/// Parameters of the coiling curve (the defaults are those of `stitch coil`, which
/// requires `from` and `to`).
#[derive(Clone, Debug, Serialize)]
pub struct CoilingCurve {
    /// Viscous-gravity group Pi1 (default 610, Morris 2008).
    pub pi1: f64,
    /// Pi2 (default 0.37, Morris 2008).
    pub pi2: f64,
    /// Surface-tension group Pi3 (default 0).
    pub pi3: f64,
    /// Lowest height (default 0.45).
    pub from: f64,
    /// Highest height (default 2.0).
    pub to: f64,
    /// Ramp rate `|dH^/dt|` (default 1.27e-4, the paper's pace along line AB, 1/7850).
    pub rate: f64,
    /// Settling time at the lowest height (default 1500).
    pub settle: f64,
    /// Spacing in `H^` of the measurements (default 0.02).
    pub spacing: f64,
    /// Turns per measurement window (default 5).
    pub periods: f64,
    /// Time step (default 0.1, both presets'), in place of the preset's.
    pub h: f64,
    /// The numerics preset (default `default`; [`crate::sim::Preset`]).
    pub preset: crate::sim::Preset,
    /// With `pi3 > 0`: the deferred start (settle without surface tension, switch it
    /// on from t = 500 to 800) instead of a vertical start with it (default false).
    pub defer_gamma: bool,
    /// How the down ramp starts (default [`Branches::Parallel`]).
    pub branches: Branches,
    /// The down ramp's own pass up, with [`Branches::Parallel`] (default
    /// [`FastPass::default`]).
    pub fast_pass: FastPass,
    /// Threads (1 runs the branches one after the other, with the same results;
    /// default 2).
    pub threads: usize,
}

impl Default for CoilingCurve {
    fn default() -> Self {
        CoilingCurve {
            pi1: 610.0,
            pi2: 0.37,
            pi3: 0.0,
            from: 0.45,
            to: 2.0,
            rate: 1.27e-4,
            settle: 1500.0,
            spacing: 0.02,
            periods: 5.0,
            h: 0.1,
            preset: crate::sim::Preset::Default,
            defer_gamma: false,
            branches: Branches::default(),
            fast_pass: FastPass::default(),
            threads: 2,
        }
    }
}

/// `summary.json` of a coiling curve.
#[derive(Debug, Serialize)]
pub struct Summary<'a> {
    /// Version, command and the scenario (its `pi3` the fluid's, which the settling
    /// ramp brings the surface tension up to).
    #[serde(flatten)]
    pub provenance: Provenance<'a, Scenario>,
    /// The ramp.
    pub ramp: &'a CoilRamp,
    /// How the down ramp started.
    pub branches: Branches,
    /// The down ramp's own pass up (parallel branches).
    pub fast_pass: Option<FastPass>,
    /// Threads the branches ran on.
    pub threads: usize,
    /// Measurements taken.
    pub points: usize,
    /// Steps run (every branch and pass).
    pub steps: u64,
    /// Steps of the down ramp's pass up and hold (parallel branches; in `steps`).
    pub pass_steps: u64,
    /// CPU time of the run, every thread (s; 0 where the platform does not report
    /// it).
    pub cpu_seconds: f64,
    /// Whether the coil was steady when the ramp started.
    pub settled_steady: bool,
    /// Wall-clock time of the ramp (s).
    pub wall_seconds: f64,
    /// Wall-clock time per step (µs).
    pub us_per_step: f64,
    /// A failed step's message.
    pub failure: Option<String>,
}

impl CoilingCurve {
    /// The scenario at the lowest height and the ramp: with `pi3 > 0` and
    /// `defer_gamma` the scenario starts without surface tension and the ramp switches
    /// it on while settling. Errors name the field (`settle` shorter than
    /// [`MIN_SETTLE_WITH_SURFACE_TENSION`] for the deferred start, or any bad value).
    pub fn plan(&self) -> Result<(Scenario, CoilRamp)> {
        let mut sc = Scenario {
            fluid: FluidSpec::from_groups(self.pi1, self.pi2, self.pi3),
            setup: Setup {
                height: self.from,
                ..Setup::default()
            },
            ..Scenario::default()
        };
        sc.numerics = self.preset.numerics();
        sc.numerics.h = self.h;
        sc.validate()?;
        let settle_gamma = if self.pi3 > 0.0 && self.defer_gamma {
            if self.settle < MIN_SETTLE_WITH_SURFACE_TENSION {
                return Err(StitchError::invalid(
                    "settle",
                    format!(
                        "must be at least {MIN_SETTLE_WITH_SURFACE_TENSION} with the deferred start \
                         (surface tension is switched on between t = {DEFERRED_GAMMA_START} \
                         and {})",
                        DEFERRED_GAMMA_START + DEFERRED_GAMMA_SPAN
                    ),
                ));
            }
            sc.defer_surface_tension(DEFERRED_GAMMA_START, None)?;
            Some((sc.ramp.gamma_start, sc.ramp.gamma_rate, sc.ramp.gamma_max))
        } else {
            None
        };
        let ramp = CoilRamp {
            settle_gamma,
            from: self.from,
            to: self.to,
            rate: self.rate,
            settle: self.settle,
            spacing: self.spacing,
            periods: self.periods,
        };
        ramp.validate()?;
        Ok((sc, ramp))
    }

    /// Steps of the whole run (settling, up and down, and the down ramp's pass up with
    /// parallel branches), for a progress report.
    pub fn total_steps(&self) -> u64 {
        match self.plan() {
            Ok((_, ramp)) => ramp::total_steps(&ramp, self.branches, self.fast_pass, self.h),
            Err(_) => 0,
        }
    }

    /// Run the curve, writing its outputs into `out` (see the module doc). A failed
    /// step ends the run early: the result then holds `failure` and the outputs what
    /// was measured so far.
    pub fn run(&self, out: &Path, progress: &dyn ProgressSink) -> Result<RampResult> {
        let (mut sc, ramp) = self.plan()?;
        ensure_dir(out)?;
        let mut sim = sc.build()?;
        sc.fluid.pi3 = self.pi3; // recorded; the settling ramp brings gamma up to it
        self.fast_pass.validate()?;
        if self.threads == 0 {
            return Err(StitchError::invalid("jobs", "must be at least 1"));
        }
        progress.begin(self.total_steps());
        let t0 = std::time::Instant::now();
        let cpu0 = crate::drive::cpu::process_seconds();
        let csv_path = out.join("coiling.csv");
        let io = |e| StitchError::io(&csv_path, e);
        let header = "h,omega,radius,a1,direction";
        let line = |p: &CoilPoint| {
            format!(
                "{:.6},{:.6e},{:.6e},{:.6e},{}",
                p.h, p.omega, p.radius, p.a1, p.direction
            )
        };
        let mut csv = std::io::BufWriter::new(std::fs::File::create(&csv_path).map_err(io)?);
        writeln!(csv, "{header}").map_err(io)?;
        let csv = std::sync::Mutex::new(csv);
        let on_point = |p: &CoilPoint| -> Result<()> {
            let mut w = csv.lock().unwrap_or_else(|e| e.into_inner());
            writeln!(w, "{}", line(p))
                .and_then(|_| w.flush())
                .map_err(io)
        };
        let (res, down) = ramp::run(
            &mut sim,
            &ramp,
            self.branches,
            self.fast_pass,
            self.threads,
            progress,
            &on_point,
        )?;
        progress.finish();
        drop(csv);
        // In order (up rows, then down), whichever branch measured first.
        let mut text = format!("{header}\n");
        for p in &res.points {
            text.push_str(&line(p));
            text.push('\n');
        }
        std::fs::write(&csv_path, text).map_err(io)?;
        let wall = t0.elapsed().as_secs_f64();
        let cpu = match (cpu0, crate::drive::cpu::process_seconds()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        };
        let col = |f: fn(&CoilPoint) -> f64| res.points.iter().map(f).collect::<Vec<f64>>();
        let rec = &res.record;
        npy::write_columns(
            &out.join("contact.npy"),
            &[&rec.t, &rec.x, &rec.y, &rec.h, &rec.v],
        )?;
        let down_npy = out.join("contact_down.npy");
        if let Some(d) = &down {
            let r = &d.record;
            npy::write_columns(&down_npy, &[&r.t, &r.x, &r.y, &r.h, &r.v])?;
        } else if down_npy.exists() {
            std::fs::remove_file(&down_npy).map_err(|e| StitchError::io(&down_npy, e))?;
        }
        write_csv(
            &out.join("scatter.csv"),
            &["h", "radius_scatter"],
            &[&col(|p| p.h), &col(|p| p.radius_scatter)],
        )?;
        let s = Summary {
            provenance: Provenance::new("coil", &sc),
            ramp: &ramp,
            branches: self.branches,
            fast_pass: (self.branches == Branches::Parallel).then_some(self.fast_pass),
            threads: self.threads,
            points: res.points.len(),
            steps: res.steps,
            pass_steps: down.as_ref().map_or(0, |d| d.pass_steps),
            cpu_seconds: cpu,
            settled_steady: res.settled_steady,
            wall_seconds: wall,
            us_per_step: wall * 1e6 / res.steps.max(1) as f64,
            failure: res.failure.clone(),
        };
        write_json(&out.join("summary.json"), &s)?;
        Ok(res)
    }
}

/// The measurements of `points` in direction `dir` (`"up"` or `"down"`):
/// `(H^, Omega^_c)` columns.
pub fn branch(points: &[CoilPoint], dir: &str) -> (Vec<f64>, Vec<f64>) {
    points
        .iter()
        .filter(|p| p.direction == dir)
        .map(|p| (p.h, p.omega))
        .unzip()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn surface_tension_starts_vertical_or_deferred_with_a_long_settling() {
        let dry = CoilingCurve::default().plan().unwrap();
        assert!(dry.1.settle_gamma.is_none());
        assert_eq!(dry.0.fluid.pi3, 0.0);
        let vertical = CoilingCurve {
            pi3: 1.84,
            settle: 100.0,
            ..CoilingCurve::default()
        };
        let (sc, ramp) = vertical.plan().unwrap();
        assert_eq!(sc.fluid.pi3, 1.84, "the vertical start has surface tension");
        assert!(ramp.settle_gamma.is_none());
        let wet = CoilingCurve {
            pi3: 1.84,
            settle: MIN_SETTLE_WITH_SURFACE_TENSION,
            defer_gamma: true,
            ..CoilingCurve::default()
        };
        let (sc, ramp) = wet.plan().unwrap();
        assert_eq!(sc.fluid.pi3, 0.0, "the start has no surface tension");
        let (start, rate, max) = ramp.settle_gamma.unwrap();
        assert_eq!(start, DEFERRED_GAMMA_START);
        assert!((max - 1.2026e-3).abs() < 1e-6, "{max}");
        assert!((start + max / rate - 800.0).abs() < 1e-9);
        let short = CoilingCurve {
            settle: MIN_SETTLE_WITH_SURFACE_TENSION - 1.0,
            ..wet
        };
        let e = short.plan().unwrap_err().to_string();
        assert!(e.contains("`settle`") && e.contains("1000"), "{e}");
        let e = CoilingCurve {
            to: 0.4,
            ..CoilingCurve::default()
        }
        .plan()
        .unwrap_err()
        .to_string();
        assert!(e.contains("`to`"), "{e}");
    }

    #[test]
    fn the_branches_split_the_points_by_direction() {
        let p = |h, dir| CoilPoint {
            h,
            omega: 2.0 * h,
            radius: 0.1,
            a1: 0.01,
            radius_scatter: 0.0,
            direction: dir,
            time: 0.0,
        };
        let pts = [p(0.5, "up"), p(0.6, "up"), p(0.55, "down")];
        assert_eq!(branch(&pts, "up"), (vec![0.5, 0.6], vec![1.0, 1.2]));
        assert_eq!(branch(&pts, "down"), (vec![0.55], vec![1.1]));
        let short = CoilingCurve {
            settle: 100.0,
            from: 0.5,
            to: 0.6,
            rate: 1e-3,
            ..CoilingCurve::default()
        };
        let steps = CoilingCurve {
            branches: Branches::Sequential,
            ..short.clone()
        }
        .total_steps();
        assert!((2999..=3000).contains(&steps), "{steps}");
        // In parallel, the down ramp's pass up (100 steps at 8x) and hold (2000).
        let steps = short.total_steps();
        assert!((5124..=5125).contains(&steps), "{steps}");
    }
}
