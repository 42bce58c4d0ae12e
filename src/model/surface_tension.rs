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
//! - **Centred frustums** (`FrustumsCentred`, an option): `beta_i = (l^{i-1} + l^i) / 2`,
//!   the distance between the edges' midpoints, capped at `4 min(l^{i-1}, l^i)` (a
//!   thin filament next to a short thick edge keeps its tension), and at the exit
//!   (vertex 1: the nozzle edge's radius is the exit's) `beta_1 = l^1 / 2`. Then
//!   `D_i / beta_i` is the slope of a smooth profile on any mesh; with the harmonic
//!   mean it is so only between edges of one length, and the tension of an edge next
//!   to one of another length (the first emitted edge below the inflow edge) carries
//!   a term of order `gamma a^2 a' / l` that grows as the edges shrink.
//! - **Radius-floored frustums** (`FrustumsRadius`, an option): the centred spans,
//!   each at least the mean radius `(a^{i-1} + a^i) / 2` of its edges, which caps the
//!   transitions' stiffness where the edges are much shorter than the radius.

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
    /// Frustums over the distance between edge midpoints, and from the exit to the
    /// inflow edge's midpoint at the nozzle (see the module doc).
    FrustumsCentred,
    /// As `FrustumsCentred`, with every span at least the mean radius of the two
    /// edges (see the module doc).
    FrustumsRadius,
}

/// Over which length a transition between two edges is taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Span {
    /// `beta = 2 l_p l_q / (l_p + l_q)`.
    Harmonic,
    /// `beta = (l_p + l_q) / 2`, capped at `CAP` times the shorter edge.
    Centred,
    /// `beta = l_q / 2`: the upper edge is the nozzle's, its radius the exit's.
    Exit,
}

/// Largest span of a centred transition, in units of the shorter edge.
const CAP: f64 = 4.0;

/// `beta(l_p, l_q)` and its derivatives `(b, b_p, b_q, b_pp, b_pq, b_qq)`.
fn span(rule: Span, lp: f64, lq: f64) -> (f64, f64, f64, f64, f64, f64) {
    match rule {
        Span::Harmonic => {
            let sum = lp + lq;
            let sum3 = sum * sum * sum;
            (
                2.0 * lp * lq / sum,
                2.0 * lq * lq / (sum * sum),
                2.0 * lp * lp / (sum * sum),
                -4.0 * lq * lq / sum3,
                4.0 * lp * lq / sum3,
                -4.0 * lp * lp / sum3,
            )
        }
        Span::Centred => {
            let mid = 0.5 * (lp + lq);
            if mid <= CAP * lp.min(lq) {
                (mid, 0.5, 0.5, 0.0, 0.0, 0.0)
            } else if lp < lq {
                (CAP * lp, CAP, 0.0, 0.0, 0.0, 0.0)
            } else {
                (CAP * lq, 0.0, CAP, 0.0, 0.0, 0.0)
            }
        }
        Span::Exit => (0.5 * lq, 0.0, 0.5, 0.0, 0.0, 0.0),
    }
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
fn transition(
    (rule, floor): (Span, bool),
    vp: f64,
    lp: f64,
    vq: f64,
    lq: f64,
) -> (f64, f64, f64, [f64; 3]) {
    let (ap, ap1, ap2) = radius(vp, lp);
    let (aq, aq1, aq2) = radius(vq, lq);
    let (mut lam, mut lam_p, mut lam_q, mut lam_pp, mut lam_pq, mut lam_qq) = span(rule, lp, lq);
    if floor && 0.5 * (ap + aq) > lam {
        (lam, lam_p, lam_q) = (0.5 * (ap + aq), 0.5 * ap1, 0.5 * aq1);
        (lam_pp, lam_pq, lam_qq) = (0.5 * ap2, 0.0, 0.5 * aq2);
    }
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
    for i in 1..ne {
        let Some(rule) = span_rule(area, i) else {
            break;
        };
        let (p, q) = (i - 1, i);
        let (e, dp, dq, h) = transition(rule, th.vol[p], g.len[p], th.vol[q], g.len[q]);
        s += e;
        t[p] += dp;
        t[q] += dq;
        hd[p] += h[0];
        ho[p] += h[1];
        hd[q] += h[2];
    }
    s
}

/// The span rule of the transition at vertex `i` (between edges `i - 1` and `i`),
/// `None` for the cylinders (no transitions).
fn span_rule(area: CapillaryArea, i: usize) -> Option<(Span, bool)> {
    let floor = area == CapillaryArea::FrustumsRadius;
    match (area, i) {
        (CapillaryArea::Cylinders, _) => None,
        (CapillaryArea::Frustums, _) => Some((Span::Harmonic, false)),
        (_, 1) => Some((Span::Exit, floor)),
        _ => Some((Span::Centred, floor)),
    }
}

/// The positive semi-definite part `sum_k max(lambda_k, 0) v_k v_k^T` of the
/// symmetric 2x2 matrix `[[m0, m1], [m1, m2]]`, in the same layout.
fn psd_part(m: [f64; 3]) -> [f64; 3] {
    let half_tr = 0.5 * (m[0] + m[2]);
    let rad = (0.25 * (m[0] - m[2]) * (m[0] - m[2]) + m[1] * m[1]).sqrt();
    let (hi, lo) = (half_tr + rad, half_tr - rad);
    if lo >= 0.0 {
        m
    } else if hi <= 0.0 {
        [0.0; 3]
    } else {
        // m = hi P + lo (1 - P): the projector on the positive eigenvector is
        // P = (m - lo 1) / (hi - lo).
        let f = hi / (hi - lo);
        [f * (m[0] - lo), f * m[1], f * (m[2] - lo)]
    }
}

/// The stabilising axial stiffness: the positive semi-definite part of each
/// transition's Hessian in its two edge lengths (zero for the cylinders, whose
/// axial Hessian is negative), as diagonal (`hd`) and neighbour (`ho`) terms like
/// those of [`area_and_derivatives`].
fn stable_axial(
    area: CapillaryArea,
    th: &Thread,
    g: &Geometry,
    hd: &mut Vec<f64>,
    ho: &mut Vec<f64>,
) {
    let ne = th.n_edges();
    hd.clear();
    hd.resize(ne, 0.0);
    ho.clear();
    ho.resize(ne.saturating_sub(1), 0.0);
    for i in 1..ne {
        let Some(rule) = span_rule(area, i) else {
            break;
        };
        let (p, q) = (i - 1, i);
        let h = psd_part(transition(rule, th.vol[p], g.len[p], th.vol[q], g.len[q]).3);
        hd[p] += h[0];
        ho[p] += h[1];
        hd[q] += h[2];
    }
}

/// Which part of the capillary Hessian [`add_stiffness`] holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// The transverse part with the tensions clipped at zero (positive
    /// semi-definite).
    Transverse,
    /// The transverse part as above plus the positive semi-definite part of each
    /// transition's axial Hessian (positive semi-definite; the cylinders' negative
    /// axial part left out).
    Stable,
    /// The exact Hessian (may be indefinite).
    Full,
}

