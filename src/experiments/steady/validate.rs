//! The paper's validation of the DVT against the steady-coiling reference
//! (docs/model.md, Steady coiling): the DVT's height ramps against the continuation's
//! branches, where the ramps jump compared with the folds, and DVT runs at a
//! sequence of time steps extrapolated to `h -> 0`.

use super::compare::{self, DvtCoil, DvtRunOptions, ShapePoint};
use super::cross;
use super::curve::{CurveConfig, CurveResult, forward_flags, solutions_at, stable_solutions_at};
use crate::continuation::arclength::Point;
use crate::continuation::error::{ContinuationError, Result};
use crate::continuation::{Param, Tableau};
use crate::sim::Numerics as NumericsSpec;
use serde::Serialize;

/// One row of a DVT coiling curve (`coiling.csv` of `stitch coil`).
#[derive(Clone, Debug, Serialize)]
pub struct RampPoint {
    /// Fall height `H^`.
    pub h: f64,
    /// Coiling frequency `Omega^` (rad per unit time).
    pub omega: f64,
    /// Coil radius `R^`.
    pub radius: f64,
    /// `"up"` or `"down"`: the direction of the ramp (empty if the column is absent).
    pub direction: String,
}

/// Read `h,omega,radius[,...,direction]` rows (the columns found by name).
pub fn read_ramps(text: &str, name: &str) -> Result<Vec<RampPoint>> {
    let err = |line: usize, reason: String| {
        ContinuationError::Dvt(crate::io::line_error(name, line, reason))
    };
    let mut cols: Option<(usize, usize, usize, Option<usize>)> = None;
    let mut out = Vec::new();
    for item in crate::io::data_lines(text.as_bytes(), name) {
        let (lineno, line) = item.map_err(ContinuationError::Dvt)?;
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        let Some((ih, iw, ir, id)) = cols else {
            let find = |c: &str| f.iter().position(|x| *x == c);
            match (find("h"), find("omega"), find("radius")) {
                (Some(a), Some(b), Some(c)) => cols = Some((a, b, c, find("direction"))),
                _ => {
                    return Err(err(
                        lineno,
                        "the header must name the columns `h`, `omega` and `radius`".into(),
                    ));
                }
            }
            continue;
        };
        let num = |k: usize| -> Result<f64> {
            f.get(k)
                .and_then(|s| s.parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| err(lineno, format!("column {} is not a finite number", k + 1)))
        };
        out.push(RampPoint {
            h: num(ih)?,
            omega: num(iw)?,
            radius: num(ir)?,
            direction: id.and_then(|k| f.get(k)).unwrap_or(&"").to_string(),
        });
    }
    if out.is_empty() {
        return Err(err(1, "no data rows".into()));
    }
    Ok(out)
}

/// A part of the curve between folds where `H^` increases along the branch.
#[derive(Clone, Debug)]
struct Part {
    /// Index of the first point.
    first: usize,
    h: Vec<f64>,
    omega: Vec<f64>,
    radius: Vec<f64>,
}

fn stable_parts(points: &[Point]) -> Vec<Part> {
    let flags = forward_flags(points);
    let mut parts: Vec<Part> = Vec::new();
    let mut open = false;
    for (i, p) in points.iter().enumerate() {
        if !flags[i] {
            open = false;
            continue;
        }
        if !open {
            parts.push(Part {
                first: i,
                h: Vec::new(),
                omega: Vec::new(),
                radius: Vec::new(),
            });
            open = true;
        }
        let part = parts.last_mut().expect("just pushed");
        part.h.push(p.lambda);
        part.omega.push(p.coil.omega);
        part.radius.push(p.coil.radius_zc);
        if p.fold {
            open = false;
        }
    }
    parts
}

impl Part {
    /// Linear interpolation at `h` inside the part.
    fn at(&self, h: f64) -> Option<(f64, f64)> {
        let i = self.h.windows(2).position(|w| w[0] <= h && h <= w[1])?;
        let t = (h - self.h[i]) / (self.h[i + 1] - self.h[i]);
        Some((
            self.omega[i] + t * (self.omega[i + 1] - self.omega[i]),
            self.radius[i] + t * (self.radius[i + 1] - self.radius[i]),
        ))
    }
}

/// A DVT ramp point against the nearest stable part of the curve.
#[derive(Clone, Debug, Serialize)]
pub struct RampComparison {
    /// Fall height `H^`.
    pub h: f64,
    /// Direction of the ramp, as in [`RampPoint::direction`].
    pub direction: String,
    /// The DVT's coiling frequency `Omega^`.
    pub omega_dvt: f64,
    /// The DVT's coil radius `R^`.
    pub radius_dvt: f64,
    /// Index of the stable part (0 = the lowest heights).
    pub part: usize,
    /// The reference's coiling frequency `Omega^`.
    pub omega_ref: f64,
    /// The reference's radius at the DVT's contact height.
    pub radius_ref: f64,
    /// Relative difference `omega_dvt / omega_ref - 1`.
    pub d_omega: f64,
    /// Relative difference `radius_dvt / radius_ref - 1`.
    pub d_radius: f64,
}

