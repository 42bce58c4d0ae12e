//! Surface tension from the surface energy `E_gamma = gamma S` (model.md §5), `S` the
//! lateral area of the thread, in one of two discretisations ([`CapillaryArea`]).
//!
//! With edge radii `a^j = sqrt(V^j / (pi l^j))` at fixed volumes, `E_gamma` is a
//! function of the edge lengths only, so its force is a tension per edge,
//! `T_j = dE/dl^j`: `f = +T_j t^j` on `r_j` and `-T_j t^j` on `r_{j+1}` (each edge
//! pulls its ends together). Its Hessian on the positions is
//!
//! ```text
//! K = sum_j (T_j / l^j) g_j^T (1 - t^j t^j^T) g_j  +  sum_{j,k} (d^2 E / dl^j dl^k) a_j a_k^T
//! ```
//!
//! (`a_j = dl^j/dr`, `g_j` the difference `r_{j+1} - r_j`): a transverse part,
//! positive where the tensions are, and an axial part.
//!
//! - **Cylinders** (the paper's, the slender limit): `S = sum_j 2 pi a^j l^j
//!   = sum_j 2 sqrt(pi V^j l^j)`, `T_j = pi gamma a^j` (the capillary tension of a
//!   slender thread), `d^2E/dl^2 = -T_j / (2 l^j) < 0`. It has only the azimuthal
//!   curvature: every wavelength of a radius modulation is capillary-unstable, down
//!   to the mesh (the real thread is stable for `k a > 1`).
//! - **Frustums** (default): `S` is the area of the surface of revolution whose radius
//!   varies linearly between the edge midpoints (a conical frustum from the midpoint
//!   of edge `i-1` to that of edge `i`, slant height `sqrt(lbar_i^2 + (a^i - a^{i-1})^2)`,
//!   `lbar_i = (l^{i-1} + l^i) / 2`), and half-cylinders on the two end edges:
//!
//!   ```text
//!   S = pi a^0 l^0 + pi a^{n-1} l^{n-1}
//!     + sum_{i=1}^{n-1} pi (a^{i-1} + a^i) sqrt(lbar_i^2 + (a^i - a^{i-1})^2)
//!   ```
//!
//!   Equal to the cylinders' on a uniform thread; its expansion adds
//!   `pi gamma a (da/ds)^2 ds`, the axial curvature of the continuum area
//!   `2 pi integral a sqrt(1 + a'^2) ds`, which restores the capillary stability of
//!   short waves. With it a thread started vertical reaches steady coiling where the
//!   cylinders' sheds periodic bulges from the nozzle region (docs/capillary.md).

use crate::linalg::SymBanded;
use crate::thread::{Geometry, Thread};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// How the lateral area of the thread is discretised (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum CapillaryArea {
    /// `sum_j 2 pi a^j l^j` (the paper's, slender limit).
    Cylinders,
    /// Conical frustums between edge midpoints (adds the axial curvature).
    #[default]
    Frustums,
}

/// Capillary tension `T_j = gamma sqrt(pi V / l)` of a cylindrical edge.
#[inline]
pub fn tension(gamma: f64, vol: f64, len: f64) -> f64 {
    gamma * (PI * vol / len).sqrt()
}

/// Radius `a(l) = sqrt(V / (pi l))` of an edge and its first two derivatives in `l`
/// at fixed volume.
#[inline]
fn radius(vol: f64, len: f64) -> (f64, f64, f64) {
    let a = (vol / (PI * len)).sqrt();
    (a, -0.5 * a / len, 0.75 * a / (len * len))
}

