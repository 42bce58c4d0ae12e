//! Validation set-ups with known answers.
pub mod drawn;
