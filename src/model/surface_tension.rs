//! Surface tension from the surface energy `E_gamma = gamma S` (docs/model.md,
//! External forces: Surface tension), `S` the lateral area of the thread, in one of
//! two discretisations ([`CapillaryArea`]).
//!
//! With edge radii `a^j = sqrt(V^j / (pi l^j))` at fixed volumes, `E_gamma` is a
//! function of the edge lengths only, so its force is a tension per edge,
//! `T_j = dE/dl^j`: `f = +T_j t^j` on `r_j` and `-T_j t^j` on `r_{j+1}` (each edge
//! pulls its ends together). Its Hessian on the positions is
//!
//! ```text
//! K = sum_j (T_j / l^j) P_j  +  sum_{j,k} (d^2 E / dl^j dl^k) (dl^j/dr) (dl^k/dr)^T
//! ```
//!
//! with `P_j` the projector `1 - t^j t^j^T` acting on `r_{j+1} - r_j`: a transverse
//! part, positive where the tensions are, and an axial part (edge `j` and its
//! neighbours).
//!
//! - **Cylinders** (the paper's, the slender limit): `S = sum_j 2 pi a^j l^j
//!   = sum_j 2 sqrt(pi V^j l^j)`, `T_j = pi gamma a^j` (the capillary tension of a
//!   slender thread), `d^2E/dl^2 = -T_j / (2 l^j) < 0`. It has only the azimuthal
//!   curvature: every wavelength of a radius modulation is capillary-unstable, down
//!   to the mesh (the real thread is stable for `k a > 1`).
//! - **Frustums** (default): the cylinders joined at each interior vertex by a
//!   conical transition. Over a length `beta_i` around vertex `i` the step from
//!   `a^{i-1}` to `a^i` is replaced by a frustum of slant height
//!   `sqrt(beta_i^2 + D_i^2)`, `D_i = a^i - a^{i-1}`:
//!
//!   ```text
//!   S = sum_j 2 pi a^j l^j + sum_i pi (a^{i-1} + a^i) (sqrt(beta_i^2 + D_i^2) - beta_i)
//!   beta_i = 2 l^{i-1} l^i / (l^{i-1} + l^i)
//!   ```
//!
//!   The transition term is a penalty `>= 0`, zero on a uniform thread. For small
//!   steps it is `pi abar D^2 / beta`, the axial curvature of the continuum area
//!   `2 pi integral a sqrt(1 + a'^2) ds` (`pi a a'^2 ds`), which restores the
//!   capillary stability of short waves (on a uniform mesh the odd-even mode is
//!   stable for `l < 2 a`, the continuum for `k a > 1`); for a step much taller than
//!   `beta` it tends to the area of the annulus, `pi |a_i^2 - a_{i-1}^2|`. The
//!   harmonic mean `beta` stays below twice the shorter edge, so that a thin
//!   filament next to a thick edge (a pinched thread) keeps a thin filament's tension.
//!   With it a thread started vertical reaches steady coiling where the cylinders'
//!   area sheds periodic bulges from the nozzle region (docs/model.md, External
//!   forces: Surface tension).

use crate::linalg::SymBanded;
use crate::linalg::banded::block_slot;
use crate::thread::{DofMap, Geometry, Thread};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// How the lateral area of the thread is discretised (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum CapillaryArea {
    /// `sum_j 2 pi a^j l^j` (the paper's, slender limit).
    Cylinders,
    /// Cylinders joined by conical transitions (adds the axial curvature).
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

