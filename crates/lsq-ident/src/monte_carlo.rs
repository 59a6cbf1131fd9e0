//! The Monte Carlo harness: `N` identifications from the same clean outputs with independent,
//! seeded noise, run in parallel, and the statistics of the estimates per coefficient.
//!
//! Experiment `i` uses the seed `base_seed + i` (see [`crate::add_noise`]), so the results do
//! not depend on the number of threads or the order in which rayon runs them. For each
//! coefficient with true value `K`, over the `n` successful runs with estimates `K_i` and
//! reported standard errors `se_i`:
//!
//! ```text
//! mean = 1/n sum K_i,   bias = mean - K,   sd = sqrt(1/(n-1) sum (K_i - mean)^2),
//! sem = sd / sqrt(n),   mean_std_error = 1/n sum se_i   (and likewise for the corrected se)
//! ```
//!
//! An unbiased estimator has |bias| within a few `sem`; honest standard errors have
//! `mean_std_error` close to `sd`.
use crate::{IdentError, IdentProblem, Identification, LeastSquares, Measurements, Method, add_noise};
use rayon::prelude::*;
use sensitivity::NoiseModel;
use serde::Serialize;

/// The settings of a Monte Carlo study.
#[derive(Debug, Clone, PartialEq)]
pub struct MonteCarlo {
    /// Number of experiments.
    pub runs: usize,
    /// Seed of experiment 0; experiment i uses `base_seed + i`.
    pub base_seed: u64,
    /// The measurement noise added to the clean outputs.
    pub noise: NoiseModel,
}

/// The statistics of one coefficient.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoefficientStats {
    /// Parameter name.
    pub name: String,
    /// True value.
    pub truth: f64,
    /// Mean of the estimates.
    pub mean: f64,
    /// mean - truth.
    pub bias: f64,
    /// Sample standard deviation of the estimates.
    pub sd: f64,
    /// Standard error of the mean, sd / sqrt(n).
    pub sem: f64,
    /// Mean of the reported conventional standard errors.
    pub mean_std_error: f64,
    /// Mean of the reported colored-residual corrected standard errors.
    pub mean_std_error_corrected: f64,
}

/// The result of a Monte Carlo study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonteCarloReport {
    /// Experiments run.
    pub runs: usize,
    /// Experiments whose identification failed (error) or did not converge; excluded from
    /// the statistics.
    pub failed: usize,
    /// Per coefficient, in the order of the method's parameters.
    pub coefficients: Vec<CoefficientStats>,
    /// The individual identifications of the successful runs, in run order.
    pub results: Vec<Identification>,
}

impl MonteCarlo {
    /// `runs` experiments from `base_seed` with the given noise.
    pub fn new(runs: usize, base_seed: u64, noise: NoiseModel) -> Result<Self, IdentError> {
        if runs < 2 {
            return Err(IdentError::Invalid {
                field: "runs",
                value: runs.to_string(),
                reason: "a sample standard deviation needs at least 2 runs".into(),
            });
        }
        Ok(Self { runs, base_seed, noise })
    }

    /// Runs the study: `clean` holds the noise-free samples (their times and lines are kept),
    /// `truth` the true values in the order of the method's parameters.
    pub fn run<S: LeastSquares + Sync>(
        &self,
        problem: &IdentProblem,
        clean: &Measurements,
        truth: &[f64],
        method: &Method,
        solver: &S,
    ) -> Result<MonteCarloReport, IdentError> {
        let outcomes: Vec<Result<Identification, IdentError>> = (0..self.runs)
            .into_par_iter()
            .map(|i| {
                let seed = self.base_seed.wrapping_add(i as u64);
                let data = clean.with_outputs(add_noise(&clean.y, &self.noise, seed));
                method.identify(problem, &data, solver)
            })
            .collect();
        let results: Vec<Identification> = outcomes.into_iter().flatten().filter(|r| r.converged).collect();
        let failed = self.runs - results.len();
        if results.len() < 2 {
            return Err(IdentError::Invalid {
                field: "runs",
                value: format!("{} of {} succeeded", results.len(), self.runs),
                reason: "too few successful identifications for statistics".into(),
            });
        }
        let names = results[0].names.clone();
        if truth.len() != names.len() {
            return Err(IdentError::Invalid {
                field: "truth",
                value: truth.len().to_string(),
                reason: format!("need one true value per parameter ({})", names.len()),
            });
        }
        let n = results.len() as f64;
        let coefficients = names
            .iter()
            .enumerate()
            .map(|(j, name)| {
                let mean = results.iter().map(|r| r.estimate[j]).sum::<f64>() / n;
                let var = results.iter().map(|r| (r.estimate[j] - mean).powi(2)).sum::<f64>() / (n - 1.0);
                let sd = var.sqrt();
                CoefficientStats {
                    name: name.clone(),
                    truth: truth[j],
                    mean,
                    bias: mean - truth[j],
                    sd,
                    sem: sd / n.sqrt(),
                    mean_std_error: results.iter().map(|r| r.std_error[j]).sum::<f64>() / n,
                    mean_std_error_corrected: results.iter().map(|r| r.std_error_corrected[j]).sum::<f64>() / n,
                }
            })
            .collect();
        Ok(MonteCarloReport { runs: self.runs, failed, coefficients, results })
    }
}
