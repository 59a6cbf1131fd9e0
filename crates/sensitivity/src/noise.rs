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

/// The range of a standard deviation is [`NoiseModel::MIN_SIGMA`] to [`NoiseModel::MAX_SIGMA`]
/// in SI units: far beyond any sensor, and narrow enough that the information `S^T R^-1 S`,
/// its inverse and the design costs (which scale with `sigma^2`) stay inside the range of a
/// double (at `sigma = 1e154` the weights `1 / sigma^2` underflow and the bounds overflow).
impl NoiseModel {
    /// The smallest standard deviation accepted (SI units).
    pub const MIN_SIGMA: f64 = 1e-30;
    /// The largest standard deviation accepted (SI units).
    pub const MAX_SIGMA: f64 = 1e30;

    /// A noise model with standard deviations `sigma`, each from [`Self::MIN_SIGMA`] to
    /// [`Self::MAX_SIGMA`].
    pub fn new(sigma: [f64; 3]) -> Result<Self, SensitivityError> {
        for (name, s) in ["omega2", "v1", "v3"].iter().zip(sigma) {
            if !(s.is_finite() && s > 0.0) {
                return Err(SensitivityError::Invalid {
                    field: "noise",
                    value: format!("{name} = {s}"),
                    reason: "standard deviations must be positive and finite".into(),
                });
            }
            if !(Self::MIN_SIGMA..=Self::MAX_SIGMA).contains(&s) {
                return Err(SensitivityError::Invalid {
                    field: "noise",
                    value: format!("{name} = {s:e}"),
                    reason: format!(
                        "standard deviations must be in [{:e}, {:e}] (SI units): beyond that the information matrix and its bounds leave the range of a double",
                        Self::MIN_SIGMA,
                        Self::MAX_SIGMA
                    ),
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
