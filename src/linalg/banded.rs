//! Symmetric banded matrices and their `L D L^T` factorisation.
//!
//! Storage: for a matrix of order `n` and half-bandwidth `w`, row `i` keeps the
//! entries `A[i, i-w ..= i]` contiguously, so entry `A[i, j]` (with `i - w <= j <= i`)
//! lives at `data[i * (w + 1) + (j + w - i)]`. Entries left of column 0 are stored as
//! zeros. The factorisation `A = U D^-1 U^T` (`U` lower triangular with diagonal
//! `D`: `L = U D^-1` is the unit lower factor of `A = L D L^T`) has the same band and
//! overwrites `A`, `U` below the diagonal and `1 / D` on it:
//!
//! ```text
//! D_j    = A[j,j] - sum_{k=j-w}^{j-1} U[j,k] U[j,k] / D_k
//! U[i,j] = A[i,j] - sum_{k=i-w}^{j-1} U[i,k] U[j,k] / D_k,    j < i <= j + w
//! ```
//!
//! computed right-looking and vectorised ([`kernels`](super::kernels)). Cost
//! `O(n w^2)` to factor and `O(n w)` to solve; nothing allocates once the first
//! factorisation at the largest order is done.

/// The factorisation failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LinalgError {
    /// A pivot `D[row]` came out non-positive or non-finite: the matrix is not
    /// (numerically) positive definite.
    #[error("non-positive pivot {value:e} at row {row}")]
    NonPositivePivot {
        /// The row (unknown) of the pivot.
        row: usize,
        /// The pivot's value.
        value: f64,
    },
}

type Result<T> = std::result::Result<T, LinalgError>;

use super::kernels;

/// The half-bandwidth with compile-time kernels (factorisation, solve, block
/// additions): that of the thread's step matrix, asserted equal to
/// `thread::DofMap::BANDWIDTH` where the ordering is defined.
pub const FAST_BANDWIDTH: usize = 10;
/// The block sizes [`SymBanded::add_block`] adds with a compile-time kernel at
/// [`FAST_BANDWIDTH`]: the full band (`FAST_BANDWIDTH + 1`) and this one (the
/// stretching block of `thread::DofMap::EDGE_STENCIL` unknowns).
pub const FAST_EDGE_BLOCK: usize = 7;

/// Where entry `(a, b)`, `b <= a`, of a dense block added at rows `start ..` sits
/// in [`SymBanded::block_rows_mut`] at half-bandwidth [`FAST_BANDWIDTH`]: row
/// `start + a` begins `(FAST_BANDWIDTH + 1) a` entries in and holds column
/// `start + b` at offset `FAST_BANDWIDTH - a + b`, so `FAST_BANDWIDTH (a + 1) + b`.
#[inline(always)]
pub const fn block_slot(a: usize, b: usize) -> usize {
    FAST_BANDWIDTH * (a + 1) + b
}

/// A symmetric banded matrix (lower band stored), factorable in place.
#[derive(Clone, Debug)]
pub struct SymBanded {
    n: usize,
    w: usize,
    data: Vec<f64>,
    /// After factorisation, the unit factor `L = U D^-1` by columns, `w` entries
    /// each (`lt[j w + d - 1] = L[j + d, j]`), for the backward substitution.
    lt: Vec<f64>,
    factored: bool,
}

