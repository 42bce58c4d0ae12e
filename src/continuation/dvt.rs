//! Between the continuation and the DVT: a first guess read off a DVT steady coil
//! (the thread at one instant, seen in the frame rotating with it), and the
//! continuation's solution placed into the DVT as its initial state.
//!
//! The guess only starts Newton's method: the converged solution does not depend on
//! it (tests check this by starting from two different DVT runs).

use super::discrete::{Discrete, equidistribute};
use super::equations::{IM, IN, IP, IQ, IW, IX, NY, Q_NOZZLE};
use super::error::{ContinuationError, Result};
use super::problem::Setting;
use super::tableau::Tableau;
use crate::math::Vec3;
use crate::thread::Thread;
use std::f64::consts::PI;

/// Rotate `v` about `e_z` by `angle`.
pub fn rotate_z(v: Vec3, angle: f64) -> Vec3 {
    let (s, c) = angle.sin_cos();
    Vec3::new(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z())
}

/// Rodrigues: rotate `v` about the unit axis `k` by `angle`.
fn rotate_about(v: Vec3, k: Vec3, angle: f64) -> Vec3 {
    let (s, c) = angle.sin_cos();
    v * c + k.cross(v) * s + k * (k.dot(v) * (1.0 - c))
}

/// The minimal rotation taking the unit vector `a` to `b`, applied to `v`.
fn transport(v: Vec3, a: Vec3, b: Vec3) -> Vec3 {
    let axis = a.cross(b);
    let s = axis.norm();
    if s < 1e-15 {
        return v;
    }
    rotate_about(v, axis * (1.0 / s), s.atan2(a.dot(b)))
}

/// Unit quaternion `(w, x, y, z)` of the rotation whose columns are `d1, d2, d3`.
pub fn quaternion_of(d1: Vec3, d2: Vec3, d3: Vec3) -> [f64; 4] {
    let m = [
        [d1.x(), d2.x(), d3.x()],
        [d1.y(), d2.y(), d3.y()],
        [d1.z(), d2.z(), d3.z()],
    ];
    let tr = m[0][0] + m[1][1] + m[2][2];
    let q = if tr > 0.0 {
        let s = 2.0 * (1.0 + tr).sqrt();
        [
            0.25 * s,
            (m[2][1] - m[1][2]) / s,
            (m[0][2] - m[2][0]) / s,
            (m[1][0] - m[0][1]) / s,
        ]
    } else if m[0][0] > m[1][1] && m[0][0] > m[2][2] {
        let s = 2.0 * (1.0 + m[0][0] - m[1][1] - m[2][2]).sqrt();
        [
            (m[2][1] - m[1][2]) / s,
            0.25 * s,
            (m[0][1] + m[1][0]) / s,
            (m[0][2] + m[2][0]) / s,
        ]
    } else if m[1][1] > m[2][2] {
        let s = 2.0 * (1.0 + m[1][1] - m[0][0] - m[2][2]).sqrt();
        [
            (m[0][2] - m[2][0]) / s,
            (m[0][1] + m[1][0]) / s,
            0.25 * s,
            (m[1][2] + m[2][1]) / s,
        ]
    } else {
        let s = 2.0 * (1.0 + m[2][2] - m[0][0] - m[1][1]).sqrt();
        [
            (m[1][0] - m[0][1]) / s,
            (m[0][2] + m[2][0]) / s,
            (m[1][2] + m[2][1]) / s,
            0.25 * s,
        ]
    };
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    q.map(|v| v / n)
}

/// Fields along the DVT polyline, per vertex.
struct Samples {
    s: Vec<f64>,
    y: Vec<[f64; NY]>,
}

impl Samples {
    /// Linear interpolation in `s` (the quaternion renormalised).
    fn at(&self, s: f64) -> [f64; NY] {
        let i = self
            .s
            .partition_point(|&v| v <= s)
            .clamp(1, self.s.len() - 1);
        let (a, b) = (self.s[i - 1], self.s[i]);
        let t = ((s - a) / (b - a)).clamp(0.0, 1.0);
        let mut y = [0.0; NY];
        for (k, v) in y.iter_mut().enumerate() {
            *v = (1.0 - t) * self.y[i - 1][k] + t * self.y[i][k];
        }
        let n = y[IQ..IQ + 4].iter().map(|v| v * v).sum::<f64>().sqrt();
        for v in &mut y[IQ..IQ + 4] {
            *v /= n;
        }
        y
    }
}

