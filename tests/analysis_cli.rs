//! End-to-end tests of `stitch kinematic` and `stitch analyze` through
//! the `stitch` binary.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};
use stitch::analysis::kinematic::{PRESETS, default_dt, preset};
use stitch::analysis::{ContactRecord, analyze};
mod common;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stitch_cli_{}_{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> i32 {
    common::stitch(args)
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn kinematic_then_analyze_every_preset() {
    for p in PRESETS {
        let d = tmp(p.name);
        let ds = d.to_str().unwrap();
        // Side kicks are planar (std(y) below 1e-3 std(x)): no noise.
        let noise = if p.name == "side_kicks" { "0" } else { "0.01" };
        let code = run(&[
            "kinematic",
            "--pattern",
            p.name,
            "--omega-c",
            "1.7",
            "--belt-speed",
            "0.4",
            "--out",
            ds,
            "--duration",
            "700",
            "--noise",
            noise,
        ]);
        assert_eq!(code, 0, "{}", p.name);
        for f in ["contact.csv", "nozzle.png", "trace.png"] {
            assert!(d.join(f).is_file(), "{} {f}", p.name);
        }
        assert_eq!(run(&["analyze", ds, "--omega-c", "1.7"]), 0, "{}", p.name);
        let a = json(&d.join("analysis.json"));
        assert_eq!(a["label"], p.name, "{}", p.name);
        assert_eq!(a["stitch_version"], env!("CARGO_PKG_VERSION"));
        assert_eq!(a["parameters"]["window"], 2000);
        assert_eq!(a["parameters"]["hop"], 500);
        assert_eq!(a["parameters"]["omega_c"]["value"], 1.7);
        let w = &a["windows"][0];
        for k in ["t_start", "t_end", "h", "v", "label", "peaks_x", "peaks_y"] {
            assert!(!w[k].is_null(), "{k}");
        }
        if !p.y.is_empty() {
            let pk = &w["peaks_y"][0];
            assert!(pk["omega"].is_f64() && pk["amplitude"].is_f64() && pk["phase"].is_f64());
        }
        for f in ["spectra.csv", "spectra.png", "trace.png", "nozzle.png"] {
            assert!(d.join(f).is_file(), "{f}");
        }
        // Constant h and v: no frequency portrait.
        assert!(!d.join("portrait.png").exists());
        let csv = std::fs::read_to_string(d.join("spectra.csv")).unwrap();
        assert!(csv.starts_with("window,t_start,t_end,h,v,omega,omega_over_omega_c,amp_x,amp_y\n"));
        std::fs::remove_dir_all(&d).ok();
    }
}

/// A staircase ramp in H along the paper's line AB: meanders, alternating loops,
/// translated coiling, double coiling, with a two-branch coiling curve.
#[test]
fn ramp_gives_portrait_and_labels_in_order() {
    ramp_labels(
        "ramp",
        "coiling.csv",
        "h,omega,radius,a1,direction\n0.6,1.0,0.1,0,up\n1.6,1.5,0.1,0,up\n\
         1.3,2.2,0.05,0,down\n1.6,2.4,0.05,0,down\n",
    );
}

/// The same with the curve as `stitch continuation` writes it: the two stable
/// branches and, between them, an unstable one (`stable = 0`) that is skipped.
#[test]
fn continuation_files_are_an_omega_c_source() {
    ramp_labels(
        "ramp_continuation",
        "continuation.csv",
        "h,omega,radius,length,u_contact,a_contact,branch,fold,stable\n\
         0.6,1.0,0.1,1,0,0,0,0,1\n1.6,1.5,0.1,1,0,0,0,1,1\n\
         1.6,1.8,0.1,1,0,0,1,0,0\n1.3,2.0,0.1,1,0,0,1,1,0\n\
         1.3,2.2,0.05,1,0,0,2,0,1\n1.6,2.4,0.05,1,0,0,2,0,1\n",
    );
}

fn ramp_labels(name: &str, file: &str, curve: &str) {
    let d = tmp(name);
    let coiling = d.join(file);
    std::fs::write(&coiling, curve).unwrap();
    let omega_c = |h: f64| 1.0 + 0.5 * (h - 0.6);
    let segs = [
        ("meanders", 0.7),
        ("alternating_loops", 0.85),
        ("translated_coiling", 1.1),
        ("double_coiling", 1.45),
    ];
    let per_seg = 5000;
    let mut rec = ContactRecord::default();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let dt = default_dt(1.0);
    for (k, (name, h)) in segs.iter().enumerate() {
        // Double coiling follows the upper branch (the lower one is its Omega_c/2).
        let oc = if *name == "double_coiling" {
            2.2 + (2.4 - 2.2) * (h - 1.3) / 0.3
        } else {
            omega_c(*h)
        };
        let ms = preset(name).unwrap().modes(oc);
        let part = ms.record(per_seg, dt, 0.0, *h, 0.02, 0.01, &mut rng);
        for i in 0..per_seg {
            rec.push(
                (k * per_seg + i) as f64 * dt,
                part.x[i],
                part.y[i],
                *h,
                0.02,
            );
        }
    }
    rec.write_csv(d.join("contact.csv")).unwrap();
    let ds = d.to_str().unwrap();
    assert_eq!(
        run(&["analyze", ds, "--coiling", coiling.to_str().unwrap()]),
        0
    );
    assert!(d.join("portrait.png").is_file());
    let a = json(&d.join("analysis.json"));
    assert_eq!(a["parameters"]["omega_c"]["source"], "coiling");
    let wins = a["windows"].as_array().unwrap();
    for w in wins {
        let (t0, t1) = (w["t_start"].as_f64().unwrap(), w["t_end"].as_f64().unwrap());
        let (s0, s1) = (
            (t0 / dt).round() as usize / per_seg,
            (t1 / dt).round() as usize / per_seg,
        );
        if s0 == s1 {
            assert_eq!(w["label"], segs[s0].0, "window at t = {t0}");
        }
    }
    if std::env::var_os("STITCH_KEEP_TEST_OUTPUT").is_none() {
        std::fs::remove_dir_all(&d).ok();
    } else {
        eprintln!("kept {}", d.display());
    }
}

#[test]
fn bad_inputs_exit_with_code_2_and_clear_messages() {
    let d = tmp("bad");
    let ds = d.to_str().unwrap();
    let csv = d.join("contact.csv");
    // Missing file.
    assert_eq!(run(&["analyze", ds, "--omega-c", "1"]), 2);
    // Malformed number on line 3.
    std::fs::write(&csv, "t,x,y,h,v\n0,0,0,1,0\n0.1,zz,0,1,0\n").unwrap();
    assert_eq!(run(&["analyze", ds, "--omega-c", "1"]), 2);
    let e = ContactRecord::read_csv(&csv).unwrap_err().to_string();
    assert!(e.contains("line 3") && e.contains("zz"), "{e}");
    // Truncated last row.
    std::fs::write(&csv, "t,x,y,h,v\n0,0,0,1,0\n0.1,0,0,1,0\n0.2,0.").unwrap();
    assert_eq!(run(&["analyze", ds]), 2);
    let e = ContactRecord::read_csv(&csv).unwrap_err().to_string();
    assert!(e.contains("line 4") && e.contains("truncated"), "{e}");
    // Too few samples for one window.
    let mut s = String::from("t,x,y,h,v\n");
    for i in 0..1500 {
        s += &format!("{},{},0,1,0\n", i as f64 * 0.1, (i as f64 * 0.1).sin());
    }
    std::fs::write(&csv, &s).unwrap();
    assert_eq!(run(&["analyze", ds, "--omega-c", "1"]), 2);
    let rec = ContactRecord::read_csv(&csv).unwrap();
    let oc = stitch::analysis::OmegaC::Constant(1.0);
    let info = stitch::analysis::report::OmegaCInfo {
        source: "constant".into(),
        value: Some(1.0),
        file: None,
        branches: vec![],
    };
    let e = analyze(&rec, &Default::default(), &oc, info.clone(), "x")
        .unwrap_err()
        .to_string();
    assert!(e.contains("1500 samples") && e.contains("2000"), "{e}");
    // ... but a smaller window works.
    assert_eq!(
        run(&[
            "analyze",
            ds,
            "--omega-c",
            "1",
            "--window",
            "1000",
            "--no-plots"
        ]),
        0
    );
    // Non-uniform sampling.
    let mut s = String::from("t,x,y,h,v\n");
    for i in 0..2500 {
        let t = if i < 1000 {
            i as f64 * 0.1
        } else {
            i as f64 * 0.1 + 0.05
        };
        s += &format!("{t},0,0,1,0\n");
    }
    std::fs::write(&csv, &s).unwrap();
    assert_eq!(run(&["analyze", ds, "--omega-c", "1"]), 2);
    let rec = ContactRecord::read_csv(&csv).unwrap();
    let e = analyze(&rec, &Default::default(), &oc, info, "x")
        .unwrap_err()
        .to_string();
    assert!(e.contains("non-uniform") && e.contains("line 1002"), "{e}");
    // Bad coiling file, conflicting options, bad values, unknown pattern.
    std::fs::write(d.join("coiling.csv"), "h,omega\n1,abc\n").unwrap();
    assert_eq!(
        run(&[
            "analyze",
            ds,
            "--coiling",
            d.join("coiling.csv").to_str().unwrap()
        ]),
        2
    );
    assert_eq!(
        run(&["analyze", ds, "--omega-c", "1", "--coiling", "c.csv"]),
        2
    );
    assert_eq!(run(&["analyze", ds, "--omega-c", "-1"]), 2);
    // A bad emission frequency on a record that analyses: one line naming the option.
    let ok = tmp("bad_emission");
    assert_eq!(
        run(&[
            "kinematic",
            "--pattern",
            "meanders",
            "--out",
            ok.to_str().unwrap()
        ]),
        0
    );
    for w in ["-1", "0", "NaN", "inf"] {
        let arg = format!("--emission-omega={w}");
        let (code, err) = common::mutate::stitch(&ok, &["analyze", ".", "--omega-c", "1", &arg]);
        assert_eq!(code, Some(2), "{w}: {err}");
        assert!(
            err.trim().lines().count() == 1 && err.contains("emission_omega") && err.contains(w),
            "{w}: {err}"
        );
    }
    assert_eq!(
        run(&[
            "analyze",
            ok.to_str().unwrap(),
            "--omega-c",
            "1",
            "--emission-omega",
            "1.2",
            "--no-plots"
        ]),
        0
    );
    assert_eq!(run(&["analyze", ds, "--hop", "0"]), 2);
    assert_eq!(run(&["kinematic", "--pattern", "spiral", "--out", ds]), 2);
    assert_eq!(
        run(&[
            "kinematic",
            "--pattern",
            "meanders",
            "--out",
            ds,
            "--dt",
            "0"
        ]),
        2
    );
    std::fs::remove_dir_all(&d).ok();
}
