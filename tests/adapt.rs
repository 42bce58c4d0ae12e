//! The adaptive mesh: what a merge conserves, that it undoes a split, and that
//! coarsening and refinement together neither flicker nor leave a crushed edge.

mod common;
use common::*;
use stitch::adapt::{self, RefineProfile};
use stitch::math::Vec3;
use stitch::thread::Thread;

/// `sum_i m_i u_i` with the lumped masses `m_i = (V^{i-1} + V^i) / 2`.
fn momentum(th: &Thread) -> Vec3 {
    let ne = th.n_edges();
    (0..th.n_vertices()).fold(Vec3::ZERO, |p, i| {
        let m =
            0.5 * (if i > 0 { th.vol[i - 1] } else { 0.0 } + if i < ne { th.vol[i] } else { 0.0 });
        p + th.vel[i] * m
    })
}

/// A thread whose Lagrangian coordinates are consistent with its volumes.
fn consistent(mut th: Thread) -> Thread {
    th.lag[0] = 0.0;
    for j in 0..th.n_edges() {
        th.lag[j + 1] = th.lag[j] - th.vol[j];
    }
    th
}

fn lag_defect(th: &Thread) -> f64 {
    (0..th.n_edges())
        .map(|j| (th.lag[j] - th.lag[j + 1] - th.vol[j]).abs())
        .fold(0.0, f64::max)
}

#[test]
fn a_merge_conserves_volume_momentum_and_lagrangian_coordinates() {
    for (seed, j) in [(1u64, 2usize), (2, 5), (3, 10), (4, 17)] {
        let mut th = consistent(random_thread(20, seed));
        let (v0, p0) = (th.total_volume(), momentum(&th));
        let pos0 = th.pos.clone();
        let lag0 = th.lag.clone();
        let id0 = th.id.clone();
        adapt::merge_edges(&mut th, j, 7);
        assert_eq!(th.n_vertices(), 19);
        let dv = (th.total_volume() - v0).abs() / v0;
        let dp = (momentum(&th) - p0).norm() / (v0 * 1.0);
        assert!(dv < 4e-16, "seed {seed}: volume error {dv:e}");
        assert!(dp < 1e-15, "seed {seed}: momentum error {dp:e} (|u| ~ 1)");
        assert!(lag_defect(&th) < 1e-18, "seed {seed}: {}", lag_defect(&th));
        // The other vertices keep their positions and coordinates.
        for i in 0..19 {
            let k = if i <= j { i } else { i + 1 };
            assert_eq!(th.pos[i], pos0[k]);
            assert_eq!(th.lag[i], lag0[k]);
            assert_eq!(th.id[i], id0[k]);
        }
        assert_eq!(th.born[j], 7);
    }
}

#[test]
fn a_merge_leaves_a_velocity_linear_in_the_lagrangian_coordinate_unchanged() {
    let mut th = consistent(random_thread(12, 9));
    let (a, b) = (Vec3::new(0.3, -0.2, 1.0), Vec3::new(-2.0, 0.7, 0.4));
    for i in 0..th.n_vertices() {
        th.vel[i] = a + b * th.lag[i];
    }
    let before = th.vel.clone();
    adapt::merge_edges(&mut th, 4, 1);
    for i in 0..th.n_vertices() {
        let k = if i <= 4 { i } else { i + 1 };
        let d = (th.vel[i] - before[k]).norm();
        assert!(d < 1e-15, "vertex {i}: velocity changed by {d:e}");
    }
    // A velocity that is not linear is changed, at second order in the edge length:
    // here (50 dlag)^2 ~ 3e-5 times |b| ~ 2, divided by the mass ratio ~ 4 (1.1e-7).
    let mut th = consistent(random_thread(12, 9));
    for i in 0..th.n_vertices() {
        th.vel[i] = a + b * (th.lag[i] * 50.0).sin();
    }
    let before = th.vel.clone();
    adapt::merge_edges(&mut th, 4, 1);
    let d = (th.vel[4] - before[4]).norm();
    assert!(
        d > 3e-8 && d < 3e-7,
        "a curved velocity profile is corrected at second order: {d:e}"
    );
}

/// Exactly in positions, volumes and coordinates; the spin only to second order, as
/// the split shares it by the parametric fractions `theta`, `1 - theta` while the
/// merge weights by the chords (the random threads turn by ~0.5 rad per vertex).
#[test]
fn a_merge_undoes_a_split() {
    let mut worst_spin: f64 = 0.0;
    for (seed, j, theta) in [(5u64, 3usize, 0.5), (6, 8, 0.3), (7, 12, 0.71)] {
        let mut th = consistent(random_thread(16, seed));
        let orig = th.clone();
        let k = adapt::central_area_slope(&th, j);
        adapt::split_edge(&mut th, j, theta, k, &[], 3);
        adapt::merge_edges(&mut th, j, 4);
        assert_eq!(th.n_vertices(), orig.n_vertices());
        for i in 0..th.n_vertices() {
            assert_eq!(th.pos[i], orig.pos[i], "seed {seed}: position {i}");
            assert_eq!(th.lag[i], orig.lag[i], "seed {seed}: coordinate {i}");
        }
        for e in 0..th.n_edges() {
            let dv = (th.vol[e] - orig.vol[e]).abs() / orig.vol[e];
            let dw = (th.spin[e] - orig.spin[e]).abs();
            assert!(dv < 3e-16, "seed {seed}: edge {e}: volume {dv:e}");
            worst_spin = worst_spin.max(dw);
        }
    }
    assert!(
        worst_spin < 2e-3,
        "spin error {worst_spin:e} (7.9e-4 measured)"
    );
    eprintln!("largest spin error {worst_spin:e}");
}

