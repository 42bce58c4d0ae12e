//! The benchmark scenes ([`bench`]):
//!
//! * a free-falling thread, `N` vertices hanging from an emitting nozzle in a
//!   helical initial shape, with inertia, gravity and surface tension (transverse
//!   part implicit), at the Morris 2008 parameters ([`FallingThread`]). Left to
//!   itself it never settles (it emits and drops nothing: at h = 0.01, N = 50
//!   grows to 65 by step 20,000 and the run fails at step 37,630 with N = 78, a
//!   non-positive pivot), so the benchmark restores its initial state before each
//!   timed step ([`BenchScene::Hanging`]);
//! * steady coiling at H^ = 0.86, settled ([`BenchScene::Coil`]): the production
//!   step, `N` statistically steady.

use crate::bc::Nozzle;
use crate::error::{Result, StepCause, StepError};
use crate::math::Vec3;
use crate::model::Model;
use crate::stepper::{Constraints, SolveReport, Stepper, advance_positions};
use crate::thread::Thread;
use crate::units::{Dimensionless, Physical};

/// The benchmark scene.
#[derive(Debug)]
pub struct FallingThread {
    pub model: Model,
    pub nozzle: Nozzle,
    pub thread: Thread,
    pub stepper: Stepper,
    pub h: f64,
    step: u64,
    cons: Constraints,
}

impl FallingThread {
    /// `n` vertices (at least 4), time step `h`.
    pub fn new(n: usize, h: f64) -> Result<Self> {
        let d: Dimensionless = Physical::morris_2008().to_dimensionless()?;
        let model = Model {
            gamma: d.gamma,
            ..Model::default()
        };
        let nozzle = Nozzle {
            exit: Vec3::new(0.0, 0.0, 1.0),
            velocity: Vec3::ZERO,
            diameter: d.diameter,
            u0: d.u0(),
            emission_length: 0.02,
            emitted: 0.0,
            emissions: 0,
            top_fraction: 1.0,
        };
        let n = n.max(4);
        let mut pos = vec![nozzle.top(), nozzle.exit];
        let ds = 1.0 / (n - 2) as f64;
        for k in 1..n - 1 {
            let s = k as f64 * ds;
            pos.push(
                nozzle.exit
                    + Vec3::new(
                        0.05 * (8.0 * s).sin() * s,
                        0.05 * (1.0 - (8.0 * s).cos()) * s,
                        -0.9 * s,
                    ),
            );
        }
        let mut thread = Thread::from_polyline(pos, 0.25 * nozzle.area());
        thread.vol[0] = nozzle.area() * nozzle.emission_length;
        Ok(FallingThread {
            model,
            nozzle,
            thread,
            stepper: Stepper::new(),
            h,
            step: 0,
            cons: Constraints::default(),
        })
    }

    /// One full step: constraints, assembly, solve, advance, emission.
    pub fn step(&mut self) -> Result<SolveReport> {
        self.step += 1;
        self.cons.clear();
        self.nozzle.constrain(&self.thread, &mut self.cons);
        let r = self
            .stepper
            .solve(&self.model, &mut self.thread, &self.cons, self.h, true)
            .map_err(|e| StepError {
                time: (self.step - 1) as f64 * self.h,
                cause: StepCause::Solve(e),
            })?;
        let n = self.thread.n_vertices();
        advance_positions(&mut self.thread, self.h, Nozzle::free(n));
        self.nozzle.after_step(&mut self.thread, self.h, self.step);
        Ok(r)
    }
}

/// Which scene [`bench`] times.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BenchScene {
    /// The hanging thread of [`FallingThread`] with `vertices` vertices and time step
    /// `h`, every timed step taken from the same state (restored before each step,
    /// untimed): the same work at the same `N` each time, for the cost against `N`.
    Hanging {
        /// Vertices (4 to 10,000,000).
        vertices: usize,
        /// Time step.
        h: f64,
    },
    /// Steady coiling at H^ = 0.86 (the defaults of `scenarios/steady_coiling.toml`),
    /// settled for 1000 time units (untimed), then stepped on: whole steps with
    /// roll-back, emission, refinement and truncation, `N` fluctuating about its
    /// steady mean (~255).
    Coil,
}

impl BenchScene {
    /// The scene's name in [`BenchReport::scene`]: `hanging` or `coil`.
    pub fn name(&self) -> &'static str {
        match self {
            BenchScene::Hanging { .. } => "hanging",
            BenchScene::Coil => "coil",
        }
    }
}

/// What [`bench`] measured (`stitch bench` prints it as one JSON line).
#[derive(Clone, Debug, serde::Serialize)]
pub struct BenchReport {
    /// `stitch` version.
    pub stitch_version: &'static str,
    /// The scene timed (`hanging` or `coil`, see [`BenchScene`]).
    pub scene: &'static str,
    /// The machine: CPU model (`/proc/cpuinfo`, "unknown" elsewhere) and the number
    /// of logical CPUs.
    pub cpu: String,
    pub logical_cpus: usize,
    /// Timed steps and their length.
    pub steps: usize,
    pub h: f64,
    /// Vertices over the timed steps (at the start of each): mean, min, max.
    pub vertices_mean: f64,
    pub vertices_min: usize,
    pub vertices_max: usize,
    /// Wall time per step, and per step and (mean) vertex.
    pub us_per_step: f64,
    pub ns_per_vertex_step: f64,
    /// Time on the CPU per step over the timed loop (Linux
    /// `/proc/thread-self/schedstat`; for the hanging scene it includes the copy
    /// that restores the state, ~2% at N = 200), and the fraction of the loop's wall
    /// time the thread spent waiting for a CPU: well above 0 on a busy machine,
    /// whose wall times then overstate the cost. `null` where not available.
    pub cpu_us_per_step: Option<f64>,
    pub runqueue_wait_fraction: Option<f64>,
}

