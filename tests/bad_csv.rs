//! Bad input never panics, CSV inputs: real contact records, coiling curves and
//! pattern tables, mutated in every way a damaged, truncated or hand-edited file can
//! be, are given to `analyze`, `phase-diagram` and `merge`. Each mutation is refused
//! with exit code 2 and one line naming the file and the line, unless it is listed
//! as still valid (the runner and judge: `common/mutate.rs`).

mod common;
use common::mutate::*;
use serde_json::Value;
use std::path::Path;

// ---------------------------------------------------------------------------------
// CSV inputs
// ---------------------------------------------------------------------------------

/// The mutations of a CSV text (header, then rows): (name, text, the line the
/// message must name, if any). `numeric` are the columns holding numbers; `time`
/// the column that must increase, if any.
fn csv_mutations(
    text: &str,
    numeric: &[usize],
    time: Option<usize>,
) -> Vec<(String, String, Option<usize>)> {
    let lines: Vec<&str> = text.lines().collect();
    let with = |k: usize, row: String| {
        let mut l: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
        l[k] = row;
        l.join("\n") + "\n"
    };
    let field_set = |k: usize, c: usize, val: &str| {
        let mut f: Vec<&str> = lines[k].split(',').collect();
        f[c] = val;
        with(k, f.join(","))
    };
    let (r, line) = (3, 4); // the fourth line: third data row
    let mut out = vec![
        ("empty file".to_string(), String::new(), None),
        ("header only".into(), format!("{}\n", lines[0]), None),
        ("no header".into(), lines[1..].join("\n") + "\n", Some(1)),
        (
            "truncated line".into(),
            with(r, lines[r].rsplit_once(',').unwrap().0.to_string()),
            Some(line),
        ),
        (
            "extra field".into(),
            with(r, format!("{},1.0", lines[r])),
            Some(line),
        ),
        (
            "truncated file".into(),
            format!("{}\n{}", lines[..r].join("\n"), &lines[r][..1]),
            Some(line),
        ),
        (
            "not UTF-8".into(),
            String::from_utf8_lossy(&[]).into_owned() + &lines[..r].join("\n") + "\n\u{0}\u{7f}",
            None,
        ),
    ];
    for &c in numeric {
        let col = lines[0].split(',').nth(c).unwrap();
        for (what, val) in [
            ("text", "abc"),
            ("NaN", "NaN"),
            ("inf", "inf"),
            ("empty", ""),
        ] {
            out.push((format!("{what} in {col}"), field_set(r, c, val), Some(line)));
        }
    }
    if let Some(c) = time {
        let mut l: Vec<&str> = lines.clone();
        l.swap(r, r + 1);
        out.push(("unsorted time".into(), l.join("\n") + "\n", Some(line + 1)));
        let mut l: Vec<&str> = lines.clone();
        l.insert(r + 1, lines[r]);
        out.push(("repeated time".into(), l.join("\n") + "\n", Some(line + 1)));
        let t: f64 = lines[r].split(',').nth(c).unwrap().parse().unwrap();
        out.push((
            "non-uniform time".into(),
            field_set(r, c, &format!("{}", t + 0.03)),
            // Found by the analysis, which counts samples: named as the data line
            // of a file without comments.
            None,
        ));
    }
    out
}

/// Check `muts` run by `cmd(file)`: exit 2, one line naming `name` and the line.
fn csv_outcomes(
    what: &str,
    dir: &Path,
    name: &str,
    muts: &[(String, String, Option<usize>)],
    accepted: &[&str],
    cmd: impl Fn(&Path) -> Vec<String> + Sync,
) -> (usize, usize) {
    let outcomes = parallel(muts.len(), |k| {
        let d = dir.join(format!("{what}-{k}"));
        std::fs::create_dir_all(&d).unwrap();
        let mut bytes = muts[k].1.clone().into_bytes();
        if muts[k].0 == "not UTF-8" {
            bytes.push(0xff);
        }
        std::fs::write(d.join(name), bytes).unwrap();
        let args = cmd(&d);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, stderr) = stitch(dir, &args);
        Outcome {
            name: muts[k].0.clone(),
            code,
            stderr,
        }
    });
    judge(what, &outcomes, accepted, |o| {
        let k = muts.iter().position(|m| m.0 == o.name).unwrap();
        match muts[k].2 {
            Some(l) => format!("{what}-{k}/{name}: line {l}:"),
            None => format!("{what}-{k}/{name}: "),
        }
    })
}

/// A coiling contact record: 200 samples of a circle of radius 0.05.
fn contact_csv() -> String {
    let mut s = String::from("t,x,y,h,v\n");
    for i in 0..200 {
        let t = 0.1 * i as f64;
        s.push_str(&format!(
            "{t:?},{:?},{:?},0.5,0.0\n",
            0.05 * t.cos(),
            0.05 * t.sin()
        ));
    }
    s
}

/// Mutations of CSV inputs that still make a valid file.
const ACCEPTED_CONTACT: &[&str] = &[];
/// A coiling curve's branches are sorted by `h` on reading.
const ACCEPTED_COILING: &[&str] = &["unsorted h"];
/// A job's table without rows: a job without analysis windows.
const ACCEPTED_PATTERNS: &[&str] = &["header only"];

