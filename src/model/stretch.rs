//! Viscous stretching (Trouton): `D_s = 1/2 sum_j 3 mu V^j s_j^2`.
//!
//! With `s_j = a_j . q`, `a_j = (-t^j/l^j on u_j, +t^j/l^j on u_{j+1})`, the matrix
//! contribution is `H += 3 mu V^j a_j a_j^T` on the 7 unknowns from `u_j` to `u_{j+1}`.

use super::rates::stretch_rate;
use crate::linalg::SymBanded;
use crate::linalg::banded::block_slot;
use crate::thread::{DofMap, Geometry, Thread};

/// `D_s(q)` from the stretching rates.
pub fn dissipation(mu: f64, th: &Thread, g: &Geometry, q: &[f64]) -> f64 {
    let d = th.dofs();
    (0..th.n_edges())
        .map(|j| {
            let s = stretch_rate(&d, g, q, j);
            0.5 * 3.0 * mu * th.vol[j] * s * s
        })
        .sum()
}

/// Per-edge dissipation density (per unit length) of stretching, for output.
pub fn density(mu: f64, th: &Thread, g: &Geometry, q: &[f64], out: &mut Vec<f64>) {
    let d = th.dofs();
    out.clear();
    out.extend((0..th.n_edges()).map(|j| {
        let s = stretch_rate(&d, g, q, j);
        0.5 * 3.0 * mu * g.area[j] * s * s
    }));
}

/// Add the stretching matrix into `band`.
pub fn assemble(mu: f64, th: &Thread, g: &Geometry, band: &mut SymBanded) {
    for j in 0..th.n_edges() {
        add_edge::<false>(mu, th, g, j, band);
    }
}

/// Add the block `3 mu V^j a_j a_j^T` of edge `j` into `band`, straight into the
/// band rows of its stencil ([`SymBanded::block_rows_mut`]). `a_j` is zero on the
/// spin `w^j` (slot 3 of the stencil), whose row and column are skipped; each other
/// entry is `(c a_r) a_s`, `c = 3 mu V^j`. With `AVX`, added by the AVX build of
/// the kernel (the same bits): only for the AVX build of the viscous pass, where the
/// CPU has AVX.
#[inline(always)]
pub fn add_edge<const AVX: bool>(
    mu: f64,
    th: &Thread,
    g: &Geometry,
    j: usize,
    band: &mut SymBanded,
) {
    const M: usize = DofMap::EDGE_STENCIL;
    let d = th.dofs();
    let t = g.tan[j];
    let il = g.inv_len[j];
    #[cfg(target_arch = "x86_64")]
    if AVX {
        let c = 3.0 * mu * th.vol[j];
        // SAFETY: `AVX` is set only by the AVX build of the viscous pass, which runs
        // where the CPU has AVX.
        unsafe { super::viscous_avx::add_edge_block(t, il, c, band.block_rows_mut(d.u(j, 0))) };
        return;
    }
    let mut a = [0.0; M];
    for k in 0..3 {
        a[DofMap::local_u(0, k)] = -t.0[k] * il;
        a[DofMap::local_u(1, k)] = t.0[k] * il;
    }
    let c = 3.0 * mu * th.vol[j];
    let reg: &mut [f64; (DofMap::BANDWIDTH + 1) * M] = band.block_rows_mut(d.u(j, 0));
    const SPIN: usize = DofMap::local_w(0);
    for r in (0..M).filter(|&r| r != SPIN) {
        let ca = c * a[r];
        for s in (0..=r).filter(|&s| s != SPIN) {
            reg[block_slot(r, s)] += ca * a[s];
        }
    }
}
