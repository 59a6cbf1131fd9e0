//! The conventional input of the report, "a regular signal which makes the glider ascend and
//! dive repeatedly": a yo-yo whose commands alternate between the fills that trim a steady
//! climb and those that trim the steady dive, starting with the climb, in equal half periods
//! over the design's duration, pumping at one rate. This is what a glider does in routine
//! flight, and the baseline the optimal design must beat.
use ballast_actuator::{ActuatorError, Schedule, Stage};

/// The conventional schedule: `half_periods` stages of `duration / half_periods` seconds,
/// commanding `climb` first, then `dive`, alternately, at `rate` [kg/s].
pub fn conventional(
    dive: (f64, f64),
    climb: (f64, f64),
    duration: f64,
    half_periods: usize,
    rate: f64,
    capacity: f64,
) -> Result<Schedule, ActuatorError> {
    if !(duration.is_finite() && duration > 0.0) || half_periods == 0 {
        return Err(ActuatorError::Generator {
            field: "duration",
            value: duration,
            reason: "the conventional input needs a positive duration and at least one half period".into(),
        });
    }
    let half = duration / half_periods as f64;
    let stages = (0..half_periods)
        .map(|k| {
            let (f, a) = if k % 2 == 0 { climb } else { dive };
            Stage { t_start: k as f64 * half, fore_cmd: f, aft_cmd: a, max_rate: rate }
        })
        .collect();
    Schedule::new(stages, capacity, "<conventional input>")
}
