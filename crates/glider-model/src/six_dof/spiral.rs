//! Steady spiral glides of the 3D twin-engine glider (Mahmoudian, Geisbert & Woolsey 2010;
//! Graver 2005, sec. 5.4): for fixed fills and a roll input (the lateral movable-mass offset
//! `rP2`), the motion in which the body velocity `v` and angular velocity `Omega` are constant
//! and `Omega = omega R^T e3` is a rotation about the inertial vertical at the turn rate omega.
//!
//! In the frame turning with the glider the state `(phi, theta, Omega, v)` is then a fixed
//! point: `Omega' = v' = 0` (6 equations) with `phi' = theta' = 0` holding by construction,
//! solved by Newton's method for `(phi, theta, omega, v1, v2, v3)`, continued in `rP2` from the
//! wings-level glide at `rP2 = 0`. The heading grows at `psi' = omega`, the depth at a constant
//! rate and the track is a helix of radius `V_h / |omega|`.
use super::dynamics::TwinGlider3d;
use super::hydro3d::HydrodynamicModel3d;
use super::kinematics::{Attitude, EulerZyx};
use super::{NS_EULER, V3, dot, scale};
use crate::ModelError;
use crate::steady::SteadyGlide;
use nalgebra::{SMatrix, SVector};

/// A steady spiral glide.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadySpiral {
    /// The roll input: lateral movable-mass offset rP2 (m).
    pub rp2: f64,
    /// The fills that were held (kg).
    pub fills: (f64, f64),
    /// Roll phi (rad).
    pub phi: f64,
    /// Pitch theta (rad).
    pub theta: f64,
    /// Turn rate omega = psi' [rad/s] (positive: turning to starboard).
    pub turn_rate: f64,
    /// Body angular velocity `omega R^T e3` [rad/s].
    pub omega: V3<f64>,
    /// Body velocity [m/s].
    pub v: V3<f64>,
    /// Speed |v| [m/s].
    pub speed: f64,
    /// Angle of attack atan2(v3, v1) (rad).
    pub alpha: f64,
    /// Sideslip asin(v2 / V) (rad).
    pub beta: f64,
    /// Glide-path angle to the horizontal (rad) (negative: descending).
    pub glide_angle: f64,
    /// Descent rate z' [m/s].
    pub descent_rate: f64,
    /// Horizontal speed [m/s].
    pub horizontal_speed: f64,
    /// Turn radius V_h / |omega| (m) (infinite when wings level).
    pub turn_radius: f64,
    /// Newton iterations used, over all continuation steps.
    pub iterations: usize,
}

/// The fixed-point residual `[Omega', v']` at the unknowns `p = (phi, theta, omega, v1, v2, v3)`.
fn residual<H: HydrodynamicModel3d<f64>>(g: &TwinGlider3d<f64, H>, fills: (f64, f64), p: &[f64; 6]) -> [f64; 6] {
    let att = EulerZyx { phi: p[0], theta: p[1], psi: 0.0 };
    let down = att.down_in_body();
    let om = scale(p[2], &down);
    let (a, b) = g.accelerations(&down, &om, &[p[3], p[4], p[5]], fills);
    [a[0], a[1], a[2], b[0], b[1], b[2]]
}

/// Residual tolerance of the Newton iteration [rad/s^2 and m/s^2]: a few hundred ulps of the
/// accelerations' terms (gravity and drag terms are O(1e-1..1e1) divided by masses O(1e2)).
const TOL: f64 = 1e-13;

