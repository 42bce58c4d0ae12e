//! Output helpers: directories, JSON summaries stamped with the version and the
//! parameters that produced them, CSV tables, and the rule every written number
//! follows.
//!
//! # How numbers are written
//!
//! * Every floating-point value in a CSV file is written by [`fmt_float`]: the
//!   shortest decimal that reads back to the same `f64`, always with a decimal point
//!   or an exponent (`0.0`, `1.0`, `1e-7`), so that a column of zeros is read as
//!   floats (pandas, numpy). JSON files follow the same rule (serde_json).
//! * Control parameters and times (`t`, `H^`, `V^`, window means, final states) are
//!   first rounded by [`round_param`] to [`PARAM_DIGITS`] = 10 significant digits.
//!   They are sums of many small increments (`t += h`, the nozzle's and the belt's
//!   ramps), which leave float dust in the last digits (`1000.0000000001619`,
//!   `0.019999999999999664`, about 1e-13 relative after 1e4 steps); 10 digits remove
//!   it with a wide margin and keep every configured value (at most 10 significant
//!   digits) exactly. The simulation itself keeps the unrounded values.
//! * Measured quantities (positions, frequencies, amplitudes, dissipations) are never
//!   rounded: they round-trip bit for bit.

pub mod npy;
pub mod vtk;

use crate::error::{Result, StitchError};
use serde::Serialize;
use std::io::Write;
use std::path::Path;

/// Significant digits kept by [`round_param`].
pub const PARAM_DIGITS: usize = 10;

/// `x` rounded to [`PARAM_DIGITS`] significant digits (see the module docs); zero
/// (of either sign) gives `0.0`, non-finite values are returned unchanged.
///
/// ```
/// use stitch::io::round_param;
/// assert_eq!(round_param(1000.0000000001619), 1000.0);
/// assert_eq!(round_param(0.019999999999999664), 0.02);
/// assert_eq!(round_param(0.7255255000000114), 0.7255255);
/// assert_eq!(round_param(-0.0).to_bits(), 0.0f64.to_bits());
/// ```
pub fn round_param(x: f64) -> f64 {
    if !x.is_finite() {
        return x;
    }
    if x == 0.0 {
        return 0.0;
    }
    // Rust's formatting rounds exactly (round-half-to-even on the decimal digits).
    format!("{:.*e}", PARAM_DIGITS - 1, x).parse().unwrap_or(x)
}

/// `x` as written in CSV files: the shortest decimal that reads back to `x`, always
/// with a decimal point or an exponent (`0.0`, `-2.5`, `1e-7`, `NaN`, `inf`).
///
/// ```
/// use stitch::io::fmt_float;
/// assert_eq!(fmt_float(0.0), "0.0");
/// assert_eq!(fmt_float(2.0), "2.0");
/// assert_eq!(fmt_float(0.1), "0.1");
/// assert_eq!(fmt_float(1e-7), "1e-7");
/// ```
pub fn fmt_float(x: f64) -> String {
    // `Debug` for f64 is the shortest round-trip form and never drops the `.0`.
    format!("{x:?}")
}

/// Open `path` for buffered reading (the I/O error names the path).
pub fn open_reader(path: &Path) -> Result<std::io::BufReader<std::fs::File>> {
    let f = std::fs::File::open(path).map_err(|e| StitchError::io(path, e))?;
    Ok(std::io::BufReader::new(f))
}

/// A parse error at line `line` of the file called `name`.
pub fn line_error(name: &str, line: usize, reason: String) -> StitchError {
    StitchError::parse(name.to_string(), format!("line {line}: {reason}"))
}

/// The data lines of a CSV text: `(1-based line number, trimmed line)`, skipping
/// blank lines and `#` comments; a read error names the file and line.
pub fn data_lines<R: std::io::BufRead>(
    reader: R,
    name: &str,
) -> impl Iterator<Item = Result<(usize, String)>> {
    reader
        .lines()
        .enumerate()
        .filter_map(move |(i, line)| match line {
            Err(e) => Some(Err(line_error(name, i + 1, format!("cannot read: {e}")))),
            Ok(l) => {
                let t = l.trim();
                (!t.is_empty() && !t.starts_with('#')).then(|| Ok((i + 1, t.to_string())))
            }
        })
}

/// Create `dir` (and parents).
pub fn ensure_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| StitchError::io(dir, e))
}

/// The provenance block stored in every summary.
#[derive(Debug, Serialize)]
pub struct Provenance<'a, C: Serialize> {
    /// `stitch` version that wrote the file.
    pub stitch_version: &'static str,
    /// Sub-command that produced it.
    pub command: &'a str,
    /// Its full configuration.
    pub config: &'a C,
}

impl<'a, C: Serialize> Provenance<'a, C> {
    pub fn new(command: &'a str, config: &'a C) -> Self {
        Provenance {
            stitch_version: env!("CARGO_PKG_VERSION"),
            command,
            config,
        }
    }
}

/// Write `value` as pretty JSON to `path`.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    let s = serde_json::to_string_pretty(value)
        .map_err(|e| StitchError::parse(path.display().to_string(), e.to_string()))?;
    std::fs::write(path, s + "\n").map_err(|e| StitchError::io(path, e))
}

/// Write a CSV file with the given header and columns of equal length, every value
/// by [`fmt_float`].
pub fn write_csv(path: &Path, header: &[&str], cols: &[&[f64]]) -> Result<()> {
    let f = std::fs::File::create(path).map_err(|e| StitchError::io(path, e))?;
    let mut w = std::io::BufWriter::new(f);
    let io = |e| StitchError::io(path, e);
    writeln!(w, "{}", header.join(",")).map_err(io)?;
    let n = cols.first().map_or(0, |c| c.len());
    for i in 0..n {
        let row: Vec<String> = cols.iter().map(|c| fmt_float(c[i])).collect();
        writeln!(w, "{}", row.join(",")).map_err(io)?;
    }
    w.flush().map_err(io)
}
