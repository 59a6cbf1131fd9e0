//! The equations of the forced dynamic model and their tangent (variational) form.
//!
//! With u the horizontal and w the vertical velocity (positive up), U^2 = u^2 + w^2, the glide
//! angle gamma = atan2(w, u), the angle of attack alpha = gamma - theta and c = 1/2 rho S:
//!
//! ```text
//! L = c U^2 (a_w + a_h) alpha          D = c U^2 (C_d0 + C_d1 alpha^2)
//! F_x = -cos(gamma) D + sin(gamma) L  = c U (-u C_D + w C_L)
//! F_z = -cos(gamma) L - sin(gamma) D + B = c U (-u C_L - w C_D) + B,   B = F_B - F_g
//! d(u, w)/dt = M^-1 (F_x, F_z),   M^-1 = R(theta) diag(1 / (m_g (1 + k1)), 1 / (m_g (1 + k2))) R(theta)^T
//! ```
//!
//! (C_L = (a_w + a_h) alpha, C_D = C_d0 + C_d1 alpha^2; the added masses k1 m_g along the hull
//! and k2 m_g across it, rotated into the earth frame by the pitch.) The sensitivities
//! S_q = d(u, w)/dq obey S_q' = M^-1 (dF/d(u, w) S_q + dF/dq) + (dM^-1/dq) F, with
//! dM^-1/dm_g = -M^-1 / m_g (both masses scale with m_g). At U = 0 the hydrodynamic forces and
//! their state derivatives vanish (|u w| / U <= U), so rest is a regular point.
use crate::model::{FlightInput, FlightParam, FlightParams, G, net_buoyancy};

/// Added masses as fractions of the glider's mass: k1 along the hull, k2 across it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AddedMass {
    /// Along the hull (gliderflight's k1).
    pub k1: f64,
    /// Perpendicular to the hull in the vertical plane (gliderflight's k2).
    pub k2: f64,
}

/// The inverse mass matrix M^-1 (earth frame, row major) at pitch `theta`.
pub fn inverse_mass(p: &FlightParams, m: AddedMass, theta: f64) -> [[f64; 2]; 2] {
    let (s, c) = theta.sin_cos();
    let (a, b) = (1.0 / (p.mg * (1.0 + m.k1)), 1.0 / (p.mg * (1.0 + m.k2)));
    [[a * c * c + b * s * s, (a - b) * c * s], [(a - b) * c * s, a * s * s + b * c * c]]
}

/// The induced-drag coefficient and the total lift slope of a set of constants (the wing's
/// slope costs a tangent and a square root: worked out once per set, not per evaluation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lift {
    /// C_d1 (1/rad^2).
    pub cd1: f64,
    /// a_w + a_h (1/rad).
    pub a_total: f64,
}

impl Lift {
    /// The slopes of `p`.
    pub fn of(p: &FlightParams) -> Self {
        Self { cd1: p.cd1_value(), a_total: p.ah + p.a_w() }
    }
}

/// The forces at one state and what the tangent needs of them.
pub struct Forces {
    /// (F_x, F_z) (N).
    pub f: [f64; 2],
    /// dF/d(u, w): `jac[i][j]` = dF_i / dy_j.
    pub jac: [[f64; 2]; 2],
    /// alpha (rad).
    pub alpha: f64,
    /// c U (kg/s).
    cu: f64,
    /// (u, w).
    y: [f64; 2],
}

impl Forces {
    /// The forces of the sample inputs `x` at the state `y = (u, w)`, with the lift and drag
    /// slopes `lift` of the constants `p`.
    pub fn with(p: &FlightParams, lift: Lift, x: &FlightInput, y: [f64; 2]) -> Self {
        let [u, w] = y;
        let speed = u.hypot(w);
        let alpha = w.atan2(u) - x.pitch;
        let b = net_buoyancy(p, x);
        if speed == 0.0 {
            return Self { f: [0.0, b], jac: [[0.0; 2]; 2], alpha, cu: 0.0, y };
        }
        let Lift { cd1, a_total } = lift;
        let c = 0.5 * x.rho * p.s;
        let (cl, cd) = (a_total * alpha, p.cd0 + cd1 * alpha * alpha);
        let (dcl, dcd) = (a_total, 2.0 * cd1 * alpha);
        let cu = c * speed;
        let (gx, gz) = (-u * cd + w * cl, -u * cl - w * cd);
        // d alpha / d(u, w) = (-w, u) / U^2; dU / d(u, w) = (u, w) / U.
        let (da_du, da_dw) = (-w / (speed * speed), u / (speed * speed));
        let (hx, hz) = (-u * dcd + w * dcl, -u * dcl - w * dcd);
        let jac = [
            [c * u / speed * gx + cu * (-cd + hx * da_du), c * w / speed * gx + cu * (cl + hx * da_dw)],
            [c * u / speed * gz + cu * (-cl + hz * da_du), c * w / speed * gz + cu * (-cd + hz * da_dw)],
        ];
        Self { f: [cu * gx, cu * gz + b], jac, alpha, cu, y }
    }