/// Compare every ramp point inside the curve's range with the stable part nearest
/// in `Omega` (linear interpolation between continuation points, accurate to about
/// 1e-4 relative at their spacing).
pub fn compare_ramps(points: &[Point], ramps: &[RampPoint]) -> Vec<RampComparison> {
    let parts = stable_parts(points);
    ramps
        .iter()
        .filter_map(|r| {
            let best = parts
                .iter()
                .enumerate()
                .filter_map(|(k, p)| p.at(r.h).map(|v| (k, v)))
                .min_by(|a, b| {
                    (a.1.0 / r.omega)
                        .ln()
                        .abs()
                        .total_cmp(&(b.1.0 / r.omega).ln().abs())
                })?;
            let (k, (w, rad)) = best;
            Some(RampComparison {
                h: r.h,
                direction: r.direction.clone(),
                omega_dvt: r.omega,
                radius_dvt: r.radius,
                part: k,
                omega_ref: w,
                radius_ref: rad,
                d_omega: r.omega / w - 1.0,
                d_radius: r.radius / rad - 1.0,
            })
        })
        .collect()
}

/// Where a DVT ramp leaves a stable part, and the fold that ends it.
#[derive(Clone, Debug, Serialize)]
pub struct Jump {
    /// Direction of the ramp, as in [`RampPoint::direction`].
    pub direction: String,
    /// Last height on the part and first on the next.
    pub from_h: f64,
    /// First height on the next part.
    pub to_h: f64,
    /// Index of the stable part left (as in [`RampComparison::part`]).
    pub from_part: usize,
    /// Index of the stable part reached.
    pub to_part: usize,
    /// The fold ending the part the ramp left, in the direction of travel.
    pub fold_h: Option<f64>,
}

/// The jumps of each ramp between stable parts.
pub fn jumps(points: &[Point], rows: &[RampComparison]) -> Vec<Jump> {
    let parts = stable_parts(points);
    let mut out = Vec::new();
    for w in rows.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if a.direction != b.direction || a.part == b.part {
            continue;
        }
        let p = &parts[a.part];
        let up = b.h > a.h;
        // The end of the part in the direction of travel, if it is a fold.
        let end = if up { p.first + p.h.len() - 1 } else { p.first };
        let fold_h = points
            .get(end)
            .filter(|q| q.fold)
            .map(|q| q.lambda)
            .or_else(|| {
                // A part that starts at a fold (going down, its first point follows one).
                end.checked_sub(1)
                    .and_then(|k| points.get(k))
                    .filter(|q| q.fold && !up)
                    .map(|q| q.lambda)
            });
        out.push(Jump {
            direction: a.direction.clone(),
            from_h: a.h,
            to_h: b.h,
            from_part: a.part,
            to_part: b.part,
            fold_h,
        });
    }
    out
}

/// What the DVT sequence runs.
#[derive(Clone, Debug, Serialize)]
pub struct SequenceConfig {
    /// Heights; at each, every stable steady coil is a case.
    pub heights: Vec<f64>,
    /// Time steps (extrapolated in the effective step `h / substeps`).
    pub steps: Vec<f64>,
    /// Factors on every length of the DVT (1: defaults).
    pub lengths: Vec<f64>,
    /// Simulated time per run.
    pub duration: f64,
    /// Length of the final window measured (time units).
    pub window: f64,
    /// Height whose time-averaged shape is kept (from the finest run), if any.
    pub shape_height: Option<f64>,
    /// Heights sampled along the shape.
    pub shape_levels: usize,
    /// The DVT's surface area (`cylinders`: the continuation's tension).
    pub capillary_area: crate::model::CapillaryArea,
}

