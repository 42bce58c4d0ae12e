//! Spectra of settled runs against the emission frequency and its sidebands
//! (docs/validation.md, Where stitch and the paper differ, and why).
//!
//! ```text
//! cargo run --release --example sidebands -- OUT.png [--last T] DIR[=LABEL]...
//! ```
//!
//! Each `DIR` is the output of `stitch run` (`contact.csv`, `summary.json`). Over the
//! last `T` time units of its record (default 1500) it takes the Hann-windowed
//! amplitude spectra of the contact point's `x` and `y`, the emission frequency
//! `omega_e = 2 pi * emissions / duration` of the whole run (`summary.json`), the
//! coil frequency `Omega` (the strongest `y` peak), the strongest `y` peak away
//! from it (outside `Omega +- 0.15`, below `1.9 Omega`) and the `y` amplitude at
//! `|Omega - omega_e|` (the largest bin within two bins). It prints one line per run
//! and draws one panel per run: both spectra on a log scale, with `omega_e`,
//! `Omega - omega_e` and `Omega + omega_e` marked.

use plotters::prelude::*;
use std::f64::consts::PI;
use std::path::Path;
use stitch::analysis::ContactRecord;
use stitch::analysis::spectrum::SpectrumAnalyzer;

/// What one run's spectrum shows.
struct Run {
    label: String,
    omega: Vec<f64>,
    ax: Vec<f64>,
    ay: Vec<f64>,
    omega_e: f64,
    coil: (f64, f64),
    second: (f64, f64),
    /// The y amplitude at `|Omega - omega_e|` (largest bin within two bins of it).
    lower: f64,
}

fn fail(msg: String) -> ! {
    eprintln!("error: {msg}");
    std::process::exit(2)
}

/// Parabolic refinement of the peak at bin `k` (its frequency).
fn refine(a: &[f64], k: usize, dw: f64) -> f64 {
    if k == 0 || k + 1 >= a.len() {
        return k as f64 * dw;
    }
    let (l, c, r) = (a[k - 1].ln(), a[k].ln(), a[k + 1].ln());
    let d = 0.5 * (l - r) / (l - 2.0 * c + r);
    (k as f64 + d) * dw
}

/// The strongest local maximum of `a` in `lo..hi` (rad per time unit), skipping
/// `skip` (a centre and half-width).
fn strongest(a: &[f64], dw: f64, lo: f64, hi: f64, skip: Option<(f64, f64)>) -> (f64, f64) {
    let mut best = (0.0, 0.0);
    for k in 1..a.len() - 1 {
        let w = k as f64 * dw;
        if w < lo || w > hi || skip.is_some_and(|(c, h)| (w - c).abs() < h) {
            continue;
        }
        if a[k] >= a[k - 1] && a[k] >= a[k + 1] && a[k] > best.1 {
            best = (refine(a, k, dw), a[k]);
        }
    }
    best
}

fn load(spec: &str, last: f64) -> Run {
    let (dir, label) = spec.split_once('=').unwrap_or((spec, spec));
    let dir = Path::new(dir);
    let rec = ContactRecord::read_csv(dir.join("contact.csv"))
        .unwrap_or_else(|e| fail(format!("{}: {e}", dir.display())));
    let summary: serde_json::Value = std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|s| serde_json::from_str(&s).ok())
        .unwrap_or_else(|| fail(format!("{}: no readable summary.json", dir.display())));
    let emissions = summary["stats"]["emissions"].as_f64().unwrap_or_else(|| {
        fail(format!(
            "{}: summary.json lacks stats.emissions",
            dir.display()
        ))
    });
    let n = rec.len();
    let duration = rec.t[n - 1] - rec.t[0];
    let dt = rec.uniform_dt().unwrap_or_else(|e| fail(e.to_string()));
    let m = ((last / dt).round() as usize).min(n);
    let mut fft = SpectrumAnalyzer::new(m);
    let sx = fft.transform(&rec.x[n - m..], dt);
    let sy = fft.transform(&rec.y[n - m..], dt);
    let dw = sx.d_omega;
    let coil = strongest(&sy.amplitudes, dw, 0.3, 6.0, None);
    let second = strongest(&sy.amplitudes, dw, 0.3, 1.9 * coil.0, Some((coil.0, 0.15)));
    let omega = (0..sx.amplitudes.len()).map(|k| k as f64 * dw).collect();
    let omega_e = 2.0 * PI * emissions / duration;
    let k = ((coil.0 - omega_e).abs() / dw).round() as usize;
    let lower = sy.amplitudes[k.saturating_sub(2)..(k + 3).min(sy.amplitudes.len())]
        .iter()
        .cloned()
        .fold(0.0, f64::max);
    Run {
        label: label.to_string(),
        omega,
        ax: sx.amplitudes,
        ay: sy.amplitudes,
        omega_e,
        coil,
        second,
        lower,
    }
}

