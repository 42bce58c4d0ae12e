//! `stitch gallery` on a tiny gallery file (two cases of a few hundred steps, one
//! from the vertical start, one ramped from another point): the labels found are the
//! expected ones and the index says so, every file the index links is there and is
//! what it claims (a GIF of the film's frames, the 3D page of the case), an
//! interrupted gallery resumes to the same records, a finished case is not run
//! again, a wrong expectation is an error the index shows, and a directory holding
//! another gallery is refused.

use std::path::{Path, PathBuf};
mod common;

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stitch-gallery-{tag}-{}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Two cases, with the labels they are classified as at these durations (a thread
/// that has not settled is `unclassified`; a fast belt drags a catenary). The
/// numerics are pinned to implicit Euler with roll-back, where these short runs were
/// measured: the test is of the gallery's mechanics, not of the labels' physics.
fn tiny(expect_first: &str) -> String {
    format!(
        r#"name = "tiny"
frame_every = 0.5
[base.numerics]
jitter = 1e-6
scheme = "euler"
landing = "roll_back"
landings_per_substep = 0.0
[base.output]
snapshot_every = 0.0
checkpoint_every = 20.0
[analysis]
window = 400
hop = 200
[[cases]]
label = "{expect_first}"
height = 0.6
belt_speed = 0.05
settle = 60.0
hold = 50.0
film = 5.0
source = "a thread that has not settled"
[[cases]]
label = "catenary"
height = 0.5
belt_speed = 0.1
start = {{ height = 0.55, belt_speed = 0.1, approach = 10.0 }}
settle = 40.0
hold = 40.0
film = 3.0
source = "a dragged thread"
"#
    )
}

fn write_cases(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("cases.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn gallery(cases: &Path, out: &Path, extra: &[&str]) -> i32 {
    let mut args = vec![
        "gallery",
        "--cases",
        cases.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--jobs",
        "2",
    ];
    args.extend_from_slice(extra);
    common::stitch(&args)
}

/// Number of frames (image descriptors) in a GIF.
fn gif_frames(p: &Path) -> usize {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::Indexed);
    let mut d = opts.read_info(std::fs::File::open(p).unwrap()).unwrap();
    let mut n = 0;
    while d.read_next_frame().unwrap().is_some() {
        n += 1;
    }
    n
}

/// The `href` and `src` targets of an HTML page.
fn links(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for key in ["href=\"", "src=\""] {
        let mut rest = html;
        while let Some(i) = rest.find(key) {
            rest = &rest[i + key.len()..];
            let end = rest.find('"').unwrap();
            out.push(rest[..end].to_string());
            rest = &rest[end..];
        }
    }
    out
}

#[test]
fn a_tiny_gallery_is_classified_indexed_and_resumable() {
    let root = tmp("whole");
    let cases = write_cases(&root, &tiny("unclassified"));
    let out = root.join("out");
    assert_eq!(gallery(&cases, &out, &[]), 0);
    let s = json(&out.join("summary.json"));
    let found: Vec<(&str, &str, bool)> = s["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["dir"].as_str().unwrap(),
                c["label"].as_str().unwrap(),
                c["matches"].as_bool().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        found,
        [
            ("00-unclassified", "unclassified", true),
            ("01-catenary", "catenary", true)
        ]
    );
    assert_eq!(s["stitch_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(s["config"]["cases"][1]["start"]["approach"], 10.0);

    // The index: one verdict per case, and every link leads to a file that is there.
    let index = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(
        index.contains("✓ unclassified") && index.contains("✓ catenary"),
        "{index}"
    );
    assert!(!index.contains('✗'));
    let targets = links(&index);
    for dir in ["00-unclassified", "01-catenary"] {
        for (file, _) in stitch::gallery::index::CASE_LINKS {
            let l = format!("{dir}/{file}");
            assert!(targets.contains(&l), "index lacks a link to {l}");
        }
    }
    for l in &targets {
        if l.starts_with('#') {
            continue;
        }
        let p = out.join(l);
        assert!(
            std::fs::metadata(&p).is_ok_and(|m| m.len() > 0),
            "{l}: linked but missing or empty"
        );
    }
    // What the files are: the case's parameters with the version, a GIF of every
    // film snapshot (film / frame_every + 1), the 3D page of the film, the analysis
    // of the hold with the case's label.
    for (dir, film, label) in [
        ("00-unclassified", 5.0, "unclassified"),
        ("01-catenary", 3.0, "catenary"),
    ] {
        let d = out.join(dir);
        let spec = json(&d.join("case.json"));
        assert_eq!(spec["stitch_version"], env!("CARGO_PKG_VERSION"));
        assert_eq!(spec["command"], "gallery");
        assert_eq!(spec["case"]["label"], label);
        let frames = (film / 0.5) as usize + 1;
        assert_eq!(gif_frames(&d.join("animation.gif")), frames, "{dir}");
        assert_eq!(json(&d.join("result.json"))["frames"], frames);
        let an = json(&d.join("analysis.json"));
        assert_eq!(an["label"], label);
        assert!(an["source"].as_str().unwrap().ends_with("hold/contact.csv"));
        let page = std::fs::read_to_string(d.join("viewer.html")).unwrap();
        assert!(page.contains("film"), "{dir}: the 3D page names its source");
    }
    // The ramped case ran its approach and ended at its point.
    let r = json(&out.join("01-catenary/result.json"));
    let phases: Vec<&str> = r["phases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["phase"].as_str().unwrap())
        .collect();
    assert_eq!(phases, ["settle", "approach", "hold", "film"]);
    assert!((r["phases"][1]["end_h"].as_f64().unwrap() - 0.5).abs() < 1e-9);

    // A finished case is not run again: its result is the same file.
    let before = std::fs::read_to_string(out.join("00-unclassified/result.json")).unwrap();
    assert_eq!(gallery(&cases, &out, &[]), 0);
    let after = std::fs::read_to_string(out.join("00-unclassified/result.json")).unwrap();
    assert_eq!(before, after, "a finished case was run again");

    // Interrupted in each case's settling (300 steps) and in its hold (800): resumed,
    // the records are the uninterrupted ones.
    for budget in ["300", "800"] {
        let o = root.join(format!("resume{budget}"));
        assert_eq!(gallery(&cases, &o, &["--step-budget", budget]), 0);
        assert_eq!(
            json(&o.join("summary.json"))["missing"]
                .as_array()
                .unwrap()
                .len(),
            2
        );
        assert_eq!(gallery(&cases, &o, &[]), 0);
        for f in [
            "00-unclassified/hold/contact.csv",
            "01-catenary/film/contact.csv",
        ] {
            assert!(
                std::fs::read(o.join(f)).unwrap() == std::fs::read(out.join(f)).unwrap(),
                "budget {budget}: {f} differs"
            );
        }
        // The same analysis (but for the path of the record it names).
        let an = |root: &Path| {
            let mut v = json(&root.join("01-catenary/analysis.json"));
            v.as_object_mut().unwrap().remove("source");
            v
        };
        assert_eq!(an(&o), an(&out), "budget {budget}");
    }

    // Another gallery in the same directory is refused.
    let other = write_cases(&root, &tiny("meanders"));
    assert_eq!(gallery(&other, &out, &[]), 2);
    std::fs::remove_dir_all(&root).ok();
}

#[test]
fn a_case_not_classified_as_its_label_fails_and_the_index_shows_it() {
    let root = tmp("mismatch");
    let cases = write_cases(&root, &tiny("meanders"));
    let out = root.join("out");
    assert_eq!(gallery(&cases, &out, &["--only", "meanders"]), 2);
    let s = json(&out.join("summary.json"));
    assert_eq!(
        s["cases"].as_array().unwrap().len(),
        1,
        "--only ran one case"
    );
    assert_eq!(s["cases"][0]["label"], "unclassified");
    assert_eq!(s["cases"][0]["matches"], false);
    assert_eq!(s["missing"], serde_json::json!([1]));
    let index = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(index.contains("✗ unclassified") && index.contains("expected meanders"));
    // An unknown label for --only names the cases.
    assert_eq!(gallery(&cases, &out, &["--only", "spirals"]), 2);
    std::fs::remove_dir_all(&root).ok();
}

#[test]
fn the_shipped_gallery_has_a_case_for_every_label_stitch_produces() {
    let g = stitch::gallery::GalleryConfig::shipped().unwrap();
    let labels: Vec<&str> = g.cases.iter().map(|c| c.label.name()).collect();
    // The labels of the Pi3 = 0 diagram with a point the thread holds under the
    // default numerics (docs/gallery.md, Points); stretched coiling (a few ramp windows
    // only), double coiling and double meanders have none.
    for l in [
        "translated_coiling",
        "meanders",
        "alternating_loops",
        "w_pattern",
        "catenary",
        "disorder",
        "side_kicks",
    ] {
        assert!(labels.contains(&l), "no case for {l}");
    }
    for c in &g.cases {
        assert!(
            c.hold >= 400.0,
            "{}: hold shorter than two windows",
            c.label
        );
    }
}
