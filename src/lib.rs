//! # stitch — the fluid-mechanical sewing machine
//!
//! A Discrete Viscous Threads (DVT) simulator of a viscous thread falling from a
//! nozzle onto a moving belt (Brun, Ribe & Audoly), with the tools to analyse the
//! patterns it lays down.
//!
//! All simulations are dimensionless with `rho = mu = g = 1` (see [`units`]).
//! The flow of one time step: [`thread`] holds the state, the terms of [`model`]
//! fill the banded matrix and right-hand side, [`linalg::banded`] solves, and
//! [`stepper`] advances, with the boundary conditions of [`bc`].

pub mod analysis;
pub mod cli;
pub mod error;
pub mod plot;

pub use error::StitchError;
