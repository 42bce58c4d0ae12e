//! Per-step trace of the sub-steps on a V^ ramp at H^ = 1.0 (Pi1 = 670): settled
//! 1000 units at V^ = V0 (default 0.09), then V^ raised by 2e-5 per unit for 2000
//! units, with extra `[numerics]` lines. Prints the changes of the sub-step count per 200-unit
//! window, the sub-steps per step and the std of the detrended contact x there.
//!
//! `cargo run --release --example substep_trace -- "NUMERICS" [V0]` (`;`-separated lines)
use stitch::drive::runner;
use stitch::scenario::Scenario;

fn main() {
    let extra = std::env::args()
        .nth(1)
        .unwrap_or_default()
        .replace(';', "\n");
    let v0: f64 = std::env::args()
        .nth(2)
        .map(|s| s.parse().expect("V0: a number"))
        .unwrap_or(0.09);
    let sc = Scenario::from_toml(
        &format!(
            "[fluid]\npi1 = 670.0\n[setup]\nheight = 1.0\nbelt_speed = {v0}\nduration = 1000.0\n\
             [output]\nsnapshot_every = 0.0\ncheckpoint_every = 0.0\n\
             [numerics]\njitter = 1e-6\n{extra}\n"
        ),
        "substep_trace",
    )
    .unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    });
    let mut sim = runner::run(&sc, None).expect("settle").sim;
    let h = sim.numerics.h;
    let t0 = sim.time;
    let win = (200.0 / h).round() as usize;
    let mut last = sim.last_substeps;
    for w in 0..10 {
        let (mut changes, mut sub) = (0, 0u64);
        let (mut t, mut x) = (Vec::new(), Vec::new());
        for _ in 0..win {
            sim.belt.speed = v0 + 2e-5 * (sim.time - t0);
            let r = sim.step().expect("step");
            if r.substeps != last {
                changes += 1;
            }
            last = r.substeps;
            sub += r.substeps as u64;
            if let Some(c) = sim.contact() {
                t.push(sim.time);
                x.push(c.point.x());
            }
        }
        let n = t.len() as f64;
        let (mt, mx) = (t.iter().sum::<f64>() / n, x.iter().sum::<f64>() / n);
        let b = t
            .iter()
            .zip(&x)
            .map(|(a, c)| (a - mt) * (c - mx))
            .sum::<f64>()
            / t.iter().map(|a| (a - mt).powi(2)).sum::<f64>();
        let var = t
            .iter()
            .zip(&x)
            .map(|(a, c)| (c - mx - b * (a - mt)).powi(2))
            .sum::<f64>()
            / n;
        println!(
            "V^ {:.3}: changes of the count {changes}, sub-steps per step {:.3}, std x {:.2e}",
            v0 + 2e-5 * (200.0 * w as f64 + 100.0),
            sub as f64 / win as f64,
            var.sqrt()
        );
    }
}
