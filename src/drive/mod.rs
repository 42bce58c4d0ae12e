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

/// The thread pool of a parallel command (`--jobs`): `jobs` threads, or one per
/// logical CPU for `jobs = 0`. A pool that cannot be built is an error naming
/// `--jobs`.
pub fn thread_pool(jobs: usize) -> crate::error::Result<rayon::ThreadPool> {
    let threads = if jobs == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        jobs
    };
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| crate::error::StitchError::invalid("--jobs", e.to_string()))
}
