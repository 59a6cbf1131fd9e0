//! Adaptive Dormand-Prince 5(4) with error control and its fourth-order continuous extension
//! (Hairer, Norsett & Wanner, *Solving ODEs I*, sec. II.5 and II.6; the coefficients of
//! `dopri5.f`). The error test covers the derivative parts of dual-number states too, so
//! sensitivities are controlled like the states.
use super::{Control, Integrator, OdeSystem, Stats, check_finite, check_span, observe_until, segments};
use crate::{ModelError, Scalar};
use nalgebra::SVector;

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// `base + sum_i c_i v_i`, component by component with scalar-by-f64 products (cheap for
/// dual numbers: no dual-by-dual multiplication).
#[inline]
pub(crate) fn lincomb<T: Scalar, const N: usize>(
    base: Option<&SVector<T, N>>,
    terms: &[(f64, &SVector<T, N>)],
) -> SVector<T, N> {
    SVector::from_fn(|i, _| {
        let mut acc = match base {
            Some(b) => b[i],
            None => terms[0].1[i] * terms[0].0,
        };
        let skip = usize::from(base.is_none());
        for (c, v) in &terms[skip..] {
            acc += v[i] * *c;
        }
        acc
    })
}

/// Adaptive Dormand-Prince 5(4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5 {
    c: Control,
}

impl Dopri5 {
    /// Relative and absolute tolerances per component (derivative parts included).
    pub fn new(rtol: f64, atol: f64) -> Result<Self, ModelError> {
        Ok(Self { c: Control::new(rtol, atol)? })
    }

    /// The largest step allowed (s).
    pub fn with_max_step(mut self, h_max: f64) -> Result<Self, ModelError> {
        self.c = self.c.with_max_step(h_max)?;
        Ok(self)
    }

    /// The maximum number of steps before giving up.
    pub fn with_max_steps(mut self, n: usize) -> Self {
        self.c = self.c.with_max_steps(n);
        self
    }

    /// Weighted RMS norm of `e` with the scales of `y0` and `y1`, derivative parts included.
    fn norm<T: Scalar, const N: usize>(&self, e: &SVector<T, N>, y0: &SVector<T, N>, y1: &SVector<T, N>) -> f64 {
        let mut sum = 0.0;
        let parts = T::n_parts();
        for i in 0..N {
            let sc = self.c.atol + self.c.rtol * y0[i].value().abs().max(y1[i].value().abs());
            sum += (e[i].value() / sc).powi(2);
            for j in 0..parts {
                let sc = self.c.atol + self.c.rtol * y0[i].part(j).abs().max(y1[i].part(j).abs());
                sum += (e[i].part(j) / sc).powi(2);
            }
        }
        (sum / (N * (1 + parts)) as f64).sqrt()
    }

    /// Initial step (Hairer's `hinit`).
    fn initial_step<T: Scalar, const N: usize, S: OdeSystem<T, N>>(
        &self,
        sys: &S,
        t: f64,
        y: &SVector<T, N>,
        f0: &SVector<T, N>,
        span: f64,
    ) -> f64 {
        let d0 = self.norm(y, y, y);
        let d1 = self.norm(f0, y, y);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        let h0 = h0.min(span);
        let y1 = y + f0 * T::from(h0);
        let f1 = sys.rhs(t + h0, &y1);
        let d2 = self.norm(&(f1 - f0), y, y) / h0;
        let h1 = if d1.max(d2) <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(0.2) };
        (100.0 * h0).min(h1).min(span).min(self.c.h_max)
    }
}

