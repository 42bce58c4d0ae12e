//! Symmetric banded matrices and their Cholesky factorisation.
//!
//! Storage: for a matrix of order `n` and half-bandwidth `w`, row `i` keeps the
//! entries `A[i, i-w ..= i]` contiguously, so entry `A[i, j]` (with `i - w <= j <= i`)
//! lives at `data[i * (w + 1) + (j + w - i)]`. Entries left of column 0 are stored as
//! zeros. The factor `L` of `A = L L^T` has the same band and overwrites `A`:
//!
//! ```text
//! L[j,j] = sqrt(A[j,j] - sum_{k=j-w}^{j-1} L[j,k]^2)
//! L[i,j] = (A[i,j] - sum_{k=i-w}^{j-1} L[i,k] L[j,k]) / L[j,j],  j < i <= j + w
//! ```
//!
//! Cost `O(n w^2)` to factor and `O(n w)` to solve; nothing allocates after
//! construction.

/// The factorisation failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LinalgError {
    /// A pivot `L[row, row]^2` came out non-positive or non-finite: the matrix is not
    /// (numerically) positive definite.
    #[error("non-positive pivot {value:e} at row {row}")]
    NonPositivePivot {
        /// The row (unknown) of the pivot.
        row: usize,
        /// The pivot's value before the square root.
        value: f64,
    },
}

type Result<T> = std::result::Result<T, LinalgError>;

/// The half-bandwidth with compile-time kernels (factorisation, solve, block
/// additions): that of the thread's step matrix, asserted equal to
/// `thread::DofMap::BANDWIDTH` where the ordering is defined.
pub const FAST_BANDWIDTH: usize = 10;
/// The block sizes [`SymBanded::add_block`] adds with a compile-time kernel at
/// [`FAST_BANDWIDTH`]: the full band (`FAST_BANDWIDTH + 1`) and this one (the
/// stretching block of `thread::DofMap::EDGE_STENCIL` unknowns).
pub const FAST_EDGE_BLOCK: usize = 7;

/// A symmetric banded matrix (lower band stored), factorable in place.
#[derive(Clone, Debug)]
pub struct SymBanded {
    n: usize,
    w: usize,
    data: Vec<f64>,
    factored: bool,
}

impl SymBanded {
    /// Zero matrix of order `n` and half-bandwidth `w`.
    pub fn new(n: usize, w: usize) -> Self {
        SymBanded {
            n,
            w,
            data: vec![0.0; n * (w + 1)],
            factored: false,
        }
    }

    /// Order of the matrix.
    pub fn order(&self) -> usize {
        self.n
    }

    /// Half-bandwidth.
    pub fn bandwidth(&self) -> usize {
        self.w
    }

