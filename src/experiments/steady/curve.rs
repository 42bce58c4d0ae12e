//! The steady-coiling curve `Omega^_c(H^)` from `from` to `to`, through its folds.
//!
//! 1. The first solution at the seed height and `Pi3 = 0` ([`super::seed`]).
//! 2. With surface tension, continuation in `Pi3` from 0 to its value at the seed
//!    height.
//! 3. Continuation in `H^` to `from` (not recorded), then from `from` to `to`
//!    (recorded point by point, folds located).

use super::seed::{self, SeedOptions};
use crate::continuation::arclength::{self, BranchResult, Options, Point};
use crate::continuation::error::Result;
use crate::continuation::newton::{self, Extra, Problem};
use crate::continuation::{Discrete, Param, Setting, Tableau};
use serde::Serialize;

/// What to compute.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct CurveConfig {
    /// Fluid, nozzle and constitutive switches (`height` is ignored).
    pub setting: Setting,
    /// First height of the recorded curve.
    pub from: f64,
    /// Last height.
    pub to: f64,
    /// The DVT seed.
    pub seed: SeedOptions,
    /// Collocation points per interval (default 3: order 6 at the mesh points).
    pub stages: usize,
    /// Continuation options (`target` and `direction` are set from `from`, `to`).
    pub options: Options,
}

impl CurveConfig {
    /// The paper's case at `pi3` between `from` and `to`, default numerics.
    pub fn new(setting: Setting, from: f64, to: f64) -> Self {
        CurveConfig {
            setting,
            from,
            to,
            seed: SeedOptions::default(),
            stages: 3,
            options: Options::default(),
        }
    }

    /// Check the values (errors name the field).
    pub fn validate(&self) -> Result<()> {
        use crate::continuation::ContinuationError as E;
        self.setting.with(Param::Height, self.from).validate()?;
        for (f, v) in [("from", self.from), ("to", self.to)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(E::invalid(f, format!("must be a positive height, got {v}")));
            }
        }
        if self.to <= self.from {
            return Err(E::invalid(
                "to",
                format!("must exceed from = {}, got {}", self.from, self.to),
            ));
        }
        if !(1..=5).contains(&self.stages) {
            return Err(E::invalid("stages", "must be between 1 and 5"));
        }
        let o = &self.options;
        for (f, v) in [
            ("step", o.step),
            ("min_step", o.min_step),
            ("max_step", o.max_step),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(E::invalid(f, format!("must be positive, got {v}")));
            }
        }
        if !(o.mesh_tol.is_finite() && o.mesh_tol >= 0.0) {
            return Err(E::invalid("mesh_tol", "must be >= 0"));
        }
        let sd = &self.seed;
        for (f, v) in [
            ("seed_height", sd.height),
            ("seed_duration", sd.duration),
            ("seed_window", sd.window),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(E::invalid(f, format!("must be positive, got {v}")));
            }
        }
        if sd.window >= sd.duration {
            return Err(E::invalid(
                "seed_window",
                "must be shorter than the seed duration",
            ));
        }
        if self.seed.intervals < 4 {
            return Err(E::invalid("intervals", "must be at least 4"));
        }
        Ok(())
    }
}

/// What the curve computation is doing, for progress reports.
#[derive(Clone, Copy, Debug)]
pub enum Event<'a> {
    /// The DVT seed run has started.
    Seeding,
    /// The first steady solution (`Pi3 = 0`, seed height) has converged.
    Seeded {
        /// Its coiling frequency `Omega^`.
        omega: f64,
    },
    /// Moving to the first height of the curve.
    Approaching,
    /// A point of the recorded curve.
    Point(&'a Point),
}

/// The recorded curve.
#[derive(Debug)]
pub struct CurveResult {
    /// The branch followed over the heights of the curve.
    pub branch: BranchResult,
}

impl CurveResult {
    /// The fold points.
    pub fn folds(&self) -> Vec<Point> {
        self.branch
            .points
            .iter()
            .filter(|p| p.fold)
            .copied()
            .collect()
    }
}

