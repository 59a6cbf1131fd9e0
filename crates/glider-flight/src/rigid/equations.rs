//! The vertical-plane rigid-body equations of a Slocum with a sliding pitch battery and a
//! buoyancy pump at the nose, written once for any number type (`f64`, or dual numbers that
//! carry the derivatives in the estimated parameters and, seeded with the sensitivities, the
//! variational equations).
//!
//! Body axes: x1 forward along the hull, x3 down through the keel, origin at the centre of
//! buoyancy (CB); pitch theta positive nose up, pitch rate q = dtheta/dt; body velocities v1,
//! v3; depth z positive down. With the centre of gravity at (x_G, z_G) and the added masses
//! m_f1, m_f3 and added inertia J_f of the hull, the generalised momenta are
//!
//! ```text
//! P1 = (m + m_f1) v1 + m z_G q,   P3 = (m + m_f3) v3 - m x_G q,
//! H  = (J + J_f) q + m (z_G v1 - x_G v3)
//! ```
//!
//! and Kirchhoff's equations in the rotating body frame give
//!
//! ```text
//! [m + m_f1   0          m z_G  ] [dv1/dt]   [F1 - q P3              ]
//! [0          m + m_f3  -m x_G  ] [dv3/dt] = [F3 + q P1              ]
//! [m z_G     -m x_G      J + J_f] [dq/dt ]   [M  - (v3 P1 - v1 P3)   ]
//! dtheta/dt = q,   dz/dt = -v1 sin(theta) + v3 cos(theta)
//! ```
//!
//! (the last column of the right-hand side carries the Munk moment (m_f3 - m_f1) v1 v3). The
//! forces and moment about the CB:
//!
//! ```text
//! B = g rho (V_g (1 - eps p) + dV),   (F1, F3)_static = (m g - B) (-sin theta, cos theta)
//! alpha = atan2(v3, v1),  U^2 = v1^2 + v3^2,  Q = 1/2 rho U^2 S
//! L = Q (a_w + a_h) alpha,   D = Q (C_d0 + C_d1 alpha^2)
//! (F1, F3)_hydro = (-D v1 + L v3, -D v3 - L v1) / U
//! M = -m g (x_G cos theta + z_G sin theta) + g rho dV x_p cos theta
//!     + Q l (C_m0 + C_m_alpha alpha) + 1/2 rho U S l^2 C_mq q
//! x_G = (m_b (x_b0 + x_b) + rho_oil d_oil dV) / m,   z_G = GM
//! ```
//!
//! with x_b the logged battery position (m_battpos, forward positive), x_b0 the battery's
//! position at m_battpos = 0 relative to the point where the glider balances (the "battery
//! offset"), x_p the pump's lever (the pumped volume displaces water there), rho_oil the
//! oil's density and d_oil how far forward the pumped oil moves (from the reservoir inside
//! the hull to the bladder outside). alpha here is the aerodynamic angle (positive when the flow comes from below the
//! nose); gliderflight's alpha is its negative (it has the sign of the pitch).
//!
//! The battery's and the oil's motions relative to the hull are taken as quasi-static: their
//! positions enter the centre of gravity, their relative momenta (m_b dx_b/dt <= 9 kg x 5 mm/s,
//! 0.2 % of the glider's) and the rate of change of the mass matrix are neglected.
use super::vehicle::{RigidParam, SlocumVehicle};
use crate::model::{FlightParam, G};
use num_dual::DualNum;

/// The constants of the right-hand side in the number type `T`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Coefs<T> {
    pub mg: T,
    pub vg: T,
    pub epsilon: T,
    pub cd0: T,
    pub cd1: T,
    pub a_total: T,
    pub s: T,
    pub length: T,
    pub cm0: T,
    pub cm_alpha: T,
    pub cmq: T,
    pub gm: T,
    pub battery_mass: T,
    pub battery_offset: T,
    pub pump_lever: T,
    pub oil_moment: T,
    pub inertia: T,
    pub m1f: T,
    pub m3f: T,
}

/// The logged inputs at one instant (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    /// Pumped volume dV (m^3).
    pub dv: f64,
    /// Battery position x_b (m, forward).
    pub xb: f64,
    /// In-situ density (kg/m^3).
    pub rho: f64,
    /// Pressure (Pa).
    pub pressure_pa: f64,
}

impl Drive {
    /// Linear between `a` (s = 0) and `b` (s = 1).
    pub fn lerp(a: &Drive, b: &Drive, s: f64) -> Drive {
        let l = |x: f64, y: f64| x + s * (y - x);
        Drive {
            dv: l(a.dv, b.dv),
            xb: l(a.xb, b.xb),
            rho: l(a.rho, b.rho),
            pressure_pa: l(a.pressure_pa, b.pressure_pa),
        }
    }
}

/// The state order.
pub(crate) const V1: usize = 0;
pub(crate) const V3: usize = 1;
pub(crate) const Q: usize = 2;
pub(crate) const THETA: usize = 3;
pub(crate) const Z: usize = 4;
/// Number of states.
pub(crate) const NS: usize = 5;

