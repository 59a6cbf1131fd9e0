//! The forced dynamic Slocum model of Merckelbach et al. (2019), section 3, as gliderflight
//! 1.2.1's `DynamicGliderModel` states it: the steady model's buoyancy, lift and drag, with the
//! glider's and its added masses accelerated by their imbalance (`forces`), forced by the
//! *logged* pitch, pump volume, density and pressure (linear between samples), integrated
//! along the whole log with exact sensitivities (`integrate`).
//!
//! * Start: at the first sample the glider flies the steady flight of its inputs (the model's
//!   own equilibrium, [`crate::model`]), or rests if that sample is at the surface or the
//!   steady model has no flight there.
//! * Surface: on every sample interval with an end shallower than the surface cut-off
//!   (pressure in dbar taken as metres, gliderflight's `max_depth_considered_surface`,
//!   default 0.5 m) the glider is held at rest, u = w = 0 (gliderflight's RK4 does this; its
//!   default `solve_ivp` path relaxes to rest with a 5-s time scale instead).
//! * The constants of sample i apply on the interval after it.
mod forces;
mod integrate;

pub use crate::ode::{Integration, MAX_STEPS};
pub use forces::AddedMass;

use crate::FlightError;
use crate::flight_model::{FlightModel, SampleFlight, Series};
use crate::model::{FlightInput, FlightParam, FlightParams, SteadyFlight, flight_with_gradient_ext};
use crate::ode::Stepper;
use forces::Lift;
use integrate::Interval;

/// The forced dynamic model with its settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicSlocum {
    /// Added-mass fractions (gliderflight's k1 = 0.2, k2 = 0.92 by default).
    pub added_mass: AddedMass,
    /// How it is integrated.
    pub integration: Integration,
    /// Depth (m, pressure in dbar) above which the glider is held at rest.
    pub surface_depth_m: f64,
}

impl Default for DynamicSlocum {
    fn default() -> Self {
        Self { added_mass: AddedMass { k1: 0.2, k2: 0.92 }, integration: Integration::default(), surface_depth_m: 0.5 }
    }
}

impl DynamicSlocum {
    /// Checks the settings: k1, k2 >= 0 and finite, tolerances in (0, 1) (relative at least
    /// 1e-14), dt in (0, 600] s, the cut-off finite and >= 0.
    pub fn checked(self) -> Result<Self, FlightError> {
        let bad =
            |name: &'static str, value: f64, range: &'static str| FlightError::InvalidValue { name, value, range };
        for (name, v) in [("k1", self.added_mass.k1), ("k2", self.added_mass.k2)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(name, v, ">= 0 (a fraction of the glider's mass)"));
            }
        }
        match self.integration {
            Integration::Adaptive { rtol, atol } => {
                if !(rtol.is_finite() && (1e-14..1.0).contains(&rtol)) {
                    return Err(bad("rtol", rtol, "in [1e-14, 1)"));
                }
                if !(atol.is_finite() && atol > 0.0 && atol < 1.0) {
                    return Err(bad("atol", atol, "in (0, 1) m/s"));
                }
            }
            Integration::Rk4 { dt } => {
                if !(dt.is_finite() && dt > 0.0 && dt <= 600.0) {
                    return Err(bad("dt", dt, "in (0, 600] s"));
                }
            }
        }
        let s = self.surface_depth_m;
        if !(s.is_finite() && s >= 0.0) {
            return Err(bad("surface_depth", s, ">= 0 m"));
        }
        Ok(self)
    }

    fn at_surface(&self, x: &FlightInput) -> bool {
        x.pressure_pa < self.surface_depth_m * 1e4
    }
}

impl FlightModel for DynamicSlocum {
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

    /// The model's equilibrium at one sample: the steady flight (the forces balance exactly
    /// where the steady model's angle-of-attack equation and speed hold).
    fn flight(&self, p: &FlightParams, x: &FlightInput, wrt: &[FlightParam], continuation: bool) -> SampleFlight {
        let (flight, dw, du) = flight_with_gradient_ext(p, x, wrt, continuation);
        SampleFlight { flight, dw, du, per_set: Vec::new() }
    }