/// The transition term at a vertex between edges `p` (above) and `q` (below),
/// `C = pi (a_p + a_q) (sqrt(beta^2 + D^2) - beta)`, `D = a_q - a_p`,
/// `beta = 2 l_p l_q / (l_p + l_q)`, as a function of the two edge lengths:
/// `(C, dC/dl_p, dC/dl_q, [d2C/dl_p^2, d2C/dl_p dl_q, d2C/dl_q^2])`.
fn transition(vp: f64, lp: f64, vq: f64, lq: f64) -> (f64, f64, f64, [f64; 3]) {
    let (ap, ap1, ap2) = radius(vp, lp);
    let (aq, aq1, aq2) = radius(vq, lq);
    let sum = lp + lq;
    let lam = 2.0 * lp * lq / sum;
    let (lam_p, lam_q) = (2.0 * lq * lq / (sum * sum), 2.0 * lp * lp / (sum * sum));
    let sum3 = sum * sum * sum;
    let (lam_pp, lam_pq, lam_qq) = (
        -4.0 * lq * lq / sum3,
        4.0 * lp * lq / sum3,
        -4.0 * lp * lp / sum3,
    );
    let d = aq - ap;
    let sg = (lam * lam + d * d).sqrt();
    // sigma - beta and sigma_beta - 1 without cancellation.
    let excess = d * d / (sg + lam);
    let s = ap + aq;
    let (s_p, s_q, s_lm1) = (-d / sg, d / sg, -excess / sg);
    let sg3 = sg * sg * sg;
    let (s_dd, s_ll, s_dl) = (lam * lam / sg3, d * d / sg3, -lam * d / sg3);
    // C and its derivatives in (a_p, a_q, beta).
    let c = PI * s * excess;
    let c_p = PI * (excess + s * s_p);
    let c_q = PI * (excess + s * s_q);
    let c_l = PI * s * s_lm1;
    let c_pp = PI * (2.0 * s_p + s * s_dd);
    let c_qq = PI * (2.0 * s_q + s * s_dd);
    let c_pq = -PI * s * s_dd;
    let c_pl = PI * (s_lm1 - s * s_dl);
    let c_ql = PI * (s_lm1 + s * s_dl);
    let c_ll = PI * s * s_ll;
    // Chain rule to (l_p, l_q).
    let d_p = c_p * ap1 + c_l * lam_p;
    let d_q = c_q * aq1 + c_l * lam_q;
    let h_pp = c_pp * ap1 * ap1
        + 2.0 * c_pl * ap1 * lam_p
        + c_ll * lam_p * lam_p
        + c_p * ap2
        + c_l * lam_pp;
    let h_qq = c_qq * aq1 * aq1
        + 2.0 * c_ql * aq1 * lam_q
        + c_ll * lam_q * lam_q
        + c_q * aq2
        + c_l * lam_qq;
    let h_pq = c_pq * ap1 * aq1
        + c_pl * ap1 * lam_q
        + c_ql * aq1 * lam_p
        + c_ll * lam_p * lam_q
        + c_l * lam_pq;
    (c, d_p, d_q, [h_pp, h_pq, h_qq])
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
    for j in 0..ne {
        half_cylinder(j, t, hd);
        half_cylinder(j, t, hd);
    }
    match area {
        CapillaryArea::Cylinders => {}
        CapillaryArea::Frustums => {
            for i in 1..ne {
                let (p, q) = (i - 1, i);
                let (e, dp, dq, h) = transition(th.vol[p], g.len[p], th.vol[q], g.len[q]);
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
        // Straight into the band rows of the edge's stencil (u_j, w^j, u_{j+1}).
        let reg: &mut [f64; (DofMap::BANDWIDTH + 1) * DofMap::EDGE_STENCIL] =
            band.block_rows_mut(d.u(j, 0));
        let (u, v) = (DofMap::local_u(0, 0), DofMap::local_u(1, 0));
        for r in 0..3 {
            for c in 0..3 {
                if r >= c {
                    reg[block_slot(u + r, u + c)] += k[r][c];
                    reg[block_slot(v + r, v + c)] += k[r][c];
                }
                reg[block_slot(v + r, u + c)] += -k[r][c];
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

/// Add `c K x` to `f`, `K` the stiffness of [`add_stiffness`] (transverse part with
/// clipped tensions unless `full`) and `x` one vector per vertex: per edge `j`,
/// `c K_j (x_j - x_{j+1})` on `r_j` and its opposite on `r_{j+1}`, and with `full`
/// the axial coupling `c gamma d2E/dl_p dl_q (a_p (a_q . x) + a_q (a_p . x))` of
/// neighbouring edges. The product of [`add_stiffness`]'s matrix, without forming it
/// (the two-step scheme's right-hand side, docs/model.md, Time step).
#[allow(clippy::too_many_arguments)]
pub fn add_stiffness_product(
    gamma: f64,
    area: CapillaryArea,
    th: &Thread,
    g: &Geometry,
    c: f64,
    full: bool,
    x: &[crate::math::Vec3],
    f: &mut [f64],
) {
    let d = th.dofs();
    let (mut t, mut hd, mut ho) = (Vec::new(), Vec::new(), Vec::new());
    area_and_derivatives(area, th, g, &mut t, &mut hd, &mut ho);
    let ne = th.n_edges();
    for j in 0..ne {
        let l = g.len[j];
        let tj = gamma * if full { t[j] } else { t[j].max(0.0) };
        let axial = if full { gamma * hd[j] } else { 0.0 };
        let tv = g.tan[j];
        let dx = x[j] - x[j + 1];
        let along = tv.dot(dx);
        for k in 0..3 {
            let v = c * (axial * tv.0[k] * along + (tj / l) * (dx.0[k] - tv.0[k] * along));
            f[d.u(j, k)] += v;
            f[d.u(j + 1, k)] -= v;
        }
    }
    if !full {
        return;
    }
    for j in 0..ne.saturating_sub(1) {
        let cc = c * gamma * ho[j];
        if cc == 0.0 {
            continue;
        }
        let (tp, tq) = (g.tan[j], g.tan[j + 1]);
        // a_p = (-t_p on r_j, +t_p on r_{j+1}), a_q = (-t_q on r_{j+1}, +t_q on r_{j+2}).
        let ap_x = tp.dot(x[j + 1] - x[j]);
        let aq_x = tq.dot(x[j + 2] - x[j + 1]);
        for k in 0..3 {
            f[d.u(j, k)] += cc * (-tp.0[k]) * aq_x;
            f[d.u(j + 1, k)] += cc * (tp.0[k] * aq_x - tq.0[k] * ap_x);
            f[d.u(j + 2, k)] += cc * tq.0[k] * ap_x;
        }
    }
}
