//! The steady-coiling reference (docs/model.md, Steady coiling): the discrete solution solves
//! the ODE, converges at the order of the scheme, does not depend on its DVT seed,
//! obeys the scaling of the viscous limit, passes a fold, agrees with the DVT at
//! small H^, and stays a steady coil when placed into the DVT.

use std::sync::OnceLock;
use stitch::continuation::arclength::{self, Options};
use stitch::continuation::equations::{IW, IX, NY, rhs};
use stitch::continuation::newton::{self, Extra, NewtonOptions, Problem};
use stitch::continuation::{Discrete, Param, Setting, Tableau, measure, mesh};
use stitch::experiments::steady::{cross, seed};

const H: f64 = 0.86;

/// The steady solution at H^ = 0.86 (Pi1 = 610, Pi2 = 0.37, Pi3 = 0), seeded by a
/// 300-time-unit DVT run, shared by the tests.
fn reference() -> &'static (Tableau, Discrete) {
    static R: OnceLock<(Tableau, Discrete)> = OnceLock::new();
    R.get_or_init(|| {
        let tab = Tableau::gauss(3);
        let d = seed::first_solution(
            &Setting::paper(0.0, H),
            &tab,
            &seed::SeedOptions {
                duration: 300.0,
                ..Default::default()
            },
        )
        .unwrap();
        (tab, d)
    })
}

fn problem(tab: &Tableau, setting: Setting) -> Problem<'_> {
    Problem {
        tab,
        setting,
        param: Param::Height,
    }
}

fn newton_opts() -> NewtonOptions {
    NewtonOptions {
        max_iter: 40,
        ..NewtonOptions::default()
    }
}

