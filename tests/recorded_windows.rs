//! Regression cases: windows recorded from stitch's own runs (their peaks, as
//! `analysis.json` gives them, in `tests/data/recorded_windows.json`), classified
//! with and without the run's emission frequency, and runs of consecutive windows
//! (`tests/data/recorded_runs.json`) labelled with the persistence of disorder and
//! side kicks (`analysis::kind::persistent_patterns`). The line AB windows come from
//! `stitch line-ab --preset paper --coiling data/coiling_pi3_0.csv`, the others from
//! the default Pi3 = 0 diagram at Pi1 = 670 (`sweeps/pi3_0_pi1_670.toml`, recorded
//! with `landings_per_substep = 2`, or with three where the name says so; those
//! give the thread's radius at the contact point, the coiling curve's `a1`);
//! docs/validation.md, Labels for what is there.

use serde_json::Value;
use stitch::analysis::kind::{mark_transitions, persistent_patterns};
use stitch::analysis::spectrum::Peak;
use stitch::analysis::{Label, Rules, WindowFeatures, classify};

fn peaks(v: &Value) -> Vec<Peak> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| Peak {
            omega: p[0].as_f64().unwrap(),
            amplitude: p[1].as_f64().unwrap(),
            phase: p[2].as_f64().unwrap(),
        })
        .collect()
}

/// `label` or `unclassified/kind`.
fn outcome(c: &stitch::analysis::Classification) -> String {
    match c.kind {
        Some(k) if c.label == Label::Unclassified => format!("unclassified/{}", k.name()),
        _ => c.label.name().to_string(),
    }
}

#[test]
fn recorded_windows_keep_their_labels() {
    let text = include_str!("data/recorded_windows.json");
    let cases: Vec<Value> = serde_json::from_str(text).unwrap();
    assert_eq!(cases.len(), 15);
    for c in &cases {
        let (x, y) = (peaks(&c["x"]), peaks(&c["y"]));
        let mut w = WindowFeatures {
            x: &x,
            y: &y,
            d_omega: c["d_omega"].as_f64().unwrap(),
            std_x: c["std_x"].as_f64().unwrap(),
            std_y: c["std_y"].as_f64().unwrap(),
            belt_speed: c["v"].as_f64().unwrap(),
            emission_omega: c["emission_omega"].as_f64(),
            thread_radius: c["thread_radius"].as_f64(),
        };
        let oc: Vec<f64> = c["omega_c"].as_f64().into_iter().collect();
        let name = c["name"].as_str().unwrap();
        let got = classify(&w, &oc, &Rules::default());
        assert_eq!(outcome(&got), c["expect"].as_str().unwrap(), "{name}");
        w.emission_omega = None;
        let without = classify(&w, &oc, &Rules::default());
        let exp = c["expect_without_emission"].as_str().unwrap();
        assert_eq!(without.label.name(), exp, "{name}, without omega_e");
    }
}

/// One letter per label (`?` unclassified), as the runs' `expect` strings are written.
fn letter(l: Label) -> char {
    match l {
        Label::TranslatedCoiling => 'T',
        Label::Meanders => 'M',
        Label::AlternatingLoops => 'A',
        Label::DoubleCoiling => 'C',
        Label::DoubleMeanders => 'D',
        Label::StretchedCoiling => 'S',
        Label::WPattern => 'W',
        Label::SideKicks => 'K',
        Label::Catenary => '.',
        Label::Disorder => '#',
        Label::Unclassified => '?',
    }
}

#[test]
fn recorded_runs_keep_their_labels() {
    let text = include_str!("data/recorded_runs.json");
    let runs: Vec<Value> = serde_json::from_str(text).unwrap();
    assert_eq!(runs.len(), 3);
    for r in &runs {
        let name = r["name"].as_str().unwrap();
        let mut labels = Vec::new();
        let mut kinds = Vec::new();
        for w in r["windows"].as_array().unwrap() {
            let (x, y) = (peaks(&w["x"]), peaks(&w["y"]));
            let f = WindowFeatures {
                x: &x,
                y: &y,
                d_omega: w["d_omega"].as_f64().unwrap(),
                std_x: w["std_x"].as_f64().unwrap(),
                std_y: w["std_y"].as_f64().unwrap(),
                belt_speed: w["v"].as_f64().unwrap(),
                emission_omega: r["emission_omega"].as_f64(),
                thread_radius: w["thread_radius"].as_f64(),
            };
            let oc: Vec<f64> = w["omega_c"].as_f64().into_iter().collect();
            let c = classify(&f, &oc, &Rules::default());
            labels.push(c.label);
            kinds.push(c.kind);
        }
        let before: String = labels.iter().map(|&l| letter(l)).collect();
        let overlap = r["overlap"].as_u64().unwrap() as usize;
        let n = persistent_patterns(&mut labels, &mut kinds, overlap);
        mark_transitions(&labels, &mut kinds, overlap);
        let after: String = labels.iter().map(|&l| letter(l)).collect();
        assert_eq!(
            after,
            r["expect"].as_str().unwrap(),
            "{name} (before: {before})"
        );
        // The persistence relabels some windows, and only unclassified ones.
        assert!(n > 0, "{name}");
        for (b, a) in before.chars().zip(after.chars()) {
            assert!(b == a || b == '?', "{name}: {b} became {a}");
        }
        eprintln!("{name}:\n  windows alone     {before}\n  with persistence  {after}");
    }
}
