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
