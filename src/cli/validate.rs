//! `stitch validate`: the paper's validation figure (the DVT's height ramps over
//! the continuation's branches), the jumps of the ramps against the folds, and the
//! DVT at a sequence of time steps extrapolated to `h -> 0` against the reference,
//! with the time-averaged shape of the thread.

use super::continuation::{ContactArg, ContinuationArgs, RateArg, draw};
use super::progress::Bar;
use clap::Args;
use plotters::style::{BLACK, BLUE, RED};
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;
use stitch::experiments::steady::curve::{self, CSV_HEADER, CurveConfig, Event, csv_row};
use stitch::experiments::steady::validate::{
    self, Jump, RampComparison, SEQUENCE_HEADER, SequenceConfig, SequenceRow, sequence_csv_row,
};
use stitch::io::{Provenance, ensure_dir, write_json};
use stitch::plot::steady::{Curve, Panel, Style, panels};

/// Validate the DVT against the steady-coiling reference (the paper's figure).
#[derive(Debug, Args, Serialize)]
pub struct ValidateArgs {
    /// Pi3 (surface tension group).
    #[arg(long)]
    pub pi3: f64,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Pi1.
    #[arg(long, default_value_t = 610.0)]
    pub pi1: f64,
    /// Pi2.
    #[arg(long, default_value_t = 0.37)]
    pub pi2: f64,
    /// First height of the continuation (default: 0.3, or 0.35 with surface tension).
    #[arg(long)]
    pub from: Option<f64>,
    /// Last height (default: 3.0, or 0.9 with surface tension).
    #[arg(long)]
    pub to: Option<f64>,
    /// The DVT's ramps (`coiling.csv` of `stitch coil`; default: the curve shipped in
    /// data/ for Pi3 = 0 or 1.84).
    #[arg(long)]
    pub ramps: Option<PathBuf>,
    /// Heights of the DVT sequence (default: 0.5, 0.86, 1.3, 2.0, 2.5; with surface
    /// tension 0.5, 0.7, 0.85).
    #[arg(long, value_delimiter = ',')]
    pub heights: Option<Vec<f64>>,
    /// Time steps of the sequence.
    #[arg(long, value_delimiter = ',', default_values_t = [0.1, 0.05, 0.025])]
    pub steps: Vec<f64>,
    /// Factors on the DVT's lengths (emission length, nominal edge lengths).
    #[arg(long, value_delimiter = ',', default_values_t = [1.0, 0.5])]
    pub lengths: Vec<f64>,
    /// Simulated time of each DVT run.
    #[arg(long, default_value_t = 300.0)]
    pub duration: f64,
    /// Final window over which the DVT coil is measured.
    #[arg(long, default_value_t = 100.0)]
    pub window: f64,
    /// Height of the shape comparison (default: the second height of the sequence).
    #[arg(long)]
    pub shape_height: Option<f64>,
    /// Turns of the unstable coil over which a DVT run started on it is followed.
    #[arg(long, default_value_t = 40.0)]
    pub unstable_periods: f64,
    /// Skip the DVT sequence (figure and ramp table only).
    #[arg(long)]
    pub no_sequence: bool,
    /// Mesh intervals of the continuation to start with.
    #[arg(long, default_value_t = 60)]
    pub intervals: usize,
    /// Largest continuation step.
    #[arg(long, default_value_t = 0.05)]
    pub max_step: f64,
    /// The DVT's capillary surface area: `cylinders` (tension pi gamma a, the
    /// continuation's) or `frustums` (the DVT's default, with the axial curvature).
    #[arg(long, value_enum, default_value_t = AreaArg::Cylinders)]
    pub capillary_area: AreaArg,
    /// Hide the progress report.
    #[arg(long)]
    pub quiet: bool,
}

/// `--capillary-area`.
#[derive(Clone, Copy, Debug, clap::ValueEnum, Serialize)]
pub enum AreaArg {
    Cylinders,
    Frustums,
}

