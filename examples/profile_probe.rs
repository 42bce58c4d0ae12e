//! Diagnostic: the radius profile of a draining or pinching thread (docs/model.md,
//! §10 Start and ramps). From `T0` to `T1`, every `DT` time units, one line of
//! `1000 a` (the radius of the edge crossing the height) at 17 heights between the
//! belt and the nozzle; `-` where no edge crosses.
//!
//! `cargo run --release --example profile_probe -- H PI3 T0 T1 DT [extra toml]`
//!
//! e.g. `-- 0.86 1.84 0 200 10` (the vertical start with surface tension through
//! its pinch-off); `[extra toml]` is appended to the scenario (whole sections,
//! e.g. `'[numerics]\nh = 0.05'`).
use stitch::scenario::Scenario;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let a: Vec<f64> = args.iter().take(5).map(|s| s.parse().unwrap()).collect();
    let (h, pi3, t0, t1, dt) = (a[0], a[1], a[2], a[3], a[4]);
    let extra = args.get(5).cloned().unwrap_or_default();
    let sc = Scenario::from_toml(
        &format!("[fluid]\npi3 = {pi3}\n[setup]\nheight = {h}\nduration = {t1}\n{extra}\n[output]\nsnapshot_every = 0.0\n"),
        "probe",
    )
    .unwrap();
    let mut sim = sc.build().unwrap();
    let zs: Vec<f64> = (1..=17).map(|k| h * k as f64 / 18.0).collect();
    print!("t      ");
    for z in &zs {
        print!(" {:6.3}", z);
    }
    println!("   (1000 a at z)");
    let mut next = t0;
    while sim.time < t1 - 1e-9 {
        sim.step().unwrap();
        if sim.time >= next - 1e-9 {
            let th = &sim.thread;
            print!("{:7.1}", sim.time);
            for &z in &zs {
                let j = (2..th.n_edges()).find(|&j| th.pos[j].z() >= z && th.pos[j + 1].z() < z);
                match j {
                    Some(j) => {
                        let l = (th.pos[j + 1] - th.pos[j]).norm();
                        print!(
                            " {:6.2}",
                            1000.0 * (th.vol[j] / l / std::f64::consts::PI).sqrt()
                        );
                    }
                    None => print!("      -"),
                }
            }
            println!();
            next += dt;
        }
    }
}
