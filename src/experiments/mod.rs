//! Experiments: the exactly solvable set-ups used to validate the simulator, the
//! benchmark scene, and the study protocols of the command line (each a library call
//! with its outputs, the command line adding only pictures and printing).
//!
//! * [`drawn`] — the drawn thread against its exact profile;
//! * [`falling`] — the benchmark scene;
//! * [`coil`] — the steady-coiling curve `Omega^_c(H^)`;
//! * [`converge`] — steady coiling with the time step and the lengths halved;
//! * [`accuracy`] — coiling against the time step, with its `h -> 0` limit;
//! * [`line_ab`] — the paper's line AB;
//! * [`steady`] — the steady-coiling reference: its DVT seed, the curve through its
//!   folds, and the DVT against it.

pub mod accuracy;
pub mod coil;
pub mod converge;
pub mod drawn;
pub mod falling;
pub mod line_ab;
pub mod steady;