impl AreaArg {
    fn area(self) -> stitch::model::CapillaryArea {
        match self {
            AreaArg::Cylinders => stitch::model::CapillaryArea::Cylinders,
            AreaArg::Frustums => stitch::model::CapillaryArea::Frustums,
        }
    }
}

#[derive(Serialize)]
struct Stats {
    part: usize,
    points: usize,
    h_min: f64,
    h_max: f64,
    max_abs_d_omega: f64,
    mean_d_omega: f64,
    max_abs_d_radius: f64,
}

/// A DVT run from an unstable coil: where it started and where it ended.
#[derive(Serialize)]
struct UnstableSummary {
    height: f64,
    omega_ref: f64,
    stable_omegas: Vec<f64>,
    first_window_omega: f64,
    last_window_omega: f64,
    last_window_scatter: f64,
    time: f64,
    failure: Option<String>,
}

#[derive(Serialize)]
struct Summary<'a> {
    #[serde(flatten)]
    provenance: Provenance<'a, CurveConfig>,
    arguments: &'a ValidateArgs,
    ramps: String,
    folds: Vec<(f64, f64)>,
    jumps: &'a [Jump],
    ramp_stats: Vec<Stats>,
    sequence: Option<&'a SequenceConfig>,
    extrapolated: Vec<&'a SequenceRow>,
    shape_max_rel_diff: Option<(f64, f64)>,
    unstable: &'a [UnstableSummary],
    continuation_failure: Option<String>,
    wall_seconds: f64,
}

fn ramps_text(a: &ValidateArgs) -> anyhow::Result<(String, String)> {
    if let Some(p) = &a.ramps {
        let t = std::fs::read_to_string(p).map_err(|e| stitch::StitchError::io(p, e))?;
        return Ok((t, p.display().to_string()));
    }
    if a.pi3 == 0.0 && a.pi1 == 610.0 && a.pi2 == 0.37 {
        return Ok((
            include_str!("../../data/coiling_pi3_0.csv").to_string(),
            "data/coiling_pi3_0.csv".into(),
        ));
    }
    if (a.pi3 - 1.84).abs() < 1e-12 && a.pi1 == 610.0 && a.pi2 == 0.37 {
        return Ok((
            include_str!("../../data/coiling_pi3_184.csv").to_string(),
            "data/coiling_pi3_184.csv".into(),
        ));
    }
    Err(stitch::StitchError::invalid(
        "--ramps",
        "is needed: data/ holds DVT ramps only for Pi1 = 610, Pi2 = 0.37, Pi3 = 0 and 1.84",
    )
    .into())
}

