//! `stitch phase-diagram DIR [--compare DIR2]`: the report of a sweep (or merged)
//! directory ([`stitch::sweep::report`]) and its pictures: the diagram and one
//! example trace per pattern.

use clap::Args;
use std::path::PathBuf;
use stitch::io::ensure_dir;
use stitch::plot::analysis::{plot_trace, trace_span};
use stitch::plot::diagram::plot_phase_diagram;
use stitch::sweep::report;

/// Draw a sweep's phase diagram.
#[derive(Debug, Args)]
pub struct PhaseDiagramArgs {
    /// Sweep or merged directory (`summary.json`, `patterns.csv`); outputs go there.
    pub dir: PathBuf,
    /// Coiling curve drawn underneath (default: the sweep's own `coiling`).
    #[arg(long)]
    pub coiling: Option<PathBuf>,
    /// A second sweep of the same jobs (e.g. another disturbance size): report the
    /// fraction of windows labelled alike.
    #[arg(long)]
    pub compare: Option<PathBuf>,
    /// First classify the recorded jobs again with this version's classifier and the
    /// configuration recorded in `DIR/sweep.json` (no step is run; the jobs'
    /// `result.json`, `patterns.csv` and the sweep's tables are rewritten).
    #[arg(long)]
    pub reclassify: bool,
}

pub fn run(a: &PhaseDiagramArgs) -> anyhow::Result<()> {
    if a.reclassify {
        let cfg = stitch::sweep::reclassify::recorded_config(&a.dir)?;
        super::sweep::reclassify(&cfg, &a.dir, None, 0)?;
    }
    let r = report::build(&a.dir, a.coiling.as_deref(), a.compare.as_deref())?;
    let (s, out) = (&r.sweep, &r.summary);
    let fpts: Vec<(f64, f64)> = out.failures.iter().map(|f| (f.h, f.v)).collect();
    let g = s.config.base.fluid.dimensionless()?.groups();
    plot_phase_diagram(
        &a.dir.join("phase_diagram.png"),
        &r.rows,
        &fpts,
        r.curve.as_ref(),
        &format!(
            "{}: \u{3A0}_{{1}} = {:.0}, \u{3A0}_{{2}} = {:.3}, \u{3A0}_{{3}} = {:.3} ({} windows)",
            s.config.name,
            g.pi1,
            g.pi2,
            g.pi3,
            r.rows.len()
        ),
    )?;
    let ex_dir = a.dir.join("examples");
    ensure_dir(&ex_dir)?;
    let window = s.config.analysis.window;
    for (ex, win) in &r.example_windows {
        plot_trace(
            &ex_dir.join(format!("{}.png", ex.label)),
            win,
            trace_span(win, window),
            &format!(
                "{} at H\u{302} = {:.3}, V\u{302} = {:.4}",
                ex.label.name().replace('_', " "),
                ex.h,
                ex.v
            ),
        )?;
    }
    println!(
        "phase diagram of `{}`: {} windows from {} jobs -> {}",
        s.config.name,
        r.rows.len(),
        s.jobs.len(),
        a.dir.join("phase_diagram.png").display()
    );
    let unclassified = out.label_counts.get("unclassified").copied().unwrap_or(0);
    println!(
        "  unclassified: {unclassified} of {} windows ({:.1}%){}",
        r.rows.len(),
        100.0 * unclassified as f64 / r.rows.len().max(1) as f64,
        if out.kind_counts.is_empty() {
            String::new()
        } else {
            format!(
                ", by kind: {}",
                stitch::analysis::report::format_counts(&out.kind_counts, " ")
            )
        }
    );
    for ex in &out.examples {
        println!(
            "  {:<20} e.g. H^ = {:.3}, V^ = {:.4} (job {}, {} windows in its longest region)",
            ex.label.name(),
            ex.h,
            ex.v,
            ex.job,
            ex.region_windows
        );
    }
    for f in &out.failures {
        println!(
            "  job {} failed at H^ = {:.3}, V^ = {:.4}: {}",
            f.job, f.h, f.v, f.failure
        );
    }
    if let Some(ag) = &out.agreement {
        println!(
            "  agreement with {}: {} of {} windows labelled alike ({:.1}%)",
            a.compare
                .as_ref()
                .map_or(String::new(), |d| d.display().to_string()),
            ag.same,
            ag.compared,
            100.0 * ag.fraction
        );
    }
    Ok(())
}
