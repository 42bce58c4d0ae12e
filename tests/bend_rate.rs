//! The bending rate `b_i = (1 - tau tau^T) dw_i / lbar_i` (docs/model.md, strain
//! rates) against the time derivative of the discrete curvature on curved threads.
//!
//! The discrete curvature binormal of Bergou et al. (2008),
//! `(kb)_i = 2 t^{i-1} x t^i / (1 + t^{i-1} . t^i)` (magnitude `2 tan(phi_i / 2)`,
//! `phi_i` the turning angle), is carried by the material; its rate seen from a
//! frame turning with the mean angular velocity of the two edges,
//! `Omega_i = (omega^{i-1} + omega^i) / 2`, projected on the plane normal to `tau_i`
//! (where the curvature lives), is
//!
//! ```text
//! K_i = (1 - tau tau^T) (d(kb)_i/dt - Omega_i x (kb)_i),
//! ```
//!
//! zero for rigid motions like `b_i`. It is what the model's `lbar_i b_i` stands for:
//! the two agree to leading order in the turning angle. MEASURED here, on random
//! threads with every turning angle equal to `phi` and random velocities and spins,
//! the relative mismatch `|K - lbar b| / |K|` (2-norms over five threads):
//!
//! | phi (rad) | 0.8 | 0.4 | 0.2 | 0.1 | 0.05 | 0.025 |
//! |---|---|---|---|---|---|---|
//! | mismatch | 1.10e-1 | 2.65e-2 | 6.67e-3 | 1.68e-3 | 4.18e-4 | 1.04e-4 |
//! | mismatch / phi^2 | 0.172 | 0.166 | 0.167 | 0.168 | 0.167 | 0.166 |
//! | order | | 2.06 | 1.99 | 1.99 | 2.01 | 2.01 |
//!
//! second order in `phi` (`~ phi^2 / 6`; `tan^2(phi/2) ~ phi^2 / 4` for a planar
//! bending motion); the spins contribute none of it (for a spin alone, `K` and
//! `lbar b` agree to rounding: both are `(w^{i-1} + w^i) sin(phi/2)` along the same
//! direction).
//!
//! Using `K / lbar` itself as the bending rate (its Jacobian adds the derivative
//! of `kb` and a `kb x Omega` term to the 3 x 11 block) was tried: the free
//! vertices of steady coiling turn by at most 0.09–0.12 rad (99th percentile
//! 0.08–0.10) at H^ = 0.5, 0.86 and 1.3, so the mismatch is below 2.5e-3 at the
//! worst vertex, and Omega and R moved by less than 1e-4 and 4e-4 (relative) over
//! 1500 time units: a hundred times below the mesh and time-step errors. The
//! model keeps the simpler rate.

mod common;
use common::{between, rng, within};
use rand::Rng;
use stitch::math::Vec3;
use stitch::model::rates;
use stitch::thread::{Geometry, Thread};

/// The discrete curvature binormal at interior vertex `i`.
fn kb(pos: &[Vec3], i: usize) -> Vec3 {
    let ta = (pos[i] - pos[i - 1]).normalized();
    let tb = (pos[i + 1] - pos[i]).normalized();
    ta.cross(tb) * (2.0 / (1.0 + ta.dot(tb)))
}

/// Rotate `v` about the unit axis `k` by `angle` (Rodrigues).
fn rotate(v: Vec3, k: Vec3, angle: f64) -> Vec3 {
    let (s, c) = angle.sin_cos();
    v * c + k.cross(v) * s + k * (k.dot(v) * (1.0 - c))
}

/// A thread of `n` vertices whose every turning angle is `phi`, about random axes,
/// with random edge lengths, velocities and (if `spin`) spins; velocities zero if
/// not `translate`.
fn curved_thread(n: usize, phi: f64, seed: u64, translate: bool, spin: bool) -> Thread {
    let mut r = rng(seed);
    let mut t = Vec3::new(0.3, -0.2, -1.0).normalized();
    let mut pos = vec![Vec3::new(0.1, 0.2, 1.0)];
    for _ in 1..n {
        let l = r.random_range(0.05..0.15);
        let p = *pos.last().unwrap() + t * l;
        pos.push(p);
        // A random axis normal to t.
        let a = Vec3::new(
            r.random_range(-1.0..1.0),
            r.random_range(-1.0..1.0),
            r.random_range(-1.0..1.0),
        );
        let axis = (a - t * a.dot(t)).normalized();
        t = rotate(t, axis, phi);
    }
    let mut th = Thread::from_polyline(pos, 1e-3);
    for u in th.vel.iter_mut() {
        if translate {
            *u = Vec3::new(
                r.random_range(-1.0..1.0),
                r.random_range(-1.0..1.0),
                r.random_range(-1.0..1.0),
            );
        }
    }
    for w in th.spin.iter_mut() {
        if spin {
            *w = r.random_range(-1.0..1.0);
        }
    }
    th
}

