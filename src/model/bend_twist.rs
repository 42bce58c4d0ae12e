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
use crate::linalg::banded::block_slot;
use crate::math::{Vec3, skew};
use crate::thread::{Geometry, Thread};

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

/// Add the bending/twisting matrix into `band`: per interior vertex, the block
/// `J^T K J` of [`add_vertex_block`].
pub fn assemble(mu: f64, ct: f64, eps: f64, th: &Thread, g: &Geometry, band: &mut SymBanded) {
    for i in 1..th.n_vertices().saturating_sub(1) {
        add_vertex::<false>(mu, ct, eps, th, g, i, band);
    }
}

/// Add the block of interior vertex `i` (and its spin regulariser) into `band`:
/// `cb = 3 mu Ibar_i / lbar_i`, `ctw = 2 mu c_t Ibar_i / lbar_i` in
/// [`add_vertex_block`], `eps 2 mu Ibar_i / lbar_i` on `(w^i - w^{i-1})^2`. With
/// `AVX`, the block is added by the AVX build of the kernel (the same bits): only
/// for the AVX build of the viscous pass, where the CPU has AVX.
#[inline(always)]
pub fn add_vertex<const AVX: bool>(
    mu: f64,
    ct: f64,
    eps: f64,
    th: &Thread,
    g: &Geometry,
    i: usize,
    band: &mut SymBanded,
) {
    let d = th.dofs();
    let ib = g.ibar(i);
    let cb = 3.0 * mu * ib / g.vor[i];
    let ctw = 2.0 * mu * ct * ib / g.vor[i];
    let (ta, tb, tau) = (g.tan[i - 1], g.tan[i], g.vtan[i]);
    let (ila, ilb) = (g.inv_len[i - 1], g.inv_len[i]);
    let reg = band.block_rows_mut(d.stencil(i));
    #[cfg(target_arch = "x86_64")]
    if AVX {
        // SAFETY: `AVX` is set only by the AVX build of the viscous pass, which runs
        // where the CPU has AVX.
        unsafe { super::viscous_avx::add_vertex_block(ta, tb, ila, ilb, tau, cb, ctw, reg) };
    } else {
        add_vertex_block(ta, tb, ila, ilb, tau, cb, ctw, reg);
    }
    #[cfg(not(target_arch = "x86_64"))]
    add_vertex_block(ta, tb, ila, ilb, tau, cb, ctw, reg);
    if eps != 0.0 {
        let c = eps * 2.0 * mu * ib / g.vor[i];
        let (wa, wb) = (d.w(i - 1), d.w(i));
        band.add(wa, wa, c);
        band.add(wb, wb, c);
        band.add(wb, wa, -c);
    }
}

