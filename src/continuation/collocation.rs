//! The collocation equations, their residual, and their linearisation solved by
//! condensation.
//!
//! Unknowns: the state `y_j` at the mesh points, the stage values `Y_ji` at the
//! collocation points of each interval, and three scalars `(Omega, l, lambda)`,
//! `lambda` the continuation parameter (held fixed by an extra equation, or tied
//! to the others by the pseudo-arclength condition). Equations
//! ([`super::tableau`]): the boundary conditions at the nozzle and at the contact
//! point ([`super::equations`]), and on each interval `j` of length `h`
//!
//! ```text
//! G_ji = Y_ji - y_j - h sum_l a_il F(Y_jl) = 0      (m NY stage equations)
//! C_j  = y_{j+1} - y_j - h sum_l b_l F(Y_jl) = 0    (NY continuity equations)
//! ```
//!
//! plus one extra scalar equation. Newton's linear system is condensed interval by
//! interval: with `K_j = I - h (A (x) J)` (`J_l = dF/dy` at the stages),
//! `dY_j = K_j^{-1} (-G_j + E dy_j + h (A (x) F_s) ds)`; substituted into the
//! linearised `C_j` it leaves a sparse system in the mesh values and the scalars
//! only (an almost block-diagonal matrix with three dense columns and one dense
//! row), factorised by `faer`'s sparse LU. The stage corrections are recovered
//! afterwards. Rows and columns are scaled (columns by the typical size of each
//! unknown, rows by their largest entry) before factorising.

use super::discrete::Discrete;
use super::equations::{self, Law, NBC_LEFT, NBC_RIGHT, NY, rhs};
use super::error::{ContinuationError, Result};
use super::problem::Coefficients;
use super::tableau::Tableau;
use faer::Mat;
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::sparse::{SparseColMat, Triplet};
use num_dual::DualSVec64;

/// Number of scalar unknowns: `Omega`, `l`, `lambda`.
pub const NS: usize = 3;
/// Index of `Omega` among the scalars.
pub const S_OMEGA: usize = 0;
/// Index of `l` among the scalars.
pub const S_LENGTH: usize = 1;
/// Index of `lambda` among the scalars.
pub const S_LAMBDA: usize = 2;

type D21 = DualSVec64<21>;
type D20 = DualSVec64<20>;
type D18 = DualSVec64<18>;

/// The discrete problem at one value of the parameters.
#[derive(Clone, Copy, Debug)]
pub struct System<'a> {
    /// The collocation scheme.
    pub tab: &'a Tableau,
    /// The constitutive switches.
    pub law: Law,
    /// Coefficients of the equations.
    pub coeff: Coefficients,
    /// Their derivatives with respect to the continuation parameter `lambda`.
    pub dcoeff: Coefficients,
}

/// The residual of the collocation equations.
#[derive(Clone, Debug)]
pub struct Residual {
    /// Boundary conditions at the nozzle.
    pub left: [f64; NBC_LEFT],
    /// Stage equations, interval by interval.
    pub stage: Vec<[f64; NY]>,
    /// Continuity equations.
    pub cont: Vec<[f64; NY]>,
    /// Boundary conditions at the contact point (with the phase condition).
    pub right: [f64; NBC_RIGHT],
}

/// A correction of every unknown.
#[derive(Clone, Debug)]
pub struct Correction {
    /// Of the state at the mesh points.
    pub nodes: Vec<[f64; NY]>,
    /// Of the state at the collocation points, interval by interval.
    pub stages: Vec<[f64; NY]>,
    /// `(dOmega, dl, dlambda)`.
    pub scalars: [f64; NS],
}

/// Typical sizes of the unknowns, for scaling and norms.
#[derive(Clone, Debug)]
pub struct Scales {
    /// Per state component.
    pub state: [f64; NY],
    /// Per scalar.
    pub scalars: [f64; NS],
}

impl Scales {
    /// From the current solution: the largest size over the mesh of each group
    /// (position, quaternion, `P`, `ln U`, force, moment), with floors.
    pub fn of(d: &Discrete, lambda_scale: f64) -> Self {
        let group = |lo: usize, hi: usize| -> f64 {
            d.nodes
                .iter()
                .map(|y| y[lo..hi].iter().map(|v| v * v).sum::<f64>().sqrt())
                .fold(0.0, f64::max)
        };
        let mut state = [0.0; NY];
        let fill = |st: &mut [f64; NY], lo: usize, hi: usize, v: f64| {
            for s in st.iter_mut().take(hi).skip(lo) {
                *s = v;
            }
        };
        use equations::{IM, IN, IP, IQ, IW, IX};
        fill(&mut state, IX, IX + 3, group(IX, IX + 3).max(1e-6));
        fill(&mut state, IQ, IQ + 4, 1.0);
        fill(&mut state, IP, IP + 3, group(IP, IP + 3).max(1e-6));
        state[IW] = 1.0;
        fill(&mut state, IN, IN + 3, group(IN, IN + 3).max(1e-30));
        fill(&mut state, IM, IM + 3, group(IM, IM + 3).max(1e-30));
        Scales {
            state,
            scalars: [
                d.omega.abs().max(1e-6),
                d.length.abs().max(1e-6),
                lambda_scale,
            ],
        }
    }

