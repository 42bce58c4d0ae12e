//! The sewing machine: nozzle, thread and belt advanced together (model.md §6–9).
//!
//! One step of length `h`, in as many equal sub-steps as keep the running landing
//! rate at most `landings_per_substep` vertices per sub-step (two by default); each
//! sub-step:
//! 1. prescribe the nozzle, the landed vertices and the spins of edges on the belt;
//! 2. solve the linearised step ([`crate::stepper`]): BDF2 by default ([`Scheme`]),
//!    with the viscous matrix and the forces at the positions extrapolated to the
//!    end of the sub-step, implicit Euler (the paper's scheme) as an option;
//! 3. land ([`Landing`]): by default every free vertex that ends below the belt is
//!    put on it and lands (`project`: second-order accurate with BDF2, one solve
//!    per sub-step); as options, **capture by roll-back**: if a free vertex would
//!    end below the belt, discard the solve and redo it with that vertex captured
//!    ([`Capture`]), a capture the belt would have to pull down being released,
//!    until no unexpected penetration remains and every capture is pushed up
//!    ([`Landing::RollBack`]; the first landing is predicted from the velocities at
//!    the start of the step). If more than `max_captures` vertices would land in
//!    one roll-back, the sub-step is split in two halves (recursively, up to
//!    `max_halvings` times);
//! 4. advance positions; captured vertices become landed;
//! 5. emission at the nozzle, refinement, truncation of the landed tail.

pub mod checkpoint;
pub mod contact;
pub mod start;

use crate::adapt::{self, RefineProfile};
use crate::bc::{Belt, Nozzle};
use crate::error::{Result, StitchError};
use crate::math::Vec3;
use crate::model::Model;
use crate::stepper::{Constraints, Stepper, TwoStepPlan, advance_positions};
use crate::thread::Thread;
use serde::{Deserialize, Serialize};

/// How vertices are captured by the belt.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Landing {
    /// Roll-back with unilateral contact: the first solve already captures the
    /// lowest vertex whose velocity at the start of the step takes it below the belt;
    /// a capture whose constraint force pulls the vertex down (it would not have
    /// reached the belt) is released, and a free vertex that ends below the belt is
    /// captured, the step being discarded and redone until both hold: the captured
    /// vertices are those the belt must push up, the complementarity solution of
    /// the linearised step up to one rule: a vertex is released at most once per
    /// (sub-)step and kept if captured again, so that the loop ends (allowing any
    /// number of releases changes Omega at H^ = 0.86 by 1e-5). With `capture = "stop"`
    /// no capture is predicted or released ([`Landing::RollBackGreedy`]). Written
    /// `active_set` before 0.2; the default of 0.2. First order in `h` whatever the
    /// scheme: the capture acts on the thread from the start of the step (docs/model.md
    /// §8).
    #[serde(alias = "active_set")]
    RollBack,
    /// Greedy roll-back (the default before 0.2): every vertex the trial solve sends
    /// below the belt is captured and kept, including those that the capture of a
    /// lower vertex would have held above it; they land in bursts.
    RollBackGreedy,
    /// Project every free vertex that ends the (sub-)step below the belt onto it
    /// (`z = 0`); it lands. One solve per sub-step; with the two-step scheme the
    /// coiling frequency is second-order accurate in `h` (docs/model.md §8).
    #[default]
    Project,
}

/// How a vertex caught by roll-back is constrained in the redone step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Capture {
    /// Vertical velocity `-z/h`: the vertex arrives exactly on the belt at the end of
    /// the step (its horizontal velocity free), and moves with the belt afterwards.
    #[default]
    Exact,
    /// Full belt velocity during the step (the impact acts within the step); the
    /// vertex is put on the belt at the end of it (a height correction below the
    /// rejected trial's `h |u_z|`).
    Stop,
    /// At its own crossing time: the vertex flies on the path of the solve in which
    /// it was free (the start-of-step velocity for a predicted landing) down to the
    /// belt, at the fraction `theta` of the step where that path crosses it, and moves
    /// with the belt for the rest of the step. Its velocity is prescribed to the
    /// mean that puts it at that end point, so that the landing point is second-order
    /// accurate in `h` and several vertices can land in one step (docs/model.md, Belt).
    Crossing,
}

/// The time-stepping scheme (docs/model.md §6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Scheme {
    /// Linearised implicit Euler (first order), the paper's scheme and the only
    /// one before 0.3.
    Euler,
    /// Linearised variable-step BDF2 (second order): the viscous matrix and the
    /// forces at positions extrapolated to the end of the step, one step of
    /// implicit Euler for a vertex without a past (the start, emitted vertices).
    #[default]
    Bdf2,
}

