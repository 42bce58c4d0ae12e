//! A representative free-falling thread, for benchmarks: `N` vertices hanging from
//! an emitting nozzle in a helical initial shape, with inertia, gravity and surface
//! tension (transverse part implicit), at the Morris 2008 parameters.

use crate::bc::Nozzle;
use crate::error::Result;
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
            .solve(&self.model, &mut self.thread, &self.cons, self.h, true)?;
        let n = self.thread.n_vertices();
        advance_positions(&mut self.thread, self.h, 2..n);
        self.nozzle.after_step(&mut self.thread, self.h, self.step);
        Ok(r)
    }
}