/// One classical Runge-Kutta step of `dy/dsigma = rhs`.
fn rk4(setting: &Setting, d: &Discrete, y: &[f64; NY], h: f64) -> [f64; NY] {
    let c = setting.coefficients();
    let f = |y: &[f64; NY]| rhs(&setting.law, y, d.omega, d.length, c.flow_rate, c.gamma);
    let add = |a: &[f64; NY], k: &[f64; NY], s: f64| -> [f64; NY] {
        std::array::from_fn(|i| a[i] + s * k[i])
    };
    let k1 = f(y);
    let k2 = f(&add(y, &k1, 0.5 * h));
    let k3 = f(&add(y, &k2, 0.5 * h));
    let k4 = f(&add(y, &k3, h));
    std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

#[test]
fn the_discrete_solution_solves_the_ode() {
    let (tab, d) = reference();
    let setting = Setting::paper(0.0, H);
    let prob = problem(tab, setting);
    let sc = stitch::continuation::collocation::Scales::of(d, 1.0);
    // The collocation equations hold to rounding.
    let res = newton::residual(&prob, d, H).scaled_norm(&sc);
    assert!(res < 1e-11, "scaled residual {res:e}");
    // The collocation polynomials satisfy the ODE between the collocation points to
    // O(h^m): the defect falls 8-fold when the (equidistributed) mesh is doubled.
    let taus = [0.0, 0.25, 0.5, 0.75, 1.0];
    let e1 = newton::defect(&prob, d, H, &taus);
    let sys = prob.system(H);
    let mut fine = mesh::adapt(&sys, d, &sc, 2 * d.intervals());
    newton::solve_fixed(&prob, &mut fine, &newton_opts()).unwrap();
    let e2 = newton::defect(&prob, &fine, H, &taus);
    let order = (e1 / e2).log2();
    assert!(
        e1 < 5e-3 && (2.5..3.8).contains(&order),
        "defects {e1:e}, {e2:e}: order {order:.2}"
    );
    // An independent integrator (RK4, 400 steps per interval) from each mesh value
    // lands on the next one (the BVP has modes growing both ways, so this bounds the
    // error of the mesh values amplified over one interval).
    let mut worst: f64 = 0.0;
    for j in 0..fine.intervals() {
        let h = fine.mesh[j + 1] - fine.mesh[j];
        let k = 400;
        let mut y = fine.nodes[j];
        for _ in 0..k {
            y = rk4(&setting, &fine, &y, h / k as f64);
        }
        for c in 0..NY {
            worst = worst.max(((y[c] - fine.nodes[j + 1][c]) / sc.state[c]).abs());
        }
    }
    assert!(
        worst < 1e-7,
        "largest scaled defect over one interval {worst:e}"
    );
    // And the boundary conditions: on the plate, at rest in the laboratory.
    let end = d.nodes.last().unwrap();
    assert!(end[IX + 2].abs() < 1e-13);
    let u = end[IW].exp();
    let r = end[IX].hypot(end[IX + 1]);
    assert!(
        (u / (d.omega * r) - 1.0).abs() < 1e-10,
        "U = Omega R at the contact"
    );
}

#[test]
fn collocation_converges_at_order_2m() {
    // m Gauss points give order 2m at the mesh points. On a coarse equidistributed
    // mesh halved again and again, the changes of Omega shrink 4-fold per halving
    // with one point and 16-fold with two (three points are in their asymptotic
    // regime only on meshes fine enough to resolve the boundary layers, where the
    // changes reach rounding: docs/model.md, Steady coiling).
    let (tab3, d3) = reference();
    let setting = Setting::paper(0.0, H);
    let sc = stitch::continuation::collocation::Scales::of(d3, 1.0);
    for (m, n0, levels, want) in [(1, 16, [2, 4, 8, 16], 2.0), (2, 8, [2, 4, 8, 16], 4.0)] {
        let tab = Tableau::gauss(m);
        let base = mesh::adapt(&problem(tab3, setting).system(H), d3, &sc, n0);
        let mut omegas = Vec::new();
        for k in levels {
            let m = stitch::continuation::discrete::subdivide(&base.mesh, k);
            let mut d = d3.remeshed_to(tab3, &tab, m);
            newton::solve_fixed(&problem(&tab, setting), &mut d, &newton_opts()).unwrap();
            omegas.push(d.omega);
        }
        let e: Vec<f64> = omegas.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
        for w in e.windows(2) {
            let p = (w[0] / w[1]).log2();
            assert!(
                (p - want).abs() < 0.4,
                "m = {m}: observed order {p:.2} (changes {e:?})"
            );
        }
        // The finest agrees with the three-point reference.
        assert!((omegas[3] / d3.omega - 1.0).abs() < 1e-3 * 10f64.powi(-(m as i32 - 1) * 2));
    }
}

#[test]
fn the_solution_does_not_depend_on_its_dvt_seed() {
    let (tab, d) = reference();
    let setting = Setting::paper(0.0, H);
    let other = seed::first_solution(
        &setting,
        tab,
        &seed::SeedOptions {
            duration: 500.0,
            intervals: 45,
            ..Default::default()
        },
    )
    .unwrap();
    // On one mesh (the reference's, doubled) both converge to the same solution.
    let fine = stitch::continuation::discrete::subdivide(&d.mesh, 2);
    let prob = problem(tab, setting);
    let mut a = d.remeshed(tab, fine.clone());
    let mut b = other.remeshed(tab, fine);
    newton::solve_fixed(&prob, &mut a, &newton_opts()).unwrap();
    newton::solve_fixed(&prob, &mut b, &newton_opts()).unwrap();
    let (a, b) = (
        measure::coil(&a, tab, &setting, 0.005),
        measure::coil(&b, tab, &setting, 0.005),
    );
    assert!(
        (a.omega / b.omega - 1.0).abs() < 1e-11,
        "{} {}",
        a.omega,
        b.omega
    );
    assert!(
        (a.radius / b.radius - 1.0).abs() < 1e-11,
        "{} {}",
        a.radius,
        b.radius
    );
}

#[test]
fn the_viscous_limit_obeys_its_scaling() {
    // Without gravity and inertia the only scales are H, d and U0: Omega H / U0 and
    // R / H depend on H / d alone. Reach that limit by lowering both factors, then
    // double H and d and triple U0.
    let (tab, d0) = reference();
    let mut setting = Setting::paper(0.0, H);
    let mut d = d0.clone();
    for f in [0.7, 0.4, 0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.0] {
        setting.law.gravity = f;
        setting.law.inertia = f;
        newton::solve_fixed(&problem(tab, setting), &mut d, &newton_opts()).unwrap();
    }
    let c0 = setting.coefficients();
    let d_noz = |q: f64, pi2: f64| q.powf(0.25) / pi2;
    let (lam, cu) = (2.0, 3.0);
    let q1 = c0.flow_rate * cu * lam * lam;
    let diam1 = lam * d_noz(c0.flow_rate, setting.pi2);
    let scaled = Setting {
        pi1: q1.powf(-0.6),
        pi2: q1.powf(0.25) / diam1,
        height: lam * H,
        ..setting
    };
    let c1 = scaled.coefficients();
    assert!((c1.u0 / c0.u0 - cu).abs() < 1e-12 && (c1.height / c0.height - lam).abs() < 1e-12);
    // A deliberately rough start: the unscaled solution with the new Omega guessed 20%
    // off.
    let mut e = d.clone();
    e.omega *= 1.2 * cu / lam;
    newton::solve_fixed(&problem(tab, scaled), &mut e, &newton_opts()).unwrap();
    let (a, b) = (
        measure::coil(&d, tab, &setting, 0.0),
        measure::coil(&e, tab, &scaled, 0.0),
    );
    let inv_a = a.omega * H / c0.u0;
    let inv_b = b.omega * lam * H / c1.u0;
    assert!(
        (inv_a / inv_b - 1.0).abs() < 1e-8,
        "Omega H / U0: {inv_a} vs {inv_b}"
    );
    assert!((a.radius / (b.radius / lam) - 1.0).abs() < 1e-8);
    assert!((a.length / (b.length / lam) - 1.0).abs() < 1e-8);
    // The viscous coil is thickened by the plate (U1 < U0), slow and wide.
    assert!(a.u_contact < c0.u0 && inv_a > 1.0 && inv_a < 10.0, "{a:?}");
}

#[test]
fn continuation_passes_the_first_fold() {
    let (tab, d) = reference();
    let setting = Setting::paper(0.0, H);
    let prob = problem(tab, setting);
    let opts = Options {
        max_step: 0.02,
        mesh_tol: 0.0,
        ..Options::default()
    };
    let start = arclength::move_to(&prob, d.clone(), H, 1.34, &opts).unwrap();
    let run = arclength::run(
        &prob,
        start,
        1.34,
        &Options {
            target: 10.0,
            stop_after_folds: 1,
            ..opts
        },
        &mut |_| {},
    );
    assert!(run.failure.is_none(), "{:?}", run.failure);
    let pts = &run.points;
    let folds: Vec<_> = pts.iter().filter(|p| p.fold).collect();
    assert_eq!(folds.len(), 1);
    let f = folds[0];
    // A limit point: d H / ds = 0 there, the highest H of the run, H increasing
    // before and decreasing after, Omega increasing through it.
    assert!(f.dlambda_ds.abs() < 1e-8, "{}", f.dlambda_ds);
    assert!(pts.iter().all(|p| p.lambda <= f.lambda + 1e-12));
    let k = pts.iter().position(|p| p.fold).unwrap();
    assert!(
        pts[..k]
            .iter()
            .all(|p| p.dlambda_ds > 0.0 && p.coil.omega < f.coil.omega)
    );
    assert!(
        pts[k + 1..]
            .iter()
            .all(|p| p.dlambda_ds < 0.0 && p.coil.omega > f.coil.omega)
    );
    // The paper: the lower stable branch ends near H^ = 1.37.
    assert!((1.355..1.38).contains(&f.lambda), "fold at {}", f.lambda);
    // Below the fold two steady coils coexist; above it none near this branch.
    let solve = |from: &Discrete, h: f64| {
        let mut x = from.clone();
        let mut lam = f.lambda;
        newton::solve(&prob, &mut x, &mut lam, Extra::Fixed(h), &newton_opts()).map(|_| x.omega)
    };
    let before = arclength::move_to(&prob, d.clone(), H, f.lambda - 0.004, &opts).unwrap();
    let after = &run.last;
    let w1 = solve(&before, f.lambda - 0.004).unwrap();
    let w2 = solve(after, f.lambda - 0.004).unwrap();
    assert!(w2 / w1 > 1.005, "two coils below the fold: {w1} and {w2}");
    assert!(solve(&before, f.lambda + 0.004).is_err());
}

#[test]
fn the_dvt_agrees_at_small_height() {
    // H^ = 0.5 from a vertical start (h = 0.1, default lengths, 1500 time units, the
    // coil measured over the last third): the DVT at h = 0.1 sits 0.5-1% above its
    // h -> 0 value here (docs/validation.md), so within 2% of the reference.
    let (tab, d) = reference();
    let setting = Setting::paper(0.0, 0.5);
    let prob = problem(tab, Setting::paper(0.0, H));
    let s = arclength::move_to(&prob, d.clone(), H, 0.5, &Options::default()).unwrap();
    let c = measure::coil(&s, tab, &setting, 0.005);
    let sc = stitch::scenario::Scenario::from_toml(
        "[setup]\nheight = 0.5\nduration = 1500.0\n[output]\nsnapshot_every = 0.0\ncheckpoint_every = 0.0\n",
        "test",
    )
    .unwrap();
    let res = stitch::drive::runner::run(&sc, None).unwrap();
    let r = &res.record;
    let i0 = r.len() - r.len() / 3;
    let m = stitch::analysis::coil::measure(&r.t[i0..], &r.x[i0..], &r.y[i0..]).unwrap();
    let (dw, dr) = (m.omega / c.omega - 1.0, m.radius / c.radius_zc - 1.0);
    assert!(
        (0.0..0.02).contains(&dw),
        "DVT {} vs {}: {dw:+.4}",
        m.omega,
        c.omega
    );
    assert!(
        dr.abs() < 0.02,
        "DVT R {} vs {}: {dr:+.4}",
        m.radius,
        c.radius_zc
    );
}

#[test]
fn the_steady_solution_stays_a_steady_coil_in_the_dvt() {
    // Placed into the DVT (default numerics, h = 0.1), the coil moves within a period
    // to the DVT's own frequency at this time step (+2.7%, docs/validation.md) and
    // then stays put: over 20 periods, windows of 4 periods differ by < 0.5%.
    let (tab, d) = reference();
    let setting = Setting::paper(0.0, H);
    let sim = cross::dvt_state(d, tab, &setting, &stitch::sim::Numerics::default()).unwrap();
    let r = cross::run(sim, d.omega, 20.0, 4.0);
    assert!(r.failure.is_none(), "{:?}", r.failure);
    assert!(r.windows.len() >= 4, "{:?}", r.windows);
    let w0 = r.windows[0];
    for w in &r.windows {
        assert!((w.omega / w0.omega - 1.0).abs() < 0.005, "{:?}", r.windows);
        assert!(
            (w.radius / w0.radius - 1.0).abs() < 0.005,
            "{:?}",
            r.windows
        );
        assert!(w.radius_scatter < 0.05);
    }
    let c = measure::coil(d, tab, &setting, 0.005);
    assert!(
        (w0.omega / c.omega - 1.0).abs() < 0.04,
        "{} vs {}",
        w0.omega,
        c.omega
    );
}

#[test]
fn bad_arguments_are_one_line_errors() {
    for (args, what) in [
        (
            vec![
                "continuation",
                "--pi3",
                "-1",
                "--from",
                "0.5",
                "--to",
                "1",
                "--out",
                "/tmp/x",
            ],
            "pi3",
        ),
        (
            vec![
                "continuation",
                "--pi3",
                "0",
                "--from",
                "1",
                "--to",
                "0.5",
                "--out",
                "/tmp/x",
            ],
            "to",
        ),
        (
            vec![
                "continuation",
                "--pi3",
                "0",
                "--from",
                "0.5",
                "--to",
                "1",
                "--out",
                "/tmp/x",
                "--intervals",
                "2",
            ],
            "intervals",
        ),
        (
            vec![
                "continuation",
                "--pi3",
                "0",
                "--from",
                "0.5",
                "--to",
                "1",
                "--out",
                "/tmp/x",
                "--max-step",
                "nan",
            ],
            "max_step",
        ),
        (
            vec!["continuation", "--pi3", "0", "--from", "0.5", "--to", "1"],
            "--out",
        ),
        (
            vec![
                "continuation",
                "--pi3",
                "0",
                "--from",
                "x",
                "--to",
                "1",
                "--out",
                "/tmp/x",
            ],
            "--from",
        ),
        (
            vec!["validate", "--pi3", "0.5", "--out", "/tmp/x"],
            "--ramps",
        ),
        (
            vec![
                "validate", "--pi3", "0", "--out", "/tmp/x", "--steps", "0.1,0",
            ],
            "--steps",
        ),
        (
            vec![
                "validate", "--pi3", "0", "--out", "/tmp/x", "--window", "400",
            ],
            "--window",
        ),
        (
            vec![
                "validate",
                "--pi3",
                "0",
                "--out",
                "/tmp/x",
                "--unstable-periods",
                "-1",
            ],
            "--unstable-periods",
        ),
        (
            vec![
                "validate", "--pi3", "0", "--out", "/tmp/x", "--from", "2", "--to", "1",
            ],
            "to",
        ),
    ] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_stitch"))
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(what), "{args:?}: {err}");
    }
}