impl SymBanded {
    /// Zero matrix of order `n` and half-bandwidth `w`.
    pub fn new(n: usize, w: usize) -> Self {
        SymBanded {
            n,
            w,
            data: vec![0.0; n * (w + 1)],
            lt: Vec::new(),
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

    /// Resize to order `n` (keeping the bandwidth) *without* zeroing: the entries
    /// are left as they were (stale values of an earlier matrix, zeros where the
    /// storage grew) until [`zero_rows`](Self::zero_rows) clears them. For an
    /// assembler that clears each row just before it first adds into it, so that
    /// the band is written once instead of zeroed then written.
    pub fn resize_stale(&mut self, n: usize) {
        self.n = n;
        self.data.resize(n * (self.w + 1), 0.0);
        self.factored = false;
    }

    /// Zero every stored entry of the rows `rows` (their whole band, the entries
    /// left of column 0 included).
    #[inline]
    pub fn zero_rows(&mut self, rows: std::ops::Range<usize>) {
        let s = self.w + 1;
        self.data[rows.start * s..rows.end * s].fill(0.0);
    }

    /// The storage of the `M` rows `start .. start + M` at half-bandwidth
    /// [`FAST_BANDWIDTH`] (`L = (FAST_BANDWIDTH + 1) M` entries): entry
    /// `A[start + a, start + b]`, `b <= a < M`, is element
    /// `FAST_BANDWIDTH (a + 1) + b` ([`block_slot`]). The kernels that add a dense
    /// element block write there directly.
    #[inline]
    pub fn block_rows_mut<const L: usize>(&mut self, start: usize) -> &mut [f64; L] {
        assert!(
            self.w == FAST_BANDWIDTH && L.is_multiple_of(FAST_BANDWIDTH + 1),
            "block rows need half-bandwidth FAST_BANDWIDTH"
        );
        let s = start * (FAST_BANDWIDTH + 1);
        (&mut self.data[s..s + L]).try_into().unwrap()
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
        if other.factored {
            self.lt.clone_from(&other.lt);
        }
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
        let reg: &mut [f64; L] = self.block_rows_mut(start);
        let blk: &[f64; B] = blk.try_into().unwrap();
        for a in 0..M {
            for b in 0..=a {
                reg[block_slot(a, b)] += blk[a * M + b];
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

    /// In-place factorisation `A = L D L^T` (stored as `U = L D` and `1/D`,
    /// [`crate::linalg::kernels`]).
    ///
    /// Returns [`LinalgError::NonPositivePivot`] with the row index if the matrix is
    /// not (numerically) positive definite.
    ///
    /// Solving the 1D Poisson matrix `tridiag(-1, 2, -1)` of order 6 for the
    /// right-hand side that makes the solution all ones, then finding that the
    /// indefinite `tridiag(-1, 1, -1)` fails at its second row:
    ///
    /// ```
    /// use stitch::linalg::{LinalgError, SymBanded};
    ///
    /// let n = 6;
    /// let mut a = SymBanded::new(n, 1); // half-bandwidth 1: tridiagonal
    /// for i in 0..n {
    ///     a.add(i, i, 2.0);
    ///     if i > 0 {
    ///         a.add(i, i - 1, -1.0); // lower band only: A[i, i-1] = A[i-1, i]
    ///     }
    /// }
    /// let mut b = vec![0.0; n];
    /// a.mul_vec(&vec![1.0; n], &mut b); // b = A 1 = (1, 0, 0, 0, 0, 1)
    /// assert_eq!(b, [1.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    ///
    /// a.factor()?; // A = L D L^T in place
    /// a.solve_in_place(&mut b); // b becomes x
    /// for x in &b {
    ///     assert!((x - 1.0).abs() < 1e-14);
    /// }
    ///
    /// let mut indefinite = SymBanded::new(3, 1);
    /// for i in 0..3 {
    ///     indefinite.add(i, i, 1.0);
    ///     if i > 0 {
    ///         indefinite.add(i, i - 1, -1.0);
    ///     }
    /// }
    /// // Second pivot: 1 - (-1)^2 / 1 = 0.
    /// assert!(matches!(
    ///     indefinite.factor(),
    ///     Err(LinalgError::NonPositivePivot { row: 1, .. })
    /// ));
    /// # Ok::<(), LinalgError>(())
    /// ```
    pub fn factor(&mut self) -> Result<()> {
        self.factor_cols_from(0)
    }

    /// [`factor`](Self::factor) from column `j0`: columns `0..j0` done and their
    /// products already subtracted from the trailing entries.
    fn factor_cols_from(&mut self, j0: usize) -> Result<()> {
        self.lt.resize(self.n * self.w, 0.0);
        kernels::factor::<false>(&mut self.data, &mut self.lt, self.n, self.w, j0, &mut [])?;
        self.factored = true;
        Ok(())
    }

    /// Factor in place and solve `A x = b` (`b` becomes `x`): the same factor and
    /// the same `x`, bit for bit, as [`factor`](Self::factor) then
    /// [`solve_in_place`](Self::solve_in_place), with the forward substitution done
    /// column by column inside the factorisation (one pass over the band fewer).
    pub fn factor_solve(&mut self, b: &mut [f64]) -> Result<()> {
        assert_eq!(b.len(), self.n, "right-hand side of the wrong length");
        self.lt.resize(self.n * self.w, 0.0);
        kernels::factor::<true>(&mut self.data, &mut self.lt, self.n, self.w, 0, b)?;
        self.factored = true;
        kernels::backward(&self.data, &self.lt, self.n, self.w, b);
        Ok(())
    }

    /// Complete a factorisation whose rows `0..r` already hold the factor of a
    /// matrix agreeing with this one on those rows (`L` row `i` depends only on rows
    /// `0..=i` of `A`), rows `r..` holding entries of `A`. Computes the same values,
    /// in the same order of operations, as [`factor`](Self::factor) of the whole
    /// matrix (the entries of rows `r..` left of column `r` row by row, then the
    /// products of those columns on the rest, then column by column).
    pub fn factor_from(&mut self, r: usize) -> Result<()> {
        assert_eq!(
            self.w, FAST_BANDWIDTH,
            "factor_from needs half-bandwidth FAST_BANDWIDTH"
        );
        self.factor_head::<FAST_BANDWIDTH, { FAST_BANDWIDTH + 1 }>(r);
        self.lt.resize(self.n * self.w, 0.0);
        kernels::pending_updates(&mut self.data, &mut self.lt, self.n, r);
        self.factor_cols_from(r)
    }

    /// Entries `U[i, j]`, `j < r <= i`, of the rows that reach left of column `r`,
    /// row by row: `U[i,j] = A[i,j] - sum_k U[i,k] (U[j,k] / D_k)`, the products and
    /// their order those of the column-by-column kernel, which then resumes.
    fn factor_head<const W: usize, const S: usize>(&mut self, r: usize) {
        let n = self.n;
        for i in r..(r + W).min(n) {
            let (head, tail) = self.data.split_at_mut(i * S);
            let row_i: &mut [f64; S] = (&mut tail[..S]).try_into().unwrap();
            for d in ((i + 1 - r)..=W.min(i)).rev() {
                let j = i - d;
                let row_j: &[f64; S] = (&head[j * S..j * S + S]).try_into().unwrap();
                let mut v = row_i[W - d];
                for o in W.saturating_sub(i)..W - d {
                    // Column k = i - W + o: its 1 / D_k on the diagonal of row k.
                    let inv_k = head[(i - W + o) * S + W];
                    v -= row_i[o] * (row_j[o + d] * inv_k);
                }
                row_i[W - d] = v;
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

    /// Solve `A x = b` in place (`b` becomes `x`) after [`factor`](Self::factor).
    pub fn solve_in_place(&self, b: &mut [f64]) {
        assert!(self.factored, "solve before factor");
        assert_eq!(b.len(), self.n, "right-hand side of the wrong length");
        kernels::forward(&self.data, self.n, self.w, b);
        kernels::backward(&self.data, &self.lt, self.n, self.w, b);
    }
}

#[cfg(test)]
#[path = "banded_tests.rs"]
mod tests;
