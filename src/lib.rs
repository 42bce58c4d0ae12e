//! # stitch — the fluid-mechanical sewing machine
//!
//! A Discrete Viscous Threads (DVT) simulator of a viscous thread falling from a
//! nozzle onto a moving belt (Brun, Ribe & Audoly), with the tools to analyse the
//! patterns it lays down.
//!
//! All simulations are dimensionless with `rho = mu = g = 1` (see [`units`]).
//! The flow of one time step: [`thread`] holds the state, the terms of [`model`]
//! fill the banded matrix and right-hand side, [`linalg::banded`] solves, and
//! [`stepper`] advances, with the boundary conditions of [`bc`] and the splits of
//! [`adapt`]. [`experiments`] holds the exactly solvable set-ups used to validate it.

#![warn(missing_docs)]

pub mod adapt;
pub mod analysis;
pub mod bc;
pub mod continuation;
pub mod drive;
pub mod error;
pub mod experiments;
pub mod gallery;
pub mod io;
pub mod linalg;
pub mod math;
pub mod model;
pub mod plot;
pub mod scenario;
pub mod sim;
pub mod stepper;
pub mod sweep;
pub mod thread;
pub mod units;
pub mod view;

pub use error::StitchError;
