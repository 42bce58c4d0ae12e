//! The runner and judge of the bad-input tests (`bad_checkpoints.rs`,
//! `bad_csv.rs`): each mutation of a real input is given to the command line, and
//! the outcome must be either exit 0 (for the mutations listed as still valid,
//! exactly) or exit 2 with one line on standard error naming the file (no panic,
//! no backtrace).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A scratch directory, removed at the end of the test.
pub struct Scratch(pub PathBuf);

impl Scratch {
    pub fn new(name: &str) -> Self {
        let d = std::env::temp_dir().join(format!("stitch-bad-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        Scratch(d)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Exit code and standard error of `stitch args...` run in `dir`.
pub fn stitch(dir: &Path, args: &[&str]) -> (Option<i32>, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_stitch"))
        .args(args)
        .current_dir(dir)
        .env("RUST_BACKTRACE", "1")
        .output()
        .unwrap();
    (o.status.code(), String::from_utf8_lossy(&o.stderr).into())
}

/// What one command made of one mutation.
#[derive(Debug)]
pub struct Outcome {
    pub name: String,
    pub code: Option<i32>,
    pub stderr: String,
}

/// Run `job(k)` for `k in 0..n` on two threads (the tests run on two cores).
pub fn parallel<F: Fn(usize) -> Outcome + Sync>(n: usize, job: F) -> Vec<Outcome> {
    let next = AtomicUsize::new(0);
    let out = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    if k >= n {
                        break;
                    }
                    let o = job(k);
                    out.lock().unwrap().push((k, o));
                }
            });
        }
    });
    let mut v = out.into_inner().unwrap();
    v.sort_by_key(|(k, _)| *k);
    v.into_iter().map(|(_, o)| o).collect()
}

/// Check every outcome: exit 0 for the names in `accepted`, exit 2 with a single
/// line naming `must_name(outcome)` for the others. Returns (accepted, refused).
pub fn judge(
    what: &str,
    outcomes: &[Outcome],
    accepted: &[&str],
    must_name: impl Fn(&Outcome) -> String,
) -> (usize, usize) {
    let mut bad = Vec::new();
    let mut ran = BTreeSet::new();
    for o in outcomes {
        let lines: Vec<&str> = o.stderr.lines().filter(|l| !l.trim().is_empty()).collect();
        match o.code {
            Some(0) => {
                ran.insert(o.name.as_str());
            }
            Some(2)
                if lines.len() == 1
                    && !o.stderr.contains("panicked")
                    && !o.stderr.contains("backtrace")
                    && lines[0].contains(&must_name(o)) => {}
            _ => bad.push(format!(
                "{}: exit {:?}, stderr {:?}",
                o.name, o.code, o.stderr
            )),
        }
    }
    let want: BTreeSet<&str> = accepted.iter().copied().collect();
    let missing: Vec<_> = want.difference(&ran).collect();
    let extra: Vec<_> = ran.difference(&want).collect();
    assert!(
        bad.is_empty() && missing.is_empty() && extra.is_empty(),
        "{what}: {} bad outcomes:\n{}\naccepted but expected refused: {extra:?}\n\
         refused but expected accepted: {missing:?}",
        bad.len(),
        bad.join("\n")
    );
    let refused = outcomes.len() - ran.len();
    println!(
        "{what}: {} mutations, {} run to exit 0, {refused} refused with exit 2",
        outcomes.len(),
        ran.len()
    );
    (ran.len(), refused)
}

/// A sweep of one short ramp (a fraction of a second).
pub const MICRO_SWEEP: &str = "name = \"micro\"\nsettle = 2.0\n\
    [base.output]\nsnapshot_every = 0.0\ncheckpoint_every = 0.0\n\
    [analysis]\nwindow = 32\nhop = 4\n\
    [[ramps]]\nvary = \"h\"\nat = [0.0]\nfrom = 0.5\nto = 0.51\nrate = 2e-3\n";

/// Copy the directory tree `from` to `to`.
pub fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let dest = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &dest);
        } else {
            std::fs::copy(e.path(), dest).unwrap();
        }
    }
}
