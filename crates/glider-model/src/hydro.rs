//! Hydrodynamic models: the [`HydrodynamicModel`] trait and the quadratic model of report eq. 9,
//!
//! ```text
//! L    = (K_L0 + K_L alpha) V^2
//! D    = (K_D0 + K_D alpha^2) V^2
//! M_DL = (K_M0 + K_M alpha) V^2 + K_Omega2 Omega2
//! ```
use crate::{Parameter, Scalar};
use serde::{Deserialize, Serialize};

/// Lift, drag and pitching moment acting on the glider [N, N, N m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydroForces<T> {
    /// Lift L, perpendicular to the velocity (N).
    pub lift: T,
    /// Drag D, opposite to the velocity (N).
    pub drag: T,
    /// Pitching moment M_DL about the centre of buoyancy [N m].
    pub moment: T,
}

/// A model of the hydrodynamic forces as functions of the angle of attack, the squared speed
/// and the pitch rate. Implement it for a CFD table, a strip-theory model, ...
pub trait HydrodynamicModel<T: Scalar> {
    /// Forces at angle of attack `alpha` (rad), squared speed `speed_sq` [m^2/s^2] and pitch
    /// rate `omega2` [rad/s].
    fn forces(&self, alpha: T, speed_sq: T, omega2: T) -> HydroForces<T>;
}

/// The quadratic model of report eq. 9 (`[hydrodynamics]` of the vehicle file).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, bound(deserialize = "T: Deserialize<'de> + From<f64>"))]
pub struct QuadraticHydro<T = f64> {
    /// Lift at zero angle of attack, K_L0 [kg/m].
    pub k_l0: T,
    /// Lift slope, K_L [kg/m/rad].
    pub k_l: T,
    /// Zero-lift drag, K_D0 [kg/m].
    pub k_d0: T,
    /// Induced drag, K_D [kg/m/rad^2].
    pub k_d: T,
    /// Moment at zero angle of attack, K_M0 (kg).
    pub k_m0: T,
    /// Moment slope, K_M [kg/rad].
    pub k_m: T,
    /// Rotational damping K_Omega2 [N m s/rad] (optional in the file, default 0).
    #[serde(default = "zero")]
    pub k_omega2: T,
}

fn zero<T: From<f64>>() -> T {
    T::from(0.0)
}

impl QuadraticHydro<f64> {
    /// The report's true coefficients (docs/model.md, "The report's numbers").
    pub fn report() -> Self {
        Self { k_l0: 0.0, k_l: 132.5, k_d0: 2.15, k_d: 25.0, k_m0: 0.0, k_m: -100.0, k_omega2: 0.0 }
    }

    /// The coefficients in another scalar type (derivative parts zero).
    pub fn cast<T: Scalar>(&self) -> QuadraticHydro<T> {
        QuadraticHydro {
            k_l0: T::from(self.k_l0),
            k_l: T::from(self.k_l),
            k_d0: T::from(self.k_d0),
            k_d: T::from(self.k_d),
            k_m0: T::from(self.k_m0),
            k_m: T::from(self.k_m),
            k_omega2: T::from(self.k_omega2),
        }
    }

    /// The six coefficients in the report's order `K_L0, K_L, K_D0, K_D, K_M0, K_M`.
    pub fn six(&self) -> [f64; 6] {
        [self.k_l0, self.k_l, self.k_d0, self.k_d, self.k_m0, self.k_m]
    }

    /// Builds the model from the six coefficients (K_Omega2 = 0).
    pub fn from_six(k: [f64; 6]) -> Self {
        Self { k_l0: k[0], k_l: k[1], k_d0: k[2], k_d: k[3], k_m0: k[4], k_m: k[5], k_omega2: 0.0 }
    }
}

impl<T: Scalar> HydrodynamicModel<T> for QuadraticHydro<T> {
    #[inline]
    fn forces(&self, alpha: T, speed_sq: T, omega2: T) -> HydroForces<T> {
        HydroForces {
            lift: (self.k_l0 + self.k_l * alpha) * speed_sq,
            drag: (self.k_d0 + self.k_d * alpha * alpha) * speed_sq,
            moment: (self.k_m0 + self.k_m * alpha) * speed_sq + self.k_omega2 * omega2,
        }
    }
}

/// A hydrodynamic model that knows its partial derivatives in closed form, for the variational
/// (tangent-linear) equations of [`crate::tangent`].
pub trait HydroPartials<T: Scalar>: HydrodynamicModel<T> {
    /// The forces and their partial derivatives at `(alpha, speed_sq, omega2)`:
    /// `[F, dF/dalpha, dF/d(V^2), dF/dOmega2]`.
    fn partials(&self, alpha: T, speed_sq: T, omega2: T) -> [HydroForces<T>; 4];

    /// The partial derivative of the forces with respect to the model coefficient `p`, or
    /// `None` when `p` is not a coefficient of this model.
    fn coefficient_partial(&self, p: Parameter, alpha: T, speed_sq: T, omega2: T) -> Option<HydroForces<T>>;
}

impl<T: Scalar> HydroPartials<T> for QuadraticHydro<T> {
    #[inline]
    fn partials(&self, alpha: T, speed_sq: T, omega2: T) -> [HydroForces<T>; 4] {
        let zero = T::from(0.0);
        let (cl, cd, cm) =
            (self.k_l0 + self.k_l * alpha, self.k_d0 + self.k_d * alpha * alpha, self.k_m0 + self.k_m * alpha);
        [
            HydroForces { lift: cl * speed_sq, drag: cd * speed_sq, moment: cm * speed_sq + self.k_omega2 * omega2 },
            HydroForces {
                lift: self.k_l * speed_sq,
                drag: self.k_d * alpha * speed_sq * 2.0,
                moment: self.k_m * speed_sq,
            },
            HydroForces { lift: cl, drag: cd, moment: cm },
            HydroForces { lift: zero, drag: zero, moment: self.k_omega2 },
        ]
    }

    #[inline]
    fn coefficient_partial(&self, p: Parameter, alpha: T, speed_sq: T, omega2: T) -> Option<HydroForces<T>> {
        let zero = T::from(0.0);
        let (lift, drag, moment) = match p {
            Parameter::KL0 => (speed_sq, zero, zero),
            Parameter::KL => (alpha * speed_sq, zero, zero),
            Parameter::KD0 => (zero, speed_sq, zero),
            Parameter::KD => (zero, alpha * alpha * speed_sq, zero),
            Parameter::KM0 => (zero, zero, speed_sq),
            Parameter::KM => (zero, zero, alpha * speed_sq),
            Parameter::KOmega2 => (zero, zero, omega2),
            _ => return None,
        };
        Some(HydroForces { lift, drag, moment })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `six` lists the coefficients in the report's order and `from_six` reads them back (the
    /// forces and their partials are checked against dual numbers in `tangent.rs`).
    #[test]
    fn six_is_in_the_reports_order() {
        let h = QuadraticHydro { k_l0: 0.4, k_l: 132.5, k_d0: 2.15, k_d: 25.0, k_m0: 0.3, k_m: -100.0, k_omega2: 0.0 };
        assert_eq!(h.six(), [0.4, 132.5, 2.15, 25.0, 0.3, -100.0]);
        assert_eq!(QuadraticHydro::from_six(h.six()), h);
        assert_eq!(h.cast::<f64>(), h);
    }
}
