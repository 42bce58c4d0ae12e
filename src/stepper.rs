//! Linearised implicit Euler step (docs/model.md, Time step; seed eq. (19)–(22)), the
//! paper's "semi-implicit" scheme:
//!
//! ```text
//! (M/h + H(r^n) + h K_gamma) q^{n+1} = (M/h) q^n + F_ext(r^n)
//! r^{n+1} = r^n + h u^{n+1}
//! ```
//!
//! with `M` the lumped masses on velocity rows (zero on spin rows) and `K_gamma` the
//! implicitly treated capillary stiffness. Prescribed unknowns (nozzle, belt) replace
//! their rows by identity rows, which keeps the band. In quasi-static mode
//! (`inertia = false`) the `M/h` terms are dropped (weight kept): `H q = F_ext`.
//!
//! [`Stepper::solve`] computes the new velocities; the caller advances positions,
//! so that boundary conditions can prescribe how their own vertices move.
//!
//! The two-step scheme (linearised variable-step BDF2, [`TwoStep`],
//! [`Stepper::assemble_two_step`], [`TwoStepPlan`]) assembles the same system at
//! positions extrapolated to the end of the step, with each vertex's BDF
//! coefficients on its mass.

pub use crate::error::SolveError;
use crate::linalg::{LinalgError, SymBanded};
use crate::math::Vec3;
use crate::model::{ModeSplit, Model};
use crate::thread::{DofMap, Geometry, Thread};

/// Coefficients of a backward differentiation formula for one vertex,
/// `a0 y^{n+1} + a1 y^n + a2 y^{n-1} = h f^{n+1}` (docs/model.md, Time step).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bdf {
    /// Coefficient of `y^{n+1}`.
    pub a0: f64,
    /// Coefficient of `y^n`.
    pub a1: f64,
    /// Coefficient of `y^{n-1}` (0 for implicit Euler).
    pub a2: f64,
}

impl Bdf {
    /// Implicit Euler (BDF1): `y^{n+1} - y^n = h f^{n+1}`.
    pub const EULER: Bdf = Bdf {
        a0: 1.0,
        a1: -1.0,
        a2: 0.0,
    };

    /// Variable-step BDF2 for the step ratio `omega = h_n / h_{n-1}`:
    /// `a0 = (1 + 2 omega) / (1 + omega)`, `a1 = -(1 + omega)`,
    /// `a2 = omega^2 / (1 + omega)` (3/2, -2, 1/2 at constant step).
    pub fn bdf2(omega: f64) -> Bdf {
        Bdf {
            a0: (1.0 + 2.0 * omega) / (1.0 + omega),
            a1: -(1.0 + omega),
            a2: omega * omega / (1.0 + omega),
        }
    }

    /// The part of `y^{n+1}` known before the step, `(-a1 y^n - a2 y^{n-1}) / a0`:
    /// `y^{n+1} = base + (h / a0) f^{n+1}`.
    pub fn base(&self, y: Vec3, y_prev: Vec3) -> Vec3 {
        (y * (-self.a1) - y_prev * self.a2) * (1.0 / self.a0)
    }
}

/// What the two-step scheme adds to the assembly of one step (docs/model.md, Time step): the linearised BDF2 step
///
/// ```text
/// (a0 M/h + H(r~) + c K(r~)) q^{n+1} = (M/h)(-a1 u^n - a2 u^{n-1}) + F(r~) + K(r~) (r~ - r^)
/// r^{n+1} = base + (h/a0) u^{n+1},   r^ = base + (h/a0 - c) u^n
/// ```
///
/// with `r~` positions extrapolated to the end of the step (where `H` and `F` are
/// evaluated), one [`Bdf`] per vertex, and `c = h / a0` of the common step.
#[derive(Clone, Copy, Debug)]
pub struct TwoStep<'a> {
    /// `r~`, one per vertex.
    pub geom: &'a [Vec3],
    /// One per vertex.
    pub coef: &'a [Bdf],
    /// `u^{n-1}`, one per vertex (read where `a2 != 0`).
    pub prev_vel: &'a [Vec3],
    /// `base` of each vertex's position (see [`Bdf::base`]).
    pub base: &'a [Vec3],
    /// `c`, the factor of the implicit capillary stiffness.
    pub stiffness_factor: f64,
}

