//! Damped Newton's method on the collocation equations plus one extra scalar
//! equation (the continuation parameter held fixed, or the pseudo-arclength
//! condition).
//!
//! Damping follows the natural monotonicity test (Deuflhard): a step `t dz` is
//! accepted when the simplified correction at the trial point, computed with the
//! same factorisation, is smaller than `(1 - t/4)` times the full correction (in
//! the scaled max-norm of [`Scales`]); otherwise `t` is halved.

use super::collocation::{Correction, NS, Residual, S_LAMBDA, Scales, System, apply};
use super::discrete::Discrete;
use super::equations::NY;
use super::error::{ContinuationError, Result};
use super::problem::{Param, Setting};
use super::tableau::Tableau;
use serde::Serialize;

/// Options of Newton's method.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct NewtonOptions {
    /// Converged when the scaled correction is below this (default 1e-10).
    pub tol: f64,
    /// Most iterations (default 30).
    pub max_iter: usize,
    /// Smallest damping factor before giving up (default 1/1024).
    pub min_damping: f64,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        NewtonOptions {
            tol: 1e-10,
            max_iter: 30,
            min_damping: 1.0 / 1024.0,
        }
    }
}

/// What Newton's method did.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct NewtonReport {
    /// Iterations done.
    pub iterations: usize,
    /// Last scaled correction.
    pub correction: f64,
    /// Scaled residual at the solution.
    pub residual: f64,
    /// Smallest damping factor used.
    pub min_damping: f64,
}

/// The discrete problem: scheme, setting, and the parameter `lambda` stands for.
#[derive(Clone, Copy, Debug)]
pub struct Problem<'a> {
    /// The collocation scheme.
    pub tab: &'a Tableau,
    /// The physical setting (its `param` is replaced by `lambda`).
    pub setting: Setting,
    /// Which quantity `lambda` is.
    pub param: Param,
}

/// The extra equation.
#[derive(Clone, Copy, Debug)]
pub enum Extra<'a> {
    /// `lambda = value`.
    Fixed(f64),
    /// `w . (z - z_pred) = 0` over the mesh values and the scalars, `w` a dense row.
    Arclength {
        /// The weighted unit tangent `w`, over the condensed unknowns.
        row: &'a [f64],
        /// The predicted solution `z_pred`.
        predictor: &'a Discrete,
        /// The predicted parameter.
        lambda: f64,
    },
}

impl Problem<'_> {
    /// The system at parameter value `lambda`.
    pub fn system(&self, lambda: f64) -> System<'_> {
        let s = self.setting.with(self.param, lambda);
        System {
            tab: self.tab,
            law: s.law,
            coeff: s.coefficients(),
            dcoeff: s.coefficient_derivatives(self.param),
        }
    }

    /// Typical size of the parameter.
    pub fn lambda_scale(&self) -> f64 {
        match self.param {
            Param::Height => 1.0,
            Param::Pi1 => 100.0,
            Param::Pi3 => 1.0,
        }
    }
}

/// Size of the condensed unknowns (mesh values and scalars).
pub fn condensed_len(d: &Discrete) -> usize {
    NY * (d.intervals() + 1) + NS
}

/// The condensed unknowns of `(d, lambda)` as one vector.
pub fn condensed(d: &Discrete, lambda: f64) -> Vec<f64> {
    let mut z = Vec::with_capacity(condensed_len(d));
    for y in &d.nodes {
        z.extend_from_slice(y);
    }
    z.extend_from_slice(&[d.omega, d.length, lambda]);
    z
}

fn extra_row_and_value(extra: &Extra, d: &Discrete, lambda: f64) -> (Vec<f64>, f64) {
    match *extra {
        Extra::Fixed(v) => {
            let mut row = vec![0.0; condensed_len(d)];
            let n = row.len();
            row[n - NS + S_LAMBDA] = 1.0;
            (row, lambda - v)
        }
        Extra::Arclength {
            row,
            predictor,
            lambda: lp,
        } => {
            let z = condensed(d, lambda);
            let zp = condensed(predictor, lp);
            let v = row
                .iter()
                .zip(z.iter().zip(&zp))
                .map(|(w, (a, b))| w * (a - b))
                .sum();
            (row.to_vec(), v)
        }
    }
}

