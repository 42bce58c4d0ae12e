//! Convergence of the drawn thread (`stitch::experiments::drawn`) towards the exact
//! profile `U(z) = U0 (1 + z/L)^2`, in the time step and in the emission length
//! (vertex count), with the observed orders between successive rows.
//!
//! `cargo run --release --example drawn_convergence [-- --quick]`
//!
//! The error is measured where the velocities are solved: at the positions of the
//! start of each step (the solve has no inertia, so its velocities belong to those
//! positions). Columns: largest relative error over the last transit, its time
//! mean, the steady part of the error (the largest time-mean signed error at nine
//! fixed depths), the RMS of the final profile, the depth `z / H` of the final
//! largest error, and the observed orders of the first three columns against the
//! row above.
use stitch::experiments::drawn::{DrawnConfig, DrawnResult, run};

fn row(label: &str, r: &DrawnResult, prev: Option<(&DrawnResult, f64)>) {
    let at =
        r.z.iter()
            .zip(r.u_sim.iter().zip(&r.u_exact))
            .map(|(z, (s, e))| (z, (s - e).abs() / e))
            .fold((0.0, 0.0), |m, (z, e)| if e > m.1 { (*z, e) } else { m });
    let orders = match prev {
        Some((p, refine)) => {
            let o = |a: f64, b: f64| (a / b).ln() / refine.ln();
            format!(
                "{:>6.2} {:>6.2} {:>6.2}",
                o(p.max_rel_error, r.max_rel_error),
                o(p.mean_max_rel_error, r.mean_max_rel_error),
                o(p.mean_profile_error, r.mean_profile_error)
            )
        }
        None => format!("{:>6} {:>6} {:>6}", "-", "-", "-"),
    };
    println!(
        "{label:>22} {:>5} {:>9.3e} {:>9.3e} {:>10.3e} {:>10.3e} {:>10.3e} {:>10.3e} {:>6.3}  {orders}",
        r.vertices,
        r.emission_length,
        r.h,
        r.max_rel_error,
        r.mean_max_rel_error,
        r.mean_profile_error,
        r.rms_rel_error,
        at.0 / r.height,
    );
}

fn header(title: &str) {
    println!("\n{title}");
    println!(
        "{:>22} {:>5} {:>9} {:>9} {:>10} {:>10} {:>10} {:>10} {:>6}  {:>6} {:>6} {:>6}",
        "case",
        "N",
        "l_e",
        "h",
        "max",
        "mean max",
        "steady",
        "final rms",
        "z/H",
        "o.max",
        "o.mean",
        "o.stdy"
    );
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let counts: &[usize] = if quick {
        &[25, 50, 100]
    } else {
        &[25, 50, 100, 200, 400]
    };
    let ratios: &[f64] = if quick {
        &[0.2, 0.1, 0.05]
    } else {
        &[0.4, 0.2, 0.1, 0.05, 0.025]
    };
    let cfg = |vertices: usize, ratio: f64| DrawnConfig {
        vertices,
        h_over_emission_period: ratio,
        ..Default::default()
    };
    header("emission length (vertex count), h = 0.05 emission periods (h ~ l_e)");
    let mut prev: Option<DrawnResult> = None;
    for &n in counts {
        let r = run(&cfg(n, 0.05)).expect("drawn thread");
        let refine = prev
            .as_ref()
            .map(|p| (p, p.emission_length / r.emission_length));
        row(&format!("target N = {n}"), &r, refine);
        prev = Some(r);
    }
    let n_fixed = 100;
    header(&format!("time step, target N = {n_fixed} (l_e fixed)"));
    let mut prev: Option<DrawnResult> = None;
    for &ratio in ratios {
        let r = run(&cfg(n_fixed, ratio)).expect("drawn thread");
        let refine = prev.as_ref().map(|p| (p, p.h / r.h));
        row(&format!("h = {ratio} periods"), &r, refine);
        prev = Some(r);
    }
    let ratio_fine = 0.05 * counts[0] as f64 / *counts.last().unwrap() as f64;
    header(&format!(
        "emission length at a fixed h (that of the finest row above: {ratio_fine} periods at N = {})",
        counts[0]
    ));
    let mut prev: Option<DrawnResult> = None;
    for &n in counts {
        let ratio = ratio_fine * n as f64 / counts[0] as f64;
        let r = run(&cfg(n, ratio)).expect("drawn thread");
        let refine = prev
            .as_ref()
            .map(|p| (p, p.emission_length / r.emission_length));
        row(&format!("target N = {n}"), &r, refine);
        prev = Some(r);
    }
}
