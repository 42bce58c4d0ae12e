//! Tests of the VTK writers (a module of `vtk.rs`, split out to keep files short).

use super::*;
use crate::math::Vec3;
use crate::model::Model;

fn tmp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("stitch-vtk-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A descending coil with tapering radius, rotating, with deterministic spins.
fn coil(n: usize) -> Thread {
    let pos: Vec<Vec3> = (0..n)
        .map(|i| {
            let s = i as f64 / (n - 1) as f64;
            let z = (1.0 - s) * (1.0 - s);
            let rho = 0.2 * (1.0 - (-6.0 * s).exp());
            let phi = 12.0 * s;
            Vec3::new(rho * phi.cos(), rho * phi.sin(), z)
        })
        .collect();
    let mut th = Thread::from_polyline(pos, 1.0);
    for j in 0..th.n_edges() {
        let l = (th.pos[j + 1] - th.pos[j]).norm();
        let a = 0.05 - 0.03 * j as f64 / th.n_edges() as f64;
        th.vol[j] = std::f64::consts::PI * a * a * l;
        th.spin[j] = (1.7 * j as f64).sin();
    }
    for (i, p) in th.pos.clone().iter().enumerate() {
        th.vel[i] = Vec3::new(
            -2.0 * p.y(),
            2.0 * p.x(),
            -1.0 - p.z() + 0.1 * (i as f64).cos(),
        );
    }
    th
}

/// Minimal well-formedness check: tags balance, attributes are quoted.
fn check_xml(s: &str) {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = s;
    while let Some(i) = rest.find('<') {
        assert!(!rest[..i].contains('>'), "stray '>' in text");
        let j = rest[i..].find('>').expect("unclosed tag") + i;
        let tag = &rest[i + 1..j];
        assert_eq!(
            tag.matches('"').count() % 2,
            0,
            "unbalanced quotes in <{tag}>"
        );
        if tag.starts_with('?') {
            assert!(tag.ends_with('?'));
        } else if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(
                stack.pop().as_deref(),
                Some(name.trim()),
                "mismatched </{name}>"
            );
        } else if !tag.ends_with('/') {
            stack.push(tag.split_whitespace().next().unwrap().to_string());
        }
        rest = &rest[j + 1..];
    }
    assert!(rest.trim().is_empty());
    assert!(stack.is_empty(), "unclosed elements {stack:?}");
}

/// The whitespace-separated values of the DataArray called `name`.
fn array_values(s: &str, name: &str) -> Vec<String> {
    let key = format!("Name=\"{name}\"");
    let start = s.find(&key).unwrap_or_else(|| panic!("no array {name}"));
    let body_start = s[start..].find('>').unwrap() + start + 1;
    let body_end = s[body_start..].find("</DataArray>").unwrap() + body_start;
    s[body_start..body_end]
        .split_whitespace()
        .map(str::to_string)
        .collect()
}

#[test]
fn densities_integrate_to_model_dissipation() {
    let th = coil(40);
    let model = Model {
        twist_factor: 0.5,
        spin_penalty: 0.01,
        mu: 1.3,
        ..Model::default()
    };
    let f = snapshot_fields(&th, model.mu, model.twist_factor, model.spin_penalty);
    let g = Geometry::new(&th);
    let mut q = Vec::new();
    th.pack_q(&mut q);
    let want = model.dissipation(&th, &g, &q);
    let integ = |d: &[f64]| d.iter().zip(&g.vor).map(|(a, b)| a * b).sum::<f64>();
    let got = [
        integ(&f.dissipation_stretch),
        integ(&f.dissipation_bend),
        integ(&f.dissipation_twist),
    ];
    for k in 0..3 {
        assert!(want[k] > 0.0);
        assert!(
            (got[k] - want[k]).abs() <= 1e-12 * want[k],
            "mode {k}: {} vs {}",
            got[k],
            want[k]
        );
    }
    // Radius: mean of the adjacent edges.
    assert!((f.radius[0] - g.radius(0)).abs() < 1e-15);
    assert!((f.radius[5] - 0.5 * (g.radius(4) + g.radius(5))).abs() < 1e-15);
    assert!((f.radius[39] - g.radius(38)).abs() < 1e-15);
}

#[test]
fn vtp_is_well_formed_with_all_arrays() {
    let th = coil(33);
    let f = snapshot_fields(&th, 1.0, 1.0, 0.0);
    let dir = tmp_dir("vtp");
    let path = dir.join("one.vtp");
    write_vtp(&path, &th, &f).unwrap();
    let s = std::fs::read_to_string(&path).unwrap();
    check_xml(&s);
    assert!(s.contains("type=\"PolyData\""));
    assert!(s.contains("NumberOfPoints=\"33\""));
    assert!(s.contains("NumberOfLines=\"1\""));
    for (name, nc) in [
        ("velocity", 3),
        ("radius", 1),
        ("lagrangian", 1),
        ("spin", 1),
        ("dissipation_stretch", 1),
        ("dissipation_bend", 1),
        ("dissipation_twist", 1),
        ("dissipation_total", 1),
        ("Points", 3),
    ] {
        assert_eq!(array_values(&s, name).len(), 33 * nc, "{name}");
    }
    // Bit-exact round trip of the positions.
    let pts: Vec<f64> = array_values(&s, "Points")
        .iter()
        .map(|v| v.parse().unwrap())
        .collect();
    let want: Vec<f64> = th.pos.iter().flat_map(|p| p.0).collect();
    assert_eq!(pts, want);
    let conn = array_values(&s, "connectivity");
    assert_eq!(conn.len(), 33);
    assert_eq!(conn.last().map(String::as_str), Some("32"));
    assert_eq!(array_values(&s, "offsets"), vec!["33".to_string()]);
    // Deterministic.
    assert_eq!(vtp_string(&th, &f).unwrap(), s);
}

