//! State of a discrete viscous thread (docs/model.md, Unknowns and geometry).
//!
//! Vertices `r_0 .. r_{N-1}` with velocities `u_i`; edges `j = 0 .. N-2` joining
//! `r_j` to `r_{j+1}`, each with a fluid volume `V^j` and a spin velocity `w^j`.
//! Vertex 0 is the top (inside the nozzle), indices grow downstream.

use crate::math::Vec3;
use serde::{Deserialize, Serialize};

/// Ordering of the generalised velocity `q = (u_0, w^0, u_1, w^1, ..., u_{N-1})`:
/// vertex by vertex, three velocity components then the spin of the edge below.
/// Every index computation in the crate goes through this type, and the kernels'
/// dense blocks take their slots from [`DofMap::local_u`] and [`DofMap::local_w`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DofMap {
    /// Number of vertices.
    pub n_vertices: usize,
}

impl DofMap {
    /// Unknowns per vertex block (3 velocity + 1 spin).
    pub const BLOCK: usize = 4;
    /// Half-bandwidth of the step matrix: the bending/twisting stencil at vertex i
    /// spans `u_{i-1} .. u_{i+1}`, i.e. 11 consecutive unknowns.
    pub const BANDWIDTH: usize = 10;
    /// Unknowns of the stencil of an edge `j`, `u_j, w^j, u_{j+1}` (consecutive from
    /// `u(j, 0)`): the stretching term's block.
    pub const EDGE_STENCIL: usize = Self::BLOCK + 3;
    /// Unknowns of the stencil of an interior vertex `i`,
    /// `u_{i-1}, w^{i-1}, u_i, w^i, u_{i+1}` (consecutive from
    /// [`stencil`](Self::stencil)): the bending and twisting block.
    pub const STENCIL: usize = 2 * Self::BLOCK + 3;

    /// Offset, inside a stencil starting at vertex `a0`'s block, of component `k` of
    /// `u_{a0 + a}`: the slot the kernels fill in their dense blocks.
    #[inline]
    pub const fn local_u(a: usize, k: usize) -> usize {
        Self::BLOCK * a + k
    }
    /// Offset, inside a stencil starting at vertex `a0`'s block, of the spin
    /// `w^{a0 + a}`.
    #[inline]
    pub const fn local_w(a: usize) -> usize {
        Self::BLOCK * a + 3
    }

    /// The ordering of the unknowns of a thread of `n_vertices` vertices.
    pub fn new(n_vertices: usize) -> Self {
        DofMap { n_vertices }
    }
    /// Total number of unknowns, `4 N - 1`.
    #[inline]
    pub fn len(&self) -> usize {
        (Self::BLOCK * self.n_vertices).saturating_sub(1)
    }
    /// Whether there is no unknown at all.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.n_vertices == 0
    }
    /// Index of component `k` (0..3) of `u_i`.
    #[inline]
    pub fn u(&self, i: usize, k: usize) -> usize {
        Self::BLOCK * i + k
    }
    /// Index of the spin `w^j` of edge `j`.
    #[inline]
    pub fn w(&self, j: usize) -> usize {
        Self::BLOCK * j + 3
    }
    /// The name of unknown `p` in messages: `u_14.z` (component z of `u_14`) or
    /// `w^3` (spin of edge 3).
    pub fn name(&self, p: usize) -> String {
        let (i, k) = (p / Self::BLOCK, p % Self::BLOCK);
        match k {
            3 => format!("w^{i}"),
            _ => format!("u_{i}.{}", ["x", "y", "z"][k]),
        }
    }

    /// First index of the bending/twisting stencil of vertex `i` (11 unknowns:
    /// `u_{i-1}, w^{i-1}, u_i, w^i, u_{i+1}`).
    #[inline]
    pub fn stencil(&self, i: usize) -> usize {
        Self::BLOCK * (i - 1)
    }
}

// The banded solver's compile-time kernels are for this ordering's sizes.
const _: () = assert!(
    DofMap::BANDWIDTH == crate::linalg::banded::FAST_BANDWIDTH
        && DofMap::STENCIL == crate::linalg::banded::FAST_BANDWIDTH + 1
        && DofMap::EDGE_STENCIL == crate::linalg::banded::FAST_EDGE_BLOCK
        && DofMap::STENCIL == DofMap::BANDWIDTH + 1
);