/// Solve in place from the initial iterate `(d, lambda)`.
pub fn solve(
    prob: &Problem,
    d: &mut Discrete,
    lambda: &mut f64,
    extra: Extra,
    opts: &NewtonOptions,
) -> Result<NewtonReport> {
    let mut rep = NewtonReport {
        min_damping: 1.0,
        ..Default::default()
    };
    let fail = |rep: &NewtonReport, lam: f64| ContinuationError::NoConvergence {
        param: prob.param.name(),
        value: lam,
        correction: rep.correction,
        residual: rep.residual,
        iterations: rep.iterations,
    };
    let mut t: f64 = 1.0;
    for it in 0..opts.max_iter {
        rep.iterations = it + 1;
        let sys = prob.system(*lambda);
        let res = sys.residual(d);
        let sc = Scales::of(d, prob.lambda_scale());
        rep.residual = res.scaled_norm(&sc);
        let (row, ev) = extra_row_and_value(&extra, d, *lambda);
        let lin = sys.linearise(d, &sc, &row)?;
        let delta = lin.solve(&res, ev)?;
        let nd = sc.max_norm(&delta);
        rep.correction = nd;
        if !nd.is_finite() {
            return Err(fail(&rep, *lambda));
        }
        if nd < opts.tol {
            let (nd_, nl) = apply(d, *lambda, &delta, 1.0);
            *d = nd_;
            *lambda = nl;
            rep.residual = prob.system(*lambda).residual(d).scaled_norm(&sc);
            return Ok(rep);
        }
        t = (2.0 * t).min(1.0);
        loop {
            let (trial, lt) = apply(d, *lambda, &delta, t);
            let ok = trial.is_finite() && lt.is_finite() && {
                let rt = prob.system(lt).residual(&trial);
                let (_, et) = extra_row_and_value(&extra, &trial, lt);
                match lin.solve(&rt, et) {
                    Ok(bar) => {
                        let nb = sc.max_norm(&bar);
                        nb.is_finite() && nb <= (1.0 - 0.25 * t) * nd
                    }
                    Err(_) => false,
                }
            };
            if ok {
                *d = trial;
                *lambda = lt;
                break;
            }
            t *= 0.5;
            rep.min_damping = rep.min_damping.min(t);
            if t < opts.min_damping {
                return Err(fail(&rep, *lambda));
            }
        }
    }
    Err(fail(&rep, *lambda))
}

/// Solve at a fixed parameter value.
pub fn solve_fixed(prob: &Problem, d: &mut Discrete, opts: &NewtonOptions) -> Result<NewtonReport> {
    let target = prob.setting.get(prob.param);
    let mut lambda = target;
    solve(prob, d, &mut lambda, Extra::Fixed(target), opts)
}

/// The residual of `d` at parameter `lambda` (for reports and tests).
pub fn residual(prob: &Problem, d: &Discrete, lambda: f64) -> Residual {
    prob.system(lambda).residual(d)
}

/// The defect of the collocation polynomials, `max |u' - F(u)|` over the points
/// `tau` of every interval, each component scaled by its typical size: zero at the
/// collocation points, `O(h^m)` elsewhere.
pub fn defect(prob: &Problem, d: &Discrete, lambda: f64, taus: &[f64]) -> f64 {
    let sys = prob.system(lambda);
    let sc = super::collocation::Scales::of(d, prob.lambda_scale());
    let mut worst: f64 = 0.0;
    for j in 0..d.intervals() {
        for &tau in taus {
            let u = d.eval_in(prob.tab, j, tau);
            let du = d.derivative_in(prob.tab, j, tau);
            let f = sys.rhs(&u, d.omega, d.length);
            for k in 0..NY {
                worst = worst.max(((du[k] - f[k]) / sc.state[k]).abs());
            }
        }
    }
    worst
}

/// Correction type re-exported for the continuation.
pub type Step = Correction;
