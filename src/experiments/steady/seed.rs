//! The first steady solution of a continuation, from a short DVT run.
//!
//! The DVT starts vertical at the seed height without surface tension (a vertical
//! start with it fails; docs/model.md, Start and ramps) and runs for
//! `duration` time units, by which the thread coils; the coiling frequency is
//! measured on the contact point over the last `window` time units. The thread at
//! the end, turned into the rotating frame, is the first guess
//! ([`crate::continuation::dvt::seed_from_thread`]); Newton's method then converges
//! to the steady solution, which does not depend on the guess (the tests start from
//! DVT runs of different lengths).

use crate::analysis::coil;
use crate::continuation::collocation::Scales;
use crate::continuation::error::{ContinuationError, Result};
use crate::continuation::newton::{self, NewtonOptions, Problem};
use crate::continuation::{Discrete, Param, Setting, Tableau, dvt, mesh};
use crate::scenario::{FluidSpec, Scenario, Setup};
use crate::thread::Thread;

/// How the DVT seed is made.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct SeedOptions {
    /// Fall height of the DVT run (default 0.86, the paper's start).
    pub height: f64,
    /// Simulated time (default 400).
    pub duration: f64,
    /// Window of the frequency measurement at the end (default 100).
    pub window: f64,
    /// Mesh intervals of the first solution (default 60).
    pub intervals: usize,
}

impl Default for SeedOptions {
    fn default() -> Self {
        SeedOptions {
            height: 0.86,
            duration: 400.0,
            window: 100.0,
            intervals: 60,
        }
    }
}

/// Run the DVT for the seed: the thread at the end and the signed coiling
/// frequency (positive counter-clockwise seen from above).
pub fn dvt_coil(setting: &Setting, opts: &SeedOptions) -> Result<(Thread, f64)> {
    let sc = Scenario {
        fluid: FluidSpec::from_groups(setting.pi1, setting.pi2, 0.0),
        setup: Setup {
            height: opts.height,
            duration: opts.duration,
            ..Setup::default()
        },
        ..Scenario::default()
    };
    let res = crate::drive::runner::run(&sc, None)?;
    if let Some(f) = res.stats.failure {
        return Err(ContinuationError::Dvt(crate::StitchError::Study {
            part: format!("seed DVT run at H^ = {}", opts.height),
            reason: f,
        }));
    }
    let r = &res.record;
    let t_end = r.t.last().copied().unwrap_or(0.0);
    let i0 = r.t.partition_point(|&t| t < t_end - opts.window);
    let m = coil::measure(&r.t[i0..], &r.x[i0..], &r.y[i0..]).ok_or_else(|| {
        ContinuationError::invalid(
            "seed",
            format!(
                "the DVT thread does not coil at H^ = {} after {} time units",
                opts.height, opts.duration
            ),
        )
    })?;
    Ok((res.sim.thread, m.omega * m.sense))
}

/// The steady solution at `setting` (with `Pi3 = 0` and the seed height; the
/// caller continues from there) started from a DVT run.
pub fn first_solution(setting: &Setting, tab: &Tableau, opts: &SeedOptions) -> Result<Discrete> {
    let s = Setting {
        pi3: 0.0,
        height: opts.height,
        ..*setting
    };
    s.validate()?;
    let (th, omega) = dvt_coil(&s, opts)?;
    let mut d = dvt::seed_from_thread(&th, omega, &s, tab, opts.intervals)?;
    let prob = Problem {
        tab,
        setting: s,
        param: Param::Height,
    };
    let nopts = NewtonOptions {
        max_iter: 60,
        ..NewtonOptions::default()
    };
    newton::solve_fixed(&prob, &mut d, &nopts)?;
    // The seed's mesh only follows the height; equidistribute the error twice.
    for _ in 0..2 {
        let sc = Scales::of(&d, 1.0);
        let mut a = mesh::adapt(&prob.system(opts.height), &d, &sc, opts.intervals);
        newton::solve_fixed(&prob, &mut a, &nopts)?;
        d = a;
    }
    Ok(d)
}
