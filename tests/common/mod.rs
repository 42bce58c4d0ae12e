//! Shared helpers of the integration tests: seeded random threads, scenarios and
//! runs of the belt and coiling tests.
#![allow(dead_code)]

mod measure;
pub mod mutate;
#[allow(unused_imports)]
pub use measure::*;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stitch::math::Vec3;
use stitch::scenario::Scenario;
use stitch::sim::Simulation;
use stitch::thread::Thread;

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// A random, smoothly curved thread of `n` vertices with random edge volumes.
pub fn random_thread(n: usize, seed: u64) -> Thread {
    let mut r = rng(seed);
    let mut pos = vec![Vec3::new(r.random_range(-1.0..1.0), 0.3, 2.0)];
    let mut t = Vec3::new(0.2, -0.1, -1.0).normalized();
    for _ in 1..n {
        let l = r.random_range(0.05..0.15);
        let kick = Vec3::new(
            r.random_range(-0.6..0.6),
            r.random_range(-0.6..0.6),
            r.random_range(-0.6..0.6),
        );
        t = (t + kick).normalized();
        let p = *pos.last().unwrap() + t * l;
        pos.push(p);
    }
    let mut th = Thread::from_polyline(pos, 1e-3);
    for v in th.vol.iter_mut() {
        *v *= r.random_range(0.5..2.0);
    }
    for (u, w) in th.vel.iter_mut().zip(th.spin.iter_mut()) {
        *u = Vec3::new(
            r.random_range(-1.0..1.0),
            r.random_range(-1.0..1.0),
            r.random_range(-1.0..1.0),
        );
        *w = r.random_range(-1.0..1.0);
    }
    th
}

pub fn random_vec(len: usize, seed: u64) -> Vec<f64> {
    let mut r = rng(seed);
    (0..len).map(|_| r.random_range(-1.0..1.0)).collect()
}

pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    let num: f64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt();
    let den: f64 = b.iter().map(|y| y * y).sum::<f64>().sqrt().max(1e-300);
    num / den
}

pub fn scenario(height: f64, landing: &str, duration: f64) -> Scenario {
    Scenario::from_toml(
        &format!(
            "[setup]\nheight = {height}\nduration = {duration}\n[numerics]\nlanding = \"{landing}\"\n[output]\nsnapshot_every = 0.0\n"
        ),
        "test",
    )
    .unwrap()
}

/// [`scenario`] with extra `[numerics]` lines (`key = value`, one per line).
pub fn scenario_with(height: f64, numerics: &str, duration: f64) -> Scenario {
    Scenario::from_toml(
        &format!(
            "[setup]\nheight = {height}\nduration = {duration}\n[numerics]\n{numerics}\n[output]\nsnapshot_every = 0.0\n"
        ),
        "test",
    )
    .unwrap()
}

/// Run `sim` for `time`, returning the contact samples (t, x, y).
pub fn advance(sim: &mut Simulation, time: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let steps = (time / sim.numerics.h).round() as usize;
    let (mut t, mut x, mut y) = (vec![], vec![], vec![]);
    for _ in 0..steps {
        sim.step().unwrap();
        if let Some(c) = sim.contact() {
            t.push(sim.time);
            x.push(c.point.x());
            y.push(c.point.y());
        }
    }
    (t, x, y)
}

/// Run the `stitch` binary with `args` (without the program name); returns its exit
/// code (-1 if a signal ended it) and its standard error.
pub fn run_stitch<I, S>(args: I) -> (i32, String)
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_stitch"))
        .args(args)
        .output()
        .expect("the stitch binary runs");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Exit code of the `stitch` binary run with `args` (without the program name).
pub fn stitch<I, S>(args: I) -> i32
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    run_stitch(args).0
}