/// Squared norms `(|K - lbar b|^2, |K|^2)` summed over the interior vertices of
/// `th`, `K` by central differences in time along `r(s) = r + s u`.
fn mismatch(th: &Thread) -> (f64, f64) {
    let g = Geometry::new(th);
    let d = th.dofs();
    let mut q = Vec::new();
    th.pack_q(&mut q);
    let eps = 1e-6;
    let moved = |s: f64| -> Vec<Vec3> {
        th.pos
            .iter()
            .zip(&th.vel)
            .map(|(p, u)| *p + *u * s)
            .collect()
    };
    let (plus, minus) = (moved(eps), moved(-eps));
    let (mut num, mut den) = (0.0, 0.0);
    for i in 1..th.n_vertices() - 1 {
        let kdot = (kb(&plus, i) - kb(&minus, i)) * (0.5 / eps);
        let omega = (rates::angular_velocity(&d, &g, &q, i - 1)
            + rates::angular_velocity(&d, &g, &q, i))
            * 0.5;
        let tau = g.vtan[i];
        let raw = kdot - omega.cross(kb(&th.pos, i));
        let k_exact = raw - tau * tau.dot(raw);
        let (b, _) = rates::bend_twist_rates(&d, &g, &q, i);
        let model = b * g.vor[i];
        num += (k_exact - model).norm2();
        den += k_exact.norm2();
    }
    (num, den)
}

const ANGLES: [f64; 6] = [0.8, 0.4, 0.2, 0.1, 0.05, 0.025];

/// MEASURED relative mismatch over five threads, per angle of `ANGLES`.
const MISMATCH: [f64; 6] = [
    1.1029e-1, 2.6545e-2, 6.6721e-3, 1.6840e-3, 4.1825e-4, 1.0402e-4,
];

#[test]
fn bending_rate_matches_the_curvature_rate_to_second_order_in_the_turning_angle() {
    // Relative mismatch over five threads of 20 vertices (2-norms over all their
    // interior vertices).
    let worst = |phi: f64, translate: bool, spin: bool| {
        let (num, den) = (0..5)
            .map(|s| mismatch(&curved_thread(20, phi, 40 + s, translate, spin)))
            .fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
        (num / den).sqrt()
    };
    eprintln!(
        "{:>7} {:>11} {:>11} {:>7}",
        "phi", "mismatch", "/ phi^2", "order"
    );
    let mut prev: Option<f64> = None;
    for (k, &phi) in ANGLES.iter().enumerate() {
        let m = worst(phi, true, true);
        let order = prev.map(|p| (p / m).log2());
        eprintln!(
            "{phi:>7.3} {m:>11.3e} {:>11.4} {:>7}",
            m / (phi * phi),
            order.map_or("-".into(), |o| format!("{o:.3}"))
        );
        // Each mismatch within 1% of its measured value.
        between(
            &format!("bend-rate mismatch at phi = {phi}"),
            m,
            0.99 * MISMATCH[k],
            1.01 * MISMATCH[k],
        );
        if let Some(o) = order
            && phi <= 0.2
        {
            // MEASURED 1.986 .. 2.009.
            between(
                &format!("bend-rate mismatch order at phi = {phi}"),
                o,
                1.97,
                2.03,
            );
        }
        prev = Some(m);
    }
    // The spins alone: exact to rounding at every angle (MEASURED 1.5e-14 at
    // most; x65).
    for &phi in &ANGLES {
        within(
            &format!("bend-rate mismatch of a spin alone, phi = {phi}"),
            worst(phi, false, true),
            1e-12,
        );
    }
}
