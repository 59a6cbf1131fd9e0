//! The optional `[six_dof]` section of the vehicle file: the lateral mass properties and
//! hydrodynamic coefficients the vertical-plane model does not need. Every key is optional;
//! the defaults and their sources are listed on each field and in `docs/six-dof.md`.
use crate::{ModelError, Vehicle};
use serde::{Deserialize, Serialize};

/// `[six_dof]`: lateral properties. `None` means "use the documented default".
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SixDofSection {
    /// Lateral added mass m_f2 (kg). Default: `added_mass_normal` (m_f2 = m_f3, a body of
    /// revolution; the Slocum table of Bhatta 2006 / Mahmoudian et al. 2010 lists 60 kg).
    pub added_mass_lateral: Option<f64>,
    /// Roll inertia J1, body plus added [kg m^2]. Default 4 (Slocum, same table, whose
    /// J2 = 12 kg m^2 is the report's).
    pub roll_inertia: Option<f64>,
    /// Yaw inertia J3, body plus added [kg m^2]. Default 11 (Slocum, same table).
    pub yaw_inertia: Option<f64>,
    /// Side-force slope K_beta [kg/m/rad], <= 0. Default -115.65 (Slocum, same table).
    pub k_beta: Option<f64>,
    /// Rolling-moment slope K_MR [kg/rad]. Default -58.27 (Slocum, same table).
    pub k_mr: Option<f64>,
    /// Yawing-moment slope K_MY [kg/rad]. Default 34.10 (Slocum, same table).
    pub k_my: Option<f64>,
    /// Roll damping K_p [N m s/rad], <= 0. Default -3.1728: the table's V^2-scaled
    /// -19.83 kg s/rad times (0.4 m/s)^2, the report's speed.
    pub k_p: Option<f64>,
    /// Yaw damping K_r [N m s/rad], <= 0. Default -62.288: the table's -389.30 kg s/rad
    /// times (0.4 m/s)^2.
    pub k_r: Option<f64>,
}

/// Default roll inertia J1 [kg m^2].
pub const DEFAULT_ROLL_INERTIA: f64 = 4.0;
/// Default yaw inertia J3 [kg m^2].
pub const DEFAULT_YAW_INERTIA: f64 = 11.0;
/// Default side-force slope K_beta [kg/m/rad].
pub const DEFAULT_K_BETA: f64 = -115.65;
/// Default rolling-moment slope K_MR [kg/rad].
pub const DEFAULT_K_MR: f64 = -58.27;
/// Default yawing-moment slope K_MY [kg/rad].
pub const DEFAULT_K_MY: f64 = 34.10;
/// Default roll damping K_p [N m s/rad].
pub const DEFAULT_K_P: f64 = -19.83 * 0.16;
/// Default yaw damping K_r [N m s/rad].
pub const DEFAULT_K_R: f64 = -389.30 * 0.16;

/// Mass properties of the 3D glider: the planar ones plus m_f2, J1 and J3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vehicle3d<T = f64> {
    /// The vertical-plane properties (m, m_h, mbar, m_f1, m_f3, J2, r_P3, g).
    pub planar: Vehicle<T>,
    /// Lateral added mass m_f2 (kg).
    pub added_mass_lateral: T,
    /// Roll inertia J1 [kg m^2].
    pub roll_inertia: T,
    /// Yaw inertia J3 [kg m^2].
    pub yaw_inertia: T,
}

impl Vehicle3d<f64> {
    /// The parameters in another scalar type.
    pub fn cast<T: crate::Scalar>(&self) -> Vehicle3d<T> {
        Vehicle3d {
            planar: self.planar.cast(),
            added_mass_lateral: T::from(self.added_mass_lateral),
            roll_inertia: T::from(self.roll_inertia),
            yaw_inertia: T::from(self.yaw_inertia),
        }
    }
}

/// A key, its value if present, its range test and the range in words.
type Rule = (&'static str, Option<f64>, fn(f64) -> bool, &'static str);

impl SixDofSection {
    /// Checks every key that is present; `file` names the source in errors.
    pub fn validate(&self, file: &str) -> Result<(), ModelError> {
        let rules: [Rule; 8] = [
            ("six_dof.added_mass_lateral", self.added_mass_lateral, |x| x >= 0.0, "must be >= 0"),
            ("six_dof.roll_inertia", self.roll_inertia, |x| x > 0.0, "must be > 0"),
            ("six_dof.yaw_inertia", self.yaw_inertia, |x| x > 0.0, "must be > 0"),
            ("six_dof.k_beta", self.k_beta, |x| x <= 0.0, "must be <= 0 (the side force opposes the sideslip)"),
            ("six_dof.k_mr", self.k_mr, |_| true, "must be finite"),
            ("six_dof.k_my", self.k_my, |_| true, "must be finite"),
            ("six_dof.k_p", self.k_p, |x| x <= 0.0, "must be <= 0 (damping)"),
            ("six_dof.k_r", self.k_r, |x| x <= 0.0, "must be <= 0 (damping)"),
        ];
        for (field, value, ok, range) in rules {
            if let Some(x) = value
                && !(x.is_finite() && ok(x))
            {
                return Err(ModelError::Invalid { file: file.to_string(), field, value: x, range: range.to_string() });
            }
        }
        Ok(())
    }
}
