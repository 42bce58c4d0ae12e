//! The command line: outputs of `draw` and `converge`, one-line errors with exit code 2.

mod common;

/// Exit code and standard error of the `stitch` binary run with `args`.
fn run_bin(args: &[&str]) -> (Option<i32>, String) {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_stitch"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn run(args: &[&str]) -> i32 {
    common::stitch(args)
}

#[test]
fn draw_writes_profile_summary_and_plot() {
    let dir = std::env::temp_dir().join(format!("stitch-draw-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    assert_eq!(
        run(&["draw", "--out", out, "--vertices", "30", "--transits", "2"]),
        0
    );
    let csv = std::fs::read_to_string(dir.join("profile.csv")).unwrap();
    assert!(csv.starts_with("z,u_sim,u_exact\n"));
    assert!(csv.lines().count() > 20);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    for key in [
        "u0",
        "length_l",
        "height",
        "max_rel_error",
        "vertices",
        "steps",
        "stitch_version",
        "config",
    ] {
        assert!(s.get(key).is_some(), "summary.json lacks {key}");
    }
    let png = std::fs::read(dir.join("profile.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    std::fs::remove_dir_all(&dir).ok();
}

/// `stitch converge`: one row per case, the default's changes zero, every case
/// coiling (a short run at H^ = 0.5; the tables of the README use 1500 time units).
#[test]
fn converge_writes_one_row_per_case() {
    let dir = std::env::temp_dir().join(format!("stitch-converge-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    assert_eq!(
        run(&[
            "converge",
            "--height",
            "0.5",
            "--duration",
            "300",
            "--out",
            out
        ]),
        0
    );
    let csv = std::fs::read_to_string(dir.join("converge.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let cases: Vec<&str> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(
        cases,
        [
            "default",
            "h/2",
            "edge lengths/2",
            "emission length/2",
            "all lengths/2",
            "no coarsening"
        ]
    );
    assert_eq!((rows[0][8], rows[0][9]), ("0.00000", "0.00000"));
    // MEASURED Omega 0.3749–0.3780, changes -0.71% .. +0.12% (h/2 the largest: at
    // t = 300 the coil is still a transient, radius scatter 13-15%). Bounds: Omega
    // within 2% of those, changes below 1.2% (x1.7).
    for r in &rows {
        let omega: f64 = r[5].parse().unwrap();
        let change: f64 = r[8].parse().unwrap();
        common::between(&format!("converge {}: Omega", r[0]), omega, 0.368, 0.385);
        common::within(&format!("converge {}: |change|", r[0]), change.abs(), 0.012);
    }
    // h and the lengths are those of each case.
    assert_eq!(rows[1][1], "0.05");
    assert_eq!(
        (rows[4][2], rows[4][3], rows[4][4]),
        ("0.00125", "0.0025", "0.0025")
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_arguments_exit_with_code_2() {
    assert_eq!(run(&["draw", "--out", "/tmp/x", "--vertices", "3"]), 2);
    assert_eq!(run(&["draw", "--out", "/tmp/x", "--height", "-1"]), 2);
    assert_eq!(run(&["draw", "--out", "/tmp/x", "--vertices", "many"]), 2);
    assert_eq!(run(&["bench", "--scene", "hanging", "--vertices", "2"]), 2);
    assert_eq!(run(&["bench", "--scene", "hanging", "--h", "nan"]), 2);
    // The coil has its own N and h: asking for either is refused, not ignored.
    assert_eq!(run(&["bench", "--vertices", "50"]), 2);
    assert_eq!(run(&["bench", "--scene", "coil", "--h", "0.05"]), 2);
    assert_eq!(run(&["no-such-command"]), 2);
}

#[test]
fn bad_values_name_the_field() {
    use stitch::experiments::drawn::DrawnConfig;
    let e = DrawnConfig {
        height_over_l: -1.0,
        ..Default::default()
    }
    .validate()
    .unwrap_err()
    .to_string();
    assert!(e.contains("`height_over_l`"), "{e}");
    let e = DrawnConfig {
        vertices: 2,
        ..Default::default()
    }
    .validate()
    .unwrap_err()
    .to_string();
    assert!(e.contains("`vertices`"), "{e}");
}

/// `stitch bench` prints one JSON line naming the scene, the machine and the vertex
/// count (constant for the hanging scene, every step taken from the same state).
#[test]
fn bench_prints_a_json_line() {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_stitch"))
        .args([
            "bench",
            "--scene",
            "hanging",
            "--vertices",
            "50",
            "--steps",
            "20",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    let out = String::from_utf8(o.stdout).unwrap();
    assert_eq!(out.lines().count(), 1, "{out}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["scene"], "hanging");
    assert!(
        v["cpu"].is_string() && v["logical_cpus"].as_u64().unwrap() >= 1,
        "{v}"
    );
    assert_eq!(
        (&v["vertices_min"], &v["vertices_max"], &v["vertices_mean"]),
        (
            &serde_json::json!(50),
            &serde_json::json!(50),
            &serde_json::json!(50.0)
        )
    );
    assert!(v["us_per_step"].as_f64().unwrap() > 0.0);
}

#[test]
fn errors_are_one_line_on_stderr() {
    for args in [
        vec!["draw", "--out", "/tmp/x", "--vertices", "many"],
        vec!["coil", "--pi3", "0"],
        vec!["draw", "--out", "/tmp/x", "--height=-1"],
        vec!["run", "/no/such/file.toml", "--out", "/tmp/x"],
        vec!["frobnicate"],
    ] {
        let (code, err) = run_bin(&args);
        assert_eq!(code, Some(2), "{args:?}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("error: "), "{err}");
    }
    // A negative value given as a separate word reaches the validation, which names
    // the field (clap alone would read it as an unknown flag).
    for (args, field) in [
        (
            vec!["converge", "--height", "-0.5", "--out", "/tmp/x"],
            "setup.height",
        ),
        (
            vec!["analyze", "/tmp/x", "--planar-rest-amplitude", "-1"],
            "planar_rest_amplitude",
        ),
        (vec!["draw", "--out", "/tmp/x", "--height", "-1"], "height"),
    ] {
        let (code, err) = run_bin(&args);
        assert_eq!(code, Some(2), "{args:?}");
        assert!(err.contains(field), "{args:?}: {err}");
    }
}
