//! `stitch view`: one self-contained HTML page showing a run in 3D.
//!
//! [`write_viewer`] gathers the thread snapshots, the contact record and the
//! parameters of a run or a sweep job ([`source`]), packs them into the page
//! ([`page`]) and writes `DIR/viewer.html`. The page holds everything it needs —
//! the data (base64), the script (the project's `viewer/src` bundled with three.js,
//! its licence included) and the styles — so it opens offline in any browser with
//! WebGL: the thread as a tube of its true radius (an exaggeration factor is
//! offered, and labelled when used) coloured by a field, the nozzle, the belt with
//! the trace laid so far, the contact point, a time slider, and the contact point's
//! path in the nozzle frame.
//!
//! ```no_run
//! use stitch::view::{ViewOptions, write_viewer};
//! let report = write_viewer(std::path::Path::new("out/run"), None, &ViewOptions::default())?;
//! println!("{} ({} frames)", report.path.display(), report.frames);
//! # Ok::<(), stitch::StitchError>(())
//! ```

pub mod page;
pub mod source;
pub mod vtp;

pub use source::{FIELDS, Frame, SourceKind, ViewData, ViewOptions, gather};

use crate::error::{Result, StitchError};
use std::path::{Path, PathBuf};

/// What [`write_viewer`] wrote.
#[derive(Clone, Debug)]
pub struct ViewReport {
    pub path: PathBuf,
    pub kind: SourceKind,
    /// Frames embedded, and found.
    pub frames: usize,
    pub frames_found: usize,
    /// Contact samples embedded.
    pub samples: usize,
    /// Size of the page in bytes.
    pub bytes: usize,
    /// Remarks (missing record, checkpoints shown instead of a series, thinning).
    pub notes: Vec<String>,
}

/// Write the page for the run or sweep job in `dir` to `out` (default
/// `dir/viewer.html`).
pub fn write_viewer(dir: &Path, out: Option<&Path>, opts: &ViewOptions) -> Result<ViewReport> {
    let data = gather(dir, opts)?;
    let html = page::render(&data, &opts.field);
    let path = out.map_or_else(|| dir.join("viewer.html"), Path::to_path_buf);
    std::fs::write(&path, &html).map_err(|e| StitchError::io(&path, e))?;
    Ok(ViewReport {
        path,
        kind: data.kind,
        frames: data.frames.len(),
        frames_found: data.frames_found,
        samples: data.record.len(),
        bytes: html.len(),
        notes: data.notes,
    })
}
