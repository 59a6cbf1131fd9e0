//! Errors of the design crate.
use thiserror::Error;

/// What can go wrong in a design.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DesignError {
    /// The configuration file could not be read or parsed.
    #[error("{file}: {message}")]
    Config {
        /// The file.
        file: String,
        /// What is wrong.
        message: String,
    },
    /// A configuration value is out of range.
    #[error("{file}: {field} = {value}: {reason}")]
    Invalid {
        /// The file (or `<config>`).
        file: String,
        /// The key.
        field: String,
        /// The value.
        value: String,
        /// The valid range.
        reason: String,
    },
    /// No design satisfies the constraints.
    #[error("no feasible design: {reason}")]
    Infeasible {
        /// Why.
        reason: String,
    },
    /// The conventional baseline cannot be evaluated (checked before the search, on the
    /// shortest schedule of the grid, and again over the optimal design's duration).
    #[error(
        "{file}: the conventional baseline (conventional.half_periods = {half_periods}, conventional.rate_g_per_s = {}) fails over {duration} s: {reason}",
        glider_model::ballast_actuator::show_number(*.rate_g_per_s)
    )]
    Baseline {
        /// The configuration file (or `<config>`).
        file: String,
        /// Its half periods.
        half_periods: usize,
        /// Its pumping rate (g/s).
        rate_g_per_s: f64,
        /// The duration it was evaluated over (s).
        duration: f64,
        /// Why it fails.
        reason: String,
    },
    /// The model or the sensitivities failed.
    #[error(transparent)]
    Sensitivity(#[from] sensitivity::SensitivityError),
    /// The model failed.
    #[error(transparent)]
    Model(#[from] glider_model::ModelError),
    /// A schedule could not be built.
    #[error(transparent)]
    Actuator(#[from] ballast_actuator::ActuatorError),
}
