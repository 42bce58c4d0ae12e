//! Belt capture, nozzle emission, mass, checkpoints and steady coiling.

use stitch::analysis::coil;
use stitch::analysis::spectrum::amplitude_near;
use stitch::scenario::Scenario;
use stitch::sim::Simulation;
mod common;

use common::{advance, between, scenario, within};
use stitch::drive::runner;
use stitch::sim::checkpoint;

/// Steady coils at H^ = 0.5 and 0.86: the radius scatter over the last 10 turns and
/// the spread of the one-turn frequencies over the last 5. MEASURED: scatter
/// 0.093% and 0.45%, frequency spread 0.069% and 0.40% (bounds x2: deterministic
/// runs; a disturbance that makes the coils less clean fails).
#[test]
fn steady_coils_are_clean_circles() {
    for (height, settle, max_scatter, max_spread) in
        [(0.5, 1000.0, 2e-3, 1.4e-3), (0.86, 1500.0, 9e-3, 8e-3)]
    {
        let mut sim = scenario(height, "roll_back", 1.0).build().unwrap();
        let (t, x, y) = advance(&mut sim, settle);
        let est = coil::measure(&t[t.len() / 2..], &x[t.len() / 2..], &y[t.len() / 2..]).unwrap();
        let span = 10.0 * 2.0 * std::f64::consts::PI / est.omega;
        let i0 = t.partition_point(|&ti| ti < t[t.len() - 1] - span);
        let m = coil::measure(&t[i0..], &x[i0..], &y[i0..]).unwrap();
        eprintln!(
            "H = {height}: omega {:.4}, R {:.4}, scatter {:.4}",
            m.omega, m.radius, m.radius_scatter
        );
        assert!(m.periods > 9.5);
        within(
            &format!("H = {height}: radius scatter over 10 turns"),
            m.radius_scatter,
            max_scatter,
        );
        // One-turn frequencies over the last 5 turns, relative to their mean.
        let period = 2.0 * std::f64::consts::PI / m.omega;
        let te = t[t.len() - 1];
        let omegas: Vec<f64> = (0..5)
            .map(|k| {
                let i0 = t.partition_point(|&v| v < te - (k as f64 + 1.0) * period);
                let i1 = t.partition_point(|&v| v < te - k as f64 * period);
                coil::measure(&t[i0..i1], &x[i0..i1], &y[i0..i1])
                    .unwrap()
                    .omega
            })
            .collect();
        let mean = omegas.iter().sum::<f64>() / 5.0;
        let spread = common::max_of(omegas.iter().map(|w| (w / mean - 1.0).abs()));
        within(
            &format!("H = {height}: one-turn frequency spread"),
            spread,
            max_spread,
        );
        assert!(
            coil::steady(&t, &x, &y, 5.0, max_spread).is_some(),
            "H = {height}: not steady"
        );
    }
}

#[test]
fn mass_is_conserved_through_emission_refinement_and_truncation() {
    let sc = scenario(0.86, "roll_back", 300.0);
    let res = runner::run(&sc, None).unwrap();
    assert!(res.stats.failure.is_none());
    assert!(
        res.stats.emissions > 50 && res.stats.splits > 1000 && res.stats.dropped > 1000,
        "{:?}",
        res.stats
    );
    // MEASURED 1.7e-14 (x60).
    within(
        "mass defect through emission, refinement, truncation",
        res.stats.mass_defect.abs(),
        1e-12,
    );
}

#[test]
fn checkpoint_resume_is_bit_identical() {
    let mut a = scenario(0.86, "roll_back", 1.0).build().unwrap();
    advance(&mut a, 40.0);
    let mut b = a.clone();
    advance(&mut a, 40.0);
    let path = std::env::temp_dir().join(format!("stitch-cp-{}.json", std::process::id()));
    checkpoint::save(&b, &path).unwrap();
    b = checkpoint::load(&path).unwrap();
    std::fs::remove_file(&path).ok();
    advance(&mut b, 40.0);
    assert_eq!(
        serde_json::to_string(&a).unwrap(),
        serde_json::to_string(&b).unwrap()
    );
}

