//! The steady equations of a coiling thread in the frame rotating with the coil
//! (docs/model.md, Steady coiling).
//!
//! Dimensionless with `rho = mu = g = 1`. In the frame rotating at `Omega` about the
//! nozzle axis `e_z`, the centre-line is a fixed curve `x(s)`, `s` the arclength from
//! the nozzle (`s = 0`) to the contact point (`s = l`), along which the fluid flows at
//! the axial speed `U(s)`, with `U A = Q`. A cross-section at `s` has, in the
//! rotating frame, the angular velocity `omega_r = U d3 x d3' + W d3` (the rotation of
//! the tangent as it is carried along the fixed curve, plus a spin `W` about it);
//! in the laboratory `omega = Omega e_z + omega_r`. The state is written in a
//! twist-free (Bishop) frame `(d1, d2, d3)` of the fixed curve, `d3 = x'`,
//! `d_i' = k x d_i` with `k = (k1, k2, 0)` in frame components, so that the frame
//! does not wind up where the fluid is slow. The 17 components are
//!
//! ```text
//! y = (x [3], q [4], P [3], w, N [3], M [3])
//! ```
//!
//! with `q` the unit quaternion of the frame (`d_i = R(q) e_i`), `P` the frame
//! components of `omega_r` (`P1 = U k1`, `P2 = U k2`, `P3 = W`), `w = ln U`, and `N`,
//! `M` the internal force and moment (laboratory components of the rotating frame)
//! exerted by the downstream part on the upstream part. With `A = Q / U`,
//! `I = A^2 / (4 pi)`, `kappa = d3' = k x d3`:
//!
//! ```text
//! x' = d3
//! q' = q (0, k) / 2,  k = (P1 / U, P2 / U, 0)
//! rate = omega' (frame components):  rate_1 = P1' + P2 P3 / U,  rate_2 = P2' - P1 P3 / U,
//!        rate_3 = P3';   M.d_i = 3 I rate_i (i = 1, 2),  M.d3 = 2 c_t I rate_3
//! U' = (N.d3 - pi gamma a) / (3 A),  a = sqrt(A / pi)
//! N' = A [U U' d3 + U^2 kappa + 2 Omega U e_z x d3 + Omega^2 e_z x (e_z x x)] + A e_z
//! M' = -d3 x N
//! ```
//!
//! The third line is the constitutive law of the DVT (docs/model.md, Strain rates):
//! the bending and twisting rates are the derivative along the thread of the angular
//! velocity of the cross-sections, `d omega / ds = d omega_r / ds` (the rotation
//! `Omega e_z` is uniform and drops out), written in the rotating frame
//! (`omega_r' = sum_i P_i' d_i + k x omega_r`), with the moduli `3 mu I` and
//! `2 mu I c_t` (`c_t` the twist factor, 1 physical). [`BendingRate::Material`] uses
//! instead `U` times the rate of the material Darboux vector `omega_r / U`, i.e.
//! `rate - (U' / U) P`: it is kept to measure how much that choice matters. The
//! fourth line is the axial part of `N`: Trouton's viscous tension `3 mu A U'` plus
//! the capillary tension `pi gamma a` (docs/model.md, Surface tension). The fifth is
//! the momentum balance per unit length (`rho A` times the acceleration of a
//! material point of the steady flow in the rotating frame: convective, Coriolis
//! and centrifugal parts; weight `-A e_z`), the sixth the moment balance without
//! rotary inertia (as in the DVT).
//!
//! On `sigma = s / l in [0, 1]` every derivative above is multiplied by `l`.

