//! Added mass of a Myring hull in the vertical plane, by two methods.
//!
//! **(a) Lamb's prolate spheroid** (Lamb 1932, *Hydrodynamics*, 6th ed., §373, with the table of
//! Lamb 1918, R&M 623; Newman 1977, *Marine Hydrodynamics*, ch. 4; Fossen 2011, *Handbook of
//! Marine Craft Hydrodynamics and Motion Control*). For a spheroid of semi-axes `a > b` and
//! eccentricity `e = sqrt(1 - b^2/a^2)`:
//!
//! ```text
//! alpha0 = 2 (1 - e^2) / e^3 (atanh(e) - e),     beta0 = 1/e^2 - (1 - e^2) / e^3 atanh(e)
//! k1 = alpha0 / (2 - alpha0)  (axial),           k2 = beta0 / (2 - beta0)  (transverse)
//! k' = e^4 (beta0 - alpha0) / ((2 - e^2) [2 e^2 - (2 - e^2)(beta0 - alpha0)])  (rotational)
//! m_f1 = k1 rho V,  m_f3 = k2 rho V,  J_added = k' rho V (a^2 + b^2) / 5
//! ```
//!
//! The hull is replaced by the **equivalent spheroid of the same length and the same volume**
//! (`a = L/2`, `b = sqrt(3 V / (4 pi a))`), so that `rho V` is the hull's own displaced mass.
//! For small `e` the closed forms cancel catastrophically; there the exact series
//! `alpha0 = 2/3 - sum_k 4 e^2k / ((2k+1)(2k+3))`, `beta0 = 2/3 + sum_k 2 e^2k / ((2k+1)(2k+3))`
//! (k >= 1) are used instead.
//!
//! **(b) Strip theory** for a slender body of revolution (Newman 1977, ch. 4; Fossen 2011): each
//! cross-section is a circle with two-dimensional added mass `rho pi r^2`, so
//!
//! ```text
//! m_f3 = ∫ rho pi r^2 dx = rho V,    J_added = ∫ rho pi r^2 (x - x_cb)^2 dx   (about the CB)
//! ```
//!
//! Strip theory has no axial term; its `axial` is Lamb's `k1 rho V` of the equivalent spheroid.
//!
//! **Which feeds the vehicle file.** Strip theory (with Lamb's k1 for the axial term) gives
//! `added_mass_axial`, `added_mass_normal` and the added part of `pitch_inertia`: it uses the
//! actual profile, and about the vehicle's origin (the CB). It neglects the three-dimensional
//! end effects and so overestimates `m_f3` by the factor `1/k2` for a spheroid (about 4 % at
//! L/D = 10); Lamb's numbers are reported next to it as the check.
use crate::hydrostatics::disc_integral;
use crate::quadrature::Quadrature;
use crate::{HullError, Hydrostatics, Myring, Section};
use serde::Serialize;
use std::f64::consts::PI;

/// Lamb's added-mass coefficients of a prolate spheroid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LambCoefficients {
    /// Eccentricity e of the meridian ellipse [-].
    pub eccentricity: f64,
    /// alpha0 [-].
    pub alpha0: f64,
    /// beta0 [-].
    pub beta0: f64,
    /// Axial coefficient k1 [-].
    pub k1: f64,
    /// Transverse coefficient k2 [-].
    pub k2: f64,
    /// Rotational coefficient k' [-].
    pub k_prime: f64,
}

impl LambCoefficients {
    /// From the eccentricity `e` in `[0, 1)` (0 is the sphere: k1 = k2 = 1/2, k' = 0).
    pub fn from_eccentricity(e: f64) -> Result<Self, HullError> {
        crate::error::check("eccentricity e", e, (0.0..1.0).contains(&e), "must be in [0, 1) (a prolate spheroid)")?;
        let e2 = e * e;
        let (alpha0, beta0, diff) = if e <= 0.5 {
            // Exact series, terms ~ e^2k: 40 terms leave < 0.25^40 ~ 1e-24.
            let (mut s_a, mut s_b, mut s_d, mut p) = (0.0, 0.0, 0.0, 1.0);
            for k in 1..=40 {
                p *= e2;
                let q = p / (((2 * k + 1) * (2 * k + 3)) as f64);
                s_a += 4.0 * q;
                s_b += 2.0 * q;
                s_d += 6.0 * q;
            }
            (2.0 / 3.0 - s_a, 2.0 / 3.0 + s_b, s_d)
        } else {
            let at = e.atanh();
            let alpha0 = 2.0 * (1.0 - e2) / (e2 * e) * (at - e);
            let beta0 = 1.0 / e2 - (1.0 - e2) / (e2 * e) * at;
            (alpha0, beta0, beta0 - alpha0)
        };
        let k_prime = if e == 0.0 { 0.0 } else { e2 * e2 * diff / ((2.0 - e2) * (2.0 * e2 - (2.0 - e2) * diff)) };
        Ok(Self { eccentricity: e, alpha0, beta0, k1: alpha0 / (2.0 - alpha0), k2: beta0 / (2.0 - beta0), k_prime })
    }

