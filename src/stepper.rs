//! Linearised implicit Euler step (model.md §6), the paper's "semi-implicit" scheme:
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

pub use crate::error::SolveError;
use crate::linalg::{LinalgError, SymBanded};
use crate::model::{ModeSplit, Model};
use crate::thread::{DofMap, Geometry, Thread};

/// Prescribed values of some unknowns for one step (indices from [`DofMap`]).
#[derive(Clone, Debug, Default)]
pub struct Constraints {
    pub fixed: Vec<(usize, f64)>,
}

impl Constraints {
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

/// What one linear solve did, with the terms of the energy balance
/// `h F.u^{n+1} = dKE + 2 h D(q^{n+1}) + (1/2) |u^{n+1} - u^n|_M^2`.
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
    /// Kinetic energy before and after (free vertices).
    pub kinetic_before: f64,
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
    factor_ps: Vec<usize>,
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
            factor_ps: Vec::new(),
            geom: Geometry::default(),
        }
    }
}

impl Stepper {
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
        let n = th.dofs().len();
        self.geom.update(th);
        self.band_visc.reset(n);
        model.assemble_viscous(th, &self.geom, &mut self.band_visc);
        self.assemble_step(model, th, h, inertia);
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
        // Roll-back re-solves the same matrix with a few more (or other) prescribed
        // unknowns near the belt end. Prescribing `p` changes rows `p..` only, and row
        // `i` of the Cholesky factor depends only on rows `0..=i`: the factor rows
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
        if let Some(p) = self.rhs.iter().position(|v| !v.is_finite()) {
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

/// `r_i += h u_i` for every vertex in `range`.
pub fn advance_positions(th: &mut Thread, h: f64, range: std::ops::Range<usize>) {
    for i in range {
        let u = th.vel[i];
        th.pos[i] += u * h;
    }
}
