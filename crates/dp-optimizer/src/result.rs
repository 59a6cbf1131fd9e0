//! What a design returns: its stages, its schedule and their evaluation.
use crate::decision::{Decision, StageChoice};
use ballast_actuator::Schedule;
use sensitivity::FisherInfo;

/// One stage of a result with the cost of the partial design ending there.
#[derive(Debug, Clone, PartialEq)]
pub struct StageRecord {
    /// The stage: commands, rate, stage time.
    pub stage: StageChoice,
    /// Its report-grid form (amplitude and directions) when the search space is the report's
    /// grid; `None` in the physical space.
    pub decision: Option<Decision>,
    /// Criterion of the information up to the end of this stage (with the weak prior).
    pub partial_cost: f64,
}

impl StageRecord {
    /// A physical stage outside the search (given or refined): no partial cost (NaN).
    pub fn physical(stage: StageChoice) -> Self {
        Self { stage, decision: None, partial_cost: f64::NAN }
    }
}

/// A designed (or baseline) input and its evaluation at the final tolerance.
#[derive(Debug, Clone)]
pub struct DesignResult {
    /// The stages (empty for the conventional input, which is not a pulse design).
    pub stages: Vec<StageRecord>,
    /// The schedule.
    pub schedule: Schedule,
    /// Total duration (s).
    pub duration: f64,
    /// The criterion of its information.
    pub cost: f64,
    /// Its information.
    pub fim: FisherInfo,
    /// Largest |alpha| over the run (deg) (samples and monitoring grid).
    pub max_abs_alpha_deg: f64,
    /// Depth range over the run (m).
    pub depth_range: (f64, f64),
    /// Whether every constraint holds.
    pub constraints_ok: bool,
    /// Cost of the design the search found, before refinement.
    pub search_cost: f64,
    /// Partial designs evaluated.
    pub evaluations: usize,
    /// Wall time of the search and of the refinement (s).
    pub timings: (f64, f64),
}

/// A schedule evaluated at the final tolerance.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// Its information.
    pub fim: FisherInfo,
    /// The criterion of the information.
    pub cost: f64,
    /// Largest |alpha| over the run (deg).
    pub max_abs_alpha_deg: f64,
    /// Depth range (m).
    pub depth_range: (f64, f64),
    /// Whether every constraint holds.
    pub constraints_ok: bool,
}

impl DesignResult {
    /// A result from its evaluation (the search cost is the evaluated cost).
    pub fn new(stages: Vec<StageRecord>, schedule: Schedule, duration: f64, e: Evaluation, evaluations: usize) -> Self {
        Self {
            stages,
            schedule,
            duration,
            cost: e.cost,
            fim: e.fim,
            max_abs_alpha_deg: e.max_abs_alpha_deg,
            depth_range: e.depth_range,
            constraints_ok: e.constraints_ok,
            search_cost: e.cost,
            evaluations,
            timings: (0.0, 0.0),
        }
    }
}
