//! The report's glider: the movable mass replaced by a fore and an aft buoyancy engine
//! (report eqs. 10-12; MODEL.md section 4).
//!
//! The fills `(m_bf, m_ba)` set the ballast `m_b = m_bf + m_ba` and the equivalent movable mass
//! position `rP1 = (m_bf r_bf + m_ba r_ba) / mbar`. Pumping is slow, so the equivalent mass is
//! taken as rigidly attached at `r_P(t)`: `PP = mbar (v + Omega x r_P)`. Substituting its
//! momentum rate into the general equations gives the symmetric positive-definite system
//! `A [Omega2', v1', v3'] = b`, solved here in closed form by its Schur complement.
use crate::integrate::OdeSystem;
use crate::{HydrodynamicModel, Scalar, Vehicle};
use ballast_actuator::{FillTrajectory, TwinEngines};
use nalgebra::SVector;

/// Number of states: `x, z, theta, Omega2, v1, v3`.
pub const NS: usize = 6;

/// The twin-engine glider.
#[derive(Debug, Clone, Copy)]
pub struct TwinEngineGlider<T, H> {
    /// Mass properties (`movable_mass` is the equivalent movable mass mbar).
    pub vehicle: Vehicle<T>,
    /// Engine positions and capacity.
    pub engines: TwinEngines,
    /// Hydrodynamic model.
    pub hydro: H,
}

impl<T: Scalar, H: HydrodynamicModel<T>> TwinEngineGlider<T, H> {
    /// The right-hand side for the fills `(m_bf, m_ba)` [kg] (of the scalar type, so that the
    /// fills themselves may carry derivatives with respect to design variables).
    pub fn rhs(&self, y: &SVector<T, NS>, fills: (T, T)) -> SVector<T, NS> {
        let p = &self.vehicle;
        let (theta, om, v1, v3) = (y[2], y[3], y[4], y[5]);
        let mbar = p.movable_mass;
        let eq = self.engines.equivalent(fills.0, fills.1, mbar);
        let (mb, rp1, rp3) = (eq.ballast, eq.rp1, p.movable_mass_z);
        let ms = p.hull_mass + mb;
        let m1 = ms + p.added_mass_axial;
        let m3 = ms + p.added_mass_normal;
        let m0 = ms + mbar - p.displaced_mass;
        let g = p.gravity;
        let pp1 = mbar * (v1 + rp3 * om);
        let pp3 = mbar * (v3 - rp1 * om);
        let (s, c) = theta.sin_cos();
        let v_sq = v1 * v1 + v3 * v3;
        let v = v_sq.sqrt();
        let alpha = v3.atan2(v1);
        let f = self.hydro.forces(alpha, v_sq, om);
        // sin(alpha) = v3 / V, cos(alpha) = v1 / V; reciprocals once (divisions of dual
        // numbers are the expensive operation here).
        let inv_v = v.recip();
        let (sa, ca) = (v3 * inv_v, v1 * inv_v);
        let b1 = (m3 - m1) * v1 * v3 - (rp1 * pp1 + rp3 * pp3) * om - mbar * g * (rp1 * c + rp3 * s) + f.moment;
        let b2 = -m3 * v3 * om - pp3 * om - m0 * g * s + f.lift * sa - f.drag * ca;
        let b3 = m1 * v1 * om + pp1 * om + m0 * g * c - f.lift * ca - f.drag * sa;
        let a11 = p.pitch_inertia + mbar * (rp1 * rp1 + rp3 * rp3);
        let a12 = mbar * rp3;
        let a13 = -mbar * rp1;
        let i22 = (m1 + mbar).recip();
        let i33 = (m3 + mbar).recip();
        let (c12, c13) = (a12 * i22, a13 * i33);
        let om_dot = (b1 - c12 * b2 - c13 * b3) / (a11 - c12 * a12 - c13 * a13);
        let v1_dot = (b2 - a12 * om_dot) * i22;
        let v3_dot = (b3 - a13 * om_dot) * i33;
        SVector::<T, NS>::from([v1 * c + v3 * s, -v1 * s + v3 * c, om, om_dot, v1_dot, v3_dot])
    }

    /// The ODE system of this glider driven by a source of fills.
    pub fn system<'a, F: FillSource<T>>(&'a self, fills: &'a F) -> TwinSystem<'a, T, H, F> {
        TwinSystem { glider: self, fills }
    }
}

/// Engine fills as functions of time, with the kinks the integrators must stop at.
pub trait FillSource<T> {
    /// Fore and aft fills at `t` [kg].
    fn fills_at(&self, t: f64) -> (T, T);
    /// The kinks, increasing.
    fn kinks(&self) -> Vec<f64>;
}

impl<T: Scalar> FillSource<T> for FillTrajectory {
    #[inline]
    fn fills_at(&self, t: f64) -> (T, T) {
        let (f, a) = self.fills(t);
        (T::from(f), T::from(a))
    }
    fn kinks(&self) -> Vec<f64> {
        self.breakpoints()
    }
}

/// A twin-engine glider driven by a source of fills, as an [`OdeSystem`].
#[derive(Debug, Clone, Copy)]
pub struct TwinSystem<'a, T, H, F> {
    glider: &'a TwinEngineGlider<T, H>,
    fills: &'a F,
}

impl<T: Scalar, H: HydrodynamicModel<T>, F: FillSource<T>> OdeSystem<T, NS> for TwinSystem<'_, T, H, F> {
    #[inline]
    fn rhs(&self, t: f64, y: &SVector<T, NS>) -> SVector<T, NS> {
        self.glider.rhs(y, self.fills.fills_at(t))
    }
}
