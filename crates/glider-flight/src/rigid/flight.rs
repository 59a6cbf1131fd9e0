//! The rigid-body model flown along a log: each underwater stretch from the trim of its first
//! sample, driven by the logged pump, battery, density and pressure (linear between samples),
//! with the sensitivities of every state in the estimated parameters integrated alongside (the
//! right-hand side evaluated in dual numbers seeded with the current sensitivities gives
//! f_y S + f_p in one pass).
//!
//! * Stretches: runs of samples deeper than the surface cut-off that last at least
//!   [`Plan::min_stretch_s`]; the glider at the surface (half out of the water) is not modelled.
//! * Depth: the observed depth is the hydrostatic one, p / (rho0 g), with the reference density
//!   rho0 of the steady fit (1004 kg/m^3 by default, gliderflight's; dh/dt is the same
//!   -(dp/dt) / (rho0 g) the steady and forced fits compare with). The depth windows and the
//!   surface cut-off are in pressure (dbar as metres), as there.
//! * Depth restarts: z does not act back on the dynamics (the density and pressure are the logged ones),
//!   so the modelled depth is restarted at the observed depth wherever [`Plan::resets`] says (the
//!   start of every stretch and of every run of fitted samples): the depth residual then measures
//!   the integrated vertical-velocity error of that run only.
use super::equations::{Coefs, Drive, NS, THETA, V1, V3, Z, kinematics};
use super::trim::{state, trim};
use super::vehicle::{RigidParam, SlocumVehicle};
use crate::log::FlightLog;
use crate::ode::{Field, Integration, Stepper};
use crate::{FlightError, LogError};
use num_dual::{Derivative, DualNum, DualSVec64};
use std::ops::Range;

/// A number with `N` derivative parts (`f64`: none).
pub(crate) trait Part: DualNum<Primitive = f64> + Copy {
    /// Number of derivative parts.
    const N: usize;
    /// The number of value `v` and derivative parts `parts` (length `N`).
    fn seeded(v: f64, parts: &[f64]) -> Self;
    /// The number of value `v` whose part `j` is one.
    fn unit(v: f64, j: usize) -> Self;
    /// Its value.
    fn value(&self) -> f64;
    /// Writes its parts into `out` (length `N`).
    fn parts_into(&self, out: &mut [f64]);
}

impl Part for f64 {
    const N: usize = 0;
    fn seeded(v: f64, _: &[f64]) -> Self {
        v
    }
    fn unit(v: f64, _: usize) -> Self {
        v
    }
    fn value(&self) -> f64 {
        *self
    }
    fn parts_into(&self, _: &mut [f64]) {}
}

impl<const K: usize> Part for DualSVec64<K> {
    const N: usize = K;
    fn seeded(v: f64, parts: &[f64]) -> Self {
        Self::new(v, Derivative::some(nalgebra::SVector::from_column_slice(parts)))
    }
    fn unit(v: f64, j: usize) -> Self {
        let mut e = nalgebra::SVector::<f64, K>::zeros();
        e[j] = 1.0;
        Self::new(v, Derivative::some(e))
    }
    fn value(&self) -> f64 {
        self.re
    }
    fn parts_into(&self, out: &mut [f64]) {
        match &self.eps.0 {
            Some(e) => out.copy_from_slice(e.as_slice()),
            None => out.fill(0.0),
        }
    }
}

/// The logged series the model is driven by and compared with.
#[derive(Debug, Clone, PartialEq)]
pub struct Logged {
    /// Time (s), increasing.
    pub time_s: Vec<f64>,
    /// Inputs at every sample.
    pub drive: Vec<Drive>,
    /// Pressure in dbar: the depth of the windows and the surface cut-off (m).
    pub pressure_dbar: Vec<f64>,
    /// Observed depth (m): the hydrostatic p / (rho0 g).
    pub depth_m: Vec<f64>,
}

impl Logged {
    /// The log as the model sees it, its depth p / (`rho0` g); an error if it has no battery
    /// column.
    pub fn from_log(log: &FlightLog, source: &str, rho0: f64) -> Result<Self, FlightError> {
        let Some(battery) = &log.battery_position_m else {
            return Err(FlightError::Log(LogError::MissingColumn {
                source_name: source.into(),
                column: "battery_position_m (the full Slocum model is driven by the battery; glider flight-log writes it from m_battpos)".into(),
            }));
        };
        let drive = (0..log.len())
            .map(|i| {
                let x = log.input(i);
                Drive { dv: x.dv_m3, xb: battery[i], rho: x.rho, pressure_pa: x.pressure_pa }
            })
            .collect();
        Ok(Self {
            time_s: log.time_s.clone(),
            drive,
            pressure_dbar: (0..log.len()).map(|i| log.depth_m(i)).collect(),
            depth_m: log.hydrostatic_depth_m(rho0),
        })
    }