impl Integrator for Dopri5 {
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
        let mut next_out = observe_until(outputs, 0, t0, &y, &mut observe);
        let mut h_prev: Option<f64> = None;
        for (a, b) in segments(t0, t_end, breakpoints) {
            let span = b - a;
            if span <= 0.0 {
                continue;
            }
            let mut t = a;
            let mut k1 = sys.rhs(t, &y);
            stats.rhs_evals += 1;
            let mut h = self.c.first_step(h_prev, span, || {
                stats.rhs_evals += 1;
                self.initial_step(sys, t, &y, &k1, span)
            });
            let mut last_rejected = false;
            loop {
                let (h_step, last) = self.c.step(&stats, t, b, h)?;
                let hh = h_step;
                let k2 = sys.rhs(t + C2 * hh, &lincomb(Some(&y), &[(A21 * hh, &k1)]));
                let k3 = sys.rhs(t + C3 * hh, &lincomb(Some(&y), &[(A31 * hh, &k1), (A32 * hh, &k2)]));
                let k4 = sys.rhs(t + C4 * hh, &lincomb(Some(&y), &[(A41 * hh, &k1), (A42 * hh, &k2), (A43 * hh, &k3)]));
                let k5 = sys.rhs(
                    t + C5 * hh,
                    &lincomb(Some(&y), &[(A51 * hh, &k1), (A52 * hh, &k2), (A53 * hh, &k3), (A54 * hh, &k4)]),
                );
                let t1 = if last { b } else { t + hh };
                let k6 = sys.rhs(
                    t1,
                    &lincomb(
                        Some(&y),
                        &[(A61 * hh, &k1), (A62 * hh, &k2), (A63 * hh, &k3), (A64 * hh, &k4), (A65 * hh, &k5)],
                    ),
                );
                let y1 = lincomb(
                    Some(&y),
                    &[(A71 * hh, &k1), (A73 * hh, &k3), (A74 * hh, &k4), (A75 * hh, &k5), (A76 * hh, &k6)],
                );
                let k7 = sys.rhs(t1, &y1);
                stats.rhs_evals += 6;
                let err_vec = lincomb(
                    None,
                    &[(E1 * hh, &k1), (E3 * hh, &k3), (E4 * hh, &k4), (E5 * hh, &k5), (E6 * hh, &k6), (E7 * hh, &k7)],
                );
                let err = self.norm(&err_vec, &y, &y1);
                if !err.is_finite() {
                    check_finite(t1, &y1)?;
                }
                if err <= 1.0 {
                    check_finite(t1, &y1)?;
                    stats.steps += 1;
                    if next_out < outputs.len() && outputs[next_out] <= t1 {
                        let ydiff = y1 - y;
                        let bspl = lincomb(None, &[(hh, &k1), (-1.0, &ydiff)]);
                        let r4 = lincomb(None, &[(1.0, &ydiff), (-hh, &k7), (-1.0, &bspl)]);
                        let r5 = lincomb(
                            None,
                            &[
                                (D1 * hh, &k1),
                                (D3 * hh, &k3),
                                (D4 * hh, &k4),
                                (D5 * hh, &k5),
                                (D6 * hh, &k6),
                                (D7 * hh, &k7),
                            ],
                        );
                        while next_out < outputs.len() && outputs[next_out] <= t1 {
                            let to = outputs[next_out];
                            if to >= t1 {
                                observe(next_out, to, &y1);
                            } else {
                                let th = ((to - t) / h_step).clamp(0.0, 1.0);
                                let th1 = 1.0 - th;
                                let yo = y
                                    + (ydiff + (bspl + (r4 + r5 * T::from(th1)) * T::from(th)) * T::from(th1))
                                        * T::from(th);
                                observe(next_out, to, &yo);
                            }
                            next_out += 1;
                        }
                    }
                    let fac = if err == 0.0 { 10.0 } else { (0.9 * err.powf(-0.2)).clamp(0.2, 10.0) };
                    let fac = if last_rejected { fac.min(1.0) } else { fac };
                    let h_new = (h_step * fac).min(self.c.h_max);
                    y = y1;
                    k1 = k7;
                    t = t1;
                    last_rejected = false;
                    if last {
                        // Keep the step the controller wanted, not the one cut to reach b.
                        h_prev = Some(if h_step < h { h } else { h_new });
                        break;
                    }
                    h = h_new;
                } else {
                    stats.rejected += 1;
                    last_rejected = true;
                    h = h_step * (0.9 * err.powf(-0.2)).clamp(0.2, 1.0);
                    if h < 1e-14 * t.abs().max(1.0) {
                        return Err(ModelError::Integration { t, reason: "step size underflow".into() });
                    }
                }
            }
        }
        observe_until(outputs, next_out, f64::INFINITY, &y, &mut observe);
        Ok((y, stats))
    }
}