/// A first guess for the continuation from a DVT thread at one instant: `omega` is
/// the measured coiling frequency (its sign the sense: positive counter-clockwise
/// seen from above; a clockwise coil is mirrored). The free thread from the nozzle
/// exit (vertex 1) to the first landed vertex is turned about `e_z` so that its end
/// lies on the `x` axis; a twist-free frame is transported along it and the spin
/// read from the DVT's edge spins; `U = Q / A` from the edge areas; the moment from the constitutive law;
/// the force by integrating the momentum balance from the nozzle, its value there
/// fitted to the viscous tension. `intervals` mesh intervals, denser towards the
/// contact point.
pub fn seed_from_thread(
    th: &Thread,
    omega: f64,
    setting: &Setting,
    tab: &Tableau,
    intervals: usize,
) -> Result<Discrete> {
    let coeff = setting.coefficients();
    let q_flow = coeff.flow_rate;
    let n_all = th.n_vertices();
    let Some(last) = (2..n_all).find(|&i| th.landed[i]) else {
        return Err(ContinuationError::invalid(
            "thread",
            "has no landed vertex: not a coil on the belt",
        ));
    };
    if last < 6 || !(omega.is_finite() && omega != 0.0) {
        return Err(ContinuationError::invalid(
            "thread",
            "too short, or the coiling frequency is zero",
        ));
    }
    let om = omega.abs();
    let mirror = omega < 0.0;
    let end = th.pos[last];
    let phi = end.y().atan2(end.x());
    let place = |p: Vec3| {
        let r = rotate_z(p, -phi);
        if mirror {
            Vec3::new(r.x(), -r.y(), r.z())
        } else {
            r
        }
    };
    let pts: Vec<Vec3> = (1..=last).map(|i| place(th.pos[i])).collect();
    let np = pts.len();
    let mut s = vec![0.0; np];
    for i in 1..np {
        s[i] = s[i - 1] + (pts[i] - pts[i - 1]).norm();
    }
    let length = s[np - 1];
    // Speeds from the edge areas (edge i of pts is DVT edge i + 1).
    let u_edge: Vec<f64> = (0..np - 1)
        .map(|i| {
            let l = (pts[i + 1] - pts[i]).norm();
            q_flow / (th.vol[i + 1] / l)
        })
        .collect();
    let mut u = vec![0.0; np];
    u[0] = coeff.u0;
    for i in 1..np - 1 {
        u[i] = 0.5 * (u_edge[i - 1] + u_edge[i]);
    }
    u[np - 1] = u_edge[np - 2];
    // Tangents: central differences; vertical at the nozzle.
    let mut t = vec![Vec3::ZERO; np];
    t[0] = -Vec3::EZ;
    for i in 1..np - 1 {
        t[i] = (pts[i + 1] - pts[i - 1]).normalized();
    }
    t[np - 1] = (pts[np - 1] - pts[np - 2]).normalized();
    // Twist-free frame transported along the tangents.
    let sign = if mirror { -1.0 } else { 1.0 };
    let mut d1 = vec![Vec3::EX; np];
    for i in 1..np {
        let v = transport(d1[i - 1], t[i - 1], t[i]);
        d1[i] = (v - t[i] * v.dot(t[i])).normalized();
    }
    let quats: Vec<[f64; 4]> = {
        let mut out: Vec<[f64; 4]> = Vec::with_capacity(np);
        for i in 0..np {
            let d2 = t[i].cross(d1[i]);
            let mut q = quaternion_of(d1[i], d2, t[i]);
            if let Some(prev) = out.last() {
                let dot: f64 = q.iter().zip(prev.iter()).map(|(a, b)| a * b).sum();
                if dot < 0.0 {
                    q = q.map(|v| -v);
                }
            } else {
                let dot: f64 = q.iter().zip(Q_NOZZLE.iter()).map(|(a, b)| a * b).sum();
                if dot < 0.0 {
                    q = q.map(|v| -v);
                }
            }
            out.push(q);
        }
        out
    };
    // Darboux vector (frame components) at the edge midpoints from the relative
    // rotation of consecutive frames, then P = U k at the vertices.
    let k_edge: Vec<[f64; 3]> = (0..np - 1)
        .map(|i| {
            let (a, b) = (quats[i], quats[i + 1]);
            // conj(a) * b
            let w = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
            let v = [
                a[0] * b[1] - a[1] * b[0] - a[2] * b[3] + a[3] * b[2],
                a[0] * b[2] + a[1] * b[3] - a[2] * b[0] - a[3] * b[1],
                a[0] * b[3] - a[1] * b[2] + a[2] * b[1] - a[3] * b[0],
            ];
            let nv = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            let ang = 2.0 * nv.atan2(w);
            let ds = s[i + 1] - s[i];
            if nv < 1e-300 {
                [0.0; 3]
            } else {
                v.map(|c| c / nv * ang / ds)
            }
        })
        .collect();
    let rot = |q: [f64; 4]| super::equations::rotation(q);
    // P = (U k1, U k2, W), W = w - Omega e_z . d3 the spin in the rotating frame
    // (edge i of pts is DVT edge i + 1).
    let mut p = vec![[0.0; 3]; np];
    p[0] = [0.0, 0.0, om];
    for i in 1..np - 1 {
        for c in 0..2 {
            p[i][c] = u[i] * 0.5 * (k_edge[i - 1][c] + k_edge[i][c]);
        }
        let spin = sign * 0.5 * (th.spin[i] + th.spin[i + 1]);
        p[i][2] = spin - om * Vec3::EZ.dot(t[i]);
    }
    {
        let r = rot(quats[np - 1]);
        let ez = super::equations::to_frame(&r, [0.0, 0.0, 1.0]);
        p[np - 1] = ez.map(|v| -om * v);
    }
    // Moment from the constitutive law, M = B omega', omega' = P' + k x P.
    let deriv = |f: &dyn Fn(usize) -> f64, i: usize| -> f64 {
        let (a, b) = if i == 0 {
            (0, 1)
        } else if i == np - 1 {
            (np - 2, np - 1)
        } else {
            (i - 1, i + 1)
        };
        (f(b) - f(a)) / (s[b] - s[a])
    };
    let mut m_lab = vec![[0.0; 3]; np];
    for i in 0..np {
        let area = q_flow / u[i];
        let inert = area * area / (4.0 * PI);
        let b = [
            3.0 * inert,
            3.0 * inert,
            2.0 * setting.law.twist_factor * inert,
        ];
        let dp: [f64; 3] = std::array::from_fn(|c| deriv(&|k| p[k][c], i));
        let spin = p[i][2] / u[i];
        let rate = [dp[0] + p[i][1] * spin, dp[1] - p[i][0] * spin, dp[2]];
        let mb: [f64; 3] = std::array::from_fn(|c| b[c] * rate[c]);
        m_lab[i] = super::equations::to_lab(&rot(quats[i]), mb);
    }
    // Force: N(s) = N(0) + int_0^s A (acc + e_z), N(0) fitted to the tension.
    let du: Vec<f64> = (0..np).map(|i| deriv(&|k| u[k], i)).collect();
    let mut integral = vec![Vec3::ZERO; np];
    let mut acc_prev = Vec3::ZERO;
    for i in 0..np {
        let area = q_flow / u[i];
        let kappa = if i == 0 || i == np - 1 {
            Vec3::ZERO
        } else {
            (t[i + 1] - t[i - 1]) * (1.0 / (s[i + 1] - s[i - 1]))
        };
        let x = pts[i];
        let acc = t[i] * (u[i] * du[i] * setting.law.inertia)
            + kappa * (u[i] * u[i] * setting.law.inertia)
            + Vec3::EZ.cross(t[i]) * (2.0 * om * u[i] * setting.law.inertia)
            - Vec3::new(x.x(), x.y(), 0.0) * (om * om * setting.law.inertia);
        let f = (acc + Vec3::EZ * setting.law.gravity) * area;
        if i > 0 {
            integral[i] = integral[i - 1] + (acc_prev + f) * (0.5 * (s[i] - s[i - 1]));
        }
        acc_prev = f;
    }
    let target: Vec<f64> = (0..np)
        .map(|i| {
            let area = q_flow / u[i];
            3.0 * area * du[i] + coeff.gamma * (PI * area).sqrt()
        })
        .collect();
    // Least squares for N(0): sum_i (N0 . t_i - (target_i - I_i . t_i))^2.
    let mut ata = [[0.0; 3]; 3];
    let mut atb = [0.0; 3];
    for i in 0..np {
        let ti = t[i].0;
        let rhs = target[i] - integral[i].dot(t[i]);
        for r in 0..3 {
            atb[r] += ti[r] * rhs;
            for c in 0..3 {
                ata[r][c] += ti[r] * ti[c];
            }
        }
    }
    for (r, row) in ata.iter_mut().enumerate() {
        row[r] += 1e-12;
    }
    let n0 = solve3(ata, atb);
    let mut samples = Samples {
        s: s.iter().map(|v| v / length).collect(),
        y: Vec::with_capacity(np),
    };
    for i in 0..np {
        let mut y = [0.0; NY];
        y[IX..IX + 3].copy_from_slice(&pts[i].0);
        y[IQ..IQ + 4].copy_from_slice(&quats[i]);
        y[IP..IP + 3].copy_from_slice(&p[i]);
        y[IW] = u[i].ln();
        let n = Vec3(n0) + integral[i];
        y[IN..IN + 3].copy_from_slice(&n.0);
        y[IM..IM + 3].copy_from_slice(&m_lab[i]);
        samples.y.push(y);
    }
    // Mesh: density 1 in the tail, 4 where the thread is below a fifth of the height.
    let fine: Vec<f64> = (0..=400).map(|k| k as f64 / 400.0).collect();
    let dens: Vec<f64> = fine
        .windows(2)
        .map(|w| {
            let y = samples.at(0.5 * (w[0] + w[1]));
            if y[IX + 2] < 0.2 * setting.height {
                4.0
            } else {
                1.0
            }
        })
        .collect();
    let mesh = equidistribute(&fine, &dens, intervals);
    let nodes: Vec<[f64; NY]> = mesh.iter().map(|&sg| samples.at(sg)).collect();
    let mut stage_values = Vec::with_capacity(intervals * tab.stages());
    for w in mesh.windows(2) {
        for &c in &tab.c {
            stage_values.push(samples.at(w[0] + c * (w[1] - w[0])));
        }
    }
    Ok(Discrete {
        stages: tab.stages(),
        mesh,
        nodes,
        stage_values,
        omega: om,
        length,
    })
}

fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    std::array::from_fn(|k| {
        let mut m = a;
        for r in 0..3 {
            m[r][k] = b[r];
        }
        det(m) / d
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternion_round_trip() {
        let q0 = [0.3f64, -0.5, 0.7, 0.2];
        let n = q0.iter().map(|v| v * v).sum::<f64>().sqrt();
        let q0 = q0.map(|v| v / n);
        let r = super::super::equations::rotation(q0);
        let col = |j: usize| Vec3::new(r[0][j], r[1][j], r[2][j]);
        let q = quaternion_of(col(0), col(1), col(2));
        let s: f64 = q.iter().zip(&q0).map(|(a, b)| a * b).sum();
        assert!((s.abs() - 1.0).abs() < 1e-13);
        let t = transport(Vec3::EX, -Vec3::EZ, Vec3::EY);
        assert!((t - Vec3::EX).norm() < 1e-15);
        let t = transport(Vec3::EY, -Vec3::EZ, Vec3::EY);
        assert!((t - Vec3::EZ).norm() < 1e-15);
    }
}
