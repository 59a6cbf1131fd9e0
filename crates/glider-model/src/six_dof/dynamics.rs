//! The Leonard-Graver 3D glider (Leonard & Graver 2001, eqs. 1-10; Graver 2005, ch. 2):
//! a rigid hull with added mass `M = diag(m1, m2, m3)` and inertia `J = diag(J1, J2, J3)`,
//! variable ballast at the centre of buoyancy and a movable mass mbar at `r_P`,
//!
//! ```text
//! J Omega' = (J Omega + r_P x P_P) x Omega + M v x v + (Omega x r_P) x P_P
//!            + mbar g r_P x (R^T e3) + T_hydro - r_P x u
//! M v'     = (M v + P_P) x Omega + m0 g R^T e3 + F_hydro - u
//! r_P'     = P_P / mbar - v - Omega x r_P,     P_P' = u,     m_b' = u4
//! ```
//!
//! with `m_i = m_h + m_b + m_fi`, `m0 = m_h + m_b + mbar - m` and `F_hydro = R_BC (-D, SF, -L)`.
//! The CFD paper's eq. (16) is Fossen's rigid-body form with a CG offset (x_g, z_g); the movable mass
//! plays that role here. [`GeneralGlider3d`] is the full model with the internal force `u` as
//! input; [`TwinGlider3d`] is the report's twin-engine glider, whose equivalent movable mass is
//! rigidly attached at `r_P = (rP1(fills), rP2, rP3)` as in the planar `twin` module
//! (`P_P = mbar (v + Omega x r_P)`), giving the symmetric positive-definite system
//!
//! ```text
//! [ J - mbar S(r_P)^2   mbar S(r_P)  ] [Omega']   [ b_Omega ]
//! [ -mbar S(r_P)        M + mbar I   ] [v'    ] = [ b_v     ]
//! ```
//!
//! In the vertical plane (`phi = psi = 0`, `v2 = Omega1 = Omega3 = 0`, `rP2 = 0`) every lateral
//! term is an exact zero, and the remaining 3x3 block is the planar system of `twin`.
use super::hydro3d::HydrodynamicModel3d;
use super::kinematics::Attitude;
use super::{V3, Vehicle3d, add, cross, dot, scale};
use crate::Scalar;
use crate::integrate::OdeSystem;
use crate::twin::FillSource;
use ballast_actuator::TwinEngines;
use nalgebra::SVector;

/// Body-frame accelerations `(Omega', v')` [rad/s^2, m/s^2].
pub type Accelerations<T> = (V3<T>, V3<T>);

/// The loads of the 3D model that do not involve the internal force `u`: the right-hand
/// sides `b_Omega` and `b_v` above.
fn brackets<T: Scalar, H: HydrodynamicModel3d<T>>(
    vehicle: &Vehicle3d<T>,
    hydro: &H,
    down: &V3<T>,
    om: &V3<T>,
    v: &V3<T>,
    rp: &V3<T>,
    pp: &V3<T>,
    mb: T,
) -> (V3<T>, V3<T>) {
    let p = &vehicle.planar;
    let ms = p.hull_mass + mb;
    let mm = [ms + p.added_mass_axial, ms + vehicle.added_mass_lateral, ms + p.added_mass_normal];
    let jj = [vehicle.roll_inertia, p.pitch_inertia, vehicle.yaw_inertia];
    let m0 = ms + p.movable_mass - p.displaced_mass;
    let g = p.gravity;
    let mv = [mm[0] * v[0], mm[1] * v[1], mm[2] * v[2]];
    let jo = [jj[0] * om[0], jj[1] * om[1], jj[2] * om[2]];
    // Angles of attack and sideslip: v = V (cos a cos b, sin b, sin a cos b).
    let v_xz_sq = v[0] * v[0] + v[2] * v[2];
    let v_xz = v_xz_sq.sqrt();
    let v_sq = v_xz_sq + v[1] * v[1];
    let speed = v_sq.sqrt();
    let alpha = v[2].atan2(v[0]);
    let beta = v[1].atan2(v_xz);
    let f = hydro.loads(alpha, beta, v_sq, om);
    let (sa, ca) = (v[2] / v_xz, v[0] / v_xz);
    let (sb, cb) = (v[1] / speed, v_xz / speed);
    let fh = [
        -f.drag * ca * cb - f.side * ca * sb + f.lift * sa,
        -f.drag * sb + f.side * cb,
        -f.drag * sa * cb - f.side * sa * sb - f.lift * ca,
    ];
    let b_om = add(
        &add(&cross(&add(&jo, &cross(rp, pp)), om), &cross(&mv, v)),
        &add(&cross(&cross(om, rp), pp), &add(&scale(p.movable_mass * g, &cross(rp, down)), &f.moment)),
    );
    let b_v = add(&cross(&add(&mv, pp), om), &add(&scale(m0 * g, down), &fh));
    (b_om, b_v)
}

