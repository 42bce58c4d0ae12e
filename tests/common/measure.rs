//! Tolerances that sit on what the code achieves: each check prints the measured
//! value next to its bound (`cargo test --release -- --nocapture` shows them), so a
//! reader can see the margin, and a change that loses accuracy fails.

/// Assert `achieved <= bound` (and finite), printing both once.
#[track_caller]
pub fn within(what: &str, achieved: f64, bound: f64) {
    eprintln!("measured {what}: {achieved:.3e} (bound {bound:.1e})");
    assert!(
        achieved.is_finite() && achieved <= bound,
        "{what}: {achieved:e} exceeds {bound:e}"
    );
}

/// Assert `lo <= achieved <= hi`, printing the value and the bracket once.
#[track_caller]
pub fn between(what: &str, achieved: f64, lo: f64, hi: f64) {
    eprintln!("measured {what}: {achieved:.4e} (bracket [{lo:.4e}, {hi:.4e}])");
    assert!(
        achieved >= lo && achieved <= hi,
        "{what}: {achieved:e} outside [{lo:e}, {hi:e}]"
    );
}

/// Largest value of an iterator of non-negative numbers (0 when empty).
pub fn max_of(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0, f64::max)
}
