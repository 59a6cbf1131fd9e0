//! One stage's decision and the legal decisions of the grid.
use crate::Grid;
use ballast_actuator::generators::{Direction, Pulse, pulses};
use ballast_actuator::{ActuatorError, Schedule};

/// The decision of one stage: rate, amplitude, stage time and a direction per engine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision {
    /// Maximum pumping rate [kg/s].
    pub rate: f64,
    /// Command amplitude relative to the trim fills (kg).
    pub amplitude: f64,
    /// Stage time (s).
    pub duration: f64,
    /// Fore engine: absorb (trim + amplitude) or drain (trim - amplitude).
    pub fore: Direction,
    /// Aft engine.
    pub aft: Direction,
}

impl Decision {
    /// The commands `(fore, aft)` of this decision relative to the trim fills (kg).
    pub fn commands(&self, trim: (f64, f64)) -> (f64, f64) {
        (trim.0 + self.fore.sign() * self.amplitude, trim.1 + self.aft.sign() * self.amplitude)
    }

    /// As a generator pulse.
    pub fn pulse(&self) -> Pulse {
        Pulse { duration: self.duration, rate: self.rate, amplitude: self.amplitude, fore: self.fore, aft: self.aft }
    }

    /// Whether both commands stay inside `0..=capacity`.
    pub fn is_legal(&self, trim: (f64, f64), capacity: f64) -> bool {
        let (f, a) = self.commands(trim);
        (0.0..=capacity).contains(&f) && (0.0..=capacity).contains(&a)
    }
}

/// Every decision of the grid whose commands stay inside `0..=capacity`, in a fixed order
/// (rate, amplitude, stage time, fore direction, aft direction).
pub fn legal_decisions(grid: &Grid, trim: (f64, f64), capacity: f64) -> Vec<Decision> {
    let mut out = Vec::new();
    for &r in &grid.rates_g_per_s {
        for &amplitude in &grid.amplitudes_kg {
            for &duration in &grid.durations_s {
                for fore in [Direction::Absorb, Direction::Drain] {
                    for aft in [Direction::Absorb, Direction::Drain] {
                        let d = Decision { rate: r * 1e-3, amplitude, duration, fore, aft };
                        if d.is_legal(trim, capacity) {
                            out.push(d);
                        }
                    }
                }
            }
        }
    }
    out
}

/// The schedule of a sequence of decisions and its duration (s).
pub fn schedule_of(decisions: &[Decision], trim: (f64, f64), capacity: f64) -> Result<(Schedule, f64), ActuatorError> {
    let p: Vec<Pulse> = decisions.iter().map(Decision::pulse).collect();
    pulses(&p, trim, capacity)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn report_grid_has_240_decisions_before_capacity() {
        let all = legal_decisions(&Grid::default(), (0.5, 0.5), 1.0);
        assert_eq!(all.len(), 240);
        // At the report's trim (0.760, 0.311) the fore engine cannot absorb more than 0.24 kg
        // nor the aft engine drain more than 0.311 kg.
        let legal = legal_decisions(&Grid::default(), (0.760, 0.311), 1.0);
        assert!(legal.len() < 240);
        assert!(legal.iter().all(|d| d.is_legal((0.760, 0.311), 1.0)));
        assert!(!legal.iter().any(|d| d.fore == Direction::Absorb && d.amplitude > 0.24));
    }
}
