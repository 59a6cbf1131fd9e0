//! In-situ sea-water density from a CTD's conductivity, temperature and pressure, by TEOS-10
//! (IOC, SCOR and IAPSO 2010, *The international thermodynamic equation of seawater - 2010*;
//! McDougall and Barker 2011, *Getting started with TEOS-10 and the Gibbs Seawater (GSW)
//! Oceanographic Toolbox*):
//!
//! 1. practical salinity from conductivity, PSS-78 with Hill's extension below 2
//!    ([`sp_from_c`], from the `gsw` crate);
//! 2. Absolute Salinity: inside the Baltic Sea by the Baltic formula of Feistel et al.
//!    (2010) ([`sa_from_sp_baltic`]), elsewhere Reference Salinity `S_R = (35.16504/35) S_P`,
//!    i.e. the standard formula with the Absolute-Salinity anomaly `delta S_A` taken as 0
//!    (GSW's global atlas of `delta S_A`, a few MB, is not included: in the open ocean this
//!    leaves S_A low by up to about 0.03 g/kg, typically 0.005 g/kg, and the density low by
//!    about 0.75 times that in kg/m^3) ([`sa_from_sp`]);
//! 3. in-situ density `rho = 1 / (dg/dp)` from TEOS-10's Gibbs function of seawater
//!    ([`rho_t_exact`]), which the `gsw` crate computes internally but does not export.
//!
//! The functions are checked against the GSW check values (`gsw_cv_v3_0`) in the tests.
mod gibbs;

pub use gibbs::gibbs_p;

/// A CTD sample or position outside what the formulas accept.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SeawaterError {
    /// A value out of the range the TEOS-10 functions accept.
    #[error("{name} = {value} {units} is outside {min}..={max}")]
    OutOfRange {
        /// The quantity.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Its units.
        units: &'static str,
        /// Smallest accepted.
        min: f64,
        /// Largest accepted.
        max: f64,
    },
    /// The conductivity ratio gives no practical salinity (negative).
    #[error("conductivity {c_ms_cm} mS/cm at {t_deg_c} degC and {p_dbar} dbar gives no practical salinity")]
    NoSalinity {
        /// Conductivity (mS/cm).
        c_ms_cm: f64,
        /// Temperature (degC).
        t_deg_c: f64,
        /// Pressure (dbar).
        p_dbar: f64,
    },
}

/// Result with [`SeawaterError`].
pub type Result<T> = std::result::Result<T, SeawaterError>;

/// Standard Ocean Reference Salinity `S_SO` (g/kg).
pub const SSO: f64 = 35.16504;
/// `u_PS = S_SO / 35` (g/kg), Reference Salinity per unit of Practical Salinity.
pub const UPS: f64 = SSO / 35.0;

fn check(name: &'static str, value: f64, units: &'static str, min: f64, max: f64) -> Result<f64> {
    if value >= min && value <= max {
        Ok(value)
    } else {
        Err(SeawaterError::OutOfRange { name, value, units, min, max })
    }
}

/// Practical Salinity (PSS-78, unitless) from conductivity `c` (mS/cm), in-situ temperature
/// `t` (degC, ITS-90) and sea pressure `p` (dbar).
pub fn sp_from_c(c: f64, t: f64, p: f64) -> Result<f64> {
    check("conductivity", c, "mS/cm", 0.0, 120.0)?;
    check("temperature", t, "degC", -12.0, 80.0)?;
    check("sea pressure", p, "dbar", -1.5, 12000.0)?;
    match gsw::practical_salinity::sp_from_c(c, t, p) {
        Ok(sp) if sp.is_finite() => Ok(sp),
        _ => Err(SeawaterError::NoSalinity { c_ms_cm: c, t_deg_c: t, p_dbar: p }),
    }
}