/// Add the lower triangle of the 11x11 block `J^T K J` of one interior vertex into
/// the band rows `reg` of its stencil ([`SymBanded::block_rows_mut`]; entry
/// `(a, b)` at [`block_slot`]`(a, b)`), in closed form: `t_a, t_b` the tangents of
/// the edges before and after it, `ila = 1 / l_a`, `ilb = 1 / l_b` their inverse
/// lengths, `tau` the vertex tangent, `K = cb (1 - tau tau^T) + ctw tau tau^T`.
///
/// With `K = cb + (ctw - cb) tau tau^T` the block is `cb J^T J + (ctw - cb) r r^T`,
/// `r = J^T tau`, and the 3x3 blocks of `J^T J` follow from
/// `skew(a)^T skew(b) = (a.b) 1 - b a^T` (so that `S_a^T S_a = (1 - t_a t_a^T) / l_a^2`,
/// `S_a^T S_b = (c 1 - t_b t_a^T) / (l_a l_b)`, `c = t_a.t_b`) and
/// `skew(t)^T v = v x t` (so that `S_a^T t_a = 0`, `S_b^T t_a = (t_a x t_b) / l_b`).
/// The blocks (rows, columns) of `u_{i-1}, w^{i-1}, u_i, w^i, u_{i+1}` are `0..3`,
/// `3`, `4..7`, `7`, `8..11`; `J^T J` vanishes on `w^{i-1}` against `u_{i-1}` and
/// on `u_{i+1}` against `w^i`. Each of the 66 entries is added once, as
/// `(ctw - cb) r_a r_b + cb (J^T J)_ab` ([`block_from_jacobian`] is the direct
/// product, the test oracle).
#[inline(always)]
pub fn add_vertex_block(
    ta: Vec3,
    tb: Vec3,
    ila: f64,
    ilb: f64,
    tau: Vec3,
    cb: f64,
    ctw: f64,
    reg: &mut [f64; 121],
) {
    let c = ta.dot(tb);
    let x = ta.cross(tb);
    // 3x3 blocks of J^T J.
    let mut aa = [[0.0; 3]; 3];
    let mut bb = [[0.0; 3]; 3];
    let mut ab = [[0.0; 3]; 3]; // S_a^T S_b
    let (qa, qb, qab) = (ila * ila, ilb * ilb, ila * ilb);
    for r in 0..3 {
        for s in 0..3 {
            let del = if r == s { 1.0 } else { 0.0 };
            aa[r][s] = (del - ta.0[r] * ta.0[s]) * qa;
            bb[r][s] = (del - tb.0[r] * tb.0[s]) * qb;
            ab[r][s] = (c * del - tb.0[r] * ta.0[s]) * qab;
        }
    }
    // r = J^T tau.
    let ra = tau.cross(ta) * ila;
    let rb = tau.cross(tb) * ilb;
    let mut rv = [0.0; 11];
    for k in 0..3 {
        rv[k] = ra.0[k];
        rv[4 + k] = -ra.0[k] - rb.0[k];
        rv[8 + k] = rb.0[k];
    }
    rv[3] = -ta.dot(tau);
    rv[7] = tb.dot(tau);
    let xa = x * ila;
    let xb = x * ilb;
    let k = ctw - cb;
    let rk = rv.map(|v| k * v);
    let at = block_slot;
    // Rows of u_{i-1} and w^{i-1}.
    for r in 0..3 {
        for s in 0..=r {
            reg[at(r, s)] += rk[r] * rv[s] + cb * aa[r][s];
        }
    }
    for s in 0..3 {
        reg[at(3, s)] += rk[3] * rv[s];
    }
    reg[at(3, 3)] += rk[3] * rv[3] + cb;
    // Rows of u_i (`ab[s][r]` is `(S_b^T S_a)[r][s]`).
    for r in 0..3 {
        let a = 4 + r;
        for s in 0..3 {
            reg[at(a, s)] += rk[a] * rv[s] + cb * (-aa[r][s] - ab[s][r]);
        }
        reg[at(a, 3)] += rk[a] * rv[3] + cb * xb.0[r];
        for s in 0..=r {
            reg[at(a, 4 + s)] +=
                rk[a] * rv[4 + s] + cb * (aa[r][s] + ab[r][s] + ab[s][r] + bb[r][s]);
        }
    }
    // Row of w^i.
    for s in 0..3 {
        reg[at(7, s)] += rk[7] * rv[s] + cb * -xa.0[s];
    }
    reg[at(7, 3)] += rk[7] * rv[3] + cb * -c;
    for s in 0..3 {
        reg[at(7, 4 + s)] += rk[7] * rv[4 + s] + cb * xa.0[s];
    }
    reg[at(7, 7)] += rk[7] * rv[7] + cb;
    // Rows of u_{i+1}.
    for r in 0..3 {
        let a = 8 + r;
        for s in 0..3 {
            reg[at(a, s)] += rk[a] * rv[s] + cb * ab[s][r];
        }
        reg[at(a, 3)] += rk[a] * rv[3] + cb * -xb.0[r];
        for s in 0..3 {
            reg[at(a, 4 + s)] += rk[a] * rv[4 + s] + cb * (-ab[s][r] - bb[r][s]);
        }
        reg[at(a, 7)] += rk[a] * rv[7];
        for s in 0..=r {
            reg[at(a, 8 + s)] += rk[a] * rv[8 + s] + cb * bb[r][s];
        }
    }
}

