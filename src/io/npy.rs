//! NumPy `.npy` arrays of `f64` (format version 1.0, little-endian `<f8`, C order).
//!
//! The format is hand-written rather than taken from `npyz` or `ndarray-npy`: the
//! subset needed here (one dtype, one or two dimensions, C order) is a few dozen
//! lines, fully specified by NumPy's `numpy.lib.format` documentation, and a crate
//! would bring generic dtype machinery (and, for `ndarray-npy`, `ndarray` itself)
//! into the build for no gain. The layout written is
//!
//! ```text
//! b"\x93NUMPY" 0x01 0x00 <header_len: u16 LE> <header> <data: f64 LE, row-major>
//! header = "{'descr': '<f8', 'fortran_order': False, 'shape': (r, c), }" + spaces + "\n"
//! ```
//!
//! with the header padded by spaces so that the data starts at a multiple of 64
//! bytes. The reader accepts what this module writes, plus version 2.0/3.0 headers
//! (4-byte length) and any dimensionality, as long as the dtype is `<f8` in C order.

use crate::error::{Result, StitchError};
use std::path::Path;

/// The 6-byte magic string that opens every `.npy` file.
pub const MAGIC: &[u8; 6] = b"\x93NUMPY";

/// An array read back from a `.npy` file: its shape and its data in C order.
#[derive(Clone, Debug, PartialEq)]
pub struct NpyArray {
    /// Shape, outermost dimension first (`[n]` for 1-D, `[rows, cols]` for 2-D).
    pub shape: Vec<usize>,
    /// Values in row-major (C) order; `data.len()` is the product of `shape`.
    pub data: Vec<f64>,
}

impl NpyArray {
    /// Number of rows (first dimension; 1 for a 0-D array).
    pub fn rows(&self) -> usize {
        self.shape.first().copied().unwrap_or(1)
    }

    /// Number of columns (second dimension; 1 for 0-D and 1-D arrays).
    pub fn cols(&self) -> usize {
        self.shape.get(1).copied().unwrap_or(1)
    }
}

fn shape_literal(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(|s| s.to_string()).collect();
            format!("({})", parts.join(", "))
        }
    }
}

/// Encode an array of the given shape as the bytes of a version-1.0 `.npy` file.
///
/// Fails with [`StitchError::Config`] if `data.len()` is not the product of
/// `shape` or the header would not fit in version 1.0's 16-bit length.
pub fn encode(shape: &[usize], data: &[f64]) -> Result<Vec<u8>> {
    let count = shape
        .iter()
        .try_fold(1usize, |acc, &s| acc.checked_mul(s))
        .ok_or_else(|| StitchError::invalid("npy shape", "element count overflows"))?;
    if count != data.len() {
        return Err(StitchError::invalid(
            "npy shape",
            format!("shape {shape:?} needs {count} values, got {}", data.len()),
        ));
    }
    let dict = format!(
        "{{'descr': '<f8', 'fortran_order': False, 'shape': {}, }}",
        shape_literal(shape)
    );
    // Preamble (magic + version + length) is 10 bytes; pad so that 10 + header
    // (including its final newline) is a multiple of 64.
    let unpadded = 10 + dict.len() + 1;
    let total = unpadded.div_ceil(64) * 64;
    let header_len = total - 10;
    let header_len_u16 = u16::try_from(header_len)
        .map_err(|_| StitchError::invalid("npy shape", "header too long for format 1.0"))?;
    let mut out = Vec::with_capacity(total + 8 * data.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&[1, 0]);
    out.extend_from_slice(&header_len_u16.to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out.resize(total - 1, b' ');
    out.push(b'\n');
    for v in data {
        out.extend_from_slice(&v.to_le_bytes());
    }
    Ok(out)
}

/// Write an array of any shape (C order) to `path`.
pub fn write(path: &Path, shape: &[usize], data: &[f64]) -> Result<()> {
    let bytes = encode(shape, data)?;
    std::fs::write(path, bytes).map_err(|e| StitchError::io(path, e))
}

/// Write a 1-D array of shape `(n,)`.
pub fn write_1d(path: &Path, data: &[f64]) -> Result<()> {
    write(path, &[data.len()], data)
}

/// Write a 2-D row-major table of shape `(rows, cols)`; `data[r * cols + c]` is
/// the entry of row `r`, column `c`.
pub fn write_2d(path: &Path, rows: usize, cols: usize, data: &[f64]) -> Result<()> {
    write(path, &[rows, cols], data)
}

/// Write equal-length columns as a 2-D table of shape `(n, columns.len())`, one row
/// per sample (the layout of a CSV file with those columns).
pub fn write_columns(path: &Path, columns: &[&[f64]]) -> Result<()> {
    let rows = columns.first().map_or(0, |c| c.len());
    if let Some(c) = columns.iter().position(|c| c.len() != rows) {
        return Err(StitchError::invalid(
            "npy columns",
            format!(
                "column {c} has {} values, column 0 has {rows}",
                columns[c].len()
            ),
        ));
    }
    let mut data = Vec::with_capacity(rows * columns.len());
    for r in 0..rows {
        data.extend(columns.iter().map(|c| c[r]));
    }
    write_2d(path, rows, columns.len(), &data)
}

fn parse_err(path: &Path, reason: impl Into<String>) -> StitchError {
    StitchError::parse(path.display().to_string(), reason.into())
}

/// The text after `'key':` in a header dict, up to the next top-level comma or brace.
fn dict_value<'a>(header: &'a str, key: &str) -> Option<&'a str> {
    let quoted = [format!("'{key}'"), format!("\"{key}\"")];
    let start = quoted
        .iter()
        .find_map(|k| header.find(k.as_str()).map(|i| i + k.len()))?;
    let rest = header[start..].trim_start().strip_prefix(':')?.trim_start();
    let mut depth = 0usize;
    for (i, ch) in rest.char_indices() {
        match ch {
            '(' => depth += 1,
            ')' if depth > 0 => {
                depth -= 1;
                if depth == 0 {
                    return Some(&rest[..=i]);
                }
            }
            ',' | '}' if depth == 0 => return Some(rest[..i].trim()),
            _ => {}
        }
    }
    None
}

