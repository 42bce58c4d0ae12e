//! Regression cases: windows recorded from stitch's own runs (their peaks, as
//! `analysis.json` gives them, in `tests/data/recorded_windows.json`), classified
//! with and without the run's emission frequency. The line AB windows come from
//! `stitch line-ab --preset paper --coiling data/coiling_pi3_0.csv`, the others from
//! the default Pi3 = 0 diagram at Pi1 = 670 (`sweeps/pi3_0_pi1_670.toml`);
//! docs/validation.md, Labels for what is there.

use serde_json::Value;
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
    assert_eq!(cases.len(), 5);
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
