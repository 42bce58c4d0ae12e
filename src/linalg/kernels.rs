//! The compile-time kernels of [`SymBanded`](super::SymBanded) at half-bandwidth
//! [`FAST_BANDWIDTH`] (the thread's step matrix): a right-looking Cholesky
//! factorisation, optionally fused with the forward substitution, and the backward
//! substitution.
//!
//! Storage as in [`super::banded`]: row `i` offset `o` holds column `i - W + o`
//! (`W = FAST_BANDWIDTH`, `S = W + 1` entries a row). The right-looking form
//! finishes column `j` and at once subtracts its outer product from the trailing
//! triangle:
//!
//! ```text
//! L[j,j] = sqrt(A[j,j]),   L[j+d,j] = A[j+d,j] / L[j,j]          (d = 1..W)
//! A[j+a, j+b] -= L[j+a,j] L[j+b,j]                                (1 <= b <= a <= W)
//! ```
//!
//! Each entry receives the same products, subtracted in the same order (increasing
//! column `k`), as the dot products of the left-looking form
//! `L[i,j] = (A[i,j] - sum_k L[i,k] L[j,k]) / L[j,j]`: the factor is the same to the
//! last bit, and so is the substitution `y_j = (b_j - sum_k L[j,k] y_k) / L[j,j]`
//! done column by column (`b_{j+d} -= L[j+d,j] y_j`). But the inner loops are now
//! independent multiply-subtracts over contiguous entries (row `j + a` of the
//! trailing triangle), which vectorise. No fused multiply-add is used, so the vector
//! and scalar builds compute identical values and every result is the same on any
//! x86-64 (the AVX build is chosen at run time where the CPU has it).

use super::banded::{FAST_BANDWIDTH, LinalgError};

const W: usize = FAST_BANDWIDTH;
const S: usize = W + 1;

