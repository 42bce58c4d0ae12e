//! `patterns.csv`: one row per analysis window of every job of a sweep.
//!
//! Columns (stable): `h,v,label,omega_x1,omega_y1,omega_c,job,t_start,score` —
//! the window's mean `H^` and `V^`, its pattern label, the frequencies of the largest
//! peak of x and of y, the `Omega^_c` the label was matched with, then the job number,
//! the window's first time and the signature score. Missing values are empty. Floats
//! are written in their shortest round-trip form, so merging shards reproduces a
//! single-process table byte for byte.

use crate::analysis::Label;
use crate::analysis::report::Analysis;
use crate::error::{Result, StitchError};
use crate::io::{fmt_float, line_error, open_reader};
use std::io::{BufWriter, Write};
use std::path::Path;

/// The header of `patterns.csv`.
pub const HEADER: &str = "h,v,label,omega_x1,omega_y1,omega_c,job,t_start,score";

/// One analysis window.
#[derive(Clone, Debug, PartialEq)]
pub struct PatternRow {
    pub h: f64,
    pub v: f64,
    pub label: Label,
    /// Frequency of the largest x peak.
    pub omega_x1: Option<f64>,
    /// Frequency of the largest y peak.
    pub omega_y1: Option<f64>,
    pub omega_c: Option<f64>,
    pub job: usize,
    pub t_start: f64,
    pub score: Option<f64>,
}

impl PatternRow {
    /// The rows of an analysis of job `job`.
    pub fn from_analysis(job: usize, a: &Analysis) -> Vec<PatternRow> {
        let first = |p: &[crate::analysis::report::PeakOut]| {
            p.iter()
                .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
                .map(|p| p.omega)
        };
        a.windows
            .iter()
            .map(|w| PatternRow {
                h: w.h,
                v: w.v,
                label: w.label,
                omega_x1: first(&w.peaks_x),
                omega_y1: first(&w.peaks_y),
                omega_c: w.omega_c,
                job,
                t_start: w.t_start,
                score: w.score,
            })
            .collect()
    }
}

fn opt(v: Option<f64>) -> String {
    v.map(fmt_float).unwrap_or_default()
}

/// Write `rows` (with the header) to `path`.
pub fn write_rows(path: &Path, rows: &[PatternRow]) -> Result<()> {
    let f = std::fs::File::create(path).map_err(|e| StitchError::io(path, e))?;
    let mut w = BufWriter::new(f);
    let io = |e| StitchError::io(path, e);
    writeln!(w, "{HEADER}").map_err(io)?;
    for r in rows {
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{}",
            fmt_float(r.h),
            fmt_float(r.v),
            r.label,
            opt(r.omega_x1),
            opt(r.omega_y1),
            opt(r.omega_c),
            r.job,
            fmt_float(r.t_start),
            opt(r.score)
        )
        .map_err(io)?;
    }
    w.flush().map_err(io)
}

/// Read a table written by [`write_rows`].
pub fn read_rows(path: &Path) -> Result<Vec<PatternRow>> {
    let name = path.display().to_string();
    let mut lines = crate::io::data_lines(open_reader(path)?, &name);
    let header = lines
        .next()
        .transpose()?
        .map(|(_, h)| h)
        .unwrap_or_default();
    if header != HEADER {
        return Err(line_error(
            &name,
            1,
            format!("expected the header `{HEADER}`"),
        ));
    }
    let mut rows = Vec::new();
    for item in lines {
        let (n, line) = item?;
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 9 {
            return Err(line_error(
                &name,
                n,
                format!("{} fields, expected 9", f.len()),
            ));
        }
        let num = |s: &str, col: &str| -> Result<f64> {
            s.trim()
                .parse()
                .map_err(|_| line_error(&name, n, format!("`{s}` in column {col} is not a number")))
        };
        let onum = |s: &str, col: &str| -> Result<Option<f64>> {
            if s.trim().is_empty() {
                Ok(None)
            } else {
                num(s, col).map(Some)
            }
        };
        rows.push(PatternRow {
            h: num(f[0], "h")?,
            v: num(f[1], "v")?,
            label: Label::from_name(f[2].trim())
                .ok_or_else(|| line_error(&name, n, format!("unknown label `{}`", f[2])))?,
            omega_x1: onum(f[3], "omega_x1")?,
            omega_y1: onum(f[4], "omega_y1")?,
            omega_c: onum(f[5], "omega_c")?,
            job: f[6]
                .trim()
                .parse()
                .map_err(|_| line_error(&name, n, format!("`{}` is not a job number", f[6])))?,
            t_start: num(f[7], "t_start")?,
            score: onum(f[8], "score")?,
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_round_trip_and_errors_name_the_line() {
        let rows = vec![
            PatternRow {
                h: 0.1 + 0.2,
                v: 0.0,
                label: Label::Meanders,
                omega_x1: Some(1.0 / 3.0),
                omega_y1: None,
                omega_c: Some(0.99),
                job: 3,
                t_start: 12.5,
                score: None,
            };
            2
        ];
        let p = std::env::temp_dir().join(format!("stitch-rows-{}.csv", std::process::id()));
        write_rows(&p, &rows).unwrap();
        assert_eq!(read_rows(&p).unwrap(), rows);
        let text = std::fs::read_to_string(&p).unwrap();
        // Floats always as floats (`0.0`, `2.0`), integers (`job`) as integers.
        assert_eq!(
            text.lines().nth(1),
            Some("0.30000000000000004,0.0,meanders,0.3333333333333333,,0.99,3,12.5,")
        );
        let text = text.replace("meanders", "zigzag");
        std::fs::write(&p, text).unwrap();
        let e = read_rows(&p).unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("zigzag"), "{e}");
        std::fs::remove_file(&p).ok();
    }
}
