//! Errors of the actuator crate: every variant names the offending value and its valid range.
use thiserror::Error;

/// Everything that can be wrong with an engine configuration or an input schedule.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ActuatorError {
    /// A schedule file could not be read or parsed.
    #[error("{file}: {message}")]
    Io {
        /// The file involved.
        file: String,
        /// What went wrong.
        message: String,
    },
    /// The CSV header is not the documented one.
    #[error("{file}: line 1: header must be `{expected}`, found `{found}`")]
    Header {
        /// The file involved.
        file: String,
        /// The documented header.
        expected: String,
        /// The header found.
        found: String,
    },
    /// A field of one row is invalid.
    #[error("{file}: line {line}: field `{field}` = {value}: {reason}")]
    Field {
        /// The file involved (`<schedule>` when built in memory).
        file: String,
        /// One-based line number (the header is line 1).
        line: usize,
        /// Column name.
        field: &'static str,
        /// The offending value as written.
        value: String,
        /// What was expected.
        reason: String,
    },
    /// A schedule with no stages.
    #[error("{file}: the schedule has no stages (at least one row starting at t = 0 is required)")]
    Empty {
        /// The file involved.
        file: String,
    },
    /// A schedule with more stages than the limit of a schedule (`MAX_STAGES`).
    #[error("{file}: the schedule has more than {max} stages, the limit of a schedule (line {line} is stage {stage})", stage = .line - 1)]
    TooManyStages {
        /// The file involved.
        file: String,
        /// The line of the first stage beyond the limit.
        line: usize,
        /// The limit.
        max: usize,
    },
    /// An invalid engine configuration.
    #[error("ballast.{field} = {}: {reason}", crate::show_number(*.value))]
    Engine {
        /// The configuration key.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// The valid range.
        reason: String,
    },
    /// An initial fill outside the engine's range.
    #[error("initial {engine} fill {value} kg is outside 0..={capacity} kg")]
    InitialFill {
        /// `fore` or `aft`.
        engine: &'static str,
        /// The fill requested.
        value: f64,
        /// The engine capacity.
        capacity: f64,
    },
    /// A generator was asked for a command that would leave the engine's range.
    #[error(
        "stage {stage}: {engine} command {command} kg leaves 0..={capacity} kg (fill {from} kg {direction} {amplitude} kg)"
    )]
    CommandOutOfRange {
        /// Zero-based stage index.
        stage: usize,
        /// `fore` or `aft`.
        engine: &'static str,
        /// The command that would result.
        command: f64,
        /// The engine capacity.
        capacity: f64,
        /// The reference fill the command is relative to.
        from: f64,
        /// `+` or `-`.
        direction: &'static str,
        /// The amplitude asked for.
        amplitude: f64,
    },
    /// A generator parameter is out of range.
    #[error("{field} = {}: {reason}", crate::show_number(*.value))]
    Generator {
        /// The parameter name.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// The valid range.
        reason: String,
    },
}
