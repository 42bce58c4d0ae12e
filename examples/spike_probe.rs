//! Diagnostic: landing acceleration spikes (median and max of the lowest free
//! vertices' acceleration over 1000 steps of steady coiling at H^ = 0.86 after 700
//! time units), for extra `[numerics]` lines given as arguments, one config each.
//! `cargo run --release --example spike_probe -- 'landing = "project"' 'scheme = "bdf2"'`
use stitch::scenario::Scenario;

fn main() {
    for extra in std::env::args().skip(1) {
        let sc = Scenario::from_toml(
            &format!(
                "[setup]\nheight = 0.86\nduration = 1.0\n[numerics]\n{}\n[output]\nsnapshot_every = 0.0\n",
                extra.replace(';', "\n")
            ),
            "probe",
        )
        .unwrap();
        let mut sim = sc.build().unwrap();
        let h = sim.numerics.h;
        let warm = (700.0 / h).round() as usize;
        for _ in 0..warm {
            sim.step().unwrap();
        }
        let steps = (100.0 / h).round() as usize;
        let mut a: Vec<f64> = (0..steps)
            .map(|_| sim.step().unwrap().max_low_acceleration)
            .collect();
        a.sort_by(|p, q| p.partial_cmp(q).unwrap());
        let (med, max) = (a[steps / 2], a[steps - 1]);
        println!(
            "{:60} median {med:.3e} p99 {:.3e} max {max:.3e} peak {:.3e}",
            extra,
            a[steps * 99 / 100],
            max - med
        );
    }
}