/// The thread's state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Thread {
    /// Vertex positions `r_i`.
    pub pos: Vec<Vec3>,
    /// Vertex velocities `u_i`.
    pub vel: Vec<Vec3>,
    /// Edge volumes `V^j` (one fewer than vertices).
    pub vol: Vec<f64>,
    /// Edge spin velocities `w^j`.
    pub spin: Vec<f64>,
    /// Lagrangian coordinate of each vertex: a volume label constant along a material
    /// point, that *decreases* downstream by the volume of each edge
    /// (`lag_{j+1} = lag_j - V^j`). The nozzle's two vertices are not material: their
    /// coordinate grows by the volume emitted, so that a vertex emitted at the exit
    /// carries the volume emitted before it (minus the initial thread's volume). A
    /// split keeps the relation exactly ([`crate::adapt`]). A float label, for output
    /// and plots: vertices are identified by [`Thread::id`].
    pub lag: Vec<f64>,
    /// Step index at which each edge was last created by a split (for the rule
    /// "no edge split twice within two steps").
    pub born: Vec<u64>,
    /// Whether each vertex has landed on the belt (it then sticks to it).
    #[serde(default)]
    pub landed: Vec<bool>,
    /// Each vertex's position and velocity one step back, for the two-step scheme
    /// (docs/model.md, Time step): `None` for a vertex without a past (just
    /// emitted, or the first step); empty when no history is kept (one-step scheme).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub prev: Vec<Option<Past>>,
    /// Identity of each vertex: unique over the thread's life, kept by the vertex
    /// through splits, removals and truncation (a new vertex takes
    /// [`next_id`](Self::next_id)). Empty in checkpoints written before 0.3, then
    /// numbered afresh by [`Thread::ensure_ids`].
    #[serde(default)]
    pub id: Vec<u64>,
    /// The identity the next new vertex takes.
    #[serde(default)]
    pub next_id: u64,
}

/// A vertex's state one step back.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Past {
    /// Position one step back.
    pub pos: Vec3,
    /// Velocity one step back.
    pub vel: Vec3,
}

impl Thread {
    /// A thread through the given vertices, at rest, with volume `area * l^j` per edge.
    pub fn from_polyline(pos: Vec<Vec3>, area: f64) -> Self {
        let n = pos.len();
        let vol: Vec<f64> = pos
            .windows(2)
            .map(|p| area * (p[1] - p[0]).norm())
            .collect();
        let mut lag = vec![0.0; n];
        for j in 0..n.saturating_sub(1) {
            lag[j + 1] = lag[j] - vol[j];
        }
        Thread {
            vel: vec![Vec3::ZERO; n],
            spin: vec![0.0; n.saturating_sub(1)],
            born: vec![0; n.saturating_sub(1)],
            landed: vec![false; n],
            prev: Vec::new(),
            id: (0..n as u64).collect(),
            next_id: n as u64,
            vol,
            lag,
            pos,
        }
    }

    /// Number the vertices afresh (`0..N`) unless every vertex has an identity
    /// (checkpoints written before identities existed have none).
    pub fn ensure_ids(&mut self) {
        if self.id.len() != self.n_vertices() {
            self.id = (0..self.n_vertices() as u64).collect();
            self.next_id = self.n_vertices() as u64;
        }
    }

    /// A fresh identity for a new vertex.
    pub fn new_id(&mut self) -> u64 {
        let id = self.next_id;
        self.next_id += 1;
        id
    }

    /// Index of the vertex with identity `id`, if it is still in the thread.
    pub fn index_of(&self, id: u64) -> Option<usize> {
        self.id.iter().position(|&v| v == id)
    }

    /// Number of vertices.
    pub fn n_vertices(&self) -> usize {
        self.pos.len()
    }

    /// Number of edges.
    pub fn n_edges(&self) -> usize {
        self.vol.len()
    }

    /// The unknowns' ordering for this thread.
    pub fn dofs(&self) -> DofMap {
        DofMap::new(self.n_vertices())
    }

    /// Remove vertex `i` (0 < i < N-1), merging its two edges (volumes added, the
    /// upper edge's spin and birth kept).
    pub fn remove_vertex(&mut self, i: usize) {
        let v = self.vol.remove(i);
        self.vol[i - 1] += v;
        self.spin.remove(i);
        self.born.remove(i);
        self.pos.remove(i);
        self.vel.remove(i);
        self.lag.remove(i);
        self.landed.remove(i);
        if self.id.len() > i {
            self.id.remove(i);
        }
        if !self.prev.is_empty() {
            self.prev.remove(i);
        }
    }

    /// Drop the vertices after index `last` (and their edges); returns the volume
    /// removed with them.
    pub fn truncate_after(&mut self, last: usize) -> f64 {
        let removed: f64 = self.vol[last..].iter().sum();
        self.pos.truncate(last + 1);
        self.vel.truncate(last + 1);
        self.lag.truncate(last + 1);
        self.landed.truncate(last + 1);
        self.prev.truncate(last + 1);
        self.id.truncate(last + 1);
        self.vol.truncate(last);
        self.spin.truncate(last);
        self.born.truncate(last);
        removed
    }

