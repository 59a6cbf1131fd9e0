//! Explicit Runge-Kutta integration of a right-hand side that is smooth between the samples of
//! a log, one sample interval at a time: logged inputs are linear between samples, so every
//! sample is a kink of the right-hand side and each interval is integrated on its own (the step
//! size carried over).
//!
//! The state may carry sensitivity columns after the states proper: an explicit Runge-Kutta step
//! applied to the augmented state is the derivative of the same step applied to the states
//! alone (the methods commute with linearisation), so at fixed step sizes the sensitivities are
//! the exact derivatives of the computed solution. The adaptive method is Dormand & Prince's
//! 5(4) pair (Hairer, Norsett & Wanner, *Solving ODEs I*, 2nd ed., section II.5) with the error
//! test on the first [`Field::tested`] states only and the usual controller (factor
//! 0.9 err^(-1/5) within [0.2, 5]); the fixed-step one is the classical RK4 with
//! ceil(dt_sample / dt) equal steps per sample interval.
use crate::FlightError;

/// How the model is integrated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integration {
    /// Dormand-Prince 5(4) with these tolerances on u and w (relative, absolute in m/s).
    Adaptive {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance (m/s).
        atol: f64,
    },
    /// Classical RK4 with steps of at most `dt` seconds.
    Rk4 {
        /// Largest step (s).
        dt: f64,
    },
}

impl Default for Integration {
    fn default() -> Self {
        Self::Adaptive { rtol: 1e-6, atol: 1e-8 }
    }
}

/// The most steps (accepted and rejected) one flight along a log may take.
pub const MAX_STEPS: usize = 5_000_000;

/// One sample interval's right-hand side as the [`Stepper`] integrates it, in the time since
/// the interval's start. A log's times are seconds since 1970 (about 1.5e9, resolved to
/// 2.4e-7 s): steps added to them would carry that rounding into the inputs' interpolation.
pub(crate) trait Field {
    /// The interval's length t_b - t_a (s).
    fn length(&self) -> f64;
    /// t_a (s), for messages.
    fn start(&self) -> f64;
    /// Which right-hand side applies: intervals of equal key share their constants and forcing,
    /// so the last stage of one is the first of the next.
    fn key(&self) -> usize;
    /// How many leading states enter the error test.
    fn tested(&self) -> usize;
    /// d/dt of the augmented state `y` at `t` after the interval's start, into `out`.
    fn rhs(&self, t: f64, y: &[f64], out: &mut [f64]);
}

/// Dormand-Prince 5(4) coefficients (the 5th-order solution is the 7th stage, FSAL).
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// 5th-order minus embedded 4th-order weights.
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];

/// Work space and step-size memory of one flight along a log.
pub(crate) struct Stepper {
    method: Integration,
    k: Vec<Vec<f64>>,
    tmp: Vec<f64>,
    /// Last accepted step of the adaptive method.
    h: Option<f64>,
    /// The constants ([`Field::key`]) of the last interval, whose last stage is in `k[0]`.
    last: Option<usize>,
    /// Steps taken (accepted and rejected).
    pub steps: usize,
}

impl Stepper {
    pub fn new(method: Integration, len: usize) -> Self {
        Self { method, k: vec![vec![0.0; len]; 7], tmp: vec![0.0; len], h: None, last: None, steps: 0 }
    }

    /// Advances `y` across the interval.
    pub fn advance(&mut self, iv: &impl Field, y: &mut [f64]) -> Result<(), FlightError> {
        match self.method {
            Integration::Rk4 { dt } => self.rk4(iv, y, dt),
            Integration::Adaptive { rtol, atol } => self.dopri5(iv, y, rtol, atol),
        }
    }

    fn count(&mut self, t: f64) -> Result<(), FlightError> {
        self.steps += 1;
        if self.steps > MAX_STEPS {
            return Err(FlightError::Integration {
                time_s: t,
                reason: format!(
                    "more than {MAX_STEPS} steps along the log (the flight is too stiff or the tolerance too tight)"
                ),
            });
        }
        Ok(())
    }

