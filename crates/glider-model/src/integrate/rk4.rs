//! Classic fourth-order Runge-Kutta with a fixed step, adjusted in each segment between
//! breakpoints so that it lands on them exactly; outputs by cubic Hermite interpolation.
use super::{Integrator, MAX_STEPS, OdeSystem, Stats, check_finite, check_span, observe_until, segments};
use crate::{ModelError, Scalar};
use nalgebra::SVector;

/// Fixed-step RK4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4 {
    h: f64,
}

impl Rk4 {
    /// RK4 with nominal step `h` (s) (each segment uses the largest step <= h that divides it).
    pub fn new(h: f64) -> Result<Self, ModelError> {
        if h.is_finite() && h > 0.0 {
            Ok(Self { h })
        } else {
            Err(ModelError::Infeasible { field: "dt", value: h, reason: "the RK4 step must be positive".into() })
        }
    }

    /// The nominal step (s).
    pub fn step(&self) -> f64 {
        self.h
    }
}

impl Integrator for Rk4 {
    fn integrate<T: Scalar, const N: usize, S: OdeSystem<T, N>>(
        &self,
        sys: &S,
        t0: f64,
        y0: &SVector<T, N>,
        t_end: f64,
        breakpoints: &[f64],
        outputs: &[f64],
        mut observe: impl FnMut(usize, f64, &SVector<T, N>),
    ) -> Result<(SVector<T, N>, Stats), ModelError> {
        check_span(t0, t_end, outputs)?;
        let mut stats = Stats::default();
        let mut y = *y0;
        let segments = segments(t0, t_end, breakpoints);
        // The step count, checked in floating point before the first step (it may overflow).
        let steps_of = |a: f64, b: f64| ((b - a) / self.h - 1e-9).ceil().max(1.0);
        let total: f64 = segments.iter().map(|&(a, b)| steps_of(a, b)).sum();
        if !(total <= MAX_STEPS as f64) {
            return Err(ModelError::Infeasible {
                field: "dt",
                value: self.h,
                reason: format!(
                    "RK4 over {} s would take {total:e} steps, more than the limit of {MAX_STEPS} steps that every integrator keeps: use a step of at least {:e} s",
                    t_end - t0,
                    (t_end - t0) / MAX_STEPS as f64
                ),
            });
        }
        let mut next_out = observe_until(outputs, 0, t0, &y, &mut observe);
        for (a, b) in segments {
            let n = steps_of(a, b) as usize;
            let h = (b - a) / n as f64;
            let mut f0 = sys.rhs(a, &y);
            stats.rhs_evals += 1;
            for i in 0..n {
                let t = a + i as f64 * h;
                let hs = T::from(h);
                let k1 = f0;
                let k2 = sys.rhs(t + 0.5 * h, &(y + k1 * (hs * 0.5)));
                let k3 = sys.rhs(t + 0.5 * h, &(y + k2 * (hs * 0.5)));
                let t1 = if i + 1 == n { b } else { t + h };
                let k4 = sys.rhs(t1, &(y + k3 * hs));
                let y1 = y + (k1 + k2 * T::from(2.0) + k3 * T::from(2.0) + k4) * (hs / 6.0);
                check_finite(t1, &y1)?;
                let f1 = sys.rhs(t1, &y1);
                stats.rhs_evals += 4;
                stats.steps += 1;
                while next_out < outputs.len() && outputs[next_out] <= t1 {
                    let th = ((outputs[next_out] - t) / h).clamp(0.0, 1.0);
                    let (t2, t3) = (th * th, th * th * th);
                    let yo = y * T::from(2.0 * t3 - 3.0 * t2 + 1.0)
                        + f0 * T::from(h * (t3 - 2.0 * t2 + th))
                        + y1 * T::from(-2.0 * t3 + 3.0 * t2)
                        + f1 * T::from(h * (t3 - t2));
                    observe(next_out, outputs[next_out], &yo);
                    next_out += 1;
                }
                y = y1;
                f0 = f1;
            }
        }
        observe_until(outputs, next_out, f64::INFINITY, &y, &mut observe);
        Ok((y, stats))
    }
}
