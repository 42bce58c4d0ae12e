//! Strain rates, all linear in the generalised velocity `q`
//! (docs/model.md, Strain rates; seed eq. (6), (7)).
//!
//! - stretching rate of edge j: `s_j = t^j . (u_{j+1} - u_j) / l^j`
//! - angular velocity of edge j: `omega^j = t^j x (u_{j+1} - u_j) / l^j + w^j t^j`
//! - at interior vertex i, `dw_i = omega^i - omega^{i-1}`;
//!   bending rate `b_i = (1 - tau_i tau_i^T) dw_i / lbar_i`,
//!   twisting rate `theta_i = tau_i . dw_i / lbar_i`.

use crate::math::Vec3;
use crate::thread::{DofMap, Geometry};

#[inline]
fn u_of(d: &DofMap, q: &[f64], i: usize) -> Vec3 {
    Vec3([q[d.u(i, 0)], q[d.u(i, 1)], q[d.u(i, 2)]])
}

/// Stretching rate `s_j`.
pub fn stretch_rate(d: &DofMap, g: &Geometry, q: &[f64], j: usize) -> f64 {
    g.tan[j].dot(u_of(d, q, j + 1) - u_of(d, q, j)) / g.len[j]
}

/// Angular velocity `omega^j` of edge j.
pub fn angular_velocity(d: &DofMap, g: &Geometry, q: &[f64], j: usize) -> Vec3 {
    let du = u_of(d, q, j + 1) - u_of(d, q, j);
    g.tan[j].cross(du) * (1.0 / g.len[j]) + g.tan[j] * q[d.w(j)]
}

/// Bending rate vector `b_i` and twisting rate `theta_i` at interior vertex i.
pub fn bend_twist_rates(d: &DofMap, g: &Geometry, q: &[f64], i: usize) -> (Vec3, f64) {
    let dw = angular_velocity(d, g, q, i) - angular_velocity(d, g, q, i - 1);
    let tau = g.vtan[i];
    let lbar = g.vor[i];
    let tw = tau.dot(dw);
    ((dw - tau * tw) * (1.0 / lbar), tw / lbar)
}
