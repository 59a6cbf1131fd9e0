//! The library's errors as Python exceptions: `OSError` for a file that cannot be read,
//! `NotIdentifiableError` for coefficients the data cannot separate (their names in
//! `coefficients`), `FileFormatError` for a file (or columns) whose content is not the
//! documented format (`path`, and `line` or `offset` where the reader knows them), `ValueError`
//! for everything else. Both new classes subclass `ValueError`, so code that catches
//! `ValueError` still catches them. The message is the CLI's, on one line.
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use std::error::Error;

pyo3::create_exception!(
    _native,
    NotIdentifiableError,
    PyValueError,
    "The data or the input cannot separate some coefficients (a rank-deficient fit, a singular \
     information matrix); `coefficients` names them. A subclass of ValueError."
);

pyo3::create_exception!(
    _native,
    FileFormatError,
    PyValueError,
    "A file (or columns given as data) whose content is not the documented format: a missing \
     column, a bad header, a cell that is not a number in range, a TOML syntax error. `path` \
     names it (as the message does), `line` is its one-based line (the header is line 1) and \
     `offset` its byte offset, where the reader knows them (else None). A subclass of ValueError."
);

/// Where in a file an error is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct FileAt {
    /// The file's name, as the message gives it.
    pub path: String,
    /// One-based line, if known.
    pub line: Option<usize>,
    /// Byte offset, if known.
    pub offset: Option<usize>,
}

/// What a computation fails with before it is raised in Python.
#[derive(Debug)]
pub(crate) enum Failure {
    /// A file could not be read (`OSError`).
    Io(String),
    /// Any other bad input or infeasible request (`ValueError`).
    Value(String),
    /// Coefficients that cannot be separately identified (`NotIdentifiableError`): the
    /// message and their names.
    NotIdentifiable(String, Vec<String>),
    /// A file whose content is not its format (`FileFormatError`): the message and where.
    FileFormat(String, FileAt),
}

impl Failure {
    /// The Python exception, with its attributes set.
    pub(crate) fn into_py_err(self, py: Python<'_>) -> PyErr {
        let set = |err: PyErr, items: Vec<(&str, Py<PyAny>)>| -> PyErr {
            for (name, v) in items {
                if let Err(e) = err.value(py).setattr(name, v) {
                    return e;
                }
            }
            err
        };
        let object = |v: Option<usize>| -> Py<PyAny> {
            match v {
                Some(n) => n.into_pyobject(py).map_or_else(|_| py.None(), |o| o.into_any().unbind()),
                None => py.None(),
            }
        };
        match self {
            Failure::NotIdentifiable(m, names) => {
                let list = names.into_pyobject(py).map_or_else(|_| py.None(), |o| o.into_any().unbind());
                set(NotIdentifiableError::new_err(m), vec![("coefficients", list)])
            }
            Failure::FileFormat(m, at) => {
                let path = at.path.into_pyobject(py).map_or_else(|_| py.None(), |o| o.into_any().unbind());
                set(
                    FileFormatError::new_err(m),
                    vec![("path", path), ("line", object(at.line)), ("offset", object(at.offset))],
                )
            }
            Failure::Io(m) => PyOSError::new_err(m),
            Failure::Value(m) => PyValueError::new_err(m),
        }
    }
}

impl Failure {
    /// The same failure with its message passed through `f`.
    pub(crate) fn map_message(self, f: impl Fn(&str) -> String) -> Self {
        match self {
            Failure::Io(m) => Failure::Io(f(&m)),
            Failure::Value(m) => Failure::Value(f(&m)),
            Failure::NotIdentifiable(m, names) => Failure::NotIdentifiable(f(&m), names),
            Failure::FileFormat(m, at) => Failure::FileFormat(f(&m), at),
        }
    }
}

