//! A steady glide as a report (docs/model.md, "Steady glides"): the glide, the internal-mass
//! configuration that holds it and, for a twin-engine vehicle, the engine fills, in the form
//! the `glider steady --json` output and the Python bindings share.
use crate::steady::{min_glide_angle, steady_glide, twin_fills};
use crate::{GlideSpec, ModelError, VehicleFile};
use serde::Serialize;

/// The steady glide of a vehicle file at a glide-path angle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteadyReport {
    /// Glide-path angle xi (deg), negative descending.
    pub xi_deg: f64,
    /// Angle of attack alpha (deg).
    pub alpha_deg: f64,
    /// Pitch theta (deg).
    pub theta_deg: f64,
    /// Speed V (m/s).
    pub speed: f64,
    /// Body-axis velocity v1 (m/s).
    pub v1: f64,
    /// Body-axis velocity v3 (m/s).
    pub v3: f64,
    /// Excess mass m0 (kg).
    pub excess_mass: f64,
    /// Ballast mass m_b (kg).
    pub ballast_mass: f64,
    /// Movable-mass position r_P1 (m).
    pub rp1: f64,
    /// Movable-mass offset r_P3 (m), from the vehicle file.
    pub rp3: f64,
    /// Movable-mass momentum P_P1 (kg m/s).
    pub pp1: f64,
    /// Movable-mass momentum P_P3 (kg m/s).
    pub pp3: f64,
    /// Shallowest glide-path angle the hydrodynamics allow, in magnitude (deg).
    pub min_glide_angle_deg: f64,
    /// Fore engine fill (kg), with `[ballast]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fore_fill: Option<f64>,
    /// Aft engine fill (kg), with `[ballast]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aft_fill: Option<f64>,
}

impl SteadyReport {
    /// The steady glide of `file` at the glide-path angle `xi_deg` (deg) with the speed or
    /// excess mass `spec`.
    pub fn new(file: &VehicleFile, xi_deg: f64, spec: GlideSpec) -> Result<Self, ModelError> {
        let s = steady_glide(&file.vehicle, &file.hydrodynamics, xi_deg.to_radians(), spec)?;
        let fills = match file.engines()? {
            Some(e) => Some(twin_fills(&file.vehicle, &e, &s)?),
            None => None,
        };
        Ok(Self {
            xi_deg,
            alpha_deg: s.alpha.to_degrees(),
            theta_deg: s.theta.to_degrees(),
            speed: s.speed,
            v1: s.v1,
            v3: s.v3,
            excess_mass: s.excess_mass,
            ballast_mass: s.ballast_mass,
            rp1: s.rp1,
            rp3: file.vehicle.movable_mass_z,
            pp1: s.pp1,
            pp3: s.pp3,
            min_glide_angle_deg: min_glide_angle(&file.hydrodynamics, s.xi.signum()).to_degrees().abs(),
            fore_fill: fills.map(|f| f.0),
            aft_fill: fills.map(|f| f.1),
        })
    }
}
