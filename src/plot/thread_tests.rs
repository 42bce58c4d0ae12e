//! Tests of the thread pictures (a module of `thread.rs`).

use super::*;
use crate::plot::tube::cylinder_outline;
use std::f64::consts::PI;
use std::path::PathBuf;

fn tmp_dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("stitch-plot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A thread like a coiling one on a slowly moving belt: a vertical tail from the
/// nozzle at height 1.2 that opens into a helix of radius 0.2 near the belt, then
/// a landed trace of loops on z = 0 carried downstream along +x.
pub(crate) fn coiling_thread() -> Thread {
    coiling_thread_on_belt(0.25)
}

/// As [`coiling_thread`], the landed loops carried `speed` apart per turn.
pub(crate) fn coiling_thread_on_belt(speed: f64) -> Thread {
    let mut pos = Vec::new();
    let (h, r_coil, z_coil) = (1.2, 0.2, 0.35);
    let n_tail = 60;
    // Tail: from the nozzle down to z_coil, the offset from the axis growing
    // smoothly into the coil radius.
    for i in 0..n_tail {
        let s = i as f64 / n_tail as f64;
        let z = h - s * (h - z_coil);
        let rho = r_coil * s.powi(4);
        let phi = 2.0 * PI * 1.5 * s.powi(3);
        pos.push(Vec3::new(rho * phi.cos(), rho * phi.sin(), z));
    }
    // Helix: 1.5 turns descending to the belt.
    let phi0 = 2.0 * PI * 1.5;
    let n_helix = 60;
    for i in 0..n_helix {
        let s = i as f64 / n_helix as f64;
        let z = z_coil * (1.0 - s);
        let phi = phi0 + 2.0 * PI * 1.5 * s;
        pos.push(Vec3::new(r_coil * phi.cos(), r_coil * phi.sin(), z));
    }
    // Landed loops, older ones further downstream (belt moves in +x).
    let phi1 = phi0 + 2.0 * PI * 1.5;
    let n_land = 120;
    for i in 0..=n_land {
        let s = i as f64 / n_land as f64;
        let phi = phi1 + 2.0 * PI * 3.0 * s;
        let drift = speed * s * 3.0;
        pos.push(Vec3::new(
            r_coil * phi.cos() + drift,
            r_coil * phi.sin(),
            0.0,
        ));
    }
    let mut th = Thread::from_polyline(pos, 1.0);
    let ne = th.n_edges();
    for j in 0..ne {
        let l = (th.pos[j + 1] - th.pos[j]).norm();
        // Thins as it falls, then stays at the landed radius.
        let s = (j as f64 / (n_tail + n_helix) as f64).min(1.0);
        let a = 0.045 - 0.03 * s.sqrt();
        th.vol[j] = PI * a * a * l;
    }
    th
}

fn is_png(p: &Path, min_bytes: u64) {
    let bytes = std::fs::read(p).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is a PNG",
        p.display()
    );
    assert!(
        bytes.len() as u64 > min_bytes,
        "{} is only {} bytes",
        p.display(),
        bytes.len()
    );
}

#[test]
fn thread_view_writes_a_picture() {
    let dir = tmp_dir();
    let p = dir.join("thread_view.png");
    thread_view(&p, &coiling_thread(), "coiling thread (test helix)").unwrap();
    is_png(&p, 20_000);
    println!("wrote {}", p.display());
    // Deterministic.
    let first = std::fs::read(&p).unwrap();
    thread_view(&p, &coiling_thread(), "coiling thread (test helix)").unwrap();
    assert_eq!(std::fs::read(&p).unwrap(), first);
    // Coiling at V = 0: narrow side panels, more room for the 3D view.
    let c = dir.join("coil_v0.png");
    thread_view(&c, &coiling_thread_on_belt(0.0), "coiling at V = 0").unwrap();
    is_png(&c, 20_000);
    // A straight vertical thread (degenerate x-y extent) still draws.
    let straight = Thread::from_polyline(
        (0..20)
            .map(|i| Vec3::new(0.0, 0.0, 1.0 - i as f64 / 19.0))
            .collect(),
        0.01,
    );
    let q = dir.join("straight.png");
    thread_view(&q, &straight, "straight").unwrap();
    is_png(&q, 5_000);
}

