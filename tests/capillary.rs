//! Surface tension from any start: the paper's vertical start with Pi3 = 1.84 (which
//! drains, pinches and crushes the edges of its retracting ends) runs through with
//! coarsening, conserves mass through the merges, and reaches the steady coil that
//! the deferred start (surface tension switched on once the thread coils) reaches.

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

/// H^ = 0.86: the vertical start used to fail at t = 104 (non-positive pivot, edges
/// crushed to 3e-7 at the retracting ends of the pinched start-up thread).
#[test]
fn a_vertical_start_with_surface_tension_reaches_the_deferred_starts_coil() {
    let (v, stats) = run(&scenario(0.86, ""));
    assert!(stats.merges > 50, "the draining start needs coarsening");
    assert!(stats.mass_defect.abs() < 1e-12, "{}", stats.mass_defect);
    let mut deferred = scenario(0.86, "");
    deferred
        .defer_surface_tension(DEFERRED_GAMMA_START, None)
        .unwrap();
    let (d, _) = run(&deferred);
    // Measured: scatter 0.53% (vertical) and 0.52%; Omega agrees to 2.0e-4, R to
    // 2.6e-4 (margins about 2x, 5x and 4x).
    for m in [&v, &d] {
        assert!(m.periods > 25.0 && m.radius_scatter < 0.01, "{m:?}");
    }
    assert!((v.omega - d.omega).abs() < 1e-3 * d.omega, "{v:?} vs {d:?}");
    assert!(
        (v.radius - d.radius).abs() < 1e-3 * d.radius,
        "{v:?} vs {d:?}"
    );
}
