//! Output helpers: directories, JSON summaries stamped with the version and the
//! parameters that produced them, CSV tables.

pub mod npy;
pub mod vtk;

use crate::error::{Result, StitchError};
use serde::Serialize;
use std::io::Write;
use std::path::Path;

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

/// Write a CSV file with the given header and columns of equal length.
pub fn write_csv(path: &Path, header: &[&str], cols: &[&[f64]]) -> Result<()> {
    let f = std::fs::File::create(path).map_err(|e| StitchError::io(path, e))?;
    let mut w = std::io::BufWriter::new(f);
    let io = |e| StitchError::io(path, e);
    writeln!(w, "{}", header.join(",")).map_err(io)?;
    let n = cols.first().map_or(0, |c| c.len());
    for i in 0..n {
        let row: Vec<String> = cols.iter().map(|c| format!("{:.12e}", c[i])).collect();
        writeln!(w, "{}", row.join(",")).map_err(io)?;
    }
    w.flush().map_err(io)
}
