//! Errors of the hull crate. Each variant names the parameter, its value and the condition that
//! fails.
use thiserror::Error;

/// Everything the hull geometry, its integrals and its flow numbers can refuse.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum HullError {
    /// A parameter is outside its valid range.
    #[error("{parameter} = {}: {condition}", glider_model::ballast_actuator::show_number(*.value))]
    Invalid {
        /// The parameter, with its symbol, e.g. `nose_length a`.
        parameter: &'static str,
        /// The offending value (in the unit of the parameter as passed).
        value: f64,
        /// The condition it fails.
        condition: String,
    },
    /// The tail cubic bulges above D/2 near the body joint: it is not monotone non-increasing
    /// on [0, c]. The analytic condition is `tan(theta_t) <= 3 D / (2 c)` (see [`crate::profile`]).
    #[error(
        "tail_angle theta_t = {theta_t_deg} deg: the tail cubic is not monotone non-increasing on [0, c]: \
         tan(theta_t) = {tan_theta_t} must be <= 3 D / (2 c) = {limit} (D = {diameter} m, c = {tail_length} m); \
         use a smaller tail angle or a shorter tail"
    )]
    TailNotMonotone {
        /// The tail angle (deg).
        theta_t_deg: f64,
        /// tan(theta_t).
        tan_theta_t: f64,
        /// The largest admissible tan(theta_t), 3 D / (2 c).
        limit: f64,
        /// Hull diameter D (m).
        diameter: f64,
        /// Tail length c (m).
        tail_length: f64,
    },
    /// The adaptive quadrature did not reach its tolerance within its subdivision budget.
    #[error(
        "quadrature of the {quantity} did not converge: error estimate {error_estimate:e} > tolerance {tolerance:e} after {intervals} intervals"
    )]
    Quadrature {
        /// What was being integrated, e.g. `nose volume`.
        quantity: &'static str,
        /// The final error estimate.
        error_estimate: f64,
        /// The tolerance asked for.
        tolerance: f64,
        /// Number of subintervals used.
        intervals: usize,
    },
}

/// Returns `Ok(())` when `value` is finite and `ok`, else [`HullError::Invalid`].
pub(crate) fn check(parameter: &'static str, value: f64, ok: bool, condition: &str) -> Result<(), HullError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(HullError::Invalid { parameter, value, condition: condition.to_string() })
    }
}

/// Checks `value > 0` and finite.
pub(crate) fn positive(parameter: &'static str, value: f64) -> Result<(), HullError> {
    check(parameter, value, value > 0.0, "must be finite and > 0")
}
