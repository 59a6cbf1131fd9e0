//! The report of an identification as `glider identify --json` prints it and the Python
//! `identify` returns it: the estimates and their standard errors, the residuals, the noise,
//! and the initial state of every experiment at the estimate.
use crate::Identification;
use nalgebra::SVector;
use serde::Serialize;

/// The initial state of one experiment, at the estimate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InitialReport {
    /// Where it came from, in words.
    pub source: String,
    /// Pitch (rad).
    pub theta: f64,
    /// Pitch rate (rad/s).
    pub omega2: f64,
    /// Body-axis velocities (m/s).
    pub v1: f64,
    /// See `v1`.
    pub v3: f64,
    /// Depth (m).
    pub depth: f64,
    /// Fore fill (kg).
    pub fore_fill: f64,
    /// Aft fill (kg).
    pub aft_fill: f64,
}

impl InitialReport {
    /// The state `x, z, theta, Omega2, v1, v3` and the fills, from `source`.
    pub fn new(source: &str, y0: &SVector<f64, 6>, fills: (f64, f64)) -> Self {
        Self {
            source: source.to_string(),
            theta: y0[2],
            omega2: y0[3],
            v1: y0[4],
            v3: y0[5],
            depth: y0[1],
            fore_fill: fills.0,
            aft_fill: fills.1,
        }
    }
}

/// The fitted outputs and their noise.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FittedOutputs {
    /// The outputs, in the data's order.
    pub names: Vec<&'static str>,
    /// The fixed noise standard deviations, or `None` when they were estimated.
    pub noise: Option<Vec<f64>>,
    /// The noise standard deviations at the estimate (output error).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise_sd: Option<Vec<f64>>,
}

/// An identification and its experiments.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IdentifyReport {
    /// The estimates, their standard errors, the residuals and the fit's statistics.
    #[serde(flatten)]
    pub identification: Identification,
    /// The fitted outputs and their noise.
    pub outputs: FittedOutputs,
    /// Duration of the (first) experiment (s).
    pub duration: f64,
    /// `known`, `trim` or `estimate`.
    pub initial_state: &'static str,
    /// The initial state of the first experiment.
    pub initial: InitialReport,
    /// The initial state of every experiment.
    pub experiments: Vec<InitialReport>,
}

impl IdentifyReport {
    /// The report of `identification` with its outputs, duration and initial states (at
    /// least one).
    pub fn new(
        identification: Identification,
        outputs: FittedOutputs,
        duration: f64,
        initial_state: &'static str,
        experiments: Vec<InitialReport>,
    ) -> Self {
        Self { identification, outputs, duration, initial_state, initial: experiments[0].clone(), experiments }
    }

    /// The first value of the report that is not finite, named: a result is finite or it is
    /// not reported.
    pub fn first_not_finite(&self) -> Option<(String, f64)> {
        let id = &self.identification;
        let named = |what: &'static str, v: &[f64]| -> Vec<(String, f64)> {
            id.names.iter().zip(v).map(|(n, x)| (format!("{what} of {n}"), *x)).collect()
        };
        named("the estimate", &id.estimate)
            .into_iter()
            .chain(named("the standard error", &id.std_error))
            .chain(named("the corrected standard error", &id.std_error_corrected))
            .chain(id.residual_names.iter().zip(&id.residual_rms).map(|(n, r)| (format!("the {n} residual rms"), *r)))
            .chain([("the cost".to_string(), id.cost)])
            .find(|(_, v)| !v.is_finite())
    }
}
