//! Sweeps: sharding and merging reproduce the single-process table byte for byte,
//! an interrupted sweep resumes to the same table, and mismatched directories are
//! refused. Uses `sweeps/tiny.toml` (three short ramps, about a second).

use std::path::{Path, PathBuf};
mod common;

fn run(args: &[&str]) -> i32 {
    common::stitch(args)
}

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stitch-sweep-{tag}-{}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    d
}

fn table(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("patterns.csv")).unwrap()
}

const TINY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/tiny.toml");

#[test]
fn three_shards_merge_to_the_single_process_table() {
    let single = tmp("single");
    let s = single.to_str().unwrap();
    assert_eq!(
        run(&["sweep", TINY, "--out", s, "--jobs", "2", "--quiet"]),
        0
    );
    let whole = table(&single);
    assert!(whole.lines().count() > 6, "{whole}");
    // Each job's CPU time is recorded, at most its wall time; the longest-first
    // schedule of them on 2 cores lies between the longest job and their sum.
    let sum: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(single.join("summary.json")).unwrap())
            .unwrap();
    let f = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap();
    let cpus: Vec<f64> = sum["jobs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| {
            let cpu = f(j, "ramp_cpu_seconds") + f(j, "settle_cpu_seconds");
            let wall = f(j, "ramp_wall_seconds") + f(j, "settle_wall_seconds");
            assert!(cpu > 0.0 && cpu <= wall * 1.01 + 0.01, "{cpu} {wall}");
            cpu
        })
        .collect();
    let total = f(&sum, "cpu_seconds");
    assert!((total - cpus.iter().sum::<f64>()).abs() < 1e-9, "{total}");
    let sched = f(&sum, "scheduled_seconds");
    let longest = cpus.iter().cloned().fold(0.0, f64::max);
    assert!(
        sched >= longest && sched < total,
        "{sched} {longest} {total}"
    );
    assert_eq!(sum["threads"], 2);
    let mut shards = Vec::new();
    for k in 1..=3 {
        let d = tmp(&format!("shard{k}"));
        let ds = d.to_str().unwrap().to_string();
        let sh = format!("{k}/3");
        assert_eq!(
            run(&["sweep", TINY, "--out", &ds, "--shard", &sh, "--quiet"]),
            0
        );
        // Each shard holds only its own job.
        let jobs = std::fs::read_dir(d.join("jobs")).unwrap().count();
        assert_eq!(jobs, 1, "shard {k}");
        shards.push(ds);
    }
    let merged = tmp("merged");
    let m = merged.to_str().unwrap();
    let mut args = vec!["merge"];
    args.extend(shards.iter().map(|s| s.as_str()));
    args.extend(["--out", m]);
    assert_eq!(run(&args), 0);
    assert_eq!(
        table(&merged),
        whole,
        "merged shards differ from one process"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(merged.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["missing"].as_array().unwrap().len(), 0);
    assert_eq!(summary["jobs"].as_array().unwrap().len(), 3);
    // A job merged twice is refused.
    let dup = tmp("dup");
    assert_eq!(
        run(&[
            "merge",
            &shards[0],
            &shards[0],
            "--out",
            dup.to_str().unwrap()
        ]),
        2
    );
    // The phase diagram of the merge: picture, regions, one example per label.
    assert_eq!(run(&["phase-diagram", m, "--compare", s]), 0);
    let png = std::fs::read(merged.join("phase_diagram.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let pd: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(merged.join("phase_diagram.json")).unwrap())
            .unwrap();
    assert_eq!(pd["agreement"]["fraction"].as_f64(), Some(1.0));
    // Provenance: version, command and the sweep's configuration.
    assert_eq!(pd["stitch_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(pd["command"], "phase-diagram");
    assert_eq!(pd["config"]["name"], "tiny");
    assert_eq!(pd["compare"].as_str(), Some(s));
    let examples = pd["examples"].as_array().unwrap();
    assert!(!examples.is_empty());
    // Parameters are written without float dust (10 significant digits).
    for e in examples {
        let (h, v) = (e["h"].as_f64().unwrap(), e["v"].as_f64().unwrap());
        assert!(h == stitch::io::round_param(h) && v == stitch::io::round_param(v));
    }
    for e in examples {
        let f = merged
            .join("examples")
            .join(format!("{}.png", e["label"].as_str().unwrap()));
        assert!(f.exists(), "{}", f.display());
    }
    for d in shards
        .iter()
        .map(PathBuf::from)
        .chain([single, merged, dup])
    {
        std::fs::remove_dir_all(d).ok();
    }
}

#[test]
fn an_interrupted_sweep_resumes_to_the_same_table() {
    let whole = tmp("whole");
    assert_eq!(
        run(&["sweep", TINY, "--out", whole.to_str().unwrap(), "--quiet"]),
        0
    );
    // Budgets stopping every job in its settling phase (300 of 500 steps) and then
    // in its ramp (300 steps in, after the checkpoint at 200).
    for budget in ["300", "800"] {
        let d = tmp(&format!("resume{budget}"));
        let ds = d.to_str().unwrap();
        let args = [
            "sweep",
            TINY,
            "--out",
            ds,
            "--quiet",
            "--step-budget",
            budget,
        ];
        assert_eq!(run(&args), 0);
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(s["missing"].as_array().unwrap().len(), 3, "budget {budget}");
        assert_eq!(run(&["sweep", TINY, "--out", ds, "--quiet"]), 0);
        assert_eq!(table(&d), table(&whole), "budget {budget}");
        // The record saved piecewise with the checkpoints is the uninterrupted one.
        for j in ["job-000-h-at-0.02", "job-001-h-at-0.04", "job-002-v-at-0.5"] {
            let rec = |root: &Path| {
                std::fs::read_to_string(root.join("jobs").join(j).join("ramp/contact.csv")).unwrap()
            };
            assert!(
                rec(&d) == rec(&whole),
                "budget {budget}: {j}/ramp/contact.csv differs"
            );
        }
        let r: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(d.join("jobs/job-000-h-at-0.02/result.json")).unwrap(),
        )
        .unwrap();
        assert_eq!(r["resumed"], true);
        std::fs::remove_dir_all(&d).ok();
    }
    // A directory locked by a live process is refused; a stale lock is taken over.
    std::fs::write(whole.join("sweep.lock"), format!("{} 1", hostname())).unwrap();
    assert_eq!(
        run(&["sweep", TINY, "--out", whole.to_str().unwrap(), "--quiet"]),
        2
    );
    std::fs::write(
        whole.join("sweep.lock"),
        format!("{} 999999999", hostname()),
    )
    .unwrap();
    assert_eq!(
        run(&["sweep", TINY, "--out", whole.to_str().unwrap(), "--quiet"]),
        0
    );
    assert!(!whole.join("sweep.lock").exists());
    // A different sweep in the same directory is refused.
    let other = whole.join("other.toml");
    let text = std::fs::read_to_string(TINY)
        .unwrap()
        .replace("settle = 50.0", "settle = 60.0");
    std::fs::write(&other, text).unwrap();
    assert_eq!(
        run(&[
            "sweep",
            other.to_str().unwrap(),
            "--out",
            whole.to_str().unwrap(),
            "--quiet"
        ]),
        2
    );
    // The same sweep begun by another version (0.1.0 wrote no `stitch_version`) is
    // refused; with the version stamped back, it is the same sweep again.
    let sj = whole.join("sweep.json");
    let stamped = std::fs::read_to_string(&sj).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&stamped).unwrap();
    assert_eq!(v["stitch_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(v["command"], "sweep");
    assert_eq!(v["name"], "tiny");
    v.as_object_mut().unwrap().remove("stitch_version");
    std::fs::write(&sj, v.to_string()).unwrap();
    let w = whole.to_str().unwrap();
    assert_eq!(run(&["sweep", TINY, "--out", w, "--quiet"]), 2);
    std::fs::write(&sj, &stamped).unwrap();
    assert_eq!(run(&["sweep", TINY, "--out", w, "--quiet"]), 0);
    assert_eq!(
        run(&[
            "sweep",
            TINY,
            "--out",
            whole.to_str().unwrap(),
            "--shard",
            "4/3"
        ]),
        2
    );
    let fresh = tmp("badjitter");
    let w = fresh.to_str().unwrap();
    assert_eq!(run(&["sweep", TINY, "--out", w, "--jitter=-1e-6"]), 2);
    assert!(
        !fresh.exists(),
        "a bad --jitter is refused before anything is written"
    );
    std::fs::remove_dir_all(&whole).ok();
}

/// `--reclassify` labels the recorded windows again without running a step: the
/// tables of the run that recorded them come back byte for byte from tampered
/// ones, a changed record changes its labels, an unfinished job is left missing, and
/// another configuration is refused in one line naming the field.
#[test]
fn a_recorded_sweep_is_classified_again_without_running_a_step() {
    let d = tmp("reclassify");
    let ds = d.to_str().unwrap();
    assert_eq!(run(&["sweep", TINY, "--out", ds, "--quiet"]), 0);
    let read = |p: &str| std::fs::read_to_string(d.join(p)).unwrap();
    let j0 = "jobs/job-000-h-at-0.02";
    let (whole, res0, rec0) = (
        table(&d),
        read(&format!("{j0}/result.json")),
        read(&format!("{j0}/ramp/contact.csv")),
    );
    let cp = d.join(j0).join("ramp/checkpoint.json");
    let cp_time = std::fs::metadata(&cp).unwrap().modified().unwrap();
    // Tamper with the labels of the sweep's table and of a job's; drop another job's
    // result.json and patterns.csv.
    std::fs::write(
        d.join("patterns.csv"),
        whole.replace("catenary", "disorder"),
    )
    .unwrap();
    let jt = read(&format!("{j0}/patterns.csv"));
    std::fs::write(
        d.join(j0).join("patterns.csv"),
        jt.replace("catenary", "disorder"),
    )
    .unwrap();
    for f in ["result.json", "patterns.csv"] {
        std::fs::remove_file(d.join("jobs/job-001-h-at-0.04").join(f)).unwrap();
    }
    assert_eq!(run(&["sweep", TINY, "--out", ds, "--reclassify"]), 0);
    assert_eq!(table(&d), whole);
    assert_eq!(read(&format!("{j0}/result.json")), res0);
    assert_eq!(read(&format!("{j0}/ramp/contact.csv")), rec0);
    assert_eq!(
        std::fs::metadata(&cp).unwrap().modified().unwrap(),
        cp_time,
        "no step was run"
    );
    let s: serde_json::Value = serde_json::from_str(&read("summary.json")).unwrap();
    assert_eq!(
        s["reclassified"]["stitch_version"],
        env!("CARGO_PKG_VERSION")
    );
    assert_eq!(s["jobs"].as_array().unwrap().len(), 3);
    // A record whose contact point is put at rest is classified again: catenary.
    let rest: String = rec0
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                return format!("{l}\n");
            }
            let f: Vec<&str> = l.split(',').collect();
            format!("{},0.1,0.0,{},{}\n", f[0], f[3], f[4])
        })
        .collect();
    std::fs::write(d.join(j0).join("ramp/contact.csv"), rest).unwrap();
    // An unfinished job (its ramp not done) is left as it is, and missing.
    std::fs::remove_file(d.join("jobs/job-002-v-at-0.5/ramp/done.json")).unwrap();
    assert_eq!(run(&["phase-diagram", ds, "--reclassify"]), 0);
    let rows = table(&d);
    let job0: Vec<&str> = rows
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(6) == Some("0"))
        .collect();
    assert!(!job0.is_empty());
    assert!(
        job0.iter().all(|l| l.split(',').nth(2) == Some("catenary")),
        "{rows}"
    );
    assert!(
        !rows
            .lines()
            .skip(1)
            .any(|l| l.split(',').nth(6) == Some("2"))
    );
    let s: serde_json::Value = serde_json::from_str(&read("summary.json")).unwrap();
    assert_eq!(s["missing"], serde_json::json!([2]));
    assert!(d.join("phase_diagram.png").exists());
    // Another configuration is refused, naming what differs; nothing is rewritten.
    let other = d.join("other.toml");
    let text = std::fs::read_to_string(TINY)
        .unwrap()
        .replace("settle = 50.0", "settle = 60.0");
    std::fs::write(&other, text).unwrap();
    let before = table(&d);
    let (code, err) = common::run_stitch([
        "sweep",
        other.to_str().unwrap(),
        "--out",
        ds,
        "--reclassify",
    ]);
    assert_eq!(code, 2);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("settle") && err.contains("--reclassify"),
        "{err}"
    );
    let (code, err) = common::run_stitch([
        "sweep",
        TINY,
        "--out",
        ds,
        "--reclassify",
        "--jitter",
        "1e-5",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("base.numerics.jitter"), "{err}");
    assert_eq!(table(&d), before);
    std::fs::remove_dir_all(&d).ok();
}

