//! Errors of the model crate. Each variant names the field, the value and the valid range.
use thiserror::Error;

/// Everything the model can refuse.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// The vehicle file could not be read.
    #[error("{file}: {message}")]
    Io {
        /// The file.
        file: String,
        /// The operating-system message.
        message: String,
    },
    /// The vehicle file is not valid TOML for the documented format (unknown keys included).
    #[error("{file}: {message}")]
    Parse {
        /// The file.
        file: String,
        /// The parser's message (it names the line and the key).
        message: String,
    },
    /// A parameter is out of its valid range.
    #[error("{file}: {field} = {}: {range}", ballast_actuator::show_number(*.value))]
    Invalid {
        /// The file (or `<parameters>` for values built in code).
        file: String,
        /// The qualified key, e.g. `vehicle.pitch_inertia`.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// What is allowed.
        range: String,
    },
    /// The glide angle is shallower than the vehicle's best glide.
    #[error(
        "glide angle {xi_deg:.4} deg is infeasible: with these coefficients |xi| must be at least {min_deg:.4} deg ({direction})"
    )]
    GlideTooShallow {
        /// The glide angle asked for (deg).
        xi_deg: f64,
        /// The shallowest feasible glide angle in that direction (deg).
        min_deg: f64,
        /// `descending` or `ascending`.
        direction: &'static str,
    },
    /// A request that is inconsistent (wrong sign of excess mass, |xi| >= 90 deg, ...).
    #[error("{field} = {}: {reason}", ballast_actuator::show_number(*.value))]
    Infeasible {
        /// The argument.
        field: &'static str,
        /// Its value.
        value: f64,
        /// Why it cannot be done.
        reason: String,
    },
    /// The engine fills that would hold a steady glide leave the engines' range.
    #[error(
        "the steady glide needs the {engine} engine to hold {fill:.6} kg, outside 0..={capacity} kg (ballast {ballast:.6} kg, r_P1 {rp1:.6} m): choose another glide angle or {spec}"
    )]
    FillOutOfRange {
        /// `fore` or `aft`.
        engine: &'static str,
        /// The fill needed.
        fill: f64,
        /// The capacity.
        capacity: f64,
        /// The total ballast needed.
        ballast: f64,
        /// The movable-mass position needed.
        rp1: f64,
        /// What the glide was specified by besides its angle (`speed` or `excess mass`): the
        /// other thing to change.
        spec: &'static str,
    },
    /// An output grid with more rows than the limit.
    #[error(
        "duration = {} s at output_interval = {} s gives {rows} output rows, more than the limit of {limit}: use a longer output interval or a shorter duration",
        ballast_actuator::show_number(*.duration),
        ballast_actuator::show_number(*.interval)
    )]
    TooManyRows {
        /// The duration (s).
        duration: f64,
        /// The output interval (s).
        interval: f64,
        /// The rows the grid would have.
        rows: f64,
        /// The most rows allowed.
        limit: usize,
    },
    /// The vehicle has no `[ballast]` section but the operation needs one.
    #[error("{file}: this operation needs a [ballast] section (twin buoyancy engines)")]
    NoBallast {
        /// The file.
        file: String,
    },
    /// The integration failed.
    #[error("integration failed at t = {} s: {reason}", ballast_actuator::show_number(*.t))]
    Integration {
        /// Time reached.
        t: f64,
        /// What happened.
        reason: String,
    },
}

/// `Ok` when `value` is finite and `ok` holds, else [`ModelError::Invalid`] naming `file`,
/// `field`, the value and `range` (the range check of every vehicle-file value).
pub(crate) fn check(file: &str, field: &'static str, value: f64, ok: bool, range: &str) -> Result<(), ModelError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(ModelError::Invalid { file: file.to_string(), field, value, range: range.to_string() })
    }
}
