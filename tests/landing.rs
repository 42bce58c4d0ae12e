//! Belt capture: the acceleration of the lowest free vertices when the thread lands,
//! with the (unilateral) roll-back, the greedy roll-back and the naive projection
//! (issue 3).

mod common;

use common::{advance, scenario, scenario_with};
use stitch::analysis::coil;
use stitch::scenario::Scenario;

/// Largest acceleration of the lowest free vertices ([`StepReport`]
/// `max_low_acceleration`) over 100 time units of steady coiling at H = 0.86 after
/// 700 time units, with the extra `[numerics]` lines `numerics`: (median, max) over
/// the steps.
///
/// [`StepReport`]: stitch::sim::StepReport
fn landing_accelerations_with(numerics: &str) -> (f64, f64) {
    let mut sim = scenario_with(0.86, numerics, 1.0).build().unwrap();
    advance(&mut sim, 700.0);
    let n = (100.0 / sim.numerics.h).round() as usize;
    let mut a: Vec<f64> = (0..n)
        .map(|_| sim.step().unwrap().max_low_acceleration)
        .collect();
    a.sort_by(|p, q| p.partial_cmp(q).unwrap());
    (a[n / 2], a[n - 1])
}

/// [`landing_accelerations_with`] for a landing method under the implicit Euler
/// scheme of 0.2, one sub-step per step (h = 0.1).
fn landing_accelerations(landing: &str) -> (f64, f64) {
    landing_accelerations_with(&format!(
        "scheme = \"euler\"\nlandings_per_substep = 0\nlanding = \"{landing}\""
    ))
}

/// Issue 3, under the implicit Euler scheme of 0.2: the acceleration of the lowest
/// free vertices has no spikes with roll-back, the largest peak at least 10x smaller
/// than with projection.
///
/// What is measured: the fluid landing in steady coiling really decelerates, at
/// about U^2 kappa ~ 0.05 (the speed at which the contact sweeps the thread times
/// the curvature of the coil's last turn), steadily since the flow is steady in the
/// rotating frame; and each landed vertex moves the thread's clamped end by one
/// edge, so the acceleration of the lowest free vertices over one step is
/// quantised, ~0.03 per vertex landed in that step. The median over the steps is
/// that steady level (0.024 to 0.038 with every method); a spike is the excess of
/// an acceleration over it, and the peak is max minus median. MEASURED at h = 0.1
/// (`print_landing_spikes_of_every_method`): projection 0.313 minus 0.025 = 0.287;
/// roll-back (which captures only the vertices the belt must push up, about one
/// every step) 0.041 minus 0.032 = 0.0099 (29x); greedy roll-back (which captures
/// every vertex the trial solve sends below the belt, in bursts of 2 or 3 every
/// other step) 0.099 minus 0.038 = 0.061. With smaller steps the roll-back's
/// accelerations rise to those of every method (see the next test): its smoothness
/// at h = 0.1 is numerical.
#[test]
fn roll_back_removes_the_landing_acceleration_spikes() {
    let (pm, px) = landing_accelerations("project");
    let (am, ax) = landing_accelerations("roll_back");
    eprintln!(
        "lowest free vertices: projection median {pm:.3e} max {px:.3e}; roll-back median {am:.3e} max {ax:.3e}"
    );
    assert!(
        px - pm > 10.0 * (ax - am),
        "peak above the steady level: roll-back {:e} vs projection {:e}",
        ax - am,
        px - pm
    );
}

/// The default numerics (BDF2, projection, sub-steps from the landing rate) land the
/// thread with the accelerations of small steps: the largest acceleration of the
/// lowest free vertices over 100 time units at h = 0.1 is within 25% of its value
/// at h = 0.025, where every method agrees (docs/validation.md). MEASURED: 0.0969
/// at h = 0.1 against 0.0977 at h = 0.025 (-1%); the implicit Euler scheme at
/// h = 0.1 is 0.041 with roll-back (over-damped, 0.090 at h = 0.025) and 0.313 with
/// projection (spikes), asserted at least 2.5x above the default's.
#[test]
fn default_landing_accelerations_are_those_of_small_steps() {
    let (_, coarse) = landing_accelerations_with("h = 0.1");
    let (_, fine) = landing_accelerations_with("h = 0.025");
    let (_, euler_project) = landing_accelerations("project");
    eprintln!(
        "max acceleration: h = 0.1 {coarse:.4e}, h = 0.025 {fine:.4e}, Euler projection {euler_project:.4e}"
    );
    assert!(
        (coarse / fine - 1.0).abs() < 0.25,
        "h = 0.1: {coarse:e} vs h = 0.025: {fine:e}"
    );
    assert!(
        euler_project > 2.5 * coarse,
        "{euler_project:e} vs {coarse:e}"
    );
}

/// Diagnostic: the three landing methods side by side (`--ignored --nocapture`).
#[test]
#[ignore]
fn print_landing_spikes_of_every_method() {
    for m in ["project", "roll_back", "roll_back_greedy"] {
        let (med, max) = landing_accelerations(m);
        eprintln!("{m}: median {med:.3e} max {max:.3e} peak {:.3e}", max - med);
    }
}

