//! `stitch continuation`: the steady-coiling curve `Omega^_c(H^)` through its folds,
//! from the rotating-frame steady equations (an independent reference for the DVT).

use super::progress::Bar;
use clap::Args;
use plotters::style::{BLACK, RED, RGBColor};
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;
use stitch::continuation::arclength::{Options, Point};
use stitch::continuation::{BendingRate, ContactCondition, Law, Setting};
use stitch::experiments::steady::curve::{
    self, CSV_HEADER, CurveConfig, Event, csv_row, forward_flags,
};
use stitch::experiments::steady::seed::SeedOptions;
use stitch::io::{Provenance, ensure_dir, write_json};
use stitch::plot::steady::{Curve, Panel, Style, panels, runs};

/// Follow the steady coils from H^ = A to B (all branches, folds located).
#[derive(Debug, Args, Serialize)]
pub struct ContinuationArgs {
    /// Pi3 (surface tension group).
    #[arg(long)]
    pub pi3: f64,
    /// First height.
    #[arg(long)]
    pub from: f64,
    /// Last height.
    #[arg(long)]
    pub to: f64,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Pi1 (default: Morris 2008, 610).
    #[arg(long, default_value_t = 610.0)]
    pub pi1: f64,
    /// Pi2 (default: Morris 2008, 0.37).
    #[arg(long, default_value_t = 0.37)]
    pub pi2: f64,
    /// Mesh intervals to start with (refined when a point's mesh check fails).
    #[arg(long, default_value_t = 60)]
    pub intervals: usize,
    /// Largest continuation step.
    #[arg(long, default_value_t = 0.05)]
    pub max_step: f64,
    /// Relative change of (H^, Omega^, R^) on the mesh refined twice above which the
    /// mesh is refined (0: no check).
    #[arg(long, default_value_t = 1e-6)]
    pub mesh_tol: f64,
    /// Height of the DVT run that seeds the first solution.
    #[arg(long, default_value_t = 0.86)]
    pub seed_height: f64,
    /// Duration of that DVT run.
    #[arg(long, default_value_t = 400.0)]
    pub seed_duration: f64,
    /// Bending rate: `dvt` (the DVT's, d omega/ds) or `material`.
    #[arg(long, value_enum, default_value_t = RateArg::Dvt)]
    pub bending_rate: RateArg,
    /// Moment condition at the contact point: `clamped` (the laid fluid at rest, as
    /// the DVT belt) or `moment-free`.
    #[arg(long, value_enum, default_value_t = ContactArg::Clamped)]
    pub contact: ContactArg,
    /// Twisting modulus as a fraction of the physical 2 mu I.
    #[arg(long, default_value_t = 1.0)]
    pub twist_factor: f64,
    /// Hide the progress report.
    #[arg(long)]
    pub quiet: bool,
}

/// `--bending-rate`.
#[derive(Clone, Copy, Debug, clap::ValueEnum, Serialize)]
pub enum RateArg {
    Dvt,
    Material,
}

/// `--contact`.
#[derive(Clone, Copy, Debug, clap::ValueEnum, Serialize)]
pub enum ContactArg {
    Clamped,
    MomentFree,
}

impl ContinuationArgs {
    /// The library's configuration.
    pub fn config(&self) -> CurveConfig {
        let law = Law {
            twist_factor: self.twist_factor,
            bending_rate: match self.bending_rate {
                RateArg::Dvt => BendingRate::Dvt,
                RateArg::Material => BendingRate::Material,
            },
            contact: match self.contact {
                ContactArg::Clamped => ContactCondition::Clamped,
                ContactArg::MomentFree => ContactCondition::MomentFree,
            },
            ..Law::default()
        };
        CurveConfig {
            setting: Setting {
                pi1: self.pi1,
                pi2: self.pi2,
                pi3: self.pi3,
                height: self.from,
                law,
            },
            from: self.from,
            to: self.to,
            seed: SeedOptions {
                height: self.seed_height,
                duration: self.seed_duration,
                intervals: self.intervals,
                ..SeedOptions::default()
            },
            stages: 3,
            options: Options {
                max_step: self.max_step,
                step: 0.02f64.min(self.max_step),
                mesh_tol: self.mesh_tol,
                ..Options::default()
            },
        }
    }
}

#[derive(Serialize)]
struct Fold {
    h: f64,
    omega: f64,
    radius: f64,
    branch: usize,
}

#[derive(Serialize)]
struct Summary<'a> {
    #[serde(flatten)]
    provenance: Provenance<'a, CurveConfig>,
    arguments: &'a ContinuationArgs,
    points: usize,
    folds: Vec<Fold>,
    max_mesh_change: f64,
    wall_seconds: f64,
    failure: Option<String>,
}

