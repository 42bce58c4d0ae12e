use stitch::experiments::drawn::{DrawnConfig, run};
fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let (tr, hr) = (args[0], args[1]);
    for n in [25usize, 50, 100, 200, 400] {
        let r = run(&DrawnConfig {
            vertices: n,
            transits: tr,
            h_over_emission_period: hr,
            ..Default::default()
        })
        .unwrap();
        // error profile summary: sign of error at a few depths
        let k = r.z.len();
        let pick: Vec<String> = [0, k / 4, k / 2, 3 * k / 4, k - 1]
            .iter()
            .map(|&i| format!("{:.2}:{:+.4}", r.z[i], r.u_sim[i] / r.u_exact[i] - 1.0))
            .collect();
        println!(
            "N={} max={:.4e} mean={:.4e} rms={:.4e} {:?}",
            r.vertices, r.max_rel_error, r.mean_max_rel_error, r.rms_rel_error, pick
        );
    }
}
