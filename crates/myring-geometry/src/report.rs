//! [`HullReport`]: everything `glider hull --json` prints (the `glider hull` interface: `length, fineness,
//! volume, wetted_area, x_cb, added_mass {...}` and, with flow conditions, `reynolds,
//! cf_ittc57, bl_thickness, first_cell_height`).
use crate::added_mass::{AddedMass, AddedMassMethod, EquivalentSpheroid};
use crate::{FlowConditions, HullError, Hydrostatics, IttcNumbers, Myring, Quadrature};
use serde::Serialize;

/// Fluid density used for the added masses when no flow conditions are given: standard
/// seawater, 1025 kg/m^3 **(assumed)**; override with [`HullReport::build`].
pub const DEFAULT_DENSITY: f64 = 1025.0;

/// Added masses of one method.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AddedMassNumbers {
    /// Axial added mass m_f1 (kg).
    pub axial: f64,
    /// Normal added mass m_f3 (kg).
    pub normal: f64,
    /// Added pitch inertia about the CB [kg m^2].
    pub pitch: f64,
}

/// Lamb's equivalent spheroid and its added masses (the check on strip theory).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LambReport {
    /// Axial added mass k1 rho V (kg).
    pub axial: f64,
    /// Normal added mass k2 rho V (kg).
    pub normal: f64,
    /// Added pitch inertia k' rho V (a^2 + b^2)/5 [kg m^2].
    pub pitch: f64,
    /// Semi-minor axis of the spheroid with the hull's length and volume (m).
    pub semi_minor: f64,
    /// k1 [-].
    pub k1: f64,
    /// k2 [-].
    pub k2: f64,
    /// k' [-].
    pub k_prime: f64,
}

/// The `added_mass` object: the numbers for the vehicle file (`method`, `axial`, `normal`,
/// `pitch`) and the other method under `lamb_spheroid`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AddedMassReport {
    /// The method of `axial`, `normal`, `pitch` (`strip-theory`: strip theory, axial from Lamb's k1).
    pub method: AddedMassMethod,
    /// `added_mass_axial` of the vehicle file (kg).
    pub axial: f64,
    /// `added_mass_normal` of the vehicle file (kg).
    pub normal: f64,
    /// Added part of `pitch_inertia` of the vehicle file [kg m^2].
    pub pitch: f64,
    /// Lamb's prolate spheroid of the same length and volume.
    pub lamb_spheroid: LambReport,
}

/// The JSON object of `glider hull`. Optional keys are omitted when absent.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HullReport {
    /// Length L (m).
    pub length: f64,
    /// Fineness ratio L/D [-].
    pub fineness: f64,
    /// Volume [m^3].
    pub volume: f64,
    /// Wetted area [m^2].
    pub wetted_area: f64,
    /// Centre of buoyancy from the nose tip (m).
    pub x_cb: f64,
    /// Density of the added masses and the displaced mass [kg/m^3].
    pub density: f64,
    /// Displaced mass rho V (kg).
    pub displaced_mass: f64,
    /// Added masses.
    pub added_mass: AddedMassReport,
    /// Reynolds number V L / nu.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reynolds: Option<f64>,
    /// ITTC-1957 friction coefficient.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cf_ittc57: Option<f64>,
    /// Boundary-layer thickness 0.035 L Re^(-1/7) (m) (as printed in the CFD paper).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bl_thickness: Option<f64>,
    /// First-cell height for the target y+ (m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_cell_height: Option<f64>,
}

impl HullReport {
    /// The report of `hull`; the density is the flow's, or [`DEFAULT_DENSITY`] without flow.
    pub fn new(hull: &Myring, flow: Option<&FlowConditions>) -> Result<Self, HullError> {
        let density = flow.map_or(DEFAULT_DENSITY, |f| f.density);
        Self::build(hull, density, flow, &Quadrature::default())
    }

    /// The report with an explicit density for the added and displaced masses and explicit
    /// quadrature tolerances.
    pub fn build(
        hull: &Myring,
        density: f64,
        flow: Option<&FlowConditions>,
        quadrature: &Quadrature,
    ) -> Result<Self, HullError> {
        crate::error::positive("density rho", density)?;
        let h = Hydrostatics::with_quadrature(hull, quadrature)?;
        let strip = AddedMass::strip_theory(hull, &h, density, quadrature)?;
        let lamb = AddedMass::lamb(hull, &h, density)?;
        let sph = EquivalentSpheroid::new(hull.length(), h.volume)?;
        let ittc = flow.map(|f| IttcNumbers::new(hull.length(), f)).transpose()?;
        Ok(Self {
            length: hull.length(),
            fineness: hull.fineness(),
            volume: h.volume,
            wetted_area: h.wetted_area,
            x_cb: h.x_cb,
            density,
            displaced_mass: h.displaced_mass(density),
            added_mass: AddedMassReport {
                method: strip.method,
                axial: strip.axial,
                normal: strip.normal,
                pitch: strip.pitch,
                lamb_spheroid: LambReport {
                    axial: lamb.axial,
                    normal: lamb.normal,
                    pitch: lamb.pitch,
                    semi_minor: sph.semi_minor,
                    k1: sph.coefficients.k1,
                    k2: sph.coefficients.k2,
                    k_prime: sph.coefficients.k_prime,
                },
            },
            reynolds: ittc.map(|n| n.reynolds),
            cf_ittc57: ittc.map(|n| n.cf_ittc57),
            bl_thickness: ittc.map(|n| n.bl_thickness),
            first_cell_height: ittc.map(|n| n.first_cell_height),
        })
    }

    /// The added masses that feed the vehicle file (`added_mass_axial`, `added_mass_normal`,
    /// and the added part of `pitch_inertia`).
    pub fn vehicle_added_mass(&self) -> AddedMassNumbers {
        AddedMassNumbers { axial: self.added_mass.axial, normal: self.added_mass.normal, pitch: self.added_mass.pitch }
    }
}