/// The curve figure: stable parts thick, unstable parts thin, folds ringed, over
/// the `extra` curves; with `diff` non-empty, a second panel of relative differences
/// (in %) against `H^`.
pub fn draw(
    path: &std::path::Path,
    title: &str,
    pts: &[Point],
    extra: &[Curve],
    diff: &[Curve],
) -> anyhow::Result<()> {
    let flags = forward_flags(pts);
    let h: Vec<f64> = pts.iter().map(|p| p.lambda).collect();
    let w: Vec<f64> = pts.iter().map(|p| p.coil.omega).collect();
    let parts = runs(&h, &w, &flags);
    let folds: (Vec<f64>, Vec<f64>) = pts
        .iter()
        .filter(|p| p.fold)
        .map(|p| (p.lambda, p.coil.omega))
        .unzip();
    let mut curves: Vec<Curve> = extra
        .iter()
        .map(|c| Curve {
            label: c.label,
            x: c.x,
            y: c.y,
            color: c.color,
            style: c.style,
        })
        .collect();
    let (mut s_lab, mut u_lab) = (true, true);
    for (x, y, st) in &parts {
        let label = if *st && s_lab {
            s_lab = false;
            "continuation, H\u{302} increasing along the branch"
        } else if !*st && u_lab {
            u_lab = false;
            "continuation, H\u{302} decreasing (unstable)"
        } else {
            ""
        };
        curves.push(Curve {
            label,
            x,
            y,
            color: if *st { BLACK } else { RGBColor(120, 120, 120) },
            style: if *st { Style::Line } else { Style::Thin },
        });
    }
    curves.push(Curve {
        label: "folds",
        x: &folds.0,
        y: &folds.1,
        color: RED,
        style: Style::Rings,
    });
    let mut all = vec![Panel {
        xlabel: "H\u{302}",
        ylabel: "\u{3A9}\u{302}",
        curves: &curves,
    }];
    if !diff.is_empty() {
        all.push(Panel {
            xlabel: "H\u{302}",
            ylabel: "DVT / continuation \u{2212} 1 (%)",
            curves: diff,
        });
    }
    panels(path, title, &all)?;
    Ok(())
}

pub fn run(a: &ContinuationArgs) -> anyhow::Result<()> {
    let cfg = a.config();
    cfg.validate()?;
    ensure_dir(&a.out)?;
    let csv_path = a.out.join("continuation.csv");
    let mut csv = std::io::BufWriter::new(
        std::fs::File::create(&csv_path).map_err(|e| stitch::StitchError::io(&csv_path, e))?,
    );
    writeln!(csv, "{CSV_HEADER}")?;
    let bar = Bar::new("{spinner} {msg}", a.quiet);
    let t0 = std::time::Instant::now();
    let mut write_err: Option<std::io::Error> = None;
    let mut last_forward = true;
    let result = curve::compute(&cfg, &mut |ev| match ev {
        Event::Seeding => bar.0.set_message(format!(
            "DVT seed run at H^ = {}, {} time units",
            a.seed_height, a.seed_duration
        )),
        Event::Seeded { omega } => bar.println(&format!(
            "seed: steady coil at H^ = {}, Pi3 = 0: Omega^ = {omega:.6}",
            a.seed_height
        )),
        Event::Approaching => bar.0.set_message(format!("continuing to H^ = {}", a.from)),
        Event::Point(p) => {
            if !p.fold {
                last_forward = p.dlambda_ds > 0.0;
            }
            let r = writeln!(csv, "{}", csv_row(p, last_forward)).and_then(|_| csv.flush());
            if let Err(e) = r {
                write_err.get_or_insert(e);
            }
            if p.fold {
                bar.println(&format!(
                    "fold at H^ = {:.6}: Omega^ = {:.6}, R^ = {:.6}",
                    p.lambda, p.coil.omega, p.coil.radius
                ));
            }
            bar.0.set_message(format!(
                "H^ = {:.4}  Omega^ = {:.4}  branch {}  mesh {} (change {:.1e})",
                p.lambda, p.coil.omega, p.branch, p.intervals, p.mesh_change
            ));
            bar.0.tick();
        }
    });
    bar.0.finish_and_clear();
    if let Some(e) = write_err {
        return Err(stitch::StitchError::io(&csv_path, e).into());
    }
    let res = result?;
    let pts = &res.branch.points;
    let failure = res.branch.failure.as_ref().map(|e| e.to_string());
    let folds: Vec<Fold> = res
        .folds()
        .iter()
        .map(|p| Fold {
            h: p.lambda,
            omega: p.coil.omega,
            radius: p.coil.radius,
            branch: p.branch,
        })
        .collect();
    let summary = Summary {
        provenance: Provenance::new("continuation", &cfg),
        arguments: a,
        points: pts.len(),
        folds,
        max_mesh_change: pts.iter().map(|p| p.mesh_change).fold(0.0, f64::max),
        wall_seconds: t0.elapsed().as_secs_f64(),
        failure: failure.clone(),
    };
    write_json(&a.out.join("summary.json"), &summary)?;
    draw(
        &a.out.join("continuation.png"),
        &format!(
            "Steady coiling (continuation), \u{3A0}_{{1}} = {}, \u{3A0}_{{2}} = {}, \u{3A0}_{{3}} = {}",
            a.pi1, a.pi2, a.pi3
        ),
        pts,
        &[],
        &[],
    )?;
    if let Some(f) = failure {
        anyhow::bail!("{f} (results so far are in {})", a.out.display());
    }
    println!(
        "continuation: {} points, {} folds, {:.1} s -> {}",
        pts.len(),
        summary.folds.len(),
        summary.wall_seconds,
        a.out.display()
    );
    Ok(())
}
