//! The physical terms of the discrete viscous thread (docs/model.md, Strain rates,
//! Dissipation and twist variants, External forces).
//!
//! Viscous terms derive from the Rayleigh dissipation potential `D(q) = q^T H q / 2`
//! (quadratic in the generalised velocity at fixed geometry): each writes its part of
//! `H` into the banded matrix it is handed, and can evaluate its `D` directly from the
//! strain rates (the test oracle for `H`). External forces (gravity, surface tension)
//! write into a force vector and, where treated implicitly, their stiffness.

pub mod bend_twist;
pub mod gravity;
pub mod rates;
pub mod stretch;
pub mod surface_tension;
#[cfg(target_arch = "x86_64")]
mod viscous_avx;

use crate::linalg::SymBanded;
use crate::math::Vec3;
use crate::thread::{Geometry, Thread};
use serde::{Deserialize, Serialize};
pub use surface_tension::CapillaryArea;

/// How the capillary force enters the linearised step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum CapillaryMode {
    /// Force evaluated at the start of the step only.
    Explicit,
    /// The transverse part of the capillary Hessian, `(T/l) (1 - t t^T)` (positive
    /// semi-definite), is treated implicitly; the axial part, destabilising for the
    /// cylinders' area, stays explicit.
    #[default]
    TransverseImplicit,
    /// The whole capillary Hessian is treated implicitly (may lose definiteness).
    FullImplicit,
    /// The transverse part as in `TransverseImplicit` plus the positive
    /// semi-definite part of each frustum transition's axial Hessian (the axial
    /// curvature's stiffness) implicit, the cylinders' destabilising axial part
    /// explicit: positive semi-definite (docs/model.md, External forces: Surface
    /// tension).
    StableImplicit,
}

impl CapillaryMode {
    /// The part of the capillary Hessian treated implicitly (`None`: explicit).
    fn implicit_part(self) -> Option<surface_tension::Part> {
        match self {
            CapillaryMode::Explicit => None,
            CapillaryMode::TransverseImplicit => Some(surface_tension::Part::Transverse),
            CapillaryMode::StableImplicit => Some(surface_tension::Part::Stable),
            CapillaryMode::FullImplicit => Some(surface_tension::Part::Full),
        }
    }
}

/// The twisting model of the thread (`numerics.twist`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Twist {
    /// The physical twisting modulus `2 mu I` (the default).
    #[default]
    Physical,
    /// The physical modulus times `numerics.twist_factor` (default 1e-3): a weakly
    /// twisting thread, what `compliant` meant in 0.2 (docs/model.md, Dissipation and
    /// twist variants).
    Reduced,
    /// Free to twist: no twisting modulus, neighbouring spins tied only by the
    /// regulariser `numerics.spin_penalty` (default 1e-3), as [`Model::twist_free`]:
    /// the seed paper's twist-compliant thread.
    Free,
    /// The 0.2 name `compliant`, refused by [`crate::sim::Numerics::validate`]: it meant
    /// [`Twist::Reduced`], and the paper's twist-compliant thread is [`Twist::Free`].
    #[doc(hidden)]
    Compliant,
}

/// Material constants and switches of the model (dimensionless: rho = mu = g = 1
/// unless changed for tests).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Model {
    /// Dynamic viscosity `mu`.
    pub mu: f64,
    /// Density `rho`.
    pub rho: f64,
    /// Surface tension `gamma`.
    pub gamma: f64,
    /// Gravity vector `g` (default `(0, 0, -1)`).
    pub gravity: Vec3,
    /// Twisting modulus as a fraction of the physical `2 mu I` (default 1, physical;
    /// [`Twist::Reduced`] makes it small, [`Twist::Free`] zero).
    pub twist_factor: f64,
    /// Spin regulariser `eps` (see [`bend_twist`]; default 0): ties neighbouring spins
    /// without touching the centre-line; used with `twist_factor = 0`
    /// ([`Twist::Free`]).
    pub spin_penalty: f64,
    /// Treatment of the capillary force in the step.
    pub capillary: CapillaryMode,
    /// Discretisation of the lateral area in the surface energy (default frustums;
    /// a checkpoint written before this field existed used cylinders).
    #[serde(default = "cylinders")]
    pub capillary_area: CapillaryArea,
}

fn cylinders() -> CapillaryArea {
    CapillaryArea::Cylinders
}

impl Default for Model {
    fn default() -> Self {
        Model {
            mu: 1.0,
            rho: 1.0,
            gamma: 0.0,
            gravity: Vec3::new(0.0, 0.0, -1.0),
            twist_factor: 1.0,
            spin_penalty: 0.0,
            capillary: CapillaryMode::default(),
            capillary_area: CapillaryArea::default(),
        }
    }
}

