//! Where each [`Parameter`] lives in a (vehicle, hydrodynamics) pair: the field of
//! [`Vehicle`] or [`QuadraticHydro`] that a sensitivity or an identification perturbs.
use crate::{Parameter, QuadraticHydro, Vehicle};

impl Parameter {
    /// The parameter's slot in a (vehicle, hydrodynamics) pair.
    pub fn slot<'a, T>(self, vehicle: &'a mut Vehicle<T>, hydro: &'a mut QuadraticHydro<T>) -> &'a mut T {
        match self {
            Self::KL0 => &mut hydro.k_l0,
            Self::KL => &mut hydro.k_l,
            Self::KD0 => &mut hydro.k_d0,
            Self::KD => &mut hydro.k_d,
            Self::KM0 => &mut hydro.k_m0,
            Self::KM => &mut hydro.k_m,
            Self::KOmega2 => &mut hydro.k_omega2,
            Self::PitchInertia => &mut vehicle.pitch_inertia,
            Self::AddedMassAxial => &mut vehicle.added_mass_axial,
            Self::AddedMassNormal => &mut vehicle.added_mass_normal,
            Self::MovableMass => &mut vehicle.movable_mass,
            Self::MovableMassZ => &mut vehicle.movable_mass_z,
            Self::DisplacedMass => &mut vehicle.displaced_mass,
            Self::HullMass => &mut vehicle.hull_mass,
        }
    }

    /// The parameter's value in a (vehicle, hydrodynamics) pair.
    pub fn get<T: Copy>(self, vehicle: &Vehicle<T>, hydro: &QuadraticHydro<T>) -> T {
        let (mut v, mut h) = (*vehicle, *hydro);
        *self.slot(&mut v, &mut h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_are_distinct() {
        let (mut v, mut h) = (Vehicle::report(), QuadraticHydro::report());
        for (i, p) in Parameter::ALL.into_iter().enumerate() {
            *p.slot(&mut v, &mut h) = 1000.0 + i as f64;
        }
        for (i, p) in Parameter::ALL.into_iter().enumerate() {
            assert_eq!(p.get(&v, &h), 1000.0 + i as f64);
        }
    }
}
