//! Pseudo-arclength continuation of a branch of steady coils in a parameter
//! `lambda` (the fall height, `Pi1` or `Pi3`), through its folds.
//!
//! The unknowns `z` (mesh values, `Omega`, `l`, `lambda`; the stage values follow
//! them through the condensation) are measured in the metric
//! `|dz|^2 = mean_{nodes, c} (dy_c / y_c*)^2 + sum_scalars (ds / s*)^2` (`y_c*`, `s*`
//! the typical sizes of [`Scales`]). From a point `z_k` with unit tangent `t_k`
//! (`J t_k = 0`, `<t_k, t_{k-1}> > 0`), the predictor is `z_k + ds t_k` and the
//! corrector Newton's method on `F(z) = 0` plus `<t_k, z - z_pred> = 0` (Keller).
//! The step grows after easy corrections and shrinks after hard or failed ones, or
//! when the tangent turns by more than [`MAX_TURN`]. A fold is where `d lambda / ds`
//! changes sign between two points; it is located by the secant method on the step
//! length from the earlier point, to `|d lambda / ds| < 1e-8`. Every point is also
//! solved on the mesh refined twice (on the plane through it normal to the branch):
//! the relative change of `(lambda, Omega, R)` is recorded, and the working mesh is
//! refined when it exceeds the tolerance.

use super::collocation::{Correction, NS, Residual, S_LAMBDA, Scales};
use super::discrete::{Discrete, subdivide};
use super::equations::{NBC_LEFT, NBC_RIGHT, NY};
use super::error::{ContinuationError, Result};
use super::measure::{self, Coil};
use super::mesh;
use super::newton::{self, Extra, NewtonOptions, Problem, condensed, condensed_len};
use serde::Serialize;

/// Largest angle (radians) between consecutive tangents before the step is halved.
pub const MAX_TURN: f64 = 0.35;

/// Options of a continuation run.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Options {
    /// Stop once `lambda` passes this value (in the direction of travel).
    pub target: f64,
    /// Initial direction of `lambda`: +1 or -1.
    pub direction: f64,
    /// First step (in the metric of the module documentation).
    pub step: f64,
    /// Smallest step before giving up.
    pub min_step: f64,
    /// Largest step.
    pub max_step: f64,
    /// Most points.
    pub max_points: usize,
    /// Newton's method of the corrector.
    pub newton: NewtonOptions,
    /// Locate folds precisely.
    pub refine_folds: bool,
    /// Check every point on the mesh refined twice, and refine the working mesh when
    /// `(lambda, Omega, R)` change by more than `mesh_tol` (relative); 0 disables.
    pub mesh_tol: f64,
    /// Contact height of the DVT, for the measures.
    pub contact_height: f64,
    /// Stop at the first point after this many folds (0: no limit).
    pub stop_after_folds: usize,
    /// Keep the solution of every point (in [`BranchResult::solutions`]).
    pub keep_solutions: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            target: 1.0,
            direction: 1.0,
            step: 0.02,
            min_step: 1e-6,
            max_step: 0.05,
            max_points: 5000,
            newton: NewtonOptions {
                max_iter: 12,
                ..NewtonOptions::default()
            },
            refine_folds: true,
            mesh_tol: 1e-6,
            contact_height: measure::DVT_CONTACT_HEIGHT,
            stop_after_folds: 0,
            keep_solutions: false,
        }
    }
}

/// One point of a branch.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Point {
    /// The parameter.
    pub lambda: f64,
    /// The coil measured on the solution.
    pub coil: Coil,
    /// Branch index: 0 until the first fold, then +1 at each fold.
    pub branch: usize,
    /// Whether the point is a fold (limit point in `lambda`).
    pub fold: bool,
    /// `d lambda / ds` of the unit tangent.
    pub dlambda_ds: f64,
    /// Newton iterations of the corrector.
    pub iterations: usize,
    /// Relative change of `(lambda, Omega, R)` on the mesh refined twice.
    pub mesh_change: f64,
    /// Mesh intervals used.
    pub intervals: usize,
}

/// A branch, as far as it went.
#[derive(Debug)]
pub struct BranchResult {
    /// The converged points, in order along the branch.
    pub points: Vec<Point>,
    /// The solution of every point, when kept (`(lambda, solution)`).
    pub solutions: Vec<(f64, Discrete)>,
    /// The last converged solution.
    pub last: Discrete,
    /// The parameter of the last converged solution.
    pub last_lambda: f64,
    /// Why the run stopped early, if it did.
    pub failure: Option<ContinuationError>,
}