#[test]
#[ignore]
fn print_turn_frequencies() {
    let landing = std::env::var("LANDING").unwrap_or("roll_back".into());
    let mut sim = scenario(0.86, &landing, 1.0).build().unwrap();
    let (t, x, y) = advance(&mut sim, 1500.0);
    let est = coil::measure(&t[t.len() / 2..], &x[t.len() / 2..], &y[t.len() / 2..]).unwrap();
    let period = 2.0 * std::f64::consts::PI / est.omega;
    let te = t[t.len() - 1];
    for k in 0..12 {
        let (a, b) = (te - (k as f64 + 1.0) * period, te - k as f64 * period);
        let i0 = t.partition_point(|&v| v < a);
        let i1 = t.partition_point(|&v| v < b);
        let m = coil::measure(&t[i0..i1], &x[i0..i1], &y[i0..i1]).unwrap();
        println!("turn {k}: omega {:.4} R {:.4}", m.omega, m.radius);
    }
}

#[test]
#[ignore]
fn print_acceleration_statistics() {
    for landing in ["roll_back", "roll_back_greedy", "project"] {
        let mut sim = scenario(0.86, landing, 1.0).build().unwrap();
        if let Ok(m) = std::env::var("MAXCAP") {
            sim.numerics.max_captures = m.parse().unwrap();
        }
        advance(&mut sim, 700.0);
        let reps: Vec<_> = (0..1000).map(|_| sim.step().unwrap()).collect();
        for r in reps
            .iter()
            .filter(|r| r.max_low_acceleration > 0.03)
            .take(8)
        {
            println!(
                "  event t={:.1} acc={:.3} cap={} rb={} sub={} splits={} emis={} drop={}",
                r.time,
                r.max_low_acceleration,
                r.captures,
                r.rollbacks,
                r.substeps,
                r.splits,
                r.emissions,
                r.dropped
            );
        }
        for (name, f) in [("total", 0), ("vertical", 1)] {
            let mut a: Vec<f64> = reps
                .iter()
                .map(|r| {
                    if f == 0 {
                        r.max_low_acceleration
                    } else {
                        r.max_low_vertical_acceleration
                    }
                })
                .collect();
            a.sort_by(|p, q| p.partial_cmp(q).unwrap());
            println!(
                "{landing} {name}: median {:.3e} p90 {:.3e} p99 {:.3e} max {:.3e}",
                a[500], a[900], a[990], a[999]
            );
        }
    }
}

/// Diagnostic (`--ignored --nocapture`; environment `LANDING`, `H`, `HEIGHT`,
/// `MAXCAP`): Omega and R over t = 1033–1500 and the landing accelerations over
/// 100 time units after t = 700, for one landing method and time step.
#[test]
#[ignore]
fn explore_landing() {
    let landing = std::env::var("LANDING").unwrap_or("roll_back".into());
    let height: f64 = std::env::var("HEIGHT")
        .map(|v| v.parse().unwrap())
        .unwrap_or(0.86);
    let mut sim = scenario(height, &landing, 1.0).build().unwrap();
    if let Ok(v) = std::env::var("H") {
        sim.numerics.h = v.parse().unwrap();
    }
    if let Ok(m) = std::env::var("MAXCAP") {
        sim.numerics.max_captures = m.parse().unwrap();
    }
    let h = sim.numerics.h;
    let t0 = std::time::Instant::now();
    advance(&mut sim, 700.0);
    let n = (100.0 / h).round() as usize;
    let reps: Vec<_> = (0..n).map(|_| sim.step().unwrap()).collect();
    let mut a: Vec<f64> = reps.iter().map(|r| r.max_low_acceleration).collect();
    a.sort_by(|p, q| p.partial_cmp(q).unwrap());
    let caps: u32 = reps.iter().map(|r| r.captures).sum();
    let rbs: u32 = reps.iter().map(|r| r.rollbacks).sum();
    let subs: u32 = reps.iter().map(|r| r.substeps).sum();
    let (t, x, y) = advance(&mut sim, 700.0);
    let k = t.len() / 3;
    let m = coil::measure(&t[k..], &x[k..], &y[k..]).unwrap();
    println!(
        "{landing} h={h} H={height}: omega {:.5} R {:.5} | acc median {:.3e} p99 {:.3e} max {:.3e} peak {:.3e} | caps {caps} rb {rbs} subs {subs} steps {n} | {:.1}s",
        m.omega,
        m.radius,
        a[n / 2],
        a[n * 99 / 100],
        a[n - 1],
        a[n - 1] - a[n / 2],
        t0.elapsed().as_secs_f64()
    );
}

/// The landing methods by name: `active_set` (0.1.0's name of the unilateral
/// roll-back) still reads as `roll_back`; the greedy variant, which neither predicts
/// the first landing nor releases captures, discards more solves than the default
/// over the same steps (so the default's prediction is in use).
#[test]
fn landing_names_and_the_greedy_variant() {
    use stitch::sim::Landing;
    let of = |name: &str| scenario(0.86, name, 1.0).numerics.landing;
    assert_eq!(of("active_set"), Landing::RollBack);
    assert_eq!(of("roll_back"), Landing::RollBack);
    assert_eq!(of("roll_back_greedy"), Landing::RollBackGreedy);
    assert!(Scenario::from_toml("[numerics]\nlanding = \"sticky\"\n", "test").is_err());
    let rollbacks = |name: &str| {
        let mut sim = scenario(0.86, name, 1.0).build().unwrap();
        advance(&mut sim, 300.0);
        (0..300).map(|_| sim.step().unwrap().rollbacks).sum::<u32>()
    };
    let (unilateral, greedy) = (rollbacks("roll_back"), rollbacks("roll_back_greedy"));
    eprintln!("discarded solves over 300 steps: roll-back {unilateral}, greedy {greedy}");
    assert!(greedy > unilateral, "{greedy} vs {unilateral}");
}
