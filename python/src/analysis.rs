//! `stitch.analyze`, `stitch.kinematic` and the readers behind `stitch.load`.

use crate::convert::{record_dict, thread_dict, to_py_json};
use crate::errors::IntoPy;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;
use stitch::analysis::kinematic::{PRESETS, Synthesis};
use stitch::analysis::report::{AnalysisParams, analyze as analyze_record, omega_c_source};
use stitch::analysis::{ContactRecord, Rules, coil};
use stitch::sweep::patterns::read_rows;

/// Copy a float64 array.
fn column(a: &PyReadonlyArray1<'_, f64>) -> Vec<f64> {
    a.as_array().to_vec()
}

/// Spectra of every window as an `(windows, bins)` array.
fn rows<'py>(py: Python<'py>, rows: Vec<&Vec<f64>>) -> PyResult<Bound<'py, PyAny>> {
    let bins = rows.first().map_or(0, |r| r.len());
    let flat: Vec<f64> = rows.iter().flat_map(|r| r.iter().copied()).collect();
    let a = Array2::from_shape_vec((rows.len(), bins), flat)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any())
}

/// The sliding-window analysis of a record; see `stitch.analyze`.
#[pyfunction]
#[pyo3(signature = (
    t, x, y, h, v, omega_c=None, coiling=None, window=None, hop=None, peak_threshold=None,
    max_peaks=None, noise_floor_factor=None, rest_amplitude=None, planar_rest_amplitude=None,
    source="python"
))]
pub fn analyze<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    x: PyReadonlyArray1<'py, f64>,
    y: PyReadonlyArray1<'py, f64>,
    h: PyReadonlyArray1<'py, f64>,
    v: PyReadonlyArray1<'py, f64>,
    omega_c: Option<f64>,
    coiling: Option<PathBuf>,
    window: Option<usize>,
    hop: Option<usize>,
    peak_threshold: Option<f64>,
    max_peaks: Option<usize>,
    noise_floor_factor: Option<f64>,
    rest_amplitude: Option<f64>,
    planar_rest_amplitude: Option<f64>,
    source: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let d = AnalysisParams::default();
    let rules = Rules {
        rest_amplitude: rest_amplitude.unwrap_or(d.rules.rest_amplitude),
        planar_rest_amplitude: planar_rest_amplitude.unwrap_or(d.rules.planar_rest_amplitude),
        ..d.rules
    };
    let params = AnalysisParams {
        window: window.unwrap_or(d.window),
        hop: hop.unwrap_or(d.hop),
        peak_threshold: peak_threshold.unwrap_or(d.peak_threshold),
        max_peaks: max_peaks.unwrap_or(d.max_peaks),
        noise_floor_factor: noise_floor_factor.unwrap_or(d.noise_floor_factor),
        rules,
        ..d
    };
    let rec = ContactRecord {
        t: column(&t),
        x: column(&x),
        y: column(&y),
        h: column(&h),
        v: column(&v),
    };
    let (analysis, spectra) = py
        .detach(|| {
            params.validate()?;
            let (oc, info) = omega_c_source(omega_c, coiling.as_deref())?;
            analyze_record(&rec, &params, &oc, info, source)
        })
        .py_err()?;
    let out = PyDict::new(py);
    out.set_item("analysis", to_py_json(py, &analysis)?)?;
    out.set_item("d_omega", spectra.d_omega)?;
    out.set_item(
        "amp_x",
        rows(py, spectra.windows.iter().map(|w| &w.0).collect())?,
    )?;
    out.set_item(
        "amp_y",
        rows(py, spectra.windows.iter().map(|w| &w.1).collect())?,
    )?;
    Ok(out)
}

