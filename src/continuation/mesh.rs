//! The collocation mesh: equidistribution of the local error and uniform refinement.
//!
//! On an interval of length `h` the error of the degree-`m` collocation polynomial
//! is `O(h^(m+1) |y^(m+1)|)` (stage order `m`; the mesh values are of order `2m`).
//! `y^(m)` is constant on each interval; `y^(m+1)` is estimated from its jumps
//! between neighbouring intervals. The mesh density is chosen proportional to
//! `|y^(m+1)|^(1/(m+1))` (scaled by the typical size of each component), floored at
//! a tenth of its mean and graded so that neighbouring intervals differ by at most
//! a factor 1.5: the local errors are then roughly equal.

use super::collocation::Scales;
use super::discrete::{Discrete, equidistribute, subdivide};
use super::equations::NY;
use super::tableau::Tableau;

/// The density of mesh points wanted on each interval of `d`.
pub fn density(d: &Discrete, tab: &Tableau, sc: &Scales) -> Vec<f64> {
    let n = d.intervals();
    let m = tab.stages();
    let top: Vec<[f64; NY]> = (0..n).map(|j| d.top_derivative(tab, j)).collect();
    let mid: Vec<f64> = d.mesh.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
    let mut rho: Vec<f64> = (0..n)
        .map(|j| {
            let (a, b) = if n == 1 {
                return 1.0;
            } else if j == 0 {
                (0, 1)
            } else if j == n - 1 {
                (n - 2, n - 1)
            } else {
                (j - 1, j + 1)
            };
            let e = (0..NY)
                .map(|k| ((top[b][k] - top[a][k]) / (mid[b] - mid[a]) / sc.state[k]).abs())
                .fold(0.0, f64::max);
            e.powf(1.0 / (m as f64 + 1.0))
        })
        .collect();
    let mean: f64 = rho
        .iter()
        .zip(d.mesh.windows(2))
        .map(|(r, w)| r * (w[1] - w[0]))
        .sum();
    let floor = 0.1 * mean.max(1e-300);
    for r in rho.iter_mut() {
        if !r.is_finite() {
            *r = floor;
        }
        *r = r.max(floor);
    }
    // Grading: h_{j+1} / h_j within [1/1.5, 1.5] once equidistributed.
    for j in 1..n {
        rho[j] = rho[j].max(rho[j - 1] / 1.5);
    }
    for j in (0..n - 1).rev() {
        rho[j] = rho[j].max(rho[j + 1] / 1.5);
    }
    rho
}

/// `d` on a new mesh of `n` intervals equidistributing [`density`].
pub fn adapt(d: &Discrete, tab: &Tableau, sc: &Scales, n: usize) -> Discrete {
    let rho = density(d, tab, sc);
    let mesh = equidistribute(&d.mesh, &rho, n);
    d.remeshed(tab, mesh)
}

/// `d` with every interval split into `k` equal parts.
pub fn refine_uniformly(d: &Discrete, tab: &Tableau, k: usize) -> Discrete {
    d.remeshed(tab, subdivide(&d.mesh, k))
}