/// Dissipation split by mode, `[stretching, bending, twisting]`.
pub type ModeSplit = [f64; 3];

impl Model {
    /// Free to twist (the seed paper's twist-compliant thread): no twisting modulus,
    /// spins tied by the regulariser `eps` (see [`bend_twist`]); `twist = "free"` in a
    /// scenario.
    pub fn twist_free(eps: f64) -> Self {
        Model {
            twist_factor: 0.0,
            spin_penalty: eps,
            ..Model::default()
        }
    }

    /// Add the viscous matrix `H` (all dissipative terms) into `band`.
    pub fn assemble_viscous(&self, th: &Thread, g: &Geometry, band: &mut SymBanded) {
        stretch::assemble(self.mu, th, g, band);
        bend_twist::assemble(self.mu, self.twist_factor, self.spin_penalty, th, g, band);
    }

    /// Write the viscous matrix `H` into `band`, resized to the thread's order: the
    /// same matrix, bit for bit, as [`SymBanded::reset`] then
    /// [`assemble_viscous`](Self::assemble_viscous), without zeroing the whole band
    /// first. One pass over the edges `j` adds the stretching block of edge `j`, then
    /// the bending block of vertex `j - 1`, after zeroing the rows of vertex `j + 1`
    /// (which no earlier block reaches). Every entry receives its terms in the
    /// order of `assemble_viscous` (the stretching blocks of the edges at a vertex
    /// all come before the bending blocks that reach it), so the sums are the same.
    pub fn write_viscous(&self, th: &Thread, g: &Geometry, band: &mut SymBanded) {
        let n = th.dofs().len();
        let ne = th.n_edges();
        band.resize_stale(n);
        const B: usize = crate::thread::DofMap::BLOCK;
        let rows = |i: usize| (B * i).min(n)..(B * i + B).min(n);
        if ne == 0 {
            band.zero_rows(0..n);
            return;
        }
        crate::linalg::simd::dispatch!(
            write_viscous_blocks_portable(self, th, g, band, rows(0), n),
            write_viscous_blocks_avx
        );
    }

    /// `D(q)` split by mode, evaluated from the strain rates.
    pub fn dissipation(&self, th: &Thread, g: &Geometry, q: &[f64]) -> ModeSplit {
        let s = stretch::dissipation(self.mu, th, g, q);
        let (b, t) =
            bend_twist::dissipation(self.mu, self.twist_factor, self.spin_penalty, th, g, q);
        [s, b, t]
    }

    /// Add the external forces (gravity and surface tension) at the current
    /// configuration to the generalised force vector `f`.
    pub fn add_external_force(&self, th: &Thread, g: &Geometry, f: &mut [f64]) {
        gravity::add_force(self.rho, self.gravity, th, f);
        if self.gamma != 0.0 {
            surface_tension::add_force(self.gamma, self.capillary_area, th, g, f);
        }
    }

    /// Potential energy of the external forces, `E_g + E_gamma`.
    pub fn potential_energy(&self, th: &Thread, g: &Geometry) -> f64 {
        gravity::energy(self.rho, self.gravity, th)
            + surface_tension::energy(self.gamma, self.capillary_area, th, g)
    }

    /// Add `h` times the implicitly treated part of the external stiffness.
    pub fn add_implicit_stiffness(&self, th: &Thread, g: &Geometry, h: f64, band: &mut SymBanded) {
        if self.gamma == 0.0 {
            return;
        }
        if let Some(part) = self.capillary.implicit_part() {
            surface_tension::add_stiffness(self.gamma, self.capillary_area, th, g, h, part, band);
        }
    }

    /// Add `c K x` to `f`, `K` the implicitly treated part of the external
    /// stiffness (see [`add_implicit_stiffness`](Self::add_implicit_stiffness)), `x`
    /// one vector per vertex.
    pub fn add_implicit_stiffness_product(
        &self,
        th: &Thread,
        g: &Geometry,
        c: f64,
        x: &[Vec3],
        f: &mut [f64],
    ) {
        if self.gamma == 0.0 {
            return;
        }
        if let Some(part) = self.capillary.implicit_part() {
            surface_tension::add_stiffness_product(
                self.gamma,
                self.capillary_area,
                th,
                g,
                c,
                part,
                x,
                f,
            );
        }
    }

    /// Lumped vertex masses `m_i = rho (V^{i-1} + V^i) / 2`.
    pub fn masses(&self, th: &Thread, out: &mut Vec<f64>) {
        gravity::masses(self.rho, th, out);
    }
}