/// Nanoseconds this thread has spent on a CPU and waiting for one (Linux).
fn schedstat() -> Option<(f64, f64)> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let mut it = s.split_whitespace().map(|v| v.parse::<f64>().ok());
    Some((it.next()??, it.next()??))
}

/// The CPU model named in `/proc/cpuinfo` ("unknown" if there is none).
pub fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into())
}

/// The steady coil of [`BenchScene::Coil`], settled for 1000 time units.
pub fn settled_coil() -> Result<crate::sim::Simulation> {
    let sc = crate::scenario::Scenario::from_toml(
        "[setup]\nheight = 0.86\nduration = 1.0\n[output]\nsnapshot_every = 0.0\n",
        "bench",
    )?;
    let mut sim = sc.build()?;
    let settle = (1000.0 / sim.numerics.h).round() as usize;
    for _ in 0..settle {
        sim.step()?;
    }
    Ok(sim)
}

/// Time `steps` steps of `scene` (the coil has its own `h` = 0.1 and `N`), after
/// `min(steps, 50)` untimed warm-up steps. Bad values are errors naming the field.
pub fn bench(scene: BenchScene, steps: usize) -> Result<BenchReport> {
    use crate::error::StitchError;
    if steps == 0 {
        return Err(StitchError::invalid("steps", "must be at least 1"));
    }
    let mut counts = Vec::with_capacity(steps);
    let mut sched = (None, None);
    let (elapsed, wall, h) = match scene {
        BenchScene::Hanging { vertices, h } => {
            if !(4..=10_000_000).contains(&vertices) {
                return Err(StitchError::invalid(
                    "vertices",
                    format!("must be in 4..=10000000, got {vertices}"),
                ));
            }
            crate::error::require_positive("h", h)?;
            let mut sim = FallingThread::new(vertices, h)?;
            let (thread, nozzle) = (sim.thread.clone(), sim.nozzle.clone());
            let mut elapsed = std::time::Duration::ZERO;
            let mut loop_start = std::time::Instant::now();
            for k in 0..steps + steps.min(50) {
                if k == steps.min(50) {
                    sched.0 = schedstat();
                    loop_start = std::time::Instant::now();
                }
                sim.thread.clone_from(&thread);
                sim.nozzle.clone_from(&nozzle);
                let t0 = std::time::Instant::now();
                sim.step()?;
                if k >= steps.min(50) {
                    elapsed += t0.elapsed();
                    counts.push(thread.n_vertices());
                }
            }
            sched.1 = schedstat();
            (elapsed, loop_start.elapsed(), h)
        }
        BenchScene::Coil => {
            let mut sim = settled_coil()?;
            for _ in 0..steps.min(50) {
                sim.step()?;
            }
            sched.0 = schedstat();
            let t0 = std::time::Instant::now();
            for _ in 0..steps {
                counts.push(sim.thread.n_vertices());
                sim.step()?;
            }
            sched.1 = schedstat();
            let wall = t0.elapsed();
            (wall, wall, sim.numerics.h)
        }
    };
    let us = elapsed.as_secs_f64() * 1e6 / steps as f64;
    let mean = counts.iter().sum::<usize>() as f64 / steps as f64;
    Ok(BenchReport {
        stitch_version: env!("CARGO_PKG_VERSION"),
        scene: scene.name(),
        cpu: cpu_model(),
        logical_cpus: std::thread::available_parallelism().map_or(0, |n| n.get()),
        steps,
        h,
        vertices_mean: mean,
        vertices_min: counts.iter().copied().min().unwrap_or(0),
        vertices_max: counts.iter().copied().max().unwrap_or(0),
        us_per_step: us,
        ns_per_vertex_step: us * 1e3 / mean,
        cpu_us_per_step: match sched {
            (Some(a), Some(b)) => Some((b.0 - a.0) * 1e-3 / steps as f64),
            _ => None,
        },
        runqueue_wait_fraction: match sched {
            (Some(a), Some(b)) => Some((b.1 - a.1) * 1e-9 / wall.as_secs_f64()),
            _ => None,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bench_times_the_scene_and_names_bad_values() {
        let hanging = |vertices, h| BenchScene::Hanging { vertices, h };
        let r = bench(hanging(20, 0.01), 5).unwrap();
        assert!(r.us_per_step.is_finite() && r.us_per_step > 0.0);
        assert_eq!((r.vertices_min, r.vertices_max, r.steps), (20, 20, 5));
        assert_eq!(r.vertices_mean, 20.0);
        assert!(!r.cpu.is_empty());
        for (e, field) in [
            (bench(hanging(3, 0.01), 5), "vertices"),
            (bench(hanging(20, 0.01), 0), "steps"),
            (bench(hanging(20, -1.0), 5), "`h`"),
        ] {
            let e = e.unwrap_err().to_string();
            assert!(e.contains(field), "{field}: {e}");
        }
    }

    /// The hanging scene restored before each step does the same work at the same
    /// `N`: two steps from the restored state give identical threads.
    #[test]
    fn a_restored_hanging_step_repeats_exactly() {
        let mut sim = FallingThread::new(30, 0.01).unwrap();
        let (thread, nozzle) = (sim.thread.clone(), sim.nozzle.clone());
        sim.step().unwrap();
        let once = sim.thread.pos.clone();
        sim.thread.clone_from(&thread);
        sim.nozzle.clone_from(&nozzle);
        sim.step().unwrap();
        assert_eq!(once, sim.thread.pos);
        assert_eq!(sim.thread.n_vertices(), 30);
    }
}
