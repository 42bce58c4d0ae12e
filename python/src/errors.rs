//! The library's errors as Python exceptions: each variant of [`StitchError`] raises
//! the class of the same kind in `stitch._errors`, with the one-line message the
//! command line prints after `error: ` ([`stitch::error::chain`]).

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use stitch::StitchError;
use stitch::error::IoError;

/// The name of the class in `stitch._errors` that `e` raises.
fn class_name(e: &StitchError) -> &'static str {
    match e {
        StitchError::Config(_) => "InvalidInputError",
        StitchError::Io(IoError::Format { .. }) => "ParseError",
        StitchError::Io(IoError::Access { .. }) => "FileError",
        StitchError::Step(_) => "StepFailedError",
        StitchError::Study { .. } => "StudyError",
    }
}

/// Raise `e` as its Python class (a `RuntimeError` with the same message should the
/// classes not be importable).
pub fn to_py(e: StitchError) -> PyErr {
    Python::attach(|py| {
        let msg = stitch::error::chain(&e);
        let made = py
            .import("stitch._errors")
            .and_then(|m| m.getattr(class_name(&e)))
            .and_then(|cls| cls.call1((msg.clone(),)));
        match made {
            Ok(obj) => PyErr::from_value(obj),
            Err(_) => PyRuntimeError::new_err(msg),
        }
    })
}

/// `Result<T, StitchError>` into a `PyResult<T>`.
pub trait IntoPy<T> {
    /// Map the error to its Python exception.
    fn py_err(self) -> PyResult<T>;
}

impl<T> IntoPy<T> for stitch::error::Result<T> {
    fn py_err(self) -> PyResult<T> {
        self.map_err(to_py)
    }
}
