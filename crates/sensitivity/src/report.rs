//! The Fisher information of one experiment as a report: the matrix, its Cramer-Rao bounds and
//! the A/D/E criteria (docs/model.md, "Sensitivities and information"), in the form the
//! `glider fisher --json` output and the Python bindings share.
use crate::{AOptimal, DOptimal, DesignCriterion, EOptimal, Experiment, SensitivityError, Sensors};
use ballast_actuator::Schedule;
use glider_model::integrate::Integrator;
use nalgebra::SVector;
use serde::Serialize;

/// The three design criteria of one information matrix.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Criteria {
    /// A-optimal cost `sum_i (F^-1)_ii / max(|p_i|, 1)^2`.
    pub a_optimal: f64,
    /// D-optimal cost.
    pub d_optimal: f64,
    /// E-optimal cost.
    pub e_optimal: f64,
}

/// The observed outputs and their noise standard deviations.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputsReport {
    /// Output names (`omega2`, `v1`, `v3`, `pitch`, `depth`, `speed`, ...).
    pub names: Vec<String>,
    /// Noise standard deviation of each output (units of each output).
    pub noise: Vec<f64>,
}

impl OutputsReport {
    /// The outputs and noise of a sensor set.
    pub fn new(sensors: &Sensors) -> Self {
        Self {
            names: sensors.outputs().names().iter().map(|n| n.to_string()).collect(),
            noise: sensors.sigma().to_vec(),
        }
    }
}

/// The Fisher information of a schedule, with what it was computed from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FisherReport {
    /// Parameter names, in the order of the matrix.
    pub parameters: Vec<String>,
    /// Nominal parameter values (units of each parameter).
    pub nominal: Vec<f64>,
    /// The information matrix, by rows.
    pub fim: Vec<Vec<f64>>,
    /// Cramer-Rao standard deviations (units of each parameter).
    pub crb_sd: Vec<f64>,
    /// The A/D/E criteria.
    pub criteria: Criteria,
    /// Number of sample times.
    pub samples: usize,
    /// Interval between samples `[s]`.
    pub sample_interval: f64,
    /// Noise standard deviation of each output, in the order of `outputs.names` (units of
    /// each output).
    pub noise: Vec<f64>,
    /// The outputs the information is computed from.
    pub outputs: OutputsReport,
    /// How the initial state enters: `known`, `trim` or `estimate`.
    pub initial_state: String,
    /// Duration of the experiment `[s]`.
    pub duration: f64,
}

impl FisherReport {
    /// Integrates the outputs and sensitivities of `exp` under `schedule` from the state `y0`
    /// and fills `fills0` (kg) over `duration` (s), and evaluates the bounds and criteria.
    pub fn compute<I: Integrator>(
        exp: &Experiment<I>,
        schedule: &Schedule,
        y0: &SVector<f64, 6>,
        fills0: (f64, f64),
        duration: f64,
    ) -> Result<Self, SensitivityError> {
        let fim = exp.information(schedule, y0, fills0, duration)?;
        let crb_sd = fim.crb_sd()?;
        let criteria = Criteria {
            a_optimal: AOptimal.cost(&fim)?,
            d_optimal: DOptimal.cost(&fim)?,
            e_optimal: EOptimal.cost(&fim)?,
        };
        let n = fim.names.len();
        Ok(Self {
            parameters: exp.names(),
            fim: (0..n).map(|i| fim.matrix.row(i).iter().copied().collect()).collect(),
            nominal: fim.nominal,
            crb_sd,
            criteria,
            samples: fim.samples,
            sample_interval: exp.sample_interval(),
            noise: exp.sensors().sigma().to_vec(),
            outputs: OutputsReport::new(exp.sensors()),
            initial_state: exp.initial_state().name().to_string(),
            duration,
        })
    }
}
