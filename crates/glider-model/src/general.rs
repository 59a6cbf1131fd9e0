//! The general vertical-plane Leonard-Graver glider: movable mass plus variable ballast at the
//! centre of buoyancy, controls `u1 = dPP1/dt`, `u3 = dPP3/dt`, `u4 = dm_b/dt`
//! (Leonard & Graver 2001, vertical-plane equations; docs/model.md, "The general vertical-plane glider").
//!
//! State order: `x, z, theta, Omega2, v1, v3, rP1, rP3, PP1, PP3, m_b`. The pitch equation
//! carries the planar part `-(rP1 PP1 + rP3 PP3) Omega2` of the torque `(Omega x r_P) x P_P`,
//! which the printed journal equations omit; without it a free glider does not conserve its
//! kinetic energy (see the energy test).
use crate::{HydrodynamicModel, Scalar, Vehicle};
use nalgebra::SVector;

/// Number of states of the general model.
pub const NS: usize = 11;

/// Indices into the state vector.
pub mod idx {
    /// Horizontal position x (m).
    pub const X: usize = 0;
    /// Depth z (m) (positive down).
    pub const Z: usize = 1;
    /// Pitch theta (rad).
    pub const THETA: usize = 2;
    /// Pitch rate Omega2 [rad/s].
    pub const OMEGA2: usize = 3;
    /// Body velocity along the hull v1 [m/s].
    pub const V1: usize = 4;
    /// Body velocity normal to the hull v3 [m/s].
    pub const V3: usize = 5;
    /// Movable-mass position rP1 (m).
    pub const RP1: usize = 6;
    /// Movable-mass position rP3 (m).
    pub const RP3: usize = 7;
    /// Movable-mass momentum PP1 [kg m/s].
    pub const PP1: usize = 8;
    /// Movable-mass momentum PP3 [kg m/s].
    pub const PP3: usize = 9;
    /// Variable ballast m_b (kg).
    pub const MB: usize = 10;
}

/// The general glider: vehicle parameters and a hydrodynamic model.
#[derive(Debug, Clone, Copy)]
pub struct GeneralGlider<T, H> {
    /// Mass properties.
    pub vehicle: Vehicle<T>,
    /// Hydrodynamic model.
    pub hydro: H,
}

impl<T: Scalar, H: HydrodynamicModel<T>> GeneralGlider<T, H> {
    /// The right-hand side for the controls `u = [u1, u3, u4]`.
    pub fn rhs(&self, y: &SVector<T, NS>, u: [T; 3]) -> SVector<T, NS> {
        use idx::*;
        let p = &self.vehicle;
        let (theta, om, v1, v3) = (y[THETA], y[OMEGA2], y[V1], y[V3]);
        let (rp1, rp3, pp1, pp3, mb) = (y[RP1], y[RP3], y[PP1], y[PP3], y[MB]);
        let [u1, u3, u4] = u;
        let ms = p.hull_mass + mb;
        let m1 = ms + p.added_mass_axial;
        let m3 = ms + p.added_mass_normal;
        let m0 = ms + p.movable_mass - p.displaced_mass;
        let g = p.gravity;
        let (s, c) = theta.sin_cos();
        let v_sq = v1 * v1 + v3 * v3;
        let v = v_sq.sqrt();
        let alpha = v3.atan2(v1);
        let f = self.hydro.forces(alpha, v_sq, om);
        // sin(alpha) = v3 / V, cos(alpha) = v1 / V.
        let (sa, ca) = (v3 / v, v1 / v);
        let om_dot = ((m3 - m1) * v1 * v3 - (rp1 * pp1 + rp3 * pp3) * om - p.movable_mass * g * (rp1 * c + rp3 * s)
            + f.moment
            - rp3 * u1
            + rp1 * u3)
            / p.pitch_inertia;
        let v1_dot = (-m3 * v3 * om - pp3 * om - m0 * g * s + f.lift * sa - f.drag * ca - u1) / m1;
        let v3_dot = (m1 * v1 * om + pp1 * om + m0 * g * c - f.lift * ca - f.drag * sa - u3) / m3;
        let mut d = SVector::<T, NS>::zeros();
        d[X] = v1 * c + v3 * s;
        d[Z] = -v1 * s + v3 * c;
        d[THETA] = om;
        d[OMEGA2] = om_dot;
        d[V1] = v1_dot;
        d[V3] = v3_dot;
        d[RP1] = pp1 / p.movable_mass - v1 - rp3 * om;
        d[RP3] = pp3 / p.movable_mass - v3 + rp1 * om;
        d[PP1] = u1;
        d[PP3] = u3;
        d[MB] = u4;
        d
    }

    /// Total kinetic energy `1/2 m1 v1^2 + 1/2 m3 v3^2 + 1/2 J2 Omega2^2 + |P_P|^2 / (2 mbar)` (J)
    /// (body and added masses plus the movable mass).
    pub fn kinetic_energy(&self, y: &SVector<T, NS>) -> T {
        use idx::*;
        let p = &self.vehicle;
        let ms = p.hull_mass + y[MB];
        let half = T::from(0.5);
        half * (ms + p.added_mass_axial) * y[V1] * y[V1]
            + half * (ms + p.added_mass_normal) * y[V3] * y[V3]
            + half * p.pitch_inertia * y[OMEGA2] * y[OMEGA2]
            + (y[PP1] * y[PP1] + y[PP3] * y[PP3]) / (T::from(2.0) * p.movable_mass)
    }
}