    /// From the axis ratio length/breadth `a/b >= 1`.
    pub fn from_axis_ratio(ratio: f64) -> Result<Self, HullError> {
        crate::error::check("axis ratio a/b", ratio, ratio >= 1.0, "must be >= 1 (a prolate spheroid)")?;
        Self::from_eccentricity((1.0 - 1.0 / (ratio * ratio)).sqrt())
    }
}

/// The spheroid with the hull's length and volume.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EquivalentSpheroid {
    /// Semi-major axis a = L/2 (m).
    pub semi_major: f64,
    /// Semi-minor axis b = sqrt(3 V / (4 pi a)) (m).
    pub semi_minor: f64,
    /// Lamb's coefficients.
    pub coefficients: LambCoefficients,
}

impl EquivalentSpheroid {
    /// The equivalent spheroid of a hull of length `length` (m) and volume `volume` [m^3];
    /// an error if it is not prolate (only for stubby hulls, L/D below about 1.2).
    pub fn new(length: f64, volume: f64) -> Result<Self, HullError> {
        let a = 0.5 * length;
        let b = (3.0 * volume / (4.0 * PI * a)).sqrt();
        crate::error::check(
            "length L",
            length,
            b <= a,
            &format!(
                "the spheroid of the same length and volume ({volume} m^3) is oblate (b = {b} m > L/2): Lamb's prolate coefficients do not apply"
            ),
        )?;
        Ok(Self { semi_major: a, semi_minor: b, coefficients: LambCoefficients::from_axis_ratio(a / b)? })
    }
}

/// How added masses were obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum AddedMassMethod {
    /// Lamb's coefficients of the equivalent spheroid (same length and volume).
    LambSpheroid,
    /// Strip theory for normal and pitch, Lamb's k1 for the axial term.
    StripTheory,
}

/// Vertical-plane added masses.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AddedMass {
    /// Axial added mass m_f1 (kg).
    pub axial: f64,
    /// Normal (heave) added mass m_f3 (kg).
    pub normal: f64,
    /// Added pitch inertia about the centre of buoyancy [kg m^2].
    pub pitch: f64,
    /// The method.
    pub method: AddedMassMethod,
}

impl AddedMass {
    /// Lamb's prolate spheroid of the same length and volume, in fluid of `density` [kg/m^3].
    pub fn lamb(hull: &Myring, hydro: &Hydrostatics, density: f64) -> Result<Self, HullError> {
        crate::error::positive("density rho", density)?;
        let s = EquivalentSpheroid::new(hull.length(), hydro.volume)?;
        let (k, m) = (s.coefficients, density * hydro.volume);
        Ok(Self {
            axial: k.k1 * m,
            normal: k.k2 * m,
            pitch: k.k_prime * m * (s.semi_major.powi(2) + s.semi_minor.powi(2)) / 5.0,
            method: AddedMassMethod::LambSpheroid,
        })
    }

