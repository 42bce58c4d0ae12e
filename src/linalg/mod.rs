//! Linear algebra kernels: the banded symmetric positive definite solver.

pub mod banded;

pub use banded::{LinalgError, SymBanded};