/// Weights of the metric (per condensed unknown).
fn weights(d: &Discrete, sc: &Scales) -> Vec<f64> {
    let nn = d.nodes.len() as f64 * NY as f64;
    let mut w = Vec::with_capacity(condensed_len(d));
    for _ in &d.nodes {
        for c in 0..NY {
            w.push(1.0 / (sc.state[c] * sc.state[c] * nn));
        }
    }
    for s in sc.scalars {
        w.push(1.0 / (s * s));
    }
    w
}

fn zero_residual(d: &Discrete) -> Residual {
    Residual {
        left: [0.0; NBC_LEFT],
        stage: vec![[0.0; NY]; d.stage_values.len()],
        cont: vec![[0.0; NY]; d.intervals()],
        right: [0.0; NBC_RIGHT],
    }
}

fn flat(c: &Correction) -> Vec<f64> {
    let mut v = Vec::with_capacity(c.nodes.len() * NY + NS);
    for y in &c.nodes {
        v.extend_from_slice(y);
    }
    v.extend_from_slice(&c.scalars);
    v
}

fn dot_w(w: &[f64], a: &[f64], b: &[f64]) -> f64 {
    w.iter()
        .zip(a.iter().zip(b))
        .map(|(w, (a, b))| w * a * b)
        .sum()
}

/// The unit tangent at a converged point, oriented by `orient` (a previous tangent
/// on the same mesh) or, without one, so that `lambda` moves in `direction`.
fn tangent(
    prob: &Problem,
    d: &Discrete,
    lambda: f64,
    orient: Option<&Correction>,
    direction: f64,
) -> Result<Correction> {
    let sc = Scales::of(d, prob.lambda_scale());
    let w = weights(d, &sc);
    let row: Vec<f64> = match orient {
        Some(t) => flat(t).iter().zip(&w).map(|(a, b)| a * b).collect(),
        None => {
            let mut r = vec![0.0; condensed_len(d)];
            let n = r.len();
            r[n - NS + S_LAMBDA] = 1.0;
            r
        }
    };
    let sys = prob.system(lambda);
    let lin = sys.linearise(d, &sc, &row)?;
    let mut t = lin.solve(&zero_residual(d), -1.0)?;
    let f = flat(&t);
    let norm = dot_w(&w, &f, &f).sqrt();
    let sign = match orient {
        Some(o) => dot_w(&w, &flat(o), &f).signum(),
        None => (t.scalars[S_LAMBDA] * direction).signum(),
    };
    let k = sign / norm;
    scale_correction(&mut t, k);
    Ok(t)
}

fn scale_correction(t: &mut Correction, k: f64) {
    for y in t.nodes.iter_mut().chain(t.stages.iter_mut()) {
        for v in y.iter_mut() {
            *v *= k;
        }
    }
    for v in t.scalars.iter_mut() {
        *v *= k;
    }
}

/// `(d + ds t, lambda + ds t_lambda)`.
fn predict(d: &Discrete, lambda: f64, t: &Correction, ds: f64) -> (Discrete, f64) {
    super::collocation::apply(d, lambda, t, ds)
}

/// Correct `guess` onto the branch, on the plane through `pred` normal to `t`.
fn correct(
    prob: &Problem,
    guess: &mut Discrete,
    lambda: &mut f64,
    pred: &Discrete,
    pred_lambda: f64,
    t: &Correction,
    opts: &NewtonOptions,
) -> Result<newton::NewtonReport> {
    let sc = Scales::of(pred, prob.lambda_scale());
    let w = weights(pred, &sc);
    let row: Vec<f64> = flat(t).iter().zip(&w).map(|(a, b)| a * b).collect();
    newton::solve(
        prob,
        guess,
        lambda,
        Extra::Arclength {
            row: &row,
            predictor: pred,
            lambda: pred_lambda,
        },
        opts,
    )
}

/// A tangent carried onto another mesh (interpolated like a solution).
fn remesh_tangent(prob: &Problem, old: &Discrete, t: &Correction, mesh: &[f64]) -> Correction {
    let as_disc = Discrete {
        stages: old.stages,
        mesh: old.mesh.clone(),
        nodes: t.nodes.clone(),
        stage_values: t.stages.clone(),
        omega: t.scalars[0],
        length: t.scalars[1],
    };
    let r = as_disc.remeshed(prob.tab, mesh.to_vec());
    Correction {
        nodes: r.nodes,
        stages: r.stage_values,
        scalars: [r.omega, r.length, t.scalars[S_LAMBDA]],
    }
}

