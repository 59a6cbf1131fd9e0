//! One stage's decision: the report grid's form ([`Decision`]: one amplitude, a direction per
//! engine) and the physical problem's ([`StageChoice`]: a command per engine), and the
//! decisions of each search space.
use crate::{DesignConfig, Grid};
use ballast_actuator::generators::{Direction, Pulse, pulses};
use ballast_actuator::{ActuatorError, Schedule, Stage};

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

/// One stage of any design: absolute commands per engine, rate and stage time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageChoice {
    /// Maximum pumping rate (kg/s).
    pub rate: f64,
    /// Stage time (s).
    pub duration: f64,
    /// Fore engine command (kg).
    pub fore_cmd: f64,
    /// Aft engine command (kg).
    pub aft_cmd: f64,
}

impl StageChoice {
    /// The stage of a report-grid decision (its commands relative to `trim`).
    pub fn of(d: &Decision, trim: (f64, f64)) -> Self {
        let (fore_cmd, aft_cmd) = d.commands(trim);
        Self { rate: d.rate, duration: d.duration, fore_cmd, aft_cmd }
    }
}

/// The box of one engine's command in the physical problem: `trim +- a_max` within
/// `0..=capacity` (kg).
pub fn command_box(trim: f64, a_max: f64, capacity: f64) -> (f64, f64) {
    ((trim - a_max).max(0.0), (trim + a_max).min(capacity))
}

/// `n` points evenly over `lo..=hi` (the midpoint when `n` = 1).
pub fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if n <= 1 {
        return vec![0.5 * (lo + hi)];
    }
    (0..n).map(|k| if k + 1 == n { hi } else { lo + (hi - lo) * k as f64 / (n - 1) as f64 }).collect()
}

/// The decisions of one stage of the physical search, in a fixed order (rate, stage time, fore,
/// aft): each engine's command at `search.grid_commands` offsets evenly over `-a_max..=a_max`
/// from its trim fill, a command beyond `0..capacity` saturating at the bound (equal commands
/// after saturation are kept once), rates and stage times evenly over their bounds.
pub fn physical_decisions(cfg: &DesignConfig, trim: (f64, f64), capacity: f64) -> Vec<StageChoice> {
    let (b, s) = (&cfg.bounds, &cfg.search);
    let commands = |t: f64| {
        let mut c: Vec<f64> = linspace(-b.command_range_kg, b.command_range_kg, s.grid_commands)
            .into_iter()
            .map(|o| (t + o).clamp(0.0, capacity))
            .collect();
        c.dedup_by(|x, y| (*x - *y).abs() < 1e-12);
        c
    };
    let (fore, aft) = (commands(trim.0), commands(trim.1));
    let mut out = Vec::new();
    for r in linspace(b.min_rate_g_per_s, b.max_rate_g_per_s, s.grid_rates) {
        for duration in linspace(b.min_stage_s, b.max_stage_s, s.grid_stage_times) {
            for &fore_cmd in &fore {
                for &aft_cmd in &aft {
                    out.push(StageChoice { rate: r * 1e-3, duration, fore_cmd, aft_cmd });
                }
            }
        }
    }
    out
}

/// The schedule of a sequence of stages and its duration (s).
pub fn schedule_of_stages(stages: &[StageChoice], capacity: f64) -> Result<(Schedule, f64), ActuatorError> {
    let mut t = 0.0;
    let mut out = Vec::with_capacity(stages.len());
    for s in stages {
        out.push(Stage { t_start: t, fore_cmd: s.fore_cmd, aft_cmd: s.aft_cmd, max_rate: s.rate });
        t += s.duration;
    }
    Ok((Schedule::new(out, capacity, "<designed stages>")?, t))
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

    /// The physical grid saturates commands at 0 and capacity (kept once) and spans the bounds.
    #[test]
    fn physical_grid_saturates_at_the_bounds() {
        let cfg = DesignConfig::default();
        let trim = (0.760, 0.311);
        let all = physical_decisions(&cfg, trim, 1.0);
        let fore: Vec<f64> = {
            let mut f: Vec<f64> = all.iter().map(|d| d.fore_cmd).collect();
            f.sort_by(f64::total_cmp);
            f.dedup();
            f
        };
        let aft: Vec<f64> = {
            let mut f: Vec<f64> = all.iter().map(|d| d.aft_cmd).collect();
            f.sort_by(f64::total_cmp);
            f.dedup();
            f
        };
        // Offsets -0.5, -0.25, 0, 0.25, 0.5: fore 0.26, 0.51, 0.76, 1.01 -> 1, 1.26 -> 1 (once).
        let close = |a: &[f64], b: &[f64]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
        assert!(close(&fore, &[0.26, 0.51, 0.76, 1.0]), "{fore:?}");
        // Aft: -0.189 -> 0, 0.061, 0.311, 0.561, 0.811.
        assert!(close(&aft, &[0.0, 0.061, 0.311, 0.561, 0.811]), "{aft:?}");
        assert_eq!(all.len(), 2 * 3 * 4 * 5);
        assert!(all.iter().all(|d| (0.0..=1.0).contains(&d.fore_cmd) && (0.0..=1.0).contains(&d.aft_cmd)));
        let rates: Vec<f64> = all.iter().map(|d| d.rate).collect();
        assert!(rates.contains(&0.003) && rates.contains(&0.006));
        assert!(close(&[command_box(0.760, 0.5, 1.0).0, command_box(0.760, 0.5, 1.0).1], &[0.26, 1.0]));
        assert!(close(&[command_box(0.311, 0.5, 1.0).0, command_box(0.311, 0.5, 1.0).1], &[0.0, 0.811]));
    }
}