    /// An error at the first sample whose pump volume or battery position is outside the
    /// vehicle's pump range or battery travel (a log of another vehicle, or a vehicle file of
    /// the wrong ranges; a tolerance of 1e-9 of the range allows for rounding).
    pub fn check_within(&self, vehicle: &SlocumVehicle, source: &str) -> Result<(), FlightError> {
        let (pmin, pmax) = vehicle.pump_range_cc;
        let (bmin, bmax) = vehicle.battery_travel_m;
        let outside = |x: f64, lo: f64, hi: f64| {
            let slack = 1e-9 * (hi - lo);
            x < lo - slack || x > hi + slack
        };
        for (t, d) in self.time_s.iter().zip(&self.drive) {
            let err = |column, value, unit, what, min, max, keys| FlightError::OutsideVehicle {
                source_name: source.into(),
                time_s: *t,
                column,
                value,
                unit,
                what,
                min,
                max,
                keys,
            };
            let cc = d.dv * 1e6;
            if outside(cc, pmin, pmax) {
                return Err(err("buoyancy_change_cc", cc, "cc", "pump range", pmin, pmax, "[pump] min_cc, max_cc"));
            }
            if outside(d.xb, bmin, bmax) {
                return Err(err(
                    "battery_position_m",
                    d.xb,
                    "m",
                    "battery travel",
                    bmin,
                    bmax,
                    "[battery] min_m, max_m",
                ));
            }
        }
        Ok(())
    }
}

/// Where the model flies and where its depth restarts.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Sample ranges flown, each from the trim of its first sample.
    pub stretches: Vec<Range<usize>>,
    /// Samples at which the modelled depth restarts at the observed one.
    pub resets: Vec<bool>,
}

impl Plan {
    /// Least duration of a stretch (s).
    pub const fn min_stretch_s() -> f64 {
        120.0
    }

    /// The stretches of `log` deeper than `surface_m`, with the depth restarted at their starts
    /// and at every first sample of a run of `fitted` samples.
    pub fn new(log: &Logged, surface_m: f64, fitted: &[bool]) -> Self {
        let n = log.time_s.len();
        let mut stretches = Vec::new();
        let mut i = 0;
        while i < n {
            if log.pressure_dbar[i] <= surface_m {
                i += 1;
                continue;
            }
            let start = i;
            while i < n && log.pressure_dbar[i] > surface_m {
                i += 1;
            }
            if i - start >= 2 && log.time_s[i - 1] - log.time_s[start] >= Self::min_stretch_s() {
                stretches.push(start..i);
            }
        }
        let mut resets = vec![false; n];
        for r in &stretches {
            resets[r.start] = true;
            for k in r.start + 1..r.end {
                resets[k] = fitted[k] && !fitted[k - 1];
            }
        }
        Self { stretches, resets }
    }
}

/// The flight at the samples of the stretches.
#[derive(Debug, Clone, PartialEq)]
pub struct Flown {
    /// The state (v1, v3, q, theta, z) at each sample, `None` off the stretches.
    pub state: Vec<Option<[f64; NS]>>,
    /// Number of parameters differentiated.
    pub columns: usize,
    /// d(state)/dp at each flown sample (`NS * columns` per sample, state-major as the state;
    /// empty off the stretches).
    pub sens: Vec<Vec<f64>>,
    /// Stretches left out because their first sample has no trim (their start times).
    pub untrimmed: Vec<f64>,
}

impl Flown {
    /// (U, aerodynamic alpha, w positive up) at sample `i`.
    pub fn kinematics(&self, i: usize) -> Option<(f64, f64, f64)> {
        self.state[i].as_ref().map(kinematics)
    }

    /// The derivatives of state `k` (the order v1, v3, q, theta, z) at sample `i`.
    pub fn state_sens(&self, i: usize, k: usize) -> &[f64] {
        let n = self.columns;
        self.sens[i].get(k * n..(k + 1) * n).unwrap_or(&[])
    }

    /// dU/dp at sample `i`: (v1 dv1 + v3 dv3) / U.
    pub fn speed_sens(&self, i: usize) -> Vec<f64> {
        let Some(y) = self.state[i] else { return Vec::new() };
        let u = y[V1].hypot(y[V3]);
        let (a, b) = (self.state_sens(i, V1), self.state_sens(i, V3));
        a.iter().zip(b).map(|(d1, d3)| (y[V1] * d1 + y[V3] * d3) / u).collect()
    }
}

