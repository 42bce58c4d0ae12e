//! The page: the data of a [`ViewData`] packed as one little-endian binary blob
//! (base64) with a JSON description, put into the template with the bundled script.
//!
//! Blob layout (byte offsets in the description):
//! - the contact record, six `f64` columns of `samples` values each, in the order
//!   `t, x, y, h, v, s` (`s` the belt displacement), from offset 0;
//! - then each frame: its `3 n` positions and one array of `n` values per field of
//!   [`FIELDS`], all `f32` (ample for display: positions are O(1), 7 digits).

use super::source::{FIELDS, ViewData};
use base64::Engine as _;
use serde::Serialize;

/// The page's HTML and CSS, with `@@NAME@@` holes.
const TEMPLATE: &str = include_str!("../../viewer/template.html");
/// The bundled script (viewer/src and three.js, built by viewer/build.mjs).
const BUNDLE: &str = include_str!("../../viewer/dist/viewer.js");
/// The versions the bundle was built with.
const VERSIONS: &str = include_str!("../../viewer/dist/versions.json");

/// The three.js version inside the bundle.
pub fn three_version() -> String {
    serde_json::from_str::<serde_json::Value>(VERSIONS)
        .ok()
        .and_then(|v| v["three"].as_str().map(str::to_string))
        .unwrap_or_else(|| "?".into())
}

#[derive(Serialize)]
struct FieldMeta {
    name: &'static str,
}

#[derive(Serialize)]
struct RecordMeta {
    offset: usize,
    samples: usize,
    columns: [&'static str; 6],
    /// Mean sample spacing (after thinning).
    dt: f64,
    stride: usize,
}

#[derive(Serialize)]
struct FrameMeta<'a> {
    t: f64,
    h: f64,
    v: f64,
    n: usize,
    offset: usize,
    source: &'a str,
}

#[derive(Serialize)]
struct Meta<'a> {
    stitch_version: &'static str,
    three_version: String,
    source_kind: &'static str,
    source: &'a str,
    title: &'a str,
    groups: Option<crate::units::Groups>,
    nozzle_diameter: f64,
    contact_height: f64,
    height: f64,
    coil_omega: Option<f64>,
    extra: &'a [(String, String)],
    default_field: &'a str,
    fields: Vec<FieldMeta>,
    record: RecordMeta,
    frames: Vec<FrameMeta<'a>>,
    frames_found: usize,
    notes: &'a [String],
    bytes: usize,
}

