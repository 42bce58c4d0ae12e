//! Protocols around the steady-coiling reference ([`crate::continuation`]): its start
//! from a DVT steady coil, the curve `Omega^_c(H^)` through its folds, and the
//! comparisons of the DVT with it (docs/model.md, Steady coiling).

pub mod compare;
pub mod cross;
pub mod curve;
pub mod seed;
pub mod validate;
