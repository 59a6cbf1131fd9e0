//! The flight along the whole mission: a flight model flown along every sample of a log with
//! a calibration, and the vertical water velocity it implies (observed dh/dt minus modelled w,
//! Merckelbach et al. 2019, section 4), as a table for figures and for the `--out` CSV.
use super::log::FlightLog;
use super::model::{FlightInput, FlightParams, SteadyFlight, steady_flight};
#[cfg(doc)]
use crate::FlightFit;
use crate::{FlightError, Series, SlocumModel};
use std::fmt::Write;

/// The CSV header of [`FlightTrace::to_csv`].
pub const TRACE_HEADER: &str =
    "time_s,pitch_rad,alpha_rad,speed_m_s,horizontal_speed_m_s,w_model_m_s,w_observed_m_s,w_water_m_s,in_window";

/// The modelled flight per sample.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FlightTrace {
    /// Time (s).
    pub time_s: Vec<f64>,
    /// Pitch theta (rad).
    pub pitch: Vec<f64>,
    /// Angle of attack alpha (rad).
    pub alpha: Vec<f64>,
    /// Speed through water U (m/s) (0 where the model has no steady flight).
    pub speed: Vec<f64>,
    /// Horizontal speed through water U cos(theta + alpha) (m/s).
    pub horizontal_speed: Vec<f64>,
    /// Modelled vertical speed w (m/s), positive up.
    pub w_model: Vec<f64>,
    /// dh/dt from pressure (m/s) (NaN where undefined).
    pub w_observed: Vec<f64>,
    /// Inside the depth window of the calibration.
    pub in_window: Vec<bool>,
}

impl FlightTrace {
    /// Evaluates the model on every sample of `log`, sample `i` with `params(i)`; dh/dt with
    /// `rho0` (kg/m^3); the window `min_depth..=max_depth` (m) (pressure in dbar as metres).
    pub fn new<'a>(
        log: &FlightLog,
        params: impl Fn(usize) -> &'a FlightParams,
        rho0: f64,
        (min_depth, max_depth): (f64, f64),
    ) -> Self {
        let mut tr =
            Self { time_s: log.time_s.clone(), w_observed: log.observed_vertical_speed(rho0), ..Self::default() };
        for i in 0..log.len() {
            let x = log.input(i);
            tr.push(&x, &steady_flight(params(i), &x), (min_depth..=max_depth).contains(&log.depth_m(i)));
        }
        tr
    }

    /// The flight of `model` along `log`, sample `i` with the constants `sets[set_of[i]]`
    /// ([`FlightFit::sets`] gives those of a calibration), as [`new`](Self::new) gives it for
    /// the steady model.
    pub fn flown<M: SlocumModel>(
        model: &M,
        log: &FlightLog,
        (sets, set_of): (&[FlightParams], &[usize]),
        rho0: f64,
        (min_depth, max_depth): (f64, f64),
    ) -> Result<Self, FlightError> {
        let inputs: Vec<FlightInput> = (0..log.len()).map(|i| log.input(i)).collect();
        let series = Series { time_s: &log.time_s, inputs: &inputs, sets, set_of };
        let all: Vec<usize> = (0..log.len()).collect();
        let flights = model.flights(&series, &all, &[], None, false)?;
        let mut tr =
            Self { time_s: log.time_s.clone(), w_observed: log.observed_vertical_speed(rho0), ..Self::default() };
        for (i, (x, f)) in inputs.iter().zip(&flights).enumerate() {
            tr.push(x, &f.flight, (min_depth..=max_depth).contains(&log.depth_m(i)));
        }
        Ok(tr)
    }

    fn push(&mut self, x: &FlightInput, f: &SteadyFlight, in_window: bool) {
        self.pitch.push(x.pitch);
        self.alpha.push(f.alpha);
        self.speed.push(f.speed);
        self.horizontal_speed.push(f.speed * (x.pitch + f.alpha).cos());
        self.w_model.push(f.w);
        self.in_window.push(in_window);
    }

    /// Vertical water velocity w_observed - w_model (m/s) of sample `i` (NaN where dh/dt is).
    pub fn w_water(&self, i: usize) -> f64 {
        self.w_observed[i] - self.w_model[i]
    }

    /// The table as CSV with [`TRACE_HEADER`]: shortest round-trip decimals, an empty cell where
    /// a value is undefined (read as NaN by pandas and MATLAB), `in_window` as 1 or 0.
    pub fn to_csv(&self) -> String {
        let mut s = String::with_capacity(160 * self.time_s.len() + 100);
        s.push_str(TRACE_HEADER);
        s.push('\n');
        let cell = |s: &mut String, v: f64| {
            if v.is_finite() {
                let _ = write!(s, "{v:?}");
            }
        };
        for i in 0..self.time_s.len() {
            for (k, v) in [
                self.time_s[i],
                self.pitch[i],
                self.alpha[i],
                self.speed[i],
                self.horizontal_speed[i],
                self.w_model[i],
                self.w_observed[i],
                self.w_water(i),
            ]
            .into_iter()
            .enumerate()
            {
                if k > 0 {
                    s.push(',');
                }
                cell(&mut s, v);
            }
            s.push_str(if self.in_window[i] { ",1\n" } else { ",0\n" });
        }
        s
    }
}