/// The per-vertex data of one sub-step of the two-step scheme ([`TwoStep`]),
/// built from the thread and its history.
#[derive(Clone, Debug, Default)]
pub struct TwoStepPlan {
    /// `r~`, the positions extrapolated to the end of the sub-step, one per vertex.
    pub geom: Vec<Vec3>,
    /// BDF coefficients, one per vertex.
    pub coef: Vec<Bdf>,
    /// `u^{n-1}`, one per vertex.
    pub prev_vel: Vec<Vec3>,
    /// `base` of each vertex's position (see [`Bdf::base`]).
    pub base: Vec<Vec3>,
    /// `c = h / a0` of the common step, the factor of the implicit capillary
    /// stiffness (docs/model.md, Time step).
    pub stiffness_factor: f64,
}

impl TwoStepPlan {
    /// Plan a sub-step of length `h` after one of length `h_prev` (0: none, the
    /// start): each free vertex gets BDF2 coefficients for the step ratio
    /// `h / h_prev` where it has a past (implicit Euler otherwise) and the
    /// extrapolated position `r~ = r^n + h u^n`; a vertex whose motion is prescribed
    /// (`moves(i)` gives its velocity: the nozzle's, the belt's) gets its actual end
    /// position `r^n + h v` and implicit Euler coefficients.
    pub fn build(
        &mut self,
        th: &Thread,
        h: f64,
        h_prev: f64,
        moves: impl Fn(usize) -> Option<Vec3>,
    ) {
        let nv = th.n_vertices();
        let bdf2 = (h_prev > 0.0).then(|| Bdf::bdf2(h / h_prev));
        // `Bdf::base` with its two factors computed once (the same products).
        let (neg_a1, a2, inv_a0) = bdf2.map_or((0.0, 0.0, 0.0), |b| (-b.a1, b.a2, 1.0 / b.a0));
        let euler = Bdf::EULER;
        for v in [&mut self.geom, &mut self.prev_vel, &mut self.base] {
            v.resize(nv, Vec3::ZERO);
        }
        self.coef.resize(nv, euler);
        let rows = self
            .geom
            .iter_mut()
            .zip(&mut self.coef)
            .zip(&mut self.prev_vel)
            .zip(&mut self.base)
            .enumerate();
        for (i, (((geom, coef), prev_vel), base)) in rows {
            let (r, u) = (th.pos[i], th.vel[i]);
            if let Some(v) = moves(i) {
                let end = r + v * h;
                *geom = end;
                *coef = euler;
                *prev_vel = u;
                // With the velocity unknown u, `base + h u` is the end position.
                *base = end - u * h;
                continue;
            }
            *geom = r + u * h;
            match (bdf2, th.prev.get(i).copied().flatten()) {
                (Some(b), Some(p)) => {
                    *coef = b;
                    *prev_vel = p.vel;
                    *base = (r * neg_a1 - p.pos * a2) * inv_a0;
                }
                _ => {
                    *coef = euler;
                    *prev_vel = u;
                    *base = r;
                }
            }
        }
        self.stiffness_factor = h / bdf2.map_or(1.0, |b| b.a0);
    }

