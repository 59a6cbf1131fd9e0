//! The report's glider: the movable mass replaced by a fore and an aft buoyancy engine
//! (report eqs. 10-12; docs/model.md, "The report's glider").
//!
//! The fills `(m_bf, m_ba)` set the ballast `m_b = m_bf + m_ba` and the equivalent movable mass
//! position `rP1 = (m_bf r_bf + m_ba r_ba) / mbar`. Pumping is slow, so the equivalent mass is
//! taken as rigidly attached at `r_P(t)`: `PP = mbar (v + Omega x r_P)`. Substituting its
//! momentum rate into the general equations gives the symmetric positive-definite system
//! `A [Omega2', v1', v3'] = b`, solved here in closed form by its Schur complement.
use crate::integrate::OdeSystem;
use crate::{HydroForces, HydrodynamicModel, Scalar, Vehicle};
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
    /// The terms of `A [Omega2', v1', v3'] = b` at a state, `b` without its hydrodynamic part
    /// (docs/model.md, "The report's glider"), shared by the forward, the inverse and the linearised dynamics.
    #[inline]
    pub(crate) fn balance(&self, y: &SVector<T, NS>, fills: (T, T)) -> Balance<T> {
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
        // sin(alpha) = v3 / V, cos(alpha) = v1 / V; one reciprocal (divisions of dual numbers
        // are the expensive operation here).
        let inv_v = v_sq.sqrt().recip();
        Balance {
            a11: p.pitch_inertia + mbar * (rp1 * rp1 + rp3 * rp3),
            a12: mbar * rp3,
            a13: -mbar * rp1,
            a22: m1 + mbar,
            a33: m3 + mbar,
            b1: (m3 - m1) * v1 * v3 - (rp1 * pp1 + rp3 * pp3) * om - mbar * g * (rp1 * c + rp3 * s),
            b2: -m3 * v3 * om - pp3 * om - m0 * g * s,
            b3: m1 * v1 * om + pp1 * om + m0 * g * c,
            sa: v3 * inv_v,
            ca: v1 * inv_v,
            v_sq,
            inv_v,
            kinematics: [v1 * c + v3 * s, -v1 * s + v3 * c, om],
            sin_cos_theta: (s, c),
            masses: Masses { mbar, rp1, rp3, m1, m3, m0, g, pp1, pp3 },
        }
    }

    /// The right-hand side for the fills `(m_bf, m_ba)` (kg) (of the scalar type, so that the
    /// fills themselves may carry derivatives with respect to design variables).
    pub fn rhs(&self, y: &SVector<T, NS>, fills: (T, T)) -> SVector<T, NS> {
        let q = self.balance(y, fills);
        let f = self.hydro.forces(y[5].atan2(y[4]), q.v_sq, y[3]);
        let [om_dot, v1_dot, v3_dot] = q.schur().solve(q.b_with(&f));
        let [x_dot, z_dot, theta_dot] = q.kinematics;
        SVector::<T, NS>::from([x_dot, z_dot, theta_dot, om_dot, v1_dot, v3_dot])
    }

    /// The inverse dynamics of the equation-error method (report eqs. 13-14): the lift, drag
    /// and pitching moment `L, D, M_DL` that produce the accelerations
    /// `accel = [Omega2', v1', v3']` at the state `y` with the fills `(m_bf, m_ba)` (kg).
    ///
    /// It uses the same `A` matrix and `b` vector as [`rhs`](Self::rhs) (docs/model.md, "The report's glider"):
    /// the hydrodynamic terms enter `b` linearly, `b1 += M`, `b2 += L sin(alpha) - D cos(alpha)`,
    /// `b3 += -L cos(alpha) - D sin(alpha)`, so with `r = A accel - b(no hydrodynamics)`,
    /// `M = r1`, `L = r2 sin(alpha) - r3 cos(alpha)` and `D = -r2 cos(alpha) - r3 sin(alpha)`.
    /// The hydrodynamic model of `self` is not used (the moment returned is the whole M_DL,
    /// including any K_Omega2 term).
    pub fn inverse_hydro(&self, y: &SVector<T, NS>, fills: (T, T), accel: [T; 3]) -> HydroForces<T> {
        let q = self.balance(y, fills);
        let [om_dot, v1_dot, v3_dot] = accel;
        let r1 = q.a11 * om_dot + q.a12 * v1_dot + q.a13 * v3_dot - q.b1;
        let r2 = q.a12 * om_dot + q.a22 * v1_dot - q.b2;
        let r3 = q.a13 * om_dot + q.a33 * v3_dot - q.b3;
        HydroForces { lift: r2 * q.sa - r3 * q.ca, drag: -r2 * q.ca - r3 * q.sa, moment: r1 }
    }

    /// The ODE system of this glider driven by a source of fills.
    pub fn system<'a, F: FillSource<T>>(&'a self, fills: &'a F) -> TwinSystem<'a, T, H, F> {
        TwinSystem { glider: self, fills }
    }
}

