//! The contact-point record `contact.csv`: the only thing the analysis needs from a
//! simulation, a synthetic model or a laboratory measurement.
//!
//! Format: a header line naming the columns `t,x,y,h,v` (any order; extra columns are
//! ignored), then one row per sample:
//!
//! * `t` — dimensionless time, uniformly sampled, strictly increasing;
//! * `x`, `y` — contact point in the nozzle frame, `x` along the belt motion, `y`
//!   transverse;
//! * `h` — current fall height `H^`, `v` — current belt speed `V^` (may be constant).
//!
//! Blank lines and lines starting with `#` are skipped. Every parse error names the
//! file and the 1-based line number.

use crate::error::{Result, StitchError};
use std::io::{BufRead, BufWriter, Write};
use std::path::Path;

/// Column names of a contact record, in the order [`ContactRecord::write_csv`] writes them.
pub const COLUMNS: [&str; 5] = ["t", "x", "y", "h", "v"];

/// Largest relative deviation of one time step from the mean step that still counts as
/// uniform sampling (absorbs the rounding of times printed with ~6 significant digits).
pub const UNIFORM_TOLERANCE: f64 = 1e-3;

/// A contact-point record: equal-length columns, one entry per sample.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ContactRecord {
    /// Time.
    pub t: Vec<f64>,
    /// Longitudinal position of the contact point (along the belt motion), nozzle frame.
    pub x: Vec<f64>,
    /// Transverse position of the contact point, nozzle frame.
    pub y: Vec<f64>,
    /// Fall height `H^` at each sample.
    pub h: Vec<f64>,
    /// Belt speed `V^` at each sample.
    pub v: Vec<f64>,
}

impl ContactRecord {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when the record has no sample.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The samples `range` (clamped to the record) as a record of their own.
    pub fn slice(&self, range: std::ops::Range<usize>) -> ContactRecord {
        let end = range.end.min(self.len());
        let r = range.start.min(end)..end;
        ContactRecord {
            t: self.t[r.clone()].to_vec(),
            x: self.x[r.clone()].to_vec(),
            y: self.y[r.clone()].to_vec(),
            h: self.h[r.clone()].to_vec(),
            v: self.v[r].to_vec(),
        }
    }

    /// Append one sample.
    pub fn push(&mut self, t: f64, x: f64, y: f64, h: f64, v: f64) {
        self.t.push(t);
        self.x.push(x);
        self.y.push(y);
        self.h.push(h);
        self.v.push(v);
    }

    /// Check that all columns have the same length and every value is finite.
    pub fn validate(&self) -> Result<()> {
        let n = self.t.len();
        for (name, col) in COLUMNS.iter().zip(self.columns()) {
            if col.len() != n {
                return Err(StitchError::invalid(
                    "contact record",
                    format!("column `{name}` has {} entries, `t` has {n}", col.len()),
                ));
            }
            if let Some(i) = col.iter().position(|v| !v.is_finite()) {
                return Err(StitchError::invalid(
                    "contact record",
                    format!("column `{name}` sample {i} is not finite"),
                ));
            }
        }
        Ok(())
    }

    fn columns(&self) -> [&Vec<f64>; 5] {
        [&self.t, &self.x, &self.y, &self.h, &self.v]
    }

