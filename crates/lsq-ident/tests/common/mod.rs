//! The experiment the identification tests share: the report's glider from the steady glide
//! at xi = -30 deg, V = 0.4 m/s under the four-stage schedule of `examples/pulses.csv`, 250 s,
//! samples every second (docs/model.md, "The report's numbers").
#![allow(dead_code)]
use ballast_actuator::{Schedule, TwinEngines};
use glider_model::steady::{steady_glide, twin_fills};
use glider_model::{GlideSpec, QuadraticHydro, Vehicle};
use lsq_ident::{IdentProblem, Measurements};

pub const PULSES: &str = include_str!("../../../../examples/pulses.csv");

/// The problem with the true coefficients as the starting values.
pub fn problem() -> IdentProblem {
    let (v, h) = (Vehicle::report(), QuadraticHydro::report());
    let engines = TwinEngines::new(0.5, -0.5, 1.0).unwrap();
    let s = steady_glide(&v, &h, (-30f64).to_radians(), GlideSpec::Speed(0.4)).unwrap();
    let f0 = twin_fills(&v, &engines, &s).unwrap();
    let sched = Schedule::from_csv_str(PULSES, 1.0, "pulses.csv").unwrap();
    IdentProblem::new(v, h, engines, sched, s.twin_state(), f0, 250.0).unwrap()
}

/// Sample times `dt, 2 dt, ..., 250`.
pub fn times(dt: f64) -> Vec<f64> {
    let n = (250.0 / dt).round() as usize;
    (1..=n).map(|k| k as f64 * dt).collect()
}

/// Noiseless outputs of the true model at `times`, simulated at rtol 1e-13 (much tighter than
/// the identification's 1e-10, so that recovery is not checked against itself), and theta.
pub fn clean(p: &IdentProblem, times: &[f64]) -> (Measurements, Vec<f64>) {
    let (y, theta) = p.simulate(&QuadraticHydro::report(), times, 1e-13, 1e-15).unwrap();
    (Measurements::new(times.to_vec(), y).unwrap(), theta)
}

/// The six true coefficients.
pub fn truth() -> [f64; 6] {
    QuadraticHydro::report().six()
}

/// A start `fraction` off every coefficient (K_L and K_D up, K_D0 and K_M down) and K_L0,
/// K_M0 (zero) moved by `offset` and `-offset`.
pub fn off_by(fraction: f64, offset: f64) -> QuadraticHydro {
    let (k, up, down) = (truth(), 1.0 + fraction, 1.0 - fraction);
    QuadraticHydro::from_six([offset, k[1] * up, k[2] * down, k[3] * up, -offset, k[5] * down])
}

/// The usual distant start: 20 % off every coefficient (and K_L0, K_M0 moved by 0.5).
pub fn twenty_percent_off() -> QuadraticHydro {
    off_by(0.2, 0.5)
}

/// Error scaled like the A-optimal criterion: |x - K| / max(|K|, 1).
pub fn scaled_error(x: f64, k: f64) -> f64 {
    (x - k).abs() / k.abs().max(1.0)
}
