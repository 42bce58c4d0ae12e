//! The belt (model.md §8): the plane `z = 0` moving at `(V, 0, 0)`.
//!
//! Fluid that touches it sticks: a landed vertex is prescribed to move with the belt,
//! and an edge whose two ends have landed keeps zero spin. Landed vertices far
//! downstream carry no information: all but the `keep_landed` nearest to the free
//! thread are dropped (their volume counted as deposited), so N stays bounded.
//! Capture itself (roll-back or projection) is driven by [`crate::sim`].

use super::Nozzle;
use crate::math::Vec3;
use crate::stepper::Constraints;
use crate::thread::Thread;
use serde::{Deserialize, Serialize};

/// A moving belt.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Belt {
    /// Belt speed `V` along `+x`.
    pub speed: f64,
    /// Landed vertices kept beyond the last free one (at least 2: they clamp the
    /// position and the tangent of the thread's lower end).
    pub keep_landed: usize,
    /// Volume dropped with truncated vertices so far.
    pub deposited: f64,
}

impl Belt {
    pub fn new(speed: f64) -> Self {
        Belt {
            speed,
            keep_landed: 4,
            deposited: 0.0,
        }
    }

    /// Velocity of the belt surface.
    pub fn velocity(&self) -> Vec3 {
        Vec3::EX * self.speed
    }

    /// Prescribe landed vertices and the spin of edges lying on the belt.
    pub fn constrain(&self, th: &Thread, cons: &mut Constraints) {
        let d = th.dofs();
        let v = self.velocity();
        for (i, &l) in th.landed.iter().enumerate() {
            if l {
                cons.vertex(&d, i, v);
            }
        }
        for j in 0..th.n_edges() {
            if th.landed[j] && th.landed[j + 1] {
                cons.spin(&d, j, 0.0);
            }
        }
    }

    /// Drop the thread beyond `keep_landed` vertices past the first edge lying on the
    /// belt (both ends landed). Two consecutive prescribed vertices decouple what lies
    /// downstream (the stencils span three vertices), so the dropped part — fluid laid
    /// on the belt, including any vertex still hovering in the laid pile — cannot act
    /// on the free thread. Returns the number of vertices dropped.
    pub fn truncate(&mut self, th: &mut Thread) -> usize {
        let n = th.n_vertices();
        let Some(first) =
            (Nozzle::FIRST_FREE..n.saturating_sub(1)).find(|&i| th.landed[i] && th.landed[i + 1])
        else {
            return 0;
        };
        let keep_to = first + self.keep_landed.max(2) - 1;
        if keep_to + 1 >= n {
            return 0;
        }
        self.deposited += th.truncate_after(keep_to);
        n - th.n_vertices()
    }
}
