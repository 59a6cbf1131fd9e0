//! The forced dynamic model's right-hand side on one sample interval, with its sensitivities,
//! as the [`Stepper`](crate::ode::Stepper) integrates it (crate::ode): the augmented state is
//! `[u, w, S_1u, S_1w, ..., S_cu, S_cw]`, the error test on (u, w) only.
use super::forces::{AddedMass, Forces, Lift, inverse_mass, mul};
use crate::model::{FlightInput, FlightParam, FlightParams};
use crate::ode::Field;

/// The right-hand side of one interval: its inputs, constants and which sensitivity column is
/// forced by which parameter.
pub(super) struct Interval<'a> {
    /// Constants.
    pub p: &'a FlightParams,
    /// Their lift and drag slopes.
    pub lift: Lift,
    /// Added masses.
    pub m: AddedMass,
    /// Inputs at the two ends and their times.
    pub ends: (&'a FlightInput, &'a FlightInput),
    /// Its length t_b - t_a (s). The integration runs in the time since t_a: a log's times
    /// are seconds since 1970 (about 1.5e9, resolved to 2.4e-7 s), and steps added to them
    /// would carry that rounding into the inputs' interpolation.
    pub length: f64,
    /// t_a (s), for messages.
    pub start: f64,
    /// (column, parameter) of every forced sensitivity column.
    pub forcing: &'a [(usize, FlightParam)],
    /// Sensitivity columns.
    pub columns: usize,
    /// Which constants and forcing apply (intervals of equal key share their right-hand side).
    pub key: usize,
}

impl Interval<'_> {
    /// The inputs at time `t` after the interval's start (linear between the ends).
    fn input(&self, t: f64) -> FlightInput {
        let (a, b) = self.ends;
        let s = t / self.length;
        let lerp = |x: f64, y: f64| x + s * (y - x);
        FlightInput {
            pitch: lerp(a.pitch, b.pitch),
            rho: lerp(a.rho, b.rho),
            pressure_pa: lerp(a.pressure_pa, b.pressure_pa),
            dv_m3: lerp(a.dv_m3, b.dv_m3),
        }
    }
}

impl Field for Interval<'_> {
    fn length(&self) -> f64 {
        self.length
    }

    fn start(&self) -> f64 {
        self.start
    }

    fn key(&self) -> usize {
        self.key
    }

    fn tested(&self) -> usize {
        2
    }

    fn rhs(&self, t: f64, y: &[f64], out: &mut [f64]) {
        let x = self.input(t);
        let f = Forces::with(self.p, self.lift, &x, [y[0], y[1]]);
        let minv = inverse_mass(self.p, self.m, x.pitch);
        let dy = mul(&minv, f.f);
        out[..2].copy_from_slice(&dy);
        for c in 0..self.columns {
            let s = [y[2 + 2 * c], y[3 + 2 * c]];
            out[2 + 2 * c..4 + 2 * c].copy_from_slice(&mul(&minv, mul(&f.jac, s)));
        }
        for &(c, q) in self.forcing {
            let g = mul(&minv, f.d_param(self.p, &x, q));
            // Both masses are proportional to m_g: d(M^-1)/dm_g F = -M^-1 F / m_g.
            let scale = if q == FlightParam::Mg { 1.0 / self.p.mg } else { 0.0 };
            out[2 + 2 * c] += g[0] - scale * dy[0];
            out[3 + 2 * c] += g[1] - scale * dy[1];
        }
    }
}
