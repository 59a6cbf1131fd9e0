//! The measurement-noise model: white Gaussian noise on the sampled outputs, diagonal
//! covariance ([`NoiseModel`] for the report's (Omega2, v1, v3), [`Sensors`] for any outputs).
use crate::SensitivityError;
use glider_model::OutputSet;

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

/// The sensors of an experiment: which outputs are sampled ([`OutputSet`]) and the standard
/// deviation of the white Gaussian noise on each, in the outputs' units (rad/s, m/s, rad, m).
/// The default is the report's `omega2, v1, v3` with [`NoiseModel::default`].
#[derive(Debug, Clone, PartialEq)]
pub struct Sensors {
    outputs: OutputSet,
    sigma: Vec<f64>,
}

impl Default for Sensors {
    fn default() -> Self {
        NoiseModel::default().into()
    }
}

impl From<NoiseModel> for Sensors {
    /// The report's outputs `omega2, v1, v3` with these standard deviations.
    fn from(n: NoiseModel) -> Self {
        Self { outputs: OutputSet::default(), sigma: n.sigma().to_vec() }
    }
}

impl Sensors {
    /// The outputs `outputs` with one standard deviation each (positive and finite).
    pub fn new(outputs: OutputSet, sigma: &[f64]) -> Result<Self, SensitivityError> {
        if sigma.len() != outputs.outputs().len() {
            return Err(SensitivityError::Invalid {
                field: "noise",
                value: format!("{} values", sigma.len()),
                reason: format!("give one standard deviation per output ({outputs}: {})", outputs.outputs().len()),
            });
        }
        for (o, &s) in outputs.outputs().iter().zip(sigma) {
            if !(s.is_finite() && s > 0.0) {
                return Err(SensitivityError::Invalid {
                    field: "noise",
                    value: format!("{o} = {s}"),
                    reason: format!("standard deviations must be positive and finite (in {})", o.unit()),
                });
            }
            if !(NoiseModel::MIN_SIGMA..=NoiseModel::MAX_SIGMA).contains(&s) {
                return Err(SensitivityError::Invalid {
                    field: "noise",
                    value: format!("{o} = {s:e}"),
                    reason: format!(
                        "standard deviations must be in [{:e}, {:e}] {}: beyond that the information matrix and its bounds leave the range of a double",
                        NoiseModel::MIN_SIGMA,
                        NoiseModel::MAX_SIGMA,
                        o.unit()
                    ),
                });
            }
        }
        Ok(Self { outputs, sigma: sigma.to_vec() })
    }

    /// The outputs.
    pub fn outputs(&self) -> &OutputSet {
        &self.outputs
    }

    /// The standard deviations, one per output.
    pub fn sigma(&self) -> &[f64] {
        &self.sigma
    }

    /// The inverse variances, the diagonal of R^-1.
    pub fn weights(&self) -> Vec<f64> {
        self.sigma.iter().map(|s| 1.0 / (s * s)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One positive standard deviation per output; the report's noise model is the default.
    #[test]
    fn sensors_need_one_positive_sigma_per_output() {
        let set: OutputSet = "theta,depth,speed".parse().unwrap();
        let s = Sensors::new(set.clone(), &[2e-3, 0.02, 0.01]).unwrap();
        assert_eq!(s.weights(), vec![1.0 / 4e-6, 1.0 / 4e-4, 1.0 / 1e-4]);
        let e = Sensors::new(set.clone(), &[2e-3, 0.02]).unwrap_err().to_string();
        assert!(e.contains("one standard deviation per output") && e.contains("theta,depth,speed"), "{e}");
        let e = Sensors::new(set.clone(), &[2e-3, 0.0, 0.01]).unwrap_err().to_string();
        assert!(e.contains("depth = 0") && e.contains("(in m)"), "{e}");
        // At 1e154 the information underflows: refused, as for the report's noise model.
        let e = Sensors::new(set, &[1e154, 0.02, 0.01]).unwrap_err().to_string();
        assert!(e.contains("theta = 1e154") && e.contains("must be in [1e-30, 1e30]"), "{e}");
        assert_eq!(Sensors::default().sigma(), NoiseModel::default().sigma());
        assert!(Sensors::default().outputs().is_report());
    }
}
