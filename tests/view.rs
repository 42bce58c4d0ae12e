//! `stitch view`: the page written for a run and for a sweep job embeds exactly the
//! snapshots, the contact record and the parameters of the directory, and bad
//! directories or options give one-line errors with exit code 2. (The page in a
//! browser: `scripts/test_viewer.sh`.)

use base64::Engine as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use stitch::analysis::ContactRecord;
use stitch::view::vtp::read_vtp;

fn stitch(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_stitch"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stitch-view-{tag}-{}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The page's JSON description and its decoded binary blob.
fn embedded(html: &Path) -> (serde_json::Value, Vec<u8>) {
    let text = std::fs::read_to_string(html).unwrap();
    let between = |open: &str| {
        let i = text.find(open).unwrap() + open.len();
        let j = text[i..].find("</script>").unwrap();
        text[i..i + j].to_string()
    };
    let meta = between("<script id=\"stitch-meta\" type=\"application/json\">");
    let bin = between("<script id=\"stitch-bin\" type=\"application/octet-stream\">");
    let meta: serde_json::Value = serde_json::from_str(&meta).unwrap();
    let bin = base64::engine::general_purpose::STANDARD
        .decode(bin.trim())
        .unwrap();
    assert_eq!(meta["bytes"].as_u64().unwrap() as usize, bin.len());
    (meta, bin)
}

fn f64s(bin: &[u8], offset: usize, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| f64::from_le_bytes(bin[offset + 8 * k..offset + 8 * k + 8].try_into().unwrap()))
        .collect()
}

fn f32s(bin: &[u8], offset: usize, n: usize) -> Vec<f32> {
    (0..n)
        .map(|k| f32::from_le_bytes(bin[offset + 4 * k..offset + 4 * k + 4].try_into().unwrap()))
        .collect()
}

