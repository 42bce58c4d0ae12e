//! The steady-coiling frequency `Omega^_c`: a constant, or a curve `coiling.csv`.
//!
//! `coiling.csv` has a header naming at least the columns `h` and `omega` (the columns
//! `radius`, `a1`, `direction` of the simulator's file are read if present; `direction`
//! groups the rows, and `a1`, the thread's radius at the contact point, is the width
//! against which the classifier measures a nearly planar motion: `a_contact` of a
//! `continuation.csv` serves the same way; `radius`, the coil's, is not used). Rows are grouped into *branches* by the value of `direction`
//! (e.g. `up` and `down` for H^ increasing and decreasing), or, without that column, of
//! `branch`; a file with neither is one branch. Each branch is sorted by `h` and
//! interpolated linearly. The `continuation.csv` of `stitch continuation` is read the
//! same way: its `branch` column numbers the parts of the curve between folds, and its
//! rows with `stable = 0` (the parts where `H^` decreases along the curve, which no
//! DVT ramp follows: docs/model.md, Steady coiling) are skipped, so that its candidates are the
//! stable coils that coexist at a height.
//! Every parse error names the file and the line: a header without `h` or `omega`, a
//! row with another number of fields, a value that is not a finite number, a
//! non-positive `h` or `omega`, a height given twice in one branch.
//!
//! **Rule for several branches.** At a given `H^`, every branch whose `h` range covers
//! it gives a candidate `Omega^_c` (in file order of first appearance); if no branch
//! covers it, the branch whose range is nearest gives its end value (clamped, no
//! extrapolation). The classifier tries every candidate and keeps the one that yields
//! the best-matching signature (in the hysteretic range the thread is on *one* of the
//! branches; averaging them would give a frequency on neither). When no candidate gives
//! a recognised pattern, the first candidate is reported.

use crate::error::{Result, StitchError};
use std::io::BufRead;
use std::path::Path;

/// One branch of the coiling curve: `(h, omega)` sorted by `h`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Branch {
    /// Value of the `direction` column (empty if absent).
    pub direction: String,
    /// Points `(h, omega)` sorted by increasing `h`.
    pub points: Vec<(f64, f64)>,
    /// Points `(h, a1)`, the thread's radius at the contact point, sorted by
    /// increasing `h` (empty when the file has no `a1` or `a_contact` column).
    #[serde(skip)]
    pub contact_radius: Vec<(f64, f64)>,
}

impl Branch {
    fn range(&self) -> (f64, f64) {
        (self.points[0].0, self.points[self.points.len() - 1].0)
    }

    /// Linear interpolation, clamped to the end values outside the range.
    pub fn at(&self, h: f64) -> f64 {
        interpolate(&self.points, h)
    }

    /// The thread's radius at the contact point at `h` (interpolated as
    /// [`Branch::at`]), if the file gives it.
    pub fn contact_radius_at(&self, h: f64) -> Option<f64> {
        (!self.contact_radius.is_empty()).then(|| interpolate(&self.contact_radius, h))
    }
}

/// Linear interpolation in `p` (sorted by its first coordinate, not empty), clamped
/// to the end values outside its range.
fn interpolate(p: &[(f64, f64)], h: f64) -> f64 {
    if h <= p[0].0 {
        return p[0].1;
    }
    if h >= p[p.len() - 1].0 {
        return p[p.len() - 1].1;
    }
    let i = p.partition_point(|q| q.0 <= h).clamp(1, p.len() - 1);
    let (h0, w0) = p[i - 1];
    let (h1, w1) = p[i];
    if h1 > h0 {
        w0 + (w1 - w0) * (h - h0) / (h1 - h0)
    } else {
        w0
    }
}

/// A coiling curve `Omega^_c(H^)`, possibly multivalued.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CoilingCurve {
    /// Branches in order of first appearance in the file.
    pub branches: Vec<Branch>,
}

impl CoilingCurve {
    /// Read `coiling.csv`.
    pub fn read_csv(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        Self::from_reader(crate::io::open_reader(path)?, &path.display().to_string())
    }

