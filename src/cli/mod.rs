//! Command-line interface: thin wrappers that parse arguments, call the library
//! and report. No physics lives here.

use clap::{Parser, Subcommand};

pub mod analyze;
pub mod kinematic;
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
    /// Spectra, peaks and pattern labels of DIR/contact.csv.
    Analyze(analyze::AnalyzeArgs),
    /// Synthetic contact record from a kinematic preset of the paper.
    Kinematic(kinematic::KinematicArgs),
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
        Command::Analyze(a) => analyze::run(a),
        Command::Kinematic(a) => kinematic::run(a),
    }
}
