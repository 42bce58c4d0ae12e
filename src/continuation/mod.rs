//! Steady coiling as a boundary-value problem, followed by pseudo-arclength
//! continuation through its folds: an independent reference for the DVT
//! (docs/model.md, Steady coiling).
//!
//! In the frame rotating with the coil the thread is steady: its centre-line is a
//! fixed curve from the nozzle to the contact point, along which the fluid flows.
//! [`equations`] writes the force and moment balances, the DVT's constitutive laws
//! and the frame kinematics as a first-order system of 17 equations in the
//! arclength, with the coiling frequency `Omega` and the thread length `l` as
//! unknowns and the boundary conditions at the nozzle and on the plate;
//! [`collocation`] discretises it by Gauss–Legendre collocation ([`tableau`]) on a
//! mesh of `[0, 1]` ([`discrete`]); [`newton`] solves it; [`arclength`] follows a
//! branch in the fall height (or `Pi1`, `Pi3`) past its folds; [`mesh`] chooses and
//! refines the mesh; [`measure`] reads the coil off a solution; [`dvt`] converts
//! between a solution and a DVT thread (the start from a DVT steady coil, and the
//! solution placed into the DVT as its initial state).
//!
//! Nothing here uses the DVT's discretisation: only its physics (moduli, forces and
//! the units of [`crate::units`]) is shared.

pub mod arclength;
pub mod collocation;
pub mod discrete;
pub mod dvt;
pub mod equations;
pub mod error;
pub mod measure;
pub mod mesh;
pub mod newton;
pub mod problem;
pub mod tableau;

pub use discrete::Discrete;
pub use equations::{BendingRate, ContactCondition, Law};
pub use error::{ContinuationError, Result};
pub use problem::{Param, Setting};
pub use tableau::Tableau;
