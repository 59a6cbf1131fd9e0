//! The trim of logged inputs: the steady glide (q = 0, d(v1, v3, q)/dt = 0) in which the glider
//! would fly with the pump, battery and water of one sample, and its derivatives in the
//! estimated parameters.
//!
//! Newton's method on (v1, v3, theta) with the Jacobian of the right-hand side by dual numbers,
//! from the steady model's flight at the static pitch guess, with step halving on the residual
//! norm. At the root x*, the implicit-function theorem gives dx*/dp = -(df/dx)^-1 df/dp, with
//! df/dp from one evaluation in dual numbers seeded in the parameters.
use super::equations::{Coefs, Drive, NS, Q, THETA, V1, V3};
use super::vehicle::{RigidParam, SlocumVehicle};
use crate::model::{FlightInput, steady_flight};
use nalgebra::{Matrix3, Vector3};
use num_dual::{Derivative, DualSVec64};

/// The trim state of one sample and its parameter derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct Trim {
    /// (v1, v3, theta).
    pub x: [f64; 3],
    /// d(v1, v3, theta)/dp_j, `dx[j]`.
    pub dx: Vec<[f64; 3]>,
}

/// Why a sample has no trim.
#[derive(Debug, Clone, PartialEq)]
pub struct NoTrim {
    /// The residual norm reached.
    pub residual: f64,
}

type D3 = DualSVec64<3>;

/// The accelerations (dv1, dv3, dq)/dt at (v1, v3, theta) with q = 0, and their Jacobian.
fn residual(c: &Coefs<D3>, d: &Drive, x: [f64; 3]) -> (Vector3<f64>, Matrix3<f64>) {
    let seed = |v: f64, j: usize| {
        let mut e = nalgebra::SVector::<f64, 3>::zeros();
        e[j] = 1.0;
        D3::new(v, Derivative::some(e))
    };
    let y = [seed(x[0], 0), seed(x[1], 1), D3::from(0.0), seed(x[2], 2), D3::from(0.0)];
    let f = c.rhs(d, &y);
    let rows = [f[V1], f[V3], f[Q]];
    let r = Vector3::from_fn(|i, _| rows[i].re);
    let j = Matrix3::from_fn(|i, k| rows[i].eps.0.as_ref().map_or(0.0, |e| e[k]));
    (r, j)
}

/// The trim of `d` for the vehicle `v`, with derivatives in `wrt` (any number of them).
pub fn trim(v: &SlocumVehicle, d: &Drive, wrt: &[RigidParam]) -> Result<Trim, NoTrim> {
    let c3: Coefs<D3> = Coefs::of(v, &[], |x, _| D3::from(x));
    let mut x = first_guess(v, d);
    let (mut r, mut j) = residual(&c3, d, x);
    let scale = |r: &Vector3<f64>| (r[0].powi(2) + r[1].powi(2) + (r[2] * v.hull_length).powi(2)).sqrt();
    let mut norm = scale(&r);
    for _ in 0..60 {
        if norm < 1e-13 {
            break;
        }
        let Some(step) = j.lu().solve(&r) else { return Err(NoTrim { residual: norm }) };
        let mut t = 1.0;
        let mut accepted = false;
        while t > 1e-6 {
            let trial = [x[0] - t * step[0], x[1] - t * step[1], x[2] - t * step[2]];
            if trial[0] > 0.0 && trial[2].abs() < 1.4 {
                let (rt, jt) = residual(&c3, d, trial);
                let nt = scale(&rt);
                if nt < norm {
                    (x, r, j, norm) = (trial, rt, jt, nt);
                    accepted = true;
                    break;
                }
            }
            t *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    let speed = x[0].hypot(x[1]);
    if !(norm <= 1e-9 * (1.0 + speed)) {
        return Err(NoTrim { residual: norm });
    }
    let lu = j.lu();
    let dx = derivatives(v, d, x, wrt, |f| lu.solve(&f).map(|s| -s).unwrap_or_else(Vector3::zeros));
    Ok(Trim { x, dx })
}

/// d x*/dp_j for every parameter, in blocks of at most 8 dual parts.
fn derivatives(
    v: &SlocumVehicle,
    d: &Drive,
    x: [f64; 3],
    wrt: &[RigidParam],
    solve: impl Fn(Vector3<f64>) -> Vector3<f64>,
) -> Vec<[f64; 3]> {
    type D8 = DualSVec64<8>;
    let mut out = Vec::with_capacity(wrt.len());
    for block in wrt.chunks(8) {
        let c: Coefs<D8> = Coefs::of(v, block, |value, j| {
            let mut e = nalgebra::SVector::<f64, 8>::zeros();
            e[j] = 1.0;
            D8::new(value, Derivative::some(e))
        });
        let y = [D8::from(x[0]), D8::from(x[1]), D8::from(0.0), D8::from(x[2]), D8::from(0.0)];
        let f = c.rhs(d, &y);
        let part = |z: &D8, k: usize| z.eps.0.as_ref().map_or(0.0, |e| e[k]);
        for k in 0..block.len() {
            let fp = Vector3::new(part(&f[V1], k), part(&f[V3], k), part(&f[Q], k));
            let s = solve(fp);
            out.push([s[0], s[1], s[2]]);
        }
    }
    out
}

/// The steady model's flight at the pitch of the static balance without hydrodynamic moment
/// (tan theta = (rho x_p dV - m_b (x_b0 + x_b) - rho_oil d_oil dV) / (m z_G)), clipped to
/// 5-45 deg with the sign of the net buoyancy.
fn first_guess(v: &SlocumVehicle, d: &Drive) -> [f64; 3] {
    let p = &v.flight;
    let heavy = p.mg - d.rho * (p.vg * (1.0 - p.epsilon * d.pressure_pa) + d.dv);
    let arm =
        d.rho * v.pump_lever * d.dv - v.battery_mass * (v.battery_offset + d.xb) - v.oil_density * v.oil_shift * d.dv;
    let sign = if heavy > 0.0 { -1.0 } else { 1.0 };
    let theta = sign * (arm / (p.mg * v.gm)).atan().abs().clamp(5f64.to_radians(), 45f64.to_radians());
    let f = steady_flight(p, &FlightInput { pitch: theta, rho: d.rho, pressure_pa: d.pressure_pa, dv_m3: d.dv });
    let speed = if f.flies && f.speed > 0.0 { f.speed } else { 0.2 };
    // gliderflight's alpha is the negative of the aerodynamic angle atan2(v3, v1).
    let a = -f.alpha;
    [speed * a.cos(), speed * a.sin(), theta]
}

/// The full state (v1, v3, q = 0, theta, z) of a trim at depth `z`.
pub(crate) fn state(t: &Trim, z: f64) -> [f64; NS] {
    let mut y = [0.0; NS];
    (y[V1], y[V3], y[THETA], y[super::equations::Z]) = (t.x[0], t.x[1], t.x[2], z);
    y
}
