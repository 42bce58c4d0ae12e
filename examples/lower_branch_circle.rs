//! The lower coiling branch at H^ = 1.3 (the scenario of the test
//! `the_lower_branch_at_h_1_3_is_a_clean_circle` in `tests/coiling.rs`: raised from
//! H^ = 1.0, then held) with extra `[numerics]` lines: its largest 10-period radius
//! scatter, and what the belt's sub-steps did meanwhile.
//!
//! `cargo run --release --example lower_branch_circle -- [NUMERICS] [CSV]`
//!
//! `NUMERICS`: extra `[numerics]` lines, `;`-separated (e.g.
//! `"emission_length = 0.00125;l_far = 0.005"`); `CSV`: a file to write the held
//! run's steps to (`t,x,y,substeps,captures,splits,merges,emissions`). Prints Omega,
//! R, the mean and largest scatter of the 10-period windows (every half window), the
//! histogram of sub-steps per step and the mean captures per step.
use stitch::analysis::coil;
use stitch::drive::runner;
use stitch::scenario::Scenario;

fn main() {
    let mut args = std::env::args().skip(1);
    let extra = args.next().unwrap_or_default().replace(';', "\n");
    let csv = args.next();
    let sc = Scenario::from_toml(
        &format!(
            "[setup]\nheight = 1.0\nduration = 2355.0\n[ramp]\nheight_rate = 1.2739e-4\n\
             [numerics]\n{extra}\n[output]\nsnapshot_every = 0.0\ncheckpoint_every = 0.0\n"
        ),
        "lower_branch_circle",
    )
    .unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    });
    let mut sim = runner::run(&sc, None).expect("the ramp").sim;
    assert!((sim.height() - 1.3).abs() < 1e-3, "{}", sim.height());
    sim.nozzle.velocity = stitch::math::Vec3::ZERO;
    let h = sim.numerics.h;
    let steps = |time: f64| (time / h).round() as usize;
    for _ in 0..steps(300.0) {
        sim.step().expect("step");
    }
    let n = steps(800.0);
    let (mut t, mut x, mut y) = (Vec::new(), Vec::new(), Vec::new());
    let mut rows = Vec::new();
    let mut hist = [0usize; 17];
    let mut captures = 0u64;
    for _ in 0..n {
        let r = sim.step().expect("step");
        hist[(r.substeps as usize).min(16)] += 1;
        captures += r.captures as u64;
        if let Some(c) = sim.contact() {
            t.push(sim.time);
            x.push(c.point.x());
            y.push(c.point.y());
            rows.push(format!(
                "{},{},{},{},{},{},{},{}",
                sim.time,
                c.point.x(),
                c.point.y(),
                r.substeps,
                r.captures,
                r.splits,
                r.merges,
                r.emissions
            ));
        }
    }
    let m = coil::measure(&t, &x, &y).expect("a coil");
    let scatters = coil::window_scatters(&t, &x, &y, m.omega, 10.0, sim.numerics.h)
        .expect("a coil in every window");
    let mean = scatters.iter().sum::<f64>() / scatters.len() as f64;
    let max = scatters.iter().cloned().fold(0.0, f64::max);
    println!(
        "omega {:.4}, R {:.4}, scatter mean {:.3}%, max {:.3}% over {} windows",
        m.omega,
        m.radius,
        100.0 * mean,
        100.0 * max,
        scatters.len()
    );
    let sub: Vec<String> = hist
        .iter()
        .enumerate()
        .filter(|(_, c)| **c > 0)
        .map(|(s, c)| format!("{s}: {c}"))
        .collect();
    println!(
        "sub-steps per step (count of steps): {}; mean captures per step {:.3}; vertices {}",
        sub.join(", "),
        captures as f64 / n as f64,
        sim.thread.n_vertices()
    );
    println!(
        "window scatters (%): {}",
        scatters
            .iter()
            .map(|s| format!("{:.2}", 100.0 * s))
            .collect::<Vec<_>>()
            .join(" ")
    );
    if let Some(path) = csv {
        let mut text = String::from("t,x,y,substeps,captures,splits,merges,emissions\n");
        for r in rows {
            text.push_str(&r);
            text.push('\n');
        }
        std::fs::write(&path, text).expect("write the CSV");
    }
}