#[test]
fn thread_view_rejects_bad_input() {
    let dir = tmp_dir();
    let one = Thread::from_polyline(vec![Vec3::EZ], 1.0);
    assert!(matches!(
        thread_view(&dir.join("one.png"), &one, "x"),
        Err(StitchError::Config(_))
    ));
    let mut th = coiling_thread();
    th.pos[3] = Vec3::new(f64::NAN, 0.0, 0.0);
    assert!(thread_view(&dir.join("nan.png"), &th, "x").is_err());
    let bad = Path::new("/nonexistent/dir/x.png");
    assert!(thread_view(bad, &coiling_thread(), "x").is_err());
    assert!(trajectory(bad, &[0.0, 1.0], &[0.0, 1.0], "t", "x", "y").is_err());
    assert!(trajectory(&dir.join("len.png"), &[0.0], &[0.0, 1.0], "t", "x", "y").is_err());
}

#[test]
fn trajectory_writes_a_picture() {
    let dir = tmp_dir();
    // Contact point in the nozzle frame: a circle slowly drifting inwards.
    let n = 2000;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
    let r = |t: f64| 0.2 + 0.02 * (0.37 * t).sin();
    let cx: Vec<f64> = t.iter().map(|&t| r(t) * (3.0 * t).cos()).collect();
    let cy: Vec<f64> = t.iter().map(|&t| r(t) * (3.0 * t).sin()).collect();
    let p = dir.join("contact.png");
    trajectory(&p, &cx, &cy, "contact point (nozzle frame)", "x", "y").unwrap();
    is_png(&p, 15_000);
    // Trace on the belt: the same, carried along +x at V = 0.1.
    let bx: Vec<f64> = cx.iter().zip(&t).map(|(x, t)| x + 0.1 * t).collect();
    let q = dir.join("trace.png");
    trajectory(&q, &bx, &cy, "trace on the belt", "x", "y").unwrap();
    is_png(&q, 15_000);
    println!("wrote {} and {}", p.display(), q.display());
    // Empty and single-point paths draw empty axes without failing.
    trajectory(&dir.join("empty.png"), &[], &[], "empty", "x", "y").unwrap();
    trajectory(&dir.join("single.png"), &[1.0], &[2.0], "one", "x", "y").unwrap();
}

/// Width in pixels of the non-white run through the middle of row `y` of an RGB
/// buffer `w` pixels wide.
fn ink_width(buf: &[u8], w: usize, y: usize) -> usize {
    (0..w)
        .filter(|&x| buf[3 * (y * w + x)..3 * (y * w + x) + 3] != [255, 255, 255])
        .count()
}

#[test]
fn tubes_are_drawn_at_their_true_radius() {
    // A vertical tube of radius 0.05 on a 400 x 400 chart spanning 1 x 1 units:
    // 400 pixels per unit, so 40 pixels wide; a tube thinner than a pixel is 2 wide.
    let (w, h) = (400usize, 400usize);
    for (r, expect) in [(0.05, 40.0), (0.2, 160.0), (1e-4, 2.0)] {
        let mut buf = vec![255u8; 3 * w * h];
        {
            let root =
                BitMapBackend::with_buffer(&mut buf, (w as u32, h as u32)).into_drawing_area();
            let mut chart = ChartBuilder::on(&root)
                .build_cartesian_2d(-0.5..0.5, 0.0..1.0)
                .unwrap();
            let pts = [(0.0, 0.9), (0.0, 0.6), (0.0, 0.3), (0.0, 0.1)];
            // Edges seen side-on (cosine 0): flat ends.
            draw_tube(
                &mut chart, &pts, &[r; 3], &[0.0; 3], &[0.0; 3], 400.0, 0.0, 1.0,
            )
            .unwrap();
            root.present().unwrap();
        }
        for y in [60, 200, 330] {
            let got = ink_width(&buf, w, y) as f64;
            assert!(
                (got - expect).abs() <= 2.0,
                "r = {r}: {got} px at row {y}, not {expect}"
            );
        }
        // Flat ends: nothing above the first vertex (row 40 is z = 0.9) or below the
        // last (z = 0.1, row 360), whatever the radius.
        assert_eq!(ink_width(&buf, w, 36), 0, "r = {r}");
        assert_eq!(ink_width(&buf, w, 364), 0, "r = {r}");
    }
    // Seen end-on, an edge is the disc of its radius.
    let o = cylinder_outline((0.0, 0.0), (0.0, 0.0), 0.1, 1.0);
    assert!(o.iter().all(|p| (p.0.hypot(p.1) - 0.1).abs() < 1e-12));
    // Side-on, a band of half-width r about the segment.
    let o = cylinder_outline((0.0, 0.0), (1.0, 0.0), 0.1, 0.0);
    let (x0, x1, y0, y1) = bounds(o.iter().copied());
    assert!((x0 - 0.0).abs() < 1e-12 && (x1 - 1.0).abs() < 1e-12);
    assert!((y0 + 0.1).abs() < 1e-12 && (y1 - 0.1).abs() < 1e-12);
}
