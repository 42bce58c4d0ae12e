//! Command-line interface: thin wrappers that parse arguments, call the library
//! and report. No physics lives here.

pub mod analyze;
pub mod bench;
pub mod coil;
pub mod draw;
pub mod kinematic;
pub mod run;

use clap::{Parser, Subcommand};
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
    /// Time steps of a representative free-falling thread (one JSON line).
    Bench(bench::BenchArgs),
    /// Steady-coiling frequency against height: ramp H^ up and back down at V^ = 0.
    Coil(coil::CoilArgs),
    /// Run a scenario file (TOML) and write its records, snapshots and plots.
    Run(run::RunArgs),
    /// Spectra, peaks and pattern labels of DIR/contact.csv.
    Analyze(analyze::AnalyzeArgs),
    /// Synthetic contact record from a kinematic preset of the paper.
    Kinematic(kinematic::KinematicArgs),
}

/// Arguments of `stitch demo`.
#[derive(Debug, clap::Args)]
pub struct DemoArgs {
    /// Output directory.
    #[arg(long, default_value = "out/demo")]
    pub out: std::path::PathBuf,
}

/// Parse `args`, run the command, print any error on one line; return the exit code.
pub fn main_with_args<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { 2 } else { 0 };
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
        Command::Demo(a) => {
            println!("demo: drawn-thread validation (see README)");
            draw::run(&draw::DrawArgs {
                out: a.out,
                vertices: 100,
                height: 2.0,
                transits: 6.0,
            })
        }
        Command::Draw(a) => draw::run(&a),
        Command::Bench(a) => bench::run(&a),
        Command::Run(a) => run::run(&a),
        Command::Coil(a) => coil::run(&a),
        Command::Analyze(a) => analyze::run(a),
        Command::Kinematic(a) => kinematic::run(a),
    }
}