/// The general 3D glider with movable-mass force `u` and ballast rate `u4` as inputs.
///
/// State: `[x, y, z | attitude (A::DIM) | Omega | v | r_P | P_P | m_b]`, `N = 16 + A::DIM`.
#[derive(Debug, Clone, Copy)]
pub struct GeneralGlider3d<T, H> {
    /// Mass properties.
    pub vehicle: Vehicle3d<T>,
    /// Hydrodynamic model.
    pub hydro: H,
}

impl<T: Scalar, H: HydrodynamicModel3d<T>> GeneralGlider3d<T, H> {
    /// The right-hand side for the controls `u` (N) and `u4` [kg/s].
    #[track_caller]
    pub fn rhs<A: Attitude<T>, const N: usize>(&self, y: &SVector<T, N>, u: V3<T>, u4: T) -> SVector<T, N> {
        assert_eq!(N, 16 + A::DIM, "state length of the general 3D glider");
        let s = y.as_slice();
        let d = A::DIM;
        let att = A::read(&s[3..]);
        let r = att.rotation();
        let at = |k: usize| [s[k], s[k + 1], s[k + 2]];
        let (om, v, rp, pp, mb) = (at(3 + d), at(6 + d), at(9 + d), at(12 + d), s[15 + d]);
        let down = [r[2][0], r[2][1], r[2][2]];
        let (b_om, b_v) = brackets(&self.vehicle, &self.hydro, &down, &om, &v, &rp, &pp, mb);
        let p = &self.vehicle.planar;
        let ms = p.hull_mass + mb;
        let mm = [ms + p.added_mass_axial, ms + self.vehicle.added_mass_lateral, ms + p.added_mass_normal];
        let jj = [self.vehicle.roll_inertia, p.pitch_inertia, self.vehicle.yaw_inertia];
        let ru = cross(&rp, &u);
        let mut out = SVector::<T, N>::zeros();
        let o = out.as_mut_slice();
        for i in 0..3 {
            o[i] = r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2];
        }
        att.rates(&om, &mut o[3..3 + d]);
        let orp = cross(&om, &rp);
        for i in 0..3 {
            o[3 + d + i] = (b_om[i] - ru[i]) / jj[i];
            o[6 + d + i] = (b_v[i] - u[i]) / mm[i];
            o[9 + d + i] = pp[i] / p.movable_mass - v[i] - orp[i];
            o[12 + d + i] = u[i];
        }
        o[15 + d] = u4;
        out
    }

    /// Kinetic energy `1/2 v^T M v + 1/2 Omega^T J Omega + |P_P|^2 / (2 mbar)` (J).
    pub fn kinetic_energy<A: Attitude<T>, const N: usize>(&self, y: &SVector<T, N>) -> T {
        let s = y.as_slice();
        let d = A::DIM;
        let p = &self.vehicle.planar;
        let ms = p.hull_mass + s[15 + d];
        let mm = [ms + p.added_mass_axial, ms + self.vehicle.added_mass_lateral, ms + p.added_mass_normal];
        let jj = [self.vehicle.roll_inertia, p.pitch_inertia, self.vehicle.yaw_inertia];
        let half = T::from(0.5);
        let mut e = T::from(0.0);
        for i in 0..3 {
            e += half * (mm[i] * s[6 + d + i] * s[6 + d + i] + jj[i] * s[3 + d + i] * s[3 + d + i])
                + s[12 + d + i] * s[12 + d + i] / (T::from(2.0) * p.movable_mass);
        }
        e
    }
}

