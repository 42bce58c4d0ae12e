//! Thread snapshots as VTK XML PolyData (`.vtp`) and a ParaView time-series
//! collection (`.pvd`).
//!
//! Each `.vtp` holds the centre-line as one polyline cell through all vertices
//! (vertex 0 at the nozzle) with point data, all dimensionless:
//!
//! | array                 | components | meaning                                            |
//! |-----------------------|-----------:|----------------------------------------------------|
//! | `velocity`            | 3          | vertex velocity `u_i`                              |
//! | `radius`              | 1          | mean of the adjacent edges' radii `sqrt(A/pi)`     |
//! | `lagrangian`          | 1          | Lagrangian coordinate (emitted volume upstream)    |
//! | `spin`                | 1          | mean of the adjacent edges' spin velocities `w`    |
//! | `dissipation_stretch` | 1          | stretching dissipation per unit length             |
//! | `dissipation_bend`    | 1          | bending dissipation per unit length                |
//! | `dissipation_twist`   | 1          | twisting (+ spin regulariser) per unit length      |
//! | `dissipation_total`   | 1          | sum of the three                                   |
//!
//! The dissipation densities are averaged so that `sum_i lbar_i d_i` (with `lbar_i`
//! the Voronoi length) is exactly the mode's total `D` of
//! [`Model::dissipation`](crate::model::Model::dissipation).
//! Values are written as ASCII with Rust's shortest round-trip formatting, so files
//! are deterministic and bit-exact; non-finite values are refused (VTK's ASCII
//! reader cannot parse them).

use crate::error::{Result, StitchError};
use crate::model::{bend_twist, stretch};
use crate::thread::{Geometry, Thread};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Per-vertex fields written with a snapshot (all of length `n_vertices`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SnapshotFields {
    /// Mean radius of the adjacent edges.
    pub radius: Vec<f64>,
    /// Mean spin velocity of the adjacent edges.
    pub spin: Vec<f64>,
    /// Stretching dissipation per unit length (edge densities averaged to vertices,
    /// weighted by edge length).
    pub dissipation_stretch: Vec<f64>,
    /// Bending dissipation per unit length (zero at the two ends).
    pub dissipation_bend: Vec<f64>,
    /// Twisting dissipation per unit length, including the spin regulariser.
    pub dissipation_twist: Vec<f64>,
}

/// Average per-edge values to vertices: ends copy their edge; interior vertices take
/// the plain mean, or the length-weighted mean when `len` is given.
fn edge_to_vertex(edge: &[f64], len: Option<&[f64]>, n: usize) -> Vec<f64> {
    let ne = edge.len();
    (0..n)
        .map(|i| match (i > 0 && i - 1 < ne, i < ne) {
            (true, true) => match len {
                Some(l) => (edge[i - 1] * l[i - 1] + edge[i] * l[i]) / (l[i - 1] + l[i]),
                None => 0.5 * (edge[i - 1] + edge[i]),
            },
            (true, false) => edge[i - 1],
            (false, true) => edge[i],
            (false, false) => 0.0,
        })
        .collect()
}

/// Compute the snapshot fields of `th` at its current velocities, for viscosity
/// `model_mu`, twist factor `c_t` and spin regulariser `eps` (the fields of
/// [`Model`](crate::model::Model) of the same names).
///
/// Stretching and bending/twisting densities come from [`stretch::density`] and
/// [`bend_twist::density`]; the latter has no regulariser term, so its per-unit-length
/// share `eps mu Ibar_i (w^i - w^{i-1})^2 / lbar_i^2` is added to the twist here.
pub fn snapshot_fields(
    th: &Thread,
    model_mu: f64,
    twist_factor: f64,
    spin_penalty: f64,
) -> SnapshotFields {
    let n = th.n_vertices();
    let ne = th.n_edges();
    if n < 2 || ne + 1 != n {
        return SnapshotFields {
            radius: vec![0.0; n],
            spin: vec![0.0; n],
            dissipation_stretch: vec![0.0; n],
            dissipation_bend: vec![0.0; n],
            dissipation_twist: vec![0.0; n],
        };
    }
    let g = Geometry::new(th);
    let mut q = Vec::new();
    th.pack_q(&mut q);
    let edge_radius: Vec<f64> = (0..ne).map(|j| g.radius(j)).collect();
    let mut ds = Vec::new();
    stretch::density(model_mu, th, &g, &q, &mut ds);
    let (mut db, mut dt) = (Vec::new(), Vec::new());
    bend_twist::density(model_mu, twist_factor, th, &g, &q, &mut db, &mut dt);
    if spin_penalty != 0.0 {
        for i in 1..n - 1 {
            let dw = th.spin[i] - th.spin[i - 1];
            let lbar = g.vor[i];
            dt[i] += spin_penalty * model_mu * g.ibar(i) * dw * dw / (lbar * lbar);
        }
    }
    SnapshotFields {
        radius: edge_to_vertex(&edge_radius, None, n),
        spin: edge_to_vertex(&th.spin, None, n),
        dissipation_stretch: edge_to_vertex(&ds, Some(&g.len), n),
        dissipation_bend: db,
        dissipation_twist: dt,
    }
}

fn check_finite(name: &str, vals: &[f64]) -> Result<()> {
    match vals.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(StitchError::invalid(
            name,
            format!("non-finite value {} at vertex {i}", vals[i]),
        )),
        None => Ok(()),
    }
}

