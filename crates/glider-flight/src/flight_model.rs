//! The seam between a vehicle's flight model and everything that fits, traces or reports it.
//!
//! A [`FlightModel`] flies a log: from what its samples give (pitch, density, pressure, pump
//! volume, ...) to the speed through water U, the angle of attack alpha and the vertical speed
//! w at the samples asked for, with the exact derivatives of w and U in any of its fittable
//! parameters ([`FlightModel::fly`]). A steady model needs only one sample at a time
//! ([`FlightModel::flight`]; `fly` then calls it per sample); a dynamic one integrates
//! along the log and replaces `fly`. The calibration ([`crate::calibrate_with`])
//! assembles its residuals and Jacobian from these alone, so a second vehicle is a second
//! implementation, not a branch in the fit. The steady Slocum model of Merckelbach et al.
//! (2019) is [`SteadySlocum`], their dynamic one (gliderflight's) [`DynamicSlocum`](crate::DynamicSlocum).
use crate::FlightError;
use crate::model::{FlightInput, FlightParam, FlightParams, SteadyFlight, flight_with_gradient_ext};
use std::fmt;

/// The flight of one sample and the derivatives of w and U in the parameters asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleFlight {
    /// U, alpha, w and whether the sample flies.
    pub flight: SteadyFlight,
    /// dw/dq for each parameter q asked for, in their order (m/s per unit of q).
    pub dw: Vec<f64>,
    /// dU/dq, likewise.
    pub du: Vec<f64>,
    /// With a per-set parameter ([`FlightModel::fly`]'s `per`): (set, dw/dv, dU/dv) for the
    /// value v of each set that moves this sample (its own set's; for a dynamic model also
    /// the earlier sets' since the last rest). Empty otherwise.
    pub per_set: Vec<(usize, f64, f64)>,
}

/// A log as a flight model flies it: every sample's time and input, and the constants each
/// sample flies with (`sets[set_of[i]]` for sample `i`).
#[derive(Debug, Clone, Copy)]
pub struct Series<'a, I, P> {
    /// Sample times (s), strictly increasing.
    pub time_s: &'a [f64],
    /// What each sample gives the model.
    pub inputs: &'a [I],
    /// The sets of constants.
    pub sets: &'a [P],
    /// The set of every sample.
    pub set_of: &'a [usize],
}

/// A flight model with its parameter set and constants.
pub trait FlightModel {
    /// A named parameter of the model.
    type Param: Copy + PartialEq + fmt::Display;
    /// The model's constants, fitted and fixed.
    type Params: Copy;
    /// What one sample of a log gives the model.
    type Input;

    /// The parameters a calibration may fit, in their canonical order.
    fn fittable(&self) -> &'static [Self::Param];

    /// The value of parameter `q` in `p`.
    fn get(&self, p: &Self::Params, q: Self::Param) -> f64;

    /// Sets parameter `q` of `p` after checking its range.
    fn set(&self, p: &mut Self::Params, q: Self::Param, value: f64) -> Result<(), FlightError>;

    /// The flight of sample `x` with the constants `p`, and the derivatives of w and U in the
    /// fittable parameters `wrt`. With `continuation`, a sample whose buoyancy cannot hold
    /// its pitch keeps a residual that depends smoothly on the parameters (for approaching an
    /// optimum; the physical model has none there).
    fn flight(&self, p: &Self::Params, x: &Self::Input, wrt: &[Self::Param], continuation: bool) -> SampleFlight;