/// The pass over the edges of [`Model::write_viscous`]; `rows0` the rows of
/// vertex 0. Inlined into a portable and an AVX build (`AVX`: with the AVX
/// kernels of the element blocks; the same arithmetic, so the same bits: see
/// [`crate::linalg::simd`]).
#[inline(always)]
fn write_viscous_blocks<const AVX: bool>(
    model: &Model,
    th: &Thread,
    g: &Geometry,
    band: &mut SymBanded,
    rows0: std::ops::Range<usize>,
    n: usize,
) {
    const B: usize = crate::thread::DofMap::BLOCK;
    let rows = |i: usize| (B * i).min(n)..(B * i + B).min(n);
    let (nv, ne) = (th.n_vertices(), th.n_edges());
    let (mu, ct, eps) = (model.mu, model.twist_factor, model.spin_penalty);
    band.zero_rows(rows0);
    for j in 0..ne {
        let next = rows(j + 1);
        if next.len() == B {
            // Four whole band rows: zeroed by a fixed-size store (inline vector
            // stores), not a call to `memset`.
            *band.block_rows_mut::<{ B * (crate::linalg::banded::FAST_BANDWIDTH + 1) }>(
                next.start,
            ) = [0.0; B * (crate::linalg::banded::FAST_BANDWIDTH + 1)];
        } else {
            band.zero_rows(next);
        }
        stretch::add_edge::<AVX>(mu, th, g, j, band);
        if j >= 2 {
            bend_twist::add_vertex::<AVX>(mu, ct, eps, th, g, j - 1, band);
        }
    }
    if nv >= 3 {
        bend_twist::add_vertex::<AVX>(mu, ct, eps, th, g, nv - 2, band);
    }
}

fn write_viscous_blocks_portable(
    model: &Model,
    th: &Thread,
    g: &Geometry,
    band: &mut SymBanded,
    rows0: std::ops::Range<usize>,
    n: usize,
) {
    write_viscous_blocks::<false>(model, th, g, band, rows0, n)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn write_viscous_blocks_avx(
    model: &Model,
    th: &Thread,
    g: &Geometry,
    band: &mut SymBanded,
    rows0: std::ops::Range<usize>,
    n: usize,
) {
    write_viscous_blocks::<true>(model, th, g, band, rows0, n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::thread::DofMap;

    /// A wavy thread of `nv` vertices with uneven edges and volumes.
    fn wavy(nv: usize) -> Thread {
        let pos = (0..nv)
            .map(|k| {
                let s = k as f64;
                Vec3::new(
                    0.1 * (1.3 * s).sin(),
                    0.05 * s + 0.02 * (2.1 * s).cos(),
                    -0.3 * s,
                )
            })
            .collect();
        let mut th = Thread::from_polyline(pos, 0.01);
        for (j, v) in th.vol.iter_mut().enumerate() {
            *v *= 1.0 + 0.3 * (0.7 * j as f64).sin();
        }
        th
    }

    /// `write_viscous` into a band holding garbage (a larger stale matrix) is `reset`
    /// then `assemble_viscous`, bit for bit, with and without the spin regulariser,
    /// down to threads without an interior vertex.
    #[test]
    fn writing_the_viscous_matrix_equals_zeroing_then_adding() {
        for eps in [0.0, 1e-3] {
            let model = Model {
                spin_penalty: eps,
                twist_factor: if eps == 0.0 { 1.0 } else { 0.0 },
                ..Model::default()
            };
            for nv in [1, 2, 3, 4, 5, 40] {
                let th = wavy(nv);
                let g = Geometry::new(&th);
                let n = th.dofs().len();
                let mut added = SymBanded::new(n, DofMap::BANDWIDTH);
                model.assemble_viscous(&th, &g, &mut added);
                let mut written = SymBanded::new(4 * 60, DofMap::BANDWIDTH);
                for i in 0..4 * 60usize {
                    for j in i.saturating_sub(DofMap::BANDWIDTH)..=i {
                        written.add(i, j, 1.0 + (i * 31 + j) as f64);
                    }
                }
                model.write_viscous(&th, &g, &mut written);
                assert_eq!(written.order(), n);
                for i in 0..n {
                    for j in i.saturating_sub(DofMap::BANDWIDTH)..=i {
                        assert_eq!(
                            written.get(i, j).to_bits(),
                            added.get(i, j).to_bits(),
                            "N = {nv}, eps = {eps}: entry ({i}, {j})"
                        );
                    }
                }
                // The entries left of column 0 are zero too: the factors agree.
                for b in [&mut added, &mut written] {
                    for i in 0..n {
                        b.add(i, i, 1e3);
                    }
                    b.factor().unwrap();
                }
                let (mut x, mut y) = (vec![1.0; n], vec![1.0; n]);
                added.solve_in_place(&mut x);
                written.solve_in_place(&mut y);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&x), bits(&y), "N = {nv}, eps = {eps}: solutions");
            }
        }
    }
}
