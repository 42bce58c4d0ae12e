//! Numerics presets in files and on the command line: `preset = "paper"` gives the
//! paper's values, a field written next to it overrides the preset's value, the
//! `--preset` option replaces the file's preset but not its fields, a run records
//! what it used, and a bad preset name is one line and exit code 2.

mod common;

use std::path::{Path, PathBuf};
use stitch::scenario::Scenario;
use stitch::sim::{Landing, Numerics, Preset, Scheme};
use stitch::sweep::SweepConfig;

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stitch-preset-{tag}-{}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Exit code 2 and a single line on standard error containing `needle`.
fn assert_one_line(what: &str, (code, err): (i32, String), needle: &str) {
    assert_eq!(code, 2, "{what}: exit code {code}, stderr {err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{what}: not one line: {err}");
    assert!(lines[0].contains(needle), "{what}: no `{needle}` in {err}");
}

const SCENARIO: &str = "[setup]\nheight = 0.86\nduration = 2.0\n[output]\nsnapshot_every = 0.0\n";

#[test]
fn a_scenario_names_a_preset_and_overrides_its_fields() {
    let sc = Scenario::from_toml(
        &format!("{SCENARIO}[numerics]\npreset = \"paper\"\njitter = 1e-6\n"),
        "t",
    )
    .unwrap();
    assert_eq!(
        sc.numerics,
        Numerics {
            jitter: 1e-6,
            ..Numerics::paper()
        }
    );
    // No [numerics] at all: the defaults.
    let sc = Scenario::from_toml(SCENARIO, "t").unwrap();
    assert_eq!(sc.numerics, Numerics::default());
}

#[test]
fn the_command_line_preset_replaces_the_files_preset_not_its_fields() {
    let d = tmp("cli");
    let f = write(
        &d,
        "s.toml",
        &format!("{SCENARIO}[numerics]\npreset = \"default\"\nh = 0.05\n"),
    );
    let plain = Scenario::from_file_with_preset(&f, None).unwrap();
    assert_eq!(
        (plain.numerics.scheme, plain.numerics.h),
        (Scheme::Bdf2, 0.05)
    );
    let paper = Scenario::from_file_with_preset(&f, Some(Preset::Paper)).unwrap();
    assert_eq!(
        paper.numerics,
        Numerics {
            h: 0.05,
            ..Numerics::paper()
        }
    );
    // A file without [numerics] gets the table.
    let bare = write(&d, "bare.toml", SCENARIO);
    let sc = Scenario::from_file_with_preset(&bare, Some(Preset::Paper)).unwrap();
    assert_eq!(sc.numerics, Numerics::paper());
    // The shipped sweep: its base jitter stays, the rest is the paper's.
    let sweep = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/pi3_0.toml");
    let plain = SweepConfig::from_file(&sweep).unwrap();
    let cfg = SweepConfig::from_file_with_preset(&sweep, Some(Preset::Paper)).unwrap();
    assert_eq!(
        cfg.base.numerics,
        Numerics {
            jitter: plain.base.numerics.jitter,
            ..Numerics::paper()
        }
    );
    assert!(plain.base.numerics.jitter > 0.0);
    assert_eq!(
        cfg.coiling, plain.coiling,
        "the coiling file's path is kept"
    );
    assert_eq!(cfg.jobs().len(), plain.jobs().len());
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_run_records_its_preset_and_its_recorded_config_reads_back_the_same() {
    let d = tmp("run");
    let f = write(
        &d,
        "s.toml",
        &format!("{SCENARIO}[numerics]\npreset = \"paper\"\nh = 0.05\n"),
    );
    let out = d.join("out");
    let (code, err) = common::run_stitch([
        "run",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let recorded = std::fs::read_to_string(out.join("config.toml")).unwrap();
    assert!(recorded.contains("preset = \"paper\""), "{recorded}");
    let back = Scenario::from_toml(&recorded, "config.toml").unwrap();
    assert_eq!(
        (back.numerics.scheme, back.numerics.h),
        (Scheme::Euler, 0.05)
    );
    assert_eq!(back.numerics.landing, Landing::RollBackGreedy);
    assert_eq!(back.numerics.emission_length, 0.005);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_bad_preset_name_is_one_line_and_exit_code_2() {
    let d = tmp("bad");
    let f = write(
        &d,
        "s.toml",
        &format!("{SCENARIO}[numerics]\npreset = \"papr\"\n"),
    );
    let out = d.join("o");
    let o = out.to_str().unwrap();
    // The error points at the line of the key (line 7: after the five of SCENARIO
    // and the table's header), not at the table.
    assert_one_line(
        "scenario file",
        common::run_stitch(["run", f.to_str().unwrap(), "--out", o, "--quiet"]),
        "line 7, column 10",
    );
    let g = write(
        &d,
        "g.toml",
        &format!("{SCENARIO}[numerics]\npreset = \"paper\"\nhh = 0.1\n"),
    );
    let (code, err) = common::run_stitch(["run", g.to_str().unwrap(), "--out", o, "--quiet"]);
    assert_one_line("unknown key", (code, err.clone()), "unknown field `hh`");
    assert!(err.contains("line 8, column 1"), "{err}");
    let sweep = write(
        &d,
        "w.toml",
        "name = \"w\"\nsettle = 10.0\n[base]\nnumerics = { preset = \"papr\" }\n\
         [[ramps]]\nvary = \"h\"\nat = [0.02]\nfrom = 0.6\nto = 0.7\nrate = 1e-3\n",
    );
    assert_one_line(
        "sweep file",
        common::run_stitch(["sweep", sweep.to_str().unwrap(), "--out", o, "--quiet"]),
        "unknown variant `papr`",
    );
    for cmd in [
        vec!["line-ab", "--out", o, "--preset", "papr"],
        vec![
            "coil", "--pi3", "0", "--from", "0.8", "--to", "0.9", "--out", o, "--preset", "papr",
        ],
        vec![
            "sweep",
            sweep.to_str().unwrap(),
            "--out",
            o,
            "--preset",
            "papr",
        ],
    ] {
        assert_one_line(
            cmd[0],
            common::run_stitch(&cmd),
            "unknown numerics preset `papr` (the presets are default, paper)",
        );
    }
    assert!(!out.exists(), "nothing was run");
    std::fs::remove_dir_all(&d).ok();
}