#[test]
fn the_shipped_continuation_curve_is_the_dvt_ramps_omega_c() {
    // Read as a coiling curve, data/continuation_pi3_0.csv keeps its three stable
    // parts; two coexist at H^ = 1.3. The DVT's ramps (data/coiling_pi3_0.csv,
    // BDF2, h = 0.1), away from the folds (0.03), against the nearest stable
    // candidate: between H^ = 0.85 and 2.7 MEASURED -0.32% to +1.11% (median
    // +0.18%: the second-order step's error, ~0.1% at h = 0.1, and the ramp's lag),
    // bracket -0.5% to +1.3%; between 0.7 and 2.9 -1.27% to +2.11% (the slow coil
    // lags the ramp up at 0.7-0.8, the ramps disagree by up to 4% above 2.7),
    // bracket -1.5% to +2.4% (docs/validation.md, Steady coiling against the
    // continuation). The first-order curve of 0.2 lay +0.63% to +4.05% above.
    use stitch::analysis::coiling::CoilingCurve;
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/data/");
    let c = CoilingCurve::read_csv(format!("{dir}continuation_pi3_0.csv")).unwrap();
    assert_eq!(c.branches.len(), 3);
    let w = c.candidates(1.3);
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(
        (w[0] - 1.1322).abs() < 1e-3 && (w[1] - 2.0971).abs() < 1e-3,
        "{w:?}"
    );
    let text = std::fs::read_to_string(format!("{dir}coiling_pi3_0.csv")).unwrap();
    let folds = [1.1654, 1.3665, 1.4741, 1.4845];
    // (H^, DVT / continuation - 1) of every ramp point away from the folds.
    let mut d: Vec<(f64, f64)> = Vec::new();
    for line in text.lines().skip(1) {
        let f: Vec<f64> = line
            .split(',')
            .take(2)
            .map(|v| v.parse().unwrap())
            .collect();
        let (h, omega) = (f[0], f[1]);
        if !(0.7..=2.9).contains(&h) || folds.iter().any(|x| (h - x).abs() < 0.03) {
            continue;
        }
        let best = c
            .candidates(h)
            .into_iter()
            .min_by(|a, b| (a / omega).ln().abs().total_cmp(&(b / omega).ln().abs()))
            .unwrap();
        d.push((h, omega / best - 1.0));
    }
    let band = |lo_h: f64, hi_h: f64| {
        let mut x: Vec<f64> = d
            .iter()
            .filter(|(h, _)| (lo_h..=hi_h).contains(h))
            .map(|p| p.1)
            .collect();
        x.sort_by(f64::total_cmp);
        println!(
            "{} ramp points in [{lo_h}, {hi_h}]: DVT / continuation - 1 in [{:+.4}, {:+.4}], median {:+.4}",
            x.len(),
            x[0],
            x[x.len() - 1],
            x[x.len() / 2]
        );
        (x.len(), x[0], x[x.len() - 1], x[x.len() / 2])
    };
    let (n, lo, hi, median) = band(0.85, 2.7);
    assert!(n > 140, "{n}");
    assert!(lo > -0.005 && hi < 0.013, "[{lo}, {hi}]");
    assert!((0.0..0.004).contains(&median), "{median}");
    let (n, lo, hi, _) = band(0.7, 2.9);
    assert!(n > 180, "{n}");
    assert!(lo > -0.015 && hi < 0.024, "[{lo}, {hi}]");
}
