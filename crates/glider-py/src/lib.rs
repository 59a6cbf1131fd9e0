//! The native half of the Python package `glider_toolkit`: one function per command of the
//! `glider` tool, taking the vehicle and the schedule as their file text (and the name that
//! messages give them) and returning the command's JSON report as text. The Python half
//! (`python/glider_toolkit`) turns arguments into these calls and the JSON into dicts of numpy
//! arrays.
//!
//! Every computation here is a library call; the long ones run with the interpreter detached
//! (other Python threads, e.g. Dask's, go on meanwhile). Errors are the libraries' own
//! messages on one line, as the CLI prints them: `OSError` when a file cannot be read,
//! `ValueError` for everything else.
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use std::error::Error;
use std::path::Path;

mod design;
mod flight;
mod hull;
mod identify;
mod run;
mod vehicle;

/// What a computation fails with before it is raised in Python.
#[derive(Debug)]
pub(crate) enum Failure {
    /// A file could not be read (`OSError`).
    Io(String),
    /// Any other bad input or infeasible request (`ValueError`).
    Value(String),
}

impl From<Failure> for PyErr {
    fn from(f: Failure) -> Self {
        match f {
            Failure::Io(m) => PyOSError::new_err(m),
            Failure::Value(m) => PyValueError::new_err(m),
        }
    }
}

/// The result type of the native functions before they reach Python.
pub(crate) type Done<T> = Result<T, Failure>;

/// An error and its causes on one line, as the CLI prints them (a cause already contained in
/// the text so far is not repeated).
pub(crate) fn one_line(e: &dyn Error) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut cause: Option<&dyn Error> = Some(e);
    while let Some(c) = cause {
        let s = c.to_string().replace('\n', " ");
        if !parts.iter().any(|p| p.contains(&s)) {
            parts.push(s);
        }
        cause = c.source();
    }
    parts.join(": ")
}

/// A library error as a `ValueError`.
pub(crate) fn value<E: Error>(e: E) -> Failure {
    Failure::Value(one_line(&e))
}

/// A library error after a context, as the CLI's `context` prints it: `context: error`.
pub(crate) fn within<E: Error>(context: &str, e: E) -> Failure {
    let m = one_line(&e);
    Failure::Value(if m.contains(context) { m } else { format!("{context}: {m}") })
}

/// A message of the bindings themselves.
pub(crate) fn bad(message: String) -> Failure {
    Failure::Value(message)
}

/// Reads the file at `path` through the library reader `read` (which validates it) and returns
/// the value and the file's text. A file that cannot be read is an `OSError` with the
/// library's message.
pub(crate) fn read_file<T, E: Error>(path: &str, read: impl Fn(&Path) -> Result<T, E>) -> Done<(T, String)> {
    let p = Path::new(path);
    match std::fs::read_to_string(p) {
        Ok(text) => Ok((read(p).map_err(value)?, text)),
        Err(io) => Err(Failure::Io(match read(p) {
            Err(e) => one_line(&e),
            Ok(_) => format!("{path}: cannot read: {io}"),
        })),
    }
}

/// JSON text of a report.
pub(crate) fn to_json<T: serde::Serialize>(v: &T) -> Done<String> {
    serde_json::to_string(v).map_err(value)
}

/// Runs `f` with the interpreter detached, then raises its failure, if any.
pub(crate) fn detached<T: Send>(py: Python<'_>, f: impl FnOnce() -> Done<T> + Send) -> PyResult<T> {
    Ok(py.detach(f)?)
}

/// The module `glider_toolkit._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(vehicle::vehicle_from_path, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle::vehicle_report, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle::vehicle_sections, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle::vehicle_set, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle::vehicle_canonical, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle::schedule_from_path, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle::schedule_rows, m)?)?;
    m.add_function(wrap_pyfunction!(run::steady, m)?)?;
    m.add_function(wrap_pyfunction!(run::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(run::fisher, m)?)?;
    m.add_function(wrap_pyfunction!(design::design, m)?)?;
    m.add_function(wrap_pyfunction!(design::design_config_from_path, m)?)?;
    m.add_function(wrap_pyfunction!(identify::identify, m)?)?;
    m.add_function(wrap_pyfunction!(flight::flight_fit, m)?)?;
    m.add_function(wrap_pyfunction!(hull::hull, m)?)?;
    Ok(())
}