    /// The view [`Stepper::assemble_two_step`] takes.
    pub fn view(&self) -> TwoStep<'_> {
        TwoStep {
            geom: &self.geom,
            coef: &self.coef,
            prev_vel: &self.prev_vel,
            base: &self.base,
            stiffness_factor: self.stiffness_factor,
        }
    }

    /// Where vertex `i` ends the sub-step of length `h` if its velocity is `u`.
    pub fn end_position(&self, i: usize, u: Vec3, h: f64) -> Vec3 {
        self.base[i] + u * (h / self.coef[i].a0)
    }

    /// The velocity that puts vertex `i` at `target` at the end of the sub-step.
    pub fn velocity_to(&self, i: usize, target: Vec3, h: f64) -> Vec3 {
        (target - self.base[i]) * (self.coef[i].a0 / h)
    }

    /// After the solve: record every vertex's past (its position and `vel0`, the
    /// velocities at the start of the sub-step) and move the vertices of `range`
    /// by the scheme, `r^{n+1} = base + (h / a0) u^{n+1}`, but for those
    /// `prescribed` moves at their velocity (`r + h u`).
    pub fn advance(
        &self,
        th: &mut Thread,
        h: f64,
        vel0: &[Vec3],
        range: std::ops::Range<usize>,
        prescribed: impl Fn(&Thread, usize) -> bool,
    ) {
        th.prev.clear();
        th.prev.extend(
            th.pos
                .iter()
                .zip(vel0)
                .map(|(&pos, &vel)| Some(crate::thread::Past { pos, vel })),
        );
        for i in range {
            th.pos[i] = if prescribed(th, i) {
                th.pos[i] + th.vel[i] * h
            } else {
                self.base[i] + th.vel[i] * (h / self.coef[i].a0)
            };
        }
    }
}

/// Prescribed values of some unknowns for one step (indices from [`DofMap`]).
#[derive(Clone, Debug, Default)]
pub struct Constraints {
    /// `(unknown, value)` pairs: the row of each unknown is replaced by `q_p = value`
    /// ([`SymBanded::prescribe`]). An unknown listed twice takes its last value.
    pub fixed: Vec<(usize, f64)>,
}

impl Constraints {
    /// Remove every prescription (keeping the allocation).
    pub fn clear(&mut self) {
        self.fixed.clear();
    }
    /// Prescribe the velocity of vertex `i`.
    pub fn vertex(&mut self, d: &DofMap, i: usize, u: crate::math::Vec3) {
        for k in 0..3 {
            self.fixed.push((d.u(i, k), u.0[k]));
        }
    }
    /// Prescribe the spin of edge `j`.
    pub fn spin(&mut self, d: &DofMap, j: usize, w: f64) {
        self.fixed.push((d.w(j), w));
    }
}

/// What one linear solve did, with the terms of its energy balance. The dot product
/// of the step `(M/h + H + h K_gamma) q^{n+1} = (M/h) q^n + F` with `h q^{n+1}` over
/// the free unknowns (prescribed unknowns doing no work) is
///
/// ```text
/// h F.u^{n+1} = dKE + 2 h D(q^{n+1}) + (1/2) |u^{n+1} - u^n|_M^2
///               + h^2 q^{n+1}.K_gamma q^{n+1}
/// ```
///
/// with `D(q) = (1/2) q.H q` and `dKE = KE(u^{n+1}) - KE(u^n)`. The report holds
/// every term but the last, the work of the implicit capillary stiffness, which is
/// zero without surface tension (docs/model.md, Time step; `tests/exact.rs` checks
/// the balance without surface tension).
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct SolveReport {
    /// Time step used.
    pub h: f64,
    /// Number of vertices.
    pub vertices: usize,
    /// Dissipation `D(q^{n+1})` at the frozen geometry, by mode.
    pub dissipation: ModeSplit,
    /// Power of the external forces on the free unknowns, `F_ext . u^{n+1}`.
    pub external_power: f64,
    /// Kinetic energy `(1/2) |u^n|_M^2` before the step (free vertices).
    pub kinetic_before: f64,
    /// Kinetic energy `(1/2) |u^{n+1}|_M^2` after the step (free vertices).
    pub kinetic_after: f64,
    /// `(1/2) |u^{n+1} - u^n|_M^2`, the numerical damping of implicit Euler.
    pub numerical_damping: f64,
    /// Largest `|u^{n+1} - u^n| / h` over vertices.
    pub max_acceleration: f64,
}

