//! The discrete thread: state, derived geometry and the ordering of the unknowns
//! (docs/model.md, Unknowns and geometry).

pub mod geometry;
pub mod state;

pub use geometry::Geometry;
pub use state::{DofMap, Past, Thread};
