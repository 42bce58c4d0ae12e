//! Belt capture: the acceleration of the lowest free vertices when the thread lands,
//! with the (unilateral) roll-back, the greedy roll-back and the naive projection.

mod common;

use common::{advance, between, scenario, scenario_with, within};
use stitch::scenario::Scenario;

/// Largest acceleration of the lowest free vertices ([`StepReport`]
/// `max_low_acceleration`) over 100 time units of steady coiling at H = 0.86 after
/// 700 time units, with the extra `[numerics]` lines `numerics`: (median, max) over
/// the steps.
///
/// [`StepReport`]: stitch::sim::StepReport
fn landing_accelerations_with(numerics: &str) -> (f64, f64) {
    let a = sorted_landing_accelerations(numerics, 100.0);
    (pct(&a, 0.5), pct(&a, 1.0))
}

/// The accelerations of the lowest free vertices at every step over `span` time
/// units after 700 (the steady coil at H^ = 0.86), sorted.
fn sorted_landing_accelerations(numerics: &str, span: f64) -> Vec<f64> {
    let mut sim = scenario_with(0.86, numerics, 1.0).build().unwrap();
    advance(&mut sim, 700.0);
    let n = (span / sim.numerics.h).round() as usize;
    let mut a: Vec<f64> = (0..n)
        .map(|_| sim.step().unwrap().max_low_acceleration)
        .collect();
    a.sort_by(|p, q| p.partial_cmp(q).unwrap());
    a
}

/// The `p` quantile of sorted `v` (nearest rank, as `examples/landing_stats`).
fn pct(v: &[f64], p: f64) -> f64 {
    v[((v.len() - 1) as f64 * p).round() as usize]
}

/// [`landing_accelerations_with`] for a landing method under the implicit Euler
/// scheme of 0.2, one sub-step per step (h = 0.1): the numerics of 0.2.
fn landing_accelerations(landing: &str) -> (f64, f64) {
    landing_accelerations_with(&format!(
        "scheme = \"euler\"\nlandings_per_substep = 0\nlanding = \"{landing}\""
    ))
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

/// The default numerics (BDF2, projection, sub-steps from the landing rate) land the
/// thread with the accelerations of small steps: over 300 time units the 95th
/// percentile of the acceleration of the lowest free vertices at h = 0.1 is at most
/// 15% above its value at h = 0.025 (docs/validation.md, Time stepping and landing),
/// and implicit Euler with projection (the naive landing) has a maximum at least 1.5x
/// the default's 99th percentile.
///
/// Single landing events are chaotic: a change of h by 1e-12 moves the default's
/// 99th percentile over 100 time units between 0.078 and 0.156 and its maximum
/// over 300 between 0.16 and 0.40 (a landing next to a merge of edges), so the test
/// takes quantiles that such a change leaves alone. MEASURED over h = 0.1 (1 + e),
/// e = 0, ±1e-12, ±2e-12: p95 0.065–0.072 at h = 0.1 against 0.081 at h = 0.025
/// (ratio 0.80–0.89; h = 0.1 lies below, its sub-steps resolve each landing's jolt
/// less sharply), p99 0.084–0.130; the Euler projection's maximum 0.306.
#[test]
fn default_landing_accelerations_are_those_of_small_steps() {
    let coarse = sorted_landing_accelerations("h = 0.1", 300.0);
    let fine = sorted_landing_accelerations("h = 0.025", 300.0);
    let (_, euler_project) = landing_accelerations("project");
    let (c95, f95, c99) = (pct(&coarse, 0.95), pct(&fine, 0.95), pct(&coarse, 0.99));
    eprintln!(
        "p95 acceleration: h = 0.1 {c95:.4e}, h = 0.025 {f95:.4e}; p99 default {c99:.4e}, max Euler projection {euler_project:.4e}"
    );
    between(
        "p95 acceleration, h = 0.1 / h = 0.025",
        c95 / f95,
        0.7,
        1.15,
    );
    assert!(euler_project > 1.5 * c99, "{euler_project:e} vs {c99:e}");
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
    // Under 0.2's numerics (implicit Euler, one sub-step per step).
    let rollbacks = |name: &str| {
        let mut sim = scenario_with(
            0.86,
            &format!("scheme = \"euler\"\nlandings_per_substep = 0\nlanding = \"{name}\""),
            1.0,
        )
        .build()
        .unwrap();
        advance(&mut sim, 300.0);
        (0..3000)
            .map(|_| sim.step().unwrap().rollbacks)
            .sum::<u32>()
    };
    let (unilateral, greedy) = (rollbacks("roll_back"), rollbacks("roll_back_greedy"));
    eprintln!("discarded solves over 3000 steps: roll-back {unilateral}, greedy {greedy}");
    // MEASURED 1.975–2.066 over h = 0.1 (1 + e), e = 0, ±1e-12, ±2e-12 (over 300
    // steps the ratio was 1.47–2.13: landing events are chaotic); bracket ±10%.
    between(
        "discarded solves: greedy / roll-back",
        greedy as f64 / unilateral as f64,
        1.8,
        2.3,
    );
}
