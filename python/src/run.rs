//! `stitch.run`: a scenario run through the library's runner with the GIL released.
//!
//! The runner reports its progress every 200 steps ([`stitch::drive::ProgressSink`]);
//! each report briefly re-attaches to the interpreter to run Python's signal handlers
//! (Ctrl-C), ask the cancel event and call the progress callback. Any of them can stop
//! the run through the runner's cancel flag: it stops between two steps and keeps its
//! outputs.

use crate::convert::{record_dict, scenario_toml, thread_dict, to_py_json};
use crate::errors::IntoPy;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use stitch::StitchError;
use stitch::drive::runner::{self, RunOptions, RunSummary};
use stitch::drive::{Progress, ProgressSink};
use stitch::io::ensure_dir;
use stitch::scenario::Scenario;

/// The progress report of one run, seen from Python.
struct PySink {
    /// `callback(done, total, message)`, or none.
    callback: Option<Py<PyAny>>,
    /// An object with `is_set()` (a `threading.Event`), or none.
    cancel: Option<Py<PyAny>>,
    /// The runner's cancel flag.
    stop: AtomicBool,
    len: AtomicU64,
    pos: AtomicU64,
    /// The exception that stopped the run (a `KeyboardInterrupt`, or one raised by the
    /// callback or the event).
    error: Mutex<Option<PyErr>>,
    /// Whether the cancel event stopped the run.
    cancelled: AtomicBool,
}

impl PySink {
    fn new(callback: Option<Py<PyAny>>, cancel: Option<Py<PyAny>>) -> Self {
        PySink {
            callback,
            cancel,
            stop: AtomicBool::new(false),
            len: AtomicU64::new(0),
            pos: AtomicU64::new(0),
            error: Mutex::new(None),
            cancelled: AtomicBool::new(false),
        }
    }

    /// Attach to the interpreter: signals, the cancel event, the callback.
    fn poll(&self, message: &str) {
        if self.stop.load(Ordering::Relaxed) {
            return;
        }
        let (pos, len) = (
            self.pos.load(Ordering::Relaxed),
            self.len.load(Ordering::Relaxed),
        );
        let outcome: PyResult<bool> = Python::attach(|py| {
            py.check_signals()?;
            if let Some(ev) = &self.cancel
                && ev.bind(py).call_method0("is_set")?.is_truthy()?
            {
                return Ok(true);
            }
            if let Some(cb) = &self.callback {
                cb.bind(py).call1((pos, len, message))?;
            }
            Ok(false)
        });
        match outcome {
            Ok(false) => {}
            Ok(true) => {
                self.cancelled.store(true, Ordering::Relaxed);
                self.stop.store(true, Ordering::Relaxed);
            }
            Err(e) => {
                *self.error.lock().unwrap_or_else(|p| p.into_inner()) = Some(e);
                self.stop.store(true, Ordering::Relaxed);
            }
        }
    }
}

impl ProgressSink for PySink {
    fn begin(&self, len: u64) {
        self.len.store(len, Ordering::Relaxed);
        self.poll("starting");
    }
    fn set_position(&self, pos: u64) {
        self.pos.store(pos, Ordering::Relaxed);
    }
    // The runner reports a position, then its message ("t = ..."): the report goes
    // to Python with the message.
    fn message(&self, msg: &str) {
        self.poll(msg);
    }
}

/// The scenario from a file (`path`) or a dict (`table`).
pub fn scenario_of(path: Option<PathBuf>, table: Option<&Bound<'_, PyDict>>) -> PyResult<Scenario> {
    match (path, table) {
        (Some(p), None) => Scenario::from_file(&p).py_err(),
        (None, Some(d)) => Scenario::from_toml(&scenario_toml(d)?, "scenario").py_err(),
        _ => Err(pyo3::exceptions::PyTypeError::new_err(
            "give the scenario as a path or as a dict",
        )),
    }
}

/// Run a scenario; see `stitch.run` for the returned dict.
#[pyfunction]
#[pyo3(signature = (path=None, table=None, out=None, progress=None, cancel=None, plots=true))]
pub fn run<'py>(
    py: Python<'py>,
    path: Option<PathBuf>,
    table: Option<Bound<'py, PyDict>>,
    out: Option<PathBuf>,
    progress: Option<Py<PyAny>>,
    cancel: Option<Py<PyAny>>,
    plots: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let sc = scenario_of(path, table.as_ref())?;
    let sink = PySink::new(progress, cancel);
    let res = py
        .detach(|| -> stitch::error::Result<_> {
            if let Some(dir) = &out {
                ensure_dir(dir)?;
                let cfg = dir.join("config.toml");
                let text = toml::to_string(&sc)
                    .map_err(|e| StitchError::parse(cfg.display(), e.to_string()))?;
                std::fs::write(&cfg, text).map_err(|e| StitchError::io(&cfg, e))?;
            }
            let res = runner::run_with(
                sc.build()?,
                &sc,
                RunOptions {
                    out: out.as_deref(),
                    progress: Progress::Own(&sink),
                    cancel: Some(&sink.stop),
                    ..RunOptions::default()
                },
            )?;
            if let Some(dir) = &out {
                runner::write_outputs(&sc, "run", dir, &res)?;
                if plots {
                    stitch::plot::run::run_pictures(dir, &res)?;
                }
            }
            Ok(res)
        })
        .py_err()?;
    let summary = RunSummary::new(&sc, "run", &res).py_err()?;
    let d = PyDict::new(py);
    d.set_item("summary", to_py_json(py, &summary)?)?;
    d.set_item("config", to_py_json(py, &sc)?)?;
    d.set_item("failure", res.stats.failure.clone())?;
    d.set_item("cancelled", sink.cancelled.load(Ordering::Relaxed))?;
    let error = sink.error.lock().unwrap_or_else(|p| p.into_inner()).take();
    d.set_item("error", error.map(|e| e.into_value(py)))?;
    d.set_item("thread", thread_dict(py, &res.sim)?)?;
    d.set_item("record", record_dict(py, res.record)?)?;
    Ok(d)
}

/// The scenario (with every default filled in) as TOML text, from a file, a dict or
/// neither (the defaults).
#[pyfunction]
#[pyo3(signature = (path=None, table=None))]
pub fn scenario_text(path: Option<PathBuf>, table: Option<Bound<'_, PyDict>>) -> PyResult<String> {
    let sc = match (&path, &table) {
        (None, None) => Scenario::default(),
        _ => scenario_of(path, table.as_ref())?,
    };
    toml::to_string(&sc).map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))
}

/// The scenario (with every default filled in) as a dict, from a file, a dict or
/// neither (the defaults).
#[pyfunction]
#[pyo3(signature = (path=None, table=None))]
pub fn scenario_dict<'py>(
    py: Python<'py>,
    path: Option<PathBuf>,
    table: Option<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let sc = match (&path, &table) {
        (None, None) => Scenario::default(),
        _ => scenario_of(path, table.as_ref())?,
    };
    to_py_json(py, &sc)
}