/// The vertical acceleration at a fixed depth 0.02 below the nozzle (steady
/// coiling at H^ = 0.86) has no spectral peak at the emission frequency: its bin is
/// below the 99th percentile of the spectrum and below the largest bin within 20
/// bins of it. MEASURED: 6.5e-5 at 2.61, against 8.2e-5 and 1.6e-4; the spectrum is
/// higher around 2.6 than on average (median 1.7e-5 overall, 5.0e-5 within 20 bins),
/// so the emission bin ranks at the 97.5th percentile overall but is 1.3x its
/// neighbourhood's median: part of the noise there, not a peak.
#[test]
fn no_nozzle_artefact_in_the_acceleration_below_the_nozzle() {
    // Acceleration of the fluid at a fixed depth (0.02) below the nozzle, from the
    // material vertices on either side, over 4096 steps of steady coiling: the
    // spectrum has no peak at the emission frequency above the noise.
    let mut sim = scenario(0.86, "roll_back", 1.0).build().unwrap();
    advance(&mut sim, 600.0);
    let n = 4096;
    let h = sim.numerics.h;
    let z0 = sim.nozzle.exit.z() - 0.02;
    let e0 = sim.nozzle.emissions;
    let t0 = sim.time;
    // Material vertices are matched by identity from one step to the next.
    let mut prev: Vec<(u64, f64)> = sim
        .thread
        .id
        .iter()
        .zip(&sim.thread.vel)
        .map(|(l, u)| (*l, u.z()))
        .collect();
    let mut acc = Vec::with_capacity(n);
    for _ in 0..n {
        sim.step().unwrap();
        let th = &sim.thread;
        let mut pts: Vec<(f64, f64)> = Vec::new();
        for i in 2..th.n_vertices().min(60) {
            if let Some(&(_, uz)) = prev.iter().find(|(id, _)| *id == th.id[i]) {
                pts.push((th.pos[i].z(), (th.vel[i].z() - uz) / h));
            }
        }
        let a = pts
            .windows(2)
            .find(|w| w[0].0 >= z0 && w[1].0 < z0)
            .map(|w| w[0].1 + (w[1].1 - w[0].1) * (w[0].0 - z0) / (w[0].0 - w[1].0))
            .expect("depth bracketed");
        acc.push(a);
        prev = th
            .id
            .iter()
            .zip(&th.vel)
            .map(|(l, u)| (*l, u.z()))
            .collect();
    }
    let w_em = 2.0 * std::f64::consts::PI * (sim.nozzle.emissions - e0) as f64 / (sim.time - t0);
    let mean = acc.iter().sum::<f64>() / n as f64;
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut inp: Vec<f64> = acc
        .iter()
        .enumerate()
        .map(|(i, a)| {
            (a - mean) * (0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos())
        })
        .collect();
    let mut out = fft.make_output_vec();
    fft.process(&mut inp, &mut out).unwrap();
    let amp: Vec<f64> = out.iter().map(|c| c.norm()).collect();
    let dw = 2.0 * std::f64::consts::PI / (n as f64 * h);
    let k = (w_em / dw).round() as usize;
    let at_emission = amp[k - 2..=k + 2].iter().cloned().fold(0.0, f64::max);
    let mut sorted = amp[1..].to_vec();
    sorted.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let p99 = sorted[sorted.len() * 99 / 100];
    let median = sorted[sorted.len() / 2];
    let near: Vec<f64> = (k - 20..=k + 20)
        .filter(|j| j.abs_diff(k) > 2)
        .map(|j| amp[j])
        .collect();
    let near_max = near.iter().cloned().fold(0.0, f64::max);
    let rank = sorted.partition_point(|&a| a < at_emission) as f64 / sorted.len() as f64;
    let mut near_sorted = near.clone();
    near_sorted.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let near_median = near_sorted[near_sorted.len() / 2];
    eprintln!(
        "emission omega {w_em:.3}: amplitude {at_emission:.3e} (percentile {:.1}), noise p99 {p99:.3e}, median {median:.3e}, within 20 bins: largest {near_max:.3e}, median {near_median:.3e}",
        100.0 * rank
    );
    // No peak: below the spectrum's 99th percentile and the largest bin nearby.
    // MEASURED ratios 0.80 and 0.41; the bounds are the property (1), not the
    // measured values, since the emission bin is part of the noise there.
    within("emission bin / 99th percentile", at_emission / p99, 1.0);
    within(
        "emission bin / largest bin within 20",
        at_emission / near_max,
        1.0,
    );
}