/// The coefficients of the stiffness of `part`: per edge the tension (`t`) and
/// axial (`hd`) factors, per pair of neighbouring edges the axial coupling (`ho`),
/// all still to be multiplied by `gamma`; and whether there is an axial part.
fn stiffness_coefficients(
    area: CapillaryArea,
    part: Part,
    th: &Thread,
    g: &Geometry,
) -> (Vec<f64>, Vec<f64>, Vec<f64>, bool) {
    let (mut t, mut hd, mut ho) = (Vec::new(), Vec::new(), Vec::new());
    area_and_derivatives(area, th, g, &mut t, &mut hd, &mut ho);
    match part {
        Part::Full => {}
        Part::Transverse | Part::Stable => {
            t.iter_mut().for_each(|v| *v = v.max(0.0));
            if part == Part::Stable {
                stable_axial(area, th, g, &mut hd, &mut ho);
            }
        }
    }
    (t, hd, ho, part != Part::Transverse)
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

/// Add `h` times the stiffness of `part` (the capillary Hessian `d^2 E_gamma / dr^2`
/// or a part of it, [`Part`]) to `band`.
pub fn add_stiffness(
    gamma: f64,
    area: CapillaryArea,
    th: &Thread,
    g: &Geometry,
    h: f64,
    part: Part,
    band: &mut SymBanded,
) {
    let d = th.dofs();
    let (t, hd, ho, with_axial) = stiffness_coefficients(area, part, th, g);
    let ne = th.n_edges();
    // Vertex blocks (r_j, r_{j+1}) of edge j: [[K, -K], [-K, K]].
    for j in 0..ne {
        let l = g.len[j];
        let tj = gamma * t[j];
        let axial = if with_axial { gamma * hd[j] } else { 0.0 };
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
    if !with_axial {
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

/// Add `c K x` to `f`, `K` the stiffness of `part` ([`add_stiffness`]) and `x` one
/// vector per vertex: per edge `j`, `c K_j (x_j - x_{j+1})` on `r_j` and its
/// opposite on `r_{j+1}`, and with an axial part the coupling
/// `c gamma d2E/dl_p dl_q (a_p (a_q . x) + a_q (a_p . x))` of neighbouring edges.
/// The product of [`add_stiffness`]'s matrix, without forming it (the two-step
/// scheme's right-hand side, docs/model.md, Time step).
#[allow(clippy::too_many_arguments)]
pub fn add_stiffness_product(
    gamma: f64,
    area: CapillaryArea,
    th: &Thread,
    g: &Geometry,
    c: f64,
    part: Part,
    x: &[crate::math::Vec3],
    f: &mut [f64],
) {
    let d = th.dofs();
    let (t, hd, ho, with_axial) = stiffness_coefficients(area, part, th, g);
    let ne = th.n_edges();
    for j in 0..ne {
        let l = g.len[j];
        let tj = gamma * t[j];
        let axial = if with_axial { gamma * hd[j] } else { 0.0 };
        let tv = g.tan[j];
        let dx = x[j] - x[j + 1];
        let along = tv.dot(dx);
        for k in 0..3 {
            let v = c * (axial * tv.0[k] * along + (tj / l) * (dx.0[k] - tv.0[k] * along));
            f[d.u(j, k)] += v;
            f[d.u(j + 1, k)] -= v;
        }
    }
    if !with_axial {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    /// A straight vertical thread meshed as below the nozzle: the nozzle edge (length
    /// `le`, radius `a0`), the inflow edge (`3.5 le`) and emitted edges (`le`), with
    /// the radius falling linearly from the exit, `a = a0 + slope s` at each edge's
    /// midpoint (the nozzle edge keeps `a0`). The tensions of the inflow edge and the
    /// first emitted edge over the slender thread's `pi gamma a`.
    fn exit_tensions(area: CapillaryArea, le: f64) -> (f64, f64) {
        let (a0, slope) = (0.0934, -0.5);
        let lens: Vec<f64> = [le, 3.5 * le].into_iter().chain([le; 40]).collect();
        let mut pos = vec![Vec3::new(0.0, 0.0, le)];
        let mut z = le;
        for l in &lens {
            z -= l;
            pos.push(Vec3::new(0.0, 0.0, z));
        }
        let mut th = Thread::from_polyline(pos, 1.0);
        let mut s = 0.0;
        for (j, l) in lens.iter().enumerate() {
            let a = if j == 0 {
                a0
            } else {
                a0 + slope * (s + 0.5 * l)
            };
            if j > 0 {
                s += l;
            }
            th.vol[j] = PI * a * a * l;
        }
        let g = Geometry::new(&th);
        let t = tensions(1.0, area, &th, &g);
        let ratio = |j: usize| t[j] / (PI * (th.vol[j] / (PI * g.len[j])).sqrt());
        (ratio(1), ratio(2))
    }

    /// On a smooth profile the centred spans give tensions near the exit that do
    /// not depend on the emission length, and the harmonic spans (`frustums`) a
    /// tension on the first emitted edge growing as `1 / l_e`. MEASURED: centred
    /// (0.850, 0.959) at every `l_e` to 1e-3; harmonic first emitted edge 5.54,
    /// 10.73, 21.10 at `l_e` = 0.0025, 0.00125, 0.000625.
    #[test]
    fn centred_spans_converge_in_the_emission_length_and_harmonic_ones_do_not() {
        let les = [0.0025, 0.00125, 0.000625];
        let c: Vec<(f64, f64)> = les
            .iter()
            .map(|&le| exit_tensions(CapillaryArea::FrustumsCentred, le))
            .collect();
        for w in c.windows(2) {
            assert!((w[1].0 - w[0].0).abs() < 2e-3, "inflow edge {c:?}");
            assert!((w[1].1 - w[0].1).abs() < 2e-3, "first emitted edge {c:?}");
        }
        // The exact tension of a straight frustum of slope -0.5 is 1/sqrt(1.25)
        // = 0.894 of pi gamma a; near the exit it stays of that order.
        assert!(
            c.iter()
                .all(|&(a, b)| (0.8..1.0).contains(&a) && (0.9..1.0).contains(&b))
        );
        let h: Vec<f64> = les
            .iter()
            .map(|&le| exit_tensions(CapillaryArea::Frustums, le).1)
            .collect();
        for w in h.windows(2) {
            let r = (w[1] - 1.0) / (w[0] - 1.0);
            assert!((1.9..2.2).contains(&r), "harmonic first emitted edge {h:?}");
        }
    }

    /// `psd_part` keeps positive semi-definite matrices, zeroes negative ones and
    /// clips an indefinite one to its positive eigenpair.
    #[test]
    fn the_positive_part_of_a_two_by_two_matrix() {
        assert_eq!(psd_part([2.0, 1.0, 3.0]), [2.0, 1.0, 3.0]);
        assert_eq!(psd_part([-2.0, 1.0, -3.0]), [0.0; 3]);
        // [[1, 2], [2, 1]]: eigenvalues 3 (v = (1, 1)/sqrt 2) and -1.
        let m = psd_part([1.0, 2.0, 1.0]);
        for (got, want) in m.iter().zip([1.5, 1.5, 1.5]) {
            assert!((got - want).abs() < 1e-14, "{m:?}");
        }
    }
}
