//! Growth or decay of a transverse perturbation of a planar state (docs/validation.md,
//! Where stitch and the paper differ, and why).
//!
//! ```text
//! cargo run --release --example transverse_decay -- OUT.png WINDOW DIR[=LABEL]...
//! ```
//!
//! Each `DIR` is the output of `stitch run` (`contact.csv`) started right after a
//! kick. The standard deviation of the contact point's transverse coordinate `y` is
//! taken over consecutive windows of `WINDOW` time units. The rate `sigma` of
//! `std_y ~ exp(sigma t)` is the least-squares slope of `ln std_y` over the windows
//! after the first two, while `std_y` stays above 1e-13 (round-off). The example
//! prints one CSV line per run and plots `log10 std_y` against the time since the
//! kick.

use plotters::style::{BLACK, BLUE, GREEN, MAGENTA, RED, RGBColor};
use std::path::Path;
use stitch::analysis::ContactRecord;
use stitch::plot::lines::{Series, xy_plot};

fn fail(msg: String) -> ! {
    eprintln!("error: {msg}");
    std::process::exit(2)
}

/// Window centres (time since the record's start) and `std_y` of each window.
fn windows(rec: &ContactRecord, w: f64) -> (Vec<f64>, Vec<f64>) {
    let t0 = rec.t[0];
    let (mut tc, mut sd) = (vec![], vec![]);
    let mut k = 0;
    while t0 + (k + 1) as f64 * w <= rec.t[rec.len() - 1] + 1e-9 {
        let (a, b) = (t0 + k as f64 * w, t0 + (k + 1) as f64 * w);
        let ys: Vec<f64> = rec
            .t
            .iter()
            .zip(&rec.y)
            .filter(|(t, _)| **t >= a && **t < b)
            .map(|(_, y)| *y)
            .collect();
        let n = ys.len() as f64;
        let mean = ys.iter().sum::<f64>() / n;
        let var = ys.iter().map(|y| (y - mean).powi(2)).sum::<f64>() / n;
        tc.push((k as f64 + 0.5) * w);
        sd.push(var.sqrt());
        k += 1;
    }
    (tc, sd)
}

/// Least-squares slope of `ln s` against `t`.
fn rate(t: &[f64], s: &[f64]) -> f64 {
    let pts: Vec<(f64, f64)> = t
        .iter()
        .zip(s)
        .skip(2)
        .take_while(|(_, s)| **s > 1e-13)
        .map(|(t, s)| (*t, s.ln()))
        .collect();
    let n = pts.len() as f64;
    let (mt, ml) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let num: f64 = pts.iter().map(|(t, l)| (t - mt) * (l - ml)).sum();
    let den: f64 = pts.iter().map(|(t, _)| (t - mt).powi(2)).sum();
    num / den
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 3 {
        fail("usage: transverse_decay OUT.png WINDOW DIR[=LABEL]...".into());
    }
    let w: f64 = args[1]
        .parse()
        .unwrap_or_else(|_| fail(format!("WINDOW: not a number: {}", args[1])));
    let colors: [RGBColor; 6] = [RED, BLUE, GREEN, MAGENTA, BLACK, RGBColor(200, 120, 0)];
    let mut data = vec![];
    println!("run,std_y_first_window,std_y_last_window,rate_per_time_unit,std_x");
    for spec in &args[2..] {
        let (dir, label) = spec.split_once('=').unwrap_or((spec, spec));
        let rec = ContactRecord::read_csv(Path::new(dir).join("contact.csv"))
            .unwrap_or_else(|e| fail(format!("{dir}: {e}")));
        let (t, s) = windows(&rec, w);
        let sigma = rate(&t, &s);
        let n = rec.len() as f64;
        let mx = rec.x.iter().sum::<f64>() / n;
        let sx = (rec.x.iter().map(|x| (x - mx).powi(2)).sum::<f64>() / n).sqrt();
        println!(
            "{label},{:.3e},{:.3e},{sigma:.4},{sx:.4}",
            s[0],
            s[s.len() - 1]
        );
        let l: Vec<f64> = s.iter().map(|v| v.max(1e-300).log10()).collect();
        data.push((format!("{label} (rate {sigma:.3})"), t, l));
    }
    let series: Vec<Series> = data
        .iter()
        .zip(colors.iter().cycle())
        .map(|((label, t, l), c)| Series {
            label,
            x: t,
            y: l,
            color: *c,
            points: false,
        })
        .collect();
    xy_plot(
        Path::new(&args[0]),
        "Transverse perturbation of the planar folding (H\u{302} = 1.8, V\u{302} = 0.12)",
        "time since the kick",
        "log10 of std(y) over a window",
        &series,
    )
    .unwrap_or_else(|e| fail(e.to_string()));
}