/// Scratch buffers for the step; sized on first use, reused afterwards.
#[derive(Clone, Debug)]
pub struct Stepper {
    /// The viscous matrix `H` alone (independent of `h`).
    band_visc: SymBanded,
    band_free: SymBanded,
    rhs_free: Vec<f64>,
    h: f64,
    inertia: bool,
    band: SymBanded,
    rhs: Vec<f64>,
    force: Vec<f64>,
    q_old: Vec<f64>,
    mass: Vec<f64>,
    free: Vec<bool>,
    /// Whether `band` holds the factor of the last solve since `assemble`, and the
    /// (sorted) unknowns it prescribed.
    factor_valid: bool,
    /// Whether `band_free` holds the assembled matrix (false after
    /// [`solve_velocities_final`](Stepper::solve_velocities_final) factored it).
    free_valid: bool,
    factor_ps: Vec<usize>,
    /// The geometry of the thread at the last assembly, the frozen configuration
    /// `r^n` of the step.
    pub geom: Geometry,
}

impl Default for Stepper {
    fn default() -> Self {
        Stepper {
            band_visc: SymBanded::new(0, DofMap::BANDWIDTH),
            band_free: SymBanded::new(0, DofMap::BANDWIDTH),
            rhs_free: Vec::new(),
            h: 0.0,
            inertia: true,
            band: SymBanded::new(0, DofMap::BANDWIDTH),
            rhs: Vec::new(),
            force: Vec::new(),
            q_old: Vec::new(),
            mass: Vec::new(),
            free: Vec::new(),
            factor_valid: false,
            free_valid: false,
            factor_ps: Vec::new(),
            geom: Geometry::default(),
        }
    }
}

impl Stepper {
    /// Empty buffers, sized at the first solve.
    pub fn new() -> Self {
        Self::default()
    }

    /// Solve for `q^{n+1}` and store it in `th.vel`, `th.spin`; positions untouched.
    pub fn solve(
        &mut self,
        model: &Model,
        th: &mut Thread,
        cons: &Constraints,
        h: f64,
        inertia: bool,
    ) -> Result<SolveReport, SolveError> {
        self.assemble(model, th, h, inertia);
        self.solve_assembled(model, th, cons)
    }

    /// Assemble `M/h + H + h K` and `(M/h) q^n + F` at the current state, before any
    /// constraint; [`solve_assembled`](Self::solve_assembled) can then be called
    /// several times with different constraints (roll-back) without re-assembling.
    pub fn assemble(&mut self, model: &Model, th: &Thread, h: f64, inertia: bool) {
        self.geom.update(th);
        model.write_viscous(th, &self.geom, &mut self.band_visc);
        self.assemble_step(model, th, h, inertia);
    }

    /// [`assemble`](Self::assemble) for the two-step scheme (see [`TwoStep`]): the
    /// geometry at `ts.geom`, the masses with each vertex's BDF coefficients.
    pub fn assemble_two_step(
        &mut self,
        model: &Model,
        th: &Thread,
        h: f64,
        inertia: bool,
        ts: &TwoStep,
    ) {
        let d = th.dofs();
        let n = d.len();
        let nv = th.n_vertices();
        assert!(
            ts.geom.len() == nv && ts.coef.len() == nv && ts.base.len() == nv,
            "one entry per vertex"
        );
        self.geom.update_at(th, ts.geom);
        // The viscous matrix goes straight into the step matrix: a two-step sub-step
        // is never re-assembled for another `h` at the same state.
        self.band_visc.reset(0);
        model.write_viscous(th, &self.geom, &mut self.band_free);
        self.h = h;
        self.inertia = inertia;
        self.factor_valid = false;
        self.free_valid = true;
        let g = &self.geom;
        let c = ts.stiffness_factor;
        model.add_implicit_stiffness(th, g, c, &mut self.band_free);
        model.masses(th, &mut self.mass);
        th.pack_q(&mut self.q_old);
        self.force.clear();
        self.force.resize(n, 0.0);
        model.add_external_force(th, g, &mut self.force);
        if model.gamma != 0.0 {
            // K (r~ - r^): the capillary force at the end of the step, linearised
            // about r~.
            let x: Vec<Vec3> = (0..nv)
                .map(|i| {
                    let b = ts.coef[i];
                    ts.geom[i] - ts.base[i] - th.vel[i] * (h / b.a0 - c)
                })
                .collect();
            model.add_implicit_stiffness_product(th, g, 1.0, &x, &mut self.force);
        }
        self.rhs_free.clear();
        self.rhs_free.extend_from_slice(&self.force);
        if inertia {
            for i in 0..nv {
                let b = ts.coef[i];
                let mh = self.mass[i] / h;
                let up = if b.a2 != 0.0 {
                    ts.prev_vel[i]
                } else {
                    Vec3::ZERO
                };
                for k in 0..3 {
                    let p = d.u(i, k);
                    self.band_free.add(p, p, b.a0 * mh);
                    self.rhs_free[p] += mh * (-b.a1 * self.q_old[p] - b.a2 * up.0[k]);
                }
            }
        }
    }