fn parse_shape(s: &str) -> Option<Vec<usize>> {
    let inner = s.trim().strip_prefix('(')?.strip_suffix(')')?;
    inner
        .split(',')
        .map(str::trim)
        .filter(|p| !p.is_empty())
        .map(|p| p.parse().ok())
        .collect()
}

/// Decode the bytes of a `.npy` file holding `<f8` data in C order. `path` is only
/// used in error messages.
pub fn decode(path: &Path, bytes: &[u8]) -> Result<NpyArray> {
    if bytes.len() < 10 || &bytes[..6] != MAGIC {
        return Err(parse_err(path, "not a .npy file (bad magic)"));
    }
    let (header_len, start) = match bytes[6] {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
        2 | 3 if bytes.len() >= 12 => (
            u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize,
            12,
        ),
        v => return Err(parse_err(path, format!("unsupported .npy version {v}"))),
    };
    let end = start + header_len;
    let header = bytes
        .get(start..end)
        .and_then(|h| std::str::from_utf8(h).ok())
        .ok_or_else(|| parse_err(path, "truncated or non-text header"))?;
    let descr = dict_value(header, "descr").ok_or_else(|| parse_err(path, "no 'descr'"))?;
    if !matches!(descr, "'<f8'" | "\"<f8\"") {
        return Err(parse_err(path, format!("dtype {descr} is not '<f8'")));
    }
    match dict_value(header, "fortran_order") {
        Some("False") => {}
        other => return Err(parse_err(path, format!("fortran_order is {other:?}"))),
    }
    let shape = dict_value(header, "shape")
        .and_then(parse_shape)
        .ok_or_else(|| parse_err(path, "missing or malformed 'shape'"))?;
    let count: usize = shape.iter().product();
    let body = &bytes[end..];
    if body.len() != 8 * count {
        return Err(parse_err(
            path,
            format!(
                "shape {shape:?} needs {} data bytes, found {}",
                8 * count,
                body.len()
            ),
        ));
    }
    let data = body
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
        .collect();
    Ok(NpyArray { shape, data })
}