impl Scheme {
    /// The scheme of a checkpoint that does not name one (written by 0.2).
    fn legacy() -> Scheme {
        Scheme::Euler
    }
}

/// Numerical parameters of a run.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Numerics {
    /// Time step `h` (dimensionless).
    pub h: f64,
    /// Time-stepping scheme (default `bdf2`; a checkpoint without the field, from
    /// 0.2, resumes with `euler`).
    #[serde(default = "Scheme::legacy")]
    pub scheme: Scheme,
    /// Capture method (default `project`, the accurate one with the two-step scheme:
    /// docs/model.md §8).
    pub landing: Landing,
    /// How roll-back constrains a captured vertex.
    pub capture: Capture,
    /// Most vertices captured in one (sub)step before the step is halved.
    pub max_captures: usize,
    /// Most successive halvings of one step.
    pub max_halvings: u32,
    /// Sub-steps per step: as many equal sub-steps as keep the belt's landing rate
    /// (a running mean of the captures) at most this many vertices per sub-step;
    /// 0: the step is not divided (but for roll-back halvings). Default 2; a
    /// checkpoint without the field, from 0.2, resumes with 0.
    #[serde(default)]
    pub landings_per_substep: f64,
    /// Most sub-steps per step.
    pub max_substeps: u32,
    /// Nominal edge lengths against height (a scenario's default `l_far` is twice
    /// its emission length).
    pub refine: RefineProfile,
    /// Height `z_c` defining the contact point (see [`contact`]).
    pub contact_height: f64,
    /// A free vertex faster than this stops the run (runaway).
    pub max_speed: f64,
    /// Amplitude of the seeded lateral jitter of the nozzle vertices, per step
    /// (0: none).
    pub jitter: f64,
    /// Seed of the jitter.
    pub seed: u64,
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            h: 0.1,
            scheme: Scheme::Bdf2,
            landing: Landing::Project,
            capture: Capture::Exact,
            max_captures: 3,
            max_halvings: 5,
            landings_per_substep: 2.0,
            max_substeps: 16,
            refine: RefineProfile {
                l_far: 0.01,
                l_near: 0.005,
                decay: 0.1,
                min_volume: 0.0,
            },
            contact_height: 0.005,
            max_speed: 1e3,
            jitter: 0.0,
            seed: 1,
        }
    }
}