    /// [`assemble`](Self::assemble) for a new step length `h` at the same state
    /// (positions, volumes and velocities unchanged since the last `assemble`, as
    /// after a discarded solve): the viscous matrix, which does not depend on `h`,
    /// is reused. Same result as `assemble`, bit for bit.
    pub fn reassemble(&mut self, model: &Model, th: &Thread, h: f64) {
        assert_eq!(
            self.band_visc.order(),
            th.dofs().len(),
            "reassemble on a thread that changed since assemble"
        );
        self.assemble_step(model, th, h, self.inertia);
    }

    /// The `h`-dependent part of the assembly, on top of the viscous matrix.
    fn assemble_step(&mut self, model: &Model, th: &Thread, h: f64, inertia: bool) {
        let d = th.dofs();
        let n = d.len();
        self.h = h;
        self.inertia = inertia;
        self.factor_valid = false;
        self.free_valid = true;
        let g = &self.geom;
        self.band_free.copy_from(&self.band_visc);
        model.add_implicit_stiffness(th, g, h, &mut self.band_free);
        model.masses(th, &mut self.mass);
        th.pack_q(&mut self.q_old);
        self.force.clear();
        self.force.resize(n, 0.0);
        model.add_external_force(th, g, &mut self.force);
        self.rhs_free.clear();
        self.rhs_free.extend_from_slice(&self.force);
        if inertia {
            for i in 0..th.n_vertices() {
                let mh = self.mass[i] / h;
                for k in 0..3 {
                    let p = d.u(i, k);
                    self.band_free.add(p, p, mh);
                    self.rhs_free[p] += mh * self.q_old[p];
                }
            }
        }
    }

    /// Solve the system of the last [`assemble`](Self::assemble) under `cons`, for
    /// the same thread, and store the new velocities in `th`.
    pub fn solve_assembled(
        &mut self,
        model: &Model,
        th: &mut Thread,
        cons: &Constraints,
    ) -> Result<SolveReport, SolveError> {
        self.solve_velocities(th, cons)?;
        Ok(self.report(model, th))
    }

