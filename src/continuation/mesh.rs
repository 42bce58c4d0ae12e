//! The collocation mesh: equidistribution of the local error and uniform refinement.
//!
//! The collocation polynomial `u` of degree `m` satisfies the ODE exactly at the
//! collocation points; elsewhere its defect `u' - F(u)` is `O(h^m)` (stage order `m`;
//! the mesh values are of order `2m`). On each interval the defect is sampled at
//! `tau = 0, 1/2, 1` (scaled by the typical size of each component), giving
//! `C_j = D_j / h_j^m`; the new mesh has density `C_j^(1/m)`, so that every
//! interval carries the same defect. The density is floored at a tenth of its mean
//! and graded so that neighbouring intervals differ by at most a factor 1.5.

use super::collocation::{Scales, System};
use super::discrete::{Discrete, equidistribute, subdivide};
use super::equations::NY;

/// The scaled defect of interval `j`.
fn interval_defect(sys: &System, d: &Discrete, sc: &Scales, j: usize) -> f64 {
    let mut worst: f64 = 0.0;
    for tau in [0.0, 0.5, 1.0] {
        let u = d.eval_in(sys.tab, j, tau);
        let du = d.derivative_in(sys.tab, j, tau);
        let f = sys.rhs(&u, d.omega, d.length);
        for k in 0..NY {
            worst = worst.max(((du[k] - f[k]) / sc.state[k]).abs());
        }
    }
    worst
}

/// The density of mesh points wanted on each interval of `d`.
pub fn density(sys: &System, d: &Discrete, sc: &Scales) -> Vec<f64> {
    let n = d.intervals();
    let m = sys.tab.stages() as f64;
    let mut rho: Vec<f64> = (0..n)
        .map(|j| {
            let h = d.mesh[j + 1] - d.mesh[j];
            interval_defect(sys, d, sc, j).powf(1.0 / m) / h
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
    for j in (0..n.saturating_sub(1)).rev() {
        rho[j] = rho[j].max(rho[j + 1] / 1.5);
    }
    rho
}

/// `d` on a new mesh of `n` intervals equidistributing [`density`].
pub fn adapt(sys: &System, d: &Discrete, sc: &Scales, n: usize) -> Discrete {
    let rho = density(sys, d, sc);
    let mesh = equidistribute(&d.mesh, &rho, n);
    d.remeshed(sys.tab, mesh)
}

/// `d` with every interval split into `k` equal parts.
pub fn refine_uniformly(d: &Discrete, tab: &super::tableau::Tableau, k: usize) -> Discrete {
    d.remeshed(tab, subdivide(&d.mesh, k))
}