    fn rk4(&mut self, iv: &impl Field, y: &mut [f64], dt: f64) -> Result<(), FlightError> {
        let (a, b) = (0.0, iv.length());
        let n = ((b - a) / dt).ceil().max(1.0) as usize;
        let h = (b - a) / n as f64;
        let len = y.len();
        for step in 0..n {
            let t = a + step as f64 * h;
            self.count(iv.start() + t)?;
            let [k1, k2, k3, k4, ..] = &mut self.k[..] else { unreachable!() };
            iv.rhs(t, y, k1);
            for i in 0..len {
                self.tmp[i] = y[i] + 0.5 * h * k1[i];
            }
            iv.rhs(t + 0.5 * h, &self.tmp, k2);
            for i in 0..len {
                self.tmp[i] = y[i] + 0.5 * h * k2[i];
            }
            iv.rhs(t + 0.5 * h, &self.tmp, k3);
            for i in 0..len {
                self.tmp[i] = y[i] + h * k3[i];
            }
            iv.rhs(if step + 1 == n { b } else { t + h }, &self.tmp, k4);
            for i in 0..len {
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        Ok(())
    }

    fn dopri5(&mut self, iv: &impl Field, y: &mut [f64], rtol: f64, atol: f64) -> Result<(), FlightError> {
        let (a, b) = (0.0, iv.length());
        let len = y.len();
        let mut t = a;
        // The controller's step, carried from interval to interval; the step taken is cut to
        // end exactly at the interval's end.
        let mut proposal = self.h.unwrap_or(b - a);
        // First same as last: the last stage of an accepted step is the derivative at its end,
        // which is the next step's first stage, also across a sample (the inputs are
        // continuous there) as long as the constants stay the same.
        let mut first_known = self.last == Some(iv.key());
        while t < b {
            let last = t + proposal >= b - 1e-12 * (b - a);
            let h = if last { b - t } else { proposal };
            self.count(iv.start() + t)?;
            if !first_known {
                iv.rhs(t, y, &mut self.k[0]);
            }
            for s in 1..7 {
                for i in 0..len {
                    self.tmp[i] = y[i] + h * (0..s).map(|j| A[s][j] * self.k[j][i]).sum::<f64>();
                }
                let ts = if s >= 5 && last { b } else { t + C[s] * h };
                iv.rhs(ts, &self.tmp, &mut self.k[s]);
            }
            // The 7th stage was evaluated at the 5th-order solution, which is in `tmp`.
            let tested = iv.tested();
            let err = ((0..tested)
                .map(|i| {
                    let e = h * (0..7).map(|j| E[j] * self.k[j][i]).sum::<f64>();
                    let sc = atol + rtol * y[i].abs().max(self.tmp[i].abs());
                    (e / sc).powi(2)
                })
                .sum::<f64>()
                / tested as f64)
                .sqrt();
            let factor = if err == 0.0 { 5.0 } else { (0.9 * err.powf(-0.2)).clamp(0.2, 5.0) };
            // A rejected step keeps its first stage (same time, same state).
            first_known = true;
            if err <= 1.0 {
                t = if last { b } else { t + h };
                y.copy_from_slice(&self.tmp);
                self.k.swap(0, 6);
                // A step cut short at the interval's end does not shrink the next one.
                proposal = if last { proposal.max(h * factor) } else { h * factor };
            } else {
                proposal = h * factor;
                if proposal <= 1e-12 * (b - a).max(1.0) {
                    return Err(FlightError::Integration {
                        time_s: iv.start() + t,
                        reason: format!("the step size fell to {proposal:e} s"),
                    });
                }
            }
        }
        self.h = Some(proposal);
        self.last = Some(iv.key());
        Ok(())
    }

    /// The state was set from outside (a rest at the surface): the next step starts afresh.
    pub fn restart(&mut self) {
        self.last = None;
    }
}