use num_dual::DualNum;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Number of state components.
pub const NY: usize = 17;
/// Index of the position `x`.
pub const IX: usize = 0;
/// Index of the quaternion `q = (q_w, q_x, q_y, q_z)`.
pub const IQ: usize = 3;
/// Index of `P` (frame components of the angular velocity in the rotating frame).
pub const IP: usize = 7;
/// Index of `w = ln U`.
pub const IW: usize = 10;
/// Index of the internal force `N`.
pub const IN: usize = 11;
/// Index of the internal moment `M`.
pub const IM: usize = 14;
/// Boundary conditions at the nozzle.
pub const NBC_LEFT: usize = 11;
/// Boundary conditions at the contact point (with the phase condition).
pub const NBC_RIGHT: usize = 8;
/// Unknown scalars besides the fields: `Omega` and `l`.
pub const NSCALAR: usize = 2;

/// Which rate of the curvature the bending and twisting moments resist.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BendingRate {
    /// `M = B omega'`: the derivative along the thread of the angular velocity of
    /// the cross-sections, as in the DVT (docs/model.md, Strain rates).
    #[default]
    Dvt,
    /// `M = B U (omega_r / U)'`: `U` times the rate of the material Darboux vector
    /// (differs by `B (U' / U) omega_r`).
    Material,
}

/// Moment conditions at the contact point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactCondition {
    /// The cross-section at the contact point does not rotate in the laboratory,
    /// `Omega e_z + U k = 0`: the laid fluid is at rest (captured DVT vertices freeze,
    /// edges on the belt keep zero spin) and the angular velocity is continuous.
    #[default]
    Clamped,
    /// No moment at the contact point, `M = 0` (a thread hinged on the plate).
    MomentFree,
}

/// The constitutive switches of the model (the material constants are fixed by
/// `rho = mu = g = 1`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Law {
    /// Twisting modulus as a fraction of the physical `2 mu I` (1 = physical).
    pub twist_factor: f64,
    /// Which curvature rate the moments resist.
    pub bending_rate: BendingRate,
    /// Factor on the inertia terms (1 = physical; 0 for the viscous limit).
    pub inertia: f64,
    /// Factor on gravity (1 = physical; 0 for the viscous limit).
    pub gravity: f64,
    /// Moment conditions at the contact point.
    pub contact: ContactCondition,
}

impl Default for Law {
    fn default() -> Self {
        Law {
            twist_factor: 1.0,
            bending_rate: BendingRate::Dvt,
            inertia: 1.0,
            gravity: 1.0,
            contact: ContactCondition::Clamped,
        }
    }
}

/// Rotation matrix of the (not necessarily unit) quaternion `q`: columns are the
/// frame vectors `d1, d2, d3` in laboratory components, `r[i][j] = d_j . e_i`.
pub fn rotation<T: DualNum<Primitive = f64> + Copy>(q: [T; 4]) -> [[T; 3]; 3] {
    let [w, x, y, z] = q;
    let n = (w * w + x * x + y * y + z * z).recip();
    let two = T::from(2.0);
    [
        [
            (w * w + x * x - y * y - z * z) * n,
            two * (x * y - w * z) * n,
            two * (x * z + w * y) * n,
        ],
        [
            two * (x * y + w * z) * n,
            (w * w - x * x + y * y - z * z) * n,
            two * (y * z - w * x) * n,
        ],
        [
            two * (x * z - w * y) * n,
            two * (y * z + w * x) * n,
            (w * w - x * x - y * y + z * z) * n,
        ],
    ]
}

#[inline]
fn cross<T: DualNum<Primitive = f64> + Copy>(a: [T; 3], b: [T; 3]) -> [T; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline]
fn column<T: Copy>(r: &[[T; 3]; 3], j: usize) -> [T; 3] {
    [r[0][j], r[1][j], r[2][j]]
}

/// Frame components `R^T v` of the laboratory vector `v`.
#[inline]
pub fn to_frame<T: DualNum<Primitive = f64> + Copy>(r: &[[T; 3]; 3], v: [T; 3]) -> [T; 3] {
    let mut out = [T::zero(); 3];
    for (j, o) in out.iter_mut().enumerate() {
        *o = r[0][j] * v[0] + r[1][j] * v[1] + r[2][j] * v[2];
    }
    out
}

