//! The example experiment of the docs, tests and benchmarks: the report's glider trimmed in the
//! -30 deg, 0.4 m/s glide, then four stages of fore/aft pulses over 250 s
//! (`examples/pulses.csv` holds the same commands rounded to 0.01 kg).
use crate::steady::{steady_glide, twin_fills};
use crate::{GlideSpec, QuadraticHydro, TwinEngineGlider, Vehicle};
use ballast_actuator::{FillTrajectory, Schedule, Stage, TwinEngines};
use nalgebra::SVector;

/// A glider, its initial steady state and a ballast schedule.
#[derive(Debug, Clone)]
pub struct Example {
    /// The report's glider (engines at +-0.5 m, 1 kg each).
    pub glider: TwinEngineGlider<f64, QuadraticHydro>,
    /// The initial state, the steady glide.
    pub y0: SVector<f64, 6>,
    /// The fills that hold it (kg).
    pub fills0: (f64, f64),
    /// The schedule.
    pub schedule: Schedule,
    /// The fills it produces from `fills0` up to `duration`.
    pub fills: FillTrajectory,
    /// Length of the run (s).
    pub duration: f64,
}

/// The four-stage, 250-s example: commands relative to the trim fills `(f, a)` of
/// `(f - 0.3, a + 0.3)` at 4 g/s from 0 s, `(f + 0.2, a - 0.2)` at 6 g/s from 60 s,
/// `(f - 0.1, a + 0.1)` at 3 g/s from 110 s and `(f + 0.1, a + 0.1)` at 5 g/s from 170 s.
pub fn four_stage() -> Example {
    let (v, h) = (Vehicle::report(), QuadraticHydro::report());
    let engines = TwinEngines::new(0.5, -0.5, 1.0).expect("valid engines");
    let s = steady_glide(&v, &h, (-30f64).to_radians(), GlideSpec::Speed(0.4)).expect("a feasible glide");
    let f0 = twin_fills(&v, &engines, &s).expect("fills inside the engines");
    let pulses =
        [(0.0, -0.3, 0.3, 0.004), (60.0, 0.2, -0.2, 0.006), (110.0, -0.1, 0.1, 0.003), (170.0, 0.1, 0.1, 0.005)];
    let stages = pulses
        .iter()
        .map(|&(t_start, df, da, max_rate)| Stage { t_start, fore_cmd: f0.0 + df, aft_cmd: f0.1 + da, max_rate })
        .collect();
    let schedule = Schedule::new(stages, engines.capacity, "the four-stage example").expect("a valid schedule");
    let duration = 250.0;
    let fills = FillTrajectory::new(&schedule, f0, duration).expect("fills inside the engines");
    Example {
        glider: TwinEngineGlider { vehicle: v, engines, hydro: h },
        y0: s.twin_state(),
        fills0: f0,
        schedule,
        fills,
        duration,
    }
}
