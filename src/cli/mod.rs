//! Command-line interface: thin wrappers that parse arguments, call the library
//! and report. No physics lives here.

pub mod accuracy;
pub mod analyze;
pub mod bench;
pub mod coil;
pub mod continuation;
pub mod converge;
pub mod draw;
pub mod gallery;
pub mod kinematic;
pub mod line_ab;
pub mod phase_diagram;
pub mod progress;
pub mod run;
pub mod sweep;
pub mod validate;
pub mod view;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use std::ffi::OsString;

/// The fluid-mechanical sewing machine: a discrete viscous thread simulator.
#[derive(Debug, Parser)]
#[command(name = "stitch", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// Sub-commands of `stitch`.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the default demonstration job and write its results and plots.
    Demo(DemoArgs),
    /// Drawn-thread validation against the exact profile U0 (1 + z/L)^2.
    Draw(draw::DrawArgs),
    /// Time steps of a benchmark scene: a settled steady coil or a hanging thread (one JSON line).
    Bench(bench::BenchArgs),
    /// Steady-coiling frequency against height: ramp H^ up and back down at V^ = 0.
    Coil(coil::CoilArgs),
    /// Steady coils from the rotating-frame equations, followed through their folds.
    Continuation(continuation::ContinuationArgs),
    /// The DVT against the continuation: ramps over branches, folds, h -> 0, shape.
    Validate(validate::ValidateArgs),
    /// Steady coiling at one height with h, edge lengths and emission length halved.
    Converge(converge::ConvergeArgs),
    /// Coiling frequency and radius against the time step, with the h -> 0 limit.
    Accuracy(accuracy::AccuracyArgs),
    /// The paper's line AB (V^ = 0.02, H^ 0.55 -> 1.55) with its pattern analysis.
    LineAb(line_ab::LineAbArgs),
    /// Run a scenario file (TOML) and write its records, snapshots and plots.
    Run(run::RunArgs),
    /// Run (or resume) a sweep of ramps across the (H^, V^) plane, in parallel.
    Sweep(sweep::SweepArgs),
    /// Combine sweep or shard directories into one table.
    Merge(sweep::MergeArgs),
    /// Phase diagram picture, label regions and example traces of a sweep directory.
    PhaseDiagram(phase_diagram::PhaseDiagramArgs),
    /// Spectra, peaks and pattern labels of DIR/contact.csv.
    Analyze(analyze::AnalyzeArgs),
    /// Synthetic contact record from a kinematic preset of the paper.
    Kinematic(kinematic::KinematicArgs),
    /// Write DIR/viewer.html: the run or sweep job in DIR in 3D, in one offline page.
    View(view::ViewArgs),
    /// One short run per pattern with pictures, animation, spectra, 3D page and DIR/index.html.
    Gallery(gallery::GalleryArgs),
}

/// Arguments of `stitch demo`.
#[derive(Debug, clap::Args)]
pub struct DemoArgs {
    /// Output directory.
    #[arg(long, default_value = "out/demo")]
    pub out: std::path::PathBuf,
}

