//! The exactly solvable drawn thread (docs/model.md §12 Drawn thread).
//!
//! Inertia off, gravity on, no surface tension; the nozzle emits at `U0` and a
//! take-up plane at depth `H` draws the thread at `U_H = U0 (1 + H/L)^2`, with
//! `L = sqrt(6 nu U0 / g)`. The steady axial velocity is then exactly
//! `U(z) = U0 (1 + z/L)^2`, `z` measured down from the nozzle: the balance
//! `3 nu (U'/U)' = -g/U` of a Trouton thread under its own weight.
//!
//! The error is measured where the velocities are solved: each solve (no inertia,
//! so quasi-static) against `U` at the positions it was solved at. It is first order
//! in the emission length, set by the take-up plane: the volume between the exit
//! and the plane fluctuates each time the outflow edge is swallowed, and the speed
//! profile follows it (`cargo run --release --example drawn_convergence` prints the
//! orders in the emission length and in `h`).

use crate::adapt::{self, RefineProfile};
use crate::bc::{Nozzle, TakeUp};
use crate::error::{Result, StepCause, StepError, StitchError};
use crate::math::Vec3;
use crate::model::Model;
use crate::stepper::{Constraints, Stepper, advance_positions};
use serde::Serialize;

/// Parameters of the drawn-thread run.
#[derive(Clone, Debug, Serialize)]
pub struct DrawnConfig {
    /// Ejection speed `U0`.
    pub u0: f64,
    /// Depth of the take-up plane in units of `L`.
    pub height_over_l: f64,
    /// Target number of vertices in the steady thread (sets the emission length).
    pub vertices: usize,
    /// Nozzle diameter in units of `L` (no effect on the exact solution).
    pub diameter_over_l: f64,
    /// Time step in units of the emission period `l_e / U0`.
    pub h_over_emission_period: f64,
    /// Duration in transit times.
    pub transits: f64,
}

impl Default for DrawnConfig {
    fn default() -> Self {
        DrawnConfig {
            u0: 1.0,
            height_over_l: 2.0,
            vertices: 100,
            diameter_over_l: 0.05,
            h_over_emission_period: 0.05,
            transits: 6.0,
        }
    }
}

/// Result of the drawn-thread run: the final profile and its error.
#[derive(Clone, Debug, Serialize)]
pub struct DrawnResult {
    pub u0: f64,
    pub length_l: f64,
    pub height: f64,
    pub emission_length: f64,
    pub h: f64,
    pub vertices: usize,
    pub steps: u64,
    /// Largest relative error of the vertex speeds over the last transit time, each
    /// sample comparing the velocities of a solve with the exact speed at the
    /// positions they were solved at.
    pub max_rel_error: f64,
    /// Time mean, over the last transit, of the largest relative error.
    pub mean_max_rel_error: f64,
    /// RMS relative error of the final profile.
    pub rms_rel_error: f64,
    /// Largest, over the depths `z = k H / 10` (`k = 1..9`), of the magnitude of
    /// the time mean over the last transit of the signed relative error there
    /// (interpolated linearly between vertices): the steady part of the error,
    /// without the fluctuation the take-up plane causes each time it swallows an
    /// edge.
    pub mean_profile_error: f64,
    /// Mass balance: emitted - (in thread + taken up - initial), relative to emitted.
    pub mass_defect: f64,
    /// Depth below the nozzle of each free vertex, with simulated and exact speed.
    pub z: Vec<f64>,
    pub u_sim: Vec<f64>,
    pub u_exact: Vec<f64>,
}

impl DrawnConfig {
    pub fn validate(&self) -> Result<()> {
        let pos = crate::error::require_positive;
        pos("u0", self.u0)?;
        pos("height_over_l", self.height_over_l)?;
        pos("diameter_over_l", self.diameter_over_l)?;
        pos("h_over_emission_period", self.h_over_emission_period)?;
        pos("transits", self.transits)?;
        if self.vertices < 8 || self.vertices > 1_000_000 {
            return Err(StitchError::invalid(
                "vertices",
                format!("must be in 8..=1000000, got {}", self.vertices),
            ));
        }
        Ok(())
    }
}

/// Largest relative error `|u_z + U(z)| / U(z)` over the free vertices (from the
/// first vertex below the exit to the last above the take-up plane), `z` measured
/// down from the exit at height `exit_z`.
fn worst_rel_error(th: &crate::thread::Thread, exit_z: f64, exact: &impl Fn(f64) -> f64) -> f64 {
    (Nozzle::FIRST_FREE..th.n_vertices() - 1)
        .map(|i| {
            let zi = exit_z - th.pos[i].z();
            (-th.vel[i].z() - exact(zi)).abs() / exact(zi)
        })
        .fold(0.0, f64::max)
}