/// A 40-time-unit run at V^ = 0.05 with a snapshot every 4.
fn short_run(dir: &Path) -> PathBuf {
    let cfg = dir.join("run.toml");
    std::fs::write(
        &cfg,
        "[setup]\nheight = 0.6\nbelt_speed = 0.05\nduration = 40.0\n[output]\nsnapshot_every = 4.0\n",
    )
    .unwrap();
    let out = dir.join("run");
    let (code, _, err) = stitch(&[
        "run",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    out
}

#[test]
fn run_page_embeds_the_series_the_record_and_the_parameters() {
    let dir = tmp("run");
    let run = short_run(&dir);
    let (code, out, err) = stitch(&["view", run.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("viewer.html"), "{out}");
    let (meta, bin) = embedded(&run.join("viewer.html"));
    assert_eq!(meta["source_kind"], "stitch run");
    assert_eq!(meta["groups"]["pi1"], 610.0);
    let frames = meta["frames"].as_array().unwrap();
    assert_eq!(
        frames.len(),
        11,
        "snapshots at t = 0, 4, ..., 36 and the final state at 40"
    );
    // Every frame holds the snapshot's points and fields, rounded to f32.
    let names: Vec<&str> = meta["fields"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap())
        .collect();
    for (k, fr) in frames.iter().enumerate() {
        let vtp = read_vtp(&run.join(format!("thread_{k:06}.vtp"))).unwrap();
        let n = fr["n"].as_u64().unwrap() as usize;
        assert_eq!(n, vtp.n_points);
        let off = fr["offset"].as_u64().unwrap() as usize;
        let got = f32s(&bin, off, 3 * n);
        let want = vtp.get("Points", 3, "").unwrap();
        assert!(got.iter().zip(want).all(|(g, w)| *g == *w as f32));
        // The nozzle exit (vertex 1) is at H^.
        assert_eq!(fr["h"].as_f64().unwrap(), want[5]);
        assert_eq!(fr["v"].as_f64().unwrap(), 0.05);
        for (j, name) in names.iter().enumerate() {
            let got = f32s(&bin, off + 4 * n * (3 + j), n);
            let want: Vec<f32> = if *name == "speed" {
                let u = vtp.get("velocity", 3, "").unwrap();
                (0..n)
                    .map(|i| {
                        (u[3 * i].powi(2) + u[3 * i + 1].powi(2) + u[3 * i + 2].powi(2)).sqrt()
                            as f32
                    })
                    .collect()
            } else {
                vtp.get(name, 1, "")
                    .unwrap()
                    .iter()
                    .map(|&x| x as f32)
                    .collect()
            };
            assert_eq!(got, want, "field {name} of frame {k}");
        }
    }
    // The record, exactly, and the belt displacement int V dt.
    let rec = ContactRecord::read_csv(run.join("contact.csv")).unwrap();
    let m = meta["record"]["samples"].as_u64().unwrap() as usize;
    assert_eq!(m, rec.len());
    assert_eq!(f64s(&bin, 8 * m, m), rec.x);
    assert_eq!(f64s(&bin, 16 * m, m), rec.y);
    let s = f64s(&bin, 40 * m, m);
    let want = 0.05 * (rec.t[m - 1] - rec.t[0]);
    assert!((s[m - 1] - want).abs() < 1e-12, "{} {want}", s[m - 1]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn max_frames_thins_evenly_and_out_moves_the_page() {
    let dir = tmp("thin");
    let run = short_run(&dir);
    let page = dir.join("elsewhere.html");
    let (code, out, err) = stitch(&[
        "view",
        run.to_str().unwrap(),
        "--max-frames",
        "4",
        "--out",
        page.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("4 of 11 snapshots"), "{out}");
    assert!(!run.join("viewer.html").exists());
    let (meta, _) = embedded(&page);
    let t: Vec<f64> = meta["frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["t"].as_f64().unwrap())
        .collect();
    assert_eq!(t.len(), 4);
    assert!(
        (t[0] - 0.0).abs() < 1e-9 && (t[3] - 40.0).abs() < 1e-9,
        "{t:?}"
    );
    assert!(
        (t[1] - 12.0).abs() < 1e-9 && (t[2] - 28.0).abs() < 1e-9,
        "{t:?}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn sweep_jobs_are_viewed_from_their_phases_and_a_sweep_directory_is_refused() {
    let dir = tmp("sweep");
    // The tiny sweep with snapshots in its jobs.
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/tiny.toml"))
        .unwrap()
        .replace("snapshot_every = 0.0", "snapshot_every = 10.0");
    let cfg = dir.join("tiny.toml");
    std::fs::write(&cfg, text).unwrap();
    let sweep = dir.join("out");
    let (code, _, err) = stitch(&[
        "sweep",
        cfg.to_str().unwrap(),
        "--out",
        sweep.to_str().unwrap(),
        "--jobs",
        "1",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = stitch(&["view", sweep.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("is a sweep: view one of its 3 jobs"), "{err}");
    let job = sweep.join("jobs/job-002-v-at-0.5");
    let (code, _, err) = stitch(&["view", job.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let (meta, bin) = embedded(&job.join("viewer.html"));
    assert_eq!(meta["source_kind"], "sweep job");
    let frames = meta["frames"].as_array().unwrap();
    let settle = read_vtp_count(&job.join("settle/thread.pvd"));
    let ramp = read_vtp_count(&job.join("ramp/thread.pvd"));
    assert_eq!(frames.len(), settle + ramp);
    assert!(frames[0]["source"].as_str().unwrap().starts_with("settle"));
    assert!(
        frames.last().unwrap()["source"]
            .as_str()
            .unwrap()
            .starts_with("ramp")
    );
    // V^ ramps 0 -> 0.02 at 2e-4: the settle frames at 0, the last near 0.02.
    assert_eq!(frames[0]["v"].as_f64().unwrap(), 0.0);
    let v_last = frames.last().unwrap()["v"].as_f64().unwrap();
    assert!(v_last > 0.015 && v_last <= 0.02 + 1e-12, "{v_last}");
    let rec = ContactRecord::read_csv(job.join("ramp/contact.csv")).unwrap();
    let m = meta["record"]["samples"].as_u64().unwrap() as usize;
    assert_eq!(m, rec.len());
    assert_eq!(f64s(&bin, 32 * m, m), rec.v);
    let extra = meta["extra"].to_string();
    assert!(extra.contains("V̂ 0 → 0.02 at Ĥ = 0.5"), "{extra}");
    std::fs::remove_dir_all(&dir).ok();
}

fn read_vtp_count(pvd: &Path) -> usize {
    std::fs::read_to_string(pvd)
        .unwrap()
        .matches("<DataSet ")
        .count()
}

#[test]
fn bad_directories_and_options_are_one_line_errors() {
    let dir = tmp("bad");
    let d = dir.to_str().unwrap();
    let cases: [(&[&str], &str); 4] = [
        (&["view", d], "holds neither the outputs of `stitch run`"),
        (&["view", &format!("{d}/missing")], "is not a directory"),
        (
            &["view", d, "--field", "colour"],
            "`colour` is none of radius, speed",
        ),
        (&["view", d, "--max-frames", "1"], "--max-frames"),
    ];
    for (args, want) in cases {
        let (code, _, err) = stitch(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
    // A run directory with a record but no snapshot nor checkpoint.
    std::fs::write(dir.join("contact.csv"), "t,x,y,h,v\n0.1,0,0,0.8,0\n").unwrap();
    let (code, _, err) = stitch(&["view", d]);
    assert_eq!(code, 2);
    assert!(err.contains("no thread snapshot"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
