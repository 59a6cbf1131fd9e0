//! Six-degree-of-freedom glider dynamics: the Leonard-Graver 3D model with zyx Euler-angle or
//! unit-quaternion kinematics, 3D hydrodynamics, steady spiral glides, and runs of the
//! report's twin-engine glider in 3D (`glider simulate --model six-dof`).
//!
//! * [`kinematics`]: the [`Attitude`] trait, [`EulerZyx`] and [`UnitQuaternion`] (the CFD
//!   paper's eq. 15, corrected).
//! * [`hydro3d`]: drag, side force, lift and the three moments with damping.
//! * [`dynamics`]: [`GeneralGlider3d`] (movable-mass force as input) and [`TwinGlider3d`]
//!   (the twin-engine glider with a lateral movable-mass offset `rP2` as roll input).
//! * [`spiral`]: steady turning glides and their verification as equilibria.
//! * [`trajectory`]: sampled runs and the SVG figure of a spiral descent.
//!
//! Frames: inertial NED-like (x, y horizontal, z down), body e1 forward, e2 starboard, e3 down;
//! in the plane `phi = psi = y = v2 = Omega1 = Omega3 = 0` the model is exactly the planar
//! one of [`crate::twin`] (tested to 1e-6 on the report's 250-s experiment). See
//! `docs/six-dof.md` for the equations, the coefficients and their sources.
pub mod dynamics;
pub mod hydro3d;
pub mod kinematics;
mod resolve;
mod section;
pub mod spiral;
pub mod trajectory;

pub use dynamics::{GeneralGlider3d, TwinGlider3d, TwinSystem3d};
pub use hydro3d::{HydroLoads3d, HydrodynamicModel3d, QuadraticHydro3d};
pub use kinematics::{Attitude, EulerZyx, UnitQuaternion};
pub use section::{
    DEFAULT_K_BETA, DEFAULT_K_MR, DEFAULT_K_MY, DEFAULT_K_P, DEFAULT_K_R, DEFAULT_ROLL_INERTIA, DEFAULT_YAW_INERTIA,
    SixDofSection, Vehicle3d,
};
pub use spiral::{SteadySpiral, steady_spiral};

/// A 3-vector (body or inertial components).
pub type V3<T> = [T; 3];
/// A 3x3 matrix, row major.
pub type M3<T> = [[T; 3]; 3];

/// State length with Euler angles: `x, y, z, phi, theta, psi, Omega1..3, v1..3`.
pub const NS_EULER: usize = 12;
/// State length with a quaternion: `x, y, z, eta, eps1..3, Omega1..3, v1..3`.
pub const NS_QUAT: usize = 13;

pub(crate) fn cross<T: crate::Scalar>(a: &V3<T>, b: &V3<T>) -> V3<T> {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

pub(crate) fn dot<T: crate::Scalar>(a: &V3<T>, b: &V3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn add<T: crate::Scalar>(a: &V3<T>, b: &V3<T>) -> V3<T> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub(crate) fn scale<T: crate::Scalar>(k: T, a: &V3<T>) -> V3<T> {
    [k * a[0], k * a[1], k * a[2]]
}

/// The 6-DOF Euler state of a wings-level planar glide state `x, z, theta, Omega2, v1, v3`,
/// heading `psi` (rad) (the planar motion rotated about the vertical).
pub fn from_planar(y: &nalgebra::SVector<f64, 6>, psi: f64) -> nalgebra::SVector<f64, NS_EULER> {
    let (s, c) = psi.sin_cos();
    nalgebra::SVector::from([y[0] * c, y[0] * s, y[1], 0.0, y[2], psi, 0.0, y[3], 0.0, y[4], 0.0, y[5]])
}