/// Signed relative error `(-u_z - U(z)) / U(z)` interpolated linearly at depth
/// `depth` below the exit (`None` outside the free vertices).
fn signed_rel_error_at(
    th: &crate::thread::Thread,
    exit_z: f64,
    exact: &impl Fn(f64) -> f64,
    depth: f64,
) -> Option<f64> {
    let err = |i: usize| {
        let zi = exit_z - th.pos[i].z();
        (zi, (-th.vel[i].z() - exact(zi)) / exact(zi))
    };
    (Nozzle::FIRST_FREE..th.n_vertices() - 2).find_map(|i| {
        let ((za, ea), (zb, eb)) = (err(i), err(i + 1));
        (za <= depth && depth < zb).then(|| ea + (eb - ea) * (depth - za) / (zb - za))
    })
}

/// Run the drawn thread to a steady state and compare with the exact profile.
pub fn run(cfg: &DrawnConfig) -> Result<DrawnResult> {
    cfg.validate()?;
    let model = Model {
        gamma: 0.0,
        ..Model::default()
    };
    let g = -model.gravity.z();
    let nu = model.mu / model.rho;
    let u0 = cfg.u0;
    let big_l = (6.0 * nu * u0 / g).sqrt();
    let height = cfg.height_over_l * big_l;
    let u_h = u0 * (1.0 + height / big_l).powi(2);
    let exact = |z: f64| u0 * (1.0 + z / big_l).powi(2);
    // Steady count: edges live between l_e and 2 l_e, about 1.45 l_e on average.
    let l_e = height / (1.45 * cfg.vertices as f64);
    let mut nozzle = Nozzle {
        exit: Vec3::ZERO,
        velocity: Vec3::ZERO,
        diameter: cfg.diameter_over_l * big_l,
        u0,
        emission_length: l_e,
        emitted: 0.0,
        emissions: 0,
        top_fraction: 1.0,
    };
    let n0 = (height / (1.5 * l_e)).ceil() as usize;
    let mut th = nozzle.vertical_thread(height, n0, nozzle.area());
    // Start from the exact steady area A(z) = Q / U(z): each edge holds the volume
    // Q * (transit time across it), so that the run measures the discrete steady
    // state rather than a slowly relaxing start-up transient.
    let time_to = |z: f64| (big_l / u0) * (1.0 - 1.0 / (1.0 + z / big_l));
    for j in 1..th.n_edges() {
        let (za, zb) = (-th.pos[j].z(), -th.pos[j + 1].z());
        th.vol[j] = nozzle.flow_rate() * (time_to(zb) - time_to(za));
    }
    for j in 1..th.n_edges() {
        th.lag[j + 1] = th.lag[j] - th.vol[j];
    }
    let mut take = TakeUp::new(-height, u_h);
    let profile = RefineProfile::uniform(2.0 * l_e);
    let transit = (big_l / u0) * (1.0 - 1.0 / (1.0 + height / big_l));
    let h = cfg.h_over_emission_period * l_e / u0;
    let steps = (cfg.transits * transit / h).ceil() as u64;
    let v_init = th.total_volume();
    let mut stepper = Stepper::new();
    let mut cons = Constraints::default();
    let sample_from = steps.saturating_sub((transit / h).ceil() as u64);
    let mut sampled = Vec::new();
    let mut depth_sums = [0.0; 9];
    for step in 1..=steps {
        cons.clear();
        nozzle.constrain(&th, &mut cons);
        take.constrain(&th, &mut cons);
        stepper
            .solve(&model, &mut th, &cons, h, false)
            .map_err(|e| StepError {
                time: (step - 1) as f64 * h,
                cause: StepCause::Solve(e),
            })?;
        if step > sample_from && step % 8 == 0 {
            // Error of the velocities just solved, against the exact speed at the
            // positions they were solved at (the start of the step): the solve is
            // quasi-static (no inertia), so its velocities belong to these
            // positions, not to the advanced ones.
            sampled.push(worst_rel_error(&th, nozzle.exit.z(), &exact));
            for (k, sum) in depth_sums.iter_mut().enumerate() {
                let depth = (k + 1) as f64 * height / 10.0;
                *sum +=
                    signed_rel_error_at(&th, nozzle.exit.z(), &exact, depth).ok_or_else(|| {
                        StepError {
                            time: (step - 1) as f64 * h,
                            cause: StepCause::BadState(format!(
                                "depth {depth} is not between two free vertices"
                            )),
                        }
                    })?;
            }
        }
        let n = th.n_vertices();
        advance_positions(&mut th, h, Nozzle::FIRST_FREE..n - 1);
        nozzle.after_step(&mut th, h, step);
        take.after_step(&mut th, h);
        let ne = th.n_edges();
        adapt::refine(&mut th, &profile, -height, Nozzle::FIRST_FREE..ne - 1, step);
        th.check().map_err(|c| StepError {
            time: (step - 1) as f64 * h,
            cause: StepCause::BadState(c),
        })?;
    }
    // Final velocities at the final geometry.
    cons.clear();
    nozzle.constrain(&th, &mut cons);
    take.constrain(&th, &mut cons);
    stepper
        .solve(&model, &mut th, &cons, h, false)
        .map_err(|e| StepError {
            time: steps as f64 * h,
            cause: StepCause::Solve(e),
        })?;
    let n = th.n_vertices();
    let mut z = Vec::new();
    let mut u_sim = Vec::new();
    let mut u_ex = Vec::new();
    for i in Nozzle::FIRST_FREE..n - 1 {
        let zi = nozzle.exit.z() - th.pos[i].z();
        z.push(zi);
        u_sim.push(-th.vel[i].z());
        u_ex.push(exact(zi));
    }
    let errs: Vec<f64> = u_sim
        .iter()
        .zip(&u_ex)
        .map(|(s, e)| (s - e).abs() / e)
        .collect();
    let final_max = errs.iter().cloned().fold(0.0, f64::max);
    sampled.push(final_max);
    let max_rel_error = sampled.iter().cloned().fold(0.0, f64::max);
    let samples = (sampled.len() - 1) as f64;
    let mean_max_rel_error = sampled.iter().sum::<f64>() / sampled.len() as f64;
    let mean_profile_error = depth_sums
        .iter()
        .map(|s| (s / samples).abs())
        .fold(0.0, f64::max);
    let rms_rel_error = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
    let mass_defect = (nozzle.emitted - (th.total_volume() - v_init + take.taken)) / nozzle.emitted;
    Ok(DrawnResult {
        u0,
        length_l: big_l,
        height,
        emission_length: l_e,
        h,
        vertices: n,
        steps,
        max_rel_error,
        mean_max_rel_error,
        rms_rel_error,
        mean_profile_error,
        mass_defect,
        z,
        u_sim,
        u_exact: u_ex,
    })
}

