//! Landing statistics and time-step convergence of steady coiling (H^ = 0.86 unless
//! told), the evidence behind the landing and convergence tables of
//! `docs/validation.md`.
//!
//! ```text
//! cargo run --release --example landing_stats -- methods
//! cargo run --release --example landing_stats -- h-convergence [LANDING]
//! cargo run --release --example landing_stats -- one [LANDING] [NUMERICS] [HEIGHT]
//! cargo run --release --example landing_stats -- turns [LANDING]
//! ```
//!
//! - `methods`: for each landing method (`project`, `roll_back`,
//!   `roll_back_greedy`), over 1000 steps after t = 700, the acceleration of the
//!   lowest free vertices (total and vertical: median, 90th and 99th percentiles,
//!   max, and the peak max − median that `tests/landing.rs` asserts on), with the
//!   first steps above 0.03 listed (captures, roll-backs, sub-steps, splits,
//!   emissions, dropped vertices).
//! - `h-convergence`: Omega and R over t = 1033–1500 (as `one`) for h = 0.1,
//!   0.05, 0.025, 0.0125, the change per halving and the ratio of successive
//!   changes (0.5 for first order), and a Richardson estimate of the h -> 0 value.
//! - `one`: one run with extra `[numerics]` lines (`;`-separated, e.g.
//!   `"h = 0.05;max_captures = 6"`): the landing statistics over t = 700–800 (with
//!   the counts of captures, roll-backs and sub-steps), then Omega and R over
//!   t = 1033–1500, and the wall time.
//! - `turns`: Omega and R turn by turn over the last 12 turns of 1500 time units.
use stitch::analysis::coil;
use stitch::scenario::Scenario;
use stitch::sim::{Simulation, StepReport};

fn sim(height: f64, landing: &str, numerics: &str) -> Simulation {
    Scenario::from_toml(
        &format!(
            "[setup]\nheight = {height}\nduration = 1.0\n[numerics]\nlanding = \"{landing}\"\n\
             {}\n[output]\nsnapshot_every = 0.0\n",
            numerics.replace(';', "\n")
        ),
        "landing_stats",
    )
    .and_then(|s| s.build())
    .unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    })
}

/// Step `sim` for `time`: the step reports and the contact samples `(t, x, y)`.
fn run(sim: &mut Simulation, time: f64) -> (Vec<StepReport>, [Vec<f64>; 3]) {
    let steps = (time / sim.numerics.h).round() as usize;
    let mut reps = Vec::with_capacity(steps);
    let (mut t, mut x, mut y) = (vec![], vec![], vec![]);
    for _ in 0..steps {
        reps.push(sim.step().expect("step"));
        if let Some(c) = sim.contact() {
            t.push(sim.time);
            x.push(c.point.x());
            y.push(c.point.y());
        }
    }
    (reps, [t, x, y])
}

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v
}

fn pct(v: &[f64], p: f64) -> f64 {
    v[((v.len() - 1) as f64 * p).round() as usize]
}