/// The report's twin-engine glider in 3D, with a lateral offset `rp2` of the equivalent
/// movable mass as the roll input.
///
/// State: `[x, y, z | attitude (A::DIM) | Omega | v]`, `N = 9 + A::DIM` (12 with Euler angles,
/// 13 with a quaternion).
#[derive(Debug, Clone, Copy)]
pub struct TwinGlider3d<T, H> {
    /// Mass properties (`planar.movable_mass` is the equivalent movable mass mbar).
    pub vehicle: Vehicle3d<T>,
    /// Engine positions and capacity.
    pub engines: TwinEngines,
    /// Hydrodynamic model.
    pub hydro: H,
    /// Lateral offset of the equivalent movable mass rP2 (m) (starboard positive).
    pub rp2: T,
}

impl<T: Scalar, H: HydrodynamicModel3d<T>> TwinGlider3d<T, H> {
    /// The movable-mass position `r_P` and the ballast `m_b` for the fills.
    pub fn mass_position(&self, fills: (T, T)) -> (V3<T>, T) {
        let p = &self.vehicle.planar;
        let eq = self.engines.equivalent(fills.0, fills.1, p.movable_mass);
        ([eq.rp1, self.rp2, p.movable_mass_z], eq.ballast)
    }

    /// Body accelerations for the gravity direction `down = R^T e3`, the body rates `om` and
    /// velocity `v`, and the fills (kg).
    pub fn accelerations(&self, down: &V3<T>, om: &V3<T>, v: &V3<T>, fills: (T, T)) -> Accelerations<T> {
        let p = &self.vehicle.planar;
        let mbar = p.movable_mass;
        let (rp, mb) = self.mass_position(fills);
        let pp = scale(mbar, &add(v, &cross(om, &rp)));
        let (b_om, b_v) = brackets(&self.vehicle, &self.hydro, down, om, v, &rp, &pp, mb);
        let ms = p.hull_mass + mb;
        let mm = [ms + p.added_mass_axial, ms + self.vehicle.added_mass_lateral, ms + p.added_mass_normal];
        let jj = [self.vehicle.roll_inertia, p.pitch_inertia, self.vehicle.yaw_inertia];
        // A = [[J - mbar S(r)^2, mbar S(r)], [-mbar S(r), M + mbar I]], S(r)^2 = r r^T - |r|^2 I.
        let r2 = dot(&rp, &rp);
        let s = [[T::from(0.0), -rp[2], rp[1]], [rp[2], T::from(0.0), -rp[0]], [-rp[1], rp[0], T::from(0.0)]];
        let mut a = [[T::from(0.0); 6]; 6];
        for i in 0..3 {
            for j in 0..3 {
                let delta = if i == j { T::from(1.0) } else { T::from(0.0) };
                a[i][j] = mbar * (delta * r2 - rp[i] * rp[j]) + delta * jj[i];
                a[i][3 + j] = mbar * s[i][j];
                a[3 + i][j] = -mbar * s[i][j];
                a[3 + i][3 + j] = delta * (mm[i] + mbar);
            }
        }
        let x = solve6(a, [b_om[0], b_om[1], b_om[2], b_v[0], b_v[1], b_v[2]]);
        ([x[0], x[1], x[2]], [x[3], x[4], x[5]])
    }

