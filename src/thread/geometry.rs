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
    /// Inverse edge lengths `1 / l^j`.
    pub inv_len: Vec<f64>,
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
    /// Scratch: per vertex the inverse norm of `t^{i-1} + t^i` (see
    /// [`update_at`](Self::update_at)).
    scratch: Vec<f64>,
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
        assert_eq!(pos.len(), n, "one position per vertex");
        crate::linalg::simd::dispatch!(update_portable(self, th, pos), update_avx);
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

/// [`Geometry::update_at`]: the same values as the definitions of the module
/// evaluated edge by edge and vertex by vertex, computed in passes over the
/// arrays so that the square roots and divisions (the cost of the update) run
/// as vector instructions, each lane the scalar operation of its entry.
#[inline(always)]
fn update_body(g: &mut Geometry, th: &Thread, pos: &[Vec3]) {
    let n = th.n_vertices();
    let ne = th.n_edges();
    let vol = &th.vol[..ne];
    // Edges: e^j (kept in `tan` until scaled) and |e^j|^2 (in `len`).
    g.tan.clear();
    g.tan.extend(pos.windows(2).map(|w| w[1] - w[0]));
    g.len.clear();
    g.len.extend(g.tan.iter().map(|e| e.norm2()));
    for l in g.len.iter_mut() {
        *l = l.sqrt();
    }
    g.inv_len.clear();
    g.inv_len.extend(g.len.iter().map(|l| 1.0 / l));
    g.area.clear();
    g.area.extend(vol.iter().zip(&g.len).map(|(v, l)| v / l));
    g.inertia.clear();
    g.inertia.extend(g.area.iter().map(|a| a * a / (4.0 * PI)));
    for (t, il) in g.tan.iter_mut().zip(&g.inv_len) {
        *t = *t * *il;
    }
    // Vertices: Voronoi lengths, and the tangents `normalise(t^{i-1} + t^i)`
    // (`Vec3::normalized`: `s / |s|`, zero left as it is) at interior vertices.
    g.vor.clear();
    g.vtan.clear();
    if n == 0 {
        return;
    }
    if ne == 0 {
        g.vor.push(0.0);
        g.vtan.push(Vec3::EZ);
        return;
    }
    g.vor.push(0.5 * (0.0 + g.len[0]));
    g.vor.extend(g.len.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    g.vor.push(0.5 * (g.len[ne - 1] + 0.0));
    g.vtan.push(g.tan[0]);
    g.vtan.extend(g.tan.windows(2).map(|w| w[0] + w[1]));
    g.vtan.push(g.tan[ne - 1]);
    let inner = &mut g.vtan[1..n - 1];
    g.scratch.clear();
    g.scratch.extend(inner.iter().map(|s| s.norm2()));
    for v in g.scratch.iter_mut() {
        *v = 1.0 / v.sqrt();
    }
    // `|s| > 0` exactly where `1 / |s|` is finite (zero and NaN give an infinite
    // or NaN inverse, an infinite norm a zero one).
    for (t, &inv) in inner.iter_mut().zip(&g.scratch) {
        if inv.is_finite() {
            *t = *t * inv;
        }
    }
}

fn update_portable(g: &mut Geometry, th: &Thread, pos: &[Vec3]) {
    update_body(g, th, pos)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn update_avx(g: &mut Geometry, th: &Thread, pos: &[Vec3]) {
    update_body(g, th, pos)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The definitions of the module, edge by edge and vertex by vertex (the oracle
    /// of the vectorised update).
    fn reference(th: &Thread) -> Geometry {
        let (n, ne) = (th.n_vertices(), th.n_edges());
        let mut g = Geometry::default();
        for j in 0..ne {
            let e = th.pos[j + 1] - th.pos[j];
            let l = e.norm();
            g.len.push(l);
            g.inv_len.push(1.0 / l);
            g.tan.push(e * (1.0 / l));
            let a = th.vol[j] / l;
            g.area.push(a);
            g.inertia.push(a * a / (4.0 * PI));
        }
        for i in 0..n {
            let la = if i > 0 { g.len[i - 1] } else { 0.0 };
            let lb = if i < ne { g.len[i] } else { 0.0 };
            g.vor.push(0.5 * (la + lb));
            let t = match (i > 0, i < ne) {
                (true, true) => (g.tan[i - 1] + g.tan[i]).normalized(),
                (true, false) => g.tan[i - 1],
                (false, true) => g.tan[i],
                (false, false) => Vec3::EZ,
            };
            g.vtan.push(t);
        }
        g
    }

    /// The update (AVX or portable build) gives the reference's bits, on uneven
    /// threads of 1 to 40 vertices, one folding back on itself (a zero vertex
    /// tangent sum), into a geometry holding a larger thread's values.
    #[test]
    fn the_update_gives_the_bits_of_the_definitions() {
        let mut rnd = crate::math::test_uniform(3);
        let mut g = Geometry::default();
        for nv in [40, 1, 2, 3, 5, 17, 33] {
            let mut pos: Vec<Vec3> = (0..nv)
                .map(|_| Vec3::new(rnd(), rnd(), rnd()) * 10f64.powf(rnd()))
                .collect();
            if nv >= 3 {
                // Vertex 1 folds the thread back: t^0 = -t^1.
                pos[2] = pos[0];
            }
            let mut th = Thread::from_polyline(pos, 0.01);
            for v in th.vol.iter_mut() {
                *v *= 1.0 + rnd().abs();
            }
            g.update(&th);
            let r = reference(&th);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            let vbits = |v: &[Vec3]| {
                v.iter()
                    .flat_map(|x| x.0)
                    .map(f64::to_bits)
                    .collect::<Vec<_>>()
            };
            assert_eq!(bits(&g.len), bits(&r.len), "N = {nv}: lengths");
            assert_eq!(
                bits(&g.inv_len),
                bits(&r.inv_len),
                "N = {nv}: inverse lengths"
            );
            assert_eq!(vbits(&g.tan), vbits(&r.tan), "N = {nv}: tangents");
            assert_eq!(bits(&g.area), bits(&r.area), "N = {nv}: areas");
            assert_eq!(bits(&g.inertia), bits(&r.inertia), "N = {nv}: inertia");
            assert_eq!(bits(&g.vor), bits(&r.vor), "N = {nv}: Voronoi lengths");
            assert_eq!(vbits(&g.vtan), vbits(&r.vtan), "N = {nv}: vertex tangents");
            if nv >= 3 {
                assert_eq!(
                    g.vtan[1],
                    Vec3::ZERO,
                    "the folded vertex keeps a zero tangent"
                );
            }
        }
    }
}