pub fn run(a: &ValidateArgs) -> anyhow::Result<()> {
    let t0 = std::time::Instant::now();
    let with_gamma = a.pi3 > 0.0;
    let cargs = ContinuationArgs {
        pi3: a.pi3,
        from: a.from.unwrap_or(if with_gamma { 0.35 } else { 0.3 }),
        to: a.to.unwrap_or(if with_gamma { 0.9 } else { 3.0 }),
        out: a.out.clone(),
        pi1: a.pi1,
        pi2: a.pi2,
        intervals: a.intervals,
        max_step: a.max_step,
        mesh_tol: 1e-6,
        seed_height: 0.86,
        seed_duration: 400.0,
        bending_rate: RateArg::Dvt,
        contact: ContactArg::Clamped,
        twist_factor: 1.0,
        quiet: a.quiet,
    };
    let mut cfg = cargs.config();
    cfg.options.keep_solutions = true;
    cfg.validate()?;
    let heights = a.heights.clone().unwrap_or_else(|| {
        if with_gamma {
            vec![0.5, 0.7, 0.85]
        } else {
            vec![0.5, 0.86, 1.3, 2.0, 2.5]
        }
    });
    let seq = SequenceConfig {
        shape_height: Some(a.shape_height.unwrap_or(heights[heights.len().min(2) - 1])),
        heights,
        steps: a.steps.clone(),
        lengths: a.lengths.clone(),
        duration: a.duration,
        window: a.window,
        shape_levels: 120,
        capillary_area: a.capillary_area.area(),
    };
    for (f, v) in [
        ("--duration", seq.duration),
        ("--window", seq.window),
        ("--unstable-periods", a.unstable_periods),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(
                stitch::StitchError::invalid(f, format!("must be positive, got {v}")).into(),
            );
        }
    }
    if seq.window >= seq.duration {
        return Err(
            stitch::StitchError::invalid("--window", "must be shorter than --duration").into(),
        );
    }
    for (f, vs) in [
        ("--heights", &seq.heights),
        ("--steps", &seq.steps),
        ("--lengths", &seq.lengths),
    ] {
        if vs.is_empty() || vs.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
            return Err(stitch::StitchError::invalid(f, "must be positive numbers").into());
        }
    }
    let (text, ramps_name) = ramps_text(a)?;
    let ramps = validate::read_ramps(&text, &ramps_name)?;
    ensure_dir(&a.out)?;
    // 1. The continuation.
    let csv_path = a.out.join("continuation.csv");
    let mut csv = std::io::BufWriter::new(
        std::fs::File::create(&csv_path).map_err(|e| stitch::StitchError::io(&csv_path, e))?,
    );
    writeln!(csv, "{CSV_HEADER}")?;
    let bar = Bar::new("{spinner} {msg}", a.quiet);
    let mut last_forward = true;
    let res = curve::compute(&cfg, &mut |ev| match ev {
        Event::Seeding => bar.0.set_message("DVT seed run"),
        Event::Seeded { omega } => {
            bar.println(&format!("seed: Omega^ = {omega:.6} at H^ = 0.86, Pi3 = 0"))
        }
        Event::Approaching => bar
            .0
            .set_message(format!("continuing to H^ = {}", cargs.from)),
        Event::Point(p) => {
            if !p.fold {
                last_forward = p.dlambda_ds > 0.0;
            }
            let _ = writeln!(csv, "{}", csv_row(p, last_forward)).and_then(|_| csv.flush());
            if p.fold {
                bar.println(&format!(
                    "fold at H^ = {:.6}: Omega^ = {:.6}",
                    p.lambda, p.coil.omega
                ));
            }
            bar.0.set_message(format!(
                "continuation: H^ = {:.4}, Omega^ = {:.4}",
                p.lambda, p.coil.omega
            ));
            bar.0.tick();
        }
    })?;
    let pts = &res.branch.points;
    let failure = res.branch.failure.as_ref().map(|e| e.to_string());
    // 2. The ramps against the branches.
    let rows = validate::compare_ramps(pts, &ramps);
    let jumps = validate::jumps(pts, &rows);
    write_ramp_table(&a.out, &rows)?;
    let mut stats = Vec::new();
    let nparts = rows.iter().map(|r| r.part + 1).max().unwrap_or(0);
    for k in 0..nparts {
        let rs: Vec<&RampComparison> = rows.iter().filter(|r| r.part == k).collect();
        if rs.is_empty() {
            continue;
        }
        stats.push(Stats {
            part: k,
            points: rs.len(),
            h_min: rs.iter().map(|r| r.h).fold(f64::INFINITY, f64::min),
            h_max: rs.iter().map(|r| r.h).fold(f64::NEG_INFINITY, f64::max),
            max_abs_d_omega: rs.iter().map(|r| r.d_omega.abs()).fold(0.0, f64::max),
            mean_d_omega: rs.iter().map(|r| r.d_omega).sum::<f64>() / rs.len() as f64,
            max_abs_d_radius: rs.iter().map(|r| r.d_radius.abs()).fold(0.0, f64::max),
        });
    }
    let pick = |d: &str| -> (Vec<f64>, Vec<f64>) {
        ramps
            .iter()
            .filter(|r| r.direction == d)
            .map(|r| (r.h, r.omega))
            .unzip()
    };
    let (hu, wu) = pick("up");
    let (hd, wd) = pick("down");
    let diff = |d: &str| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (mut h, mut w, mut r) = (Vec::new(), Vec::new(), Vec::new());
        for x in rows.iter().filter(|x| x.direction == d) {
            h.push(x.h);
            w.push(100.0 * x.d_omega);
            r.push(100.0 * x.d_radius);
        }
        (h, w, r)
    };
    let (dhu, dwu, _) = diff("up");
    let (dhd, dwd, _) = diff("down");
    draw(
        &a.out.join("validation.png"),
        &format!(
            "Steady coiling: DVT ramps and continuation, \u{3A0}_{{1}} = {}, \u{3A0}_{{2}} = {}, \u{3A0}_{{3}} = {}",
            a.pi1, a.pi2, a.pi3
        ),
        pts,
        &[
            Curve {
                label: "DVT, H\u{302} increasing",
                x: &hu,
                y: &wu,
                color: RED,
                style: Style::Points,
            },
            Curve {
                label: "DVT, H\u{302} decreasing",
                x: &hd,
                y: &wd,
                color: BLUE,
                style: Style::Points,
            },
        ],
        &[
            Curve {
                label: "\u{3A9}\u{302}, H\u{302} increasing",
                x: &dhu,
                y: &dwu,
                color: RED,
                style: Style::Points,
            },
            Curve {
                label: "\u{3A9}\u{302}, H\u{302} decreasing",
                x: &dhd,
                y: &dwd,
                color: BLUE,
                style: Style::Points,
            },
        ],
    )?;
    for j in &jumps {
        bar.println(&format!(
            "DVT {} ramp jumps between H^ = {:.3} and {:.3} (fold at {})",
            j.direction,
            j.from_h,
            j.to_h,
            j.fold_h.map_or("-".to_string(), |f| format!("{f:.4}"))
        ));
    }
    // 3. The sequence.
    let mut seq_rows = Vec::new();
    let mut shape = None;
    if !a.no_sequence && failure.is_none() {
        let path = a.out.join("dvt_sequence.csv");
        let mut f = std::io::BufWriter::new(
            std::fs::File::create(&path).map_err(|e| stitch::StitchError::io(&path, e))?,
        );
        writeln!(f, "{SEQUENCE_HEADER}")?;
        let (r, s) = validate::run_sequence(&cfg, &res, &seq, &mut |row| {
            let _ = writeln!(f, "{}", sequence_csv_row(row)).and_then(|_| f.flush());
            let what = if row.dt == 0.0 {
                "h -> 0".to_string()
            } else {
                format!("h = {}", row.dt)
            };
            bar.println(&format!(
                "DVT H^ = {} {} lengths x{} {what}: Omega^ {:.5} ({:+.2}%), R^ {:.5} ({:+.2}%), {:.2} sub-steps per step",
                row.height, row.case, row.lengths, row.omega, 100.0 * row.d_omega, row.radius, 100.0 * row.d_radius, row.substeps
            ));
        })?;
        seq_rows = r;
        shape = s;
    }
    let mut unstable = Vec::new();
    if !a.no_sequence && failure.is_none() {
        bar.0.set_message("DVT runs from the unstable coils");
        let runs = validate::run_unstable(
            &cfg,
            &res,
            &seq.heights,
            &stitch::experiments::steady::compare::numerics(seq.steps[0], 1.0, seq.capillary_area),
            a.unstable_periods,
            2.0,
        )?;
        write_unstable(&a.out, &runs)?;
        for r in &runs {
            let (first, last) = match (r.windows.first(), r.windows.last()) {
                (Some(f), Some(l)) => (f.omega, *l),
                _ => continue,
            };
            bar.println(&format!(
                "DVT from the unstable coil at H^ = {} (Omega^ = {:.4}): Omega^ = {:.4} after 2 turns, {:.4} at t = {:.0} (stable coils: {})",
                r.height,
                r.omega_ref,
                first,
                last.omega,
                last.time,
                r.stable_omegas.iter().map(|w| format!("{w:.4}")).collect::<Vec<_>>().join(", ")
            ));
            unstable.push(UnstableSummary {
                height: r.height,
                omega_ref: r.omega_ref,
                stable_omegas: r.stable_omegas.clone(),
                first_window_omega: first,
                last_window_omega: last.omega,
                last_window_scatter: last.radius_scatter,
                time: last.time,
                failure: r.failure.clone(),
            });
        }
    }
    let mut shape_diff = None;
    if let Some(s) = &shape {
        write_shape(&a.out, s)?;
        let mut mr: f64 = 0.0;
        let mut ma: f64 = 0.0;
        for (d, r) in s.dvt.iter().zip(&s.reference) {
            if d.r.is_finite() && r.r.is_finite() && r.r > 0.0 {
                // The radius from the axis is compared with the coil radius as scale.
                let rscale = s
                    .reference
                    .iter()
                    .filter(|p| p.r.is_finite())
                    .map(|p| p.r)
                    .fold(0.0, f64::max);
                mr = mr.max((d.r - r.r).abs() / rscale);
                ma = ma.max((d.a / r.a - 1.0).abs());
            }
        }
        shape_diff = Some((mr, ma));
    }
    bar.0.finish_and_clear();
    let summary = Summary {
        provenance: Provenance::new("validate", &cfg),
        arguments: a,
        ramps: ramps_name,
        folds: res
            .folds()
            .iter()
            .map(|p| (p.lambda, p.coil.omega))
            .collect(),
        jumps: &jumps,
        ramp_stats: stats,
        sequence: (!a.no_sequence).then_some(&seq),
        extrapolated: seq_rows.iter().filter(|r| r.dt == 0.0).collect(),
        shape_max_rel_diff: shape_diff,
        unstable: &unstable,
        continuation_failure: failure.clone(),
        wall_seconds: t0.elapsed().as_secs_f64(),
    };
    write_json(&a.out.join("summary.json"), &summary)?;
    if let Some(f) = failure {
        anyhow::bail!("{f} (results so far are in {})", a.out.display());
    }
    println!(
        "validate: {} continuation points, {} folds, {} ramp points compared, {} DVT runs, {:.0} s -> {}",
        pts.len(),
        summary.folds.len(),
        rows.len(),
        seq_rows.iter().filter(|r| r.dt > 0.0).count(),
        summary.wall_seconds,
        a.out.display()
    );
    Ok(())
}

