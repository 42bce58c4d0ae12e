//! Typed errors of the steady-coiling solver.

use thiserror::Error;

/// Errors of the continuation layer.
#[derive(Debug, Error)]
pub enum ContinuationError {
    /// An argument is out of range or inconsistent.
    #[error("invalid value for `{field}`: {reason}")]
    InvalidInput {
        /// Name of the offending argument.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// Newton's method did not converge.
    #[error(
        "Newton did not converge at {param} = {value:.6}: scaled correction {correction:.3e}, \
         scaled residual {residual:.3e} after {iterations} iterations"
    )]
    NoConvergence {
        /// Name of the continuation parameter.
        param: &'static str,
        /// Its value where Newton failed.
        value: f64,
        /// Last scaled correction (max-norm).
        correction: f64,
        /// Last scaled residual (max-norm).
        residual: f64,
        /// Iterations done.
        iterations: usize,
    },
    /// The linearised system could not be factorised.
    #[error("singular linear system ({what})")]
    Singular {
        /// Which system, and where it failed.
        what: String,
    },
    /// The continuation step fell below its minimum without a converged point.
    #[error(
        "continuation stopped at {param} = {value:.6} (Omega^ = {omega:.6}): the step fell \
         below {min_step:.1e} without convergence (last scaled residual {residual:.3e})"
    )]
    StepTooSmall {
        /// Name of the continuation parameter.
        param: &'static str,
        /// Its value at the last converged point.
        value: f64,
        /// Coiling frequency `Omega^` at the last converged point.
        omega: f64,
        /// Smallest allowed arclength step.
        min_step: f64,
        /// Scaled residual of the last failed corrector.
        residual: f64,
    },
    /// A non-finite number appeared in the solution.
    #[error("non-finite value in the solution at {param} = {value:.6}")]
    NonFinite {
        /// Name of the continuation parameter.
        param: &'static str,
        /// Its value where the non-finite number appeared.
        value: f64,
    },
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