/// A synthetic record of a kinematic preset; see `stitch.kinematic`.
#[pyfunction]
#[pyo3(signature = (pattern, omega_c=1.0, belt_speed=None, duration=None, dt=None, height=1.0, noise=0.0, seed=1))]
pub fn kinematic<'py>(
    py: Python<'py>,
    pattern: String,
    omega_c: f64,
    belt_speed: Option<f64>,
    duration: Option<f64>,
    dt: Option<f64>,
    height: f64,
    noise: f64,
    seed: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let (rec, p, v, dt) = Synthesis {
        pattern,
        omega_c,
        belt_speed,
        dt,
        duration,
        height,
        noise,
        seed,
    }
    .record()
    .py_err()?;
    let out = PyDict::new(py);
    out.set_item("pattern", p.name)?;
    out.set_item("belt_speed", v)?;
    out.set_item("dt", dt)?;
    out.set_item("record", record_dict(py, rec)?)?;
    Ok(out)
}

/// The names of the kinematic presets.
#[pyfunction]
pub fn presets() -> Vec<&'static str> {
    PRESETS.iter().map(|p| p.name).collect()
}

/// The steady coil of a record (`analysis::coil::measure`), or `None` when the contact
/// point does not circle.
#[pyfunction]
pub fn measure_coil<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    x: PyReadonlyArray1<'py, f64>,
    y: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let (t, x, y) = (t.as_slice()?, x.as_slice()?, y.as_slice()?);
    if t.len() != x.len() || t.len() != y.len() {
        return Err(PyValueError::new_err(
            "t, x and y must have the same length",
        ));
    }
    to_py_json(py, &coil::measure(t, x, y))
}

/// `contact.csv` (columns `t,x,y,h,v`) as arrays.
#[pyfunction]
pub fn read_record(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyDict>> {
    let rec = ContactRecord::read_csv(&path).py_err()?;
    record_dict(py, rec)
}

/// The thread of a checkpoint file.
#[pyfunction]
pub fn read_checkpoint(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyDict>> {
    let sim = py
        .detach(|| stitch::sim::checkpoint::load(&path))
        .py_err()?;
    thread_dict(py, &sim)
}

/// A `patterns.csv` table as columns (missing values NaN, labels as strings).
#[pyfunction]
pub fn read_patterns(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyDict>> {
    let rows = read_rows(&path).py_err()?;
    let nan = |v: Option<f64>| v.unwrap_or(f64::NAN);
    let col = |f: &dyn Fn(&stitch::sweep::PatternRow) -> f64| -> Vec<f64> {
        rows.iter().map(f).collect()
    };
    let d = PyDict::new(py);
    d.set_item("h", col(&|r| r.h).into_pyarray(py))?;
    d.set_item("v", col(&|r| r.v).into_pyarray(py))?;
    let labels: Vec<&str> = rows.iter().map(|r| r.label.name()).collect();
    d.set_item("label", PyList::new(py, labels)?)?;
    d.set_item("omega_x1", col(&|r| nan(r.omega_x1)).into_pyarray(py))?;
    d.set_item("omega_y1", col(&|r| nan(r.omega_y1)).into_pyarray(py))?;
    d.set_item("omega_c", col(&|r| nan(r.omega_c)).into_pyarray(py))?;
    let jobs: Vec<i64> = rows.iter().map(|r| r.job as i64).collect();
    d.set_item("job", jobs.into_pyarray(py))?;
    d.set_item("t_start", col(&|r| r.t_start).into_pyarray(py))?;
    d.set_item("score", col(&|r| nan(r.score)).into_pyarray(py))?;
    let kinds: Vec<&str> = rows
        .iter()
        .map(|r| r.kind.map_or("", stitch::analysis::Kind::name))
        .collect();
    d.set_item("kind", PyList::new(py, kinds)?)?;
    Ok(d)
}

/// `DIR/summary.json` of a sweep, a shard or a merge, checked by the library.
#[pyfunction]
pub fn read_sweep_summary(py: Python<'_>, dir: PathBuf) -> PyResult<Bound<'_, PyAny>> {
    let s = stitch::sweep::read_summary(&dir).py_err()?;
    to_py_json(py, &s)
}
