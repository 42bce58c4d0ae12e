//! The stepper against exactly solvable problems: Trouton stretching, viscous
//! bending and twisting under end loads, the energy balance of implicit Euler, and
//! the drawn thread.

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
        for j in 1..th.n_edges() {
            let s_mid = (j as f64 - 0.5) * length / n as f64;
            let expected = (length - s_mid) / (3.0 * nu);
            let s = rates::stretch_rate(&d, &g, &q, j);
            assert!(
                (s / expected - 1.0).abs() < 1e-2,
                "edge {j}: s = {s}, expected {expected}"
            );
            assert!(
                (s / expected - 1.0).abs() < 1e-9,
                "edge {j}: discrete solution is exact"
            );
        }
    }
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
    for i in 1..th.n_vertices() - 1 {
        let (b, tw) = rates::bend_twist_rates(&d, &g, &q, i);
        assert!(
            (b.norm() / expected - 1.0).abs() < 1e-2,
            "vertex {i}: |b| = {}, expected {expected}",
            b.norm()
        );
        assert!(tw.abs() < 1e-9 * expected);
        assert!(
            (b.x() / expected - 1.0).abs() < 1e-2,
            "bending about the couple's axis"
        );
    }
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
    assert!(
        (dw / expected - 1.0).abs() < 1e-2,
        "spin difference {dw}, expected {expected}"
    );
    // And the twisting rate is uniform, T / (2 mu I).
    let d = th.dofs();
    for i in 1..th.n_vertices() - 1 {
        let (b, tw) = rates::bend_twist_rates(&d, &g, &q, i);
        assert!(
            (tw * 2.0 * inertia / torque - 1.0).abs() < 1e-2,
            "vertex {i}"
        );
        assert!(b.norm() < 1e-9 * tw.abs());
    }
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
    assert!((r1 - d1).abs() < 1e-8 * diss, "identity: {r1} vs {d1}");
    assert!((r2 - d2).abs() < 1e-8 * diss, "identity: {r2} vs {d2}");
    assert!(r1 > 0.0 && r2 > 0.0);
    let ratio = r1 / r2;
    eprintln!("energy remainder: {r1:e} (h = 0.01), {r2:e} (h = 0.005), ratio {ratio:.3}");
    assert!(
        (1.7..=2.3).contains(&ratio),
        "remainder ratio {ratio} (h halved)"
    );
}

#[test]
fn drawn_thread_matches_the_exact_profile() {
    let coarse = drawn::run(&DrawnConfig {
        vertices: 50,
        ..Default::default()
    })
    .unwrap();
    let fine = drawn::run(&DrawnConfig {
        vertices: 100,
        ..Default::default()
    })
    .unwrap();
    assert!(
        (90..=130).contains(&fine.vertices),
        "vertices {}",
        fine.vertices
    );
    assert!(
        fine.max_rel_error < 0.01,
        "max relative error {}",
        fine.max_rel_error
    );
    assert!(
        fine.mean_max_rel_error < coarse.mean_max_rel_error,
        "refinement must help"
    );
    assert!(
        fine.mass_defect.abs() < 1e-12,
        "mass defect {}",
        fine.mass_defect
    );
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
    assert!(
        reg < 0.35 * model_effect,
        "regularisation {reg:e} vs model {model_effect:e}"
    );
}

#[test]
#[ignore]
fn print_twist_factor_sweep() {
    let steps = 10;
    let base = fall_steps(1e-8, steps);
    let start = fall_steps(1e-8, 0);
    let moved = start
        .iter()
        .zip(&base)
        .map(|(a, b)| (*a - *b).norm())
        .fold(0.0, f64::max);
    println!("displacement {moved:e}");
    for ct in [1.0, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7] {
        let p = fall_steps(ct, steps);
        let q = fall_model(Model::twist_compliant(ct), steps);
        let d2 = q
            .iter()
            .zip(&base)
            .map(|(a, b)| (*a - *b).norm())
            .fold(0.0, f64::max);
        println!("eps={ct:e} diff to 1e-8: {d2:e}");
        let d = p
            .iter()
            .zip(&base)
            .map(|(a, b)| (*a - *b).norm())
            .fold(0.0, f64::max);
        println!("ct={ct:e} diff to 1e-6: {d:e}");
    }
}

