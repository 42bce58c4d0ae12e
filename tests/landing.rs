//! Belt capture: the acceleration of the lowest free vertices when the thread lands,
//! with the (unilateral) roll-back, the greedy roll-back and the naive projection.

mod common;

use common::{advance, between, scenario, within};
use stitch::scenario::Scenario;

/// Largest acceleration of the lowest free vertices ([`StepReport`]
/// `max_low_acceleration`) over 1000 steps of steady coiling at H = 0.86, h = 0.1,
/// after 700 time units: (median, max) over the steps.
///
/// [`StepReport`]: stitch::sim::StepReport
fn landing_accelerations(landing: &str) -> (f64, f64) {
    let mut sim = scenario(0.86, landing, 1.0).build().unwrap();
    advance(&mut sim, 700.0);
    let mut a: Vec<f64> = (0..1000)
        .map(|_| sim.step().unwrap().max_low_acceleration)
        .collect();
    a.sort_by(|p, q| p.partial_cmp(q).unwrap());
    (a[500], a[999])
}

/// The acceleration of the lowest free vertices has no spikes with
/// roll-back, the largest peak at least 10x smaller than with projection.
///
/// What is measured: the fluid landing in steady coiling really decelerates, at
/// about U^2 kappa ~ 0.05 (the speed at which the contact sweeps the thread times
/// the curvature of the coil's last turn), steadily since the flow is steady in the
/// rotating frame; and each landed vertex moves the thread's clamped end by one
/// edge, so the acceleration of the lowest free vertices over one step is
/// quantised, ~0.03 per vertex landed in that step. The median over the steps is
/// that steady level (0.024 to 0.038 with every method); a spike is the excess of
/// an acceleration over it, and the peak is max minus median. MEASURED at h = 0.1
/// (`cargo run --release --example landing_stats -- methods`): projection 0.336 minus 0.024 = 0.312;
/// roll-back (the default, which captures only the vertices the belt must push up,
/// about one every step) 0.041 minus 0.031 = 0.0098 (32x); greedy roll-back
/// (`landing = "roll_back_greedy"`, which captures every vertex the trial solve
/// sends below the belt, in bursts of 2 or 3 every other step) 0.099 minus 0.038
/// = 0.061 (5.1x). On the raw maxima the ratios are 8.2x and 3.4x.
#[test]
fn roll_back_removes_the_landing_acceleration_spikes() {
    let (pm, px) = landing_accelerations("project");
    let (am, ax) = landing_accelerations("roll_back");
    let (gm, gx) = landing_accelerations("roll_back_greedy");
    eprintln!(
        "lowest free vertices: projection median {pm:.3e} max {px:.3e}; roll-back median {am:.3e} max {ax:.3e}; greedy median {gm:.3e} max {gx:.3e}"
    );
    // The requirement is 10x; MEASURED 32x, guarded at 20x so that a change that
    // loses most of the gain fails.
    let ratio = (px - pm) / (ax - am);
    within(
        "landing peak: roll-back / projection",
        1.0 / ratio,
        1.0 / 20.0,
    );
    // The greedy roll-back sits between: MEASURED 5.1x below projection, 6.2x
    // above the default.
    between(
        "landing peak: projection / greedy",
        (px - pm) / (gx - gm),
        3.5,
        7.0,
    );
    between(
        "landing peak: greedy / roll-back",
        (gx - gm) / (ax - am),
        4.0,
        9.0,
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
    // MEASURED 148 and 252 (1.70x).
    between(
        "discarded solves: greedy / roll-back",
        greedy as f64 / unilateral as f64,
        1.5,
        1.9,
    );
}
