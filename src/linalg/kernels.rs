//! The kernels of [`SymBanded`](super::SymBanded): a right-looking `L D L^T`
//! factorisation, optionally fused with the forward substitution, and the
//! substitutions; compile-time loops at half-bandwidth [`FAST_BANDWIDTH`] (the
//! thread's step matrix), plain loops at any other.
//!
//! Storage as in [`super::banded`]: row `i` offset `o` holds column `i - w + o`
//! (`s = w + 1` entries a row). The factorisation `A = U D^-1 U^T` (`U` lower
//! triangular with diagonal `D`, so that `L = U D^-1` is the unit factor of
//! `A = L D L^T`) keeps `U` below the diagonal and `1 / D` on it. Column `j` is
//! finished, then its outer product subtracted from the trailing triangle:
//!
//! ```text
//! D_j = A[j,j],   U[j+d,j] = A[j+d,j],   l_d = U[j+d,j] / D_j         (d = 1..w)
//! A[j+a, j+b] -= U[j+a,j] l_b                                           (1 <= b <= a <= w)
//! ```
//!
//! (`A` the entries as updated by the columns before `j`). The inner loops are
//! independent multiply-subtracts over contiguous entries (row `j + a` of the
//! trailing triangle), which vectorise; and the chain from one pivot to the next is
//! a division, a product and a multiply-subtract, without the square root of a
//! Cholesky factor. The substitutions `U D^-1 z = b`, then `D^-1 U^T x = D^-1 z`:
//!
//! ```text
//! z_j = b_j - sum_{k<j} U[j,k] (z_k / D_k),    x_i = (z_i - sum_{k>i} U[k,i] x_k) / D_i
//! ```
//!
//! the forward one column by column inside the factorisation (`b_{j+d} -= U[j+d,j]
//! (z_j / D_j)`, the same products in the same order as the row-by-row sums), the
//! backward one row by row over contiguous entries. Every division is a product by
//! the stored `1 / D`. No fused multiply-add is used, so the AVX build (chosen at
//! run time where the CPU has it) and the portable build compute identical values:
//! results are the same on any x86-64.

use super::banded::{FAST_BANDWIDTH, LinalgError};

const W: usize = FAST_BANDWIDTH;
const S: usize = W + 1;

use super::simd::has_avx;

