//! Validation set-ups with known answers.