impl<T: DualNum<Primitive = f64> + Copy> Coefs<T> {
    /// The constants of `v`, with parameter `wrt[j]` carrying derivative part `j` (`seed(x, j)`
    /// makes the number of value `x` whose derivative part `j` is one).
    pub fn of(v: &SlocumVehicle, wrt: &[RigidParam], seed: impl Fn(f64, usize) -> T) -> Self {
        let c = T::from;
        let mut k = Self {
            mg: c(v.flight.mg),
            vg: c(v.flight.vg),
            epsilon: c(v.flight.epsilon),
            cd0: c(v.flight.cd0),
            cd1: c(v.flight.cd1_value()),
            a_total: c(v.flight.ah + v.flight.a_w()),
            s: c(v.flight.s),
            length: c(v.hull_length),
            cm0: c(v.cm0),
            cm_alpha: c(v.cm_alpha),
            cmq: c(v.cmq),
            gm: c(v.gm),
            battery_mass: c(v.battery_mass),
            battery_offset: c(v.battery_offset),
            pump_lever: c(v.pump_lever),
            oil_moment: c(v.oil_density * v.oil_shift),
            inertia: c(v.pitch_inertia + v.added.pitch),
            m1f: c(v.added.axial),
            m3f: c(v.added.normal),
        };
        for (j, &q) in wrt.iter().enumerate() {
            let x = seed(v.get(q), j);
            match q {
                RigidParam::Flight(FlightParam::Cd0) => k.cd0 = x,
                RigidParam::Flight(FlightParam::Cd1) => k.cd1 = x,
                RigidParam::Flight(FlightParam::Ah) => k.a_total = x + v.flight.a_w(),
                RigidParam::Flight(FlightParam::Mg) => k.mg = x,
                RigidParam::Flight(FlightParam::Vg) => k.vg = x,
                RigidParam::Flight(FlightParam::Epsilon) => k.epsilon = x,
                RigidParam::Flight(other) => unreachable!("{other} is not fittable"),
                RigidParam::Cm0 => k.cm0 = x,
                RigidParam::CmAlpha => k.cm_alpha = x,
                RigidParam::Cmq => k.cmq = x,
                RigidParam::Gm => k.gm = x,
                RigidParam::BatteryOffset => k.battery_offset = x,
                RigidParam::PumpLever => k.pump_lever = x,
                RigidParam::PitchInertia => k.inertia = x + v.added.pitch,
            }
        }
        k
    }

    /// The centre of gravity (x_G, z_G) for the inputs `d`.
    fn centre_of_gravity(&self, d: &Drive) -> (T, T) {
        ((self.battery_mass * (self.battery_offset + d.xb) + self.oil_moment * d.dv) / self.mg, self.gm)
    }

    /// d/dt of the state `y` (order v1, v3, q, theta, z) under the inputs `d`.
    pub fn rhs(&self, d: &Drive, y: &[T; NS]) -> [T; NS] {
        let (v1, v3, q, theta) = (y[V1], y[V3], y[Q], y[THETA]);
        let m = self.mg;
        let (m1, m3) = (m + self.m1f, m + self.m3f);
        let (xg, zg) = self.centre_of_gravity(d);
        let (sin, cos) = theta.sin_cos();
        let rho = d.rho;
        let buoyancy = (self.vg * (-self.epsilon * d.pressure_pa + 1.0) + d.dv) * (G * rho);
        let heavy = m * G - buoyancy;
        let u2 = v1 * v1 + v3 * v3;
        let speed = u2.sqrt();
        let alpha = v3.atan2(v1);
        let half_rho_s = self.s * (0.5 * rho);
        let dyn_p = half_rho_s * u2;
        let lift = dyn_p * self.a_total * alpha;
        let drag = dyn_p * (self.cd0 + self.cd1 * alpha * alpha);
        let (f1h, f3h) = if speed.re() > 0.0 {
            ((-drag * v1 + lift * v3) / speed, (-drag * v3 - lift * v1) / speed)
        } else {
            (T::zero(), T::zero())
        };
        let f1 = -heavy * sin + f1h;
        let f3 = heavy * cos + f3h;
        let moment = -(m * G) * (xg * cos + zg * sin)
            + self.pump_lever * cos * (G * rho * d.dv)
            + dyn_p * self.length * (self.cm0 + self.cm_alpha * alpha)
            + half_rho_s * speed * self.length * self.length * self.cmq * q;
        let p1 = m1 * v1 + m * zg * q;
        let p3 = m3 * v3 - m * xg * q;
        let r = [f1 - q * p3, f3 + q * p1, moment - (v3 * p1 - v1 * p3)];
        let a = [[m1, T::zero(), m * zg], [T::zero(), m3, -(m * xg)], [m * zg, -(m * xg), self.inertia]];
        let [dv1, dv3, dq] = solve3(&a, r);
        [dv1, dv3, dq, q, -v1 * sin + v3 * cos]
    }
}

/// The solution of the symmetric 3x3 system `a x = r` by Cramer's rule (the mass matrix is
/// positive definite: its determinant is the product of positive pivots).
fn solve3<T: DualNum<Primitive = f64> + Copy>(a: &[[T; 3]; 3], r: [T; 3]) -> [T; 3] {
    let det3 = |m: &[[T; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let det = det3(a);
    let mut x = [T::zero(); 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut m = *a;
        for i in 0..3 {
            m[i][k] = r[i];
        }
        *xk = det3(&m) / det;
    }
    x
}

/// The speed U, the aerodynamic angle of attack atan2(v3, v1) and the vertical velocity
/// (positive up) of a state.
pub(crate) fn kinematics(y: &[f64; NS]) -> (f64, f64, f64) {
    let (v1, v3, theta) = (y[V1], y[V3], y[THETA]);
    (v1.hypot(v3), v3.atan2(v1), v1 * theta.sin() - v3 * theta.cos())
}
