//! The native half of the Python package `glider_toolkit`: one function per command of the
//! `glider` tool, taking the vehicle as a `VehicleData` (the validated vehicle
//! file, parsed once when the Python `Vehicle` is made), the schedule as a `ScheduleData` (its
//! validated stages), data as float64 numpy arrays, and returning the command's JSON report as Python objects: dicts, with
//! numpy arrays for the lists of numbers. The Python half (`python/glider_toolkit`) turns
//! arguments into these calls.
//!
//! Every computation here is a library call; the long ones run with the interpreter detached
//! (other Python threads, e.g. Dask's, go on meanwhile). Errors are the libraries' own
//! messages on one line, as the CLI prints them: `OSError` when a file cannot be read,
//! `NotIdentifiableError` (a `ValueError` carrying the names of the coefficients that cannot
//! be separately identified as `coefficients`) for a rank-deficient fit or a singular
//! information matrix, `FileFormatError` (a `ValueError` with `path`, `line`, `offset`) for a
//! file or columns whose content is not the documented format, `ValueError` for everything
//! else.
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyByteArray, PyDict, PyList, PyString};
use serde_json::Value;
use std::error::Error;
use std::path::Path;

mod dbd;
mod design;
mod errors;
mod flight;
mod hull;
mod identify;
mod run;
mod slocum;
mod source;
mod vehicle;

pub(crate) use errors::{Done, Failure, bad, one_line, value, within};

/// Reads the file at `path` through the library reader `read` (which validates it and bounds
/// what it reads). A file that cannot be opened (or is a folder) is an `OSError` with the
/// library's message, anything else a `ValueError`.
pub(crate) fn open_file<T, E: Error + 'static>(path: &str, read: impl Fn(&Path) -> Result<T, E>) -> Done<T> {
    let p = Path::new(path);
    match read(p) {
        Ok(v) => Ok(v),
        Err(e) if p.is_dir() || std::fs::File::open(p).is_err() => Err(Failure::Io(one_line(&e))),
        Err(e) => Err(value(e)),
    }
}

/// [`open_file`], and the file's text (at most the 1 GiB of a text input: the file is never
/// read whole before its reader has accepted it, so `/dev/zero` cannot fill the memory).
pub(crate) fn read_file<T, E: Error + 'static>(path: &str, read: impl Fn(&Path) -> Result<T, E>) -> Done<(T, String)> {
    let v = open_file(path, read)?;
    let text =
        ballast_actuator::read_text(Path::new(path)).map_err(|e| Failure::Io(format!("{path}: cannot read: {e}")))?;
    Ok((v, text))
}

/// A report as a JSON value (the form `--json` prints).
pub(crate) fn to_json<T: serde::Serialize>(v: &T) -> Done<Value> {
    serde_json::to_value(v).map_err(value)
}

/// Runs `f` with the interpreter detached, then raises its failure or returns its report as
/// Python objects ([`to_py`]).
pub(crate) fn detached(py: Python<'_>, f: impl FnOnce() -> Done<Value> + Send) -> PyResult<Py<PyAny>> {
    let v = py.detach(f).map_err(|e| e.into_py_err(py))?;
    Ok(to_py(py, &v)?.unbind())
}

/// A report as Python objects: objects become dicts, lists of numbers numpy arrays (`float64`,
/// NaN for JSON's null; `int64` when all are integers; `bool` for flags), lists of equally long
/// lists of numbers 2-D `float64` arrays, anything else lists, strings and scalars.
pub(crate) fn to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(x)) => x.into_pyobject(py)?.into_any(),
            _ => py.None().into_bound(py),
        },
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any()
        }
        Value::Array(a) => match numeric(a) {
            Some((bytes, dtype, shape)) => {
                let numpy = py.import("numpy")?;
                let flat = numpy.call_method1("frombuffer", (PyByteArray::new(py, &bytes), dtype))?;
                if shape.len() == 2 { flat.call_method1("reshape", (shape[0], shape[1]))? } else { flat }
            }
            None => {
                let l = PyList::empty(py);
                for x in a {
                    l.append(to_py(py, x)?)?;
                }
                l.into_any()
            }
        },
    })
}

/// A JSON array of numbers (or of equally long arrays of numbers) as native-endian bytes, its
/// numpy dtype and its shape; `None` for anything else (and for an empty array).
fn numeric(a: &[Value]) -> Option<(Vec<u8>, &'static str, Vec<usize>)> {
    if a.is_empty() {
        return None;
    }
    if a.iter().all(Value::is_boolean) {
        return Some((a.iter().map(|b| u8::from(b.as_bool() == Some(true))).collect(), "bool", vec![a.len()]));
    }
    let number = |x: &Value| x.is_number() || x.is_null();
    if a.iter().all(number) && a.iter().any(Value::is_number) {
        if a.iter().all(|x| x.is_i64()) {
            let bytes = a.iter().flat_map(|x| x.as_i64().unwrap_or(0).to_ne_bytes()).collect();
            return Some((bytes, "int64", vec![a.len()]));
        }
        let bytes = a.iter().flat_map(|x| x.as_f64().unwrap_or(f64::NAN).to_ne_bytes()).collect();
        return Some((bytes, "float64", vec![a.len()]));
    }
    let rows: Vec<&Vec<Value>> = a.iter().map(Value::as_array).collect::<Option<_>>()?;
    let n = rows[0].len();
    if n == 0 || rows.iter().any(|r| r.len() != n || !r.iter().all(number)) {
        return None;
    }
    let bytes = rows.iter().flat_map(|r| r.iter()).flat_map(|x| x.as_f64().unwrap_or(f64::NAN).to_ne_bytes()).collect();
    Some((bytes, "float64", vec![a.len(), n]))
}

/// The module `glider_toolkit._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(vehicle::vehicle_from_path, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle::vehicle_report, m)?)?;
    m.add_class::<vehicle::VehicleData>()?;
    m.add_function(wrap_pyfunction!(vehicle::vehicle_set, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle::vehicle_canonical, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle::schedule_from_path, m)?)?;
    m.add_class::<vehicle::ScheduleData>()?;
    m.add("MAX_SCHEDULE_STAGES", ballast_actuator::MAX_STAGES)?;
    m.add_function(wrap_pyfunction!(run::steady, m)?)?;
    m.add_function(wrap_pyfunction!(run::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(run::fisher, m)?)?;
    m.add_function(wrap_pyfunction!(design::design, m)?)?;
    m.add_function(wrap_pyfunction!(design::design_config_from_path, m)?)?;
    m.add_function(wrap_pyfunction!(identify::identify, m)?)?;
    m.add_function(wrap_pyfunction!(flight::flight_fit, m)?)?;
    m.add_function(wrap_pyfunction!(slocum::identify_slocum, m)?)?;
    m.add_function(wrap_pyfunction!(dbd::dbd_info, m)?)?;
    m.add_function(wrap_pyfunction!(dbd::read_dbd, m)?)?;
    m.add_function(wrap_pyfunction!(dbd::flight_log, m)?)?;
    m.add_function(wrap_pyfunction!(hull::hull, m)?)?;
    m.add("NotIdentifiableError", m.py().get_type::<errors::NotIdentifiableError>())?;
    m.add("FileFormatError", m.py().get_type::<errors::FileFormatError>())?;
    Ok(())
}