    /// [`solve_assembled`](Self::solve_assembled) without the energy report (the
    /// simulation loop does not use it): the same velocities.
    pub fn solve_velocities(
        &mut self,
        th: &mut Thread,
        cons: &Constraints,
    ) -> Result<(), SolveError> {
        let d = th.dofs();
        let n = d.len();
        assert_eq!(
            self.rhs_free.len(),
            n,
            "solve_assembled on a thread that changed since assemble"
        );
        assert!(self.free_valid, "solve after solve_velocities_final");
        // Roll-back re-solves the same matrix with a few more (or other) prescribed
        // unknowns near the belt end. Prescribing `p` changes rows `p..` only, and row
        // `i` of the factor depends only on rows `0..=i`: the factor rows
        // before the first prescribed unknown that differs from the previous solve's
        // are kept (bit-identical to a full factorisation).
        let mut ps: Vec<usize> = cons.fixed.iter().map(|c| c.0).collect();
        ps.sort_unstable();
        let r = if self.factor_valid && self.band.order() == n {
            let common = ps
                .iter()
                .zip(&self.factor_ps)
                .take_while(|(a, b)| a == b)
                .count();
            let next = |v: &[usize]| v.get(common).copied().unwrap_or(n);
            next(&ps).min(next(&self.factor_ps))
        } else {
            0
        };
        self.factor_valid = false;
        if r == 0 {
            self.band.copy_from(&self.band_free);
        } else {
            self.band.copy_rows_from(&self.band_free, r);
        }
        self.rhs.clone_from(&self.rhs_free);
        self.free.clear();
        self.free.resize(n, true);
        let w = DofMap::BANDWIDTH;
        for &(p, v) in &cons.fixed {
            // `SymBanded::prescribe`, with its right-hand side update from the
            // unconstrained matrix: `b -= A[:, p] v` over the not yet prescribed rows.
            self.band.prescribe_rows(p, r);
            if self.free[p] {
                for i in p.saturating_sub(w)..=(p + w).min(n - 1) {
                    if i != p && self.free[i] {
                        self.rhs[i] -= self.band_free.get(i, p) * v;
                    }
                }
            }
            self.rhs[p] = v;
            self.free[p] = false;
        }
        self.band.factor_from(r).map_err(|source| {
            let LinalgError::NonPositivePivot { row, .. } = source;
            SolveError::Factor {
                unknown: d.name(row),
                near: th.edges_near(row),
                source,
            }
        })?;
        self.factor_valid = true;
        self.factor_ps = ps;
        self.band.solve_in_place(&mut self.rhs);
        if let Some(p) = first_non_finite(&self.rhs) {
            return Err(SolveError::NonFinite { unknown: d.name(p) });
        }
        th.unpack_q(&self.rhs);
        Ok(())
    }

    /// [`solve_velocities`](Self::solve_velocities) for the last solve of an
    /// assembly (no roll-back will follow): the assembled matrix is constrained and
    /// factored in place, without a copy. The same velocities, bit for bit; the
    /// assembled system is then gone ([`reaction`](Self::reaction) and further
    /// solves need a new assembly).
    pub fn solve_velocities_final(
        &mut self,
        th: &mut Thread,
        cons: &Constraints,
    ) -> Result<(), SolveError> {
        let d = th.dofs();
        let n = d.len();
        assert_eq!(
            self.rhs_free.len(),
            n,
            "solve_assembled on a thread that changed since assemble"
        );
        assert!(self.free_valid, "solve after solve_velocities_final");
        self.free_valid = false;
        self.factor_valid = false;
        std::mem::swap(&mut self.band, &mut self.band_free);
        self.rhs.clone_from(&self.rhs_free);
        self.free.clear();
        self.free.resize(n, true);
        let w = DofMap::BANDWIDTH;
        for &(p, v) in &cons.fixed {
            // Move `A[:, p] v` to the free rows' right-hand side before row and
            // column `p` are cleared (the entries of free rows are still those of the
            // unconstrained matrix).
            if self.free[p] {
                for i in p.saturating_sub(w)..=(p + w).min(n - 1) {
                    if i != p && self.free[i] {
                        self.rhs[i] -= self.band.get(i, p) * v;
                    }
                }
            }
            self.band.prescribe_rows(p, 0);
            self.rhs[p] = v;
            self.free[p] = false;
        }
        self.band.factor_solve(&mut self.rhs).map_err(|source| {
            let LinalgError::NonPositivePivot { row, .. } = source;
            SolveError::Factor {
                unknown: d.name(row),
                near: th.edges_near(row),
                source,
            }
        })?;
        if let Some(p) = first_non_finite(&self.rhs) {
            return Err(SolveError::NonFinite { unknown: d.name(p) });
        }
        th.unpack_q(&self.rhs);
        Ok(())
    }

