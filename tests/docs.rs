//! The repository's comments and documents cite `docs/model.md` by section name or
//! the seed paper, never a section number of a model file, an issue number or a
//! session of the work log (CONTRIBUTING.md, Style). This test reads every source,
//! script and document of the repository and fails on the first forbidden citation,
//! naming the file and line.

use std::path::{Path, PathBuf};

/// Directories scanned (recursively), relative to the crate root.
const DIRS: &[&str] = &[
    "src",
    "tests",
    "examples",
    "benches",
    "python",
    "scripts",
    "docs",
    "sweeps",
    "scenarios",
    "viewer/src",
    "viewer/test",
    ".ci",
];

/// Files scanned at the crate root.
const ROOT_FILES: &[&str] = &[
    "README.md",
    "ARCHITECTURE.md",
    "BENCHMARKS.md",
    "CHANGELOG.md",
    "CONTRIBUTING.md",
    "Cargo.toml",
    "pyproject.toml",
];

/// Extensions of the text files read.
const EXTS: &[&str] = &["rs", "md", "py", "pyi", "sh", "toml", "js", "mjs", "html"];

fn collect(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') && name != ".ci" || name == "node_modules" || name == "target" {
            continue;
        }
        if p.is_dir() {
            collect(&p, out);
        } else if name == "run"
            || p.extension()
                .is_some_and(|x| EXTS.contains(&x.to_string_lossy().as_ref()))
        {
            out.push(p);
        }
    }
}

/// The forbidden citation in `line`, if any: `model.md` followed by a section sign,
/// or the word "issue" or "session" followed by a number (with spaces, a hyphen
/// or a `#` between them), case-insensitive.
fn forbidden(line: &str) -> Option<&'static str> {
    let lower = line.to_lowercase();
    let section_sign = '\u{a7}';
    if let Some(i) = lower.find("model.md") {
        let rest = lower[i + "model.md".len()..].trim_start_matches([' ', ',']);
        if rest.starts_with(section_sign) {
            return Some("a section number of model.md (cite the section by name)");
        }
    }
    for (word, what) in [("issue", "an issue number"), ("session", "a session")] {
        let mut from = 0;
        while let Some(k) = lower[from..].find(word) {
            let start = from + k;
            from = start + word.len();
            // A whole word only ("tissue 3" is not a citation).
            if lower[..start]
                .chars()
                .next_back()
                .is_some_and(|c| c.is_alphanumeric())
            {
                continue;
            }
            let rest = lower[from..].trim_start_matches([' ', '-', '_']);
            let rest = rest.strip_prefix('#').unwrap_or(rest);
            if rest.chars().next().is_some_and(|c| c.is_ascii_digit()) {
                return Some(what);
            }
        }
    }
    None
}

#[test]
fn the_detector_finds_each_forbidden_form_and_passes_citations_by_name() {
    let s = '\u{a7}';
    for bad in [
        format!("//! The nozzle (model.md {s}7)."),
        format!("see docs/model.md {s}7 Nozzle"),
        format!("[model.md {s}12](model.md#12-drawn-thread)"),
        format!("(model.md{s}3)"),
        format!("(docs/model.md, {s}9 Adaptive refinement)"),
        // Built from pieces, so that this file does not hold them itself.
        format!("//! Height ramps ({} 3): settle", "Issue"),
        format!("fixed in {} #12", "issue"),
        format!("the {}-1 curve", "session"),
        format!("({} 4)", "SESSION"),
    ] {
        assert!(forbidden(&bad).is_some(), "not detected: {bad}");
    }
    for good in [
        "//! The nozzle (docs/model.md, Nozzle; seed Section II.E).",
        "[model.md, Drawn thread](model.md#12-drawn-thread)",
        "no issues found in 3 source files",
        "a tissue 3 mm thick",
        "scope=\"session\"",
        "the issue is that",
    ] {
        assert!(forbidden(good).is_none(), "false positive: {good}");
    }
}

#[test]
fn no_comment_or_document_cites_a_model_section_number_an_issue_or_a_session() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<PathBuf> = ROOT_FILES.iter().map(|f| root.join(f)).collect();
    for d in DIRS {
        collect(&root.join(d), &mut files);
    }
    let mut scanned = 0;
    let mut found = Vec::new();
    for f in &files {
        let Ok(text) = std::fs::read_to_string(f) else {
            continue;
        };
        scanned += 1;
        for (n, line) in text.lines().enumerate() {
            if let Some(what) = forbidden(line) {
                let rel = f.strip_prefix(root).unwrap_or(f);
                found.push(format!(
                    "{}:{}: {what}: {}",
                    rel.display(),
                    n + 1,
                    line.trim()
                ));
            }
        }
    }
    // The scan must have read the sources and the documents (a wrong root would
    // otherwise pass vacuously).
    assert!(
        scanned > 50 && files.iter().any(|f| f.ends_with("docs/model.md")),
        "only {scanned} files scanned"
    );
    assert!(
        found.is_empty(),
        "forbidden citations:\n{}",
        found.join("\n")
    );
}