    /// Largest scaled component of a correction.
    pub fn max_norm(&self, c: &Correction) -> f64 {
        let mut m: f64 = 0.0;
        for y in c.nodes.iter().chain(&c.stages) {
            for k in 0..NY {
                m = m.max((y[k] / self.state[k]).abs());
            }
        }
        for k in 0..NS {
            m = m.max((c.scalars[k] / self.scalars[k]).abs());
        }
        m
    }
}

impl Residual {
    /// Largest residual, each equation scaled by the size of the unknown it
    /// determines (boundary conditions by the size of what they constrain).
    pub fn scaled_norm(&self, sc: &Scales) -> f64 {
        let mut m: f64 = 0.0;
        for r in self.stage.iter().chain(&self.cont) {
            for k in 0..NY {
                m = m.max((r[k] / sc.state[k]).abs());
            }
        }
        let lscale = left_scales(sc);
        for (r, s) in self.left.iter().zip(&lscale) {
            m = m.max((r / s).abs());
        }
        let rscale = right_scales(sc);
        for (r, s) in self.right.iter().zip(&rscale) {
            m = m.max((r / s).abs());
        }
        m
    }
}

fn left_scales(sc: &Scales) -> [f64; NBC_LEFT] {
    use equations::{IP, IQ, IW, IX};
    let mut s = [0.0; NBC_LEFT];
    s[..3].copy_from_slice(&sc.state[IX..IX + 3]);
    s[3..7].copy_from_slice(&sc.state[IQ..IQ + 4]);
    s[7] = sc.state[IW];
    s[8..11].copy_from_slice(&sc.state[IP..IP + 3]);
    s
}

fn right_scales(sc: &Scales) -> [f64; NBC_RIGHT] {
    use equations::{IP, IX};
    let mut s = [0.0; NBC_RIGHT];
    s[0] = sc.state[IX];
    let v = sc.scalars[S_OMEGA] * sc.state[IX];
    s[1..4].copy_from_slice(&[v, v, v]);
    s[4..7].copy_from_slice(&sc.state[IP..IP + 3]);
    s[7] = sc.state[IX];
    s
}

