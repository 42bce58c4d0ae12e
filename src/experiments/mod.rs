//! Validation set-ups with known answers.
pub mod drawn;
pub mod falling;
pub mod steady;