    /// Parse from a reader; `name` is used in error messages.
    pub fn from_reader<R: BufRead>(reader: R, name: &str) -> Result<Self> {
        let perr = |line: usize, reason: String| crate::io::line_error(name, line, reason);
        // Columns of `h`, `omega`, the grouping column, `stable`, the thread's radius
        // at the contact point; number of fields.
        type Columns = (
            usize,
            usize,
            Option<usize>,
            Option<usize>,
            Option<usize>,
            usize,
        );
        let mut cols: Option<Columns> = None;
        let mut branches: Vec<Branch> = Vec::new();
        for item in crate::io::data_lines(reader, name) {
            let (lineno, line) = item?;
            let line = line.as_str();
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            let Some((ih, iw, id, is, ia, nf)) = cols else {
                let find = |c: &str| fields.iter().position(|f| *f == c);
                let (Some(ih), Some(iw)) = (find("h"), find("omega")) else {
                    return Err(perr(
                        lineno,
                        format!("header `{line}` must name columns `h` and `omega`"),
                    ));
                };
                let group = find("direction").or_else(|| find("branch"));
                let radius = find("a1").or_else(|| find("a_contact"));
                cols = Some((ih, iw, group, find("stable"), radius, fields.len()));
                continue;
            };
            if fields.len() != nf {
                return Err(perr(
                    lineno,
                    format!("expected {nf} fields, found {}", fields.len()),
                ));
            }
            let num = |k: usize, c: &str| -> Result<f64> {
                let s = fields[k];
                match s.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(perr(
                        lineno,
                        format!("column `{c}`: `{s}` is not a finite number"),
                    )),
                }
            };
            if let Some(k) = is
                && num(k, "stable")? == 0.0
            {
                continue;
            }
            let h = num(ih, "h")?;
            let w = num(iw, "omega")?;
            if w <= 0.0 {
                return Err(perr(lineno, format!("omega = {w} must be positive")));
            }
            if h <= 0.0 {
                return Err(perr(lineno, format!("h = {h} must be positive")));
            }
            let a1 = match ia {
                Some(k) => {
                    let a = num(k, "a1")?;
                    (a > 0.0).then_some(a)
                }
                None => None,
            };
            let dir = id.map_or("", |k| fields[k]).to_string();
            match branches.iter_mut().find(|b| b.direction == dir) {
                Some(b) if b.points.iter().any(|p| p.0 == h) => {
                    return Err(perr(
                        lineno,
                        format!(
                            "h = {h} appears twice in branch `{dir}` (one omega per height \
                             and branch)"
                        ),
                    ));
                }
                Some(b) => {
                    b.points.push((h, w));
                    b.contact_radius.extend(a1.map(|a| (h, a)));
                }
                None => branches.push(Branch {
                    direction: dir,
                    points: vec![(h, w)],
                    contact_radius: a1.map(|a| (h, a)).into_iter().collect(),
                }),
            }
        }
        if branches.is_empty() {
            return Err(StitchError::parse(
                name.to_string(),
                "no data rows (expected a header with `h,omega` and rows)",
            ));
        }
        for b in &mut branches {
            b.points.sort_by(|p, q| p.0.total_cmp(&q.0));
            b.contact_radius.sort_by(|p, q| p.0.total_cmp(&q.0));
        }
        Ok(CoilingCurve { branches })
    }

    /// Candidate `Omega^_c` at `h` (see the module documentation for the rule).
    pub fn candidates(&self, h: f64) -> Vec<f64> {
        self.branches_at(h).iter().map(|b| b.at(h)).collect()
    }

    /// The thread's radius at the contact point at `h`: the smallest over the
    /// branches that give the candidates (the branches' radii at one height differ by
    /// about 1 %), `None` when the file has no `a1` (or `a_contact`) column.
    pub fn contact_radius(&self, h: f64) -> Option<f64> {
        self.branches_at(h)
            .iter()
            .filter_map(|b| b.contact_radius_at(h))
            .reduce(f64::min)
    }

    /// The branches whose `h` range covers `h`, or the nearest one.
    fn branches_at(&self, h: f64) -> Vec<&Branch> {
        let covering: Vec<&Branch> = self
            .branches
            .iter()
            .filter(|b| {
                let (lo, hi) = b.range();
                h >= lo && h <= hi
            })
            .collect();
        if !covering.is_empty() {
            return covering;
        }
        let dist = |b: &Branch| {
            let (lo, hi) = b.range();
            if h < lo { lo - h } else { h - hi }
        };
        self.branches
            .iter()
            .min_by(|a, b| dist(a).total_cmp(&dist(b)))
            .into_iter()
            .collect()
    }
}

/// Where `Omega^_c` comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum OmegaC {
    /// A constant.
    Constant(f64),
    /// A coiling curve, interpolated at each window's mean `H^`.
    Curve(CoilingCurve),
    /// Unknown: the classifier skips the lock to `Omega^_c`.
    Unknown,
}