    /// The uniform sampling step `dt = (t_last - t_first) / (n - 1)`.
    ///
    /// Errors if there are fewer than two samples, if `t` is not strictly increasing, or
    /// if any step `t_i - t_{i-1}` deviates from the first step by more than
    /// [`UNIFORM_TOLERANCE`] relative (the error names the first such line).
    pub fn uniform_dt(&self) -> Result<f64> {
        let n = self.t.len();
        if n < 2 {
            return Err(StitchError::invalid(
                "contact record",
                format!("{n} sample(s): at least two are needed to define the time step"),
            ));
        }
        let dt = (self.t[n - 1] - self.t[0]) / (n - 1) as f64;
        if !dt.is_finite() || dt <= 0.0 {
            return Err(StitchError::invalid(
                "contact record",
                "time `t` is not increasing",
            ));
        }
        let first = self.t[1] - self.t[0];
        for i in 1..n {
            let step = self.t[i] - self.t[i - 1];
            if (step - first).abs() > UNIFORM_TOLERANCE * first.abs()
                || step.is_nan()
                || step <= 0.0
            {
                return Err(StitchError::invalid(
                    "contact record",
                    format!(
                        "non-uniform sampling at data line {} (t = {}): step {step:.6e} differs \
                         from the first step {first:.6e}; resample the record uniformly",
                        i + 2,
                        self.t[i]
                    ),
                ));
            }
        }
        Ok(dt)
    }

    /// Read a record from a CSV file (see the module documentation for the format).
    pub fn read_csv(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        Self::from_reader(crate::io::open_reader(path)?, &path.display().to_string())
    }

    /// Parse a record from any reader; `name` is used in error messages.
    pub fn from_reader<R: BufRead>(reader: R, name: &str) -> Result<Self> {
        let perr = |line: usize, reason: String| crate::io::line_error(name, line, reason);
        let mut rec = ContactRecord::default();
        let mut index: Option<[usize; 5]> = None;
        let mut ncols = 0;
        for item in crate::io::data_lines(reader, name) {
            let (lineno, line) = item?;
            let line = line.as_str();
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            let Some(idx) = index else {
                let mut idx = [usize::MAX; 5];
                for (k, col) in COLUMNS.iter().enumerate() {
                    match fields.iter().position(|f| f == col) {
                        Some(p) => idx[k] = p,
                        None => {
                            return Err(perr(
                                lineno,
                                format!(
                                    "header `{line}` lacks column `{col}` (expected `t,x,y,h,v`)"
                                ),
                            ));
                        }
                    }
                }
                ncols = fields.len();
                index = Some(idx);
                continue;
            };
            if fields.len() != ncols {
                return Err(perr(
                    lineno,
                    format!(
                        "expected {ncols} fields, found {} (truncated or malformed row)",
                        fields.len()
                    ),
                ));
            }
            let mut vals = [0.0; 5];
            for (k, &p) in idx.iter().enumerate() {
                let s = fields[p];
                let v: f64 = s.parse().map_err(|_| {
                    perr(
                        lineno,
                        format!("column `{}`: `{s}` is not a number", COLUMNS[k]),
                    )
                })?;
                if !v.is_finite() {
                    return Err(perr(
                        lineno,
                        format!("column `{}`: `{s}` is not finite", COLUMNS[k]),
                    ));
                }
                vals[k] = v;
            }
            rec.push(vals[0], vals[1], vals[2], vals[3], vals[4]);
        }
        if index.is_none() {
            return Err(StitchError::parse(
                name.to_string(),
                "empty file: expected a header `t,x,y,h,v` and data rows",
            ));
        }
        if rec.is_empty() {
            return Err(StitchError::parse(
                name.to_string(),
                "no data rows after the header",
            ));
        }
        Ok(rec)
    }

    /// Write the record as CSV (header `t,x,y,h,v`, every value by
    /// [`fmt_float`](crate::io::fmt_float): shortest round-trip decimals, `0.0` not `0`).
    pub fn write_csv(&self, path: impl AsRef<Path>) -> Result<()> {
        self.append_csv(path, 0)
    }

