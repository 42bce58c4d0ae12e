//! No option is silently ignored: every option that would do nothing is refused
//! through the binary with exit code 2 and one line naming the field, and the options
//! a restart honours act.

mod common;

use std::path::{Path, PathBuf};

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stitch-options-{tag}-{}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `stitch run` on `toml` (written to `dir/NAME.toml`) into `dir/NAME`.
fn run_scenario(dir: &Path, name: &str, toml: &str) -> (i32, String) {
    let cfg = dir.join(format!("{name}.toml"));
    std::fs::write(&cfg, toml).unwrap();
    let out = dir.join(name);
    common::run_stitch([
        "run",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ])
}

/// Exit code 2 and a single line naming `field`.
fn assert_refused(what: &str, (code, err): (i32, String), field: &str) {
    assert_eq!(code, 2, "{what}: exit code {code}, stderr {err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{what}: not one line: {err}");
    assert!(
        lines[0].starts_with("error: ") && lines[0].contains(&format!("`{field}`")),
        "{what}: the message does not name `{field}`: {err}"
    );
}

const SWEEP: &str = "name = \"t\"\nsettle = 10.0\n[base.output]\nsnapshot_every = 0.0\n\
    [[ramps]]\nvary = \"h\"\nat = [0.02]\nfrom = 0.5\nto = 0.51\nrate = 1e-3\n";

