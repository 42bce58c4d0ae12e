//! The sewing machine: nozzle, thread and belt advanced together (docs/model.md,
//! Time step, Nozzle, Belt and Adaptive refinement).
//!
//! One step of length `h` ([`Simulation::step`]) is taken in `m` equal sub-steps,
//! `m` from the running landing rate (`substeps_due`, [`Numerics::landings_per_substep`];
//! one when it is 0), each sub-step in stages, each a method of its own:
//! 0. *plan* (`plan_two_step`, [`Scheme::Bdf2`] only): each vertex's BDF coefficients
//!    and the positions extrapolated to the end of the sub-step;
//! 1. *prediction* (`predict_landing`): the lowest free vertex whose velocity at the
//!    start of the step takes it below the belt is captured from the first solve;
//! 2. *assembly* (`assemble`) of the linearised step ([`crate::stepper`]: implicit
//!    Euler, or BDF2 with the viscous matrix and the forces at the extrapolated
//!    positions, [`Scheme`]) and its *solve* (`solve_with_captures`) with the nozzle,
//!    the landed vertices, the spins of edges on the belt and the captures prescribed;
//! 3. **capture by roll-back**: a capture the belt would have to pull down is
//!    *released* (`release`, at most once per sub-step), a free vertex that would end
//!    below the belt is captured (`penetrating`), and the solve is discarded and redone
//!    (`discard_solve`) until no unexpected penetration remains and every capture is
//!    pushed up ([`Landing::RollBack`]). A captured vertex is by default prescribed
//!    to arrive exactly on the belt at the end of the step (`u_z = -z / h`,
//!    [`Capture`]; `crossing`: at its own crossing time). If more than `max_captures` vertices would land in one step, the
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
mod landing;
pub mod numerics;
pub mod start;

pub use numerics::{
    Capture, Landing, Numerics, Preset, Scheme, SubstepRate, deserialize_with_preset, parse_toml,
};