fn draw(path: &Path, runs: &[Run]) -> Result<(), Box<dyn std::error::Error>> {
    stitch::plot::ensure_font();
    let h = 250u32;
    let root = BitMapBackend::new(path, (1000, h * runs.len() as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let wmax = runs
        .iter()
        .map(|r| 1.8 * r.coil.0)
        .fold(3.0, f64::max)
        .min(8.0);
    for (panel, r) in root.split_evenly((runs.len(), 1)).iter().zip(runs) {
        let top = r.ay.iter().chain(&r.ax).cloned().fold(1e-12, f64::max);
        let mut chart = ChartBuilder::on(panel)
            .margin(12)
            .caption(
                format!(
                    "{}: coil {:.3}, second y peak {:.3} ({:.2} of the coil's), \
                     omega_e {:.3}, |coil - omega_e| {:.3} ({:.3} of the coil's)",
                    r.label,
                    r.coil.0,
                    r.second.0,
                    r.second.1 / r.coil.1,
                    r.omega_e,
                    (r.coil.0 - r.omega_e).abs(),
                    r.lower / r.coil.1
                ),
                ("sans-serif", 15),
            )
            .x_label_area_size(32)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..wmax, (top * 1e-4..top * 2.0).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("angular frequency (rad per time unit)")
            .y_desc("amplitude")
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()?;
        for (w, color) in [
            (r.omega_e, BLACK),
            ((r.coil.0 - r.omega_e).abs(), MAGENTA),
            (r.coil.0 + r.omega_e, MAGENTA),
        ] {
            chart.draw_series(DashedLineSeries::new(
                [(w, top * 1e-4), (w, top * 2.0)],
                6,
                4,
                color.stroke_width(1),
            ))?;
        }
        for (a, color, name) in [(&r.ax, RED, "x"), (&r.ay, BLUE, "y")] {
            chart
                .draw_series(LineSeries::new(
                    r.omega
                        .iter()
                        .zip(a.iter())
                        .filter(|(w, _)| **w <= wmax)
                        .map(|(w, v)| (*w, v.max(top * 1e-4))),
                    color,
                ))?
                .label(name)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], color));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;
    }
    root.present()?;
    Ok(())
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 2 {
        fail("usage: sidebands OUT.png [--last T] DIR[=LABEL]...".into());
    }
    let out = args.remove(0);
    let mut last = 1500.0;
    if let Some(i) = args.iter().position(|a| a == "--last") {
        last = args
            .get(i + 1)
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| fail("--last needs a number".into()));
        args.drain(i..i + 2);
    }
    let runs: Vec<Run> = args.iter().map(|a| load(a, last)).collect();
    println!(
        "run,coil,coil_amp,second,second_amp,ratio,omega_e,abs_coil_minus_omega_e,\
         amp_there_ratio,coil_plus_omega_e"
    );
    for r in &runs {
        println!(
            "{},{:.4},{:.3e},{:.4},{:.3e},{:.3},{:.4},{:.4},{:.3},{:.4}",
            r.label,
            r.coil.0,
            r.coil.1,
            r.second.0,
            r.second.1,
            r.second.1 / r.coil.1,
            r.omega_e,
            (r.coil.0 - r.omega_e).abs(),
            r.lower / r.coil.1,
            r.coil.0 + r.omega_e
        );
    }
    draw(Path::new(&out), &runs).unwrap_or_else(|e| fail(format!("{out}: {e}")));
}
