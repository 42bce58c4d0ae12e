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
        assert!(
            tot.abs() < 1e-12 * dref,
            "N={n}: rigid motion dissipates {d:?} (ref {dref:e})"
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
    assert!(
        d[1] > 0.0,
        "bending dissipation of a spinning curved thread: {d:?}"
    );
}
