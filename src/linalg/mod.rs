//! Linear algebra kernels: the banded symmetric positive definite solver.

pub mod banded;
mod kernels;
pub mod simd;

pub use banded::{LinalgError, SymBanded};