/// The SLURM array script, driven by the variables SLURM sets, writes one shard per
/// task; their merge equals the single-process table.
#[test]
fn the_slurm_array_script_runs_shards_that_merge() {
    let out = tmp("slurm");
    let single = tmp("slurm-single");
    assert_eq!(
        run(&["sweep", TINY, "--out", single.to_str().unwrap(), "--quiet"]),
        0
    );
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/slurm_sweep.sh");
    for k in 1..=3 {
        let st = std::process::Command::new("bash")
            .arg(script)
            .arg(TINY)
            .arg(&out)
            .env("SLURM_ARRAY_TASK_ID", k.to_string())
            .env("SLURM_ARRAY_TASK_MIN", "1")
            .env("SLURM_ARRAY_TASK_MAX", "3")
            .env_remove("SLURM_ARRAY_TASK_COUNT")
            .env("STITCH", env!("CARGO_BIN_EXE_stitch"))
            .status()
            .unwrap();
        assert!(st.success(), "task {k}");
    }
    let shards: Vec<String> = (1..=3)
        .map(|k| out.join(format!("shard-{k}")).display().to_string())
        .collect();
    let merged = out.join("merged");
    let mut args = vec!["merge"];
    args.extend(shards.iter().map(|s| s.as_str()));
    let m = merged.display().to_string();
    args.extend(["--out", m.as_str()]);
    assert_eq!(run(&args), 0);
    assert_eq!(table(&merged), table(&single));
    std::fs::remove_dir_all(&out).ok();
    std::fs::remove_dir_all(&single).ok();
}

fn hostname() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .unwrap_or_default()
        .trim()
        .to_string()
}

/// Every sweep file shipped in `sweeps/` reads and validates, and the coiling curve
/// it classifies with exists (a broken file would only show after hours of jobs).
#[test]
fn every_shipped_sweep_file_validates_and_finds_its_coiling_curve() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let c = stitch::sweep::SweepConfig::from_file(&p)
            .unwrap_or_else(|e| panic!("{}: {}", p.display(), stitch::error::chain(&e)));
        assert!(!c.jobs().is_empty(), "{}: no jobs", p.display());
        if let Some(f) = &c.coiling {
            assert!(
                f.is_file(),
                "{}: coiling curve {} missing",
                p.display(),
                f.display()
            );
        }
        n += 1;
    }
    assert!(n >= 4, "{n} sweep files in {}", dir.display());
}
