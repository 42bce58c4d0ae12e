//! The landing rate that sets the sub-steps of a step (docs/model.md, Time step):
//! the captures per step depend on the sub-steps taken, the landed length per step
//! does not.

use stitch::drive::runner;
use stitch::scenario::Scenario;
use stitch::sim::Simulation;

/// Mean captures per step and landed length per step (in units of `l_near`) over
/// `measure` time units, after `skip` units, with the sub-steps held at `m`.
fn per_step(settled: &Simulation, m: u32, skip: f64, measure: f64) -> (f64, f64) {
    let mut sim = settled.clone();
    sim.numerics.landings_per_substep = 1e-3;
    sim.numerics.max_substeps = m;
    let h = sim.numerics.h;
    for _ in 0..(skip / h).round() as usize {
        sim.step().expect("step");
    }
    let n = (measure / h).round() as usize;
    let (mut captures, mut length) = (0.0, 0.0);
    for _ in 0..n {
        let r = sim.step().expect("step");
        assert_eq!(r.substeps, m);
        captures += r.captures as f64;
        length += r.landed_length;
    }
    (captures / n as f64, length / sim.numerics.l_near / n as f64)
}

fn settled(toml: &str) -> Simulation {
    let sc = Scenario::from_toml(toml, "substep_rate").expect("scenario");
    runner::run(&sc, None).expect("settle").sim
}

/// A thread dragged by a fast belt (H^ = 1.0, V^ = 0.18, Pi1 = 670) with the
/// halved emission length, settled for 300 units: held at one sub-step it lands
/// 5.02 vertices per step, at two 4.75 (5.7% fewer: the edges near the belt are
/// split as they land, docs/model.md, Time step), while the landed length is the
/// belt's V^ h = 0.018 per step, 3.6 nominal edges of 0.005, at both (measured
/// 3.6001 and 3.6000).
#[test]
fn the_landed_length_per_step_does_not_depend_on_the_sub_steps() {
    let sim = settled(
        "[fluid]\npi1 = 670.0\n[setup]\nheight = 1.0\nbelt_speed = 0.18\nduration = 300.0\n\
         [output]\nsnapshot_every = 0.0\ncheckpoint_every = 0.0\n\
         [numerics]\nemission_length = 0.00125\nl_far = 0.005\n",
    );
    let (c1, l1) = per_step(&sim, 1, 50.0, 200.0);
    let (c2, l2) = per_step(&sim, 2, 50.0, 200.0);
    // The captures differ by 5.7%: a rate of captures is not one of the thread.
    assert!(
        c1 / c2 > 1.03,
        "captures per step {c1} (m = 1), {c2} (m = 2)"
    );
    // The landed length is the belt's, within 1e-3 (measured 3e-5) at both counts.
    let belt = 0.18 * sim.numerics.h / sim.numerics.l_near;
    for (m, l) in [(1, l1), (2, l2)] {
        assert!(
            (l / belt - 1.0).abs() < 1e-3,
            "landed length per step at m = {m}: {l} nominal edges, the belt's {belt}"
        );
    }
}