fn write_ramp_table(dir: &std::path::Path, rows: &[RampComparison]) -> anyhow::Result<()> {
    let path = dir.join("ramps.csv");
    let mut s = String::from(
        "h,direction,omega_dvt,radius_dvt,part,omega_ref,radius_ref,d_omega,d_radius\n",
    );
    for r in rows {
        s.push_str(&format!(
            "{:.6},{},{:.7e},{:.7e},{},{:.7e},{:.7e},{:+.5e},{:+.5e}\n",
            r.h,
            r.direction,
            r.omega_dvt,
            r.radius_dvt,
            r.part,
            r.omega_ref,
            r.radius_ref,
            r.d_omega,
            r.d_radius
        ));
    }
    std::fs::write(&path, s).map_err(|e| stitch::StitchError::io(&path, e))?;
    Ok(())
}

fn write_unstable(dir: &std::path::Path, runs: &[validate::UnstableRun]) -> anyhow::Result<()> {
    let path = dir.join("unstable.csv");
    let mut s = String::from("height,omega_ref,radius_ref,time,omega,radius,radius_scatter\n");
    for r in runs {
        for w in &r.windows {
            s.push_str(&format!(
                "{},{:.7e},{:.7e},{:.3},{:.7e},{:.7e},{:.4e}\n",
                r.height, r.omega_ref, r.radius_ref, w.time, w.omega, w.radius, w.radius_scatter
            ));
        }
    }
    std::fs::write(&path, s).map_err(|e| stitch::StitchError::io(&path, e))?;
    let Some(r) = runs.iter().find(|r| !r.windows.is_empty()) else {
        return Ok(());
    };
    let t: Vec<f64> = r.windows.iter().map(|w| w.time).collect();
    let w: Vec<f64> = r.windows.iter().map(|w| w.omega).collect();
    let span = [0.0, t.last().copied().unwrap_or(1.0)];
    let levels: Vec<[f64; 2]> = r.stable_omegas.iter().map(|&w| [w, w]).collect();
    let unstable = [r.omega_ref, r.omega_ref];
    let mut curves = vec![
        Curve {
            label: "DVT, coil over 2 turns",
            x: &t,
            y: &w,
            color: RED,
            style: Style::Points,
        },
        Curve {
            label: "unstable steady coil (start)",
            x: &span,
            y: &unstable,
            color: BLUE,
            style: Style::Thin,
        },
    ];
    for (k, l) in levels.iter().enumerate() {
        curves.push(Curve {
            label: if k == 0 { "stable steady coils" } else { "" },
            x: &span,
            y: l,
            color: BLACK,
            style: Style::Line,
        });
    }
    panels(
        &dir.join("unstable.png"),
        &format!(
            "DVT started on the unstable steady coil at H^ = {}",
            r.height
        ),
        &[Panel {
            xlabel: "time t\u{302}",
            ylabel: "\u{3A9}\u{302}",
            curves: &curves,
        }],
    )?;
    Ok(())
}