    /// The right-hand side for the fills `(m_bf, m_ba)` (kg).
    #[track_caller]
    pub fn rhs<A: Attitude<T>, const N: usize>(&self, y: &SVector<T, N>, fills: (T, T)) -> SVector<T, N> {
        assert_eq!(N, 9 + A::DIM, "state length of the 3D twin-engine glider");
        let s = y.as_slice();
        let d = A::DIM;
        let att = A::read(&s[3..]);
        let r = att.rotation();
        let om = [s[3 + d], s[4 + d], s[5 + d]];
        let v = [s[6 + d], s[7 + d], s[8 + d]];
        let (om_dot, v_dot) = self.accelerations(&att.down_in_body(), &om, &v, fills);
        let mut out = SVector::<T, N>::zeros();
        let o = out.as_mut_slice();
        for i in 0..3 {
            o[i] = r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2];
            o[3 + d + i] = om_dot[i];
            o[6 + d + i] = v_dot[i];
        }
        att.rates(&om, &mut o[3..3 + d]);
        out
    }

    /// Kinetic energy `1/2 v^T M v + 1/2 Omega^T J Omega + |P_P|^2 / (2 mbar)` with
    /// `P_P = mbar (v + Omega x r_P)` (J).
    pub fn kinetic_energy(&self, om: &V3<T>, v: &V3<T>, fills: (T, T)) -> T {
        let p = &self.vehicle.planar;
        let (rp, mb) = self.mass_position(fills);
        let ms = p.hull_mass + mb;
        let mm = [ms + p.added_mass_axial, ms + self.vehicle.added_mass_lateral, ms + p.added_mass_normal];
        let jj = [self.vehicle.roll_inertia, p.pitch_inertia, self.vehicle.yaw_inertia];
        let w = add(v, &cross(om, &rp));
        let half = T::from(0.5);
        let mut e = half * p.movable_mass * dot(&w, &w);
        for i in 0..3 {
            e += half * (mm[i] * v[i] * v[i] + jj[i] * om[i] * om[i]);
        }
        e
    }

    /// The ODE system of this glider driven by a source of fills, with attitude `A` and
    /// `N = 9 + A::DIM` states.
    pub fn system<'a, A: Attitude<T>, F: FillSource<T>>(&'a self, fills: &'a F) -> TwinSystem3d<'a, T, H, F, A> {
        TwinSystem3d { glider: self, fills, _attitude: std::marker::PhantomData }
    }
}

/// Gaussian elimination without pivoting for the symmetric positive-definite 6x6 system (its
/// pivots are positive). Exact zeros in the coupling stay exact zeros.
fn solve6<T: Scalar>(mut a: [[T; 6]; 6], mut b: [T; 6]) -> [T; 6] {
    for k in 0..6 {
        let inv = a[k][k].recip();
        for i in k + 1..6 {
            let f = a[i][k] * inv;
            for j in k..6 {
                let akj = a[k][j];
                a[i][j] -= f * akj;
            }
            let bk = b[k];
            b[i] -= f * bk;
        }
    }
    let mut x = [T::from(0.0); 6];
    for k in (0..6).rev() {
        let mut s = b[k];
        for j in k + 1..6 {
            s -= a[k][j] * x[j];
        }
        x[k] = s / a[k][k];
    }
    x
}

/// A 3D twin-engine glider driven by a source of fills, as an [`OdeSystem`].
#[derive(Debug, Clone, Copy)]
pub struct TwinSystem3d<'a, T, H, F, A> {
    glider: &'a TwinGlider3d<T, H>,
    fills: &'a F,
    _attitude: std::marker::PhantomData<A>,
}

impl<T: Scalar, H: HydrodynamicModel3d<T>, F: FillSource<T>, A: Attitude<T>, const N: usize> OdeSystem<T, N>
    for TwinSystem3d<'_, T, H, F, A>
{
    #[inline]
    fn rhs(&self, t: f64, y: &SVector<T, N>) -> SVector<T, N> {
        self.glider.rhs::<A, N>(y, self.fills.fills_at(t))
    }
}