impl OmegaC {
    /// Candidate values at fall height `h` (empty when unknown).
    pub fn candidates(&self, h: f64) -> Vec<f64> {
        match self {
            OmegaC::Constant(w) => vec![*w],
            OmegaC::Curve(c) => c.candidates(h),
            OmegaC::Unknown => Vec::new(),
        }
    }

    /// The thread's radius at the contact point at `h`, when a coiling curve gives
    /// it ([`CoilingCurve::contact_radius`]).
    pub fn contact_radius(&self, h: f64) -> Option<f64> {
        match self {
            OmegaC::Curve(c) => c.contact_radius(h),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn branches_and_interpolation() {
        let csv = "h,omega,radius,a1,direction\n1.0,1.0,0.1,0,up\n2.0,2.0,0.1,0,up\n\
                   1.2,1.1,0.1,0,down\n1.5,2.2,0.1,0,down\n";
        let c = CoilingCurve::from_reader(csv.as_bytes(), "c.csv").unwrap();
        assert_eq!(c.branches.len(), 2);
        assert_eq!(c.candidates(1.5), vec![1.5, 2.2]);
        assert_eq!(c.candidates(1.1), vec![1.1]);
        assert_eq!(c.candidates(0.5), vec![1.0]);
        assert_eq!(c.candidates(3.0), vec![2.0]);
        let e = CoilingCurve::from_reader("h,omega\n1,x\n".as_bytes(), "c.csv").unwrap_err();
        assert!(e.to_string().contains("line 2"));
        assert!(CoilingCurve::from_reader("a,b\n".as_bytes(), "c").is_err());
        assert!(CoilingCurve::from_reader("h,omega\n".as_bytes(), "c").is_err());
        assert!(OmegaC::Unknown.candidates(1.0).is_empty());
        // No radius where the file gives none (a1 = 0).
        assert_eq!(c.contact_radius(1.5), None);
        let csv = "h,omega,radius,a1,direction\n1.0,1.0,0.1,0.008,up\n2.0,2.0,0.1,0.006,up\n\
                   1.2,1.1,0.1,0.0071,down\n1.5,2.2,0.1,0.0065,down\n";
        let c = OmegaC::Curve(CoilingCurve::from_reader(csv.as_bytes(), "c.csv").unwrap());
        // Up gives 0.007 at 1.5, down 0.0065: the smaller; outside, the nearest.
        assert!((c.contact_radius(1.5).unwrap() - 0.0065).abs() < 1e-15);
        assert!((c.contact_radius(1.1).unwrap() - 0.0078).abs() < 1e-15);
        assert_eq!(c.contact_radius(3.0), Some(0.006));
        assert_eq!(OmegaC::Constant(1.0).contact_radius(1.0), None);
    }

    #[test]
    fn continuation_files_give_their_stable_branches() {
        // Branch 0 up to a fold, the unstable branch 1 back, branch 2 beyond.
        let csv = "h,omega,radius,length,u_contact,a_contact,branch,fold,stable\n\
                   1.0,1.0,0.1,1,0,0,0,0,1\n1.3,1.1,0.1,1,0,0,0,0,1\n1.4,1.2,0.1,1,0,0,0,1,1\n\
                   1.3,1.5,0.1,1,0,0,1,0,0\n1.2,1.8,0.1,1,0,0,1,1,0\n\
                   1.25,1.9,0.1,1,0,0,2,0,1\n1.6,2.2,0.1,1,0,0,2,0,1\n";
        let c = CoilingCurve::from_reader(csv.as_bytes(), "continuation.csv").unwrap();
        assert_eq!(c.branches.len(), 2);
        // `a_contact` (all 0 here) gives no radius.
        assert_eq!(c.contact_radius(1.3), None);
        assert_eq!(c.branches[0].direction, "0");
        assert_eq!(c.branches[1].direction, "2");
        let w = c.candidates(1.3);
        assert_eq!(w.len(), 2);
        assert!(
            (w[0] - 1.1).abs() < 1e-12 && (w[1] - 1.9 - 0.3 * 0.05 / 0.35).abs() < 1e-9,
            "{w:?}"
        );
        assert_eq!(c.candidates(1.1).len(), 1);
        let e = CoilingCurve::from_reader("h,omega,stable\n1,1,x\n".as_bytes(), "c").unwrap_err();
        assert!(e.to_string().contains("stable"), "{e}");
    }
}