/// The point on the mesh refined twice, on the plane through `(d, lambda)` normal to
/// `t`; returns the largest relative change of `(lambda, Omega, R)`.
fn mesh_change(
    prob: &Problem,
    d: &Discrete,
    lambda: f64,
    t: &Correction,
    opts: &Options,
) -> Result<f64> {
    let fine_mesh = subdivide(&d.mesh, 2);
    let fine = d.remeshed(prob.tab, fine_mesh.clone());
    let tf = remesh_tangent(prob, d, t, &fine_mesh);
    let mut g = fine.clone();
    let mut lam = lambda;
    correct(prob, &mut g, &mut lam, &fine, lambda, &tf, &opts.newton)?;
    let c0 = measure::coil(
        d,
        prob.tab,
        &prob.setting.with(prob.param, lambda),
        opts.contact_height,
    );
    let c1 = measure::coil(
        &g,
        prob.tab,
        &prob.setting.with(prob.param, lam),
        opts.contact_height,
    );
    Ok(((lam - lambda) / lambda.abs().max(1e-3))
        .abs()
        .max(((c1.omega - c0.omega) / c0.omega).abs())
        .max(((c1.radius - c0.radius) / c0.radius).abs()))
}

/// Follow the branch through `(start, lambda0)` (a converged solution) until
/// `lambda` passes `opts.target`, calling `on_point` with every point (folds
/// included) as it is found. The points so far are kept if the run fails.
pub fn run(
    prob: &Problem,
    start: Discrete,
    lambda0: f64,
    opts: &Options,
    on_point: &mut dyn FnMut(&Point),
) -> BranchResult {
    let mut points = Vec::new();
    let mut d = start;
    let mut lambda = lambda0;
    let make =
        |d: &Discrete, lam: f64, t: &Correction, branch: usize, fold: bool, it: usize, mc: f64| {
            Point {
                lambda: lam,
                coil: measure::coil(
                    d,
                    prob.tab,
                    &prob.setting.with(prob.param, lam),
                    opts.contact_height,
                ),
                branch,
                fold,
                dlambda_ds: t.scalars[S_LAMBDA],
                iterations: it,
                mesh_change: mc,
                intervals: d.intervals(),
            }
        };
    let mut solutions: Vec<(f64, Discrete)> = Vec::new();
    let keep = |sols: &mut Vec<(f64, Discrete)>, d: &Discrete, lam: f64| {
        if opts.keep_solutions {
            sols.push((lam, d.clone()));
        }
    };
    let fail = |points: Vec<Point>, solutions, d: Discrete, lambda: f64, e: ContinuationError| {
        BranchResult {
            points,
            solutions,
            last: d,
            last_lambda: lambda,
            failure: Some(e),
        }
    };
    let mut t = match tangent(prob, &d, lambda, None, opts.direction) {
        Ok(t) => t,
        Err(e) => return fail(points, solutions, d, lambda, e),
    };
    let mut branch = 0;
    let mc = if opts.mesh_tol > 0.0 {
        mesh_change(prob, &d, lambda, &t, opts).unwrap_or(f64::INFINITY)
    } else {
        0.0
    };
    let p0 = make(&d, lambda, &t, branch, false, 0, mc);
    on_point(&p0);
    points.push(p0);
    keep(&mut solutions, &d, lambda);
    let mut ds = opts.step;
    let passed = |lam: f64| (lam - opts.target) * opts.direction > 0.0;
    while points.len() < opts.max_points && !passed(lambda) {
        let (pred, pl) = predict(&d, lambda, &t, ds);
        let mut g = pred.clone();
        let mut gl = pl;
        let res = correct(prob, &mut g, &mut gl, &pred, pl, &t, &opts.newton);
        let ok = match res {
            Ok(rep) => match tangent(prob, &g, gl, Some(&t), opts.direction) {
                Ok(tn) => {
                    let sc = Scales::of(&d, prob.lambda_scale());
                    let w = weights(&d, &sc);
                    let cos = dot_w(&w, &flat(&t), &flat(&tn));
                    if cos < MAX_TURN.cos() && ds > opts.min_step * 2.0 {
                        None
                    } else {
                        Some((rep, tn))
                    }
                }
                Err(_) => None,
            },
            Err(_) => None,
        };
        let Some((rep, tn)) = ok else {
            ds *= 0.5;
            if ds < opts.min_step {
                let r = newton::residual(prob, &d, lambda)
                    .scaled_norm(&Scales::of(&d, prob.lambda_scale()));
                let e = ContinuationError::StepTooSmall {
                    param: prob.param.name(),
                    value: lambda,
                    omega: d.omega,
                    min_step: opts.min_step,
                    residual: r,
                };
                return fail(points, solutions, d, lambda, e);
            }
            continue;
        };
        // A fold between the two points?
        if t.scalars[S_LAMBDA] * tn.scalars[S_LAMBDA] < 0.0 {
            if opts.refine_folds
                && let Some((fd, fl, ft, it)) = locate_fold(prob, &d, lambda, &t, ds, opts)
            {
                let mc = if opts.mesh_tol > 0.0 {
                    mesh_change(prob, &fd, fl, &ft, opts).unwrap_or(f64::INFINITY)
                } else {
                    0.0
                };
                let fp = make(&fd, fl, &ft, branch, true, it, mc);
                on_point(&fp);
                points.push(fp);
                keep(&mut solutions, &fd, fl);
            }
            branch += 1;
        }
        let mut mc = 0.0;
        if opts.mesh_tol > 0.0 {
            mc = mesh_change(prob, &g, gl, &tn, opts).unwrap_or(f64::INFINITY);
            if mc > opts.mesh_tol {
                // Refine the working mesh (equidistributed, 1.5 times the intervals).
                let n = (g.intervals() * 3).div_ceil(2);
                let sc = Scales::of(&g, prob.lambda_scale());
                let fine = mesh::adapt(&prob.system(gl), &g, &sc, n);
                let tf = remesh_tangent(prob, &g, &tn, &fine.mesh);
                let mut h = fine.clone();
                let mut hl = gl;
                if correct(prob, &mut h, &mut hl, &fine, gl, &tf, &opts.newton).is_ok()
                    && let Ok(th) = tangent(prob, &h, hl, Some(&tf), opts.direction)
                {
                    d = h;
                    lambda = hl;
                    t = th;
                    mc = mesh_change(prob, &d, lambda, &t, opts).unwrap_or(f64::INFINITY);
                    let p = make(&d, lambda, &t, branch, false, rep.iterations, mc);
                    on_point(&p);
                    points.push(p);
                    keep(&mut solutions, &d, lambda);
                    continue;
                }
            }
        }
        d = g;
        lambda = gl;
        t = tn;
        let p = make(&d, lambda, &t, branch, false, rep.iterations, mc);
        on_point(&p);
        points.push(p);
        keep(&mut solutions, &d, lambda);
        if opts.stop_after_folds > 0 && branch >= opts.stop_after_folds {
            break;
        }
        ds = if rep.iterations <= 3 {
            (ds * 1.4).min(opts.max_step)
        } else if rep.iterations >= 6 {
            ds * 0.7
        } else {
            ds
        };
    }
    BranchResult {
        points,
        solutions,
        last: d,
        last_lambda: lambda,
        failure: None,
    }
}