    /// Strip theory about the centre of buoyancy (axial from Lamb's k1), in fluid of `density`.
    pub fn strip_theory(hull: &Myring, hydro: &Hydrostatics, density: f64, q: &Quadrature) -> Result<Self, HullError> {
        crate::error::positive("density rho", density)?;
        let lamb = Self::lamb(hull, hydro, density)?;
        let x_cb = hydro.x_cb;
        let names = ["nose pitch inertia", "body pitch inertia", "tail pitch inertia"];
        let mut second = 0.0;
        for (s, name) in Section::ALL.into_iter().zip(names) {
            second += disc_integral(hull, s, |x| (x - x_cb) * (x - x_cb), q, name)?.value;
        }
        Ok(Self {
            axial: lamb.axial,
            normal: density * hydro.volume,
            pitch: density * second,
            method: AddedMassMethod::StripTheory,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Lamb (1918, R&M 623; 1932 §373) table: length/breadth, k1, k2, k' (printed to 3 decimals,
    /// ratios rounded to 2 decimals).
    const LAMB_TABLE: [(f64, f64, f64, f64); 12] = [
        (1.00, 0.500, 0.500, 0.000),
        (1.50, 0.305, 0.621, 0.094),
        (2.00, 0.209, 0.702, 0.240),
        (2.51, 0.156, 0.763, 0.367),
        (2.99, 0.122, 0.803, 0.465),
        (3.99, 0.082, 0.860, 0.608),
        (4.99, 0.059, 0.895, 0.701),
        (6.01, 0.045, 0.918, 0.764),
        (6.97, 0.036, 0.933, 0.805),
        (8.01, 0.029, 0.945, 0.840),
        (9.02, 0.024, 0.954, 0.865),
        (9.97, 0.021, 0.960, 0.883),
    ];

    #[test]
    fn lamb_coefficients_reproduce_lambs_table() {
        // Lamb's table was computed by hand in 1918: it differs from the exact formulas by up to
        // 2.2e-3 (k2 at ratio 2.00: 0.7042 exact vs 0.702 printed; k' at 4.99: 0.6991 vs 0.701).
        // Tolerance 2.5e-3 therefore; a wrong formula or a swapped alpha0/beta0 is off by far
        // more (k1 and k2 differ by > 0.3 beyond ratio 1.5).
        for (ratio, k1, k2, kp) in LAMB_TABLE {
            let c = LambCoefficients::from_axis_ratio(ratio).unwrap();
            for (name, ours, table) in [("k1", c.k1, k1), ("k2", c.k2, k2), ("k'", c.k_prime, kp)] {
                assert!((ours - table).abs() <= 2.5e-3, "ratio {ratio}: {name} {ours} vs {table}");
            }
        }
    }

    #[test]
    fn series_and_closed_form_agree_and_satisfy_alpha0_plus_2beta0_equals_2() {
        // At e = 0.5 (where the code switches) both forms are accurate to ~1e-15.
        let e: f64 = 0.5;
        let at = e.atanh();
        let alpha0 = 2.0 * (1.0 - e * e) / e.powi(3) * (at - e);
        let beta0 = 1.0 / (e * e) - (1.0 - e * e) / e.powi(3) * at;
        let c = LambCoefficients::from_eccentricity(e).unwrap();
        assert_relative_eq!(c.alpha0, alpha0, max_relative = 1e-13);
        assert_relative_eq!(c.beta0, beta0, max_relative = 1e-13);
        for e in [0.0, 1e-6, 0.1, 0.5, 0.5000001, 0.9, 0.999] {
            let c = LambCoefficients::from_eccentricity(e).unwrap();
            assert_relative_eq!(c.alpha0 + 2.0 * c.beta0, 2.0, max_relative = 1e-12);
        }
    }

    #[test]
    fn limits_sphere_and_slender_body() {
        let s = LambCoefficients::from_eccentricity(0.0).unwrap();
        assert_relative_eq!(s.k1, 0.5, max_relative = 1e-15);
        assert_relative_eq!(s.k2, 0.5, max_relative = 1e-15);
        assert_eq!(s.k_prime, 0.0);
        // Near-sphere: k' = e^4/6 + O(e^6) (series of the formula).
        let e = 1e-3;
        assert_relative_eq!(
            LambCoefficients::from_eccentricity(e).unwrap().k_prime,
            e.powi(4) / 6.0,
            max_relative = 1e-5
        );
        // Slender limit: k1 -> 0, k2 -> 1, k' -> 1.
        let t = LambCoefficients::from_axis_ratio(1e4).unwrap();
        assert!(t.k1 < 1e-6 && (1.0 - t.k2) < 1e-6 && (1.0 - t.k_prime) < 1e-3, "{t:?}");
        assert!(LambCoefficients::from_eccentricity(1.0).is_err());
    }
}
