//! Diagnostic: the thread just below the nozzle with surface tension (docs/model.md,
//! External forces: Surface tension, and Nozzle). A vertical start runs for `T` time
//! units; over the last `W` it averages, in bins of arclength `s` from the exit, the
//! edge length `l`, the radius `a`, `a/l`, the axial speed `U` (the tangential
//! velocity of the edge's midpoint) and the capillary tension `T_j` of the model's area
//! over the slender thread's `pi gamma a`; it prints the coil (Omega, R, radius
//! scatter) of the same window. With `--ref` it also solves the continuation's steady
//! coil at the same height (docs/model.md, Steady coiling) and prints its `a` and `U`
//! at the bin centres.
//!
//! `cargo run --release --example nozzle_profile -- H PI3 T W [numerics toml] [--ref]`
//!
//! e.g. `-- 0.86 1.84 2000 250 'emission_length = 0.00125
//! l_far = 0.005' --ref` (the numerics lines go under `[numerics]`).
use std::f64::consts::PI;
use stitch::analysis::coil;
use stitch::continuation::equations::IW;
use stitch::continuation::{Param, Setting, Tableau, arclength, newton::Problem};
use stitch::experiments::steady::seed::{self, SeedOptions};
use stitch::model::surface_tension;
use stitch::scenario::Scenario;
use stitch::thread::Geometry;

const EDGES: [f64; 16] = [
    0.0, 0.0025, 0.005, 0.0075, 0.01, 0.015, 0.02, 0.03, 0.04, 0.06, 0.08, 0.1, 0.15, 0.2, 0.3, 0.4,
];

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let with_ref = args.iter().any(|a| a == "--ref");
    let args: Vec<&String> = args.iter().filter(|a| *a != "--ref").collect();
    let num: Vec<f64> = args.iter().take(4).map(|s| s.parse().unwrap()).collect();
    let (height, pi3, t_end, window) = (num[0], num[1], num[2], num[3]);
    let extra = args.get(4).map(|s| s.as_str()).unwrap_or("");
    let sc = Scenario::from_toml(
        &format!(
            "[fluid]\npi3 = {pi3}\n[setup]\nheight = {height}\nduration = {t_end}\n\
             [numerics]\n{extra}\n[output]\nsnapshot_every = 0.0\n"
        ),
        "probe",
    )
    .unwrap();
    let mut sim = sc.build().unwrap();
    let nb = EDGES.len() - 1;
    // Sums per bin: count, l, a, a/l, U, T/(pi gamma a).
    let mut sums = vec![[0.0f64; 6]; nb];
    let (mut ts, mut xs, mut ys) = (Vec::new(), Vec::new(), Vec::new());
    let mut min_l = f64::INFINITY;
    let mut verts = 0.0;
    let mut steps = 0.0;
    while sim.time < t_end - 1e-9 {
        if let Err(e) = sim.step() {
            println!("failed at t = {:.1}: {e}", sim.time);
            return;
        }
        if sim.time < t_end - window {
            continue;
        }
        let th = &sim.thread;
        let g = Geometry::new(th);
        let gamma = sim.model.gamma;
        let tens = surface_tension::tensions(gamma, sim.model.capillary_area, th, &g);
        let mut s = 0.0;
        for j in 1..th.n_edges() {
            let l = g.len[j];
            let mid = s + 0.5 * l;
            s += l;
            if th.landed[j + 1] || mid >= EDGES[nb] {
                break;
            }
            min_l = min_l.min(l);
            let b = EDGES.partition_point(|&e| e <= mid) - 1;
            let a = (th.vol[j] / (PI * l)).sqrt();
            let u = g.tan[j].dot((th.vel[j] + th.vel[j + 1]) * 0.5);
            let ratio = if gamma > 0.0 {
                tens[j] / (PI * gamma * a)
            } else {
                0.0
            };
            for (k, v) in [1.0, l, a, a / l, u, ratio].into_iter().enumerate() {
                sums[b][k] += v;
            }
        }
        if let Some(c) = sim.contact() {
            ts.push(sim.time);
            xs.push(c.point.x());
            ys.push(c.point.y());
        }
        verts += th.n_vertices() as f64;
        steps += 1.0;
    }
    let m = coil::measure(&ts, &xs, &ys);
    match m {
        Some(m) => println!(
            "coil over t = {:.0}-{:.0}: Omega {:.4} R {:.4} radius scatter {:.2}%; mean vertices {:.0}; shortest free edge within s < {} {:.2e}",
            t_end - window,
            t_end,
            m.omega,
            m.radius,
            100.0 * m.radius_scatter,
            verts / steps,
            EDGES[nb],
            min_l
        ),
        None => println!("no coil"),
    }
    let reference = with_ref.then(|| reference(height, pi3));
    println!(
        "{:>7} {:>7} {:>9} {:>8} {:>7} {:>9} {:>8}{}",
        "s_lo",
        "s_hi",
        "l",
        "1000 a",
        "a/l",
        "1000 U",
        "T/pga",
        if with_ref {
            "  ref 1000 a  ref 1000 U"
        } else {
            ""
        }
    );
    for b in 0..nb {
        let c = sums[b][0].max(1.0);
        let mean = |k: usize| sums[b][k] / c;
        print!(
            "{:7.4} {:7.4} {:9.2e} {:8.3} {:7.2} {:9.4} {:8.4}",
            EDGES[b],
            EDGES[b + 1],
            mean(1),
            1000.0 * mean(2),
            mean(3),
            1000.0 * mean(4),
            mean(5)
        );
        if let Some(r) = &reference {
            let sm = 0.5 * (EDGES[b] + EDGES[b + 1]);
            let (a, u) = r(sm);
            print!("  {:10.3} {:11.4}", 1000.0 * a, 1000.0 * u);
        }
        println!();
    }
}

/// The continuation's steady coil at `(height, pi3)`: `s -> (a, U)`.
fn reference(height: f64, pi3: f64) -> impl Fn(f64) -> (f64, f64) {
    let tab = Tableau::gauss(3);
    let opts = SeedOptions::default();
    let base = Setting::paper(0.0, opts.height);
    let mut d = seed::first_solution(&base, &tab, &opts).unwrap();
    let aopts = arclength::Options::default();
    let mut setting = base;
    if pi3 > 0.0 {
        let prob = Problem {
            tab: &tab,
            setting,
            param: Param::Pi3,
        };
        d = arclength::move_to(&prob, d, 0.0, pi3, &aopts).unwrap();
        setting.pi3 = pi3;
    }
    let prob = Problem {
        tab: &tab,
        setting,
        param: Param::Height,
    };
    let d = arclength::move_to(&prob, d, opts.height, height, &aopts).unwrap();
    println!("reference: Omega {:.5}, length {:.4}", d.omega, d.length);
    let q = setting.with(Param::Height, height).coefficients().flow_rate;
    move |s: f64| {
        let u = d.eval(&tab, (s / d.length).min(1.0))[IW].exp();
        ((q / (PI * u)).sqrt(), u)
    }
}