/// The symmetric system `A [Omega2', v1', v3'] = b` at one state, `b` without hydrodynamics.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Balance<T> {
    pub a11: T,
    pub a12: T,
    pub a13: T,
    pub a22: T,
    pub a33: T,
    pub b1: T,
    pub b2: T,
    pub b3: T,
    /// sin(alpha), cos(alpha).
    pub sa: T,
    pub ca: T,
    /// V^2 and 1 / V.
    pub v_sq: T,
    pub inv_v: T,
    /// x', z', theta'.
    pub kinematics: [T; 3],
    /// sin(theta), cos(theta).
    pub sin_cos_theta: (T, T),
    pub masses: Masses<T>,
}

/// `A x = r` solved by the Schur complement of the block diag(a22, a33).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Schur<T> {
    a12: T,
    a13: T,
    i22: T,
    i33: T,
    c12: T,
    c13: T,
    den: T,
}

impl<T: Scalar> Schur<T> {
    /// `A^-1 r`.
    #[inline]
    pub fn solve(&self, r: [T; 3]) -> [T; 3] {
        let om_dot = (r[0] - self.c12 * r[1] - self.c13 * r[2]) / self.den;
        [om_dot, (r[1] - self.a12 * om_dot) * self.i22, (r[2] - self.a13 * om_dot) * self.i33]
    }
}

/// The mass terms of one state: `mbar`, `r_P1`, `r_P3`, `m1`, `m3`, `m0`, `g`, `P_P1`, `P_P3`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Masses<T> {
    pub mbar: T,
    pub rp1: T,
    pub rp3: T,
    pub m1: T,
    pub m3: T,
    pub m0: T,
    pub g: T,
    pub pp1: T,
    pub pp3: T,
}

impl<T: Scalar> Balance<T> {
    /// The hydrodynamic terms of `b`: `[M, L sin(alpha) - D cos(alpha), -L cos(alpha) - D sin(alpha)]`.
    #[inline]
    pub fn hydro_terms(&self, f: &HydroForces<T>) -> [T; 3] {
        [f.moment, f.lift * self.sa - f.drag * self.ca, -f.lift * self.ca - f.drag * self.sa]
    }

    /// The solver of `A x = r`.
    #[inline]
    pub fn schur(&self) -> Schur<T> {
        let (i22, i33) = (self.a22.recip(), self.a33.recip());
        let (c12, c13) = (self.a12 * i22, self.a13 * i33);
        Schur { a12: self.a12, a13: self.a13, i22, i33, c12, c13, den: self.a11 - c12 * self.a12 - c13 * self.a13 }
    }

    /// `b` with the hydrodynamic terms of the forces `f`.
    #[inline]
    pub fn b_with(&self, f: &HydroForces<T>) -> [T; 3] {
        let h = self.hydro_terms(f);
        [self.b1 + h[0], self.b2 + h[1], self.b3 + h[2]]
    }
}

