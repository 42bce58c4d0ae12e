//! `stitch._stitch`: the native module of the Python package `stitch` (the pure-Python
//! package in `python/stitch` wraps it with typed, documented functions and classes).
//!
//! Every function calls the `stitch` library, never the command line, and releases
//! the GIL while it computes, so that Python threads can run several scenarios at once.

mod analysis;
mod convert;
mod errors;
mod run;

use pyo3::prelude::*;

/// The native part of `stitch`: use the functions of the `stitch` package instead.
#[pymodule(name = "_stitch")]
mod native {
    use pyo3::prelude::*;

    #[pymodule_export]
    use super::analysis::{
        analyze, kinematic, measure_coil, presets, read_checkpoint, read_patterns, read_record,
        read_sweep_summary,
    };
    #[pymodule_export]
    use super::run::{run, scenario_dict, scenario_text};

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add("__version__", super::library_version())?;
        Ok(())
    }
}

/// The version of the `stitch` library this module was built with (the one its
/// outputs record as `stitch_version`).
fn library_version() -> &'static str {
    stitch::io::Provenance::new("", &()).stitch_version
}
