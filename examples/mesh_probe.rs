//! Diagnostic: how the adaptive mesh behaves in a run (docs/model.md, §9 Adaptive
//! refinement). Every `DT` time units: the vertex count, the merges and splits
//! since the last line, the range of the contact point's distance from the axis,
//! the free vertices within 0.02 of the belt and the landed ones; at the end, the
//! histogram of `l / l_nominal` over the free edges in the second half of the run
//! (merging sets in below `numerics.merge_fraction`, default 0.25).
//!
//! `cargo run --release --example mesh_probe -- H V PI3 T [DT] [extra numerics toml]`
//!
//! e.g. `-- 0.86 0 1.84 1500 100` (the vertical start with surface tension), or
//! `-- 0.86 0 1.84 1500 100 'merge_fraction = 0.0'` (no coarsening).
use stitch::scenario::Scenario;
use stitch::thread::Geometry;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 4 {
        eprintln!("usage: mesh_probe H V PI3 T [DT] [extra numerics toml]");
        std::process::exit(2);
    }
    let a: Vec<f64> = args
        .iter()
        .take(5)
        .map(|s| s.parse().expect("H V PI3 T [DT] are numbers"))
        .collect();
    let (h, v, pi3, t) = (a[0], a[1], a[2], a[3]);
    let dt = a.get(4).copied().unwrap_or(50.0);
    let extra = args.get(5).cloned().unwrap_or_default();
    let sc = Scenario::from_toml(
        &format!(
            "[fluid]\npi3 = {pi3}\n[setup]\nheight = {h}\nbelt_speed = {v}\nduration = {t}\n[numerics]\n{extra}\n[output]\nsnapshot_every = 0.0\n"
        ),
        "probe",
    )
    .unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    });
    let mut sim = sc.build().unwrap();
    let (mut merges, mut splits, mut rmin, mut rmax) = (0, 0, f64::INFINITY, 0.0f64);
    let (mut hist, mut worst, mut nsum, mut samples) = ([0usize; 12], f64::INFINITY, 0usize, 0);
    let mut next = dt;
    while sim.time < t - 1e-9 {
        let r = match sim.step() {
            Ok(r) => r,
            Err(e) => {
                println!("FAILED {}", stitch::error::chain(&e));
                return;
            }
        };
        merges += r.merges;
        splits += r.splits;
        if let Some(c) = sim.contact() {
            let rr = (c.point.x().powi(2) + c.point.y().powi(2)).sqrt();
            rmin = rmin.min(rr);
            rmax = rmax.max(rr);
        }
        let th = &sim.thread;
        if sim.time > 0.5 * t {
            let g = Geometry::new(th);
            samples += 1;
            nsum += th.n_vertices();
            for j in 2..th.n_edges() {
                if th.landed[j] && th.landed[j + 1] {
                    continue;
                }
                let z = 0.5 * (th.pos[j].z() + th.pos[j + 1].z());
                let q = g.len[j] / sim.numerics.refine.nominal(z);
                worst = worst.min(q);
                hist[((q * 10.0) as usize).min(11)] += 1;
            }
        }
        if sim.time >= next - 1e-9 {
            let low = (0..th.n_vertices())
                .filter(|&i| !th.landed[i] && th.pos[i].z() < 0.02)
                .count();
            let landed = th.landed.iter().filter(|&&l| l).count();
            println!(
                "t={:7.1} N={:4} merges={merges:4} splits={splits:5} r=[{rmin:.4}, {rmax:.4}] free below 0.02: {low} landed {landed}",
                sim.time,
                th.n_vertices()
            );
            next += dt;
            (merges, splits, rmin, rmax) = (0, 0, f64::INFINITY, 0.0);
        }
    }
    println!(
        "second half: mean N {:.1}, min l/l_nominal {worst:.3e}; histogram of l/l_nominal:",
        nsum as f64 / samples.max(1) as f64
    );
    for (b, c) in hist.iter().enumerate() {
        let top = if b == 11 {
            "inf".into()
        } else {
            format!("{:.1}", (b + 1) as f64 / 10.0)
        };
        println!("  {:.1}-{top}: {c}", b as f64 / 10.0);
    }
}