/// Factor columns `j0..n` of `data` (order `n`, half-bandwidth `w`) in place,
/// right-looking; the trailing entries (rows and columns `>= j0`) must already hold
/// `A` minus the products of the columns before `j0` ([`pending_updates`]). With
/// `FWD` (and `j0 = 0`), also the forward substitution: `b` becomes `z`.
pub(super) fn factor<const FWD: bool>(
    data: &mut [f64],
    lt: &mut [f64],
    n: usize,
    w: usize,
    j0: usize,
    b: &mut [f64],
) -> Result<(), LinalgError> {
    assert!(data.len() >= n * (w + 1) && lt.len() >= n * w);
    assert!(!FWD || (b.len() >= n && j0 == 0));
    if w != W {
        return factor_general::<FWD>(data, lt, n, w, j0, b);
    }
    #[cfg(target_arch = "x86_64")]
    if has_avx() {
        // SAFETY: the CPU has AVX, checked just above.
        return unsafe { factor_avx::<FWD>(data, lt, n, j0, b) };
    }
    factor_body::<FWD, false>(data, lt, n, j0, b)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn factor_avx<const FWD: bool>(
    data: &mut [f64],
    lt: &mut [f64],
    n: usize,
    j0: usize,
    b: &mut [f64],
) -> Result<(), LinalgError> {
    factor_body::<FWD, true>(data, lt, n, j0, b)
}

/// Row `j + A` of the trailing triangle, `A[j+A, j+1 ..= j+A] -= U[j+A,j] l_{1..=A}`:
/// in the `W` rows after row `j` (`t`), column `j + 1` of row `j + A` is entry
/// `A W` and the row's diagonal entry `A W + A - 1`.
#[inline(always)]
fn trailing_row<const A: usize>(t: &mut [f64; W * S], u: &[f64; W], l: &[f64; W]) {
    let ua = u[A - 1];
    let row: &mut [f64; A] = (&mut t[A * W..A * W + A]).try_into().unwrap();
    let ls: &[f64; A] = l[..A].try_into().unwrap();
    for b in 0..A {
        row[b] -= ua * ls[b];
    }
}

/// The pivot `D_j` checked, its inverse.
#[inline(always)]
fn pivot(j: usize, d: f64) -> Result<f64, LinalgError> {
    // `d` finite and positive, as two comparisons (NaN fails both), not a
    // classification of its bits.
    if !(d > 0.0 && d < f64::INFINITY) {
        return Err(LinalgError::NonPositivePivot { row: j, value: d });
    }
    Ok(1.0 / d)
}

/// The window of the fused forward substitution: `win[e]` the partial sum of
/// `b[j + e]` at column `j`, kept in registers (storing the sums and loading them
/// back one entry further on at the next column would make every load wait for
/// the stores before it). With `AVX` (the AVX build only), in three vectors
/// shifted by one lane each column; otherwise in `s`.
#[derive(Clone, Copy)]
struct Window<const AVX: bool> {
    s: [f64; W],
    #[cfg(target_arch = "x86_64")]
    v: [std::arch::x86_64::__m256d; 3],
}

impl<const AVX: bool> Window<AVX> {
    #[inline(always)]
    fn new(s: [f64; W]) -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: a vector of zero bits is a valid `__m256d` (no AVX instruction
            // is needed to make it: the portable build uses this too).
            let mut w = Window {
                s,
                v: unsafe { std::mem::zeroed() },
            };
            w.load();
            w
        }
        #[cfg(not(target_arch = "x86_64"))]
        Window { s }
    }

    /// The vectors from `s` (AVX).
    #[inline(always)]
    fn load(&mut self) {
        #[cfg(target_arch = "x86_64")]
        if AVX {
            use std::arch::x86_64::*;
            let s = &self.s;
            // SAFETY: `AVX` is set only in the AVX build, which runs where the CPU
            // has AVX.
            unsafe {
                self.v = [
                    _mm256_setr_pd(s[0], s[1], s[2], s[3]),
                    _mm256_setr_pd(s[4], s[5], s[6], s[7]),
                    _mm256_setr_pd(s[8], s[9], 0.0, 0.0),
                ];
            }
        }
    }

    /// `s` from the vectors (AVX).
    #[inline(always)]
    fn store(&mut self) {
        #[cfg(target_arch = "x86_64")]
        if AVX {
            use std::arch::x86_64::*;
            let mut t = [0.0; 12];
            // SAFETY: as in `load`; three stores of four lanes into `t`.
            unsafe {
                for (k, v) in self.v.iter().enumerate() {
                    _mm256_storeu_pd(t.as_mut_ptr().add(4 * k), *v);
                }
            }
            self.s.copy_from_slice(&t[..W]);
        }
    }

    /// `win[0]`.
    #[inline(always)]
    fn first(&self) -> f64 {
        #[cfg(target_arch = "x86_64")]
        if AVX {
            // SAFETY: as in `load`.
            return unsafe { std::arch::x86_64::_mm256_cvtsd_f64(self.v[0]) };
        }
        self.s[0]
    }

    /// The next column's window: `win[e] = win[e + 1] - u[e] y` (`e < W - 1`),
    /// `win[W - 1] = next - u[W - 1] y`.
    #[inline(always)]
    fn advance(&mut self, u: &[f64; W], y: f64, next: f64) {
        #[cfg(target_arch = "x86_64")]
        if AVX {
            use std::arch::x86_64::*;
            // SAFETY: as in `load`.
            unsafe {
                let [a, b, c] = self.v;
                // Shifted by one lane: [w1..w4], [w5..w8], [w9, next, 0, 0].
                let sa = _mm256_shuffle_pd::<0b0101>(a, _mm256_permute2f128_pd::<0x21>(a, b));
                let sb = _mm256_shuffle_pd::<0b0101>(b, _mm256_permute2f128_pd::<0x21>(b, c));
                let sc = _mm256_zextpd128_pd256(_mm_unpackhi_pd(
                    _mm256_castpd256_pd128(c),
                    _mm_set1_pd(next),
                ));
                let yv = _mm256_set1_pd(y);
                let ua = _mm256_setr_pd(u[0], u[1], u[2], u[3]);
                let ub = _mm256_setr_pd(u[4], u[5], u[6], u[7]);
                let uc = _mm256_setr_pd(u[8], u[9], 0.0, 0.0);
                self.v = [
                    _mm256_sub_pd(sa, _mm256_mul_pd(ua, yv)),
                    _mm256_sub_pd(sb, _mm256_mul_pd(ub, yv)),
                    _mm256_sub_pd(sc, _mm256_mul_pd(uc, yv)),
                ];
            }
            return;
        }
        let s = &mut self.s;
        for e in 0..W - 1 {
            s[e] = s[e + 1] - u[e] * y;
        }
        s[W - 1] = next - u[W - 1] * y;
    }
}