/// One frustum term `S_i = pi (a_p + a_q) sqrt(L^2 + D^2)`, `L = (l_p + l_q) / 2`,
/// `D = a_q - a_p`, as a function of the two edge lengths: `(S, dS/dl_p, dS/dl_q,
/// [d2S/dl_p^2, d2S/dl_p dl_q, d2S/dl_q^2])`.
fn frustum(vp: f64, lp: f64, vq: f64, lq: f64) -> (f64, f64, f64, [f64; 3]) {
    let (ap, ap1, ap2) = radius(vp, lp);
    let (aq, aq1, aq2) = radius(vq, lq);
    let l = 0.5 * (lp + lq);
    let d = aq - ap;
    let sg = (l * l + d * d).sqrt();
    let s = ap + aq;
    // Derivatives of sigma = sqrt(L^2 + D^2) in (a_p, a_q, L).
    let (s_p, s_q, s_l) = (-d / sg, d / sg, l / sg);
    let sg3 = sg * sg * sg;
    let (s_dd, s_ll, s_dl) = (l * l / sg3, d * d / sg3, -l * d / sg3);
    // S and its derivatives in (a_p, a_q, L).
    let e = PI * s * sg;
    let e_p = PI * (sg + s * s_p);
    let e_q = PI * (sg + s * s_q);
    let e_l = PI * s * s_l;
    let e_pp = PI * (2.0 * s_p + s * s_dd);
    let e_qq = PI * (2.0 * s_q + s * s_dd);
    let e_pq = PI * (s_p + s_q - s * s_dd);
    let e_pl = PI * (s_l - s * s_dl);
    let e_ql = PI * (s_l + s * s_dl);
    let e_ll = PI * s * s_ll;
    // Chain rule to (l_p, l_q), with dL/dl = 1/2.
    let d_p = e_p * ap1 + 0.5 * e_l;
    let d_q = e_q * aq1 + 0.5 * e_l;
    let h_pp = e_pp * ap1 * ap1 + e_pl * ap1 + 0.25 * e_ll + e_p * ap2;
    let h_qq = e_qq * aq1 * aq1 + e_ql * aq1 + 0.25 * e_ll + e_q * aq2;
    let h_pq = e_pq * ap1 * aq1 + 0.5 * (e_pl * ap1 + e_ql * aq1) + 0.25 * e_ll;
    (e, d_p, d_q, [h_pp, h_pq, h_qq])
}

/// The area as a function of the edge lengths: `S`, the tensions `dS/dl^j` (into
/// `t`), and the second derivatives `d2S/dl^j^2` (into `hd`) and
/// `d2S/dl^j dl^{j+1}` (into `ho`, one fewer).
fn area_and_derivatives(
    area: CapillaryArea,
    th: &Thread,
    g: &Geometry,
    t: &mut Vec<f64>,
    hd: &mut Vec<f64>,
    ho: &mut Vec<f64>,
) -> f64 {
    let ne = th.n_edges();
    t.clear();
    t.resize(ne, 0.0);
    hd.clear();
    hd.resize(ne, 0.0);
    ho.clear();
    ho.resize(ne.saturating_sub(1), 0.0);
    let mut s = 0.0;
    // A half-cylinder pi a l = sqrt(pi V l) of edge j: d/dl = pi a / 2,
    // d2/dl2 = -pi a / (4 l).
    let mut half_cylinder = |j: usize, t: &mut [f64], hd: &mut [f64]| {
        let (a, l) = ((th.vol[j] / (PI * g.len[j])).sqrt(), g.len[j]);
        s += PI * a * l;
        t[j] += 0.5 * PI * a;
        hd[j] -= 0.25 * PI * a / l;
    };
    match area {
        CapillaryArea::Cylinders => {
            for j in 0..ne {
                half_cylinder(j, t, hd);
                half_cylinder(j, t, hd);
            }
        }
        CapillaryArea::Frustums => {
            if ne == 0 {
                return 0.0;
            }
            half_cylinder(0, t, hd);
            half_cylinder(ne - 1, t, hd);
            for i in 1..ne {
                let (p, q) = (i - 1, i);
                let (e, dp, dq, h) = frustum(th.vol[p], g.len[p], th.vol[q], g.len[q]);
                s += e;
                t[p] += dp;
                t[q] += dq;
                hd[p] += h[0];
                ho[p] += h[1];
                hd[q] += h[2];
            }
        }
    }
    s
}

/// Surface energy `E_gamma = gamma S`.
pub fn energy(gamma: f64, area: CapillaryArea, th: &Thread, g: &Geometry) -> f64 {
    let (mut t, mut hd, mut ho) = (Vec::new(), Vec::new(), Vec::new());
    gamma * area_and_derivatives(area, th, g, &mut t, &mut hd, &mut ho)
}

