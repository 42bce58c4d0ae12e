//! AVX builds of the viscous element blocks ([`bend_twist::add_vertex_block`] and
//! [`stretch::add_edge`]), used by the AVX build of [`Model::write_viscous`]
//! (docs/model.md, Strain rates).
//!
//! The portable kernels add one entry at a time; these add the rows of the stencil
//! as vectors of four columns, `u_{i-1}, w^{i-1}` / `u_i, w^i` / `u_{i+1}` (the
//! stencil's 11 unknowns are 4 + 4 + 3). Every lane computes the same operations as
//! the portable kernel computes for its entry, in the same order, without fused
//! multiply-adds: the same bits. Where the portable kernel adds no `cb (J^T J)_ab`
//! term (or skips a spin entry), a lane adds a product by zero: a signed zero,
//! which leaves the band entry unchanged (band entries start at `+0` and a sum
//! rounded to nearest never becomes `-0` from `+0`). Each row is stored over
//! exactly its lower-triangle entries (4, 2 and 1 lanes), so no lane touches an
//! entry outside the block.
//!
//! [`bend_twist::add_vertex_block`]: super::bend_twist::add_vertex_block
//! [`stretch::add_edge`]: super::stretch::add_edge
//! [`Model::write_viscous`]: super::Model::write_viscous

use crate::linalg::banded::block_slot;
use crate::math::Vec3;
use std::arch::x86_64::*;

/// `reg[at .. at + L] += v[0 .. L]`, `L` in 1..=4.
#[inline]
#[target_feature(enable = "avx")]
fn add_lanes<const L: usize, const N: usize>(reg: &mut [f64; N], at: usize, v: __m256d) {
    assert!(at + L <= N && (1..=4).contains(&L));
    // SAFETY: `at + L <= N` entries of `reg`, checked above; unaligned loads and
    // stores of exactly those entries.
    unsafe {
        let p = reg.as_mut_ptr().add(at);
        match L {
            4 => _mm256_storeu_pd(p, _mm256_add_pd(_mm256_loadu_pd(p), v)),
            _ => {
                let lo = _mm256_castpd256_pd128(v);
                if L == 1 {
                    _mm_store_sd(p, _mm_add_sd(_mm_load_sd(p), lo));
                } else {
                    _mm_storeu_pd(p, _mm_add_pd(_mm_loadu_pd(p), lo));
                }
                if L == 3 {
                    let hi = _mm256_extractf128_pd::<1>(v);
                    _mm_store_sd(p.add(2), _mm_add_sd(_mm_load_sd(p.add(2)), hi));
                }
            }
        }
    }
}

/// Lanes `0..3` of a vector from a [`Vec3`], lane 3 `w`.
#[inline]
#[target_feature(enable = "avx")]
fn v3(a: Vec3, w: f64) -> __m256d {
    _mm256_setr_pd(a.0[0], a.0[1], a.0[2], w)
}

/// The unit vector `e_r` (lanes).
#[inline]
#[target_feature(enable = "avx")]
fn unit(r: usize) -> __m256d {
    let e = |k: usize| if k == r { 1.0 } else { 0.0 };
    _mm256_setr_pd(e(0), e(1), e(2), e(3))
}

/// `-v`, a flip of the sign bits (the scalar `-x`).
#[inline]
#[target_feature(enable = "avx")]
fn neg(v: __m256d) -> __m256d {
    _mm256_xor_pd(v, _mm256_set1_pd(-0.0))
}

/// Lane 3 of `v` replaced by `w`.
#[inline]
#[target_feature(enable = "avx")]
fn with_lane3(v: __m256d, w: f64) -> __m256d {
    _mm256_blend_pd::<0b1000>(v, _mm256_set1_pd(w))
}

