//! Reading back the thread snapshots that [`crate::io::vtk`] writes: the points and
//! the point-data arrays of one `.vtp` file (ASCII `Float64` arrays, one polyline).

use crate::error::{Result, StitchError};
use std::collections::BTreeMap;
use std::path::Path;

/// The arrays of one snapshot file, by name (`"Points"` holds the positions),
/// flattened, with their component counts.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VtpArrays {
    /// `NumberOfPoints` of the piece.
    pub n_points: usize,
    /// `name -> (components, values)`.
    pub arrays: BTreeMap<String, (usize, Vec<f64>)>,
}

impl VtpArrays {
    /// The array `name` with `comp` components per point, or an error naming the file.
    pub fn get(&self, name: &str, comp: usize, file: &str) -> Result<&[f64]> {
        match self.arrays.get(name) {
            Some((c, v)) if *c == comp && v.len() == comp * self.n_points => Ok(v),
            Some((c, v)) => Err(parse_err(
                file,
                format!(
                    "array `{name}` has {} values of {c} components for {} points",
                    v.len(),
                    self.n_points
                ),
            )),
            None => Err(parse_err(file, format!("no array `{name}`"))),
        }
    }
}

fn parse_err(file: &str, reason: String) -> StitchError {
    StitchError::parse(file, reason)
}

fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    let len = tag[start..].find('"')?;
    Some(&tag[start..start + len])
}

/// Parse the text of a `.vtp` file (`file` names it in errors). Only `Float64`
/// arrays are read (the `Int64` connectivity of the single polyline is implied).
pub fn parse_vtp(text: &str, file: &str) -> Result<VtpArrays> {
    if !text.contains("type=\"PolyData\"") {
        return Err(parse_err(file, "not a VTK PolyData file".into()));
    }
    if !text.trim_end().ends_with("</VTKFile>") {
        return Err(parse_err(file, "truncated: no closing </VTKFile>".into()));
    }
    let piece = text
        .find("<Piece")
        .map(|i| &text[i..])
        .ok_or_else(|| parse_err(file, "no <Piece>".into()))?;
    let n_points = attr(piece.split('>').next().unwrap_or(""), "NumberOfPoints")
        .and_then(|v| v.parse::<usize>().ok())
        .ok_or_else(|| parse_err(file, "<Piece> without NumberOfPoints".into()))?;
    let mut out = VtpArrays {
        n_points,
        arrays: BTreeMap::new(),
    };
    for chunk in text.split("<DataArray").skip(1) {
        let Some(end_tag) = chunk.find('>') else {
            return Err(parse_err(file, "unterminated <DataArray>".into()));
        };
        let tag = &chunk[..end_tag];
        if attr(tag, "type") != Some("Float64") {
            continue;
        }
        let name = attr(tag, "Name").ok_or_else(|| parse_err(file, "unnamed DataArray".into()))?;
        let comp = attr(tag, "NumberOfComponents")
            .map_or(Some(1), |v| v.parse::<usize>().ok())
            .ok_or_else(|| parse_err(file, format!("array `{name}`: bad NumberOfComponents")))?;
        let body = &chunk[end_tag + 1..];
        let body = &body[..body
            .find("</DataArray>")
            .ok_or_else(|| parse_err(file, format!("array `{name}` is not closed")))?];
        let vals = body
            .split_ascii_whitespace()
            .map(|s| {
                s.parse::<f64>()
                    .map_err(|_| parse_err(file, format!("array `{name}`: `{s}` is not a number")))
            })
            .collect::<Result<Vec<f64>>>()?;
        out.arrays.insert(name.to_string(), (comp, vals));
    }
    Ok(out)
}

/// Read and parse one `.vtp` file.
pub fn read_vtp(path: &Path) -> Result<VtpArrays> {
    let text = std::fs::read_to_string(path).map_err(|e| StitchError::io(path, e))?;
    parse_vtp(&text, &path.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::vtk::{snapshot_fields, vtp_string};
    use crate::math::Vec3;
    use crate::thread::Thread;

    fn thread() -> Thread {
        let pos = (0..7)
            .map(|i| {
                let s = i as f64 * 0.1;
                Vec3::new(0.05 * (3.0 * s).cos(), 0.05 * (3.0 * s).sin(), 0.6 - s)
            })
            .collect();
        let mut th = Thread::from_polyline(pos, 0.01);
        for (i, v) in th.vel.iter_mut().enumerate() {
            *v = Vec3::new(0.1 * i as f64, -0.2, -1.0 - 0.3 * i as f64);
        }
        for (j, w) in th.spin.iter_mut().enumerate() {
            *w = 0.01 * j as f64 - 0.02;
        }
        th
    }

    #[test]
    fn round_trip_of_written_snapshot_is_exact() {
        let th = thread();
        let f = snapshot_fields(&th, 1.0, 1.0, 0.0);
        let text = vtp_string(&th, &f).unwrap();
        let a = parse_vtp(&text, "mem.vtp").unwrap();
        assert_eq!(a.n_points, 7);
        let pts = a.get("Points", 3, "mem.vtp").unwrap();
        let want: Vec<f64> = th.pos.iter().flat_map(|p| p.0).collect();
        assert_eq!(pts, &want[..]);
        let vel = a.get("velocity", 3, "mem.vtp").unwrap();
        let want: Vec<f64> = th.vel.iter().flat_map(|p| p.0).collect();
        assert_eq!(vel, &want[..]);
        assert_eq!(a.get("radius", 1, "mem.vtp").unwrap(), &f.radius[..]);
        assert_eq!(
            a.get("dissipation_bend", 1, "mem.vtp").unwrap(),
            &f.dissipation_bend[..]
        );
        assert!(a.get("no_such", 1, "mem.vtp").is_err());
        assert!(a.get("radius", 3, "mem.vtp").is_err());
    }

    #[test]
    fn bad_files_are_named_errors() {
        let e = parse_vtp("<VTKFile type=\"Collection\">", "x.vtp").unwrap_err();
        assert!(
            e.to_string().starts_with("x.vtp: not a VTK PolyData"),
            "{e}"
        );
        let th = thread();
        let text = vtp_string(&th, &snapshot_fields(&th, 1.0, 1.0, 0.0)).unwrap();
        let broken = text.replacen("e0 ", "e0 zz ", 1);
        let e = parse_vtp(&broken, "y.vtp").unwrap_err();
        assert!(e.to_string().contains("`zz` is not a number"), "{e}");
        for k in [3, 2, 1] {
            let cut = &text[..k * text.len() / 4];
            let e = parse_vtp(cut, "z.vtp").unwrap_err();
            assert!(e.to_string().contains("truncated"), "{e}");
        }
    }
}
