//! Drivers: what runs a [`crate::sim::Simulation`] under a
//! [`crate::scenario::Scenario`] for a while and watches it.
//!
//! * [`runner`] — a scenario run with its observers (contact record, VTK snapshots,
//!   checkpoints, progress) and its written outputs;
//! * [`ramp`] — the height ramps of the coiling curve (settle, up, down, measure);
//! * [`cpu`] — the CPU time of a run's thread (its cost on a shared machine);
//! * [`progress`] — how a long run reports how far it got (the library never draws a
//!   progress bar or prints: the command line does).
//!
//! Drivers sit above the configuration layer: they read scenarios, the simulator never
//! does.

pub mod cpu;
pub mod progress;
pub mod ramp;
pub mod runner;

pub use progress::{Progress, ProgressSink};
