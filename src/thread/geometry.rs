//! Geometry derived from the state at fixed configuration (docs/model.md, Unknowns
//! and geometry; seed eq. (10), (17)).
//!
//! Per edge `j`: `e^j = r_{j+1} - r_j`, `l^j = |e^j|`, `t^j = e^j / l^j`,
//! `A^j = V^j / l^j`, `I^j = (A^j)^2 / (4 pi)`.
//! Per interior vertex `i`: `lbar_i = (l^{i-1} + l^i) / 2`,
//! `tau_i = normalise(t^{i-1} + t^i)`, `Ibar_i = (I^{i-1} + I^i) / 2`.

use super::state::Thread;
use crate::math::Vec3;
use std::f64::consts::PI;

/// Geometric quantities of a configuration, recomputed once per step.
#[derive(Clone, Debug, Default)]
pub struct Geometry {
    /// Edge lengths `l^j = |r_{j+1} - r_j|`.
    pub len: Vec<f64>,
    /// Edge tangents `t^j = (r_{j+1} - r_j) / l^j`.
    pub tan: Vec<Vec3>,
    /// Edge cross-section areas `A^j = V^j / l^j` (incompressibility, seed eq. (10)).
    pub area: Vec<f64>,
    /// Edge moments of area `I^j = (A^j)^2 / (4 pi)` (circular cross-section).
    pub inertia: Vec<f64>,
    /// Voronoi length of each vertex (ends get half an edge).
    pub vor: Vec<f64>,
    /// Vertex tangent (interior vertices; ends copy their edge).
    pub vtan: Vec<Vec3>,
}

impl Geometry {
    /// Compute the geometry of `th`.
    pub fn new(th: &Thread) -> Self {
        let mut g = Geometry::default();
        g.update(th);
        g
    }

    /// Recompute in place (reusing the buffers).
    pub fn update(&mut self, th: &Thread) {
        self.update_at(th, &th.pos);
    }

    /// Recompute in place for the volumes of `th` placed at the positions `pos`
    /// (one per vertex; the two-step scheme evaluates the geometry at positions
    /// extrapolated to the end of the step).
    pub fn update_at(&mut self, th: &Thread, pos: &[Vec3]) {
        let n = th.n_vertices();
        let ne = th.n_edges();
        assert_eq!(pos.len(), n, "one position per vertex");
        self.len.clear();
        self.tan.clear();
        self.area.clear();
        self.inertia.clear();
        for j in 0..ne {
            let e = pos[j + 1] - pos[j];
            let l = e.norm();
            self.len.push(l);
            self.tan.push(e * (1.0 / l));
            let a = th.vol[j] / l;
            self.area.push(a);
            self.inertia.push(a * a / (4.0 * PI));
        }
        self.vor.clear();
        self.vtan.clear();
        for i in 0..n {
            let la = if i > 0 { self.len[i - 1] } else { 0.0 };
            let lb = if i < ne { self.len[i] } else { 0.0 };
            self.vor.push(0.5 * (la + lb));
            let t = match (i > 0, i < ne) {
                (true, true) => (self.tan[i - 1] + self.tan[i]).normalized(),
                (true, false) => self.tan[i - 1],
                (false, true) => self.tan[i],
                (false, false) => Vec3::EZ,
            };
            self.vtan.push(t);
        }
    }

    /// Radius of edge `j`, `a^j = sqrt(A^j / pi)`.
    pub fn radius(&self, j: usize) -> f64 {
        (self.area[j] / PI).sqrt()
    }

    /// `Ibar_i` at interior vertex `i`.
    pub fn ibar(&self, i: usize) -> f64 {
        0.5 * (self.inertia[i - 1] + self.inertia[i])
    }
}
