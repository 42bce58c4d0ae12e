//! Diagnostic: time order of the step on a smooth problem (a helical thread
//! falling from a nozzle, no landing, emission or refinement).
use stitch::bc::{Belt, Nozzle};
use stitch::math::Vec3;
use stitch::model::Model;
use stitch::sim::{Numerics, Scheme, Simulation};
use stitch::thread::Thread;

fn run(scheme: Scheme, h: f64, t_end: f64) -> Vec<Vec3> {
    let nozzle = Nozzle {
        exit: Vec3::new(0.0, 0.0, 1.0),
        velocity: Vec3::ZERO,
        diameter: 0.05,
        u0: 0.5,
        emission_length: 10.0,
        emitted: 0.0,
        emissions: 0,
        top_fraction: 1.0,
    };
    let n = 40;
    let mut pos = vec![nozzle.top(), nozzle.exit];
    for k in 1..n - 1 {
        let s = k as f64 / (n - 2) as f64;
        pos.push(
            nozzle.exit
                + Vec3::new(
                    0.1 * (6.0 * s).sin() * s,
                    0.1 * (1.0 - (6.0 * s).cos()) * s,
                    -0.8 * s,
                ),
        );
    }
    let mut th = Thread::from_polyline(pos, 0.25 * nozzle.area());
    th.vol[0] = nozzle.area() * nozzle.emission_length;
    th.vel[0] = nozzle.fluid_velocity();
    th.vel[1] = nozzle.fluid_velocity();
    let numerics = Numerics {
        h,
        scheme,
        l_far: 100.0,
        l_near: 100.0,
        ..Numerics::default()
    };
    let model = Model {
        gamma: 0.0,
        ..Model::default()
    };
    let mut sim = Simulation::new(model, nozzle, Belt::new(0.0), th, numerics);
    let steps = (t_end / h).round() as usize;
    for _ in 0..steps {
        sim.step().unwrap();
    }
    sim.thread.pos.clone()
}

fn main() {
    let t_end = 0.4;
    for scheme in [Scheme::Euler, Scheme::Bdf2] {
        let hs = [0.04, 0.02, 0.01, 0.005, 0.0025];
        let res: Vec<Vec<Vec3>> = hs.iter().map(|&h| run(scheme, h, t_end)).collect();
        let mut prev = f64::NAN;
        for k in 0..hs.len() - 1 {
            let e = res[k]
                .iter()
                .zip(&res[k + 1])
                .map(|(a, b)| (*a - *b).norm())
                .fold(0.0, f64::max);
            println!(
                "{scheme:?} h={} diff to h/2 {:.3e} ratio {:.2}",
                hs[k],
                e,
                prev / e
            );
            prev = e;
        }
    }
}
