//! Checks of a checkpoint read from disk, so that a damaged, truncated or hand-edited
//! file is refused with one message naming the field instead of failing (or
//! panicking) later inside a step.
//!
//! What is checked, in this order (the first problem found is reported):
//!
//! 1. **Array lengths** of the thread: at least [`MIN_VERTICES`] vertices (the
//!    nozzle's [`Nozzle::FIRST_FREE`] vertices and one free vertex below them: the
//!    inflow edge needs a lower end), `vel`, `lag` and `landed` one entry per vertex,
//!    `vol`, `spin`, `born` one per edge; `id` one per vertex or empty.
//! 2. **Values**: every position, velocity, spin and Lagrangian coordinate finite;
//!    every edge volume and length positive; no nozzle vertex landed; vertex
//!    identities distinct and below `next_id`.
//! 3. **Model, nozzle and belt**: positive viscosity, density, nozzle diameter,
//!    ejection speed and emission length, a nozzle exit above the belt,
//!    non-negative surface tension, twisting factor, spin regulariser (not both zero:
//!    the spins would be undetermined) and emitted and deposited volumes, finite
//!    gravity, velocities and belt speed, `top_fraction` in `(0, 8]`.
//! 4. **Numerics**: the rules of a scenario's `[numerics]` table
//!    ([`Numerics::validate`](crate::sim::Numerics::validate)), and a positive
//!    `l_far` (a checkpoint holds the resolved value).
//! 5. **Time**: finite and not negative.
//!
//! One repair is made rather than refused: a checkpoint without `thread.landed` (a
//! hand-made file; stitch always writes it) gets the vertices lying on the belt
//! (`z <= 0`, below the nozzle) as landed, which is what a run's own checkpoints
//! hold (landed vertices are put at `z = 0` exactly and move with the belt).

use super::super::Simulation;
use crate::bc::Nozzle;
use crate::math::Vec3;

/// Fewest vertices a checkpoint's thread may have: the nozzle's two and the lower
/// end of the inflow edge.
pub const MIN_VERTICES: usize = Nozzle::FIRST_FREE + 1;

/// Largest `nozzle.top_fraction` (as `numerics.top_fraction` of a scenario).
const MAX_TOP_FRACTION: f64 = 8.0;

/// Make the one repair described in the module doc (a missing `thread.landed`),
/// then check `sim`: `Err` holds the first problem found, naming the field
/// (`thread.vol has 47 entries, expected 50`).
pub fn check(sim: &mut Simulation) -> Result<(), String> {
    lengths(sim)?;
    fill_landed(sim);
    thread_values(sim)?;
    model(sim)?;
    nozzle_and_belt(sim)?;
    numerics(sim)?;
    history(sim)?;
    if !(sim.time.is_finite() && sim.time >= 0.0) {
        return Err(format!("time must be finite and >= 0, got {}", sim.time));
    }
    Ok(())
}

/// Step 1 of the module doc.
fn lengths(sim: &Simulation) -> Result<(), String> {
    let th = &sim.thread;
    let n = th.n_vertices();
    if n < MIN_VERTICES {
        return Err(format!(
            "thread.pos has {n} vertices, at least {MIN_VERTICES} are needed (the nozzle \
             holds {} and the inflow edge needs a lower end)",
            Nozzle::FIRST_FREE
        ));
    }
    let per_vertex = [
        ("vel", th.vel.len()),
        ("lag", th.lag.len()),
        ("landed", th.landed.len()),
        ("id", th.id.len()),
    ];
    for (name, len) in per_vertex {
        // `landed` and `id` may be missing (empty): filled in by the load.
        let optional = matches!(name, "landed" | "id");
        if len != n && !(optional && len == 0) {
            return Err(format!(
                "thread.{name} has {len} entries, expected {n} (one per vertex of thread.pos)"
            ));
        }
    }
    for (name, len) in [
        ("vol", th.vol.len()),
        ("spin", th.spin.len()),
        ("born", th.born.len()),
    ] {
        if len != n - 1 {
            return Err(format!(
                "thread.{name} has {len} entries, expected {} (one per edge: thread.pos has \
                 {n} vertices)",
                n - 1
            ));
        }
    }
    Ok(())
}