/// Laboratory components `R v` of the frame vector `v`.
#[inline]
pub fn to_lab<T: DualNum<Primitive = f64> + Copy>(r: &[[T; 3]; 3], v: [T; 3]) -> [T; 3] {
    let mut out = [T::zero(); 3];
    for (i, o) in out.iter_mut().enumerate() {
        *o = r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2];
    }
    out
}

/// `dy / d sigma` (all the derivatives of the module documentation times `length`),
/// with the flow rate `q` and the surface tension `gamma` as arguments so that their
/// derivatives can be taken like those of the state.
pub fn rhs<T: DualNum<Primitive = f64> + Copy>(
    law: &Law,
    y: &[T; NY],
    omega: T,
    length: T,
    flow_rate: T,
    gamma: T,
) -> [T; NY] {
    let x = [y[IX], y[IX + 1], y[IX + 2]];
    let q = [y[IQ], y[IQ + 1], y[IQ + 2], y[IQ + 3]];
    let p = [y[IP], y[IP + 1], y[IP + 2]];
    let n = [y[IN], y[IN + 1], y[IN + 2]];
    let m = [y[IM], y[IM + 1], y[IM + 2]];
    let u = y[IW].exp();
    let area = flow_rate / u;
    let inertia_i = area * area * (0.25 / PI);
    let r = rotation(q);
    let d3 = column(&r, 2);
    let k = [p[0] / u, p[1] / u, T::zero()];
    let half = T::from(0.5);
    let dq = [
        -(q[1] * k[0] + q[2] * k[1]) * half,
        (q[0] * k[0] - q[3] * k[1]) * half,
        (q[0] * k[1] + q[3] * k[0]) * half,
        (q[1] * k[1] - q[2] * k[0]) * half,
    ];
    let kappa = cross(to_lab(&r, k), d3);
    let tension = n[0] * d3[0] + n[1] * d3[1] + n[2] * d3[2];
    let capillary = gamma * (area * PI).sqrt();
    let du = (tension - capillary) / (area * 3.0);
    let mb = to_frame(&r, m);
    let bend = inertia_i * 3.0;
    let twist = inertia_i * (2.0 * law.twist_factor);
    let mut rate = [mb[0] / bend, mb[1] / bend, mb[2] / twist];
    if law.bending_rate == BendingRate::Material {
        for i in 0..3 {
            rate[i] += p[i] * du / u;
        }
    }
    let spin = p[2] / u;
    let dp = [rate[0] - p[1] * spin, rate[1] + p[0] * spin, rate[2]];
    let ez_d3 = [-d3[1], d3[0], T::zero()];
    let mut dn = [T::zero(); 3];
    for i in 0..3 {
        let centrifugal = if i < 2 {
            -x[i] * omega * omega
        } else {
            T::zero()
        };
        let acc = u * du * d3[i] + u * u * kappa[i] + omega * u * ez_d3[i] * 2.0 + centrifugal;
        dn[i] = area * acc * law.inertia;
    }
    dn[2] += area * law.gravity;
    let dm = cross(n, d3);
    let mut out = [T::zero(); NY];
    for i in 0..3 {
        out[IX + i] = d3[i] * length;
        out[IP + i] = dp[i] * length;
        out[IN + i] = dn[i] * length;
        out[IM + i] = dm[i] * length;
    }
    for i in 0..4 {
        out[IQ + i] = dq[i] * length;
    }
    out[IW] = du / u * length;
    out
}

/// The quaternion of the frame at the nozzle: `d1 = e_x`, `d2 = -e_y`, `d3 = -e_z`
/// (the thread leaves the nozzle downwards; `d1` fixes the frame's free rotation
/// about the tangent).
pub const Q_NOZZLE: [f64; 4] = [0.0, 1.0, 0.0, 0.0];