#[test]
fn bad_scenarios_name_the_field() {
    let e = Scenario::from_toml("[setup]\nheight = -1.0\n", "x.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("`setup.height`"), "{e}");
    let e = Scenario::from_toml("[numerics]\nh = 0.0\n", "x.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("`numerics.h`"), "{e}");
    let e = Scenario::from_toml("[setup]\nheigth = 1.0\n", "x.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("heigth") && e.contains("x.toml"), "{e}");
    let e = Scenario::from_toml("[fluid]\npi2 = -3.0\n", "x.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("`pi2`"), "{e}");
    let e = Scenario::from_toml("[numerics]\nlanding = \"bounce\"\n", "x.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("bounce"), "{e}");
    for (toml, field) in [
        (
            "[numerics]\ntop_fraction = 9.0\n",
            "`numerics.top_fraction`",
        ),
        (
            "[numerics]\ntop_fraction = 0.0\n",
            "`numerics.top_fraction`",
        ),
        ("[ramp]\ngamma_start = nan\n", "`ramp.gamma_start`"),
        ("[numerics]\njitter = -1e-6\n", "`numerics.jitter`"),
    ] {
        let e = Scenario::from_toml(toml, "x.toml").unwrap_err().to_string();
        assert!(e.contains(field), "{toml}: {e}");
    }
}

/// Write `toml` to a scenario file in a fresh temporary directory, run
/// `stitch run` on it into `DIR/out`; returns (directory, out, exit code).
fn run_scenario_cli(tag: &str, toml: &str) -> (std::path::PathBuf, std::path::PathBuf, i32) {
    let dir = std::env::temp_dir().join(format!("stitch-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cfg = dir.join("s.toml");
    std::fs::write(&cfg, toml).unwrap();
    let out = dir.join("out");
    let code = common::stitch([
        "run",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    (dir, out, code)
}

#[test]
fn run_writes_records_snapshots_and_plots() {
    let (dir, out, code) = run_scenario_cli(
        "run",
        "[setup]\nheight = 0.5\nduration = 60.0\n[output]\nsnapshot_every = 20.0\ncheckpoint_every = 30.0\n",
    );
    assert_eq!(code, 0);
    let cfg = dir.join("s.toml");
    for f in [
        "contact.csv",
        "contact.npy",
        "summary.json",
        "thread.pvd",
        "thread_000000.vtp",
        "checkpoint.json",
        "thread.png",
        "contact.png",
        "trace.png",
        "config.toml",
    ] {
        assert!(out.join(f).exists(), "missing {f}");
    }
    let rec = stitch::analysis::ContactRecord::read_csv(out.join("contact.csv")).unwrap();
    assert!(rec.len() > 100);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(s["stitch_version"].is_string() && s["config"]["setup"]["height"] == 0.5);
    // A bad config: one line, exit code 2.
    std::fs::write(&cfg, "[setup]\nduration = -5.0\n").unwrap();
    assert_eq!(
        common::stitch(["run", cfg.to_str().unwrap(), "--out", out.to_str().unwrap()]),
        2
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_failing_step_stops_the_run_and_keeps_the_outputs() {
    // A speed limit the falling thread exceeds after a few steps: a "runaway".
    let (dir, out, code) = run_scenario_cli(
        "fail",
        "[setup]\nheight = 0.5\nduration = 50.0\n[numerics]\nmax_speed = 0.05\n[output]\nsnapshot_every = 1.0\ncheckpoint_every = 1.0\n",
    );
    assert_eq!(code, 2);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let f = s["stats"]["failure"].as_str().expect("failure recorded");
    assert!(f.contains("runaway") && f.contains("t = "), "{f}");
    assert!(
        out.join("contact.csv").exists()
            && out.join("thread.png").exists()
            && out.join("thread.pvd").exists()
    );
    let cp = stitch::sim::checkpoint::load(&out.join("checkpoint.json")).unwrap();
    assert!(
        cp.time > 0.0 && cp.thread.check().is_ok(),
        "last good checkpoint"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn coil_ramp_writes_both_directions() {
    let out = std::env::temp_dir().join(format!("stitch-coil-{}", std::process::id()));
    let o = out.to_str().unwrap();
    let args = [
        "coil",
        "--pi3",
        "0",
        "--from",
        "0.45",
        "--to",
        "0.5",
        "--rate",
        "1e-3",
        "--settle",
        "300",
        "--out",
        o,
        "--quiet",
        "--branches",
        "sequential",
    ];
    assert_eq!(common::stitch(args), 0);
    let csv = std::fs::read_to_string(out.join("coiling.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("h,omega,radius,a1,direction"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(
        rows.iter().any(|r| r[4] == "up") && rows.iter().any(|r| r[4] == "down"),
        "{csv}"
    );
    // Omega on the coiling curve at H^ = 0.45–0.5 (after a short settle of 300).
    // MEASURED 0.296 .. 0.344 (the steady value at 0.5 is 0.3735; the ramp lags),
    // bracket 5% wider.
    for r in &rows {
        let omega: f64 = r[1].parse().unwrap();
        between(
            &format!("coil ramp Omega at H^ = {}", r[0]),
            omega,
            0.28,
            0.36,
        );
    }
    assert!(out.join("coiling.png").exists() && out.join("summary.json").exists());
    // from >= to is a one-line error.
    let bad = [
        "coil", "--pi3", "0", "--from", "0.5", "--to", "0.4", "--out", o, "--quiet",
    ];
    assert_eq!(common::stitch(bad), 2);
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn parallel_branches_keep_the_up_ramp_and_do_not_depend_on_the_threads() {
    let base = std::env::temp_dir().join(format!("stitch-coil-par-{}", std::process::id()));
    let csv = |tag: &str, extra: &[&str]| {
        let out = base.join(tag);
        let o = out.to_str().unwrap();
        let mut args = vec![
            "coil", "--pi3", "0", "--from", "0.45", "--to", "0.5", "--rate", "1e-3", "--settle",
            "300", "--out", o, "--quiet",
        ];
        args.extend_from_slice(extra);
        assert_eq!(common::stitch(args), 0, "{tag}");
        std::fs::read_to_string(out.join("coiling.csv")).unwrap()
    };
    let seq = csv("seq", &["--branches", "sequential"]);
    let one = csv("one", &["--jobs", "1"]);
    let two = csv("two", &["--jobs", "2"]);
    assert_eq!(one, two, "the threads change the curve");
    let rows = |t: &str, dir: &str| -> Vec<String> {
        t.lines()
            .filter(|l| l.ends_with(&format!(",{dir}")))
            .map(String::from)
            .collect()
    };
    assert_eq!(rows(&seq, "up"), rows(&two, "up"), "the up ramp changed");
    let (ds, dp) = (rows(&seq, "down"), rows(&two, "down"));
    assert!(!dp.is_empty() && dp.len() == ds.len(), "{seq}\n{two}");
    // The down ramps start from different states at the top: the end of this fast
    // up ramp (1e-3 per time unit), which lags the coil, or the pass up held 200 time
    // units, which settles it. The first parallel row is then the steady coil at
    // H^ = 0.5 (0.3735, a held run; docs/validation.md, Steady-coiling curve):
    // MEASURED 0.3707 (-0.75%; the sequential ramp's 0.2979), bracket 1.5%.
    let w = |l: &str| l.split(',').nth(1).unwrap().parse::<f64>().unwrap();
    let first = w(&dp[0]);
    assert!((first / 0.3735 - 1.0).abs() < 0.015, "{}", dp[0]);
    assert!(w(&ds[0]) < 0.9 * first, "{}", ds[0]);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(base.join("two/summary.json")).unwrap())
            .unwrap();
    assert_eq!(s["branches"], "parallel");
    assert_eq!(s["threads"], 2);
    assert!(s["pass_steps"].as_u64().unwrap() > 2000 && s["cpu_seconds"].as_f64().unwrap() > 0.0);
    assert!(
        base.join("two/contact_down.npy").exists() && !base.join("seq/contact_down.npy").exists()
    );
    std::fs::remove_dir_all(&base).ok();
}

#[test]
fn a_tiny_seeded_jitter_breaks_the_symmetry_of_a_straight_start() {
    // Exactly vertical start (no perturbation): without a disturbance the symmetric
    // state persists; a 1e-6 nozzle jitter lets it coil.
    let mut spread = Vec::new();
    for jitter in [0.0, 1e-6] {
        let sc = Scenario::from_toml(
            &format!("[setup]\nheight = 0.5\n[setup.start]\nperturbation = 0.0\n[numerics]\njitter = {jitter}\n"),
            "test",
        )
        .unwrap();
        let mut sim = sc.build().unwrap();
        // The symmetric thread only compresses at the bottom until its edges
        // collapse (a non-positive pivot, docs/model.md, Time step): stop there.
        let mut r: f64 = 0.0;
        for _ in 0..6000 {
            if sim.step().is_err() {
                break;
            }
            if let Some(c) = sim.contact() {
                r = r.max((c.point.x().powi(2) + c.point.y().powi(2)).sqrt());
            }
        }
        spread.push(r);
    }
    eprintln!(
        "contact excursion: no jitter {:e}, jitter 1e-6 {:e}",
        spread[0], spread[1]
    );
    // MEASURED: 0 exactly (the symmetric state is exact), and 0.276 with the
    // jitter (the coil's transient excursion, 0.379 with 0.2's implicit Euler and
    // roll-back; a coil of radius 0.043 needs > 0.04); bracket +-20%.
    within("contact excursion without jitter", spread[0], 1e-12);
    between("contact excursion with jitter 1e-6", spread[1], 0.22, 0.33);
}

#[test]
fn surface_tension_can_be_ramped_up() {
    let sc = Scenario::from_toml(
        "[setup]\nheight = 0.5\nduration = 10.0\n[ramp]\ngamma_rate = 1e-3\ngamma_max = 5e-3\n[output]\nsnapshot_every = 0.0\n",
        "test",
    )
    .unwrap();
    let res = runner::run(&sc, None).unwrap();
    assert!(res.stats.failure.is_none());
    assert_eq!(res.sim.model.gamma, 5e-3, "gamma ramped up to gamma_max");
    // A delayed ramp starts at gamma_start: 5 time units at 1e-3 by t = 10.
    let sc = Scenario::from_toml(
        "[setup]\nheight = 0.5\nduration = 10.0\n[ramp]\ngamma_rate = 1e-3\ngamma_max = 1.0\ngamma_start = 5.0\n[output]\nsnapshot_every = 0.0\n",
        "test",
    )
    .unwrap();
    let res = runner::run(&sc, None).unwrap();
    // MEASURED exact (the ramp lands on 5e-3 to the last bit); bound a few
    // roundings of 5e-3.
    within(
        "delayed gamma ramp: |gamma(10) - 5e-3|",
        (res.sim.model.gamma - 5e-3).abs(),
        1e-17,
    );
    let e = Scenario::from_toml("[ramp]\ngamma_rate = -1.0\n", "x.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("`ramp.gamma_rate`"), "{e}");
}

/// `stitch coil --pi3 P > 0` starts vertical with surface tension by default; with
/// `--defer-gamma` it settles without it and switches it on between t = 500 and 800.
/// The summary records which.
#[test]
fn coil_with_surface_tension_starts_vertical_or_deferred() {
    let out = std::env::temp_dir().join(format!("stitch-coil184-{}", std::process::id()));
    let o = out.to_str().unwrap();
    let summary = || -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
    };
    let base = [
        "coil", "--pi3", "1.84", "--from", "0.45", "--to", "0.47", "--rate", "1e-3", "--settle",
        "1000", "--out", o, "--quiet",
    ];
    assert_eq!(common::stitch(base), 0);
    let s = summary();
    assert_eq!(s["config"]["fluid"]["pi3"].as_f64(), Some(1.84));
    assert!(s["ramp"]["settle_gamma"].is_null(), "{}", s["ramp"]);
    assert!(s["points"].as_u64().unwrap() > 0, "{}", s["points"]);
    let mut deferred = base.to_vec();
    deferred.push("--defer-gamma");
    assert_eq!(common::stitch(deferred.clone()), 0);
    let g = summary()["ramp"]["settle_gamma"].clone();
    let g = g.as_array().unwrap();
    assert_eq!(g[0].as_f64(), Some(500.0));
    // gamma^ of Pi3 = 1.84 at the default Pi1, Pi2 (MEASURED 1.20257750e-3).
    within(
        "settle gamma target, relative to 1.2025775e-3",
        (g[2].as_f64().unwrap() / 1.2025775e-3 - 1.0).abs(),
        1e-7,
    );
    // A deferred start must settle longer than its ramp's end (800).
    deferred[10] = "500";
    assert_eq!(common::stitch(deferred), 2);
    std::fs::remove_dir_all(&out).ok();
}

/// A thread dragged by a fast belt (H^ = 1, V^ = 0.15, jitter 1e-6) with extra
/// `[numerics]` lines.
fn dragged(extra: &str) -> Simulation {
    Scenario::from_toml(
        &format!(
            "[setup]\nheight = 1.0\nbelt_speed = 0.15\nduration = 1.0\n[numerics]\n\
             jitter = 1e-6\n{extra}\n[output]\nsnapshot_every = 0.0\n"
        ),
        "test",
    )
    .unwrap()
    .build()
    .unwrap()
}

/// Advance `sim` by `duration`: the contact samples `(t, x)` and the emission rate
/// counted at the nozzle meanwhile (rad per time unit).
fn emitting(sim: &mut Simulation, duration: f64) -> (Vec<f64>, Vec<f64>, f64) {
    let e0 = sim.nozzle.emissions;
    let (t, x, _) = advance(sim, duration);
    let w_e = 2.0 * std::f64::consts::PI * (sim.nozzle.emissions - e0) as f64 / duration;
    (t, x, w_e)
}

/// A thread dragged by a fast belt (H^ = 1, V^ = 0.15) is a catenary whose contact
/// point ripples at the emission frequency (the emission rate counted at the
/// nozzle, 2.62 with the defaults: the inflow edge's lower end moves faster than the
/// exit speed U0, so it is not 2 pi U0 / l_e = 2.09). The ripple is a numerical
/// artefact, and what matters is that it converges away: halving the emission
/// length (the nominal edge lengths kept) moves the emission frequency to 4.66 and
/// must cut the ripple at least 3x. MEASURED over t = 1500–2100: 1.38e-3 with the
/// defaults, 1.0e-4 with l_e / 2 (14x). It still grows at t = 2400 (the default's,
/// in 300-unit windows: 1.2e-3, 1.6e-3, 1.8e-3 from t = 1500, 1800, 2100; with
/// l_e / 2 4.5e-5, 1.8e-4, 2.9e-4: the ratio falls to 6x; `cargo run --release
/// --example dragged_ripple` prints the windows). It is born in the last few
/// hundredths above the belt, where the mesh pattern of each emitted edge's
/// descendants lands (`examples/ripple_probe.rs`), not carried down from the nozzle.
///
/// The test does not require a ripple: if a change of the numerics cures it, both
/// amplitudes fall to the noise of the measurement, and the halved run need only
/// stay below `FLOOR` (5e-5, half its measured amplitude: a cure must remove it).
#[test]
fn the_emission_ripple_of_a_dragged_thread_shrinks_with_the_emission_length() {
    const FLOOR: f64 = 5e-5;
    let amp = |extra: &str| {
        let mut sim = dragged(extra);
        advance(&mut sim, 1500.0);
        let (t, x, w_e) = emitting(&mut sim, 600.0);
        // The contact point exists throughout and lies downstream (the belt drags).
        assert!(
            t.len() > 5000 && x.iter().all(|&v| v > 0.0),
            "contact record"
        );
        (w_e, amplitude_near(&t, &x, w_e))
    };
    let (w1, a1) = amp("");
    let (w2, a2) = amp("emission_length = 0.00125\nl_far = 0.005");
    eprintln!("emission ripple: {a1:.3e} at {w1:.3}; emission length / 2: {a2:.3e} at {w2:.3}");
    between("emission frequency ratio (l_e halved)", w2 / w1, 1.7, 1.85);
    within(
        "emission ripple with l_e / 2, against max(ripple / 3, floor)",
        a2 / (a1 / 3.0).max(FLOOR),
        1.0,
    );
}

/// At H^ = 1.3 the lower coiling branch is a clean circle. Reached by
/// raising the nozzle from H^ = 1.0 (a vertical start at 1.3 may land on either
/// branch), then held: radius scatter below 2% in every 10-period window. MEASURED
/// over the last 800 time units (28 windows): Omega 1.1509, R 0.1028, scatter 1.24%
/// on average, 1.29% at most (2.1% and 2.9% with the greedy roll-back of 0.1.0; 5.5%
/// with `top_fraction` = 1 as well, whose emission disturbance fed a slow
/// modulation of the coil).
#[test]
fn the_lower_branch_at_h_1_3_is_a_clean_circle() {
    let sc = Scenario::from_toml(
        "[setup]\nheight = 1.0\nduration = 2355.0\n[ramp]\nheight_rate = 1.2739e-4\n\
         [output]\nsnapshot_every = 0.0\ncheckpoint_every = 0.0\n",
        "test",
    )
    .unwrap();
    let mut sim = runner::run(&sc, None).unwrap().sim;
    assert!((sim.height() - 1.3).abs() < 1e-3, "{}", sim.height());
    sim.nozzle.velocity = stitch::math::Vec3::ZERO;
    advance(&mut sim, 300.0);
    let (t, x, y) = advance(&mut sim, 800.0);
    let m = coil::measure(&t, &x, &y).expect("a coil");
    assert!(
        m.omega > 1.1 && m.omega < 1.2,
        "lower branch: omega {}",
        m.omega
    );
    let scatters = coil::window_scatters(&t, &x, &y, m.omega, 10.0, sim.numerics.h)
        .expect("a coil in every 10-period window");
    let mean = scatters.iter().sum::<f64>() / scatters.len() as f64;
    let max = scatters.iter().cloned().fold(0.0, f64::max);
    eprintln!(
        "H = 1.3 lower branch: omega {:.4}, R {:.4}, scatter mean {mean:.4}, max {max:.4} over {} windows",
        m.omega,
        m.radius,
        scatters.len()
    );
    // MEASURED 1.29% at most (bound x1.5; the coil's requirement is 5%).
    within(
        "H = 1.3 lower branch: largest 10-period radius scatter",
        max,
        0.02,
    );
}
