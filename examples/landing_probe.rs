//! Diagnostic: which of the lowest free vertices carries the largest acceleration
//! (by rank from the belt), and whether a capture preceded the step.
//! `cargo run --release --example landing_probe -- [roll_back|roll_back_greedy|project] [extra numerics toml]`
use stitch::scenario::Scenario;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let landing = args.first().cloned().unwrap_or("roll_back".into());
    let extra = args.get(1).cloned().unwrap_or_default();
    let sc = Scenario::from_toml(
        &format!(
            "[setup]\nheight = 0.86\nduration = 1.0\n[numerics]\nlanding = \"{landing}\"\n{extra}\n[output]\nsnapshot_every = 0.0\n"
        ),
        "probe",
    )
    .unwrap();
    let mut sim = sc.build().unwrap();
    let h = sim.numerics.h;
    for _ in 0..7000 {
        sim.step().unwrap();
    }
    let mut by_rank = vec![Vec::new(); 5];
    let mut after_cap = Vec::new();
    let mut not_after = Vec::new();
    let mut prev_cap = 0;
    for _ in 0..1000 {
        let th = &sim.thread;
        let low: Vec<(usize, u64, f64, stitch::math::Vec3)> =
            stitch::bc::Nozzle::free(th.n_vertices())
                .rev()
                .filter(|&i| !th.landed[i])
                .take(5)
                .enumerate()
                .map(|(r, i)| (r, th.id[i], th.pos[i].z(), th.vel[i]))
                .collect();
        let rep = sim.step().unwrap();
        let th = &sim.thread;
        let mut best = (0.0, 0, 0.0, 0.0, 0.0);
        for (r, id, z, u0) in low {
            if let Some(i) = th.index_of(id)
                && !th.landed[i]
            {
                let a = (th.vel[i] - u0).norm() / h;
                by_rank[r].push(a);
                if a > best.0 {
                    best = (a, r, z, u0.norm(), th.vel[i].norm());
                }
            }
        }
        if prev_cap > 0 {
            after_cap.push(best.0);
        } else {
            not_after.push(best.0);
        }
        if best.0 > 0.06 {
            println!(
                "t={:.1} acc={:.3} rank={} z0={:.4} |u0|={:.4} |u1|={:.4} cap={} prevcap={} rb={} sub={} spl={} em={}",
                rep.time,
                best.0,
                best.1,
                best.2,
                best.3,
                best.4,
                rep.captures,
                prev_cap,
                rep.rollbacks,
                rep.substeps,
                rep.splits,
                rep.emissions
            );
        }
        prev_cap = rep.captures;
    }
    let stat = |v: &mut Vec<f64>| {
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let n = v.len();
        if n == 0 {
            return "-".to_string();
        }
        format!(
            "n={} med {:.3e} p90 {:.3e} max {:.3e}",
            n,
            v[n / 2],
            v[n * 9 / 10],
            v[n - 1]
        )
    };
    for (r, v) in by_rank.iter_mut().enumerate() {
        println!("rank {r}: {}", stat(v));
    }
    println!("after capture: {}", stat(&mut after_cap));
    println!("no capture before: {}", stat(&mut not_after));
}
