//! Rigid motions dissipate nothing; spinning a curved thread about its centre-line
//! dissipates.

mod common;
use common::*;
use stitch::math::Vec3;
use stitch::model::Model;
use stitch::thread::Geometry;

#[test]
fn rigid_motions_dissipate_nothing() {
    let model = Model::default();
    for (case, n) in [3usize, 10, 50].into_iter().enumerate() {
        let mut th = random_thread(n, 40 + case as u64);
        let g = Geometry::new(&th);
        let c = Vec3::new(0.3, -1.2, 0.5);
        let om = Vec3::new(-0.7, 0.4, 1.1);
        // Reference scale: a random motion's dissipation.
        let mut q = Vec::new();
        th.pack_q(&mut q);
        let dref: f64 = model.dissipation(&th, &g, &q).iter().sum();
        for i in 0..n {
            th.vel[i] = c + om.cross(th.pos[i]);
        }
        for j in 0..n - 1 {
            th.spin[j] = om.dot(g.tan[j]);
        }
        th.pack_q(&mut q);
        let d = model.dissipation(&th, &g, &q);
        let tot: f64 = d.iter().sum();
        within(
            &format!("rigid motion N = {n}: |D| / D(random motion)"),
            tot.abs() / dref,
            RIGID_TOL,
        );
    }
}

#[test]
fn spinning_a_curved_thread_dissipates() {
    let model = Model::default();
    let mut th = random_thread(20, 77);
    for u in th.vel.iter_mut() {
        *u = Vec3::ZERO;
    }
    for w in th.spin.iter_mut() {
        *w = 1.0;
    }
    let g = Geometry::new(&th);
    let mut q = Vec::new();
    th.pack_q(&mut q);
    let d = model.dissipation(&th, &g, &q);
    // With u = 0 and w = 1, dw_i = t^i - t^{i-1}, perpendicular to tau_i: the
    // bending rate is (t^i - t^{i-1}) / lbar_i and the twisting rate zero, so
    // D_bend = sum_i (3/2) mu Ibar_i |t^i - t^{i-1}|^2 / lbar_i.
    let expected: f64 = (1..th.n_vertices() - 1)
        .map(|i| 1.5 * model.mu * g.ibar(i) * (g.tan[i] - g.tan[i - 1]).norm2() / g.vor[i])
        .sum();
    assert!(expected > 0.0);
    within(
        "spinning curved thread: D_bend / closed form - 1",
        (d[1] / expected - 1.0).abs(),
        SPIN_BEND_TOL,
    );
    within(
        "spinning curved thread: D_twist / D_bend",
        d[2] / d[1],
        SPIN_TWIST_TOL,
    );
    within(
        "spinning curved thread: D_stretch / D_bend",
        d[0] / d[1],
        SPIN_TWIST_TOL,
    );
}

// Tolerances: MEASURED worst values, margin in brackets. D is quadratic in rates
// that cancel to rounding (1e-16), so rounding shows as 1e-32 in D.
/// Dissipation of a rigid motion relative to a random motion's: 1.7e-32 (x58).
const RIGID_TOL: f64 = 1e-30;
/// Bending dissipation of the spinning thread against its closed form: 0 (exact;
/// bound 1e-13, a few hundred roundings).
const SPIN_BEND_TOL: f64 = 1e-13;
/// Twisting (and stretching) dissipation relative to bending: 6.6e-32 (x15).
const SPIN_TWIST_TOL: f64 = 1e-30;