/// Capillary tensions `T_j = dE_gamma/dl^j` of every edge.
pub fn tensions(gamma: f64, area: CapillaryArea, th: &Thread, g: &Geometry) -> Vec<f64> {
    let (mut t, mut hd, mut ho) = (Vec::new(), Vec::new(), Vec::new());
    area_and_derivatives(area, th, g, &mut t, &mut hd, &mut ho);
    t.iter_mut().for_each(|v| *v *= gamma);
    t
}

/// Add `-dE_gamma/dr` to `f`.
pub fn add_force(gamma: f64, area: CapillaryArea, th: &Thread, g: &Geometry, f: &mut [f64]) {
    let d = th.dofs();
    for (j, t) in tensions(gamma, area, th, g).into_iter().enumerate() {
        for k in 0..3 {
            let c = t * g.tan[j].0[k];
            f[d.u(j, k)] += c;
            f[d.u(j + 1, k)] -= c;
        }
    }
}

/// Add `h * d^2 E_gamma / dr^2` to `band`: its transverse part only, with the
/// tensions clipped at zero so that it stays positive semi-definite, unless `full`
/// (the exact Hessian, which may be indefinite).
pub fn add_stiffness(
    gamma: f64,
    area: CapillaryArea,
    th: &Thread,
    g: &Geometry,
    h: f64,
    full: bool,
    band: &mut SymBanded,
) {
    let d = th.dofs();
    let (mut t, mut hd, mut ho) = (Vec::new(), Vec::new(), Vec::new());
    area_and_derivatives(area, th, g, &mut t, &mut hd, &mut ho);
    let ne = th.n_edges();
    // Vertex blocks (r_j, r_{j+1}) of edge j: [[K, -K], [-K, K]].
    for j in 0..ne {
        let l = g.len[j];
        let tj = gamma * if full { t[j] } else { t[j].max(0.0) };
        let axial = if full { gamma * hd[j] } else { 0.0 };
        let tv = g.tan[j];
        let mut k = [[0.0; 3]; 3];
        for r in 0..3 {
            for c in 0..3 {
                let tt = tv.0[r] * tv.0[c];
                let id = if r == c { 1.0 } else { 0.0 };
                k[r][c] = h * (axial * tt + (tj / l) * (id - tt));
            }
        }
        for r in 0..3 {
            for c in 0..3 {
                let (ur, uc) = (d.u(j, r), d.u(j, c));
                let (vr, vc) = (d.u(j + 1, r), d.u(j + 1, c));
                if ur >= uc {
                    band.add(ur, uc, k[r][c]);
                    band.add(vr, vc, k[r][c]);
                }
                band.add(vr, uc, -k[r][c]);
            }
        }
    }
    if !full {
        return;
    }
    // Axial coupling of neighbouring edges p = j, q = j + 1:
    // (d2E/dl_p dl_q) (a_p a_q^T + a_q a_p^T), a_p = (-t_p on r_j, +t_p on r_{j+1}).
    for j in 0..ne.saturating_sub(1) {
        let c = h * gamma * ho[j];
        if c == 0.0 {
            continue;
        }
        let (tp, tq) = (g.tan[j], g.tan[j + 1]);
        // Entries between vertex blocks: r_m with sign sp of a_p, r_n with sign sq of
        // a_q; a_p lives on (j, j+1) with signs (-1, +1), a_q on (j+1, j+2).
        for (m, sp) in [(j, -1.0), (j + 1, 1.0)] {
            for (n, sq) in [(j + 1, -1.0), (j + 2, 1.0)] {
                for r in 0..3 {
                    for s in 0..3 {
                        // a_p[m,r] a_q[n,s] + a_q[m,r] a_p[n,s]: the second is the
                        // transpose, added through the symmetric storage.
                        let v = c * sp * tp.0[r] * sq * tq.0[s];
                        let (pr, ps) = (d.u(m, r), d.u(n, s));
                        if pr == ps {
                            band.add(pr, ps, 2.0 * v);
                        } else {
                            band.add(pr, ps, v);
                        }
                    }
                }
            }
        }
    }
}