    /// Write samples `from..` to `path`: the whole file (header included) when `from`
    /// is 0, else appended to a file that holds the first `from` samples. Lets a run
    /// save its record with every checkpoint without rewriting what is already saved.
    pub fn append_csv(&self, path: impl AsRef<Path>, from: usize) -> Result<()> {
        let path = path.as_ref();
        self.validate()?;
        let file = if from == 0 {
            std::fs::File::create(path)
        } else {
            std::fs::OpenOptions::new().append(true).open(path)
        }
        .map_err(|e| StitchError::io(path, e))?;
        let mut w = BufWriter::new(file);
        let io = |e| StitchError::io(path, e);
        if from == 0 {
            writeln!(w, "{}", COLUMNS.join(",")).map_err(io)?;
        }
        for i in from..self.len() {
            let f = crate::io::fmt_float;
            writeln!(
                w,
                "{},{},{},{},{}",
                f(self.t[i]),
                f(self.x[i]),
                f(self.y[i]),
                f(self.h[i]),
                f(self.v[i])
            )
            .map_err(io)?;
        }
        w.flush().map_err(io)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> Result<ContactRecord> {
        ContactRecord::from_reader(s.as_bytes(), "test.csv")
    }

    #[test]
    fn round_trip() {
        let mut r = ContactRecord::default();
        for i in 0..10 {
            let t = i as f64 * 0.1;
            r.push(t, t.sin(), t.cos() / 3.0, 1.0, 0.0);
        }
        let dir = std::env::temp_dir().join(format!("stitch_record_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("contact.csv");
        r.write_csv(&p).unwrap();
        let back = ContactRecord::read_csv(&p).unwrap();
        assert_eq!(r, back);
        // Whole and zero values are written as floats, so that a constant column
        // (`v = 0`) is not read as integers.
        let text = std::fs::read_to_string(&p).unwrap();
        assert_eq!(
            text.lines().nth(1),
            Some("0.0,0.0,0.3333333333333333,1.0,0.0")
        );
        assert!(
            text.lines()
                .skip(1)
                .all(|l| l.split(',').all(|f| f.contains('.'))),
            "{text}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn errors_name_the_line() {
        let e = parse("t,x,y,h,v\n0,0,0,1,0\n0.1,0,0\n").unwrap_err();
        assert!(e.to_string().contains("line 3"), "{e}");
        let e = parse("t,x,y,h,v\n0,0,0,1,0\n0.1,a,0,1,0\n").unwrap_err();
        assert!(e.to_string().contains("line 3") && e.to_string().contains("`x`"));
        let e = parse("t,x,y,v\n").unwrap_err();
        assert!(e.to_string().contains("line 1") && e.to_string().contains("`h`"));
        assert!(parse("").unwrap_err().to_string().contains("empty"));
        assert!(
            parse("t,x,y,h,v\n")
                .unwrap_err()
                .to_string()
                .contains("no data")
        );
        let e = parse("t,x,y,h,v\n0,0,0,1,0\n0.1,nan,0,1,0\n").unwrap_err();
        assert!(e.to_string().contains("not finite"));
    }

    #[test]
    fn columns_any_order_and_comments() {
        let r = parse("# comment\nv,h,y,x,t,extra\n\n1,2,3,4,5,6\n").unwrap();
        assert_eq!(
            (r.t[0], r.x[0], r.y[0], r.h[0], r.v[0]),
            (5.0, 4.0, 3.0, 2.0, 1.0)
        );
    }

    #[test]
    fn sampling_checks() {
        let r = parse("t,x,y,h,v\n0,0,0,1,0\n0.1,0,0,1,0\n0.2,0,0,1,0\n").unwrap();
        assert!((r.uniform_dt().unwrap() - 0.1).abs() < 1e-15);
        let r = parse("t,x,y,h,v\n0,0,0,1,0\n0.1,0,0,1,0\n0.3,0,0,1,0\n").unwrap();
        let e = r.uniform_dt().unwrap_err().to_string();
        assert!(e.contains("non-uniform") && e.contains("line 4"), "{e}");
        let r = parse("t,x,y,h,v\n0,0,0,1,0\n").unwrap();
        assert!(r.uniform_dt().is_err());
        let r = parse("t,x,y,h,v\n1,0,0,1,0\n0,0,0,1,0\n").unwrap();
        assert!(
            r.uniform_dt()
                .unwrap_err()
                .to_string()
                .contains("increasing")
        );
    }
}
