//! Plotting helpers on top of `plotters` (PNG via the bitmap backend).
//!
//! Text is rendered with the DejaVu Sans font shipped in `assets/` (registered once
//! with `ab_glyph`), so plots need no system font libraries.

pub mod analysis;
pub mod animation;
mod camera;
pub mod diagram;
pub mod figure;

use std::sync::Once;

static FONT: Once = Once::new();

/// The embedded DejaVu Sans font.
pub(crate) static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Register the embedded font under the family name `"sans-serif"`. Call before any
/// plot that draws text; cheap after the first call.
pub fn ensure_font() {
    FONT.call_once(|| {
        // Registration fails only for a malformed font file, which is a build defect.
        let _ = plotters::style::register_font(
            "sans-serif",
            plotters::style::FontStyle::Normal,
            FONT_BYTES,
        );
    });
}

/// Convert a plotters drawing error into the library error type.
pub fn plot_err<E: std::fmt::Display>(path: &std::path::Path, e: E) -> crate::StitchError {
    crate::StitchError::parse(path.display().to_string(), format!("plotting failed: {e}"))
}
pub mod lines;
pub mod portrait;
pub mod run;
pub mod scale;
pub mod steady;
pub mod text;
pub mod thread;
pub mod tube;