#[test]
fn a_sweep_refuses_the_base_options_its_jobs_set() {
    let dir = tmp("sweep");
    for (extra, field) in [
        ("[base.setup]\nheight = 0.7\n", "base.setup.height"),
        ("[base.setup]\nbelt_speed = 0.01\n", "base.setup.belt_speed"),
        ("[base.setup]\nduration = 50.0\n", "base.setup.duration"),
        ("[base.ramp]\nheight_rate = 1e-4\n", "base.ramp.height_rate"),
        ("[base.ramp]\nbelt_rate = 1e-4\n", "base.ramp.belt_rate"),
        ("[base.ramp]\ngamma_rate = 1e-6\n", "base.ramp.gamma_rate"),
        ("[base.ramp]\ngamma_max = 1e-3\n", "base.ramp.gamma_max"),
        ("[base.ramp]\ngamma_start = 5.0\n", "base.ramp.gamma_start"),
    ] {
        let cfg = dir.join("s.toml");
        // The [base.*] tables go before the [[ramps]] array.
        let text = SWEEP.replacen("[base.output]", &format!("{extra}[base.output]"), 1);
        std::fs::write(&cfg, &text).unwrap();
        let out = dir.join("out");
        let r = common::run_stitch([
            "sweep",
            cfg.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ]);
        assert_refused(extra, r, field);
        assert!(!out.join("jobs").exists(), "{extra}: nothing run");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn fluid_and_ramp_options_without_effect_are_refused() {
    let dir = tmp("fluid-ramp");
    let physical = "physical = { nu = 0.0277, rho = 1000.0, gamma = 0.0215, \
                    diameter = 0.008, flow_rate = 2.7e-8, g = 9.81 }";
    for (tables, field) in [
        (format!("[fluid]\npi1 = 500.0\n{physical}"), "fluid.pi1"),
        (format!("[fluid]\npi3 = 1.84\n{physical}"), "fluid.pi3"),
        ("[ramp]\ngamma_max = 1e-3".into(), "ramp.gamma_max"),
        ("[ramp]\ngamma_start = 5.0".into(), "ramp.gamma_start"),
        ("[ramp]\ngamma_rate = 1e-5".into(), "ramp.gamma_max"),
    ] {
        let toml = format!("[setup]\nheight = 0.5\nduration = 1.0\n{tables}\n");
        assert_refused(&tables, run_scenario(&dir, "bad", &toml), field);
    }
    // The physical fluid alone is read.
    let toml = format!("[setup]\nheight = 0.5\nduration = 0.5\n[fluid]\n{physical}\n");
    let (code, err) = run_scenario(&dir, "physical", &toml);
    assert_eq!(code, 0, "{err}");
    // A sweep's settle_gamma_start needs its rate.
    let cfg = dir.join("s.toml");
    std::fs::write(
        &cfg,
        SWEEP.replacen(
            "settle = 10.0",
            "settle = 10.0\nsettle_gamma_start = 5.0",
            1,
        ),
    )
    .unwrap();
    let r = common::run_stitch([
        "sweep",
        cfg.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
        "--quiet",
    ]);
    assert_refused("settle_gamma_start", r, "settle_gamma_start");
    // ... and its rate a fluid with surface tension.
    std::fs::write(
        &cfg,
        SWEEP.replacen(
            "settle = 10.0",
            "settle = 10.0\nsettle_gamma_rate = 1e-4",
            1,
        ),
    )
    .unwrap();
    let r = common::run_stitch([
        "sweep",
        cfg.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
        "--quiet",
    ]);
    assert_refused("settle_gamma_rate", r, "settle_gamma_rate");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn options_without_effect_are_refused() {
    let dir = tmp("numerics");
    for (numerics, field) in [
        (
            "landing = \"project\"\ncapture = \"stop\"",
            "numerics.capture",
        ),
        (
            "landing = \"project\"\nmax_captures = 2",
            "numerics.max_captures",
        ),
        (
            "landing = \"project\"\nmax_halvings = 3",
            "numerics.max_halvings",
        ),
        ("max_halvings = 21", "numerics.max_halvings"),
        ("twist_factor = 1e-2", "numerics.twist_factor"),
        (
            "twist = \"free\"\ntwist_factor = 1e-2",
            "numerics.twist_factor",
        ),
        ("spin_penalty = 1e-3", "numerics.spin_penalty"),
        ("twist = \"compliant\"", "numerics.twist"),
        (
            "twist = \"free\"\nspin_penalty = 0.0",
            "numerics.spin_penalty",
        ),
        // With the default lengths the nominal length is uniform: decay does nothing.
        ("decay = 0.2", "numerics.decay"),
        (
            "l_far = 0.004\nl_near = 0.004\ndecay = 0.2",
            "numerics.decay",
        ),
        (
            "twist = \"reduced\"\nspin_penalty = 1e-3",
            "numerics.spin_penalty",
        ),
        (
            "twist = \"reduced\"\ntwist_factor = -1.0",
            "numerics.twist_factor",
        ),
        (
            "[numerics.refine]\nl_far = 0.01\nl_near = 0.005\ndecay = 0.1",
            "numerics.refine",
        ),
        ("substep_margin = 1.0", "numerics.substep_margin"),
        ("substep_margin = -0.1", "numerics.substep_margin"),
        // An unknown rate: the parse error at its line lists the accepted ones.
        ("substep_rate = \"length\"", "captures` or `landed_length"),
        (
            "landings_per_substep = 0.0\nsubstep_rate = \"landed_length\"",
            "numerics.substep_rate",
        ),
        (
            "landings_per_substep = 0.0\nsubstep_margin = 0.1",
            "numerics.substep_margin",
        ),
    ] {
        let toml = format!("[setup]\nheight = 0.5\nduration = 1.0\n[numerics]\n{numerics}\n");
        assert_refused(numerics, run_scenario(&dir, "bad", &toml), field);
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The twisting models are distinct and reach the simulation: `reduced` with its
/// factor, `free` (the paper's twist-compliant thread) with no modulus and its spin
/// regulariser; and a non-uniform nominal length takes its `decay`.
#[test]
fn the_twisting_models_reach_the_simulation() {
    let dir = tmp("twist");
    for (numerics, factor, penalty) in [
        ("", 1.0, 0.0),
        ("twist = \"reduced\"", 1e-3, 0.0),
        ("twist = \"reduced\"\ntwist_factor = 1e-2", 1e-2, 0.0),
        ("twist = \"free\"", 0.0, 1e-3),
        ("twist = \"free\"\nspin_penalty = 5e-3", 0.0, 5e-3),
    ] {
        let toml = format!(
            "[setup]\nheight = 0.5\nduration = 2.0\n[numerics]\n{numerics}\n\
             [output]\nsnapshot_every = 0.0\n"
        );
        let (code, err) = run_scenario(&dir, "twist", &toml);
        assert_eq!(code, 0, "{numerics}: {err}");
        let cp = stitch::sim::checkpoint::load(&dir.join("twist/checkpoint.json")).unwrap();
        assert_eq!(
            (cp.model.twist_factor, cp.model.spin_penalty),
            (factor, penalty),
            "{numerics}"
        );
        assert_eq!(cp.numerics, {
            let mut n: stitch::sim::Numerics = toml::from_str(numerics).expect("the table parses");
            n.resolve(cp.nozzle.area());
            n
        });
    }
    let toml = "[setup]\nheight = 0.5\nduration = 1.0\n[numerics]\nl_far = 0.01\ndecay = 0.05\n\
                [output]\nsnapshot_every = 0.0\n";
    let (code, err) = run_scenario(&dir, "decay", toml);
    assert_eq!(code, 0, "{err}");
    let cp = stitch::sim::checkpoint::load(&dir.join("decay/checkpoint.json")).unwrap();
    let p = cp.numerics.refine_profile();
    assert_eq!((p.l_far, p.l_near, p.decay), (0.01, 0.005, 0.05));
    std::fs::remove_dir_all(&dir).ok();
}

/// From a checkpoint: `[fluid]` must be the checkpoint's, so must the height and the
/// belt speed; `[setup.start]` is refused; `[numerics]` is honoured.
#[test]
fn a_restart_checks_the_fluid_refuses_a_start_and_honours_the_numerics() {
    let dir = tmp("restart");
    let first = "[fluid]\npi1 = 610.0\n[setup]\nheight = 0.5\nbelt_speed = 0.01\nduration = 5.0\n\
                 [output]\nsnapshot_every = 0.0\n";
    let (code, err) = run_scenario(&dir, "first", first);
    assert_eq!(code, 0, "{err}");
    let cp = dir.join("first/checkpoint.json");
    let restart = |extra: &str, setup: &str| {
        format!(
            "{extra}\n[setup]\ncheckpoint = \"{}\"\nduration = 2.0\n{setup}\n\
             [output]\nsnapshot_every = 0.0\n",
            cp.display()
        )
    };
    let at = "height = 0.5\nbelt_speed = 0.01";
    for (extra, setup, field) in [
        ("[fluid]\npi1 = 500.0", at, "fluid"),
        ("[fluid]\npi3 = 1.84", at, "fluid"),
        ("", "height = 0.6\nbelt_speed = 0.01", "setup.height"),
        ("", "height = 0.5", "setup.belt_speed"),
        (
            "",
            "height = 0.5\nbelt_speed = 0.01\n[setup.start]\nsegments = 100",
            "setup.start",
        ),
        (
            "[numerics]\nemission_length = 0.005",
            at,
            "numerics.emission_length",
        ),
    ] {
        let r = run_scenario(&dir, "restart", &restart(extra, setup));
        assert_refused(&format!("{extra} {setup}"), r, field);
    }
    // Surface tension may change on a restart through a ramp.
    let ramped = restart(
        "[fluid]\npi3 = 1.84\n[ramp]\ngamma_rate = 1e-5\ngamma_max = 1.2e-3",
        at,
    );
    let (code, err) = run_scenario(&dir, "ramped", &ramped);
    assert_eq!(code, 0, "{err}");
    // [numerics] applies: another time step and landing method.
    let (code, err) = run_scenario(
        &dir,
        "finer",
        &restart("[numerics]\nh = 0.05\nlanding = \"project\"", at),
    );
    assert_eq!(code, 0, "{err}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("finer/summary.json")).unwrap())
            .unwrap();
    assert_eq!(s["stats"]["steps"], 40, "2.0 time units of h = 0.05");
    let end = stitch::sim::checkpoint::load(&dir.join("finer/checkpoint.json")).unwrap();
    assert_eq!(end.numerics.h, 0.05);
    assert_eq!(end.numerics.landing, stitch::sim::Landing::Project);
    assert!((end.time - 7.0).abs() < 1e-9, "{}", end.time);
    std::fs::remove_dir_all(&dir).ok();
}

/// A restart with the first run's `[numerics]` continues it bit for bit: 5 + 2 time
/// units from the checkpoint end on the state of 7 time units in one run.
#[test]
fn a_restart_with_the_same_numerics_continues_bit_for_bit() {
    let dir = tmp("continue");
    let scenario = |duration: f64, setup: &str| {
        format!(
            "[setup]\nheight = 0.5\nbelt_speed = 0.01\nduration = {duration:.1}\n{setup}\n\
             [numerics]\njitter = 1e-6\nseed = 7\nlanding = \"roll_back\"\nmax_captures = 2\n\
             [output]\nsnapshot_every = 0.0\n"
        )
    };
    let (code, err) = run_scenario(&dir, "whole", &scenario(7.0, ""));
    assert_eq!(code, 0, "{err}");
    let (code, err) = run_scenario(&dir, "first", &scenario(5.0, ""));
    assert_eq!(code, 0, "{err}");
    let cp = dir.join("first/checkpoint.json");
    let (code, err) = run_scenario(
        &dir,
        "second",
        &scenario(2.0, &format!("checkpoint = \"{}\"", cp.display())),
    );
    assert_eq!(code, 0, "{err}");
    let load = |name: &str| {
        stitch::sim::checkpoint::load(&dir.join(format!("{name}/checkpoint.json"))).unwrap()
    };
    let (whole, second) = (load("whole"), load("second"));
    assert_eq!(whole.time, second.time);
    assert_eq!(whole.thread.pos, second.thread.pos);
    assert_eq!(whole.thread.vel, second.thread.vel);
    assert_eq!(whole.numerics, second.numerics);
    std::fs::remove_dir_all(&dir).ok();
}

/// A checkpoint written before 0.3 (nominal lengths in `numerics.refine`; no
/// emission length, `top_fraction`, twist or capillary fields in its numerics; no
/// vertex identities) loads with numerics that describe its state.
#[test]
fn a_checkpoint_written_before_0_3_loads_with_the_numerics_of_its_state() {
    let dir = tmp("old-checkpoint");
    let toml = "[setup]\nheight = 0.5\nduration = 1.0\n\
                [numerics]\nemission_length = 0.003\ntop_fraction = 2.0\n\
                twist = \"reduced\"\ntwist_factor = 0.01\ncapillary = \"explicit\"\n\
                [output]\nsnapshot_every = 0.0\n";
    let (code, err) = run_scenario(&dir, "new", toml);
    assert_eq!(code, 0, "{err}");
    let path = dir.join("new/checkpoint.json");
    let sim = stitch::sim::checkpoint::load(&path).unwrap();
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let n = v["numerics"].as_object_mut().unwrap();
    let refine = serde_json::json!({
        "l_far": n.remove("l_far").unwrap(),
        "l_near": n.remove("l_near").unwrap(),
        "decay": n.remove("decay").unwrap(),
        "min_volume": n.remove("min_volume").unwrap(),
    });
    for k in [
        "emission_length",
        "top_fraction",
        "twist",
        "twist_factor",
        "capillary",
        "scheme",
        "landings_per_substep",
        "max_substeps",
    ] {
        n.remove(k);
    }
    n.insert("refine".into(), refine);
    let t = v["thread"].as_object_mut().unwrap();
    t.remove("id");
    t.remove("next_id");
    let old = dir.join("old.json");
    std::fs::write(&old, v.to_string()).unwrap();
    let back = stitch::sim::checkpoint::load(&old).unwrap();
    // Before 0.3 every run stepped by implicit Euler without sub-steps.
    let mut expected = sim.numerics.clone();
    expected.scheme = stitch::sim::Scheme::Euler;
    expected.landings_per_substep = 0.0;
    assert_eq!(back.numerics, expected);
    assert_eq!(
        (back.numerics.emission_length, back.numerics.top_fraction),
        (0.003, 2.0)
    );
    assert_eq!(back.numerics.twist, stitch::model::Twist::Reduced);
    assert_eq!(back.numerics.twist_factor, Some(0.01));
    assert_eq!(back.thread.pos, sim.thread.pos);
    let nv = back.thread.n_vertices() as u64;
    assert_eq!(back.thread.id, (0..nv).collect::<Vec<_>>());
    std::fs::remove_dir_all(&dir).ok();
}
