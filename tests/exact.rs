//! The stepper against exactly solvable problems: Trouton stretching, viscous
//! bending and twisting under end loads, the energy balance of implicit Euler, and
//! the drawn thread.

mod common;
use common::{max_of, within};
use stitch::bc::Nozzle;
use stitch::experiments::drawn::{self, DrawnConfig};
use stitch::math::Vec3;
use stitch::model::{Model, rates};
use stitch::stepper::{Constraints, Stepper, advance_positions};
use stitch::thread::{Geometry, Thread};

/// A clamp: the nozzle with no flow.
fn clamp() -> Nozzle {
    Nozzle {
        exit: Vec3::ZERO,
        velocity: Vec3::ZERO,
        diameter: 0.1,
        u0: 0.0,
        emission_length: 0.05,
        emitted: 0.0,
        emissions: 0,
        top_fraction: 1.0,
    }
}

fn clamped_constraints(noz: &Nozzle, th: &Thread) -> Constraints {
    let mut c = Constraints::default();
    noz.constrain(th, &mut c);
    c
}

#[test]
fn trouton_stretching_of_a_hanging_thread() {
    // s(S) = g (L - S) / (3 nu), S from the exit, at the edge midpoints.
    for &(n, length, nu) in &[(40usize, 1.0, 1.0), (13, 2.5, 3.0)] {
        let noz = clamp();
        let area = 0.01;
        let mut th = noz.vertical_thread(length, n, area);
        let model = Model {
            mu: nu,
            ..Model::default()
        };
        let cons = clamped_constraints(&noz, &th);
        Stepper::new()
            .solve(&model, &mut th, &cons, 1.0, false)
            .unwrap();
        let g = Geometry::new(&th);
        let mut q = Vec::new();
        th.pack_q(&mut q);
        let d = th.dofs();
        let err = max_of((1..th.n_edges()).map(|j| {
            let s_mid = (j as f64 - 0.5) * length / n as f64;
            let expected = (length - s_mid) / (3.0 * nu);
            (rates::stretch_rate(&d, &g, &q, j) / expected - 1.0).abs()
        }));
        // The discrete solution is exact (see TROUTON_TOL).
        within(
            &format!("Trouton stretching N = {n}, rel. error"),
            err,
            TROUTON_TOL,
        );
    }
}

/// Capillary contraction of a straight thread (no gravity, quasi-static): the
/// surface tension `T = pi gamma a` of every edge cancels at interior vertices and
/// pulls the free end up, so the thread shortens at the uniform Trouton rate
/// `s = -T / (3 mu A) = -gamma / (3 mu a)`. The nozzle edge has the thread's area:
/// a step of radius at the exit would add a conical transition to the surface
/// (model.md §5.2, frustums) and pull edge 1 harder. MEASURED exact to rounding.
#[test]
fn capillary_contraction_of_a_straight_thread() {
    for &(n, gamma, mu) in &[(30usize, 0.1, 1.0), (11, 0.02, 0.3)] {
        let area = 0.01;
        let noz = Nozzle {
            diameter: 2.0 * (area / std::f64::consts::PI).sqrt(),
            ..clamp()
        };
        let mut th = noz.vertical_thread(1.0, n, area);
        let model = Model {
            mu,
            gamma,
            gravity: Vec3::ZERO,
            ..Model::default()
        };
        let cons = clamped_constraints(&noz, &th);
        Stepper::new()
            .solve(&model, &mut th, &cons, 1.0, false)
            .unwrap();
        let g = Geometry::new(&th);
        let mut q = Vec::new();
        th.pack_q(&mut q);
        let d = th.dofs();
        let expected = -gamma / (3.0 * mu * (area / std::f64::consts::PI).sqrt());
        let err = max_of(
            (1..th.n_edges()).map(|j| (rates::stretch_rate(&d, &g, &q, j) / expected - 1.0).abs()),
        );
        within(
            &format!("capillary contraction N = {n}, rel. error"),
            err,
            TROUTON_TOL,
        );
    }
}

