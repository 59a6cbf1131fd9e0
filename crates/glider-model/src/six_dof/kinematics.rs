//! Attitude kinematics of the 6-DOF glider behind one trait: zyx Euler angles (Fossen 2011,
//! eqs. 2.18 and 2.28-2.29) and a unit quaternion (Fossen 2011, eqs. 2.62-2.65) for attitudes
//! near theta = +-90 deg, where the Euler-angle rate transformation is singular.
//!
//! Frames: inertial x north/horizontal, y to starboard, z **down** (NED, as the planar model);
//! body e1 forward, e2 starboard, e3 down. `R` maps body to inertial components:
//! `p_dot = R v`.
//!
//! **Erratum (the CFD paper "CFD approach to modelling hydrodynamic characteristics of underwater glider", eq. 15).** The printed kinematics have typos: the U terms of x_dot and
//! y_dot carry `cos(phi)` instead of `cos(theta)`, the W term of x_dot reads
//! `cos(psi) sin(theta) sin(phi)` instead of `cos(psi) sin(theta) cos(phi)`, the W term of
//! z_dot reads `cos(theta) sin(phi)` instead of `cos(theta) cos(phi)`, and phi_dot has
//! `- R cos(phi) tan(theta)` instead of `+`. The printed matrix is not orthonormal; the
//! standard `R_zyx` and `T(phi, theta)` below are used instead (and tested: orthonormal,
//! det +1, `R^-1 = R^T`).
use super::{M3, V3};
use crate::Scalar;

/// An attitude parameterisation: its rotation matrix and its kinematic differential equation.
pub trait Attitude<T: Scalar>: Sized + Copy {
    /// Number of parameters (3 Euler angles, 4 quaternion components).
    const DIM: usize;
    /// Reads the parameters from `s[..DIM]`.
    fn read(s: &[T]) -> Self;
    /// Writes the parameters into `out[..DIM]`.
    fn write(&self, out: &mut [T]);
    /// Rotation matrix body -> inertial.
    fn rotation(&self) -> M3<T>;
    /// Time derivative of the parameters for the body angular velocity `omega` [rad/s],
    /// written into `out[..DIM]`.
    fn rates(&self, omega: &V3<T>, out: &mut [T]);
    /// The equivalent zyx Euler angles.
    fn euler(&self) -> EulerZyx<T>;
    /// The inertial vertical (down) in body components, `R^T e3` (gravity direction).
    fn down_in_body(&self) -> V3<T> {
        let r = self.rotation();
        [r[2][0], r[2][1], r[2][2]]
    }
}

/// zyx Euler angles: roll phi, pitch theta (nose up positive), heading psi (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerZyx<T> {
    /// Roll phi (rad) (starboard wing down positive).
    pub phi: T,
    /// Pitch theta (rad) (nose up positive, as in the planar model).
    pub theta: T,
    /// Heading psi (rad) (from x toward y).
    pub psi: T,
}

impl<T: Scalar> EulerZyx<T> {
    /// The angle-rate transformation `T(phi, theta)`: `[phi', theta', psi'] = T Omega`
    /// (singular at theta = +-90 deg).
    pub fn rate_matrix(&self) -> M3<T> {
        let (sp, cp) = self.phi.sin_cos();
        let (st, ct) = self.theta.sin_cos();
        let (o, l) = (T::from(0.0), T::from(1.0));
        let tt = st / ct;
        [[l, sp * tt, cp * tt], [o, cp, -sp], [o, sp / ct, cp / ct]]
    }

    /// The unit quaternion of the same rotation.
    pub fn to_quaternion(&self) -> UnitQuaternion<T> {
        let h = T::from(0.5);
        let (s1, c1) = (self.phi * h).sin_cos();
        let (s2, c2) = (self.theta * h).sin_cos();
        let (s3, c3) = (self.psi * h).sin_cos();
        UnitQuaternion {
            eta: c1 * c2 * c3 + s1 * s2 * s3,
            eps: [s1 * c2 * c3 - c1 * s2 * s3, c1 * s2 * c3 + s1 * c2 * s3, c1 * c2 * s3 - s1 * s2 * c3],
        }
    }
}

impl<T: Scalar> Attitude<T> for EulerZyx<T> {
    const DIM: usize = 3;
    fn read(s: &[T]) -> Self {
        Self { phi: s[0], theta: s[1], psi: s[2] }
    }
    fn write(&self, out: &mut [T]) {
        out[..3].copy_from_slice(&[self.phi, self.theta, self.psi]);
    }
    /// `R_zyx = R_z(psi) R_y(theta) R_x(phi)` (Fossen 2011, eq. 2.18).
    fn rotation(&self) -> M3<T> {
        let (sp, cp) = self.phi.sin_cos();
        let (st, ct) = self.theta.sin_cos();
        let (ss, cs) = self.psi.sin_cos();
        [
            [cs * ct, -ss * cp + cs * st * sp, ss * sp + cs * cp * st],
            [ss * ct, cs * cp + sp * st * ss, -cs * sp + st * ss * cp],
            [-st, ct * sp, ct * cp],
        ]
    }
    fn rates(&self, omega: &V3<T>, out: &mut [T]) {
        let t = self.rate_matrix();
        for (i, row) in t.iter().enumerate() {
            out[i] = row[0] * omega[0] + row[1] * omega[1] + row[2] * omega[2];
        }
    }
    fn euler(&self) -> EulerZyx<T> {
        *self
    }
    fn down_in_body(&self) -> V3<T> {
        let (sp, cp) = self.phi.sin_cos();
        let (st, ct) = self.theta.sin_cos();
        [-st, ct * sp, ct * cp]
    }
}

