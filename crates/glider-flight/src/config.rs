//! The settings of a calibration and their checks.
use super::FlightError;
use super::model::{FlightParam, FlightParams};

/// The settings of a calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct FitConfig {
    /// Parameters to fit (a subset of [`FlightParam::FITTABLE`], no repeats).
    pub fit: Vec<FlightParam>,
    /// Fixed values and starting values of the fitted ones.
    pub initial: FlightParams,
    /// Depth window (m) (pressure in dbar taken as metres), inclusive at both ends. Samples
    /// whose dh/dt is undefined (repeated time stamps on both sides) are left out as well.
    pub min_depth: f64,
    /// Upper end of the depth window (m).
    pub max_depth: f64,
    /// Density converting pressure into depth for dh/dt (kg/m^3) (gliderflight's rho0).
    pub rho0: f64,
    /// Weight of the speed-through-water residuals against the vertical-speed ones (`None`:
    /// vertical speed only).
    pub adcp_weight: Option<f64>,
    /// Iteration limit of Levenberg-Marquardt.
    pub max_iterations: usize,
}

impl FitConfig {
    /// The settings of the published comet fit: C_d0 and m_g, a_h = 3.8, C_d1 = 10.5, 10-35 m,
    /// rho0 = 1004, from C_d0 = 0.15, m_g = 70 kg, V_g = 70/1004 m^3.
    pub fn comet_reference() -> Self {
        let initial = FlightParams { cd1: Some(10.5), ..FlightParams::default() };
        Self {
            fit: vec![FlightParam::Cd0, FlightParam::Mg],
            initial,
            min_depth: 10.0,
            max_depth: 35.0,
            rho0: 1004.0,
            adcp_weight: None,
            max_iterations: 100,
        }
    }
}

/// Checks the settings (`per`: the per-segment constant, if any).
pub(super) fn check_config(config: &FitConfig, per: Option<FlightParam>) -> Result<(), FlightError> {
    if config.fit.is_empty() && per.is_none() {
        return Err(FlightError::NothingToFit);
    }
    for (k, q) in config.fit.iter().chain(per.as_ref()).enumerate() {
        if !q.is_fittable() {
            return Err(FlightError::NotFittable { name: q.name() });
        }
        if config.fit[..k.min(config.fit.len())].contains(q) {
            return Err(FlightError::Repeated { name: q.name() });
        }
    }
    let window_ok = config.min_depth.is_finite() && config.max_depth.is_finite() && config.min_depth < config.max_depth;
    if !window_ok {
        return Err(FlightError::BadWindow { min: config.min_depth, max: config.max_depth });
    }
    if !(config.rho0.is_finite() && config.rho0 > 0.0) {
        return Err(FlightError::InvalidValue { name: "rho0", value: config.rho0, range: "> 0 kg/m^3" });
    }
    if let Some(w) = config.adcp_weight
        && !(w.is_finite() && w > 0.0)
    {
        return Err(FlightError::InvalidValue { name: "adcp_weight", value: w, range: "> 0" });
    }
    Ok(())
}
