//! The glider's mass and inertia properties (Leonard & Graver 2001), the `[vehicle]` section of
//! the vehicle file, and their physical ranges; the neutral ballast is `m0 = m - m_h - mbar`.
use crate::error::check;
use crate::{ModelError, Scalar};
use serde::{Deserialize, Serialize};

/// Mass and inertia properties of a vertical-plane glider (Leonard & Graver 2001).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, bound(deserialize = "T: Deserialize<'de> + From<f64>"))]
pub struct Vehicle<T = f64> {
    /// Mass of displaced fluid m (kg).
    pub displaced_mass: T,
    /// Uniformly distributed hull mass m_h (kg).
    pub hull_mass: T,
    /// Movable (or equivalent movable) mass mbar (kg).
    pub movable_mass: T,
    /// Added mass along the hull m_f1 (kg).
    pub added_mass_axial: T,
    /// Added mass normal to the hull m_f3 (kg).
    pub added_mass_normal: T,
    /// Pitch inertia J2, body plus added [kg m^2].
    pub pitch_inertia: T,
    /// Vertical offset of the movable mass r_P3 (m) (positive down).
    pub movable_mass_z: T,
    /// Gravitational acceleration g [m/s^2] (default 9.81).
    #[serde(default = "default_gravity")]
    pub gravity: T,
}

fn default_gravity<T: From<f64>>() -> T {
    T::from(9.81)
}

impl Vehicle<f64> {
    /// The report's glider (docs/model.md, "The report's numbers": the Slocum set of Graver 2005).
    pub fn report() -> Self {
        Self {
            displaced_mass: 50.0,
            hull_mass: 40.0,
            movable_mass: 9.0,
            added_mass_axial: 5.0,
            added_mass_normal: 70.0,
            pitch_inertia: 12.0,
            movable_mass_z: 0.05,
            gravity: 9.81,
        }
    }

    /// The parameters in another scalar type.
    pub fn cast<T: Scalar>(&self) -> Vehicle<T> {
        Vehicle {
            displaced_mass: T::from(self.displaced_mass),
            hull_mass: T::from(self.hull_mass),
            movable_mass: T::from(self.movable_mass),
            added_mass_axial: T::from(self.added_mass_axial),
            added_mass_normal: T::from(self.added_mass_normal),
            pitch_inertia: T::from(self.pitch_inertia),
            movable_mass_z: T::from(self.movable_mass_z),
            gravity: T::from(self.gravity),
        }
    }

    /// Neutral ballast m - m_h - mbar (kg): the ballast of a neutrally buoyant glider.
    pub fn neutral_ballast(&self) -> f64 {
        self.displaced_mass - self.hull_mass - self.movable_mass
    }

    /// Checks every field; `file` names the source in errors.
    pub fn validate(&self, file: &str) -> Result<(), ModelError> {
        let positive = [
            ("vehicle.displaced_mass", self.displaced_mass),
            ("vehicle.hull_mass", self.hull_mass),
            ("vehicle.movable_mass", self.movable_mass),
            ("vehicle.pitch_inertia", self.pitch_inertia),
            ("vehicle.gravity", self.gravity),
        ];
        for (field, value) in positive {
            check(file, field, value, value > 0.0, "must be > 0")?;
        }
        for (field, value) in
            [("vehicle.added_mass_axial", self.added_mass_axial), ("vehicle.added_mass_normal", self.added_mass_normal)]
        {
            check(file, field, value, value >= 0.0, "must be >= 0")?;
        }
        check(file, "vehicle.movable_mass_z", self.movable_mass_z, true, "must be finite")?;
        let neutral = self.neutral_ballast();
        check(
            file,
            "vehicle.displaced_mass",
            self.displaced_mass,
            neutral >= 0.0,
            &format!(
                "must be at least hull_mass + movable_mass = {} kg (neutral buoyancy needs the ballast m - m_h - mbar >= 0: displacing less, the glider is heavier than the water it displaces even with no ballast and can never be neutrally buoyant)",
                self.hull_mass + self.movable_mass
            ),
        )
    }
}
