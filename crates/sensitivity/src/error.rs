//! Errors of the sensitivity crate.
use glider_model::ModelError;
use thiserror::Error;

/// What can go wrong when computing sensitivities, information or criteria.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SensitivityError {
    /// The model or its integration failed.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The schedule or the fills are invalid.
    #[error(transparent)]
    Actuator(#[from] ballast_actuator::ActuatorError),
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
    /// The run ends before its first sample: the information would be zero.
    #[error(
        "sample_interval = {sample_interval} s, duration = {duration} s: no samples in (0, {duration}] s (samples are taken at t = sample_interval, 2 sample_interval, ...; t = 0 carries no information): the sample interval must be at most the duration"
    )]
    NoSamples {
        /// The sample interval (s).
        sample_interval: f64,
        /// The duration of the run (s).
        duration: f64,
    },
    /// The information matrix is singular or numerically rank deficient.
    #[error(
        "the information matrix is singular (normalised eigenvalue ratio {} below {threshold:.1e}): {} cannot be identified from this input",
        show_ratio(*.ratio),
        describe(.involved)
    )]
    Singular {
        /// Smallest over largest eigenvalue of the normalised information matrix, clamped at 0
        /// (rounding can make the smallest eigenvalue of a singular matrix slightly negative).
        ratio: f64,
        /// The threshold below which the matrix is declared singular.
        threshold: f64,
        /// The parameters that take part in the unidentifiable directions.
        involved: Vec<String>,
    },
}

/// The eigenvalue ratio as printed: `0` when rounding left it at or below 0.
fn show_ratio(r: f64) -> String {
    if r > 0.0 { format!("{r:.3e}") } else { "0 (to rounding)".to_string() }
}

fn describe(v: &[String]) -> String {
    match v.len() {
        0 => "some combination of the parameters".to_string(),
        1 => v[0].clone(),
        _ => format!("the combination of {}", v.join(", ")),
    }
}