/// One DVT run of the sequence.
#[derive(Clone, Debug, Serialize)]
pub struct SequenceRow {
    /// Fall height `H^`.
    pub height: f64,
    /// `lower`, `upper`, or empty where one stable coil exists.
    pub case: String,
    /// Factor on every length of the DVT.
    pub lengths: f64,
    /// Time step (0 for the extrapolated rows).
    pub dt: f64,
    /// The DVT's coiling frequency `Omega^` (rad per unit time).
    pub omega: f64,
    /// The DVT's mean coil radius `R^`.
    pub radius: f64,
    /// The DVT's mean thread radius at the contact point.
    pub a1: f64,
    /// Relative standard deviation of the DVT's coil radius (NaN for the
    /// extrapolated rows).
    pub radius_scatter: f64,
    /// The steady coil's frequency `Omega^`.
    pub omega_ref: f64,
    /// The steady coil's radius at the DVT's contact height.
    pub radius_ref: f64,
    /// The steady coil's thread radius at the DVT's contact height.
    pub a_ref: f64,
    /// Relative difference `omega / omega_ref - 1`.
    pub d_omega: f64,
    /// Relative difference `radius / radius_ref - 1`.
    pub d_radius: f64,
    /// Sub-steps per step of the DVT run (NaN for the extrapolated rows).
    pub substeps: f64,
    /// Mean number of vertices of the DVT run (NaN for the extrapolated rows).
    pub mean_vertices: f64,
    /// Wall-clock time of the DVT run (s; 0 for the extrapolated rows).
    pub wall_seconds: f64,
}

/// The shape comparison.
#[derive(Clone, Debug, Serialize)]
pub struct ShapeComparison {
    /// Fall height `H^`.
    pub height: f64,
    /// Which stable coil, as in [`SequenceRow::case`].
    pub case: String,
    /// Time step of the DVT run.
    pub dt: f64,
    /// Factor on every length of the DVT.
    pub lengths: f64,
    /// The DVT's time-averaged shape.
    pub dvt: Vec<ShapePoint>,
    /// The steady coil's shape at the same heights.
    pub reference: Vec<ShapePoint>,
}

/// Run the sequence; `on_row` sees every row as it comes (for progress and files).
pub fn run_sequence(
    curve_cfg: &CurveConfig,
    curve: &CurveResult,
    cfg: &SequenceConfig,
    on_row: &mut dyn FnMut(&SequenceRow),
) -> Result<(Vec<SequenceRow>, Option<ShapeComparison>)> {
    let tab = Tableau::gauss(curve_cfg.stages);
    let mut rows = Vec::new();
    let mut shape = None;
    let dt_min = cfg.steps.iter().copied().fold(f64::INFINITY, f64::min);
    let l_min = cfg.lengths.iter().copied().fold(f64::INFINITY, f64::min);
    for &h in &cfg.heights {
        let sols = stable_solutions_at(curve_cfg, curve, h)?;
        let setting = curve_cfg.setting.with(Param::Height, h);
        for (ci, (_, sol)) in sols.iter().enumerate() {
            let case = match (sols.len(), ci) {
                (1, _) => String::new(),
                (_, 0) => "lower".into(),
                (n, k) if k + 1 == n => "upper".into(),
                (_, k) => format!("middle {k}"),
            };
            let c = crate::continuation::measure::coil(
                sol,
                &tab,
                &setting,
                curve_cfg.options.contact_height,
            );
            for &lf in &cfg.lengths {
                let mut by_dt: Vec<(f64, DvtCoil)> = Vec::new();
                for &dt in &cfg.steps {
                    let want_shape = cfg.shape_height.is_some_and(|s| (s - h).abs() < 1e-9)
                        && dt == dt_min
                        && lf == l_min
                        && (ci + 1 == sols.len());
                    let o = DvtRunOptions {
                        numerics: compare::numerics(dt, lf, cfg.capillary_area),
                        duration: cfg.duration,
                        window: cfg.window,
                        shape_levels: if want_shape { cfg.shape_levels } else { 0 },
                        ..DvtRunOptions::default()
                    };
                    let r = compare::run_dvt(sol, &tab, &setting, &o)?;
                    let row = SequenceRow {
                        height: h,
                        case: case.clone(),
                        lengths: lf,
                        dt,
                        omega: r.omega,
                        radius: r.radius,
                        a1: r.a1,
                        radius_scatter: r.radius_scatter,
                        omega_ref: c.omega,
                        radius_ref: c.radius_zc,
                        a_ref: c.a_zc,
                        d_omega: r.omega / c.omega - 1.0,
                        d_radius: r.radius / c.radius_zc - 1.0,
                        substeps: r.substeps_per_step,
                        mean_vertices: r.mean_vertices,
                        wall_seconds: r.wall_seconds,
                    };
                    on_row(&row);
                    rows.push(row);
                    if want_shape {
                        shape = Some(ShapeComparison {
                            height: h,
                            case: case.clone(),
                            dt,
                            lengths: lf,
                            dvt: r.shape.clone(),
                            reference: compare::solution_shape(
                                sol,
                                &tab,
                                &setting,
                                cfg.shape_levels,
                            ),
                        });
                    }
                    by_dt.push((dt, r));
                }
                // Linear extrapolation in the effective step `h / substeps` (the
                // halvings of the landing shrink the step where many vertices land,
                // so that runs at different `h` can have the same effective step)
                // from the two smallest effective steps, when they differ enough.
                let mut eff: Vec<(f64, &DvtCoil)> = by_dt
                    .iter()
                    .map(|(dt, r)| (dt / r.substeps_per_step, r))
                    .collect();
                eff.sort_by(|a, b| a.0.total_cmp(&b.0));
                if eff.len() >= 2 && eff[1].0 / eff[0].0 >= MIN_STEP_RATIO {
                    let ((h1, x1), (h2, x2)) = (eff[0], eff[1]);
                    let ex = |a: f64, b: f64| a - h1 * (b - a) / (h2 - h1);
                    let omega = ex(x1.omega, x2.omega);
                    let radius = ex(x1.radius, x2.radius);
                    let row = SequenceRow {
                        height: h,
                        case: case.clone(),
                        lengths: lf,
                        dt: 0.0,
                        omega,
                        radius,
                        a1: ex(x1.a1, x2.a1),
                        radius_scatter: f64::NAN,
                        omega_ref: c.omega,
                        radius_ref: c.radius_zc,
                        a_ref: c.a_zc,
                        d_omega: omega / c.omega - 1.0,
                        d_radius: radius / c.radius_zc - 1.0,
                        substeps: f64::NAN,
                        mean_vertices: f64::NAN,
                        wall_seconds: 0.0,
                    };
                    on_row(&row);
                    rows.push(row);
                }
            }
        }
    }
    Ok((rows, shape))
}

