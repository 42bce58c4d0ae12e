//! Gauss–Legendre collocation on one mesh interval.
//!
//! With `m` collocation points `c_1 < .. < c_m` (the Gauss–Legendre nodes on
//! `[0, 1]`) and the Lagrange basis `L_l` on them, the collocation polynomial `u` of
//! degree `m` on `[sigma_j, sigma_j + h]` satisfies `u(sigma_j) = y_j` and
//! `u'(sigma_j + c_i h) = f(u(sigma_j + c_i h))`:
//!
//! ```text
//! u(sigma_j + tau h) = y_j + h sum_l beta_l(tau) f(Y_l),   beta_l(tau) = int_0^tau L_l
//! Y_i = y_j + h sum_l a_il f(Y_l),   a_il = beta_l(c_i)
//! y_{j+1} = y_j + h sum_l b_l f(Y_l),   b_l = beta_l(1)
//! ```
//!
//! i.e. the `m`-stage Gauss Runge–Kutta method: order `2m` at the mesh points
//! (superconvergence), stage order `m`, and exact conservation of quadratic
//! invariants (here the norm of the frame's quaternion).

/// The collocation scheme.
#[derive(Clone, Debug, PartialEq)]
pub struct Tableau {
    /// Collocation points on `[0, 1]`.
    pub c: Vec<f64>,
    /// `a[i][l] = beta_l(c_i)`.
    pub a: Vec<Vec<f64>>,
    /// `b[l] = beta_l(1)` (the Gauss weights).
    pub b: Vec<f64>,
    /// Monomial coefficients of `beta_l`: `beta_l(tau) = sum_k coef[l][k] tau^(k+1)`.
    coef: Vec<Vec<f64>>,
}

impl Tableau {
    /// The `m`-point Gauss–Legendre scheme, `1 <= m <= 5`.
    pub fn gauss(m: usize) -> Self {
        let s = |v: f64| v.sqrt();
        let nodes: Vec<f64> = match m {
            1 => vec![0.0],
            2 => vec![-1.0 / s(3.0), 1.0 / s(3.0)],
            3 => vec![-s(0.6), 0.0, s(0.6)],
            4 => {
                let a = s(3.0 / 7.0 - 2.0 / 7.0 * s(1.2));
                let b = s(3.0 / 7.0 + 2.0 / 7.0 * s(1.2));
                vec![-b, -a, a, b]
            }
            5 => {
                let a = s(5.0 - 2.0 * s(10.0 / 7.0)) / 3.0;
                let b = s(5.0 + 2.0 * s(10.0 / 7.0)) / 3.0;
                vec![-b, -a, 0.0, a, b]
            }
            _ => panic!("Gauss collocation is implemented for 1 to 5 points, not {m}"),
        };
        let c: Vec<f64> = nodes.iter().map(|x| 0.5 * (x + 1.0)).collect();
        // Lagrange basis in monomials: solve the Vandermonde system V^T coefficients.
        let mut coef = Vec::with_capacity(m);
        for l in 0..m {
            // L_l(t) = sum_k p_k t^k with L_l(c_i) = delta_il.
            let mut v = vec![vec![0.0; m + 1]; m];
            for (i, row) in v.iter_mut().enumerate() {
                for (k, e) in row.iter_mut().take(m).enumerate() {
                    *e = c[i].powi(k as i32);
                }
                row[m] = if i == l { 1.0 } else { 0.0 };
            }
            let p = solve_small(v);
            coef.push((0..m).map(|k| p[k] / (k as f64 + 1.0)).collect());
        }
        let mut t = Tableau {
            c: c.clone(),
            a: Vec::new(),
            b: Vec::new(),
            coef,
        };
        t.a = c.iter().map(|&ci| t.beta(ci)).collect();
        t.b = t.beta(1.0);
        t
    }

    /// Number of collocation points.
    pub fn stages(&self) -> usize {
        self.c.len()
    }

    /// `beta_l(tau)` for every `l`.
    pub fn beta(&self, tau: f64) -> Vec<f64> {
        self.coef
            .iter()
            .map(|p| {
                p.iter()
                    .enumerate()
                    .map(|(k, pk)| pk * tau.powi(k as i32 + 1))
                    .sum()
            })
            .collect()
    }

    /// `L_l(tau)` for every `l` (the derivative of `beta_l`).
    pub fn lagrange(&self, tau: f64) -> Vec<f64> {
        self.coef
            .iter()
            .map(|p| {
                p.iter()
                    .enumerate()
                    .map(|(k, pk)| pk * (k as f64 + 1.0) * tau.powi(k as i32))
                    .sum()
            })
            .collect()
    }
}

/// Gaussian elimination with partial pivoting on an augmented `m x (m+1)` system
/// (at most 5 unknowns: the Vandermonde systems of the tableau).
fn solve_small(mut a: Vec<Vec<f64>>) -> Vec<f64> {
    let m = a.len();
    for col in 0..m {
        let piv = (col..m)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap_or(col);
        a.swap(col, piv);
        for r in col + 1..m {
            let f = a[r][col] / a[col][col];
            for k in col..=m {
                a[r][k] -= f * a[col][k];
            }
        }
    }
    let mut x = vec![0.0; m];
    for r in (0..m).rev() {
        let s: f64 = (r + 1..m).map(|k| a[r][k] * x[k]).sum();
        x[r] = (a[r][m] - s) / a[r][r];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_weights_and_order_conditions() {
        for m in 1..=5 {
            let t = Tableau::gauss(m);
            // sum b_l c_l^(k-1) = 1/k for k <= 2m (quadrature order 2m).
            for k in 1..=2 * m {
                let s: f64 = (0..m).map(|l| t.b[l] * t.c[l].powi(k as i32 - 1)).sum();
                assert!((s - 1.0 / k as f64).abs() < 1e-13, "m = {m}, k = {k}: {s}");
            }
            // Stage order m: sum_l a_il c_l^(k-1) = c_i^k / k for k <= m.
            for i in 0..m {
                for k in 1..=m {
                    let s: f64 = (0..m).map(|l| t.a[i][l] * t.c[l].powi(k as i32 - 1)).sum();
                    assert!((s - t.c[i].powi(k as i32) / k as f64).abs() < 1e-13);
                }
            }
            // L_l(c_i) = delta_il.
            for i in 0..m {
                let l = t.lagrange(t.c[i]);
                for (j, v) in l.iter().enumerate() {
                    assert!((v - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12);
                }
            }
        }
    }

    #[test]
    fn three_points_match_the_known_tableau() {
        let t = Tableau::gauss(3);
        let r15 = 15f64.sqrt();
        assert!((t.c[0] - (0.5 - r15 / 10.0)).abs() < 1e-15);
        assert!((t.b[1] - 4.0 / 9.0).abs() < 1e-14);
        assert!((t.a[0][0] - 5.0 / 36.0).abs() < 1e-14);
        assert!((t.a[0][1] - (2.0 / 9.0 - r15 / 15.0)).abs() < 1e-14);
        assert!((t.a[2][1] - (2.0 / 9.0 + r15 / 15.0)).abs() < 1e-14);
    }
}