#[test]
fn every_mutation_of_a_csv_input_is_refused_with_one_line_naming_file_and_line() {
    let s = Scratch::new("csv");
    let analyze = |d: &Path, extra: &[&str]| -> Vec<String> {
        let mut a: Vec<String> = [
            "analyze",
            d.to_str().unwrap(),
            "--window",
            "64",
            "--hop",
            "32",
            "--no-plots",
        ]
        .iter()
        .map(|x| x.to_string())
        .collect();
        a.extend(extra.iter().map(|x| x.to_string()));
        a
    };
    // `stitch analyze DIR`: DIR/contact.csv.
    let contact = contact_csv();
    let base = s.0.join("base");
    std::fs::create_dir_all(&base).unwrap();
    std::fs::write(base.join("contact.csv"), &contact).unwrap();
    let (code, err) = stitch(
        &s.0,
        &analyze(&base, &["--omega-c", "1.0"])
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
    );
    assert_eq!(code, Some(0), "{err}");
    let muts = csv_mutations(&contact, &[0, 1, 2, 3, 4], Some(0));
    csv_outcomes(
        "contact",
        &s.0,
        "contact.csv",
        &muts,
        ACCEPTED_CONTACT,
        |d| analyze(d, &["--omega-c", "1.0"]),
    );

    // `--coiling FILE` of `stitch analyze`.
    let coiling = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/coiling_pi3_0.csv"
    ))
    .unwrap();
    let muts = csv_mutations(&coiling, &[0, 1], None);
    let mut muts = muts;
    let lines: Vec<&str> = coiling.lines().collect();
    let mut l = lines.clone();
    l.insert(4, lines[3]);
    muts.push(("repeated h".into(), l.join("\n") + "\n", Some(5)));
    let mut l = lines.clone();
    l.swap(3, 4);
    muts.push(("unsorted h".into(), l.join("\n") + "\n", None));
    let mut f: Vec<String> = lines[3].split(',').map(String::from).collect();
    f[1] = "-0.1".into();
    let mut l: Vec<String> = lines.iter().map(|x| x.to_string()).collect();
    l[3] = f.join(",");
    muts.push(("negative omega".into(), l.join("\n") + "\n", Some(4)));
    csv_outcomes(
        "coiling",
        &s.0,
        "coiling.csv",
        &muts,
        ACCEPTED_COILING,
        |d| {
            analyze(
                &base,
                &["--coiling", d.join("coiling.csv").to_str().unwrap()],
            )
        },
    );

    // `--coiling FILE` of `stitch phase-diagram`, on a sweep of one short ramp.
    std::fs::write(s.0.join("micro.toml"), MICRO_SWEEP).unwrap();
    let (code, err) = stitch(&s.0, &["sweep", "micro.toml", "--out", "sw", "--quiet"]);
    assert_eq!(code, Some(0), "{err}");
    csv_outcomes(
        "diagram",
        &s.0,
        "coiling.csv",
        &muts,
        ACCEPTED_COILING,
        |d| {
            copy_dir(&s.0.join("sw"), &d.join("sw"));
            let c = d.join("coiling.csv");
            [
                "phase-diagram",
                d.join("sw").to_str().unwrap(),
                "--coiling",
                c.to_str().unwrap(),
            ]
            .map(String::from)
            .to_vec()
        },
    );

    // `stitch merge`: each directory's summary.json ...
    let summary = std::fs::read_to_string(s.0.join("sw/summary.json")).unwrap();
    let mut no_jobs: Value = serde_json::from_str(&summary).unwrap();
    no_jobs.as_object_mut().unwrap().remove("jobs");
    for (k, text) in [
        summary[..summary.len() / 2].to_string(),
        String::new(),
        no_jobs.to_string(),
    ]
    .iter()
    .enumerate()
    {
        let d = s.0.join(format!("summary-{k}"));
        copy_dir(&s.0.join("sw"), &d);
        std::fs::write(d.join("summary.json"), text).unwrap();
        let (code, err) = stitch(
            &s.0,
            &["merge", d.to_str().unwrap(), "--out", &format!("msum-{k}")],
        );
        assert!(
            code == Some(2)
                && err.trim().lines().count() == 1
                && err.contains(&format!("summary-{k}/summary.json: ")),
            "summary.json mutation {k}: exit {code:?}, {err:?}"
        );
    }
    // ... and each job's patterns.csv.
    let job = "jobs/job-000-h-at-0/patterns.csv";
    let patterns = std::fs::read_to_string(s.0.join("sw").join(job)).unwrap();
    let muts = csv_mutations(&patterns, &[0, 1, 6, 7], None);
    let outcomes = parallel(muts.len(), |k| {
        let d = s.0.join(format!("patterns-{k}"));
        copy_dir(&s.0.join("sw"), &d);
        let mut bytes = muts[k].1.clone().into_bytes();
        if muts[k].0 == "not UTF-8" {
            bytes.push(0xff);
        }
        std::fs::write(d.join(job), bytes).unwrap();
        let (code, stderr) = stitch(
            &s.0,
            &[
                "merge",
                d.to_str().unwrap(),
                "--out",
                &format!("merged-{k}"),
            ],
        );
        Outcome {
            name: muts[k].0.clone(),
            code,
            stderr,
        }
    });
    judge("patterns", &outcomes, ACCEPTED_PATTERNS, |o| {
        let k = muts.iter().position(|m| m.0 == o.name).unwrap();
        match muts[k].2 {
            Some(l) => format!("patterns-{k}/{job}: line {l}:"),
            None => format!("patterns-{k}/{job}: "),
        }
    });
}