#[inline(always)]
fn factor_body<const FWD: bool, const AVX: bool>(
    data: &mut [f64],
    lt: &mut [f64],
    n: usize,
    j0: usize,
    b: &mut [f64],
) -> Result<(), LinalgError> {
    assert!(data.len() >= n * S && lt.len() >= n * W && (!FWD || b.len() >= n));
    let mut start = [0.0; W];
    if FWD {
        let m = W.min(n);
        start[..m].copy_from_slice(&b[..m]);
    }
    let mut win = Window::<AVX>::new(start);
    for j in j0..n {
        let (head, tail) = data.split_at_mut((j + 1) * S);
        let inv = pivot(j, head[j * S + W])?;
        head[j * S + W] = inv;
        let y = if FWD {
            let w0 = win.first();
            b[j] = w0;
            w0 * inv
        } else {
            0.0
        };
        let ltj: &mut [f64; W] = (&mut lt[j * W..j * W + W]).try_into().unwrap();
        if j + W < n {
            let t: &mut [f64; W * S] = (&mut tail[..W * S]).try_into().unwrap();
            // Column j below the diagonal: entry d (row j + d) at d W - 1.
            let mut u = [0.0; W];
            for d in 1..=W {
                u[d - 1] = t[d * W - 1];
            }
            let l = u.map(|v| v * inv);
            trailing_row::<1>(t, &u, &l);
            trailing_row::<2>(t, &u, &l);
            trailing_row::<3>(t, &u, &l);
            trailing_row::<4>(t, &u, &l);
            trailing_row::<5>(t, &u, &l);
            trailing_row::<6>(t, &u, &l);
            trailing_row::<7>(t, &u, &l);
            trailing_row::<8>(t, &u, &l);
            trailing_row::<9>(t, &u, &l);
            trailing_row::<10>(t, &u, &l);
            *ltj = l;
            if FWD {
                // b[j + 1 + e] -= U[j+1+e, j] y, shifted by one.
                win.advance(&u, y, b[j + W]);
            }
        } else {
            // The last W columns: rows j + 1 .. n only.
            let m = n - 1 - j;
            let mut u = [0.0; W];
            for d in 1..=m {
                u[d - 1] = tail[d * W - 1];
            }
            let l = u.map(|v| v * inv);
            for a in 1..=m {
                let ua = u[a - 1];
                for (e, lb) in tail[a * W..a * W + a].iter_mut().zip(&l[..a]) {
                    *e -= ua * lb;
                }
            }
            *ltj = l;
            if FWD {
                win.store();
                let s = &mut win.s;
                for e in 0..m {
                    s[e] = s[e + 1] - u[e] * y;
                }
                win.load();
            }
        }
    }
    Ok(())
}

/// [`factor`] at any half-bandwidth `w`: the same operations in plain loops.
fn factor_general<const FWD: bool>(
    data: &mut [f64],
    lt: &mut [f64],
    n: usize,
    w: usize,
    j0: usize,
    b: &mut [f64],
) -> Result<(), LinalgError> {
    let s = w + 1;
    for j in j0..n {
        let inv = pivot(j, data[j * s + w])?;
        data[j * s + w] = inv;
        let m = w.min(n - 1 - j);
        // U[j+d, j] at row j + d, offset w - d.
        let at = |d: usize| (j + d) * s + w - d;
        for a in 1..=m {
            let ua = data[at(a)];
            for bb in 1..=a {
                let lb = data[at(bb)] * inv;
                data[at(a) + bb] -= ua * lb;
            }
        }
        for d in 1..=w {
            lt[j * w + d - 1] = if d <= m { data[at(d)] * inv } else { 0.0 };
        }
        if FWD {
            let y = b[j] * inv;
            for d in 1..=m {
                b[j + d] -= data[at(d)] * y;
            }
        }
    }
    Ok(())
}

/// Subtract from the entries of rows and columns `>= r` the products of the
/// columns `r - W .. r` of a factor whose rows `0..r`, and the entries of rows
/// `r..` left of column `r`, are final: what the right-looking [`factor`] from
/// column `r` expects, in the order the full factorisation would have subtracted
/// them (by increasing column); and the entries of those columns' unit factor
/// `lt` (see [`backward`]) in the new rows.
pub(super) fn pending_updates(data: &mut [f64], lt: &mut [f64], n: usize, r: usize) {
    for k in r.saturating_sub(W)..r {
        // Rows k + a, columns k + b, with r <= k + b <= k + a <= min(k + W, n - 1).
        let inv = data[k * S + W];
        let lo = r - k;
        let hi = W.min(n - 1 - k);
        for a in lo..=hi {
            let ua = data[(k + a) * S + W - a];
            // The unit factor of the new rows, as the full factorisation writes it.
            lt[k * W + a - 1] = ua * inv;
            for bb in lo..=a {
                let lb = data[(k + bb) * S + W - bb] * inv;
                data[(k + a) * S + W - a + bb] -= ua * lb;
            }
        }
        for a in hi + 1..=W {
            lt[k * W + a - 1] = 0.0;
        }
    }
}