fn push_array(out: &mut String, name: &str, ncomp: usize, vals: &[f64]) {
    let _ = writeln!(
        out,
        "        <DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"{ncomp}\" format=\"ascii\">"
    );
    for chunk in vals.chunks(ncomp.max(1) * 6) {
        out.push_str("          ");
        let parts: Vec<String> = chunk.iter().map(|v| format!("{v:e}")).collect();
        out.push_str(&parts.join(" "));
        out.push('\n');
    }
    out.push_str("        </DataArray>\n");
}

/// The text of the `.vtp` file for `th` with `fields` (see the module docs).
pub fn vtp_string(th: &Thread, fields: &SnapshotFields) -> Result<String> {
    let n = th.n_vertices();
    let lag = if th.lag.len() == n {
        th.lag.clone()
    } else {
        vec![0.0; n]
    };
    let total: Vec<f64> = (0..n)
        .map(|i| {
            fields.dissipation_stretch[i] + fields.dissipation_bend[i] + fields.dissipation_twist[i]
        })
        .collect();
    let flat = |v: &[crate::math::Vec3]| v.iter().flat_map(|p| p.0).collect::<Vec<f64>>();
    let points = flat(&th.pos);
    let vel = if th.vel.len() == n {
        flat(&th.vel)
    } else {
        vec![0.0; 3 * n]
    };
    let scalars: [(&str, &[f64]); 7] = [
        ("radius", &fields.radius),
        ("lagrangian", &lag),
        ("spin", &fields.spin),
        ("dissipation_stretch", &fields.dissipation_stretch),
        ("dissipation_bend", &fields.dissipation_bend),
        ("dissipation_twist", &fields.dissipation_twist),
        ("dissipation_total", &total),
    ];
    for (name, v) in scalars {
        if v.len() != n {
            return Err(StitchError::invalid(
                name,
                format!("{} values for {n} vertices", v.len()),
            ));
        }
        check_finite(name, v)?;
    }
    check_finite("position", &points)?;
    check_finite("velocity", &vel)?;

    let nlines = usize::from(n >= 2);
    let mut s = String::with_capacity(400 + 30 * 12 * n);
    s.push_str("<?xml version=\"1.0\"?>\n");
    s.push_str(
        "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n",
    );
    s.push_str("  <PolyData>\n");
    let _ = writeln!(
        s,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"0\" NumberOfLines=\"{nlines}\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    s.push_str("      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n");
    push_array(&mut s, "velocity", 3, &vel);
    for (name, v) in scalars {
        push_array(&mut s, name, 1, v);
    }
    s.push_str("      </PointData>\n      <Points>\n");
    push_array(&mut s, "Points", 3, &points);
    s.push_str("      </Points>\n      <Lines>\n");
    s.push_str("        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    if nlines == 1 {
        let ids: Vec<String> = (0..n).map(|i| i.to_string()).collect();
        for chunk in ids.chunks(20) {
            let _ = writeln!(s, "          {}", chunk.join(" "));
        }
    }
    s.push_str("        </DataArray>\n");
    s.push_str("        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    if nlines == 1 {
        let _ = writeln!(s, "          {n}");
    }
    s.push_str("        </DataArray>\n      </Lines>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
    Ok(s)
}

/// Write a snapshot of `th` with `fields` as a VTK XML PolyData file.
pub fn write_vtp(path: &Path, th: &Thread, fields: &SnapshotFields) -> Result<()> {
    let s = vtp_string(th, fields)?;
    std::fs::write(path, s).map_err(|e| StitchError::io(path, e))
}

fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

fn xml_unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

/// A ParaView collection (`.pvd`) listing `(time, file)` pairs. The file is
/// rewritten in full on each append (through a temporary file and a rename), so an
/// interrupted run always leaves a valid collection of the snapshots written so far.
#[derive(Clone, Debug)]
pub struct PvdWriter {
    path: PathBuf,
    entries: Vec<(f64, String)>,
}

impl PvdWriter {
    /// Start a new collection at `path` and write it (empty) right away.
    pub fn create(path: &Path) -> Result<Self> {
        let w = PvdWriter {
            path: path.to_path_buf(),
            entries: Vec::new(),
        };
        w.flush()?;
        Ok(w)
    }

    /// Re-open a collection written by this type (to continue a resumed run); a
    /// missing file gives an empty collection.
    pub fn open(path: &Path) -> Result<Self> {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Self::create(path),
            Err(e) => return Err(StitchError::io(path, e)),
        };
        let entries =
            parse_pvd(&text).map_err(|reason| StitchError::parse(path.display(), reason))?;
        Ok(PvdWriter {
            path: path.to_path_buf(),
            entries,
        })
    }

    /// The collection's own path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The `(time, file)` entries so far, file names relative to the `.pvd`.
    pub fn entries(&self) -> &[(f64, String)] {
        &self.entries
    }

    /// Drop the entries after `time` (a resumed run writes them again) and rewrite
    /// the collection.
    pub fn truncate_after(&mut self, time: f64) -> Result<()> {
        let keep = self.entries.partition_point(|e| e.0 <= time);
        if keep < self.entries.len() {
            self.entries.truncate(keep);
            self.flush()?;
        }
        Ok(())
    }

    /// Add a dataset at `time` (`file` relative to the `.pvd`'s directory) and
    /// rewrite the collection.
    pub fn append(&mut self, time: f64, file: &str) -> Result<()> {
        if !time.is_finite() {
            return Err(StitchError::invalid(
                "time",
                format!("{time} is not finite"),
            ));
        }
        self.entries.push((time, file.to_string()));
        self.flush()
    }

    /// Write `th` as the next snapshot `<stem>_<index:06>.vtp` beside the `.pvd`
    /// (stem = the `.pvd`'s file stem) and append it at `time`. Returns its path.
    pub fn write_snapshot(
        &mut self,
        time: f64,
        th: &Thread,
        fields: &SnapshotFields,
    ) -> Result<PathBuf> {
        let stem = self
            .path
            .file_stem()
            .map_or_else(|| "snapshot".into(), |s| s.to_string_lossy().into_owned());
        let name = format!("{stem}_{:06}.vtp", self.entries.len());
        let dir = self.path.parent().unwrap_or(Path::new(""));
        let file = dir.join(&name);
        write_vtp(&file, th, fields)?;
        self.append(time, &name)?;
        Ok(file)
    }

    /// The text of the collection.
    pub fn to_xml(&self) -> String {
        let mut s = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (t, f) in &self.entries {
            let _ = writeln!(
                s,
                "    <DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{}\"/>",
                xml_escape(f)
            );
        }
        s.push_str("  </Collection>\n</VTKFile>\n");
        s
    }

    fn flush(&self) -> Result<()> {
        let mut tmp = self.path.clone().into_os_string();
        tmp.push(".tmp");
        let tmp = PathBuf::from(tmp);
        std::fs::write(&tmp, self.to_xml()).map_err(|e| StitchError::io(&tmp, e))?;
        std::fs::rename(&tmp, &self.path).map_err(|e| StitchError::io(&self.path, e))
    }
}

fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    let len = tag[start..].find('"')?;
    Some(&tag[start..start + len])
}

/// Parse the `(timestep, file)` pairs of a `.pvd` collection.
fn parse_pvd(text: &str) -> std::result::Result<Vec<(f64, String)>, String> {
    if !text.contains("type=\"Collection\"") {
        return Err("not a VTK collection file".into());
    }
    let mut out = Vec::new();
    for piece in text.split("<DataSet").skip(1) {
        let tag = piece.split("/>").next().unwrap_or("");
        let t = attr(tag, "timestep")
            .and_then(|v| v.parse::<f64>().ok())
            .ok_or("DataSet without a numeric timestep")?;
        let f = attr(tag, "file").ok_or("DataSet without a file")?;
        out.push((t, xml_unescape(f)));
    }
    Ok(out)
}

#[cfg(test)]
#[path = "vtk_tests.rs"]
mod tests;