    fn fly(
        &self,
        series: &Series<'_, FlightInput, FlightParams>,
        at: &[usize],
        wrt: &[FlightParam],
        per: Option<(FlightParam, usize)>,
        _continuation: bool,
        mut each: impl FnMut(usize, SampleFlight),
    ) -> Result<(), FlightError> {
        self.checked()?;
        let n = wrt.len();
        let k = per.map_or(0, |(_, k)| k);
        let columns = n + k;
        let mut y = vec![0.0; 2 + 2 * columns];
        let Some(&end) = at.last() else { return Ok(()) };
        let inputs = series.inputs;
        if let Integration::Rk4 { dt } = self.integration {
            // RK4's work is known before it starts: refuse a step that would exceed the budget.
            let steps: f64 = (0..end).map(|i| ((series.time_s[i + 1] - series.time_s[i]) / dt).ceil().max(1.0)).sum();
            if steps > MAX_STEPS as f64 {
                return Err(FlightError::Integration {
                    time_s: series.time_s[0],
                    reason: format!(
                        "RK4 at dt = {dt} s needs {steps:.3e} steps along this log (at most {MAX_STEPS}): give a larger dt"
                    ),
                });
            }
        }
        let set0 = series.set_of[0];
        let mut start = 0..0;
        if !self.at_surface(&inputs[0]) {
            self.steady_start(&series.sets[set0], &inputs[0], wrt, per.filter(|_| set0 < k), set0, &mut y);
            if per.is_some() && set0 < k {
                start = set0..set0 + 1;
            }
        }
        let mut stepper = Stepper::new(self.integration, y.len());
        let lifts: Vec<Lift> = series.sets.iter().map(Lift::of).collect();
        let mut forcing: Vec<(usize, FlightParam)> = wrt.iter().copied().enumerate().collect();
        let mut next = at.iter().enumerate().peekable();
        // The sets whose value has moved the flight since the last rest.
        let mut touched = start;
        for i in 0..=end {
            if let Some(&(k, _)) = next.peek().filter(|(_, j)| **j == i) {
                next.next();
                each(k, observe(&y, inputs[i].pitch, n, touched.clone()));
            }
            if i == end {
                break;
            }
            if self.at_surface(&inputs[i]) || self.at_surface(&inputs[i + 1]) {
                y.fill(0.0);
                stepper.restart();
                touched = 0..0;
                continue;
            }
            let set = series.set_of[i];
            forcing.truncate(n);
            if let Some((q, k)) = per
                && set < k
            {
                forcing.push((n + set, q));
                touched =
                    if touched.is_empty() { set..set + 1 } else { touched.start.min(set)..touched.end.max(set + 1) };
            }
            let iv = Interval {
                p: &series.sets[set],
                lift: lifts[set],
                key: set,
                m: self.added_mass,
                ends: (&inputs[i], &inputs[i + 1]),
                length: series.time_s[i + 1] - series.time_s[i],
                start: series.time_s[i],
                forcing: &forcing,
                columns,
            };
            stepper.advance(&iv, &mut y)?;
        }
        Ok(())
    }

    /// The dynamic model has no stall to continue through: it approaches its optimum directly.
    fn has_continuation(&self) -> bool {
        false
    }
}

impl DynamicSlocum {
    /// The steady flight of the first sample and its sensitivities as the starting state
    /// (u = U cos(gamma), w = U sin(gamma), du = (dU - sin(gamma) dw) / cos(gamma)); rest where
    /// the steady model has no flight.
    fn steady_start(
        &self,
        p: &FlightParams,
        x: &FlightInput,
        wrt: &[FlightParam],
        per: Option<(FlightParam, usize)>,
        set: usize,
        y: &mut [f64],
    ) {
        let mut all = wrt.to_vec();
        all.extend(per.map(|(q, _)| q));
        let (f, dw, du) = flight_with_gradient_ext(p, x, &all, false);
        if !(f.flies && f.speed > 0.0) {
            return;
        }
        let (sg, cg) = (x.pitch + f.alpha).sin_cos();
        y[0] = f.speed * cg;
        y[1] = f.w;
        let n = wrt.len();
        for (j, (dwq, duq)) in dw.iter().zip(&du).enumerate() {
            let c = if j < n { j } else { n + set };
            y[2 + 2 * c] = (duq - sg * dwq) / cg;
            y[3 + 2 * c] = *dwq;
        }
    }
}

/// The flight and its derivatives at a sample from the augmented state: the `n` shared
/// parameters' columns, then the sets' of `sets` (the only ones that can be non-zero).
fn observe(y: &[f64], pitch: f64, n: usize, sets: std::ops::Range<usize>) -> SampleFlight {
    let (u, w) = (y[0], y[1]);
    let speed = u.hypot(w);
    let alpha = w.atan2(u) - pitch;
    let du_of = |c: usize| if speed > 0.0 { (u * y[2 + 2 * c] + w * y[3 + 2 * c]) / speed } else { 0.0 };
    let dw: Vec<f64> = (0..n).map(|c| y[3 + 2 * c]).collect();
    let du: Vec<f64> = (0..n).map(du_of).collect();
    let per_set = sets.map(|s| (s, y[3 + 2 * (n + s)], du_of(n + s))).collect();
    SampleFlight { flight: SteadyFlight { alpha, speed, w, flies: speed > 0.0 }, dw, du, per_set }
}

#[cfg(test)]
mod tests;