    /// Resize to order `n` (keeping the bandwidth) and zero every entry.
    pub fn reset(&mut self, n: usize) {
        self.n = n;
        self.data.clear();
        self.data.resize(n * (self.w + 1), 0.0);
        self.factored = false;
    }

    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        debug_assert!(j <= i && i - j <= self.w && i < self.n);
        i * (self.w + 1) + (j + self.w - i)
    }

    /// Make `self` a copy of `other` (same bandwidth), reusing the storage.
    pub fn copy_from(&mut self, other: &SymBanded) {
        assert_eq!(self.w, other.w, "copy between different bandwidths");
        self.n = other.n;
        self.data.clear();
        self.data.extend_from_slice(&other.data);
        self.factored = other.factored;
    }

    /// Entry `A[i, j]` (symmetric: either order); zero outside the band.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        if i - j > self.w {
            0.0
        } else {
            self.data[self.idx(i, j)]
        }
    }

    /// `A[i, j] += v` (and by symmetry `A[j, i]`). Panics (debug) outside the band.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        let k = self.idx(i, j);
        self.data[k] += v;
    }

    /// Add a dense symmetric block `blk` (row-major, `m x m`) at rows/columns
    /// `start .. start + m`. Only its lower triangle is read.
    pub fn add_block(&mut self, start: usize, m: usize, blk: &[f64]) {
        assert!(
            m <= self.w + 1 && start + m <= self.n,
            "block outside the band"
        );
        const S: usize = FAST_BANDWIDTH + 1;
        const E: usize = FAST_EDGE_BLOCK;
        if self.w == FAST_BANDWIDTH && m == S && blk.len() == S * S {
            return self.add_block_fixed::<S, { S * S }, { S * S }>(start, blk);
        }
        if self.w == FAST_BANDWIDTH && m == E && blk.len() == E * E {
            return self.add_block_fixed::<E, { S * E }, { E * E }>(start, blk);
        }
        let s = self.w + 1;
        for a in 0..m {
            // Row start + a, columns start ..= start + a, at offsets w - a ..= w.
            let base = (start + a) * s + self.w - a;
            let row = &mut self.data[base..base + a + 1];
            for (dst, src) in row.iter_mut().zip(&blk[a * m..a * m + a + 1]) {
                *dst += src;
            }
        }
    }

    /// [`add_block`](Self::add_block) for half-bandwidth [`FAST_BANDWIDTH`] and a
    /// compile-time block size `M` (`L = (FAST_BANDWIDTH + 1) M`, `B = M M`): fully
    /// unrolled, the same additions.
    fn add_block_fixed<const M: usize, const L: usize, const B: usize>(
        &mut self,
        start: usize,
        blk: &[f64],
    ) {
        const S: usize = FAST_BANDWIDTH + 1;
        let reg: &mut [f64; L] = (&mut self.data[start * S..start * S + L])
            .try_into()
            .unwrap();
        let blk: &[f64; B] = blk.try_into().unwrap();
        for a in 0..M {
            for b in 0..=a {
                reg[a * S + FAST_BANDWIDTH - a + b] += blk[a * M + b];
            }
        }
    }

    /// `y = A x` (before factorisation).
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        assert!(!self.factored, "mul_vec on a factored matrix");
        y.iter_mut().for_each(|v| *v = 0.0);
        for i in 0..self.n {
            let lo = i.saturating_sub(self.w);
            for j in lo..=i {
                let a = self.data[self.idx(i, j)];
                y[i] += a * x[j];
                if j != i {
                    y[j] += a * x[i];
                }
            }
        }
    }

    /// Replace row and column `p` by those of the identity, moving the known value
    /// `value` of unknown `p` to the right-hand side: `b -= A[:, p] value`, `b[p] = value`.
    pub fn prescribe(&mut self, p: usize, value: f64, b: &mut [f64]) {
        let lo = p.saturating_sub(self.w);
        let hi = (p + self.w).min(self.n - 1);
        for i in lo..=hi {
            if i == p {
                continue;
            }
            let k = if i > p {
                self.idx(i, p)
            } else {
                self.idx(p, i)
            };
            b[i] -= self.data[k] * value;
            self.data[k] = 0.0;
        }
        let k = self.idx(p, p);
        self.data[k] = 1.0;
        b[p] = value;
    }

    /// In-place Cholesky factorisation `A = L L^T`.
    ///
    /// Returns [`LinalgError::NonPositivePivot`] with the row index if the matrix is
    /// not (numerically) positive definite.
    pub fn factor(&mut self) -> Result<()> {
        // The step matrix has half-bandwidth FAST_BANDWIDTH: a kernel with
        // compile-time loop bounds is about twice as fast as the general one.
        if self.w == FAST_BANDWIDTH {
            return self.factor_fixed::<FAST_BANDWIDTH, { FAST_BANDWIDTH + 1 }>();
        }
        self.factor_general()
    }

    /// Cholesky with a compile-time bandwidth `W` (`S = W + 1`). Row `i` offset `o`
    /// holds column `i - W + o`; offsets left of column 0 hold zeros, so every dot
    /// product runs over the full band without bounds arithmetic:
    /// `L[i, j] = (A[i, j] - sum_{o < W - d} row_i[o] row_j[o + d]) / L[j, j]`, `d = i - j`.
    fn factor_fixed<const W: usize, const S: usize>(&mut self) -> Result<()> {
        self.factor_fixed_from::<W, S>(0)
    }

    /// [`factor_fixed`](Self::factor_fixed) from column `j0`: columns `0..j0` done.
    fn factor_fixed_from<const W: usize, const S: usize>(&mut self, j0: usize) -> Result<()> {
        debug_assert_eq!(S, W + 1);
        let n = self.n;
        for j in j0..n {
            let (head, tail) = self.data.split_at_mut((j + 1) * S);
            let row_j: &mut [f64; S] = (&mut head[j * S..]).try_into().unwrap();
            let mut dsum = row_j[W];
            for o in 0..W {
                dsum -= row_j[o] * row_j[o];
            }
            if !(dsum.is_finite() && dsum > 0.0) {
                return Err(LinalgError::NonPositivePivot {
                    row: j,
                    value: dsum,
                });
            }
            let djj = dsum.sqrt();
            row_j[W] = djj;
            let inv = 1.0 / djj;
            let row_j: &[f64; S] = row_j;
            for d in 1..=W {
                let i = j + d;
                if i >= n {
                    break;
                }
                let ri = (d - 1) * S;
                let row_i: &mut [f64; S] = (&mut tail[ri..ri + S]).try_into().unwrap();
                let mut v = row_i[W - d];
                for o in 0..W - d {
                    v -= row_i[o] * row_j[o + d];
                }
                row_i[W - d] = v * inv;
            }
        }
        self.factored = true;
        Ok(())
    }

    /// Complete a factorisation whose rows `0..r` already hold the factor `L` of a
    /// matrix agreeing with this one on those rows (`L` row `i` depends only on rows
    /// `0..=i` of `A`), rows `r..` holding entries of `A`. Computes the same values,
    /// in the same order of operations, as [`factor`](Self::factor) of the whole
    /// matrix (row by row instead of column by column).
    pub fn factor_from(&mut self, r: usize) -> Result<()> {
        assert_eq!(
            self.w, FAST_BANDWIDTH,
            "factor_from needs half-bandwidth FAST_BANDWIDTH"
        );
        self.factor_head::<FAST_BANDWIDTH, { FAST_BANDWIDTH + 1 }>(r);
        self.factor_fixed_from::<FAST_BANDWIDTH, { FAST_BANDWIDTH + 1 }>(r)
    }

    /// Entries `L[i, j]`, `j < r <= i`, of the rows that reach left of column `r`,
    /// row by row (the column-by-column kernel then resumes at column `r`).
    fn factor_head<const W: usize, const S: usize>(&mut self, r: usize) {
        let n = self.n;
        for i in r..(r + W).min(n) {
            let (head, tail) = self.data.split_at_mut(i * S);
            let row_i: &mut [f64; S] = (&mut tail[..S]).try_into().unwrap();
            for d in ((i + 1 - r)..=W.min(i)).rev() {
                let j = i - d;
                let row_j: &[f64; S] = (&head[j * S..j * S + S]).try_into().unwrap();
                let mut v = row_i[W - d];
                for o in 0..W - d {
                    v -= row_i[o] * row_j[o + d];
                }
                row_i[W - d] = v * (1.0 / row_j[W]);
            }
        }
    }

    /// Overwrite rows `r..` with those of `other` (same order and bandwidth), as not
    /// yet factored entries: see [`factor_from`](Self::factor_from).
    pub fn copy_rows_from(&mut self, other: &SymBanded, r: usize) {
        assert!(
            self.w == other.w && self.n == other.n,
            "copy between different shapes"
        );
        let s = self.w + 1;
        self.data[r * s..].copy_from_slice(&other.data[r * s..]);
    }

    /// The matrix part of [`prescribe`](Self::prescribe) restricted to rows `r..`:
    /// zero row and column `p` there, unit diagonal if `p >= r`.
    pub fn prescribe_rows(&mut self, p: usize, r: usize) {
        let lo = p.saturating_sub(self.w);
        let hi = (p + self.w).min(self.n - 1);
        for i in lo..=hi {
            if i == p || i.max(p) < r {
                continue;
            }
            let k = if i > p {
                self.idx(i, p)
            } else {
                self.idx(p, i)
            };
            self.data[k] = 0.0;
        }
        if p >= r {
            let k = self.idx(p, p);
            self.data[k] = 1.0;
        }
    }

    fn factor_general(&mut self) -> Result<()> {
        let w = self.w;
        let s = w + 1;
        for j in 0..self.n {
            let lo_j = j.saturating_sub(w);
            // Diagonal.
            let rj = j * s;
            let mut d = self.data[rj + w];
            for k in lo_j..j {
                let l = self.data[rj + (k + w - j)];
                d -= l * l;
            }
            if !(d.is_finite() && d > 0.0) {
                return Err(LinalgError::NonPositivePivot { row: j, value: d });
            }
            let djj = d.sqrt();
            self.data[rj + w] = djj;
            let inv = 1.0 / djj;
            // Column j below the diagonal.
            let hi = (j + w).min(self.n - 1);
            for i in (j + 1)..=hi {
                let ri = i * s;
                let lo = i.saturating_sub(w);
                let mut v = self.data[ri + (j + w - i)];
                // sum_{k=lo}^{j-1} L[i,k] L[j,k], both contiguous.
                let a = &self.data[ri + (lo + w - i)..ri + (j + w - i)];
                let b = &self.data[rj + (lo + w - j)..rj + w];
                v -= dot(a, b);
                self.data[ri + (j + w - i)] = v * inv;
            }
        }
        self.factored = true;
        Ok(())
    }

    /// Solve `A x = b` in place (`b` becomes `x`) after [`factor`](Self::factor).
    pub fn solve_in_place(&self, b: &mut [f64]) {
        assert!(self.factored, "solve before factor");
        assert_eq!(b.len(), self.n, "right-hand side of the wrong length");
        if self.w == FAST_BANDWIDTH {
            return self.solve_fixed::<FAST_BANDWIDTH, { FAST_BANDWIDTH + 1 }>(b);
        }
        self.solve_general(b)
    }

    /// Forward and backward substitution with a compile-time bandwidth; rows below
    /// `W` (whose band sticks out left of column 0) take the general path.
    fn solve_fixed<const W: usize, const S: usize>(&self, b: &mut [f64]) {
        let n = self.n;
        let head = W.min(n);
        for i in 0..head {
            let ri = i * S;
            let mut v = b[i];
            for k in 0..i {
                v -= self.data[ri + (k + W - i)] * b[k];
            }
            b[i] = v / self.data[ri + W];
        }
        for i in head..n {
            let row: &[f64; S] = (&self.data[i * S..i * S + S]).try_into().unwrap();
            let xs: &[f64; W] = (&b[i - W..i]).try_into().unwrap();
            let mut v = b[i];
            for o in 0..W {
                v -= row[o] * xs[o];
            }
            b[i] = v / row[W];
        }
        for i in (head..n).rev() {
            let row: &[f64; S] = (&self.data[i * S..i * S + S]).try_into().unwrap();
            let xi = b[i] / row[W];
            b[i] = xi;
            let xs: &mut [f64; W] = (&mut b[i - W..i]).try_into().unwrap();
            for o in 0..W {
                xs[o] -= row[o] * xi;
            }
        }
        for i in (0..head).rev() {
            let ri = i * S;
            let xi = b[i] / self.data[ri + W];
            b[i] = xi;
            for k in 0..i {
                b[k] -= self.data[ri + (k + W - i)] * xi;
            }
        }
    }

    fn solve_general(&self, b: &mut [f64]) {
        let w = self.w;
        let s = w + 1;
        // Forward: L y = b.
        for i in 0..self.n {
            let lo = i.saturating_sub(w);
            let ri = i * s;
            let row = &self.data[ri + (lo + w - i)..ri + w];
            let v = b[i] - dot(row, &b[lo..i]);
            b[i] = v / self.data[ri + w];
        }
        // Backward: L^T x = y.
        for i in (0..self.n).rev() {
            let ri = i * s;
            let xi = b[i] / self.data[ri + w];
            b[i] = xi;
            let lo = i.saturating_sub(w);
            for k in lo..i {
                b[k] -= self.data[ri + (k + w - i)] * xi;
            }
        }
    }
}