/// The two-step scheme's history (docs/model.md, Time step): `thread.prev` empty (no
/// history: the next step is an implicit Euler step) or one entry per vertex with
/// finite values, and `h_prev` finite and >= 0 (0: none).
fn history(sim: &Simulation) -> Result<(), String> {
    let th = &sim.thread;
    let n = th.n_vertices();
    if !th.prev.is_empty() && th.prev.len() != n {
        return Err(format!(
            "thread.prev has {} entries, expected {n} (one per vertex of thread.pos) or none",
            th.prev.len()
        ));
    }
    first_bad(
        "prev",
        &th.prev,
        |p| {
            p.as_ref()
                .is_none_or(|p| p.pos.is_finite() && p.vel.is_finite())
        },
        "is not finite",
    )?;
    if !(sim.h_prev.is_finite() && sim.h_prev >= 0.0) {
        return Err(format!(
            "h_prev must be finite and >= 0, got {}",
            sim.h_prev
        ));
    }
    Ok(())
}

/// The repair of the module doc: a missing `thread.landed` from the heights.
fn fill_landed(sim: &mut Simulation) {
    let th = &mut sim.thread;
    if th.landed.is_empty() {
        th.landed = (0..th.n_vertices())
            .map(|i| i >= Nozzle::FIRST_FREE && th.pos[i].z() <= 0.0)
            .collect();
    }
}

/// The first entry of `v` failing `ok`, as `thread.NAME[i] = value`.
fn first_bad<T: std::fmt::Debug>(
    name: &str,
    v: &[T],
    ok: impl Fn(&T) -> bool,
    want: &str,
) -> Result<(), String> {
    match v.iter().position(|x| !ok(x)) {
        Some(i) => Err(format!("thread.{name}[{i}] = {:?} {want}", v[i])),
        None => Ok(()),
    }
}

/// Step 2 of the module doc.
fn thread_values(sim: &Simulation) -> Result<(), String> {
    let th = &sim.thread;
    let finite = "is not finite";
    first_bad("pos", &th.pos, |p: &Vec3| p.is_finite(), finite)?;
    first_bad("vel", &th.vel, |p: &Vec3| p.is_finite(), finite)?;
    first_bad("spin", &th.spin, |w: &f64| w.is_finite(), finite)?;
    first_bad("lag", &th.lag, |w: &f64| w.is_finite(), finite)?;
    first_bad(
        "vol",
        &th.vol,
        |v: &f64| v.is_finite() && *v > 0.0,
        "must be positive",
    )?;
    for (j, p) in th.pos.windows(2).enumerate() {
        let l = (p[1] - p[0]).norm();
        if !(l > 0.0 && l.is_finite()) {
            return Err(format!(
                "thread.pos[{j}] and thread.pos[{}] coincide: edge {j} has length {l}",
                j + 1
            ));
        }
    }
    if let Some(i) = (0..Nozzle::FIRST_FREE).find(|&i| th.landed[i]) {
        return Err(format!(
            "thread.landed[{i}] is true: the nozzle's vertices cannot lie on the belt"
        ));
    }
    if !th.id.is_empty() {
        if let Some(i) = th.id.iter().position(|&id| id >= th.next_id) {
            return Err(format!(
                "thread.id[{i}] = {} is not below thread.next_id = {}",
                th.id[i], th.next_id
            ));
        }
        let mut ids = th.id.clone();
        ids.sort_unstable();
        if let Some(w) = ids.windows(2).find(|w| w[0] == w[1]) {
            return Err(format!("thread.id holds {} twice", w[0]));
        }
    }
    Ok(())
}

/// `Err` naming `field` unless `v` is finite and positive.
fn positive(field: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!("{field} must be a positive number, got {v}"))
    }
}

/// `Err` naming `field` unless `v` is finite and not negative.
fn non_negative(field: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(format!("{field} must be >= 0, got {v}"))
    }
}

/// `Err` naming `field` unless every component of `v` is finite.
fn finite(field: &str, v: Vec3) -> Result<(), String> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(format!("{field} = {:?} is not finite", v.0))
    }
}

