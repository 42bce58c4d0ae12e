//! Plotting helpers on top of `plotters` (PNG via the bitmap backend).
//!
//! Text is rendered with the DejaVu Sans font shipped in `assets/` (registered once
//! with `ab_glyph`), so plots need no system font libraries.

pub mod analysis;
pub mod diagram;

use std::sync::Once;

static FONT: Once = Once::new();

/// Register the embedded font under the family name `"sans-serif"`. Call before any
/// plot that draws text; cheap after the first call.
pub fn ensure_font() {
    FONT.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../../assets/DejaVuSans.ttf");
        // Registration fails only for a malformed font file, which is a build defect.
        let _ =
            plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, bytes);
    });
}

/// Convert a plotters drawing error into the library error type.
pub fn plot_err<E: std::fmt::Display>(path: &std::path::Path, e: E) -> crate::StitchError {
    crate::StitchError::Parse {
        path: path.display().to_string(),
        reason: format!("plotting failed: {e}"),
    }
}
pub mod lines;
pub mod scale;
pub mod steady;
pub mod thread;
