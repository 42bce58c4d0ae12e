//! The belt's side of a (sub-)step of [`Simulation`] (docs/model.md, Belt): which
//! vertices are captured, released or found penetrating the belt, where a capture is
//! prescribed to end, and the landing and projection that put vertices on the belt.
//! The stages are called from [`Simulation::step`]'s sub-step in `sim/mod.rs`.

use super::{Capture, Simulation, StepReport};
use crate::bc::Nozzle;
use crate::math::Vec3;
use crate::thread::Thread;

/// Length of the edges at vertex `i`, just landed, whose other end had landed: the
/// thread length it lays on the belt (each edge counted once, when its second end
/// lands).
fn landed_edge_length(th: &Thread, i: usize) -> f64 {
    let mut l = 0.0;
    if i > 0 && th.landed[i - 1] {
        l += (th.pos[i] - th.pos[i - 1]).norm();
    }
    if i + 1 < th.n_vertices() && th.landed[i + 1] {
        l += (th.pos[i + 1] - th.pos[i]).norm();
    }
    l
}

impl Simulation {
    /// Where vertex `i` ends the sub-step of length `h` if its velocity is `u`.
    pub(super) fn end_position(&self, i: usize, u: Vec3, h: f64) -> Vec3 {
        if self.two_step() {
            self.plan.end_position(i, u, h)
        } else {
            self.thread.pos[i] + u * h
        }
    }

    /// The velocity that puts vertex `i` at `target` at the end of the sub-step.
    pub(super) fn velocity_to(&self, i: usize, target: Vec3, h: f64) -> Vec3 {
        if self.two_step() {
            self.plan.velocity_to(i, target, h)
        } else {
            (target - self.thread.pos[i]) * (1.0 / h)
        }
    }

    /// End point of a vertex captured at its crossing time ([`Capture::Crossing`])
    /// whose free velocity is `u`: on the path from its position to where it would
    /// end the sub-step, at the fraction `theta` where the path crosses the belt,
    /// then moved with the belt for the rest of the sub-step.
    pub(super) fn crossing_target(&self, i: usize, u: Vec3, h: f64) -> Vec3 {
        let r = self.thread.pos[i];
        let end = self.end_position(i, u, h);
        let dz = r.z() - end.z();
        let theta = if dz > 0.0 {
            (r.z() / dz).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let land = r + (end - r) * theta + self.belt.velocity() * ((1.0 - theta) * h);
        Vec3::new(land.x(), land.y(), 0.0)
    }

    /// A capture of vertex `i`: its end point for [`Capture::Crossing`] from its free
    /// velocity (the current one), unused otherwise.
    pub(super) fn capture_of(&self, i: usize, h: f64) -> (usize, Vec3) {
        let target = if self.numerics.capture == Capture::Crossing {
            self.crossing_target(i, self.thread.vel[i], h)
        } else {
            Vec3::ZERO
        };
        (i, target)
    }

    /// **Prediction**: the lowest free vertex whose velocity at the start of the step
    /// takes it below the belt within `h` (unilateral captures only): captured from
    /// the first solve, which is then usually the right one. Only the lowest: its
    /// capture slows down the vertices above it.
    pub(super) fn predict_landing(&self, h: f64) -> Vec<(usize, Vec3)> {
        if !self.unilateral() {
            return Vec::new();
        }
        let th = &self.thread;
        Nozzle::free(th.n_vertices())
            .rev()
            .find(|&i| !th.landed[i] && self.end_position(i, th.vel[i], h).z() < 0.0)
            .map(|i| self.capture_of(i, h))
            .into_iter()
            .collect()
    }

    /// **Release** (unilateral contact): split the captures `landing` into those kept
    /// and those the belt would have to pull down (the vertex would not reach the belt
    /// without them), which are released — each at most once per (sub-)step
    /// (`released`), so that the roll-back loop ends.
    #[allow(clippy::type_complexity)]
    pub(super) fn release(
        &self,
        landing: &[(usize, Vec3)],
        released: &[usize],
    ) -> (Vec<(usize, Vec3)>, Vec<(usize, Vec3)>) {
        if !self.unilateral() {
            return (landing.to_vec(), Vec::new());
        }
        let d = self.thread.dofs();
        landing
            .iter()
            .partition(|&&(i, _)| released.contains(&i) || self.stepper.reaction(d.u(i, 2)) >= 0.0)
    }

    /// **Penetration**: the free vertices, not captured yet, that the solved
    /// velocities take below the belt within `h`.
    pub(super) fn penetrating(&self, h: f64, landing: &[(usize, Vec3)]) -> Vec<(usize, Vec3)> {
        let th = &self.thread;
        Nozzle::free(th.n_vertices())
            .filter(|&i| !th.landed[i] && !landing.iter().any(|&(j, _)| j == i))
            .filter(|&i| self.end_position(i, th.vel[i], h).z() < 0.0)
            .map(|i| self.capture_of(i, h))
            .collect()
    }

    /// **Landing**: the captured vertices are put on the belt and become landed
    /// (with [`Capture::Crossing`], at their crossing end point and the belt's
    /// velocity).
    pub(super) fn land(&mut self, landing: &[(usize, Vec3)], rep: &mut StepReport) {
        let vb = self.belt.velocity();
        let crossing = self.numerics.capture == Capture::Crossing;
        let th = &mut self.thread;
        for &(i, target) in landing {
            if crossing {
                th.pos[i] = target;
                th.vel[i] = vb;
            } else {
                th.pos[i] = Vec3::new(th.pos[i].x(), th.pos[i].y(), 0.0);
            }
            th.landed[i] = true;
            rep.captures += 1;
            rep.landed_length += landed_edge_length(th, i);
        }
    }

    /// **Projection** ([`Landing::Project`](super::Landing::Project)): free vertices below the belt are put on
    /// it and become landed.
    pub(super) fn project_onto_belt(&mut self, rep: &mut StepReport) {
        let th = &mut self.thread;
        for i in Nozzle::free(th.n_vertices()) {
            if !th.landed[i] && th.pos[i].z() < 0.0 {
                th.pos[i] = Vec3::new(th.pos[i].x(), th.pos[i].y(), 0.0);
                th.landed[i] = true;
                rep.captures += 1;
                rep.landed_length += landed_edge_length(th, i);
            }
        }
    }
}
