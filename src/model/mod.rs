//! The physical terms of the discrete viscous thread (model.md §3–5).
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
    /// Twisting modulus as a fraction of the physical `2 mu I` (1 = physical; the
    /// twist-compliant model of the paper uses 0, regularised here by a small
    /// positive factor, 1e-3 by default, see model.md §4).
    pub twist_factor: f64,
    /// Spin regulariser `eps` (see [`bend_twist`]): ties neighbouring spins without
    /// touching the centre-line; used with `twist_factor = 0`.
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
    /// The twist-compliant model of the paper: no twisting modulus, spins tied by the
    /// regulariser `eps` (see [`bend_twist`]).
    pub fn twist_compliant(eps: f64) -> Self {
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
        match self.capillary {
            CapillaryMode::Explicit => {}
            CapillaryMode::TransverseImplicit => surface_tension::add_stiffness(
                self.gamma,
                self.capillary_area,
                th,
                g,
                h,
                false,
                band,
            ),
            CapillaryMode::FullImplicit => surface_tension::add_stiffness(
                self.gamma,
                self.capillary_area,
                th,
                g,
                h,
                true,
                band,
            ),
        }
    }

    /// Lumped vertex masses `m_i = rho (V^{i-1} + V^i) / 2`.
    pub fn masses(&self, th: &Thread, out: &mut Vec<f64>) {
        gravity::masses(self.rho, th, out);
    }
}
