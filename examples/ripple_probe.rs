//! Diagnostic: where along a dragged thread (H^ = 1, V^ = 0.15) the motion at the
//! emission frequency is largest. Records the x of the centre-line where it crosses
//! fixed heights, then the amplitude at the (counted) emission frequency per height.
//! `cargo run --release --example ripple_probe -- [extra numerics toml]`
use stitch::scenario::Scenario;

fn main() {
    let extra = std::env::args()
        .nth(1)
        .unwrap_or_default()
        .replace(';', "\n");
    let sc = Scenario::from_toml(
        &format!(
            "[setup]\nheight = 1.0\nbelt_speed = 0.15\nduration = 1.0\n[numerics]\njitter = 1e-6\n{extra}\n[output]\nsnapshot_every = 0.0\n"
        ),
        "probe",
    )
    .unwrap();
    let mut sim = sc.build().unwrap();
    let h = sim.numerics.h;
    for _ in 0..(1500.0 / h) as usize {
        sim.step().unwrap();
    }
    let levels = [
        0.99, 0.98, 0.95, 0.9, 0.8, 0.6, 0.4, 0.2, 0.1, 0.05, 0.02, 0.01,
    ];
    let mut xs: Vec<Vec<f64>> = vec![Vec::new(); levels.len()];
    let mut t = Vec::new();
    let e0 = sim.nozzle.emissions;
    let t0 = sim.time;
    for _ in 0..(600.0 / h) as usize {
        sim.step().unwrap();
        let th = &sim.thread;
        t.push(sim.time);
        for (k, &z) in levels.iter().enumerate() {
            let mut x = f64::NAN;
            for j in 0..th.n_edges() {
                let (a, b) = (th.pos[j], th.pos[j + 1]);
                if a.z() > z && b.z() <= z {
                    x = a.x() + (b.x() - a.x()) * (a.z() - z) / (a.z() - b.z());
                    break;
                }
            }
            xs[k].push(x);
        }
    }
    let w_e = 2.0 * std::f64::consts::PI * (sim.nozzle.emissions - e0) as f64 / (sim.time - t0);
    println!("emission frequency {w_e:.4}");
    for (k, &z) in levels.iter().enumerate() {
        let x = &xs[k];
        let n = x.len() as f64;
        let m = x.iter().sum::<f64>() / n;
        let amp = |w: f64| {
            let (mut c, mut s) = (0.0, 0.0);
            for (ti, xi) in t.iter().zip(x) {
                c += (xi - m) * (w * ti).cos();
                s += (xi - m) * (w * ti).sin();
            }
            2.0 * (c * c + s * s).sqrt() / n
        };
        let a = (0..=30)
            .map(|i| amp(w_e - 0.03 + 0.002 * i as f64))
            .fold(0.0, f64::max);
        println!("z = {z:.2}: mean x {m:.4}, amplitude at the emission frequency {a:.3e}");
    }
    // The edges just above the belt: volume and length, lowest free edge first.
    let th = &sim.thread;
    let first_landed = (2..th.n_vertices())
        .find(|&i| th.landed[i])
        .unwrap_or(th.n_vertices());
    println!("edges above the belt (lowest first): z, length, volume / mean");
    let js: Vec<usize> = (first_landed.saturating_sub(40).max(1)..first_landed)
        .rev()
        .collect();
    let mean = js.iter().map(|&i| th.vol[i - 1]).sum::<f64>() / js.len() as f64;
    for &i in &js {
        let j = i - 1;
        let l = (th.pos[j + 1] - th.pos[j]).norm();
        println!("  {:.4} {:.5} {:.3}", th.pos[j].z(), l, th.vol[j] / mean);
    }
}
