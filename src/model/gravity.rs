//! Gravity on lumped vertex masses: `f_i = m_i g`, `m_i = rho (V^{i-1} + V^i) / 2`,
//! potential `E_g = - sum_i m_i g . r_i`.

use crate::math::Vec3;
use crate::thread::Thread;

/// Lumped masses into `out`.
pub fn masses(rho: f64, th: &Thread, out: &mut Vec<f64>) {
    let n = th.n_vertices();
    out.clear();
    out.resize(n, 0.0);
    for (j, v) in th.vol.iter().enumerate() {
        out[j] += 0.5 * rho * v;
        out[j + 1] += 0.5 * rho * v;
    }
}

/// Add the weights to the generalised force vector.
pub fn add_force(rho: f64, g: Vec3, th: &Thread, f: &mut [f64]) {
    let d = th.dofs();
    for (j, v) in th.vol.iter().enumerate() {
        let w = g * (0.5 * rho * v);
        for k in 0..3 {
            f[d.u(j, k)] += w.0[k];
            f[d.u(j + 1, k)] += w.0[k];
        }
    }
}

/// Gravitational potential energy.
pub fn energy(rho: f64, g: Vec3, th: &Thread) -> f64 {
    th.vol
        .iter()
        .enumerate()
        .map(|(j, v)| -0.5 * rho * v * g.dot(th.pos[j] + th.pos[j + 1]))
        .sum()
}
