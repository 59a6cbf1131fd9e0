//! The report's twin buoyancy engines and their equivalent movable mass (report eqs. 10-12).
//!
//! A fore engine at `r_bf` and an aft engine at `r_ba` hold `m_bf` and `m_ba` kg of water. In the
//! Leonard-Graver model they appear as the variable ballast `m_b = m_bf + m_ba` at the centre of
//! buoyancy plus a shift of the equivalent movable mass `mbar` to
//! `r_P1 = (m_bf r_bf + m_ba r_ba) / mbar`, which carries the same first moment.
use crate::ActuatorError;
use std::ops::{Add, Div, Mul, Sub};

/// Geometry and capacity of the pair of buoyancy engines (`[ballast]` of the vehicle file).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwinEngines {
    /// Position of the fore engine along the hull, r_bf (m) (from the centre of buoyancy).
    pub fore_position: f64,
    /// Position of the aft engine along the hull, r_ba (m).
    pub aft_position: f64,
    /// Capacity of each engine [kg of water].
    pub capacity: f64,
}

/// The equivalent masses of a pair of fills (report eqs. 10-12).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquivalentMass<T> {
    /// Variable ballast m_b = m_bf + m_ba (kg).
    pub ballast: T,
    /// Longitudinal position of the equivalent movable mass r_P1 (m).
    pub rp1: T,
}

impl TwinEngines {
    /// Checks the configuration: positions finite and distinct, capacity positive.
    pub fn new(fore_position: f64, aft_position: f64, capacity: f64) -> Result<Self, ActuatorError> {
        let bad = |field, value, reason: &str| ActuatorError::Engine { field, value, reason: reason.to_string() };
        if !fore_position.is_finite() {
            return Err(bad("fore_position", fore_position, "must be a finite position in m"));
        }
        if !aft_position.is_finite() {
            return Err(bad("aft_position", aft_position, "must be a finite position in m"));
        }
        if (fore_position - aft_position).abs() < 1e-9 {
            return Err(bad(
                "aft_position",
                aft_position,
                &format!(
                    "must differ from fore_position = {fore_position} m (the engines would not move the centre of mass)"
                ),
            ));
        }
        if !(capacity.is_finite() && capacity > 0.0) {
            return Err(bad("capacity", capacity, "must be a positive mass in kg"));
        }
        Ok(Self { fore_position, aft_position, capacity })
    }

    /// Equivalent ballast and movable-mass position of the fills `(m_bf, m_ba)` for a movable
    /// mass `mbar` (report eqs. 10-12). Generic so that the same code serves dual numbers.
    pub fn equivalent<T>(&self, fore_fill: T, aft_fill: T, mbar: T) -> EquivalentMass<T>
    where
        T: Copy + Add<Output = T> + Mul<Output = T> + Div<Output = T> + From<f64>,
    {
        let r_bf = T::from(self.fore_position);
        let r_ba = T::from(self.aft_position);
        EquivalentMass { ballast: fore_fill + aft_fill, rp1: (fore_fill * r_bf + aft_fill * r_ba) / mbar }
    }

    /// The inverse map: the fills that realise a ballast `m_b` and a position `r_P1`.
    /// Returns `(m_bf, m_ba)`; they may lie outside `0..=capacity` (see [`TwinEngines::check_fill`]).
    pub fn fills_for<T>(&self, ballast: T, rp1: T, mbar: T) -> (T, T)
    where
        T: Copy + Sub<Output = T> + Mul<Output = T> + Div<Output = T> + From<f64>,
    {
        let r_bf = T::from(self.fore_position);
        let r_ba = T::from(self.aft_position);
        let fore = (mbar * rp1 - r_ba * ballast) / (r_bf - r_ba);
        (fore, ballast - fore)
    }

    /// Checks that a fill lies inside `0..=capacity`.
    pub fn check_fill(&self, engine: &'static str, value: f64) -> Result<(), ActuatorError> {
        if value.is_finite() && (0.0..=self.capacity).contains(&value) {
            Ok(())
        } else {
            Err(ActuatorError::InitialFill { engine, value, capacity: self.capacity })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn equivalent_and_inverse_agree() {
        let e = TwinEngines::new(0.5, -0.5, 1.0).unwrap();
        let eq = e.equivalent(0.7, 0.3, 9.0);
        assert_relative_eq!(eq.ballast, 1.0, epsilon = 1e-15);
        assert_relative_eq!(eq.rp1, (0.35 - 0.15) / 9.0, epsilon = 1e-15);
        let (f, a) = e.fills_for(eq.ballast, eq.rp1, 9.0);
        assert_relative_eq!(f, 0.7, epsilon = 1e-14);
        assert_relative_eq!(a, 0.3, epsilon = 1e-14);
    }

    #[test]
    fn bad_configurations_are_named() {
        let err = TwinEngines::new(0.5, 0.5, 1.0).unwrap_err();
        assert!(err.to_string().contains("aft_position"), "{err}");
        let err = TwinEngines::new(0.5, -0.5, 0.0).unwrap_err();
        assert!(err.to_string().contains("capacity"), "{err}");
    }
}
