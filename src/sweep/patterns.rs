//! `patterns.csv`: one row per analysis window of every job of a sweep.
//!
//! Columns (stable): `h,v,label,omega_x1,omega_y1,omega_c,job,t_start,score,kind` —
//! the window's mean `H^` and `V^`, its pattern label, the frequencies of the largest
//! peak of x and of y, the `Omega^_c` the label was matched with, then the job number,
//! the window's first time, the signature score and, for an unclassified window, its
//! kind (`analysis::Kind`; tables written before the column was added, without it,
//! are read too). Missing values are empty. Floats
//! are written in their shortest round-trip form, so merging shards reproduces a
//! single-process table byte for byte.

use crate::analysis::report::Analysis;
use crate::analysis::{Kind, Label};
use crate::error::{Result, StitchError};
use crate::io::{fmt_float, line_error, open_reader};
use std::io::{BufWriter, Write};
use std::path::Path;

/// The header of `patterns.csv`.
pub const HEADER: &str = "h,v,label,omega_x1,omega_y1,omega_c,job,t_start,score,kind";

/// The header of tables written before the `kind` column.
const HEADER_9: &str = "h,v,label,omega_x1,omega_y1,omega_c,job,t_start,score";

/// One analysis window.
#[derive(Clone, Debug, PartialEq)]
pub struct PatternRow {
    /// `H^` (window mean, rounded as a parameter).
    pub h: f64,
    /// `V^` (window mean, rounded as a parameter).
    pub v: f64,
    /// The window's label.
    pub label: Label,
    /// Frequency of the largest x peak.
    pub omega_x1: Option<f64>,
    /// Frequency of the largest y peak.
    pub omega_y1: Option<f64>,
    /// The `Omega^_c` candidate that gave the label (none when unknown).
    pub omega_c: Option<f64>,
    /// The job's number.
    pub job: usize,
    /// Start time of the window in the job's record.
    pub t_start: f64,
    /// Score of the matching signature (smaller is closer; none without a match).
    pub score: Option<f64>,
    /// What an unclassified window is (none for a labelled one).
    pub kind: Option<Kind>,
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
                kind: w.kind,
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
            "{},{},{},{},{},{},{},{},{},{}",
            fmt_float(r.h),
            fmt_float(r.v),
            r.label,
            opt(r.omega_x1),
            opt(r.omega_y1),
            opt(r.omega_c),
            r.job,
            fmt_float(r.t_start),
            opt(r.score),
            r.kind.map_or("", Kind::name)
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
    let fields = if header == HEADER {
        10
    } else if header == HEADER_9 {
        9
    } else {
        return Err(line_error(
            &name,
            1,
            format!("expected the header `{HEADER}`"),
        ));
    };
    let mut rows = Vec::new();
    for item in lines {
        let (n, line) = item?;
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != fields {
            return Err(line_error(
                &name,
                n,
                format!("{} fields, expected {fields}", f.len()),
            ));
        }
        let num = |s: &str, col: &str| -> Result<f64> {
            match s.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(line_error(
                    &name,
                    n,
                    format!("`{s}` in column {col} is not a finite number"),
                )),
            }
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
            kind: match f.get(9).map(|s| s.trim()) {
                None | Some("") => None,
                Some(k) => Some(
                    Kind::from_name(k)
                        .ok_or_else(|| line_error(&name, n, format!("unknown kind `{k}`")))?,
                ),
            },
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
                kind: None,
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
            Some("0.30000000000000004,0.0,meanders,0.3333333333333333,,0.99,3,12.5,,")
        );
        // A table without the `kind` column (before it was added) is read too.
        let old: String = text
            .lines()
            .map(|l| format!("{}\n", l.rsplit_once(',').unwrap().0))
            .collect();
        std::fs::write(&p, &old).unwrap();
        assert_eq!(read_rows(&p).unwrap(), rows);
        let text = text.replace("meanders", "zigzag");
        std::fs::write(&p, text).unwrap();
        let e = read_rows(&p).unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("zigzag"), "{e}");
        std::fs::remove_file(&p).ok();
    }
}