#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Random banded SPD matrix: random band plus a dominant diagonal.
    fn random_spd(n: usize, w: usize, seed: u64) -> SymBanded {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut a = SymBanded::new(n, w);
        for i in 0..n {
            for j in i.saturating_sub(w)..i {
                a.add(i, j, rng.random_range(-1.0..1.0));
            }
        }
        for i in 0..n {
            // Gershgorin: row sum of |off-diagonals| is below 2w.
            a.add(i, i, 2.0 * w as f64 + rng.random_range(0.1..1.0));
        }
        a
    }

    #[test]
    fn matches_dense_solver_for_many_sizes() {
        for (s, &n) in [10usize, 37, 200, 1000, 2000].iter().enumerate() {
            let w = 10;
            let a = random_spd(n, w, 7 + s as u64);
            let mut rng = ChaCha8Rng::seed_from_u64(99 + s as u64);
            let b: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
            let mut x = b.clone();
            let mut f = a.clone();
            f.factor().unwrap();
            f.solve_in_place(&mut x);
            // Residual of our solution.
            let mut ax = vec![0.0; n];
            a.mul_vec(&x, &mut ax);
            let res: f64 = ax
                .iter()
                .zip(&b)
                .map(|(p, q)| (p - q).powi(2))
                .sum::<f64>()
                .sqrt();
            let bn: f64 = b.iter().map(|v| v * v).sum::<f64>().sqrt();
            assert!(res / bn < 1e-10, "n={n}: residual {}", res / bn);
            // Against nalgebra's dense Cholesky.
            if n <= 1000 {
                let dense = nalgebra::DMatrix::from_fn(n, n, |i, j| a.get(i, j));
                let chol = dense.cholesky().expect("dense SPD");
                let xd = chol.solve(&nalgebra::DVector::from_vec(b.clone()));
                let err: f64 = xd
                    .iter()
                    .zip(&x)
                    .map(|(p, q)| (p - q).powi(2))
                    .sum::<f64>()
                    .sqrt();
                let xn: f64 = xd.iter().map(|v| v * v).sum::<f64>().sqrt();
                assert!(
                    err / xn < 1e-10,
                    "n={n}: differs from dense by {}",
                    err / xn
                );
            }
        }
    }

    #[test]
    fn partial_refactorisation_is_bit_identical() {
        let n = 300;
        let a = random_spd(n, 10, 3);
        let mut full = a.clone();
        full.factor().unwrap();
        let mut rows = a.clone();
        rows.factor_from(0).unwrap();
        assert_eq!(full.data, rows.data);
        // Change the lower rows (prescribe an unknown there), refactor only those.
        let (p, r) = (270, 270);
        let mut b = a.clone();
        let mut rhs = vec![0.0; n];
        b.prescribe(p, 0.0, &mut rhs);
        let mut fb = b.clone();
        fb.factor().unwrap();
        let mut part = full.clone();
        part.copy_rows_from(&a, r);
        part.prescribe_rows(p, r);
        part.factor_from(r).unwrap();
        assert_eq!(fb.data, part.data);
    }

    #[test]
    fn non_positive_pivot_is_a_typed_error() {
        let mut a = SymBanded::new(5, 2);
        for i in 0..5 {
            a.add(i, i, 1.0);
        }
        a.add(3, 3, -2.0);
        match a.factor() {
            Err(LinalgError::NonPositivePivot { row, .. }) => assert_eq!(row, 3),
            other => panic!("expected NonPositivePivot, got {other:?}"),
        }
    }

    #[test]
    fn prescribe_imposes_value_and_keeps_symmetry() {
        let a0 = random_spd(30, 4, 3);
        let mut a = a0.clone();
        let mut b = vec![1.0; 30];
        a.prescribe(12, 0.5, &mut b);
        a.factor().unwrap();
        a.solve_in_place(&mut b);
        assert!((b[12] - 0.5).abs() < 1e-14);
        // The other rows of the original system hold.
        let mut ax = vec![0.0; 30];
        a0.mul_vec(&b, &mut ax);
        for i in (0..30).filter(|&i| i != 12) {
            assert!((ax[i] - 1.0).abs() < 1e-10, "row {i}");
        }
    }
}
