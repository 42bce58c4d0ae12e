//! Pattern analysis on contact-point records (seed Section IV;
//! docs/guide/analysis.md).
//!
//! Pure functions on records, so that they run on simulated, synthetic or measured data
//! alike:
//!
//! * [`coil`] — steady-coiling frequency, radius and steadiness of a record;
//! * [`record`] — the `contact.csv` record (`t,x,y,h,v`) shared with the simulator;
//! * [`trace`] — unfolding into the pattern on the belt, `X(t, t*) = x(t*) + (t - t*) V`;
//! * [`spectrum`] — windowed FFT spectra, sub-bin peaks with amplitude and phase;
//! * [`kinematic`] — the paper's kinematic model and its presets;
//! * [`signature`] — the table of spectral signatures (data);
//! * [`mod@classify`] — matching a window against the signatures;
//! * [`emission`] — the peaks the periodic emission at the nozzle explains;
//! * [`kind`] — what an unclassified window is;
//! * [`coiling`] — `Omega^_c` as a constant or a `coiling.csv` curve;
//! * [`report`] — the sliding-window analysis, `analysis.json`, `spectra.csv`;
//! * [`portrait`] — the frequency portrait along a ramp of `H^` or `V^`.

pub mod classify;
pub mod coil;
pub mod coiling;
pub mod emission;
pub mod kind;
pub mod kinematic;
pub mod portrait;
pub mod record;
pub mod report;
pub mod signature;
pub mod spectrum;
pub mod trace;

pub use classify::{Classification, WindowFeatures, classify, folding_fraction};
pub use coiling::{CoilingCurve, OmegaC};
pub use kind::Kind;
pub use kinematic::{ModeSet, PRESETS, Preset, preset};
pub use record::ContactRecord;
pub use report::{Analysis, AnalysisParams, analyze};
pub use signature::{Label, Rules, SIGNATURES};
pub use spectrum::{Peak, SpectrumAnalyzer};
