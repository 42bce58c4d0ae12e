//! The take-up plane of the drawn-thread test: an outflow boundary, mirror image of
//! the nozzle.
//!
//! The last vertex sits fixed on the plane at depth `H` below the exit; its velocity
//! unknown is prescribed to the take-up velocity `-U_H e_z`, so that the last
//! (outflow) edge sees the fluid crossing the plane at `U_H`. The outflow edge loses
//! volume at the rate `A U_H` (`A` its area); when the vertex above it reaches the
//! plane (the outflow edge becomes shorter than a fraction of the edge above), that
//! vertex is removed and its two edges merge, volumes added.

use crate::math::Vec3;
use crate::stepper::Constraints;
use crate::thread::Thread;
use serde::{Deserialize, Serialize};

/// An outflow plane drawing the thread downward at a fixed speed.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TakeUp {
    /// Height of the plane.
    pub z: f64,
    /// Take-up speed `U_H` (downward).
    pub speed: f64,
    /// Fraction of the upper edge's length below which the outflow edge is merged.
    pub merge_fraction: f64,
    /// Volume taken up so far.
    pub taken: f64,
}

impl TakeUp {
    /// A take-up plane at height `z` drawing the thread down at `speed`, merging
    /// outflow edges shorter than 0.3 of the edge above.
    pub fn new(z: f64, speed: f64) -> Self {
        TakeUp {
            z,
            speed,
            merge_fraction: 0.3,
            taken: 0.0,
        }
    }

    /// Prescribe the last vertex to the take-up velocity.
    pub fn constrain(&self, th: &Thread, cons: &mut Constraints) {
        let d = th.dofs();
        cons.vertex(&d, th.n_vertices() - 1, -Vec3::EZ * self.speed);
    }

    /// After a step: keep the last vertex on the plane, drain the outflow edge, merge
    /// it away when the vertex above reaches the plane.
    pub fn after_step(&mut self, th: &mut Thread, h: f64) {
        let last = th.n_vertices() - 1;
        th.pos[last] = Vec3::new(th.pos[last].x(), th.pos[last].y(), self.z);
        let j = th.n_edges() - 1;
        let l = (th.pos[last] - th.pos[last - 1]).norm();
        let out = (th.vol[j] / l.max(1e-300)) * self.speed * h;
        let out = out.min(0.5 * th.vol[j]);
        th.vol[j] -= out;
        self.taken += out;
        // Merge while the vertex above has (nearly) reached the plane.
        while th.n_vertices() > 4 {
            let last = th.n_vertices() - 1;
            let j = th.n_edges() - 1;
            let l = (th.pos[last] - th.pos[last - 1]).norm();
            let l_up = (th.pos[last - 1] - th.pos[last - 2]).norm();
            if !(l < self.merge_fraction * l_up || th.pos[last - 1].z() <= self.z) {
                break;
            }
            debug_assert_eq!(j, last - 1);
            th.remove_vertex(last - 1);
        }
    }
}
