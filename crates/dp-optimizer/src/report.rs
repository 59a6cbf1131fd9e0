//! A design and its baseline as a report, in the form the `glider design --json` output and
//! the Python bindings share (the CLI adds the stages of the search and its timings).
use crate::{DesignConfig, DesignResult, Observation};
use ballast_actuator::Schedule;
use sensitivity::OutputsReport;
use serde::Serialize;

/// One stage of a schedule, with the CSV's column names.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StageRow {
    /// Start of the stage `[s]`.
    pub t_start_s: f64,
    /// Fore engine command (kg).
    pub fore_cmd_kg: f64,
    /// Aft engine command (kg).
    pub aft_cmd_kg: f64,
    /// Maximum pumping rate (kg/s).
    pub max_rate_kg_per_s: f64,
}

/// The rows of a schedule.
pub fn schedule_rows(s: &Schedule) -> Vec<StageRow> {
    s.stages()
        .iter()
        .map(|st| StageRow {
            t_start_s: st.t_start,
            fore_cmd_kg: st.fore_cmd,
            aft_cmd_kg: st.aft_cmd,
            max_rate_kg_per_s: st.max_rate,
        })
        .collect()
}

/// One input (the optimal or the conventional) and its evaluation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResultReport {
    /// The criterion of its information.
    pub cost: f64,
    /// Total duration `[s]`.
    pub duration: f64,
    /// The schedule.
    pub schedule: Vec<StageRow>,
    /// Largest |alpha| over the run (deg).
    pub max_abs_alpha_deg: f64,
    /// Depth range over the run (m).
    pub depth_range: [f64; 2],
    /// Whether every constraint holds.
    pub constraints_ok: bool,
    /// Cramer-Rao standard deviations, when the information is regular.
    pub crb_sd: Option<Vec<f64>>,
}

impl ResultReport {
    /// The report of `r`.
    pub fn new(r: &DesignResult) -> Self {
        Self {
            cost: r.cost,
            duration: r.duration,
            schedule: schedule_rows(&r.schedule),
            max_abs_alpha_deg: r.max_abs_alpha_deg,
            depth_range: [r.depth_range.0, r.depth_range.1],
            constraints_ok: r.constraints_ok,
            crb_sd: r.fim.crb_sd().ok(),
        }
    }
}

/// The optimal design and the conventional baseline.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignReport {
    /// The design criterion.
    pub criterion: String,
    /// The estimated parameters (and initial-state unknowns), in the order of `crb_sd`.
    pub parameters: Vec<String>,
    /// The sampled outputs and their noise standard deviations.
    pub outputs: OutputsReport,
    /// How the initial state enters: `known`, `trim` or `estimate`.
    pub initial_state: String,
    /// The optimal input.
    pub optimal: ResultReport,
    /// The conventional input over the same duration.
    pub conventional: ResultReport,
    /// Whether the optimal input meets every constraint.
    pub constraints_ok: bool,
    /// Largest |alpha| of the optimal input (deg).
    pub max_abs_alpha_deg: f64,
    /// Optimal over conventional cost.
    pub cost_ratio: f64,
    /// Cost of the design the search found, before refinement.
    pub search_cost: f64,
    /// Partial designs evaluated.
    pub evaluations: usize,
}

impl DesignReport {
    /// The report of the optimal `opt` and conventional `conv` inputs designed with `cfg` for
    /// the observation `obs`.
    pub fn new(cfg: &DesignConfig, obs: &Observation, opt: &DesignResult, conv: &DesignResult) -> Self {
        let outputs = match &obs.sensors {
            Some(s) => OutputsReport::new(s),
            None => OutputsReport {
                names: ["omega2", "v1", "v3"].map(String::from).to_vec(),
                noise: cfg.experiment.noise.to_vec(),
            },
        };
        Self {
            criterion: cfg.search.criterion.to_string(),
            parameters: opt.fim.names.clone(),
            outputs,
            initial_state: obs.initial.name().to_string(),
            optimal: ResultReport::new(opt),
            conventional: ResultReport::new(conv),
            constraints_ok: opt.constraints_ok,
            max_abs_alpha_deg: opt.max_abs_alpha_deg,
            cost_ratio: opt.cost / conv.cost,
            search_cost: opt.search_cost,
            evaluations: opt.evaluations,
        }
    }
}
