//! Accuracy in the time step (`stitch accuracy`): steady or translated coiling at
//! one `(H^, V^)` under given numerics for a series of time steps, each measured over
//! the last third of its run ([`crate::analysis::coil::measure_last_third`]), and the
//! `h -> 0` limit of the coiling frequency and radius by Richardson extrapolation
//! ([`Extrapolation`]).
//!
//! Outputs in the output directory: `accuracy.csv` (one row per time step, [`Row`])
//! and `summary.json` (provenance of the base scenario, the rows and the
//! extrapolation).

use crate::analysis::coil;
use crate::drive::runner;
use crate::error::{Result, StitchError};
use crate::io::{Provenance, ensure_dir, write_json};
use crate::scenario::{FluidSpec, Scenario, Setup};
use serde::Serialize;
use std::path::Path;

/// Parameters of the study.
#[derive(Clone, Debug, Serialize)]
pub struct Accuracy {
    /// The scenario of every run but for its time step: fluid, height, belt speed,
    /// duration and numerics (snapshots are turned off).
    pub base: Scenario,
    /// The time steps, largest first (successive halvings for the extrapolation).
    pub steps: Vec<f64>,
}

/// One run of the series.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// Time step.
    pub h: f64,
    /// Coiling frequency (rad per unit time) over the last third.
    pub omega: f64,
    /// Mean coil radius over the last third.
    pub radius: f64,
    /// Relative standard deviation of the coil radius over the last third.
    pub radius_scatter: f64,
    /// `omega / omega_limit - 1`, against the extrapolated limit (NaN without one).
    pub omega_error: f64,
    /// `radius / radius_limit - 1`, against the extrapolated limit (NaN without one).
    pub radius_error: f64,
    /// Sub-steps per step.
    pub substeps_per_step: f64,
    /// Discarded solves (rollbacks) per step.
    pub rollbacks_per_step: f64,
    /// Mean vertex count of the thread over the run.
    pub mean_vertices: f64,
    /// Fluid emitted minus fluid in the thread and on the belt, relative.
    pub mass_defect: f64,
    /// Wall time of the run.
    pub wall_seconds: f64,
}

/// Richardson extrapolation from the three smallest steps `h, h/2, h/4` of a
/// quantity `f`: the observed order `p = log2((f1 - f2) / (f2 - f3))` and the limit
/// `f3 + (f3 - f2) / (2^p - 1)`; with the scheme's nominal order `p0` (1 for
/// implicit Euler, 2 for BDF2) the two-point limit `f3 + (f3 - f2) / (2^p0 - 1)`.
#[derive(Clone, Debug, Serialize)]
pub struct Extrapolation {
    /// Observed order `p` of the coiling frequency.
    pub omega_order: f64,
    /// Limit of the coiling frequency at the observed order.
    pub omega_limit: f64,
    /// Limit of the coiling frequency at the nominal order `p0`.
    pub omega_limit_nominal: f64,
    /// Observed order `p` of the coil radius.
    pub radius_order: f64,
    /// Limit of the coil radius at the observed order.
    pub radius_limit: f64,
    /// Limit of the coil radius at the nominal order `p0`.
    pub radius_limit_nominal: f64,
    /// The scheme's nominal order `p0` (1 for implicit Euler, 2 for BDF2).
    pub nominal_order: f64,
}

/// `(observed order, limit, limit at the nominal order p0)` of `f1, f2, f3` at
/// `h, h/2, h/4`.
pub fn richardson(f1: f64, f2: f64, f3: f64, p0: f64) -> (f64, f64, f64) {
    let p = ((f1 - f2) / (f2 - f3)).abs().log2();
    let lim = f3 + (f3 - f2) / (2f64.powf(p) - 1.0);
    let nominal = f3 + (f3 - f2) / (2f64.powf(p0) - 1.0);
    (p, lim, nominal)
}

impl Accuracy {
    /// Steady (`belt_speed = 0`) or translated coiling at `height` for `duration`,
    /// the fluid of the paper's figures (Pi1 = 610, Pi2 = 0.37, Pi3 = `pi3`), with
    /// the `[numerics]` of `numerics` (a scenario; its other tables are ignored).
    pub fn new(
        height: f64,
        belt_speed: f64,
        duration: f64,
        pi3: f64,
        numerics: Option<&Scenario>,
        steps: Vec<f64>,
    ) -> Result<Accuracy> {
        let mut base = Scenario {
            fluid: FluidSpec::from_groups(610.0, 0.37, pi3),
            setup: Setup {
                height,
                belt_speed,
                duration,
                ..Setup::default()
            },
            ..Scenario::default()
        };
        if let Some(n) = numerics {
            base.numerics = n.numerics.clone();
        }
        base.output.snapshot_every = 0.0;
        base.validate()?;
        if steps.is_empty() {
            return Err(StitchError::invalid("steps", "give at least one time step"));
        }
        for &h in &steps {
            crate::error::require_positive("steps", h)?;
        }
        Ok(Accuracy { base, steps })
    }