/// Free fall: a curved thread translating uniformly, no constraint, no surface
/// tension: nothing deforms, so one implicit Euler step gives `u + h g` at every
/// vertex exactly (the lumped masses of the inertia and of the weight agree) and no
/// spin. MEASURED exact to rounding.
#[test]
fn free_fall_of_a_translating_thread_is_exact() {
    let noz = clamp();
    let mut th = clamped_curve(&noz, 25, |s| {
        Vec3::new(
            0.5 * (2.0 * s).sin(),
            0.4 * (1.0 - (2.0 * s).cos()),
            -0.3 * s,
        )
    });
    let c = Vec3::new(0.2, -0.1, 0.3);
    for u in th.vel.iter_mut() {
        *u = c;
    }
    let model = Model::default();
    let h = 0.05;
    Stepper::new()
        .solve(&model, &mut th, &Constraints::default(), h, true)
        .unwrap();
    let expected = c + model.gravity * h;
    let err = max_of(th.vel.iter().map(|u| (*u - expected).norm())) / expected.norm();
    within(
        "free fall: max |u - (u0 + h g)| / |u0 + h g|",
        err,
        FREE_FALL_TOL,
    );
    within(
        "free fall: max |spin| / |u0 + h g|",
        max_of(th.spin.iter().map(|w| w.abs())) / expected.norm(),
        FREE_FALL_TOL,
    );
}

/// Straight thread along -z, clamped at the top, no gravity, loaded at its far end.
fn end_loaded(n: usize, length: f64, load: impl Fn(&Thread, &mut Vec<f64>)) -> (Thread, Vec<f64>) {
    let noz = clamp();
    let mut th = noz.vertical_thread(length, n, 0.02);
    for j in 0..th.n_edges() {
        th.vol[j] = 0.02 * (th.pos[j + 1] - th.pos[j]).norm();
    }
    let model = Model {
        gravity: Vec3::ZERO,
        ..Model::default()
    };
    // Solve H q = F directly with the stepper's machinery: a zero-gravity quasi-static
    // step with the load added as an external force.
    let d = th.dofs();
    let mut f = vec![0.0; d.len()];
    load(&th, &mut f);
    let g = Geometry::new(&th);
    let mut band = stitch::linalg::SymBanded::new(d.len(), stitch::thread::DofMap::BANDWIDTH);
    model.assemble_viscous(&th, &g, &mut band);
    let cons = clamped_constraints(&noz, &th);
    for &(p, v) in &cons.fixed {
        band.prescribe(p, v, &mut f);
    }
    band.factor().unwrap();
    band.solve_in_place(&mut f);
    th.unpack_q(&f);
    (th, f)
}

#[test]
fn viscous_bending_under_an_end_couple() {
    // Curvature rate M / (3 mu I) all along the thread.
    let (n, length, m) = (30, 1.0, 1e-6);
    let (th, q) = end_loaded(n, length, |th, f| {
        let d = th.dofs();
        let last = th.n_vertices() - 1;
        let t = (th.pos[last] - th.pos[last - 1]).normalized();
        let l = (th.pos[last] - th.pos[last - 1]).norm();
        // A couple M e_x on the last edge: forces (M/l) (e_x x t) and its opposite.
        let fv = Vec3::EX.cross(t) * (m / l);
        for k in 0..3 {
            f[d.u(last, k)] += fv.0[k];
            f[d.u(last - 1, k)] -= fv.0[k];
        }
    });
    let g = Geometry::new(&th);
    let d = th.dofs();
    let inertia = g.inertia[2];
    let expected = m / (3.0 * inertia);
    let (mut mag, mut axis, mut twist) = (0.0f64, 0.0f64, 0.0f64);
    for i in 1..th.n_vertices() - 1 {
        let (b, tw) = rates::bend_twist_rates(&d, &g, &q, i);
        mag = mag.max((b.norm() / expected - 1.0).abs());
        axis = axis.max((b.x() / expected - 1.0).abs());
        twist = twist.max(tw.abs() / expected);
    }
    within("end couple: |b| / (M / 3 mu I) - 1", mag, COUPLE_TOL);
    within("end couple: b.e_x / (M / 3 mu I) - 1", axis, COUPLE_TOL);
    within(
        "end couple: |twist rate| / (M / 3 mu I)",
        twist,
        COUPLE_TWIST_TOL,
    );
}

