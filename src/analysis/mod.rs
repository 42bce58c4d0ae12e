//! Pattern analysis on contact-point records (see issue 4).
