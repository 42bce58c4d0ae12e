//! Typed errors of the steady-coiling solver.

use thiserror::Error;

/// Errors of the continuation layer.
#[derive(Debug, Error)]
pub enum ContinuationError {
    /// An argument is out of range or inconsistent.
    #[error("invalid value for `{field}`: {reason}")]
    InvalidInput { field: String, reason: String },
    /// Newton's method did not converge.
    #[error(
        "Newton did not converge at {param} = {value:.6}: scaled correction {correction:.3e}, \
         scaled residual {residual:.3e} after {iterations} iterations"
    )]
    NoConvergence {
        param: &'static str,
        value: f64,
        correction: f64,
        residual: f64,
        iterations: usize,
    },
    /// The linearised system could not be factorised.
    #[error("singular linear system ({what})")]
    Singular { what: String },
    /// The continuation step fell below its minimum without a converged point.
    #[error(
        "continuation stopped at {param} = {value:.6} (Omega^ = {omega:.6}): the step fell \
         below {min_step:.1e} without convergence (last scaled residual {residual:.3e})"
    )]
    StepTooSmall {
        param: &'static str,
        value: f64,
        omega: f64,
        min_step: f64,
        residual: f64,
    },
    /// A non-finite number appeared in the solution.
    #[error("non-finite value in the solution at {param} = {value:.6}")]
    NonFinite { param: &'static str, value: f64 },
    /// The DVT run used as a start failed.
    #[error("DVT start: {0}")]
    Dvt(#[from] crate::StitchError),
}

impl ContinuationError {
    /// Shorthand for [`ContinuationError::InvalidInput`].
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        ContinuationError::InvalidInput {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// Result alias of the continuation layer.
pub type Result<T> = std::result::Result<T, ContinuationError>;
