//! Typed errors, one kind per layer, nested with `#[source]`:
//!
//! * [`LinalgError`] — the banded factorisation (its row survives);
//! * [`SolveError`] — the linearised step's solve ([`crate::stepper`]): a failed
//!   factorisation, named by the unknown of its row, or a non-finite solution;
//! * [`StepError`] — a step of the simulation ([`crate::sim`]) at its time, with its
//!   [`StepCause`] (a failed solve, a runaway vertex, a bad state);
//! * [`ConfigError`] — a configuration or argument value, naming the field;
//! * [`IoError`] — a file that cannot be read, written or parsed, naming the path;
//! * [`StitchError`] — any of them, what the library's entry points return.
//!
//! Each level's message says only its own part; [`chain`] joins a whole chain on one
//! line (`step failed at t = 37.5: factorisation of the step matrix failed at u_14.z
//! (edges 13, 14: l = 3.0e-7, 1.1e0; a/l = 6.1e4, 1.3e-5): non-positive pivot
//! -3.1e-5 at row 58`), as the command line prints it.
//!
//! The definitions live here, at the bottom of the layers (only [`LinalgError`] is
//! the linear algebra's own), so that every layer can name them; the layers re-export
//! theirs (`stepper::SolveError`, `sim::StepError`).

pub use crate::linalg::LinalgError;
use thiserror::Error;

/// The solve of one linearised step failed.
#[derive(Debug, Error)]
pub enum SolveError {
    /// The banded `L D L^T` factorisation met a non-positive pivot.
    #[error("factorisation of the step matrix failed at {unknown} ({near})")]
    Factor {
        /// The unknown of the failing row (e.g. `u_14.z`, `w^3`).
        unknown: String,
        /// The edges next to it and their shape (`edges 13, 14: l = ..; a/l = ..`,
        /// [`crate::thread::Thread::edges_near`]): crushed edges have `a/l >> 1`.
        near: String,
        /// The factorisation's error.
        #[source]
        source: LinalgError,
    },
    /// The solution holds a non-finite value.
    #[error("non-finite {unknown} after the linear solve")]
    NonFinite {
        /// The first non-finite unknown.
        unknown: String,
    },
}

/// Why a step failed.
#[derive(Debug, Error)]
pub enum StepCause {
    /// The linear solve failed.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// A free vertex moved faster than `numerics.max_speed`.
    #[error("runaway velocity {speed:.3e} at vertex {vertex}")]
    Runaway {
        /// Its speed.
        speed: f64,
        /// Its index.
        vertex: usize,
    },
    /// The state after the step holds a non-finite number or a non-positive volume.
    #[error("{0}")]
    BadState(String),
}

/// A time step failed at simulated time `time`: the start of the failing sub-step
/// for a failed solve or a runaway vertex, its end for a bad state after it.
#[derive(Debug, Error)]
#[error("step failed at t = {}", significant(*time))]
pub struct StepError {
    /// Simulated time when the step failed.
    pub time: f64,
    /// What went wrong.
    #[source]
    pub cause: StepCause,
}

/// `x` rounded to 10 significant digits, for messages: a time reached by summing
/// steps prints as `102.3`, not `102.29999999999848` (as the outputs write it).
fn significant(x: f64) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x;
    }
    format!("{x:.9e}").parse().unwrap_or(x)
}

/// A configuration or argument value is out of range or inconsistent.
#[derive(Debug, Error)]
#[error("invalid value for `{field}`: {reason}")]
pub struct ConfigError {
    /// The field (or command-line option), e.g. `numerics.h` or `--settle`.
    pub field: String,
    /// What is wrong with it.
    pub reason: String,
}

/// A file could not be read, written or parsed.
#[derive(Debug, Error)]
pub enum IoError {
    /// The operating system refused.
    #[error("{path}")]
    Access {
        /// The file or directory.
        path: String,
        /// The system's error.
        #[source]
        source: std::io::Error,
    },
    /// The contents are not what they should be.
    #[error("{path}: {reason}")]
    Format {
        /// The file (or the name standing for the text parsed).
        path: String,
        /// What is wrong, with the line where it applies.
        reason: String,
    },
}