/// The lower triangle of the block of [`add_vertex_block`] as a dense row-major
/// 11x11 array (entries above the diagonal zero).
pub fn closed_form_block(
    ta: Vec3,
    tb: Vec3,
    la: f64,
    lb: f64,
    tau: Vec3,
    cb: f64,
    ctw: f64,
    blk: &mut [f64; 121],
) {
    let mut reg = [0.0; 121];
    add_vertex_block(ta, tb, 1.0 / la, 1.0 / lb, tau, cb, ctw, &mut reg);
    for a in 0..11 {
        for b in 0..11 {
            blk[a * 11 + b] = if b <= a { reg[block_slot(a, b)] } else { 0.0 };
        }
    }
}

/// The lower triangle of `J^T K J` by direct products of the 3x11 Jacobian of the
/// angular velocity (the definition; the oracle of [`closed_form_block`]).
pub fn block_from_jacobian(
    ta: Vec3,
    tb: Vec3,
    la: f64,
    lb: f64,
    tau: Vec3,
    cb: f64,
    ctw: f64,
    blk: &mut [f64; 121],
) {
    let mut jac = [[0.0f64; 11]; 3];
    let mut kj = [[0.0f64; 11]; 3];
    let sa = skew(ta);
    let sb = skew(tb);
    let (ila, ilb) = (1.0 / la, 1.0 / lb);
    for r in 0..3 {
        for c in 0..3 {
            let a = sa[r][c] * ila;
            let b = sb[r][c] * ilb;
            jac[r][c] = a;
            jac[r][4 + c] = -a - b;
            jac[r][8 + c] = b;
        }
        jac[r][3] = -ta.0[r];
        jac[r][7] = tb.0[r];
    }
    let mut k = [[0.0; 3]; 3];
    for r in 0..3 {
        for c in 0..3 {
            let tt = tau.0[r] * tau.0[c];
            k[r][c] = (ctw - cb) * tt + if r == c { cb } else { 0.0 };
        }
    }
    for r in 0..3 {
        for c in 0..11 {
            kj[r][c] = k[r][0] * jac[0][c] + k[r][1] * jac[1][c] + k[r][2] * jac[2][c];
        }
    }
    for a in 0..11 {
        for b in 0..=a {
            blk[a * 11 + b] = jac[0][a] * kj[0][b] + jac[1][a] * kj[1][b] + jac[2][a] * kj[2][b];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form equals the direct product `J^T K J` to rounding, on random
    /// geometries (unit tangents at any angle, lengths over two decades).
    #[test]
    fn closed_form_block_matches_the_jacobian_product() {
        let mut rnd = crate::math::test_uniform(7);
        let mut worst: f64 = 0.0;
        for _ in 0..200 {
            let ta = Vec3::new(rnd(), rnd(), rnd()).normalized();
            let tb = Vec3::new(rnd(), rnd(), rnd()).normalized();
            let tau = (ta + tb).normalized();
            let (la, lb) = (10f64.powf(rnd() - 2.0), 10f64.powf(rnd() - 2.0));
            let (cb, ctw) = (0.5 + rnd().abs(), 1e-3 * (1.0 + rnd()));
            let (mut x, mut y) = ([0.0; 121], [0.0; 121]);
            closed_form_block(ta, tb, la, lb, tau, cb, ctw, &mut x);
            block_from_jacobian(ta, tb, la, lb, tau, cb, ctw, &mut y);
            let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for a in 0..11 {
                for b in 0..=a {
                    worst = worst.max((x[a * 11 + b] - y[a * 11 + b]).abs() / scale);
                }
            }
        }
        assert!(
            worst < 1e-14,
            "largest difference {worst:e} of the block's scale"
        );
    }
}
