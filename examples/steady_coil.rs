//! Steady coiling through the library: build a simulation from a scenario, step it,
//! read the contact point, and measure the coil.
//!
//! ```text
//! cargo run --release --example steady_coil -- [HEIGHT] [DURATION]
//! ```
//!
//! Defaults: H^ = 0.86 on a still belt for 600 time units (6000 steps of h = 0.1,
//! about 10 s). The default fluid is Pi1 = 610, Pi2 = 0.37, Pi3 = 0 (the paper's
//! Section III). Prints the contact point every 100 time units, then the coiling
//! frequency and radius over the last third of the run (at the defaults
//! Omega_c = 0.9777, radius 0.052: the steady-coiling table of docs/validation.md
//! gives 0.9765 after 1500 time units).
//!
//! The same run as a file: `stitch run` of a scenario with `[setup] height = 0.86`
//! and `duration = 600` (docs/guide/scenarios.md).

use stitch::StitchError;
use stitch::analysis::{ContactRecord, coil};
use stitch::drive::runner;
use stitch::scenario::Scenario;

fn main() -> Result<(), StitchError> {
    let arg = |i: usize, default: f64| -> Result<f64, StitchError> {
        match std::env::args().nth(i) {
            None => Ok(default),
            Some(s) => s
                .parse()
                .map_err(|_| StitchError::invalid("argument", format!("not a number: {s}"))),
        }
    };
    let height = arg(1, 0.86)?;
    let duration = arg(2, 600.0)?;

    // Any field left out takes its documented default (docs/guide/scenarios.md);
    // `from_toml` and `build` validate, with errors naming the field.
    let scenario = Scenario::from_toml(
        &format!("[setup]\nheight = {height}\nbelt_speed = 0.0\nduration = {duration}\n"),
        "steady_coil",
    )?;
    let mut sim = scenario.build()?;

    // Step, sampling the contact point (nozzle frame) after each step, as
    // `stitch run` does with `output.sample_every = 1`.
    let mut record = ContactRecord::default();
    let mut next_print = 0.0;
    while sim.time < duration - 1e-9 {
        let step = sim.step()?;
        runner::sample(&sim, &mut record);
        if sim.time >= next_print {
            match sim.contact() {
                Some(c) => println!(
                    "t = {:7.1}  N = {:4}  contact ({:+.4}, {:+.4}), thread radius there {:.2e}",
                    step.time,
                    step.vertices,
                    c.point.x(),
                    c.point.y(),
                    c.radius
                ),
                None => println!(
                    "t = {:7.1}  N = {:4}  not on the belt yet",
                    step.time, step.vertices
                ),
            }
            next_print += 100.0;
        }
    }

    match coil::measure_last_third(&record) {
        Some(m) if m.radius_scatter < 0.25 => println!(
            "steady coiling at H^ = {height}: Omega_c = {:.4}, radius {:.4}, scatter {:.2}% over {:.0} turns",
            m.omega,
            m.radius,
            100.0 * m.radius_scatter,
            m.periods
        ),
        Some(m) => println!(
            "no steady coil yet (radius scatter {:.0}%): run longer",
            100.0 * m.radius_scatter
        ),
        None => println!("the contact point does not move: no coil"),
    }
    Ok(())
}