/// One sample interval as the stepper integrates it.
struct Leg<'a, T> {
    c: &'a Coefs<T>,
    ends: (Drive, Drive),
    length: f64,
    start: f64,
}

impl<T: Part> Field for Leg<'_, T> {
    fn length(&self) -> f64 {
        self.length
    }
    fn start(&self) -> f64 {
        self.start
    }
    fn key(&self) -> usize {
        0
    }
    fn tested(&self) -> usize {
        NS
    }
    fn rhs(&self, t: f64, y: &[f64], out: &mut [f64]) {
        let d = Drive::lerp(&self.ends.0, &self.ends.1, t / self.length);
        let n = T::N;
        let ys: [T; NS] = std::array::from_fn(|i| T::seeded(y[i], &y[NS + i * n..NS + (i + 1) * n]));
        let f = self.c.rhs(&d, &ys);
        for i in 0..NS {
            out[i] = f[i].value();
            f[i].parts_into(&mut out[NS + i * n..NS + (i + 1) * n]);
        }
    }
}

/// Flies `v` along `log` by `plan` with the derivatives in `wrt` (`T::N == wrt.len()`).
pub(crate) fn fly<T: Part>(
    v: &SlocumVehicle,
    log: &Logged,
    plan: &Plan,
    wrt: &[RigidParam],
    integration: Integration,
) -> Result<Flown, FlightError> {
    debug_assert_eq!(T::N, wrt.len());
    let n = T::N;
    let c: Coefs<T> = Coefs::of(v, wrt, T::unit);
    let samples = log.time_s.len();
    let mut flown =
        Flown { state: vec![None; samples], columns: n, sens: vec![Vec::new(); samples], untrimmed: Vec::new() };
    let mut y = vec![0.0; NS * (1 + n)];
    let mut stepper = Stepper::new(integration, y.len());
    let record = |flown: &mut Flown, i: usize, y: &[f64]| {
        flown.state[i] = Some(std::array::from_fn(|k| y[k]));
        flown.sens[i] = y[NS..].to_vec();
    };
    for r in &plan.stretches {
        let Ok(t) = trim(v, &log.drive[r.start], wrt) else {
            flown.untrimmed.push(log.time_s[r.start]);
            continue;
        };
        y.fill(0.0);
        y[..NS].copy_from_slice(&state(&t, log.depth_m[r.start]));
        for (j, dx) in t.dx.iter().enumerate() {
            y[NS + j] = dx[0];
            y[NS + n + j] = dx[1];
            y[NS + THETA * n + j] = dx[2];
        }
        stepper.restart();
        record(&mut flown, r.start, &y);
        for i in r.start..r.end - 1 {
            let leg = Leg {
                c: &c,
                ends: (log.drive[i], log.drive[i + 1]),
                length: log.time_s[i + 1] - log.time_s[i],
                start: log.time_s[i],
            };
            stepper.advance(&leg, &mut y)?;
            if plan.resets[i + 1] {
                y[Z] = log.depth_m[i + 1];
                y[NS + Z * n..NS + (Z + 1) * n].fill(0.0);
                stepper.restart();
            }
            record(&mut flown, i + 1, &y);
        }
    }
    Ok(flown)
}

/// [`fly`] with the number of derivative parts chosen at run time (at most [`MAX_ESTIMATED`]).
pub(crate) fn fly_dyn(
    v: &SlocumVehicle,
    log: &Logged,
    plan: &Plan,
    wrt: &[RigidParam],
    integration: Integration,
) -> Result<Flown, FlightError> {
    macro_rules! by_count {
        ($($k:literal)*) => {
            match wrt.len() {
                0 => fly::<f64>(v, log, plan, wrt, integration),
                $($k => fly::<DualSVec64<$k>>(v, log, plan, wrt, integration),)*
                k => Err(FlightError::InvalidValue {
                    name: "number of estimated parameters",
                    value: k as f64,
                    range: "at most 13",
                }),
            }
        };
    }
    by_count!(1 2 3 4 5 6 7 8 9 10 11 12 13)
}

/// The most parameters estimated at once (every parameter of the model).
pub const MAX_ESTIMATED: usize = 13;

/// The flight of `v` along `log` by `plan` without derivatives, integrated adaptively.
pub fn fly_plain(v: &SlocumVehicle, log: &Logged, plan: &Plan) -> Result<Flown, FlightError> {
    fly::<f64>(v, log, plan, &[], Integration::default())
}