/// A unit quaternion `q = (eta, eps)` (scalar first). Its kinematics
/// `q' = 1/2 [-eps^T; eta I + S(eps)] Omega + (lambda / 2) (1 - q^T q) q` carry Fossen's
/// normalisation term (gain [`QUATERNION_GAIN`]), which is zero on the unit sphere and pulls
/// integration drift back to it; the rotation matrix divides by `q^T q` as well.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitQuaternion<T> {
    /// Scalar part eta.
    pub eta: T,
    /// Vector part eps.
    pub eps: V3<T>,
}

/// Gain lambda of the quaternion normalisation term [1/s].
pub const QUATERNION_GAIN: f64 = 1.0;

impl<T: Scalar> UnitQuaternion<T> {
    /// The squared norm `q^T q`.
    pub fn norm_sq(&self) -> T {
        self.eta * self.eta + self.eps[0] * self.eps[0] + self.eps[1] * self.eps[1] + self.eps[2] * self.eps[2]
    }
}

impl<T: Scalar> Attitude<T> for UnitQuaternion<T> {
    const DIM: usize = 4;
    fn read(s: &[T]) -> Self {
        Self { eta: s[0], eps: [s[1], s[2], s[3]] }
    }
    fn write(&self, out: &mut [T]) {
        out[..4].copy_from_slice(&[self.eta, self.eps[0], self.eps[1], self.eps[2]]);
    }
    /// `R(q) = I + 2/(q^T q) (eta S(eps) + S(eps)^2)` (Fossen 2011, eq. 2.64).
    fn rotation(&self) -> M3<T> {
        let k = T::from(2.0) / self.norm_sq();
        let (n, [a, b, c]) = (self.eta, self.eps);
        let l = T::from(1.0);
        [
            [l - k * (b * b + c * c), k * (a * b - c * n), k * (a * c + b * n)],
            [k * (a * b + c * n), l - k * (a * a + c * c), k * (b * c - a * n)],
            [k * (a * c - b * n), k * (b * c + a * n), l - k * (a * a + b * b)],
        ]
    }
    fn rates(&self, w: &V3<T>, out: &mut [T]) {
        let h = T::from(0.5);
        let (n, [a, b, c]) = (self.eta, self.eps);
        let corr = T::from(0.5 * QUATERNION_GAIN) * (T::from(1.0) - self.norm_sq());
        out[0] = -h * (a * w[0] + b * w[1] + c * w[2]) + corr * n;
        out[1] = h * (n * w[0] - c * w[1] + b * w[2]) + corr * a;
        out[2] = h * (c * w[0] + n * w[1] - a * w[2]) + corr * b;
        out[3] = h * (-b * w[0] + a * w[1] + n * w[2]) + corr * c;
    }
    fn euler(&self) -> EulerZyx<T> {
        let r = self.rotation();
        EulerZyx {
            phi: r[2][1].atan2(r[2][2]),
            theta: (-r[2][0]).atan2((r[0][0] * r[0][0] + r[1][0] * r[1][0]).sqrt()),
            psi: r[1][0].atan2(r[0][0]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_and_quaternion_rotations_agree() {
        let e = EulerZyx { phi: 0.3, theta: -0.5, psi: 2.0 };
        let (ra, rb) = (e.rotation(), e.to_quaternion().rotation());
        for i in 0..3 {
            for j in 0..3 {
                assert!((ra[i][j] - rb[i][j]).abs() < 1e-15, "{i}{j}");
            }
        }
        let back = e.to_quaternion().euler();
        assert!((back.phi - 0.3).abs() < 1e-14 && (back.theta + 0.5).abs() < 1e-14 && (back.psi - 2.0).abs() < 1e-14);
    }

    #[test]
    fn planar_rotation_is_the_planar_kinematics() {
        // phi = psi = 0: x' = v1 cos(theta) + v3 sin(theta), z' = -v1 sin(theta) + v3 cos(theta).
        let th: f64 = -0.4;
        let r = EulerZyx { phi: 0.0, theta: th, psi: 0.0 }.rotation();
        assert_eq!([r[0][0], r[0][2], r[2][0], r[2][2]], [th.cos(), th.sin(), -th.sin(), th.cos()]);
        assert_eq!([r[0][1], r[1][0], r[1][2], r[2][1], r[1][1]], [0.0, 0.0, 0.0, 0.0, 1.0]);
    }
}