    /// Flies `series` and hands the flight at each of the samples `at` (increasing indices)
    /// to `each(k, flight)` (`k` the position in `at`), in order, with the derivatives of w and
    /// U in `wrt` and, with `per = Some((q, k))`, those in the value of `q` of each of the first
    /// `k` sets (a set from `k` on carries no fitted value of its own) in
    /// [`SampleFlight::per_set`]. The default flies each sample on its own with
    /// [`flight`](Self::flight) (a steady model); a dynamic model integrates along the log, and
    /// a set's value then also moves the samples after the set's own.
    fn fly(
        &self,
        series: &Series<'_, Self::Input, Self::Params>,
        at: &[usize],
        wrt: &[Self::Param],
        per: Option<(Self::Param, usize)>,
        continuation: bool,
        mut each: impl FnMut(usize, SampleFlight),
    ) -> Result<(), FlightError> {
        let n = wrt.len();
        let mut all = wrt.to_vec();
        all.extend(per.map(|(q, _)| q));
        for (k, &i) in at.iter().enumerate() {
            let set = series.set_of[i];
            let mut f = self.flight(&series.sets[set], &series.inputs[i], &all, continuation);
            if let Some((_, sets)) = per {
                let (dw, du) = (f.dw.pop(), f.du.pop());
                if let (true, Some(dw), Some(du)) = (set < sets, dw, du) {
                    f.per_set.push((set, dw, du));
                }
            }
            debug_assert_eq!(f.dw.len(), n);
            each(k, f);
        }
        Ok(())
    }

    /// [`fly`](Self::fly), the flights collected.
    fn flights(
        &self,
        series: &Series<'_, Self::Input, Self::Params>,
        at: &[usize],
        wrt: &[Self::Param],
        per: Option<(Self::Param, usize)>,
        continuation: bool,
    ) -> Result<Vec<SampleFlight>, FlightError> {
        let mut out = Vec::with_capacity(at.len());
        self.fly(series, at, wrt, per, continuation, |_, f| out.push(f))?;
        Ok(out)
    }

    /// Whether the model has a continuation (stalled samples keeping a gradient) that a fit
    /// should approach the optimum on before finishing on the physical model.
    fn has_continuation(&self) -> bool {
        true
    }
}

/// The steady-state Slocum model of Merckelbach et al. (2019), section 2, with gliderflight
/// 1.2.1's constants ([`crate::model`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SteadySlocum;

impl FlightModel for SteadySlocum {
    type Param = FlightParam;
    type Params = FlightParams;
    type Input = FlightInput;

    fn fittable(&self) -> &'static [FlightParam] {
        &FlightParam::FITTABLE
    }

    fn get(&self, p: &FlightParams, q: FlightParam) -> f64 {
        p.get(q)
    }

    fn set(&self, p: &mut FlightParams, q: FlightParam, value: f64) -> Result<(), FlightError> {
        p.set(q, value)
    }

    fn flight(&self, p: &FlightParams, x: &FlightInput, wrt: &[FlightParam], continuation: bool) -> SampleFlight {
        let (flight, dw, du) = flight_with_gradient_ext(p, x, wrt, continuation);
        SampleFlight { flight, dw, du, per_set: Vec::new() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Through the trait the steady model gives exactly what its functions give, and its
    /// w-derivatives match central differences of w in every fittable parameter.
    #[test]
    fn the_steady_model_through_the_trait_matches_differences() {
        let m = SteadySlocum;
        let p = FlightParams::default();
        let x = FlightInput { pitch: -0.45, rho: 1025.0, pressure_pa: 3e5, dv_m3: -250e-6 };
        let s = m.flight(&p, &x, m.fittable(), false);
        assert_eq!(s.flight, crate::model::steady_flight(&p, &x));
        for (k, &q) in m.fittable().iter().enumerate() {
            let h = 1e-6 * m.get(&p, q).abs().max(1e-12);
            let at = |v: f64| {
                let mut pp = p;
                m.set(&mut pp, q, v).unwrap();
                m.flight(&pp, &x, &[], false).flight.w
            };
            let v = m.get(&p, q);
            let fd = (at(v + h) - at(v - h)) / (2.0 * h);
            assert!((s.dw[k] - fd).abs() <= 1e-6 * fd.abs().max(1e-9), "{q}: {} vs {fd}", s.dw[k]);
        }
    }
}