/// Step 3 of the module doc, the model.
fn model(sim: &Simulation) -> Result<(), String> {
    let m = &sim.model;
    positive("model.mu", m.mu)?;
    positive("model.rho", m.rho)?;
    non_negative("model.gamma", m.gamma)?;
    finite("model.gravity", m.gravity)?;
    non_negative("model.twist_factor", m.twist_factor)?;
    non_negative("model.spin_penalty", m.spin_penalty)?;
    if m.twist_factor == 0.0 && m.spin_penalty == 0.0 {
        return Err(
            "model.twist_factor and model.spin_penalty are both 0: the spins would be \
             undetermined"
                .into(),
        );
    }
    Ok(())
}

/// Step 3 of the module doc, the nozzle and the belt.
fn nozzle_and_belt(sim: &Simulation) -> Result<(), String> {
    let nz = &sim.nozzle;
    finite("nozzle.exit", nz.exit)?;
    positive("nozzle.exit[2] (the height above the belt)", nz.exit.z())?;
    finite("nozzle.velocity", nz.velocity)?;
    positive("nozzle.diameter", nz.diameter)?;
    positive("nozzle.u0", nz.u0)?;
    positive("nozzle.emission_length", nz.emission_length)?;
    positive("nozzle.top_fraction", nz.top_fraction)?;
    if nz.top_fraction > MAX_TOP_FRACTION {
        return Err(format!(
            "nozzle.top_fraction must be at most {MAX_TOP_FRACTION}, got {}",
            nz.top_fraction
        ));
    }
    non_negative("nozzle.emitted", nz.emitted)?;
    let b = &sim.belt;
    if !b.speed.is_finite() {
        return Err(format!("belt.speed = {} is not finite", b.speed));
    }
    non_negative("belt.deposited", b.deposited)
}

/// Step 4 of the module doc: the rules of a scenario's `[numerics]` table
/// ([`Numerics::validate`](crate::sim::Numerics::validate); the load has made the
/// emission length and `top_fraction` the nozzle's), and a resolved `l_far`.
fn numerics(sim: &Simulation) -> Result<(), String> {
    sim.numerics
        .validate()
        .map_err(|e| crate::error::chain(&e))?;
    positive("numerics.l_far", sim.numerics.l_far)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Model;
    use crate::sim::{Numerics, start};

    /// A change made to a loaded simulation.
    type Damage = dyn Fn(&mut Simulation);

    /// A thread fallen onto the belt from H^ = 0.5 (its lowest vertex landed).
    fn landed_sim() -> Simulation {
        let fluid = crate::units::Dimensionless::from_groups(crate::units::Groups {
            pi1: 610.0,
            pi2: 0.37,
            pi3: 0.0,
        })
        .unwrap();
        let mut sim = start::vertical(
            &fluid,
            0.5,
            0.1,
            &start::VerticalStart::default(),
            Numerics::default(),
            Model::default(),
        )
        .unwrap();
        for _ in 0..10 {
            sim.step().unwrap();
        }
        sim
    }

    #[test]
    fn a_missing_landed_list_is_rebuilt_as_the_run_had_it() {
        let sim = landed_sim();
        let landed = sim.thread.landed.clone();
        assert!(landed.iter().any(|&l| l), "some vertex has landed");
        let mut back = sim.clone();
        back.thread.landed.clear();
        check(&mut back).unwrap();
        assert_eq!(back.thread.landed, landed);
    }

    #[test]
    fn each_problem_names_its_field() {
        let base = landed_sim();
        let n = base.thread.n_vertices();
        let cases: [(&str, &Damage); 6] = [
            (
                &format!("thread.vol has {} entries, expected {}", n - 4, n - 1),
                &|s| s.thread.vol.truncate(s.thread.vol.len() - 3),
            ),
            ("thread.pos has 2 vertices, at least 3", &|s| {
                s.thread.truncate_after(1);
            }),
            ("thread.vol[7] = -1.0 must be positive", &|s| {
                s.thread.vol[7] = -1.0
            }),
            ("thread.pos[4] and thread.pos[5] coincide", &|s| {
                s.thread.pos[5] = s.thread.pos[4]
            }),
            ("invalid value for `numerics.h`", &|s| s.numerics.h = -0.1),
            ("model.mu must be a positive number, got NaN", &|s| {
                s.model.mu = f64::NAN
            }),
        ];
        for (want, f) in cases {
            let mut s = base.clone();
            f(&mut s);
            let e = check(&mut s).unwrap_err();
            assert!(e.contains(want), "{e} (expected {want})");
        }
    }
}