#[test]
fn viscous_twisting_under_an_end_torque() {
    // Spin difference between the end edges T L / (2 mu I), L the distance between
    // the midpoints of the clamped edge and of the last edge.
    let (n, length, torque) = (25, 1.0, 1e-6);
    let (th, q) = end_loaded(n, length, |th, f| {
        let d = th.dofs();
        f[d.w(th.n_edges() - 1)] += torque;
    });
    let g = Geometry::new(&th);
    let inertia = g.inertia[2];
    let last = th.n_edges() - 1;
    let span = 0.5 * g.len[0] + length - 0.5 * g.len[last];
    let expected = torque * span / (2.0 * inertia);
    let dw = th.spin[last] - th.spin[0];
    let d = th.dofs();
    let (mut rate, mut bend) = (0.0f64, 0.0f64);
    for i in 1..th.n_vertices() - 1 {
        let (b, tw) = rates::bend_twist_rates(&d, &g, &q, i);
        rate = rate.max((tw * 2.0 * inertia / torque - 1.0).abs());
        bend = bend.max(b.norm() / tw.abs());
    }
    within(
        "end torque: spin difference / (T L / 2 mu I) - 1",
        (dw / expected - 1.0).abs(),
        TORQUE_TOL,
    );
    // And the twisting rate is uniform, T / (2 mu I), with no bending.
    within(
        "end torque: twist rate / (T / 2 mu I) - 1",
        rate,
        TORQUE_TOL,
    );
    within("end torque: |b| / twist rate", bend, TORQUE_BEND_TOL);
}

/// A curved thread of `n` vertices clamped in the nozzle `noz` (two fixed vertices),
/// its free part along `shape(s)`, `s` the arc parameter in steps of 0.05.
fn clamped_curve(noz: &Nozzle, n: usize, shape: impl Fn(f64) -> Vec3) -> Thread {
    let pos: Vec<Vec3> = (0..n)
        .map(|i| {
            if i < 2 {
                noz.top() - Vec3::EZ * (i as f64 * noz.emission_length)
            } else {
                shape((i - 1) as f64 * 0.05)
            }
        })
        .collect();
    Thread::from_polyline(pos, 0.003)
}

/// Sum over a fall of duration `t_end` of the energy remainder
/// `h F.u - dKE - 2 h D`, and of the stepper's own numerical damping.
fn energy_remainder(h: f64, t_end: f64) -> (f64, f64, f64) {
    let noz = clamp();
    // A curved thread, clamped at the top, falling under its weight with inertia.
    let mut th = clamped_curve(&noz, 20, |s| {
        Vec3::new(s.sin() * 0.8, 0.3 * s * s, -0.1 * s)
    });
    let model = Model {
        mu: 0.05,
        ..Model::default()
    };
    let mut st = Stepper::new();
    let steps = (t_end / h).round() as usize;
    let (mut rem, mut damp, mut diss) = (0.0, 0.0, 0.0);
    for _ in 0..steps {
        let cons = clamped_constraints(&noz, &th);
        // Clamp with zero velocity (u0 = 0), so reactions do no work.
        let r = st.solve(&model, &mut th, &cons, h, true).unwrap();
        let dsum: f64 = r.dissipation.iter().sum();
        rem += h * r.external_power - (r.kinetic_after - r.kinetic_before) - 2.0 * h * dsum;
        damp += r.numerical_damping;
        diss += 2.0 * h * dsum;
        let nv = th.n_vertices();
        advance_positions(&mut th, h, 2..nv);
    }
    (rem, damp, diss)
}

#[test]
fn energy_balance_remainder_is_first_order() {
    let t_end = 0.5;
    let (r1, d1, diss) = energy_remainder(0.01, t_end);
    let (r2, d2, _) = energy_remainder(0.005, t_end);
    // The remainder is the numerical damping of implicit Euler, (1/2)|du|_M^2.
    within(
        "energy identity h = 0.01, |R - damping| / 2hD",
        (r1 - d1).abs() / diss,
        ENERGY_ID_TOL,
    );
    within(
        "energy identity h = 0.005, |R - damping| / 2hD",
        (r2 - d2).abs() / diss,
        ENERGY_ID_TOL,
    );
    assert!(r1 > 0.0 && r2 > 0.0);
    eprintln!("energy remainder: {r1:e} (h = 0.01), {r2:e} (h = 0.005)");
    common::between(
        "energy remainder ratio (h halved)",
        r1 / r2,
        ENERGY_RATIO.0,
        ENERGY_RATIO.1,
    );
}

