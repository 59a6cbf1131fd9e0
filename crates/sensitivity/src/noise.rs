//! The measurement-noise model: white Gaussian noise on (Omega2, v1, v3), diagonal covariance.
use crate::SensitivityError;

/// Standard deviations of the measurement noise of the outputs `(Omega2, v1, v3)`
/// [rad/s, m/s, m/s]. The default (1e-3, 5e-3, 5e-3) is an assumption: the report gives none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseModel {
    sigma: [f64; 3],
}

impl Default for NoiseModel {
    fn default() -> Self {
        Self { sigma: [1e-3, 5e-3, 5e-3] }
    }
}

impl NoiseModel {
    /// A noise model with standard deviations `sigma` (all positive and finite).
    pub fn new(sigma: [f64; 3]) -> Result<Self, SensitivityError> {
        for (name, s) in ["omega2", "v1", "v3"].iter().zip(sigma) {
            if !(s.is_finite() && s > 0.0) {
                return Err(SensitivityError::Invalid {
                    field: "noise",
                    value: format!("{name} = {s}"),
                    reason: "standard deviations must be positive and finite".into(),
                });
            }
        }
        Ok(Self { sigma })
    }

    /// The standard deviations.
    pub fn sigma(&self) -> [f64; 3] {
        self.sigma
    }

    /// The inverse variances, the diagonal of R^-1.
    pub fn weights(&self) -> [f64; 3] {
        self.sigma.map(|s| 1.0 / (s * s))
    }
}