#[test]
fn degenerate_and_bad_input() {
    for n in [0usize, 1] {
        let th = Thread::from_polyline(vec![Vec3::EZ; n], 1.0);
        let f = snapshot_fields(&th, 1.0, 1.0, 0.0);
        let s = vtp_string(&th, &f).unwrap();
        check_xml(&s);
        assert!(s.contains(&format!("NumberOfPoints=\"{n}\"")));
        assert!(s.contains("NumberOfLines=\"0\""));
    }
    let mut th = coil(5);
    let f = snapshot_fields(&th, 1.0, 1.0, 0.0);
    th.vel[2] = Vec3::new(f64::NAN, 0.0, 0.0);
    let e = vtp_string(&th, &f).unwrap_err();
    assert!(matches!(e, StitchError::Config(_)), "{e}");
    let short = SnapshotFields {
        radius: vec![0.0; 2],
        ..f.clone()
    };
    assert!(vtp_string(&coil(5), &short).is_err());
    let bad = Path::new("/nonexistent/dir/x.vtp");
    assert!(matches!(
        write_vtp(bad, &coil(5), &f),
        Err(StitchError::Io(_))
    ));
    assert!(PvdWriter::create(Path::new("/nonexistent/dir/x.pvd")).is_err());
}

#[test]
fn pvd_lists_every_snapshot_and_survives_interruption() {
    let dir = tmp_dir("pvd");
    let pvd = dir.join("thread.pvd");
    let mut w = PvdWriter::create(&pvd).unwrap();
    check_xml(&std::fs::read_to_string(&pvd).unwrap());
    let times = [0.0, 0.125, 1.0 / 3.0, 2.5e3];
    for (k, &t) in times.iter().enumerate() {
        let th = coil(10 + k);
        let f = snapshot_fields(&th, 1.0, 1.0, 0.0);
        let file = w.write_snapshot(t, &th, &f).unwrap();
        assert!(file.ends_with(format!("thread_{k:06}.vtp")));
        // After every append the collection on disk is complete and valid.
        let text = std::fs::read_to_string(&pvd).unwrap();
        check_xml(&text);
        assert_eq!(text.matches("<DataSet ").count(), k + 1);
    }
    let text = std::fs::read_to_string(&pvd).unwrap();
    assert!(text.contains("type=\"Collection\""));
    assert!(text.contains("file=\"thread_000003.vtp\""));
    let back = PvdWriter::open(&pvd).unwrap();
    assert_eq!(back.entries().len(), 4);
    for (k, (t, f)) in back.entries().iter().enumerate() {
        assert_eq!(*t, times[k], "time round-trips exactly");
        assert!(dir.join(f).is_file(), "{f} exists");
    }
    assert!(!dir.join("thread.pvd.tmp").exists());
    // Escaping and resume.
    let mut r = PvdWriter::open(&pvd).unwrap();
    r.append(3e3, "a&b \"c\".vtp").unwrap();
    let again = PvdWriter::open(&pvd).unwrap();
    assert_eq!(again.entries()[4].1, "a&b \"c\".vtp");
    assert!(r.append(f64::NAN, "x.vtp").is_err());
    let fresh = PvdWriter::open(&dir.join("new.pvd")).unwrap();
    assert!(fresh.entries().is_empty() && dir.join("new.pvd").is_file());
}

/// A real XML parser (Python's standard library) reads the files and finds the
/// arrays sized right; skipped when python3 is absent.
#[test]
fn python_xml_parser_reads_them() {
    let has_python = std::process::Command::new("python3")
        .arg("--version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !has_python {
        println!("skipping python_xml_parser_reads_them: python3 is not available");
        return;
    }
    let dir = tmp_dir("py");
    let pvd = dir.join("series.pvd");
    let mut w = PvdWriter::create(&pvd).unwrap();
    for k in 0..3 {
        let th = coil(12 + k);
        w.write_snapshot(0.5 * k as f64, &th, &snapshot_fields(&th, 1.0, 1.0, 0.0))
            .unwrap();
    }
    let script = r#"
import sys, os, xml.etree.ElementTree as ET
pvd = sys.argv[1]
root = ET.parse(pvd).getroot()
sets = list(root.iter('DataSet'))
assert [float(s.get('timestep')) for s in sets] == [0.0, 0.5, 1.0]
for k, s in enumerate(sets):
    v = ET.parse(os.path.join(os.path.dirname(pvd), s.get('file'))).getroot()
    n = int(v.find('PolyData/Piece').get('NumberOfPoints'))
    assert n == 12 + k
    for a in v.iter('DataArray'):
        vals = [float(x) for x in (a.text or '').split()]
        name = a.get('Name')
        want = {'offsets': 1}.get(name, n * int(a.get('NumberOfComponents', '1')))
        assert len(vals) == want, (name, len(vals), want)
print('ok')
"#;
    let out = std::process::Command::new("python3")
        .args(["-c", script, &pvd.display().to_string()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "python: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}
