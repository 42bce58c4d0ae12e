//! Linear algebra kernels: the banded symmetric positive definite solver.

pub mod banded;
mod kernels;

pub use banded::{LinalgError, SymBanded};