fn methods() {
    println!("method,component,median,p90,p99,max,peak");
    for landing in ["project", "roll_back", "roll_back_greedy"] {
        let mut s = sim(0.86, landing, "");
        run(&mut s, 700.0);
        let reps: Vec<StepReport> = (0..1000).map(|_| s.step().expect("step")).collect();
        for (name, f) in [
            (
                "total",
                (|r: &StepReport| r.max_low_acceleration) as fn(&StepReport) -> f64,
            ),
            ("vertical", |r: &StepReport| r.max_low_vertical_acceleration),
        ] {
            let a = sorted(reps.iter().map(f).collect());
            let (med, max) = (pct(&a, 0.5), pct(&a, 1.0));
            println!(
                "{landing},{name},{med:.3e},{:.3e},{:.3e},{max:.3e},{:.3e}",
                pct(&a, 0.9),
                pct(&a, 0.99),
                max - med
            );
        }
        for r in reps
            .iter()
            .filter(|r| r.max_low_acceleration > 0.03)
            .take(8)
        {
            eprintln!(
                "  {landing} t = {:.1}: acceleration {:.3}, captures {}, roll-backs {}, \
                 sub-steps {}, splits {}, emissions {}, dropped {}",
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
    }
}

fn h_convergence(landing: &str) {
    println!("h,omega,radius,scatter,omega_change,ratio_of_changes");
    let (mut prev_omega, mut prev_change): (Option<f64>, Option<f64>) = (None, None);
    let mut last = (0.0, 0.0);
    for h in [0.1, 0.05, 0.025, 0.0125] {
        let m = explore(landing, &format!("h = {h}"), 0.86).coil;
        let change = prev_omega.map(|p| m.omega - p);
        let ratio = match (prev_change, change) {
            (Some(pc), Some(c)) => format!("{:.3}", c / pc),
            _ => "-".into(),
        };
        println!(
            "{h},{:.5},{:.5},{:.4},{},{ratio}",
            m.omega,
            m.radius,
            m.radius_scatter,
            change.map_or("-".into(), |c| format!("{c:+.5}"))
        );
        last = (m.omega, change.unwrap_or(0.0));
        (prev_omega, prev_change) = (Some(m.omega), change);
    }
    // First order: the remaining error is about the last change.
    eprintln!(
        "Richardson (first order) h -> 0: Omega ~ {:.4}",
        last.0 + last.1
    );
}

/// What `one` measures: the coil over t = 1033–1500 and the landing statistics
/// (sorted accelerations; captures, roll-backs, sub-steps) over t = 700–800.
struct Explored {
    coil: coil::CoilMeasure,
    accelerations: Vec<f64>,
    counts: [u32; 3],
}

fn explore(landing: &str, numerics: &str, height: f64) -> Explored {
    let mut s = sim(height, landing, numerics);
    run(&mut s, 700.0);
    let (reps, _) = run(&mut s, 100.0);
    let accelerations = sorted(reps.iter().map(|r| r.max_low_acceleration).collect());
    let counts = [
        reps.iter().map(|r| r.captures).sum(),
        reps.iter().map(|r| r.rollbacks).sum(),
        reps.iter().map(|r| r.substeps).sum(),
    ];
    let (_, [t, x, y]) = run(&mut s, 700.0);
    let k = t.len() / 3;
    let m = coil::measure(&t[k..], &x[k..], &y[k..]).expect("a coil");
    Explored {
        coil: m,
        accelerations,
        counts,
    }
}

fn one(landing: &str, numerics: &str, height: f64) {
    let t0 = std::time::Instant::now();
    let e = explore(landing, numerics, height);
    let a = &e.accelerations;
    let [caps, rbs, subs] = e.counts;
    println!(
        "{landing} [{numerics}] H = {height}: omega {:.5} R {:.5} | acceleration median {:.3e} \
         p99 {:.3e} max {:.3e} peak {:.3e} | captures {caps} roll-backs {rbs} sub-steps \
         {subs} over {} steps | {:.1} s",
        e.coil.omega,
        e.coil.radius,
        pct(a, 0.5),
        pct(a, 0.99),
        pct(a, 1.0),
        pct(a, 1.0) - pct(a, 0.5),
        a.len(),
        t0.elapsed().as_secs_f64()
    );
}

fn turns(landing: &str) {
    let mut s = sim(0.86, landing, "");
    let (_, [t, x, y]) = run(&mut s, 1500.0);
    let half = t.len() / 2;
    let est = coil::measure(&t[half..], &x[half..], &y[half..]).expect("a coil");
    let period = 2.0 * std::f64::consts::PI / est.omega;
    let te = t[t.len() - 1];
    println!("turn_from_end,omega,radius");
    for k in 0..12 {
        let i0 = t.partition_point(|&v| v < te - (k as f64 + 1.0) * period);
        let i1 = t.partition_point(|&v| v < te - k as f64 * period);
        let m = coil::measure(&t[i0..i1], &x[i0..i1], &y[i0..i1]).expect("a turn");
        println!("{k},{:.5},{:.5}", m.omega, m.radius);
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |k: usize, default: &str| args.get(k).cloned().unwrap_or(default.into());
    match args.first().map(String::as_str) {
        Some("methods") => methods(),
        Some("h-convergence") => h_convergence(&arg(1, "roll_back")),
        Some("one") => one(
            &arg(1, "roll_back"),
            &arg(2, ""),
            arg(3, "0.86").parse().expect("HEIGHT: a number"),
        ),
        Some("turns") => turns(&arg(1, "roll_back")),
        _ => {
            eprintln!(
                "usage: landing_stats methods | h-convergence [LANDING] | one [LANDING] [NUMERICS] [HEIGHT] | turns [LANDING]"
            );
            std::process::exit(2)
        }
    }
}
