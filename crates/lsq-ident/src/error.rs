//! Errors of the identification methods: bad measurement files name the file and the line,
//! bad arguments name the value and its valid range; the layers below are joined by `#[from]`.
use crate::LsqError;
use thiserror::Error;

/// Everything that can make an identification fail.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum IdentError {
    /// The measurement file could not be read.
    #[error("{file}: cannot read: {message}")]
    Io {
        /// The file involved.
        file: String,
        /// The operating-system message.
        message: String,
    },
    /// A required column is missing from the header (line 1).
    #[error(
        "{file}: line 1: missing column `{column}` (the header must contain t,omega2,v1,v3; extra columns are allowed)"
    )]
    MissingColumn {
        /// The file involved.
        file: String,
        /// The missing column.
        column: &'static str,
    },
    /// A data line is malformed or inconsistent.
    #[error("{file}: line {line}: {message}")]
    Line {
        /// The file involved (`<data>` when built in memory).
        file: String,
        /// One-based line number (the header is line 1).
        line: usize,
        /// What is wrong and what was expected.
        message: String,
    },
    /// No samples at t > 0.
    #[error("{file}: no samples at t > 0 (a row at t = 0 carries no information)")]
    NoSamples {
        /// The file involved.
        file: String,
    },
    /// An argument is out of range.
    #[error("{field} = {value}: {reason}")]
    Invalid {
        /// The argument.
        field: &'static str,
        /// Its value (as text).
        value: String,
        /// The valid range.
        reason: String,
    },
    /// A request the options make impossible: which option, why, and what to give instead.
    #[error("{0}")]
    Request(String),
    /// An error of one experiment or option, named by `context`.
    #[error("{context}")]
    Within {
        /// Which experiment, option or step.
        context: String,
        /// What went wrong there.
        #[source]
        source: Box<IdentError>,
    },
    /// A least-squares problem could not be solved (rank deficiency names the coefficients).
    #[error(transparent)]
    Lsq(#[from] LsqError),
    /// The sensitivities could not be computed (integration failure, bad schedule).
    #[error(transparent)]
    Sensitivity(#[from] sensitivity::SensitivityError),
    /// The model failed (integration, steady glide).
    #[error(transparent)]
    Model(#[from] glider_model::ModelError),
    /// The schedule or the fills are invalid.
    #[error(transparent)]
    Actuator(#[from] ballast_actuator::ActuatorError),
}

impl IdentError {
    /// `e` in a context (`context: e`, as the command line prints it).
    pub fn within(context: &str, e: IdentError) -> Self {
        Self::Within { context: context.to_string(), source: Box::new(e) }
    }
}
