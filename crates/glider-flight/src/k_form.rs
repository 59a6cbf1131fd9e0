//! A calibration in the K form of the dynamic model (report eq. 9): with L = 1/2 rho S U^2 C_L
//! and D = 1/2 rho S U^2 C_D at the reference density rho0,
//!
//! ```text
//! K_L0 = 0,   K_L = 1/2 rho0 S (a_w + a_h),   K_D0 = 1/2 rho0 S C_d0,   K_D = 1/2 rho0 S C_d1
//! ```
//!
//! and the `[hydrodynamics]` section of a vehicle file that carries them.
use super::model::FlightParams;
use std::fmt::Write;

/// The lift and drag coefficients of the dynamic model [kg/m, kg/m/rad, kg/m, kg/m/rad^2].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KForm {
    /// Reference density rho0 (kg/m^3).
    pub rho0: f64,
    /// K_L0 (kg/m) (0: the steady model has no lift at zero angle of attack).
    pub k_l0: f64,
    /// K_L (kg/m/rad).
    pub k_l: f64,
    /// K_D0 (kg/m).
    pub k_d0: f64,
    /// K_D (kg/m/rad^2).
    pub k_d: f64,
}

impl KForm {
    /// The K form of `p` at the reference density `rho0`.
    pub fn from_params(p: &FlightParams, rho0: f64) -> Self {
        let q = 0.5 * rho0 * p.s;
        Self { rho0, k_l0: 0.0, k_l: q * (p.a_w() + p.ah), k_d0: q * p.cd0, k_d: q * p.cd1_value() }
    }

    /// A `[hydrodynamics]` section with these coefficients. The steady-state fit says nothing
    /// about the pitching moment, so `k_m0` and `k_m` are taken from the caller (for example the
    /// vehicle file being updated) and marked as not identified; `k_omega2` is left out
    /// (its default is 0).
    pub fn to_toml_section(&self, k_m0: f64, k_m: f64, origin: &str) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "# {origin}");
        let _ =
            writeln!(s, "# K = 1/2 rho0 S C at rho0 = {} kg/m^3 (steady-state flight-model calibration)", self.rho0);
        let _ = writeln!(s, "[hydrodynamics]");
        let _ = writeln!(s, "k_l0 = {:?}", self.k_l0);
        let _ = writeln!(s, "k_l = {:?}", self.k_l);
        let _ = writeln!(s, "k_d0 = {:?}", self.k_d0);
        let _ = writeln!(s, "k_d = {:?}", self.k_d);
        let _ = writeln!(s, "k_m0 = {k_m0:?}    # not identified by the steady-state fit");
        let _ = writeln!(s, "k_m = {k_m:?}    # not identified by the steady-state fit");
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn k_form_is_half_rho_s_times_the_coefficients() {
        let p = FlightParams { cd1: Some(10.5), ..FlightParams::default() };
        let k = KForm::from_params(&p, 1004.0);
        // 1/2 * 1004 * 0.1 = 50.2 exactly in the model's definition.
        assert!((k.k_d0 - 50.2 * 0.15).abs() < 1e-12);
        assert!((k.k_d - 50.2 * 10.5).abs() < 1e-10);
        assert!((k.k_l - 50.2 * (3.8 + p.a_w())).abs() < 1e-10);
        let text = k.to_toml_section(0.0, -100.0, "test");
        assert!(text.contains("[hydrodynamics]") && text.contains("k_d0 = 7.53") && text.contains("k_m = -100.0"));
    }
}
