//! The nozzle (docs/model.md, Nozzle; seed Section II.E).
//!
//! Two vertices `r_0, r_1` are fixed relative to the nozzle (`r_1` at the exit),
//! clamping the tangent to the vertical; edge 0 has zero spin. Edge 1, from `r_1` to
//! `r_2`, is the inflow edge: its volume grows at rate `Q = A0 U0`, and its strain
//! rates see the *fluid* velocity `u_nozzle - U0 e_z` at its upper end. This is done
//! by prescribing the velocity unknowns of vertices 0 and 1 to the fluid velocity
//! (edge 0 then has zero rates), while their positions follow the nozzle itself.
//! When the inflow edge reaches `1 + top_fraction` emission lengths, a vertex is
//! inserted in third position, `top_fraction` emission lengths below the exit: the
//! lower child (one emission length) becomes an ordinary Lagrangian edge.
//! The volume is shared between the children by the area-consistent rule of
//! [`crate::adapt`], with the area `A0` known at the exit.

use crate::adapt;
use crate::math::Vec3;
use crate::stepper::Constraints;
use crate::thread::Thread;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// SplitMix64 finaliser: a well-mixed 64-bit hash.
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Two uniform numbers in `[-1, 1)` from `(seed, step)`: the nozzle jitter's
/// offsets ([`Nozzle::jitter`]).
pub fn jitter_offsets(seed: u64, step: u64) -> (f64, f64) {
    let a = splitmix64(seed ^ splitmix64(step));
    let b = splitmix64(a);
    let u = |v: u64| (v >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
    (u(a), u(b))
}

fn default_top_fraction() -> f64 {
    1.0
}

/// A vertical nozzle ejecting downwards.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Nozzle {
    /// Position of the exit (vertex 1).
    pub exit: Vec3,
    /// Rigid velocity of the nozzle (height ramps).
    pub velocity: Vec3,
    /// Nozzle diameter `d`.
    pub diameter: f64,
    /// Ejection speed `U0 = Q / A0`.
    pub u0: f64,
    /// Emission length `l_e`: each emitted edge starts with length `l_e`.
    pub emission_length: f64,
    /// Length left to the inflow edge right after an emission, as a fraction of
    /// `l_e`: the inflow edge grows from `top_fraction l_e` to
    /// `(1 + top_fraction) l_e`, then the new vertex is inserted `top_fraction l_e`
    /// below the exit, so the emitted (lower) child keeps the inflow edge's lower part
    /// untouched. 1 splits the inflow edge in two equal halves.
    #[serde(default = "default_top_fraction")]
    pub top_fraction: f64,
    /// Total volume emitted so far (mass accounting).
    pub emitted: f64,
    /// Number of vertices emitted so far.
    pub emissions: u64,
}

impl Nozzle {
    /// The first vertex the nozzle does not hold: vertices `0` and `1` are prescribed
    /// (fluid velocity, positions following the nozzle), vertices `FIRST_FREE..` are
    /// the thread's own. Also the first edge that is neither the nozzle edge (0) nor
    /// the inflow edge (1).
    pub const FIRST_FREE: usize = 2;

    /// The vertices of an `n`-vertex thread the nozzle does not hold,
    /// `FIRST_FREE..n` (empty for a thread of nozzle vertices only).
    pub fn free(n: usize) -> std::ops::Range<usize> {
        Self::FIRST_FREE..n.max(Self::FIRST_FREE)
    }

    /// Move the nozzle's two vertices laterally by `amplitude` times two numbers in
    /// `[-1, 1)` drawn from `(seed, substep)` ([`jitter_offsets`]): a tiny seeded
    /// disturbance that keeps the symmetry of planar states broken (docs/model.md,
    /// Nozzle). Stateless, so a run resumed from a checkpoint continues it exactly.
    /// Nothing happens for `amplitude <= 0`.
    pub fn jitter(&self, th: &mut Thread, amplitude: f64, seed: u64, substep: u64) {
        if amplitude > 0.0 {
            let (jx, jy) = jitter_offsets(seed, substep);
            let off = Vec3::new(jx, jy, 0.0) * amplitude;
            th.pos[0] += off;
            th.pos[1] += off;
        }
    }

    /// Nozzle area `A0 = pi d^2 / 4`.
    pub fn area(&self) -> f64 {
        PI * self.diameter * self.diameter / 4.0
    }

    /// Flow rate `Q = A0 U0`.
    pub fn flow_rate(&self) -> f64 {
        self.area() * self.u0
    }

    /// Fluid velocity at the exit.
    pub fn fluid_velocity(&self) -> Vec3 {
        self.velocity - Vec3::EZ * self.u0
    }

    /// Position of the top vertex `r_0` (one emission length above the exit).
    pub fn top(&self) -> Vec3 {
        self.exit + Vec3::EZ * self.emission_length
    }

    /// A straight vertical thread of uniform area `area`, hanging from the nozzle over
    /// `length`, in `n_edges` equal edges below the exit (plus the nozzle edge).
    pub fn vertical_thread(&self, length: f64, n_edges: usize, area: f64) -> Thread {
        let mut pos = vec![self.top(), self.exit];
        for k in 1..=n_edges {
            pos.push(self.exit - Vec3::EZ * (length * k as f64 / n_edges as f64));
        }
        let mut th = Thread::from_polyline(pos, area);
        th.vol[0] = self.area() * self.emission_length;
        // Lagrangian coordinate: zero at the exit, decreasing downstream.
        th.lag[0] = th.vol[0];
        th.lag[1] = 0.0;
        for j in 1..th.n_edges() {
            th.lag[j + 1] = th.lag[j] - th.vol[j];
        }
        th.vel[0] = self.fluid_velocity();
        th.vel[1] = self.fluid_velocity();
        th
    }

    /// Prescribe vertices 0 and 1 (fluid velocity) and the spin of edge 0 (zero).
    pub fn constrain(&self, th: &Thread, cons: &mut Constraints) {
        let d = th.dofs();
        cons.vertex(&d, 0, self.fluid_velocity());
        cons.vertex(&d, 1, self.fluid_velocity());
        cons.spin(&d, 0, 0.0);
    }

    /// After a step of length `h`: move the nozzle, place its vertices, feed the
    /// inflow edge and emit a vertex when it is due. Returns whether one was emitted.
    pub fn after_step(&mut self, th: &mut Thread, h: f64, step: u64) -> bool {
        self.exit += self.velocity * h;
        th.pos[0] = self.top();
        th.pos[1] = self.exit;
        let dv = self.flow_rate() * h;
        th.vol[1] += dv;
        self.emitted += dv;
        th.lag[0] += dv;
        th.lag[1] += dv;
        let l1 = (th.pos[2] - th.pos[1]).norm();
        let top = self.top_fraction * self.emission_length;
        if l1 >= self.emission_length + top {
            // Linear area profile from A0 at the exit with the edge's mean area.
            let abar = th.vol[1] / l1;
            let k = 2.0 * (abar - self.area()) / l1;
            let fluid = self.fluid_velocity();
            adapt::split_edge(th, 1, top / l1, k, &[(0, fluid), (1, fluid)], step);
            // The exit is not a material point: the emitted vertex has no past, and
            // a two-step scheme restarts it with one implicit Euler step
            // (docs/model.md, Time step).
            if th.keeps_history() {
                th.prev[2] = None;
            }
            self.emissions += 1;
            true
        } else {
            false
        }
    }
}
