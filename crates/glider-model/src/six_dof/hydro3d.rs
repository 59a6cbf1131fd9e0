//! Three-dimensional hydrodynamics of the glider (Leonard & Graver 2001, sec. 2; Graver 2005,
//! ch. 4; Mahmoudian, Geisbert & Woolsey 2010): drag, side force and lift in the current
//! (velocity) frame, and roll, pitch and yaw moments with rate damping,
//!
//! ```text
//! D  = (K_D0 + K_D alpha^2) V^2       SF = K_beta beta V^2        L = (K_L0 + K_L alpha) V^2
//! T1 = K_MR beta V^2                  T2 = (K_M0 + K_M alpha) V^2 T3 = K_MY beta V^2   (current frame)
//! T_body = R_BC(alpha, beta) [T1, T2, T3] + [K_p Omega1, K_q Omega2, K_r Omega3]
//! ```
//!
//! The vertical-plane coefficients are the `[hydrodynamics]` ones (K_q = `k_omega2`, not scaled
//! by V^2, exactly as in the planar model); the lateral ones come from the optional `[six_dof]`
//! section ([`SixDofSection`](super::SixDofSection)). In the plane (beta = 0, Omega1 = Omega3 = 0)
//! this is exactly report eq. 9.
use super::V3;
use crate::{QuadraticHydro, Scalar};

/// Hydrodynamic loads: drag, side force and lift in the current frame (N) and the moment in
/// body components [N m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydroLoads3d<T> {
    /// Drag D, opposite to the velocity (N).
    pub drag: T,
    /// Side force SF along the current frame's e2 (N).
    pub side: T,
    /// Lift L, perpendicular to the velocity in the body's e1-e3 plane (N).
    pub lift: T,
    /// Moment about the centre of buoyancy, body frame [N m].
    pub moment: V3<T>,
}

/// A 3D hydrodynamic model. Implement it for a CFD table, a strip-theory model, ...
pub trait HydrodynamicModel3d<T: Scalar> {
    /// Loads at angle of attack `alpha`, sideslip `beta` (rad), squared speed `speed_sq`
    /// [m^2/s^2] and body angular velocity `omega` [rad/s].
    fn loads(&self, alpha: T, beta: T, speed_sq: T, omega: &V3<T>) -> HydroLoads3d<T>;
}

/// The quadratic 3D model above.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadraticHydro3d<T = f64> {
    /// The vertical-plane coefficients (report eq. 9); `k_omega2` is the pitch damping K_q.
    pub planar: QuadraticHydro<T>,
    /// Side-force slope K_beta [kg/m/rad].
    pub k_beta: T,
    /// Rolling-moment slope K_MR [kg/rad].
    pub k_mr: T,
    /// Yawing-moment slope K_MY [kg/rad].
    pub k_my: T,
    /// Roll damping K_p [N m s/rad].
    pub k_p: T,
    /// Yaw damping K_r [N m s/rad].
    pub k_r: T,
}

impl QuadraticHydro3d<f64> {
    /// The coefficients in another scalar type.
    pub fn cast<T: Scalar>(&self) -> QuadraticHydro3d<T> {
        QuadraticHydro3d {
            planar: self.planar.cast(),
            k_beta: T::from(self.k_beta),
            k_mr: T::from(self.k_mr),
            k_my: T::from(self.k_my),
            k_p: T::from(self.k_p),
            k_r: T::from(self.k_r),
        }
    }

    /// No lateral coefficients at all (a purely planar hydrodynamic model).
    pub fn planar_only(planar: QuadraticHydro) -> Self {
        Self { planar, k_beta: 0.0, k_mr: 0.0, k_my: 0.0, k_p: 0.0, k_r: 0.0 }
    }
}

/// `R_BC(alpha, beta) x`: current-frame components to body components (Leonard & Graver 2001).
pub fn current_to_body<T: Scalar>(sa: T, ca: T, sb: T, cb: T, x: &V3<T>) -> V3<T> {
    [ca * cb * x[0] - ca * sb * x[1] - sa * x[2], sb * x[0] + cb * x[1], sa * cb * x[0] - sa * sb * x[1] + ca * x[2]]
}

impl<T: Scalar> HydrodynamicModel3d<T> for QuadraticHydro3d<T> {
    #[inline]
    fn loads(&self, alpha: T, beta: T, speed_sq: T, omega: &V3<T>) -> HydroLoads3d<T> {
        let p = &self.planar;
        let t_c = [self.k_mr * beta * speed_sq, (p.k_m0 + p.k_m * alpha) * speed_sq, self.k_my * beta * speed_sq];
        let (sa, ca) = alpha.sin_cos();
        let (sb, cb) = beta.sin_cos();
        let t = current_to_body(sa, ca, sb, cb, &t_c);
        HydroLoads3d {
            drag: (p.k_d0 + p.k_d * alpha * alpha) * speed_sq,
            side: self.k_beta * beta * speed_sq,
            lift: (p.k_l0 + p.k_l * alpha) * speed_sq,
            moment: [t[0] + self.k_p * omega[0], t[1] + p.k_omega2 * omega[1], t[2] + self.k_r * omega[2]],
        }
    }
}