/// The default job: steady coiling at H^ = 0.86 (the paper's start, 1000 time
/// units) with all the outputs of `stitch run`, the drawn-thread validation, and a
/// small sweep (`sweeps/demo.toml`, built in) with its phase diagram.
fn demo(a: &DemoArgs) -> anyhow::Result<()> {
    let coil_dir = a.out.join("coiling");
    stitch::io::ensure_dir(&coil_dir)?;
    let sc = stitch::scenario::Scenario::from_toml(
        "[setup]\nheight = 0.86\nbelt_speed = 0.0\nduration = 1000.0\n[output]\nsnapshot_every = 25.0\n",
        "demo",
    )?;
    std::fs::write(coil_dir.join("config.toml"), toml::to_string(&sc)?)?;
    println!("demo 1/3: steady coiling, H^ = 0.86, V^ = 0, Pi1 = 610, Pi2 = 0.37, Pi3 = 0");
    let bar = progress::Bar::steps(false);
    let res = stitch::drive::runner::run_with(
        sc.build()?,
        &sc,
        stitch::drive::runner::RunOptions {
            out: Some(&coil_dir),
            progress: stitch::drive::Progress::Own(&bar),
            ..Default::default()
        },
    )?;
    run::write_outputs(&sc, "demo", &coil_dir, &res)?;
    if let Some(f) = &res.stats.failure {
        anyhow::bail!("{f}");
    }
    if let Some(m) = stitch::analysis::coil::measure_last_third(&res.record) {
        println!(
            "  coiling frequency {:.4}, coil radius {:.4} (scatter {:.1}%), {:.2} s for {} steps -> {}",
            m.omega,
            m.radius,
            100.0 * m.radius_scatter,
            res.stats.wall_seconds,
            res.stats.steps,
            coil_dir.display()
        );
    }
    println!("demo 2/3: drawn-thread validation");
    draw::run(&draw::DrawArgs {
        out: a.out.join("drawn"),
        vertices: 100,
        height: 2.0,
        transits: 6.0,
        h: 0.05,
        scheme: "euler".into(),
    })?;
    println!(
        "demo 3/3: a small sweep (part of line AB, a belt-speed ramp at H^ = 0.86) and its \
         phase diagram"
    );
    let mut cfg = stitch::sweep::SweepConfig::from_toml(
        include_str!("../../sweeps/demo.toml"),
        "sweeps/demo.toml",
    )?;
    let curve = a.out.join("coiling_pi3_0.csv");
    std::fs::write(&curve, include_str!("../../data/coiling_pi3_0.csv"))?;
    cfg.coiling = Some(curve);
    let dir = a.out.join("sweep");
    sweep::run_sweep(&cfg, &dir, None, 0, false, None)?;
    phase_diagram::run(&phase_diagram::PhaseDiagramArgs {
        dir,
        coiling: None,
        compare: None,
        reclassify: false,
    })
}

/// Parse `args`, run the command, print any error on one line; return the exit code.
pub fn main_with_args<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    // Values may be negative (`--height -0.5`), so that such input reaches the
    // validation that names the field instead of reading as an unknown flag.
    let cmd = Cli::command().mut_subcommands(|sc| {
        sc.mut_args(|a| {
            if a.get_action().takes_values() {
                a.allow_negative_numbers(true)
            } else {
                a
            }
        })
    });
    let parsed = cmd
        .try_get_matches_from(args)
        .and_then(|m| Cli::from_arg_matches(&m));
    let cli = match parsed {
        Ok(c) => c,
        Err(e) => {
            if e.use_stderr() {
                // One line: clap's first line names the bad argument or value.
                let text = e.to_string();
                let head: Vec<&str> = text
                    .lines()
                    .take_while(|l| !l.trim().is_empty() && !l.starts_with("Usage:"))
                    .map(str::trim)
                    .collect();
                eprintln!("{} (see --help)", head.join(" "));
                return 2;
            }
            let _ = e.print();
            return 0;
        }
    };
    match run(cli) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e:#}");
            2
        }
    }
}

/// Dispatch a parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Demo(a) => demo(&a),
        Command::Draw(a) => draw::run(&a),
        Command::Bench(a) => bench::run(&a),
        Command::Run(a) => run::run(&a),
        Command::Sweep(a) => sweep::run(&a),
        Command::Merge(a) => sweep::merge(&a),
        Command::PhaseDiagram(a) => phase_diagram::run(&a),
        Command::LineAb(a) => line_ab::run(&a),
        Command::Coil(a) => coil::run(&a),
        Command::Converge(a) => converge::run(&a),
        Command::Accuracy(a) => accuracy::run(&a),
        Command::Continuation(a) => continuation::run(&a),
        Command::Validate(a) => validate::run(&a),
        Command::Analyze(a) => analyze::run(a),
        Command::Kinematic(a) => kinematic::run(a),
        Command::View(a) => view::run(&a),
        Command::Gallery(a) => gallery::run(&a),
    }
}