/// A message of the CLI with its flags as the Python keywords: `--initial-fills` becomes
/// `initial_fills` (a lone `--` or a negative number is kept).
pub(crate) fn keywords(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(at) = rest.find("--") {
        out.push_str(&rest[..at]);
        let after = &rest[at + 2..];
        let len =
            after.find(|c: char| !(c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')).unwrap_or(after.len());
        let flag = after[..len].trim_end_matches('-');
        if flag.starts_with(|c: char| c.is_ascii_lowercase()) {
            out.push_str(&flag.replace('-', "_"));
            rest = &after[flag.len()..];
        } else {
            out.push_str("--");
            rest = after;
        }
    }
    out.push_str(rest);
    out
}

impl From<Failure> for PyErr {
    /// The Python exception with its attributes (which needs the interpreter).
    fn from(f: Failure) -> Self {
        Python::attach(|py| f.into_py_err(py))
    }
}

/// The first `Some` that `f` gives for `e` or one of its causes, outermost first.
fn find_cause<T>(e: &(dyn Error + 'static), f: impl Fn(&(dyn Error + 'static)) -> Option<T>) -> Option<T> {
    let mut cause = Some(e);
    while let Some(c) = cause {
        if let Some(found) = f(c) {
            return Some(found);
        }
        cause = c.source();
    }
    None
}

/// The coefficients that cannot be separately identified, if `e` (or a cause of it) says so.
fn not_identifiable(e: &(dyn Error + 'static)) -> Option<Vec<String>> {
    use glider_flight::FlightError;
    use lsq_ident::{IdentError, LsqError};
    use sensitivity::SensitivityError;
    find_cause(e, |c| {
        let involved = match (c.downcast_ref(), c.downcast_ref(), c.downcast_ref(), c.downcast_ref()) {
            (Some(FlightError::NotIdentifiable { involved, .. }), ..)
            | (_, Some(LsqError::RankDeficient { involved, .. }), ..)
            | (_, _, Some(SensitivityError::Singular { involved, .. }), _)
            | (_, _, _, Some(IdentError::Lsq(LsqError::RankDeficient { involved, .. })))
            | (_, _, _, Some(IdentError::Sensitivity(SensitivityError::Singular { involved, .. }))) => Some(involved),
            _ => None,
        };
        involved.cloned()
    })
}

/// The line a TOML parser's message names (`... at line 3, column 5`), if any.
fn toml_line(message: &str) -> Option<usize> {
    let rest = &message[message.find("line ")? + 5..];
    rest.split(|c: char| !c.is_ascii_digit()).next()?.parse().ok()
}

/// Where in a file `e` (or a cause of it) is, if it is about a file's content.
fn file_format(e: &(dyn Error + 'static)) -> Option<FileAt> {
    use ballast_actuator::ActuatorError;
    use glider_flight::LogError;
    use glider_model::ModelError;
    use lsq_ident::IdentError;
    let at = |path: &str, line: Option<usize>| Some(FileAt { path: path.to_string(), line, offset: None });
    find_cause(e, |c| {
        if let Some(e) = c.downcast_ref::<IdentError>() {
            match e {
                IdentError::Line { file, line, .. } => at(file, Some(*line)),
                IdentError::MissingColumn { file, .. } => at(file, Some(1)),
                IdentError::NoSamples { file } => at(file, None),
                _ => None,
            }
        } else if let Some(e) = c.downcast_ref::<ActuatorError>() {
            match e {
                ActuatorError::Header { file, .. } => at(file, Some(1)),
                ActuatorError::Field { file, line, .. } => at(file, Some(*line)),
                ActuatorError::Empty { file } => at(file, None),
                _ => None,
            }
        } else if let Some(e) = c.downcast_ref::<LogError>() {
            match e {
                LogError::MissingColumn { source_name, .. } => at(source_name, Some(1)),
                LogError::BadValue { source_name, line, .. } => at(source_name, Some(*line)),
                LogError::MissingArray { source_name, .. } => at(source_name, None),
                LogError::BadNumber { source_name, .. } => at(source_name, None),
                _ => None,
            }
        } else if let Some(ModelError::Parse { file, message }) = c.downcast_ref::<ModelError>() {
            at(file, toml_line(message))
        } else {
            None
        }
    })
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

/// A library error as a `ValueError` (or one of its subclasses).
pub(crate) fn value<E: Error + 'static>(e: E) -> Failure {
    classify(one_line(&e), &e)
}

/// The failure `e` is, with the message `m`: `NotIdentifiable` when it names coefficients that
/// cannot be identified, `FileFormat` when it is about a file's content, else `Value`.
fn classify(m: String, e: &(dyn Error + 'static)) -> Failure {
    match (not_identifiable(e), file_format(e)) {
        (Some(names), _) => Failure::NotIdentifiable(m, names),
        (None, Some(at)) => Failure::FileFormat(m, at),
        (None, None) => Failure::Value(m),
    }
}

/// A library error after a context, as the CLI's `context` prints it: `context: error`.
pub(crate) fn within<E: Error + 'static>(context: &str, e: E) -> Failure {
    let m = one_line(&e);
    classify(if m.contains(context) { m } else { format!("{context}: {m}") }, &e)
}

/// A message of the bindings themselves.
pub(crate) fn bad(message: String) -> Failure {
    Failure::Value(message)
}
