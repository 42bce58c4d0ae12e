//! The contact-point ripple of a thread dragged by a fast belt (H^ = 1, V^ = 0.15,
//! jitter 1e-6) at the emission frequency, window by window: the evidence for the
//! ripple's growth in time and for its fall with the emission length
//! (`tests/coiling.rs` asserts the fall over t = 1500–2100).
//!
//! `cargo run --release --example dragged_ripple -- [NUMERICS] [WINDOWS]`
//!
//! `NUMERICS`: extra `[numerics]` lines, `;`-separated (e.g.
//! `"emission_length = 0.00125;l_far = 0.005"` or `"top_fraction = 1"`); `WINDOWS`:
//! the number of 300-unit windows from t = 0 (default 8). Prints, per window, the
//! nominal frequency `2 pi U0 / l_e`, the emission rate counted at the nozzle, the
//! amplitude of the contact's x at that rate and the standard deviation of x.
use stitch::analysis::spectrum::amplitude_near;
use stitch::scenario::Scenario;

fn main() {
    let mut args = std::env::args().skip(1);
    let extra = args.next().unwrap_or_default().replace(';', "\n");
    let windows: usize = args
        .next()
        .map(|w| w.parse().expect("WINDOWS: a count"))
        .unwrap_or(8);
    let sc = Scenario::from_toml(
        &format!(
            "[setup]\nheight = 1.0\nbelt_speed = 0.15\nduration = 1.0\n[numerics]\n\
             jitter = 1e-6\n{extra}\n[output]\nsnapshot_every = 0.0\n"
        ),
        "dragged_ripple",
    )
    .unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    });
    let mut sim = sc.build().expect("build");
    let w_u0 = 2.0 * std::f64::consts::PI * sim.nozzle.u0 / sim.nozzle.emission_length;
    let steps = (300.0 / sim.numerics.h).round() as usize;
    println!("t_start,nominal_omega,emission_omega,amplitude,std_x");
    for _ in 0..windows {
        let (e0, t0) = (sim.nozzle.emissions, sim.time);
        let (mut t, mut x) = (Vec::new(), Vec::new());
        for _ in 0..steps {
            sim.step().expect("step");
            if let Some(c) = sim.contact() {
                t.push(sim.time);
                x.push(c.point.x());
            }
        }
        let rate =
            2.0 * std::f64::consts::PI * (sim.nozzle.emissions - e0) as f64 / (sim.time - t0);
        let n = x.len() as f64;
        let m = x.iter().sum::<f64>() / n;
        let sd = (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / n).sqrt();
        println!(
            "{t0:.0},{w_u0:.4},{rate:.4},{:.3e},{sd:.3e}",
            amplitude_near(&t, &x, rate)
        );
    }
}