    /// The energy report of the last solve (its solution is `th`'s velocities).
    fn report(&self, model: &Model, th: &Thread) -> SolveReport {
        let d = th.dofs();
        let n = d.len();
        let (h, inertia) = (self.h, self.inertia);
        let g = &self.geom;
        let q = &self.rhs;
        let mut rep = SolveReport {
            h,
            vertices: th.n_vertices(),
            dissipation: model.dissipation(th, g, q),
            ..Default::default()
        };
        for p in 0..n {
            if self.free[p] {
                rep.external_power += self.force[p] * q[p];
            }
        }
        for i in 0..th.n_vertices() {
            let mut dv2 = 0.0;
            let mut free_vertex = true;
            for k in 0..3 {
                let p = d.u(i, k);
                free_vertex &= self.free[p];
                let dv = q[p] - self.q_old[p];
                dv2 += dv * dv;
                if self.free[p] && inertia {
                    let m = self.mass[i];
                    rep.kinetic_before += 0.5 * m * self.q_old[p] * self.q_old[p];
                    rep.kinetic_after += 0.5 * m * q[p] * q[p];
                    rep.numerical_damping += 0.5 * m * dv * dv;
                }
            }
            if free_vertex {
                rep.max_acceleration = rep.max_acceleration.max(dv2.sqrt() / h);
            }
        }
        rep
    }

    /// Force the constraint on unknown `p` exerts in the last solve,
    /// `(A q - b)_p` with the unconstrained system of the last
    /// [`assemble`](Self::assemble) and the solution `q` of the last
    /// [`solve_assembled`](Self::solve_assembled). For a vertical velocity row,
    /// positive means the constraint pushes the vertex up: released alone, the
    /// vertex would move further down than prescribed.
    pub fn reaction(&self, p: usize) -> f64 {
        assert!(self.free_valid, "reaction after solve_velocities_final");
        let q = &self.rhs;
        let w = DofMap::BANDWIDTH;
        let (lo, hi) = (p.saturating_sub(w), (p + w).min(q.len() - 1));
        let mut f = -self.rhs_free[p];
        for (k, qk) in q.iter().enumerate().take(hi + 1).skip(lo) {
            f += self.band_free.get(p, k) * qk;
        }
        f
    }

    /// Generalised velocity at the start of the last step.
    pub fn q_old(&self) -> &[f64] {
        &self.q_old
    }
}

/// The index of the first entry of `v` that is not finite: sums of `x * 0` in
/// eight independent lanes first (zero, but NaN where any `x` is infinite or NaN;
/// vector instructions), the search only when one is not zero.
fn first_non_finite(v: &[f64]) -> Option<usize> {
    let mut acc = [0.0f64; 8];
    let chunks = v.chunks_exact(8);
    let rest = chunks.remainder();
    for c in chunks {
        for k in 0..8 {
            acc[k] += c[k] * 0.0;
        }
    }
    for (a, x) in acc.iter_mut().zip(rest) {
        *a += x * 0.0;
    }
    if acc.iter().all(|a| *a == 0.0) {
        return None;
    }
    v.iter().position(|x| !x.is_finite())
}

/// `r_i += h u_i` for every vertex in `range`.
pub fn advance_positions(th: &mut Thread, h: f64, range: std::ops::Range<usize>) {
    for i in range {
        let u = th.vel[i];
        th.pos[i] += u * h;
    }
}

#[cfg(test)]
mod tests {
    use super::first_non_finite;

    /// The first infinite or NaN entry is found wherever it sits (in the eight
    /// lanes or the remainder); none in a finite vector, zeros and negative zeros
    /// included.
    #[test]
    fn the_first_non_finite_entry_is_found() {
        let finite: Vec<f64> = (0..37).map(|k| (k as f64 - 18.0) * 1e300).collect();
        assert_eq!(first_non_finite(&finite), None);
        assert_eq!(
            first_non_finite(&[0.0, -0.0, f64::MAX, -f64::MIN_POSITIVE]),
            None
        );
        for (at, bad) in [(0, f64::NAN), (13, f64::INFINITY), (35, f64::NEG_INFINITY)] {
            let mut v = finite.clone();
            v[at] = bad;
            v[36] = f64::NAN;
            assert_eq!(first_non_finite(&v), Some(at));
        }
    }
}