/// `summary.json` of `stitch draw`: provenance and the scalars of the result.
#[derive(Debug, Serialize)]
pub struct Summary<'a> {
    /// Version, command and configuration.
    #[serde(flatten)]
    pub provenance: crate::io::Provenance<'a, DrawnConfig>,
    /// `U0`, `L`, the plane's depth, the emission length and the time step.
    pub u0: f64,
    pub length_l: f64,
    pub height: f64,
    pub emission_length: f64,
    pub h: f64,
    /// Errors of the speed profile (see [`DrawnResult`]) and the mass balance.
    pub max_rel_error: f64,
    pub mean_max_rel_error: f64,
    pub rms_rel_error: f64,
    pub mean_profile_error: f64,
    pub mass_defect: f64,
    /// Vertices, steps and the wall time of the run.
    pub vertices: usize,
    pub steps: u64,
    pub wall_seconds: f64,
}

/// Run the drawn thread of `cfg` and write `out/profile.csv` (`z,u_sim,u_exact`) and
/// `out/summary.json`; returns the result (pictures are the caller's).
pub fn run_to_dir(cfg: &DrawnConfig, out: &std::path::Path) -> Result<DrawnResult> {
    cfg.validate()?;
    crate::io::ensure_dir(out)?;
    let t0 = std::time::Instant::now();
    let r = run(cfg)?;
    let wall = t0.elapsed().as_secs_f64();
    crate::io::write_csv(
        &out.join("profile.csv"),
        &["z", "u_sim", "u_exact"],
        &[&r.z, &r.u_sim, &r.u_exact],
    )?;
    let s = Summary {
        provenance: crate::io::Provenance::new("draw", cfg),
        u0: r.u0,
        length_l: r.length_l,
        height: r.height,
        emission_length: r.emission_length,
        h: r.h,
        max_rel_error: r.max_rel_error,
        mean_max_rel_error: r.mean_max_rel_error,
        rms_rel_error: r.rms_rel_error,
        mean_profile_error: r.mean_profile_error,
        mass_defect: r.mass_defect,
        vertices: r.vertices,
        steps: r.steps,
        wall_seconds: wall,
    };
    crate::io::write_json(&out.join("summary.json"), &s)?;
    Ok(r)
}
