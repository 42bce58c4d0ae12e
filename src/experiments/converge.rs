//! Convergence of steady coiling at one height (`stitch converge`): the coiling
//! frequency and radius for the default numerics and with, in turn, the time step,
//! the nominal edge lengths and the emission length halved, then with all three
//! lengths halved together; then, not refinements but to compare their effect with
//! those errors, without coarsening and (with surface tension) with the cylinders'
//! lateral area ([`cases`]). Each case is measured over the last third of its run
//! ([`crate::analysis::coil::measure_last_third`]).
//!
//! Outputs in the output directory: `converge.csv` (one row per case, [`Row`]) and
//! `summary.json` (provenance of the base scenario, the rows and the failed cases).

use crate::analysis::coil;
use crate::drive::runner;
use crate::error::{Result, StitchError};
use crate::io::{Provenance, ensure_dir, write_json};
use crate::model::CapillaryArea;
use crate::scenario::{FluidSpec, Scenario, Setup};
use serde::Serialize;
use std::path::Path;

/// Parameters of the convergence study (the defaults are those of `stitch converge`,
/// which requires `height`).
#[derive(Clone, Debug, Serialize)]
pub struct Convergence {
    /// Fall height `H^` (default 0.86).
    pub height: f64,
    /// Simulated time per case (default 1500; the coil is measured over its last third).
    pub duration: f64,
    /// Pi1 (default 610).
    pub pi1: f64,
    /// Pi2 (default 0.37).
    pub pi2: f64,
    /// Pi3 (default 0).
    pub pi3: f64,
}

impl Default for Convergence {
    fn default() -> Self {
        Convergence {
            height: 0.86,
            duration: 1500.0,
            pi1: 610.0,
            pi2: 0.37,
            pi3: 0.0,
        }
    }
}

/// One row of the table.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// The case (`default`, `h/2`, `edge lengths/2`, `emission length/2`,
    /// `all lengths/2`, `no coarsening`, `cylinder area`).
    pub case: String,
    /// Its time step, emission length and nominal edge lengths.
    pub h: f64,
    pub emission_length: f64,
    pub l_far: f64,
    pub l_near: f64,
    /// Coiling frequency, coil radius and its relative scatter.
    pub omega: f64,
    pub radius: f64,
    pub radius_scatter: f64,
    /// Relative changes from the default case.
    pub omega_change: f64,
    pub radius_change: f64,
    /// Mean vertex count and wall time of the run.
    pub mean_vertices: f64,
    pub wall_seconds: f64,
    /// Vertices removed by coarsening over the run.
    pub merges: u64,
}

/// The cases of the study from the base scenario: the base, then `h` halved, the
/// nominal edge lengths halved, the emission length halved (at the base's `l_far`),
/// all three lengths halved; then coarsening off (`merge_fraction = 0`) and, when the
/// fluid has surface tension, the cylinders' lateral area. Snapshots are off.
///
/// "edge lengths/2" puts `l_far` at the emission length, so that every emitted edge
/// splits right below the nozzle; refining all three lengths together keeps the
/// default's ratios (a uniformly finer mesh).
pub fn cases(base: &Scenario) -> Vec<(String, Scenario)> {
    let mut cases = vec![("default".to_string(), base.clone())];
    let mut s = base.clone();
    s.numerics.h *= 0.5;
    cases.push(("h/2".into(), s));
    let mut s = base.clone();
    let n = base.sim_numerics();
    s.numerics.l_far = 0.5 * n.refine.l_far;
    s.numerics.l_near = 0.5 * n.refine.l_near;
    cases.push(("edge lengths/2".into(), s));
    let mut s = base.clone();
    s.numerics.emission_length *= 0.5;
    s.numerics.l_far = n.refine.l_far;
    cases.push(("emission length/2".into(), s));
    let mut s = base.clone();
    s.numerics.emission_length *= 0.5;
    s.numerics.l_far = 0.5 * n.refine.l_far;
    s.numerics.l_near = 0.5 * n.refine.l_near;
    cases.push(("all lengths/2".into(), s));
    let mut s = base.clone();
    s.numerics.merge_fraction = 0.0;
    cases.push(("no coarsening".into(), s));
    if base.fluid.dimensionless().is_ok_and(|f| f.gamma > 0.0) {
        let mut s = base.clone();
        s.numerics.capillary_area = CapillaryArea::Cylinders;
        cases.push(("cylinder area".into(), s));
    }
    for (_, sc) in cases.iter_mut() {
        sc.output.snapshot_every = 0.0;
    }
    cases
}

impl Convergence {
    /// The base scenario: the default numerics at `height`, for `duration`.
    pub fn base(&self) -> Result<Scenario> {
        let base = Scenario {
            fluid: FluidSpec::from_groups(self.pi1, self.pi2, self.pi3),
            setup: Setup {
                height: self.height,
                duration: self.duration,
                ..Setup::default()
            },
            ..Scenario::default()
        };
        base.validate()?;
        Ok(base)
    }