    /// Total fluid volume in the thread.
    pub fn total_volume(&self) -> f64 {
        self.vol.iter().sum()
    }

    /// Pack `(u, w)` into a generalised velocity vector.
    pub fn pack_q(&self, q: &mut Vec<f64>) {
        let d = self.dofs();
        q.clear();
        q.resize(d.len(), 0.0);
        for (i, u) in self.vel.iter().enumerate() {
            for k in 0..3 {
                q[d.u(i, k)] = u.0[k];
            }
        }
        for (j, w) in self.spin.iter().enumerate() {
            q[d.w(j)] = *w;
        }
    }

    /// Unpack a generalised velocity vector into `(u, w)`.
    pub fn unpack_q(&mut self, q: &[f64]) {
        let d = self.dofs();
        for (i, u) in self.vel.iter_mut().enumerate() {
            *u = Vec3([q[d.u(i, 0)], q[d.u(i, 1)], q[d.u(i, 2)]]);
        }
        for (j, w) in self.spin.iter_mut().enumerate() {
            *w = q[d.w(j)];
        }
    }

    /// Whether a history is kept (the two-step scheme).
    pub fn keeps_history(&self) -> bool {
        !self.prev.is_empty()
    }

    /// The edges next to unknown `p` of the step matrix and their shape:
    /// `"edges 185, 186: l = 3.0e-7, 1.1e0; a/l = 6.1e4, 1.3e-5"` for a velocity of
    /// vertex 186, `"edge j: .."` for the spin of edge `j`. A failing factorisation
    /// names its row; this says which part of the thread made the matrix singular
    /// (crushed edges have `a/l >> 1`).
    pub fn edges_near(&self, p: usize) -> String {
        let d = self.dofs();
        if p >= d.len() {
            return format!("unknown {p} beyond the {} unknowns", d.len());
        }
        let (i, k) = (p / DofMap::BLOCK, p % DofMap::BLOCK);
        let edges: Vec<usize> = if k == 3 {
            vec![i]
        } else {
            [i.checked_sub(1), (i < self.n_edges()).then_some(i)]
                .into_iter()
                .flatten()
                .collect()
        };
        let shape = |j: usize| {
            let l = (self.pos[j + 1] - self.pos[j]).norm();
            let a = (self.vol[j] / (std::f64::consts::PI * l)).sqrt();
            (l, a / l)
        };
        let fmt = |f: &dyn Fn(usize) -> f64| {
            edges
                .iter()
                .map(|&j| format!("{:.1e}", f(j)))
                .collect::<Vec<_>>()
                .join(", ")
        };
        format!(
            "edge{} {}: l = {}; a/l = {}",
            if edges.len() > 1 { "s" } else { "" },
            edges
                .iter()
                .map(|j| j.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            fmt(&|j| shape(j).0),
            fmt(&|j| shape(j).1),
        )
    }

    /// Check that every stored number is finite and every volume positive.
    pub fn check(&self) -> std::result::Result<(), String> {
        if !self.prev.is_empty() && self.prev.len() != self.pos.len() {
            return Err(format!(
                "history of {} vertices for {}",
                self.prev.len(),
                self.pos.len()
            ));
        }
        for (i, (p, u)) in self.pos.iter().zip(&self.vel).enumerate() {
            if !p.is_finite() || !u.is_finite() {
                return Err(format!("non-finite position or velocity at vertex {i}"));
            }
        }
        for (j, (v, w)) in self.vol.iter().zip(&self.spin).enumerate() {
            if !(v.is_finite() && *v > 0.0 && w.is_finite()) {
                return Err(format!("bad volume {v:e} or spin {w:e} at edge {j}"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unknown_is_placed_by_the_edges_next_to_it_and_their_shape() {
        let pos = (0..4)
            .map(|i| Vec3::new(0.0, 0.0, -(i as f64) * 0.5))
            .collect();
        let th = Thread::from_polyline(pos, std::f64::consts::PI * 1e-2);
        // a = 0.1 on every edge of length 0.5: a/l = 0.2.
        assert_eq!(
            th.edges_near(DofMap::BLOCK + 1),
            "edges 0, 1: l = 5.0e-1, 5.0e-1; a/l = 2.0e-1, 2.0e-1"
        );
        assert_eq!(th.edges_near(3), "edge 0: l = 5.0e-1; a/l = 2.0e-1");
        assert_eq!(th.edges_near(12), "edge 2: l = 5.0e-1; a/l = 2.0e-1");
        assert!(th.edges_near(99).contains("beyond the 15 unknowns"));
    }
}