/// Compute the curve; errors before the first recorded point are returned, a
/// failure along the curve is in `branch.failure` with the points so far.
pub fn compute(cfg: &CurveConfig, on_event: &mut dyn FnMut(Event)) -> Result<CurveResult> {
    cfg.validate()?;
    let tab = Tableau::gauss(cfg.stages);
    on_event(Event::Seeding);
    let mut d = seed::first_solution(&cfg.setting, &tab, &cfg.seed)?;
    on_event(Event::Seeded { omega: d.omega });
    on_event(Event::Approaching);
    let h0 = cfg.seed.height;
    let mut setting = Setting {
        height: h0,
        pi3: 0.0,
        ..cfg.setting
    };
    if cfg.setting.pi3 > 0.0 {
        let prob = Problem {
            tab: &tab,
            setting,
            param: Param::Pi3,
        };
        d = arclength::move_to(&prob, d, 0.0, cfg.setting.pi3, &cfg.options)?;
        setting.pi3 = cfg.setting.pi3;
    }
    let prob = Problem {
        tab: &tab,
        setting,
        param: Param::Height,
    };
    let d = arclength::move_to(&prob, d, h0, cfg.from, &cfg.options)?;
    let opts = Options {
        target: cfg.to,
        direction: 1.0,
        ..cfg.options
    };
    let branch = arclength::run(&prob, d, cfg.from, &opts, &mut |p| {
        on_event(Event::Point(p))
    });
    Ok(CurveResult { branch })
}

/// The steady solutions at height `h` on the parts of the curve where `H^`
/// increases along the branch (the stable ones, [`forward_flags`]), sorted by
/// `Omega`: each from the nearest recorded solution of a part that spans `h`,
/// converged at `H^ = h`. Needs the solutions kept (`options.keep_solutions`).
pub fn stable_solutions_at(
    cfg: &CurveConfig,
    res: &CurveResult,
    h: f64,
) -> Result<Vec<(f64, Discrete)>> {
    solutions_at(cfg, res, h, true)
}

/// The same on the parts where `H^` decreases along the branch (`stable = false`:
/// the unstable coils between folds).
pub fn solutions_at(
    cfg: &CurveConfig,
    res: &CurveResult,
    h: f64,
    stable: bool,
) -> Result<Vec<(f64, Discrete)>> {
    let tab = Tableau::gauss(cfg.stages);
    let setting = cfg.setting.with(Param::Height, h);
    let prob = Problem {
        tab: &tab,
        setting,
        param: Param::Height,
    };
    let pts = &res.branch.points;
    let sols = &res.branch.solutions;
    let flags = forward_flags(pts);
    let mut out: Vec<(f64, Discrete)> = Vec::new();
    for i in 0..pts.len().saturating_sub(1) {
        let (a, b) = (&pts[i], &pts[i + 1]);
        let same = a.branch == b.branch || a.fold || b.fold;
        if !(same && flags[i] == stable && flags[i + 1] == stable) {
            continue;
        }
        let (lo, hi) = (a.lambda.min(b.lambda), a.lambda.max(b.lambda));
        if !(lo..=hi).contains(&h) || sols.len() <= i + 1 {
            continue;
        }
        let k = if (a.lambda - h).abs() <= (b.lambda - h).abs() {
            i
        } else {
            i + 1
        };
        let mut d = sols[k].1.clone();
        let mut lam = sols[k].0;
        newton::solve(
            &prob,
            &mut d,
            &mut lam,
            Extra::Fixed(h),
            &cfg.options.newton,
        )?;
        if !out.iter().any(|(w, _)| (w / d.omega - 1.0).abs() < 1e-6) {
            out.push((d.omega, d));
        }
    }
    out.sort_by(|x, y| x.0.total_cmp(&y.0));
    Ok(out)
}

/// Header of `continuation.csv` (the first three columns are those of the
/// simulator's `coiling.csv`; `branch` groups the rows and `stable = 0` marks the
/// parts a DVT ramp cannot follow, for [`crate::analysis::coiling`]).
pub const CSV_HEADER: &str = "h,omega,radius,length,u_contact,a_contact,branch,fold,stable,\
radius_zc,a_zc,dh_ds,mesh_change,intervals";

/// Whether each point lies on a part of the curve where `H^` increases along the
/// branch (between folds, the parts where it decreases are unstable: a fold of a
/// one-parameter family is where a real eigenvalue crosses zero; the DVT's ramps
/// show which parts are stable, docs/model.md, Steady coiling). A fold point takes the flag
/// of the part it ends.
pub fn forward_flags(points: &[Point]) -> Vec<bool> {
    let mut out = Vec::with_capacity(points.len());
    let mut last = true;
    for p in points {
        if !p.fold {
            last = p.dlambda_ds > 0.0;
        }
        out.push(last);
    }
    out
}

/// One row of `continuation.csv`.
pub fn csv_row(p: &Point, stable: bool) -> String {
    let c = &p.coil;
    format!(
        "{:.9},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{},{},{},{:.9e},{:.9e},{:+.4e},{:.2e},{}",
        p.lambda,
        c.omega,
        c.radius,
        c.length,
        c.u_contact,
        c.a_contact,
        p.branch,
        u8::from(p.fold),
        u8::from(stable),
        c.radius_zc,
        c.a_zc,
        p.dlambda_ds,
        p.mesh_change,
        p.intervals
    )
}
