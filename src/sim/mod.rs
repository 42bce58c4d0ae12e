//! The sewing machine: nozzle, thread and belt advanced together (model.md §6–9).
//!
//! One step of length `h` ([`Simulation::step`]), each stage a method of its own:
//! 1. *prediction* (`predict_landing`): the lowest free vertex whose velocity at the
//!    start of the step takes it below the belt is captured from the first solve;
//! 2. *assembly* (`assemble`) of the linearised implicit Euler step
//!    ([`crate::stepper`]) and its *solve* (`solve_with_captures`) with the nozzle,
//!    the landed vertices, the spins of edges on the belt and the captures prescribed;
//! 3. **capture by roll-back**: a capture the belt would have to pull down is
//!    *released* (`release`, at most once per sub-step), a free vertex that would end
//!    below the belt is captured (`penetrating`), and the solve is discarded and redone
//!    (`discard_solve`) until no unexpected penetration remains and every capture is
//!    pushed up ([`Landing::RollBack`]). A captured vertex is by default prescribed
//!    to arrive exactly on the belt at the end of the step (`u_z = -z / h`,
//!    [`Capture`]). If more than `max_captures` vertices would land in one step, the
//!    step is *halved* (`halve`, recursively, up to `max_halvings` times): a
//!    linearised scheme captures only a few vertices per step accurately. The naive
//!    alternative ([`Landing::Project`]) projects penetrating vertices onto the belt
//!    after the step, for comparison;
//! 4. `finish_substep`: *runaway check* (`check_runaway`), *advance* of the free
//!    vertices (`move_free_vertices`), *landing* of the captured ones (`land`),
//!    *projection* (`project_onto_belt`, [`Landing::Project`] only);
//! 5. *emission* at the nozzle (`emit`), the nozzle *jitter* ([`Nozzle::jitter`]),
//!    *refinement* (`refine`), *coarsening* (`coarsen`), *truncation* of the landed
//!    tail (`truncate`), and a check of the new state.

pub mod checkpoint;
pub mod contact;
pub mod start;

use crate::adapt::{self, RefineProfile};
use crate::bc::{Belt, Nozzle};
use crate::error::{Result, StitchError};
pub use crate::error::{StepCause, StepError};
use crate::math::Vec3;
use crate::model::Model;
use crate::stepper::{Constraints, Stepper, advance_positions};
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
    /// number of releases changes Omega at H^ = 0.86 by 1e-5). With `capture = "stop"` no capture is predicted or released
    /// ([`Landing::RollBackGreedy`]). Written `active_set` before 0.2.
    #[default]
    #[serde(alias = "active_set")]
    RollBack,
    /// Greedy roll-back (the default before 0.2): every vertex the trial solve sends
    /// below the belt is captured and kept, including those that the capture of a
    /// lower vertex would have held above it; they land in bursts.
    RollBackGreedy,
    /// Naive: project penetrating vertices onto the belt after the step.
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
}

/// Numerical parameters of a run.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Numerics {
    /// Time step `h` (dimensionless).
    pub h: f64,
    /// Capture method.
    pub landing: Landing,
    /// How roll-back constrains a captured vertex.
    pub capture: Capture,
    /// Most vertices captured in one (sub)step before the step is halved.
    pub max_captures: usize,
    /// Most successive halvings of one step.
    pub max_halvings: u32,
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
            landing: Landing::RollBack,
            capture: Capture::Exact,
            max_captures: 3,
            max_halvings: 5,
            refine: RefineProfile {
                l_far: 0.01,
                l_near: 0.005,
                decay: 0.1,
                min_volume: 0.0,
                merge_fraction: adapt::MERGE_FRACTION,
            },
            contact_height: 0.005,
            max_speed: 1e3,
            jitter: 0.0,
            seed: 1,
        }
    }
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
    /// Edges split by refinement, vertices removed by coarsening (merges), vertices
    /// emitted, vertices dropped.
    pub splits: u32,
    pub merges: u32,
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