impl System<'_> {
    /// `dy / dsigma` at `y`.
    pub fn rhs(&self, y: &[f64; NY], omega: f64, length: f64) -> [f64; NY] {
        self.f(y, omega, length)
    }

    fn f(&self, y: &[f64; NY], omega: f64, length: f64) -> [f64; NY] {
        rhs(
            &self.law,
            y,
            omega,
            length,
            self.coeff.flow_rate,
            self.coeff.gamma,
        )
    }

    /// The residual of every equation (without the extra one).
    pub fn residual(&self, d: &Discrete) -> Residual {
        let m = self.tab.stages();
        let n = d.intervals();
        let mut stage = Vec::with_capacity(n * m);
        let mut cont = Vec::with_capacity(n);
        let mut fl = vec![[0.0; NY]; m];
        for j in 0..n {
            let h = d.mesh[j + 1] - d.mesh[j];
            for (l, f) in fl.iter_mut().enumerate() {
                *f = self.f(d.stage(j, l), d.omega, d.length);
            }
            for i in 0..m {
                let mut r = [0.0; NY];
                for k in 0..NY {
                    let s: f64 = (0..m).map(|l| self.tab.a[i][l] * fl[l][k]).sum();
                    r[k] = d.stage(j, i)[k] - d.nodes[j][k] - h * s;
                }
                stage.push(r);
            }
            let mut r = [0.0; NY];
            for k in 0..NY {
                let s: f64 = (0..m).map(|l| self.tab.b[l] * fl[l][k]).sum();
                r[k] = d.nodes[j + 1][k] - d.nodes[j][k] - h * s;
            }
            cont.push(r);
        }
        Residual {
            left: equations::bc_left(&d.nodes[0], d.omega, self.coeff.height, self.coeff.u0),
            stage,
            cont,
            right: equations::bc_right(self.law.contact, &d.nodes[n], d.omega),
        }
    }

    /// `F`, `dF/dy` and `dF/d(Omega, l, lambda)` at one stage value.
    fn stage_jacobian(&self, y: &[f64; NY], omega: f64, length: f64) -> StageJac {
        let yd: [D21; NY] = std::array::from_fn(|i| D21::from_re(y[i]).derivative(i));
        let f = rhs(
            &self.law,
            &yd,
            D21::from_re(omega).derivative(17),
            D21::from_re(length).derivative(18),
            D21::from_re(self.coeff.flow_rate).derivative(19),
            D21::from_re(self.coeff.gamma).derivative(20),
        );
        let mut out = StageJac {
            f: [0.0; NY],
            jy: [[0.0; NY]; NY],
            js: [[0.0; NS]; NY],
        };
        for (k, fk) in f.iter().enumerate() {
            out.f[k] = fk.re;
            let e = fk.eps.unwrap_generic(nalgebra::Const::<21>, nalgebra::U1);
            for c in 0..NY {
                out.jy[k][c] = e[c];
            }
            out.js[k][S_OMEGA] = e[17];
            out.js[k][S_LENGTH] = e[18];
            out.js[k][S_LAMBDA] = e[19] * self.dcoeff.flow_rate + e[20] * self.dcoeff.gamma;
        }
        out
    }

    /// Linearise at `d` and factorise; `extra` is the dense extra row over the
    /// condensed unknowns (mesh values then scalars).
    pub fn linearise(&self, d: &Discrete, sc: &Scales, extra: &[f64]) -> Result<Linearisation> {
        let m = self.tab.stages();
        let n = d.intervals();
        let nm = NY * m;
        let mut blocks = Vec::with_capacity(n);
        for j in 0..n {
            let h = d.mesh[j + 1] - d.mesh[j];
            let jacs: Vec<StageJac> = (0..m)
                .map(|l| self.stage_jacobian(d.stage(j, l), d.omega, d.length))
                .collect();
            // Scaled K~ = S^-1 K S.
            let kmat = Mat::<f64>::from_fn(nm, nm, |r, c| {
                let (i, a) = (r / NY, r % NY);
                let (l, b) = (c / NY, c % NY);
                let id = if r == c { 1.0 } else { 0.0 };
                (id - h * self.tab.a[i][l] * jacs[l].jy[a][b]) * sc.state[b] / sc.state[a]
            });
            let lu = kmat.partial_piv_lu();
            // Right-hand sides: E (identity per stage) and h (A (x) F_s), scaled.
            let mut rhs_m = Mat::<f64>::zeros(nm, NY + NS);
            for i in 0..m {
                for a in 0..NY {
                    let r = i * NY + a;
                    rhs_m[(r, a)] = 1.0 / sc.state[a];
                    for t in 0..NS {
                        let s: f64 = (0..m).map(|l| self.tab.a[i][l] * jacs[l].js[a][t]).sum();
                        rhs_m[(r, NY + t)] = h * s / sc.state[a];
                    }
                }
            }
            let mut sol = lu.solve(&rhs_m);
            for r in 0..nm {
                for c in 0..NY + NS {
                    sol[(r, c)] *= sc.state[r % NY];
                }
            }
            // Gamma = -I - h sum_l b_l J_l VE_l, Pi = -h sum_l b_l (J_l Vs_l + F_s,l).
            let mut gamma = [[0.0; NY]; NY];
            let mut pi = [[0.0; NS]; NY];
            for a in 0..NY {
                gamma[a][a] = -1.0;
                for l in 0..m {
                    let w = h * self.tab.b[l];
                    for c in 0..NY + NS {
                        let s: f64 = (0..NY)
                            .map(|b| jacs[l].jy[a][b] * sol[(l * NY + b, c)])
                            .sum();
                        if c < NY {
                            gamma[a][c] -= w * s;
                        } else {
                            pi[a][c - NY] -= w * (s + jacs[l].js[a][c - NY]);
                        }
                    }
                }
            }
            blocks.push(Block {
                h,
                lu,
                jy: jacs.iter().map(|s| s.jy).collect(),
                v: sol,
                gamma,
                pi,
            });
        }
        // Boundary-condition Jacobians.
        let y0 = &d.nodes[0];
        let yd: [D20; NY] = std::array::from_fn(|i| D20::from_re(y0[i]).derivative(i));
        let gl = equations::bc_left(
            &yd,
            D20::from_re(d.omega).derivative(17),
            D20::from_re(self.coeff.height).derivative(18),
            D20::from_re(self.coeff.u0).derivative(19),
        );
        let mut left = [[0.0; NY + NS]; NBC_LEFT];
        for (r, g) in gl.iter().enumerate() {
            let e = g.eps.unwrap_generic(nalgebra::Const::<20>, nalgebra::U1);
            left[r][..NY].copy_from_slice(&e.as_slice()[..NY]);
            left[r][NY + S_OMEGA] = e[17];
            left[r][NY + S_LAMBDA] = e[18] * self.dcoeff.height + e[19] * self.dcoeff.u0;
        }
        let yn = &d.nodes[n];
        let yd: [D18; NY] = std::array::from_fn(|i| D18::from_re(yn[i]).derivative(i));
        let gr = equations::bc_right(self.law.contact, &yd, D18::from_re(d.omega).derivative(17));
        let mut right = [[0.0; NY + NS]; NBC_RIGHT];
        for (r, g) in gr.iter().enumerate() {
            let e = g.eps.unwrap_generic(nalgebra::Const::<18>, nalgebra::U1);
            right[r][..NY].copy_from_slice(&e.as_slice()[..NY]);
            right[r][NY + S_OMEGA] = e[17];
        }
        Linearisation::assemble(n, self.tab.b.clone(), blocks, left, right, extra, sc)
    }
}