/// Whether the CPU has AVX (checked once, then cached by the standard library).
#[inline]
fn has_avx() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Factor columns `j0..n` of `data` (order `n`) in place, right-looking; the
/// trailing entries (rows and columns `>= j0`) must already hold `A` minus the
/// products of the columns before `j0` ([`pending_updates`]). With `FWD`, also the
/// forward substitution `L y = b` over rows `j0..` (rows `< j0` of `b` already
/// hold `y` and their products are already subtracted from the rest).
pub(super) fn factor<const FWD: bool>(
    data: &mut [f64],
    n: usize,
    j0: usize,
    b: &mut [f64],
) -> Result<(), LinalgError> {
    #[cfg(target_arch = "x86_64")]
    if has_avx() {
        // SAFETY: the CPU has AVX, checked just above.
        return unsafe { factor_avx::<FWD>(data, n, j0, b) };
    }
    factor_body::<FWD>(data, n, j0, b)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn factor_avx<const FWD: bool>(
    data: &mut [f64],
    n: usize,
    j0: usize,
    b: &mut [f64],
) -> Result<(), LinalgError> {
    factor_body::<FWD>(data, n, j0, b)
}

/// Row `j + A` of the trailing triangle, `A[j+A, j+1 ..= j+A] -= L[j+A,j] L[j+1 ..= j+A, j]`:
/// in the `W` rows after row `j` (`t`), column `j + 1` of row `j + A` is entry
/// `A W` and the row's diagonal entry `A W + A - 1`.
#[inline(always)]
fn trailing_row<const A: usize>(t: &mut [f64; W * S], col: &[f64; W]) {
    let ca = col[A - 1];
    let row: &mut [f64; A] = (&mut t[A * W..A * W + A]).try_into().unwrap();
    let cs: &[f64; A] = col[..A].try_into().unwrap();
    for b in 0..A {
        row[b] -= ca * cs[b];
    }
}

/// `b[1 ..= W] -= col y` (the forward substitution's column update).
#[inline(always)]
fn forward_update(b: &mut [f64; W], col: &[f64; W], y: f64) {
    for d in 0..W {
        b[d] -= col[d] * y;
    }
}

#[inline(always)]
fn factor_body<const FWD: bool>(
    data: &mut [f64],
    n: usize,
    j0: usize,
    b: &mut [f64],
) -> Result<(), LinalgError> {
    assert!(data.len() >= n * S && (!FWD || b.len() >= n));
    for j in j0..n {
        let (head, tail) = data.split_at_mut((j + 1) * S);
        let dsum = head[j * S + W];
        if !(dsum.is_finite() && dsum > 0.0) {
            return Err(LinalgError::NonPositivePivot {
                row: j,
                value: dsum,
            });
        }
        let djj = dsum.sqrt();
        head[j * S + W] = djj;
        let inv = 1.0 / djj;
        let y = if FWD {
            b[j] /= djj;
            b[j]
        } else {
            0.0
        };
        if j + W < n {
            let t: &mut [f64; W * S] = (&mut tail[..W * S]).try_into().unwrap();
            // Column j below the diagonal: entry d (row j + d) at d W - 1.
            let mut col = [0.0; W];
            for d in 1..=W {
                col[d - 1] = t[d * W - 1] * inv;
                t[d * W - 1] = col[d - 1];
            }
            trailing_row::<1>(t, &col);
            trailing_row::<2>(t, &col);
            trailing_row::<3>(t, &col);
            trailing_row::<4>(t, &col);
            trailing_row::<5>(t, &col);
            trailing_row::<6>(t, &col);
            trailing_row::<7>(t, &col);
            trailing_row::<8>(t, &col);
            trailing_row::<9>(t, &col);
            trailing_row::<10>(t, &col);
            if FWD {
                let bs: &mut [f64; W] = (&mut b[j + 1..j + 1 + W]).try_into().unwrap();
                forward_update(bs, &col, y);
            }
        } else {
            // The last W columns: rows j + 1 .. n only.
            let m = n - 1 - j;
            let mut col = [0.0; W];
            for d in 1..=m {
                col[d - 1] = tail[d * W - 1] * inv;
                tail[d * W - 1] = col[d - 1];
            }
            for a in 1..=m {
                let ca = col[a - 1];
                for (e, c) in tail[a * W..a * W + a].iter_mut().zip(&col[..a]) {
                    *e -= ca * c;
                }
            }
            if FWD {
                for (e, c) in b[j + 1..n].iter_mut().zip(&col[..m]) {
                    *e -= c * y;
                }
            }
        }
    }
    Ok(())
}

/// Subtract from the entries of rows and columns `>= r` the products of the
/// columns `r - W .. r` of a factor whose rows `0..r`, and the entries of rows
/// `r..` left of column `r`, are final: what the right-looking [`factor`] from
/// column `r` expects, in the order the full factorisation would have subtracted
/// them (by increasing column).
pub(super) fn pending_updates(data: &mut [f64], n: usize, r: usize) {
    for k in r.saturating_sub(W)..r {
        // Rows k + a, columns k + b, with r <= k + b <= k + a <= min(k + W, n - 1).
        let lo = r - k;
        let hi = W.min(n - 1 - k);
        for a in lo..=hi {
            let la = data[(k + a) * S + W - a];
            for bb in lo..=a {
                let lb = data[(k + bb) * S + W - bb];
                data[(k + a) * S + W - a + bb] -= la * lb;
            }
        }
    }
}

/// Backward substitution `L^T x = y` in place (`b` holds `y`, then `x`), the factor
/// of order `n` in `data`: `x_i = y_i / L[i,i]`, then `y_k -= L[i,k] x_i` over the
/// band of row `i` (contiguous).
pub(super) fn backward(data: &[f64], n: usize, b: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if has_avx() {
        // SAFETY: the CPU has AVX, checked just above.
        return unsafe { backward_avx(data, n, b) };
    }
    backward_body(data, n, b)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn backward_avx(data: &[f64], n: usize, b: &mut [f64]) {
    backward_body(data, n, b)
}

#[inline(always)]
fn backward_body(data: &[f64], n: usize, b: &mut [f64]) {
    assert!(data.len() >= n * S && b.len() >= n);
    let head = W.min(n);
    for i in (head..n).rev() {
        let row: &[f64; S] = (&data[i * S..i * S + S]).try_into().unwrap();
        let xi = b[i] / row[W];
        b[i] = xi;
        let xs: &mut [f64; W] = (&mut b[i - W..i]).try_into().unwrap();
        for o in 0..W {
            xs[o] -= row[o] * xi;
        }
    }
    for i in (0..head).rev() {
        let ri = i * S;
        let xi = b[i] / data[ri + W];
        b[i] = xi;
        for k in 0..i {
            b[k] -= data[ri + (k + W - i)] * xi;
        }
    }
}

/// Forward substitution `L y = b` in place, row by row (for a factor computed
/// without its right-hand side): `y_i = (b_i - sum_k L[i,k] y_k) / L[i,i]`.
pub(super) fn forward(data: &[f64], n: usize, b: &mut [f64]) {
    assert!(data.len() >= n * S && b.len() >= n);
    let head = W.min(n);
    for i in 0..head {
        let ri = i * S;
        let mut v = b[i];
        for k in 0..i {
            v -= data[ri + (k + W - i)] * b[k];
        }
        b[i] = v / data[ri + W];
    }
    for i in head..n {
        let row: &[f64; S] = (&data[i * S..i * S + S]).try_into().unwrap();
        let xs: &[f64; W] = (&b[i - W..i]).try_into().unwrap();
        let mut v = b[i];
        for o in 0..W {
            v -= row[o] * xs[o];
        }
        b[i] = v / row[W];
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
        let mut seed = 11u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for i in 0..n {
            for o in W.saturating_sub(i)..W {
                data[i * S + o] = rnd();
            }
            data[i * S + W] = 2.0 * W as f64 + rnd();
        }
        let b: Vec<f64> = (0..n).map(|_| rnd()).collect();
        let (mut d1, mut b1) = (data.clone(), b.clone());
        factor_body::<true>(&mut d1, n, 0, &mut b1).unwrap();
        backward_body(&d1, n, &mut b1);
        let (mut d2, mut b2) = (data, b);
        factor::<true>(&mut d2, n, 0, &mut b2).unwrap();
        backward(&d2, n, &mut b2);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&d1), bits(&d2));
        assert_eq!(bits(&b1), bits(&b2));
    }
}