/// Whether (`lon`, `lat`) (degrees East, North) lies in the Baltic Sea as GSW draws it: between
/// the western edge through (12.6 E, 50 N), (7 E, 59 N), (26 E, 69 N) and the eastern edge
/// through (45 E, 50 N), (26 E, 69 N).
pub fn in_baltic(lon: f64, lat: f64) -> bool {
    let lon = lon.rem_euclid(360.0);
    if !(7.0 < lon && lon < 45.0 && 50.0 < lat && lat < 69.0) {
        return false;
    }
    let left =
        if lat <= 59.0 { 12.6 + (7.0 - 12.6) * (lat - 50.0) / 9.0 } else { 7.0 + (26.0 - 7.0) * (lat - 59.0) / 10.0 };
    let right = 45.0 + (26.0 - 45.0) * (lat - 50.0) / 19.0;
    left <= lon && lon <= right
}

/// Absolute Salinity (g/kg) in the Baltic Sea from Practical Salinity (Feistel et al. 2010,
/// *Density and absolute salinity of the Baltic Sea 2006-2009*, Ocean Science 6):
/// `S_A = (S_SO - 0.087)/35 S_P + 0.087`. `None` outside the Baltic ([`in_baltic`]).
pub fn sa_from_sp_baltic(sp: f64, lon: f64, lat: f64) -> Option<f64> {
    in_baltic(lon, lat).then(|| (SSO - 0.087) / 35.0 * sp + 0.087)
}

/// Absolute Salinity (g/kg) from Practical Salinity at (`lon`, `lat`): the Baltic formula
/// inside the Baltic, elsewhere `u_PS S_P` (the standard formula with `delta S_A = 0`; see the
/// crate documentation for what that leaves out).
pub fn sa_from_sp(sp: f64, lon: f64, lat: f64) -> Result<f64> {
    check("practical salinity", sp, "", 0.0, 42.0)?;
    check("longitude", lon, "deg", -360.0, 360.0)?;
    check("latitude", lat, "deg", -90.0, 90.0)?;
    Ok(sa_from_sp_baltic(sp, lon, lat).unwrap_or(UPS * sp))
}

/// In-situ density (kg/m^3) from Absolute Salinity `sa` (g/kg), in-situ temperature `t`
/// (degC) and sea pressure `p` (dbar): `1 / g_p` of TEOS-10's Gibbs function (GSW's
/// `gsw_rho_t_exact`).
pub fn rho_t_exact(sa: f64, t: f64, p: f64) -> Result<f64> {
    check("Absolute Salinity", sa, "g/kg", 0.0, 120.0)?;
    check("temperature", t, "degC", -12.0, 80.0)?;
    check("sea pressure", p, "dbar", -1.5, 12000.0)?;
    Ok(1.0 / gibbs_p(sa, t, p))
}

/// In-situ density (kg/m^3) of a CTD sample: conductivity `c` (S/m, as the Slocum CTD logs
/// it), temperature `t` (degC), pressure `p` (bar), at (`lon`, `lat`): practical salinity from
/// `10 c` mS/cm and `10 p` dbar, Absolute Salinity by [`sa_from_sp`], density by
/// [`rho_t_exact`].
pub fn insitu_density_slocum(c_s_m: f64, t: f64, p_bar: f64, lon: f64, lat: f64) -> Result<f64> {
    let sp = sp_from_c(c_s_m * 10.0, t, p_bar * 10.0)?;
    let sa = sa_from_sp(sp, lon, lat)?;
    rho_t_exact(sa, t, p_bar * 10.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn baltic_edges() {
        assert!(in_baltic(15.0, 54.0));
        assert!(in_baltic(20.0, 59.0));
        // The western edge at 54 N is 12.6 - 5.6 * 4/9 = 10.111 E.
        assert!(in_baltic(10.12, 54.0));
        assert!(!in_baltic(10.10, 54.0));
        assert!(!in_baltic(-30.0, 54.0));
        assert!(!in_baltic(15.0, 49.0));
        assert_eq!(sa_from_sp(35.0, -30.0, 54.0).unwrap(), UPS * 35.0);
    }

    #[test]
    fn out_of_range_is_an_error_with_the_range() {
        let e = rho_t_exact(35.0, 95.0, 0.0).unwrap_err();
        assert_eq!(e.to_string(), "temperature = 95 degC is outside -12..=80");
    }
}