struct StageJac {
    f: [f64; NY],
    jy: [[f64; NY]; NY],
    js: [[f64; NS]; NY],
}

/// The condensed data of one interval.
struct Block {
    h: f64,
    /// LU of the scaled `K~ = S^-1 K S`.
    lu: PartialPivLu<f64>,
    /// `J_l` at the stages.
    jy: Vec<[[f64; NY]; NY]>,
    /// `[VE | Vs]` (`m NY x (NY + NS)`, unscaled).
    v: Mat<f64>,
    gamma: [[f64; NY]; NY],
    pi: [[f64; NS]; NY],
}

/// Newton's linear system at one iterate, factorised.
pub struct Linearisation {
    n: usize,
    m: usize,
    blocks: Vec<Block>,
    lu: faer::sparse::linalg::solvers::Lu<usize, f64>,
    col_scale: Vec<f64>,
    row_scale: Vec<f64>,
    state_scale: [f64; NY],
    /// Gauss weights `b_l`.
    weights: Vec<f64>,
}

impl Linearisation {
    fn assemble(
        n: usize,
        weights: Vec<f64>,
        blocks: Vec<Block>,
        left: [[f64; NY + NS]; NBC_LEFT],
        right: [[f64; NY + NS]; NBC_RIGHT],
        extra: &[f64],
        sc: &Scales,
    ) -> Result<Self> {
        let size = NY * (n + 1) + NS;
        if extra.len() != size {
            return Err(ContinuationError::invalid(
                "extra row",
                format!("has {} entries, expected {size}", extra.len()),
            ));
        }
        let mut col_scale = vec![0.0; size];
        for j in 0..=n {
            col_scale[j * NY..(j + 1) * NY].copy_from_slice(&sc.state);
        }
        col_scale[NY * (n + 1)..].copy_from_slice(&sc.scalars);
        let s0 = NY * (n + 1);
        // Rows as (column, value) lists, unscaled.
        let mut rows: Vec<Vec<(usize, f64)>> = Vec::with_capacity(size);
        for l in &left {
            let mut r: Vec<(usize, f64)> = (0..NY).map(|c| (c, l[c])).collect();
            r.extend((0..NS).map(|t| (s0 + t, l[NY + t])));
            rows.push(r);
        }
        for (j, b) in blocks.iter().enumerate() {
            for a in 0..NY {
                let mut r: Vec<(usize, f64)> = Vec::with_capacity(2 * NY + NS);
                r.extend((0..NY).map(|c| (j * NY + c, b.gamma[a][c])));
                r.push(((j + 1) * NY + a, 1.0));
                r.extend((0..NS).map(|t| (s0 + t, b.pi[a][t])));
                rows.push(r);
            }
        }
        for rr in &right {
            let mut r: Vec<(usize, f64)> = (0..NY).map(|c| (n * NY + c, rr[c])).collect();
            r.extend((0..NS).map(|t| (s0 + t, rr[NY + t])));
            rows.push(r);
        }
        rows.push(extra.iter().copied().enumerate().collect());
        let mut row_scale = vec![1.0; size];
        let mut trip = Vec::with_capacity(rows.iter().map(Vec::len).sum());
        for (i, r) in rows.iter().enumerate() {
            let mx = r
                .iter()
                .map(|&(c, v)| (v * col_scale[c]).abs())
                .fold(0.0, f64::max);
            if mx == 0.0 || !mx.is_finite() {
                return Err(ContinuationError::Singular {
                    what: format!(
                        "row {i} of {size} is {}",
                        if mx == 0.0 { "zero" } else { "not finite" }
                    ),
                });
            }
            row_scale[i] = 1.0 / mx;
            for &(c, v) in r {
                if v != 0.0 {
                    trip.push(Triplet::new(i, c, v * col_scale[c] / mx));
                }
            }
        }
        let mat =
            SparseColMat::<usize, f64>::try_new_from_triplets(size, size, &trip).map_err(|e| {
                ContinuationError::Singular {
                    what: format!("sparse matrix: {e:?}"),
                }
            })?;
        let lu = mat.sp_lu().map_err(|e| ContinuationError::Singular {
            what: format!("sparse LU: {e:?}"),
        })?;
        Ok(Linearisation {
            n,
            m: weights.len(),
            weights,
            blocks,
            lu,
            col_scale,
            row_scale,
            state_scale: sc.state,
        })
    }