/// A vertical thread from z = 1 down of `n` edges with lengths `l(j)`, area 1e-3.
fn column(n: usize, l: impl Fn(usize) -> f64) -> Thread {
    let mut pos = vec![Vec3::new(0.0, 0.0, 1.01), Vec3::new(0.0, 0.0, 1.0)];
    for j in 1..n {
        let last = *pos.last().unwrap();
        pos.push(last - Vec3::EZ * l(j));
    }
    consistent(Thread::from_polyline(pos, 1e-3))
}

#[test]
fn coarsening_removes_every_crushed_edge_without_flicker() {
    let profile = RefineProfile::uniform(0.01);
    // A crushed stretch (a retracting end) in the middle, between nominal edges.
    let mut th = column(60, |j| {
        if (20..40).contains(&j) {
            1e-6 * j as f64
        } else {
            0.008
        }
    });
    for (i, u) in th.vel.iter_mut().enumerate() {
        *u = Vec3::new((i as f64).sin(), (0.3 * i as f64).cos(), -0.1 * i as f64);
    }
    let v0 = th.total_volume();
    let p0 = momentum(&th);
    let mut merges = 0;
    let mut step = 10;
    for _ in 0..20 {
        step += 3;
        let ne = th.n_edges();
        merges += adapt::coarsen(&mut th, &profile, 0.0, 2..ne, step).merges;
        let ne = th.n_edges();
        assert_eq!(adapt::refine(&mut th, &profile, 0.0, 2..ne, step + 2), 0);
    }
    let shortest = (2..th.n_edges())
        .map(|j| (th.pos[j + 1] - th.pos[j]).norm())
        .fold(f64::INFINITY, f64::min);
    let longest = (2..th.n_edges())
        .map(|j| (th.pos[j + 1] - th.pos[j]).norm())
        .fold(0.0, f64::max);
    assert!(merges >= 19, "{merges} merges");
    assert!(
        shortest >= 0.25 * 0.01 && longest <= 0.01,
        "edges between {shortest:e} and {longest:e}"
    );
    assert!((th.total_volume() - v0).abs() < 4e-16 * v0);
    assert!((momentum(&th) - p0).norm() < 1e-15 * v0);
    assert!(lag_defect(&th) < 1e-17);
    // Nothing moves any more: a further pass merges and splits nothing.
    let ne = th.n_edges();
    assert_eq!(
        adapt::coarsen(&mut th, &profile, 0.0, 2..ne, step + 10).merges,
        0
    );
}

#[test]
fn coarsening_spares_the_inflow_edge_landed_vertices_and_young_edges() {
    let profile = RefineProfile::uniform(0.01);
    let mut th = column(10, |_| 1e-4);
    for (i, u) in th.vel.iter_mut().enumerate() {
        *u = Vec3::new(i as f64, 1.0, -1.0);
    }
    for i in 7..th.n_vertices() {
        th.landed[i] = true;
    }
    let vel_landed = th.vel[7];
    let ne = th.n_edges();
    adapt::coarsen(&mut th, &profile, 0.0, 2..ne, 100);
    // Vertices 0..=2 (nozzle and inflow edge) and the landed ones are all still
    // there; the free vertices 3..=6 may go.
    assert!(th.n_vertices() >= 3 + 3);
    assert_eq!(th.landed.iter().filter(|&&l| l).count(), 4);
    assert_eq!(th.pos[2], Vec3::new(0.0, 0.0, 1.0 - 1e-4));
    let first_landed = th.landed.iter().position(|&l| l).unwrap();
    assert_eq!(th.vel[first_landed], vel_landed);
    // Edges created in the last two steps are left alone.
    let mut young = column(10, |_| 1e-4);
    young.born.iter_mut().for_each(|b| *b = 99);
    let ne = young.n_edges();
    assert_eq!(
        adapt::coarsen(&mut young, &profile, 0.0, 2..ne, 100).merges,
        0
    );
    // merge_fraction = 0 turns coarsening off.
    let off = RefineProfile {
        merge_fraction: 0.0,
        ..profile
    };
    assert_eq!(adapt::coarsen(&mut young, &off, 0.0, 2..ne, 200).merges, 0);
}