use crate::adapt;
use crate::bc::{Belt, Nozzle};
use crate::error::{Result, StitchError};
pub use crate::error::{StepCause, StepError};
use crate::math::Vec3;
use crate::model::Model;
use crate::stepper::{Constraints, Stepper, TwoStepPlan, advance_positions};
use crate::thread::Thread;
use serde::{Deserialize, Serialize};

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
    /// Thread length laid on the belt: the length of every edge whose second end
    /// landed in the step, measured as it lands.
    pub landed_length: f64,
    /// Edges split by refinement.
    pub splits: u32,
    /// Vertices removed by coarsening (merges).
    pub merges: u32,
    /// Vertices emitted.
    pub emissions: u32,
    /// Vertices dropped by truncation.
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
    /// Material constants and switches.
    pub model: Model,
    /// The nozzle (emission, jitter).
    pub nozzle: Nozzle,
    /// The belt (capture, truncation).
    pub belt: Belt,
    /// The thread.
    pub thread: Thread,
    /// Numerical parameters.
    pub numerics: Numerics,
    /// Whether inertia is on (off only for tests).
    pub inertia: bool,
    /// Simulated time.
    pub time: f64,
    /// Sub-steps taken so far (stamps edge births).
    pub substep: u64,
    #[serde(skip)]
    stepper: Stepper,
    #[serde(skip)]
    cons: Constraints,
    #[serde(skip)]
    landing_h: f64,
    /// Running mean of the landing rate (captures per unit time, or with
    /// `substep_rate = "landed_length"` the landed length per unit time over
    /// `l_near`), which sets the sub-steps of a step (see
    /// [`Numerics::landings_per_substep`]).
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
            landing_rate: 0.0,
            last_substeps: 1,
            h_prev: 0.0,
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

    /// Advance by one step of length `numerics.h` (the stages of the module doc;
    /// halved sub-steps when too many vertices land at once).
    ///
    /// The paper's vertical start at H^ = 0.5 over a still belt, 30 steps, then the
    /// contact point and the fluid's balance:
    ///
    /// ```
    /// use stitch::scenario::Scenario;
    ///
    /// // The default fluid (Pi1 = 610, Pi2 = 0.37, Pi3 = 0) and numerics (h = 0.1).
    /// let mut sim = Scenario::from_toml("[setup]\nheight = 0.5\n", "doc")?.build()?;
    /// let initial = sim.fluid_accounted();
    /// for _ in 0..30 {
    ///     let report = sim.step()?;
    ///     assert!(report.vertices > 3 && report.time == sim.time);
    /// }
    /// assert!((sim.time - 3.0).abs() < 1e-12);
    ///
    /// // The contact point: where the thread, followed down from the nozzle, first
    /// // reaches the height z_c (`numerics.contact_height`, 0.005) above the belt.
    /// let c = sim.contact().expect("the vertical start stands on the belt");
    /// assert!((c.point.z() - 0.005).abs() < 1e-12);
    /// assert!(c.point.x().hypot(c.point.y()) < 0.01); // still below the nozzle
    /// assert!(c.radius > 0.0);
    ///
    /// // Every drop of fluid emitted is in the thread or on the belt.
    /// let emitted = sim.nozzle.emitted;
    /// assert!(((sim.fluid_accounted() - initial - emitted) / emitted).abs() < 1e-12);
    /// # Ok::<(), stitch::StitchError>(())
    /// ```
    pub fn step(&mut self) -> Result<StepReport> {
        let mut rep = StepReport::default();
        self.thread.ensure_ids();
        let low = self.lowest_free(LOW_VERTICES);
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
            // Running mean of the landing rate over about five steps: captures per
            // unit time, or the landed length per unit time in nominal belt edges
            // (docs/model.md, Time step).
            let rate = match self.numerics.substep_rate {
                SubstepRate::Captures => rep.captures as f64 / h,
                SubstepRate::LandedLength => rep.landed_length / self.numerics.l_near / h,
            };
            self.landing_rate += 0.2 * (rate - self.landing_rate);
        }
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

    /// Sub-steps of the coming step: enough to keep the running landing rate at
    /// most `landings_per_substep` landings per sub-step (the demand
    /// `d = rate h / landings_per_substep`, `m = ceil(d)`), at most `max_substeps`,
    /// and at least half those of the last step (the two-step scheme's step ratio
    /// stays at most 2); one when `landings_per_substep` is 0. With a
    /// `substep_margin` `b > 0` the count rises at once but falls from the last
    /// step's `m` to `m' < m` only when `d <= m' (1 - b)`.
    fn substeps_due(&self) -> u32 {
        let n = &self.numerics;
        if n.landings_per_substep <= 0.0 {
            return 1;
        }
        let cap = n.max_substeps.max(1);
        let demand = self.landing_rate * n.h / n.landings_per_substep;
        let mut want = demand.ceil().clamp(1.0, cap as f64) as u32;
        if n.substep_margin > 0.0 && want < self.last_substeps {
            want = (demand / (1.0 - n.substep_margin))
                .ceil()
                .clamp(want as f64, self.last_substeps as f64) as u32;
        }
        want.max(self.last_substeps.div_ceil(2)).min(cap)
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
    /// exact or crossing capture.
    fn unilateral(&self) -> bool {
        self.numerics.landing == Landing::RollBack && self.numerics.capture != Capture::Stop
    }

    fn two_step(&self) -> bool {
        self.numerics.scheme == Scheme::Bdf2
    }

    /// **Plan** of the two-step scheme for a sub-step of length `h` (see
    /// [`TwoStepPlan::build`]): the nozzle's two vertices move with the nozzle, the
    /// landed ones with the belt (their velocity).
    fn plan_two_step(&mut self, h: f64) {
        let th = &self.thread;
        let vn = self.nozzle.velocity;
        self.plan.build(th, h, self.h_prev, |i| {
            if i < Nozzle::FIRST_FREE {
                Some(vn)
            } else if th.landed[i] {
                Some(th.vel[i])
            } else {
                None
            }
        });
    }

    /// **Assembly** of the step matrix and right-hand side for a step of length `h`;
    /// `same_state`: nothing changed since the last assembly but the step length (a
    /// halved step's first half), so the viscous matrix is reused.
    fn assemble(&mut self, h: f64, same_state: bool) {
        if self.two_step() {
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
    }

    /// Prescribe the nozzle, the belt and the captures `landing` (see [`Capture`]).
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
                    // The vertical velocity that ends the sub-step on the belt
                    // (`-z / h` with implicit Euler).
                    let uz = self.velocity_to(i, Vec3::ZERO, h).z();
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

    /// **Solve** the assembled system with the captures `landing`: new velocities in
    /// the thread. A roll-back changes only the constraints, so the assembled system
    /// (and the factor above the first changed row) is reused.
    fn solve_with_captures(&mut self, landing: &[(usize, Vec3)]) -> Result<()> {
        self.constrain(landing);
        let r = if self.numerics.landing == Landing::Project {
            // No roll-back will follow: the assembled matrix is factored in place.
            self.stepper
                .solve_velocities_final(&mut self.thread, &self.cons)
        } else {
            self.stepper.solve_velocities(&mut self.thread, &self.cons)
        };
        r.map_err(|e| self.fail(StepCause::Solve(e)))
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
        if self.two_step() {
            self.plan_two_step(h);
        }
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
            released.extend(release.iter().map(|&(i, _)| i));
            landing = keep;
            landing.extend(new);
        }
        self.finish_substep(h, &landing, &start.0, rep)
    }

    /// After the solve of a (sub)step of length `h` with the captures `landing`:
    /// runaway check, advance, landing, projection ([`Landing::Project`]), emission,
    /// jitter, refinement, truncation, and a check of the new state.
    /// `vel0`: the velocities at the start of the sub-step (the two-step scheme's
    /// history).
    fn finish_substep(
        &mut self,
        h: f64,
        landing: &[(usize, Vec3)],
        vel0: &[Vec3],
        rep: &mut StepReport,
    ) -> Result<()> {
        self.substep += 1;
        rep.substeps += 1;
        self.check_runaway()?;
        self.move_free_vertices(h, vel0);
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

    /// **Advance** of the vertices the nozzle does not hold (the nozzle places its
    /// own after the step): `r_i += h u_i` with implicit Euler; with BDF2
    /// `r_i = base_i + (h / a0) u_i` ([`TwoStepPlan::advance`], which also records
    /// each vertex's past), landed vertices moving with the belt.
    fn move_free_vertices(&mut self, h: f64, vel0: &[Vec3]) {
        let n = self.thread.n_vertices();
        if self.two_step() {
            self.plan.advance(
                &mut self.thread,
                h,
                vel0,
                Nozzle::free(n),
                |th: &Thread, i| th.landed[i],
            );
            self.h_prev = h;
        } else {
            advance_positions(&mut self.thread, h, Nozzle::free(n));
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
            &self.numerics.refine_profile(),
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
            &self.numerics.refine_profile(),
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
                "step failed at t = {}: factorisation of the step matrix failed at w^1 (edge 1: l = ",
                // Messages print times to 10 significant digits.
                format!("{t:.9e}").parse::<f64>().unwrap()
            )) && line.ends_with(&format!("at row {row}")),
            "{line}"
        );
    }

    /// docs/model.md, Time step: `m = ceil(d)` with `d = rate h / landings`; with a
    /// margin `b` the count rises at once and falls from `m'` to `m` only when
    /// `d <= m (1 - b)`; never below half the last count.
    #[test]
    fn the_sub_step_count_rises_at_once_and_falls_past_the_margin() {
        let mut s = sim();
        s.numerics.landings_per_substep = 3.0;
        let due = |s: &mut Simulation, per_step: f64, last: u32| {
            s.landing_rate = per_step / s.numerics.h;
            s.last_substeps = last;
            s.substeps_due()
        };
        // No margin: ceil(d), whatever the last count (down to half of it).
        assert_eq!(due(&mut s, 3.3, 1), 2);
        assert_eq!(due(&mut s, 2.9, 2), 1);
        assert_eq!(due(&mut s, 2.9, 8), 4);
        s.numerics.substep_margin = 0.2;
        assert_eq!(due(&mut s, 3.3, 1), 2);
        assert_eq!(due(&mut s, 7.0, 1), 3);
        // From 2: d = 0.9, 0.81 stay (above 1 - b = 0.8), 0.78 falls.
        assert_eq!(due(&mut s, 2.7, 2), 2);
        assert_eq!(due(&mut s, 2.43, 2), 2);
        assert_eq!(due(&mut s, 2.34, 2), 1);
        // From 3: d = 1.7 stays at 3 (> 2 x 0.8), 1.5 falls to 2, 0.6 to 1.
        assert_eq!(due(&mut s, 5.1, 3), 3);
        assert_eq!(due(&mut s, 4.5, 3), 2);
        assert_eq!(due(&mut s, 1.8, 3), 2);
        assert_eq!(due(&mut s, 1.8, 2), 1);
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