/// [`bend_twist::add_vertex_block`](super::bend_twist::add_vertex_block), the same
/// arguments and the same bits, by rows of vectors.
#[inline]
#[target_feature(enable = "avx")]
#[allow(clippy::too_many_arguments)]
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
    let (qa, qb, qab) = (ila * ila, ilb * ilb, ila * ilb);
    // r = J^T tau, as the portable kernel's `rv`, and `rk = (ctw - cb) r`.
    let ra = tau.cross(ta) * ila;
    let rb = tau.cross(tb) * ilb;
    let mut rs = [0.0; 11];
    for k in 0..3 {
        rs[k] = ra.0[k];
        rs[4 + k] = -ra.0[k] - rb.0[k];
        rs[8 + k] = rb.0[k];
    }
    rs[3] = -ta.dot(tau);
    rs[7] = tb.dot(tau);
    let rv = [
        _mm256_setr_pd(rs[0], rs[1], rs[2], rs[3]),
        _mm256_setr_pd(rs[4], rs[5], rs[6], rs[7]),
        _mm256_setr_pd(rs[8], rs[9], rs[10], 0.0),
    ];
    let xa = x * ila;
    let xb = x * ilb;
    let k = ctw - cb;
    let rk = |a: usize| _mm256_set1_pd(k * rs[a]);
    let cbv = _mm256_set1_pd(cb);
    let (tav, tbv) = (v3(ta, 0.0), v3(tb, 0.0));
    let (qav, qbv, qabv, cv) = (
        _mm256_set1_pd(qa),
        _mm256_set1_pd(qb),
        _mm256_set1_pd(qab),
        _mm256_set1_pd(c),
    );
    // Row `a`, columns `4 g ..`: `rk_a rv_g + cb G` over `L` lanes at block slot
    // `(a, 4 g)`.
    macro_rules! row {
        ($a:expr, $g:expr, $lanes:expr, $gv:expr) => {{
            let e = _mm256_add_pd(_mm256_mul_pd(rk($a), rv[$g]), _mm256_mul_pd(cbv, $gv));
            add_lanes::<{ $lanes }, 121>(reg, block_slot($a, 4 * $g), e);
        }};
    }
    macro_rules! rows_of_r {
        ($r:literal) => {{
            let e = unit($r);
            let (ta_r, tb_r) = (_mm256_set1_pd(ta.0[$r]), _mm256_set1_pd(tb.0[$r]));
            // Row r of aa, bb, ab (S_a^T S_b) and column r of ab, over s.
            let aa = _mm256_mul_pd(_mm256_sub_pd(e, _mm256_mul_pd(ta_r, tav)), qav);
            let bb = _mm256_mul_pd(_mm256_sub_pd(e, _mm256_mul_pd(tb_r, tbv)), qbv);
            let ce = _mm256_mul_pd(cv, e);
            let ab_row = _mm256_mul_pd(_mm256_sub_pd(ce, _mm256_mul_pd(tb_r, tav)), qabv);
            let ab_col = _mm256_mul_pd(_mm256_sub_pd(ce, _mm256_mul_pd(tbv, ta_r)), qabv);
            // Rows of u_{i-1}.
            row!($r, 0, $r + 1, aa);
            // Rows of u_i.
            row!(
                4 + $r,
                0,
                4,
                with_lane3(_mm256_sub_pd(neg(aa), ab_col), xb.0[$r])
            );
            let mid = _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(aa, ab_row), ab_col), bb);
            row!(4 + $r, 1, $r + 1, mid);
            // Rows of u_{i+1}.
            row!(8 + $r, 0, 4, with_lane3(ab_col, -xb.0[$r]));
            row!(8 + $r, 1, 4, _mm256_sub_pd(neg(ab_col), bb));
            row!(8 + $r, 2, $r + 1, bb);
        }};
    }
    rows_of_r!(0);
    rows_of_r!(1);
    rows_of_r!(2);
    // Row of w^{i-1}: `rk_3 rv_s`, and `+ cb` on the diagonal.
    row!(3, 0, 4, unit(3));
    // Row of w^i.
    row!(7, 0, 4, neg(v3(xa, c)));
    row!(7, 1, 4, v3(xa, 1.0));
}