/// The drawn thread against `U(z) = U0 (1 + z/L)^2`, the error measured where the
/// velocities are solved (at the start-of-step positions). MEASURED (largest
/// relative error over the last transit; `cargo run --release --example
/// drawn_convergence` prints the whole table): 2.07e-3 with 106 vertices, 1.01e-3
/// with 214, first order in the emission length (1.03), as the take-up plane is: the
/// volume between the exit and the plane fluctuates by ~0.1% each time the outflow
/// edge is swallowed, and the error follows it. The time step is not what limits it
/// (at 106 vertices, h = 0.025 emission periods gives 3.4e-3).
#[test]
fn drawn_thread_matches_the_exact_profile() {
    let run = |vertices| {
        drawn::run(&DrawnConfig {
            vertices,
            ..Default::default()
        })
        .unwrap()
    };
    let (coarse, fine) = (run(100), run(200));
    assert_eq!((coarse.vertices, fine.vertices), (106, 214));
    // Bounds: the measured values x1.25 (deterministic discretisation errors).
    within(
        "drawn thread, 106 vertices: max rel. error",
        coarse.max_rel_error,
        2.6e-3,
    );
    within(
        "drawn thread, 214 vertices: max rel. error",
        fine.max_rel_error,
        1.27e-3,
    );
    within(
        "drawn thread, 106 vertices: time-mean of max",
        coarse.mean_max_rel_error,
        1.35e-3,
    );
    within(
        "drawn thread, 214 vertices: time-mean of max",
        fine.mean_max_rel_error,
        5.9e-4,
    );
    let order = (coarse.max_rel_error / fine.max_rel_error).ln()
        / (coarse.emission_length / fine.emission_length).ln();
    common::between(
        "drawn thread: order in the emission length (max error)",
        order,
        0.85,
        1.25,
    );
    for r in [&coarse, &fine] {
        within("drawn thread: |mass defect|", r.mass_defect.abs(), MASS_TOL);
    }
}

/// Positions after a short fall of a curved thread, for a given twist factor.
fn fall_steps(ct: f64, steps: usize) -> Vec<Vec3> {
    fall_model(
        Model {
            twist_factor: ct,
            ..Model::default()
        },
        steps,
    )
}

fn fall_model(model: Model, steps: usize) -> Vec<Vec3> {
    let noz = clamp();
    let mut th = clamped_curve(&noz, 30, |s| {
        Vec3::new(
            0.5 * (2.0 * s).sin(),
            0.4 * (1.0 - (2.0 * s).cos()),
            -0.3 * s,
        )
    });
    let mut st = Stepper::new();
    for _ in 0..steps {
        let cons = clamped_constraints(&noz, &th);
        st.solve(&model, &mut th, &cons, 0.01, true).unwrap();
        let nv = th.n_vertices();
        advance_positions(&mut th, 0.01, 2..nv);
    }
    th.pos
}

#[test]
fn twist_compliant_result_does_not_depend_on_the_regularisation() {
    // The twist-compliant model is regularised by a small twisting modulus (factor
    // 1e-3 of the physical one by default). KNOWN LIMITATION (see README): the
    // discrete spins of a twist-free thread are fixed only through sums of
    // neighbouring spins, so the result still drifts slowly (logarithmically) with
    // the regulariser. Measured: halving/doubling it moves the thread by about a
    // quarter of the physical-vs-compliant difference; this test guards that figure.
    let steps = 20;
    let a = fall_steps(1e-3, steps);
    let again = fall_steps(1e-3, steps);
    let lo = fall_steps(5e-4, steps);
    let hi = fall_steps(2e-3, steps);
    let phys = fall_steps(1.0, steps);
    let diff = |x: &[Vec3], y: &[Vec3]| {
        x.iter()
            .zip(y)
            .map(|(p, q)| (*p - *q).norm())
            .fold(0.0, f64::max)
    };
    assert_eq!(diff(&a, &again), 0.0, "deterministic");
    let reg = diff(&a, &lo).max(diff(&a, &hi));
    let model_effect = diff(&a, &phys);
    eprintln!("regularisation effect {reg:e}, physical vs compliant {model_effect:e}");
    // MEASURED 0.235 (bound x1.2: a change of the discretisation that makes the
    // drift worse fails).
    within(
        "twist regularisation / model effect",
        reg / model_effect,
        0.28,
    );
}

