//! Diagnostic: where along a dragged thread (H^ = 1, V^ = 0.15) the motion at the
//! emission frequency is largest. Records the x of the centre-line where it crosses
//! fixed heights, then the amplitude at the (counted) emission frequency per height.
//! `cargo run --release --example ripple_probe -- [extra numerics toml]`
use stitch::analysis::spectrum::amplitude_near;
use stitch::scenario::Scenario;
use stitch::sim::contact;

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
        t.push(sim.time);
        for (k, &z) in levels.iter().enumerate() {
            // Where the centre-line first comes down to z: the contact point's rule.
            let x = contact::locate(&sim.thread, z).map_or(f64::NAN, |c| c.point.x());
            xs[k].push(x);
        }
    }
    let w_e = 2.0 * std::f64::consts::PI * (sim.nozzle.emissions - e0) as f64 / (sim.time - t0);
    println!("emission frequency {w_e:.4}");
    for (k, &z) in levels.iter().enumerate() {
        let x = &xs[k];
        let m = x.iter().sum::<f64>() / x.len() as f64;
        let a = amplitude_near(&t, x, w_e);
        println!("z = {z:.2}: mean x {m:.4}, amplitude at the emission frequency {a:.3e}");
    }
    // The edges just above the belt: volume and length, lowest free edge first.
    let th = &sim.thread;
    let first_landed = stitch::bc::Nozzle::free(th.n_vertices())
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