/// Errors raised by the library. The command line prints the whole chain on one
/// line ([`chain`]) and exits with code 2.
#[derive(Debug, Error)]
pub enum StitchError {
    /// A configuration or argument value is out of range or inconsistent.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A time step failed.
    #[error(transparent)]
    Step(#[from] StepError),
    /// A file could not be read, written or parsed.
    #[error(transparent)]
    Io(#[from] IoError),
    /// A part of a study (a convergence case, a phase of line AB) failed.
    #[error("{part}: {reason}")]
    Study {
        /// The part, e.g. `case h/2`.
        part: String,
        /// What happened.
        reason: String,
    },
}

impl StitchError {
    /// A [`ConfigError`] naming `field`.
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        StitchError::Config(ConfigError {
            field: field.into(),
            reason: reason.into(),
        })
    }

    /// An [`IoError::Access`] on `path`.
    pub fn io(path: impl AsRef<std::path::Path>, source: std::io::Error) -> Self {
        StitchError::Io(IoError::Access {
            path: path.as_ref().display().to_string(),
            source,
        })
    }

    /// An [`IoError::Format`]: `path` (a file, or the name of the text parsed) does
    /// not hold what it should.
    pub fn parse(path: impl std::fmt::Display, reason: impl Into<String>) -> Self {
        StitchError::Io(IoError::Format {
            path: path.to_string(),
            reason: reason.into(),
        })
    }

    /// The field a [`ConfigError`] names.
    pub fn field(&self) -> Option<&str> {
        match self {
            StitchError::Config(c) => Some(&c.field),
            _ => None,
        }
    }
}

/// An error and all its sources on one line, joined by `": "`.
pub fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut src = e.source();
    while let Some(c) = src {
        s.push_str(": ");
        s.push_str(&c.to_string());
        src = c.source();
    }
    s
}

/// `Ok` when `v` is a finite positive number, else an error naming `field`.
pub fn require_positive(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(StitchError::invalid(
            field,
            format!("must be a positive number, got {v}"),
        ))
    }
}

/// `Ok` when `v` is finite and not negative, else an error naming `field`.
pub fn require_non_negative(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(StitchError::invalid(
            field,
            format!("must be >= 0, got {v}"),
        ))
    }
}

/// Result alias for the library.
pub type Result<T> = std::result::Result<T, StitchError>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_time_prints_without_float_noise() {
        let at = |time: f64| {
            StepError {
                time,
                cause: StepCause::BadState("x".into()),
            }
            .to_string()
        };
        // 1023 steps of 0.1 summed: 102.29999999999848.
        let t: f64 = (0..1023).map(|_| 0.1).sum();
        assert_ne!(t, 102.3);
        assert_eq!(at(t), "step failed at t = 102.3");
        assert_eq!(at(0.0), "step failed at t = 0");
        assert_eq!(at(1.234567890123), "step failed at t = 1.23456789");
    }

    #[test]
    fn a_failed_step_prints_its_time_and_every_cause_on_one_line() {
        let e = StitchError::from(StepError {
            time: 37.5,
            cause: StepCause::Solve(SolveError::Factor {
                unknown: "u_14.z".into(),
                near: "edges 13, 14: l = 3.0e-7, 1.1e0; a/l = 6.1e4, 1.3e-5".into(),
                source: LinalgError::NonPositivePivot {
                    row: 58,
                    value: -3.1e-5,
                },
            }),
        });
        assert_eq!(
            chain(&e),
            "step failed at t = 37.5: factorisation of the step matrix failed at u_14.z (edges 13, \
             14: l = 3.0e-7, 1.1e0; a/l = 6.1e4, 1.3e-5): non-positive pivot -3.1e-5 at row 58"
        );
        // The pivot's row survives the nesting.
        let StitchError::Step(s) = &e else {
            panic!("{e:?}")
        };
        let StepCause::Solve(SolveError::Factor { source, .. }) = &s.cause else {
            panic!("{s:?}")
        };
        assert_eq!(
            *source,
            LinalgError::NonPositivePivot {
                row: 58,
                value: -3.1e-5
            }
        );
        let io = StitchError::io(
            "x.csv",
            std::io::Error::new(std::io::ErrorKind::NotFound, "gone"),
        );
        assert_eq!(chain(&io), "x.csv: gone");
        assert_eq!(StitchError::invalid("h", "bad").field(), Some("h"));
    }
}
