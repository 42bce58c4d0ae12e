//! Eulerian acceleration a_z at a fixed depth below the nozzle, following material
//! vertices through emissions; spectrum peaks.
use stitch::sim::{Numerics, start};
use stitch::units::{Dimensionless, Groups};
fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let (le_factor, depth) = (args[0], args[1]);
    let top: f64 = std::env::var("TOP")
        .map(|v| v.parse().unwrap())
        .unwrap_or(1.0);
    let fluid = Dimensionless::from_groups(Groups {
        pi1: 610.0,
        pi2: 0.37,
        pi3: 0.0,
    })
    .unwrap();
    let mut num = Numerics::default();
    num.refine.l_far = 0.0;
    let le = 0.005 * le_factor;
    let mut sim = start::vertical(
        &fluid,
        0.86,
        0.0,
        &Default::default(),
        Some(le),
        top,
        num,
        Default::default(),
    )
    .unwrap();
    for _ in 0..5000 {
        sim.step().unwrap();
    }
    let n = 8192;
    let mut acc = Vec::new();
    let mut prev: Vec<(f64, f64)> = sim
        .thread
        .lag
        .iter()
        .zip(&sim.thread.vel)
        .map(|(l, u)| (*l, u.z()))
        .collect();
    let z0 = sim.nozzle.exit.z() - depth;
    for _ in 0..n {
        sim.step().unwrap();
        let th = &sim.thread;
        // accelerations of vertices that existed before (matched by Lagrangian coordinate)
        let mut az: Vec<(f64, f64)> = Vec::new();
        for i in 2..th.n_vertices() {
            if let Some(&(_, uz)) = prev.iter().find(|(l, _)| *l == th.lag[i]) {
                az.push((th.pos[i].z(), (th.vel[i].z() - uz) / 0.1));
            }
        }
        let mut val = f64::NAN;
        for w in az.windows(2) {
            let ((za, aa), (zb, ab)) = (w[0], w[1]);
            if za >= z0 && zb < z0 {
                val = aa + (ab - aa) * (za - z0) / (za - zb);
                break;
            }
        }
        acc.push(val);
        prev = th
            .lag
            .iter()
            .zip(&th.vel)
            .map(|(l, u)| (*l, u.z()))
            .collect();
    }
    let mean = acc.iter().filter(|a| a.is_finite()).sum::<f64>() / n as f64;
    let acc: Vec<f64> = acc
        .iter()
        .map(|a| if a.is_finite() { *a } else { mean })
        .collect();
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut inp: Vec<f64> = acc
        .iter()
        .enumerate()
        .map(|(i, a)| {
            (a - mean) * (0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos())
        })
        .collect();
    let mut out = fft.make_output_vec();
    fft.process(&mut inp, &mut out).unwrap();
    let amp: Vec<f64> = out.iter().map(|c| c.norm()).collect();
    let df = 2.0 * std::f64::consts::PI / (n as f64 * 0.1);
    let mut sorted = amp.clone();
    sorted.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let median = sorted[sorted.len() / 2];
    let mut idxs: Vec<usize> = (1..amp.len() - 1)
        .filter(|&k| amp[k] > amp[k - 1] && amp[k] > amp[k + 1])
        .collect();
    idxs.sort_by(|a, b| amp[*b].partial_cmp(&amp[*a]).unwrap());
    let wem = 2.0 * std::f64::consts::PI * sim.nozzle.emissions as f64 / sim.time;
    println!("emission omega {:.4}  mean a_z {:.3e}", wem, mean);
    for &k in idxs.iter().take(5) {
        println!(
            "omega={:.4} amp/median={:.1} amp={:.2e}",
            k as f64 * df,
            amp[k] / median,
            amp[k] / n as f64
        );
    }
}