    /// Solve `J delta = -(residual, extra)`.
    pub fn solve(&self, res: &Residual, extra: f64) -> Result<Correction> {
        let (n, m) = (self.n, self.m);
        let nm = NY * m;
        let size = NY * (n + 1) + NS;
        let mut b = vec![0.0; size];
        for k in 0..NBC_LEFT {
            b[k] = -res.left[k];
        }
        let mut v0s = Vec::with_capacity(n);
        for (j, blk) in self.blocks.iter().enumerate() {
            // v0 = K^-1 (-G) through the scaled factors.
            let mut g = Mat::<f64>::zeros(nm, 1);
            for i in 0..m {
                for a in 0..NY {
                    g[(i * NY + a, 0)] = -res.stage[j * m + i][a] / self.state_scale[a];
                }
            }
            blk.lu.solve_in_place(&mut g);
            let v0: Vec<f64> = (0..nm)
                .map(|r| g[(r, 0)] * self.state_scale[r % NY])
                .collect();
            for a in 0..NY {
                let mut rho = -res.cont[j][a];
                for l in 0..m {
                    let s: f64 = (0..NY).map(|c| blk.jy[l][a][c] * v0[l * NY + c]).sum();
                    rho += blk.h * self.weights[l] * s;
                }
                b[NBC_LEFT + j * NY + a] = rho;
            }
            v0s.push(v0);
        }
        for k in 0..NBC_RIGHT {
            b[NBC_LEFT + n * NY + k] = -res.right[k];
        }
        b[size - 1] = -extra;
        let mut rhs_m = Mat::<f64>::from_fn(size, 1, |i, _| b[i] * self.row_scale[i]);
        self.lu.solve_in_place(&mut rhs_m);
        let z: Vec<f64> = (0..size)
            .map(|i| rhs_m[(i, 0)] * self.col_scale[i])
            .collect();
        if z.iter().any(|v| !v.is_finite()) {
            return Err(ContinuationError::Singular {
                what: "the solution of the linear system is not finite".into(),
            });
        }
        let s0 = NY * (n + 1);
        let scalars = [z[s0], z[s0 + 1], z[s0 + 2]];
        let nodes: Vec<[f64; NY]> = (0..=n)
            .map(|j| std::array::from_fn(|k| z[j * NY + k]))
            .collect();
        let mut stages = Vec::with_capacity(n * m);
        for (j, blk) in self.blocks.iter().enumerate() {
            for i in 0..m {
                let mut y = [0.0; NY];
                for (a, ya) in y.iter_mut().enumerate() {
                    let r = i * NY + a;
                    let mut v = v0s[j][r];
                    for c in 0..NY {
                        v += blk.v[(r, c)] * nodes[j][c];
                    }
                    for t in 0..NS {
                        v += blk.v[(r, NY + t)] * scalars[t];
                    }
                    *ya = v;
                }
                stages.push(y);
            }
        }
        Ok(Correction {
            nodes,
            stages,
            scalars,
        })
    }
}

/// Apply `d + t c` to a discrete solution and the parameter.
pub fn apply(d: &Discrete, lambda: f64, c: &Correction, t: f64) -> (Discrete, f64) {
    let mut out = d.clone();
    for (y, dy) in out.nodes.iter_mut().zip(&c.nodes) {
        for k in 0..NY {
            y[k] += t * dy[k];
        }
    }
    for (y, dy) in out.stage_values.iter_mut().zip(&c.stages) {
        for k in 0..NY {
            y[k] += t * dy[k];
        }
    }
    out.omega += t * c.scalars[S_OMEGA];
    out.length += t * c.scalars[S_LENGTH];
    (out, lambda + t * c.scalars[S_LAMBDA])
}
