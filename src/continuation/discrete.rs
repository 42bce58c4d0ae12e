//! The discrete unknowns of the collocation: the state at the mesh points and at the
//! collocation points of every interval, `Omega` and the length `l`; interpolation
//! by the collocation polynomials, and transfer onto another mesh.

use super::equations::{IW, IX, NY};
use super::tableau::Tableau;
use serde::{Deserialize, Serialize};

/// A discrete solution on a mesh of `[0, 1]` (`sigma = s / l`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Discrete {
    /// Number of collocation points per interval.
    pub stages: usize,
    /// Mesh points `0 = sigma_0 < .. < sigma_n = 1`.
    pub mesh: Vec<f64>,
    /// State at the mesh points (`n + 1`).
    pub nodes: Vec<[f64; NY]>,
    /// State at the collocation points, interval by interval (`n m`).
    pub stage_values: Vec<[f64; NY]>,
    /// Coiling frequency `Omega` (positive: counter-clockwise seen from above).
    pub omega: f64,
    /// Length `l` of the thread from the nozzle to the contact point.
    pub length: f64,
}

impl Discrete {
    /// Number of mesh intervals.
    pub fn intervals(&self) -> usize {
        self.mesh.len() - 1
    }

    /// Stage value `i` of interval `j`.
    pub fn stage(&self, j: usize, i: usize) -> &[f64; NY] {
        &self.stage_values[j * self.stages + i]
    }

    /// The interval containing `sigma` and the local coordinate `tau in [0, 1]`.
    pub fn locate(&self, sigma: f64) -> (usize, f64) {
        let n = self.intervals();
        let j = self
            .mesh
            .partition_point(|&m| m <= sigma)
            .saturating_sub(1)
            .min(n - 1);
        let h = self.mesh[j + 1] - self.mesh[j];
        (j, ((sigma - self.mesh[j]) / h).clamp(0.0, 1.0))
    }

    /// The collocation polynomial of interval `j` at `tau`: the polynomial of degree
    /// `m` through the mesh value at `tau = 0` and the stage values at `c_i` (at a
    /// solution of the collocation equations this is the collocation polynomial).
    pub fn eval_in(&self, tab: &Tableau, j: usize, tau: f64) -> [f64; NY] {
        let w = interpolation_weights(tab, tau);
        let mut out = [0.0; NY];
        for (k, o) in out.iter_mut().enumerate() {
            let mut v = w[0] * self.nodes[j][k];
            for i in 0..self.stages {
                v += w[i + 1] * self.stage(j, i)[k];
            }
            *o = v;
        }
        out
    }

    /// `d/dsigma` of the collocation polynomial of interval `j` at `tau`.
    pub fn derivative_in(&self, tab: &Tableau, j: usize, tau: f64) -> [f64; NY] {
        let w = interpolation_weight_derivatives(tab, tau);
        let h = self.mesh[j + 1] - self.mesh[j];
        let mut out = [0.0; NY];
        for (k, o) in out.iter_mut().enumerate() {
            let mut v = w[0] * self.nodes[j][k];
            for i in 0..self.stages {
                v += w[i + 1] * self.stage(j, i)[k];
            }
            *o = v / h;
        }
        out
    }

    /// The state at `sigma`.
    pub fn eval(&self, tab: &Tableau, sigma: f64) -> [f64; NY] {
        if sigma >= 1.0 {
            return *self.nodes.last().expect("non-empty mesh");
        }
        let (j, tau) = self.locate(sigma);
        self.eval_in(tab, j, tau)
    }

    /// The `m`-th derivative with respect to `sigma` (constant on each interval) of
    /// the collocation polynomial of interval `j`.
    pub fn top_derivative(&self, tab: &Tableau, j: usize) -> [f64; NY] {
        // Leading coefficient of the interpolant through tau = 0, c_1..c_m, times m!.
        let m = self.stages;
        let mut pts = Vec::with_capacity(m + 1);
        pts.push(0.0);
        pts.extend_from_slice(&tab.c);
        let h = self.mesh[j + 1] - self.mesh[j];
        let mut fact = 1.0;
        for k in 2..=m {
            fact *= k as f64;
        }
        let mut out = [0.0; NY];
        for (a, &ta) in pts.iter().enumerate() {
            let denom: f64 = pts
                .iter()
                .enumerate()
                .filter(|(b, _)| *b != a)
                .map(|(_, &tb)| ta - tb)
                .product();
            let val = if a == 0 {
                &self.nodes[j]
            } else {
                self.stage(j, a - 1)
            };
            for k in 0..NY {
                out[k] += val[k] / denom;
            }
        }
        for v in out.iter_mut() {
            *v *= fact / h.powi(m as i32);
        }
        out
    }

    /// Transfer onto the mesh `mesh` by evaluating the collocation polynomials.
    pub fn remeshed(&self, tab: &Tableau, mesh: Vec<f64>) -> Discrete {
        self.remeshed_to(tab, tab, mesh)
    }

    /// Transfer onto `mesh` and the scheme `to` (`tab` the scheme of `self`).
    pub fn remeshed_to(&self, tab: &Tableau, to: &Tableau, mesh: Vec<f64>) -> Discrete {
        let nodes: Vec<[f64; NY]> = mesh.iter().map(|&s| self.eval(tab, s)).collect();
        let mut stage_values = Vec::with_capacity((mesh.len() - 1) * to.stages());
        for w in mesh.windows(2) {
            for &c in &to.c {
                stage_values.push(self.eval(tab, w[0] + c * (w[1] - w[0])));
            }
        }
        Discrete {
            stages: to.stages(),
            mesh,
            nodes,
            stage_values,
            omega: self.omega,
            length: self.length,
        }
    }

