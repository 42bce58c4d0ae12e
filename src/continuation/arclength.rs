//! Pseudo-arclength continuation (in progress).