/// Smallest ratio of the two smallest effective time steps of a sequence for which
/// an extrapolation to `h -> 0` is made.
pub const MIN_STEP_RATIO: f64 = 1.5;

/// Header of `dvt_sequence.csv`.
pub const SEQUENCE_HEADER: &str = "height,case,lengths,dt,omega,radius,a1,radius_scatter,\
omega_ref,radius_ref,a_ref,d_omega,d_radius,substeps,mean_vertices,wall_seconds";

/// One row of `dvt_sequence.csv`.
pub fn sequence_csv_row(r: &SequenceRow) -> String {
    format!(
        "{},{},{},{},{:.7e},{:.7e},{:.7e},{:.4e},{:.7e},{:.7e},{:.7e},{:+.5e},{:+.5e},{:.3},{:.1},{:.2}",
        r.height,
        r.case,
        r.lengths,
        r.dt,
        r.omega,
        r.radius,
        r.a1,
        r.radius_scatter,
        r.omega_ref,
        r.radius_ref,
        r.a_ref,
        r.d_omega,
        r.d_radius,
        r.substeps,
        r.mean_vertices,
        r.wall_seconds
    )
}

/// A DVT run started on an unstable steady coil (a part of the curve where `H^`
/// decreases along the branch).
#[derive(Clone, Debug, Serialize)]
pub struct UnstableRun {
    /// Fall height `H^`.
    pub height: f64,
    /// The unstable coil the run starts on.
    pub omega_ref: f64,
    /// Its radius at the DVT's contact height.
    pub radius_ref: f64,
    /// `Omega` of the stable coils at this height, lowest first.
    pub stable_omegas: Vec<f64>,
    /// The coil over consecutive windows.
    pub windows: Vec<cross::Window>,
    /// Why the run stopped early, if it did.
    pub failure: Option<String>,
}

/// Start the DVT (`numerics`) on every unstable coil at each of `heights` and follow
/// it for `periods` turns of that coil, measured over windows of `window_periods`.
pub fn run_unstable(
    curve_cfg: &CurveConfig,
    curve: &CurveResult,
    heights: &[f64],
    numerics: &NumericsSpec,
    periods: f64,
    window_periods: f64,
) -> Result<Vec<UnstableRun>> {
    let tab = Tableau::gauss(curve_cfg.stages);
    let mut out = Vec::new();
    for &h in heights {
        let setting = curve_cfg.setting.with(Param::Height, h);
        let stable: Vec<f64> = stable_solutions_at(curve_cfg, curve, h)?
            .iter()
            .map(|(w, _)| *w)
            .collect();
        for (w, sol) in solutions_at(curve_cfg, curve, h, false)? {
            let c = crate::continuation::measure::coil(
                &sol,
                &tab,
                &setting,
                curve_cfg.options.contact_height,
            );
            let sim = cross::dvt_state(&sol, &tab, &setting, numerics)?;
            let r = cross::run(sim, w, periods, window_periods);
            out.push(UnstableRun {
                height: h,
                omega_ref: w,
                radius_ref: c.radius_zc,
                stable_omegas: stable.clone(),
                windows: r.windows,
                failure: r.failure,
            });
        }
    }
    Ok(out)
}