/// The steady spiral of `glider` (its `rp2` is the roll input) at the fixed `fills`,
/// continued from `wings_level`, the planar steady glide that these fills hold at `rP2 = 0`.
///
/// Fails, naming `rp2`, when Newton's method does not converge (no steady spiral near the
/// continuation path, e.g. an offset so large that the glider rolls over).
pub fn steady_spiral<H: HydrodynamicModel3d<f64> + Copy>(
    glider: &TwinGlider3d<f64, H>,
    fills: (f64, f64),
    wings_level: &SteadyGlide,
) -> Result<SteadySpiral, ModelError> {
    let target = glider.rp2;
    if !target.is_finite() {
        return Err(ModelError::Infeasible {
            field: "rp2",
            value: target,
            reason: "must be a finite offset in m".into(),
        });
    }
    let mut p = [0.0, wings_level.theta, 0.0, wings_level.v1, 0.0, wings_level.v3];
    let steps = 1 + (target.abs() / 0.002).ceil() as usize;
    let mut iterations = 0;
    for k in 0..=steps {
        let rp2 = target * k as f64 / steps as f64;
        let g = TwinGlider3d { rp2, ..*glider };
        let fail = |why: String| ModelError::Infeasible {
            field: "rp2",
            value: target,
            reason: format!("no steady spiral found (Newton at rP2 = {rp2:.6} m: {why})"),
        };
        let mut r = residual(&g, fills, &p);
        let mut converged = false;
        for _ in 0..60 {
            let norm = r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            if norm < TOL {
                converged = true;
                break;
            }
            iterations += 1;
            let mut jac = SMatrix::<f64, 6, 6>::zeros();
            for j in 0..6 {
                let h = 1e-7 * p[j].abs().max(1e-2);
                let (mut pp, mut pm) = (p, p);
                pp[j] += h;
                pm[j] -= h;
                let (rp, rm) = (residual(&g, fills, &pp), residual(&g, fills, &pm));
                for i in 0..6 {
                    jac[(i, j)] = (rp[i] - rm[i]) / (2.0 * h);
                }
            }
            let step = jac.lu().solve(&SVector::<f64, 6>::from(r)).ok_or_else(|| fail("singular Jacobian".into()))?;
            // Backtracking: halve the step until the residual decreases.
            let mut lambda = 1.0;
            loop {
                let trial: [f64; 6] = std::array::from_fn(|i| p[i] - lambda * step[i]);
                let rt = residual(&g, fills, &trial);
                let nt = rt.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                if nt.is_finite() && (nt < norm || lambda < 1e-3) {
                    p = trial;
                    r = rt;
                    break;
                }
                lambda *= 0.5;
            }
        }
        if !converged {
            let norm = r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            return Err(fail(format!("residual {norm:e} after 60 iterations")));
        }
    }
    if p[3] <= 0.0 || p[0].abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(ModelError::Infeasible {
            field: "rp2",
            value: target,
            reason: format!(
                "the equilibrium found is not a forward glide (phi = {:.3} rad, v1 = {:.4} m/s)",
                p[0], p[3]
            ),
        });
    }
    let att = EulerZyx { phi: p[0], theta: p[1], psi: 0.0 };
    let down = att.down_in_body();
    let v = [p[3], p[4], p[5]];
    let speed = dot(&v, &v).sqrt();
    let descent_rate = dot(&down, &v);
    let horizontal_speed = (speed * speed - descent_rate * descent_rate).max(0.0).sqrt();
    Ok(SteadySpiral {
        rp2: target,
        fills,
        phi: p[0],
        theta: p[1],
        turn_rate: p[2],
        omega: scale(p[2], &down),
        v,
        speed,
        alpha: v[2].atan2(v[0]),
        beta: (v[1] / speed).asin(),
        glide_angle: -descent_rate.atan2(horizontal_speed),
        descent_rate,
        horizontal_speed,
        turn_radius: if p[2] == 0.0 { f64::INFINITY } else { horizontal_speed / p[2].abs() },
        iterations,
    })
}

impl SteadySpiral {
    /// The 6-DOF Euler state `x, y, z, phi, theta, psi, Omega, v` at the origin, heading `psi`.
    pub fn euler_state(&self, psi: f64) -> SVector<f64, NS_EULER> {
        let (o, v) = (self.omega, self.v);
        SVector::from([0.0, 0.0, 0.0, self.phi, self.theta, psi, o[0], o[1], o[2], v[0], v[1], v[2]])
    }
}
