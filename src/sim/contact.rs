//! The contact point between the thread and the belt
//! (docs/model.md, Contact point).
//!
//! Definition used throughout `stitch`: follow the thread from the nozzle downwards
//! and take the first point where its centre-line comes down to the height
//! `z_c` (`contact_height`, default 0.005, a few thread radii), by linear interpolation
//! along the edge that crosses `z = z_c`. This is smooth in time, unlike the most
//! recently landed vertex, which jumps by whole edge lengths when vertices hovering
//! just above the belt land in bursts. Coordinates are in the nozzle frame: `x` along
//! the belt motion, `y` transverse, relative to the nozzle axis.

use crate::math::Vec3;
use crate::thread::Thread;
use std::f64::consts::PI;

/// The contact point and the thread radius there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Position on the plane `z = z_c` (laboratory frame).
    pub point: Vec3,
    /// Index of the edge crossing `z_c`.
    pub edge: usize,
    /// Thread radius of that edge, `sqrt(V / (pi l))`.
    pub radius: f64,
}

/// Locate the contact point; `None` if the thread never comes down to `z_c`.
pub fn locate(th: &Thread, z_c: f64) -> Option<Contact> {
    for j in 0..th.n_edges() {
        let (a, b) = (th.pos[j], th.pos[j + 1]);
        if a.z() > z_c && b.z() <= z_c {
            let s = (a.z() - z_c) / (a.z() - b.z());
            let p = a + (b - a) * s;
            let l = (b - a).norm();
            return Some(Contact {
                point: p,
                edge: j,
                radius: (th.vol[j] / (PI * l)).sqrt(),
            });
        }
    }
    None
}
