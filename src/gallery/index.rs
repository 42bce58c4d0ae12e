//! `index.html` of a gallery: a table of the cases (label expected and found, the
//! point, the start, timings) and one card per case with its animation and links to
//! its pictures, spectra, 3D page and records. Plain HTML with relative links, so the
//! directory can be moved or served as it is.

use super::GallerySummary;
use super::case::{CaseResult, title};
use crate::analysis::Label;
use crate::error::{Result, StitchError};
use std::fmt::Write;
use std::path::Path;

/// The files of a case the page links to, with their descriptions.
pub const CASE_LINKS: [(&str, &str); 10] = [
    ("viewer.html", "3D viewer"),
    ("animation.gif", "animation"),
    ("animation.png", "last frame"),
    ("trace.png", "trace"),
    ("spectra.png", "spectra"),
    ("nozzle.png", "contact point"),
    ("thread.png", "thread"),
    ("analysis.json", "analysis.json"),
    ("spectra.csv", "spectra.csv"),
    ("case.json", "case.json"),
];

/// Escape `s` for HTML text and attribute values.
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            _ => o.push(c),
        }
    }
    o
}

fn start_text(c: &CaseResult) -> String {
    let k = &c.case;
    match &k.start {
        Some(s) => format!(
            "vertical start at (Ĥ, V̂) = ({}, {}), {} time units there, ramped to the point in {}",
            s.height, s.belt_speed, k.settle, s.approach
        ),
        None => format!("vertical start at the point, {} time units", k.settle),
    }
}

fn verdict(c: &CaseResult) -> String {
    let pct = 100.0 * c.label_fraction;
    match (&c.failure, c.matches) {
        (Some(f), _) => format!("<span class=\"bad\">failed: {}</span>", escape(f)),
        (None, true) => format!(
            "<span class=\"ok\">✓ {}</span> ({pct:.0}% of windows)",
            c.label.name()
        ),
        (None, false) => format!(
            "<span class=\"bad\">✗ {}</span> ({pct:.0}% of windows; expected {})",
            c.label.name(),
            c.case.label.name()
        ),
    }
}

/// The page's HTML for `s`.
pub fn render(s: &GallerySummary) -> String {
    let mut h = String::new();
    let f = s.config.base.fluid.dimensionless().ok().map(|d| d.groups());
    let groups = f.map_or_else(String::new, |g| {
        let r = |x: f64| (x * 1e4).round() / 1e4;
        format!("Π₁ = {}, Π₂ = {}, Π₃ = {}", r(g.pi1), r(g.pi2), r(g.pi3))
    });
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>stitch gallery: {name}</title>\n<style>\n\
         body {{ font-family: sans-serif; margin: 1.5em; color: #222; max-width: 1400px; }}\n\
         table {{ border-collapse: collapse; margin: 1em 0; }}\n\
         td, th {{ border: 1px solid #ccc; padding: 0.3em 0.6em; text-align: left; }}\n\
         .ok {{ color: #16791f; font-weight: bold; }} .bad {{ color: #b3261e; font-weight: bold; }}\n\
         .case {{ border: 1px solid #ddd; border-radius: 6px; padding: 0.8em; margin: 1em 0; }}\n\
         .case img {{ max-width: 100%; }} .links a {{ margin-right: 0.9em; }}\n\
         .note {{ color: #555; font-size: 0.9em; }}\n</style>\n</head>\n<body>\n\
         <h1>stitch gallery: {name}</h1>\n\
         <p>One short run per pattern, each classified from the spectra of its contact \
         point (the hold's windows). stitch {ver}; {groups}; {nc} cases; this invocation \
         {wall:.1} s on {jobs} threads{load}.</p>\n",
        name = escape(&s.config.name),
        ver = escape(&s.stitch_version),
        nc = s.cases.len(),
        wall = s.wall_seconds,
        jobs = s.jobs,
        load = s
            .load_average
            .map_or_else(String::new, |l| format!(", load average {l:.1} at the end")),
    );
    h.push_str(
        "<table>\n<tr><th>case</th><th>label found</th><th>Ĥ</th><th>V̂</th>\
         <th>start</th><th>Ω̂<sub>c</sub></th><th>steps</th><th>run (s)</th>\
         <th>pictures (s)</th><th>CPU (s)</th></tr>\n",
    );
    for c in &s.cases {
        let _ = writeln!(
            h,
            "<tr><td><a href=\"#{dir}\">{t}</a></td><td>{v}</td><td>{hh}</td><td>{vv}</td>\
             <td>{st}</td><td>{oc}</td><td>{steps}</td><td>{w:.1}</td><td>{p:.1}</td><td>{cpu}</td></tr>",
            dir = escape(&c.dir),
            t = escape(&title(&c.case)),
            v = verdict(c),
            hh = c.case.height,
            vv = c.case.belt_speed,
            st = if c.case.start.is_some() {
                "ramp"
            } else {
                "vertical"
            },
            oc = c.omega_c.map_or_else(|| "—".into(), |w| format!("{w:.3}")),
            steps = c.steps,
            w = c.wall_seconds,
            p = c.picture_seconds,
            cpu = c
                .cpu_seconds
                .map_or_else(|| "—".into(), |s| format!("{s:.1}")),
        );
    }
    h.push_str("</table>\n");
    if !s.missing.is_empty() {
        let _ = writeln!(
            h,
            "<p class=\"bad\">Not finished: cases {:?} (run the command again to continue).</p>",
            s.missing
        );
    }
    let absent: Vec<&str> = Label::ALL
        .iter()
        .filter(|l| !s.cases.iter().any(|c| c.case.label == **l))
        .map(|l| l.name())
        .collect();
    if !absent.is_empty() {
        let _ = writeln!(
            h,
            "<p class=\"note\">Labels of the classifier without a case here: {}.</p>",
            escape(&absent.join(", "))
        );
    }
    for c in &s.cases {
        let d = escape(&c.dir);
        let _ = write!(
            h,
            "<div class=\"case\" id=\"{d}\">\n<h2>{t}</h2>\n<p>{v}. (Ĥ, V̂) = ({hh}, {vv}); \
             {st}; then {hold} time units held (classified) and {film} filmed.</p>\n\
             <p class=\"note\">{src}</p>\n\
             <a href=\"{d}/viewer.html\"><img src=\"{d}/animation.gif\" alt=\"{t}: animation\"></a>\n\
             <p class=\"links\">",
            t = escape(&title(&c.case)),
            v = verdict(c),
            hh = c.case.height,
            vv = c.case.belt_speed,
            st = escape(&start_text(c)),
            hold = c.case.hold,
            film = c.case.film,
            src = escape(&c.case.source),
        );
        for (file, what) in CASE_LINKS {
            let _ = write!(h, "<a href=\"{d}/{file}\">{what}</a>");
        }
        let _ = write!(
            h,
            "</p>\n<p><img src=\"{d}/trace.png\" alt=\"{t}: trace\" width=\"700\"> \
             <img src=\"{d}/spectra.png\" alt=\"{t}: spectra\" width=\"560\"></p>\n</div>\n",
            t = escape(&title(&c.case)),
        );
    }
    h.push_str("</body>\n</html>\n");
    h
}

/// Write the page for `s` to `path`.
pub fn write_index(path: &Path, s: &GallerySummary) -> Result<()> {
    std::fs::write(path, render(s)).map_err(|e| StitchError::io(path, e))
}