    /// Run every time step in turn (`on_row` sees each run as it is measured), then
    /// extrapolate and write the outputs into `out`. A run that fails or does not
    /// coil is an error naming its time step.
    pub fn run(
        &self,
        out: &Path,
        on_row: &mut dyn FnMut(&Row),
    ) -> Result<(Vec<Row>, Option<Extrapolation>)> {
        ensure_dir(out)?;
        let mut rows: Vec<Row> = Vec::new();
        for &h in &self.steps {
            let mut sc = self.base.clone();
            sc.numerics.h = h;
            let part = || format!("h = {h}");
            let res = runner::run(&sc, None)?;
            if let Some(f) = &res.stats.failure {
                return Err(StitchError::Study {
                    part: part(),
                    reason: f.clone(),
                });
            }
            let m = coil::measure_last_third(&res.record).ok_or_else(|| StitchError::Study {
                part: part(),
                reason: "the contact point does not coil".into(),
            })?;
            let s = &res.stats;
            let per = |v: u64| v as f64 / s.steps.max(1) as f64;
            let row = Row {
                h,
                omega: m.omega,
                radius: m.radius,
                radius_scatter: m.radius_scatter,
                omega_error: f64::NAN,
                radius_error: f64::NAN,
                substeps_per_step: per(s.substeps),
                rollbacks_per_step: per(s.rollbacks),
                mean_vertices: s.mean_vertices,
                mass_defect: s.mass_defect,
                wall_seconds: s.wall_seconds,
            };
            on_row(&row);
            rows.push(row);
        }
        let ex = self.extrapolate(&rows);
        if let Some(e) = &ex {
            for r in rows.iter_mut() {
                r.omega_error = r.omega / e.omega_limit - 1.0;
                r.radius_error = r.radius / e.radius_limit - 1.0;
            }
        }
        write_table(&out.join("accuracy.csv"), &rows)?;
        #[derive(Serialize)]
        struct Summary<'a> {
            #[serde(flatten)]
            provenance: Provenance<'a, Scenario>,
            steps: &'a [f64],
            rows: &'a [Row],
            extrapolation: &'a Option<Extrapolation>,
        }
        write_json(
            &out.join("summary.json"),
            &Summary {
                provenance: Provenance::new("accuracy", &self.base),
                steps: &self.steps,
                rows: &rows,
                extrapolation: &ex,
            },
        )?;
        Ok((rows, ex))
    }

    /// The extrapolation from the last three rows when their steps halve; `None`
    /// otherwise.
    pub fn extrapolate(&self, rows: &[Row]) -> Option<Extrapolation> {
        let k = rows.len().checked_sub(3)?;
        let r = &rows[k..];
        let halves = |a: f64, b: f64| ((a / b) - 2.0).abs() < 1e-9;
        if !(halves(r[0].h, r[1].h) && halves(r[1].h, r[2].h)) {
            return None;
        }
        let p0 = match self.base.numerics.scheme {
            crate::sim::Scheme::Euler => 1.0,
            crate::sim::Scheme::Bdf2 => 2.0,
        };
        let (omega_order, omega_limit, omega_limit_nominal) =
            richardson(r[0].omega, r[1].omega, r[2].omega, p0);
        let (radius_order, radius_limit, radius_limit_nominal) =
            richardson(r[0].radius, r[1].radius, r[2].radius, p0);
        Some(Extrapolation {
            omega_order,
            omega_limit,
            omega_limit_nominal,
            radius_order,
            radius_limit,
            radius_limit_nominal,
            nominal_order: p0,
        })
    }
}

/// Write `accuracy.csv`.
fn write_table(path: &Path, rows: &[Row]) -> Result<()> {
    let mut csv = String::from(
        "h,omega,radius,radius_scatter,omega_error,radius_error,substeps_per_step,rollbacks_per_step,mean_vertices,mass_defect,wall_seconds\n",
    );
    for r in rows {
        csv.push_str(&format!(
            "{},{:.6},{:.6},{:.5},{:.5},{:.5},{:.3},{:.3},{:.1},{:.3e},{:.2}\n",
            r.h,
            r.omega,
            r.radius,
            r.radius_scatter,
            r.omega_error,
            r.radius_error,
            r.substeps_per_step,
            r.rollbacks_per_step,
            r.mean_vertices,
            r.mass_defect,
            r.wall_seconds
        ));
    }
    std::fs::write(path, csv).map_err(|e| StitchError::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An exactly first- and second-order sequence gives back its order and limit.
    #[test]
    fn richardson_recovers_order_and_limit() {
        for p in [1.0f64, 2.0] {
            let f = |h: f64| 3.0 + 0.7 * h.powf(p);
            let (order, lim, nominal) = richardson(f(0.1), f(0.05), f(0.025), p);
            assert!((order - p).abs() < 1e-9, "{order}");
            assert!((lim - 3.0).abs() < 1e-12 && (nominal - 3.0).abs() < 1e-12);
        }
    }

    #[test]
    fn bad_steps_are_refused() {
        assert!(Accuracy::new(0.86, 0.0, 100.0, 0.0, None, vec![]).is_err());
        assert!(Accuracy::new(0.86, 0.0, 100.0, 0.0, None, vec![0.1, -0.05]).is_err());
    }
}