/// Engine fills as functions of time, with the kinks the integrators must stop at.
pub trait FillSource<T> {
    /// Fore and aft fills at `t` (kg).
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

/// Random inputs for the property tests of the twin-engine dynamics.
#[cfg(test)]
pub(crate) mod strategies {
    use super::*;
    use crate::QuadraticHydro;
    use proptest::prelude::*;

    /// The report's glider with random quadratic coefficients (K_Omega2 of either sign: the
    /// algebra, not the physics, is under test), at a random state and random fills.
    pub(crate) fn glider_state()
    -> impl Strategy<Value = (TwinEngineGlider<f64, QuadraticHydro>, SVector<f64, NS>, (f64, f64))> {
        let state = (-1.2f64..1.2, -0.3f64..0.3, 0.05f64..1.0, -0.2f64..0.2);
        let fills = (0.0f64..1.0, 0.0f64..1.0);
        let k = (-5.0f64..5.0, 50.0f64..200.0, 0.5f64..5.0, 0.0f64..50.0, -5.0f64..5.0, -200.0f64..0.0, -5.0f64..5.0);
        (state, fills, k).prop_map(|((theta, om, v1, v3), fills, k)| {
            let hydro = QuadraticHydro { k_l0: k.0, k_l: k.1, k_d0: k.2, k_d: k.3, k_m0: k.4, k_m: k.5, k_omega2: k.6 };
            let engines = TwinEngines::new(0.5, -0.5, 1.0).expect("valid engines");
            let glider = TwinEngineGlider { vehicle: Vehicle::report(), engines, hydro };
            (glider, SVector::<f64, NS>::from([3.0, 7.0, theta, om, v1, v3]), fills)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A fill trajectory as a source of fills: its values, and its kinks (where the
    /// propagation of the sensitivities stops and restarts) are its breakpoints.
    #[test]
    fn a_fill_trajectory_is_a_fill_source() {
        let stages = [(0.0, 0.9, 0.3), (100.0, 0.3, 0.4)].map(|(t_start, fore_cmd, aft_cmd)| ballast_actuator::Stage {
            t_start,
            fore_cmd,
            aft_cmd,
            max_rate: 0.002,
        });
        let schedule = ballast_actuator::Schedule::new(stages.to_vec(), 1.0, "test").unwrap();
        let f = FillTrajectory::new(&schedule, (0.5, 0.4), 250.0).unwrap();
        let kinks = FillSource::<f64>::kinks(&f);
        assert_eq!(kinks, f.breakpoints());
        let by_hand = [0.0, 50.0, 100.0, 150.0, 250.0];
        assert!(kinks.len() == 5 && kinks.iter().zip(by_hand).all(|(a, b)| (a - b).abs() < 1e-12), "{kinks:?}");
        assert_eq!(FillSource::<f64>::fills_at(&f, 25.0), f.fills(25.0));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// rhs with quadratic forces gives accelerations; `inverse_hydro` of those accelerations
        /// gives the forces back (to 1e-10 of the largest force: the 3x3 solve and its inverse
        /// lose a few digits to the O(100) entries of A and b).
        #[test]
        fn inverse_hydro_round_trips((glider, y, (fore, aft)) in strategies::glider_state()) {
            let (hydro, om, v1, v3) = (glider.hydro, y[3], y[4], y[5]);
            let f = glider.rhs(&y, (fore, aft));
            let back = glider.inverse_hydro(&y, (fore, aft), [f[3], f[4], f[5]]);
            let truth = hydro.forces(v3.atan2(v1), v1 * v1 + v3 * v3, om);
            let scale = truth.lift.abs().max(truth.drag.abs()).max(truth.moment.abs()).max(1.0);
            prop_assert!((back.lift - truth.lift).abs() <= 1e-10 * scale, "lift {} vs {}", back.lift, truth.lift);
            prop_assert!((back.drag - truth.drag).abs() <= 1e-10 * scale, "drag {} vs {}", back.drag, truth.drag);
            prop_assert!((back.moment - truth.moment).abs() <= 1e-10 * scale, "moment {} vs {}", back.moment, truth.moment);
        }
    }
}
