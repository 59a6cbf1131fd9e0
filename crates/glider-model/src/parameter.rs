//! Names of the model parameters that sensitivities and identification can act on.
use std::fmt;
use std::str::FromStr;

/// A scalar parameter of the vehicle or of the quadratic hydrodynamic model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Parameter {
    /// K_L0.
    KL0,
    /// K_L.
    KL,
    /// K_D0.
    KD0,
    /// K_D.
    KD,
    /// K_M0.
    KM0,
    /// K_M.
    KM,
    /// K_Omega2 (rotational damping).
    KOmega2,
    /// J2, pitch inertia.
    PitchInertia,
    /// m_f1, axial added mass.
    AddedMassAxial,
    /// m_f3, normal added mass.
    AddedMassNormal,
    /// mbar, movable mass.
    MovableMass,
    /// r_P3, vertical offset of the movable mass.
    MovableMassZ,
    /// m, displaced mass.
    DisplacedMass,
    /// m_h, hull mass.
    HullMass,
}

impl Parameter {
    /// Every parameter, in a fixed order.
    pub const ALL: [Parameter; 14] = [
        Self::KL0,
        Self::KL,
        Self::KD0,
        Self::KD,
        Self::KM0,
        Self::KM,
        Self::KOmega2,
        Self::PitchInertia,
        Self::AddedMassAxial,
        Self::AddedMassNormal,
        Self::MovableMass,
        Self::MovableMassZ,
        Self::DisplacedMass,
        Self::HullMass,
    ];

    /// The six hydrodynamic coefficients of the report, in its order.
    pub const SIX: [Parameter; 6] = [Self::KL0, Self::KL, Self::KD0, Self::KD, Self::KM0, Self::KM];

    /// The key of the parameter in the vehicle file (`k_l0`, `pitch_inertia`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Self::KL0 => "k_l0",
            Self::KL => "k_l",
            Self::KD0 => "k_d0",
            Self::KD => "k_d",
            Self::KM0 => "k_m0",
            Self::KM => "k_m",
            Self::KOmega2 => "k_omega2",
            Self::PitchInertia => "pitch_inertia",
            Self::AddedMassAxial => "added_mass_axial",
            Self::AddedMassNormal => "added_mass_normal",
            Self::MovableMass => "movable_mass",
            Self::MovableMassZ => "movable_mass_z",
            Self::DisplacedMass => "displaced_mass",
            Self::HullMass => "hull_mass",
        }
    }

    /// Whether the parameter belongs to the hydrodynamic model (a K).
    pub fn is_hydrodynamic(self) -> bool {
        matches!(self, Self::KL0 | Self::KL | Self::KD0 | Self::KD | Self::KM0 | Self::KM | Self::KOmega2)
    }
}

impl fmt::Display for Parameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An unknown parameter name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown parameter `{0}` (known: k_l0, k_l, k_d0, k_d, k_m0, k_m, k_omega2, pitch_inertia, added_mass_axial, added_mass_normal, movable_mass, movable_mass_z, displaced_mass, hull_mass)"
)]
pub struct UnknownParameter(pub String);

impl FromStr for Parameter {
    type Err = UnknownParameter;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL.into_iter().find(|p| p.name() == s.trim()).ok_or_else(|| UnknownParameter(s.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for p in Parameter::ALL {
            assert_eq!(p.name().parse::<Parameter>().unwrap(), p);
        }
        assert!("k_x".parse::<Parameter>().is_err());
    }
}
