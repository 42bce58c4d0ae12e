//! The discrete thread: state (model.md §2), derived geometry and the ordering of
//! the unknowns.

pub mod geometry;
pub mod state;

pub use geometry::Geometry;
pub use state::{DofMap, Past, Thread};