/// The blob and its description (as JSON text).
fn encode(data: &ViewData, field: &str) -> (String, Vec<u8>) {
    let rec = &data.record;
    let m = rec.len();
    let mut bin: Vec<u8> = Vec::with_capacity(48 * m + data.frames.len() * 4000);
    for col in [&rec.t, &rec.x, &rec.y, &rec.h, &rec.v, &data.belt_shift] {
        for &x in col.iter() {
            bin.extend_from_slice(&x.to_le_bytes());
        }
    }
    let mut frames = Vec::with_capacity(data.frames.len());
    for f in &data.frames {
        let offset = bin.len();
        for &x in f.points.iter().chain(f.fields.iter().flatten()) {
            bin.extend_from_slice(&(x as f32).to_le_bytes());
        }
        frames.push(FrameMeta {
            t: f.t,
            h: f.h,
            v: f.v,
            n: f.n(),
            offset,
            source: &f.source,
        });
    }
    let dt = if m >= 2 {
        (rec.t[m - 1] - rec.t[0]) / (m - 1) as f64
    } else {
        0.0
    };
    let height = data.frames.iter().map(|f| f.h).fold(0.0, f64::max);
    let meta = Meta {
        stitch_version: env!("CARGO_PKG_VERSION"),
        three_version: three_version(),
        source_kind: data.kind.label(),
        source: &data.source,
        title: &data.title,
        groups: data.groups,
        nozzle_diameter: data.nozzle_diameter,
        contact_height: data.contact_height,
        height,
        coil_omega: data.coil_omega,
        extra: &data.extra,
        default_field: field,
        fields: FIELDS.iter().map(|&name| FieldMeta { name }).collect(),
        record: RecordMeta {
            offset: 0,
            samples: m,
            columns: ["t", "x", "y", "h", "v", "s"],
            dt,
            stride: data.record_stride,
        },
        frames,
        frames_found: data.frames_found,
        notes: &data.notes,
        bytes: bin.len(),
    };
    // Serialising plain numbers and strings cannot fail.
    let json = serde_json::to_string(&meta).unwrap_or_else(|_| "{}".into());
    (json, bin)
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Fill the template's holes in one pass (text put in is never searched again).
fn fill(template: &str, values: &[(&str, &str)]) -> String {
    let mut out =
        String::with_capacity(template.len() + values.iter().map(|v| v.1.len()).sum::<usize>());
    let mut rest = template;
    while let Some(i) = rest.find("@@") {
        out.push_str(&rest[..i]);
        let after = &rest[i + 2..];
        match after.find("@@").map(|j| (&after[..j], j)) {
            Some((name, j)) if values.iter().any(|v| v.0 == name) => {
                let v = values.iter().find(|v| v.0 == name).map_or("", |v| v.1);
                out.push_str(v);
                rest = &after[j + 2..];
            }
            _ => {
                out.push_str("@@");
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

/// The whole page for `data`, first coloured by `field`.
pub fn render(data: &ViewData, field: &str) -> String {
    let (json, bin) = encode(data, field);
    // `</` cannot end the script element early once written `<\/` (a JSON escape).
    let json = json.replace("</", "<\\/");
    let b64 = base64::engine::general_purpose::STANDARD.encode(&bin);
    let title = html_escape(&data.title);
    fill(
        TEMPLATE,
        &[
            ("TITLE", &title),
            ("VERSION", env!("CARGO_PKG_VERSION")),
            ("META", &json),
            ("DATA", &b64),
            ("BUNDLE", BUNDLE),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::ContactRecord;
    use crate::view::source::{Frame, SourceKind};

    fn data() -> ViewData {
        let mut record = ContactRecord::default();
        record.push(0.5, 0.01, -0.02, 0.86, 0.0);
        record.push(1.0, 0.015, -0.01, 0.86, 0.0);
        let frame = |t: f64| Frame {
            t,
            h: 0.86,
            v: 0.0,
            source: format!("thread_{t}.vtp"),
            points: vec![0.0, 0.0, 0.87, 0.0, 0.0, 0.86, 0.01, 0.0, 0.0],
            fields: FIELDS.iter().map(|_| vec![0.1, 0.09, 0.02]).collect(),
        };
        ViewData {
            kind: SourceKind::Run,
            source: "out/x".into(),
            title: "a <b> & \"c\" @@DATA@@".into(),
            groups: None,
            nozzle_diameter: 0.18,
            contact_height: 0.005,
            coil_omega: None,
            extra: vec![("end".into(), "</script>".into())],
            belt_shift: vec![0.0, 0.0],
            record,
            record_stride: 1,
            frames: vec![frame(0.0), frame(1.0)],
            frames_found: 2,
            notes: vec![],
        }
    }

    #[test]
    fn blob_layout_matches_its_description() {
        let d = data();
        let (json, bin) = encode(&d, "speed");
        let meta: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(meta["bytes"].as_u64().unwrap() as usize, bin.len());
        assert_eq!(bin.len(), 6 * 2 * 8 + 2 * 10 * 3 * 4);
        let f64_at = |o: usize| f64::from_le_bytes(bin[o..o + 8].try_into().unwrap());
        let f32_at = |o: usize| f32::from_le_bytes(bin[o..o + 4].try_into().unwrap());
        // Column y (index 2), sample 1.
        assert_eq!(f64_at(8 * (2 * 2 + 1)), -0.01);
        let f1 = meta["frames"][1]["offset"].as_u64().unwrap() as usize;
        assert_eq!(f1, 96 + 120);
        assert_eq!(f32_at(f1 + 4 * 5), 0.86);
        // Field k of vertex i sits at 4 (3 n + k n + i).
        assert_eq!(f32_at(f1 + 4 * (9 + 3 + 1)), 0.09);
        assert_eq!(meta["default_field"], "speed");
        assert_eq!(meta["record"]["dt"], 0.5);
    }

    #[test]
    fn page_is_one_file_with_everything_escaped() {
        let d = data();
        let html = render(&d, "radius");
        assert!(html.starts_with("<!DOCTYPE html>"));
        assert!(!html.contains("@@META@@") && !html.contains("@@BUNDLE@@"));
        // The title is escaped in the HTML and its @@ text left alone.
        assert!(html.contains("a &lt;b&gt; &amp; &quot;c&quot; @@DATA@@ · stitch viewer"));
        // Only the template's own script elements end the scripts.
        assert_eq!(html.matches("</script>").count(), 3);
        assert!(html.contains("<\\/script>"));
        assert!(html.contains("three.js licence:"));
        assert!(!html.contains("src=\"http") && !html.contains("href=\"http"));
    }
}