/// Backward substitution in place, `b` holding `z` (the forward substitution's),
/// then `x`: `x_i = z_i / D_i - sum_{d=1}^{w} L[i+d,i] x_{i+d}`, for decreasing `i`,
/// from `lt`, the unit factor `L = U D^-1` by columns (`lt[i w + d - 1] =
/// L[i+d, i]`, zero past the last row), written by [`factor`]. The sum runs from
/// `d = w` down, `d = 1` (the row just solved) last: the chain from one unknown to
/// the next is one product and one subtraction. At [`FAST_BANDWIDTH`] the last
/// `W` unknowns are kept in registers.
pub(super) fn backward(data: &[f64], lt: &[f64], n: usize, w: usize, b: &mut [f64]) {
    assert!(data.len() >= n * (w + 1) && lt.len() >= n * w && b.len() >= n);
    if w != W {
        let s = w + 1;
        for i in (0..n).rev() {
            let mut sum = 0.0;
            for d in (2..=w).rev() {
                if i + d < n {
                    sum += lt[i * w + d - 1] * b[i + d];
                }
            }
            let x1 = if w >= 1 && i + 1 < n { b[i + 1] } else { 0.0 };
            let c0 = if w >= 1 { lt[i * w] } else { 0.0 };
            b[i] = (b[i] * data[i * s + w] - sum) - c0 * x1;
        }
        return;
    }
    #[cfg(target_arch = "x86_64")]
    if has_avx() {
        // SAFETY: the CPU has AVX, checked just above.
        return unsafe { backward_avx(data, lt, n, b) };
    }
    backward_body(data, lt, n, b)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn backward_avx(data: &[f64], lt: &[f64], n: usize, b: &mut [f64]) {
    backward_body(data, lt, n, b)
}

#[inline(always)]
fn backward_body(data: &[f64], lt: &[f64], n: usize, b: &mut [f64]) {
    // xw[d - 1] = x_{i+d}.
    let mut xw = [0.0; W];
    for i in (0..n).rev() {
        let c: &[f64; W] = (&lt[i * W..i * W + W]).try_into().unwrap();
        let mut sum = 0.0;
        for d in (1..W).rev() {
            sum += c[d] * xw[d];
        }
        let x = (b[i] * data[i * S + W] - sum) - c[0] * xw[0];
        b[i] = x;
        for d in (1..W).rev() {
            xw[d] = xw[d - 1];
        }
        xw[0] = x;
    }
}

/// Forward substitution in place, row by row (for a factor computed without its
/// right-hand side), `b` becoming `z`: `z_i = b_i - sum_k U[i,k] (z_k / D_k)`, the
/// products and their order those of the fused form.
pub(super) fn forward(data: &[f64], n: usize, w: usize, b: &mut [f64]) {
    assert!(data.len() >= n * (w + 1) && b.len() >= n);
    let s = w + 1;
    for i in 0..n {
        let mut v = b[i];
        for k in i.saturating_sub(w)..i {
            v -= data[i * s + (k + w - i)] * (b[k] * data[k * s + w]);
        }
        b[i] = v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The AVX build and the portable build of the kernels compute the same bits.
    #[test]
    fn vector_and_portable_kernels_agree_bit_for_bit() {
        let n = 203;
        let mut data = vec![0.0; n * S];
        let mut uniform = crate::math::test_uniform(11);
        let mut rnd = || 0.5 * uniform();
        for i in 0..n {
            for o in W.saturating_sub(i)..W {
                data[i * S + o] = rnd();
            }
            data[i * S + W] = 2.0 * W as f64 + rnd();
        }
        let b: Vec<f64> = (0..n).map(|_| rnd()).collect();
        let (mut d1, mut b1, mut l1) = (data.clone(), b.clone(), vec![0.0; n * W]);
        factor_body::<true, false>(&mut d1, &mut l1, n, 0, &mut b1).unwrap();
        backward_body(&d1, &l1, n, &mut b1);
        let (mut d2, mut b2, mut l2) = (data, b, vec![0.0; n * W]);
        factor::<true>(&mut d2, &mut l2, n, W, 0, &mut b2).unwrap();
        backward(&d2, &l2, n, W, &mut b2);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&d1), bits(&d2));
        assert_eq!(bits(&l1), bits(&l2));
        assert_eq!(bits(&b1), bits(&b2));
    }
}