    /// dF/dq at fixed state.
    pub fn d_param(&self, p: &FlightParams, x: &FlightInput, q: FlightParam) -> [f64; 2] {
        let ([u, w], a, cu) = (self.y, self.alpha, self.cu);
        match q {
            FlightParam::Cd0 => [-cu * u, -cu * w],
            FlightParam::Cd1 => [-cu * u * a * a, -cu * w * a * a],
            FlightParam::Ah => [cu * w * a, -cu * u * a],
            FlightParam::Mg => [0.0, -G],
            FlightParam::Vg => [0.0, G * x.rho * (1.0 - p.epsilon * x.pressure_pa)],
            FlightParam::Epsilon => [0.0, -G * x.rho * p.vg * x.pressure_pa],
            FlightParam::S | FlightParam::Ar | FlightParam::Sweep => unreachable!("{q} is not fittable"),
        }
    }
}

/// 2x2 matrix times vector.
pub fn mul(m: &[[f64; 2]; 2], v: [f64; 2]) -> [f64; 2] {
    [m[0][0] * v[0] + m[0][1] * v[1], m[1][0] * v[0] + m[1][1] * v[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> (FlightParams, FlightInput) {
        let p = FlightParams { cd1: Some(10.5), ..FlightParams::default() };
        (p, FlightInput { pitch: -0.45, rho: 1006.0, pressure_pa: 2.5e5, dv_m3: -231e-6 })
    }

    /// M^-1 is the inverse of R diag(m_g (1 + k1), m_g (1 + k2)) R^T written out, and
    /// gliderflight's closed form of it.
    #[test]
    fn the_inverse_mass_matrix_inverts_the_rotated_masses() {
        let (p, _) = sample();
        let m = AddedMass { k1: 0.2, k2: 0.92 };
        for theta in [-0.7, -0.45, 0.0, 0.3, 1.2] {
            let inv = inverse_mass(&p, m, theta);
            let (s, c) = f64::sin_cos(theta);
            let (a, b) = (p.mg * 1.2, p.mg * 1.92);
            let mm = [[a * c * c + b * s * s, (a - b) * c * s], [(a - b) * c * s, a * s * s + b * c * c]];
            for i in 0..2 {
                for j in 0..2 {
                    let e = mm[i][0] * inv[0][j] + mm[i][1] * inv[1][j];
                    assert!((e - if i == j { 1.0 } else { 0.0 }).abs() < 1e-14, "{theta}: {e}");
                }
            }
            // gliderflight's compute_inverted_mass_matrix.
            let (m11, m22) = (0.2 * p.mg, 0.92 * p.mg);
            let denom = p.mg * p.mg + (m22 + m11) * p.mg + m11 * m22;
            assert!((inv[0][0] - ((m22 - m11) * c * c + m11 + p.mg) / denom).abs() < 1e-16);
            assert!((inv[0][1] - (m22 - m11) * c * s / denom).abs() < 1e-16);
            assert!((inv[1][1] - (-(m22 - m11) * c * c + m22 + p.mg) / denom).abs() < 1e-16);
        }
    }

    /// The forces are those of lift and drag resolved along and across the path, and their
    /// state and parameter derivatives match central differences.
    #[test]
    fn forces_and_their_derivatives_match_differences() {
        let (p, x) = sample();
        let y = [0.33, -0.17];
        let f = Forces::with(&p, Lift::of(&p), &x, y);
        let speed = y[0].hypot(y[1]);
        let gamma = y[1].atan2(y[0]);
        let q = 0.5 * x.rho * p.s * speed * speed;
        let (l, d) = (q * (p.ah + p.a_w()) * f.alpha, q * (p.cd0 + 10.5 * f.alpha * f.alpha));
        assert!((f.f[0] - (-gamma.cos() * d + gamma.sin() * l)).abs() < 1e-13);
        assert!((f.f[1] - (-gamma.cos() * l - gamma.sin() * d + net_buoyancy(&p, &x))).abs() < 1e-13);
        for j in 0..2 {
            let h = 1e-7;
            let (mut yp, mut ym) = (y, y);
            yp[j] += h;
            ym[j] -= h;
            let (fp, fm) = (Forces::with(&p, Lift::of(&p), &x, yp).f, Forces::with(&p, Lift::of(&p), &x, ym).f);
            for i in 0..2 {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                assert!((f.jac[i][j] - fd).abs() < 1e-7 * fd.abs().max(1.0), "dF{i}/dy{j}: {} vs {fd}", f.jac[i][j]);
            }
        }
        for q in FlightParam::FITTABLE {
            let h = 1e-6 * p.get(q).abs();
            let at = |v: f64| {
                let mut pp = p;
                pp.set(q, v).unwrap();
                Forces::with(&pp, Lift::of(&pp), &x, y).f
            };
            let (fp, fm) = (at(p.get(q) + h), at(p.get(q) - h));
            let d = f.d_param(&p, &x, q);
            for i in 0..2 {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                assert!((d[i] - fd).abs() <= 1e-6 * fd.abs().max(1e-6), "{q} F{i}: {} vs {fd}", d[i]);
            }
        }
        // At rest only the net buoyancy acts, with zero state derivatives.
        let rest = Forces::with(&p, Lift::of(&p), &x, [0.0, 0.0]);
        assert_eq!((rest.f, rest.jac), ([0.0, net_buoyancy(&p, &x)], [[0.0; 2]; 2]));
    }
}
