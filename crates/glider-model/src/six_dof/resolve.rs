//! The 3D glider of a vehicle file: the planar `[vehicle]` and `[hydrodynamics]` sections with
//! the lateral properties of the optional `[six_dof]` section, each absent key replaced by its
//! documented default (`m_f2 = m_f3`, the Slocum table's J1, J3, K_beta, K_MR, K_MY, K_p, K_r).
use super::hydro3d::QuadraticHydro3d;
use super::section::{
    DEFAULT_K_BETA, DEFAULT_K_MR, DEFAULT_K_MY, DEFAULT_K_P, DEFAULT_K_R, DEFAULT_ROLL_INERTIA, DEFAULT_YAW_INERTIA,
    SixDofSection, Vehicle3d,
};
use crate::VehicleFile;

impl SixDofSection {
    /// The 3D vehicle and hydrodynamics of a vehicle file, with the defaults filled in.
    pub fn resolve(file: &VehicleFile) -> (Vehicle3d, QuadraticHydro3d) {
        let s = file.six_dof.unwrap_or_default();
        let v = Vehicle3d {
            planar: file.vehicle,
            added_mass_lateral: s.added_mass_lateral.unwrap_or(file.vehicle.added_mass_normal),
            roll_inertia: s.roll_inertia.unwrap_or(DEFAULT_ROLL_INERTIA),
            yaw_inertia: s.yaw_inertia.unwrap_or(DEFAULT_YAW_INERTIA),
        };
        let h = QuadraticHydro3d {
            planar: file.hydrodynamics,
            k_beta: s.k_beta.unwrap_or(DEFAULT_K_BETA),
            k_mr: s.k_mr.unwrap_or(DEFAULT_K_MR),
            k_my: s.k_my.unwrap_or(DEFAULT_K_MY),
            k_p: s.k_p.unwrap_or(DEFAULT_K_P),
            k_r: s.k_r.unwrap_or(DEFAULT_K_R),
        };
        (v, h)
    }
}