/// Free vertices nearest the belt whose accelerations [`StepReport`] reports.
const LOW_VERTICES: usize = 5;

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

    /// Advance by one step of length `numerics.h` (the stages of the module doc;
    /// halved sub-steps when too many vertices land at once).
    pub fn step(&mut self) -> Result<StepReport> {
        let mut rep = StepReport::default();
        self.thread.ensure_ids();
        let low = self.lowest_free(LOW_VERTICES);
        let h = self.numerics.h;
        self.advance(h, 0, false, &mut rep)?;
        self.low_accelerations(&low, h, &mut rep);
        rep.time = self.time;
        rep.vertices = self.thread.n_vertices();
        Ok(rep)
    }

    /// Identity and velocity of the `k` free vertices nearest the belt end of the
    /// thread (the last free ones).
    fn lowest_free(&self, k: usize) -> Vec<(u64, Vec3)> {
        let th = &self.thread;
        Nozzle::free(th.n_vertices())
            .rev()
            .filter(|&i| !th.landed[i])
            .take(k)
            .map(|i| (th.id[i], th.vel[i]))
            .collect()
    }

    /// The report's accelerations of the vertices `low` (identity, velocity at the
    /// start of the step) that are still free at its end.
    fn low_accelerations(&self, low: &[(u64, Vec3)], h: f64, rep: &mut StepReport) {
        let th = &self.thread;
        for &(id, u0) in low {
            if let Some(i) = th.index_of(id)
                && !th.landed[i]
            {
                let du = th.vel[i] - u0;
                rep.max_low_acceleration = rep.max_low_acceleration.max(du.norm() / h);
                rep.max_low_vertical_acceleration =
                    rep.max_low_vertical_acceleration.max(du.z().abs() / h);
            }
        }
    }

    /// The step failed at the current time (the start of the failing sub-step).
    fn fail(&self, cause: StepCause) -> StitchError {
        StepError {
            time: self.time,
            cause,
        }
        .into()
    }

    /// Whether captures are unilateral (predicted and released): roll-back with
    /// exact capture.
    fn unilateral(&self) -> bool {
        self.numerics.landing == Landing::RollBack && self.numerics.capture == Capture::Exact
    }

    /// **Prediction**: the lowest free vertex whose velocity at the start of the step
    /// takes it below the belt within `h` (unilateral captures only): captured from
    /// the first solve, which is then usually the right one. Only the lowest: its
    /// capture slows down the vertices above it.
    fn predict_landing(&self, h: f64) -> Vec<usize> {
        if !self.unilateral() {
            return Vec::new();
        }
        let th = &self.thread;
        Nozzle::free(th.n_vertices())
            .rev()
            .find(|&i| !th.landed[i] && th.pos[i].z() + h * th.vel[i].z() < 0.0)
            .into_iter()
            .collect()
    }

    /// **Assembly** of the step matrix and right-hand side for a step of length `h`;
    /// `same_state`: nothing changed since the last assembly but the step length (a
    /// halved step's first half), so the viscous matrix is reused.
    fn assemble(&mut self, h: f64, same_state: bool) {
        if same_state {
            self.stepper.reassemble(&self.model, &self.thread, h);
        } else {
            self.stepper
                .assemble(&self.model, &self.thread, h, self.inertia);
        }
    }

    /// Prescribe the nozzle, the belt and the captures `landing` (see [`Capture`]).
    fn constrain(&mut self, landing: &[usize]) {
        self.cons.clear();
        self.nozzle.constrain(&self.thread, &mut self.cons);
        self.belt.constrain(&self.thread, &mut self.cons);
        let d = self.thread.dofs();
        let vb = self.belt.velocity();
        for &i in landing {
            match self.numerics.capture {
                Capture::Exact => {
                    let uz = -self.thread.pos[i].z() / self.landing_h;
                    self.cons.fixed.push((d.u(i, 2), uz));
                }
                Capture::Stop => self.cons.vertex(&d, i, vb),
            }
        }
    }

    /// **Solve** the assembled system with the captures `landing`: new velocities in
    /// the thread. A roll-back changes only the constraints, so the assembled system
    /// (and the factor above the first changed row) is reused.
    fn solve_with_captures(&mut self, landing: &[usize]) -> Result<()> {
        self.constrain(landing);
        self.stepper
            .solve_velocities(&mut self.thread, &self.cons)
            .map_err(|e| self.fail(StepCause::Solve(e)))
    }

    /// **Release** (unilateral contact): split the captures `landing` into those kept
    /// and those the belt would have to pull down (the vertex would not reach the belt
    /// without them), which are released — each at most once per (sub-)step
    /// (`released`), so that the roll-back loop ends.
    fn release(&self, landing: &[usize], released: &[usize]) -> (Vec<usize>, Vec<usize>) {
        if !self.unilateral() {
            return (landing.to_vec(), Vec::new());
        }
        let d = self.thread.dofs();
        landing
            .iter()
            .partition(|&&i| released.contains(&i) || self.stepper.reaction(d.u(i, 2)) >= 0.0)
    }

    /// **Penetration**: the free vertices, not captured yet, that the solved
    /// velocities take below the belt within `h`.
    fn penetrating(&self, h: f64, landing: &[usize]) -> Vec<usize> {
        let th = &self.thread;
        Nozzle::free(th.n_vertices())
            .filter(|&i| !th.landed[i] && !landing.contains(&i))
            .filter(|&i| th.pos[i].z() + h * th.vel[i].z() < 0.0)
            .collect()
    }

    /// **Roll-back**: discard the last solve, restoring the velocities and spins at
    /// the start of the (sub-)step.
    fn discard_solve(&mut self, start: &(Vec<Vec3>, Vec<f64>), rep: &mut StepReport) {
        self.thread.vel.clone_from(&start.0);
        self.thread.spin.clone_from(&start.1);
        rep.rollbacks += 1;
    }

    /// **Halving**: take the (sub-)step of length `h` as two halves one level deeper
    /// (the first reuses the viscous matrix: nothing but `h` changed).
    fn halve(&mut self, h: f64, depth: u32, rep: &mut StepReport) -> Result<()> {
        self.advance(0.5 * h, depth + 1, true, rep)?;
        self.advance(0.5 * h, depth + 1, false, rep)
    }

    /// One (sub)step of length `h` at halving depth `depth`: prediction, assembly,
    /// then solve, release and penetration until the captures are consistent (each
    /// inconsistent solve rolled back, the step halved when too many vertices land),
    /// then [`finish_substep`](Self::finish_substep). `same_state`: see
    /// [`assemble`](Self::assemble).
    fn advance(
        &mut self,
        h: f64,
        depth: u32,
        same_state: bool,
        rep: &mut StepReport,
    ) -> Result<()> {
        self.landing_h = h;
        let start = (self.thread.vel.clone(), self.thread.spin.clone());
        let mut landing = self.predict_landing(h);
        let mut released: Vec<usize> = Vec::new();
        self.assemble(h, same_state);
        loop {
            self.solve_with_captures(&landing)?;
            if self.numerics.landing == Landing::Project {
                break;
            }
            let (keep, release) = self.release(&landing, &released);
            let new = self.penetrating(h, &landing);
            if new.is_empty() && release.is_empty() {
                break;
            }
            self.discard_solve(&start, rep);
            if keep.len() + new.len() > self.numerics.max_captures
                && depth < self.numerics.max_halvings
            {
                return self.halve(h, depth, rep);
            }
            released.extend(release);
            landing = keep;
            landing.extend(new);
        }
        self.finish_substep(h, &landing, rep)
    }

    /// After the solve of a (sub)step of length `h` with the captures `landing`:
    /// runaway check, advance, landing, projection ([`Landing::Project`]), emission,
    /// jitter, refinement, truncation, and a check of the new state.
    fn finish_substep(&mut self, h: f64, landing: &[usize], rep: &mut StepReport) -> Result<()> {
        self.substep += 1;
        rep.substeps += 1;
        self.check_runaway()?;
        self.move_free_vertices(h);
        self.land(landing, rep);
        if self.numerics.landing == Landing::Project {
            self.project_onto_belt(rep);
        }
        self.time += h;
        self.emit(h, rep);
        self.nozzle.jitter(
            &mut self.thread,
            self.numerics.jitter,
            self.numerics.seed,
            self.substep,
        );
        self.refine(rep);
        self.coarsen(rep);
        self.truncate(rep);
        self.check_state()
    }

    /// **Runaway check**: a free vertex faster than `numerics.max_speed` stops the run.
    fn check_runaway(&self) -> Result<()> {
        let th = &self.thread;
        for i in Nozzle::free(th.n_vertices()) {
            if !th.landed[i] && th.vel[i].norm() > self.numerics.max_speed {
                return Err(self.fail(StepCause::Runaway {
                    speed: th.vel[i].norm(),
                    vertex: i,
                }));
            }
        }
        Ok(())
    }

    /// **Advance**: `r_i += h u_i` for the vertices the nozzle does not hold (the
    /// nozzle places its own after the step).
    fn move_free_vertices(&mut self, h: f64) {
        let n = self.thread.n_vertices();
        advance_positions(&mut self.thread, h, Nozzle::free(n));
    }

    /// **Landing**: the captured vertices are put on the belt and become landed.
    fn land(&mut self, landing: &[usize], rep: &mut StepReport) {
        let th = &mut self.thread;
        for &i in landing {
            th.pos[i] = Vec3::new(th.pos[i].x(), th.pos[i].y(), 0.0);
            th.landed[i] = true;
            rep.captures += 1;
        }
    }

    /// **Projection** ([`Landing::Project`]): free vertices below the belt are put on
    /// it and become landed.
    fn project_onto_belt(&mut self, rep: &mut StepReport) {
        let th = &mut self.thread;
        for i in Nozzle::free(th.n_vertices()) {
            if !th.landed[i] && th.pos[i].z() < 0.0 {
                th.pos[i] = Vec3::new(th.pos[i].x(), th.pos[i].y(), 0.0);
                th.landed[i] = true;
                rep.captures += 1;
            }
        }
    }

    /// **Emission**: the nozzle moves, feeds the inflow edge and emits a vertex when
    /// it is due ([`Nozzle::after_step`]).
    fn emit(&mut self, h: f64, rep: &mut StepReport) {
        if self.nozzle.after_step(&mut self.thread, h, self.substep) {
            rep.emissions += 1;
        }
    }

    /// **Refinement** ([`adapt::refine`]) of the free thread: the edges between the
    /// nozzle and the first edge lying on the belt.
    fn refine(&mut self, rep: &mut StepReport) {
        let th = &mut self.thread;
        let ne = th.n_edges();
        let first_landed_edge = (Nozzle::FIRST_FREE..ne)
            .find(|&j| th.landed[j] && th.landed[j + 1])
            .unwrap_or(ne);
        rep.splits += adapt::refine(
            th,
            &self.numerics.refine,
            0.0,
            Nozzle::FIRST_FREE..first_landed_edge,
            self.substep,
        ) as u32;
    }

    /// **Coarsening** ([`adapt::coarsen`]) of the same edges: those crushed below
    /// `merge_fraction` of their nominal length are merged.
    fn coarsen(&mut self, rep: &mut StepReport) {
        let th = &mut self.thread;
        let ne = th.n_edges();
        let first_landed_edge = (Nozzle::FIRST_FREE..ne)
            .find(|&j| th.landed[j] && th.landed[j + 1])
            .unwrap_or(ne);
        let c = adapt::coarsen(
            th,
            &self.numerics.refine,
            0.0,
            Nozzle::FIRST_FREE..first_landed_edge,
            self.substep,
        );
        rep.merges += c.merges as u32;
        rep.splits += c.resplits as u32;
    }

    /// **Truncation** of the laid thread ([`Belt::truncate`]).
    fn truncate(&mut self, rep: &mut StepReport) {
        rep.dropped += self.belt.truncate(&mut self.thread) as u32;
    }

    /// Every stored number finite and every volume positive, or the step fails.
    fn check_state(&self) -> Result<()> {
        self.thread
            .check()
            .map_err(|c| self.fail(StepCause::BadState(c)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::{LinalgError, SolveError, chain};

    fn sim() -> Simulation {
        let fluid = crate::units::Dimensionless::from_groups(crate::units::Groups {
            pi1: 610.0,
            pi2: 0.37,
            pi3: 0.0,
        })
        .unwrap();
        start::vertical(
            &fluid,
            0.5,
            0.0,
            &start::VerticalStart::default(),
            Some(0.0025),
            3.0,
            Numerics::default(),
            Model::default(),
        )
        .unwrap()
    }

    #[test]
    fn a_failed_solve_keeps_its_time_its_unknown_and_its_pivot_row() {
        let mut s = sim();
        for _ in 0..3 {
            s.step().unwrap();
        }
        let t = s.time;
        // A negative viscosity makes the viscous matrix negative: the first free
        // unknown, the spin of the inflow edge (massless), fails.
        s.model.mu = -1.0;
        let e = s.step().unwrap_err();
        let StitchError::Step(StepError { time, cause }) = &e else {
            panic!("{e:?}")
        };
        assert_eq!(*time, t);
        let StepCause::Solve(SolveError::Factor {
            unknown,
            near,
            source,
        }) = cause
        else {
            panic!("{cause:?}")
        };
        let row = s.thread.dofs().w(1);
        assert_eq!(unknown, "w^1");
        assert!(near.starts_with("edge 1: l = "), "{near}");
        assert!(matches!(source, LinalgError::NonPositivePivot { row: r, .. } if *r == row));
        let line = chain(&e);
        assert!(
            line.starts_with(&format!(
                "step failed at t = {t}: Cholesky factorisation failed at w^1 (edge 1: l = "
            )) && line.ends_with(&format!("at row {row}")),
            "{line}"
        );
    }

    #[test]
    fn a_runaway_names_the_vertex() {
        let mut s = sim();
        s.numerics.max_speed = 1e-3;
        let e = chain(&s.step().unwrap_err());
        assert!(
            e.starts_with("step failed at t = 0: runaway velocity") && e.contains("at vertex"),
            "{e}"
        );
    }
}