/// The two regularisations of the twist-compliant model, a small twisting modulus
/// (`twist_factor` = eps) and a spin penalty (`twist_factor` = 0, `spin_penalty` =
/// eps), over eps = 1 .. 1e-7: the thread after 10 steps of a fall, against the
/// twist factor 1e-8 (a near-singular reference). Both converge as eps -> 0 and to
/// each other, but slowly: the distance to the reference falls by less than a
/// third per decade down to 1e-4 (the drift of
/// `twist_compliant_result_does_not_depend_on_the_regularisation`).
#[test]
fn twist_regularisations_converge_slowly_and_together() {
    let steps = 10;
    let base = fall_steps(1e-8, steps);
    let diff = |x: &[Vec3], y: &[Vec3]| max_of(x.iter().zip(y).map(|(p, q)| (*p - *q).norm()));
    let moved = diff(&fall_steps(1e-8, 0), &base);
    eprintln!("displacement over {steps} steps {moved:.3e}; distance to twist factor 1e-8:");
    eprintln!(
        "{:>8} {:>12} {:>12} {:>12}",
        "eps", "twist factor", "spin penalty", "between"
    );
    let mut rows = Vec::new();
    for k in 0..8 {
        let eps = 10f64.powi(-k);
        let p = fall_steps(eps, steps);
        let q = fall_model(
            Model {
                twist_factor: 0.0,
                spin_penalty: eps,
                ..Model::default()
            },
            steps,
        );
        let row = (eps, diff(&p, &base), diff(&q, &base), diff(&p, &q));
        eprintln!(
            "{:>8.0e} {:>12.3e} {:>12.3e} {:>12.3e}",
            row.0, row.1, row.2, row.3
        );
        rows.push(row);
    }
    // The two regularisations agree (MEASURED: at most 1.4e-5 apart, 0.93% of
    // their distance to the reference, at eps = 1; bound x1.6).
    within(
        "twist regularisations: largest (penalty - factor) / (factor - reference)",
        max_of(rows.iter().map(|r| r.3 / r.1)),
        1.5e-2,
    );
    // Monotone convergence to the reference, slowly: MEASURED per-decade ratios
    // 0.974, 0.912, 0.917, 0.851 from eps = 1 to 1e-4 (bracket [0.83, 0.995]),
    // faster below (0.578, 0.375, 0.270; bound 0.6).
    for w in rows.windows(2).take(4) {
        common::between(
            &format!(
                "twist factor {:.0e} -> {:.0e}: distance ratio",
                w[0].0, w[1].0
            ),
            w[1].1 / w[0].1,
            0.83,
            0.995,
        );
    }
    for w in rows.windows(2).skip(4) {
        assert!(w[1].1 < 0.6 * w[0].1, "{:?}", w[1]);
    }
}

// Tolerances: MEASURED worst values, margin in brackets. The discrete solutions
// of these problems are exact, so what remains is rounding, amplified by the
// conditioning of the viscous matrix (stretching against bending, A / I ~ 1/A).
/// Trouton stretching rate (and capillary contraction, the same problem with
/// another load), relative: 1.6e-13 (x63).
const TROUTON_TOL: f64 = 1e-11;
/// End couple, curvature rate (magnitude and component about the couple's axis),
/// relative: 5.1e-11 (x98).
const COUPLE_TOL: f64 = 5e-9;
/// End couple, twisting rate relative to the curvature rate: 0 (exact; bound 1e-12).
const COUPLE_TWIST_TOL: f64 = 1e-12;
/// End torque, spin difference and twisting rate, relative: 1.5e-14 (x68).
const TORQUE_TOL: f64 = 1e-12;
/// End torque, bending rate relative to the twisting rate: 0 (exact; bound 1e-12).
const TORQUE_BEND_TOL: f64 = 1e-12;
/// Energy identity (remainder = numerical damping of implicit Euler), relative to
/// the dissipated energy: 7.5e-15 (x67).
const ENERGY_ID_TOL: f64 = 5e-13;
/// Ratio of the remainders when h halves: 1.9990 for first order (2 + O(h)); the
/// bracket allows 20x the measured departure from 2.
const ENERGY_RATIO: (f64, f64) = (1.98, 2.02);
/// Mass balance of the drawn thread, relative to the emitted volume: 1.5e-13
/// (x13; rounding accumulated over the steps).
const MASS_TOL: f64 = 2e-12;
/// Free fall, velocities and spins relative to the exact velocity: 8.9e-14 (x56).
const FREE_FALL_TOL: f64 = 5e-12;
