//! Surface tension from any start: the paper's vertical start with Pi3 = 1.84 (which
//! drains, pinches and crushes the edges of its retracting ends) runs through with
//! coarsening, conserves mass through the merges, and reaches the steady coil that
//! the deferred start (surface tension switched on once the thread coils) reaches.

mod common;
use common::{between, within};
use stitch::analysis::coil::{self, CoilMeasure};
use stitch::drive::runner;
use stitch::scenario::{DEFERRED_GAMMA_START, Scenario};

fn scenario(height: f64, extra: &str) -> Scenario {
    Scenario::from_toml(
        &format!(
            "[fluid]\npi1 = 610.0\npi2 = 0.37\npi3 = 1.84\n[setup]\nheight = {height}\n\
             duration = 1500.0\n[numerics]\n{extra}\n[output]\nsnapshot_every = 0.0\n\
             checkpoint_every = 0.0\n"
        ),
        "test",
    )
    .unwrap()
}

/// The coil over the last 300 time units of a run, and the run's counters.
fn run(sc: &Scenario) -> (CoilMeasure, runner::RunStats) {
    let res = runner::run(sc, None).unwrap();
    assert!(res.stats.failure.is_none(), "{:?}", res.stats.failure);
    let r = &res.record;
    let i0 = r.t.partition_point(|&t| t < r.t[r.len() - 1] - 300.0);
    let m = coil::measure(&r.t[i0..], &r.x[i0..], &r.y[i0..]).unwrap();
    eprintln!(
        "omega {:.6} R {:.6} scatter {:.4}, merges {}, mass defect {:e}",
        m.omega, m.radius, m.radius_scatter, res.stats.merges, res.stats.mass_defect
    );
    (m, res.stats)
}

/// H^ = 0.86, the paper's vertical start with Pi3 = 1.84 (docs/model.md, Start and
/// ramps): the start-up thread drains, pinches and retracts; with the cylinders' area
/// and no coarsening it fails at t = 104.5 (edges crushed to 2.9e-7, a/l = 6.6e4,
/// docs/validation.md, Surface tension from the vertical start). It must run to the end
/// and reach the coil of the deferred start.
#[test]
fn a_vertical_start_with_surface_tension_reaches_the_deferred_starts_coil() {
    let (v, stats) = run(&scenario(0.86, ""));
    // MEASURED 199 merges (the deferred start: 16); bounds x0.5 .. x2.
    between(
        "merges of the vertical start",
        stats.merges as f64,
        100.0,
        400.0,
    );
    // MEASURED 1.78e-13 (x5.6).
    within(
        "vertical start: mass defect",
        stats.mass_defect.abs(),
        1e-12,
    );
    let mut deferred = scenario(0.86, "");
    deferred
        .defer_surface_tension(DEFERRED_GAMMA_START, None)
        .unwrap();
    let (d, _) = run(&deferred);
    // MEASURED over the last 300 time units: 33.1 turns, radius scatter 0.54%
    // (vertical) and 0.49% (deferred).
    for (name, m) in [("vertical", &v), ("deferred", &d)] {
        between(&format!("{name}: turns"), m.periods, 25.0, 40.0);
        within(&format!("{name}: radius scatter"), m.radius_scatter, 0.01);
    }
    // MEASURED Omega agrees to 8.9e-4, R to 4.7e-4 (relative; x2.2, x2.1), both
    // inside the change of halving h at this height (Omega +0.63%, docs/validation.md,
    // Surface tension from the vertical start).
    within(
        "Omega, vertical vs deferred start, relative",
        (v.omega / d.omega - 1.0).abs(),
        2e-3,
    );
    within(
        "R, vertical vs deferred start, relative",
        (v.radius / d.radius - 1.0).abs(),
        1e-3,
    );
}