/// Read a `.npy` file holding `<f8` data in C order.
pub fn read(path: &Path) -> Result<NpyArray> {
    let bytes = std::fs::read(path).map_err(|e| StitchError::io(path, e))?;
    decode(path, &bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn tmp(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("stitch-npy-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    #[test]
    fn header_layout() {
        let b = encode(&[2, 3], &[0.0; 6]).unwrap();
        assert_eq!(&b[..8], b"\x93NUMPY\x01\x00");
        let hl = u16::from_le_bytes([b[8], b[9]]) as usize;
        assert_eq!((10 + hl) % 64, 0);
        assert_eq!(b[10 + hl - 1], b'\n');
        let h = std::str::from_utf8(&b[10..10 + hl]).unwrap();
        assert!(h.starts_with("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }"));
        assert_eq!(b.len(), 10 + hl + 48);
        let h1 = encode(&[5], &[0.0; 5]).unwrap();
        assert!(
            std::str::from_utf8(&h1[10..64])
                .unwrap()
                .contains("'shape': (5,)")
        );
    }

    #[test]
    fn round_trip_1d_and_2d() {
        let v: Vec<f64> = (0..17).map(|i| (i as f64).sin() * 1e3 - 0.5).collect();
        let p1 = tmp("a.npy");
        write_1d(&p1, &v).unwrap();
        let a = read(&p1).unwrap();
        assert_eq!(a.shape, vec![17]);
        assert_eq!(a.data, v);

        let t: Vec<f64> = (0..12).map(|i| i as f64 * 0.25 - 1.0).collect();
        let p2 = tmp("b.npy");
        write_2d(&p2, 4, 3, &t).unwrap();
        let b = read(&p2).unwrap();
        assert_eq!((b.rows(), b.cols()), (4, 3));
        assert_eq!(b.data, t);

        let p3 = tmp("c.npy");
        write_columns(&p3, &[&[1.0, 2.0], &[3.0, 4.0], &[f64::NAN, -0.0]]).unwrap();
        let c = read(&p3).unwrap();
        assert_eq!(c.shape, vec![2, 3]);
        assert_eq!(c.data[..2], [1.0, 3.0]);
        assert!(c.data[2].is_nan());
        assert_eq!(c.data[3..], [2.0, 4.0, -0.0]);
        assert!(c.data[5].is_sign_negative());

        let p4 = tmp("empty.npy");
        write_2d(&p4, 0, 5, &[]).unwrap();
        assert_eq!(read(&p4).unwrap().shape, vec![0, 5]);
    }

    #[test]
    fn rejects_bad_input() {
        assert!(matches!(
            encode(&[2, 2], &[1.0; 3]),
            Err(StitchError::Config(_))
        ));
        assert!(write_columns(&tmp("x.npy"), &[&[1.0], &[1.0, 2.0]]).is_err());
        let p = Path::new("mem.npy");
        assert!(decode(p, b"not numpy at all").is_err());
        let mut b = encode(&[3], &[1.0, 2.0, 3.0]).unwrap();
        b.pop();
        assert!(decode(p, &b).is_err());
        let mut i8 = encode(&[1], &[0.0]).unwrap();
        let at = i8.windows(3).position(|w| w == b"<f8").unwrap();
        i8[at + 1] = b'i';
        let e = decode(p, &i8).unwrap_err().to_string();
        assert!(e.contains("is not '<f8'"), "{e}");
        assert!(matches!(
            read(Path::new("/nonexistent/dir/a.npy")),
            Err(StitchError::Io(_))
        ));
    }

    /// NumPy itself loads what we write (skipped when python3 or numpy is absent).
    #[test]
    fn numpy_loads_it() {
        let ok = std::process::Command::new("python3")
            .args(["-c", "import numpy"])
            .output()
            .map(|o| o.status.success())
            .unwrap_or(false);
        if !ok {
            println!("skipping numpy_loads_it: python3 with numpy is not available");
            return;
        }
        let p1 = tmp("np1.npy");
        let p2 = tmp("np2.npy");
        write_1d(&p1, &[1.5, -2.0, 3.25]).unwrap();
        write_2d(&p2, 2, 3, &[0.0, 1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
        let script = format!(
            "import numpy as np\n\
             a = np.load({:?}); b = np.load({:?})\n\
             assert a.dtype == np.float64 and a.shape == (3,), (a.dtype, a.shape)\n\
             assert a.tolist() == [1.5, -2.0, 3.25]\n\
             assert b.shape == (2, 3) and b[1, 0] == 3.0 and b[0, 2] == 2.0\n\
             print('ok')",
            p1.display().to_string(),
            p2.display().to_string()
        );
        let out = std::process::Command::new("python3")
            .args(["-c", &script])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "numpy failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}
