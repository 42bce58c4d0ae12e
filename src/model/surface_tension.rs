//! Surface tension from the surface energy
//! (docs/model.md, External forces: Surface tension).
//!
//! `E_gamma = sum_j 2 gamma sqrt(pi V^j l^j)` (lateral area of a cylinder of volume
//! `V^j` and length `l^j`). With the capillary tension
//! `T_j = dE/dl = gamma sqrt(pi V^j / l^j) = pi gamma a^j`, the force is
//! `f_j = +T_j t^j` on `r_j` and `-T_j t^j` on `r_{j+1}` (each edge pulls its ends
//! together). The Hessian on `(r_j, r_{j+1})` is `[[K, -K], [-K, K]]` with
//! `K = T' t t^T + (T / l) (1 - t t^T)`, `T' = dT/dl = -T / (2 l) < 0`: the axial
//! part destabilises, the transverse part stabilises.

use crate::linalg::SymBanded;
use crate::thread::{Geometry, Thread};
use std::f64::consts::PI;

/// Capillary tension `T_j = gamma sqrt(pi V / l)` of edge j.
#[inline]
pub fn tension(gamma: f64, vol: f64, len: f64) -> f64 {
    gamma * (PI * vol / len).sqrt()
}

/// Surface energy `E_gamma`.
pub fn energy(gamma: f64, th: &Thread, g: &Geometry) -> f64 {
    th.vol
        .iter()
        .zip(&g.len)
        .map(|(v, l)| 2.0 * gamma * (PI * v * l).sqrt())
        .sum()
}

/// Add `-dE_gamma/dr` to `f`.
pub fn add_force(gamma: f64, th: &Thread, g: &Geometry, f: &mut [f64]) {
    let d = th.dofs();
    for j in 0..th.n_edges() {
        let t = tension(gamma, th.vol[j], g.len[j]);
        for k in 0..3 {
            let c = t * g.tan[j].0[k];
            f[d.u(j, k)] += c;
            f[d.u(j + 1, k)] -= c;
        }
    }
}

/// Add `h * d^2 E_gamma / dr^2` (transverse part only unless `full`) to `band`.
pub fn add_stiffness(
    gamma: f64,
    th: &Thread,
    g: &Geometry,
    h: f64,
    full: bool,
    band: &mut SymBanded,
) {
    let d = th.dofs();
    for j in 0..th.n_edges() {
        let l = g.len[j];
        let t = tension(gamma, th.vol[j], l);
        let tp = if full { -0.5 * t / l } else { 0.0 };
        let tv = g.tan[j];
        let mut k = [[0.0; 3]; 3];
        for r in 0..3 {
            for c in 0..3 {
                let tt = tv.0[r] * tv.0[c];
                k[r][c] = h * (tp * tt + (t / l) * (if r == c { 1.0 } else { 0.0 } - tt));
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
}