/// One viscous edge stretched by its own inertia: the nozzle (no flow) holds its
/// upper end, the lower vertex (mass `m = rho V / 2`, the lumped half of the edge)
/// moves down at `v`, and stretching alone acts (`D = 3 mu V s^2 / 2`,
/// `s = v / l`, no gravity): `m dv/dt = -3 mu V v / l^2`, `dl/dt = v`. With
/// `c = 6 mu / rho`: `v = a + c / l`, `a = v0 - c / l0`, and
/// `t(l) = [l / a - (c / a^2) ln(a l + c)]` from `l0` to `l`.
fn stretched_edge(scheme: stitch::sim::Scheme, steps: usize, t_end: f64) -> (f64, f64) {
    use stitch::adapt::RefineProfile;
    use stitch::bc::Belt;
    use stitch::sim::{Landing, Numerics, Simulation};
    let nozzle = Nozzle {
        exit: Vec3::new(0.0, 0.0, 10.0),
        emission_length: 100.0,
        ..clamp()
    };
    let (l0, v0) = (1.0, 10.0);
    let mut th = Thread::from_polyline(
        vec![nozzle.top(), nozzle.exit, nozzle.exit - Vec3::EZ * l0],
        0.01,
    );
    th.vel[2] = -Vec3::EZ * v0;
    let model = Model {
        gravity: Vec3::ZERO,
        ..Model::default()
    };
    let numerics = Numerics {
        h: t_end / steps as f64,
        scheme,
        landing: Landing::Project,
        landings_per_substep: 0.0,
        refine: RefineProfile::uniform(1e9),
        ..Numerics::default()
    };
    let mut sim = Simulation::new(model, nozzle, Belt::new(0.0), th, numerics);
    for _ in 0..steps {
        sim.step().unwrap();
    }
    let l = sim.thread.pos[1].z() - sim.thread.pos[2].z();
    (l, -sim.thread.vel[2].z())
}

/// The exact length and speed of [`stretched_edge`] at `t_end` (Newton on `t(l)`).
fn stretched_edge_exact(t_end: f64) -> (f64, f64) {
    let (l0, v0, c) = (1.0, 10.0, 6.0);
    let a = v0 - c / l0;
    let t_of = |l: f64| (l - l0) / a - (c / (a * a)) * ((a * l + c) / (a * l0 + c)).ln();
    let mut l = l0 + v0 * t_end;
    for _ in 0..50 {
        l -= (t_of(l) - t_end) * (a + c / l);
    }
    (l, a + c / l)
}

/// The time order of the schemes on an exactly solvable nonlinear problem (the
/// viscous matrix depends on the geometry, inertia and the position update all
/// act): errors of the length and speed at t = 0.3 for 30 to 240 steps fall by 2
/// per halving with implicit Euler and by 4 with BDF2 (its first step is implicit
/// Euler). MEASURED: length error ratios 1.98–2.00 (Euler) and 3.73–3.95 (BDF2);
/// at 240 steps the length errors are 2.6e-3 and 6.5e-5 (asserted 20x apart).
#[test]
fn bdf2_is_second_order_and_euler_first_order() {
    use stitch::sim::Scheme;
    let t_end = 0.3;
    let (le, ve) = stretched_edge_exact(t_end);
    for (scheme, lo, hi) in [(Scheme::Euler, 1.8, 2.2), (Scheme::Bdf2, 3.6, 4.4)] {
        let errs: Vec<(f64, f64)> = [15usize, 30, 60, 120, 240]
            .iter()
            .map(|&n| {
                let (l, v) = stretched_edge(scheme, n, t_end);
                ((l - le).abs() / le, (v - ve).abs() / ve)
            })
            .collect();
        eprintln!("{scheme:?}: relative errors (length, speed) {errs:?}");
        for w in errs.windows(2).skip(1) {
            let (rl, rv) = (w[0].0 / w[1].0, w[0].1 / w[1].1);
            assert!(lo < rl && rl < hi, "{scheme:?}: length error ratio {rl}");
            assert!(lo < rv && rv < hi, "{scheme:?}: speed error ratio {rv}");
        }
    }
    let euler = stretched_edge(Scheme::Euler, 240, t_end).0;
    let bdf2 = stretched_edge(Scheme::Bdf2, 240, t_end).0;
    assert!((bdf2 - le).abs() * 20.0 < (euler - le).abs());
}
