//! Conversions between Python objects and the library's types: a scenario given as a
//! dict becomes the TOML table of a scenario file; records and threads become dicts of
//! NumPy arrays.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyMapping, PyString, PyTuple};
use stitch::analysis::ContactRecord;
use stitch::io::vtk::snapshot_fields;
use stitch::math::Vec3;
use stitch::sim::Simulation;

/// The TOML value of `obj` at `key` (a dotted path, for messages); `None` for Python's
/// `None`, which leaves the field at its default (TOML has no null).
fn toml_value(obj: &Bound<'_, PyAny>, key: &str) -> PyResult<Option<toml::Value>> {
    use toml::Value;
    if obj.is_none() {
        return Ok(None);
    }
    // bool before int: a Python bool is an int.
    if obj.is_instance_of::<PyBool>() {
        return Ok(Some(Value::Boolean(obj.extract()?)));
    }
    if obj.is_instance_of::<PyInt>() {
        let v: i64 = obj.extract().map_err(|_| {
            PyValueError::new_err(format!("scenario: `{key}`: integer out of range"))
        })?;
        return Ok(Some(Value::Integer(v)));
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(Some(Value::Float(obj.extract()?)));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(Some(Value::String(obj.extract()?)));
    }
    if let Ok(m) = obj.cast::<PyMapping>() {
        return Ok(Some(Value::Table(toml_table(m, key)?)));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut arr = Vec::new();
        for (i, item) in obj.try_iter()?.enumerate() {
            if let Some(v) = toml_value(&item?, &format!("{key}[{i}]"))? {
                arr.push(v);
            }
        }
        return Ok(Some(Value::Array(arr)));
    }
    // Paths, then NumPy scalars (which are neither int nor, for float32, float).
    if obj.hasattr("__fspath__")? {
        let p = obj.py().import("os")?.call_method1("fspath", (obj,))?;
        return Ok(Some(Value::String(p.extract()?)));
    }
    if obj.hasattr("__index__")? {
        let v: i64 = obj.call_method0("__index__")?.extract()?;
        return Ok(Some(Value::Integer(v)));
    }
    if obj.hasattr("__float__")? {
        let v: f64 = obj.call_method0("__float__")?.extract()?;
        return Ok(Some(Value::Float(v)));
    }
    Err(PyTypeError::new_err(format!(
        "scenario: `{key}`: a {} is not a number, string, boolean, list or table",
        obj.get_type().name()?
    )))
}

/// The TOML table of a mapping with string keys.
fn toml_table(m: &Bound<'_, PyMapping>, prefix: &str) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for item in m.items()?.try_iter()? {
        let (k, v): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item?.extract()?;
        let k: String = k.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "scenario: the keys of `{}` must be strings",
                if prefix.is_empty() {
                    "the scenario"
                } else {
                    prefix
                }
            ))
        })?;
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        if let Some(v) = toml_value(&v, &key)? {
            t.insert(k, v);
        }
    }
    Ok(t)
}

/// The text of the scenario file with the structure of `d` (tables `fluid`, `setup`,
/// `numerics`, `output`, `ramp`).
pub fn scenario_toml(d: &Bound<'_, PyDict>) -> PyResult<String> {
    let table = toml_table(d.cast::<PyMapping>()?, "")?;
    toml::to_string(&table)
        .map_err(|e| PyValueError::new_err(format!("scenario: {}", e.to_string().trim())))
}

/// `{t, x, y, h, v}` as float64 arrays.
pub fn record_dict<'py>(py: Python<'py>, rec: ContactRecord) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", rec.t.into_pyarray(py))?;
    d.set_item("x", rec.x.into_pyarray(py))?;
    d.set_item("y", rec.y.into_pyarray(py))?;
    d.set_item("h", rec.h.into_pyarray(py))?;
    d.set_item("v", rec.v.into_pyarray(py))?;
    Ok(d)
}

/// An `(n, 3)` array of vectors.
fn vectors<'py>(py: Python<'py>, v: &[Vec3]) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = v.iter().flat_map(|p| [p.x(), p.y(), p.z()]).collect();
    let a = Array2::from_shape_vec((v.len(), 3), flat)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any())
}

/// The thread of `sim`: vertex positions, velocities and radii (as in the VTK
/// snapshots: the mean of the adjacent edges' radii), edge volumes and spins, landed
/// flags, Lagrangian coordinates and the dissipation densities, with the time,
/// height and belt speed.
pub fn thread_dict<'py>(py: Python<'py>, sim: &Simulation) -> PyResult<Bound<'py, PyDict>> {
    let th = &sim.thread;
    let f = snapshot_fields(
        th,
        sim.model.mu,
        sim.model.twist_factor,
        sim.model.spin_penalty,
    );
    let d = PyDict::new(py);
    d.set_item("time", sim.time)?;
    d.set_item("height", sim.height())?;
    d.set_item("belt_speed", sim.belt.speed)?;
    d.set_item("positions", vectors(py, &th.pos)?)?;
    d.set_item("velocities", vectors(py, &th.vel)?)?;
    d.set_item("radii", f.radius.into_pyarray(py))?;
    d.set_item("volumes", PyArray1::from_slice(py, &th.vol))?;
    d.set_item("spins", PyArray1::from_slice(py, &th.spin))?;
    d.set_item("lagrangian", PyArray1::from_slice(py, &th.lag))?;
    d.set_item("landed", PyArray1::from_slice(py, &th.landed))?;
    d.set_item(
        "dissipation_stretch",
        f.dissipation_stretch.into_pyarray(py),
    )?;
    d.set_item("dissipation_bend", f.dissipation_bend.into_pyarray(py))?;
    d.set_item("dissipation_twist", f.dissipation_twist.into_pyarray(py))?;
    Ok(d)
}

/// A JSON text as Python objects (`json.loads`).
pub fn json_obj<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// `value` serialised as JSON and read back by Python.
pub fn to_py_json<'py, T: serde::Serialize>(
    py: Python<'py>,
    value: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(|e| PyValueError::new_err(e.to_string()))?;
    json_obj(py, &text)
}