    /// Every value finite.
    pub fn is_finite(&self) -> bool {
        self.omega.is_finite()
            && self.length.is_finite()
            && self
                .nodes
                .iter()
                .chain(&self.stage_values)
                .all(|y| y.iter().all(|v| v.is_finite()))
    }

    /// Arclength `s = sigma l`, position and speed at the mesh points.
    pub fn profile(&self) -> impl Iterator<Item = (f64, [f64; 3], f64)> + '_ {
        self.mesh
            .iter()
            .zip(&self.nodes)
            .map(|(s, y)| (s * self.length, [y[IX], y[IX + 1], y[IX + 2]], y[IW].exp()))
    }
}

/// Lagrange weights at `tau` of the points `0, c_1, .., c_m`.
pub fn interpolation_weights(tab: &Tableau, tau: f64) -> Vec<f64> {
    let mut pts = Vec::with_capacity(tab.stages() + 1);
    pts.push(0.0);
    pts.extend_from_slice(&tab.c);
    (0..pts.len())
        .map(|a| {
            pts.iter()
                .enumerate()
                .filter(|(b, _)| *b != a)
                .map(|(_, &tb)| (tau - tb) / (pts[a] - tb))
                .product()
        })
        .collect()
}

/// Derivatives in `tau` of the Lagrange weights of the points `0, c_1, .., c_m`.
pub fn interpolation_weight_derivatives(tab: &Tableau, tau: f64) -> Vec<f64> {
    let mut pts = Vec::with_capacity(tab.stages() + 1);
    pts.push(0.0);
    pts.extend_from_slice(&tab.c);
    let n = pts.len();
    (0..n)
        .map(|a| {
            let denom: f64 = (0..n)
                .filter(|&b| b != a)
                .map(|b| pts[a] - pts[b])
                .product();
            let mut s = 0.0;
            for k in (0..n).filter(|&k| k != a) {
                s += (0..n)
                    .filter(|&b| b != a && b != k)
                    .map(|b| tau - pts[b])
                    .product::<f64>();
            }
            s / denom
        })
        .collect()
}

/// Uniform subdivision: every interval of `mesh` split into `k` equal parts.
pub fn subdivide(mesh: &[f64], k: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity((mesh.len() - 1) * k + 1);
    for w in mesh.windows(2) {
        for i in 0..k {
            out.push(w[0] + (w[1] - w[0]) * i as f64 / k as f64);
        }
    }
    out.push(*mesh.last().expect("non-empty mesh"));
    out
}

/// A mesh of `n` intervals whose density is proportional to `density` (piecewise
/// constant on the intervals of `old`), by inverting its cumulative integral.
pub fn equidistribute(old: &[f64], density: &[f64], n: usize) -> Vec<f64> {
    let mut cum = vec![0.0];
    for (w, d) in old.windows(2).zip(density) {
        cum.push(cum.last().unwrap() + d * (w[1] - w[0]));
    }
    let total = *cum.last().unwrap();
    let mut out = Vec::with_capacity(n + 1);
    out.push(0.0);
    let mut j = 0;
    for k in 1..n {
        let target = total * k as f64 / n as f64;
        while cum[j + 1] < target {
            j += 1;
        }
        let frac = (target - cum[j]) / (cum[j + 1] - cum[j]);
        out.push(old[j] + frac * (old[j + 1] - old[j]));
    }
    out.push(1.0);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_reproduces_polynomials_of_degree_m() {
        let tab = Tableau::gauss(3);
        let mesh = vec![0.0, 0.4, 1.0];
        let f = |s: f64| 1.0 - 2.0 * s + 0.5 * s * s * s;
        let mut d = Discrete {
            stages: 3,
            mesh: mesh.clone(),
            nodes: mesh.iter().map(|&s| [f(s); NY]).collect(),
            stage_values: Vec::new(),
            omega: 1.0,
            length: 1.0,
        };
        for w in mesh.windows(2) {
            for &c in &tab.c {
                d.stage_values.push([f(w[0] + c * (w[1] - w[0])); NY]);
            }
        }
        for s in [0.0, 0.1, 0.4, 0.77, 1.0] {
            assert!((d.eval(&tab, s)[5] - f(s)).abs() < 1e-14);
        }
        // Derivatives of the interpolant, and the third derivative of 0.5 s^3 is 3.
        let fp = |s: f64| -2.0 + 1.5 * s * s;
        for (j, tau) in [(0, 0.3), (1, 0.0), (1, 0.9)] {
            let s = d.mesh[j] + tau * (d.mesh[j + 1] - d.mesh[j]);
            assert!((d.derivative_in(&tab, j, tau)[3] - fp(s)).abs() < 1e-12);
        }
        assert!((d.top_derivative(&tab, 1)[0] - 3.0).abs() < 1e-10);
        let fine = d.remeshed(&tab, subdivide(&mesh, 2));
        assert_eq!(fine.intervals(), 4);
        assert!((fine.eval(&tab, 0.63)[0] - f(0.63)).abs() < 1e-14);
    }

    #[test]
    fn equidistribution_follows_the_density() {
        let old = vec![0.0, 0.5, 1.0];
        let m = equidistribute(&old, &[1.0, 3.0], 4);
        // Cumulative: 0.5 on the first half, 2 in all; quarters at 0.5, 1, 1.5.
        assert!((m[1] - 0.5).abs() < 1e-14);
        assert!((m[2] - (0.5 + 0.5 / 3.0)).abs() < 1e-14);
        assert_eq!(m.len(), 5);
        assert_eq!(m[4], 1.0);
    }
}