/// Nozzle conditions (11): position `(0, 0, H)`, frame [`Q_NOZZLE`], `U = U0`, and
/// no rotation of the cross-section in the laboratory, `P + Omega R^T e_z = 0`.
pub fn bc_left<T: DualNum<Primitive = f64> + Copy>(
    y: &[T; NY],
    omega: T,
    height: T,
    u0: T,
) -> [T; NBC_LEFT] {
    let mut g = [T::zero(); NBC_LEFT];
    g[0] = y[IX];
    g[1] = y[IX + 1];
    g[2] = y[IX + 2] - height;
    for i in 0..4 {
        g[3 + i] = y[IQ + i] - Q_NOZZLE[i];
    }
    g[7] = y[IW] - u0.ln();
    let r = rotation([y[IQ], y[IQ + 1], y[IQ + 2], y[IQ + 3]]);
    let ez = to_frame(&r, [T::zero(), T::zero(), T::one()]);
    for i in 0..3 {
        g[8 + i] = y[IP + i] + omega * ez[i];
    }
    g
}

/// Contact conditions (8): on the plate `z = 0`; the fluid at rest in the
/// laboratory, `U d3 + Omega e_z x x = 0` (so the tangent is horizontal, along the
/// circle, and `U = Omega R`); the moment conditions of `contact`; and the phase
/// condition `y = 0` (the contact point on the `x` axis), which removes the rotation
/// of the whole solution about `e_z`.
pub fn bc_right<T: DualNum<Primitive = f64> + Copy>(
    contact: ContactCondition,
    y: &[T; NY],
    omega: T,
) -> [T; NBC_RIGHT] {
    let mut g = [T::zero(); NBC_RIGHT];
    let r = rotation([y[IQ], y[IQ + 1], y[IQ + 2], y[IQ + 3]]);
    let d3 = column(&r, 2);
    let u = y[IW].exp();
    g[0] = y[IX + 2];
    g[1] = u * d3[0] - omega * y[IX + 1];
    g[2] = u * d3[1] + omega * y[IX];
    g[3] = u * d3[2];
    match contact {
        ContactCondition::Clamped => {
            let ez = to_frame(&r, [T::zero(), T::zero(), T::one()]);
            for i in 0..3 {
                g[4 + i] = y[IP + i] + omega * ez[i];
            }
        }
        ContactCondition::MomentFree => {
            g[4..7].copy_from_slice(&y[IM..IM + 3]);
        }
    }
    g[7] = y[IX + 1];
    g
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::DualSVec64;

    fn sample_state() -> [f64; NY] {
        let mut y = [0.0; NY];
        y[IX] = 0.03;
        y[IX + 1] = -0.01;
        y[IX + 2] = 0.2;
        let q = [0.3, 0.8, -0.2, 0.4];
        let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        for i in 0..4 {
            y[IQ + i] = q[i] / n;
        }
        y[IP] = 0.4;
        y[IP + 1] = -0.7;
        y[IP + 2] = 0.2;
        y[IW] = (0.03f64).ln();
        y[IN] = 1e-4;
        y[IN + 1] = -2e-4;
        y[IN + 2] = 3e-4;
        y[IM] = 2e-8;
        y[IM + 1] = 1e-8;
        y[IM + 2] = -3e-8;
        y
    }

    #[test]
    fn rotation_is_orthonormal_and_matches_the_quaternion_derivative() {
        let y = sample_state();
        let q = [y[IQ], y[IQ + 1], y[IQ + 2], y[IQ + 3]];
        let r = rotation(q);
        for i in 0..3 {
            for j in 0..3 {
                let d: f64 = (0..3).map(|k| r[k][i] * r[k][j]).sum();
                let e = if i == j { 1.0 } else { 0.0 };
                assert!((d - e).abs() < 1e-14);
            }
        }
        // d_i' = k x d_i with k = R (P1 / U, P2 / U, 0): compare with the derivative
        // of R(q(s)).
        let law = Law::default();
        let f = rhs(&law, &y, 0.9, 1.0, 2.3e-5, 0.0);
        let eps = 1e-6;
        let qp: [f64; 4] = std::array::from_fn(|i| q[i] + eps * f[IQ + i]);
        let qm: [f64; 4] = std::array::from_fn(|i| q[i] - eps * f[IQ + i]);
        let (rp, rm) = (rotation(qp), rotation(qm));
        let u = y[IW].exp();
        let k = to_lab(&r, [y[IP] / u, y[IP + 1] / u, 0.0]);
        for j in 0..3 {
            let dj = column(&r, j);
            let want = cross(k, dj);
            for i in 0..3 {
                let got = (rp[i][j] - rm[i][j]) / (2.0 * eps);
                assert!(
                    (got - want[i]).abs() < 1e-6 * (1.0 + want[i].abs()),
                    "{got} {want:?}"
                );
            }
        }
    }

    #[test]
    fn dual_jacobian_matches_finite_differences() {
        let y = sample_state();
        let law = Law {
            bending_rate: BendingRate::Material,
            ..Law::default()
        };
        let (om, len, qf, ga) = (0.9, 1.1, 2.3e-5, 1.2e-3);
        type D = DualSVec64<21>;
        let yd: [D; NY] = std::array::from_fn(|i| D::from_re(y[i]).derivative(i));
        let f = rhs(
            &law,
            &yd,
            D::from_re(om).derivative(17),
            D::from_re(len).derivative(18),
            D::from_re(qf).derivative(19),
            D::from_re(ga).derivative(20),
        );
        let base = rhs(&law, &y, om, len, qf, ga);
        let mut args = [0.0; 21];
        args[..NY].copy_from_slice(&y);
        args[17] = om;
        args[18] = len;
        args[19] = qf;
        args[20] = ga;
        let eval = |a: &[f64; 21]| {
            let yy: [f64; NY] = std::array::from_fn(|i| a[i]);
            rhs(&law, &yy, a[17], a[18], a[19], a[20])
        };
        for j in 0..21 {
            let h = 1e-6 * args[j].abs().max(1e-9);
            let mut ap = args;
            let mut am = args;
            ap[j] += h;
            am[j] -= h;
            let (fp, fm) = (eval(&ap), eval(&am));
            for i in 0..NY {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                let ad = f[i].eps.unwrap_generic(nalgebra::Const::<21>, nalgebra::U1)[j];
                let scale = fd.abs().max(ad.abs()).max(1e-8 * base[i].abs().max(1e-30));
                assert!(
                    (fd - ad).abs() <= 1e-5 * scale + 1e-12,
                    "d f[{i}] / d arg[{j}]: dual {ad}, fd {fd}"
                );
            }
        }
    }

    #[test]
    fn a_rigidly_rotating_straight_thread_at_rest_has_no_strain_rate() {
        // A vertical thread of uniform speed with no rotation in the laboratory:
        // P = -Omega R^T e_z is uniform, so the moment and the stretching vanish.
        let mut y = [0.0; NY];
        y[IX + 2] = 0.5;
        y[IQ..IQ + 4].copy_from_slice(&Q_NOZZLE);
        let om = 0.7;
        let r = rotation(Q_NOZZLE);
        let ez = to_frame(&r, [0.0, 0.0, 1.0]);
        for i in 0..3 {
            y[IP + i] = -om * ez[i];
        }
        y[IW] = (0.02f64).ln();
        let f = rhs(&Law::default(), &y, om, 1.0, 1e-5, 0.0);
        for i in 0..3 {
            assert_eq!(f[IP + i], 0.0);
        }
        assert_eq!(f[IW], 0.0);
        let g = bc_left(&y, om, 0.5, 0.02);
        assert!(g.iter().all(|v| v.abs() < 1e-15), "{g:?}");
    }
}