fn write_shape(dir: &std::path::Path, s: &validate::ShapeComparison) -> anyhow::Result<()> {
    let path = dir.join("shape.csv");
    let mut t = String::from("z,r_dvt,a_dvt,r_ref,a_ref\n");
    for (d, r) in s.dvt.iter().zip(&s.reference) {
        t.push_str(&format!(
            "{:.6},{:.7e},{:.7e},{:.7e},{:.7e}\n",
            d.z, d.r, d.a, r.r, r.a
        ));
    }
    std::fs::write(&path, t).map_err(|e| stitch::StitchError::io(&path, e))?;
    let z: Vec<f64> = s.reference.iter().map(|p| p.z).collect();
    let rr: Vec<f64> = s.reference.iter().map(|p| p.r).collect();
    let ar: Vec<f64> = s.reference.iter().map(|p| p.a).collect();
    let zd: Vec<f64> = s.dvt.iter().map(|p| p.z).collect();
    let rd: Vec<f64> = s.dvt.iter().map(|p| p.r).collect();
    let ad: Vec<f64> = s.dvt.iter().map(|p| p.a).collect();
    let c1 = [
        Curve {
            label: "continuation",
            x: &rr,
            y: &z,
            color: BLACK,
            style: Style::Line,
        },
        Curve {
            label: "DVT, time average",
            x: &rd,
            y: &zd,
            color: RED,
            style: Style::Points,
        },
    ];
    let c2 = [
        Curve {
            label: "continuation",
            x: &ar,
            y: &z,
            color: BLACK,
            style: Style::Line,
        },
        Curve {
            label: "DVT, time average",
            x: &ad,
            y: &zd,
            color: RED,
            style: Style::Points,
        },
    ];
    panels(
        &dir.join("shape.png"),
        &format!(
            "Thread at H^ = {} {} in the rotating frame (DVT h = {}, lengths x{})",
            s.height, s.case, s.dt, s.lengths
        ),
        &[
            Panel {
                xlabel: "distance from the axis r\u{302}",
                ylabel: "height z\u{302}",
                curves: &c1,
            },
            Panel {
                xlabel: "thread radius a\u{302}",
                ylabel: "height z\u{302}",
                curves: &c2,
            },
        ],
    )?;
    Ok(())
}