/// The fold between `(d, lambda)` and the point `ds` further along `t`: the secant
/// method on the step for `d lambda / ds = 0`.
fn locate_fold(
    prob: &Problem,
    d: &Discrete,
    lambda: f64,
    t: &Correction,
    ds: f64,
    opts: &Options,
) -> Option<(Discrete, f64, Correction, usize)> {
    let eval = |h: f64| -> Option<(Discrete, f64, Correction, usize)> {
        let (pred, pl) = predict(d, lambda, t, h);
        let mut g = pred.clone();
        let mut gl = pl;
        let rep = correct(prob, &mut g, &mut gl, &pred, pl, t, &opts.newton).ok()?;
        let tn = tangent(prob, &g, gl, Some(t), opts.direction).ok()?;
        Some((g, gl, tn, rep.iterations))
    };
    let (mut a, mut fa) = (0.0, t.scalars[S_LAMBDA]);
    let mut b = ds;
    let mut best = eval(b)?;
    let mut fb = best.2.scalars[S_LAMBDA];
    for _ in 0..30 {
        if fb.abs() < 1e-8 {
            break;
        }
        let c = if (fb - fa).abs() > 0.0 {
            b - fb * (b - a) / (fb - fa)
        } else {
            0.5 * (a + b)
        };
        let c = c.clamp(a.min(b), a.max(b));
        let r = eval(c)?;
        let fc = r.2.scalars[S_LAMBDA];
        // Keep the bracket (regula falsi with the Illinois modification).
        if fc * fb < 0.0 {
            a = b;
            fa = fb;
        } else {
            fa *= 0.5;
        }
        b = c;
        fb = fc;
        best = r;
    }
    Some(best)
}

/// A converged solution at `lambda = target` from a solution at another value, by
/// continuation (fixed-parameter Newton is not enough across large changes).
pub fn move_to(
    prob: &Problem,
    start: Discrete,
    lambda0: f64,
    target: f64,
    opts: &Options,
) -> Result<Discrete> {
    if (target - lambda0).abs() < 1e-12 {
        return Ok(start);
    }
    let o = Options {
        target,
        direction: (target - lambda0).signum(),
        refine_folds: false,
        mesh_tol: 0.0,
        ..*opts
    };
    let r = run(prob, start, lambda0, &o, &mut |_| {});
    if let Some(e) = r.failure {
        return Err(e);
    }
    // Land exactly on the target from the last point (just past it).
    let mut d = r.last;
    let mut lam = r.last_lambda;
    newton::solve(prob, &mut d, &mut lam, Extra::Fixed(target), &opts.newton)?;
    let _ = condensed(&d, lam);
    Ok(d)
}
