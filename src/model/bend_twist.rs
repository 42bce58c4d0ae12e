//! Viscous bending and twisting:
//! `D_bt = 1/2 sum_i lbar_i (3 mu Ibar_i |b_i|^2 + 2 mu c_t Ibar_i theta_i^2)`,
//! `c_t` the twist factor (1 physical, 0 for the twist-compliant model), plus an
//! optional spin regulariser `1/2 sum_i eps (2 mu Ibar_i / lbar_i) (w^i - w^{i-1})^2`
//! that only ties neighbouring spins (no coupling to the centre-line): with `c_t = 0`
//! it lifts the one spin mode the bending rates cannot see (alternating spins, whose
//! angular velocity jumps along `tau`), leaving the rest to the bending term.
//!
//! With `dw_i = J_i q` (`J_i` is 3 x 11 over `u_{i-1}, w^{i-1}, u_i, w^i, u_{i+1}`):
//!
//! ```text
//! J_i = [ S_a, -t_a, -S_a - S_b, t_b, S_b ],   S = skew(t) / l
//! D_i = 1/2 dw^T K_i dw,  K_i = (3 mu Ibar (1 - tau tau^T) + 2 mu c_t Ibar tau tau^T) / lbar
//! H  += J_i^T K_i J_i
//! ```

use super::rates::bend_twist_rates;
use crate::linalg::SymBanded;
use crate::math::skew;
use crate::thread::{DofMap, Geometry, Thread};

/// `(D_bending, D_twisting)` from the rates.
pub fn dissipation(mu: f64, ct: f64, eps: f64, th: &Thread, g: &Geometry, q: &[f64]) -> (f64, f64) {
    let d = th.dofs();
    let mut db = 0.0;
    let mut dt = 0.0;
    for i in 1..th.n_vertices().saturating_sub(1) {
        let (b, th_rate) = bend_twist_rates(&d, g, q, i);
        let ib = g.ibar(i);
        db += 0.5 * g.vor[i] * 3.0 * mu * ib * b.norm2();
        dt += 0.5 * g.vor[i] * 2.0 * mu * ct * ib * th_rate * th_rate;
        let dspin = q[d.w(i)] - q[d.w(i - 1)];
        dt += 0.5 * eps * 2.0 * mu * ib / g.vor[i] * dspin * dspin;
    }
    (db, dt)
}

/// Per-vertex dissipation densities (per unit length) of bending and twisting.
pub fn density(
    mu: f64,
    ct: f64,
    th: &Thread,
    g: &Geometry,
    q: &[f64],
    bend: &mut Vec<f64>,
    twist: &mut Vec<f64>,
) {
    let d = th.dofs();
    bend.clear();
    twist.clear();
    for i in 0..th.n_vertices() {
        if i == 0 || i + 1 >= th.n_vertices() {
            bend.push(0.0);
            twist.push(0.0);
            continue;
        }
        let (b, t) = bend_twist_rates(&d, g, q, i);
        let ib = g.ibar(i);
        bend.push(0.5 * 3.0 * mu * ib * b.norm2());
        twist.push(0.5 * 2.0 * mu * ct * ib * t * t);
    }
}

/// Add the bending/twisting matrix into `band`.
pub fn assemble(mu: f64, ct: f64, eps: f64, th: &Thread, g: &Geometry, band: &mut SymBanded) {
    const M: usize = DofMap::STENCIL;
    let d = th.dofs();
    let mut jac = [[0.0f64; M]; 3];
    let mut kj = [[0.0f64; M]; 3];
    let mut blk = [0.0f64; M * M];
    for i in 1..th.n_vertices().saturating_sub(1) {
        let (ta, tb) = (g.tan[i - 1], g.tan[i]);
        let sa = skew(ta);
        let sb = skew(tb);
        let (ila, ilb) = (1.0 / g.len[i - 1], 1.0 / g.len[i]);
        for r in 0..3 {
            for c in 0..3 {
                let a = sa[r][c] * ila;
                let b = sb[r][c] * ilb;
                jac[r][DofMap::local_u(0, c)] = a;
                jac[r][DofMap::local_u(1, c)] = -a - b;
                jac[r][DofMap::local_u(2, c)] = b;
            }
            jac[r][DofMap::local_w(0)] = -ta.0[r];
            jac[r][DofMap::local_w(1)] = tb.0[r];
        }
        let tau = g.vtan[i];
        let ib = g.ibar(i);
        let cb = 3.0 * mu * ib / g.vor[i];
        let ctw = 2.0 * mu * ct * ib / g.vor[i];
        // K = cb (1 - tau tau^T) + ctw tau tau^T
        let mut k = [[0.0; 3]; 3];
        for r in 0..3 {
            for c in 0..3 {
                let tt = tau.0[r] * tau.0[c];
                k[r][c] = (ctw - cb) * tt + if r == c { cb } else { 0.0 };
            }
        }
        for r in 0..3 {
            for c in 0..M {
                kj[r][c] = k[r][0] * jac[0][c] + k[r][1] * jac[1][c] + k[r][2] * jac[2][c];
            }
        }
        for a in 0..M {
            for b in 0..=a {
                blk[a * M + b] = jac[0][a] * kj[0][b] + jac[1][a] * kj[1][b] + jac[2][a] * kj[2][b];
            }
        }
        band.add_block(d.stencil(i), M, &blk);
        if eps != 0.0 {
            let c = eps * 2.0 * mu * ib / g.vor[i];
            let (wa, wb) = (d.w(i - 1), d.w(i));
            band.add(wa, wa, c);
            band.add(wb, wb, c);
            band.add(wb, wa, -c);
        }
    }
}
