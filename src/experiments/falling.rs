//! A representative free-falling thread, for benchmarks: `N` vertices hanging from
//! an emitting nozzle in a helical initial shape, with inertia, gravity and surface
//! tension (transverse part implicit), at the Morris 2008 parameters.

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

/// What [`bench`] measured (`stitch bench` prints it as one JSON line).
#[derive(Clone, Debug, serde::Serialize)]
pub struct BenchReport {
    /// `stitch` version.
    pub stitch_version: &'static str,
    /// Vertices at the end of the timed steps.
    pub vertices: usize,
    /// Timed steps and their length.
    pub steps: usize,
    pub h: f64,
    /// Wall time per step, and per step and vertex.
    pub us_per_step: f64,
    pub ns_per_vertex_step: f64,
}

/// Time `steps` steps of length `h` of the scene with `vertices` vertices, after
/// `min(steps, 50)` untimed warm-up steps. Bad values are errors naming the field.
pub fn bench(vertices: usize, steps: usize, h: f64) -> Result<BenchReport> {
    use crate::error::StitchError;
    if !(4..=10_000_000).contains(&vertices) {
        return Err(StitchError::invalid(
            "vertices",
            format!("must be in 4..=10000000, got {vertices}"),
        ));
    }
    if steps == 0 {
        return Err(StitchError::invalid("steps", "must be at least 1"));
    }
    crate::error::require_positive("h", h)?;
    let mut sim = FallingThread::new(vertices, h)?;
    for _ in 0..steps.min(50) {
        sim.step()?;
    }
    let t0 = std::time::Instant::now();
    for _ in 0..steps {
        sim.step()?;
    }
    let us = t0.elapsed().as_secs_f64() * 1e6 / steps as f64;
    let n = sim.thread.n_vertices();
    Ok(BenchReport {
        stitch_version: env!("CARGO_PKG_VERSION"),
        vertices: n,
        steps,
        h,
        us_per_step: us,
        ns_per_vertex_step: us * 1e3 / n as f64,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bench_times_the_scene_and_names_bad_values() {
        let r = bench(20, 5, 0.01).unwrap();
        assert!(r.us_per_step.is_finite() && r.us_per_step > 0.0);
        assert!(r.vertices >= 20 && r.steps == 5);
        for (e, field) in [
            (bench(3, 5, 0.01), "vertices"),
            (bench(20, 0, 0.01), "steps"),
            (bench(20, 5, -1.0), "`h`"),
        ] {
            let e = e.unwrap_err().to_string();
            assert!(e.contains(field), "{field}: {e}");
        }
    }
}