/// [`stretch::add_edge`](super::stretch::add_edge)'s block `c a a^T` (`c = 3 mu
/// V^j`, `a` zero on the spin, `-t / l` on `u_j`, `t / l` on `u_{j+1}`), the same
/// bits, by rows of vectors, into the band rows `reg` of its stencil.
#[inline]
#[target_feature(enable = "avx")]
pub fn add_edge_block(t: Vec3, il: f64, c: f64, reg: &mut [f64; 77]) {
    let am = [-t.0[0] * il, -t.0[1] * il, -t.0[2] * il];
    let ap = [t.0[0] * il, t.0[1] * il, t.0[2] * il];
    let a0 = _mm256_setr_pd(am[0], am[1], am[2], 0.0);
    let a1 = _mm256_setr_pd(ap[0], ap[1], ap[2], 0.0);
    macro_rules! rows_of_r {
        ($r:literal) => {{
            let cm = _mm256_set1_pd(c * am[$r]);
            add_lanes::<{ $r + 1 }, 77>(reg, block_slot($r, 0), _mm256_mul_pd(cm, a0));
            let cp = _mm256_set1_pd(c * ap[$r]);
            add_lanes::<4, 77>(reg, block_slot(4 + $r, 0), _mm256_mul_pd(cp, a0));
            add_lanes::<{ $r + 1 }, 77>(reg, block_slot(4 + $r, 4), _mm256_mul_pd(cp, a1));
        }};
    }
    rows_of_r!(0);
    rows_of_r!(1);
    rows_of_r!(2);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::simd::has_avx;

    use crate::math::test_uniform as rng;

    /// The AVX vertex block adds the same bits as the portable one, into band rows
    /// holding earlier sums (positive and negative, and zeros).
    #[test]
    fn avx_vertex_block_equals_the_portable_one_bit_for_bit() {
        if !has_avx() {
            eprintln!("no AVX on this CPU: nothing to compare");
            return;
        }
        let mut rnd = rng(23);
        for case in 0..500 {
            let ta = Vec3::new(rnd(), rnd(), rnd()).normalized();
            let tb = if case % 7 == 0 {
                ta
            } else {
                Vec3::new(rnd(), rnd(), rnd()).normalized()
            };
            let tau = (ta + tb).normalized();
            let (la, lb) = (10f64.powf(rnd() - 2.0), 10f64.powf(rnd() - 2.0));
            let (cb, ctw) = (0.5 + rnd().abs(), if case % 3 == 0 { 0.0 } else { rnd() });
            let mut base = [0.0; 121];
            for v in base.iter_mut() {
                *v = if rnd() > 0.0 { rnd() } else { 0.0 };
            }
            let (mut x, mut y) = (base, base);
            let (ila, ilb) = (1.0 / la, 1.0 / lb);
            super::super::bend_twist::add_vertex_block(ta, tb, ila, ilb, tau, cb, ctw, &mut x);
            // SAFETY: the CPU has AVX, checked above.
            unsafe { add_vertex_block(ta, tb, ila, ilb, tau, cb, ctw, &mut y) };
            for s in 0..121 {
                assert_eq!(x[s].to_bits(), y[s].to_bits(), "case {case}, slot {s}");
            }
        }
    }

    /// The AVX edge block adds the same bits as the portable stretching kernel.
    #[test]
    fn avx_edge_block_equals_the_portable_one_bit_for_bit() {
        use crate::linalg::SymBanded;
        use crate::thread::{DofMap, Geometry, Thread};
        if !has_avx() {
            eprintln!("no AVX on this CPU: nothing to compare");
            return;
        }
        let mut rnd = rng(5);
        for case in 0..200 {
            let pos = (0..3)
                .map(|_| Vec3::new(rnd(), rnd(), rnd()) * 10f64.powf(rnd() - 1.0))
                .collect();
            let mut th = Thread::from_polyline(pos, 0.01);
            th.vol[0] *= 1.0 + rnd().abs();
            let g = Geometry::new(&th);
            let n = th.dofs().len();
            let mut band = SymBanded::new(n.max(DofMap::EDGE_STENCIL + 4), DofMap::BANDWIDTH);
            for i in 0..band.order() {
                for j in i.saturating_sub(DofMap::BANDWIDTH)..=i {
                    if rnd() > 0.0 {
                        band.add(i, j, rnd());
                    }
                }
            }
            let mut other = band.clone();
            super::super::stretch::add_edge::<false>(1.3, &th, &g, 0, &mut band);
            let (t, il, c) = (g.tan[0], g.inv_len[0], 3.0 * 1.3 * th.vol[0]);
            // SAFETY: the CPU has AVX, checked above.
            unsafe { add_edge_block(t, il, c, other.block_rows_mut(0)) };
            for i in 0..band.order() {
                for j in i.saturating_sub(DofMap::BANDWIDTH)..=i {
                    assert_eq!(
                        band.get(i, j).to_bits(),
                        other.get(i, j).to_bits(),
                        "case {case}: entry ({i}, {j})"
                    );
                }
            }
        }
    }
}
