//! Boundary conditions: the nozzle (emission) and the take-up plane of the drawn
//! thread; the belt comes with capture by roll-back.

pub mod belt;
pub mod nozzle;
pub mod takeup;

pub use belt::Belt;
pub use nozzle::Nozzle;
pub use takeup::TakeUp;