    /// Run every case in turn (`on_row` sees each row as it is measured, `on_failure`
    /// each case whose run failed after the default's) and write the outputs into
    /// `out`. A failing default, or a case that does not coil, is an error naming the
    /// case.
    pub fn run(
        &self,
        out: &Path,
        on_row: &mut dyn FnMut(&Row),
        on_failure: &mut dyn FnMut(&str, &str),
    ) -> Result<Vec<Row>> {
        let base = self.base()?;
        ensure_dir(out)?;
        let mut rows: Vec<Row> = Vec::new();
        let mut failures: Vec<String> = Vec::new();
        for (name, sc) in cases(&base) {
            let res = runner::run(&sc, None)?;
            if let Some(f) = &res.stats.failure {
                if rows.is_empty() {
                    return Err(StitchError::Study {
                        part: format!("case {name}"),
                        reason: f.clone(),
                    });
                }
                on_failure(&name, f);
                failures.push(format!("{name}: {f}"));
                continue;
            }
            let m = coil::measure_last_third(&res.record).ok_or_else(|| StitchError::Study {
                part: format!("case {name}"),
                reason: "the contact point does not coil".into(),
            })?;
            let num = sc.sim_numerics();
            let (w0, r0) = rows
                .first()
                .map_or((m.omega, m.radius), |b| (b.omega, b.radius));
            let row = Row {
                case: name,
                h: num.h,
                emission_length: sc.numerics.emission_length,
                l_far: num.refine.l_far,
                l_near: num.refine.l_near,
                omega: m.omega,
                radius: m.radius,
                radius_scatter: m.radius_scatter,
                omega_change: m.omega / w0 - 1.0,
                radius_change: m.radius / r0 - 1.0,
                mean_vertices: res.stats.mean_vertices,
                wall_seconds: res.stats.wall_seconds,
                merges: res.stats.merges,
            };
            on_row(&row);
            rows.push(row);
        }
        write_table(&out.join("converge.csv"), &rows)?;
        #[derive(Serialize)]
        struct Summary<'a> {
            #[serde(flatten)]
            provenance: Provenance<'a, Scenario>,
            rows: &'a [Row],
            /// Cases whose run failed (not in `rows`).
            failures: &'a [String],
        }
        write_json(
            &out.join("summary.json"),
            &Summary {
                provenance: Provenance::new("converge", &base),
                rows: &rows,
                failures: &failures,
            },
        )?;
        Ok(rows)
    }
}

/// Write `converge.csv`.
fn write_table(path: &Path, rows: &[Row]) -> Result<()> {
    let mut csv = String::from(
        "case,h,emission_length,l_far,l_near,omega,radius,radius_scatter,omega_change,radius_change,mean_vertices,wall_seconds,merges\n",
    );
    for r in rows {
        csv.push_str(&format!(
            "{},{},{},{},{},{:.6},{:.6},{:.5},{:.5},{:.5},{:.1},{:.2},{}\n",
            r.case,
            r.h,
            r.emission_length,
            r.l_far,
            r.l_near,
            r.omega,
            r.radius,
            r.radius_scatter,
            r.omega_change,
            r.radius_change,
            r.mean_vertices,
            r.wall_seconds,
            r.merges
        ));
    }
    std::fs::write(path, csv).map_err(|e| StitchError::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cases_halve_one_thing_each_then_all_lengths() {
        let base = Convergence::default().base().unwrap();
        let b = base.sim_numerics();
        let cs = cases(&base);
        let names: Vec<&str> = cs.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "default",
                "h/2",
                "edge lengths/2",
                "emission length/2",
                "all lengths/2",
                "no coarsening"
            ]
        );
        let num: Vec<_> = cs.iter().map(|(_, s)| s.sim_numerics()).collect();
        let le: Vec<f64> = cs.iter().map(|(_, s)| s.numerics.emission_length).collect();
        let e0 = base.numerics.emission_length;
        assert_eq!(num[1].h, 0.5 * b.h);
        assert_eq!((num[1].refine.clone(), le[1]), (b.refine.clone(), e0));
        assert_eq!(num[2].refine.l_far, 0.5 * b.refine.l_far);
        assert_eq!(num[2].refine.l_near, 0.5 * b.refine.l_near);
        assert_eq!((num[2].h, le[2]), (b.h, e0));
        assert_eq!((le[3], num[3].refine.clone()), (0.5 * e0, b.refine.clone()));
        assert_eq!(le[4], 0.5 * e0);
        assert_eq!(num[4].refine.l_far, 0.5 * b.refine.l_far);
        assert_eq!(num[4].refine.l_near, 0.5 * b.refine.l_near);
        assert_eq!(cs[5].1.sim_numerics().refine.merge_fraction, 0.0);
        assert!(cs.iter().all(|(_, s)| s.output.snapshot_every == 0.0));
        let wet = Convergence {
            pi3: 1.84,
            ..Convergence::default()
        }
        .base()
        .unwrap();
        let cw = cases(&wet);
        assert_eq!(cw.len(), 7);
        assert_eq!(cw[6].0, "cylinder area");
        assert_eq!(cw[6].1.model().capillary_area, CapillaryArea::Cylinders);
        assert!(
            Convergence {
                height: -1.0,
                ..Convergence::default()
            }
            .base()
            .unwrap_err()
            .to_string()
            .contains("setup.height")
        );
    }
}