/// SplitMix64 finaliser: a well-mixed 64-bit hash.
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Two uniform numbers in [-1, 1) from `(seed, step)`.
pub fn jitter_offsets(seed: u64, step: u64) -> (f64, f64) {
    let a = splitmix64(seed ^ splitmix64(step));
    let b = splitmix64(a);
    let u = |v: u64| (v >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
    (u(a), u(b))
}

/// What one call to [`Simulation::step`] did.
#[derive(Clone, Debug, Default, Serialize)]
pub struct StepReport {
    /// Time at the end of the step.
    pub time: f64,
    /// Sub-steps taken (1 unless the step was halved).
    pub substeps: u32,
    /// Solves discarded by roll-back.
    pub rollbacks: u32,
    /// Vertices captured by the belt.
    pub captures: u32,
    /// Edges split by refinement, vertices emitted, vertices dropped.
    pub splits: u32,
    pub emissions: u32,
    pub dropped: u32,
    /// Vertices at the end of the step.
    pub vertices: usize,
    /// Largest acceleration `|u(t+h) - u(t)| / h` over the step among the lowest
    /// free vertices (the 5 nearest the belt at the start of the step that are still
    /// free at its end).
    pub max_low_acceleration: f64,
    /// Largest vertical acceleration among the same vertices.
    pub max_low_vertical_acceleration: f64,
}

/// The full state of a run: everything needed to continue it bit for bit.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Simulation {
    pub model: Model,
    pub nozzle: Nozzle,
    pub belt: Belt,
    pub thread: Thread,
    pub numerics: Numerics,
    /// Whether inertia is on (off only for tests).
    pub inertia: bool,
    pub time: f64,
    /// Sub-steps taken so far (stamps edge births).
    pub substep: u64,
    #[serde(skip)]
    stepper: Stepper,
    #[serde(skip)]
    cons: Constraints,
    #[serde(skip)]
    landing_h: f64,
    /// Running mean of the landing rate (captures per unit time), which sets the
    /// sub-steps of a step (see [`Numerics::landings_per_substep`]).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub landing_rate: f64,
    /// Sub-steps of the last step.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub last_substeps: u32,
    /// Length of the last sub-step (the two-step scheme's step ratio; 0: none).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub h_prev: f64,
    /// The two-step scheme's plan of the current sub-step.
    #[serde(skip)]
    plan: TwoStepPlan,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

fn one() -> u32 {
    1
}

fn is_one(v: &u32) -> bool {
    *v == 1
}

impl Simulation {
    /// Assemble a simulation from its parts.
    pub fn new(
        model: Model,
        nozzle: Nozzle,
        belt: Belt,
        thread: Thread,
        numerics: Numerics,
    ) -> Self {
        Simulation {
            model,
            nozzle,
            belt,
            thread,
            numerics,
            inertia: true,
            time: 0.0,
            substep: 0,
            stepper: Stepper::new(),
            cons: Constraints::default(),
            landing_h: 0.0,
            h_prev: 0.0,
            landing_rate: 0.0,
            last_substeps: 1,
            plan: TwoStepPlan::default(),
        }
    }

    /// Height of the nozzle exit above the belt.
    pub fn height(&self) -> f64 {
        self.nozzle.exit.z()
    }

    /// Total fluid accounted for: in the thread plus deposited on the belt.
    pub fn fluid_accounted(&self) -> f64 {
        self.thread.total_volume() + self.belt.deposited
    }

    /// The contact point (see [`contact`]).
    pub fn contact(&self) -> Option<contact::Contact> {
        contact::locate(&self.thread, self.numerics.contact_height)
    }

    /// Advance by one step of length `numerics.h`.
    pub fn step(&mut self) -> Result<StepReport> {
        let mut rep = StepReport::default();
        // The lowest free vertices at the start of the step (by Lagrangian coordinate).
        let th = &self.thread;
        let low: Vec<(f64, Vec3)> = (2..th.n_vertices())
            .rev()
            .filter(|&i| !th.landed[i])
            .take(5)
            .map(|i| (th.lag[i], th.vel[i]))
            .collect();
        let h = self.numerics.h;
        let m = self.substeps_due();
        if m == 1 {
            self.advance(h, 0, false, &mut rep)?;
        } else {
            let t0 = self.time;
            for _ in 0..m {
                self.advance(h / m as f64, 0, false, &mut rep)?;
            }
            self.time = t0 + h;
        }
        self.last_substeps = m;
        if self.numerics.landings_per_substep > 0.0 {
            // Running mean of the landing rate (captures per unit time) over about
            // five steps.
            let rate = rep.captures as f64 / h;
            self.landing_rate += 0.2 * (rate - self.landing_rate);
        }
        let th = &self.thread;
        for (lag, u0) in low {
            if let Some(i) = th.lag.iter().rposition(|&l| l == lag)
                && !th.landed[i]
            {
                let du = th.vel[i] - u0;
                rep.max_low_acceleration = rep.max_low_acceleration.max(du.norm() / h);
                rep.max_low_vertical_acceleration =
                    rep.max_low_vertical_acceleration.max(du.z().abs() / h);
            }
        }
        rep.time = self.time;
        rep.vertices = self.thread.n_vertices();
        Ok(rep)
    }

    /// Sub-steps of the coming step: enough to keep the running landing rate at
    /// most `landings_per_substep` captures per sub-step, at most `max_substeps`,
    /// and at least half those of the last step (the two-step scheme's step ratio
    /// stays at most 2); one when `landings_per_substep` is 0.
    fn substeps_due(&self) -> u32 {
        let n = &self.numerics;
        if n.landings_per_substep <= 0.0 {
            return 1;
        }
        let cap = n.max_substeps.max(1);
        let want = (self.landing_rate * n.h / n.landings_per_substep)
            .ceil()
            .clamp(1.0, cap as f64) as u32;
        want.max(self.last_substeps.div_ceil(2)).min(cap)
    }

    fn fail(&self, cause: impl Into<String>) -> StitchError {
        StitchError::StepFailed {
            time: self.time,
            cause: cause.into(),
        }
    }

    fn two_step(&self) -> bool {
        self.numerics.scheme == Scheme::Bdf2
    }

    /// The two-step scheme's plan for a sub-step of length `h` (see
    /// [`TwoStepPlan::build`]): the nozzle's two vertices move with the nozzle, the
    /// landed ones with the belt (their velocity).
    fn plan_two_step(&mut self, h: f64) {
        let th = &self.thread;
        let vn = self.nozzle.velocity;
        self.plan.build(th, h, self.h_prev, |i| {
            if i < 2 {
                Some(vn)
            } else if th.landed[i] {
                Some(th.vel[i])
            } else {
                None
            }
        });
    }

    /// Where vertex `i` ends the sub-step of length `h` if its velocity is `u`.
    fn end_position(&self, i: usize, u: Vec3, h: f64) -> Vec3 {
        if self.two_step() {
            self.plan.end_position(i, u, h)
        } else {
            self.thread.pos[i] + u * h
        }
    }

    /// The velocity that puts vertex `i` at `target` at the end of the sub-step.
    fn velocity_to(&self, i: usize, target: Vec3, h: f64) -> Vec3 {
        if self.two_step() {
            self.plan.velocity_to(i, target, h)
        } else {
            (target - self.thread.pos[i]) * (1.0 / h)
        }
    }

    /// End point of a vertex captured at its crossing time ([`Capture::Crossing`]):
    /// on the path from its position to `end` (where it would end the sub-step if
    /// free) at the fraction `theta` where the path crosses the belt, then moved
    /// with the belt for the rest of the sub-step.
    fn crossing_target(&self, i: usize, end: Vec3, h: f64) -> Vec3 {
        let r = self.thread.pos[i];
        let dz = r.z() - end.z();
        let theta = if dz > 0.0 {
            (r.z() / dz).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let land = r + (end - r) * theta + self.belt.velocity() * ((1.0 - theta) * h);
        Vec3::new(land.x(), land.y(), 0.0)
    }

    fn constrain(&mut self, landing: &[(usize, Vec3)]) {
        self.cons.clear();
        self.nozzle.constrain(&self.thread, &mut self.cons);
        self.belt.constrain(&self.thread, &mut self.cons);
        let d = self.thread.dofs();
        let vb = self.belt.velocity();
        let h = self.landing_h;
        for &(i, target) in landing {
            match self.numerics.capture {
                Capture::Exact => {
                    let uz = if self.two_step() {
                        self.velocity_to(i, Vec3::ZERO, h).z()
                    } else {
                        -self.thread.pos[i].z() / h
                    };
                    self.cons.fixed.push((d.u(i, 2), uz));
                }
                Capture::Stop => self.cons.vertex(&d, i, vb),
                Capture::Crossing => {
                    let u = self.velocity_to(i, target, h);
                    self.cons.vertex(&d, i, u);
                }
            }
        }
    }

    /// One (sub)step of length `h`; `same_state`: nothing changed since the last
    /// assembly but the step length (a halved step's first half).
    fn advance(
        &mut self,
        h: f64,
        depth: u32,
        same_state: bool,
        rep: &mut StepReport,
    ) -> Result<()> {
        self.landing_h = h;
        let vel0 = self.thread.vel.clone();
        let spin0 = self.thread.spin.clone();
        let unilateral =
            self.numerics.landing == Landing::RollBack && self.numerics.capture != Capture::Stop;
        let two = self.two_step();
        if two {
            self.plan_two_step(h);
        }
        let th = &self.thread;
        // Predict the landings from the velocities at the start of the step, so that
        // the first solve is usually the right one.
        // Only the lowest such vertex: its capture slows down the vertices above it.
        let mut landing: Vec<(usize, Vec3)> = if unilateral {
            (2..th.n_vertices())
                .rev()
                .find(|&i| !th.landed[i] && self.end_position(i, th.vel[i], h).z() < 0.0)
                .map(|i| {
                    (
                        i,
                        self.crossing_target(i, self.end_position(i, th.vel[i], h), h),
                    )
                })
                .into_iter()
                .collect()
        } else {
            Vec::new()
        };
        let mut released: Vec<usize> = Vec::new();
        if two {
            self.stepper.assemble_two_step(
                &self.model,
                &self.thread,
                h,
                self.inertia,
                &self.plan.view(),
            );
        } else if same_state {
            self.stepper.reassemble(&self.model, &self.thread, h);
        } else {
            self.stepper
                .assemble(&self.model, &self.thread, h, self.inertia);
        }
        loop {
            self.constrain(&landing);
            if self.numerics.landing == Landing::Project {
                // No roll-back: the assembled matrix is factored in place.
                self.stepper
                    .solve_velocities_final(&mut self.thread, &self.cons)
                    .map_err(|e| self.fail(e.to_string()))?;
                break;
            }
            // A roll-back changes only the constraints: the assembled system is reused.
            self.stepper
                .solve_velocities(&mut self.thread, &self.cons)
                .map_err(|e| self.fail(e.to_string()))?;
            let th = &self.thread;
            let d = th.dofs();
            // Unilateral contact: a capture the belt would have to pull down (the
            // vertex would not reach the belt without it) is released, once.
            let (keep, release): (Vec<(usize, Vec3)>, Vec<(usize, Vec3)>) = if unilateral {
                landing.iter().partition(|&&(i, _)| {
                    released.contains(&i) || self.stepper.reaction(d.u(i, 2)) >= 0.0
                })
            } else {
                (landing.clone(), Vec::new())
            };
            let new: Vec<(usize, Vec3)> = (2..th.n_vertices())
                .filter(|&i| !th.landed[i] && !landing.iter().any(|&(j, _)| j == i))
                .filter_map(|i| {
                    let end = self.end_position(i, th.vel[i], h);
                    (end.z() < 0.0).then(|| (i, self.crossing_target(i, end, h)))
                })
                .collect();
            if new.is_empty() && release.is_empty() {
                break;
            }
            // Discard this solve.
            self.thread.vel.clone_from(&vel0);
            self.thread.spin.clone_from(&spin0);
            rep.rollbacks += 1;
            if keep.len() + new.len() > self.numerics.max_captures
                && depth < self.numerics.max_halvings
            {
                self.advance(0.5 * h, depth + 1, true, rep)?;
                return self.advance(0.5 * h, depth + 1, false, rep);
            }
            released.extend(release.iter().map(|&(i, _)| i));
            landing = keep;
            landing.extend(new);
        }
        self.finish_substep(h, &landing, &vel0, rep)
    }

    fn finish_substep(
        &mut self,
        h: f64,
        landing: &[(usize, Vec3)],
        vel0: &[Vec3],
        rep: &mut StepReport,
    ) -> Result<()> {
        self.substep += 1;
        rep.substeps += 1;
        let two = self.two_step();
        let th = &mut self.thread;
        let n = th.n_vertices();
        for i in 2..n {
            if !th.landed[i] && th.vel[i].norm() > self.numerics.max_speed {
                return Err(StitchError::StepFailed {
                    time: self.time,
                    cause: format!("runaway velocity {:.3e} at vertex {i}", th.vel[i].norm()),
                });
            }
        }
        if two {
            self.plan
                .advance(th, h, vel0, 2..n, |th: &Thread, i| th.landed[i]);
            self.h_prev = h;
        } else {
            advance_positions(th, h, 2..n);
        }
        let vb = self.belt.velocity();
        for &(i, target) in landing {
            if self.numerics.capture == Capture::Crossing {
                th.pos[i] = target;
                th.vel[i] = vb;
            } else {
                th.pos[i] = Vec3::new(th.pos[i].x(), th.pos[i].y(), 0.0);
            }
            th.landed[i] = true;
            rep.captures += 1;
        }
        if self.numerics.landing == Landing::Project {
            for i in 2..n {
                if !th.landed[i] && th.pos[i].z() < 0.0 {
                    th.pos[i] = Vec3::new(th.pos[i].x(), th.pos[i].y(), 0.0);
                    th.landed[i] = true;
                    rep.captures += 1;
                }
            }
        }
        self.time += h;
        if self.nozzle.after_step(th, h, self.substep) {
            rep.emissions += 1;
        }
        if self.numerics.jitter > 0.0 {
            // A tiny seeded lateral jitter of the nozzle's two vertices keeps the
            // symmetry of planar states broken (model.md §10). Stateless: a hash of
            // (seed, sub-step), so checkpoints resume it exactly.
            let (jx, jy) = jitter_offsets(self.numerics.seed, self.substep);
            let off = Vec3::new(jx, jy, 0.0) * self.numerics.jitter;
            th.pos[0] += off;
            th.pos[1] += off;
        }
        let ne = th.n_edges();
        let first_landed_edge = (2..ne)
            .find(|&j| th.landed[j] && th.landed[j + 1])
            .unwrap_or(ne);
        rep.splits += adapt::refine(
            th,
            &self.numerics.refine,
            0.0,
            2..first_landed_edge,
            self.substep,
        ) as u32;
        rep.dropped += self.belt.truncate(th) as u32;
        th.check().map_err(|c| StitchError::StepFailed {
            time: self.time,
            cause: c,
        })?;
        Ok(())
    }
}
