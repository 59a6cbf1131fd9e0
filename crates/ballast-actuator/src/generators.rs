//! Schedule generators: stage-wise absorb/drain pulses and square waves.
//!
//! Commands are relative to a reference fill pair (normally the fills that hold the initial
//! steady glide): an engine that *absorbs* is commanded to `reference + amplitude`, one that
//! *drains* to `reference - amplitude`. A command that would leave `0..=capacity` is an error.
use crate::{ActuatorError, Schedule, Stage};

/// What an engine does during a stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Take water in: command `reference + amplitude`.
    Absorb,
    /// Pump water out: command `reference - amplitude`.
    Drain,
}

impl Direction {
    /// +1 for absorb, -1 for drain.
    pub fn sign(self) -> f64 {
        match self {
            Direction::Absorb => 1.0,
            Direction::Drain => -1.0,
        }
    }
}

/// `absorb` or `drain`, as the CLI and the JSON outputs print it.
impl std::fmt::Display for Direction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Direction::Absorb => "absorb",
            Direction::Drain => "drain",
        })
    }
}

/// One stage of a pulse design: duration, rate, amplitude and a direction per engine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pulse {
    /// Stage duration (s).
    pub duration: f64,
    /// Maximum pumping rate [kg/s].
    pub rate: f64,
    /// Command amplitude relative to the reference fill (kg).
    pub amplitude: f64,
    /// Fore engine direction.
    pub fore: Direction,
    /// Aft engine direction.
    pub aft: Direction,
}

fn positive(field: &'static str, value: f64) -> Result<(), ActuatorError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ActuatorError::Generator { field, value, reason: "must be positive and finite".into() })
    }
}

/// The schedule of a sequence of pulses relative to `reference = (fore, aft)`; returns it with
/// its total duration (s).
pub fn pulses(pulses: &[Pulse], reference: (f64, f64), capacity: f64) -> Result<(Schedule, f64), ActuatorError> {
    let mut t = 0.0;
    let mut stages = Vec::with_capacity(pulses.len());
    for (k, p) in pulses.iter().enumerate() {
        positive("duration", p.duration)?;
        positive("rate", p.rate)?;
        if !(p.amplitude.is_finite() && p.amplitude >= 0.0) {
            return Err(ActuatorError::Generator {
                field: "amplitude",
                value: p.amplitude,
                reason: "must be a non-negative mass in kg".into(),
            });
        }
        let cmd = |engine, from: f64, dir: Direction| {
            let c = from + dir.sign() * p.amplitude;
            if (0.0..=capacity).contains(&c) {
                Ok(c)
            } else {
                Err(ActuatorError::CommandOutOfRange {
                    stage: k,
                    engine,
                    command: c,
                    capacity,
                    from,
                    direction: if dir == Direction::Absorb { "+" } else { "-" },
                    amplitude: p.amplitude,
                })
            }
        };
        stages.push(Stage {
            t_start: t,
            fore_cmd: cmd("fore", reference.0, p.fore)?,
            aft_cmd: cmd("aft", reference.1, p.aft)?,
            max_rate: p.rate,
        });
        t += p.duration;
    }
    Ok((Schedule::new(stages, capacity, "<generated pulses>")?, t))
}

/// A square wave: `cycles` periods of `period` seconds; in the first half of each period both
/// engines absorb `amplitude` (the glider grows heavy and dives), in the second half both drain
/// (it grows light and climbs). `pitch_bias` shifts water between the engines in the same
/// sense as the buoyancy change (fore heavier when diving), so the pitch follows the glide.
pub fn square_wave(
    period: f64,
    cycles: usize,
    amplitude: f64,
    pitch_bias: f64,
    rate: f64,
    reference: (f64, f64),
    capacity: f64,
) -> Result<(Schedule, f64), ActuatorError> {
    positive("period", period)?;
    if cycles == 0 {
        return Err(ActuatorError::Generator { field: "cycles", value: 0.0, reason: "must be at least 1".into() });
    }
    let half = 0.5 * period;
    let mut list = Vec::with_capacity(2 * cycles);
    for _ in 0..cycles {
        for dir in [Direction::Absorb, Direction::Drain] {
            list.push((half, dir));
        }
    }
    let mut t = 0.0;
    let mut stages = Vec::new();
    for (k, (d, dir)) in list.into_iter().enumerate() {
        let s = dir.sign();
        let fore = reference.0 + s * (amplitude + pitch_bias);
        let aft = reference.1 + s * (amplitude - pitch_bias);
        for (engine, c, from) in [("fore", fore, reference.0), ("aft", aft, reference.1)] {
            if !(0.0..=capacity).contains(&c) {
                return Err(ActuatorError::CommandOutOfRange {
                    stage: k,
                    engine,
                    command: c,
                    capacity,
                    from,
                    direction: if s > 0.0 { "+" } else { "-" },
                    amplitude,
                });
            }
        }
        positive("rate", rate)?;
        stages.push(Stage { t_start: t, fore_cmd: fore, aft_cmd: aft, max_rate: rate });
        t += d;
    }
    Ok((Schedule::new(stages, capacity, "<generated square wave>")?, t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pulses_are_relative_to_the_reference() {
        let p = Pulse { duration: 40.0, rate: 0.004, amplitude: 0.2, fore: Direction::Absorb, aft: Direction::Drain };
        let (s, t) = pulses(&[p, Pulse { fore: Direction::Drain, ..p }], (0.6, 0.4), 1.0).unwrap();
        assert_eq!(t, 80.0);
        assert!((s.stages()[0].fore_cmd - 0.8).abs() < 1e-15);
        assert!((s.stages()[0].aft_cmd - 0.2).abs() < 1e-15);
        assert!((s.stages()[1].fore_cmd - 0.4).abs() < 1e-15);
        assert_eq!(s.stages()[1].t_start, 40.0);
    }

    #[test]
    fn out_of_range_command_is_an_error() {
        let p = Pulse { duration: 40.0, rate: 0.004, amplitude: 0.5, fore: Direction::Absorb, aft: Direction::Drain };
        let e = pulses(&[p], (0.76, 0.31), 1.0).unwrap_err().to_string();
        assert!(e.contains("fore") && e.contains("stage 0"), "{e}");
    }

    #[test]
    fn square_wave_alternates() {
        let (s, t) = square_wave(100.0, 2, 0.2, 0.05, 0.005, (0.5, 0.5), 1.0).unwrap();
        assert_eq!(t, 200.0);
        assert_eq!(s.stages().len(), 4);
        // By hand: absorb puts fore at 0.5 + (0.2 + 0.05), aft at 0.5 + (0.2 - 0.05); drain
        // the mirror image; a stage every half period, all at the given rate.
        let expected = [(0.0, 0.75, 0.65), (50.0, 0.25, 0.35), (100.0, 0.75, 0.65), (150.0, 0.25, 0.35)];
        for (st, (t, fore, aft)) in s.stages().iter().zip(expected) {
            assert_eq!(st.t_start, t);
            assert!((st.fore_cmd - fore).abs() < 1e-15, "{st:?}");
            assert!((st.aft_cmd - aft).abs() < 1e-15, "{st:?}");
            assert_eq!(st.max_rate, 0.005);
        }
    }
}
